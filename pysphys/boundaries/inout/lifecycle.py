"""Inlet/outlet set-up and per-step life cycle (DualSPHysics ``JSphInOut`` + ``JSphCpuSingle_InOut.cpp``,
spec §2.1–2.7). The engine calls, in this order (spec §2.2):

1. :func:`inout_setup` once after loading the particles;
2. every step, after the integration and the motion: :func:`inout_zsurf_update` (calculated zsurf gauges),
   :func:`inout_compute_step` (fates: release + replace, delete, convert/remove entering fluid, advanced
   refilling; changes ``parts.n``), then the engine re-sorts (``build_grid`` + ``take``) and calls
   :func:`inout_impose` (buffer velocity and density at the new time; with Verlet the engine copies them into
   its n−1 arrays).

**mk rule** (documented choice; DualSPHysics gives released particles one anonymous "new fluid" code):

* a ``<particles mkfluid=K>`` zone uses the global mk of its template, K + mkfluidfirst;
* a shape zone (line, box, circle) with index k uses ``mk_shape0 + k`` with ``mk_shape0`` = 1 + the largest
  fluid mk of the case (templates included): a fluid mk no GenCase block uses;
* buffer particles carry their zone's mk, fluid converted into a buffer takes it, and **a released particle
  keeps it**: ordinary fluid (``izone == -1``) whose mk is a zone mk came in through that zone, so PartVTK's
  ``onlymk`` finds it. ``inout_report(state)["zones"][k]["mk"]`` gives it.

**Mass ledger.** Every particle has mass ``massfluid``; per zone the counters are ``initial`` (buffer created at
set-up), ``created`` (replacements and advanced refilling), ``released`` (buffer → fluid: mass in), ``converted``
(fluid → buffer: mass out), ``removed`` (entering fluid deleted: mass out), ``deleted`` (buffer particles past the
far side or above zsurf), ``excluded`` (fluid removed at set-up, too close to a buffer particle), ``lost_other``
(buffer particles the engine removed, e.g. out of the domain). With ``lost_fluid_other`` (ordinary fluid the
engine removed between two inout steps) the ledger closes exactly::

    fluid_now  = fluid0 + Σ released − Σ converted − Σ removed − lost_fluid_other
    buffer_now = initial + created + converted − released − deleted − lost_other     (per zone)
"""

from __future__ import annotations

import math
import os

import numpy as np

from ...case.model import InOutConfig, InOutZone
from ...errors import CaseError, RunError, warn, notice
from ...neighbours import build_grid
from ...particles import KIND_FLUID, Particles
from . import classify as cl
from . import impose as im
from . import meshdata
from . import vtkout
from . import zones as zg
from .refill import refill_depth
from .state import COUNTERS, InOutState
from .zsurf import gauge_columns, gauge_shepard, surface_from_column

ZSURF_UNDEFINED = -1
INF_Z = 1e300


