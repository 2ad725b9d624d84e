"""Floating rigid bodies (pysphys.boundaries.floating): kernels against numpy, exact rigid kinematics (free fall,
spin), a body coming to rest on water, resume, and the XML path (gencase → solver, unsupported options)."""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pysphys.boundaries.floating import (FloatingBody, FtState, ft_accelerations, ft_place, ft_place_np, ft_sums,
                                         ft_sums_np, inertia_of, rotation_matrix)
from pysphys.case.model import Parameters
from pysphys.io import parts as io_parts
from pysphys.particles import KIND_FIXED, KIND_FLOATING, KIND_FLUID
from pysphys.simulation import simulate
from pysphys.testing import lattice_2d, make_particles, run_constants, tank_2d

ROOT = Path(__file__).resolve().parents[2]
EX03 = ROOT / "examples" / "inletoutlet" / "03_ReverseFlow" / "Case_Def.xml"


def _csv(path):
    lines = Path(path).read_text().splitlines()
    head = lines[0].split(";")
    rows = np.array([[float(v) for v in ln.split(";")] for ln in lines[1:]])
    return {h: rows[:, j] for j, h in enumerate(head)}


# ---------------------------------------------------------------------------------------------------------
# kernels
# ---------------------------------------------------------------------------------------------------------
def _random_bodies(rng, nbody=2, per=7):
    n = nbody * per + 5
    idp = rng.permutation(n).astype(np.int64)           # cell-sorted order: ids shuffled
    kind = np.full(n, KIND_FLUID, np.int8)
    idp0 = 3
    fl = (idp >= idp0) & (idp < idp0 + nbody * per)
    kind[fl] = KIND_FLOATING
    body = (np.arange(nbody * per) // per).astype(np.int32)
    dist0 = rng.normal(size=(nbody * per, 3))
    rot = np.array([rotation_matrix(rng.normal(size=3)) for _ in range(nbody)])
    return n, idp, kind, idp0, body, dist0, rot


def test_ft_sums_and_place_match_numpy():
    rng = np.random.default_rng(5)
    n, idp, kind, idp0, body, dist0, rot = _random_bodies(rng)
    fidx = np.flatnonzero(kind == KIND_FLOATING).astype(np.int64)
    acc = rng.normal(size=(len(fidx), 3))
    f, t = ft_sums(fidx, idp, acc, body, idp0, dist0, rot, 0.7, 2)
    f_np, t_np = ft_sums_np(fidx, idp, acc, body, idp0, dist0, rot, 0.7, 2)
    np.testing.assert_allclose(f, f_np, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(t, t_np, rtol=1e-13, atol=1e-13)
    center = rng.normal(size=(2, 3))
    fvel = rng.normal(size=(2, 3))
    fomega = rng.normal(size=(2, 3))
    pos = rng.normal(size=(n, 3))
    vel = rng.normal(size=(n, 3))
    p_np, v_np = ft_place_np(kind, idp, pos, vel, body, idp0, dist0, center, rot, fvel, fomega)
    bn = np.zeros((n, 3))
    nor0 = rng.normal(size=dist0.shape)
    ft_place(n, kind, idp, pos, vel, bn, body, idp0, dist0, nor0, center, rot, fvel, fomega, True)
    np.testing.assert_allclose(pos, p_np, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(vel, v_np, rtol=1e-13, atol=1e-13)
    j = idp[fidx] - idp0
    np.testing.assert_allclose(bn[fidx], np.einsum("kab,kb->ka", rot[body[j]], nor0[j]), atol=1e-13)
    assert np.all(bn[kind != KIND_FLOATING] == 0.0)


def test_rotation_matrix_is_the_rodrigues_rotation():
    r = rotation_matrix([0.0, 0.0, 0.5 * math.pi])
    np.testing.assert_allclose(r @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], atol=1e-15)
    rng = np.random.default_rng(1)
    th = rng.normal(size=3)
    r = rotation_matrix(th)
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-14)
    assert np.linalg.det(r) == pytest.approx(1.0, abs=1e-14)
    np.testing.assert_allclose(r @ th, th, atol=1e-14)          # the axis is fixed
    np.testing.assert_allclose(rotation_matrix(np.zeros(3)), np.eye(3))


def test_accelerations_force_over_mass_torque_over_inertia_and_dof():
    box = lattice_2d(0.0, 0.2, 0.0, 0.1, 0.02)
    c = box.mean(axis=0)
    inert = inertia_of(box, 0.4, c)
    b = FloatingBody(mkbound=0, mk=10, begin=0, count=len(box), massbody=0.4 * len(box), masspart=0.4,
                     center=tuple(c), inertia=tuple(inert.ravel()), translationdof=(1.0, 1.0, 0.0))
    st = FtState([b], 0, len(box))
    f = np.array([[2.0, 0.0, 5.0]])
    t = np.array([[0.0, 3.0, 0.0]])
    a, al = ft_accelerations(st, f, t, (0.0, 0.0, -9.81))
    assert a[0, 0] == pytest.approx(2.0 / st.mass[0])
    assert a[0, 2] == 0.0                                       # translationDOF z = 0
    assert al[0, 1] == pytest.approx(3.0 / inert[1, 1])
    # a rotated body: I = R I0 R^T, so a torque along a rotated principal axis gives T / I0 about it
    st.rot[0] = rotation_matrix([0.3, 0.0, 0.0])
    t2 = (st.rot[0] @ np.array([1.0, 0.0, 0.0]))[None, :] * 2.0
    _, al2 = ft_accelerations(st, np.zeros((1, 3)), t2, (0.0, 0.0, 0.0))
    # a rotation about the axis itself leaves it principal; about another axis it mixes I0's moments
    np.testing.assert_allclose(al2[0], t2[0] / inert[0, 0], rtol=1e-12, atol=1e-12)
    st.rot[0] = rotation_matrix([0.0, 0.0, 0.5 * math.pi])          # x -> y: a torque on y meets I0xx
    _, al3 = ft_accelerations(st, np.zeros((1, 3)), np.array([[0.0, 2.0, 0.0]]), (0.0, 0.0, 0.0))
    np.testing.assert_allclose(al3[0], [0.0, 2.0 / inert[0, 0], 0.0], rtol=1e-12, atol=1e-9)


# ---------------------------------------------------------------------------------------------------------
# rigid kinematics in the solver
# ---------------------------------------------------------------------------------------------------------
def _falling_box_case(step: int, omega=2.0, floor_to=1.0):
    dp = 0.02
    floor = lattice_2d(0, floor_to, 0, 0, dp)
    fluid = lattice_2d(dp, 0.2, dp, 0.06, dp)
    box = lattice_2d(0.6, 0.7, 0.6, 0.68, dp)
    bound = np.concatenate([floor, box])
    kind = np.concatenate([np.full(len(floor), KIND_FIXED), np.full(len(box), KIND_FLOATING)]).astype(np.int8)
    mk = np.concatenate([np.full(len(floor), 10), np.full(len(box), 11)]).astype(np.int32)
    run = run_constants(dp, hswl=0.1)
    parts = make_particles(bound, fluid, bound_kind=kind, bound_mk=mk)
    params = Parameters(StepAlgorithm=step, Kernel=2, ViscoTreatment=1, Visco=0.1, DensityDT=0)
    c = box.mean(axis=0)
    mp = 0.5 * run.massbound
    b = FloatingBody(mkbound=1, mk=11, begin=len(floor), count=len(box), massbody=mp * len(box), masspart=mp,
                     center=tuple(c), inertia=tuple(inertia_of(box, mp, c).ravel()), angularvelini=(0.0, omega, 0.0))
    dom = (np.array([-0.1, 0.0, -0.1]), np.array([1.1, 0.0, 1.0]))
    return parts, run, params, dom, b, box, c


def test_free_fall_and_spin_are_exact_with_the_symplectic_step(tmp_path):
    """Far from the fluid only gravity acts: the centre follows z0 − g t²/2 and the body turns at its initial
    ω about y, with the particles rigidly attached (Parts, FloatingMotion.csv)."""
    parts, run, params, dom, b, box, c = _falling_box_case(2)
    out = tmp_path / "ff"
    simulate(parts, run, params, str(out), domain=dom, tmax=0.3, tout=0.05, floatings=(b,))
    m = _csv(out / "FloatingMotion.csv")
    t = m["Time [s]"]
    assert len(t) == 7 and t[-1] >= 0.3
    np.testing.assert_allclose(m["Centerz [m]"], c[2] - 0.5 * 9.81 * t * t, atol=1e-10)
    np.testing.assert_allclose(m["Velz [m/s]"], -9.81 * t, atol=1e-10)
    np.testing.assert_allclose(m["Centerx [m]"], c[0], atol=1e-12)
    np.testing.assert_allclose(m["Omegay [rad/s]"], 2.0, atol=1e-12)
    assert np.all(m["FluidForcez [N]"] == 0.0)
    d0 = box - c
    for ip, path in io_parts.list_parts(str(out / "data")):
        pd = io_parts.read_part(path)
        sel = pd.kind == KIND_FLOATING
        q = np.asarray(pd.pos[sel], float)
        ti = pd.time
        rot = rotation_matrix([0.0, 2.0 * ti, 0.0])
        expect = np.array([c[0], 0.0, c[2] - 0.5 * 9.81 * ti * ti]) + d0 @ rot.T
        np.testing.assert_allclose(q, expect, atol=2e-6)       # Part positions are float32
        v = np.asarray(pd.vel[sel], float)
        w = np.array([0.0, 2.0, 0.0])
        np.testing.assert_allclose(v, np.array([0.0, 0.0, -9.81 * ti]) + np.cross(w, d0 @ rot.T), atol=2e-5)


def test_free_fall_with_the_verlet_step(tmp_path):
    """Verlet moves the centre with the old velocity (DualSPHysics' FtCalcForcesRes): first order in dt."""
    parts, run, params, dom, b, box, c = _falling_box_case(1, omega=0.0)
    out = tmp_path / "ffv"
    simulate(parts, run, params, str(out), domain=dom, tmax=0.3, tout=0.1, floatings=(b,))
    m = _csv(out / "FloatingMotion.csv")
    t = m["Time [s]"]
    np.testing.assert_allclose(m["Velz [m/s]"], -9.81 * t, atol=1e-9)     # V += dt g is exact
    drop = c[2] - m["Centerz [m]"]
    np.testing.assert_allclose(drop[1:], 0.5 * 9.81 * t[1:] ** 2, rtol=0.01)
    assert np.all(drop[1:] < 0.5 * 9.81 * t[1:] ** 2)          # the old velocity lags


# ---------------------------------------------------------------------------------------------------------
# a body on water
# ---------------------------------------------------------------------------------------------------------
def _tank_with_box(rel: float):
    dp = 0.02
    parts0, run, params, dom = tank_2d(dp, 40, 15, freeboard=12)
    n = parts0.n
    pos, kind, rhop = parts0.pos[:n], parts0.kind[:n], parts0.rhop[:n]
    box = lattice_2d(0.35, 0.43, 0.27, 0.35, dp)              # 5 × 5 particles, the bottom row 0.02 under water
    bnd = kind != KIND_FLUID
    fl = pos[~bnd]
    keep = np.min(np.linalg.norm(fl[:, None, :] - box[None, :, :], axis=2), axis=1) > 0.9 * dp
    bound = np.concatenate([pos[bnd], box])
    bk = np.concatenate([np.full(bnd.sum(), KIND_FIXED), np.full(len(box), KIND_FLOATING)]).astype(np.int8)
    bmk = np.concatenate([np.full(bnd.sum(), 10), np.full(len(box), 11)]).astype(np.int32)
    parts = make_particles(bound, fl[keep], bound_kind=bk, bound_mk=bmk, rhop_fluid=rhop[~bnd][keep],
                           rhop_bound=np.concatenate([rhop[bnd], np.full(len(box), run.rhop0)]))
    c = box.mean(axis=0)
    mp = run.massbound * rel
    b = FloatingBody(mkbound=1, mk=11, begin=int(bnd.sum()), count=len(box), massbody=mp * len(box), masspart=mp,
                     center=tuple(c), inertia=tuple(inertia_of(box, mp, c).ravel()))
    pmin, pmax = dom
    pmax = pmax.copy()
    pmax[2] += 0.2
    return parts, run, dataclasses.replace(params, StepAlgorithm=2), (pmin, pmax), b, dp


def test_box_of_half_the_density_of_water_comes_to_rest_afloat(tmp_path):
    """A 5 × 5-particle box (ρ = ρ0/2) released 1 dp shallower than its Archimedes draft: it bobs and comes to
    rest carried by the water — the fluid force equals its weight, it has stopped, and its draft (from the
    water's surface to the body's bottom, each dp/2 beyond its particles) is half its height within dp/2."""
    parts, run, params, dom, b, dp = _tank_with_box(0.5)
    out = tmp_path / "buoy"
    simulate(parts, run, params, str(out), domain=dom, tmax=1.5, tout=0.05, floatings=(b,))
    m = _csv(out / "FloatingMotion.csv")
    late = m["Time [s]"] >= 1.0 - 1e-9
    weight = b.massbody * 9.81
    assert np.mean(m["FluidForcez [N]"][late]) == pytest.approx(weight, rel=0.03)
    assert np.max(np.abs(m["Velz [m/s]"][late])) < 0.02
    assert np.max(np.abs(m["Velx [m/s]"][late])) < 0.02
    assert np.max(np.abs(m["Omegay [rad/s]"][late])) < 0.2
    pd = io_parts.read_part(io_parts.list_parts(str(out / "data"))[-1][1])
    fl = (pd.kind == KIND_FLUID) & ((pd.pos[:, 0] < 0.2) | (pd.pos[:, 0] > 0.6))
    surface = float(np.max(pd.pos[fl, 2])) + 0.5 * dp
    bottom = float(np.min(pd.pos[pd.kind == KIND_FLOATING, 2])) - 0.5 * dp
    assert surface - bottom == pytest.approx(0.5 * 5 * dp, abs=0.5 * dp)


def test_resume_with_a_floating_body_is_bit_exact(tmp_path):
    parts, run, params, dom, b, dp = _tank_with_box(0.5)
    kw = dict(domain=dom, tout=0.02, floatings=(b,))
    full = tmp_path / "full"
    simulate(parts, run, params, str(full), tmax=0.1, **kw)
    cut = tmp_path / "cut"
    simulate(_tank_with_box(0.5)[0], run, params, str(cut), tmax=0.06, **kw)
    simulate(_tank_with_box(0.5)[0], run, params, str(cut), tmax=0.1, resume=True, **kw)
    a = io_parts.read_part(io_parts.list_parts(str(full / "data"))[-1][1])
    z = io_parts.read_part(io_parts.list_parts(str(cut / "data"))[-1][1])
    assert a.time == z.time
    np.testing.assert_array_equal(a.pos, z.pos)
    np.testing.assert_array_equal(a.vel, z.vel)
    assert (full / "FloatingMotion.csv").read_text() == (cut / "FloatingMotion.csv").read_text()


# ---------------------------------------------------------------------------------------------------------
# the XML path
# ---------------------------------------------------------------------------------------------------------
def _cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "pysphys.cli.main", *map(str, args)], capture_output=True,
                          text=True, cwd=cwd)


