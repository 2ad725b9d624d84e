"""Floating rigid bodies (DualSPHysics ``<floatings>``, ``RigidAlgorithm=1``; Domínguez et al. 2022 §2.6).

A floating body is a block of boundary particles (kind 2) that moves as one rigid body under the force the fluid
exerts on it and gravity. Each step (DualSPHysics ``RunFloating``):

1. every floating particle k gets its acceleration a_k from its fluid neighbours (inlet/outlet buffers included)
   with the solver's fluid–boundary pair terms (``physics.bodyforce.boundary_ace``: pressure, tensile, viscous,
   SPS), so that m·a_k is exactly the reaction of what the fluid feels from k (m = massbound, the mass the
   fused pass gives a boundary neighbour), plus the contact terms of walls and other bodies (below);
2. the body sums force and torque about its centre (``FtCalcForcesSum``):
   F = Σ_k m a_k,  T = Σ_k d_k × m a_k,  d_k = x_k − c;
3. linear and angular accelerations (``FtCalcForces``): A = F/M + g,  α = I⁻¹ T with the inertia tensor
   rotated to the current orientation, I = R I₀ Rᵀ (no gyroscopic term ω × Iω, as DualSPHysics);
   ``translationDOF``/``rotationDOF`` zero the blocked components; in 2-D only x, z and the rotation about y
   remain (``FtCalcForcesRes``);
4. the body moves (centre c, velocity V, angular velocity Ω, orientation R) and every particle is placed
   rigidly: x_k = c + R d⁰_k, v_k = V + Ω × (R d⁰_k), where d⁰_k is its offset at t = 0 (mDBC normals rotate
   with R as well).

Time integration. Symplectic (the solver's predictor–corrector): the predictor takes the body to t + dt/2 with
the forces at t, the corrector from the state at t with the forces at t + dt/2:
V¹ = V⁰ + dt A½, c¹ = c⁰ + dt (V⁰ + V¹)/2, Ω¹ = Ω⁰ + dt α½, R¹ = rot(dt (Ω⁰ + Ω¹)/2) R⁰ — the fluid's own
update. DualSPHysics moves the centre with the old velocity (c¹ = c⁰ + dt V⁰, first order); pysphys takes the
trapezoid so that a body in free fall follows c = c⁰ + V⁰t + gt²/2 exactly. Verlet: as DualSPHysics,
c¹ = c⁰ + dt V⁰, V¹ = V⁰ + dt A, Ω¹ = Ω⁰ + dt α, R¹ = rot(dt Ω¹) R⁰. ``rot(θ)`` is the exact rotation by |θ|
about θ/|θ| (Rodrigues), so particle distances stay rigid to rounding. Before ``FtPause`` the bodies are frozen:
they do not move and their particles have zero velocity; their state (the initial V, Ω) is kept, so that
``linearvelini``/``angularvelini`` start when the pause ends.

Contact with fixed and moving walls and between bodies is DBC, as DualSPHysics' floating–bound and
floating–floating pairs without DEM or Chrono: the fused pass lets floating and wall particles (or the particles
of two bodies, told apart by mk) raise each other's density (continuity), and the walls' and the other bodies'
pressure and viscosity act on the body (``boundary_ace`` with them as neighbours, reported as WallForce).

Deviations from DualSPHysics (said in doc/STATUS.md): the SPH sums use massbound for a floating neighbour, not
the body's masspart (the force on the body is the exact reaction either way; the body accelerates with its own
mass M = massbody); with mDBC the density of a floating particle with a normal comes from its ghost node, so
wall contact then relies on the fluid between them; with translation or rotation DOF blocked, α solves the free block of the inertia matrix (DualSPHysics
inverts the whole matrix and zeroes the blocked components afterwards); Chrono is refused with a clear error.
With periodic boundaries a centre that leaves through a periodic side is brought back with the particles' shift.

Imposed motion and external forces (DualSPHysics' ``FtApplyImposedVel`` and ``FtSumExternalForces``): a
``<floating>`` may carry ``<linearvel>``/``<angularvel>`` tables (``<vel time x y z>``, or ``file=`` with rows
time;x;y;z) whose components, where not ``none``, replace the body's new velocity [m/s] / angular velocity
[rad/s] after each update (the value at the step's start time; before the pause ends nothing moves), and
``<linearforce>``/``<angularforce>`` tables (``<force time x y z>``) added to the fluid's force [N] and torque
[N m] about the centre. Between rows: linear, except that a ``none`` row keeps its interval free and a row
before a ``none`` holds its value (JLinearValue's special values); outside the table the first/last row.

Layout: :class:`FloatingBody` (frozen, parsed from the processed Case.xml); :class:`FtState` (the bodies'
mutable arrays, owned by the simulation like ``Particles``); numba ``ft_sums`` (serial reduction over the
floating particles) and ``ft_place`` (parallel gather: each iteration writes its own particle), each with a
numpy reference; the few-body algebra in numpy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from ..case.checks import UNSUPPORTED_FLOATING_OPTIONS as UNSUPPORTED_OPTIONS
from ..errors import CaseError

KIND_FLOATING = 2



@dataclass(frozen=True)
class FloatingBody:
    """One floating block: ids ``begin .. begin+count-1``, mass [kg] (2-D: kg/m), centre [m], inertia [kg m²]
    (3 × 3, row-major tuple), initial velocities, degrees of freedom (1 free, 0 blocked)."""

    mkbound: int
    mk: int
    begin: int
    count: int
    massbody: float
    masspart: float
    center: tuple[float, float, float]
    inertia: tuple[float, ...]
    linearvelini: tuple[float, float, float] = (0.0, 0.0, 0.0)
    angularvelini: tuple[float, float, float] = (0.0, 0.0, 0.0)
    translationdof: tuple[float, float, float] = (1.0, 1.0, 1.0)
    rotationdof: tuple[float, float, float] = (1.0, 1.0, 1.0)
    #: imposed velocities and external forces: (times, ((x, y, z), ...)) with NaN for ``none``, or None
    linearvel: tuple | None = None
    angularvel: tuple | None = None
    linearforce: tuple | None = None
    angularforce: tuple | None = None


_FT_TABLES = {"linearvel": ("vel", True), "angularvel": ("vel", True), "linearforce": ("force", False),
              "angularforce": ("force", False)}


def _ft_table(node, tag: str, case_dir: str | None):
    """``<linearvel|angularvel><vel time x y z/>`` or ``<linearforce|angularforce><force .../>`` of a
    ``<floating>`` (or the table in ``file=``, rows time;x;y;z, at least two as JLinearValue::LoadFile): (times,
    rows) with NaN for ``none`` — velocities only, where a missing component is ``none`` too (JLinearValue's
    special values); a force's missing component is 0 —, finite numbers, times not decreasing."""
    import os
    sub, special = _FT_TABLES[tag]
    rows = []
    ref = node.get("file")
    if ref:
        from ..case.loader import read_table
        path = ref if os.path.isabs(ref) or case_dir is None else os.path.join(case_dir, ref)
        rows = [(r[0], tuple(r[1:4])) for r in read_table(path, 4, node, none_ok=special)]
    else:
        for c in node.children:
            if c.tag != sub:
                raise c.error(f"<{c.tag}> is not allowed in <{tag}>", f"<{sub} time= x= y= z=> rows")
            vals = []
            for a in "xyz":
                v = (c.get(a) or "").strip()
                if special and (not v or v.lower() == "none"):
                    vals.append(math.nan)            # free (a missing component too, as DualSPHysics)
                else:
                    vals.append(c.float(a) if v else 0.0)
            rows.append((c.float("time"), tuple(vals)))
    if not rows:
        raise node.error(f"<{tag}> has no rows", f"<{sub} time= x= y= z=> rows or file=")
    for k in range(1, len(rows)):
        if rows[k][0] < rows[k - 1][0]:
            raise node.error(f"<{tag}>: time {rows[k][0]:g} is before the previous row's {rows[k - 1][0]:g}",
                             "rows in increasing time")
    return tuple(r[0] for r in rows), tuple(r[1] for r in rows)