# ----------------------------------------------------------------------------------------------------------
# set-up
# ----------------------------------------------------------------------------------------------------------
def inout_setup(cfg: InOutConfig, parts: Particles, sc, *, is2d: bool, domain_min, domain_max, mkfluidfirst: int,
                case_dir: str, time0: float = 0.0, dirout: str | None = None, file: str | None = None
                ) -> InOutState:
    """Build the zones, remove template particles, create the initial buffers and impose their values.

    Parameters
    ----------
    cfg : ``<special><inout>`` as parsed. parts : all particles (changed in place: templates and fluid too close
        to a buffer removed, buffers appended with kind 3, izone k, new ids after the largest id).
    sc : :class:`pysphys.constants.SimConstants`. is2d : x–z case. domain_min, domain_max : (3,) simulation
        domain [m] (zone points of layers 0..L must lie strictly inside). mkfluidfirst : global mk offset of fluid.
    case_dir : directory of the case (relative data files). time0 : start time [s].
    dirout : where the ``CfgInOut_*.vtk`` / ``ErrorInOut_*.vtk`` files go (default ``case_dir``).
    file : the XML path named in error messages.
    """
    if len(cfg.zones) == 0:
        raise CaseError("<inout> has no active <inoutzone>", file, cfg.line, "at least one zone")
    if len(cfg.zones) > 16:
        raise CaseError(f"<inout> has {len(cfg.zones)} zones", file, cfg.line, "at most 16 inlet/outlet zones")
    dirout = dirout if dirout is not None else case_dir
    dp = float(sc.dp)
    n0 = parts.n
    st = InOutState()
    nz = len(cfg.zones)
    st.nzones = nz
    st.is2d = bool(is2d)
    st.dp, st.h, st.rhop0, st.gamma, st.b = dp, float(sc.h), float(sc.rhop0), float(sc.gamma), float(sc.b)
    st.gz = float(sc.gravity[2])
    st.massfluid = float(sc.massfluid)
    live_fluid = (parts.kind[:n0] == KIND_FLUID) & (parts.izone[:n0] < 0)
    st.data2dposy = float(parts.pos[:n0, 1][live_fluid].mean()) if (is2d and live_fluid.any()) else \
        (float(parts.pos[:n0, 1].mean()) if (is2d and n0) else 0.0)
    st.determlimit = float(cfg.determlimit)
    st.refillingrate = int(cfg.refillingrate)
    st.useboxlimit = bool(cfg.useboxlimit)
    st.memresize_size0 = float(cfg.memoryresize_size0)
    st.memresize_size = float(cfg.memoryresize_size)
    st.dirout = str(dirout or "")
    st.xmlfile = str(file or "")
    st.time = float(time0)
    st.nstep = 0

    # ---- mk of the zones --------------------------------------------------------------------------------
    fluid_mk = parts.mk[:n0][parts.kind[:n0] == KIND_FLUID]
    mk_shape0 = (int(fluid_mk.max()) + 1) if len(fluid_mk) else int(mkfluidfirst)
    used_templates = set()
    template_mask = np.zeros(n0, bool)

    # ---- geometry ---------------------------------------------------------------------------------------
    pts_list, dirs, planes, nears, fars, bmins, bmaxs = [], [], [], [], [], [], []
    zone_mk = np.zeros(nz, np.int32)
    for k, zone in enumerate(cfg.zones):
        geo = zone.geometry
        if geo.is2d != bool(is2d):
            raise CaseError(f"inlet/outlet zone {k} uses <{'zone2d' if geo.is2d else 'zone3d'}> in a "
                            f"{'2-D' if is2d else '3-D'} case", file, geo.line or zone.line,
                            "<zone2d> in 2-D, <zone3d> in 3-D")
        tpos = None
        if geo.shape == "particles":
            mkg = int(geo.mkfluid) + int(mkfluidfirst)
            if mkg in used_templates:
                raise CaseError(f"mkfluid={geo.mkfluid} is used by more than one inlet/outlet zone", file,
                                geo.line or zone.line, "one <particles> zone per mkfluid")
            used_templates.add(mkg)
            sel = (parts.mk[:n0] == mkg) & (parts.kind[:n0] == KIND_FLUID)
            template_mask |= sel
            tpos = parts.pos[:n0][sel]
            zone_mk[k] = mkg
            if len(tpos) == 0:
                raise CaseError(f"inlet/outlet zone {k}: no particles with mkfluid={geo.mkfluid}", file,
                                geo.line or zone.line, "a fluid block with that mkfluid in the case")
        else:
            zone_mk[k] = mk_shape0 + k
        try:
            pts, d = zg.zone_points(geo, dp, tpos, st.data2dposy)
        except CaseError as e:
            raise CaseError(f"inlet/outlet zone {k}: {e.message}", file, e.line or zone.line, e.expected) from None
        zg.check_flat(k, zone, pts, d, dp, is2d, dirout, file)
        zg.check_inside_domain(k, zone, pts, d, dp, domain_min, domain_max, is2d, dirout, file)
        face = zg.near_face(pts, d, dp, is2d)
        far, bmin, bmax = zg.box_limit(face, d, zone.layers, dp, is2d, st.data2dposy)
        if len(face) == 2:
            face = np.vstack([face, face[::-1]])
            far = np.vstack([far, far[::-1]])
        pts_list.append(pts)
        dirs.append(d)
        planes.append(zg.plane_point(face))
        nears.append(face)
        fars.append(far)
        bmins.append(bmin)
        bmaxs.append(bmax)
    st.zone_dir = np.array(dirs, float)
    st.zone_plane = np.array(planes, float)
    st.zone_near = np.array(nears, float)
    st.zone_far = np.array(fars, float)
    st.zone_boxmin = np.array(bmins, float)
    st.zone_boxmax = np.array(bmaxs, float)
    st.zone_mk = zone_mk
    st.pts = np.vstack(pts_list)
    st.pts_ptr = np.concatenate([[0], np.cumsum([len(p) for p in pts_list])]).astype(np.int64)

    # ---- per-zone options -------------------------------------------------------------------------------
    z_int = lambda f: np.array([f(z) for z in cfg.zones], np.int64)  # noqa: E731
    st.zone_shape = z_int(lambda z: zg.SHAPE_CODES[z.geometry.shape])
    st.zone_layers = z_int(lambda z: z.layers)
    st.zone_width = st.zone_layers * dp
    st.zone_refilling = z_int(lambda z: z.refilling)
    st.zone_input = z_int(lambda z: z.inputtreatment)
    st.zone_velmode = z_int(lambda z: z.velocity.mode)
    st.zone_rhopmode = z_int(lambda z: z.rhop.mode)
    st.zone_zsurfmode = z_int(lambda z: ZSURF_UNDEFINED if z.zsurf.mode is None else z.zsurf.mode)
    st.zone_line = z_int(lambda z: z.line)
    st.zone_remove = np.array([bool(z.zsurf.remove) and z.zsurf.mode is not None for z in cfg.zones])
    st.zone_savevtk = np.array([bool(z.zsurf.savevtk) for z in cfg.zones])
    st.zone_checkin = (st.zone_input != 0) | st.zone_remove
    st.zone_isjet = np.array([z.velocity.mode == 0 and z.velocity.profile is not None
                              and z.velocity.profile.kind == "jetcircle" for z in cfg.zones])
    st.zone_moveproj = st.zone_isjet | (st.zone_velmode == 3)
    st.zone_radius = np.array([float(z.geometry.radius or 0.0) for z in cfg.zones])
    st.zone_jet = np.array([[z.velocity.profile.jet_distance, z.velocity.profile.jet_radius]
                            if st.zone_isjet[k] else [0.0, 0.0] for k, z in enumerate(cfg.zones)], float)
    st.zone_zsurffit = np.array([float(z.zsurf.zsurffit) for z in cfg.zones])
    for k, z in enumerate(cfg.zones):
        if st.zone_isjet[k] and z.geometry.shape != "circle":
            raise CaseError(f"inlet/outlet zone {k}: <jetcircle> needs a <circle> zone", file,
                            z.velocity.line or z.line, "<zone3d><circle>")
        if z.zsurf.mode == 2 and abs(st.zone_dir[k, 2]) > 1e-4:
            raise CaseError(f"inlet/outlet zone {k}: calculated zsurf needs a horizontal direction "
                            f"(n_z = {st.zone_dir[k, 2]:.3g})", file, z.zsurf.line or z.line, "|n_z| <= 1e-4")
        if z.rhop.mode == 1 and (sc.gravity[0] != 0.0 or sc.gravity[1] != 0.0):
            warn(f"inlet/outlet zone {k}: hydrostatic density uses only gravity z", file, z.rhop.line or z.line)
        if z.rhop.mode == 1 and z.zsurf.mode is None:
            raise CaseError(f"inlet/outlet zone {k}: hydrostatic density needs <imposezsurf>", file,
                            z.rhop.line or z.line, "<imposezsurf mode=...>")

    # velocity tables
    vt = [im.velocity_table(z.velocity) for z in cfg.zones]
    st.vt_ptr = np.concatenate([[0], np.cumsum([len(t) for t, _ in vt])]).astype(np.int64)
    st.vt_times = np.concatenate([t for t, _ in vt]) if st.vt_ptr[-1] else np.zeros(0)
    st.vt_coef = np.vstack([c for _, c in vt]) if st.vt_ptr[-1] else np.zeros((0, 3))
    # zsurf tables (mode 0: one record; mode 1: the table, or the level of mesh data at the zone's centre)
    zt = []
    k_of = {id(z): k for k, z in enumerate(cfg.zones)}
    for z in cfg.zones:
        zs = z.zsurf
        if zs.mode == 0:
            if zs.zsurf is None:
                raise CaseError("<imposezsurf mode=\"0\"> needs <zsurf value=>", file, zs.line, "<zsurf value=/>")
            zt.append((np.zeros(1), np.array([zs.zsurf], float)))
        elif zs.mode == 1 and zs.meshdata is not None:
            zt.append(_zsurf_from_mesh(k_of[id(z)], z, pts_list[k_of[id(z)]], st, file))
        elif zs.mode == 1:
            if len(zs.times) == 0:
                raise CaseError("<imposezsurf mode=\"1\"> needs a zsurf table", file, zs.line,
                                "<zsurftimes> or <zsurffile>")
            zt.append((np.asarray(zs.times, float), np.asarray(zs.values, float)))
        elif zs.mode == 2:
            if zs.zsurf0 is None:
                raise CaseError("<imposezsurf mode=\"2\"> needs <zsurf0 value=>", file, zs.line, "<zsurf0 value=/>")
            zt.append((np.zeros(1), np.array([zs.zsurf0], float)))
        else:
            zt.append((np.zeros(1), np.array([INF_Z])))
    st.zt_ptr = np.concatenate([[0], np.cumsum([len(t) for t, _ in zt])]).astype(np.int64)
    st.zt_times = np.concatenate([t for t, _ in zt])
    st.zt_values = np.concatenate([v for _, v in zt])
    # zsurf columns (calculated: gauge columns; otherwise one uniform column)
    col_xy, col_z, col_n, lev, lev_n = [], [], [], [], []
    for k, z in enumerate(cfg.zones):
        pk = pts_list[k]
        z0 = _zsurf_initial(st, k, time0)
        if z.zsurf.mode == 2:
            xy, zl = gauge_columns(pk, st.zone_dir[k], dp, st.h, is2d, z.zsurf.zsurfmin)
            col_xy.append(xy)
            col_z.append(np.full(len(xy), z0))
            col_n.append(len(xy))
            lev.append(zl)
            lev_n.append(len(zl))
        elif k in st.zmeshes:             # a 3-D level from mesh data varying across the zone: the line's points
            lt, lxy, lv = st.zmeshes[k]
            col_xy.append(lxy)
            col_z.append(meshdata.line_levels(lt, lv, time0))
            col_n.append(len(lxy))
            lev_n.append(0)
        else:
            col_xy.append(pk[:, :2].mean(axis=0)[None, :])
            col_z.append(np.array([z0]))
            col_n.append(1)
            lev_n.append(0)
    st.col_xy = np.vstack(col_xy)
    st.col_zsurf = np.concatenate(col_z).astype(float)
    st.col_ptr = np.concatenate([[0], np.cumsum(col_n)]).astype(np.int64)
    st.lev_z = np.concatenate(lev) if lev else np.zeros(0)
    st.lev_ptr = np.concatenate([[0], np.cumsum(lev_n)]).astype(np.int64)

    # interpolated velocity grids (mode 3) and mesh data (MESH-IN)
    for k, z in enumerate(cfg.zones):
        if z.velocity.mode == 3 and z.velocity.meshdata is not None:
            st.meshes[k] = _velocity_mesh(k, z.velocity.meshdata, st.zone_dir[k], file)
        elif z.velocity.mode == 3:
            if not z.velocity.file:
                raise CaseError(f"inlet/outlet zone {k}: <imposevelocity mode=\"3\"> needs <gridveldata file=>",
                                file, z.velocity.line or z.line, "<gridveldata file=/>")
            path = z.velocity.file if os.path.isabs(z.velocity.file) else os.path.join(case_dir, z.velocity.file)
            g = im.read_gridveldata(path, z.velocity.line)
            # grid origin (gridposzero x, z): node (cx, cz) at (x0 + cx*dpx, z0 + cz*dpz)
            st.grids[k] = im.VelGrid(g.times, g.xs + z.velocity.gridposzero[0], g.zs + z.velocity.gridposzero[1],
                                     g.vel, g.layout)

    # ---- remove templates -------------------------------------------------------------------------------
    if template_mask.any():
        parts.compact(~template_mask)

    # ---- initial buffer ---------------------------------------------------------------------------------
    new_pos, new_zone, nok = [], [], np.zeros(nz, np.int64)
    for k, z in enumerate(cfg.zones):
        pk = pts_list[k]
        active = np.ones(len(pk), bool)
        if st.zone_zsurfmode[k] != ZSURF_UNDEFINED and st.zone_refilling[k] != 0:
            active = pk[:, 2] <= _zsurf_points(st, k, pk)
        nok[k] = int(active.sum())
        lay = np.arange(z.layers)
        p = (pk[active][None, :, :] - (lay * dp)[:, None, None] * st.zone_dir[k][None, None, :]).reshape(-1, 3)
        new_pos.append(p)
        new_zone.append(np.full(len(p), k, np.int8))
    st.zone_flowfactor = np.array([im.flow_factor(z.velocity.flowvelocity, dp, is2d, int(nok[k]))
                                   for k, z in enumerate(cfg.zones)])
    st.nfull = int(sum(len(p) * z.layers for p, z in zip(pts_list, cfg.zones)))
    bpos = np.vstack(new_pos) if new_pos else np.zeros((0, 3))
    bzone = np.concatenate(new_zone) if new_zone else np.zeros(0, np.int8)
    excluded = _proximity_check(st, parts, bpos, bzone, dirout, file, cfg)

    for name in COUNTERS:
        setattr(st, name, np.zeros(nz, np.int64))
    for name in COUNTERS:
        setattr(st, "rep_" + name, np.zeros(nz, np.int64))
    np.add.at(st.cnt_excluded, excluded, 1)
    _clear_last_out(st)
    st.cnt_initial[:] = np.bincount(bzone.astype(np.int64), minlength=nz)

    n = parts.n
    maxid = int(parts.idp[:n].max()) if n else -1
    st.next_idp = maxid + 1
    need = n + len(bpos) + int(math.ceil(st.memresize_size0 * st.nfull))
    parts.ensure_capacity(need, growth=1.0)
    _append_buffer(st, parts, bpos, bzone)

    fl = (parts.kind[:parts.n] == KIND_FLUID) & (parts.izone[:parts.n] < 0)
    st.nfluid0 = int(fl.sum())
    st.nfluid_now = st.nfluid0
    st.lost_fluid_other = 0
    st.nbuffer_now = np.bincount(parts.izone[:parts.n][parts.izone[:parts.n] >= 0].astype(np.int64),
                                 minlength=nz).astype(np.int64)

    # ---- free box ---------------------------------------------------------------------------------------
    st.usefree = bool(st.useboxlimit and nz > 2)
    if st.usefree:
        centre = cfg.freecentre if cfg.freecentre is not None else \
            tuple(0.5 * (np.asarray(domain_min, float) + np.asarray(domain_max, float)))
        fmin, fmax = zg.free_box(centre, st.zone_boxmin, st.zone_boxmax, domain_min, domain_max, is2d, file,
                                 cfg.line)
        if is2d:
            fmin[1], fmax[1] = -INF_Z, INF_Z
        st.free_min, st.free_max = fmin, fmax
    else:
        st.free_min = np.zeros(3)
        st.free_max = np.zeros(3)

    # ---- initial values (extrapolated ones on a temporary grid) -----------------------------------------
    _impose(st, parts, sc, time0, grid=None, domain=(domain_min, domain_max))
    if dirout:
        try:
            write_config_vtk(st, dirout)
        except OSError as e:  # pragma: no cover - disk problems
            warn(f"could not write CfgInOut VTK files: {e}")
    notice(f"inlet/outlet: {nz} zones, {int(st.cnt_initial.sum())} buffer particles, mk {st.zone_mk.tolist()}")
    return st


