"""DualSPHysics' own example cases (``../shared/cases/dualsphysics``) run end to end through pysphys:
``run_gencase`` (GenCase, with its ``-dp`` override) → ``run_case`` (the solver, ``DualSPHysics5.4``) → the
Part/State files it writes. Skipped cleanly when ../shared is absent; the cases are read in place, never copied.

Fast tests (default suite), one per case, at a coarse dp where the case allows it (an inlet buffer of L layers
must stay inside the simulation domain, spec §1.3 "Domain check", so the coarse dp is bounded by the room
behind each zone; OpenChannel and Box4Inlet3D only fit at their own dp), 4 solver steps:

* after set-up (``State_0000``) every zone holds points × layers buffer particles, the points counted here
  from the lattice (``<particles mkfluid>`` zones: the face of the fluid box the template overwrote) or from
  the point rules of spec §1.3 (box: ⌊s/dp⌋+1 per axis; circle: rings of ⌊(2πr_k + dp/2)/dp⌋ points), and
  no template particle is left as fluid;
* after the steps: no NaN, densities inside RhopOut, nothing excluded, no fluid faster than 1.2 x the case's
  speed scale (itself below c0/5), and two
  independent books agree: the engine's particle count and PartOut reasons against the open-boundary
  counters (n = n0 + created − deleted − removed − engine exclusions; PartOut "inout" = deleted + removed),
  the open-boundary mass ledger closes to round-off and its fluid count equals the fluid in the State file.

Also in the default suite: the same through ``pysphys gencase`` / ``pysphys solver`` (CliRunner), the one-line
error of a coarse dp whose buffer leaves the domain, a bit-exact resume of OpenChannel, and FlowCylinder's
output through ``computeforces``, ``partvtk`` and ``measuretool``.

Slow tests (``-m slow``): the inlet/outlet cases at their own dp for a stated stretch of simulated time (the
2-core machine cannot afford their full first second except for OpenChannel, see ``SLOW_TMAX``), asserting the
same closures at every Part, a fluid mass in a sane band, and the released mass ρ·U·A·t for the uniform inlets
(A = points · dp^(dim−1); for OpenChannel's parabolic inlet ρ·Σ u(z_i)·dp·t) within one buffer layer; the 3-D
DamBreak at a coarse dp for 0.2 s: the front advances between the start and Ritter's ideal 2√(gH) front,
nothing blows up. Run them one at a time: ``pytest -m slow -s tests/cases/test_real_cases_run.py -k NAME``;
``PYSPHYS_REAL_TMAX=1`` runs every inlet/outlet case for 1 s instead.
"""

from __future__ import annotations

import json
import math
import os
import time
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2] / ".." / "shared" / "cases" / "dualsphysics"

FLOWCYL = "inletoutlet/01_FlowCylinder/CaseFlowCylinder_Re020_Def.xml"
CHANNEL = "inletoutlet/02_OpenChannel/CaseOpenChannel_Re100_Def.xml"
SHAPES = "inletoutlet/05_ShapesInlet3D/CaseShapesInlet3D_Def.xml"
BOX4 = "inletoutlet/06_Box4Inlet3D/CaseBox4Inlet3D_Def.xml"
DAMBREAK = "main/01_DamBreak/CaseDambreak_Def.xml"

KIND_FLUID = 3


# -- lattice arithmetic (independent of gencase and of the open-boundary code) ------------------------------
def nodes(lo: float, hi: float, dp: float) -> int:
    """Lattice nodes i·dp in [lo, hi]."""
    return math.floor(hi / dp + 1e-5) - math.ceil(lo / dp - 1e-5) + 1


def side(s: float, dp: float) -> int:
    """Points of one axis of a ``<box>`` zone (spec §1.3 c): n = ⌊s/dp⌋, +1 when the rest exceeds 0.95 dp."""
    n = math.floor(s / dp + 1e-9)
    return n + 1 + (1 if s - n * dp > 0.95 * dp else 0)


