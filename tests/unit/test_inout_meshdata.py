"""MESH-IN (<imposevelocity mode="3"><meshdata>, <imposezsurf mode="1"><meshdata>; DualSPHysics' JMeshTDatas):
the CSV reader (JMeshTDatas-200817 layout, Data12, separators, one-line errors), the multilinear interpolation
clamped at the mesh's edges and linear in time (hand values, a scalar reference, timeloop), the load-time
options, the XML forms, and gencase → solver runs whose buffer velocities are the mesh values at their
positions (magnitude along the zone's direction and three components), a level from mesh data, and a resume."""

from __future__ import annotations

import numpy as np
import pytest

from pysphys.boundaries.inout import meshdata as mdat
from pysphys.errors import CaseError

HEAD0 = ("Format;DataName;DataUnits;DataType;Data12;Npt1;Npt2;Npt3;PtRef.x [m];PtRef.y;PtRef.z;Vec1.x [m];Vec1.y;"
         "Vec1.z;Vec2.x;Vec2.y;Vec2.z;Vec3.x;Vec3.y;Vec3.z;DirDat.x;DirDat.y;DirDat.z")


def _write(path, name, dtype, data12, npt, ptref, vecs, rows, sep=";"):
    """A mesh data CSV as DualSPHysics' mesh gauges write it (rows: (time, flat values))."""
    l1 = ["JMeshTDatas-200817", name, "[m/s]", dtype, "true" if data12 else "false", *map(str, npt),
          *(repr(float(v)) for v in ptref), *(repr(float(v)) for vec in vecs for v in vec), "1", "0", "0"]
    lines = [HEAD0.replace(";", sep), sep.join(l1), sep.join(["time [s]", "v(0:0:0)"])]
    lines += [sep.join([repr(float(t))] + [repr(float(v)) for v in vals]) for t, vals in rows]
    path.write_text("\n".join(lines) + "\n")
    return path


def _example(tmp_path, sep=";"):
    """The 2 x 3 x 1 mesh of three components in the y-z plane (PtRef (0, 0, 0.1), Vec1 (0, 0.2, 0),
    Vec2 (0, 0, 0.1)); at t = 0 every node 1 m/s in x, at t = 2 the nodes c1 = 1 2 m/s."""
    r0 = [1, 0, 0] * 6
    r2 = [1, 0, 0, 2, 0, 0] * 3
    return _write(tmp_path / "m.csv", "Vel", "float3", False, (2, 3, 1), (0, 0, 0.1),
                  ((0, 0.2, 0), (0, 0, 0.1), (0, 0, 0)), [(0.0, r0), (2.0, r2)], sep=sep)


@pytest.mark.parametrize("sep", [";", ",", " "])
def test_reader_and_hand_values(tmp_path, sep):
    md = mdat.read_meshdata_csv(str(_example(tmp_path, sep)))
    assert md.data.shape == (2, 6, 3) and md.ncomp == 3 and md.name == "Vel" and not md.data12
    v = mdat.mesh_value(md, 1.0, np.array([[0, 0.2, 0.1], [0, 0.1, 0.1], [0, 5.0, 7.0], [0, -1, -1]]))
    np.testing.assert_allclose(v[:, 0], [1.5, 1.25, 1.5, 1.0], atol=1e-15)      # y, z beyond: the edge value
    np.testing.assert_allclose(mdat.mesh_value(md, 9.0, np.array([[0, 0.2, 0.2]]))[0], [2, 0, 0])   # held
    np.testing.assert_allclose(mdat.mesh_value(md, -1.0, np.array([[0, 0.2, 0.2]]))[0], [1, 0, 0])