def _zsurf_initial(st: InOutState, k: int, t: float) -> float:
    a, b = st.zt_ptr[k], st.zt_ptr[k + 1]
    return im.table_value(st.zt_times[a:b], st.zt_values[a:b], t)


def _zsurf_points(st: InOutState, k: int, pos: np.ndarray) -> np.ndarray:
    """zsurf of zone k at each position (nearest column)."""
    c0, c1 = st.col_ptr[k], st.col_ptr[k + 1]
    if c1 - c0 == 1:
        return np.full(len(pos), st.col_zsurf[c0])
    d2 = np.sum((pos[:, None, :2] - st.col_xy[None, c0:c1, :]) ** 2, axis=2)
    return st.col_zsurf[c0:c1][np.argmin(d2, axis=1)]


def _proximity_check(st, parts, bpos, bzone, dirout, file, cfg) -> np.ndarray:
    """Remove fluid closer than 0.7·dp to a new buffer particle; boundary or other-buffer particles that close
    are errors. Returns the zone of each removed fluid particle."""
    from scipy.spatial import cKDTree

    if len(bpos) == 0:
        return np.zeros(0, np.int64)
    lim = 0.7 * st.dp
    tree = cKDTree(bpos)
    n = parts.n
    dist, j = tree.query(parts.pos[:n], k=1, distance_upper_bound=lim)
    close = dist < lim
    is_fluid = (parts.kind[:n] == KIND_FLUID) & (parts.izone[:n] < 0)
    badb = close & ~is_fluid
    if badb.any():
        path = None
        if dirout:
            path = os.path.join(dirout, "CfgInOut_ErrorParticles.vtk")
            vtkout.write_points(path, parts.pos[:n][badb], {"Mk": parts.mk[:n][badb].astype(np.int32)})
        k = int(bzone[j[np.flatnonzero(badb)[0]]])
        raise CaseError(f"inlet/outlet zone {k}: {int(badb.sum())} boundary particles are closer than 0.7*dp to "
                        "its buffer" + (f"; see {path}" if path else ""), file, int(st.zone_line[k]) or cfg.line,
                        "buffer layers clear of walls")
    # buffers of different zones too close
    pairs = tree.query_pairs(lim, output_type="ndarray")
    if len(pairs):
        other = bzone[pairs[:, 0]] != bzone[pairs[:, 1]]
        if other.any():
            pp = pairs[other]
            path = None
            if dirout:
                path = os.path.join(dirout, "CfgInOut_ErrorParticles.vtk")
                sel = np.unique(pp.ravel())
                vtkout.write_points(path, bpos[sel], {"Zone": bzone[sel].astype(np.int32)})
            ka, kb = int(bzone[pp[0, 0]]), int(bzone[pp[0, 1]])
            raise CaseError(f"inlet/outlet zones {ka} and {kb} overlap: buffer particles closer than 0.7*dp"
                            + (f"; see {path}" if path else ""), file, int(st.zone_line[kb]) or cfg.line,
                            "separate zones")
    exc = close & is_fluid
    zones_exc = bzone[j[exc]].astype(np.int64)
    if exc.any():
        path = None
        if dirout:
            path = os.path.join(dirout, "CfgInOut_ExcludedParticles.vtk")
            vtkout.write_points(path, parts.pos[:n][exc], {"Idp": parts.idp[:n][exc].astype(np.int64)})
        warn(f"inlet/outlet: {int(exc.sum())} fluid particles closer than 0.7*dp to a buffer particle were removed"
             + (f" (see {path})" if path else ""), file or None, cfg.line or None)
        parts.compact(~exc)
    return zones_exc