def test_gencase_and_solver_run_a_case_with_a_floating_box(tmp_path):
    """03_ReverseFlow carries a floating box (relativeweight 0.5): gencase writes its mass, the solver moves it
    and writes FloatingMotion.csv."""
    case = tmp_path / "g" / "Case"
    r = _cli("gencase", EX03, case, "--dp", "0.1")
    assert r.returncode == 0, r.stderr
    from pysphys.case import load_case
    c = load_case(str(case) + ".xml")
    blk = [x for x in c.execution.particles.blocks if x.kind == "floating"]
    assert len(blk) == 1
    mass = blk[0].floating.child("massbody").value()
    assert mass == pytest.approx(0.5 * blk[0].count * c.execution.constants.massbound)
    out = tmp_path / "o"
    r = _cli("solver", case, out, "--tmax", "0.2", "--tout", "0.1")
    assert r.returncode == 0, r.stderr
    m = _csv(out / "FloatingMotion.csv")
    assert len(m["Time [s]"]) == 3
    assert m["Centerx [m]"][-1] > m["Centerx [m]"][0]          # the stream carries it downstream
    assert "Floatings" in (out / "Run.out").read_text()


def test_imposed_floating_velocity_through_the_xml_path(tmp_path):
    """03's body with <linearvel> (x 1 m/s from the start, z free): validate lists it, gencase and the solver
    run it, and the body moves at the imposed x velocity (FloatingMotion.csv)."""
    text = EX03.read_text().replace(
        '<floating mkbound="1" relativeweight="0.5" comment="a body half as dense as water" />',
        '<floating mkbound="1" relativeweight="0.5">\n                <linearvel>\n'
        '                    <vel time="0" x="0.2" y="0" z="none" />\n                </linearvel>\n            </floating>')
    assert "<linearvel>" in text
    xml = tmp_path / "Imp_Def.xml"
    xml.write_text(text)
    r = _cli("validate", xml)
    assert r.returncode == 0 and "linearvel" in r.stdout and "not supported" not in r.stdout
    case = tmp_path / "g" / "Case"
    r = _cli("gencase", xml, case, "--dp", "0.1")
    assert r.returncode == 0, r.stderr
    r = _cli("solver", case, tmp_path / "o", "--tmax", "0.1")
    assert r.returncode == 0, r.stderr
    m = _csv(tmp_path / "o" / "FloatingMotion.csv")
    assert len(m["Time [s]"]) >= 2
    np.testing.assert_allclose(m["Velx [m/s]"][1:], 0.2, atol=1e-12)
    # from the first step on the centre moves at 0.2 m/s (the first step starts from the body's initial rest)
    dx, dt = np.diff(m["Centerx [m]"]), np.diff(m["Time [s]"])
    np.testing.assert_allclose(dx[1:], 0.2 * dt[1:], rtol=0, atol=1e-6)
    assert 0.95 * 0.2 * dt[0] < dx[0] < 0.2 * dt[0]


