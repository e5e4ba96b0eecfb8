"""Atomic file output: a temporary file in the target's folder, then one ``os.replace``.

Readers see the old file or the new one, never half of one, and a failed
write leaves nothing behind. Every file vrz writes goes through here.

Hidden working files (temporary files, staging folders) are named after
the process that made them, ``.<name>.vrz-<pid>-<start>.<random>``, where
``<start>`` is the process's start time (clock ticks since boot, from
``/proc``; 0 where there is none). A process killed before it could tidy up
(SIGKILL, power loss) leaves them behind; the next vrz run writing into the
same folder removes every such entry whose process is gone
(:func:`remove_stale`). A process id reused by an unrelated process is told
apart by its start time.

Concurrent writers of one output are serialised by :func:`output_lock`: an
``flock`` on a lock file ``.<name>.vrz-lock`` beside the output, holding the
writer's process id. The second writer is refused at once; a lock whose
process is gone is released by the kernel and simply taken over.

Outputs a user names are checked by :func:`check_output_file` (files) before
any work: vrz writes only regular files or new paths, never a device, FIFO,
socket, folder or symbolic link in their place.
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import shutil
import stat
import tempfile
from pathlib import Path
from typing import Iterable, Iterator

from vrz_cli.errors import UsageError

_STALE_PATTERN = re.compile(r"^\..*\.vrz-(\d+)-(\d+)\.")
_KINDS = (
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISFIFO, "a FIFO"),
    (stat.S_ISSOCK, "a socket"),
    (stat.S_ISDIR, "a folder"),
)


def _umask() -> int:
    current = os.umask(0)
    os.umask(current)
    return current


# --------------------------------------------------------------------------- process tags


def _start_time(pid: int) -> int | None:
    """The start time of process ``pid`` in clock ticks since boot (None: no such process or no /proc)."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as stream:
            text = stream.read().decode("ascii", "replace")
    except OSError:
        return None
    # The command name (field 2) is in parentheses and may hold spaces.
    fields = text[text.rfind(")") + 2:].split()
    if len(fields) < 20 or fields[0] == "Z":
        # A zombie has exited; it only waits to be reaped.
        return -1 if fields and fields[0] == "Z" else None
    return int(fields[19])


_OWN_TAG: str | None = None


def process_tag() -> str:
    """``vrz-<pid>-<start>``: names this process's hidden working files."""
    global _OWN_TAG
    pid = os.getpid()
    if _OWN_TAG is None or not _OWN_TAG.startswith(f"vrz-{pid}-"):
        # Recomputed after a fork: a child has its own pid.
        _OWN_TAG = f"vrz-{pid}-{max(_start_time(pid) or 0, 0)}"
    return _OWN_TAG


def process_alive(pid: int, start: int = 0) -> bool:
    """Whether process ``pid`` (started at ``start`` clock ticks, 0: unknown) still runs."""
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass  # it exists, under another user
    except OSError:
        return False
    actual = _start_time(pid)
    if actual == -1:
        return False
    if start and actual is not None and actual != start:
        return False  # the pid now belongs to another process
    return True


def is_working_file(name: str) -> bool:
    """Whether a file name is one of vrz's hidden working files (temporary, staging or lock)."""
    return bool(_STALE_PATTERN.match(name)) or (name.startswith(".") and name.endswith(".vrz-lock"))


def remove_stale(folder: str | os.PathLike) -> list[Path]:
    """Remove hidden vrz working files and folders in ``folder`` whose process is gone; returns them.

    Only entries named by :func:`process_tag` are considered; anything else
    is left alone. Errors (a vanished entry, no permission) are ignored:
    tidying up never makes a step fail.
    """
    removed: list[Path] = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for entry in entries:
        if entry.name.startswith(".") and entry.name.endswith(".vrz-lock"):
            if _remove_unheld_lock(Path(entry.path)):
                removed.append(Path(entry.path))
            continue
        match = _STALE_PATTERN.match(entry.name)
        if match is None or process_alive(int(match[1]), int(match[2])):
            continue
        path = Path(entry.path)
        try:
            if entry.is_dir(follow_symlinks=False):
                shutil.rmtree(path)
            else:
                path.unlink()
        except OSError:
            continue
        removed.append(path)
    return removed