def _append_buffer(st: InOutState, parts: Particles, pos: np.ndarray, zone: np.ndarray) -> slice:
    """Append buffer particles (kind 3, izone, zone mk, v = 0, ρ = ρ0, new ids), honouring memoryresize."""
    k = len(pos)
    if k == 0:
        return slice(parts.n, parts.n)
    need = parts.n + k
    if need > parts.capacity:
        if st.memresize_size <= 0.0:
            raise RunError(f"inlet/outlet: no memory for {k} new particles (capacity {parts.capacity}) and "
                           "<memoryresize size=\"0\"> forbids resizing")
        parts.ensure_capacity(max(need, parts.capacity + int(math.ceil(st.memresize_size * st.nfull))),
                              growth=1.0)
    ids = np.arange(st.next_idp, st.next_idp + k, dtype=np.int64)
    st.next_idp += k
    zone = np.asarray(zone, np.int8)
    return parts.append(pos=pos, vel=np.zeros((k, 3)), rhop=np.full(k, st.rhop0), idp=ids,
                        kind=np.full(k, KIND_FLUID, np.int8), mk=st.zone_mk[zone.astype(np.int64)],
                        izone=zone)


# ----------------------------------------------------------------------------------------------------------
# per step
# ----------------------------------------------------------------------------------------------------------
def _col_arrays(st: InOutState):
    return st.col_ptr, np.ascontiguousarray(st.col_xy), np.ascontiguousarray(st.col_zsurf)