def test_ft_table_value_follows_jlinearvalue_special_values():
    """none (NaN) starts a free interval; the row before a none holds its value; linear otherwise; the end rows
    outside the table; at a row's time, that row (the first of duplicates)."""
    from pysphys.boundaries.floating import ft_table_value
    nan = math.nan
    table = ((0.0, 1.0, 2.0, 2.0, 3.0), ((nan, 0, 0), (0.0, 0, 0), (0.3, 0, nan), (0.0, 1, 0), (nan, 2, 0)))
    val = lambda t: ft_table_value(t, table)  # noqa: E731
    assert np.isnan(val(0.5)[0]) and val(0.5)[1] == 0.0
    np.testing.assert_allclose(val(1.5), [0.15, 0, 0])
    np.testing.assert_allclose(val(2.0), [0.3, 0, nan])                  # the first row at t = 2
    np.testing.assert_allclose(val(2.5), [0.0, 1.5, 0])                  # x: before a none, held; y linear
    assert np.isnan(val(7.0)[0]) and val(7.0)[1] == 2.0 and np.isnan(val(-1.0)[0])


def test_imposed_velocity_stops_and_releases_a_falling_body(tmp_path):
    """A body in free fall, vz imposed 0 from 0.1 s to 0.2 s (none before and after, DualSPHysics' CaseMotionFloating
    pattern): it falls, stops and hangs there, then falls again from rest; x and the spin stay free."""
    parts, run, params, dom, b, box, c = _falling_box_case(2)
    nan = math.nan
    lin = ((0.0, 0.1, 0.2, 0.2), ((nan, nan, nan), (nan, nan, 0.0), (nan, nan, 0.0), (nan, nan, nan)))
    b = dataclasses.replace(b, linearvel=lin)
    out = tmp_path / "imp"
    simulate(parts, run, params, str(out), domain=dom, tmax=0.3, tout=0.025, floatings=(b,))
    m = _csv(out / "FloatingMotion.csv")
    t, z, vz = m["Time [s]"], m["Centerz [m]"], m["Velz [m/s]"]
    dt = 2e-3                                                            # about the step here: the switch lag
    free = t < 0.1 - dt
    np.testing.assert_allclose(vz[free], -9.81 * t[free], atol=1e-10)
    held = (t > 0.1 + dt) & (t < 0.2 - dt)
    assert held.sum() >= 3
    np.testing.assert_allclose(vz[held], 0.0, atol=1e-12)
    assert np.ptp(z[held]) < 1e-12 and z[held][0] == pytest.approx(c[2] - 0.5 * 9.81 * 0.1 ** 2, abs=0.03 * 0.049)
    late = t > 0.2 + dt
    assert np.all(np.diff(vz[late]) < 0) and vz[-1] == pytest.approx(-9.81 * 0.1, rel=0.05)
    np.testing.assert_allclose(m["Omegay [rad/s]"], 2.0, atol=1e-12)


