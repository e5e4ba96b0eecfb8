"""Soles in retargeting: the lowest skinned point of a planted foot on the floor, never below it."""

from __future__ import annotations

import numpy as np
import pytest

from vrz_cli.core import quat
from vrz_cli.core.mesh import SkinnedMesh
from vrz_cli.core.retarget_feet import (
    cleanup_footskate,
    foot_soles,
    lowest_heights,
    sole_contacts,
    sole_from_mesh,
    sole_points,
)
from vrz_cli.core.skeleton import Skeleton, forward_kinematics, trs_matrices
from vrz_cli.core.skinning import skin_points, skinning_matrices

JOINTS = [  # name, parent, offset (metres): legs 0.8 m, ankles 5 cm up, figure faces +Z
    ("humanoid_root", -1, (0.0, 0.9, 0.0)),
    ("l_hip", 0, (0.1, -0.05, 0.0)), ("l_knee", 1, (0.0, -0.4, 0.0)), ("l_talocrural", 2, (0.0, -0.4, 0.0)),
    ("l_metatarsophalangeal", 3, (0.0, -0.03, 0.12)),
    ("r_hip", 0, (-0.1, -0.05, 0.0)), ("r_knee", 5, (0.0, -0.4, 0.0)), ("r_talocrural", 6, (0.0, -0.4, 0.0)),
    ("r_metatarsophalangeal", 7, (0.0, -0.03, 0.12)),
]
NAMES = tuple(name for name, _, _ in JOINTS)
SKELETON = Skeleton(NAMES, np.array([parent for _, parent, _ in JOINTS]), np.array([offset for _, _, offset in JOINTS]),
                    np.tile(quat.IDENTITY, (len(JOINTS), 1)))
FEET = {"left": (1, 2, 3), "right": (5, 6, 7)}
LEG = 0.8
FPS = 60.0
FRAMES = 60


def _bind() -> np.ndarray:
    rotations, positions = forward_kinematics(SKELETON.parents, SKELETON.rest_rotations[None], SKELETON.rest_translations[None])
    return trs_matrices(positions[0], rotations[0])


def _foot_mesh() -> SkinnedMesh:
    """Both feet as boxes from the floor to 8 cm up, heel 5 cm behind the ankle, toes 17 cm ahead; the back part
    follows the ankle, the front the ball of the foot; plus a shin box above (the ankle's parent, the knee)."""
    points, indices, weights = [], [], []
    positions = SKELETON.rest_world_positions()
    for ankle, toe, knee in ((3, 4, 2), (7, 8, 6)):
        x = positions[ankle, 0]
        for px in np.linspace(x - 0.04, x + 0.04, 5):
            for py in np.linspace(0.0, 0.08, 5):
                for pz in np.linspace(-0.05, 0.17, 12):
                    points.append((px, py, pz))
                    indices.append((toe if pz > 0.1 else ankle, knee))
                    weights.append((1.0, 0.0) if py < 0.06 else (0.6, 0.4))
        for py in np.linspace(0.1, 0.4, 4):
            points.append((x, py, 0.0))
            indices.append((knee, ankle))
            weights.append((1.0, 0.0))
    return SkinnedMesh(name="feet", points=np.array(points), normals=None, triangles=np.zeros((0, 3), dtype=np.int64),
                       joint_indices=np.array(indices), joint_weights=np.array(weights))


def _clip(lift: float = 0.0, pitch_degrees: float = 15.0):
    """The left foot planted and rocking heel to toe (±``pitch_degrees``), the right held 15 cm up (a hop's free leg);
    the whole figure ``lift`` metres up."""
    rotations = np.tile(quat.IDENTITY, (FRAMES, SKELETON.joint_count, 1))
    pitch = np.radians(pitch_degrees) * np.sin(np.linspace(0.0, 2.0 * np.pi, FRAMES))
    rotations[:, 3] = quat.from_axis_angle(np.broadcast_to([1.0, 0.0, 0.0], (FRAMES, 3)), pitch)
    bend = np.radians(40.0)
    rotations[:, 5] = quat.from_axis_angle(np.broadcast_to([1.0, 0.0, 0.0], (FRAMES, 3)), np.full(FRAMES, -bend))
    rotations[:, 6] = quat.from_axis_angle(np.broadcast_to([1.0, 0.0, 0.0], (FRAMES, 3)), np.full(FRAMES, 2 * bend))
    translations = np.broadcast_to(SKELETON.rest_translations, (FRAMES, SKELETON.joint_count, 3)).copy()
    translations[:, 0, 1] += lift
    return translations, rotations


def _soles():
    return foot_soles(SKELETON, FEET, [_foot_mesh()], _bind(), LEG)