def inout_zsurf_update(state: InOutState, parts: Particles, grid, sc, t: float) -> None:
    """Measure the calculated zsurf (mode 2) of every such zone from the fluid (buffer included), spec §2.7.

    ``grid`` is the :class:`~pysphys.neighbours.CellGrid` valid for the current particle order.
    """
    st = state
    if not (st.zone_zsurfmode == 2).any():
        return
    zones = np.flatnonzero(st.zone_zsurfmode == 2)
    gps, meta = [], []
    for k in zones:
        c0, c1 = st.col_ptr[k], st.col_ptr[k + 1]
        zl = st.lev_z[st.lev_ptr[k]:st.lev_ptr[k + 1]]
        for c in range(c0, c1):
            g = np.empty((len(zl), 3))
            g[:, 0] = st.col_xy[c, 0]
            g[:, 1] = st.col_xy[c, 1] if not st.is2d else st.data2dposy
            g[:, 2] = zl
            gps.append(g)
            meta.append((k, c, zl))
    gp = np.ascontiguousarray(np.vstack(gps))
    out = np.zeros(len(gp))
    n = parts.n
    gauge_shepard(gp, parts.pos, parts.rhop, parts.kind, n, grid.posmin, grid.cellsize, grid.ncells,
                  grid.cellbegin, grid.periodic, grid.period, int(sc.kernel), float(sc.h), float(sc.awen),
                  float(sc.bwen), float(sc.cubic_a1), float(sc.massfluid), out)
    limit = 0.4 if st.is2d else 0.5
    off = 0
    for k, c, zl in meta:
        sh = out[off:off + len(zl)]
        off += len(zl)
        st.col_zsurf[c] = surface_from_column(zl, sh, limit) - st.zone_zsurffit[k]


def inout_compute_step(state: InOutState, parts: Particles, sc, t: float, dt: float, nstep: int) -> None:
    """One inlet/outlet step at t' = t + dt (spec §2.2, 4.1–4.4): update zsurf tables, classify every particle,
    release + replace, delete, convert or remove entering fluid, advanced refilling. Changes ``parts.n``; the
    caller re-sorts and then calls :func:`inout_impose`.

    The particles deleted by this call are left in ``state.last_out_idp``, ``last_out_pos``, ``last_out_vel``,
    ``last_out_rhop`` (their values before deletion; for PartOut, reason 5), ``last_out_zone`` and
    ``last_out_buffer`` (True: a buffer particle past the far side or above zsurf; False: entering fluid).
    """
    st = state
    tn = float(t) + float(dt)
    n = parts.n
    nz = st.nzones
    # losses caused by the engine since the last call (out of domain, ...)
    nbuf = np.zeros(nz, np.int64)
    nfl = int(cl.count_fluid_buffer(parts.kind, parts.izone, n, nz, nbuf))
    st.lost_fluid_other += max(0, st.nfluid_now - nfl)
    st.cnt_lost_other += np.maximum(0, st.nbuffer_now - nbuf)
    # 4.1 zsurf tables (a level from mesh data varying across the zone: each of its line's points)
    for k in np.flatnonzero(st.zone_zsurfmode == 1):
        if int(k) in st.zmeshes:
            lt, _, lv = st.zmeshes[int(k)]
            st.col_zsurf[st.col_ptr[k]:st.col_ptr[k + 1]] = meshdata.line_levels(lt, lv, tn)
        else:
            st.col_zsurf[st.col_ptr[k]] = _zsurf_initial(st, k, tn)
    # 4.2-4.3 fates
    status = np.zeros(n, np.int8)
    zone = np.zeros(n, np.int8)
    col_ptr, col_xy, col_zs = _col_arrays(st)
    cl.classify_particles(parts.pos, parts.kind, parts.izone, n, st.zone_dir, st.zone_plane, st.zone_width,
                          st.zone_remove, st.zone_checkin, st.zone_input, st.zone_refilling, st.zone_boxmin,
                          st.zone_boxmax, st.useboxlimit, st.usefree, st.free_min, st.free_max,
                          col_ptr, col_xy, col_zs, status, zone)
    _apply_fates(st, parts, status, zone)
    # 4.4 advanced refilling
    adv = np.flatnonzero(st.zone_refilling == 2)
    if len(adv) and (st.refillingrate <= 0 or nstep % st.refillingrate == 0):
        advanced_refill(st, parts, adv)
    st.time = tn
    st.nstep = int(nstep)
    nbuf = np.zeros(nz, np.int64)
    st.nfluid_now = int(cl.count_fluid_buffer(parts.kind, parts.izone, parts.n, nz, nbuf))
    st.nbuffer_now = nbuf


def _apply_fates(st: InOutState, parts: Particles, status: np.ndarray, zone: np.ndarray) -> None:
    """Carry out the fates of :func:`classify_particles` (only the particles with a non-KEEP status are touched)."""
    nz = st.nzones
    act = np.flatnonzero(status)
    if len(act) == 0:
        _clear_last_out(st)
        return
    sa = status[act]
    za = zone[act].astype(np.int64)
    counts = np.bincount(sa.astype(np.int64) * nz + za, minlength=7 * nz).reshape(7, nz)
    st.cnt_released += counts[cl.BUF_RELEASE] + counts[cl.BUF_RELEASE_REFILL]
    st.cnt_created += counts[cl.BUF_RELEASE_REFILL]
    st.cnt_converted += counts[cl.FLUID_CONVERT]
    st.cnt_deleted += counts[cl.BUF_DELETE]
    st.cnt_removed += counts[cl.FLUID_REMOVE]
    st.cnt_newcode += counts[cl.FLUID_NEWCODE]
    # replacements, one buffer width behind the released particle
    rsel = sa == cl.BUF_RELEASE_REFILL
    ridx = act[rsel]
    rzone = za[rsel]
    rpos = parts.pos[ridx] - (st.zone_width[rzone])[:, None] * st.zone_dir[rzone]
    csel = sa == cl.FLUID_CONVERT
    if csel.any():
        cidx = act[csel]
        parts.izone[cidx] = za[csel]
        parts.mk[cidx] = st.zone_mk[za[csel]]
    rel = (sa == cl.BUF_RELEASE) | rsel
    if rel.any():
        parts.izone[act[rel]] = -1
    gone = (sa == cl.BUF_DELETE) | (sa == cl.FLUID_REMOVE)
    gidx = act[gone]
    st.last_out_idp = parts.idp[gidx].copy()
    st.last_out_pos = parts.pos[gidx].copy()
    st.last_out_vel = parts.vel[gidx].copy()
    st.last_out_rhop = parts.rhop[gidx].copy()
    st.last_out_zone = za[gone].astype(np.int8)
    st.last_out_buffer = sa[gone] == cl.BUF_DELETE
    if len(gidx):
        keep = np.ones(parts.n, bool)
        keep[gidx] = False
        parts.compact(keep)
    if len(ridx):
        _append_buffer(st, parts, rpos, rzone.astype(np.int8))