def test_external_forces_hold_a_body_and_spin_it(tmp_path):
    """<linearforce> = M g upwards holds a body against gravity exactly; <angularforce> T about y spins it at
    ω̇ = T / I_yy."""
    parts, run, params, dom, b, box, c = _falling_box_case(2, omega=0.0)
    Iyy = np.reshape(b.inertia, (3, 3))[1, 1]
    f = ((0.0, 1.0), ((0.0, 0.0, b.massbody * 9.81),) * 2)
    tq = ((0.0, 1.0), ((0.0, 0.5 * Iyy, 0.0),) * 2)
    b = dataclasses.replace(b, linearforce=f, angularforce=tq)
    out = tmp_path / "ext"
    simulate(parts, run, params, str(out), domain=dom, tmax=0.2, tout=0.05, floatings=(b,))
    m = _csv(out / "FloatingMotion.csv")
    t = m["Time [s]"]
    np.testing.assert_allclose(m["Centerz [m]"], c[2], atol=1e-12)
    np.testing.assert_allclose(m["Velz [m/s]"], 0.0, atol=1e-12)
    np.testing.assert_allclose(m["Omegay [rad/s]"], 0.5 * t, atol=1e-10)


def test_heavy_box_sinks_and_rests_on_the_bed(tmp_path):
    """A box twice as dense as water sinks through the tank and lands on the DBC bed: the floating–wall pairs
    (densities rising on contact, the walls' pressure on the body) stop it there instead of letting it pass
    through; at rest (it lands near 0.95 s) the bed and the fluid together carry its weight (WallForce +
    FluidForce = weight; the fluid force turns downward once the water under the body is squeezed out)."""
    parts, run, params, dom, b, dp = _tank_with_box(2.0)
    out = tmp_path / "sink"
    simulate(parts, run, params, str(out), domain=dom, tmax=1.5, tout=0.05, floatings=(b,))
    m = _csv(out / "FloatingMotion.csv")
    late = m["Time [s]"] >= 1.25 - 1e-9
    z0 = m["Centerz [m]"][0]
    assert z0 - m["Centerz [m]"][-1] > 0.15                  # it went down ...
    bottom = np.min(m["Centerz [m]"]) - 2 * dp                  # the lowest row of its 5 × 5 particles
    assert bottom > 0.0                                         # ... and never into the bed (top row z = −dp/2)
    assert np.max(np.abs(m["Velz [m/s]"][late])) < 0.05
    support = m["FluidForcez [N]"][late] + m["WallForcez [N]"][late]
    assert np.mean(support) == pytest.approx(b.massbody * 9.81, rel=0.05)
    assert np.mean(m["WallForcez [N]"][late]) > 0.5 * b.massbody * 9.81


def test_a_body_leaving_the_domain_stops_the_run_with_its_last_state_saved(tmp_path):
    parts, run, params, dom, b, box, c = _falling_box_case(2, omega=0.0, floor_to=0.4)   # nothing under the box
    out = tmp_path / "out"
    s = simulate(parts, run, params, str(out), domain=dom, tmax=1.0, tout=0.1, floatings=(b,))
    assert s.stopped == "floatingout"
    t_exit = math.sqrt(2 * (0.6 + 0.1) / 9.81)    # its lowest row (z = 0.6) reaches the domain's bottom (-0.1)
    assert s.time == pytest.approx(t_exit, abs=2e-3)
    last = io_parts.read_part(io_parts.list_parts(str(out / "data"))[-1][1])
    assert last.time == pytest.approx(s.time)


def _box3d_in_air(**bodykw):
    dp = 0.05
    run = run_constants(dp, is2d=False, hswl=0.1)
    g = np.arange(3) * dp
    box = np.array([[0.5 + x, 0.5 + y, 0.5 + z] for x in g for y in g for z in g])
    fluid = np.array([[0.0 + x, 0.0 + y, 0.0 + z] for x in g for y in g for z in g])   # far away
    kind = np.full(len(box), KIND_FLOATING, np.int8)
    parts = make_particles(box, fluid, bound_kind=kind, bound_mk=np.full(len(box), 11, np.int32))
    params = Parameters(StepAlgorithm=2, Kernel=2, ViscoTreatment=1, Visco=0.1, DensityDT=0, **bodykw.pop("params", {}))
    c = box.mean(axis=0)
    mp = run.massbound
    b = FloatingBody(mkbound=1, mk=11, begin=0, count=len(box), massbody=mp * len(box), masspart=mp, center=tuple(c),
                     inertia=tuple(inertia_of(box, mp, c).ravel()), **bodykw)
    dom = (np.array([-0.2, -0.2, -0.2]), np.array([1.2, 1.2, 1.2]))
    return parts, run, params, dom, b, c