def test_vectorised_equals_scalar_reference_on_a_skewed_3d_mesh(tmp_path):
    rng = np.random.default_rng(7)
    npt = (3, 4, 2)
    vecs = ((0.1, 0.02, 0.0), (0.0, 0.05, 0.01), (0.0, 0.0, 0.2))
    rows = [(t, rng.normal(size=int(np.prod(npt)))) for t in (0.0, 0.3, 1.0)]
    md = mdat.read_meshdata_csv(str(_write(tmp_path / "s.csv", "VelDir", "float", False, npt, (0.1, 0.2, 0.3), vecs,
                                           rows)))
    pos = rng.uniform([0.0, 0.1, 0.2], [0.5, 0.5, 0.8], (200, 3))
    for t in (0.1, 0.3, 0.65, 2.0):
        got = mdat.mesh_value(md, t, pos)[:, 0]
        ref = [mdat.mesh_value_scalar_reference(md, t, p)[0] for p in pos]
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12)
    # on an orthogonal mesh a node gives the node's own value (the index is the projection on each axis
    # vector, DualSPHysics' rule, so on a skewed mesh it is not)
    ortho = ((0.1, 0.0, 0.0), (0.0, 0.05, 0.0), (0.0, 0.0, 0.2))
    md = mdat.read_meshdata_csv(str(_write(tmp_path / "o.csv", "VelDir", "float", False, npt, (0.1, 0.2, 0.3), ortho,
                                           rows)))
    node = np.array([0.1, 0.2, 0.3]) + 2 * np.array(ortho[0]) + 1 * np.array(ortho[1]) + 1 * np.array(ortho[2])
    k = 2 + 1 * 3 + 1 * 12
    np.testing.assert_allclose(mdat.mesh_value(md, 0.3, node[None, :])[0, 0], rows[1][1][k], atol=1e-12)


def test_data12_is_uniform_along_axis_3_and_timeloop_wraps(tmp_path):
    rows = [(0.0, [0.0, 1.0]), (1.0, [1.0, 3.0]), (2.0, [5.0, 5.0]), (3.0, [9.0, 9.0])]
    p = _write(tmp_path / "d.csv", "VelDir", "float", True, (2, 1, 9), (0, 0, 0), ((1, 0, 0), (0, 0, 0), (0, 0, 0.1)),
               rows)
    md = mdat.read_meshdata_csv(str(p))
    assert md.data.shape == (4, 2, 1)
    np.testing.assert_allclose(mdat.mesh_value(md, 0.5, np.array([[0.5, 0, 0.0], [0.5, 0, 0.7]]))[:, 0], [1.25, 1.25])
    # loop from the row nearest tbegin = 0.9 (t = 1) to tend = 2: the last row becomes the t = 1 row
    ml = mdat.read_meshdata_csv(str(p), timeloop=(0.9, 2.0))
    assert ml.loop == (1.0, 2.0) and len(ml.times) == 3
    np.testing.assert_allclose(ml.data[-1], ml.data[1])
    for t, tw in ((1.5, 1.5), (2.5, 1.5), (3.25, 1.25), (0.5, 0.5)):
        np.testing.assert_allclose(mdat.mesh_value(ml, t, np.array([[0, 0, 0]])),
                                   mdat.mesh_value(ml, tw, np.array([[0, 0, 0]])), atol=1e-12)


def test_load_options(tmp_path):
    md = mdat.read_meshdata_csv(str(_example(tmp_path)))
    mdat.apply_velocity_options(md, setpos=(0, 1.0, 0), reverse=True, mul=(2, 1, 1), add=(0.5, 0, 0))
    # moved by 1 m in y; (-v)*2 + 0.5 on the array named Vel
    np.testing.assert_allclose(mdat.mesh_value(md, 0.0, np.array([[0, 1.1, 0.1]]))[0], [-1.5, 0, 0])
    p = _write(tmp_path / "vd.csv", "VelDir", "float", False, (1, 1, 1), (0, 0, 0), ((0, 0, 0),) * 3, [(0.0, [2.0])])
    md = mdat.read_meshdata_csv(str(p))
    mdat.apply_velocity_options(md, mul=(3, 3, 3), add=(1, 1, 1))
    assert md.data[0, 0, 0] == 2.0                 # setvelmul/setveladd act on an array named Vel only
    v = mdat.mesh_velocity(md, 5.0, np.zeros((1, 3)), np.array([0.0, 0.0, -2.0]))
    np.testing.assert_allclose(v, [[0, 0, -2.0]])  # a magnitude along the unit direction; one row: constant


