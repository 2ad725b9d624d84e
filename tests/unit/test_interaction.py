"""The fused numba interaction against the O(N²) numpy reference on random 2-D and 3-D clouds."""

import numpy as np
import pytest

from pysphys.case.model import Parameters
from pysphys.constants import derive_constants
from pysphys.neighbours import build_grid
from pysphys.physics.eos import compute_pressure, pressure_tait_np
from pysphys.physics.interaction import InteractionOutputs, interaction_forces_np, run_interaction
from pysphys.physics.viscosity import sps_constants, sps_tau, sps_tau_np
from pysphys.testing import run_constants


def _cloud(dim, periodic, seed=3, noslip=False):
    rng = np.random.default_rng(seed)
    dp = 0.02
    run = run_constants(dp, is2d=(dim == 2), hswl=0.3)
    lo = np.array([0.0, 0.0, 0.0])
    hi = np.array([0.3, 0.0 if dim == 2 else 0.16, 0.24])
    n = 260 if dim == 2 else 700
    pos = lo + rng.random((n, 3)) * (hi - lo)
    kind = np.full(n, 3, np.int8)
    kind[pos[:, 2] < 0.05] = 0            # a boundary slab with fixed ...
    kind[(pos[:, 2] < 0.05) & (pos[:, 0] > 0.2)] = 1   # ... and moving particles
    kind[(pos[:, 2] > 0.05) & (pos[:, 2] < 0.08) & (pos[:, 0] > 0.1) & (pos[:, 0] < 0.22)] = 2   # floating
    #  bodies resting on the slab: their rows see the walls and the wall rows see them (continuity, contact)
    vel = rng.normal(0, 0.3, (n, 3))
    if dim == 2:
        vel[:, 1] = 0
    if not noslip:      # no-slip mDBC gives the fixed particles their ghost velocity; otherwise they rest
        vel[kind == 0] = 0
    rhop = 1000.0 + rng.normal(0, 4.0, n)
    tau = rng.normal(0, 1e-3, (n, 6))
    tau[kind != 3] = 0
    period = np.diag(hi - lo)
    if periodic:
        period[0, 2] = 0.01   # XPeriodicIncZ
    return run, pos, vel, rhop, kind, tau, lo, hi, (True, False, False) if periodic else (False,) * 3, period


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("tkernel,tvisco,tdensity,tshifting,tboundary", [
    (2, 1, 0, 0, 1), (2, 1, 1, 1, 1), (2, 1, 1, 0, 2), (2, 2, 2, 2, 1), (2, 3, 3, 3, 1),
    (1, 1, 2, 3, 1), (1, 2, 1, 1, 2), (1, 3, 3, 2, 1),
])
@pytest.mark.parametrize("periodic", [False, True])
def test_interaction_matches_reference(dim, tkernel, tvisco, tdensity, tshifting, tboundary, periodic):
    import numba
    # alternate the serial variant of the pass (one thread) and the prange one over the mode combinations
    threads = 1 if (tkernel + tvisco + tdensity + int(periodic) + dim) % 2 else numba.config.NUMBA_NUM_THREADS
    old = numba.get_num_threads()
    numba.set_num_threads(threads)
    try:
        _check_against_reference(dim, tkernel, tvisco, tdensity, tshifting, tboundary, periodic)
    finally:
        numba.set_num_threads(old)


