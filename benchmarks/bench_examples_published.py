"""What the inlet/outlet examples cost at their published resolution: the particle-steps of the whole run,
projected from a finished default-resolution run, and a short run at the published dp for its time step, its
memory and its cost per particle-step.

The projection: a finished default-resolution run of the same folder (``--ref EXAMPLE=OUT[:CPU_S]``, e.g. the
``out_dp0.05`` that ``make run`` wrote, with its CPU seconds from ``time``) gives the particle-steps of the whole
run (the sum over its RunPARTs rows of NpSim x Steps, split into boundary and fluid); the boundary part scaled by
the published gencase's boundary count over the reference's (walls of a fixed number of layers scale as
dp^-(dim-1)), the fluid part by (dp_ref/dp_pub)^dim (dp_ref from its RunConfig.json), both by the step ratio
dt_ref/dt_pub (dt_pub from the short run), they are the published run's particle-steps; divided by the
reference run's rate (particle-steps per CPU second: CPU_S given, or ``--rate-steps K``: its last State resumed
for K steps on one thread and timed by the CPU clock; else per wall second from its Run.out, an upper bound of
the time on a shared machine) they are its CPU time on one core. Checked on
08_ImpingingJet: 1.47e8 particle-steps at dp 0.001 projected 8.7e8 at dp 0.0005 (0.39 h of CPU), the run made
9.99e8 (0.47 h); its rate per CPU second was 5.4e5 at dp 0.001 and 5.9e5 at 0.0005. 04_Waves2D: projected 1.2 h,
the run took 1.35 h. The short run's own rate is printed too, but
inlets that fill an empty domain start with few neighbours and run several times faster than the filled run:
it is not used for the projection.

Usage::

    .venv/bin/python benchmarks/bench_examples_published.py --steps 30 \\
        --ref 07_CurrentHull=/tmp/val/full07_dp0.05 --ref 08_ImpingingJet=/tmp/val/full08_dp0.001:270 07_ 08_

Prints one row per example: dp, particles, CPU s per step and particle-steps per CPU second of the short run,
dt, peak memory (RSS of this process, gencase included: run one example per process to read it), the
reference run's particle-steps, dt and rate, and the projected particle-steps and time on one core.
"""

from __future__ import annotations

import argparse
import csv
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
EX = REPO / "examples" / "inletoutlet"

#: folder -> (published dp, dimension)
PUBLISHED = {
    "01_FlowCylinder": (0.01, 2),
    "02_OpenChannel": (1.0 / 13.0, 2),
    "03_ReverseFlow": (0.025, 2),
    "04_Waves2D": (0.01, 2),
    "05_ShapesInlet3D": (0.02, 3),
    "06_Box4Inlet3D": (0.05, 3),
    "07_CurrentHull": (0.01, 3),
    "08_ImpingingJet": (0.0005, 2),
}


def _inputs(folder: str, dst: Path) -> Path:
    """The example's Case_Def.xml in a copy of its folder with its generated inputs made."""
    import shutil
    shutil.copytree(EX / folder, dst, ignore=shutil.ignore_patterns("out*", "*.png"))
    if folder == "07_CurrentHull":
        subprocess.run([sys.executable, "make_hull.py", "--out", "Hull.stl"], cwd=dst, check=True,
                       capture_output=True)
    if folder == "04_Waves2D":
        subprocess.run([sys.executable, "make_waves.py", "--out", "waves.csv"], cwd=dst, check=True,
                       capture_output=True)
    return dst / "Case_Def.xml"


def _runparts(out: str) -> list[dict]:
    """The rows of a finished run's RunPARTs.csv."""
    with open(os.path.join(out, "RunPARTs.csv"), newline="") as f:
        return list(csv.DictReader(f, delimiter=";"))


def ref_particle_steps(rows: list[dict], out: str) -> tuple[float, float, float, float, float]:
    """(sum of NpSim x Steps, mean dt [s], wall particle-steps/s of Run.out, boundary and fluid parts of the sum)
    of a finished run, from its RunPARTs rows."""
    ps = sum(float(r["NpSim"]) * float(r["Steps"]) for r in rows)
    psb = sum(float(r["NpbSim"]) * float(r["Steps"]) for r in rows)
    steps = int(sum(float(r["Steps"]) for r in rows))
    tend = float(rows[-1]["TimeStep [s]"])
    wall_rate = float("nan")
    runout = os.path.join(out, "Run.out")
    if os.path.exists(runout):
        for line in open(runout):
            if line.strip().startswith("Particle-steps per second:"):
                wall_rate = float(line.split(":")[1])
    return ps, tend / max(steps, 1), wall_rate, psb, ps - psb


def ref_dp(out: str) -> float:
    """dp of a finished run (its RunConfig.json)."""
    import json
    with open(os.path.join(out, "RunConfig.json")) as f:
        return float(json.load(f)["constants"]["dp"])


def _ref_nb(out: str) -> int:
    """Boundary particles of a finished run (its processed Case.xml)."""
    from pysphys.case import load_case
    xml = next(p for p in Path(out).glob("*.xml") if not p.name.startswith("Run"))
    return load_case(str(xml)).execution.particles.nb