def _clear_last_out(st: InOutState) -> None:
    st.last_out_idp = np.zeros(0, np.int64)
    st.last_out_pos = np.zeros((0, 3))
    st.last_out_vel = np.zeros((0, 3))
    st.last_out_rhop = np.zeros(0)
    st.last_out_zone = np.zeros(0, np.int8)
    st.last_out_buffer = np.zeros(0, bool)


def advanced_refill(st: InOutState, parts: Particles, zones) -> int:
    """Refilling mode 2 for ``zones`` (spec §2.5); returns the number of particles created."""
    n = parts.n
    iz = parts.izone[:n]
    nz = st.nzones
    order = np.argsort(iz, kind="stable")
    sorted_z = iz[order]
    bptr = np.searchsorted(sorted_z, np.arange(nz + 1)).astype(np.int64)
    bpos = np.ascontiguousarray(parts.pos[:n][order])
    refp, refz = [], []
    for k in zones:
        pk = st.zone_points(k) + 0.5 * st.dp * st.zone_dir[k]
        ok = pk[:, 2] <= _zsurf_points(st, k, pk)
        refp.append(pk[ok])
        refz.append(np.full(int(ok.sum()), k, np.int64))
    refp = np.ascontiguousarray(np.vstack(refp))
    refz = np.concatenate(refz)
    if len(refp) == 0:
        return 0
    depth = np.empty(len(refp))
    refill_depth(refp, refz, bpos, bptr, st.zone_dir, st.zone_plane, st.dp, depth)
    make = depth < st.zone_width[refz]
    if not make.any():
        return 0
    newpos = refp[make] - depth[make][:, None] * st.zone_dir[refz[make]]
    newz = refz[make]
    st.cnt_created += np.bincount(newz, minlength=nz)
    st.cnt_refill_adv += np.bincount(newz, minlength=nz)
    _append_buffer(st, parts, newpos, newz.astype(np.int8))
    return int(make.sum())


# ----------------------------------------------------------------------------------------------------------
# imposed values
# ----------------------------------------------------------------------------------------------------------
def inout_impose(state: InOutState, parts: Particles, grid, sc, t: float) -> None:
    """Velocity and density of every buffer particle at time t (spec §2.4–2.6), after the caller re-sorted
    the particles; ``grid`` (:class:`~pysphys.neighbours.CellGrid`) is valid for the current order."""
    _impose(state, parts, sc, t, grid=grid)


def _impose(st: InOutState, parts: Particles, sc, t: float, grid=None, domain=None) -> None:
    n = parts.n
    iz = parts.izone[:n]
    pos = parts.pos[:n]
    vel = parts.vel[:n]
    rhop = parts.rhop[:n]
    extr_idx = []
    ball = np.flatnonzero(iz >= 0)
    if len(ball) == 0:
        return
    zb = iz[ball]
    order = np.argsort(zb, kind="stable")
    ball = ball[order]
    bptr = np.searchsorted(zb[order], np.arange(st.nzones + 1))
    for k in range(st.nzones):
        idx = ball[bptr[k]:bptr[k + 1]]
        if len(idx) == 0:
            continue
        p = pos[idx]
        z = p[:, 2]
        zs = _zsurf_points(st, k, p)
        n_k = st.zone_dir[k]
        vm = st.zone_velmode[k]
        if vm in (0, 1):
            a, b = st.vt_ptr[k], st.vt_ptr[k + 1]
            if st.zone_isjet[k]:
                v = float(st.vt_coef[a, 2]) * st.zone_flowfactor[k]
                vel[idx] = im.jet_velocity(p, v, n_k, st.zone_plane[k], st.dp, st.zone_jet[k, 0],
                                           st.zone_jet[k, 1], st.zone_radius[k])
            else:
                u = im.table_speed(st.vt_times[a:b], st.vt_coef[a:b], t, z) * st.zone_flowfactor[k]
                if st.zone_refilling[k] == 0:
                    u = np.where(z > zs, 0.0, u)
                vel[idx] = u[:, None] * n_k[None, :]
        elif vm == 3 and k in st.meshes:
            md, t0 = st.meshes[k]
            vel[idx] = meshdata.mesh_velocity(md, t + t0, p, n_k)
        elif vm == 3:
            gt, gx, gzs, gv, glay = st.grids[k]
            vxz = im.grid_velocity(gt, gx, gzs, gv, t, p[:, 0], z, layout=glay)
            vv = np.zeros((len(idx), 3))  # global axes, not along n
            vv[:, 0] = vxz[:, 0]          # vz of the grid is always reset (spec §1.4; DualSPHysics' reader keeps it)
            vel[idx] = vv
        rm = st.zone_rhopmode[k]
        if rm == 0:
            rhop[idx] = st.rhop0
        elif rm == 1:
            rhop[idx] = im.hydrostatic_rhop(z, zs, st.rhop0, st.gz, st.b, st.gamma)
        if vm == 2 or rm == 2:
            extr_idx.append(idx)
    if extr_idx:
        _extrapolate(st, parts, sc, np.concatenate(extr_idx), grid, domain)
    if st.is2d:
        vel[ball, 1] = 0.0


