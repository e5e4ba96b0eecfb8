"""Twist about the bones in retargeting: limb joints keep the source's twist, bone directions stay, hands reach."""

from __future__ import annotations

import numpy as np
import pytest

from vrz_cli.core import quat
from vrz_cli.core.retarget_twist import bone_axes, transfer_twists, twist_angles, with_twist
from vrz_cli.core.retargeting import correspond, matched_rest_pose, reach_like_source, transfer
from vrz_cli.core.skeleton import Skeleton, forward_kinematics


def _skeleton(joints) -> tuple[Skeleton, tuple[str, ...]]:
    names = tuple(name for name, _, _ in joints)
    parents = np.array([names.index(parent) if parent else -1 for _, parent, _ in joints])
    offsets = np.array([offset for _, _, offset in joints], dtype=np.float64)
    return Skeleton(names, parents, offsets, np.tile(quat.IDENTITY, (len(joints), 1))), names


# Figures face +Z, left is +X. The source holds its left arm out (CMU's T-pose), the target's hangs down.
SOURCE, SOURCE_NAMES = _skeleton([
    ("humanoid_root", None, (0.0, 1.0, 0.0)), ("l_hip", "humanoid_root", (0.1, -0.05, 0.0)),
    ("r_hip", "humanoid_root", (-0.1, -0.05, 0.0)), ("vl1", "humanoid_root", (0.0, 0.3, 0.0)),
    ("l_shoulder", "vl1", (0.2, 0.2, 0.0)), ("l_elbow", "l_shoulder", (0.3, 0.0, 0.0)),
    ("l_radiocarpal", "l_elbow", (0.2, 0.0, 0.0)), ("l_metacarpophalangeal_3", "l_radiocarpal", (0.08, 0.0, 0.0)),
])
TARGET, TARGET_NAMES = _skeleton([
    ("humanoid_root", None, (0.0, 0.9, 0.0)), ("l_hip", "humanoid_root", (0.1, -0.05, 0.0)),
    ("r_hip", "humanoid_root", (-0.1, -0.05, 0.0)), ("vl1", "humanoid_root", (0.0, 0.3, 0.0)),
    ("l_shoulder", "vl1", (0.18, 0.2, 0.0)), ("l_elbow", "l_shoulder", (0.0, -0.25, 0.0)),
    ("l_radiocarpal", "l_elbow", (0.0, -0.25, 0.0)), ("l_metacarpophalangeal_3", "l_radiocarpal", (0.0, -0.07, 0.0)),
])
FRAMES = 40


def _pairs():
    return correspond(SOURCE_NAMES, SOURCE_NAMES, TARGET_NAMES, TARGET_NAMES)


def _arm_swing() -> np.ndarray:
    """Source local rotations (F, J, 4): the shoulder swings the arm forward and up by up to 80° about an axis
    across the bone (no twist), the elbow bends up to 90° about its hinge."""
    rotations = np.tile(quat.IDENTITY, (FRAMES, SOURCE.joint_count, 1))
    angle = np.radians(80.0) * np.sin(np.linspace(0.0, np.pi, FRAMES))
    axis = np.broadcast_to(np.array([0.0, 1.0, 1.0]) / np.sqrt(2.0), (FRAMES, 3))
    rotations[:, SOURCE_NAMES.index("l_shoulder")] = quat.from_axis_angle(axis, -angle)
    bend = np.radians(90.0) * np.sin(np.linspace(0.0, np.pi, FRAMES))
    rotations[:, SOURCE_NAMES.index("l_elbow")] = quat.from_axis_angle(np.broadcast_to([0.0, 1.0, 0.0], (FRAMES, 3)), -bend)
    return rotations


def _transfer(rotations):
    translations = np.broadcast_to(SOURCE.rest_translations, (FRAMES, SOURCE.joint_count, 3)).copy()
    root = 0
    return transfer(SOURCE, translations, rotations, TARGET, _pairs(), source_root=root, target_root=root, leg_ratio=0.9,
                    source_ground=0.0, target_ground=0.0, target_hanim=TARGET_NAMES)