def circle(r: float, dp: float) -> int:
    """Points of a ``<circle>`` zone (spec §1.3 d)."""
    nr = max(1, math.floor((r + 0.25 * dp) / dp))
    return sum(max(1, math.floor((2 * math.pi * (k * r / nr) + 0.5 * dp) / dp)) for k in range(nr + 1))


def zones_flowcyl(dp):
    # templates: the left/right face of the fluid box, minus its top and bottom rows (overwritten by the lids)
    pts = nodes(-1.0, 1.0, dp) - 2
    return [(pts, 4), (pts, 4)]


def zones_channel(dp):
    pts = nodes(0.0, 1.04, dp) - 1          # the bed overwrites the bottom row; zsurf 1.04 keeps every point
    return [(pts, 4), (pts, 4)]


def zones_shapes(dp):
    return [(side(0.5, dp) * side(0.4, dp), 4), (side(0.4, dp) ** 2, 4), (circle(0.2, dp), 4)]


def zones_box4(dp):
    return [(nodes(-1.4, -0.8, dp) * nodes(0.2, 0.6, dp), 6)] * 4


#: the speed scale of each case [m/s]: inlet or initial speed (OpenChannel: 8 m/s at the surface of the
#: 16z − 8z² profile; DamBreak: Ritter's front speed 2√(gH) for H = 0.3 m)
USCALE = {"FlowCylinder": 1.0, "OpenChannel": 8.0, "ShapesInlet3D": 2.0, "Box4Inlet3D": 2.0,
          "DamBreak": 2 * math.sqrt(9.81 * 0.3)}

#: name -> (Case_Def.xml, own dp, fast-test dp, zone (points, layers) rule, {zone: U of a uniform inlet})
CASES = {
    "FlowCylinder": (FLOWCYL, 0.01, 0.02, zones_flowcyl, {0: 1.0}),
    "OpenChannel": (CHANNEL, 0.08, 0.08, zones_channel, {}),
    "ShapesInlet3D": (SHAPES, 0.02, 0.04, zones_shapes, {0: 2.0, 1: 2.0, 2: 2.0}),
    "Box4Inlet3D": (BOX4, 0.05, 0.05, zones_box4, {0: 2.0, 1: 2.0, 2: 2.0, 3: 2.0}),
    "DamBreak": (DAMBREAK, 0.0085, 0.04, None, {}),
}

#: simulated time of the slow runs [s] (own dp) and the reason when it is a fraction of the first second
SLOW_TMAX = {
    "FlowCylinder": 0.1,     # 53.7 k particles, dt ≈ 2.5e-4 s: 1 s took 3984 steps, 1174 s on 2 shared cores
    "OpenChannel": 2.0,      # 1.8 k particles: its first two seconds (~100 s)
    "ShapesInlet3D": 0.1,    # 21 k -> 157 k particles: its full 1 s took 11 552 steps, 81 min on one shared core
    "Box4Inlet3D": 0.2,      # 13-34 k particles: 1 s took 4890 steps, 618 s on 2 shared cores
}


# -- helpers ---------------------------------------------------------------------------------------------------
def _need(rel: str) -> Path:
    path = ROOT / rel
    if not path.is_file():
        pytest.skip(f"{path} is not available")
    return path


def _states(out: Path) -> list[dict]:
    from pysphys.simulation import load_state
    files = sorted((out / "data").glob("State_*.npz"))
    return [load_state(str(f)) for f in files]


def _scalars(st: dict) -> dict:
    from pysphys.simulation import state_scalars
    return state_scalars(st)


def _inout(st: dict):
    from pysphys.boundaries.inout import InOutState
    return InOutState.from_dict({k[6:]: v for k, v in st.items() if k.startswith("inout_")})


def _report(st: dict) -> dict:
    from pysphys.boundaries.inout import inout_report
    return inout_report(_inout(st))


