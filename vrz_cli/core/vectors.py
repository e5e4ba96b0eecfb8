"""Small 3-vector helpers on numpy arrays, over the last axis and broadcasting.

Lengths are in whatever unit the caller uses; nothing here depends on it.
:func:`cross` spells the cross product out instead of calling ``np.cross``,
whose axis handling dominates the cost on the small per-joint arrays of the
solvers; it computes the same products and differences, so the results are
bit-identical.
"""

from __future__ import annotations

import numpy as np

_X_AXIS = np.array([1.0, 0.0, 0.0])
_Y_AXIS = np.array([0.0, 1.0, 0.0])


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product ``a × b`` over the last axis (size 3)."""
    ax, ay, az = a[..., 0], a[..., 1], a[..., 2]
    bx, by, bz = b[..., 0], b[..., 1], b[..., 2]
    return np.stack((ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx), axis=-1)


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Dot product over the last axis."""
    return np.sum(a * b, axis=-1)


def unit(vectors: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors and their lengths; zero vectors stay zero (length 0)."""
    length = np.linalg.norm(vectors, axis=-1)
    safe = np.where(length > 0.0, length, 1.0)
    return vectors / safe[..., None], length


def reject(vectors: np.ndarray, unit_axis: np.ndarray) -> np.ndarray:
    """The part of ``vectors`` perpendicular to ``unit_axis``."""
    return vectors - dot(vectors, unit_axis)[..., None] * unit_axis


def perpendicular(unit_vectors: np.ndarray) -> np.ndarray:
    """A unit vector perpendicular to each unit vector, chosen deterministically.

    The helper axis is X unless the vector is close to X (|x| >= 0.9), then Y.
    """
    helper = np.where(np.abs(unit_vectors[..., 0:1]) < 0.9, _X_AXIS, _Y_AXIS)
    return unit(cross(unit_vectors, helper))[0]
