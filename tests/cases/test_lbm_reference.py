"""The lattice-Boltzmann reference of 01_FlowCylinder (examples/inletoutlet/01_FlowCylinder/lbm_reference.py):
its numba kernels against their numpy references, the plane Poiseuille flow it must reproduce, and the
Schäfer & Turek 2D-1 benchmark at a coarse lattice."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

FOLDER = Path(__file__).resolve().parents[2] / "examples" / "inletoutlet" / "01_FlowCylinder"


@pytest.fixture(scope="module")
def lbm():
    spec = importlib.util.spec_from_file_location("lbm_reference", FOLDER / "lbm_reference.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _disc(lbm, nx=24, nz=16):
    xnode = np.arange(nx, dtype=float)
    znode = np.arange(nz, dtype=float) + 0.5
    return lbm.circle_links((9.3, 7.8), 3.4, nx, nz, xnode, znode)


def test_circle_links_cut_fractions(lbm):
    """Every cut link joins a fluid node to a solid one, and the wall point at q along it lies on the circle."""
    solid, lx, lz, ld, lq, lback = _disc(lbm)
    assert len(lx) > 20
    assert not solid[lx, lz].any()
    assert solid[lx + lbm.CX[ld], lz + lbm.CZ[ld]].all()
    px = lx + lq * lbm.CX[ld] - 9.3
    pz = lz + 0.5 + lq * lbm.CZ[ld] - 7.8
    np.testing.assert_allclose(np.hypot(px, pz), 3.4, atol=1e-9)
    assert ((lq > 0) & (lq <= 1)).all()


def test_collide_and_stream_match_numpy(lbm):
    """collide_trt and stream_pull (numba) = their numpy references on a perturbed field round a disc."""
    solid, *_ = _disc(lbm)
    nx, nz = solid.shape
    rng = np.random.default_rng(3)
    rho = 1 + 0.01 * rng.standard_normal((nx, nz))
    ux = 0.05 + 0.01 * rng.standard_normal((nx, nz))
    uz = 0.01 * rng.standard_normal((nx, nz))
    f = lbm.feq_np(rho, ux, uz) * (1 + 0.02 * rng.standard_normal((9, nx, nz)))
    omp, omm = lbm.trt_omegas(0.03)
    fpost = np.zeros_like(f)
    lbm.collide_trt(f, solid, omp, omm, fpost)
    ref = lbm.collide_trt_np(f, solid, omp, omm)
    np.testing.assert_allclose(fpost[:, ~solid], ref[:, ~solid], rtol=0, atol=1e-15)
    fnew = np.zeros_like(f)
    lbm.stream_pull(ref, solid, 0.01, 0.05, fnew)
    np.testing.assert_allclose(fnew[:, ~solid], lbm.stream_pull_np(ref, solid, 0.01, 0.05)[:, ~solid],
                               rtol=0, atol=1e-15)


def test_collision_conserves_mass_and_momentum(lbm):
    solid, *_ = _disc(lbm)
    rng = np.random.default_rng(5)
    f = lbm.feq_np(np.ones(solid.shape), np.full(solid.shape, 0.04), np.zeros(solid.shape))
    f *= 1 + 0.05 * rng.standard_normal(f.shape)
    fpost = np.zeros_like(f)
    lbm.collide_trt(f, solid, *lbm.trt_omegas(0.02), fpost)
    fl = ~solid
    np.testing.assert_allclose(fpost.sum(0)[fl], f.sum(0)[fl], atol=1e-14)
    for c in (lbm.CX, lbm.CZ):
        np.testing.assert_allclose((c[:, None, None] * fpost).sum(0)[fl], (c[:, None, None] * f).sum(0)[fl],
                                   atol=1e-14)


def test_plane_poiseuille_profile_and_pressure_gradient(lbm):
    """A channel fed with the parabolic profile keeps its shape exactly (TRT with Λ = 3/16 puts the half-way
    lids exactly half a node beyond the first and last rows, so H = nz), and its pressure gradient is
    −12 ρ ν ū / H². The inlet's non-equilibrium extrapolation lets through a flux a little below the imposed
    one, by about 1.1 ν / nz² (0.42 % here, 0.11 % at nz = 32; nothing for 01's uniform inflow, which has no
    shear)."""
    nx, nz, ubar, nu = 60, 16, 0.04, 0.1
    z = np.arange(nz) + 0.5
    uin = 6 * ubar * z * (nz - z) / nz ** 2
    solid = np.zeros((nx, nz), bool)
    omp, omm = lbm.trt_omegas(nu)
    f = lbm.feq_np(np.ones((nx, nz)), np.broadcast_to(uin, (nx, nz)).copy(), np.zeros((nx, nz)))
    fpost, fnew = np.zeros_like(f), np.zeros_like(f)
    for _ in range(6000):                           # 2.3 diffusion times H²/ν: steady to 1e-9
        lbm.collide_trt(f, solid, omp, omm, fpost)
        lbm.stream_pull(fpost, solid, 0.0, 0.0, fnew)
        lbm.inlet_outlet(fnew, uin, 1.0)
        f, fnew = fnew, f
    rho = f.sum(0)
    ux = (lbm.CX[:, None, None] * f).sum(0)
    ratio = ux[30].sum() / uin.sum()
    assert 0.994 < ratio < 0.9975
    np.testing.assert_allclose(ux[30] / ratio, uin, rtol=0, atol=1e-6 * uin.max())
    np.testing.assert_allclose(ux[10:50].sum(1), ux[30].sum(), rtol=1e-7)   # the same flux everywhere
    dpdx = np.polyfit(np.arange(20, 40), rho[20:40].mean(1) / 3.0, 1)[0]
    assert dpdx == pytest.approx(-12 * nu * ubar * ratio / nz ** 2, rel=1e-3)


def test_schafer_turek_2d1_coarse(lbm):
    """Schäfer & Turek 2D-1 (Re 20, 24 % blockage) at 20 nodes per diameter: Cd within 1 % of 5.57-5.59 and
    Cl within 10 % of 0.0104-0.0110 (the script's own runs at n = 20 and 40 are in 01's README)."""
    res, _ = lbm.case_st(1, 20, 0.05, 40.0)
    assert 5.57 * 0.99 < res["cd"] < 5.59 * 1.01
    assert 0.0104 * 0.9 < res["cl"] < 0.0110 * 1.1
