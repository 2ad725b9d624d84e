"""Every command of doc/tutorial_inletoutlet.md, run as written, so that the tutorial never goes stale.

The page's XML is saved as ``Channel_Def.xml`` in a fresh folder and each line of its ``sh`` blocks is run
there in order (``pysphys`` = ``python -m pysphys.cli.main``). Besides "it ran", the results are checked
for what the page says they are: the files it names, a run that loses no particle, whose mass ledger closes
and whose pressure level and fluid mass stay put, a drag of the right size, and the error message that
section 2 quotes for a misspelt command. (The page's first version failed these: DBC walls running past the
outlet buffer grew their density without bound where the buffer particles vanish, the channel pressurised
to 1.14 rhop0 and 89 particles went through the walls; with mDBC walls and a zero-pressure outlet the wake
of the block opened and the channel lost 15 % of its water in 2 s.)
"""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
TUTORIAL = REPO / "doc" / "tutorial_inletoutlet.md"


def _blocks(text: str, lang: str) -> list[str]:
    return re.findall(r"```" + lang + r"\n(.*?)```", text, flags=re.S)


def _commands(text: str) -> list[str]:
    out = []
    for block in _blocks(text, "sh"):
        for line in block.splitlines():
            line = line.strip()
            if line and not line.startswith("#"):
                out.append(line)
    return out


def _run(cmdline: str, cwd: Path) -> subprocess.CompletedProcess:
    args = shlex.split(cmdline)
    assert args[0] == "pysphys", f"the tutorial's commands are pysphys commands: {cmdline}"
    return subprocess.run([sys.executable, "-m", "pysphys.cli.main", *args[1:]], cwd=cwd, capture_output=True,
                          text=True, timeout=900)


@pytest.fixture(scope="module")
def tutorial_run(tmp_path_factory):
    """Run every command of the page in order; returns (folder, {command: CompletedProcess})."""
    text = TUTORIAL.read_text()
    cwd = tmp_path_factory.mktemp("tutorial")
    (cwd / "Channel_Def.xml").write_text(_blocks(text, "xml")[0])
    results = {}
    for cmd in _commands(text):
        res = _run(cmd, cwd)
        results[cmd] = res
        assert res.returncode == 0, f"tutorial command failed: {cmd}\n{res.stdout[-2000:]}\n{res.stderr[-2000:]}"
        assert "Traceback" not in res.stderr
    return cwd, results


def test_tutorial_lists_the_whole_workflow():
    verbs = [shlex.split(c)[1] for c in _commands(TUTORIAL.read_text())]
    assert verbs == ["validate", "gencase", "solver", "partvtk", "computeforces", "measuretool"]


def test_tutorial_commands_run_and_write_what_the_page_says(tutorial_run):
    cwd, results = tutorial_run
    out = cwd / "out"
    validate = next(r for c, r in results.items() if c.startswith("pysphys validate"))
    assert validate.stdout.strip().endswith("OK")
    assert "zone 0: Inlet" in validate.stdout
    for name in ("Channel.xml", "Channel.bi4", "Channel_All.vtk", "Channel.out", "Run.out", "RunPARTs.csv",
                 "CfgInOut_DomainReal.vtk", "forces.csv", "forces.png", "wake.png", "probes/Wake_Vel.csv"):
        assert (out / name).is_file(), name
    parts = sorted((out / "data").glob("Part_*.bi4"))
    assert len(parts) == 101                          # TimeMax 2 s, TimeOut 0.02 s, Part 0 included
    assert len(sorted((out / "vtk").glob("PartFluid_*.vtk"))) == 101


def test_tutorial_run_is_sound(tutorial_run):
    """No particle lost or pushed through a wall, the ledger closes, the pressure level stays put."""
    from pysphys.io import parts as io_parts

    cwd, _ = tutorial_run
    out = cwd / "out"
    runout = (out / "Run.out").read_text()
    assert re.search(r"Excluded particles: 0\b", runout)
    assert re.search(r"closure 0\b", runout)
    last = io_parts.read_part(io_parts.part_path(str(out / "data"), 100))
    nbound = 937                                      # Channel.out: boundary 937 (walls 2 x 4 x 111, block 49)
    fluid = last.idp >= nbound
    rhop = last.rhop[fluid]
    assert abs(rhop.mean() / 1000.0 - 1.0) < 0.03     # 1.013 here; 1.14 with DBC walls past the outlet
    assert last.rhop[~fluid].max() < 1100.0           # it reached 5280 there
    # the wake holds together over the page's 2 s: the fluid mass now is within 1 % of the start (it fell by
    # 15 % with the outlet density fixed at rhop0, and by 10 % by t = 5 s with the page's settings)
    ledger = re.search(r"InOut mass ledger \[kg\]: fluid ([0-9.]+) .*?; now ([0-9.]+);", runout)
    assert ledger
    assert abs(float(ledger.group(2)) / float(ledger.group(1)) - 1.0) < 0.01