def ft_table_value(t: float, table) -> np.ndarray:
    """The (3,) value of a ``_ft_table`` at time t, NaN where free: the first/last row outside the table;
    inside, the interval (t_{k−1}, t_k] with t_k the first row time ≥ t: NaN if its first row is NaN, that row's
    value if only the second one is, else linear (JLinearValue::GetValue3d with special values)."""
    times, rows = table
    vals = np.asarray(rows, float)
    if t <= times[0]:
        return vals[0].copy()
    if t >= times[-1]:
        return vals[-1].copy()
    k = int(np.searchsorted(np.asarray(times), t, side="left"))
    t0, t1 = times[k - 1], times[k]
    v0, v1 = vals[k - 1], vals[k]
    if t >= t1:
        return v1.copy()
    f = (t - t0) / (t1 - t0)
    out = v0 + f * (v1 - v0)
    out = np.where(np.isnan(v1), v0, out)
    return np.where(np.isnan(v0), np.nan, out)


def inertia_of(pos: np.ndarray, masspart: float, center) -> np.ndarray:
    """I = Σ m (|d|² 1 − d dᵀ) of point masses ``masspart`` at ``pos`` (k, 3) about ``center`` (GenCase's)."""
    d = np.asarray(pos, float) - np.asarray(center, float)
    return masspart * (np.eye(3) * np.einsum("ij,ij->", d, d) - d.T @ d)


