"""Shared helpers of the examples' validate.py scripts (reading a run, checks, figures, the report).

Every validate.py computes its checks from a run folder OUT (what `make run` wrote: OUT/Case.xml,
OUT/data/Part_XXXX.bi4, OUT/data/PartOut_000.obi4, OUT/Run.out, and the post-processing files), writes
its figures as PNG into OUT, and a machine-readable report OUT/validation.json that
examples/inletoutlet/make_validation.py gathers into VALIDATION.md:

    {"example": "01_FlowCylinder", "out": "...", "resolution": {...}, "checks": [
        {"name": ..., "value": ..., "reference": ..., "criterion": ..., "pass": true|false|null}, ...],
     "figures": ["cd_cl.png", ...], "notes": [...], "commands": [...]}

``pass`` is null when a check cannot be decided from a short run (e.g. a mean over a window the run did
not reach); the script then says why in the check's criterion.
"""

from __future__ import annotations

import json
import math
import os
import sys
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


@dataclass
class Check:
    name: str
    value: float | str | None
    reference: float | str | None
    criterion: str
    passed: bool | None

    def line(self) -> str:
        mark = {True: "PASS", False: "FAIL", None: "n/a "}[self.passed]
        return f"  [{mark}] {self.name}: {_fmt(self.value)} (reference {_fmt(self.reference)}; {self.criterion})"


def _fmt(v) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        if not math.isfinite(v):
            return str(v)
        return f"{v:.4g}"
    return str(v)


def within(value, ref, rel):
    """True/False, or None when value is missing."""
    if value is None or not math.isfinite(value):
        return None
    return abs(value - ref) <= rel * abs(ref)


def in_band(value, lo, hi, margin=0.0):
    if value is None or not math.isfinite(value):
        return None
    return lo * (1 - margin) <= value <= hi * (1 + margin)


# ----------------------------------------------------------------------------------------------------------
# reading a run
# ----------------------------------------------------------------------------------------------------------
@dataclass
class Run:
    out: Path
    case: object                      # CaseDef of OUT/Case.xml
    head: object                      # PartHead
    parts: list = field(default_factory=list)   # [(ipart, path)]

    @property
    def dirdata(self) -> str:
        return str(self.out / "data")

    @property
    def dp(self) -> float:
        return float(self.head.run.dp)

    @property
    def mass(self) -> float:
        return float(self.head.run.massfluid)

    def part(self, i: int):
        from pysphys.io.parts import read_part
        return read_part(self.parts[i][1], self.head)

    def times(self) -> np.ndarray:
        return np.array([self.part(i).time for i in range(len(self.parts))])

    def partout(self):
        from pysphys.io.parts import read_partout
        p = os.path.join(self.dirdata, "PartOut_000.obi4")
        return read_partout(self.dirdata) if os.path.exists(p) else None

    def eos_pressure(self, rhop: np.ndarray) -> np.ndarray:
        """Tait: p = B ((rho/rhop0)^gamma - 1) [Pa]."""
        r = self.head.run
        return r.b * ((np.asarray(rhop) / r.rhop0) ** r.gamma - 1.0)

    def inout_report(self) -> dict | None:
        """The final open-boundary report (JSON line "InOut report" of Run.out), or None."""
        p = self.out / "Run.out"
        if not p.exists():
            return None
        for line in p.read_text(errors="replace").splitlines():
            if "InOut report" in line and "{" in line:
                try:
                    return json.loads(line[line.index("{"):])
                except json.JSONDecodeError:
                    return None
        return None


def open_run(out: str | os.PathLike) -> Run:
    from pysphys.case import load_case
    from pysphys.io.parts import list_parts, read_part_head
    out = Path(out)
    if not (out / "data").is_dir():
        raise SystemExit(f"{out}: no data/ folder (run `make run` first)")
    xmls = sorted(p for p in out.glob("*.xml") if not p.name.startswith("Run"))
    case = load_case(str(xmls[0])) if xmls else None
    head = read_part_head(str(out / "data"))
    parts = list_parts(str(out / "data"))
    if not parts:
        raise SystemExit(f"{out}/data: no Part files")
    return Run(out, case, head, parts)


def fluid_mask(p, include_buffer: bool = False) -> np.ndarray:
    """Ordinary fluid particles of a PartData (kind 3, izone < 0)."""
    kind = p.kind if p.kind is not None else None
    m = np.ones(len(p.idp), dtype=bool) if kind is None else (np.asarray(kind) == 3)
    if not include_buffer and p.izone is not None:
        m &= np.asarray(p.izone) < 0
    return m


