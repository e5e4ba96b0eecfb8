"""Pose-plausibility checks: each one fires on the fault it is for and stays quiet on a faithful copy."""

from __future__ import annotations

import numpy as np
import pytest

from vrz_cli.core import quat
from vrz_cli.core.plausibility import (
    FloorHeights,
    Track,
    check_clip,
    contact_runs,
    floor_heights,
    join_floor_heights,
    plausibility_lines,
    twist_angles,
)
from vrz_cli.core.skeleton import Skeleton, forward_kinematics

JOINTS = [  # name, parent, offset (metres); H-Anim names, figure faces +Z, left is +X
    ("humanoid_root", -1, (0.0, 1.0, 0.0)),
    ("l_hip", 0, (0.1, -0.05, 0.0)), ("l_knee", 1, (0.0, -0.45, 0.0)), ("l_talocrural", 2, (0.0, -0.45, 0.0)),
    ("r_hip", 0, (-0.1, -0.05, 0.0)), ("r_knee", 4, (0.0, -0.45, 0.0)), ("r_talocrural", 5, (0.0, -0.45, 0.0)),
    ("vl1", 0, (0.0, 0.3, 0.0)), ("skullbase", 7, (0.0, 0.3, 0.0)),
    ("l_shoulder", 7, (0.2, 0.2, 0.0)), ("l_elbow", 9, (0.3, 0.0, 0.0)), ("l_radiocarpal", 10, (0.25, 0.0, 0.0)),
    ("r_shoulder", 7, (-0.2, 0.2, 0.0)), ("r_elbow", 12, (-0.3, 0.0, 0.0)), ("r_radiocarpal", 13, (-0.25, 0.0, 0.0)),
]
NAMES = tuple(name for name, _, _ in JOINTS)
SKELETON = Skeleton(NAMES, np.array([parent for _, parent, _ in JOINTS]), np.array([offset for _, _, offset in JOINTS]),
                    np.tile(quat.IDENTITY, (len(JOINTS), 1)))
PAIRS = {index: index for index in range(len(JOINTS))}
FRAMES = 60


def _walkish() -> tuple[np.ndarray, np.ndarray]:
    """(F, J, 3) translations and (F, J, 4) rotations: legs and arms swinging ±20° about X, the root moving forward."""
    phase = np.sin(np.linspace(0.0, 2.0 * np.pi, FRAMES))
    rotations = np.tile(quat.IDENTITY, (FRAMES, len(JOINTS), 1))
    x_axis = np.broadcast_to([1.0, 0.0, 0.0], (FRAMES, 3))
    for name, sign in (("l_hip", 1), ("r_hip", -1), ("l_shoulder", -1), ("r_shoulder", 1)):
        rotations[:, NAMES.index(name)] = quat.from_axis_angle(x_axis, np.radians(20.0) * sign * phase)
    translations = np.broadcast_to(SKELETON.rest_translations, (FRAMES, len(JOINTS), 3)).copy()
    translations[:, 0, 2] = np.linspace(0.0, 1.0, FRAMES)
    return translations, rotations


def _track(translations, rotations) -> Track:
    world_rotations, world_positions = forward_kinematics(SKELETON.parents, rotations, translations)
    return Track(SKELETON, NAMES, rotations, world_rotations, world_positions, 60.0)


def _check(target: Track, **keywords):
    source = _track(*_walkish())
    return check_clip(source, target, PAIRS, source_leg=0.9, target_leg=0.9, **keywords)


def test_twist_angles_split_off_the_twist_about_the_axis():
    axis = np.array([0.0, 1.0, 0.0])
    twist = quat.from_axis_angle(axis, np.radians(170.0))
    swing = quat.from_axis_angle(np.array([1.0, 0.0, 0.0]), np.radians(40.0))
    assert np.degrees(twist_angles(twist, axis)) == pytest.approx(170.0)
    assert np.degrees(twist_angles(swing, axis)) == pytest.approx(0.0, abs=1e-9)
    assert np.degrees(twist_angles(quat.multiply(swing, twist), axis)) == pytest.approx(170.0)
    assert np.degrees(twist_angles(-twist, axis)) == pytest.approx(170.0), "q and −q are one rotation"


def test_a_faithful_copy_passes_every_check():
    report = _check(_track(*_walkish()))
    assert report.plausible, report.warnings
    measured = report.measurements
    assert max(entry["excess_max_deg"] for entry in measured["twist"].values()) == pytest.approx(0.0, abs=1e-6)
    assert measured["orientation"]["pelvis"]["max_deg"] == pytest.approx(0.0, abs=1e-6)
    assert max(entry["max_limb_lengths"] for entry in measured["effectors"].values()) == pytest.approx(0.0, abs=1e-9)
    assert measured["speed"]["target_max_legs_per_s"] == pytest.approx(measured["speed"]["source_max_legs_per_s"])
    assert any(line.startswith("local twist") for line in plausibility_lines(measured))


