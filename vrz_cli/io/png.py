"""PNG images written by numpy and zlib alone: 8-bit RGB, byte-identical for identical input.

Images are (H, W, 3) uint8 arrays, row 0 at the top. No filter, zlib level
9 and no metadata chunks, so the same pixels always give the same bytes.
"""

from __future__ import annotations

import os
import zlib
from pathlib import Path

import numpy as np

from vrz_cli.errors import UsageError
from vrz_cli.io.atomic import write_bytes

__all__ = ["png_bytes", "write_png"]


def png_bytes(image: np.ndarray) -> bytes:
    """An 8-bit RGB PNG of ``image`` (H, W, 3) uint8: no filter, zlib level 9, no metadata chunks."""
    image = np.ascontiguousarray(image, dtype=np.uint8)
    if image.ndim != 3 or image.shape[2] != 3:
        raise UsageError(f"a PNG needs an (H, W, 3) image, got shape {image.shape!r}", parameters=("image",))
    height, width = image.shape[:2]
    scanlines = np.concatenate((np.zeros((height, 1), dtype=np.uint8), image.reshape(height, width * 3)), axis=1)

    def chunk(kind: bytes, payload: bytes) -> bytes:
        return len(payload).to_bytes(4, "big") + kind + payload + zlib.crc32(kind + payload).to_bytes(4, "big")

    header = width.to_bytes(4, "big") + height.to_bytes(4, "big") + bytes((8, 2, 0, 0, 0))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(scanlines.tobytes(), 9))
            + chunk(b"IEND", b""))


def write_png(path: str | os.PathLike, image: np.ndarray) -> Path:
    """Write :func:`png_bytes` of ``image`` to ``path`` atomically; returns the path."""
    return write_bytes(path, png_bytes(image))