def _inertia_node(node, file) -> np.ndarray | None:
    """``<inertia x y z/>`` (diagonal) or ``<inertia>``/``<inertiafull>`` with three ``<values v11..>`` rows."""
    if node is None:
        return None
    rows = node.all("values")
    if rows:
        if len(rows) != 3:
            raise node.error(f"<{node.tag}> has {len(rows)} <values> rows", "three rows v11 v12 v13 .. v31 v32 v33")
        m = np.zeros((3, 3))
        for i, r in enumerate(rows):
            for j in range(3):
                m[i, j] = r.float(f"v{i + 1}{j + 1}", 0.0)
        return m
    return np.diag(node.vec())


def _casedef_floating(floatings, mkbound: int):
    """The ``<casedef><floatings><floating>`` whose mkbound list holds ``mkbound`` (or None)."""
    if floatings is None:
        return None
    from ..geometry.normals import parse_mklist
    for f in floatings.all("floating"):
        if mkbound in parse_mklist(f.get("mkbound", ""), f):
            return f
    return None


def floatings_from_case(particles, floatings=None, *, pos=None, idp=None, massbound=None,
                        file: str | None = None, case_dir: str | None = None) -> tuple[FloatingBody, ...]:
    """The floating bodies of a processed case.

    particles : the ``<execution><particles>`` blocks (:class:`~pysphys.case.model.ParticleBlocks`); a floating
        block of a Case.xml carries ``massbody``, ``masspart``, ``center`` and ``inertia`` (written by gencase).
    floatings : ``<casedef><floatings>`` (initial velocities, DOF; unsupported options are rejected here).
    pos, idp, massbound : the particles, for blocks without those values (cases built from arrays): mass
        count·massbound, centre the mean position, inertia of the particles.
    """
    out = []
    for blk in particles.blocks:
        if blk.kind != "floating":
            continue
        f = blk.floating
        src = _casedef_floating(floatings, blk.mkrel)
        for node in (f, src):
            if node is None:
                continue
            for tag, what in UNSUPPORTED_OPTIONS.items():
                c = node.child(tag)
                if c is not None:
                    raise c.error(f"{what} of floating mkbound {blk.mkrel} are not supported by pysphys",
                                  "a free floating body (massbody, center, inertia, *velini, *DOF)")
        sel_pos = None
        if pos is not None and idp is not None:
            ids = np.asarray(idp)
            sel_pos = np.asarray(pos)[(ids >= blk.begin) & (ids < blk.begin + blk.count)]
        massbody = f.child("massbody").value() if f is not None and f.child("massbody") is not None else None
        if massbody is None:
            if massbound is None:
                raise CaseError(f"floating block mkbound {blk.mkrel} has no <massbody>", file, None,
                                "the Case.xml written by pysphys gencase")
            massbody = blk.count * float(massbound)
        masspart = (f.child("masspart").value() if f is not None and f.child("masspart") is not None
                    else massbody / max(blk.count, 1))
        if f is not None and f.child("center") is not None:
            center = np.array(f.child("center").vec(), float)
        elif sel_pos is not None and len(sel_pos):
            center = sel_pos.mean(axis=0)
        else:
            raise CaseError(f"floating block mkbound {blk.mkrel} has no <center>", file, None,
                            "the Case.xml written by pysphys gencase")
        inertia = _inertia_node(f.child("inertia") if f is not None else None, file)
        if inertia is None and f is not None:
            inertia = _inertia_node(f.child("inertiafull"), file)
        if inertia is None:
            if sel_pos is None:
                raise CaseError(f"floating block mkbound {blk.mkrel} has no <inertia>", file, None,
                                "the Case.xml written by pysphys gencase")
            inertia = inertia_of(sel_pos, masspart, center)
        if massbody <= 0:
            msg = f"floating mkbound {blk.mkrel}: massbody {massbody:g} kg"
            if f is not None:
                raise f.error(msg, "a positive mass")
            raise CaseError(msg, file, None, "a positive mass")
        kw = {}
        for node in (src, f):            # the casedef's <floating>, then the block of Case.xml (DualSPHysics')
            if node is None:
                continue
            for tag, key in (("velini", "linearvelini"), ("omegaini", "angularvelini"),   # older Case.xml names
                             ("linearvelini", "linearvelini"), ("angularvelini", "angularvelini"),
                             ("translationDOF", "translationdof"), ("rotationDOF", "rotationdof")):
                c = node.child(tag)
                if c is not None:
                    dflt = (1.0, 1.0, 1.0) if key.endswith("dof") else (0.0, 0.0, 0.0)
                    kw[key] = tuple(float(v) for v in c.vec(dflt))
            for tag in _FT_TABLES:      # imposed velocities, external forces (the Case.xml block's win)
                c = node.child(tag)
                if c is not None:
                    kw[tag] = _ft_table(c, tag, case_dir)
        for key in ("translationdof", "rotationdof"):
            if key in kw:
                kw[key] = tuple(0.0 if v == 0 else 1.0 for v in kw[key])
        out.append(FloatingBody(mkbound=blk.mkrel, mk=blk.mk, begin=blk.begin, count=blk.count,
                                massbody=float(massbody), masspart=float(masspart),
                                center=tuple(float(v) for v in center),
                                inertia=tuple(float(v) for v in np.asarray(inertia).ravel()), **kw))
    return tuple(out)


