"""Atomic file output: a temporary file in the target's folder, then one ``os.replace``.

Readers see the old file or the new one, never half of one, and a failed
write leaves nothing behind. Every file vrz writes goes through here.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path
from typing import Iterator

from vrz_cli.errors import UsageError


def _umask() -> int:
    current = os.umask(0)
    os.umask(current)
    return current


@contextlib.contextmanager
def atomic_output(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path`` (same suffix); on success it replaces ``path``.

    The caller writes the temporary file by any means (a USD ``Export``, a
    stream). Permissions follow the umask, or the replaced file's mode.
    """
    target = Path(path)
    try:
        mode = target.stat().st_mode & 0o777
    except OSError:
        mode = 0o666 & ~_umask()
    try:
        handle, temporary = tempfile.mkstemp(prefix=f".{target.stem}.", suffix=target.suffix, dir=target.parent)
    except OSError as error:
        raise UsageError(f"cannot write {target.name!r}: {error.strerror}", where=target) from None
    os.close(handle)
    temporary_path = Path(temporary)
    try:
        os.chmod(temporary_path, mode)
        yield temporary_path
        os.replace(temporary_path, target)
    except BaseException:
        temporary_path.unlink(missing_ok=True)
        raise


def write_bytes(path: str | os.PathLike, payload: bytes) -> Path:
    """Write ``payload`` to ``path`` atomically (flushed to disk before the rename)."""
    with atomic_output(path) as temporary:
        with open(temporary, "wb") as stream:
            stream.write(payload)
            stream.flush()
            os.fsync(stream.fileno())
    return Path(path)


def write_text(path: str | os.PathLike, text: str) -> Path:
    return write_bytes(path, text.encode("utf-8"))


def make_folder(path: str | os.PathLike) -> Path:
    """``mkdtemp``-style private folders made readable like ordinary ones (umask)."""
    os.chmod(path, 0o777 & ~_umask())
    return Path(path)