def test_blocked_dof_hold_in_3d_initial_velocities_included(tmp_path):
    """translationDOF z = 0 keeps the body at its height against gravity and against linearvelini z; rotationDOF
    x = 0 removes angularvelini x (DualSPHysics' FtApplyConstraints on accelerations and velocities)."""
    parts, run, params, dom, b, c = _box3d_in_air(linearvelini=(0.5, 0.0, 1.0), angularvelini=(2.0, 0.0, 1.0),
                                                  translationdof=(1.0, 1.0, 0.0), rotationdof=(0.0, 1.0, 1.0))
    out = tmp_path / "dof"
    simulate(parts, run, params, str(out), domain=dom, tmax=0.2, tout=0.1, floatings=(b,))
    m = _csv(out / "FloatingMotion.csv")
    t = m["Time [s]"]
    np.testing.assert_allclose(m["Centerz [m]"], c[2], atol=1e-12)
    np.testing.assert_allclose(m["Centerx [m]"], c[0] + 0.5 * t, atol=1e-10)
    np.testing.assert_allclose(m["Omegax [rad/s]"], 0.0, atol=1e-12)
    np.testing.assert_allclose(m["Omegaz [rad/s]"], 1.0, atol=1e-9)    # the free axis keeps its spin


def test_ftpause_freezes_the_body_and_its_initial_velocity_starts_after(tmp_path):
    parts, run, params, dom, b, c = _box3d_in_air(linearvelini=(0.5, 0.0, 0.0), params={"FtPause": 0.1})
    out = tmp_path / "pause"
    simulate(parts, run, params, str(out), domain=dom, tmax=0.2, tout=0.05, floatings=(b,))
    m = _csv(out / "FloatingMotion.csv")
    t = m["Time [s]"]
    held = t < 0.1 - 1e-9
    np.testing.assert_allclose(m["Centerx [m]"][held], c[0], atol=1e-12)
    np.testing.assert_allclose(m["Centerz [m]"][held], c[2], atol=1e-12)
    first = io_parts.read_part(io_parts.list_parts(str(out / "data"))[1][1])      # t = 0.05: frozen, v = 0
    assert np.all(np.asarray(first.vel)[first.kind == KIND_FLOATING] == 0.0)
    tm = t[-1] - 0.1                                       # moving since the pause ended (within one step)
    assert m["Centerx [m]"][-1] - c[0] == pytest.approx(0.5 * tm, abs=0.5 * 2e-3)
    assert c[2] - m["Centerz [m]"][-1] == pytest.approx(0.5 * 9.81 * tm * tm, abs=0.01)


