"""The annotated templates of doc/xml_format/ are valid cases and say what they claim to say.

Each template is read with the real parser (`pysphys.case.load_case`: lxml, the XSDs of
pysphys/schemas/, the semantic checks) and through `pysphys validate`; then the values that the
template's comments document are compared with what the parser made of them (defaults, the 2018
mapping, zone modes, loaded tables). Tests skip with a reason while the parser or the schemas are not
in the tree yet.
"""

from __future__ import annotations

import dataclasses
import importlib
import math
from pathlib import Path

import pytest
from lxml import etree

REPO = Path(__file__).resolve().parents[2]
DOC = REPO / "doc" / "xml_format"
#: XML data files the templates read (not cases themselves)
DATA_XML = {"Materials_DEM.xml"}
TEMPLATES = sorted(p for p in DOC.glob("*.xml") if p.name not in DATA_XML)


def _load_case_or_skip():
    try:
        mod = importlib.import_module("pysphys.case")
        load_case = getattr(mod, "load_case")
    except (ImportError, AttributeError) as exc:
        pytest.skip(f"pysphys.case.load_case is not available yet ({exc})")
    from importlib.resources import files
    if not any(p.name.endswith(".xsd") for p in files("pysphys.schemas").iterdir()):
        pytest.skip("no XSD in pysphys/schemas yet")
    return load_case


@pytest.fixture(scope="module")
def parsed():
    """name -> CaseDef for every template (parsed once)."""
    load_case = _load_case_or_skip()
    return {p.name: load_case(str(p)) for p in TEMPLATES}


def test_expected_templates_exist():
    names = {p.name for p in TEMPLATES}
    for required in ("_FmtXML_InOut.xml", "_FmtXML_InOut3D.xml", "_FmtXML_BoundCorr.xml",
                     "_FmtXML__Parameters.xml", "_FmtXML_Initialize.xml", "CaseTemplate.xml"):
        assert required in names


@pytest.mark.parametrize("path", TEMPLATES, ids=lambda p: p.name)
def test_template_is_well_formed_and_commented(path):
    tree = etree.parse(str(path))
    assert tree.getroot().tag == "case"
    comments = [c for c in tree.iter(etree.Comment)]
    # annotated: the file explains itself (a header plus comments along the elements)
    assert len(comments) >= 5, f"{path.name} has only {len(comments)} comments"


@pytest.mark.parametrize("path", TEMPLATES, ids=lambda p: p.name)
def test_template_validates(path):
    load_case = _load_case_or_skip()
    case = load_case(str(path))
    assert case.geometry is not None and case.geometry.definition.dp > 0


@pytest.mark.parametrize("path", TEMPLATES, ids=lambda p: p.name)
def test_template_validates_through_cli(path):
    _load_case_or_skip()
    try:
        from pysphys.cli.validate import validate
    except ImportError as exc:
        pytest.skip(f"pysphys validate is not available yet ({exc})")
    from click.testing import CliRunner
    res = CliRunner().invoke(validate, [str(path)])
    assert res.exit_code == 0, res.output
    assert "OK" in res.output


# --------------------------------------------------------------------------------------------------------
# what each template documents
# --------------------------------------------------------------------------------------------------------
def test_parameters_template_lists_every_key_at_its_default(parsed):
    from pysphys.case.model import Parameters
    p = parsed["_FmtXML__Parameters.xml"].execution.parameters
    d = Parameters()
    text = (DOC / "_FmtXML__Parameters.xml").read_text()
    skip = {"x_periodic", "y_periodic", "z_periodic", "periodic_xinc", "periodic_yinc", "periodic_zinc",
            "lines"}
    for f in dataclasses.fields(Parameters):
        if f.name in skip:
            continue
        assert f'key="{f.name}"' in text, f"{f.name} is not documented in the template"
        assert getattr(p, f.name) == getattr(d, f.name), f"{f.name}: template {getattr(p, f.name)!r} " \
                                                         f"!= default {getattr(d, f.name)!r}"
    # the one periodic key switches x on, with no jump
    assert p.x_periodic and not p.y_periodic and not p.z_periodic
    assert tuple(p.periodic_xinc) == (0.0, 0.0, 0.0)
    sd = parsed["_FmtXML__Parameters.xml"].execution.simulationdomain
    assert sd.posmax[2].replace(" ", "") == "default+50%"


