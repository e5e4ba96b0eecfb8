"""Muscle spring forces and volume-preserving deformation (vrz_cli.core.muscle_deform, vrz_cli.core.muscle_mesh)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vrz_cli.core import quat
from vrz_cli.core.muscle_deform import (DegenerateMuscleError, check_lines, deformation_transforms, deformed_volumes,
                                        length_velocities, mesh_volume, muscle_orientations, spring_forces,
                                        volume_preserving_scales)
from vrz_cli.core.muscle_mesh import MESH_SHAPES, boundary_edges, muscle_mesh


def test_spring_force_by_hand():
    lengths = np.array([[0.30], [0.31], [0.33]])
    times = np.array([0.0, 0.1, 0.2])
    velocities, forces = spring_forces(lengths, np.array([0.30]), np.array([1000.0]), np.array([10.0]), times)
    # One-sided at the ends, central inside: 0.1, 0.15, 0.2 m/s.
    np.testing.assert_allclose(velocities[:, 0], [0.1, 0.15, 0.2], rtol=1e-12)
    # F = 1000 (l - 0.30) + 10 v.
    np.testing.assert_allclose(forces[:, 0], [0.0 + 1.0, 10.0 + 1.5, 30.0 + 2.0], rtol=1e-12)


def test_muscle_at_rest_length_has_zero_force():
    lengths = np.full((5, 3), 0.25)
    _, forces = spring_forces(lengths, np.full(3, 0.25), np.array([500.0, 1e4, 1.0]), np.array([5.0, 50.0, 0.1]),
                              np.arange(5) / 60.0)
    assert np.all(forces == 0.0)


def test_single_frame_has_zero_velocity():
    assert np.all(length_velocities(np.array([[0.2, 0.3]]), np.array([0.0])) == 0.0)


def _random_rotations(rng, shape):
    return quat.normalize(rng.normal(size=(*shape, 4)))


def _pose(rng, frames, muscles):
    """Random attachments moved by random segment rotations about random joint centres."""
    rest_origins = rng.normal(size=(muscles, 3)) * 0.1
    rest_insertions = rest_origins + rng.normal(size=(muscles, 3)) * 0.2 + np.array([0.0, -0.3, 0.0])
    origin_rotations = _random_rotations(rng, (frames, muscles))
    insertion_rotations = _random_rotations(rng, (frames, muscles))
    rest_rotations = quat.identity((muscles,))
    origins = quat.rotate(origin_rotations, np.broadcast_to(rest_origins, (frames, muscles, 3)))
    insertions = quat.rotate(insertion_rotations, np.broadcast_to(rest_insertions, (frames, muscles, 3)))
    rest_lengths = np.linalg.norm(rest_insertions - rest_origins, axis=-1) * 1.1
    lengths = np.linalg.norm(insertions - origins, axis=-1) * 1.1
    return dict(origins=origins, insertions=insertions, lengths=lengths, rest_lengths=rest_lengths,
                rest_origins=rest_origins, rest_insertions=rest_insertions, origin_rotations=origin_rotations,
                insertion_rotations=insertion_rotations, rest_origin_rotations=rest_rotations,
                rest_insertion_rotations=rest_rotations)


@pytest.mark.parametrize("shape", MESH_SHAPES)
def test_meshes_are_closed_with_positive_volume(shape):
    mesh = muscle_mesh(shape, 0.3, 0.03, width_height_ratio=1.7)
    assert boundary_edges(mesh.triangles) == 0
    assert mesh_volume(mesh.points, mesh.triangles) > 0
    np.testing.assert_allclose(mesh.points[:, 2].min(), -0.15)
    np.testing.assert_allclose(mesh.points[:, 2].max(), 0.15)


def test_ellipsoid_mesh_volume_approaches_the_ellipsoid():
    mesh = muscle_mesh("ellipsoid", 0.3, 0.03, width_height_ratio=2.0, rings=200, segments=200)
    exact = 4.0 / 3.0 * np.pi * 0.03 * 0.03 * 0.15
    assert abs(mesh_volume(mesh.points, mesh.triangles) - exact) / exact < 2e-3


def test_open_mesh_is_reported():
    mesh = muscle_mesh("fusiform", 0.3, 0.03)
    assert boundary_edges(mesh.triangles[:-1]) == 3


@pytest.mark.parametrize("mode,shape,box", [("action-line", "fusiform", False), ("action-line", "fan", True),
                                            ("ellipsoid", "ellipsoid", False), ("action-line", "fusiform", True)])
def test_volume_preserved_every_frame_every_muscle(mode, shape, box):
    rng = np.random.default_rng(7)
    frames, muscles = 200, 6
    pose = _pose(rng, frames, muscles)
    meshes = [muscle_mesh(shape, float(np.linalg.norm(pose["rest_insertions"][m] - pose["rest_origins"][m])), 0.02 + 0.005 * m,
                          width_height_ratio=1.0 + 0.3 * m) for m in range(muscles)]
    extents = np.array([mesh.extents() for mesh in meshes]) if box else None
    ratios = np.linspace(0.5, 2.5, muscles) if box else None
    transforms = deformation_transforms(**pose, twist_weights=np.linspace(0, 1, muscles), mode=mode, rest_extents=extents,
                                        width_height_ratios=ratios)
    assert np.max(np.abs(np.prod(transforms.scales, axis=-1) - 1.0)) < 1e-12
    assert np.ptp(transforms.stretch) > 0.1  # the muscles really stretched and shortened
    for m, mesh in enumerate(meshes):
        rest = mesh_volume(mesh.points, mesh.triangles)
        volumes = deformed_volumes(mesh.points, mesh.triangles, transforms, m)
        assert np.max(np.abs(volumes - rest) / rest) < 1e-9


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31), stretch=st.floats(0.2, 5.0), ratio=st.floats(0.2, 5.0),
       shape=st.sampled_from(MESH_SHAPES), twist=st.floats(0.0, 1.0))
def test_volume_preserved_for_any_pose(seed, stretch, ratio, shape, twist):
    rng = np.random.default_rng(seed)
    pose = _pose(rng, 4, 1)
    pose["lengths"] = pose["lengths"] * stretch
    mesh = muscle_mesh(shape, 0.25, 0.02, width_height_ratio=ratio)
    transforms = deformation_transforms(**pose, twist_weights=np.array([twist]), rest_extents=mesh.extents()[None],
                                        width_height_ratios=np.array([ratio * 1.3]))
    rest = mesh_volume(mesh.points, mesh.triangles)
    volumes = deformed_volumes(mesh.points, mesh.triangles, transforms, 0)
    assert np.max(np.abs(volumes - rest) / rest) < 1e-9


def test_axial_and_cross_scales():
    scales = volume_preserving_scales(np.array([[4.0, 0.25]]))
    np.testing.assert_allclose(scales[0], [[0.5, 0.5, 4.0], [2.0, 2.0, 0.25]])
    # Bounding-box form: the deformed box keeps width/height = r.
    extents = np.array([[0.04, 0.02, 0.3]])
    box = volume_preserving_scales(np.array([[2.0]]), extents, np.array([3.0]))[0, 0]
    width, height, length = extents[0] * box
    np.testing.assert_allclose([width / height, width * height * length], [3.0, 0.04 * 0.02 * 0.3], rtol=1e-12)


def test_rigid_motion_is_reproduced_exactly():
    rng = np.random.default_rng(3)
    pose = _pose(rng, 10, 4)
    rotation = _random_rotations(rng, (10, 1))
    rotation = np.broadcast_to(rotation, (10, 4, 4))
    pose["origin_rotations"] = pose["insertion_rotations"] = rotation
    pose["origins"] = quat.rotate(rotation, np.broadcast_to(pose["rest_origins"], (10, 4, 3)))
    pose["insertions"] = quat.rotate(rotation, np.broadcast_to(pose["rest_insertions"], (10, 4, 3)))
    orientations = muscle_orientations(pose["origins"], pose["insertions"], pose["rest_origins"], pose["rest_insertions"],
                                       pose["origin_rotations"], pose["insertion_rotations"], pose["rest_origin_rotations"],
                                       pose["rest_insertion_rotations"], np.full(4, 0.3))
    rest = muscle_orientations(pose["rest_origins"][None], pose["rest_insertions"][None], pose["rest_origins"],
                               pose["rest_insertions"], quat.identity((1, 4)), quat.identity((1, 4)),
                               quat.identity((4,)), quat.identity((4,)), np.full(4, 0.3))
    expected = quat.multiply(rotation, rest)
    np.testing.assert_allclose(quat.to_matrix(orientations), quat.to_matrix(expected), atol=1e-12)


def test_twist_weight_blends_origin_and_insertion_twists():
    rest_origins = np.array([[0.0, 0.0, 0.0]])
    rest_insertions = np.array([[0.0, -0.3, 0.0]])
    frames = 5
    angles = np.linspace(0.0, 1.2, frames)
    insertion_rotations = quat.from_axis_angle(np.array([0.0, -1.0, 0.0]), angles)[:, None]
    origins = np.broadcast_to(rest_origins, (frames, 1, 3))
    insertions = np.broadcast_to(rest_insertions, (frames, 1, 3))
    for weight in (0.0, 0.25, 1.0):
        orientations = muscle_orientations(origins, insertions, rest_origins, rest_insertions, quat.identity((frames, 1)),
                                           insertion_rotations, quat.identity((1,)), quat.identity((1,)), np.array([weight]))
        rest = muscle_orientations(rest_origins[None], rest_insertions[None], rest_origins, rest_insertions,
                                   quat.identity((1, 1)), quat.identity((1, 1)), quat.identity((1,)), quat.identity((1,)),
                                   np.array([weight]))
        relative = quat.multiply(orientations[:, 0], quat.conjugate(rest[0, 0]))
        np.testing.assert_allclose(quat.to_matrix(relative),
                                   quat.to_matrix(quat.from_axis_angle(np.array([0.0, -1.0, 0.0]), weight * angles)), atol=1e-12)


def test_twist_keeps_turning_past_half_a_turn():
    frames = 40
    angles = np.linspace(0.0, 1.6 * np.pi, frames)
    axis = np.array([0.0, -1.0, 0.0])
    turning = quat.from_axis_angle(axis, angles)[:, None]
    origins = np.zeros((frames, 1, 3))
    insertions = np.broadcast_to(np.array([0.0, -0.3, 0.0]), (frames, 1, 3))
    orientations = muscle_orientations(origins, insertions, origins[0], insertions[0], quat.identity((frames, 1)), turning,
                                       quat.identity((1,)), quat.identity((1,)), np.array([0.5]))
    rest = orientations[0, 0]
    relative = quat.multiply(orientations[:, 0], quat.conjugate(rest))
    twist = 2.0 * np.arctan2(relative[:, :3] @ axis, relative[:, 3])
    # Half the insertion's turn, continuous: no flip back near ±π.
    np.testing.assert_allclose(np.unwrap(twist), 0.5 * angles, atol=1e-9)


def test_degenerate_lines_name_muscle_and_frame():
    lengths = np.full((6, 3), 0.2)
    lengths[4, 2] = np.nan
    with pytest.raises(DegenerateMuscleError) as error:
        check_lines(lengths)
    assert (error.value.muscle, error.value.frame) == (2, 4)
    lengths[4, 2] = 0.2
    chords = lengths.copy()
    chords[1, 0] = 0.0
    with pytest.raises(DegenerateMuscleError, match="distance") as error:
        check_lines(lengths, chords)
    assert (error.value.muscle, error.value.frame) == (0, 1)


def _reference_orientations(pose, weights):
    """The definition, spelled out with quaternion products: q = S · T(θ) · q_rest."""
    from vrz_cli.core.muscle_deform import rest_orientations

    rest_axes = pose["rest_insertions"] - pose["rest_origins"]
    rest_axes /= np.linalg.norm(rest_axes, axis=-1, keepdims=True)
    axes = pose["insertions"] - pose["origins"]
    axes /= np.linalg.norm(axes, axis=-1, keepdims=True)
    axes0 = np.broadcast_to(rest_axes, axes.shape)
    swing = quat.between_vectors(axes0, axes)
    twists = []
    for key in ("origin", "insertion"):
        delta = quat.multiply(pose[f"{key}_rotations"], quat.conjugate(pose[f"rest_{key}_rotations"])[None])
        residual = quat.multiply(quat.conjugate(swing), delta)
        twists.append(np.unwrap(2.0 * np.arctan2(np.sum(residual[..., :3] * axes0, axis=-1), residual[..., 3]), axis=0))
    difference = twists[1] - twists[0]
    difference -= 2.0 * np.pi * np.round(difference[:1] / (2.0 * np.pi))
    angle = twists[0] + weights * difference
    return quat.multiply(quat.multiply(swing, quat.from_axis_angle(axes0, angle)), rest_orientations(rest_axes)[None])


@pytest.mark.parametrize("block", [3, 50_000])
def test_fast_orientations_equal_the_definition(monkeypatch, block):
    import vrz_cli.core.muscle_deform as deform

    monkeypatch.setattr(deform, "BLOCK_ELEMENTS", block)
    rng = np.random.default_rng(11)
    frames, muscles = 60, 5
    pose = _pose(rng, frames, muscles)
    # Smooth motion, so the twists are continuous and turn past ±π.
    angles = np.linspace(0.0, 3.0 * np.pi, frames)[:, None] * np.linspace(0.2, 1.0, muscles)[None]
    pose["insertion_rotations"] = quat.from_axis_angle(np.array([0.0, 1.0, 0.0]), angles)
    pose["origin_rotations"] = quat.from_axis_angle(np.array([1.0, 0.0, 0.0]), 0.3 * angles)
    pose["origins"] = quat.rotate(pose["origin_rotations"], np.broadcast_to(pose["rest_origins"], (frames, muscles, 3)))
    pose["insertions"] = quat.rotate(pose["insertion_rotations"], np.broadcast_to(pose["rest_insertions"], (frames, muscles, 3)))
    weights = np.linspace(0.0, 1.0, muscles)
    fast = muscle_orientations(pose["origins"], pose["insertions"], pose["rest_origins"], pose["rest_insertions"],
                               pose["origin_rotations"], pose["insertion_rotations"], pose["rest_origin_rotations"],
                               pose["rest_insertion_rotations"], weights)
    np.testing.assert_allclose(quat.to_matrix(fast), quat.to_matrix(_reference_orientations(pose, weights)), atol=1e-10)


def test_per_joint_rotations_give_the_same_transforms():
    rng = np.random.default_rng(5)
    frames, muscles, joints = 30, 7, 4
    pose = _pose(rng, frames, muscles)
    joint_rotations = _random_rotations(rng, (frames, joints))
    rest_joint_rotations = _random_rotations(rng, (joints,))
    first, last = rng.integers(0, joints, muscles), rng.integers(0, joints, muscles)
    common = dict(origins=pose["origins"], insertions=pose["insertions"], lengths=pose["lengths"],
                  rest_lengths=pose["rest_lengths"], rest_origins=pose["rest_origins"], rest_insertions=pose["rest_insertions"],
                  twist_weights=np.linspace(0, 1, muscles))
    per_muscle = deformation_transforms(**common, origin_rotations=joint_rotations[:, first],
                                        insertion_rotations=joint_rotations[:, last],
                                        rest_origin_rotations=rest_joint_rotations[first],
                                        rest_insertion_rotations=rest_joint_rotations[last])
    per_joint = deformation_transforms(**common, origin_rotations=joint_rotations, insertion_rotations=joint_rotations,
                                       rest_origin_rotations=rest_joint_rotations, rest_insertion_rotations=rest_joint_rotations,
                                       origin_joints=first, insertion_joints=last)
    np.testing.assert_allclose(per_joint.orientations, per_muscle.orientations, atol=1e-12)
    np.testing.assert_allclose(per_joint.matrices(), per_muscle.matrices(), atol=1e-12)


@pytest.mark.parametrize("shape", MESH_SHAPES)
def test_moment_volumes_equal_the_triangle_sum_of_moved_points(shape):
    from vrz_cli.core.muscle_deform import deformed_points

    rng = np.random.default_rng(2)
    pose = _pose(rng, 25, 3)
    mesh = muscle_mesh(shape, 0.3, 0.03, width_height_ratio=1.4)
    transforms = deformation_transforms(**pose, twist_weights=np.full(3, 0.5))
    # Far from the origin too: the translation terms cancel only for a closed mesh.
    transforms = type(transforms)(transforms.translations + 5.0, transforms.orientations, transforms.scales, transforms.stretch)
    for muscle in range(3):
        moved = deformed_points(mesh.points, transforms.translations[:, muscle], transforms.orientations[:, muscle],
                                transforms.scales[:, muscle])
        fast = deformed_volumes(mesh.points, mesh.triangles, transforms, muscle)
        np.testing.assert_allclose(fast, mesh_volume(moved, mesh.triangles), rtol=1e-9)
        # Term by term the same sum, about the muscle frame's origin.
        centred = moved - transforms.translations[:, muscle, None, :]
        np.testing.assert_allclose(fast, mesh_volume(centred, mesh.triangles), rtol=1e-12)
    # An arbitrary affine map (shear included) scales the volume by its determinant.
    from vrz_cli.core.muscle_deform import affine_volumes, volume_moments

    affine = rng.normal(size=(3, 4))
    np.testing.assert_allclose(affine_volumes(volume_moments(mesh.points, mesh.triangles), affine),
                               np.linalg.det(affine[:, :3]) * mesh_volume(mesh.points, mesh.triangles), rtol=1e-8)