def _check_against_reference(dim, tkernel, tvisco, tdensity, tshifting, tboundary, periodic, noslip=False):
    run, pos, vel, rhop, kind, tau, lo, hi, per, period = _cloud(dim, periodic, noslip=noslip)
    params = Parameters(Kernel=tkernel, ViscoTreatment=tvisco, Visco=0.05 if tvisco == 1 else 1e-3,
                        ViscoBoundFactor=0.7, DensityDT=tdensity, DensityDTvalue=0.1)
    sc = derive_constants(run, params)
    order, grid = build_grid(pos, sc.kernelsize, lo, hi, per, period, is2d=(dim == 2))
    pos, vel, rhop, kind, tau = pos[order], vel[order], rhop[order], kind[order], tau[order]
    n = len(pos)
    mk = np.where(kind == 2, np.where(pos[:, 0] < 0.16, 11, 12), 10).astype(np.int32)   # two bodies side by side
    out = InteractionOutputs(n)
    run_interaction(pos, vel, rhop, kind, tau, n, grid, sc, out, tvisco=tvisco, tdensity=tdensity,
                    tboundary=tboundary, tshifting=tshifting, mk=mk, noslip=noslip)
    press = pressure_tait_np(rhop, sc.rhop0, sc.b, sc.gamma)
    np.testing.assert_allclose(out.press[:n], press, rtol=1e-12, atol=1e-9)
    ref = interaction_forces_np(pos, vel, rhop, press, kind, tau, mk=mk, h=sc.h, tkernel=tkernel, awen=sc.awen,
                                bwen=sc.bwen, cubic_a=sc.cubic_a1, cubic_odwdp=sc.cubic_d1, cs0=sc.cs0,
                                massbound=sc.massbound, massfluid=sc.massfluid, visco=sc.visco,
                                viscoboundfactor=sc.viscoboundfactor, tvisco=tvisco, tdensity=tdensity,
                                ddt_h=sc.ddt_h, ddt_g=sc.ddt_g, rhop0=sc.rhop0, gamma=sc.gamma,
                                tboundary=tboundary, tshifting=tshifting, is2d=(dim == 2), periodic=per,
                                period=period, noslip=noslip)
    for name in ("ace", "arhop", "viscdt", "shiftg", "shiftc", "gradvel"):
        got = getattr(out, name)[:n]
        exp = ref[name]
        scale = max(np.abs(exp).max(), 1e-30)
        np.testing.assert_allclose(got, exp, rtol=1e-9, atol=1e-10 * scale, err_msg=name)
    # the cloud really exercises the terms
    assert np.abs(ref["ace"]).max() > 0 and np.abs(ref["arhop"]).max() > 0
    assert np.all(out.ace[:n][kind != 3] == 0)
    if dim == 2:
        assert np.all(out.ace[:n, 1] == 0)
    if tshifting:
        assert np.abs(ref["shiftg"]).max() > 0


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("tkernel,tvisco,tdensity,tshifting", [(2, 3, 2, 0), (2, 2, 3, 1), (1, 1, 1, 0)])
def test_interaction_noslip_matches_reference(dim, tkernel, tvisco, tdensity, tshifting):
    """mDBC SlipMode 2: fixed particles with (ghost-rule) velocities, numba = numpy."""
    _check_against_reference(dim, tkernel, tvisco, tdensity, tshifting, 2, False, noslip=True)


@pytest.mark.parametrize("tvisco", [1, 2, 3])
def test_noslip_velocity_enters_viscosity_only(tvisco):
    """With no-slip mDBC the fixed walls' velocities act in the viscous terms and nowhere else: the continuity
    (and so the density rates) and the pressure force are those of walls at rest, the viscous force differs.
    (A tangential ghost velocity that varies along a curved wall would otherwise enter the fluid's continuity
    as a spurious divergence: high pressure where the flow accelerates along the wall, low where it slows.)"""
    dim = 2
    run, pos, vel, rhop, kind, tau, lo, hi, per, period = _cloud(dim, False, noslip=True)
    params = Parameters(Kernel=2, ViscoTreatment=tvisco, Visco=0.05 if tvisco == 1 else 1e-3,
                        ViscoBoundFactor=1.0, DensityDT=0)
    sc = derive_constants(run, params)
    order, grid = build_grid(pos, sc.kernelsize, lo, hi, per, period, is2d=True)
    pos, vel, rhop, kind, tau = pos[order], vel[order], rhop[order], kind[order], tau[order]
    n = len(pos)
    rest = vel.copy()
    rest[kind == 0] = 0.0
    res = {}
    for name, v, ns in (("noslip", vel, True), ("rest", rest, False), ("ghostall", vel, False)):
        out = InteractionOutputs(n)
        run_interaction(pos, v, rhop, kind, tau, n, grid, sc, out, tvisco=tvisco, tdensity=0, tboundary=2,
                        noslip=ns)
        res[name] = (out.ace[:n].copy(), out.arhop[:n].copy())
    fluid = kind == 3
    near = fluid & (pos[:, 2] < 0.05 + 2 * sc.h)
    assert near.sum() > 10
    # continuity: as with the walls at rest, not as with their ghost velocities everywhere
    np.testing.assert_allclose(res["noslip"][1], res["rest"][1], rtol=1e-12, atol=1e-9)
    assert np.abs(res["ghostall"][1][near] - res["rest"][1][near]).max() > 1e-3 * np.abs(res["rest"][1]).max()
    # momentum: as with the ghost velocities everywhere (viscous), which differs from walls at rest
    np.testing.assert_allclose(res["noslip"][0], res["ghostall"][0], rtol=1e-12, atol=1e-12)
    sc0 = derive_constants(run, Parameters(Kernel=2, ViscoTreatment=tvisco, Visco=0.0, DensityDT=0))
    out = InteractionOutputs(n)
    run_interaction(pos, rest, rhop, kind, tau, n, grid, sc0, out, tvisco=tvisco, tdensity=0, tboundary=2)
    viscous_rest = np.abs(res["rest"][0][near] - out.ace[:n][near]).max()
    dace = np.abs(res["noslip"][0][near] - res["rest"][0][near]).max()
    assert viscous_rest > 0 and dace > 0.01 * viscous_rest     # (fluid-fluid pairs carry most of it)