def test_inout_2d_template_zones(parsed):
    case = parsed["_FmtXML_InOut.xml"]
    assert case.is2d and case.fmt == "v5"
    io = case.execution.special.inout
    assert io is not None
    assert len(io.zones) == 13                      # the active="false" zone is dropped
    assert math.isclose(io.determlimit, 1e-3)
    assert io.extrapolatemode == 2 and io.refillingrate == 10
    assert io.useboxlimit and tuple(io.freecentre) == (2.0, 0.0, 0.5)
    assert (io.memoryresize_size0, io.memoryresize_size) == (2.0, 4.0)
    z = io.zones
    # zone 0: keyword direction -> +x, uniform fixed inlet
    assert z[0].geometry.shape == "particles" and z[0].geometry.mkfluid == 1
    assert tuple(z[0].geometry.direction) == (1.0, 0.0, 0.0)
    assert z[0].velocity.mode == 0 and z[0].velocity.profile.kind == "uniform"
    assert z[0].velocity.profile.v == (1.0,)
    assert (z[0].refilling, z[0].inputtreatment, z[0].layers) == (0, 2, 4)
    # zone 1: custom direction, extrapolated outlet
    assert tuple(z[1].geometry.direction) == (-1.0, 0.0, 0.0)
    assert z[1].velocity.mode == 2 and z[1].rhop.mode == 2 and z[1].inputtreatment == 1
    # zone 2: line, linear profile, hydrostatic under a fixed level
    assert z[2].geometry.shape == "line"
    assert z[2].velocity.profile.kind == "linear" and z[2].velocity.profile.z == (0.0, 1.0)
    assert z[2].rhop.mode == 1 and z[2].zsurf.mode == 0 and z[2].zsurf.zsurf == 1.0
    # zone 3: rotated line, parabolic
    assert z[3].geometry.rotate is not None and z[3].geometry.rotate.angle == 10.0
    assert z[3].velocity.profile.kind == "parabolic" and z[3].velocity.profile.v == (0.0, 0.45, 0.6)
    # zone 4: the reversing table and a variable level
    assert z[4].velocity.mode == 1 and z[4].velocity.times == (0.0, 1.0, 2.0)
    assert [pr.v[0] for pr in z[4].velocity.profiles] == [0.5, 0.0, -0.5]
    assert z[4].refilling == 2 and z[4].zsurf.mode == 1 and z[4].zsurf.remove and z[4].zsurf.savevtk
    assert z[4].zsurf.values == (1.0, 0.8)
    # zones 7-9: tables read from the csv files next to the template
    assert z[7].velocity.times == (0.0, 0.5, 1.0, 2.0)
    assert [pr.v[0] for pr in z[7].velocity.profiles] == [0.0, 0.4, 0.8, 0.8]
    assert z[8].velocity.profiles[1].kind == "linear" and z[8].velocity.profiles[1].v == (0.2, 0.6)
    assert z[9].velocity.profiles[1].kind == "parabolic"
    # zone 10: a flow rate
    assert z[10].velocity.flowvelocity is not None and z[10].velocity.flowvelocity.units == "l/s"
    # zone 11: calculated level
    assert z[11].zsurf.mode == 2 and z[11].zsurf.zsurf0 == 1.0 and z[11].zsurf.zsurfmin == 0.1
    # zone 12: level from a file
    assert z[12].zsurf.mode == 1 and z[12].zsurf.times == (0.0, 1.0, 2.0)


def test_inout_3d_template_zones(parsed):
    case = parsed["_FmtXML_InOut3D.xml"]
    assert not case.is2d
    z = case.execution.special.inout.zones
    assert len(z) == 7
    assert z[1].geometry.rotateadv is not None and z[1].geometry.rotateadv.axes == "ZYZ"
    assert z[2].geometry.shape == "box" and z[2].geometry.size[1] == 0.0
    assert z[3].geometry.rotateaxis is not None and z[3].geometry.rotateaxis.angle == -45.0
    assert z[4].geometry.shape == "circle" and z[4].geometry.radius == 0.2
    assert z[5].velocity.profile.kind == "jetcircle"
    assert z[6].velocity.flowvelocity.units == "gal/min"