def _extrapolate(st: InOutState, parts: Particles, sc, idx: np.ndarray, grid, domain) -> None:
    """Ghost-node extrapolation (spec §2.3) for the buffer particles ``idx``: ghost = x + 2|d(x)|·n, fluid
    neighbours only, the zone's determlimit; values kept where no fluid is near."""
    from ..extrapolation import extrapolate

    n = parts.n
    k = parts.izone[idx].astype(np.int64)
    x = parts.pos[idx]
    d = np.sum((x - st.zone_plane[k]) * st.zone_dir[k], axis=1)
    ghost = x + (2.0 * np.abs(d))[:, None] * st.zone_dir[k]
    if grid is None:
        dmin, dmax = domain
        lo = np.minimum(np.asarray(dmin, float), parts.pos[:n].min(axis=0))
        hi = np.maximum(np.asarray(dmax, float), parts.pos[:n].max(axis=0))
        order, g = build_grid(parts.pos[:n], 2.0 * st.h, lo, hi, is2d=st.is2d)
        arrs = [np.ascontiguousarray(getattr(parts, a)[:n][order]) for a in ("pos", "vel", "rhop", "kind", "izone")]
    else:
        g = grid
        arrs = [getattr(parts, a) for a in ("pos", "vel", "rhop", "kind", "izone")]
    do_vel = bool(np.any(st.zone_velmode[k] == 2))
    r, v, _order = extrapolate(ghost, x, *arrs, n, g, sc, st.determlimit, do_vel, False,
                               rhop_init=parts.rhop[idx], vel_init=parts.vel[idx])
    rm = st.zone_rhopmode[k] == 2
    vm = st.zone_velmode[k] == 2
    parts.rhop[idx[rm]] = r[rm]
    parts.vel[idx[vm]] = v[vm]


# ----------------------------------------------------------------------------------------------------------
# reporting and outputs
# ----------------------------------------------------------------------------------------------------------
def inout_report(state: InOutState) -> dict:
    """Per-zone counts and the mass ledger.

    Returns ``{"time", "nstep", "npnew", "npnew_total", "zones": [...], "ledger": {...}}``: ``npnew`` is the number
    of buffer particles created since the previous call (one call per Part gives RunPARTs' NpNew); each zone
    dict holds the cumulative counters (``initial``, ``created``, ``released``, ``converted``, ``removed``,
    ``deleted``, ``newcode``, ``excluded``, ``lost_other``, ``refill_adv``), the same since the previous call
    under ``"part"``, ``buffer_now``, the masses ``mass_in``/``mass_out``/``mass_excluded``/``buffer_mass`` [kg],
    ``mk`` and ``kind`` (inlet/outlet wording for Run.out). The ledger gives ``fluid_mass0``, ``fluid_mass``,
    ``fluid_mass_expected`` and ``closure`` (their difference, 0 to round-off) plus the same for buffers.
    """
    st = state
    m = st.massfluid
    zones = []
    for k in range(st.nzones):
        cum = {name[4:]: int(getattr(st, name)[k]) for name in COUNTERS}
        part = {name[4:]: int(getattr(st, name)[k] - getattr(st, "rep_" + name)[k]) for name in COUNTERS}
        bexp = cum["initial"] + cum["created"] + cum["converted"] - cum["released"] - cum["deleted"] \
            - cum["lost_other"]
        zones.append({
            "zone": k, "mk": int(st.zone_mk[k]), **cum, "part": part,
            "buffer_now": int(st.nbuffer_now[k]), "buffer_mass": float(st.nbuffer_now[k] * m),
            "buffer_expected": int(bexp),
            "mass_in": float(cum["released"] * m), "mass_out": float((cum["converted"] + cum["removed"]) * m),
            "mass_out_converted": float(cum["converted"] * m), "mass_out_removed": float(cum["removed"] * m),
            "mass_excluded": float(cum["excluded"] * m), "mass_deleted": float(cum["deleted"] * m),
        })
    fluid_exp = st.nfluid0 + int(st.cnt_released.sum()) - int(st.cnt_converted.sum()) \
        - int(st.cnt_removed.sum()) - st.lost_fluid_other
    npnew_part = int((st.cnt_created - st.rep_cnt_created).sum())
    for name in COUNTERS:
        setattr(st, "rep_" + name, getattr(st, name).copy())
    return {
        "time": st.time, "nstep": st.nstep, "npnew": npnew_part, "npnew_total": int(st.cnt_created.sum()),
        "zones": zones,
        "ledger": {
            "fluid_mass0": st.nfluid0 * m, "fluid_mass": st.nfluid_now * m, "fluid_mass_expected": fluid_exp * m,
            "closure": (st.nfluid_now - fluid_exp) * m, "mass_in": float(st.cnt_released.sum() * m),
            "mass_out": float((st.cnt_converted.sum() + st.cnt_removed.sum()) * m),
            "mass_excluded": float(st.cnt_excluded.sum() * m), "mass_lost_other": st.lost_fluid_other * m,
            "buffer_mass": float(st.nbuffer_now.sum() * m),
            "buffer_closure": float(sum(z["buffer_now"] - z["buffer_expected"] for z in zones) * m),
        },
    }