# ---------------------------------------------------------------------------------------------------------
# the bodies' state
# ---------------------------------------------------------------------------------------------------------
class FtState:
    """Arrays of ``nb`` bodies: centre, fvel, fomega (nb, 3), rot (nb, 3, 3); constants mass (nb,),
    inertia0 (nb, 3, 3), tdof, rdof (nb, 3); per floating id (idp − idp0): body (int32), dist0 (offset at t = 0,
    (nf, 3)), nor0 (mDBC normal at t = 0). ``face``/``ftorque`` are the last fluid force [N] and torque [N m]
    about the centre (2-D: per metre)."""

    def __init__(self, bodies, idp0: int, nid: int):
        nb = len(bodies)
        self.bodies = tuple(bodies)
        self.idp0 = int(idp0)
        self.mass = np.array([b.massbody for b in bodies], float)
        self.inertia0 = np.array([np.reshape(b.inertia, (3, 3)) for b in bodies], float).reshape(nb, 3, 3)
        self.tdof = np.array([b.translationdof for b in bodies], float).reshape(nb, 3)
        self.rdof = np.array([b.rotationdof for b in bodies], float).reshape(nb, 3)
        self.center = np.array([b.center for b in bodies], float).reshape(nb, 3)
        self.fvel = np.array([b.linearvelini for b in bodies], float).reshape(nb, 3)
        self.fomega = np.array([b.angularvelini for b in bodies], float).reshape(nb, 3)
        self.rot = np.tile(np.eye(3), (nb, 1, 1))
        self.body = np.full(nid, -1, np.int32)
        self.dist0 = np.zeros((nid, 3))
        self.nor0 = np.zeros((nid, 3))
        self.face = np.zeros((nb, 3))
        self.ftorque = np.zeros((nb, 3))
        self.fwall = np.zeros((nb, 3))
        self.twall = np.zeros((nb, 3))
        self.pre = None

    @property
    def nbody(self) -> int:
        return len(self.mass)

    def to_dict(self) -> dict:
        return {"idp0": np.array(self.idp0), "center": self.center, "fvel": self.fvel, "fomega": self.fomega,
                "rot": self.rot, "body": self.body, "dist0": self.dist0, "nor0": self.nor0, "face": self.face,
                "ftorque": self.ftorque, "fwall": self.fwall,
                "twall": self.twall}

    def restore(self, d: dict) -> None:
        for k in self.to_dict():
            if k != "idp0":              # fixed by the case, not by the state
                getattr(self, k)[...] = d[k]


