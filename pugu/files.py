"""Writing result files safely: a whole new file or the old one, never half.

`write_atomic` writes to a temporary file in the target's own directory,
flushes it to disk (``fsync``) and renames it over the target with
`os.replace`, which is atomic on POSIX and Windows. A reader therefore sees
either the previous file or the complete new one, even if pugu is killed or
the disk fills in the middle; a failed write removes its temporary file.
Plots, ``--json`` files, reformatted sources and other results go through
it. (Traces stream instead: see `pugu.cli.tracing`.)

For tests, `abort_after` makes a write fail with `WriteAborted` after that
many bytes, as a full disk or a crash would.
"""

from __future__ import annotations

import os
import stat
import tempfile
from pathlib import Path

from pugu.errors import PugScenarioError

CHUNK = 1 << 16
"""Bytes written per call, so an aborted write can stop part way."""


class WriteAborted(OSError):
    """A write stopped by the test hook `abort_after`."""


def write_atomic(
    path: Path | str,
    data: str | bytes,
    *,
    mode: int | None = None,
    abort_after: int | None = None,
) -> None:
    """Replace the file at `path` by `data` (text is written as UTF-8).

    A new file gets `mode` (default: 0o666 less the umask); an existing file
    keeps its mode unless `mode` is given. A symbolic link is followed and
    its target replaced.

    Args:
        path: the file to write; its directory must exist.
        data: the whole new content.
        mode: permission bits for the file.
        abort_after: test hook: fail with `WriteAborted` after this many bytes.

    Raises:
        PugScenarioError: the file or its directory cannot be written (the
            message names the file and the reason).
        WriteAborted: only when `abort_after` is given.
    """
    body = data.encode("utf-8") if isinstance(data, str) else data
    target = Path(os.path.realpath(path))
    try:
        handle, temp = tempfile.mkstemp(
            dir=target.parent, prefix=f".{target.name}.", suffix=".tmp"
        )
    except OSError as exc:
        raise PugScenarioError(f"cannot write {path}: {exc.strerror}") from None
    try:
        with os.fdopen(handle, "wb") as stream:
            _write_chunks(stream.fileno(), body, abort_after)
            os.fsync(stream.fileno())
        os.chmod(temp, _mode(target, mode))
        os.replace(temp, target)
    except WriteAborted:
        Path(temp).unlink(missing_ok=True)
        raise
    except OSError as exc:
        Path(temp).unlink(missing_ok=True)
        raise PugScenarioError(f"cannot write {path}: {exc.strerror}") from None
    except BaseException:
        Path(temp).unlink(missing_ok=True)
        raise


def _write_chunks(fd: int, body: bytes, abort_after: int | None) -> None:
    view = memoryview(body)
    written = 0
    while written < len(view):
        end = min(len(view), written + CHUNK)
        if abort_after is not None:
            end = min(end, max(abort_after, written))
            if end == written:
                raise WriteAborted(f"write aborted after {written} bytes (test hook)")
        written += os.write(fd, view[written:end])


def _mode(target: Path, mode: int | None) -> int:
    """The permission bits the new file gets."""
    if mode is not None:
        return mode
    try:
        return stat.S_IMODE(target.stat().st_mode)
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask
