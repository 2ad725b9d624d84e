"""gencase on tiny cases: mk numbering and block order, constants, densities, initials, normals, warnings,
outputs (Case.xml round trip through load_case, Case.bi4 through read_case_bi4, VTK previews)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pysphys.case import load_case
from pysphys.errors import CaseError
from pysphys.gencase import column_zsurf, generate, hydrostatic_rhop, run_gencase
from pysphys.particles import KIND_FIXED, KIND_FLOATING, KIND_FLUID, KIND_MOVING

CONST = """<constantsdef>
      <gravity x="0" y="0" z="-9.81" /><rhop0 value="1000" /><rhopgradient value="{rg}" />
      <hswl value="0" auto="true" /><gamma value="7" /><speedsystem value="0" auto="true" />
      <coefsound value="20" /><speedsound value="0" auto="true" /><coefh value="1.0" /><cflnumber value="0.2" />
    </constantsdef>"""


def write_def(tmp_path, mainlist, *, rg=2, mkconfig='<mkconfig boundcount="240" fluidcount="9" />', extra="",
              pmin=(-1, 0, -1), pmax=(3, 0, 3), dp=0.1, special="", name="t"):
    xml = f"""<?xml version="1.0" encoding="UTF-8" ?>
<case>
  <casedef>
    {CONST.format(rg=rg)}
    {mkconfig}
    <geometry>
      <definition dp="{dp}">
        <pointmin x="{pmin[0]}" y="{pmin[1]}" z="{pmin[2]}" />
        <pointmax x="{pmax[0]}" y="{pmax[1]}" z="{pmax[2]}" />
      </definition>
      <commands><mainlist>
{mainlist}
      </mainlist></commands>
    </geometry>
    {extra}
  </casedef>
  <execution>
    {special}
    <parameters>
      <parameter key="TimeMax" value="1" /><parameter key="TimeOut" value="0.1" /><parameter key="Visco" value="0.01" />
    </parameters>
  </execution>