@pytest.mark.parametrize("edit,match", [
    (lambda s: s.replace("JMeshTDatas-200817", "SimpleCSV"), "is not 'Format=JMeshTDatas-200817'"),
    (lambda s: s.replace("float3", "double3"), "DataType 'double3' is not supported"),
    (lambda s: s.rsplit("\n", 2)[0] + "\n2.0;1;0\n", "row has 2 values, 18 expected"),
    (lambda s: "\n".join(s.splitlines()[:3]) + "\n", "does not have enough lines"),
    (lambda s: s.replace("\n2.0;", "\n-1.0;"), "before the previous row"),
    (lambda s: s.replace(";2;3;1;", ";2;0;1;"), "at least one node"),
    (lambda s: s.replace(";2;3;1;", ";2;inf;1;"), "not a finite number"),
    (lambda s: s.replace(";2;3;1;", ";2;99999;9999;"), "more than 1e8 nodes"),
])
def test_malformed_files_are_one_line_errors(tmp_path, edit, match):
    p = _example(tmp_path)
    p.write_text(edit(p.read_text()))
    with pytest.raises(CaseError, match=match):
        mdat.read_meshdata_csv(str(p))


def test_binary_and_missing_files(tmp_path):
    (tmp_path / "m.mbi4").write_bytes(b"\0\1")
    with pytest.raises(CaseError, match="binary .mbi4 format is not read"):
        mdat.read_meshdata_csv(str(tmp_path / "m.mbi4"))
    with pytest.raises(CaseError, match="not found"):
        mdat.read_meshdata_csv(str(tmp_path / "none.csv"), line=7)


def test_state_round_trip(tmp_path):
    from pysphys.boundaries.inout.state import InOutState
    md = mdat.read_meshdata_csv(str(_example(tmp_path)), timeloop=(0.0, 2.0))
    st = InOutState()
    st.meshes[1] = (md, 0.25)
    back = InOutState.from_dict(st.to_dict()).meshes[1]
    assert back[1] == 0.25 and back[0].loop == md.loop and back[0].name == "Vel"
    for a in ("times", "ptref", "vecs", "npt", "data"):
        np.testing.assert_array_equal(getattr(back[0], a), getattr(md, a))


# ------------------------------------------------------------------------------------------------------------
# through the XML, gencase and the solver
# ------------------------------------------------------------------------------------------------------------
CHANNEL = """<?xml version="1.0" encoding="UTF-8" ?>
<case>
  <casedef>
    <constantsdef>
      <gravity x="0" y="0" z="-9.81" /><rhop0 value="1000" /><hswl value="0" auto="true" /><gamma value="7" />
      <speedsystem value="0" auto="true" /><coefsound value="20" /><speedsound value="0" auto="true" />
      <coefh value="1.0" /><cflnumber value="0.2" />
    </constantsdef>
    <mkconfig boundcount="240" fluidcount="9" />
    <geometry>
      <definition dp="0.05"><pointmin x="-1" y="0" z="-1" /><pointmax x="2" y="0" z="1.5" /></definition>
      <commands>
        <mainlist>
          <setmkfluid mk="0" />
          <drawbox><boxfill>solid</boxfill><point x="0" y="-1" z="0" /><size x="1" y="2" z="0.3" /></drawbox>
          <setmkfluid mk="1" />
          <drawbox><boxfill>left</boxfill><point x="0" y="-1" z="0" /><size x="1" y="2" z="0.3" /></drawbox>
          <setmkbound mk="0" />
          <drawbox><boxfill>solid</boxfill><point x="-0.5" y="-1" z="-0.15" /><size x="2" y="2" z="0.1" /></drawbox>
        </mainlist>
      </commands>
    </geometry>
  </casedef>
  <execution>
    <special>
      <inout>
        <inoutzone>
          <refilling value="0" /><inputtreatment value="0" /><layers value="4" />
          <zone2d><particles mkfluid="1" direction="right" /></zone2d>
          <imposevelocity mode="3">MESHDATA</imposevelocity>
          <imposerhop mode="0" />
          ZSURF
        </inoutzone>
      </inout>
    </special>
    <parameters>
      <parameter key="Visco" value="0.05" /><parameter key="TimeMax" value="0.01" />
      <parameter key="TimeOut" value="0.005" />
    </parameters>
  </execution>
</case>
"""
ZSURF_FIXED = '<imposezsurf mode="0"><zsurf value="1.0" /></imposezsurf>'


def _profile_file(path, dtype="float"):
    """A mesh along z (x = -0.1, 4 nodes 0.1 apart from z = 0), two times: speed 0.2 + z at 0, 0.4 + 2z at 0.01."""
    ncomp = 3 if dtype == "float3" else 1
    def row(t, a, b):
        vals = []
        for c in range(4):
            s = a + b * 0.1 * c
            vals += [s, 0.0, 0.05] if ncomp == 3 else [s]
        return (t, vals)
    return _write(path, "Vel" if ncomp == 3 else "VelDir", dtype, False, (4, 1, 1), (-0.1, 0.0, 0.0),
                  ((0, 0, 0.1), (0, 0, 0), (0, 0, 0)), [row(0.0, 0.2, 1.0), row(0.01, 0.4, 2.0)])


