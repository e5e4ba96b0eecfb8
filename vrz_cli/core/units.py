"""Length units and their detection from a skeleton's size.

Motion capture files rarely say their unit. vrz converts every import to
metres (``metersPerUnit = 1``) and records the source unit, so exports can
write the original unit back.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

from vrz_cli.core import quat
from vrz_cli.core.skeleton import forward_kinematics
from vrz_cli.errors import UsageError

# Metres per unit. "cmu" is the unit of the CMU MotionBuilder-friendly BVH
# release: inches / 0.45, so ×0.056444 gives metres (CMU mocap FAQ).
UNITS: dict[str, float] = {
    "m": 1.0,
    "cm": 0.01,
    "mm": 0.001,
    "in": 0.0254,
    "cmu": 0.0254 / 0.45,
}

# Joint-span height of a standing adult in metres (crown to sole is ~1.75 m,
# joints and end sites stop a little short of it).
_TYPICAL_HEIGHT_M = 1.65


def meters_per_unit(units: str | None, scale: float | None) -> float | None:
    """Metres per file unit from a unit name (``units``) or a factor (``scale``); None means detect."""
    if units is not None and scale is not None:
        raise UsageError(f"give units or scale, not both (got units={units!r}, scale={scale!r})", parameters=("units", "scale"))
    if scale is not None:
        if not (scale > 0 and math.isfinite(scale)):
            raise UsageError(f"scale must be a positive number, got {scale!r}", parameters=("scale",))
        return float(scale)
    if units is None or units == "auto":
        return None
    if units not in UNITS:
        raise UsageError(f"unknown unit {units!r}; choose from {sorted(UNITS)}")
    return UNITS[units]


def detect_unit(height_in_file_units: float) -> tuple[str, float]:
    """The unit whose scale makes ``height`` closest (in log ratio) to a human's height.

    Returns ``(unit name, metres per unit)``. A zero height (a single joint)
    gives metres.
    """
    if not (height_in_file_units > 0 and math.isfinite(height_in_file_units)):
        return "m", 1.0
    best = min(UNITS.items(), key=lambda item: abs(math.log(height_in_file_units * item[1] / _TYPICAL_HEIGHT_M)))
    return best


def rest_extent(parents, offsets, end_sites: Iterable[tuple[int, np.ndarray]] = ()) -> float:
    """Largest side of the bounding box of a rest pose's joints and end sites, in file units.

    ``parents`` (J,) indexes each joint's parent (-1 for roots, parents
    first); ``offsets`` (J, 3) are the joints' rest translations, with
    identity rest rotations (BVH); ``end_sites`` are ``(parent joint,
    offset (3,))`` pairs. The largest side, not the vertical one, so the
    measure does not depend on the up axis or on a rest pose that is not
    standing upright. Fewer than two points give 0.
    """
    parents = np.asarray(parents)
    offsets = np.asarray(offsets, dtype=np.float64)
    # Hostile offsets (1e308) overflow to inf: the extent is then inf, which
    # callers treat as "no usable size"; the warning itself would only be noise.
    with np.errstate(over="ignore", invalid="ignore"):
        _, positions = forward_kinematics(parents, quat.identity((1, len(parents))), offsets[None])
        points = positions[0]
        tips = [points[parent] + np.asarray(offset, dtype=np.float64) for parent, offset in end_sites]
        if tips:
            points = np.concatenate((points, np.array(tips)))
        if len(points) < 2:
            return 0.0
        return float(np.max(points.max(axis=0) - points.min(axis=0)))
