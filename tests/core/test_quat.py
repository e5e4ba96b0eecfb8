"""Quaternion core: properties against independent matrix formulas."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from vrz_cli.core import quat
from vrz_cli.core.skeleton import Skeleton, forward_kinematics, local_to_world_matrices, trs_matrices

ORDERS = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"]
angles = arrays(np.float64, (3,), elements=st.floats(-np.pi, np.pi, allow_nan=False))
quaternions = arrays(np.float64, (4,), elements=st.floats(-1, 1, allow_nan=False)).filter(lambda q: np.linalg.norm(q) > 0.1)


def axis_matrix(axis: str, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return {"X": np.array([[1, 0, 0], [0, c, -s], [0, s, c]]),
            "Y": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
            "Z": np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])}[axis]


@settings(max_examples=60, deadline=None, derandomize=True)
@given(angles, st.sampled_from(ORDERS))
def test_from_euler_matches_matrix_product(values, order):
    expected = axis_matrix(order[0], values[0]) @ axis_matrix(order[1], values[1]) @ axis_matrix(order[2], values[2])
    assert np.allclose(quat.to_matrix(quat.from_euler(values, order)), expected, atol=1e-12)


@settings(max_examples=80, deadline=None, derandomize=True)
@given(angles, st.sampled_from(ORDERS), st.sampled_from([None, np.pi / 2, -np.pi / 2]))
def test_to_euler_round_trips_including_gimbal_lock(values, order, middle):
    if middle is not None:
        values = values.copy()
        values[1] = middle
    q = quat.from_euler(values, order)
    again = quat.from_euler(quat.to_euler(q, order), order)
    assert quat.angle_between(q, again) < 1e-9


@settings(max_examples=60, deadline=None, derandomize=True)
@given(quaternions)
def test_matrix_round_trip_and_unit_norm(q):
    q = quat.normalize(q)
    assert abs(np.linalg.norm(q) - 1) < 1e-12
    back = quat.from_matrix(quat.to_matrix(q))
    assert np.allclose(back, q) or np.allclose(back, -q)


@settings(max_examples=40, deadline=None, derandomize=True)
@given(quaternions, quaternions, arrays(np.float64, (3,), elements=st.floats(-10, 10, allow_nan=False)))
def test_multiply_composes_rotations(a, b, vector):
    a, b = quat.normalize(a), quat.normalize(b)
    composed = quat.rotate(quat.multiply(a, b), vector)
    assert np.allclose(composed, quat.rotate(a, quat.rotate(b, vector)), atol=1e-9)
    assert np.allclose(quat.to_matrix(quat.multiply(a, b)), quat.to_matrix(a) @ quat.to_matrix(b), atol=1e-12)


@settings(max_examples=40, deadline=None, derandomize=True)
@given(quaternions)
def test_log_exp_inverse(q):
    q = quat.normalize(q)
    back = quat.exp(quat.log(q))
    assert np.allclose(back, q, atol=1e-9) or np.allclose(back, -q, atol=1e-9)


def test_make_continuous_removes_sign_flips():
    rng = np.random.default_rng(3)
    smooth = quat.normalize(quat.from_euler(np.cumsum(rng.normal(0, 0.05, (200, 5, 3)), axis=0), "ZXY"))
    flipped = smooth * rng.choice([-1.0, 1.0], size=(200, 5, 1))
    fixed = quat.make_continuous(flipped)
    dots = np.sum(fixed[1:] * fixed[:-1], axis=-1)
    assert np.all(dots > 0)
    assert np.allclose(np.abs(np.sum(fixed * smooth, axis=-1)), 1.0)


def test_make_continuous_of_continuous_samples_is_a_copy_of_them():
    rng = np.random.default_rng(4)
    smooth = quat.make_continuous(quat.normalize(rng.normal(size=(50, 3, 4))))
    smooth[7, 1] = -0.0 * smooth[7, 1]  # signed zeros survive too
    again = quat.make_continuous(smooth)
    assert again is not smooth and np.array_equal(again, smooth)
    assert np.array_equal(np.signbit(again), np.signbit(smooth))
    again[0] = 0.0
    assert not np.array_equal(again, smooth), "a new array, not a view of the input"


def test_slerp_endpoints_and_midpoint():
    a = quat.from_axis_angle(np.array([0, 1.0, 0]), 0.2)
    b = quat.from_axis_angle(np.array([0, 1.0, 0]), 1.4)
    assert np.allclose(quat.slerp(a, b, 0.0), a)
    assert np.allclose(quat.slerp(a, b, 1.0), b)
    assert np.allclose(quat.slerp(a, b, 0.5), quat.from_axis_angle(np.array([0, 1.0, 0]), 0.8))
    assert np.allclose(quat.slerp(a, -b, 0.5), quat.from_axis_angle(np.array([0, 1.0, 0]), 0.8)), "shortest arc"


def test_between_vectors_including_opposite():
    rng = np.random.default_rng(5)
    u = rng.normal(size=(50, 3))
    v = rng.normal(size=(50, 3))
    q = quat.between_vectors(u, v)
    rotated = quat.rotate(q, u / np.linalg.norm(u, axis=1, keepdims=True))
    assert np.allclose(rotated, v / np.linalg.norm(v, axis=1, keepdims=True), atol=1e-9)
    opposite = quat.between_vectors(np.array([1.0, 0, 0]), np.array([-1.0, 0, 0]))
    assert np.allclose(quat.rotate(opposite, np.array([1.0, 0, 0])), [-1, 0, 0], atol=1e-12)


def test_forward_kinematics_matches_matrix_composition():
    rng = np.random.default_rng(7)
    parents = np.array([-1, 0, 1, 1, 3, -1, 5])
    rotations = quat.normalize(rng.normal(size=(4, 7, 4)))
    translations = rng.normal(size=(4, 7, 3))
    world_rotations, world_positions = forward_kinematics(parents, rotations, translations)
    world_matrices = local_to_world_matrices(parents, trs_matrices(translations, rotations))
    assert np.allclose(world_positions, world_matrices[..., :3, 3])
    assert np.allclose(quat.to_matrix(world_rotations), world_matrices[..., :3, :3])
    skeleton = Skeleton(tuple("abcdefg"), parents, translations[0], rotations[0])
    assert np.allclose(skeleton.rest_world_positions(), world_positions[0])