def run_real(name: str, dp: float, tmp: Path, **opts):
    """gencase at ``dp`` + solver with ``opts`` (run_case options); returns (gencase result, summary, states,
    the processed case, wall times)."""
    from pysphys.case import load_case
    from pysphys.gencase import run_gencase
    from pysphys.simulation import run_case

    path = _need(CASES[name][0])
    t0 = time.perf_counter()
    res = run_gencase(str(path), str(tmp / "Case"), dp=dp)
    t1 = time.perf_counter()
    opts.setdefault("progress", False)
    opts.setdefault("keep_states", 0)      # the checks below read the State of every Part
    summary = run_case(str(tmp / "Case"), str(tmp / "out"), **opts)
    t2 = time.perf_counter()
    case = load_case(str(tmp / "Case.xml"))
    return res, summary, _states(tmp / "out"), case, (t1 - t0, t2 - t1)


def check_state(st: dict, case, *, u_max: float) -> None:
    """No NaN, densities inside RhopOut, speeds below u_max."""
    p = case.execution.parameters
    pos, vel, rhop = st["p_pos"], st["p_vel"], st["p_rhop"]
    assert np.all(np.isfinite(pos)) and np.all(np.isfinite(vel)) and np.all(np.isfinite(rhop))
    assert rhop.min() >= p.RhopOutMin and rhop.max() <= p.RhopOutMax, (rhop.min(), rhop.max())
    fl = st["p_kind"] == KIND_FLUID
    speed = np.linalg.norm(vel[fl], axis=1)
    assert speed.max(initial=0.0) < u_max, speed.max()


def check_books(st0: dict, st: dict, sim_nout: dict | None = None) -> dict:
    """The engine's particle count and exclusions against the open-boundary counters; the ledger closes."""
    sc = _scalars(st)
    nout = sim_nout if sim_nout is not None else sc["nout"]
    n0, n = len(st0["p_idp"]), len(st["p_idp"])
    assert len(np.unique(st["p_idp"])) == n                                  # no id twice
    engine_out = nout["pos"] + nout["rhop"] + nout["mov"] + nout["nan"]
    if not any(k.startswith("inout_") for k in st):
        nout0 = _scalars(st0)["nout"]
        assert n == n0 - (engine_out - (nout0["pos"] + nout0["rhop"] + nout0["mov"] + nout0["nan"]))
        return {}
    io, io0 = _inout(st), _inout(st0)
    created = int(io.cnt_created.sum() - io0.cnt_created.sum())
    gone = int(io.cnt_deleted.sum() + io.cnt_removed.sum() - io0.cnt_deleted.sum() - io0.cnt_removed.sum())
    nout0 = _scalars(st0)["nout"]
    engine_out0 = nout0["pos"] + nout0["rhop"] + nout0["mov"] + nout0["nan"]
    assert n == n0 + created - gone - (engine_out - engine_out0), (n, n0, created, gone, engine_out)
    assert nout["inout"] == int(io.cnt_deleted.sum() + io.cnt_removed.sum())
    # particles the engine excluded are either ordinary fluid or buffer particles: nothing else goes missing
    assert io.lost_fluid_other + int(io.cnt_lost_other.sum()) == engine_out
    rep = _report(st)
    led = rep["ledger"]
    m = float(io.massfluid)
    assert abs(led["closure"]) <= 1e-9 * max(1.0, led["fluid_mass"])
    assert abs(led["buffer_closure"]) <= 1e-9 * max(1.0, led["buffer_mass"])
    fluid = (st["p_kind"] == KIND_FLUID) & (st["p_izone"] < 0)
    assert led["fluid_mass"] == pytest.approx(np.count_nonzero(fluid) * m, rel=1e-12)
    for z in rep["zones"]:
        assert z["buffer_now"] == np.count_nonzero(st["p_izone"] == z["zone"])
    return rep