def test_sps_tau_matches_reference():
    rng = np.random.default_rng(1)
    n = 50
    g = rng.normal(0, 2.0, (n, 6))
    rhop = 1000 + rng.normal(0, 5, n)
    kind = np.full(n, 3, np.int8)
    kind[:5] = 0
    smag, blin = sps_constants(0.01, 2)
    tau = np.zeros((n, 6))
    sps_tau(g, rhop, kind, n, smag, blin, tau)
    np.testing.assert_allclose(tau, sps_tau_np(g, rhop, kind, smag, blin), rtol=1e-12, atol=1e-20)
    assert smag == pytest.approx((2 / 3) * (0.12 * 0.01 / np.sqrt(2)) ** 2)


def test_pressure_gamma_fast_path():
    rhop = np.linspace(950, 1050, 11)
    p7 = np.zeros(11)
    p6 = np.zeros(11)
    compute_pressure(rhop, 11, 1000.0, 1e5, 7.0, p7)
    compute_pressure(rhop, 11, 1000.0, 1e5, 6.5, p6)
    np.testing.assert_allclose(p7, pressure_tait_np(rhop, 1000.0, 1e5, 7.0), rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(p6, pressure_tait_np(rhop, 1000.0, 1e5, 6.5), rtol=1e-12, atol=1e-9)


def test_uniform_lattice_has_no_net_pressure_force():
    """Inside a uniform lattice at constant pressure, the pressure term sums to zero by symmetry and
    the continuity term vanishes at rest: a physics check of the pass, independent of the reference."""
    dp = 0.01
    run = run_constants(dp, is2d=True, hswl=0.5)
    sc = derive_constants(run, Parameters())
    x = np.arange(30) * dp
    X, Z = np.meshgrid(x, x)
    pos = np.stack([X.ravel(), np.zeros(X.size), Z.ravel()], 1)
    n = len(pos)
    kind = np.full(n, 3, np.int8)
    rhop = np.full(n, 1001.0)
    vel = np.zeros((n, 3))
    order, grid = build_grid(pos, sc.kernelsize, pos.min(0), pos.max(0), is2d=True)
    pos = pos[order]
    out = InteractionOutputs(n)
    run_interaction(pos, vel, rhop, kind, np.zeros((n, 6)), n, grid, sc, out, tvisco=1, tdensity=1)
    inner = np.all((pos[:, [0, 2]] > 0.05) & (pos[:, [0, 2]] < 0.24), axis=1)
    assert inner.sum() > 100
    press = pressure_tait_np(1001.0, 1000.0, sc.b, 7.0)
    scale = 2 * press / 1001.0 ** 2 * sc.massfluid * abs(sc.bwen) * dp   # one neighbour's magnitude
    assert np.abs(out.ace[:n][inner]).max() < 1e-9 * scale
    assert np.abs(out.arhop[:n]).max() == 0.0