def ft_setup(bodies, pos, idp, kind, n, boundnor=None, is2d: bool = False) -> FtState:
    """The state at t = 0 of ``bodies`` from the particles: offsets d⁰ = x − c of every floating particle."""
    ids = np.asarray(idp[:n], np.int64)
    fl = np.asarray(kind[:n]) == KIND_FLOATING
    idp0 = min(b.begin for b in bodies)
    idp1 = max(b.begin + b.count for b in bodies)
    st = FtState(bodies, idp0, idp1 - idp0)
    for ib, b in enumerate(bodies):
        st.body[b.begin - idp0:b.begin + b.count - idp0] = ib
    rows = np.flatnonzero(fl)
    k = ids[rows] - idp0
    if np.any(k < 0) or np.any(k >= idp1 - idp0) or np.any(st.body[k] < 0):
        raise CaseError("floating particles outside the floating blocks' id ranges", None, None,
                        "ids begin..begin+count-1 of each floating block")
    st.dist0[k] = np.asarray(pos)[rows] - st.center[st.body[k]]
    if boundnor is not None:
        st.nor0[k] = np.asarray(boundnor)[rows]
    if is2d:
        st.tdof[:, 1] = 0.0
        st.rdof[:, 0] = 0.0
        st.rdof[:, 2] = 0.0
    st.fvel *= st.tdof           # blocked components of the initial velocities too (FtApplyConstraints)
    st.fomega *= st.rdof
    return st


# ---------------------------------------------------------------------------------------------------------
# numba kernels and their numpy references
# ---------------------------------------------------------------------------------------------------------
@njit(cache=True)
def ft_sums(fidx, idp, acc, body, idp0, dist0, rot, massp, nbody):
    """Force F (nb, 3) = Σ m a_k and torque T (nb, 3) = Σ (R d⁰_k) × m a_k over the floating particles
    ``fidx`` (their accelerations ``acc`` (nf, 3), row k for particle fidx[k]); serial reduction."""
    f = np.zeros((nbody, 3))
    t = np.zeros((nbody, 3))
    for k in range(fidx.shape[0]):
        i = fidx[k]
        j = idp[i] - idp0
        b = body[j]
        fx = massp * acc[k, 0]
        fy = massp * acc[k, 1]
        fz = massp * acc[k, 2]
        dx = rot[b, 0, 0] * dist0[j, 0] + rot[b, 0, 1] * dist0[j, 1] + rot[b, 0, 2] * dist0[j, 2]
        dy = rot[b, 1, 0] * dist0[j, 0] + rot[b, 1, 1] * dist0[j, 1] + rot[b, 1, 2] * dist0[j, 2]
        dz = rot[b, 2, 0] * dist0[j, 0] + rot[b, 2, 1] * dist0[j, 1] + rot[b, 2, 2] * dist0[j, 2]
        f[b, 0] += fx
        f[b, 1] += fy
        f[b, 2] += fz
        t[b, 0] += dy * fz - dz * fy
        t[b, 1] += dz * fx - dx * fz
        t[b, 2] += dx * fy - dy * fx
    return f, t


def ft_sums_np(fidx, idp, acc, body, idp0, dist0, rot, massp, nbody):
    j = np.asarray(idp)[fidx] - idp0
    b = body[j]
    d = np.einsum("kab,kb->ka", rot[b], dist0[j])
    fk = massp * np.asarray(acc)
    f = np.zeros((nbody, 3))
    t = np.zeros((nbody, 3))
    np.add.at(f, b, fk)
    np.add.at(t, b, np.cross(d, fk))
    return f, t


@njit(cache=True, parallel=True)
def ft_place(n, kind, idp, pos, vel, boundnor, body, idp0, dist0, nor0, center, rot, fvel, fomega, setnor):
    """x_k = c + R d⁰_k, v_k = V + Ω × (R d⁰_k) (and boundnor_k = R n⁰_k when ``setnor``) for every floating
    particle among the first n; iteration i writes particle i only."""
    for i in prange(n):
        if kind[i] != 2:
            continue
        j = idp[i] - idp0
        b = body[j]
        dx = rot[b, 0, 0] * dist0[j, 0] + rot[b, 0, 1] * dist0[j, 1] + rot[b, 0, 2] * dist0[j, 2]
        dy = rot[b, 1, 0] * dist0[j, 0] + rot[b, 1, 1] * dist0[j, 1] + rot[b, 1, 2] * dist0[j, 2]
        dz = rot[b, 2, 0] * dist0[j, 0] + rot[b, 2, 1] * dist0[j, 1] + rot[b, 2, 2] * dist0[j, 2]
        pos[i, 0] = center[b, 0] + dx
        pos[i, 1] = center[b, 1] + dy
        pos[i, 2] = center[b, 2] + dz
        vel[i, 0] = fvel[b, 0] + fomega[b, 1] * dz - fomega[b, 2] * dy
        vel[i, 1] = fvel[b, 1] + fomega[b, 2] * dx - fomega[b, 0] * dz
        vel[i, 2] = fvel[b, 2] + fomega[b, 0] * dy - fomega[b, 1] * dx
        if setnor:
            for c in range(3):
                boundnor[i, c] = rot[b, c, 0] * nor0[j, 0] + rot[b, c, 1] * nor0[j, 1] + rot[b, c, 2] * nor0[j, 2]


