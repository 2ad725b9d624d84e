"""MESH-IN: inlet velocity and level from mesh data (``<imposevelocity mode="3"><meshdata>``,
``<imposezsurf mode="1"><meshdata>``; DualSPHysics' JMeshTDatas / JMeshTDatasDsVel / JSphInOutZsurf).

A mesh-data file holds one array (a velocity magnitude, three velocity components, or a level) on a structured
mesh of nodes P(c1, c2, c3) = PtRef + c1·Vec1 + c2·Vec2 + c3·Vec3 (Vec_k the spacing vectors; c1 fastest in the
file), one row per time. pysphys reads DualSPHysics' CSV layout (format ``JMeshTDatas-200817``, the layout its
mesh gauges write): line 0 column names starting with ``Format``; line 1 the format, DataName, DataUnits,
DataType (``float`` or ``float3``), Data12, Npt1..3, PtRef, Vec1..3, DirDat; line 2 column labels (not read);
then ``time;values...`` rows (``;``, ``,`` or whitespace). With Data12 the array has Npt1·Npt2 values (uniform
along axis 3). The binary ``.mbi4`` files are not read (a one-line error says so).

Interpolation (JMeshTDatas): in space multilinear along the active axes (Npt_k > 1), the fractional index the
projection s_k = (P − PtRef)·Vec_k/|Vec_k|², clamped to the mesh (the edge value outside, never zero); in time
linear between the rows around t (t_k−1 < t ≤ t_k), the first/last row held outside; with ``<timeloop tbegin
tend>`` the rows after tend are dropped, the last one replaced by the row nearest tbegin and the time wrapped.

Velocity (JMeshTDatasDsVel): a ``float`` array is a signed speed along the zone's inward direction, a ``float3``
array the velocity itself; ``reverse`` negates the data, ``setvelmul``/``setveladd`` scale and shift an array
named ``Vel`` (DualSPHysics' rule: not one named ``VelDir``), ``setpos`` moves the mesh, ``initialtime`` is
added to the simulation time (as DualSPHysics' GPU code does; its CPU code ignores it for the velocity — a
difference pysphys does not copy). Every buffer particle gets the value at its position after each step.

Level (JSphInOutZsurf, mode 1 with meshdata): in 2-D, or with a single-column mesh, the level of the zone is
the mesh value at the zone's centre at every data time (times − initialtime), then a time table as
``<zsurftimes>``. In 3-D with a mesh of several (axis 1, axis 2) columns the level varies across the zone's
width: a line of points dp apart across it at its lowest z (horizontal directions only, no timeloop), the mesh's
value at each point and data time, linear in time; each particle takes the level of the nearest point.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np

from ...errors import CaseError

FORMAT = "JMeshTDatas-200817"


@dataclass
class MeshTData:
    """One mesh-data array: ``times`` (nt,) [s]; ``ptref`` (3,), ``vecs`` (3, 3) (rows Vec1..3) [m]; ``npt`` (3,)
    nodes per axis; ``data`` (nt, nnodes, ncomp) with nnodes = Npt1·Npt2 (Data12) or Npt1·Npt2·Npt3, ncomp 1
    or 3; ``name`` the DataName; ``loop`` (tbegin_row_time, tmax) or None."""

    times: np.ndarray
    ptref: np.ndarray
    vecs: np.ndarray
    npt: np.ndarray
    data: np.ndarray
    data12: bool
    name: str
    loop: tuple[float, float] | None = None

    @property
    def ncomp(self) -> int:
        return int(self.data.shape[2])


def _split(line: str, sep: str) -> list[str]:
    return line.split("\t") if sep == "\t" else line.split(sep)


def read_meshdata_csv(path: str, line: int | None = None, timeloop: tuple[float, float] | None = None) -> MeshTData:
    """Read a ``JMeshTDatas-200817`` CSV (module docstring); errors are one line ``FILE:LINE``. ``timeloop``:
    (tbegin, tend) of ``<timeloop>``."""
    fname = path
    if not os.path.isfile(path):
        raise CaseError(f"mesh data file {path} not found", None, line, "an existing <meshdata file=>")
    ext = os.path.splitext(path)[1].lower()
    if ext == ".mbi4":
        raise CaseError(f"mesh data file {os.path.basename(path)}: the binary .mbi4 format is not read by pysphys",
                        None, line, f"the CSV layout ({FORMAT}) of the same data")
    if ext != ".csv":
        raise CaseError(f"mesh data file {os.path.basename(path)}: extension '{ext}' is not supported", None, line,
                        "a .csv mesh data file (DualSPHysics also reads .mbi4)")
    with open(path, encoding="utf-8", errors="replace") as fh:
        raw = [ln.rstrip("\r\n") for ln in fh]
    while raw and not raw[-1].strip():
        raw.pop()
    body = [(k + 1, ln) for k, ln in enumerate(raw) if not ln.startswith("#")]
    if len(body) < 4:
        raise CaseError("the mesh data file does not have enough lines", fname, None,
                        "3 header lines and at least one row of data")
    # the separator from the definition line (';', else ',', else blanks): DualSPHysics' own files pad their
    # numbers (%15.7E) and label columns "time [s]", so counting blanks over the file would mislead
    defline = body[1][1]
    sep = ";" if ";" in defline else ("," if "," in defline else "\t")
    if sep == "\t":
        body = [(k, "\t".join(ln.split())) for k, ln in body]
    l0, l1 = [f.strip() for f in _split(body[0][1], sep)], [f.strip() for f in _split(body[1][1], sep)]
    if l0[0].strip() != "Format" or l1[0].strip() != FORMAT:
        raise CaseError(f"format '{l0[0].strip()}={l1[0].strip()}' is not 'Format={FORMAT}'", fname, body[1][0],
                        f"DualSPHysics' mesh data CSV ({FORMAT}; SimpleCSV and other layouts are not read)")
    if len(l1) < 23:
        raise CaseError(f"the definition line has {len(l1)} values", fname, body[1][0],
                        "23: format, DataName, DataUnits, DataType, Data12, Npt1-3, PtRef, Vec1-3, DirDat")
    dtype = l1[3].strip().lower()
    if dtype not in ("float", "float3"):
        raise CaseError(f"DataType '{l1[3].strip()}' is not supported", fname, body[1][0],
                        "float (a magnitude or a level) or float3 (velocity components)")
    d12 = l1[4].strip().lower()
    data12 = d12 not in ("0", "false") and not (_num(d12) == 0.0)
    try:
        npt = np.array([int(float(v)) for v in l1[5:8]], np.int64)
        geo = np.array([float(v) for v in l1[8:20]], float)
    except (ValueError, OverflowError):
        raise CaseError("Npt, PtRef or Vec is not a finite number", fname, body[1][0], "numbers") from None
    if np.prod(npt.astype(float)) > 1e8:
        raise CaseError(f"Npt = {tuple(int(v) for v in npt)}: more than 1e8 nodes", fname, body[1][0],
                        "a mesh of a sensible size")
    if np.any(npt < 1) or not np.all(np.isfinite(geo)):
        raise CaseError(f"Npt = {tuple(int(v) for v in npt)}: every axis needs at least one node (finite PtRef/Vec)",
                        fname, body[1][0], "Npt1, Npt2, Npt3 >= 1")
    vecs = geo[3:].reshape(3, 3)
    for k in range(3):
        if npt[k] > 1 and not np.any(vecs[k] != 0.0):
            raise CaseError(f"Vec{k + 1} is zero while Npt{k + 1} = {npt[k]}", fname, body[1][0],
                            "a non-zero spacing vector for every axis with more than one node")
    nnodes = int(npt[0] * npt[1] * (1 if data12 else npt[2]))
    ncomp = 3 if dtype == "float3" else 1
    nval = nnodes * ncomp
    times, rows = [], []
    for k, ln in body[3:]:
        f = _split(ln, sep)
        if len(f) < nval + 1:
            raise CaseError(f"row has {len(f) - 1} values, {nval} expected", fname, k,
                            f"time then {nnodes} node(s) x {ncomp} value(s)")
        try:
            vals = [float(v) if v.strip() else 0.0 for v in f[:nval + 1]]
        except ValueError:
            raise CaseError(f"'{ln[:60]}' is not a row of numbers", fname, k, "numbers") from None
        if not all(math.isfinite(v) for v in vals):
            raise CaseError("a value is not a finite number", fname, k, "finite numbers")
        if times and vals[0] < times[-1]:
            raise CaseError(f"time {vals[0]:g} is before the previous row's {times[-1]:g}", fname, k,
                            "rows in increasing time")
        times.append(vals[0])
        rows.append(vals[1:])
    t = np.array(times)
    data = np.array(rows, float).reshape(len(times), nnodes, ncomp)
    loop = None
    if timeloop is not None:
        tbeg, tend = timeloop
        keep = t <= tend
        if keep.sum() < 2:
            raise CaseError(f"<timeloop tend=\"{tend:g}\"> keeps fewer than two rows of the mesh data", fname, None,
                            "tend after at least two data times")
        t, data = t[keep], data[keep]
        ib = int(np.argmin(np.abs(t - tbeg)))
        if ib >= len(t) - 1 or t[ib] >= t[-1]:
            raise CaseError(f"<timeloop tbegin=\"{tbeg:g}\">: the loop's first row is its last one", fname, None,
                            "tbegin well before tend")
        data[-1] = data[ib]
        loop = (float(t[ib]), float(t[-1]))
    return MeshTData(times=t, ptref=geo[:3].copy(), vecs=vecs, npt=npt, data=data, data12=data12,
                     name=l1[1].strip().split(":")[0], loop=loop)


def _num(s: str) -> float | None:
    try:
        return float(s)
    except ValueError:
        return None


def apply_velocity_options(md: MeshTData, setpos=(0.0, 0.0, 0.0), reverse=False, mul=(1.0, 1.0, 1.0),
                           add=(0.0, 0.0, 0.0)) -> MeshTData:
    """The load-time transforms of ``<meshdata>``, in DualSPHysics' order: setpos moves the mesh, reverse negates
    the data, then setvelmul and setveladd act on an array named ``Vel`` only (JMeshTDatasDsVel::ConfigVel)."""
    md.ptref = md.ptref + np.asarray(setpos, float)
    if reverse:
        md.data = -md.data
    if md.name.lower() == "vel":
        m, a = np.asarray(mul, float), np.asarray(add, float)
        if md.ncomp == 3:
            md.data = md.data * m[None, None, :] + a[None, None, :]
        else:
            md.data = md.data * m[0] + a[0]
    return md


def data_time(md: MeshTData, t: float) -> float:
    """The data time for simulation time t with ``<timeloop>`` (JMeshTDatas::FindTime's wrap)."""
    if md.loop is None:
        return t
    tb, tm = md.loop
    if t >= tm:
        span = tm - tb
        t = math.fmod(t - tb, span) + tb
        if t >= tm:
            t -= span
    return t


def time_weights(times: np.ndarray, t: float) -> tuple[int, int, float]:
    """(k0, k1, f): the rows around t (t_k0 < t <= t_k1) and the weight of k1; the end rows outside."""
    nt = len(times)
    if nt == 1 or t <= times[0]:
        return 0, 0, 0.0
    if t >= times[-1]:
        return nt - 1, nt - 1, 0.0
    k1 = int(np.searchsorted(times, t, side="left"))
    k0 = k1 - 1
    dt = times[k1] - times[k0]
    f = 0.0 if dt <= 0 else min(1.0, max(0.0, (t - times[k0]) / dt))
    return k0, k1, f


def _axis(md: MeshTData, pos: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(c0, c1, w) per position along axis k: the two nodes and the weight of c1 (clamped, JMeshTDatas)."""
    n = int(md.npt[k])
    npos = len(pos)
    if n <= 1:
        z = np.zeros(npos, np.int64)
        return z, z, np.zeros(npos)
    v = md.vecs[k]
    s = np.maximum(((pos - md.ptref) @ v) / float(v @ v), 0.0)
    c = np.floor(s).astype(np.int64)
    last = c >= n - 1
    c0 = np.where(last, n - 1, c)
    c1 = np.where(last, n - 1, c + 1)
    w = np.where(last, 0.0, s - c)
    return c0, c1, w


def _spatial(md: MeshTData, frame: np.ndarray, pos: np.ndarray) -> np.ndarray:
    """(n, ncomp) values of one frame (nnodes, ncomp) at positions ``pos`` (n, 3): multilinear, clamped."""
    n1, n2 = int(md.npt[0]), int(md.npt[1])
    axes = [_axis(md, pos, k) for k in range(2 if md.data12 else 3)]
    if md.data12:
        axes.append((np.zeros(len(pos), np.int64),) * 2 + (np.zeros(len(pos)),))
    out = np.zeros((len(pos), md.ncomp))
    for b1 in (0, 1):
        for b2 in (0, 1):
            for b3 in (0, 1):
                w = np.ones(len(pos))
                idx = np.zeros(len(pos), np.int64)
                for k, bk, stride in ((0, b1, 1), (1, b2, n1), (2, b3, n1 * n2)):
                    c0, c1, wk = axes[k]
                    w = w * (wk if bk else 1.0 - wk)
                    idx = idx + (c1 if bk else c0) * stride
                out += w[:, None] * frame[idx]
    return out


def mesh_value(md: MeshTData, t: float, pos: np.ndarray) -> np.ndarray:
    """(n, ncomp) values at positions ``pos`` (n, 3) and simulation-data time t (module docstring)."""
    pos = np.asarray(pos, float).reshape(-1, 3)
    k0, k1, f = time_weights(md.times, data_time(md, t))
    return _spatial(md, (1.0 - f) * md.data[k0] + f * md.data[k1], pos)


def mesh_rows(md: MeshTData, pos: np.ndarray) -> np.ndarray:
    """(nt, n, ncomp): the values at positions ``pos`` (n, 3) at every data time (a row per time)."""
    pos = np.asarray(pos, float).reshape(-1, 3)
    return np.array([_spatial(md, md.data[k], pos) for k in range(len(md.times))])


def mesh_value_scalar_reference(md: MeshTData, t: float, p) -> np.ndarray:
    """One position, written out axis by axis (the reference :func:`mesh_value` is tested against)."""
    k0, k1, f = time_weights(md.times, data_time(md, t))
    frame = (1.0 - f) * md.data[k0] + f * md.data[k1]
    n1, n2 = int(md.npt[0]), int(md.npt[1])
    cs = []
    for k in range(2 if md.data12 else 3):
        n = int(md.npt[k])
        if n <= 1:
            cs.append((0, 0, 0.0))
            continue
        v = md.vecs[k]
        s = max(0.0, float(np.dot(np.asarray(p, float) - md.ptref, v) / np.dot(v, v)))
        c = int(math.floor(s))
        cs.append((n - 1, n - 1, 0.0) if c >= n - 1 else (c, c + 1, s - c))
    if md.data12:
        cs.append((0, 0, 0.0))

    def node(i, j, m):
        return frame[i + j * n1 + m * n1 * n2]

    (a0, a1, wa), (b0, b1, wb), (e0, e1, we) = cs
    lo = [(1 - wa) * node(a0, b, e0) + wa * node(a1, b, e0) for b in (b0, b1)]
    hi = [(1 - wa) * node(a0, b, e1) + wa * node(a1, b, e1) for b in (b0, b1)]
    plane0 = (1 - wb) * lo[0] + wb * lo[1]
    plane1 = (1 - wb) * hi[0] + wb * hi[1]
    return (1 - we) * plane0 + we * plane1


def mesh_velocity(md: MeshTData, t: float, pos: np.ndarray, direction: np.ndarray) -> np.ndarray:
    """(n, 3) buffer velocities: a magnitude array times the zone's inward unit ``direction``, or the three
    components of a ``float3`` array."""
    v = mesh_value(md, t, pos)
    if md.ncomp == 3:
        return v
    d = np.asarray(direction, float)
    return v[:, :1] * (d / np.linalg.norm(d))[None, :]


def line_levels(times: np.ndarray, vals: np.ndarray, t: float) -> np.ndarray:
    """The levels (nline,) of a zone's line at time t from their values (nt, nline) at ``times``: linear in
    time, the end rows held (JSphInOutZsurf::InterpolateZsurfTime)."""
    k0, k1, f = time_weights(np.asarray(times), t)
    return (1.0 - f) * vals[k0] + f * vals[k1]


def zsurf_table(md: MeshTData, centre, initialtime: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """(times − initialtime, level at ``centre`` at each data time): the uniform level of a zone (2-D, or a
    single-column mesh)."""
    return md.times - float(initialtime), mesh_rows(md, centre)[:, 0, 0]


# -- the resume State ---------------------------------------------------------------------------------------
def to_arrays(md: MeshTData, prefix: str) -> dict[str, np.ndarray]:
    return {f"{prefix}_times": md.times.copy(), f"{prefix}_ptref": md.ptref.copy(), f"{prefix}_vecs": md.vecs.copy(),
            f"{prefix}_npt": md.npt.copy(), f"{prefix}_data": md.data.copy(),
            f"{prefix}_flags": np.array([float(md.data12), *(md.loop if md.loop else (np.nan, np.nan))]),
            f"{prefix}_name": np.asarray(md.name)}


def from_arrays(d, prefix: str) -> MeshTData:
    fl = np.asarray(d[f"{prefix}_flags"], float)
    loop = None if np.isnan(fl[1]) else (float(fl[1]), float(fl[2]))
    return MeshTData(times=np.asarray(d[f"{prefix}_times"], float), ptref=np.asarray(d[f"{prefix}_ptref"], float),
                     vecs=np.asarray(d[f"{prefix}_vecs"], float), npt=np.asarray(d[f"{prefix}_npt"], np.int64),
                     data=np.asarray(d[f"{prefix}_data"], float), data12=bool(fl[0]),
                     name=str(d[f"{prefix}_name"]), loop=loop)
