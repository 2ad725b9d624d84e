"""DEM contact of floating bodies (RigidAlgorithm 2, DualSPHysics' InteractionForcesDEM): the materials of
<properties> (links, propertyfile, user overrides, the first property by name, refusals), the pair force against
a hand computation and numba against numpy, a box resting on a floor at the Hertz overlap, a dropped box
bouncing (and passing through the floor without contact, RigidAlgorithm 0), and the XML path."""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pysphys.boundaries.floating import FloatingBody, inertia_of
from pysphys.case.model import Parameters
from pysphys.case.properties import DemMaterial
from pysphys.particles import KIND_FIXED, KIND_FLOATING, KIND_FLUID
from pysphys.physics.dem import dem_ace, dem_ace_np, dem_pair
from pysphys.testing import lattice_2d, make_particles, run_constants

sys.path.insert(0, str(Path(__file__).parent))
from test_floating import _csv  # noqa: E402


# ---------------------------------------------------------------------------------------------------------
# the pair force
# ---------------------------------------------------------------------------------------------------------
def test_pair_force_by_hand():
    """A floating particle 0.9 dp above a wall particle, approaching at 0.1 m/s and sliding at 0.05 m/s."""
    dp, m1, mp1 = 0.02, 5.0, 0.2
    tau = (1 - 0.3 ** 2) / 1e7
    ax, ay, az, rate = dem_pair(0.0, 0.0, 0.9 * dp, 0.05, 0.0, -0.1, m1, 0.0, False, tau, tau, 0.5, 0.7, 0.4, 0.2,
                                mp1, dp, 1e-4)
    meff, kn = m1 / 2, 4 / (3 * 2 * tau) * math.sqrt(dp / 4)
    e = 0.6
    gn = -2 * math.log(e) * math.sqrt(meff * kn) / math.sqrt(math.pi + math.log(e) ** 2)
    over = 0.1 * dp
    fn = kn * over ** 1.5 - gn * over ** 0.25 * (-0.1)
    ft = min(0.3 * fn * math.tanh(8 * 0.05), (kn * 1e-4 - gn) * 0.05 / 3.5)
    assert az == pytest.approx(fn / mp1, rel=1e-12) and ax == pytest.approx(ft / mp1, rel=1e-12) and ay == 0.0
    assert ft < 0                                      # here the friction opposes the sliding
    assert rate == pytest.approx((8 / 3.21) * (kn / meff) ** 0.4 * 0.1 ** 0.2, rel=1e-12)
    # out of contact (r > dp): no force, the rate still counts
    ax, ay, az, rate = dem_pair(0.0, 0.0, 1.2 * dp, 0.0, 0.0, -0.1, m1, 0.0, False, tau, tau, 0.5, 0.7, 0.4, 0.2,
                                mp1, dp, 1e-4)
    assert (ax, ay, az) == (0.0, 0.0, 0.0) and rate > 0


def test_numba_matches_numpy_reference():
    rng = np.random.default_rng(11)
    dp = 0.02
    pos = np.vstack([lattice_2d(0, 0.3, 0, 0, dp), lattice_2d(0.1, 0.2, 0.019, 0.08, dp) + [0, 0, 0.0003],
                     lattice_2d(0.12, 0.22, 0.1, 0.15, dp) + [0.003, 0, -0.004]])
    n = len(pos)
    nf0 = len(lattice_2d(0, 0.3, 0, 0, dp))
    nb1 = len(lattice_2d(0.1, 0.2, 0.019, 0.08, dp))
    kind = np.full(n, KIND_FLOATING, np.int8)
    kind[:nf0] = KIND_FIXED
    mk = np.full(n, 12, np.int32)
    mk[:nf0] = 10
    mk[nf0:nf0 + nb1] = 11
    vel = rng.normal(scale=0.1, size=(n, 3))
    vel[:, 1] = 0.0
    size = 13
    body = np.full(size, -1, np.int64)
    body[[10, 11, 12]] = [0, 1, 1]
    mass = np.zeros(size)
    mass[[11, 12]] = [3.0, 2.0]
    massp = np.zeros(size)
    massp[[10, 11, 12]] = [0.4, 0.1, 0.08]
    tau = np.zeros(size)
    tau[[10, 11, 12]] = [1e-7, 2e-7, 1.5e-7]
    rest = np.ones(size)
    rest[[10, 11, 12]] = [0.8, 0.6, 0.5]
    mu = np.zeros(size)
    mu[[10, 11, 12]] = [0.45, 0.3, 0.2]
    from pysphys.neighbours import build_grid
    h = dp * math.sqrt(2)
    pmin, pmax = pos.min(axis=0) - 0.1, pos.max(axis=0) + 0.1
    pmin[1] = pmax[1] = 0.0
    order, grid = build_grid(pos, 2 * h, pmin, pmax, np.zeros(3, np.bool_), None, is2d=True)
    pos, vel, kind, mk = pos[order], vel[order], kind[order], mk[order]
    fidx = np.flatnonzero(kind == KIND_FLOATING).astype(np.int64)
    a, r = dem_ace(fidx, pos, vel, kind, mk, body, mass, massp, tau, rest, mu, grid.posmin, grid.cellsize,
                   grid.ncells, grid.cellbegin, grid.periodic, grid.period, (2 * h) ** 2, dp, 2e-4)
    b, rb = dem_ace_np(fidx, pos, vel, kind, mk, body, mass, massp, tau, rest, mu, (2 * h) ** 2, dp, 2e-4)
    np.testing.assert_allclose(a, b, rtol=1e-11, atol=1e-9)
    np.testing.assert_allclose(r, rb, rtol=1e-11, atol=1e-12)
    assert np.count_nonzero(np.any(a != 0, axis=1)) >= 10         # contacts with the floor and between bodies