def ft_place_np(kind, idp, pos, vel, body, idp0, dist0, center, rot, fvel, fomega):
    pos = np.array(pos, float)
    vel = np.array(vel, float)
    rows = np.flatnonzero(np.asarray(kind) == 2)
    j = np.asarray(idp)[rows] - idp0
    b = body[j]
    d = np.einsum("kab,kb->ka", rot[b], dist0[j])
    pos[rows] = center[b] + d
    vel[rows] = fvel[b] + np.cross(fomega[b], d)
    return pos, vel


# ---------------------------------------------------------------------------------------------------------
# the few-body algebra
# ---------------------------------------------------------------------------------------------------------
def rotation_matrix(theta) -> np.ndarray:
    """The rotation by |θ| [rad] about θ/|θ| (Rodrigues); identity for θ = 0."""
    theta = np.asarray(theta, float)
    a = float(np.linalg.norm(theta))
    if a < 1e-300:
        return np.eye(3)
    k = theta / a
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(a) * kx + (1.0 - math.cos(a)) * (kx @ kx)


def ft_accelerations(st: FtState, force, torque, gravity, rot=None):
    """A = F/M + g and α = (R I₀ Rᵀ)⁻¹ T (nb, 3) each, with the DOF applied (DualSPHysics ``FtCalcForces``,
    ``FtApplyConstraints``)."""
    rot = st.rot if rot is None else rot
    g = np.asarray(gravity, float)
    acc = force / st.mass[:, None] + g[None, :]
    alpha = np.zeros_like(acc)
    for b in range(st.nbody):
        inert = rot[b] @ st.inertia0[b] @ rot[b].T
        free = st.rdof[b] != 0
        if not free.any():
            continue
        sub = inert[np.ix_(free, free)]
        try:
            alpha[b, free] = np.linalg.solve(sub, torque[b, free])
        except np.linalg.LinAlgError:        # e.g. a body of particles on one line: no inertia about it
            alpha[b, free] = np.linalg.pinv(sub) @ torque[b, free]
    return acc * st.tdof, alpha * st.rdof


def _tables_at(st: FtState, t: float, names: tuple[str, str], fill: float):
    """The bodies' two tables ``names`` at time t, (nb, 3) each (``fill`` where a body has none); None when no
    body has either."""
    if not any(getattr(b, nm) for b in st.bodies for nm in names):
        return None
    out = np.full((2, st.nbody, 3), fill)
    for ib, b in enumerate(st.bodies):
        for k, nm in enumerate(names):
            table = getattr(b, nm)
            if table:
                out[k, ib] = ft_table_value(t, table)
    return out[0], out[1]


def ft_imposed(st: FtState, t: float):
    """(velocity, angular velocity) (nb, 3) each imposed at time t, NaN where free; None when no body has an
    imposed table."""
    return _tables_at(st, t, ("linearvel", "angularvel"), np.nan)


def ft_external(st: FtState, t: float):
    """(force [N], torque [N m]) (nb, 3) of the bodies' ``linearforce``/``angularforce`` at time t; None when
    no body has one."""
    return _tables_at(st, t, ("linearforce", "angularforce"), 0.0)


def _impose(v, imposed):
    """``v`` (nb, 3) with the imposed components (NaN = free) of ``imposed`` (nb, 3) or None."""
    if imposed is None:
        return v
    return np.where(np.isnan(imposed), v, imposed)