def test_with_twist_replaces_the_twist_and_keeps_the_swing():
    generator = np.random.default_rng(7)
    rotations = quat.normalize(generator.normal(size=(50, 4)))
    axes = generator.normal(size=(50, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    angles = generator.uniform(-3.0, 3.0, size=50)
    result = with_twist(rotations, axes, angles)
    assert np.allclose(twist_angles(result, axes), angles, atol=1e-9)
    assert np.allclose(quat.rotate(result, axes), quat.rotate(rotations, axes), atol=1e-9), "the bone points where it did"


def test_a_rest_pose_difference_adds_twist_that_the_transfer_removes():
    """Arms down against a T-pose: the world rotation change alone twists the target's shoulder; the retarget does not."""
    pairs = _pairs().pairs
    source_rotations = _arm_swing()
    shoulder = TARGET_NAMES.index("l_shoulder")
    axes = bone_axes(SOURCE, TARGET, pairs, TARGET_NAMES)
    # The world change from the matched rest pose, without the twist transfer (the cause).
    source_translations = np.broadcast_to(SOURCE.rest_translations, (FRAMES, SOURCE.joint_count, 3))
    source_world, _ = forward_kinematics(SOURCE.parents, source_rotations, source_translations)
    source_rest_world, _ = forward_kinematics(SOURCE.parents, SOURCE.rest_rotations[None], SOURCE.rest_translations[None])
    matched = matched_rest_pose(SOURCE, TARGET, pairs, TARGET_NAMES)
    world = quat.multiply(quat.multiply(source_world, quat.conjugate(source_rest_world)), matched[None])
    parent = TARGET.parents[shoulder]
    naive = quat.multiply(quat.conjugate(world[:, parent]), world[:, shoulder])
    naive_twist = np.degrees(np.abs(twist_angles(naive, axes[shoulder][0])))
    assert naive_twist.max() > 15.0, "the cause: the swing composed from a different rest twists the bone"
    _, local = _transfer(source_rotations)
    for name in ("l_shoulder", "l_elbow", "l_radiocarpal"):
        joint = TARGET_NAMES.index(name)
        target_twist = twist_angles(quat.multiply(quat.conjugate(TARGET.rest_rotations[joint])[None], local[:, joint]), axes[joint][0])
        source_joint = SOURCE_NAMES.index(name)
        source_twist = twist_angles(source_rotations[:, source_joint], axes[joint][1])
        assert np.degrees(np.abs(quat.wrap_angle(target_twist - source_twist))).max() < 1e-6, name


def test_transfer_twists_keeps_every_joint_position():
    generator = np.random.default_rng(3)
    pairs = _pairs().pairs

    def jittered(count):
        return quat.normalize(np.tile(quat.IDENTITY, (FRAMES, count, 1)) + 0.4 * generator.normal(size=(FRAMES, count, 4)))

    target_local, source_local = jittered(TARGET.joint_count), jittered(SOURCE.joint_count)
    translations = np.broadcast_to(TARGET.rest_translations, (FRAMES, TARGET.joint_count, 3))
    limbs = [TARGET_NAMES.index(name) for name in ("l_shoulder", "l_elbow", "l_radiocarpal")]
    axes = bone_axes(SOURCE, TARGET, pairs, TARGET_NAMES)
    result = transfer_twists(TARGET, target_local, SOURCE, source_local, pairs, limbs, axes)
    _, before = forward_kinematics(TARGET.parents, target_local, translations)
    _, after = forward_kinematics(TARGET.parents, result, translations)
    assert np.allclose(before, after, atol=1e-9)
    untouched = [TARGET_NAMES.index(name) for name in ("humanoid_root", "l_hip", "vl1")]
    assert np.allclose(np.abs(np.sum(result[:, untouched] * target_local[:, untouched], axis=-1)), 1.0)
    for joint in limbs:
        got = twist_angles(result[:, joint], axes[joint][0])
        want = twist_angles(source_local[:, pairs[joint]], axes[joint][1])
        assert np.allclose(np.abs(quat.wrap_angle(got - want)), 0.0, atol=1e-9)


def test_wrists_reach_as_far_as_the_sources_in_arm_lengths():
    """CMU-like proportions (upper arm 60 %) onto an arm of two equal bones: a bent elbow leaves the hand short."""
    source_rotations = _arm_swing()
    translations = np.broadcast_to(SOURCE.rest_translations, (FRAMES, SOURCE.joint_count, 3))
    _, source_positions = forward_kinematics(SOURCE.parents, source_rotations, translations)
    names = ("l_shoulder", "l_elbow", "l_radiocarpal")
    source_chain, target_chain = [SOURCE_NAMES.index(n) for n in names], [TARGET_NAMES.index(n) for n in names]
    target_length, source_length = 0.5, 0.5

    def error(local):
        _, positions = forward_kinematics(TARGET.parents, local, np.broadcast_to(TARGET.rest_translations,
                                                                                 (FRAMES, TARGET.joint_count, 3)))
        target_offset = (positions[:, target_chain[2]] - positions[:, target_chain[0]]) / target_length
        source_offset = (source_positions[:, source_chain[2]] - source_positions[:, source_chain[0]]) / source_length
        return np.linalg.norm(target_offset - source_offset, axis=-1)

    # The cause: with the source's bone directions the target's hand, its forearm 50 % of the arm
    # against the source's 40 %, misses the source's place by up to 0.14 arm lengths.
    upper = source_positions[:, source_chain[1]] - source_positions[:, source_chain[0]]
    lower = source_positions[:, source_chain[2]] - source_positions[:, source_chain[1]]
    copied = 0.25 * upper / np.linalg.norm(upper, axis=1, keepdims=True) + 0.25 * lower / np.linalg.norm(lower, axis=1, keepdims=True)
    assert np.linalg.norm(copied / target_length - (upper + lower) / source_length, axis=1).max() > 0.13
    _, local = _transfer(source_rotations)
    assert error(local).max() == pytest.approx(0.05, abs=2e-3), "moved to the tolerance, no further"
    target_translations = np.broadcast_to(TARGET.rest_translations, (FRAMES, TARGET.joint_count, 3)).copy()
    again = reach_like_source(SOURCE, source_positions, TARGET, local, target_translations, _pairs().pairs, TARGET_NAMES)
    assert np.allclose(np.abs(np.sum(again * local, axis=-1)), 1.0), "within the tolerance nothing moves"
