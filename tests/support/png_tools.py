"""A decoder for the unfiltered 8-bit RGB PNGs of :func:`vrz_cli.io.png.png_bytes`, checking every chunk's CRC."""

from __future__ import annotations

import zlib
from pathlib import Path

import numpy as np


def png_pixels(path: Path) -> np.ndarray:
    """(H, W, 3) uint8 pixels of an unfiltered 8-bit RGB PNG written by :func:`vrz_cli.io.png.png_bytes`."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    payload, position = b"", 8
    while position < len(data):
        length = int.from_bytes(data[position:position + 4], "big")
        kind = data[position + 4:position + 8]
        body = data[position + 8:position + 8 + length]
        assert zlib.crc32(kind + body) == int.from_bytes(data[position + 8 + length:position + 12 + length], "big")
        if kind == b"IDAT":
            payload += body
        position += 12 + length
    rows = np.frombuffer(zlib.decompress(payload), dtype=np.uint8).reshape(height, 1 + 3 * width)
    assert np.all(rows[:, 0] == 0)
    return rows[:, 1:].reshape(height, width, 3)