# ---------------------------------------------------------------------------------------------------------
# runs
# ---------------------------------------------------------------------------------------------------------
MAT = DemMaterial(young=1e7, poisson=0.3, restitu=0.5, kfric=0.4)


def _box_on_floor(gap: float, rigid: int = 2, restitu: float = 0.5):
    """A 5 × 5 floating box (dp 0.02, half the density of water) whose bottom row is ``gap`` above the line of a
    fixed floor (x aligned with it), and a patch of still water far away."""
    dp = 0.02
    floor = lattice_2d(0.0, 1.0, 0.0, 0.0, dp)
    box = lattice_2d(0.4, 0.48, dp + gap, 5 * dp + gap, dp)
    fluid = lattice_2d(0.86, 0.98, dp, 0.05, dp)
    bound = np.concatenate([floor, box])
    kind = np.concatenate([np.full(len(floor), KIND_FIXED), np.full(len(box), KIND_FLOATING)]).astype(np.int8)
    mk = np.concatenate([np.full(len(floor), 10), np.full(len(box), 11)]).astype(np.int32)
    run = run_constants(dp, hswl=0.1)
    parts = make_particles(bound, fluid, bound_kind=kind, bound_mk=mk)
    params = Parameters(StepAlgorithm=2, Kernel=2, ViscoTreatment=1, Visco=0.1, DensityDT=0, RigidAlgorithm=rigid)
    c = box.mean(axis=0)
    mp = 0.5 * run.massbound
    b = FloatingBody(mkbound=1, mk=11, begin=len(floor), count=len(box), massbody=mp * len(box), masspart=mp,
                     center=tuple(c), inertia=tuple(inertia_of(box, mp, c).ravel()))
    dom = (np.array([-0.1, 0.0, -0.3]), np.array([1.1, 0.0, 1.0]))
    mats = {10: MAT, 11: dataclasses.replace(MAT, restitu=restitu)}
    return parts, run, params, dom, b, c, mats


def test_a_box_rests_on_the_floor_at_the_hertz_overlap(tmp_path):
    """Five contacts carry the weight: 5 kn δ^1.5 = M g, δ = (M g / (5 kn))^(2/3) ≈ 0.71 mm (E 1e7 Pa): the box
    settles that far below first contact."""
    from pysphys.simulation import simulate
    parts, run, params, dom, b, c, mats = _box_on_floor(0.0)
    out = tmp_path / "rest"
    simulate(parts, run, params, str(out), domain=dom, tmax=0.4, tout=0.05, floatings=(b,), dem_materials=mats)
    m = _csv(out / "FloatingMotion.csv")
    tau = (1 - 0.3 ** 2) / 1e7
    kn = 4 / (3 * 2 * tau) * math.sqrt(0.02 / 4)
    delta = (b.massbody * 9.81 / (5 * kn)) ** (2 / 3)
    sink = c[2] - m["Centerz [m]"]
    assert sink[-1] == pytest.approx(delta, rel=0.02)
    assert abs(m["Velz [m/s]"][-1]) < 2e-3 and np.all(np.abs(m["Centerx [m]"] - c[0]) < 1e-9)