def test_one_floating_for_several_mkbound_with_a_center_is_refused(tmp_path):
    text = EX03.read_text().replace(
        '<floating mkbound="1" relativeweight="0.5" comment="a body half as dense as water" />',
        '<floating mkbound="1-2" relativeweight="0.5">\n                <center x="0" y="0" z="1" />\n'
        '            </floating>')
    xml = tmp_path / "Bad_Def.xml"
    xml.write_text(text)
    r = _cli("gencase", xml, tmp_path / "g" / "Case", "--dp", "0.1")
    assert r.returncode != 0 and "Traceback" not in r.stderr
    err = [ln for ln in r.stderr.strip().splitlines() if "several mkbound" in ln]
    assert len(err) == 1 and "Bad_Def.xml:" in err[0], r.stderr


@pytest.mark.parametrize("tkernel,tvisco", [(2, 1), (1, 1), (2, 3), (2, 2)])
def test_the_body_gets_exactly_the_reaction_of_what_the_fluid_feels_from_it(tkernel, tvisco):
    """Σ_fluid m (a_with − a_without the body) = −F_body (pressure, tensile, artificial/laminar viscosity with
    ViscoBoundFactor, SPS): the exchange conserves momentum to rounding."""
    from pysphys.constants import derive_constants
    from pysphys.neighbours import build_grid
    from pysphys.physics.bodyforce import boundary_ace
    from pysphys.physics.interaction import InteractionOutputs, run_interaction
    rng = np.random.default_rng(7)
    dp = 0.02
    run = run_constants(dp, is2d=True, hswl=0.3)
    lo, hi = np.array([0.0, 0.0, 0.0]), np.array([0.3, 0.0, 0.24])
    pos = lo + rng.random((300, 3)) * (hi - lo)
    kind = np.full(300, KIND_FLUID, np.int8)
    kind[(np.abs(pos[:, 0] - 0.15) < 0.04) & (np.abs(pos[:, 2] - 0.12) < 0.04)] = KIND_FLOATING
    vel = rng.normal(0, 0.3, (300, 3))
    vel[:, 1] = 0.0
    rhop = 1000.0 + rng.normal(0, 4.0, 300)
    tau = rng.normal(0, 1e-3, (300, 6))
    tau[kind != KIND_FLUID] = 0.0
    params = Parameters(Kernel=tkernel, ViscoTreatment=tvisco, Visco=0.05 if tvisco == 1 else 1e-3,
                        ViscoBoundFactor=0.7)
    sc = derive_constants(run, params)

    def fluid_force(sel):
        p, v, r, k, t = pos[sel], vel[sel], rhop[sel], kind[sel], tau[sel]
        order, grid = build_grid(p, sc.kernelsize, lo, hi, (False,) * 3, None, is2d=True)
        p, v, r, k, t = p[order], v[order], r[order], k[order], t[order]
        out = InteractionOutputs(len(p))
        run_interaction(p, v, r, k, t, len(p), grid, sc, out, tvisco=tvisco, tdensity=0)
        f = sc.massfluid * out.ace[:len(p)][k == KIND_FLUID].sum(axis=0)
        return f, (p, v, r, k, t, grid, out)

    f_with, (p, v, r, k, t, grid, out) = fluid_force(np.ones(300, bool))
    f_without, _ = fluid_force(kind == KIND_FLUID)
    fidx = np.flatnonzero(k == KIND_FLOATING).astype(np.int64)
    acc = boundary_ace(p, v, r, out.press, np.where(k == KIND_FLUID, sc.massfluid, 0.0), fidx, t, grid.posmin,
                       grid.cellsize, grid.ncells, grid.cellbegin, grid.periodic, grid.period, sc.kernel, sc.h,
                       sc.kernelsize2, sc.awen, sc.bwen, sc.cubic_a1, sc.cubic_d1, sc.eta2, sc.cs0, tvisco,
                       sc.visco * sc.viscoboundfactor)
    acc[:, 1] = 0.0                                 # 2-D, as the solver's _ft_forces and the fluid's a_y = 0
    f_body = sc.massbound * acc.sum(axis=0)
    assert np.linalg.norm(f_body) > 1.0
    np.testing.assert_allclose(f_with - f_without, -f_body, rtol=1e-9, atol=1e-9 * np.linalg.norm(f_body))


def test_a_body_reaching_into_an_inlet_buffer_is_reported_once(tmp_path):
    xml = tmp_path / "Zone_Def.xml"
    xml.write_text(EX03.read_text().replace('FX0="-2.7"', 'FX0="-4.3"'))    # the box overlaps the left buffer
    case = tmp_path / "g" / "Case"
    assert _cli("gencase", xml, case, "--dp", "0.1").returncode == 0
    r = _cli("solver", case, tmp_path / "o", "--tmax", "0.1", "--tout", "0.05")
    assert r.returncode == 0, r.stderr
    lines = [ln for ln in r.stderr.splitlines() if "reaches into inlet/outlet zone 0" in ln]
    assert len(lines) == 1 and "mk 11" in lines[0]
    ok = _cli("gencase", EX03, tmp_path / "g2" / "Case", "--dp", "0.1")
    assert ok.returncode == 0
    r = _cli("solver", tmp_path / "g2" / "Case", tmp_path / "o3", "--tmax", "0.05", "--tout", "0.05")
    assert "reaches into" not in r.stderr                     # the example's box starts clear of both zones