# -- fast: every case, coarse dp, 4 steps ----------------------------------------------------------------------
@pytest.mark.parametrize("name", list(CASES))
def test_real_case_runs(name, tmp_path):
    rel, own_dp, dp, zone_rule, uniform = CASES[name]
    res, s, states, case, _ = run_real(name, dp, tmp_path, nsteps=4, tout=1e3)
    assert s.stopped == "nsteps" and s.nsteps == 4 and len(states) == 2
    st0, st = states
    sc = case.execution.constants
    dim = 2 if res.is2d else 3
    assert sc.massfluid == pytest.approx(sc.rhop0 * dp ** dim, rel=1e-9)
    # the Case.bi4 gencase wrote is what the solver started from
    assert s.np_initial == res.blocks.np
    # nothing excluded in 4 steps (no particle moves by dp), the state is sane: no fluid faster than 1.2 x the
    # case's own speed scale, which is itself below c0/5 (weak compressibility, c0² = B·γ/ρ0)
    assert sum(s.nout.values()) == 0, s.nout
    cs0 = math.sqrt(sc.b * sc.gamma / sc.rhop0)
    assert USCALE[name] < 0.2 * cs0
    for state in states:
        check_state(state, case, u_max=1.2 * USCALE[name])
    books = check_books(st0, st, s.nout)
    if zone_rule is None:
        assert len(st["p_idp"]) == res.blocks.np
        return
    expect = zone_rule(dp)
    io0 = _inout(st0)
    # buffers after set-up: points x layers, every zone
    assert np.diff(io0.pts_ptr).tolist() == [p for p, _ in expect]
    assert [int(np.count_nonzero(st0["p_izone"] == k)) for k in range(len(expect))] == [p * L for p, L in expect]
    # the templates are gone: the fluid left is the gencase fluid of non-template blocks minus set-up exclusions
    tmpl = {z.geometry.mkfluid for z in case.execution.special.inout.zones if z.geometry.shape == "particles"}
    nfl_gencase = sum(b.count for b in res.blocks.blocks if b.kind == "fluid" and b.mkrel not in tmpl)
    fl0 = (st0["p_kind"] == KIND_FLUID) & (st0["p_izone"] < 0)
    assert np.count_nonzero(fl0) == nfl_gencase - int(io0.cnt_excluded.sum())
    assert len(st0["p_idp"]) == res.blocks.np - sum(b.count for b in res.blocks.blocks
                                                     if b.kind == "fluid" and b.mkrel in tmpl) \
        + sum(p * L for p, L in expect) - int(io0.cnt_excluded.sum())
    # 4 steps move a uniform inlet's buffer by U t < dp: at most its front layer was released
    for k, u in uniform.items():
        rel_k = books["zones"][k]["released"]
        assert u * s.time < dp and 0 <= rel_k <= expect[k][0]


# -- slow: the inlet/outlet cases at their own dp ----------------------------------------------------------------
def _slow_run(name, tmp_path, tmax, nparts=10):
    rel, dp, _, zone_rule, uniform = CASES[name]
    res, s, states, case, (tgen, tsolve) = run_real(name, dp, tmp_path, tmax=tmax, tout=tmax / nparts)
    psps = s.particle_steps_per_s
    print(f"\n{name}: dp={dp} np {s.np_initial}->{s.np_final} steps={s.nsteps} t={s.time:.4g} s "
          f"gencase {tgen:.1f} s solver {tsolve:.1f} s ({s.simruntime:.1f} s loop) {psps:.3g} particle-steps/s "
          f"nout={s.nout}")
    # the last step may overshoot TimeMax by less than one dt (as DualSPHysics' loop does)
    assert s.stopped == "tmax" and tmax - 1e-12 <= s.time < tmax + 2.0 * s.time / s.nsteps
    assert len(states) == s.nparts == nparts + 1
    return res, s, states, case, dp, zone_rule(dp), uniform


#: non-uniform inlets with an analytic profile: OpenChannel's inlet (zone 0) is <velocity3> through
#: (z, u) = (0, 0), (0.5, 6), (1, 8): u(z) = 16 z − 8 z² (spec §2.4, parabolic)
PROFILE = {"OpenChannel": {0: lambda z: 16.0 * z - 8.0 * z * z}}