# --------------------------------------------------------------------------- checks of user-given outputs


def path_kind(mode: int) -> str | None:
    """"a FIFO", "a folder" … for a file mode that is not a regular file (None for a regular file)."""
    for test, name in _KINDS:
        if test(mode):
            return name
    return None if stat.S_ISREG(mode) else "not a regular file"


def _os_error(error: OSError, target: Path, what: str = "cannot write") -> UsageError:
    """A file-system error on an output path as one usage line (exit 2), as the errors module asks."""
    if error.errno == errno.ENOTDIR:
        parent = next((p for p in [target, *target.parents] if p.exists() and not p.is_dir()), target.parent)
        return UsageError(f"{what}: {str(parent)!r} is a file, not a folder", where=target)
    reason = error.strerror or type(error).__name__
    return UsageError(f"{what}: {reason.lower()}", where=target)


def named_path(path: str | os.PathLike) -> Path:
    """``path`` with its folder resolved; refuses paths that do not end in a name (``.``, ``..``, ``/``)."""
    text = os.fspath(path)
    last = Path(text).name
    if not text or text.endswith(os.sep) or last in ("", ".", ".."):
        raise UsageError(f"{text!r} names a folder, not a new output; give the output a name of its own")
    return Path(text)


def make_parent(target: Path) -> None:
    """Create the folder of ``target`` (and above); file-system errors become one usage line."""
    parent = target.parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise UsageError(f"cannot write: {str(parent)!r} is a file, not a folder", where=target) from None
    except OSError as error:
        raise _os_error(error, target) from None
    if not os.access(parent, os.W_OK | os.X_OK):
        # Root passes this check anywhere; the write itself then reports the error.
        raise UsageError(f"cannot write: permission denied in {str(parent)!r}", where=target)


def check_output_file(path: str | os.PathLike, protected: Iterable[Path] = ()) -> Path:
    """Check that ``path`` may receive a new file: a new path or an existing regular file.

    Refuses a device, FIFO, socket, folder or symbolic link (dangling or not)
    at ``path``, a path under a file, and any path in ``protected`` (resolved
    paths, e.g. the files of the asset being exported), and creates the
    missing folders above it. Raises :class:`UsageError` (exit 2).
    """
    target = named_path(path)
    try:
        info = os.lstat(target)
    except FileNotFoundError:
        info = None
    except OSError as error:
        raise _os_error(error, target) from None
    if info is not None:
        if stat.S_ISLNK(info.st_mode):
            dangling = "dangling " if not target.exists() else ""
            raise UsageError(f"the output is a {dangling}symbolic link; not replacing it (give a new path or a regular file)",
                             where=target)
        kind = path_kind(info.st_mode)
        if kind is not None:
            raise UsageError(f"the output is {kind}; vrz writes only regular files or new paths, not replacing it",
                             where=target)
    resolved = target.resolve()
    protected_paths = {Path(p) for p in protected}
    if resolved in protected_paths:
        raise UsageError("the output is a file of the asset being read; write it elsewhere", where=target)
    make_parent(target)
    return target


# --------------------------------------------------------------------------- locks


def lock_path_for(path: str | os.PathLike) -> Path:
    target = Path(path)
    return target.parent / f".{target.name}.vrz-lock"