def test_a_wrung_spine_is_a_twist_warning():
    translations, rotations = _walkish()
    spine = NAMES.index("vl1")
    rotations[:, spine] = quat.from_axis_angle(np.broadcast_to([0.0, 1.0, 0.0], (FRAMES, 3)), np.full(FRAMES, np.radians(170.0)))
    report = _check(_track(translations, rotations))
    assert report.measurements["twist"]["vl1"]["target_max_deg"] == pytest.approx(170.0)
    assert any(warning.startswith("vl1: local twist 170.0°") for warning in report.warnings), report.warnings
    assert any("beyond the anatomical 30°" in warning for warning in report.warnings)


def test_a_flipped_pelvis_is_an_orientation_warning():
    translations, rotations = _walkish()
    rotations[:, 0] = quat.from_axis_angle(np.broadcast_to([1.0, 0.0, 0.0], (FRAMES, 3)), np.full(FRAMES, np.radians(180.0)))
    report = _check(_track(translations, rotations))
    assert report.measurements["orientation"]["pelvis"]["max_deg"] == pytest.approx(180.0)
    assert any(warning.startswith("pelvis orientation 180.0°") for warning in report.warnings)


def test_hands_in_front_of_the_belly_are_an_effector_warning():
    translations, rotations = _walkish()
    # Elbows bent 90° forward where the source swings straight arms.
    rotations[:, NAMES.index("l_elbow")] = quat.from_axis_angle(np.broadcast_to([0.0, 1.0, 0.0], (FRAMES, 3)), np.full(FRAMES, np.radians(-90.0)))
    report = _check(_track(translations, rotations))
    assert report.measurements["effectors"]["l_radiocarpal"]["max_limb_lengths"] > 0.3
    assert not report.measurements["effectors"]["r_radiocarpal"]["max_limb_lengths"] > 1e-9
    assert any(warning.startswith("l_radiocarpal") for warning in report.warnings)


def test_a_one_frame_jump_is_a_speed_warning():
    translations, rotations = _walkish()
    translations[30, 0, 1] += 0.5
    report = _check(_track(translations, rotations))
    assert report.measurements["speed"]["frame"] in (29, 30, 31)
    assert any("leg lengths/s" in warning for warning in report.warnings)


def test_floor_contacts_must_touch_and_nothing_may_sink():
    contacts = {"left": np.zeros(FRAMES, dtype=bool), "right": np.zeros(FRAMES, dtype=bool)}
    contacts["left"][10:20] = True
    contacts["right"][30:40] = True
    lowest = np.full(FRAMES, 0.0)
    feet = {"left": np.full(FRAMES, 0.005), "right": np.full(FRAMES, 0.005)}
    good = _check(_track(*_walkish()), heights=FloorHeights(lowest, feet), contacts=contacts)
    assert good.plausible, good.warnings
    floating = {"left": np.full(FRAMES, 0.07), "right": feet["right"]}
    report = _check(_track(*_walkish()), heights=FloorHeights(lowest, floating), contacts=contacts)
    assert report.measurements["floor"]["left"]["contact_lowest_min_m"] == pytest.approx(0.07)
    assert any(warning.startswith("left foot's lowest point +7.0 cm") for warning in report.warnings), report.warnings
    sinking = lowest.copy()
    sinking[45] = -0.05
    report = _check(_track(*_walkish()), heights=FloorHeights(sinking, feet), contacts=contacts)
    assert any(warning.startswith("mesh 5.0 cm below the floor at frame 45") for warning in report.warnings)
    # The floor is where the rest pose stands: 1 cm up, a contact at 1.5 cm is on it.
    raised = {"left": np.full(FRAMES, 0.015), "right": np.full(FRAMES, 0.015)}
    assert _check(_track(*_walkish()), heights=FloorHeights(lowest + 0.01, raised), contacts=contacts, floor=0.01).plausible


def test_floor_heights_from_skinned_points_in_slices():
    rng = np.random.default_rng(7)
    points = rng.normal(size=(6, 50, 3))
    feet = {"left": np.arange(10), "right": np.arange(40, 50)}
    whole = floor_heights(points, feet)
    assert np.allclose(whole.lowest, points[..., 1].min(axis=1))
    assert np.allclose(whole.feet["right"], points[:, 40:, 1].min(axis=1))
    joined = join_floor_heights([floor_heights(points[:2], feet), floor_heights(points[2:], feet)])
    assert np.allclose(joined.lowest, whole.lowest) and np.allclose(joined.feet["left"], whole.feet["left"])
    assert contact_runs(np.array([0, 1, 1, 0, 1], dtype=bool)) == [(1, 3), (4, 5)]