def _released_check(name, st0, rep, expect, uniform, t, dp):
    """Inflow ρ·Σ u(z_i)·dp^(dim−1)·t over the zone's points (uniform: ρ·U·A·t with A = points·dp^(dim−1)):
    released particles = Σ_i u(z_i)·t/dp within one layer (each point releases one particle per dp/u_i after
    the first dp/2). Returns {zone: (released, predicted)}."""
    io0 = _inout(st0)
    rates = {k: np.full(expect[k][0], u) for k, u in uniform.items()}
    for k, prof in PROFILE.get(name, {}).items():
        rates[k] = prof(io0.zone_points(k)[:, 2])
    out = {}
    for k, u in rates.items():
        pts = expect[k][0]
        pred = float(np.sum(u)) * t / dp
        got = rep["zones"][k]["released"]
        assert abs(got - pred) <= pts, (k, got, pred)
        out[k] = (got, pred)
    return out


@pytest.mark.slow
@pytest.mark.parametrize("name", list(SLOW_TMAX))
def test_real_inout_case_own_dp(name, tmp_path):
    """PYSPHYS_REAL_TMAX=1 (seconds) runs every case for that long instead of SLOW_TMAX."""
    tmax = float(os.environ.get("PYSPHYS_REAL_TMAX", SLOW_TMAX[name]))
    res, s, states, case, dp, expect, uniform = _slow_run(name, tmp_path, tmax)
    st0 = states[0]
    m = float(_inout(st0).massfluid)
    fl_mass0 = _report(st0)["ledger"]["fluid_mass"]
    for st in states[1:]:
        # no blow-up: speeds stay within a few times the case's speed scale (+ free fall). Box4Inlet3D's DBC
        # window edges are compressed by the buffers streaming past them (ρ ≈ 1050 at t = 0.015 s, before the
        # first release; no density diffusion in this case) and push the released fluid to ≈ 3 U
        # (integration_findings.md F2), hence 4 U rather than 2 U.
        check_state(st, case, u_max=4.0 * USCALE[name] + 9.81 * tmax)
        rep = check_books(st0, st)
        t = _scalars(st)["t"]
        flows = _released_check(name, st0, rep, expect, uniform, t, dp)
        for z in rep["zones"]:     # refilling 0/1 with every point below zsurf: the buffers stay full
            if case.execution.special.inout.zones[z["zone"]].refilling in (0, 1):
                assert z["buffer_now"] == expect[z["zone"]][0] * expect[z["zone"]][1], z
        led = rep["ledger"]
        if name in ("FlowCylinder", "OpenChannel"):
            # a channel running full: what comes in goes out, the fluid mass stays within a few %
            assert abs(led["fluid_mass"] - fl_mass0) <= 0.03 * fl_mass0, (t, led["fluid_mass"], fl_mass0)
        else:
            # jets into air / a draining tank: the fluid is what was released, less what left the domain
            inflow = sum(expect[k][0] * u * t / dp for k, u in uniform.items()) * m
            assert led["fluid_mass"] <= inflow + m * sum(e[0] for e in expect)
            assert led["fluid_mass"] >= 0.9 * inflow - m * sum(e[0] for e in expect), (t, led, inflow)
    print(f"  fluid mass {fl_mass0:.6g} -> {led['fluid_mass']:.6g} kg, closure {led['closure']:.3g} kg, "
          f"in {led['mass_in']:.6g} out {led['mass_out']:.6g} lost {led['mass_lost_other']:.6g} kg; "
          + "; ".join(f"zone {z['zone']}: released {z['released']} converted {z['converted']} removed "
                      f"{z['removed']} deleted {z['deleted']} buffer {z['buffer_now']}" for z in rep["zones"]))
    for k, (got, pred) in flows.items():
        print(f"  zone {k}: released {got} vs rho*Q*t/m = {pred:.1f} (t = {t:.4g} s)")