@contextlib.contextmanager
def output_lock(path: str | os.PathLike) -> Iterator[None]:
    """Hold the write lock of the output ``path`` (file or folder) for the block.

    A second writer gets :class:`UsageError` "… is being written by process N"
    (exit 2). The lock is an ``flock`` on ``.<name>.vrz-lock`` beside the
    output, so the kernel drops it when its process dies, however it dies;
    the file is removed when the block ends.
    """
    import fcntl

    target = Path(path)
    lock_path = lock_path_for(target)
    while True:
        try:
            descriptor = os.open(lock_path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC | os.O_NOFOLLOW, 0o644)
        except OSError as error:
            raise _os_error(error, target) from None
        try:
            fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            owner = _lock_owner(descriptor)
            os.close(descriptor)
            who = f"process {owner}" if owner else "another process"
            raise UsageError(f"{str(target)!r} is being written by {who}; try again when it has finished") from None
        # The previous holder may have removed the file between our open and
        # our flock: then this lock guards nothing and we start again.
        try:
            same = os.path.samestat(os.fstat(descriptor), os.stat(lock_path, follow_symlinks=False))
        except OSError:
            same = False
        if same:
            break
        os.close(descriptor)
    try:
        os.ftruncate(descriptor, 0)
        os.write(descriptor, f"{os.getpid()}\n".encode("ascii"))
        yield
    finally:
        with contextlib.suppress(OSError):
            os.unlink(lock_path)
        os.close(descriptor)


def _remove_unheld_lock(lock_path: Path) -> bool:
    """Remove a lock file nobody holds (its writer was killed); False when it is held or gone."""
    import fcntl

    try:
        descriptor = os.open(lock_path, os.O_RDWR | os.O_CLOEXEC | os.O_NOFOLLOW)
    except OSError:
        return False
    try:
        fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(descriptor)
        return False
    try:
        # Unlinked while held: a writer that opened it meanwhile sees another inode and starts again.
        if os.path.samestat(os.fstat(descriptor), os.stat(lock_path, follow_symlinks=False)):
            os.unlink(lock_path)
            return True
        return False
    except OSError:
        return False
    finally:
        os.close(descriptor)


def _lock_owner(descriptor: int) -> int | None:
    try:
        text = os.pread(descriptor, 32, 0).decode("ascii", "replace").strip()
    except OSError:
        return None
    return int(text) if text.isdigit() else None


# --------------------------------------------------------------------------- writing


@contextlib.contextmanager
def atomic_output(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path`` (same suffix); on success it replaces ``path``.

    The caller writes the temporary file by any means (a USD ``Export``, a
    stream). Permissions follow the umask, or the replaced file's mode. An
    existing ``path`` that is not a regular file (or a link to one) is never
    replaced. Leftover temporary files of dead processes in the folder are
    removed first.
    """
    target = Path(path)
    _refuse_special(target)
    try:
        mode = target.stat().st_mode & 0o777
    except OSError:
        mode = 0o666 & ~_umask()
    remove_stale(target.parent)
    try:
        handle, temporary = tempfile.mkstemp(prefix=f".{target.stem}.{process_tag()}.", suffix=target.suffix, dir=target.parent)
    except OSError as error:
        raise _os_error(error, target) from None
    os.close(handle)
    temporary_path = Path(temporary)
    try:
        os.chmod(temporary_path, mode)
        yield temporary_path
        _refuse_special(target)
        os.replace(temporary_path, target)
    except BaseException:
        temporary_path.unlink(missing_ok=True)
        raise


def _refuse_special(target: Path) -> None:
    try:
        info = os.stat(target)
    except OSError:
        return
    kind = path_kind(info.st_mode)
    if kind is not None:
        raise UsageError(f"the output is {kind}; vrz writes only regular files or new paths, not replacing it",
                         where=target)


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


def make_staging_folder(target: Path, kind: str = "") -> Path:
    """A hidden, process-tagged folder beside ``target`` (``kind``: "" for staging, "old." for a retired copy)."""
    try:
        return make_folder(tempfile.mkdtemp(prefix=f".{target.name}.{process_tag()}.{kind}", dir=target.parent))
    except OSError as error:
        raise _os_error(error, target) from None
