"""External accelerations (<special><accinputs>, DualSPHysics' JDsAccInput): the frame's velocity table, the
per-particle term against numpy and against the formula, the XML reader (v5 and 2018 forms, its refusals), and
runs: the input replacing gravity exactly, a tank's surface tilting to a/g under a horizontal acceleration, a
floating body driven by it, and gencase → solver with a data file."""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pysphys.case.model import AccInput
from pysphys.particles import KIND_FIXED, KIND_FLOATING, KIND_FLUID
from pysphys.physics.accinput import (AccInputSet, accinput_add, accinput_add_np, frame_velocity_table,
                                      interp_rows)

ROOT = Path(__file__).resolve().parents[2]


def _input(**kw):
    base = dict(bound=False, mks=(0,), globalgravity=True, times=(0.0, 10.0),
                acclin=((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)), accang=((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)))
    base.update(kw)
    return AccInput(**base)


# ---------------------------------------------------------------------------------------------------------
# the table and the per-particle term
# ---------------------------------------------------------------------------------------------------------
def test_frame_velocity_is_integrated_row_by_row_as_jdsaccinput():
    """v_0 = 0, v_k = v_{k-1} + a_k (t_k - t_{k-1}) (the acceleration of the row's end, not the trapezoid)."""
    t = np.array([0.0, 0.5, 2.0, 2.5])
    a = np.array([[1.0, 0, 0], [2.0, 0, 0], [0.0, 4.0, 0], [0.0, 4.0, -2.0]])
    v = frame_velocity_table(t, a)
    np.testing.assert_allclose(v, [[0, 0, 0], [1.0, 0, 0], [1.0, 6.0, 0], [1.0, 8.0, -1.0]], atol=1e-15)
    np.testing.assert_allclose(interp_rows(1.25, t, v), [1.0, 3.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(interp_rows(-1.0, t, v), v[0])           # before the table: its first row
    np.testing.assert_allclose(interp_rows(9.0, t, v), v[-1])           # after it: its last row


def test_the_term_is_dualsphysics_formula_for_one_particle():
    """a = a_lin + dω/dt × r + ω × (ω × r) + 2 (ω_y v_z − ω_z (v_y − vl_y), ...), r = x − centre, gravity removed
    when asked — JDsAccInput::RunCpu's terms exactly; with dω/dt = 0 no angular term at all (its rule)."""
    pos = np.array([[1.5, 0.0, 0.2]])
    vel = np.array([[0.3, 0.1, -0.4]])
    kind = np.array([KIND_FLUID], np.int8)
    mk = np.array([1], np.int32)
    sel = np.array([False, True])
    centre = np.array([0.5, 0.0, 0.2])                                  # r = (1, 0, 0)
    lin, dw, w, vl = np.array([0.1, 0, 0.2]), np.array([0, 3.0, 0]), np.array([0.5, 2.0, 0]), np.array([0.1, 0.2, 0.3])
    g = np.array([0, 0, -9.81])
    ace = np.zeros((1, 3))
    accinput_add(1, pos, vel, kind, mk, ace, KIND_FLUID, sel, centre, lin, dw, w, vl, g)
    r, v = np.array([1.0, 0, 0]), vel[0]
    cor = 2 * np.array([w[1] * v[2] - w[2] * (v[1] - vl[1]), w[2] * v[0] - w[0] * (v[2] - vl[2]),
                        w[0] * v[1] - w[1] * (v[0] - vl[0])])
    expect = lin + np.cross(dw, r) + np.cross(w, np.cross(w, r)) + cor - g
    np.testing.assert_allclose(ace[0], expect, atol=1e-14)
    assert cor[0] == pytest.approx(2 * 2.0 * -0.4)                     # v_lin not subtracted in that product
    # a steady rotation (dω/dt = 0): no angular term (DualSPHysics' rule)
    ace[:] = 0.0
    accinput_add(1, pos, vel, kind, mk, ace, KIND_FLUID, sel, centre, lin, 0 * dw, w, vl, 0 * g)
    np.testing.assert_allclose(ace[0], lin, atol=1e-14)


def test_numba_matches_numpy_reference_and_touches_only_the_chosen_particles():
    rng = np.random.default_rng(3)
    n = 500
    pos, vel = rng.normal(size=(n, 3)), rng.normal(size=(n, 3))
    kind = rng.choice([KIND_FIXED, KIND_FLUID, KIND_FLOATING], n).astype(np.int8)
    mk = rng.integers(0, 6, n).astype(np.int32)
    sel = np.array([False, True, False, True, True], np.bool_)         # mk 5 beyond the lookup: not chosen
    args = (np.array([0.2, -0.1, 0.4]), rng.normal(size=3), rng.normal(size=3), rng.normal(size=3),
            rng.normal(size=3), np.array([0.0, 0.0, -9.81]))
    ace0 = rng.normal(size=(n, 3))
    a, b = ace0.copy(), ace0.copy()
    accinput_add(n, pos, vel, kind, mk, a, KIND_FLUID, sel, *args)
    accinput_add_np(n, pos, vel, kind, mk, b, KIND_FLUID, sel, *args)
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)
    chosen = (kind == KIND_FLUID) & np.isin(mk, [1, 3, 4])
    assert np.array_equal(a[~chosen], ace0[~chosen]) and not np.allclose(a[chosen], ace0[chosen])


def test_set_values_window_and_gravity():
    s = AccInputSet((_input(mks=(0, 2), tstart=1.0, tend=2.0, globalgravity=False,
                            acclin=((0, 0, 0), (5.0, 0, 0)), centre=(1.0, 2.0, 3.0)),), 1, 10, (0.0, 0.0, -9.81))
    active, centre, lin, ang, w, vl, gsub = s.values(0, 1.0)
    assert active and np.allclose(lin, [0.5, 0, 0]) and np.allclose(vl, [5.0, 0, 0]) and np.allclose(gsub, [0, 0, -9.81])
    assert np.allclose(centre, [1, 2, 3]) and not s.values(0, 2.5)[0] and not s.values(0, 0.5)[0]
    assert list(np.flatnonzero(s.tables[0][5])) == [1, 3]                # mkfluid 0, 2 → global mk 1, 3


# ---------------------------------------------------------------------------------------------------------
# the XML reader
# ---------------------------------------------------------------------------------------------------------
def _def_with(tmp_path, special: str, name="A_Def.xml"):
    base = (ROOT / "tests" / "malformed" / "m48_parameter_not_a_number.xml").read_text()
    base = base.replace('<parameter key="TimeOut" value="fast" /> <!--HERE-->', '<parameter key="TimeOut" value="0.1" />')
    p = tmp_path / name
    p.write_text(base.replace("<special>", "<special>" + special))
    return p


def test_reader_v5_and_2018_forms(tmp_path):
    from pysphys.case import load_case
    (tmp_path / "acc.csv").write_text("Time;LinX;LinY;LinZ;AngX;AngY;AngZ\n0;0;0;0;0;0;0\n1.5;2;0;0;0;0.5;0\n")
    (tmp_path / "acc.txt").write_text("# time lin ang\n0 0 0 0 0 0 0\n2 1 0 0 0 0 0\n")
    sp = """<accinputs>
        <accinput mkfluid="0"><time start="0.5" end="3"/><acccentre x="0.45" y="0" z="0"/>
            <globalgravity value="0"/><acctimesfile value="acc.csv"/></accinput>
        <accinput mkbound="10-12,20"><acccentre x="0" y="0" z="0"/><globalgravity value="1"/>
            <acctimes><timevalue time="0" linz="1"/><timevalue time="2" angy="5"/></acctimes></accinput>
        <accinput><mkfluid value="1"/><acccentre x="0" y="0" z="0"/><globalgravity value="1"/>
            <datafile value="acc.txt"/></accinput>
    </accinputs>"""
    a, b, c = load_case(str(_def_with(tmp_path, sp))).execution.special.accinputs
    assert (a.bound, a.mks, a.tstart, a.tend, a.globalgravity, a.centre) == (False, (0,), 0.5, 3.0, False, (0.45, 0, 0))
    assert a.times == (0.0, 1.5) and a.acclin[1] == (2.0, 0.0, 0.0) and a.accang[1] == (0.0, 0.5, 0.0)
    assert a.file == "acc.csv"
    assert b.bound and b.mks == (10, 11, 12, 20) and b.tend == math.inf
    assert b.acclin == ((0.0, 0.0, 1.0), (0.0, 0.0, 0.0)) and b.accang[1] == (0.0, 5.0, 0.0)   # missing values 0
    assert c.mks == (1,) and c.times == (0.0, 2.0) and c.acclin[1] == (1.0, 0.0, 0.0)        # 2018, spaces


@pytest.mark.parametrize("body,match", [
    ('<accinput mkfluid="0" mkbound="1"><globalgravity value="1"/>', "both mkbound and mkfluid"),
    ('<accinput mkfluid="0"><acctimes><timevalue time="0"/><timevalue time="1"/></acctimes>', "globalgravity"),
    ('<accinput mkfluid="0"><globalgravity value="1"/>', "no acceleration table"),
    ('<accinput mkfluid="0"><globalgravity value="1"/><acctimes><timevalue time="0"/></acctimes>', "at least 2"),
    ('<accinput mkfluid="0"><globalgravity value="1"/><acctimesfile value="nope.csv"/>', "file not found"),
    ('<accinput mkfluid="0"><globalgravity value="1"/><speed value="1"/>', "not a setting of <accinput>"),
    ('<accinput mkfluid="0"><time start="2" end="1"/><globalgravity value="1"/>', "end before start"),
])
def test_reader_refusals(tmp_path, body, match):
    from pysphys.case import load_case
    from pysphys.errors import CaseError
    table = '<acctimes><timevalue time="0"/><timevalue time="1"/></acctimes>' if "acctimes" not in body \
        and "no acceleration" not in match and "file" not in match else ""
    p = _def_with(tmp_path, f"<accinputs>{body}{table}</accinput></accinputs>")
    with pytest.raises(CaseError, match=match):
        load_case(str(p))


def test_one_input_per_mk(tmp_path):
    from pysphys.case import load_case
    from pysphys.errors import CaseError
    one = '<accinput mkfluid="{}"><globalgravity value="1"/><acctimes><timevalue time="0"/><timevalue time="1"/>' \
          '</acctimes></accinput>'
    p = _def_with(tmp_path, "<accinputs>" + one.format("0-2") + one.format("2") + "</accinputs>")
    with pytest.raises(CaseError, match="mkfluid=2 already exists"):
        load_case(str(p))


# ---------------------------------------------------------------------------------------------------------
# runs
# ---------------------------------------------------------------------------------------------------------
def test_an_input_replaces_gravity_exactly(tmp_path):
    """Tank A under gravity g; tank B with another global gravity (−5 m/s²) that the input removes
    (globalgravity 0) and the input's linz = −9.81: the same particles step for step (fixed dt; Molteni's
    density diffusion, since Fourtakas' carries the global gravity in its hydrostatic part, as DualSPHysics')."""
    from pysphys.simulation import simulate
    from pysphys.testing import tank_2d

    def run(acc, grav, out):
        parts, run_c, params, dom = tank_2d(0.02, 10, 5)
        params = dataclasses.replace(params, DtFixed=1e-4, DensityDT=1)
        if grav is not None:
            run_c = dataclasses.replace(run_c, gravity=grav)
        simulate(parts, run_c, params, str(out), domain=dom, tmax=0.05, tout=0.05, threads=1, no_parts=True,
                 accinputs=acc)
        return parts.pos[:parts.n].copy(), parts.vel[:parts.n].copy()

    xa, va = run((), None, tmp_path / "a")
    inp = _input(globalgravity=False, acclin=((0, 0, -9.81), (0, 0, -9.81)))
    xb, vb = run((inp,), (0.0, 0.0, -5.0), tmp_path / "b")
    xc, _ = run((), (0.0, 0.0, -5.0), tmp_path / "c")
    np.testing.assert_allclose(xb, xa, rtol=0, atol=1e-12)
    np.testing.assert_allclose(vb, va, rtol=0, atol=1e-10)
    assert np.abs(xc - xa).max() > 1e-5                                    # the gravity does matter here


def test_a_horizontal_acceleration_tilts_the_surface_to_a_over_g(tmp_path):
    """A 0.4 × 0.1 m tank (dp 0.01) under an x acceleration a ramped to −2 m/s² over 2 s: the surface settles
    to the slope a/g (the hydrostatics of the accelerated frame); mean over one sloshing period (0.9 s) after
    the ramp. Measured: −0.2042 against −0.2039."""
    from pysphys.simulation import RunOptions, Simulation
    from pysphys.testing import tank_2d
    dp, a = 0.01, -2.0
    parts, run_c, params, dom = tank_2d(dp, 40, 10, coefsound=10.0)
    inp = _input(times=(0.0, 2.0, 100.0), acclin=((0, 0, 0), (a, 0, 0), (a, 0, 0)),
                 accang=((0, 0, 0),) * 3)
    sim = Simulation(parts, run_c, params, str(tmp_path / "t"), domain=dom,
                     options=RunOptions(threads=2, no_parts=True), accinputs=(inp,))

    def slope():
        n = parts.n
        fl = parts.kind[:n] == KIND_FLUID
        x, z = parts.pos[:n, 0][fl], parts.pos[:n, 2][fl]
        col = np.floor(x / (4 * dp)).astype(int)
        xs = [x[col == c].mean() for c in np.unique(col)]
        zs = [z[col == c].max() for c in np.unique(col)]
        return np.polyfit(xs, zs, 1)[0]

    s, tnext = [], 2.5
    while sim.t < 3.4:
        sim.step()
        if sim.t >= tnext:
            s.append(slope())
            tnext += 0.05
    assert len(s) >= 17
    assert np.mean(s) == pytest.approx(a / 9.81, rel=0.03)


def test_a_floating_body_follows_its_input(tmp_path):
    """A floating box far from the fluid, gravity removed by its input (mkbound, globalgravity 0). With a_lin =
    1 m/s² along x: x_c = x0 + t²/2, z_c = z0 and ω_y stays 2 rad/s; with dω/dt = 3 rad/s² about y at its centre
    instead: the centre stays and ω_y = 2 + 3t (Σ m r × (α × r) = I α; the ω terms cancel over the box)."""
    from pysphys.simulation import simulate
    sys.path.insert(0, str(Path(__file__).parent))
    from test_floating import _csv, _falling_box_case

    def run(lin, ang, out):
        parts, run_c, params, dom, b, box, c = _falling_box_case(2)
        inp = _input(bound=True, mks=(1,), globalgravity=False, centre=tuple(c), times=(0.0, 100.0),
                     acclin=(lin, lin), accang=(ang, ang))
        simulate(parts, run_c, params, str(out), domain=dom, tmax=0.2, tout=0.05, floatings=(b,), accinputs=(inp,))
        return _csv(out / "FloatingMotion.csv"), c

    m, c = run((1.0, 0.0, 0.0), (0.0, 0.0, 0.0), tmp_path / "lin")
    t = m["Time [s]"]
    assert len(t) == 5
    np.testing.assert_allclose(m["Centerx [m]"], c[0] + 0.5 * t * t, atol=1e-9)
    np.testing.assert_allclose(m["Centerz [m]"], c[2], atol=1e-9)
    np.testing.assert_allclose(m["Omegay [rad/s]"], 2.0, atol=1e-9)
    m, c = run((0.0, 0.0, 0.0), (0.0, 3.0, 0.0), tmp_path / "ang")
    t = m["Time [s]"]
    np.testing.assert_allclose(m["Centerx [m]"], c[0], atol=1e-9)
    np.testing.assert_allclose(m["Centerz [m]"], c[2], atol=1e-9)
    np.testing.assert_allclose(m["Omegay [rad/s]"], 2.0 + 3.0 * t, atol=1e-9)


def test_inputs_naming_missing_or_fixed_mks_are_refused(tmp_path):
    from pysphys.errors import CaseError
    from pysphys.simulation import simulate
    from pysphys.testing import tank_2d
    for inp, match in ((_input(mks=(4,)), "no mkfluid 4"), (_input(bound=True, mks=(0,)), "not a floating body")):
        parts, run_c, params, dom = tank_2d(0.02, 10, 5)
        with pytest.raises(CaseError, match=match):
            simulate(parts, run_c, params, str(tmp_path / "r"), domain=dom, tmax=0.01, tout=0.01, no_parts=True,
                     accinputs=(inp,))


def test_gencase_copies_the_table_and_the_solver_applies_it(tmp_path):
    """A case with <acctimesfile> through the command line: gencase copies the table next to Case.xml, the
    solver names the input in Run.out, and the fluid moves the way the input pushes it."""
    src = tmp_path / "src"
    src.mkdir()
    (src / "acc.csv").write_text("time;linx;liny;linz;angx;angy;angz\n0;3;0;0;0;0;0\n1;3;0;0;0;0;0\n")
    xml = f"""<?xml version="1.0" encoding="UTF-8" ?>
<case><casedef>
  <constantsdef><gravity x="0" y="0" z="-9.81"/><rhop0 value="1000"/><hswl value="0" auto="true"/>
    <gamma value="7"/><speedsystem value="0" auto="true"/><coefsound value="20"/><speedsound value="0" auto="true"/>
    <coefh value="1.0"/><cflnumber value="0.2"/></constantsdef>
  <mkconfig boundcount="240" fluidcount="9"/>
  <geometry><definition dp="0.02"><pointmin x="-0.1" y="0" z="-0.1"/><pointmax x="0.6" y="0" z="0.4"/></definition>
    <commands><mainlist>
      <setshapemode>dp | bound</setshapemode>
      <setmkbound mk="0"/><drawbox><boxfill>bottom | left | right</boxfill><point x="0" y="0" z="0"/>
        <size x="0.5" y="0" z="0.3"/></drawbox>
      <setmkfluid mk="0"/><fillbox x="0.1" y="0" z="0.1"><modefill>void</modefill><point x="0" y="0" z="0"/>
        <size x="0.5" y="0" z="0.12"/></fillbox>
    </mainlist></commands></geometry></casedef>
  <execution><special><accinputs><accinput mkfluid="0"><acccentre x="0" y="0" z="0"/><globalgravity value="1"/>
    <acctimesfile value="acc.csv"/></accinput></accinputs></special>
    <parameters><parameter key="StepAlgorithm" value="2"/><parameter key="Visco" value="0.1"/>
      <parameter key="DensityDT" value="2"/><parameter key="TimeMax" value="0.1"/><parameter key="TimeOut" value="0.1"/>
    </parameters></execution></case>"""
    (src / "Acc_Def.xml").write_text(xml)
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "pysphys", "gencase", str(src / "Acc_Def.xml"), str(out / "Acc")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (out / "acc.csv").read_text() == (src / "acc.csv").read_text()
    r = subprocess.run([sys.executable, "-m", "pysphys", "solver", str(out / "Acc"), str(out / "run")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    runout = (out / "run" / "Run.out").read_text()
    assert "AccInputs" in runout and "1 inputs" in runout
    from pysphys.io import parts as io_parts
    last = io_parts.read_part(io_parts.list_parts(str(out / "run" / "data"))[-1][1])
    fl = last.kind == KIND_FLUID
    assert float(np.mean(np.asarray(last.vel[fl], float)[:, 0])) > 0.05     # pushed along +x (3 m/s² for 0.1 s)


def test_acctimes_file_form(tmp_path):
    """<acctimes file=> reads the table from a file (JLinearValue::ReadXmlValues' file attribute)."""
    from pysphys.case import load_case
    (tmp_path / "t.csv").write_text("0;1;0;0;0;0;0\n2;3;0;0;0;0;0\n")
    p = _def_with(tmp_path, '<accinputs><accinput mkfluid="0"><globalgravity value="1"/><acctimes file="t.csv"/>'
                  '</accinput></accinputs>')
    a, = load_case(str(p)).execution.special.accinputs
    assert a.file == "t.csv" and a.times == (0.0, 2.0) and a.acclin[1] == (3.0, 0.0, 0.0)