def test_a_dropped_box_bounces_and_without_contact_falls_through(tmp_path):
    """Dropped from 2 cm: with DEM it comes back up (a rebound below the impact speed, less for a lower
    restitution); with RigidAlgorithm 0 (collision-free) it falls through the floor."""
    from pysphys.simulation import simulate

    def run(rigid, restitu, name):
        parts, rc, params, dom, b, c, mats = _box_on_floor(0.02, rigid, restitu)
        out = tmp_path / name
        simulate(parts, rc, params, str(out), domain=dom, tmax=0.12, tout=0.002, floatings=(b,),
                 dem_materials=mats if rigid == 2 else None)
        return _csv(out / "FloatingMotion.csv"), c

    hits = {}
    for e in (0.9, 0.3):
        m, c = run(2, e, f"e{e}")
        vz = m["Velz [m/s]"]
        vin, vout = -vz.min(), vz.max()
        assert vin == pytest.approx(math.sqrt(2 * 9.81 * 0.02), rel=0.05)
        assert 0.05 * vin < vout < vin
        hits[e] = vout / vin
    assert hits[0.9] > hits[0.3] + 0.2
    m, c = run(0, 0.5, "free")
    assert m["Centerz [m]"].min() < c[2] - 0.05 and m["Velz [m/s]"].max() <= 0.0


MATERIALS = """<?xml version="1.0" encoding="UTF-8" ?>
<materials>
    <property name="rubber">
        <Young_Modulus value="1e7" /><PoissonRatio value="0.3" />
        <Restitution_Coefficient value="0.5" /><Kfric value="0.4" />
    </property>
    <property name="concrete">
        <Young_Modulus value="3e10" /><PoissonRatio value="0.2" />
        <Restitution_Coefficient value="0.8" /><Kfric value="0.6" />
    </property>
</materials>
"""


def _dem_def(props: str) -> str:
    return f"""<?xml version="1.0" encoding="UTF-8" ?>
<case><casedef>
  <constantsdef><gravity x="0" y="0" z="-9.81"/><rhop0 value="1000"/><hswl value="0" auto="true"/>
    <gamma value="7"/><speedsystem value="0" auto="true"/><coefsound value="20"/><speedsound value="0" auto="true"/>
    <coefh value="1.0"/><cflnumber value="0.2"/></constantsdef>
  <mkconfig boundcount="240" fluidcount="9"/>
  <geometry><definition dp="0.02"><pointmin x="-0.1" y="0" z="-0.1"/><pointmax x="1.1" y="0" z="0.6"/></definition>
    <commands><mainlist>
      <setmkbound mk="0"/><drawbox><boxfill>bottom | left | right</boxfill><point x="0" y="0" z="0"/>
        <size x="1" y="0" z="0.5"/></drawbox>
      <setmkbound mk="1"/><drawbox><boxfill>solid</boxfill><point x="0.4" y="0" z="0.1"/>
        <size x="0.08" y="0" z="0.08"/></drawbox>
      <setmkfluid mk="0"/><drawbox><boxfill>solid</boxfill><point x="0.8" y="0" z="0.02"/>
        <size x="0.16" y="0" z="0.04"/></drawbox>
    </mainlist></commands></geometry>
  <floatings><floating mkbound="1" relativeweight="0.5" property="rubber"/></floatings>
  {props}
  </casedef>
  <execution><parameters><parameter key="StepAlgorithm" value="2"/><parameter key="Visco" value="0.1"/>
    <parameter key="RigidAlgorithm" value="2"/><parameter key="TimeMax" value="0.15"/>
    <parameter key="TimeOut" value="0.05"/></parameters></execution></case>"""


def test_materials_from_properties(tmp_path):
    """Links by mkbound, the floating's property=, a propertyfile, the user restitution override, and the
    first property by name winning when two give the same value."""
    from pysphys.case import load_case
    from pysphys.case.properties import dem_materials
    from pysphys.gencase import run_gencase
    (tmp_path / "mats.xml").write_text(MATERIALS)
    props = """<properties><propertyfile file="mats.xml" path="materials"/>
      <property name="aa_user" Restitution_Coefficient_User="0.65"/>
      <links><link mkbound="0" property="concrete + aa_user"/></links></properties>"""
    (tmp_path / "D_Def.xml").write_text(_dem_def(props))
    run_gencase(str(tmp_path / "D_Def.xml"), str(tmp_path / "out" / "D"))
    assert (tmp_path / "out" / "mats.xml").exists()                  # gencase copies the property file
    case = load_case(str(tmp_path / "out" / "D.xml"))
    mats = dem_materials(case.properties, case.floatings, case.directory, case.execution.particles, "D.xml")
    wall, body = mats[10], mats[11]
    assert (wall.young, wall.poisson, wall.restitu, wall.kfric) == (3e10, 0.2, 0.65, 0.6)
    assert (body.young, body.restitu, body.names) == (1e7, 0.5, "rubber")
    # a wall with no property is refused, naming it, at gencase (at the RigidAlgorithm parameter's line)
    (tmp_path / "E_Def.xml").write_text(_dem_def('<properties><propertyfile file="mats.xml" path="materials"/>'
                                                 '</properties>'))
    from pysphys.errors import CaseError
    with pytest.raises(CaseError, match=r"object mk=10 \(mkbound=0\) has no valid Kfric") as e:
        run_gencase(str(tmp_path / "E_Def.xml"), str(tmp_path / "out2" / "E"))
    assert e.value.line is not None
    (tmp_path / "F_Def.xml").write_text(_dem_def('<properties><links><link mkbound="0" property="steel"/></links>'
                                                 '</properties>'))
    with pytest.raises(CaseError, match="property 'steel' not found"):     # gencase checks the links
        run_gencase(str(tmp_path / "F_Def.xml"), str(tmp_path / "out3" / "F"))


