"""Checks of 01_FlowCylinder: drag, lift and shedding frequency of the cylinder against the literature.

Usage:
    python validate.py OUT [OUT2 ...] [--re 20] [--window T0:T1] [--strict]

Each OUT is a finished run of this folder (`make run`), all at the same Reynolds number; with several
OUT (different dp) a convergence table and figure are written too. For each run the force on the
cylinder (global mk 10 = mkbound 0) is recomputed from the Part files exactly as `pysphys computeforces`
does (pysphys.post.forces), and:

    Cd = 2 Fx / (rho U^2 D), Cl = 2 Fz / (rho U^2 D) (per metre of span), D = 0.2 m, U = 1 m/s
    mean Cd over the window (default: the second half of the run)
    Cl amplitude = amplitude of the sinusoid at the shedding frequency fitted to Cl over the window (least
    squares; the fundamental, what the literature quotes for a periodic wake); (max - min)/2, which SPH's
    pressure noise inflates, is reported beside it; St = f D / U from the FFT of Cl (Re 100, 200)
    the split of Cd (informative): its pressure part is the force recomputed with the viscosity set to 0 (what
    `pysphys computeforces --viscolam 0:1` gives), its viscous part (skin friction) the rest

A cylinder with mDBC normals (<norcylinder>) has its forces computed with the boundary densities extrapolated
again from each Part's fluid (`computeforces --mdbc-refresh`), not with the stored ones.

When is a check decided? Re 20 is a steady flow: the run decides once its Cd has settled, i.e. the
means of the two halves of the window differ by less than 2 % and the window starts after 1.5 s
(7.5 D/U, past the start-up impulse). Its Cl check is on the mean of Cl (a symmetric wake has no mean
lift); the raw (max - min)/2 of an SPH force signal is pressure noise and is reported only. Re 100 and
200 shed vortices: they decide from t_end >= 6 s, with the FFT of Cl over the window.

The channel walls are 10 D apart (blockage D/H = 10 %): the measured Cd is corrected to an unbounded
stream with the solid + wake blockage of pysphys.post.coefficients (Maskell-type, (1 + eps)^2), and St with
the same velocity factor (St / (1 + eps)), before they are compared with the unconfined values of
/work/shared/spec/validation.md (Dennis & Chang 1970, Fornberg 1980, Williamson 1996, Braza 1986 ...).
Informative rows compare the measured values with pysphys' own lattice-Boltzmann solution of this very
channel (lbm_reference.py, lbm_confined.json; README "A confined reference"), which shows what the blockage
does; they decide nothing. Writes OUT/cd_cl.png, OUT/validation.json and, for several runs, the
convergence table OUT_first/convergence.md and convergence.png.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import Check, in_band, open_run, pyplot, sinusoid_fit, write_report, exit_status  # noqa: E402

D, U, H = 0.2, 1.0, 2.0
LBM_COLLECTION = Path(__file__).resolve().parent / "lbm_confined.json"   # `make lbm`: the confined reference
MK_CYLINDER = 10                      # mkbound 0 + mkboundfirst 10

# unconfined references (validation.md): (Cd lo, Cd hi), (Cl amplitude lo, hi) or None, St or (lo, hi)
REFERENCE = {
    20: {"cd": (2.00, 2.05), "cl": None, "st": None, "src": "Dennis & Chang 1970; Fornberg 1980"},
    100: {"cd": (1.33, 1.37), "cl": (0.32, 0.34), "st": (0.164, 0.164), "src": "Williamson 1996"},
    200: {"cd": (1.2, 1.45), "cl": (0.5, 0.8), "st": (0.19, 0.21), "src": "Braza 1986; Liu 1998; Calhoun 2002"},
}
MARGIN = 0.05                         # accepted distance outside a reference band (relative)


def cylinder_is_mdbc(run) -> bool:
    """True when the cylinder's boundary particles carry mDBC normals (OUT/Case.bi4): its forces are then
    computed with the boundary densities extrapolated again from each Part (``computeforces --mdbc-refresh``),
    not with the stored ones (the mDBC value plus the step's continuity increment)."""
    from pysphys.io.bi4 import read_case_bi4
    from pysphys.io.parts import mk_kind_from_idp
    bi4 = run.out / "Case.bi4"
    if not bi4.exists():
        return False
    cb = read_case_bi4(str(bi4))
    if cb.boundnor is None:
        return False
    nb = len(cb.boundnor)
    mk, _ = mk_kind_from_idp(run.head.blocks, np.asarray(cb.idp[:nb]))
    nor = np.linalg.norm(cb.boundnor[mk == MK_CYLINDER], axis=1)
    return bool(nor.size and np.any(nor > 0.0))


def analyse(out: str, re: int, window):
    """Force coefficients of one run; also the pressure part (the force recomputed with the viscosity set to
    zero: the pressure, tensile and density terms only) and so the viscous (skin-friction) part of Cd."""
    from pysphys.post import coefficients as co
    from pysphys.post.forces import VISCO_LAMINAR, ViscoSettings, compute_force_series, load_force_setup
    run = open_run(out)
    refresh = cylinder_is_mdbc(run)
    setup = load_force_setup(str(run.out))
    series = compute_force_series(str(run.out), onlymk=str(MK_CYLINDER), setup=setup, mdbc_refresh=refresh)
    pres = compute_force_series(str(run.out), onlymk=str(MK_CYLINDER), setup=setup, mdbc_refresh=refresh,
                                visco=ViscoSettings(VISCO_LAMINAR, 0.0, 1.0))
    rho = run.head.run.rhop0
    cd, cl = co.force_coefficients(series.force, U, D, rho, 1.0, "x", "z")
    cdp, _ = co.force_coefficients(pres.force, U, D, rho, 1.0, "x", "z")
    t = series.time
    if window is None:
        t0 = max(0.5 * t[-1], 4.0 if re <= 40 else 0.5 * t[-1])
        window = (t0, float(t[-1])) if t0 < t[-1] else (0.5 * t[-1], float(t[-1]))
    s = co.summarize(t, cd, cl, lref=D, uref=U, window=window, channel=H)
    w = (t >= s["window"][0]) & (t <= s["window"][1])
    s["cd_pressure"] = float(np.mean(cdp[w]))
    s["cd_viscous"] = s["cd_mean"] - s["cd_pressure"]
    s["mdbc_refresh"] = refresh
    return run, series, cd, cl, s


def confined_checks(re: int, s: dict, lbm_runs: list) -> list:
    """Informative rows against pysphys' own lattice-Boltzmann solution of this very channel (10 % blockage,
    lids moving at U, the same inlet and outlet planes; lbm_reference.py, collected in lbm_confined.json by
    `make lbm`): not published data, so they decide nothing, but they tell the blockage's share of a
    difference from the unconfined literature from the SPH's own."""
    from lbm_reference import confined_reference

    def row(label, value, key):
        ref = confined_reference(lbm_runs, float(re), key)
        if value is None or ref is None:
            return None
        r = ref[key]
        return Check(f"{label} vs the confined reference (lattice Boltzmann of this channel, D = {ref['n']} "
                     "nodes)", value, f"{r:.4g}",
                     f"informative (pysphys' own LBM, lbm_reference.py; not published): {value / r - 1:+.1%}", None)

    rows = [row("mean Cd (measured)", s["cd_mean"], "cd_mean"),
            row("  pressure part", s["cd_pressure"], "cd_pressure"),
            row("  viscous part", s["cd_viscous"], "cd_viscous")]
    if re > 40:
        rows += [row("Cl amplitude (fundamental)", s.get("cl_fundamental"), "cl_amplitude"),
                 row("Strouhal number", s.get("strouhal"), "strouhal")]
    return [r for r in rows if r is not None]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="+", help="run folder(s) of this example")
    ap.add_argument("--re", type=int, default=20, choices=sorted(REFERENCE))
    ap.add_argument("--window", default=None, help="averaging window T0:T1 [s] (default: see above)")
    ap.add_argument("--strict", action="store_true", help="exit 1 when a check fails")
    a = ap.parse_args(argv)
    from pysphys.post import coefficients as co
    from lbm_reference import confined_reference, read_collection
    lbm_runs = read_collection(str(LBM_COLLECTION))
    window = co.parse_window(a.window) if a.window else None
    ref = REFERENCE[a.re]
    plt = pyplot()
    rows = []
    status = 0
    for out in a.out:
        run, series, cd, cl, s = analyse(out, a.re, window)
        t = series.time
        cd_u = s.get("cd_unconfined", co.unconfined_cd(s["cd_mean"], D, H))
        if a.re <= 40:
            w0, w1 = s["window"]
            wm = 0.5 * (w0 + w1)
            half1 = float(np.mean(cd[(t >= w0) & (t < wm)]))
            half2 = float(np.mean(cd[(t >= wm) & (t <= w1)]))
            drift = abs(half2 - half1) / abs(s["cd_mean"])
            reached = bool(w0 >= 1.5 and drift < 0.02)
            why = (f"settled: the two halves of the window differ by {drift:.1%}" if reached else
                   f"not decided: the window starts at {w0:.2f} s and its halves differ by {drift:.1%} "
                   "(needs >= 1.5 s and < 2 %)")
        else:
            reached = t[-1] >= 6.0
            why = "" if reached else f"not decided: the run ends at t = {t[-1]:.2f} s (needs >= 6 s of shedding)"
        split = [Check("  of which pressure (force recomputed with the viscosity set to 0)", s["cd_pressure"], "-",
                       "informative: where a drag deficit comes from", None),
                 Check("  of which viscous (skin friction: the rest)", s["cd_viscous"], "-", "informative", None)]
        checks = [Check(f"mean Cd (measured, blockage {D / H:.0%})", s["cd_mean"],
                        f"{co.confined_cd(ref['cd'][0], D, H):.3f}-{co.confined_cd(ref['cd'][1], D, H):.3f}",
                        "the unconfined band raised by the blockage factor", None),
                  Check("mean Cd corrected to an unbounded stream", cd_u, f"{ref['cd'][0]}-{ref['cd'][1]}",
                        f"within the band +-{MARGIN:.0%} ({ref['src']}); {why}",
                        in_band(cd_u, *ref["cd"], MARGIN) if reached else None)] + split
        if ref["cl"] is not None:
            w = (t >= s["window"][0]) & (t <= s["window"][1])
            f_fit, cl_fund = sinusoid_fit(t[w], cl[w], 0.5 * 0.12 * U / D, 2.0 * 0.25 * U / D)
            s["cl_fundamental"], s["strouhal_fit"] = cl_fund, f_fit * D / U
            checks.append(Check("Cl amplitude (fundamental: sinusoid fitted at the shedding frequency)", cl_fund,
                                f"{ref['cl'][0]}-{ref['cl'][1]}", f"within the band +-{MARGIN:.0%}",
                                in_band(cl_fund, *ref["cl"], MARGIN) if reached else None))
            checks.append(Check("Cl (max - min)/2 over the window (fundamental + SPH pressure noise)",
                                s["cl_amplitude"], f"{ref['cl'][0]}-{ref['cl'][1]}", "informative", None))
            st = s.get("strouhal")
            st_u = co.unconfined_strouhal(st, cd_u, D, H) if st else None
            s["strouhal_unconfined"] = st_u
            checks.append(Check("Strouhal number (FFT of Cl, measured)", st, f"{ref['st'][0]}-{ref['st'][1]}",
                                f"informative: the blockage raises it; frequency resolution "
                                f"{s.get('frequency_resolution') or float('nan'):.3g} Hz", None))
            checks.append(Check("Strouhal number corrected to an unbounded stream (St / (1 + eps), the "
                                "velocity of the drag's blockage correction)", st_u, f"{ref['st'][0]}-{ref['st'][1]}",
                                f"within the band +-{MARGIN:.0%}",
                                in_band(st_u, *ref["st"], MARGIN) if (reached and st_u) else None))
        else:
            checks.append(Check("mean Cl (steady, symmetric wake)", s["cl_mean"], 0.0,
                                f"|mean| below 0.05; {why}", (abs(s["cl_mean"]) < 0.05) if reached else None))
            checks.append(Check("Cl (max - min)/2 over the window (SPH pressure noise)", s["cl_amplitude"], 0.0,
                                "informative", None))
        checks += confined_checks(a.re, s, lbm_runs)
        # figure: Cd and Cl against time with the window
        fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
        ax[0].plot(t, cd, lw=1)
        ax[0].axhspan(co.confined_cd(ref["cd"][0], D, H), co.confined_cd(ref["cd"][1], D, H), color="g",
                      alpha=0.2, label="reference + 10 % blockage")
        lbm = confined_reference(lbm_runs, float(a.re), "cd_mean")
        if lbm is not None:
            ax[0].axhline(lbm["cd_mean"], color="k", ls="--", lw=1,
                          label=f"this channel by lattice Boltzmann (D = {lbm['n']} nodes)")
        ax[0].set_ylabel("Cd")
        ax[0].legend(loc="upper right")
        ax[1].plot(t, cl, lw=1, color="C1")
        ax[1].set_ylabel("Cl")
        ax[1].set_xlabel("t [s]")
        for x in ax:
            x.axvspan(*s["window"], color="0.85", zorder=0)
            x.grid(alpha=0.3)
        fig.suptitle(f"01_FlowCylinder Re = {a.re}, dp = {run.dp:g} m (D/dp = {D / run.dp:.0f})")
        fig.tight_layout()
        fig.savefig(run.out / "cd_cl.png", dpi=120)
        plt.close(fig)
        write_report(run.out, "01_FlowCylinder", checks, ["cd_cl.png"],
                     resolution={"dp": run.dp, "D/dp": D / run.dp, "Re": a.re, "t_end": float(t[-1]),
                                 "parts": len(t)},
                     notes=[f"blockage D/H = {D / H:.0%}: Cd measured {s['cd_mean']:.4f}, "
                            f"corrected {cd_u:.4f}", f"window {s['window'][0]:.3g}-{s['window'][1]:.3g} s"]
                     + (["mDBC cylinder: forces with the boundary densities extrapolated again per Part "
                         "(computeforces --mdbc-refresh)"] if s["mdbc_refresh"] else []),
                     measured={k: s.get(k) for k in ("cd_mean", "cd_std", "cd_pressure", "cd_viscous",
                                                     "cl_amplitude", "cl_fundamental", "strouhal", "strouhal_fit",
                                                     "strouhal_unconfined", "frequency", "window", "mdbc_refresh")}
                     | {"cd_unconfined": cd_u})
        status = max(status, exit_status(checks, a.strict))
        rows.append((run.dp, s["cd_mean"], cd_u, s.get("cl_fundamental", s["cl_amplitude"]), s.get("strouhal"),
                     float(t[-1]), run.out, s["cd_pressure"], s["cd_viscous"]))
    if len(rows) >= 2:
        rows.sort(key=lambda r: -r[0])
        first = Path(a.out[0])
        lines = [f"Convergence, Re = {a.re} (blockage {D / H:.0%}; reference Cd {ref['cd'][0]}-{ref['cd'][1]} "
                 f"unconfined)", "", "| dp [m] | D/dp | t_end [s] | Cd | Cd pressure | Cd viscous | Cd unconfined "
                 "| Cl amp. (fundamental; Re 20: (max - min)/2) | St |",
                 "|---|---|---|---|---|---|---|---|---|"]
        for dp, cdm, cdu, cla, st, te, _, cdp, cdv in rows:
            lines.append(f"| {dp:g} | {D / dp:g} | {te:.2f} | {cdm:.4f} | {cdp:.4f} | {cdv:.4f} | {cdu:.4f} | "
                         f"{cla:.4f} | {'-' if st is None else f'{st:.4f}'} |")
        (first / "convergence.md").write_text("\n".join(lines) + "\n")
        print("\n".join(lines))
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.plot([D / r[0] for r in rows], [r[2] for r in rows], "o-", label="Cd corrected")
        ax.plot([D / r[0] for r in rows], [r[1] for r in rows], "s--", label="Cd measured")
        ax.axhspan(*ref["cd"], color="g", alpha=0.2, label="reference (unconfined)")
        ax.set_xlabel("D / dp")
        ax.set_ylabel("mean Cd")
        ax.legend()
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(first / "convergence.png", dpi=120)
        plt.close(fig)
    return status


if __name__ == "__main__":
    sys.exit(main())