def write_config_vtk(state: InOutState, dirout: str) -> list[str]:
    """``CfgInOut_DomainReal.vtk`` (near and far faces of every zone) and ``CfgInOut_DomainBox.vtk`` (the
    BoxLimits), plus ``CfgInOut_Points.vtk`` (layer-0 points with their zone) and, for jetcircle zones,
    ``CfgInOut_ZoneNN.vtk`` (zone circle and opening circle)."""
    st = state
    os.makedirs(dirout, exist_ok=True)
    real, box, zid, bid = [], [], [], []
    for k in range(st.nzones):
        nf, ff = st.zone_near[k], st.zone_far[k]
        if st.is2d:
            real.append(np.array([nf[0], nf[1], ff[1], ff[0]]))
            zid.append(k)
            bmin, bmax = st.zone_boxmin[k].copy(), st.zone_boxmax[k].copy()
            box.append(np.array([[bmin[0], st.data2dposy, bmin[2]], [bmax[0], st.data2dposy, bmin[2]],
                                 [bmax[0], st.data2dposy, bmax[2]], [bmin[0], st.data2dposy, bmax[2]]]))
            bid.append(k)
        else:
            real += [nf, ff] + [np.array([nf[i], nf[(i + 1) % 4], ff[(i + 1) % 4], ff[i]]) for i in range(4)]
            zid += [k] * 6
            faces = vtkout.box_faces(st.zone_boxmin[k], st.zone_boxmax[k])
            box += faces
            bid += [k] * 6
    out = [vtkout.write_polygons(os.path.join(dirout, "CfgInOut_DomainReal.vtk"), real,
                                 {"Zone": np.array(zid, np.int32)}),
           vtkout.write_polygons(os.path.join(dirout, "CfgInOut_DomainBox.vtk"), box,
                                 {"Zone": np.array(bid, np.int32)})]
    zp = np.repeat(np.arange(st.nzones), np.diff(st.pts_ptr)).astype(np.int32)
    out.append(vtkout.write_points(os.path.join(dirout, "CfgInOut_Points.vtk"), st.pts, {"Zone": zp}))
    for k in np.flatnonzero(st.zone_isjet):
        v2, v3 = zg.plane_basis(st.zone_dir[k])
        ang = np.linspace(0, 2 * np.pi, 49)[:-1]
        ring = lambda c, r: c + r * (np.cos(ang)[:, None] * v2 + np.sin(ang)[:, None] * v3)  # noqa: E731
        c1 = st.zone_plane[k]
        c2 = c1 + st.zone_jet[k, 0] * st.zone_dir[k]
        out.append(vtkout.write_polygons(os.path.join(dirout, f"CfgInOut_Zone{k:02d}.vtk"),
                                         [ring(c1, st.zone_radius[k]), ring(c2, st.zone_jet[k, 1])]))
    return out


def inout_save_zsurf_vtk(state: InOutState, dirout: str, ipart: int) -> str | None:
    """``InOut_Zsurf_XXXX.vtk``: the current zsurf of every zone with ``savevtk`` (one point per column, at the
    surface, with field Zsurf); None when no zone asks for it. Call it when a Part is written."""
    st = state
    zones = np.flatnonzero(st.zone_savevtk)
    if len(zones) == 0:
        return None
    pts, zsv, zid = [], [], []
    for k in zones:
        for c in range(st.col_ptr[k], st.col_ptr[k + 1]):
            y = st.data2dposy if st.is2d else st.col_xy[c, 1]
            zs = st.col_zsurf[c]
            pts.append([st.col_xy[c, 0], y, zs if zs < INF_Z else np.nan])
            zsv.append(zs)
            zid.append(k)
    path = os.path.join(dirout, f"InOut_Zsurf_{ipart:04d}.vtk")
    return vtkout.write_points(path, np.array(pts), {"Zsurf": np.array(zsv), "Zone": np.array(zid, np.int32)})


def _read_mesh(k: int, cfg, file):
    """Zone k's ``<meshdata>`` file (its errors named by the zone)."""
    try:
        return meshdata.read_meshdata_csv(cfg.file, cfg.line, cfg.timeloop)
    except CaseError as e:
        raise CaseError(f"inlet/outlet zone {k}: {e.message}", e.file or file, e.line, e.expected) from None


def _velocity_mesh(k: int, cfg, direction, file):
    """(MeshTData, initialtime) of zone k's ``<meshdata>`` velocity, its load-time options applied."""
    md = _read_mesh(k, cfg, file)
    if md.ncomp == 1 and not np.any(np.asarray(direction) != 0.0):
        raise CaseError(f"inlet/outlet zone {k}: a velocity magnitude needs the zone's direction", file, cfg.line,
                        "a zone with a direction")
    meshdata.apply_velocity_options(md, cfg.setpos, cfg.reverse, cfg.setvelmul, cfg.setveladd)
    return md, float(cfg.initialtime)


def _zsurf_from_mesh(k: int, z, pts, st, file):
    """(times, levels) of zone k's ``<imposezsurf mode="1"><meshdata>``: the mesh's level at the zone's centre
    (2-D, or a mesh of one (axis 1, axis 2) column; JSphInOutZsurf's uniform case); in 3-D with several columns
    the level across the zone (``st.zmeshes[k]``, the table then holds the line's mean level)."""
    cfg = z.zsurf.meshdata
    md = _read_mesh(k, cfg, file)
    if md.ncomp != 1:
        raise CaseError(f"inlet/outlet zone {k}: the level's mesh data holds 3 components", cfg.file, None,
                        "a float array (one level per node)")
    md.ptref = md.ptref + np.asarray(cfg.setpos, float)
    if not st.is2d and int(md.npt[0] * md.npt[1]) > 1:
        # JSphInOutZsurf's non-uniform case: a line of points dp apart across the zone's width at its lowest z,
        # each particle taking the level of the nearest point (the zone's columns)
        d = st.zone_dir[k]
        if abs(d[2]) > 1e-4:
            raise CaseError(f"inlet/outlet zone {k}: a level varying across the zone needs a horizontal direction",
                            file, cfg.line, "a zone direction with n_z = 0")
        if md.loop is not None:
            raise CaseError(f"inlet/outlet zone {k}: <timeloop> is not supported for a level varying across the "
                            "zone (DualSPHysics' rule)", file, cfg.line, "no <timeloop>")
        w = np.array([-d[1], d[0]]) / np.hypot(d[0], d[1])
        base = pts[:, :2].mean(axis=0)
        sp = (pts[:, :2] - base) @ w
        nline = int(round((sp.max() - sp.min()) / st.dp)) + 1
        s_line = sp.min() + st.dp * np.arange(nline)
        lxy = base[None, :] + s_line[:, None] * w[None, :]
        p3 = np.c_[lxy, np.full(nline, pts[:, 2].min())]
        vals = meshdata.mesh_rows(md, p3)[:, :, 0]
        st.zmeshes[k] = (md.times - float(cfg.initialtime), lxy, vals)
        return st.zmeshes[k][0], vals.mean(axis=1)
    centre = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
    times, values = meshdata.zsurf_table(md, centre, cfg.initialtime)
    if md.loop is not None:
        raise CaseError(f"inlet/outlet zone {k}: <timeloop> of a level from mesh data is not supported by pysphys",
                        file, cfg.line, "the level's rows written out over the whole run")
    return times, values