def ft_predictor(st: FtState, acc, alpha, dt: float, hold: bool, imposed=None) -> None:
    """Symplectic predictor: the state at t is kept in ``st.pre``; the bodies go to t + dt/2. ``imposed``:
    (velocity, angular velocity) (nb, 3) each, NaN where free, replacing the new values (FtApplyImposedVel)."""
    st.pre = (st.center.copy(), st.fvel.copy(), st.fomega.copy(), st.rot.copy())
    if hold:
        return
    h = 0.5 * dt
    c0, v0, w0, r0 = st.pre
    st.center[...] = c0 + h * v0
    st.fvel[...] = _impose(v0 + h * acc, None if imposed is None else imposed[0]) * st.tdof
    st.fomega[...] = _impose(w0 + h * alpha, None if imposed is None else imposed[1]) * st.rdof
    for b in range(st.nbody):
        st.rot[b] = rotation_matrix(h * w0[b]) @ r0[b]


def ft_corrector(st: FtState, acc, alpha, dt: float, hold: bool, imposed=None) -> None:
    """Symplectic corrector from ``st.pre`` (the state at t) with the accelerations at t + dt/2 (``imposed`` as
    in :func:`ft_predictor`; the centre and the rotation move with the imposed values)."""
    c0, v0, w0, r0 = st.pre
    st.pre = None
    if hold:
        return
    v1 = _impose(v0 + dt * acc, None if imposed is None else imposed[0]) * st.tdof   # the DOF win (FtApplyConstraints)
    w1 = _impose(w0 + dt * alpha, None if imposed is None else imposed[1]) * st.rdof
    st.center[...] = c0 + 0.5 * dt * (v0 + v1)
    st.fvel[...] = v1
    st.fomega[...] = w1
    for b in range(st.nbody):
        st.rot[b] = rotation_matrix(0.5 * dt * (w0[b] + w1[b])) @ r0[b]


def ft_verlet(st: FtState, acc, alpha, dt: float, hold: bool, imposed=None) -> None:
    """Verlet step as DualSPHysics' ``FtCalcForcesRes``: c += dt V, V += dt A, Ω += dt α, R = rot(dt Ω) R
    (``imposed`` as in :func:`ft_predictor`)."""
    if hold:
        return
    st.center += dt * st.fvel
    st.fvel[...] = _impose(st.fvel + dt * acc, None if imposed is None else imposed[0]) * st.tdof
    st.fomega[...] = _impose(st.fomega + dt * alpha, None if imposed is None else imposed[1]) * st.rdof
    for b in range(st.nbody):
        st.rot[b] = rotation_matrix(dt * st.fomega[b]) @ st.rot[b]


def ft_wrap_centres(st: FtState, posmin, posmax, periodic, period) -> None:
    """Bring the bodies' centres (and the predictor's saved ones) back into the domain on periodic axes, with
    the same shift vectors as the particles (``integrators.wrap_and_check``); the particles, placed from the
    centre, then straddle the boundary and are wrapped one by one."""
    for arr in (st.center,) + ((st.pre[0],) if st.pre is not None else ()):
        for b in range(st.nbody):
            for k in range(3):
                if not periodic[k]:
                    continue
                if arr[b, k] >= posmax[k]:
                    arr[b] -= period[k]
                elif arr[b, k] < posmin[k]:
                    arr[b] += period[k]


def ft_rows(st: FtState, t: float) -> list[dict]:
    """One FloatingMotion.csv row per body at time t."""
    rows = []
    for b, body in enumerate(st.bodies):
        r = {"Time [s]": t, "Mk": body.mk, "MkBound": body.mkbound}
        for name, arr in (("Center", st.center), ("Vel", st.fvel), ("Omega", st.fomega), ("FluidForce", st.face),
                          ("FluidTorque", st.ftorque), ("WallForce", st.fwall), ("WallTorque", st.twall)):
            unit = {"Center": "m", "Vel": "m/s", "Omega": "rad/s", "FluidForce": "N", "FluidTorque": "N*m",
                    "WallForce": "N", "WallTorque": "N*m"}[name]
            for c, ax in enumerate("xyz"):
                r[f"{name}{ax} [{unit}]"] = float(arr[b, c])
        rows.append(r)
    return rows


FT_COLUMNS = ["Time [s]", "Mk", "MkBound"] + [f"{n}{ax} [{u}]" for n, u in
                                              (("Center", "m"), ("Vel", "m/s"), ("Omega", "rad/s"),
                                               ("FluidForce", "N"), ("FluidTorque", "N*m"), ("WallForce", "N"),
                                               ("WallTorque", "N*m"))
                                              for ax in "xyz"]