def test_sole_points_are_the_skinned_mesh_points():
    soles, floor = _soles()
    assert floor == pytest.approx(0.0)
    mesh = _foot_mesh()
    translations, rotations = _clip()
    world_rotations, world_positions = forward_kinematics(SKELETON.parents, rotations, translations)
    skinned = skin_points(mesh.points, mesh.joint_indices, mesh.joint_weights,
                          skinning_matrices(trs_matrices(world_positions, world_rotations), np.linalg.inv(_bind())))
    left = soles["left"]
    assert 0 < left.count and left.rest_lowest == pytest.approx(0.0)
    # Every sole point is one of the mesh's points, posed as the skinning poses it; the lowest match.
    posed = sole_points(left, world_rotations, world_positions)
    distances = np.linalg.norm(posed[:, :, None] - skinned[:, None], axis=-1).min(axis=2)
    assert distances.max() < 1e-9
    foot = np.flatnonzero(np.isin(mesh.joint_indices[:, 0], [3, 4]) & (mesh.joint_weights[:, 0] >= 0.5))
    assert np.allclose(lowest_heights(left, world_rotations, world_positions), skinned[:, foot, 1].min(axis=1), atol=1e-9)


def test_without_a_mesh_the_sole_is_below_the_foot_joints():
    soles, floor = foot_soles(SKELETON, FEET, [], None, LEG)
    assert floor == pytest.approx(0.02), "the lowest foot joint at rest, the ball of the foot"
    world_rotations, world_positions = forward_kinematics(SKELETON.parents, SKELETON.rest_rotations[None], SKELETON.rest_translations[None])
    assert np.allclose(sole_points(soles["left"], world_rotations, world_positions)[0, :, 1], 0.02)


def test_the_planted_sole_touches_the_floor_and_nothing_goes_below():
    soles, floor = _soles()
    translations, rotations = _clip()
    pose = forward_kinematics(SKELETON.parents, rotations, translations)
    before = lowest_heights(soles["left"], *pose) - floor
    assert before.min() < -0.01, "heel and toes rock into the floor while the ankle stays put"
    new_translations, new_rotations, contacts = cleanup_footskate(SKELETON, translations, rotations, FEET, FPS, LEG, 0.05,
                                                                  soles=soles, floor=floor, root=0)
    after_pose = forward_kinematics(SKELETON.parents, new_rotations, new_translations)
    after = lowest_heights(soles["left"], *after_pose) - floor
    assert contacts["left"].mean() > 0.9
    assert np.abs(after[contacts["left"]]).max() < 2e-3
    assert after.min() > -1e-3
    assert not contacts["right"].any(), "a foot held 15 cm up has no contact, whatever its own lowest height"
    drop = translations[:, 0, 1] - new_translations[:, 0, 1]
    assert 0.0 <= drop.min() and drop.max() <= 0.005, "only the few mm that keep the straight stance knee from locking"
    assert np.allclose(new_translations[:, :, [0, 2]], translations[:, :, [0, 2]])
    assert np.allclose(lowest_heights(soles["right"], *after_pose), lowest_heights(soles["right"], *pose) - drop), \
        "the free foot is carried down with the pelvis, not placed"
    # The foot keeps its world rotation.
    assert np.allclose(np.abs(np.sum(after_pose[0][:, 3] * pose[0][:, 3], axis=-1)), 1.0)


def test_the_pelvis_comes_down_where_a_straight_planted_leg_cannot_reach():
    soles, floor = _soles()
    translations, rotations = _clip(lift=0.03, pitch_degrees=0.0)
    new_translations, new_rotations, contacts = cleanup_footskate(SKELETON, translations, rotations, FEET, FPS, LEG, 0.05,
                                                                  soles=soles, floor=floor, root=0)
    assert contacts["left"].all()
    drop = translations[:, 0, 1] - new_translations[:, 0, 1]
    assert drop.min() >= 0.03 and drop.max() < 0.05
    after = lowest_heights(soles["left"], *forward_kinematics(SKELETON.parents, new_rotations, new_translations)) - floor
    assert np.abs(after).max() < 2e-3


def test_sole_contacts_need_the_floor_and_a_slow_ankle():
    ankle = np.zeros((FRAMES, 3))
    ankle[:, 2] = np.linspace(0.0, 0.1, FRAMES)
    low = np.full(FRAMES, 0.01)
    assert sole_contacts(ankle, low, FPS, LEG).all()
    assert not sole_contacts(ankle, low + 0.05, FPS, LEG).any(), "6 cm is above 0.065 leg lengths"
    fast = ankle * 20.0
    assert not sole_contacts(fast, low, FPS, LEG).any(), "2 m/s is faster than 0.6 leg lengths per second"


def test_sole_from_mesh_without_foot_vertices_is_none():
    mesh = _foot_mesh()
    shin_only = (mesh.points, np.full_like(mesh.joint_indices, 2), mesh.joint_weights)
    assert sole_from_mesh([shin_only], np.linalg.inv(_bind()), _bind(), np.array([3, 4]), height=0.1) is None