def test_two_bodies_collide_and_bounce_off_without_passing_through(tmp_path):
    """Two equal boxes in the air (no gravity) fly at each other at ±0.5 m/s: the floating–floating DBC pairs
    (their densities rise, their pressure pushes them apart) stop them before they overlap, and the pair's
    momentum is conserved (equal and opposite pair forces)."""
    dp = 0.02
    run = run_constants(dp, hswl=0.1, gravity=(0.0, 0.0, 0.0), speedsound=20.0)
    a = lattice_2d(0.3, 0.38, 0.5, 0.58, dp)
    b = lattice_2d(0.5, 0.58, 0.5, 0.58, dp)
    fluid = lattice_2d(0.0, 0.06, 0.0, 0.06, dp)              # a few fluid particles far away
    bound = np.concatenate([a, b])
    kind = np.full(len(bound), KIND_FLOATING, np.int8)
    mk = np.concatenate([np.full(len(a), 11), np.full(len(b), 12)]).astype(np.int32)
    parts = make_particles(bound, fluid, bound_kind=kind, bound_mk=mk)
    params = Parameters(StepAlgorithm=2, Kernel=2, ViscoTreatment=1, Visco=0.1, DensityDT=0)
    mp = run.massbound
    bodies = []
    for i, (box, v) in enumerate(((a, 0.5), (b, -0.5))):
        c = box.mean(axis=0)
        bodies.append(FloatingBody(mkbound=1 + i, mk=11 + i, begin=i * len(a), count=len(box),
                                   massbody=mp * len(box), masspart=mp, center=tuple(c),
                                   inertia=tuple(inertia_of(box, mp, c).ravel()), linearvelini=(v, 0.0, 0.0)))
    dom = (np.array([-0.1, 0.0, -0.1]), np.array([1.0, 0.0, 1.0]))
    out = tmp_path / "hit"
    simulate(parts, run, params, str(out), domain=dom, tmax=0.4, tout=0.01, floatings=tuple(bodies))
    m = _csv(out / "FloatingMotion.csv")
    v1 = m["Velx [m/s]"][m["Mk"] == 11]
    v2 = m["Velx [m/s]"][m["Mk"] == 12]
    np.testing.assert_allclose(v1 + v2, 0.0, atol=1e-9)        # momentum of the pair
    assert v1[-1] < 0.0 < v2[-1]                                 # they bounced
    gap = []
    for ip, path in io_parts.list_parts(str(out / "data")):
        pd = io_parts.read_part(path)
        pa = pd.pos[pd.mk == 11]
        pb = pd.pos[pd.mk == 12]
        gap.append(float(np.min(pb[:, 0]) - np.max(pa[:, 0])))
    assert min(gap) > 0.5 * dp                                   # never overlapping


def test_imposed_tables_from_files_missing_components_and_the_dof(tmp_path):
    """<linearvel file=> through gencase (the file is copied), a <vel> without z is free in z (DualSPHysics reads
    a missing component as none), and in 2-D an imposed y velocity stays 0 (the DOF win)."""
    text = EX03.read_text().replace(
        '<floating mkbound="1" relativeweight="0.5" comment="a body half as dense as water" />',
        '<floating mkbound="1" relativeweight="0.5">\n                <linearvel file="imposed.csv"/>\n'
        '            </floating>')
    (tmp_path / "imposed.csv").write_text("time;x;y;z\n0;0.2;1;none\n1;0.2;1;none\n")
    xml = tmp_path / "F_Def.xml"
    xml.write_text(text)
    r = _cli("gencase", xml, tmp_path / "g" / "Case", "--dp", "0.1")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "g" / "imposed.csv").exists()
    r = _cli("solver", tmp_path / "g" / "Case", tmp_path / "o", "--tmax", "0.1")
    assert r.returncode == 0, r.stderr
    m = _csv(tmp_path / "o" / "FloatingMotion.csv")
    np.testing.assert_allclose(m["Velx [m/s]"][1:], 0.2, atol=1e-12)
    np.testing.assert_array_equal(m["Vely [m/s]"], 0.0)
    np.testing.assert_array_equal(m["Centery [m]"], m["Centery [m]"][0])
    assert np.any(m["Velz [m/s]"][1:] != 0.0)                      # z stays free
    from pysphys.case.model import Node
    from pysphys.boundaries.floating import _ft_table
    node = Node("linearvel", {}, (Node("vel", {"time": "0", "x": "1"}, (), "", 3, "f.xml"),), "", 2, "f.xml")
    times, rows = _ft_table(node, "linearvel", None)
    assert rows[0][0] == 1.0 and math.isnan(rows[0][1]) and math.isnan(rows[0][2])