@pytest.mark.slow
def test_dambreak_front_coarse(tmp_path):
    """3-D DamBreak (water column 0.4 x 0.67 x 0.3 m) at dp = 0.025 for 0.2 s: the front leaves x = 0.4,
    accelerates from rest and moves by more than H/2, but stays behind Ritter's ideal dam-break front
    0.4 + 2√(gH)·t (measured: 0.637 m at 0.2 s, i.e. 35 % of Ritter's advance; α = 0.1 artificial viscosity at
    H/dp = 12 is a Reynolds number of ~35); no NaN, nothing lost."""
    dp, tmax = 0.025, 0.2
    res, s, states, case, (tgen, tsolve) = run_real("DamBreak", dp, tmp_path, tmax=tmax, tout=0.05)
    print(f"\nDamBreak: dp={dp} np={s.np_initial} steps={s.nsteps} t={s.time:.4g} s gencase {tgen:.1f} s "
          f"solver {tsolve:.1f} s {s.particle_steps_per_s:.3g} particle-steps/s nout={s.nout}")
    assert s.stopped == "tmax"
    g, H = 9.81, 0.3
    front = []
    for st in states:
        check_state(st, case, u_max=2.0 * 2 * math.sqrt(g * H))
        check_books(states[0], st)
        fl = st["p_kind"] == KIND_FLUID
        front.append(float(np.quantile(st["p_pos"][fl, 0], 0.999)))
    times = [_scalars(st)["t"] for st in states]
    assert front[0] == pytest.approx(0.4, abs=dp)
    speed = np.diff(front) / np.diff(times)
    assert np.all(speed > 0) and np.all(np.diff(speed) > 0), (front, speed)   # advancing, accelerating from rest
    # it really broke (the front moved by more than H/2) but stays behind Ritter's ideal-fluid front
    assert 0.4 + 0.5 * H < front[-1] < 0.4 + 2 * math.sqrt(g * H) * times[-1], front
    print(f"  front x = {[round(f, 3) for f in front]} m at t = {[round(t, 3) for t in times]} s; "
          f"speeds {np.round(speed, 2).tolist()} m/s; Ritter 2*sqrt(gH) = {2 * math.sqrt(g * H):.2f} m/s")
    assert sum(s.nout.values()) <= 0.001 * s.np_initial, s.nout


# -- the same through the command line ----------------------------------------------------------------------------
def test_real_case_through_cli(tmp_path):
    """``pysphys gencase`` + ``pysphys solver --nsteps 3`` on OpenChannel at its own dp (1757 particles)."""
    from click.testing import CliRunner

    from pysphys.cli.main import main

    path = _need(CHANNEL)
    r = CliRunner().invoke(main, ["gencase", str(path), str(tmp_path / "Case"), "-q"])
    assert r.exit_code == 0, r.output
    r = CliRunner().invoke(main, ["solver", str(tmp_path / "Case"), str(tmp_path / "out"), "--nsteps", "3",
                                  "--threads", "1", "-q"])
    assert r.exit_code == 0, r.output
    # 1757 gencase particles - 2 x 13 template points + 2 x 13 x 4 buffer particles
    assert "3 steps" in r.output and f"{1757 - 26 + 104} particles (0 excluded)" in r.output, r.output
    assert "stopped by nsteps" in r.output
    assert "InOut report" in (tmp_path / "out" / "Run.out").read_text()


def test_coarse_dp_that_does_not_fit_is_one_line_error(tmp_path):
    """FlowCylinder at dp = 0.04: the fluid box starts at x = −0.51, so the inlet's 4 layers + 1 reach
    x = −0.48 − 4·0.04 = −0.64, beyond the lids' end at −0.6 (the default domain): the buffer would leave the
    domain (spec §1.3, domain check). The solver says so in one line with file and line, no traceback."""
    from click.testing import CliRunner

    from pysphys.cli.main import main

    path = _need(FLOWCYL)
    r = CliRunner().invoke(main, ["gencase", str(path), str(tmp_path / "Case"), "--dp", "0.04", "-q"])
    assert r.exit_code == 0, r.output
    r = CliRunner().invoke(main, ["solver", str(tmp_path / "Case"), str(tmp_path / "out"), "--nsteps", "1",
                                  "--threads", "1", "-q"])
    assert r.exit_code != 0
    err = [ln for ln in r.output.splitlines() if "outside the simulation domain" in ln]
    assert len(err) == 1 and "Case.xml:" in err[0] and "zone 0" in err[0], r.output
    assert "Traceback" not in r.output


