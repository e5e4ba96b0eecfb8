"""Quaternion math on numpy arrays.

Conventions used everywhere in vrz:

* Quaternions are stored **x, y, z, w (w last)**, the memory layout of glTF and
  of ``Vt.QuatfArray.FromNumpy``. ``Gf.Quatf(w, x, y, z)`` takes w first; only
  the USD I/O edge ever builds a ``Gf.Quatf`` one by one.
* Rotations act on **column vectors**: ``v' = R v``; ``quat_multiply(a, b)``
  applies ``b`` first, then ``a`` (Hamilton product).
* Angles are radians unless a name says ``_degrees``.
* Every function broadcasts over leading axes, typically (frames, joints, 4).
"""

from __future__ import annotations

import numpy as np

from vrz_cli.core.vectors import cross

_AXIS_INDEX = {"X": 0, "Y": 1, "Z": 2}

IDENTITY = np.array([0.0, 0.0, 0.0, 1.0])


def identity(shape: tuple[int, ...] = ()) -> np.ndarray:
    """Identity quaternions of the given leading shape, x, y, z, w."""
    result = np.zeros((*shape, 4))
    result[..., 3] = 1.0
    return result


def multiply_components(a, b) -> tuple:
    """Hamilton product ``a * b`` of quaternions given as their components ``(x, y, z, w)``, returned the same way.

    Each component is a float or an array (broadcasting): the scalar state
    machine of the tracker, the component-major (4, …) layouts of its batch
    engine and of the graph's float32 screen, and :func:`multiply` all use it.
    """
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product ``a * b`` (rotation ``b`` first, then ``a``)."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    result = np.empty(np.broadcast_shapes(a.shape, b.shape))
    components = multiply_components((a[..., 0], a[..., 1], a[..., 2], a[..., 3]),
                                     (b[..., 0], b[..., 1], b[..., 2], b[..., 3]))
    for index, component in enumerate(components):
        result[..., index] = component
    return result


def conjugate(q: np.ndarray) -> np.ndarray:
    """Conjugate, the inverse of a unit quaternion."""
    result = np.array(q, dtype=np.float64, copy=True)
    result[..., :3] *= -1.0
    return result


def normalize(q: np.ndarray) -> np.ndarray:
    """Unit quaternions; a zero quaternion becomes the identity."""
    q = np.asarray(q, dtype=np.float64)
    # np.linalg.norm's arithmetic (sqrt of the summed squares), without its copies.
    norm = np.sqrt(np.add.reduce(q * q, axis=-1, keepdims=True))
    positive = norm > 0.0
    if positive.all():
        return q / norm
    safe = np.where(positive, norm, 1.0)
    return np.where(positive, q / safe, IDENTITY)


