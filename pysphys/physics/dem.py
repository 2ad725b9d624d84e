"""DEM contact of floating bodies (``RigidAlgorithm`` 2; DualSPHysics' ``JSphCpu::InteractionForcesDEM``).

Each floating particle 1 meets the non-fluid particles 2 of another block (another body's, a fixed or a moving
wall's) within the kernel support, every particle a sphere of diameter dp (Canelas et al. 2016, the model
DualSPHysics implements):

    r = |x1 − x2|, n = (x1 − x2)/r, dv = v1 − v2, vn = dv·n, δ = dp − r
    m* = M1/2 against a wall, M1 M2/(M1 + M2) against another body (M the bodies' masses)
    kn = 4/(3(τ1 + τ2)) √(dp/4),  τ = (1 − ν²)/E                          (Hertz, Lemieux et al. 2008)
    for δ > 0:  e = (e1 + e2)/2,  gn = −2 ln e √(m* kn)/√(π + ln² e)       (Cummins et al. 2010, as coded)
                Fn = kn δ^1.5 − gn δ^0.25 vn
                dvt = dv − vn n, vt = |dvt|, t = dvt/vt, μ = (μ1 + μ2)/2
                Ft = min(μ Fn tanh(8 vt), (kn dt_F − gn) vt/3.5)
                a1 += (Fn n + Ft t)/m_p1          (m_p1 the mass of one particle of body 1)

with dt_F = ``DemDtForce`` (the symplectic half step in the predictor, the step in the corrector, the previous
step with Verlet). The per-pair rate 8/t_c = (8/3.21)(kn/m*)^0.4 |vn|^0.2 (t_c Hertz's contact time) of every
pair within the support enters the time step through the viscous bound — for every floating particle that has
such a pair, as DualSPHysics' GPU code counts it (its CPU code only for particles already in contact, which lets
a stiff body reach a wall with the time step of free flight: a first impact then overshoots).
Ft is added along t as DualSPHysics' code adds it (it opposes sliding when kn dt_F < gn, the usual case).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ..neighbours import cell_coords, neighbour_cell

KIND_FLUID = 3
ALMOSTZERO = 1e-18


@njit(cache=True, inline="always")
def dem_pair(rx, ry, rz, dvx, dvy, dvz, m1, m2, against_body, tau1, tau2, e1, e2, mu1, mu2, massp1, dp, dtforce):
    """(ax, ay, az, rate) of one pair (module docstring); r = x1 − x2, dv = v1 − v2."""
    rad = math.sqrt(rx * rx + ry * ry + rz * rz)
    meff = m1 * m2 / (m1 + m2) if against_body else 0.5 * m1
    kn = 4.0 / (3.0 * (tau1 + tau2)) * math.sqrt(dp / 4.0)
    nx = rx / rad
    ny = ry / rad
    nz = rz / rad
    vn = dvx * nx + dvy * ny + dvz * nz
    rate = 0.0
    if vn != 0.0:
        rate = 0.2 / (3.21 * ((meff / kn) ** 0.4 * abs(vn) ** -0.2) / 40.0)
    over = dp - rad
    if over <= 0.0:
        return 0.0, 0.0, 0.0, rate
    e = 0.5 * (e1 + e2)
    le = math.log(e)
    gn = -(2.0 * le * math.sqrt(meff * kn)) / math.sqrt(math.pi + le * le)
    fn = kn * over ** 1.5 - gn * over ** 0.25 * vn
    a = fn / massp1
    ax = a * nx
    ay = a * ny
    az = a * nz
    tx = dvx - vn * nx
    ty = dvy - vn * ny
    tz = dvz - vn * nz
    vt = math.sqrt(tx * tx + ty * ty + tz * tz)
    if vt != 0.0:
        tx /= vt
        ty /= vt
        tz /= vt
    ft_elast = (kn * dtforce - gn) * vt / 3.5
    ft = 0.5 * (mu1 + mu2) * fn * math.tanh(8.0 * vt)
    if ft_elast < ft:
        ft = ft_elast
    a = ft / massp1
    return ax + a * tx, ay + a * ty, az + a * tz, rate


@njit(cache=True, parallel=True)
def dem_ace(fidx, pos, vel, kind, mk, body_of_mk, mass_mk, massp_mk, tau_mk, restitu_mk, kfric_mk, gposmin,
            gcellsize, gncells, cellbegin, periodic, period, kernelsize2, dp, dtforce):
    """DEM accelerations (nf, 3) [m/s²] and rates (nf,) [1/s] of the floating particles ``fidx``.

    Per global mk (arrays indexed by mk): ``body_of_mk`` (1 for a floating body, 0 for a wall, −1 for fluid or
    unused), the body mass M (0 for walls), the particle mass, τ, e and μ. Gather only: row k for particle
    fidx[k]. The rate counts every pair within the support (DualSPHysics' GPU rule)."""
    nf = fidx.shape[0]
    acc = np.zeros((nf, 3))
    rates = np.zeros(nf)
    for k in prange(nf):
        i = fidx[k]
        m1k = mk[i]
        cx, cy, cz = cell_coords(pos[i, 0], pos[i, 1], pos[i, 2], gposmin, gcellsize, gncells)
        ax = 0.0
        ay = 0.0
        az = 0.0
        rmax = 0.0
        for inb in range(27):
            c, shx, shy, shz, ok = neighbour_cell(cx, cy, cz, inb, gncells, periodic, period)
            if not ok:
                continue
            for b in range(cellbegin[c], cellbegin[c + 1]):
                if kind[b] == KIND_FLUID or mk[b] == m1k or body_of_mk[mk[b]] < 0:
                    continue
                rx = pos[i, 0] - (pos[b, 0] + shx)
                ry = pos[i, 1] - (pos[b, 1] + shy)
                rz = pos[i, 2] - (pos[b, 2] + shz)
                rr2 = rx * rx + ry * ry + rz * rz
                if rr2 > kernelsize2 or rr2 < ALMOSTZERO:
                    continue
                m2k = mk[b]
                dx, dy, dz, rate = dem_pair(rx, ry, rz, vel[i, 0] - vel[b, 0], vel[i, 1] - vel[b, 1],
                                            vel[i, 2] - vel[b, 2], mass_mk[m1k], mass_mk[m2k], body_of_mk[m2k] == 1,
                                            tau_mk[m1k], tau_mk[m2k], restitu_mk[m1k], restitu_mk[m2k],
                                            kfric_mk[m1k], kfric_mk[m2k], massp_mk[m1k], dp, dtforce)
                ax += dx
                ay += dy
                az += dz
                if rate > rmax:
                    rmax = rate
        acc[k, 0] = ax
        acc[k, 1] = ay
        acc[k, 2] = az
        rates[k] = rmax
    return acc, rates


def dem_ace_np(fidx, pos, vel, kind, mk, body_of_mk, mass_mk, massp_mk, tau_mk, restitu_mk, kfric_mk, kernelsize2,
               dp, dtforce):
    """numpy reference of :func:`dem_ace` (all pairs, no periodicity)."""
    nf = len(fidx)
    acc = np.zeros((nf, 3))
    rates = np.zeros(nf)
    for k, i in enumerate(fidx):
        r = pos[i] - pos
        rr2 = np.sum(r * r, axis=1)
        ok = (kind != KIND_FLUID) & (mk != mk[i]) & (body_of_mk[mk] >= 0) & (rr2 <= kernelsize2) & (rr2 >= ALMOSTZERO)
        rmax = 0.0
        for b in np.flatnonzero(ok):
            rad = math.sqrt(rr2[b])
            m1, m2 = mass_mk[mk[i]], mass_mk[mk[b]]
            meff = m1 * m2 / (m1 + m2) if body_of_mk[mk[b]] == 1 else m1 / 2
            kn = 4 / (3 * (tau_mk[mk[i]] + tau_mk[mk[b]])) * math.sqrt(dp / 4)
            n = r[b] / rad
            dv = vel[i] - vel[b]
            vn = float(dv @ n)
            if vn != 0:
                rmax = max(rmax, (8 / 3.21) * (kn / meff) ** 0.4 * abs(vn) ** 0.2)
            over = dp - rad
            if over <= 0:
                continue
            e = (restitu_mk[mk[i]] + restitu_mk[mk[b]]) / 2
            gn = -2 * math.log(e) * math.sqrt(meff * kn) / math.sqrt(math.pi + math.log(e) ** 2)
            fn = kn * over ** 1.5 - gn * over ** 0.25 * vn
            dvt = dv - vn * n
            vt = float(np.linalg.norm(dvt))
            t = dvt / vt if vt else np.zeros(3)
            ft = min((kfric_mk[mk[i]] + kfric_mk[mk[b]]) / 2 * fn * math.tanh(8 * vt), (kn * dtforce - gn) * vt / 3.5)
            acc[k] += (fn * n + ft * t) / massp_mk[mk[i]]
        rates[k] = rmax
    return acc, rates
