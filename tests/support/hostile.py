"""Real hostile file-system entries for tests: FIFOs, dangling and looping links, unreadable files.

Nothing is mocked: each helper makes an entry the kernel itself treats as
such, so the code under test meets exactly what a user's folder can hold.
"""

from __future__ import annotations

import glob
import os
from pathlib import Path

import pytest


def _cannot_read(path: Path) -> bool:
    try:
        with open(path, "rb") as handle:
            handle.read(1)
    except PermissionError:
        return True
    except OSError:
        return False
    return False


def unreadable_file(path: Path, text: str = "HIERARCHY\n") -> Path:
    """An entry at ``path`` that opening for reading refuses with EACCES (permission denied).

    Not as root: a real file with mode 000. As root, which ignores file
    modes, ``path`` becomes a symbolic link to a kernel attribute that is
    write-only for everyone (a sysfs ``uevent`` or ``rescan`` file).
    """
    path.write_text(text)
    path.chmod(0)
    if _cannot_read(path):
        return path
    path.chmod(0o644)
    path.unlink()
    candidates = sorted(glob.glob("/sys/bus/*/uevent")) + sorted(glob.glob("/sys/module/*/uevent")) + ["/sys/bus/pci/rescan"]
    for candidate in candidates:
        if _cannot_read(Path(candidate)):
            os.symlink(candidate, path)
            return path
    pytest.fail("cannot make an unreadable file here (running as root without a write-only sysfs attribute)", pytrace=False)


def fifo(path: Path) -> Path:
    """A named pipe at ``path`` (opening it for reading would block until a writer comes)."""
    os.mkfifo(path)
    return path


def dangling_link(path: Path) -> Path:
    """A symbolic link at ``path`` to nothing."""
    os.symlink(path.parent / f"{path.name}.missing-target", path)
    return path


def link_loop(path: Path) -> Path:
    """Two symbolic links pointing at each other; ``path`` is one (stat fails with ELOOP)."""
    other = path.with_name(f"{path.name}.loop")
    os.symlink(other.name, path)
    os.symlink(path.name, other)
    return path


def character_device(path: Path) -> Path:
    """A symbolic link at ``path`` to ``/dev/zero`` (a character device that never ends)."""
    os.symlink("/dev/zero", path)
    return path