def test_tutorial_drag_on_the_block(tutorial_run):
    """Cd = 2 Fx / (rho U^2 0.12) of the block, mean of the last half.

    A square's Cd is about 1.6 at Re 60 (Sohankar et al. 1998); the block fills 30 % of the channel, and the
    blockage factor 1/(1 - 0.3)^2 gives about 3.3 (the page measures 3.9 at 6 particles across the block).
    The band rules out gross errors only (sign, per-metre scaling, reference speed or length).
    """
    cwd, _ = tutorial_run
    data = np.genfromtxt(cwd / "out" / "forces.csv", delimiter=";", skip_header=1)
    t, fx, cd = data[:, 1], data[:, 2], data[:, 5]
    late = t >= 1.0
    assert np.allclose(cd, 2.0 * fx / (1000.0 * 0.5 ** 2 * 0.12), rtol=1e-9)
    assert 2.5 < cd[late].mean() < 6.0


def test_tutorial_quoted_error_message(tmp_path):
    """Section 2 quotes the one-line error of a misspelt <drawbox>; the message must be what pysphys prints."""
    text = TUTORIAL.read_text()
    quoted = re.search(r"`(pysphys: error: Channel_Def\.xml:(\d+): <drawbx> [^`]*)`", text.replace("\n", " "))
    assert quoted, "section 2 quotes the drawbx error"
    xml = _blocks(text, "xml")[0]
    bad = xml.replace("<drawbox>", "<drawbx>", 1).replace("</drawbox>", "</drawbx>", 1)
    (tmp_path / "Channel_Def.xml").write_text(bad)
    res = _run("pysphys validate Channel_Def.xml", tmp_path)
    assert res.returncode != 0
    msg = res.stderr.strip()
    assert len(msg.splitlines()) == 1 and "Traceback" not in msg
    prefix = re.sub(r"\s+", " ", quoted.group(1)).split("...")[0].rstrip(", ")
    assert msg.startswith(prefix), (msg, prefix)
    assert int(quoted.group(2)) == 1 + xml[: xml.index("<drawbox>")].count("\n")


def test_tutorial_with_dbc_walls_warns_of_compressed_walls(tutorial_run, tmp_path):
    """The page's case with plain DBC walls: the solver says once that wall particles are compressed.

    DBC density follows continuity with no upper limit (as DualSPHysics); next to the far end of the outlet
    buffer it passes RhopOutMax (1300) by about 0.5 s. The page's mDBC run must not warn.
    """
    _, results = tutorial_run
    solver = next(r for c, r in results.items() if c.startswith("pysphys solver"))
    assert "denser than RhopOutMax" not in solver.stderr
    xml = _blocks(TUTORIAL.read_text(), "xml")[0]
    assert '<parameter key="Boundary" value="2" />' in xml
    (tmp_path / "Dbc_Def.xml").write_text(xml.replace('<parameter key="Boundary" value="2" />', ""))
    assert _run("pysphys gencase Dbc_Def.xml out/Dbc -q", tmp_path).returncode == 0
    res = _run("pysphys solver out/Dbc out --threads 2 --tmax 0.7 --no-parts", tmp_path)
    assert res.returncode == 0, res.stderr[-2000:]
    lines = [ln for ln in res.stderr.splitlines() if "denser than RhopOutMax" in ln]
    assert len(lines) == 1                                # said once per run
    m = re.search(r"boundary particles \(mk ([0-9, ]+)\) .* at \(([-0-9.e]+), ", lines[0])
    assert m and set(m.group(1).split(", ")) <= {"10", "12"}   # the walls, not the block (mk 11)
    assert float(m.group(2)) > 1.6                        # at the outlet end (the outlet plane is x = 1.6)
