"""The precision vrz writes geometry at, so assets carry no last-bit float noise.

Two machines (or one machine with other SIMD kernels) compute the same mesh with
differences in the last bits: a normal's x reads ``4.7e-18`` on one and ``0`` on
the other. Nothing downstream can see a difference that small, but it makes
files differ between machines. So every point, normal and offset is snapped to
a grid before it is written:

* :data:`GEOMETRY_STEP` = 2⁻²⁰ (≈ 0.95 µm for lengths in metres, ≈ 1e-6 for
  unit normals), a power of two so the snapped values are exact binary
  fractions and the snapping itself adds no rounding of its own;
* values within half a step of zero become exactly ``0.0`` (never ``-0.0``).

Snapping is idempotent. Values whose magnitude needs more than float32's 24
significant bits at that step (beyond 8 m) keep float32's own precision.
"""

from __future__ import annotations

import numpy as np

GEOMETRY_STEP = 2.0 ** -20


def snap(values, step: float = GEOMETRY_STEP, dtype=np.float32) -> np.ndarray:
    """``values`` rounded to multiples of ``step`` (half to even), as a C-contiguous ``dtype`` array.

    ``step`` must be a positive power of two for the exactness described in the
    module docstring; other steps work but are only as exact as float64 division.
    """
    array = np.asarray(values, dtype=np.float64)
    snapped = np.round(array / step) * step
    snapped += 0.0  # turns -0.0 into 0.0
    return np.ascontiguousarray(snapped, dtype=dtype)