</case>
"""
    p = tmp_path / f"{name}_Def.xml"
    p.write_text(xml)
    return p


def box(fill, p, s):
    return (f'<drawbox><boxfill>{fill}</boxfill><point x="{p[0]}" y="{p[1]}" z="{p[2]}" />'
            f'<size x="{s[0]}" y="{s[1]}" z="{s[2]}" /></drawbox>')


TANK = "\n".join([
    '<setmkfluid mk="0" />', box("solid", (0, -1, 0), (1, 2, 0.5)),
    '<setmkbound mk="0" />', box("bottom|left|right", (-0.3, -1, -0.3), (1.6, 2, 1.3)),
    box("solid", (-0.3, -1, -0.3), (1.6, 2, 0.2)), box("solid", (-0.3, -1, -0.3), (0.2, 2, 1.3)),
    box("solid", (1.1, -1, -0.3), (0.2, 2, 1.3)),
])
# fluid: 11 x 6 nodes; tank walls 3 layers thick (0.3 m) around x in [-0.3, 1.3], z in [-0.3, 1.0]


def test_tank_counts_order_mk_and_constants(tmp_path):
    res = generate(load_case(str(write_def(tmp_path, TANK))))
    b = res.blocks
    nwall = 17 * 14 - 11 * 11          # 17 x 14 rectangle minus its 11 x 11 inner opening (x 0..1, z 0..1)
    assert (b.np, b.nb, b.nbf, b.mkboundfirst, b.mkfluidfirst) == (nwall + 66, nwall, nwall, 10, 1)
    assert [(k.kind, k.mkrel, k.mk, k.begin, k.count) for k in b.blocks] == [
        ("fixed", 0, 10, 0, nwall), ("fluid", 0, 1, nwall, 66)]
    assert np.array_equal(res.idp, np.arange(b.np))
    assert np.all(res.kind[: b.nb] == KIND_FIXED) and np.all(res.kind[b.nb:] == KIND_FLUID)
    assert np.all(res.mk[b.nb:] == 1) and np.all(res.mk[: b.nb] == 10)
    run = res.constants.run
    # hswl auto = 0.5 (top fluid node 0.5 above the lowest); c0 = 20 sqrt(g hswl); B = c0^2 rho0 / 7
    assert res.constants.hswl == pytest.approx(0.5)
    c0 = 20 * math.sqrt(9.81 * 0.5)
    assert run.b == pytest.approx(c0 * c0 * 1000 / 7)
    assert run.h == pytest.approx(math.sqrt(2) * 0.1)
    assert run.massfluid == pytest.approx(1000 * 0.01) and run.data2d
    # lattice order inside a block: x fastest, then z
    f = res.pos[b.nb:]
    assert np.all(np.diff(f[:, 2]) >= 0)
    assert np.allclose(f[:11, 0], np.arange(11) * 0.1)


def test_hydrostatic_densities_rhopgradient_2_and_3(tmp_path):
    step = "\n".join(['<setmkfluid mk="0" />', box("solid", (0, -1, 0), (0.5, 2, 0.5)),
                      box("solid", (0.6, -1, 0), (0.4, 2, 0.2))])
    for rg in (1, 2, 3):
        res = generate(load_case(str(write_def(tmp_path, step, rg=rg))))
        run = res.constants.run
        z = res.pos[:, 2]
        x = res.pos[:, 0]
        if rg == 1:
            assert np.all(res.rhop == 1000.0)
            continue
        zs = np.where(x < 0.55, 0.5, 0.2) if rg == 2 else np.full(len(z), 0.5)
        expect = 1000 * (1 + 1000 * 9.81 * (zs - z) / run.b) ** (1 / 7)
        assert np.allclose(res.rhop, expect, rtol=1e-12, atol=0)
        top = np.isclose(z, zs)
        assert np.all(res.rhop[top] == 1000.0)
        assert res.rhop[np.isclose(z, 0) & (x < 0.5)].max() > 1000.0


def test_hydrostatic_helpers():
    z = np.array([0.0, 0.5, 1.0])
    r = hydrostatic_rhop(z, 1.0, 1000.0, 9.81, 1e5, 7.0)
    assert r[2] == 1000.0 and r[0] == pytest.approx(1000 * (1 + 1000 * 9.81 / 1e5) ** (1 / 7))
    pos = np.array([[0, 0, 0], [0, 0, 0.1], [0.1, 0, 0], [0.1, 0, 0.3]])
    assert np.allclose(column_zsurf(pos, 0.1, np.ones(4, bool)), [0.1, 0.1, 0.3, 0.3])


def test_mk_numbering_without_mkconfig_and_block_types(tmp_path):
    ml = "\n".join(['<setmkfluid mk="0" />', box("solid", (0, -1, 0), (0.5, 2, 0.5)),
                    '<setmkfluid mk="3" />', box("solid", (1, -1, 0), (0.2, 2, 0.2)),
                    '<setmkbound mk="5" />', box("solid", (0, -1, -0.3), (1.5, 2, 0.2)),
                    '<setmkbound mk="2" />', box("solid", (0, -1, 1), (0.2, 2, 0.1)),
                    '<setmkbound mk="1" />', box("solid", (1, -1, 1), (0.2, 2, 0.1)),
                    '<setmkbound mk="7" />', box("solid", (2, -1, 1), (0.2, 2, 0.1))])
    extra = """<floatings><floating mkbound="7" rhopbody="500" /></floatings>
    <motion><objreal ref="2"><begin mov="1" start="0" /><mvrect id="1" duration="1"><vel x="1" y="0" z="0" /></mvrect></objreal>
    <objreal ref="1"><begin mov="1" start="0" /><mvrect id="1" duration="1"><vel x="0" y="0" z="1" /></mvrect></objreal></motion>"""
    res = run_gencase(str(write_def(tmp_path, ml, mkconfig="", extra=extra, rg=1)), str(tmp_path / "o" / "C"))
    b = res.blocks
    # <execution><motion>: objreal ref = index of the moving block (mkbound 2 -> 1, mkbound 1 -> 0)
    back = load_case(str(tmp_path / "o" / "C.xml"))
    assert [o.get("ref") for o in back.execution.motion.all("objreal")] == ["1", "0"]
    key = lambda bl: [(k.kind, k.mkrel, k.mk, k.begin, k.count, k.refmotion) for k in bl.blocks]  # noqa: E731
    assert key(back.execution.particles) == key(b)
    fl = back.execution.particles.blocks[3].floating
    # rhopbody 500: body mass = 6 particles x massbound x 500/1000
    assert fl.require("massbody").value() == pytest.approx(6 * 10.0 * 0.5)
    assert np.allclose(fl.require("center").vec(), res.pos[60:66].mean(axis=0))
    # no <mkconfig>: mkboundfirst = 1 + (largest mkfluid + 1) = 5, so that global mk never collide
    assert b.mkboundfirst == 5
    got = [(k.kind, k.mkrel, k.mk, k.count, k.refmotion) for k in b.blocks]
    assert got == [("fixed", 5, 10, 16 * 3, None), ("moving", 1, 6, 3 * 2, 0), ("moving", 2, 7, 3 * 2, 1),
                   ("floating", 7, 12, 3 * 2, None), ("fluid", 0, 1, 36, None), ("fluid", 3, 4, 9, None)]
    assert b.nbf == 48 and b.nb == 48 + 18
    kinds = res.kind
    assert list(np.unique(kinds[:48])) == [KIND_FIXED] and list(np.unique(kinds[48:60])) == [KIND_MOVING]
    assert list(np.unique(kinds[60:66])) == [KIND_FLOATING]


def test_mkboundfirst_without_mkconfig_one_fluid_mk(tmp_path):
    ml = '<setmkfluid mk="0" />' + box("solid", (0, -1, 0), (0.5, 2, 0.5)) + '<setmkbound mk="0" />' + \
        box("solid", (0, -1, -0.2), (0.5, 2, 0.1))
    res = generate(load_case(str(write_def(tmp_path, ml, mkconfig="", rg=1))))
    assert res.blocks.mkboundfirst == 2 and set(res.mk[: res.blocks.nb]) == {2}


def test_mkconfig_limits_and_conflicts(tmp_path):
    ml = '<setmkfluid mk="9" />' + box("solid", (0, -1, 0), (0.5, 2, 0.5))
    with pytest.raises(CaseError, match="fluidcount") as ei:
        generate(load_case(str(write_def(tmp_path, ml))))
    assert ei.value.line is not None and ei.value.file.endswith("t_Def.xml")


def test_initials_velocity_profiles(tmp_path):
    ml = '<setmkfluid mk="0" />' + box("solid", (0, -1, 0), (0.5, 2, 0.5)) + \
         '<setmkfluid mk="1" />' + box("solid", (1, -1, 0), (0.5, 2, 0.5))
    extra = """<initials>
      <velocity mkfluid="0" x="1.5" y="0" z="-0.5" />
      <velocity mkfluid="1"><direction x="2" y="0" z="0" /><velocity2 v="1" v2="3" z="0" z2="0.5" /></velocity>
    </initials>"""
    res = generate(load_case(str(write_def(tmp_path, ml, extra=extra, rg=1))))
    m0 = res.mkrel == 0
    assert np.allclose(res.vel[m0], (1.5, 0, -0.5))
    m1 = res.mkrel == 1
    assert np.allclose(res.vel[m1, 0], 1 + 4 * res.pos[m1, 2]) and np.allclose(res.vel[m1, 1:], 0)


def test_initials_parabolic_and_densitydepth():
    from pysphys.case.model import Node
    from pysphys.gencase import profile_speed
    p = Node("velocity3", {"v": "1", "v2": "2", "v3": "5", "z": "0", "z2": "1", "z3": "2"})
    # a z^2 + b z + c through (0,1), (1,2), (2,5): a=1, b=0, c=1
    assert np.allclose(profile_speed(p, np.array([0.0, 1.0, 3.0])), [1, 2, 10])


def test_normals_and_thin_wall_warning(tmp_path, pysphys_log):
    ml = "\n".join(['<setmkfluid mk="0" />', box("solid", (0, -1, 0), (1, 2, 0.5)),
                    '<setmkbound mk="0" />', box("solid", (-0.2, -1, -0.1), (1.4, 2, 0.0))])
    extra = """<normals active="true"><norplane mkbound="0"><point auto="true" /><normal x="0" y="0" z="1" />
      <maxdisth v="2.0" /></norplane></normals>"""
    res = generate(load_case(str(write_def(tmp_path, ml, extra=extra, rg=1))))
    nb = res.blocks.nb
    assert nb == 15 and np.allclose(res.boundnor[:nb], (0, 0, 0.05))
    assert np.all(res.boundnor[nb:] == 0)
    msgs = " ".join(res.warnings)
    assert "mkbound 0 (mk 10) through a wall of 1 particle layer" in msgs and "at 11 node(s)" in msgs
    assert any("may get through it" in r.getMessage() for r in pysphys_log.records)


def test_empty_mk_and_missing_zone_template(tmp_path):
    ml = "\n".join(['<setmkfluid mk="0" />', box("solid", (0, -1, 0), (1, 2, 0.5)), '<setmkfluid mk="1" />',
                    box("left", (0, -1, 0), (1, 2, 0.5)), '<setmkfluid mk="0" />', box("solid", (0, -1, 0), (1, 2, 0.5))])
    special = """<special><inout><inoutzone><refilling value="0" /><inputtreatment value="2" /><layers value="4" />
      <zone2d><particles mkfluid="1" direction="right" /></zone2d>
      <imposevelocity mode="0"><velocity v="1" /></imposevelocity><imposerhop mode="0" /></inoutzone></inout></special>"""
    res = generate(load_case(str(write_def(tmp_path, ml, special=special, rg=1))))
    w = " | ".join(res.warnings)
    assert "mkfluid 1 was drawn but has no particles left" in w
    assert "zone 0 uses <particles mkfluid=\"1\"> but that fluid mk has no particles" in w


def test_dp_override_and_outputs_round_trip(tmp_path):
    path = write_def(tmp_path, TANK)
    out = tmp_path / "out" / "Tank"
    res = run_gencase(str(path), str(out), dp=0.05)
    assert res.dp == 0.05
    for suf in (".xml", ".bi4", "_All.vtk", "_Bound.vtk", "_Fluid.vtk", ".out"):
        assert (tmp_path / "out" / f"Tank{suf}").is_file(), suf
    back = load_case(str(out) + ".xml")
    assert back.execution.particles == res.blocks
    assert back.execution.constants == res.constants.run
    assert back.geometry.definition.dp == 0.05
    from pysphys.io.bi4 import read_case_bi4
    from pysphys.io.vtk import read_points_vtk
    bi = read_case_bi4(str(out) + ".bi4")
    assert np.array_equal(bi.idp, res.idp) and np.allclose(bi.pos, res.pos, atol=1e-6)
    assert np.allclose(bi.rhop, res.rhop, rtol=1e-6)
    pos, fields = read_points_vtk(str(out) + "_Fluid.vtk")
    assert len(pos) == res.blocks.np - res.blocks.nb
    assert set(fields) >= {"Idp", "Vel", "Rhop", "Type", "Mk"} and np.all(fields["Mk"] == 1)
    text = (tmp_path / "out" / "Tank.out").read_text()
    assert "fixed" in text and "hswl=0.5" in text and f"np={res.blocks.np}" in text


def test_overlapping_moving_body_and_overwrite_log(tmp_path):
    ml = "\n".join(['<setmkbound mk="0" />', box("solid", (0, -1, 0), (1, 2, 0.2)),
                    '<setmkbound mk="1" />', box("solid", (0.5, -1, 0.1), (0.2, 2, 0.3)),
                    '<setmkvoid />', box("solid", (0.9, -1, 0), (0.1, 2, 0.0))])
    extra = """<motion><objreal ref="1"><begin mov="1" start="0" /><mvrect id="1" duration="1">
      <vel x="1" y="0" z="0" /></mvrect></objreal></motion>"""
    res = generate(load_case(str(write_def(tmp_path, ml, extra=extra, rg=1))))
    # the moving box takes the x 0.5..0.7, z 0.1..0.2 nodes of the fixed slab
    assert ("bound", 1, "bound", 0, 3 * 2) in res.overwrites
    assert ("void", -1, "bound", 0, 2) in res.overwrites
    assert any("a moving body overlaps another boundary" in w for w in res.warnings)
    from pysphys.gencase import case_out_text
    assert "void over mkbound 0: 2 node(s)" in case_out_text(res)


def test_densitydepth_and_simulationdomain(tmp_path):
    ml = '<setmkfluid mk="0" />' + box("solid", (0, -1, 0), (1, 2, 0.5))
    extra = """<initials><densitydepth mkfluid="0"><posswl x="0" y="0" z="1.0" /><rhop0 value="1100" />
      <b value="2e5" /></densitydepth></initials>"""
    special = ""
    p = write_def(tmp_path, ml, extra=extra, rg=1)
    txt = p.read_text().replace("</parameters>", """<simulationdomain><posmin x="default-0.5" y="default" z="default" />
      <posmax x="default+10%" y="default" z="2" /></simulationdomain></parameters>""")
    p.write_text(txt)
    res = generate(load_case(str(p)))
    z = res.pos[:, 2]
    assert np.allclose(res.rhop, 1100 * (1 + 1100 * 9.81 * (1.0 - z) / 2e5) ** (1 / 7))
    lo, hi = res.domain
    assert np.allclose(lo, (-0.5, 0, 0)) and np.allclose(hi, (1.1, 0, 2.0))


def test_pointref_shifts_the_lattice(tmp_path):
    ml = '<setmkfluid mk="0" />' + box("solid", (0, -1, 0), (1, 2, 0.5))
    p = write_def(tmp_path, ml, rg=1)
    p.write_text(p.read_text().replace('<pointmin', '<pointref x="0.05" y="0" z="0" /><pointmin', 1))
    res = generate(load_case(str(p)))
    assert res.blocks.np == 10 * 6 and np.isclose(res.pos[:, 0].min(), 0.05)


def test_result_as_particles_and_no_numba_import(tmp_path):
    res = generate(load_case(str(write_def(tmp_path, TANK))))
    p = res.particles(capacity=2 * res.blocks.np)
    assert p.n == res.blocks.np and p.capacity == 2 * res.blocks.np
    assert np.array_equal(p.view("mk"), res.mk) and np.all(p.view("izone") == -1)
    import subprocess
    import sys
    code = "import sys, pysphys.gencase, pysphys.geometry.commands; sys.exit('numba' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code]).returncode == 0     # geometry never imports numba


def test_case_xml_has_expressions_evaluated(tmp_path):
    ml = '<setmkfluid mk="0" />' + box("solid", (0, -1, 0), (1, 2, "#Dp*5"))
    p = write_def(tmp_path, ml, rg=1)
    p.write_text(p.read_text().replace("<definition", '<predefinition><newvarcte H="0.3" /></predefinition><definition')
                 .replace('<parameter key="TimeMax" value="1" />', '<parameter key="TimeMax" value="#H*10" />'))
    out = tmp_path / "o" / "C"
    res = run_gencase(str(p), str(out), dp=0.05)
    assert res.blocks.np == 21 * 6                   # z from 0 to 5 dp = 0.25
    text = (tmp_path / "o" / "C.xml").read_text()
    assert "#" not in text.split("<casedef>")[1].replace("<!--", "")
    assert load_case(str(out) + ".xml").execution.parameters.TimeMax == pytest.approx(3.0)


def test_initials_move_and_rotateaxis(tmp_path):
    """<initials><move> translates and <rotateaxis> turns the particles of the named mk (GenCase's initials),
    before the constants and densities: counts unchanged, positions exactly moved/turned, hswl from the new
    positions."""
    ml = "\n".join(['<setmkfluid mk="0" />', box("solid", (0, -1, 0), (1, 2, 0.5)),
                    '<setmkbound mk="0" />', box("solid", (-0.3, -1, -0.3), (1.6, 2, 0.2)),
                    '<setmkbound mk="1" />', box("solid", (2, -1, 0), (0.4, 2, 0.2))])
    ref = generate(load_case(str(write_def(tmp_path, ml, rg=1, name="ref"))))
    extra = """<initials>
      <move mkfluid="0" x="0.05" y="0" z="0.25" />
      <rotateaxis mkbound="1" angle="90" anglesunits="degrees">
        <axisp1 x="2" y="0" z="0" /><axisp2 x="2" y="1" z="0" />
      </rotateaxis>
    </initials>"""
    res = generate(load_case(str(write_def(tmp_path, ml, rg=1, extra=extra))))
    assert [(k.kind, k.mkrel, k.count) for k in res.blocks.blocks] == \
        [(k.kind, k.mkrel, k.count) for k in ref.blocks.blocks]
    fl = res.kind == KIND_FLUID
    np.testing.assert_allclose(res.pos[fl], ref.pos[fl] + [0.05, 0.0, 0.25], atol=1e-12)
    b1 = (res.kind != KIND_FLUID) & (res.mkrel == 1)
    d = ref.pos[b1] - [2.0, 0.0, 0.0]
    # +90 degrees about +y (right hand): (x, z) -> (z, -x) relative to the axis
    np.testing.assert_allclose(res.pos[b1], np.column_stack([2.0 + d[:, 2], d[:, 1], -d[:, 0]]), atol=1e-12)
    b0 = (res.kind != KIND_FLUID) & (res.mkrel == 0)
    np.testing.assert_array_equal(res.pos[b0], ref.pos[b0])
    assert res.constants.hswl == pytest.approx(ref.constants.hswl)       # the column moved as a whole
    # an axis that is not along y in 2-D, and an axis of one point, are refused with their line
    bad = extra.replace('<axisp2 x="2" y="1" z="0" />', '<axisp2 x="2" y="0" z="1" />')
    with pytest.raises(CaseError, match="must turn about an axis along y"):
        generate(load_case(str(write_def(tmp_path, ml, rg=1, extra=bad, name="bad"))))


@pytest.mark.parametrize("initials,match", [
    ('<move x="0.1" y="0" z="0" />', "names no particles"),
    ('<move mkfluid="0" x="0" y="0.1" z="0" />', "would take 2-D particles off their plane"),
    ('<rotateaxis mkbound="1" angle="10"><axisp1 x="2" y="0" z="0" /><axisp2 x="2" y="0" z="0" /></rotateaxis>',
     "axisp1 and axisp2 coincide"),
])
def test_initials_transform_errors(tmp_path, initials, match):
    ml = "\n".join(['<setmkfluid mk="0" />', box("solid", (0, -1, 0), (1, 2, 0.5)),
                    '<setmkbound mk="1" />', box("solid", (2, -1, 0), (0.4, 2, 0.2))])
    with pytest.raises(CaseError, match=match) as e:
        generate(load_case(str(write_def(tmp_path, ml, rg=1, extra=f"<initials>{initials}</initials>"))))
    assert ":" in str(e.value).split(" ")[0]          # FILE:LINE first


def test_initials_rotateaxis_radians_equals_degrees(tmp_path):
    ml = "\n".join(['<setmkfluid mk="0" />', box("solid", (0, -1, 0), (1, 2, 0.5)),
                    '<setmkbound mk="1" />', box("solid", (2, -1, 0), (0.4, 2, 0.2))])
    rot = ('<initials><rotateaxis mkbound="1" angle="{a}" anglesunits="{u}"><axisp1 x="2" y="0" z="0" />'
           '<axisp2 x="2" y="1" z="0" /></rotateaxis></initials>')
    a = generate(load_case(str(write_def(tmp_path, ml, rg=1, extra=rot.format(a=30, u="degrees"), name="a"))))
    b = generate(load_case(str(write_def(tmp_path, ml, rg=1, extra=rot.format(a=math.pi / 6, u="radians"),
                                         name="b"))))
    np.testing.assert_allclose(a.pos, b.pos, atol=1e-12)


NORMALS_LIST_DEF = """<?xml version="1.0" encoding="UTF-8" ?>
<case>
  <casedef>
    {const}
    <mkconfig boundcount="240" fluidcount="9" />
    <geometry>
      <definition dp="0.1"><pointmin x="-1" y="0" z="-1" /><pointmax x="3" y="0" z="3" /></definition>
      <commands>
        <list name="GeometryForNormals">
          <setactive drawpoints="0" drawshapes="1" />
          <setshapemode>actual | bound</setshapemode>
          <setnormalinvert invert="true" />
          <setmkbound mk="0" />
          <drawbox><boxfill>bottom | left | right</boxfill><point x="0" y="-1" z="0" /><size x="2" y="2" z="2" />
            <layers vdp="-0.5" /></drawbox>
          <shapeout file="hdp" />
          <resetdraw />
        </list>
        <mainlist>
          <runlist name="GeometryForNormals" />
          <setmkbound mk="0" />
          <drawbox><boxfill>bottom | left | right</boxfill><point x="0" y="-1" z="0" /><size x="2" y="2" z="2" />
            <layers vdp="0,1,2" /></drawbox>
          <setmkfluid mk="0" />
          <drawbox><boxfill>solid</boxfill><point x="0.1" y="-1" z="0.1" /><size x="1.8" y="2" z="0.5" /></drawbox>
        </mainlist>
      </commands>
    </geometry>
    <normals active="true">
      <norgeometry><geometryfile file="[CaseName]_hdp_Actual.vtk" /><distanceh v="2.5" /></norgeometry>
    </normals>
  </casedef>
  <execution>
    <parameters>
      <parameter key="Boundary" value="2" />
      <parameter key="TimeMax" value="1" /><parameter key="TimeOut" value="0.1" /><parameter key="Visco" value="0.01" />
    </parameters>
  </execution>
</case>
"""


def test_normals_from_a_geometry_list(tmp_path):
    """DualSPHysics v5's mDBC recipe: a <list> draws the walls' geometry without particles (setactive
    drawpoints=0), turned towards the fluid (setnormalinvert), dp/2 inside (layers -0.5), saves it (shapeout
    file="hdp" → Case_hdp_Actual.vtk), resets the drawing (resetdraw); <norgeometry> reads it. The list adds no
    particle; every wall particle within distanceh·h gets the vector to that surface."""
    p = tmp_path / "T_Def.xml"
    p.write_text(NORMALS_LIST_DEF.format(const=CONST.format(rg=1)))
    res = run_gencase(str(p), str(tmp_path / "out" / "T"))
    assert (tmp_path / "out" / "T_hdp_Actual.vtk").exists()
    wall = (res.kind == KIND_FIXED)
    # the walls of layers 0, 1, 2 (bottom + left + right, 21/23/25 nodes each, two shared corners) and the fluid:
    # nothing from the list
    assert wall.sum() == (3 * 21 - 2) + (3 * 23 - 2) + (3 * 25 - 2)
    assert (res.kind == KIND_FLUID).sum() == 19 * 6
    pos, bn = res.pos, res.boundnor
    def at(x, z):
        return bn[wall & np.isclose(pos[:, 0], x) & np.isclose(pos[:, 2], z)][0]
    np.testing.assert_allclose(at(1.0, 0.0), (0, 0, 0.05), atol=1e-12)          # floor, first layer
    np.testing.assert_allclose(at(1.0, -0.2), (0, 0, 0.25), atol=1e-12)         # floor, third layer
    np.testing.assert_allclose(at(0.0, 1.0), (0.05, 0, 0), atol=1e-12)          # left wall
    np.testing.assert_allclose(at(2.1, 1.0), (-0.15, 0, 0), atol=1e-12)         # right wall, second layer
    np.testing.assert_allclose(at(-0.1, -0.1), (0.15, 0, 0.15), atol=1e-12)     # the corner: towards the corner
    # an unknown shapeout name is refused at its line
    bad = tmp_path / "B_Def.xml"
    bad.write_text(p.read_text().replace("[CaseName]_hdp_Actual.vtk", "[CaseName]_walls_Actual.vtk"))
    with pytest.raises(CaseError, match=r"names no <shapeout> of this case \(one of: \[CaseName\]_hdp_Actual.vtk\)"):
        run_gencase(str(bad), str(tmp_path / "out" / "B"))


def test_normals_in_the_v5_0_form(tmp_path):
    """DualSPHysics v5.0's <normals> held the geometry's settings directly (<distanceh value=>, <geometryfile>,
    <ftsupport>, <svnormaldata>): read as the v5.2 <norgeometry>, the same normals."""
    new = NORMALS_LIST_DEF.format(const=CONST.format(rg=1))
    old = new.replace('<norgeometry><geometryfile file="[CaseName]_hdp_Actual.vtk" /><distanceh v="2.5" /></norgeometry>',
                      '<distanceh value="2.5" /><ftsupport value="1" /><geometryfile file="[CaseName]_hdp_Actual.vtk" />'
                      '<svnormaldata value="0" />')
    assert old != new
    (tmp_path / "a").mkdir(), (tmp_path / "b").mkdir()
    (tmp_path / "a" / "T_Def.xml").write_text(new)
    (tmp_path / "b" / "T_Def.xml").write_text(old)
    ra = run_gencase(str(tmp_path / "a" / "T_Def.xml"), str(tmp_path / "a" / "out" / "T"))
    rb = run_gencase(str(tmp_path / "b" / "T_Def.xml"), str(tmp_path / "b" / "out" / "T"))
    assert np.any(ra.boundnor != 0)
    np.testing.assert_array_equal(ra.boundnor, rb.boundnor)
    # a <norgeometry> whose settings are written with value= (a user's v5 case): the same normals
    mixed = new.replace('<distanceh v="2.5" />', '<distanceh value="2.5" /><maxsizeh value="0" />')
    assert mixed != new
    (tmp_path / "c").mkdir()
    (tmp_path / "c" / "T_Def.xml").write_text(mixed)
    rc = run_gencase(str(tmp_path / "c" / "T_Def.xml"), str(tmp_path / "c" / "out" / "T"))
    np.testing.assert_array_equal(ra.boundnor, rc.boundnor)


def test_drawpoints_off_leaves_particles_and_bookkeeping_and_resetdraw(tmp_path):
    """A shape-only draw (setactive drawpoints=0) over existing particles changes no code, logs no overwrite and
    marks no mk as used; drawshapes=0 records no shape; resetdraw restores the drawing configuration (and the
    particles drawn before it stay)."""
    from pysphys.geometry.commands import run_mainlist
    from pysphys.geometry.lattice import Lattice
    lat = Lattice.create(0.1, (-1, 0, -1), (3, 0, 3), (0, 0, 0), True)
    def nodes(xml):
        from pysphys.case.xml import parse_xml
        from pysphys.case.loader import to_node
        p = tmp_path / "ml.xml"
        p.write_text(f"<mainlist>{xml}</mainlist>")
        return to_node(parse_xml(str(p)), "ml.xml").children
    before = "\\n".join(['<setmkbound mk="1" />', box("solid", (0, -1, 0), (1, 2, 0.5))])
    st = run_mainlist(lat, nodes(before))
    codes, over = lat.codes.copy(), dict(lat.overwrites)
    st = run_mainlist(lat, nodes("\\n".join([
        '<setactive drawpoints="0" />', '<setmkbound mk="0" />', box("solid", (-0.5, -1, -0.5), (2, 2, 2)),
        '<setactive drawshapes="0" />', box("solid", (2, -1, 2), (0.5, 2, 0.5)),
        '<setnormalinvert invert="true" />', '<setdrawmode mode="face" />', '<move x="5" y="0" z="0" />',
        '<resetdraw />'])), state=st)
    np.testing.assert_array_equal(lat.codes, codes)
    assert lat.overwrites == over and st.mk_bound_used == {1}
    assert len(st.shapes) == 2                       # the first box, and the mk 1 box drawn before; not the second
    assert st.shapes[-1].invert is False and st.drawpoints and st.drawshapes and not st.normalinvert
    assert st.drawmode == "full" and np.allclose(st.matrix.m, np.eye(4))


def test_normals_follow_an_initials_rotation_of_their_geometry(tmp_path):
    """<initials><rotateaxis> turns a body's particles; its norgeometry shape turns with it, so the normals are
    those of the turned body (here a block turned 90 degrees about y: its top face's normal becomes +x)."""
    text = NORMALS_LIST_DEF.format(const=CONST.format(rg=1))
    text = text.replace('<boxfill>bottom | left | right</boxfill><point x="0" y="-1" z="0" /><size x="2" y="2" z="2" />\n            <layers vdp="-0.5" />',
                        '<boxfill>bottom | left | right</boxfill><point x="0" y="-1" z="0" /><size x="2" y="2" z="2" />\n            <layers vdp="-0.5" /></drawbox>\n          <setnormalinvert invert="false" /><setmkbound mk="1" /><drawbox><boxfill>top</boxfill><point x="0.4" y="-1" z="0.8" /><size x="0.4" y="2" z="0.4" /><layers vdp="-0.5" />')
    text = text.replace('<setmkfluid mk="0" />\n          <drawbox><boxfill>solid</boxfill><point x="0.1" y="-1" z="0.1" /><size x="1.8" y="2" z="0.5" /></drawbox>',
                        '<setmkbound mk="1" /><drawbox><boxfill>solid</boxfill><point x="0.4" y="-1" z="0.8" /><size x="0.4" y="2" z="0.4" /></drawbox>'
                        '<setmkfluid mk="0" /><drawbox><boxfill>solid</boxfill><point x="0.1" y="-1" z="0.1" /><size x="1.8" y="2" z="0.5" /></drawbox>')
    text = text.replace("</normals>", """</normals>
    <initials><rotateaxis mkbound="1" angle="90"><axisp1 x="0.6" y="0" z="1.0" /><axisp2 x="0.6" y="1" z="1.0" /></rotateaxis></initials>""")
    p = tmp_path / "R_Def.xml"
    p.write_text(text)
    res = run_gencase(str(p), str(tmp_path / "out" / "R"))
    body = (res.kind == KIND_FIXED) & (res.mkrel == 1)
    assert body.sum() == 25
    # its top face (outward, dp/2 inside the top row z = 1.2) turned +90 degrees about +y at (0.6, 1.0) stands
    # at x = 0.75 facing +x: the column x = 0.7 points at it (+0.05 in x), the rows beyond its ends diagonally
    col = body & np.isclose(res.pos[:, 0], 0.7) & (np.abs(res.pos[:, 2] - 1.0) < 0.15)
    assert col.sum() == 3
    np.testing.assert_allclose(res.boundnor[col], [[0.05, 0, 0]] * 3, atol=1e-12)
    assert not np.any(res.boundnor[body & np.isclose(res.pos[:, 0], 0.8)])     # in front of the face: none


def test_normals_in_2d_ignore_the_faces_along_y(tmp_path):
    """In 2-D a box's ±y faces are not walls: a block only 0.06 m deep in y (or flat in y) still gives its
    layers their x distance (a ±y face nearer than the wall used to win, and a flat box had no side faces)."""
    from pysphys.geometry.commands import _box_faces_mesh
    from pysphys.geometry.normals import norgeometry_normals
    pts = np.array([[0.01, 0, 0.5], [0.03, 0, 0.5], [0.05, 0, 0.5]])          # inside the block, by its left face
    for y0, y1 in ((-0.03, 0.03), (-0.01, 0.01)):
        verts, tris, _ = _box_faces_mesh(np.array([0.0, y0, 0.0]), np.array([1.0, y1, 1.0]), np.eye(4), None)
        n = norgeometry_normals(pts, verts, tris, h=0.026, distanceh=3.0, is2d=True)
        np.testing.assert_allclose(n, [[-0.01, 0, 0], [-0.03, 0, 0], [-0.05, 0, 0]], atol=1e-12)