def read_csv_columns(path: str | os.PathLike) -> dict[str, np.ndarray]:
    """A ';' (or ',') separated CSV with one header line (after '#' comments) -> {column: values}."""
    lines = [ln for ln in Path(path).read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    sep = ";" if ";" in lines[0] else ","
    names = [c.strip() for c in lines[0].split(sep)]
    rows = [[c.strip() for c in ln.split(sep)] for ln in lines[1:]]
    cols = {}
    for j, n in enumerate(names):
        try:
            cols[n] = np.array([float(r[j]) for r in rows if len(r) > j and r[j] != ""])
        except ValueError:
            cols[n] = np.array([r[j] for r in rows if len(r) > j])
    return cols


# ----------------------------------------------------------------------------------------------------------
# signals
# ----------------------------------------------------------------------------------------------------------
def zero_crossing_period(t: np.ndarray, s: np.ndarray) -> float:
    """Mean period from the up-crossings of s - mean(s) (linear interpolation), NaN if fewer than 2."""
    s = np.asarray(s, float) - np.mean(s)
    idx = np.nonzero((s[:-1] < 0) & (s[1:] >= 0))[0]
    if len(idx) < 2:
        return float("nan")
    tc = t[idx] - s[idx] * (t[idx + 1] - t[idx]) / (s[idx + 1] - s[idx])
    return float(np.mean(np.diff(tc)))


def wave_height(t: np.ndarray, s: np.ndarray) -> float:
    """Mean crest-to-trough height between consecutive up-crossings, NaN if fewer than 2 crossings."""
    s = np.asarray(s, float)
    d = s - np.mean(s)
    idx = np.nonzero((d[:-1] < 0) & (d[1:] >= 0))[0]
    if len(idx) < 2:
        return float("nan")
    hs = [s[a:b + 1].max() - s[a:b + 1].min() for a, b in zip(idx[:-1], idx[1:])]
    return float(np.mean(hs))


def sinusoid_fit(t: np.ndarray, s: np.ndarray, fmin: float, fmax: float, nf: int = 2001) -> tuple[float, float]:
    """(frequency, amplitude) of the sinusoid a cos(2 pi f t) + b sin(2 pi f t) that best fits s - mean(s).

    Least squares over a grid of nf frequencies in [fmin, fmax], refined once around the best one; the
    amplitude is hypot(a, b). For a shedding cylinder this is the amplitude of the lift's fundamental, the
    quantity the literature's "Cl amplitude" of a clean periodic wake is; noise at other frequencies (the
    SPH pressure noise of a force signal) does not enter it, unlike (max - min)/2.
    """
    t = np.asarray(t, float)
    y = np.asarray(s, float) - np.mean(s)

    def resid(f):
        a = np.c_[np.cos(2 * np.pi * f * t), np.sin(2 * np.pi * f * t)]
        c = np.linalg.lstsq(a, y, rcond=None)[0]
        return float(((a @ c - y) ** 2).sum()), float(np.hypot(*c))

    fs = np.linspace(fmin, fmax, nf)
    r = [resid(f)[0] for f in fs]
    k = int(np.argmin(r))
    df = fs[1] - fs[0] if nf > 1 else 0.0
    fine = np.linspace(fs[k] - df, fs[k] + df, 41)
    rf = [resid(f) for f in fine]
    j = int(np.argmin([x[0] for x in rf]))
    return float(fine[j]), rf[j][1]


# ----------------------------------------------------------------------------------------------------------
# figures and the report
# ----------------------------------------------------------------------------------------------------------
def pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def write_report(out: Path, example: str, checks: list[Check], figures: list[str], *, resolution: dict,
                 notes: list[str] = (), commands: list[str] = (), measured: dict | None = None) -> Path:
    rep = {
        "example": example, "out": str(out), "resolution": resolution,
        "checks": [dict(asdict(c), **{"pass": None if c.passed is None else bool(c.passed)}) for c in checks],
        "figures": list(figures), "notes": list(notes), "commands": list(commands),
        "measured": measured or {},
        "command_line": " ".join([Path(sys.argv[0]).name] + sys.argv[1:]),
    }
    for c in rep["checks"]:
        c.pop("passed", None)
    path = Path(out) / "validation.json"
    path.write_text(json.dumps(rep, indent=2, default=_json_default))
    print(f"{example}: {out}")
    for c in checks:
        print(c.line())
    for f in figures:
        print(f"  figure: {Path(out) / f}")
    print(f"  report: {path}")
    return path


def _json_default(o):
    if isinstance(o, (np.floating, np.integer, np.bool_)):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    return str(o)


def exit_status(checks: list[Check], strict: bool) -> int:
    """0 unless --strict and a check failed."""
    return 1 if strict and any(c.passed is False for c in checks) else 0