def test_real_inout_case_resumes_bit_exact(tmp_path):
    """OpenChannel (advanced refilling, calculated zsurf) killed after its first Part and resumed ends in the
    state of the uninterrupted run, bit for bit."""
    from pysphys.gencase import run_gencase
    from pysphys.simulation import load_state, run_case

    path = _need(CHANNEL)
    run_gencase(str(path), str(tmp_path / "Case"))
    kw = dict(tout=0.01, progress=False, threads=1)
    a = run_case(str(tmp_path / "Case"), str(tmp_path / "a"), tmax=0.02, **kw)
    run_case(str(tmp_path / "Case"), str(tmp_path / "b"), tmax=0.01, **kw)
    b = run_case(str(tmp_path / "Case"), str(tmp_path / "b"), tmax=0.02, resume=True, **kw)
    assert a.nsteps == b.nsteps > 20
    sa, sb = (load_state(str(tmp_path / x / "data" / "State_0002.npz")) for x in "ab")
    for k in ("p_idp", "p_pos", "p_vel", "p_rhop", "p_izone", "inout_cnt_released", "inout_cnt_deleted"):
        np.testing.assert_array_equal(sa[k], sb[k], err_msg=k)


def test_real_case_post_processing(tmp_path):
    """FlowCylinder at dp = 0.02 for 0.02 s (3 Parts) through the post-processing commands: ComputeForces on the
    cylinder (drag of the impulsively started flow pushes it downstream, no lift by symmetry), PartVTK of the
    fluid (one file per Part with every fluid particle, buffers included), MeasureTool upstream (the free
    stream 1 m/s of <initials>)."""
    import meshio
    from click.testing import CliRunner

    from pysphys.cli.main import main
    from pysphys.post.forces import read_forces_csv

    res, s, states, case, _ = run_real("FlowCylinder", 0.02, tmp_path, tmax=0.02, tout=0.01, threads=1)
    assert s.nparts == 3
    out = tmp_path / "out"
    cyl = next(b.mk for b in res.blocks.blocks if b.kind == "fixed" and b.mkrel == 0)
    r = CliRunner().invoke(main, ["computeforces", str(out), "--onlymk", str(cyl), "--savecsv", "forces.csv",
                                  "-q"])
    assert r.exit_code == 0, r.output
    f = read_forces_csv(str(out / "forces.csv"))
    fx, fz = f["ForceFluid.x [N]"], f["ForceFluid.z [N]"]
    assert len(fx) == 3 and np.all(np.isfinite(fx)) and fx[-1] > 0, fx
    assert np.all(np.abs(fz) <= 0.05 * abs(fx[-1]) + 1e-9), (fx, fz)      # the case is symmetric about z = 0
    r = CliRunner().invoke(main, ["partvtk", str(out), "--savevtk", "vtk/PartFluid", "--onlytype", "fluid",
                                  "--vars", "vel,rhop,izone", "-q"])
    assert r.exit_code == 0, r.output
    files = sorted((out / "vtk").glob("PartFluid_*.vtk"))
    assert len(files) == 3
    for fvtk, st in zip(files, states):
        m = meshio.read(str(fvtk))
        assert len(m.points) == np.count_nonzero(st["p_kind"] == KIND_FLUID)
    r = CliRunner().invoke(main, ["measuretool", str(out), "--pointsdef", "pt:-0.3,0,0.5", "--vars", "vel",
                                  "--savecsv", "probe/P", "-q"])
    assert r.exit_code == 0, r.output
    rows = [ln.split(";") for ln in (out / "probe" / "P_Vel.csv").read_text().splitlines() if ln.strip()]
    i = next(k for k, r in enumerate(rows) if r[0] == "Part")
    col = rows[i].index("Vel.x_0 [m/s]")
    ux = np.array([float(r[col]) for r in rows[i + 1:]])
    assert len(ux) == 3 and np.allclose(ux, 1.0, atol=0.01), ux
