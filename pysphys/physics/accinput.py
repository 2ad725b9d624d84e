"""External accelerations of chosen particles (``<special><accinputs>``; DualSPHysics' ``JDsAccInput``).

An input adds to the acceleration of every particle of its mks (fluid, or the particles of floating bodies),
between its start and end times, the acceleration of a moving frame of reference:

    a_i += a_lin + dω/dt × r_i + ω × (ω × r_i) + 2 ω × (v_i − v_lin),     r_i = x_i − centre,

and removes gravity from them when ``globalgravity`` is 0 (a tank whose motion is given as the acceleration
it feels: sloshing under a shaking table). a_lin(t) [m/s²] and dω/dt(t) [rad/s²] are the input's table,
interpolated linearly in time (its end values outside it); ω and v_lin are integrated from the table's rows as
JDsAccInput's ``ComputeVelocity`` does (zero at the first row, then v_k = v_{k−1} + a_k (t_k − t_{k−1})) and
interpolated the same way.

The angular terms follow DualSPHysics' ``JDsAccInput::RunCpu`` (v5.4) exactly, including where its code departs
from a rigid rotating frame: all three are added only while dω/dt is non-zero (a frame turning at a constant rate
gets none), ω × (ω × r) enters with a plus sign (it points inwards), and the Coriolis term is
2 (ω_y v_z − ω_z (v_y − v_lin,y), ω_z v_x − ω_x (v_z − v_lin,z), ω_x v_y − ω_y (v_x − v_lin,x)) — v_lin subtracted in
one product of each component. Cases with a linear acceleration only, and any case run in both codes, give
DualSPHysics' numbers.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange


def frame_velocity_table(times: np.ndarray, acc: np.ndarray) -> np.ndarray:
    """(n, 3) velocities of the table's rows from its accelerations (n, 3): 0 at the first row, then
    v_k = v_{k−1} + a_k (t_k − t_{k−1}) (JDsAccInput::ComputeVelocity, its rule exactly)."""
    times = np.asarray(times, float)
    acc = np.asarray(acc, float)
    vel = np.zeros_like(acc)
    for k in range(1, len(times)):
        vel[k] = vel[k - 1] + acc[k] * (times[k] - times[k - 1])
    return vel


def interp_rows(t: float, times: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Values (3,) at time t: linear between the rows, the first / last row outside (JLinearValue)."""
    times = np.asarray(times, float)
    values = np.asarray(values, float)
    if t <= times[0]:
        return values[0].copy()
    if t >= times[-1]:
        return values[-1].copy()
    k = int(np.searchsorted(times, t, side="right")) - 1
    t0, t1 = times[k], times[k + 1]
    if t1 <= t0:
        return values[k + 1].copy()
    f = (t - t0) / (t1 - t0)
    return values[k] + f * (values[k + 1] - values[k])


@njit(cache=True, inline="always")
def _cross(ax, ay, az, bx, by, bz):
    return ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx


@njit(cache=True, inline="always")
def frame_acceleration(x, y, z, vx, vy, vz, centre, acclin, accang, velang, vellin):
    """The input's acceleration (3 floats) at a particle at (x, y, z) moving at (vx, vy, vz) (module docstring)."""
    rx = x - centre[0]
    ry = y - centre[1]
    rz = z - centre[2]
    ax = acclin[0]
    ay = acclin[1]
    az = acclin[2]
    if accang[0] != 0.0 or accang[1] != 0.0 or accang[2] != 0.0:
        wx, wy, wz = velang[0], velang[1], velang[2]
        tx, ty, tz = _cross(accang[0], accang[1], accang[2], rx, ry, rz)        # dω/dt × r
        ix, iy, iz = _cross(wx, wy, wz, rx, ry, rz)
        cx, cy, cz = _cross(wx, wy, wz, ix, iy, iz)                             # ω × (ω × r)
        ax += tx + cx + 2.0 * (wy * vz - wz * (vy - vellin[1]))                 # Coriolis as DualSPHysics codes it
        ay += ty + cy + 2.0 * (wz * vx - wx * (vz - vellin[2]))
        az += tz + cz + 2.0 * (wx * vy - wy * (vx - vellin[0]))
    return ax, ay, az


