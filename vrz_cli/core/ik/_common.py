"""Helpers shared by the IK solvers: input checks and quaternion operations that :mod:`~vrz_cli.core.quat` lacks.

Quaternions x, y, z, w (w last), rotations act on column vectors, angles in
radians. The quaternion helpers here are specific to joint DOFs: products
with elemental axis rotations (closed form, one per DOF in FK), rotations
from orthonormal frames, the twist angle about an axis and the rotation
vector. Errors name the offending parameter.
"""

from __future__ import annotations

import math

import numpy as np

from vrz_cli.core import quat
from vrz_cli.core.vectors import cross, dot
from vrz_cli.errors import BadDataError, UsageError

AXIS_INDEX = {"X": 0, "Y": 1, "Z": 2}
UNIT_AXES = np.eye(3)
# Directions shorter than this (relative to the limb or chain size) are
# treated as zero: the geometry they define is undetermined.
DEGENERATE = 1e-12


def float_array(name: str, value, last: int | None = None) -> np.ndarray:
    """``value`` as float64, with a last axis of size ``last``; finite values only."""
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise UsageError(f"{name} must be numeric, got {value!r}") from None
    if last is not None and (array.ndim == 0 or array.shape[-1] != last):
        raise UsageError(f"{name} must have a last axis of size {last}, got shape {array.shape!r}")
    if not np.all(np.isfinite(array)):
        raise BadDataError(f"{name} holds non-finite values: {array!r}")
    return array


def check_number(name: str, value, *, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)) or not math.isfinite(value):
        raise UsageError(f"{name} must be a finite number, got {value!r}")
    if value < 0 or (positive and value == 0):
        raise UsageError(f"{name} must be {'positive' if positive else 'non-negative'}, got {value!r}")
    return float(value)


def check_count(name: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
        raise UsageError(f"{name} must be a non-negative integer, got {value!r}")
    return int(value)


def frame_quaternion(primary: np.ndarray, secondary: np.ndarray) -> np.ndarray:
    """Rotation taking X to ``primary`` and Y to ``secondary`` (orthonormal pair)."""
    matrix = np.stack((primary, secondary, cross(primary, secondary)), axis=-1)
    return quat.from_matrix(matrix)


def multiply_axis(q: np.ndarray, axis_index: int, angle: np.ndarray) -> np.ndarray:
    """``q · R_axis(angle)`` for coordinate axis 0 (X), 1 (Y) or 2 (Z), in closed form.

    The elemental rotation has two non-zero components, so this is a third
    of the work of a general Hamilton product; FK does one per DOF.
    """
    half = 0.5 * np.asarray(angle, dtype=np.float64)
    sine, cosine = np.sin(half), np.cos(half)
    x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    if axis_index == 0:
        parts = (x * cosine + w * sine, y * cosine + z * sine, z * cosine - y * sine, w * cosine - x * sine)
    elif axis_index == 1:
        parts = (x * cosine - z * sine, y * cosine + w * sine, z * cosine + x * sine, w * cosine - y * sine)
    else:
        parts = (x * cosine + y * sine, y * cosine - x * sine, z * cosine + w * sine, w * cosine - z * sine)
    return np.stack(parts, axis=-1)


def compose_axes(q: np.ndarray, axes: str, angles: np.ndarray) -> np.ndarray:
    """``q · R_a(θ₁) · R_b(θ₂) · …`` for a joint's axis string and angles (…, k)."""
    for column, name in enumerate(axes):
        q = multiply_axis(q, AXIS_INDEX[name], angles[..., column])
    return q


def twist_angle(q: np.ndarray, unit_axis: np.ndarray) -> np.ndarray:
    """Angle in [-π, π) of the twist of ``q`` about ``unit_axis`` (swing–twist split)."""
    return quat.wrap_angle(2.0 * np.arctan2(dot(q[..., :3], unit_axis), q[..., 3]))


def rotation_vector(q: np.ndarray) -> np.ndarray:
    """Axis × angle (radians) of unit quaternions, the shorter way round."""
    return 2.0 * quat.log(q)