def rotate(q: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """Rotate 3-vectors by unit quaternions (broadcasting)."""
    q = np.asarray(q, dtype=np.float64)
    vectors = np.asarray(vectors, dtype=np.float64)
    xyz = q[..., :3]
    w = q[..., 3:4]
    # vectors.cross: the same products as np.cross, without its axis handling.
    t = 2.0 * cross(xyz, vectors)
    return vectors + w * t + cross(xyz, t)


def from_axis_angle(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Quaternion rotating by ``angle`` radians about the unit ``axis``."""
    axis = np.asarray(axis, dtype=np.float64)
    half = 0.5 * np.asarray(angle, dtype=np.float64)[..., None]
    return np.concatenate((axis * np.sin(half), np.cos(half)), axis=-1)


def from_euler(angles: np.ndarray, order: str) -> np.ndarray:
    """Quaternions from Euler angles in radians.

    ``order`` names the axes in the order of the last axis of ``angles``, e.g.
    ``"ZXY"`` for BVH channels ``Zrotation Xrotation Yrotation``. The result is
    ``R = R_Z(a0) R_X(a1) R_Y(a2)``: intrinsic rotations, the BVH convention.
    Orders with repeated axes (``"ZXZ"``) are supported too.
    """
    angles = np.asarray(angles, dtype=np.float64)
    if angles.shape[-1] != len(order):
        raise ValueError(f"{len(order)} angles expected for order {order!r}, got {angles.shape[-1]}")
    if not order:
        return identity(angles.shape[:-1])
    halves = 0.5 * angles
    sines, cosines = np.sin(halves), np.cos(halves)
    components = None
    for column, axis_name in enumerate(order.upper()):
        axis, sine, cosine = _AXIS_INDEX[axis_name], sines[..., column], cosines[..., column]
        if components is None:
            zero = np.zeros_like(sine)
            components = tuple(sine if index == axis else cosine if index == 3 else zero for index in range(4))
        else:
            components = _times_axis_rotation(components, axis, sine, cosine)
    return np.stack(components, axis=-1)


def _times_axis_rotation(components, axis: int, sine, cosine) -> tuple:
    """``q ⊗ (sine·e_axis + cosine)`` for ``q`` given as its (x, y, z, w) components.

    The Hamilton product of :func:`multiply_components` with the rotation's
    two zero components dropped: half the products, and the same values (the
    terms kept are summed in the same order).
    """
    x, y, z, w = components
    if axis == 0:
        return w * sine + x * cosine, y * cosine + z * sine, z * cosine - y * sine, w * cosine - x * sine
    if axis == 1:
        return x * cosine - z * sine, w * sine + y * cosine, x * sine + z * cosine, w * cosine - y * sine
    return x * cosine + y * sine, y * cosine - x * sine, w * sine + z * cosine, w * cosine - z * sine


def to_matrix(q: np.ndarray) -> np.ndarray:
    """3×3 rotation matrices (column-vector convention) from unit quaternions."""
    q = np.asarray(q, dtype=np.float64)
    x, y, z, w = np.moveaxis(q, -1, 0)
    xx, yy, zz = x * x, y * y, z * z
    xy, xz, yz = x * y, x * z, y * z
    wx, wy, wz = w * x, w * y, w * z
    matrix = np.empty((*q.shape[:-1], 3, 3))
    matrix[..., 0, 0] = 1 - 2 * (yy + zz)
    matrix[..., 0, 1] = 2 * (xy - wz)
    matrix[..., 0, 2] = 2 * (xz + wy)
    matrix[..., 1, 0] = 2 * (xy + wz)
    matrix[..., 1, 1] = 1 - 2 * (xx + zz)
    matrix[..., 1, 2] = 2 * (yz - wx)
    matrix[..., 2, 0] = 2 * (xz - wy)
    matrix[..., 2, 1] = 2 * (yz + wx)
    matrix[..., 2, 2] = 1 - 2 * (xx + yy)
    return matrix


def from_matrix(matrix: np.ndarray) -> np.ndarray:
    """Unit quaternions (w >= 0) from 3×3 rotation matrices (column vectors).

    Uses the branch on the largest diagonal term for every element, so it is
    accurate for all rotations, including 180° ones.
    """
    m = np.asarray(matrix, dtype=np.float64)
    m00, m11, m22 = m[..., 0, 0], m[..., 1, 1], m[..., 2, 2]
    trace = m00 + m11 + m22
    candidates = np.stack(
        (
            np.stack((m[..., 2, 1] - m[..., 1, 2], m[..., 0, 2] - m[..., 2, 0], m[..., 1, 0] - m[..., 0, 1], 1 + trace), -1),
            np.stack((1 + m00 - m11 - m22, m[..., 0, 1] + m[..., 1, 0], m[..., 0, 2] + m[..., 2, 0], m[..., 2, 1] - m[..., 1, 2]), -1),
            np.stack((m[..., 0, 1] + m[..., 1, 0], 1 - m00 + m11 - m22, m[..., 1, 2] + m[..., 2, 1], m[..., 0, 2] - m[..., 2, 0]), -1),
            np.stack((m[..., 0, 2] + m[..., 2, 0], m[..., 1, 2] + m[..., 2, 1], 1 - m00 - m11 + m22, m[..., 1, 0] - m[..., 0, 1]), -1),
        ),
        axis=-2,
    )
    branch = np.argmax(np.stack((trace, m00, m11, m22), -1), axis=-1)
    chosen = np.take_along_axis(candidates, branch[..., None, None], axis=-2)[..., 0, :]
    chosen = normalize(chosen)
    return np.where(chosen[..., 3:4] < 0.0, -chosen, chosen)


def to_euler(q: np.ndarray, order: str) -> np.ndarray:
    """Euler angles in radians such that ``from_euler(to_euler(q, o), o)`` is ±q.

    Only Tait–Bryan orders (three distinct axes) are supported; those are what
    BVH files use. The middle angle lies in [-π/2, π/2]. At gimbal lock the
    outer angles are not separable; the last is set to 0 and the first takes
    the whole rotation about the now-shared axis, so the rotation stays exact.
    """
    order = order.upper()
    if len(order) != 3 or len(set(order)) != 3:
        raise ValueError(f"to_euler needs three distinct axes, got {order!r}")
    i, j, k = (_AXIS_INDEX[name] for name in order)
    sign = 1.0 if (j - i) % 3 == 1 else -1.0
    m = to_matrix(q)
    cos_middle = np.hypot(m[..., i, i], m[..., i, j])
    middle = np.arctan2(sign * m[..., i, k], cos_middle)
    locked = cos_middle < 1e-10
    first = np.where(locked, np.arctan2(sign * m[..., k, j], m[..., j, j]), np.arctan2(-sign * m[..., j, k], m[..., k, k]))
    last = np.where(locked, 0.0, np.arctan2(-sign * m[..., i, j], m[..., i, i]))
    return np.stack((first, middle, last), axis=-1)


def make_continuous(q: np.ndarray, axis: int = 0) -> np.ndarray:
    """Flip signs along ``axis`` (time) so neighbouring samples lie in one hemisphere.

    ``q`` and ``-q`` are the same rotation, but interpolating between samples
    of opposite sign takes the long way round: visible jitter. Vectorised: the
    sign flips are a cumulative product over time.
    """
    q = np.asarray(q, dtype=np.float64)
    moved = np.moveaxis(q, axis, 0)
    if moved.shape[0] < 2:
        return q.copy()
    dots = np.sum(moved[1:] * moved[:-1], axis=-1)
    if not (dots < 0.0).any():
        # Already continuous (most reads of stored clips): the same values, without the sign products.
        return q.copy()
    flips = np.where(dots < 0.0, -1.0, 1.0)
    signs = np.concatenate((np.ones((1, *flips.shape[1:])), np.cumprod(flips, axis=0)), axis=0)
    return np.moveaxis(moved * signs[..., None], 0, axis)


def log(q: np.ndarray) -> np.ndarray:
    """Rotation vector ``axis * angle / 2`` of unit quaternions (the quaternion logarithm).

    The shorter of ``q`` and ``-q`` is used, so ``|log(q)| <= π/2``.
    """
    q = np.asarray(q, dtype=np.float64)
    q = np.where(q[..., 3:4] < 0.0, -q, q)
    xyz = q[..., :3]
    sin_half = np.linalg.norm(xyz, axis=-1)
    half_angle = np.arctan2(sin_half, np.clip(q[..., 3], -1.0, 1.0))
    scale = np.where(sin_half > 1e-12, half_angle / np.where(sin_half > 1e-12, sin_half, 1.0), 1.0)
    return xyz * scale[..., None]


def exp(rotation_vector: np.ndarray) -> np.ndarray:
    """Inverse of :func:`log`: unit quaternion from ``axis * angle / 2``."""
    v = np.asarray(rotation_vector, dtype=np.float64)
    half_angle = np.linalg.norm(v, axis=-1)
    scale = np.where(half_angle > 1e-12, np.sin(half_angle) / np.where(half_angle > 1e-12, half_angle, 1.0), 1.0)
    return np.concatenate((v * scale[..., None], np.cos(half_angle)[..., None]), axis=-1)


def angle_between(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Rotation angle in radians, in [0, π], of ``a⁻¹ b``: the geodesic distance."""
    return 2.0 * np.linalg.norm(log(multiply(conjugate(a), b)), axis=-1)


def slerp(a: np.ndarray, b: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Spherical linear interpolation from ``a`` (t=0) to ``b`` (t=1), shortest arc."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    t = np.asarray(t, dtype=np.float64)
    dot = np.sum(a * b, axis=-1, keepdims=True)
    b = np.where(dot < 0.0, -b, b)
    dot = np.abs(dot)
    theta = np.arccos(np.clip(dot, -1.0, 1.0))
    sin_theta = np.sin(theta)
    near = sin_theta < 1e-6
    t = t[..., None] if t.ndim == a.ndim - 1 or (t.ndim and t.shape[-1] != 1) else t
    safe_sin = np.where(near, 1.0, sin_theta)
    weight_a = np.where(near, 1.0 - t, np.sin((1.0 - t) * theta) / safe_sin)
    weight_b = np.where(near, t, np.sin(t * theta) / safe_sin)
    return normalize(weight_a * a + weight_b * b)


def between_vectors(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The shortest-arc unit quaternion rotating direction ``u`` onto ``v``.

    For opposite vectors any perpendicular axis is valid; one is chosen
    deterministically.
    """
    u = np.asarray(u, dtype=np.float64)
    v = np.asarray(v, dtype=np.float64)
    u = u / np.maximum(np.linalg.norm(u, axis=-1, keepdims=True), 1e-300)
    v = v / np.maximum(np.linalg.norm(v, axis=-1, keepdims=True), 1e-300)
    cross = np.cross(u, v)
    dot = np.sum(u * v, axis=-1, keepdims=True)
    result = np.concatenate((cross, 1.0 + dot), axis=-1)
    opposite = (1.0 + dot[..., 0]) < 1e-12
    if np.any(opposite):
        helper = np.where(np.abs(u[..., 0:1]) < 0.9, np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]))
        axis = np.cross(u, helper)
        axis /= np.linalg.norm(axis, axis=-1, keepdims=True)
        result = np.where(opposite[..., None], np.concatenate((axis, np.zeros_like(dot)), axis=-1), result)
    return normalize(result)


def wrap_angle(angles):
    """Angles in radians wrapped into [−π, π); a Python float stays a Python float."""
    return (angles + np.pi) % (2.0 * np.pi) - np.pi