@njit(cache=True, parallel=True)
def accinput_add(n, pos, vel, kind, mk, ace, kindsel, mksel, centre, acclin, accang, velang, vellin, gsub):
    """Add the frame acceleration to ``ace`` (n, 3) [m/s²] of every particle i < n with ``kind[i] == kindsel``
    and ``mksel[mk[i]]`` (a bool lookup by global mk), less ``gsub`` (3,) — gravity when the input removes it,
    else zeros. ``centre``, ``acclin``, ``accang``, ``velang``, ``vellin`` (3,) are the input's values at this
    time. Iteration i writes particle i only."""
    nsel = mksel.shape[0]
    for i in prange(n):
        if kind[i] != kindsel:
            continue
        m = mk[i]
        if m < 0 or m >= nsel or not mksel[m]:
            continue
        ax, ay, az = frame_acceleration(pos[i, 0], pos[i, 1], pos[i, 2], vel[i, 0], vel[i, 1], vel[i, 2],
                                        centre, acclin, accang, velang, vellin)
        ace[i, 0] += ax - gsub[0]
        ace[i, 1] += ay - gsub[1]
        ace[i, 2] += az - gsub[2]


def accinput_add_np(n, pos, vel, kind, mk, ace, kindsel, mksel, centre, acclin, accang, velang, vellin, gsub):
    """numpy reference of :func:`accinput_add` (same arguments, ``ace`` updated in place)."""
    m = np.asarray(mk[:n]).astype(np.int64)
    ok = (np.asarray(kind[:n]) == kindsel) & (m >= 0) & (m < len(mksel))
    ok[ok] = np.asarray(mksel)[m[ok]]
    r = pos[:n][ok] - np.asarray(centre)
    v = vel[:n][ok]
    w = np.asarray(velang, float)
    dw = np.asarray(accang, float)
    a = np.broadcast_to(np.asarray(acclin, float), r.shape).copy()
    if np.any(dw != 0):
        wb = np.broadcast_to(w, r.shape)
        vl = np.asarray(vellin, float)
        cor = 2.0 * np.column_stack([w[1] * v[:, 2] - w[2] * (v[:, 1] - vl[1]),
                                     w[2] * v[:, 0] - w[0] * (v[:, 2] - vl[2]),
                                     w[0] * v[:, 1] - w[1] * (v[:, 0] - vl[0])])
        a += np.cross(np.broadcast_to(dw, r.shape), r) + np.cross(wb, np.cross(wb, r)) + cor
    ace[:n][ok] += a - np.asarray(gsub, float)


class AccInputSet:
    """The run's inputs as arrays (built once from the case's ``AccInput`` entries and the particles' mks):
    :meth:`values` gives one input's frame state at a time, :meth:`apply` adds every active input to ``ace``."""

    def __init__(self, inputs, mkfluidfirst: int, mkboundfirst: int, gravity):
        self.inputs = tuple(inputs)
        self.gravity = np.asarray(gravity, float)
        self.tables = []
        for a in self.inputs:
            times = np.asarray(a.times, float)
            lin, ang = np.asarray(a.acclin, float), np.asarray(a.accang, float)
            first = mkboundfirst if a.bound else mkfluidfirst
            gmk = np.asarray(a.mks, np.int64) + first
            sel = np.zeros(int(gmk.max()) + 1, np.bool_)
            sel[gmk] = True
            self.tables.append((times, lin, ang, frame_velocity_table(times, lin), frame_velocity_table(times, ang),
                                sel, gmk))

    def values(self, k: int, t: float):
        """(active, centre, acclin, accang, velang, vellin, gsub) of input k at time t."""
        a = self.inputs[k]
        times, lin, ang, vlin, vang, _, _ = self.tables[k]
        active = a.tstart <= t <= a.tend
        gsub = np.zeros(3) if a.globalgravity else self.gravity.copy()
        return (active, np.asarray(a.centre, float), interp_rows(t, times, lin), interp_rows(t, times, ang),
                interp_rows(t, times, vang), interp_rows(t, times, vlin), gsub)

    def apply(self, t: float, n, pos, vel, kind, mk, ace, kindsel: int, bound: bool) -> None:
        """Add the fluid (``bound`` False) or floating (True) inputs active at t to ``ace`` of kind ``kindsel``."""
        for k, a in enumerate(self.inputs):
            if a.bound != bound:
                continue
            active, centre, acclin, accang, velang, vellin, gsub = self.values(k, t)
            if active:
                accinput_add(n, pos, vel, kind, mk, ace, kindsel, self.tables[k][5], centre, acclin, accang,
                             velang, vellin, gsub)
