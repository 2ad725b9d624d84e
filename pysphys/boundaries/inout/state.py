"""The inlet/outlet state: every zone parameter and counter as plain numpy arrays and scalars.

Built once by :func:`pysphys.boundaries.inout.inout_setup` from the frozen :class:`~pysphys.case.model.InOutConfig`
and updated by the step functions. Nothing refers back to the XML, so :meth:`InOutState.to_dict` (np.savez-able)
and :meth:`InOutState.from_dict` restore a run exactly (DualSPHysics cannot resume runs with open boundaries;
pysphys can).

Per-zone arrays have first dimension ``nzones``; ragged per-zone data are stored CSR-style: ``X_ptr`` (nz+1,)
gives the range of zone k in ``X_*``.

===================  ===========  ==============================================================================
name                 shape        meaning
===================  ===========  ==============================================================================
zone_dir             (nz, 3)      unit direction n (buffer → fluid); used by the integrator
zone_moveproj        (nz,) bool   buffer particles move by (u·n)n·dt (jetcircle, interpolated) instead of u·dt
zone_plane           (nz, 3)      point x_pl of the inlet plane (centre of the near face) [m]
zone_width           (nz,)        W = layers·dp [m]
zone_mk              (nz,) int32  global mk of the zone's buffer (and of the fluid it releases)
zone_boxmin/boxmax   (nz, 3)      BoxLimit [m]
zone_near/zone_far   (nz, 4, 3)   face corners (2-D: two corners, repeated)
pts, pts_ptr         (npt, 3)     layer-0 reference points P_i [m]
vt_times, vt_coef    (nt,), (nt,3) velocity tables: u(z) = a z² + b z + c, CSR by vt_ptr
zt_times, zt_values  (nt,)        zsurf tables (mode 1), CSR by zt_ptr
col_xy, col_zsurf    (nc,2),(nc,) zsurf columns (one per zone unless calculated in 3-D), CSR by col_ptr
lev_z                (nl,)        gauge levels of calculated zsurf, CSR by lev_ptr
gridK_times          (nt,)        mode-3 velocity grid of zone K (``grids``): record times [s]
gridK_xs, gridK_zs   (nx,),(nz,)  its node coordinates, gridposzero included [m]
gridK_vel            (nt,nx,nz,2) (vx, vz) [m/s] at node (cx, cz)
gridK_layout         () int64     0 pysphys layout (clamped edges), 1 DualSPHysics layout (its edge rule)
meshK_*              mode-3 velocity of zone K from mesh data (``meshes``, ``meshdata.to_arrays``) + meshK_t0
zmeshK_times/xy/vals (nt,),(nl,2),(nt,nl)  a 3-D level of zone K from mesh data across the zone (``zmeshes``)
cnt_*                (nz,) int64  cumulative particle counters (see :func:`inout_report`)
===================  ===========  ==============================================================================
"""

from __future__ import annotations

import numpy as np

#: scalar attributes and their Python types (everything else is an ndarray)
SCALARS: dict[str, type] = {
    "nzones": int, "is2d": bool, "dp": float, "h": float, "rhop0": float, "gamma": float, "b": float,
    "gz": float, "massfluid": float, "data2dposy": float, "determlimit": float, "refillingrate": int,
    "useboxlimit": bool, "usefree": bool, "memresize_size0": float, "memresize_size": float, "nfull": int,
    "next_idp": int, "dirout": str, "time": float, "nstep": int, "nfluid0": int, "nfluid_now": int,
    "lost_fluid_other": int, "xmlfile": str,
}

#: per-zone counters (cumulative, int64)
COUNTERS = ("cnt_created", "cnt_released", "cnt_converted", "cnt_removed", "cnt_deleted", "cnt_newcode",
            "cnt_excluded", "cnt_initial", "cnt_lost_other", "cnt_refill_adv")