def _run(tmp_path, meshxml, zsurf=ZSURF_FIXED, dtype="float", name="a", **opts):
    from pysphys.gencase import run_gencase
    from pysphys.simulation import run_case
    src, out = tmp_path / f"src_{name}", tmp_path / f"out_{name}"
    src.mkdir()
    (src / "Case_Def.xml").write_text(CHANNEL.replace("MESHDATA", meshxml).replace("ZSURF", zsurf))
    _profile_file(src / "inlet_mesh.csv", dtype)
    run_gencase(str(src / "Case_Def.xml"), str(out / "Case"))
    s = run_case(str(out / "Case"), str(out), threads=1, **opts)
    return out, s


@pytest.mark.parametrize("dtype,meshxml", [
    ("float", '<meshdata file="inlet_mesh.csv"><magnitude v="true" /></meshdata>'),
    ("float3", '<meshdata file="inlet_mesh.csv" magnitude="false" setz="0.05" />'),
])
def test_channel_buffer_takes_the_mesh_velocity(tmp_path, dtype, meshxml):
    from pysphys.io.parts import list_parts, read_part
    out, s = _run(tmp_path, meshxml, dtype=dtype)
    assert s.stopped == "tmax"
    md = mdat.read_meshdata_csv(str(out / "inlet_mesh.csv"))
    if dtype == "float3":
        md.ptref = md.ptref + np.array([0.0, 0.0, 0.05])          # setz moves the mesh up by 0.05 m
    parts = list_parts(str(out / "data"))
    assert len(parts) == 3
    for _, path in parts:
        p = read_part(path)
        b = p.izone >= 0
        assert b.sum() == 4 * 7
        ref = mdat.mesh_velocity(md, p.time, p.pos[b].astype(float), np.array([1.0, 0.0, 0.0]))
        np.testing.assert_allclose(p.vel[b, 0], ref[:, 0], rtol=2e-6, atol=1e-6)
        np.testing.assert_allclose(p.vel[b, 2], ref[:, 2], rtol=2e-6, atol=1e-6)
        np.testing.assert_array_equal(p.vel[b, 1], 0.0)
    # hand values at t = 0: speed 0.2 + z clamped to z <= 0.3 (+ the 0.05 offset of setz)
    p0 = read_part(parts[0][1])
    b0 = (p0.izone >= 0) & (np.abs(p0.pos[:, 0]) < 1e-6)
    z = p0.pos[b0, 2].astype(float)
    zc = np.clip(z - (0.05 if dtype == "float3" else 0.0), 0.0, 0.3)
    np.testing.assert_allclose(p0.vel[b0, 0], 0.2 + zc, rtol=1e-6)
    if dtype == "float3":
        np.testing.assert_allclose(p0.vel[b0, 2], 0.05, rtol=1e-6)


def test_channel_level_from_mesh_data_and_resume(tmp_path):
    """A level from mesh data (2-D: the value at the zone's centre at each data time, times less initialtime)
    becomes the zone's level table; a resumed run (velocity mesh in the State) equals the straight one."""
    from pysphys.io.parts import list_parts, read_part
    from pysphys.simulation import run_case
    lev = '<imposezsurf mode="1"><meshdata file="inlet_level.csv"><initialtime v="0.5" /></meshdata></imposezsurf>'

    def level_file(src):
        _write(src / "inlet_level.csv", "Zsurf", "float", True, (1, 1, 1), (0, 0, 0), ((0, 0, 0),) * 3,
               [(0.0, [0.3]), (0.5, [0.12]), (1.0, [0.22])])
    from pysphys.gencase import run_gencase
    outs = []
    for name in ("a", "b"):
        src, out = tmp_path / f"src_{name}", tmp_path / f"out_{name}"
        src.mkdir()
        (src / "Case_Def.xml").write_text(CHANNEL.replace(
            "MESHDATA", '<meshdata file="inlet_mesh.csv" />').replace("ZSURF", lev))
        _profile_file(src / "inlet_mesh.csv")
        level_file(src)
        run_gencase(str(src / "Case_Def.xml"), str(out / "Case"))
        outs.append(out)
    run_case(str(outs[0] / "Case"), str(outs[0]), threads=1)
    run_case(str(outs[1] / "Case"), str(outs[1]), threads=1, tmax=0.005)
    run_case(str(outs[1] / "Case"), str(outs[1]), threads=1, resume=True)
    pa = read_part(list_parts(str(outs[0] / "data"))[-1][1])
    pb = read_part(list_parts(str(outs[1] / "data"))[-1][1])
    oa, ob = np.argsort(pa.idp), np.argsort(pb.idp)
    np.testing.assert_array_equal(pa.pos[oa], pb.pos[ob])
    np.testing.assert_array_equal(pa.vel[oa], pb.vel[ob])
    # the zone's level table: the data's times less initialtime, the values at the zone's centre
    d = np.load(sorted((outs[0] / "data").glob("State_*.npz"))[-1])
    np.testing.assert_allclose(d["inout_zt_times"], [-0.5, 0.0, 0.5])
    np.testing.assert_allclose(d["inout_zt_values"], [0.3, 0.12, 0.22])
    assert pa.time >= 0.01


