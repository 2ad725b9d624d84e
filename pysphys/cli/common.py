"""Shared CLI plumbing: one-line errors, logging set-up, shared options."""

from __future__ import annotations

import errno
import functools
import logging
import sys

import click

from ..errors import PysphysError


class _OneLineFormatter(logging.Formatter):
    def format(self, record: logging.LogRecord) -> str:
        tag = {logging.WARNING: "Warning", logging.ERROR: "Error"}.get(record.levelno, "")
        msg = record.getMessage()
        return f"*** {tag}: {msg}" if tag else msg


def setup_logging(verbose: bool = False, quiet: bool = False) -> None:
    """Route the ``pysphys`` logger to stderr, one line per message."""
    logger = logging.getLogger("pysphys")
    logger.handlers.clear()
    h = logging.StreamHandler(sys.stderr)
    h.setFormatter(_OneLineFormatter())
    logger.addHandler(h)
    logger.setLevel(logging.DEBUG if verbose else (logging.WARNING if quiet else logging.INFO))
    logger.propagate = False


def handle_errors(func):
    """Turn :class:`PysphysError` and operating-system errors (missing files, disk full, ...) into one line on
    stderr and exit status 2."""

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        try:
            return func(*args, **kwargs)
        except PysphysError as exc:
            click.echo(f"pysphys: error: {exc}", err=True)
            sys.exit(2)
        except OSError as exc:          # missing file, disk full, read-only file system: one line, no traceback
            if isinstance(exc, BrokenPipeError):
                raise                   # output piped to `head`: click ends quietly, as before
            name = getattr(exc, "filename", None)
            what = exc.strerror or str(exc)
            hint = ""
            if exc.errno in (errno.ENOSPC, errno.EDQUOT):
                hint = ("; free disk space, then run the same command again (a solver run continues with "
                        "--resume from its last complete Part: Parts and States are written atomically)")
            click.echo(f"pysphys: error: {name + ': ' if name else ''}{what}{hint}", err=True)
            sys.exit(2)
        except KeyboardInterrupt:
            click.echo("pysphys: interrupted", err=True)
            sys.exit(130)

    return wrapper