class InOutState:
    """Open-boundary state (module docstring). Create with ``inout_setup``; resume with :meth:`from_dict`."""

    def __init__(self):
        #: zone -> (times, xs, zs, vel, layout) of a mode-3 velocity grid (``impose.VelGrid``)
        self.grids: dict[int, tuple] = {}
        #: zone -> (MeshTData, initialtime) of a mode-3 velocity from mesh data (``meshdata``, MESH-IN)
        self.meshes: dict[int, tuple] = {}
        #: zone -> (times (nt,), line xy (nl, 2), levels (nt, nl)) of a 3-D level from mesh data across the zone
        self.zmeshes: dict[int, tuple] = {}

    # -- serialisation ---------------------------------------------------------------------------------
    def to_dict(self) -> dict[str, np.ndarray]:
        """Plain arrays (0-d for scalars), np.savez-able; keys are the attribute names (+ ``gridK_*``)."""
        out: dict[str, np.ndarray] = {}
        for name, value in self.__dict__.items():
            if name in ("grids", "meshes", "zmeshes"):
                continue
            if name in SCALARS:
                out[name] = np.asarray(value)
            elif isinstance(value, np.ndarray):
                out[name] = value.copy()
        out["grid_zones"] = np.array(sorted(self.grids), dtype=np.int64)
        for k, (t, xs, zs, v, layout) in self.grids.items():
            out[f"grid{k}_times"] = t.copy()
            out[f"grid{k}_xs"] = xs.copy()
            out[f"grid{k}_zs"] = zs.copy()
            out[f"grid{k}_vel"] = v.copy()
            out[f"grid{k}_layout"] = np.asarray(int(layout), dtype=np.int64)
        from .meshdata import to_arrays
        out["mesh_zones"] = np.array(sorted(self.meshes), dtype=np.int64)
        for k, (md, t0) in self.meshes.items():
            out.update(to_arrays(md, f"mesh{k}"))
            out[f"mesh{k}_t0"] = np.asarray(float(t0))
        out["zmesh_zones"] = np.array(sorted(self.zmeshes), dtype=np.int64)
        for k, (t, xy, v) in self.zmeshes.items():
            out[f"zmesh{k}_times"], out[f"zmesh{k}_xy"], out[f"zmesh{k}_vals"] = t.copy(), xy.copy(), v.copy()
        return out

    @classmethod
    def from_dict(cls, d) -> "InOutState":
        """Inverse of :meth:`to_dict` (accepts the mapping returned by ``np.load`` too)."""
        st = cls()
        keys = list(d.keys())
        for name in keys:
            if name.startswith("grid") and (name == "grid_zones" or "_" in name and name[4:].split("_")[0].isdigit()):
                continue
            if name.startswith("mesh") and (name == "mesh_zones" or "_" in name and name[4:].split("_")[0].isdigit()):
                continue
            if name.startswith("zmesh") and (name == "zmesh_zones" or "_" in name and name[5:].split("_")[0].isdigit()):
                continue
            v = np.asarray(d[name])
            if name in SCALARS:
                typ = SCALARS[name]
                setattr(st, name, typ(v.item()) if typ is not str else str(v.item()))
            else:
                setattr(st, name, v.copy())
        if "grid_zones" in keys:
            for k in np.asarray(d["grid_zones"]).tolist():
                arrays = tuple(np.asarray(d[f"grid{k}_{s}"]).copy() for s in ("times", "xs", "zs", "vel"))
                # states saved before the layout flag hold pysphys-layout grids (0)
                layout = int(np.asarray(d[f"grid{k}_layout"]).item()) if f"grid{k}_layout" in keys else 0
                st.grids[int(k)] = (*arrays, layout)
        if "mesh_zones" in keys:
            from .meshdata import from_arrays
            for k in np.asarray(d["mesh_zones"]).tolist():
                st.meshes[int(k)] = (from_arrays(d, f"mesh{k}"), float(np.asarray(d[f"mesh{k}_t0"]).item()))
        if "zmesh_zones" in keys:
            for k in np.asarray(d["zmesh_zones"]).tolist():
                st.zmeshes[int(k)] = tuple(np.asarray(d[f"zmesh{k}_{s}"], float).copy() for s in ("times", "xy", "vals"))
        return st

    # -- helpers -------------------------------------------------------------------------------------------
    def zone_points(self, k: int) -> np.ndarray:
        return self.pts[self.pts_ptr[k]:self.pts_ptr[k + 1]]

    def __repr__(self) -> str:
        return f"InOutState(nzones={getattr(self, 'nzones', 0)}, next_idp={getattr(self, 'next_idp', 0)})"