def test_xml_forms_and_refusals(tmp_path):
    from pysphys.case import load_case
    src = tmp_path / "x"
    src.mkdir()
    _profile_file(src / "inlet_mesh.csv")
    p = src / "C_Def.xml"
    p.write_text(CHANNEL.replace("MESHDATA", '<meshdata file="inlet_mesh.csv" magnitude="false" reverse="true" '
                                 'initialtime="0.2" setx="1" setmuly="2"><setveladd x="0.5" y="0" z="0" />'
                                 '<timeloop tbegin="0" tend="0.01" /></meshdata>').replace("ZSURF", ZSURF_FIXED))
    m = load_case(str(p)).execution.special.inout.zones[0].velocity.meshdata
    assert (m.magnitude, m.reverse, m.initialtime, m.setpos, m.setvelmul, m.setveladd, m.timeloop) == \
        (False, True, 0.2, (1.0, 0.0, 0.0), (1.0, 2.0, 1.0), (0.5, 0.0, 0.0), (0.0, 0.01))
    for bad, match in (('<meshdata file="nope.csv" />', "file not found"),
                       ('<meshdata file="inlet_mesh.csv"><speed v="1" /></meshdata>', "not a setting of <meshdata>"),
                       ('<meshdata file="inlet_mesh.csv"><timeloop tbegin="1" /></meshdata>', "both tbegin and tend"),
                       ('<meshdata file="inlet_mesh.csv" /><gridposzero x="0" z="0" />', "not allowed beside")):
        p.write_text(CHANNEL.replace("MESHDATA", bad).replace("ZSURF", ZSURF_FIXED))
        with pytest.raises(CaseError, match=match):
            load_case(str(p))


CHANNEL3D = """<?xml version="1.0" encoding="UTF-8" ?>
<case>
  <casedef>
    <constantsdef>
      <gravity x="0" y="0" z="-9.81" /><rhop0 value="1000" /><hswl value="0.3" auto="false" /><gamma value="7" />
      <speedsystem value="0" auto="true" /><coefsound value="20" /><speedsound value="0" auto="true" />
      <coefh value="1.0" /><cflnumber value="0.2" />
    </constantsdef>
    <mkconfig boundcount="240" fluidcount="9" />
    <geometry>
      <definition dp="0.05"><pointmin x="-0.5" y="-0.5" z="-0.5" /><pointmax x="1" y="1" z="1" /></definition>
      <commands>
        <mainlist>
          <setmkfluid mk="0" />
          <drawbox><boxfill>solid</boxfill><point x="0" y="0" z="0" /><size x="0.6" y="0.3" z="0.3" /></drawbox>
          <setmkfluid mk="1" />
          <drawbox><boxfill>left</boxfill><point x="0" y="0" z="0" /><size x="0.6" y="0.3" z="0.3" /></drawbox>
          <setmkbound mk="0" />
          <drawbox><boxfill>solid</boxfill><point x="-0.4" y="-0.15" z="-0.15" /><size x="1.2" y="0.6" z="0.1" /></drawbox>
        </mainlist>
      </commands>
    </geometry>
  </casedef>
  <execution>
    <special>
      <inout>
        <inoutzone>
          <refilling value="0" /><inputtreatment value="2" /><layers value="3" />
          <zone3d><particles mkfluid="1" direction="right" /></zone3d>
          <imposevelocity mode="0"><velocity v="0.1" /></imposevelocity>
          <imposerhop mode="0" />
          <imposezsurf mode="1"><meshdata file="level.csv"><setpos x="0" y="0" z="0" /></meshdata></imposezsurf>
        </inoutzone>
      </inout>
    </special>
    <parameters>
      <parameter key="Visco" value="0.05" /><parameter key="TimeMax" value="0.004" />
      <parameter key="TimeOut" value="0.002" />
    </parameters>
  </execution>
</case>
"""