def developed_rate(out: str, rows: list[dict], dt_ref: float, steps: int, work: Path, visco: float | None) -> float:
    """Particle-steps per CPU second of the reference run in its developed state: a copy of its last State is
    resumed for about ``steps`` steps on one thread, timed by this process's CPU clock."""
    import shutil
    from pysphys.simulation import Simulation, run_case
    src = Path(out)
    dst = work / ("ref_" + src.name)
    (dst / "data").mkdir(parents=True)
    for f in src.iterdir():
        if f.is_file():
            shutil.copy2(f, dst / f.name)
    last = Path(Simulation.last_state(str(src)))
    k = last.stem.split("_")[1]
    for name in (last.name, f"Part_{k}.bi4", "Part_Head.ibi4", "PartOut_000.obi4"):
        if (src / "data" / name).exists():
            shutil.copy2(src / "data" / name, dst / "data" / name)
    t_last = float(rows[-1]["TimeStep [s]"])
    np_last = float(rows[-1]["NpSim"])
    casebase = str(next(p for p in dst.glob("*.xml") if not p.name.startswith("Run"))).removesuffix(".xml")
    kw = dict(threads=1, progress=False, resume=True, tmax=t_last + steps * dt_ref, tout=1e9)
    if visco is not None:
        kw["visco"] = visco
    c0 = time.process_time()
    s = run_case(casebase, str(dst), **kw)
    cpu = time.process_time() - c0
    nst = s.nsteps - int(sum(float(r["Steps"]) for r in rows))
    return 0.5 * (np_last + s.np_final) * nst / cpu


def bench(folder: str, steps: int, work: Path, visco: float | None) -> dict:
    from pysphys.gencase import run_gencase
    from pysphys.simulation import run_case
    dp, _ = PUBLISHED[folder]
    xml = _inputs(folder, work / folder)
    t0 = time.perf_counter()
    res = run_gencase(str(xml), str(work / folder / "out" / "Case"), dp=dp)
    tgen = time.perf_counter() - t0
    # the engine times its own loop (set-up, numba compilation and the first Part excluded)
    kw = dict(no_parts=True, threads=1, progress=False)
    if visco is not None:
        kw["visco"] = visco
    s = run_case(str(work / folder / "out" / "Case"), str(work / folder / "run"), nsteps=steps, **kw)
    loop = s.simruntime
    np_mean = 0.5 * (res.blocks.np + s.np_final)
    return {"dp": dp, "np": res.blocks.np, "nb": res.blocks.nb, "np_final": s.np_final, "gencase_s": tgen,
            "loop_per_step": loop / s.nsteps, "psps_short": np_mean * s.nsteps / loop, "dt": s.time / s.nsteps,
            "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("examples", nargs="*", help="example folders (substring match); default: all")
    ap.add_argument("--steps", type=int, default=30,
                    help="steps at the published dp for its time step (the first steps run at a larger dt: "
                         "08 gave 2.83e-6 s over 20 steps, 2.45e-6 over 100)")
    ap.add_argument("--ref", action="append", default=[], help="EXAMPLE=OUT[:CPU_S]: a finished default-dp run (and its CPU seconds)")
    ap.add_argument("--rate-steps", type=int, default=0,
                    help="measure the reference run's rate by resuming its last state for this many steps")
    ap.add_argument("--visco", type=float, help="override Visco (01 at Re 100: 0.002, Re 200: 0.001)")
    a = ap.parse_args()
    refs = dict(r.split("=", 1) for r in a.ref)
    names = [n for n in PUBLISHED if not a.examples or any(s in n for s in a.examples)]
    print("| example | dp | particles (start → after N steps) | short run: loop s/step, particle-steps/s (wall, 1 thread) | "
          "dt [s] | peak RSS [MB] | reference: particle-steps, dt, rate | projected particle-steps | "
          "projected time on one core |")
    print("|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for n in names:
            r = bench(n, a.steps, Path(tmp), a.visco)
            proj, refcol, psproj = "no --ref", "", ""
            if n in refs:
                out, _, cpu_s = refs[n].partition(":")
                rows = _runparts(out)
                ps, dt_def, wall_rate, psb, psf = ref_particle_steps(rows, out)
                if cpu_s:
                    rate, how = ps / float(cpu_s), "CPU, the reference run's own"
                elif a.rate_steps:
                    rate = developed_rate(out, rows, dt_def, a.rate_steps, Path(tmp), a.visco)
                    how = "CPU, developed state"
                else:
                    rate, how = wall_rate, "wall, upper bound"
                dp_pub, dim = PUBLISHED[n]
                dp_def = ref_dp(out)
                # boundary particles scale as the published gencase says (walls of a fixed number of layers
                # scale as dp^-(dim-1)), the fluid as the volume (dp^-dim)
                nb_def = _ref_nb(out)
                ps_pub = (psb * r["nb"] / nb_def + psf * (dp_def / dp_pub) ** dim) * (dt_def / r["dt"])
                hours = ps_pub / rate / 3600.0
                proj = f"{hours:.2f} h ({how})"
                refcol = f"{ps:.3g}, {dt_def:.3g}, {rate:.3g}/s"
                psproj = f"{ps_pub:.3g}"
            print(f"| {n} | {r['dp']:.4g} | {r['np']} → {r['np_final']} | {r['loop_per_step']:.3g}, "
                  f"{r['psps_short']:.3g} | {r['dt']:.3g} | {r['rss_mb']:.0f} | {refcol} | {psproj} | {proj} |",
                  flush=True)


if __name__ == "__main__":
    main()