def test_boundcorr_template_is_read_as_2018_and_mapped(parsed):
    case = parsed["_FmtXML_BoundCorr.xml"]
    assert case.fmt == "2018"
    bc = case.execution.special.boundcorr
    assert bc is not None and len(bc.zones) == 3
    assert bc.zones[0].autoconfig == "top"
    assert bc.zones[1].limitpoint == (0.0, 0.0, 1.475) and bc.zones[1].direction == (0.0, 0.0, -1.0)
    assert bc.zones[2].autolimit_dpfactor == 0.5
    z = case.execution.special.inout.zones
    # userefilling true -> refilling 2; convertfluid false/true -> inputtreatment 0/1
    assert [q.refilling for q in z] == [2, 2]
    assert [q.inputtreatment for q in z] == [0, 1]
    # <zsurf> inside <imposerhop mode=1> moved to a fixed level; zsurf of mode 2 -> zsurf0
    assert z[0].rhop.mode == 1 and z[0].zsurf.mode == 0 and z[0].zsurf.zsurf == 1.0
    assert z[1].zsurf.mode == 2 and z[1].zsurf.zsurf0 == 1.0


def test_initialize_template(parsed):
    init = parsed["_FmtXML_Initialize.xml"].execution.special.initialize
    assert init is not None
    tags = [c.tag for c in init.children]
    assert tags == ["fluidvelocity", "fluidvelocity", "fluidvelocity", "boundnormal_set"]
    assert init.children[2].child("onlypos") is not None
    assert init.children[2].child("velocity3").float("v3") == 0.6


def test_case_template_uses_every_geometry_command(parsed):
    case = parsed["CaseTemplate.xml"]
    used = {n.tag for n in case.geometry.mainlist}
    for lst in case.geometry.lists.values():
        used |= {n.tag for n in lst}
    wanted = {"setshapemode", "setdrawmode", "setboxlimitmode", "setmkbound", "setmkfluid", "setmkvoid",
              "drawbox", "drawline", "drawlines", "drawtriangle", "drawquadri", "drawpolygon",
              "drawcylinder", "drawsphere", "drawprism", "drawpyramid", "drawbeach", "drawextrude",
              "drawfilestl", "drawfileply", "drawfilevtk", "fillbox", "fillpoint", "fillvoidpoint",
              "move", "rotate", "scale", "rotateline", "rotateadv", "matrixsave", "matrixload",
              "matrixreset", "redraw", "redrawbox", "redrawnear", "runlist", "setfrdrawmode", "shapeout"}
    assert wanted <= used, f"missing: {sorted(wanted - used)}"
    assert "marker" in case.geometry.lists
    # the #expression of the drawbox size was evaluated with the predefined constant
    box = next(n for n in case.geometry.mainlist if n.tag == "drawbox")
    assert box.require("size").float("x") == 2.0
    for name in ("Template_cube.stl", "Template_cube.ply", "Template_cube.vtk"):
        assert (DOC / name).is_file(), f"{name}: run doc/xml_format/make_template_meshes.py"


def test_accinput_template_reads_as_documented(parsed):
    """_FmtXML_AccInput.xml: a file input without gravity (its table gives linz) and an XML table with a time
    window, the missing values 0; the data file is the template's own."""
    a, b = parsed["_FmtXML_AccInput.xml"].execution.special.accinputs
    assert (a.mks, a.bound, a.globalgravity, a.file, a.centre) == ((0,), False, False, "AccInput_table.csv",
                                                                   (0.3, 0.0, 0.0))
    assert len(a.times) == 5 and all(r[2] == -9.81 for r in a.acclin) and a.acclin[1][0] == 0.8
    assert (b.mks, b.globalgravity, b.tstart, b.tend) == ((1,), True, 0.5, 2.0)
    assert b.accang == ((0.0, 0.0, 0.0), (0.0, 0.4, 0.0), (0.0, -0.4, 0.0), (0.0, 0.0, 0.0))
    assert all(r == (0.0, 0.0, 0.0) for r in b.acclin)


def test_properties_template_gives_every_boundary_mk_a_material(parsed, tmp_path):
    """_FmtXML_Properties.xml: the tank is steel with the user restitution 0.6 (the first property by name that
    has it), the two blocks wood; gencase resolves them (and copies the material file)."""
    from pysphys.case import load_case
    from pysphys.case.properties import dem_materials
    from pysphys.gencase import run_gencase
    run_gencase(str(DOC / "_FmtXML_Properties.xml"), str(tmp_path / "P"))
    assert (tmp_path / "Materials_DEM.xml").exists()
    case = load_case(str(tmp_path / "P.xml"))
    m = dem_materials(case.properties, case.floatings, case.directory, case.execution.particles, "P.xml")
    assert (m[10].young, m[10].restitu, m[10].names) == (2.0e11, 0.6, "bouncy_less+steel")
    assert m[11].young == m[12].young == 1.0e10 and m[11].restitu == 0.5