def test_3d_level_varies_across_the_zone(tmp_path):
    """3-D, a level mesh along y (2 nodes: 0.1 m at y = 0, 0.25 m at y = 0.3) in two times (the second 0.05 m
    higher at 1 s): the zone's level is a line of points dp apart across its width, each the mesh's value there,
    linear in time (JSphInOutZsurf's non-uniform case); kept in the State."""
    from pysphys.gencase import run_gencase
    from pysphys.simulation import run_case
    src, out = tmp_path / "src", tmp_path / "out"
    src.mkdir()
    (src / "Case_Def.xml").write_text(CHANNEL3D)
    _write(src / "level.csv", "Zsurf", "float", True, (2, 1, 1), (0, 0, 0), ((0, 0.3, 0), (0, 0, 0), (0, 0, 0)),
           [(0.0, [0.1, 0.25]), (1.0, [0.15, 0.30])])
    run_gencase(str(src / "Case_Def.xml"), str(out / "Case"))
    s = run_case(str(out / "Case"), str(out), threads=1)
    assert s.stopped == "tmax"
    d = np.load(sorted((out / "data").glob("State_*.npz"))[-1])
    c0, c1 = int(d["inout_col_ptr"][0]), int(d["inout_col_ptr"][1])
    xy, zs = d["inout_col_xy"][c0:c1], d["inout_col_zsurf"][c0:c1]
    assert c1 - c0 == 7                                    # y = 0 .. 0.3 every dp
    t = float(d["inout_time"])
    np.testing.assert_allclose(xy[:, 1], np.arange(7) * 0.05, atol=1e-9)
    np.testing.assert_allclose(zs, 0.1 + 0.5 * xy[:, 1] + 0.05 * t, rtol=0, atol=1e-9)
    np.testing.assert_allclose(d["inout_zmesh0_vals"], [[0.1 + 0.5 * y for y in xy[:, 1]],
                                                        [0.15 + 0.5 * y for y in xy[:, 1]]], atol=1e-12)


def test_a_file_in_dualsphysics_own_number_format(tmp_path):
    """DualSPHysics' mesh gauges write %20.12E / %15.7E (padded with blanks) and 'time [s]' labels: still ';'."""
    l1 = ["JMeshTDatas-200817", "VelDir", "m/s", "float", "false", "2", "1", "1"] + \
        [f"{v:20.12E}" for v in (0, 0, 0, 0.1, 0, 0, 0, 0, 0, 0, 0, 0)] + ["1", "0", "0"]
    rows = [";".join([f"{t:20.12E}"] + [f"{v:15.7E}" for v in vals]) for t, vals in ((0.0, (1.0, 2.0)),
                                                                                   (1.0, (3.0, 4.0)))]
    p = tmp_path / "real.csv"
    p.write_text("\n".join([HEAD0, ";".join(l1), "time [s];v(0:0:0);v(1:0:0)"] + rows) + "\n")
    md = mdat.read_meshdata_csv(str(p))
    np.testing.assert_allclose(mdat.mesh_value(md, 0.5, np.array([[0.05, 0, 0]]))[0, 0], 2.5)


def test_a_timeloop_over_rows_of_one_time_is_refused(tmp_path):
    """Two rows at the same time: a loop from one to the other would span no time (found by a fuzzer)."""
    p = _write(tmp_path / "d.csv", "VelDir", "float", False, (1, 1, 1), (0, 0, 0), ((0, 0, 0),) * 3,
               [(0.0, [1.0]), (1.0, [2.0]), (1.0, [3.0])])
    with pytest.raises(CaseError, match="the loop's first row is its last one"):
        mdat.read_meshdata_csv(str(p), timeloop=(1.0, 2.0))