def test_dem_case_through_gencase_and_solver(tmp_path):
    (tmp_path / "mats.xml").write_text(MATERIALS)
    props = """<properties><propertyfile file="mats.xml" path="materials"/>
      <links><link mkbound="0" property="concrete"/></links></properties>"""
    (tmp_path / "D_Def.xml").write_text(_dem_def(props))
    def cli(*a):
        return subprocess.run([sys.executable, "-m", "pysphys", *map(str, a)], capture_output=True, text=True)
    r = cli("gencase", tmp_path / "D_Def.xml", tmp_path / "g" / "D")
    assert r.returncode == 0, r.stderr
    r = cli("solver", tmp_path / "g" / "D", tmp_path / "o")
    assert r.returncode == 0, r.stderr
    assert "RigidAlgorithm 2 (DEM)" in (tmp_path / "o" / "Run.out").read_text()
    m = _csv(tmp_path / "o" / "FloatingMotion.csv")
    # the box (bottom row at z = 0.1 m, the floor's top at z = 0) falls onto the floor and stays above it
    assert m["Centerz [m]"].min() > 0.02 + 0.04 - 0.01


def test_a_floating_body_crosses_a_periodic_side(tmp_path):
    """x-periodic domain, a box driven at 2 m/s along x (imposed, no gravity in z): its centre comes back through
    the other side and the body stays rigid and whole (the official DEM bowling example is x-periodic)."""
    from pysphys.simulation import simulate
    parts, rc, params, dom, b, c, mats = _box_on_floor(0.3, rigid=1)
    params = dataclasses.replace(params, x_periodic=True)
    nan = math.nan
    b = dataclasses.replace(b, linearvel=((0.0,), ((2.0, nan, 0.0),)))
    out = tmp_path / "per"
    s = simulate(parts, rc, params, str(out), domain=dom, tmax=0.4, tout=0.05, floatings=(b,))
    assert s.stopped == "tmax"
    m = _csv(out / "FloatingMotion.csv")
    x = m["Centerx [m]"]
    assert x.max() < dom[1][0] and x.min() >= dom[0][0] and x[-1] < x[0]       # wrapped once
    span = dom[1][0] - dom[0][0]
    np.testing.assert_allclose(x[-1] + span, c[0] + 2.0 * m["Time [s]"][-1], atol=2e-3)
    n = parts.n
    q = parts.pos[:n][parts.kind[:n] == KIND_FLOATING]
    assert len(q) == 25
    d = np.sort(np.linalg.norm(q[:, None, :] - q[None, :, :], axis=2).ravel())
    q0 = lattice_2d(0.4, 0.48, 0.32, 0.4, 0.02)
    d0 = np.sort(np.linalg.norm(q0[:, None, :] - q0[None, :, :], axis=2).ravel())
    np.testing.assert_allclose(d, d0, atol=1e-9)                                   # rigid, not split


@pytest.mark.parametrize("bad", ['<Young_Modulus value="nan" />', '<Young_Modulus value="inf" />',
                                 '<PoissonRatio value="1.5" />', '<Restitution_Coefficient value="1.2" />',
                                 '<Kfric value="-0.1" />'])
def test_bad_materials_are_refused_at_gencase(tmp_path, bad):
    """A material that would make the contact NaN (E not finite, ν outside (−1, 1), e outside (0, 1], μ < 0) is
    one line at gencase, at the RigidAlgorithm parameter."""
    from pysphys.errors import CaseError
    from pysphys.gencase import run_gencase
    import re
    tag = bad.split()[0][1:]
    mats = re.sub(rf"<{tag} value=\"[^\"]*\" />", bad, MATERIALS, count=1)     # the first material: rubber
    assert mats != MATERIALS
    (tmp_path / "mats.xml").write_text(mats)
    (tmp_path / "D_Def.xml").write_text(_dem_def('<properties><propertyfile file="mats.xml" path="materials"/>'
                                                 '<links><link mkbound="0" property="concrete"/></links></properties>'))
    with pytest.raises(CaseError, match="DEM: mk=11") as e:
        run_gencase(str(tmp_path / "D_Def.xml"), str(tmp_path / "o" / "D"))
    assert e.value.line is not None
