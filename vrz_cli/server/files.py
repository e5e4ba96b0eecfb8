"""What the HTTP side of ``vrz serve`` may send: the runtime's files and the GLBs the server exported.

:func:`resolve_static` maps a request path to a file under a root folder or
None (a 404): only plain names made of safe characters, no ``..`` or
absolute parts, no hidden files, the resolved file (symlinks followed)
still under the root, and a regular file.
"""

from __future__ import annotations

import re
import stat
from pathlib import Path
from urllib.parse import unquote

_SAFE_PART = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.\-]{0,127}$")
_TYPES = {
    ".html": "text/html; charset=utf-8", ".js": "text/javascript; charset=utf-8", ".mjs": "text/javascript; charset=utf-8",
    ".css": "text/css; charset=utf-8", ".json": "application/json", ".map": "application/json",
    ".glb": "model/gltf-binary", ".wav": "audio/wav", ".png": "image/png", ".jpg": "image/jpeg",
    ".svg": "image/svg+xml", ".wasm": "application/wasm", ".ico": "image/x-icon", ".txt": "text/plain; charset=utf-8",
}
MAX_FILE_BYTES = 512 << 20
"""Largest file served (a GLB of a big character is tens of MB)."""


def content_type(path: Path) -> str:
    return _TYPES.get(path.suffix.lower(), "application/octet-stream")


def resolve_static(root: Path | None, relative: str) -> Path | None:
    """The file ``relative`` (URL-encoded, ``/``-separated) under ``root``, or None when it may not be served."""
    if root is None:
        return None
    text = unquote(relative)
    if not text or "\\" in text or "\x00" in text:
        return None
    parts = text.split("/")
    if any(not _SAFE_PART.match(part) or part in (".", "..") for part in parts):
        return None
    try:
        base = Path(root).resolve(strict=True)
        candidate = base.joinpath(*parts).resolve(strict=True)
        info = candidate.stat()
    except (OSError, RuntimeError):
        return None
    if base != candidate and base not in candidate.parents:
        return None
    if not stat.S_ISREG(info.st_mode) or info.st_size > MAX_FILE_BYTES:
        return None
    return candidate
