"""A lattice-Boltzmann reference for the confined cylinder of 01_FlowCylinder (not SPH; a second opinion).

Why: the published numbers of ``spec/validation.md`` are for an *unconfined* cylinder, the example's channel is
10 D high (blockage 10 %) with lids moving at U, a uniform inlet 8 D upstream and an outlet 11 D downstream.
validate.py corrects the drag for the blockage with a Maskell-type factor, which is an estimate. This script
solves the example's own geometry with an independent method, so that the SPH result can be judged against the
flow it actually computes, and the blockage correction can be checked.

Method (all standard, nothing of the SPH engine is used):
- D2Q9 lattice, the incompressible equilibrium of He & Luo (1997) (velocity = momentum / ρ0, so the density
  variations of a weakly compressible lattice do not change the mass flux: with the standard equilibrium the
  Schäfer-Turek 2D-1 drag came out 2 % high at every resolution, from the 2 % density rise across the channel),
  two-relaxation-time collision (Ginzburg; magic parameter Λ = 3/16), ν = (τ − ½)/3 in lattice units, ρ0 = 1;
- cylinder: interpolated bounce-back of Bouzidi, Firdaouss & Lallemand (2001, linear), its force by momentum
  exchange on the cut links;
- lids: half-way bounce-back with the wall velocity (Ladd 1994), the wall half a node beyond the first and the
  last row, so the channel height is nz·dx exactly;
- inlet (prescribed velocity) and outlet (ρ = 1, velocity extrapolated) by the non-equilibrium extrapolation of
  Guo, Zheng & Shi (2002).

Checked on the confined benchmark of Schäfer & Turek (1996) that validation.md quotes (cases 2D-1 and 2D-2,
``--case st1`` / ``--case st2``), then run on the example's geometry (``--case flowcyl --re 20|100|200``).

Usage (from this folder; prints a JSON summary and writes it with --out):

    python lbm_reference.py --case st1 --n 40
    python lbm_reference.py --case st2 --n 40
    python lbm_reference.py --case flowcyl --re 100 --n 40 --tstar 120 --out lbm_re100_n40.json

Lattice units: dx = D / n, U_lat (``--ulat``) the reference speed; t* = t U / D.
Every numba routine has a numpy reference below (``*_np``) that tests/cases/test_lbm_reference.py compares.
The kernels are compiled at each start (a few seconds), not cached on disk: this script is loaded under
several module names (run as a script, imported by validate.py and by the tests), and numba's cache entries
written under one name fail to load under another.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time

import numpy as np
from numba import njit, prange

# D2Q9: rest, the four axes, the four diagonals (x, z)
CX = np.array([0, 1, 0, -1, 0, 1, -1, -1, 1], np.int64)
CZ = np.array([0, 0, 1, 0, -1, 1, 1, -1, -1], np.int64)
W = np.array([4 / 9, 1 / 9, 1 / 9, 1 / 9, 1 / 9, 1 / 36, 1 / 36, 1 / 36, 1 / 36])
OPP = np.array([0, 3, 4, 1, 2, 7, 8, 5, 6], np.int64)
LAMBDA_TRT = 3.0 / 16.0


def trt_omegas(nu: float) -> tuple[float, float]:
    """ω+ = 1/τ (τ = 3ν + ½) and ω− from Λ = (1/ω+ − ½)(1/ω− − ½) = 3/16."""
    tau_p = 3.0 * nu + 0.5
    tau_m = LAMBDA_TRT / (tau_p - 0.5) + 0.5
    return 1.0 / tau_p, 1.0 / tau_m


# ----------------------------------------------------------------------------------------------- numba kernels
@njit
def _feq(i, rho, ux, uz):
    cu = CX[i] * ux + CZ[i] * uz
    return W[i] * (rho + 3.0 * cu + 4.5 * cu * cu - 1.5 * (ux * ux + uz * uz))


@njit
def _moments(f, x, z):
    """Density and velocity (momentum / ρ0, ρ0 = 1: the incompressible model) of node (x, z)."""
    rho = 0.0
    mx = 0.0
    mz = 0.0
    for i in range(9):
        fi = f[i, x, z]
        rho += fi
        mx += CX[i] * fi
        mz += CZ[i] * fi
    return rho, mx, mz


@njit(parallel=True)
def collide_trt(f, solid, omp, omm, fpost):
    """Post-collision populations fpost (9, nx, nz) of f for every non-solid node (TRT)."""
    nx = f.shape[1]
    nz = f.shape[2]
    for x in prange(nx):
        for z in range(nz):
            if solid[x, z]:
                continue
            rho, ux, uz = _moments(f, x, z)
            fpost[0, x, z] = f[0, x, z] - omp * (f[0, x, z] - _feq(0, rho, ux, uz))
            for i in (1, 2, 5, 6):
                j = OPP[i]
                fe_i = _feq(i, rho, ux, uz)
                fe_j = _feq(j, rho, ux, uz)
                fp = 0.5 * (f[i, x, z] + f[j, x, z]) - 0.5 * (fe_i + fe_j)
                fm = 0.5 * (f[i, x, z] - f[j, x, z]) - 0.5 * (fe_i - fe_j)
                fpost[i, x, z] = f[i, x, z] - omp * fp - omm * fm
                fpost[j, x, z] = f[j, x, z] - omp * fp + omm * fm


@njit(parallel=True)
def stream_pull(fpost, solid, uw_bot, uw_top, fnew):
    """Streaming into fnew for every non-solid node. A population arriving from beyond a lid (below row 0 or
    above row nz−1) is the bounced one with the wall's velocity (uw_bot, uw_top along x, ρ_w = 1); one from a
    solid node is first bounced half-way (replaced on the cut links by :func:`cylinder_links`); one from beyond
    the inlet or outlet column keeps its own post-collision value (replaced by :func:`inlet_outlet`)."""
    nx = fpost.shape[1]
    nz = fpost.shape[2]
    for x in prange(nx):
        for z in range(nz):
            if solid[x, z]:
                continue
            fnew[0, x, z] = fpost[0, x, z]
            for i in range(1, 9):
                xs = x - CX[i]
                zs = z - CZ[i]
                j = OPP[i]
                if zs < 0 or zs >= nz:
                    uw = uw_bot if zs < 0 else uw_top
                    fnew[i, x, z] = fpost[j, x, z] - 6.0 * W[j] * (CX[j] * uw)
                elif xs < 0 or xs >= nx:
                    fnew[i, x, z] = fpost[i, x, z]
                elif solid[xs, zs]:
                    fnew[i, x, z] = fpost[j, x, z]
                else:
                    fnew[i, x, z] = fpost[i, xs, zs]


@njit
def cylinder_links(fpost, fnew, lx, lz, ldir, lq, lback):
    """Bouzidi's linear interpolated bounce-back on the cut links; returns the momentum-exchange force
    (Fx, Fz) on the body. Link k: fluid node (lx, lz), direction ldir pointing into the body, wall at the
    fraction lq of the link; lback: whether the node behind (against ldir) is fluid (else half-way)."""
    fx = 0.0
    fz = 0.0
    for k in range(len(lx)):
        x = lx[k]
        z = lz[k]
        j = ldir[k]            # towards the wall
        i = OPP[j]             # the unknown population, coming back from the wall
        q = lq[k]
        if q < 0.5:
            if lback[k]:
                val = 2.0 * q * fpost[j, x, z] + (1.0 - 2.0 * q) * fpost[j, x - CX[j], z - CZ[j]]
            else:
                val = fpost[j, x, z]
        else:
            val = fpost[j, x, z] / (2.0 * q) + (2.0 * q - 1.0) / (2.0 * q) * fpost[i, x, z]
        fnew[i, x, z] = val
        fx += CX[j] * (fpost[j, x, z] + val)
        fz += CZ[j] * (fpost[j, x, z] + val)
    return fx, fz


@njit
def inlet_outlet(fnew, uin, rho_out):
    """Non-equilibrium extrapolation (Guo et al. 2002): the inlet column 0 gets the velocity uin (nz,) along x
    and the density of column 1, the outlet column nx−1 the density rho_out and the velocity of column nx−2."""
    nx = fnew.shape[1]
    nz = fnew.shape[2]
    for side in range(2):
        xb = 0 if side == 0 else nx - 1
        xn = 1 if side == 0 else nx - 2
        for z in range(nz):
            rho, ux, uz = _moments(fnew, xn, z)
            if side == 0:
                rb, uxb, uzb = rho, uin[z], 0.0
            else:
                rb, uxb, uzb = rho_out, ux, uz
            for i in range(9):
                fnew[i, xb, z] = _feq(i, rb, uxb, uzb) + fnew[i, xn, z] - _feq(i, rho, ux, uz)


# ---------------------------------------------------------------------------------------- numpy references
def feq_np(rho, ux, uz):
    """Equilibria (9, ...) of density and velocity arrays."""
    cu = CX[:, None, None] * ux[None] + CZ[:, None, None] * uz[None]
    return W[:, None, None] * (rho[None] + 3 * cu + 4.5 * cu ** 2 - 1.5 * (ux ** 2 + uz ** 2)[None])


def collide_trt_np(f, solid, omp, omm):
    rho = f.sum(0)
    ux = (CX[:, None, None] * f).sum(0)
    uz = (CZ[:, None, None] * f).sum(0)
    fe = feq_np(rho, ux, uz)
    fo, feo = f[OPP], fe[OPP]
    out = f - omp * (0.5 * (f + fo) - 0.5 * (fe + feo)) - omm * (0.5 * (f - fo) - 0.5 * (fe - feo))
    out[:, solid] = 0.0
    return out


def stream_pull_np(fpost, solid, uw_bot, uw_top):
    nine, nx, nz = fpost.shape
    fnew = np.zeros_like(fpost)
    X, Z = np.meshgrid(np.arange(nx), np.arange(nz), indexing="ij")
    for i in range(9):
        j = OPP[i]
        xs, zs = X - CX[i], Z - CZ[i]
        lid = (zs < 0) | (zs >= nz)
        side = ~lid & ((xs < 0) | (xs >= nx))
        inside = ~lid & ~side
        xsc, zsc = np.clip(xs, 0, nx - 1), np.clip(zs, 0, nz - 1)
        wall = inside & solid[xsc, zsc]
        val = fpost[i, xsc, zsc].copy()
        val[wall] = fpost[j][wall]
        val[side] = fpost[i][side]
        uw = np.where(zs < 0, uw_bot, uw_top)
        val[lid] = (fpost[j] - 6.0 * W[j] * CX[j] * uw)[lid]
        val[solid] = 0.0
        fnew[i] = val
    return fnew


# ------------------------------------------------------------------------------------------------ geometry
def circle_links(solid_center, radius, nx, nz, xnode, znode):
    """Solid mask and the cut links of a circle. xnode (nx,), znode (nz,): node coordinates (lattice units);
    solid_center (xc, zc), radius in lattice units."""
    xc, zc = solid_center
    X, Z = np.meshgrid(xnode, znode, indexing="ij")
    solid = (X - xc) ** 2 + (Z - zc) ** 2 <= radius ** 2
    lx, lz, ld, lq = [], [], [], []
    for x, z in zip(*np.nonzero(~solid)):
        for j in range(1, 9):
            xs, zs = x + CX[j], z + CZ[j]
            if not (0 <= xs < nx and 0 <= zs < nz) or not solid[xs, zs]:
                continue
            # |p + s c − centre| = R for s in (0, 1]
            px, pz = xnode[x] - xc, znode[z] - zc
            cx, cz = CX[j], CZ[j]
            a = cx * cx + cz * cz
            b = 2 * (px * cx + pz * cz)
            c = px * px + pz * pz - radius ** 2
            s = (-b - math.sqrt(max(b * b - 4 * a * c, 0.0))) / (2 * a)
            lx.append(x)
            lz.append(z)
            ld.append(j)
            lq.append(min(max(s, 1e-9), 1.0))
    lx = np.array(lx, np.int64)
    lz = np.array(lz, np.int64)
    ld = np.array(ld, np.int64)
    lq = np.array(lq)
    bx, bz = lx - CX[ld], lz - CZ[ld]
    ok = (bx >= 0) & (bx < nx) & (bz >= 0) & (bz < nz)
    lback = ok.copy()
    lback[ok] = ~solid[bx[ok], bz[ok]]
    return solid, lx, lz, ld, lq, lback


# ------------------------------------------------------------------------------------------------- driver
def simulate(nx, nz, solid, links, uin, nu, uw_bot, uw_top, nsteps, uref, lref, avg_from, every=10,
             perturb=0.0, progress=True):
    """Run nsteps from the inflow profile everywhere; returns (t* (m,), Cd (m,), Cl (m,), rho_mean (nx, nz)):
    the coefficients sampled every ``every`` steps on uref (lattice speed) and lref (lattice length), ρ0 = 1,
    and the density field averaged over the samples from step avg_from on."""
    omp, omm = trt_omegas(nu)
    lx, lz, ld, lq, lback = links
    u0 = np.where(solid, 0.0, np.broadcast_to(uin[None, :], (nx, nz)))
    # a small transverse velocity (divergence-free: it varies along x only) starts the shedding of a symmetric
    # set-up sooner
    uz0 = np.where(solid, 0.0, perturb * uref * np.sin(np.pi * np.arange(nx) / nx)[:, None] * np.ones((1, nz)))
    f = feq_np(np.ones((nx, nz)), u0, uz0)
    fpost = np.zeros_like(f)
    fnew = np.zeros_like(f)
    q = 0.5 * uref * uref * lref
    ts, cds, cls = [], [], []
    t0 = time.perf_counter()
    rho_sum = np.zeros((nx, nz))
    nsum = 0
    for step in range(1, nsteps + 1):
        collide_trt(f, solid, omp, omm, fpost)
        stream_pull(fpost, solid, uw_bot, uw_top, fnew)
        fx, fz = cylinder_links(fpost, fnew, lx, lz, ld, lq, lback)
        inlet_outlet(fnew, uin, 1.0)
        f, fnew = fnew, f
        if step % every == 0:
            ts.append(step * uref / lref)
            cds.append(fx / q)
            cls.append(fz / q)
            if not np.isfinite(fx):
                raise FloatingPointError(f"diverged at step {step}")
            if step >= avg_from:
                rho_sum += f.sum(0)
                nsum += 1
        if progress and step % 20000 == 0:
            el = time.perf_counter() - t0
            print(f"  step {step}/{nsteps}  t*={step * uref / lref:.1f}  Cd={fx / q:.4f}  Cl={fz / q:.4f}  "
                  f"{step * nx * nz / el / 1e6:.0f} Mnode/s", file=sys.stderr, flush=True)
    return np.array(ts), np.array(cds), np.array(cls), rho_sum / max(nsum, 1)


def wall_pressure(rho, center, radius, theta):
    """Pressure ρ/3 on a circle's wall at the angles theta (nodes at (i, j + ½)): the values at 1.5 and 2.5
    lattice units off the wall (bilinear, clear of the solid nodes) extrapolated linearly to it."""
    nxv, nzv = np.cos(theta), np.sin(theta)

    def bilinear(r):
        x = center[0] + r * nxv
        z = center[1] + r * nzv - 0.5
        i0, j0 = np.floor(x).astype(int), np.floor(z).astype(int)
        a, b = x - i0, z - j0
        return ((1 - a) * (1 - b) * rho[i0, j0] + a * (1 - b) * rho[i0 + 1, j0] + (1 - a) * b * rho[i0, j0 + 1]
                + a * b * rho[i0 + 1, j0 + 1]) / 3.0

    p1, p2 = bilinear(radius + 1.5), bilinear(radius + 2.5)
    return p1 + 1.5 * (p1 - p2)


def pressure_coefficients(rho, center, radius, uref, lref, nseg=720):
    """Pressure drag and lift coefficients of a circle from a density field (nx, nz), the wall pressure of
    :func:`wall_pressure` integrated over nseg segments; q = ½ ρ0 uref² lref."""
    th = (np.arange(nseg) + 0.5) * 2 * np.pi / nseg
    pw = wall_pressure(rho, center, radius, th)
    ds = 2 * np.pi * radius / nseg
    q = 0.5 * uref * uref * lref
    return float(-(pw * np.cos(th)).sum() * ds / q), float(-(pw * np.sin(th)).sum() * ds / q)


def shedding(ts, cl, cd, t_from):
    """Mean Cd, Cl amplitude ((max − min)/2 over the window), Cd max, Cl max and the Strouhal number from the
    mean spacing of the up-crossings of Cl − mean (linear interpolation), over t* ≥ t_from."""
    sel = ts >= t_from
    t, c, d = ts[sel], cl[sel], cd[sel]
    out = {"t_from": float(t_from), "t_to": float(t[-1]), "cd_mean": float(d.mean()), "cd_max": float(d.max()),
           "cl_mean": float(c.mean()), "cl_max": float(c.max()), "cl_amplitude": float(0.5 * (c.max() - c.min()))}
    y = c - c.mean()
    up = np.nonzero((y[:-1] < 0) & (y[1:] >= 0))[0]
    tc = t[up] - y[up] * (t[up + 1] - t[up]) / (y[up + 1] - y[up])
    out["strouhal"] = float((len(tc) - 1) / (tc[-1] - tc[0])) if len(tc) >= 3 else None
    out["periods"] = int(max(len(tc) - 1, 0))
    return out


def case_st(which: int, n: int, ulat: float, tstar: float | None):
    """Schäfer & Turek 2D-1 (Re 20, steady) or 2D-2 (Re 100, periodic): channel 2.2 × 0.41, D = 0.1 at
    (0.2, 0.2), parabolic inflow of mean speed U = 2/3 U_m; coefficients on U and D."""
    dx = 0.1 / n
    nz = int(round(0.41 / dx))
    nx = int(round(2.2 / dx)) + 1
    xnode = np.arange(nx, dtype=float)             # x = i dx, inlet at 0
    znode = np.arange(nz, dtype=float) + 0.5       # lid half a node below row 0
    zc = 0.2 / dx
    solid, *links = circle_links((0.2 / dx, zc), 0.5 * n, nx, nz, xnode, znode)
    hl = nz
    um = 1.5 * ulat
    uin = 4.0 * um * znode * (hl - znode) / hl ** 2
    re = 20.0 if which == 1 else 100.0
    nu = ulat * n / re
    if tstar is None:
        tstar = 60.0 if which == 1 else 150.0
    nsteps = int(tstar * n / ulat)
    ts, cd, cl, rho_mean = simulate(nx, nz, solid, links, uin, nu, 0.0, 0.0, nsteps, ulat, n,
                                    (nsteps - 2000) if which == 1 else int(0.6 * nsteps))
    res = {"case": f"Schäfer-Turek 2D-{which}", "n": n, "ulat": ulat, "nu_lat": nu, "nx": nx, "nz": nz,
           "steps": nsteps}
    if which == 1:
        # Δp = p(0.15, 0.2) − p(0.25, 0.2), the front and rear stagnation points
        pf, pb = wall_pressure(rho_mean, (0.2 / dx, zc), 0.5 * n, np.array([np.pi, 0.0]))
        dp_lat = pf - pb
        res.update(cd=float(cd[-1]), cl=float(cl[-1]), cd_pressure=pressure_coefficients(
            rho_mean, (0.2 / dx, zc), 0.5 * n, ulat, n)[0],
            delta_p=float(dp_lat / (ulat / 0.2) ** 2),   # lattice pressure → the benchmark's units (U 0.2, ρ 1)
            ref={"cd": [5.57, 5.59], "cl": [0.0104, 0.0110], "delta_p": [0.1172, 0.1176]})
    else:
        res.update(shedding(ts, cl, cd, 0.6 * ts[-1]),
                   ref={"cd_max": [3.22, 3.24], "cl_max": [0.99, 1.01], "strouhal": [0.295, 0.305]})
    return res, (ts, cd, cl)


# the example's geometry (Case_Def.xml): D = 0.2 m, inlet x = -1.6, outlet x = 2.2, lids z = -1, +1 (moving at U)
D_PHYS, XIN, XOUT, HALF_H = 0.2, -1.6, 2.2, 1.0


def case_flowcyl(re: float, n: int, ulat: float, tstar: float):
    """01_FlowCylinder's channel: uniform inlet U, lids moving at U, outlet at ρ0; coefficients on U and D."""
    dx = D_PHYS / n
    nz = int(round(2 * HALF_H / dx))
    nx = int(round((XOUT - XIN) / dx)) + 1
    xnode = np.arange(nx, dtype=float)
    znode = np.arange(nz, dtype=float) + 0.5
    xc, zc = -XIN / dx, HALF_H / dx
    solid, *links = circle_links((xc, zc), 0.5 * n, nx, nz, xnode, znode)
    uin = np.full(nz, ulat)
    nu = ulat * n / re
    nsteps = int(tstar * n / ulat)
    ts, cd, cl, rho_mean = simulate(nx, nz, solid, links, uin, nu, ulat, ulat, nsteps, ulat, n, nsteps // 2,
                                    perturb=0.02 if re > 40 else 0.0)
    cdp, clp = pressure_coefficients(rho_mean, (xc, zc), 0.5 * n, ulat, n)
    res = {"case": f"01_FlowCylinder geometry, Re {re:g}", "re": re, "n": n, "ulat": ulat, "nu_lat": nu,
           "nx": nx, "nz": nz, "blockage": D_PHYS / (2 * HALF_H), "tstar": tstar,
           "t_phys_end": float(ts[-1] * D_PHYS / 1.0)}
    if re <= 40:
        w = ts >= 0.5 * ts[-1]
        res.update(cd_mean=float(cd[w].mean()), cl_mean=float(cl[w].mean()),
                   cd_halves=[float(cd[w][: w.sum() // 2].mean()), float(cd[w][w.sum() // 2:].mean())])
    else:
        res.update(shedding(ts, cl, cd, 0.5 * ts[-1]))
    # the drag split over the same window (mean pressure field; the rest is skin friction)
    res.update(cd_pressure=cdp, cd_viscous=res["cd_mean"] - cdp)
    return res, (ts, cd, cl)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--case", choices=["st1", "st2", "flowcyl"], required=True)
    ap.add_argument("--n", type=int, default=40, help="lattice nodes per diameter")
    ap.add_argument("--re", type=float, default=100.0, help="flowcyl: Reynolds number U D / nu")
    ap.add_argument("--ulat", type=float, default=0.05, help="reference speed in lattice units")
    ap.add_argument("--tstar", type=float, default=None, help="run length in t U / D")
    ap.add_argument("--out", default=None, help="write the summary (JSON) and the series (.npz) here")
    ap.add_argument("--append", default=None, metavar="JSON",
                    help="also store the summary in this collection (lbm_confined.json: one entry per case, Re "
                         "and n, replaced when run again), which validate.py reads")
    a = ap.parse_args(argv)
    t0 = time.perf_counter()
    try:
        if a.case == "flowcyl":
            res, series = case_flowcyl(a.re, a.n, a.ulat, a.tstar or (60.0 if a.re <= 40 else 120.0))
        else:
            res, series = case_st(1 if a.case == "st1" else 2, a.n, a.ulat, a.tstar)
    except FloatingPointError as e:
        re = a.re if a.case == "flowcyl" else (20.0 if a.case == "st1" else 100.0)
        tau = 3.0 * a.ulat * a.n / re + 0.5
        print(f"lbm_reference: {e}: tau = {tau:.3f} is too close to 1/2 for n = {a.n} at Re {re:g}; "
              "use more nodes per diameter (--n 30 or more at Re 100-200)", file=sys.stderr)
        return 1
    res["wall_s"] = round(time.perf_counter() - t0, 1)
    res["command"] = "python lbm_reference.py " + " ".join(argv if argv is not None else sys.argv[1:])
    print(json.dumps(res, indent=1))
    if a.out:
        with open(a.out, "w") as fh:
            json.dump(res, fh, indent=1)
        np.savez(a.out.rsplit(".", 1)[0] + ".npz", t=series[0], cd=series[1], cl=series[2])
    if a.append:
        append_summary(a.append, res)
    return 0


def read_collection(path: str) -> list[dict]:
    """The runs stored in a collection file ({"runs": [...]}; lbm_confined.json), [] when there is none."""
    if not os.path.exists(path):
        return []
    with open(path) as fh:
        return json.load(fh)["runs"]


def append_summary(path: str, res: dict) -> None:
    """Store res in the collection at path, replacing a run of the same case and n."""
    runs = [r for r in read_collection(path) if not (r["case"] == res["case"] and r["n"] == res["n"])] + [res]
    runs.sort(key=lambda r: (r["case"], r["n"]))
    tmp = path + ".tmp"
    with open(tmp, "w") as fh:
        json.dump({"about": "lattice-Boltzmann reference runs of lbm_reference.py (not SPH, not published data); "
                            "'command' is how each was made", "runs": runs}, fh, indent=1)
    os.replace(tmp, path)


def confined_reference(runs: list[dict], re: float, key: str) -> dict | None:
    """The finest run of the example's channel at Reynolds number re among runs (:func:`read_collection`)
    that has the summary value ``key``, or None."""
    sel = [r for r in runs if r.get("re") == re and r["case"].startswith("01_") and r.get(key) is not None]
    return max(sel, key=lambda r: r["n"]) if sel else None


if __name__ == "__main__":
    sys.exit(main())
