"""Operating-system errors (disk full, read-only file system) end a command with one line, never a traceback."""

import errno

import click
from click.testing import CliRunner

from pysphys.cli.common import handle_errors


def _command(exc):
    @click.command()
    @handle_errors
    def cmd():
        raise exc
    return cmd


def test_disk_full_is_one_line_with_the_way_out():
    r = CliRunner().invoke(_command(OSError(errno.ENOSPC, "No space left on device")), [])
    assert r.exit_code == 2
    lines = [ln for ln in r.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in r.output
    assert lines[0].startswith("pysphys: error: No space left on device; free disk space") and "--resume" in lines[0]


def test_other_os_errors_name_the_file():
    r = CliRunner().invoke(_command(OSError(errno.EROFS, "Read-only file system", "/out/data/Part_0001.bi4")), [])
    assert r.exit_code == 2
    assert r.output.strip() == "pysphys: error: /out/data/Part_0001.bi4: Read-only file system"


def test_broken_pipe_is_left_to_click():
    r = CliRunner().invoke(_command(BrokenPipeError(errno.EPIPE, "Broken pipe")), [])
    assert "pysphys: error" not in r.output and isinstance(r.exception, (BrokenPipeError, SystemExit))
