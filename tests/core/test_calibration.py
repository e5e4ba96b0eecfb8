"""The leading calibration segment (CMU's T-pose): one detection for import-bvh, retarget, build-graph and the demo."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import BVH_DIR, REPO
from vrz_cli.core import motion, quat
from vrz_cli.core.calibration import (FAR_FACTOR, LEAVE_FACTOR, REST_FRACTION, SEGMENT_SECONDS, calibration_frames,
                                      check_leading_frame, drop_calibration_frame, frames_phrase)
from vrz_cli.core.skeleton import forward_kinematics
from vrz_cli.io import bvh as bvh_codec

CMU_WITH_TPOSE = ["01_01.bvh", "35_17.bvh", "35_01_first210.bvh", *(f"cmu16/16_{n}.bvh" for n in (23, 27, 34, 41, 43, 50, 57))]
# Frames found per file (the table in core/calibration.py's docstring); every other shared or bundled file: 0.
SEGMENTS = {"01_01.bvh": 1, "35_17.bvh": 1, "35_01_first210.bvh": 1, "cmu16/16_23.bvh": 4, "cmu16/16_27.bvh": 1,
            "cmu16/16_34.bvh": 1, "cmu16/16_41.bvh": 1, "cmu16/16_43.bvh": 1, "cmu16/16_50.bvh": 1, "cmu16/16_57.bvh": 1,
            "samples/walk_16_23.bvh": 4, "samples/walk_16_27.bvh": 1, "samples/walk_35_01.bvh": 1}
ALL_FILES = ([path for path in sorted(BVH_DIR.rglob("*.bvh"))]
             + sorted((REPO / "samples" / "bvh").glob("*.bvh")))
WITHOUT = ["131_01.bvh", "131_02.bvh", "131_03.bvh", "sinusoidal.bvh", "usdBVHAnim_test_bvh.bvh"]
BANDAI = sorted((BVH_DIR / "bandai1").glob("*.bvh"))[::12]


def _rotations(name: str) -> np.ndarray:
    parsed = bvh_codec.read_bvh(BVH_DIR / name)
    return bvh_codec.local_transforms(parsed, scale=1.0)[1]


def _key(path) -> str:
    return f"samples/{path.name}" if path.parent.name == "bvh" and path.parent.parent == REPO / "samples" else str(path.relative_to(BVH_DIR))


def _walk(frames: int = 60, joints: int = 6, seed: int = 3) -> np.ndarray:
    """Smooth motion: every joint a few degrees a frame away from rest, about its own axis."""
    rng = np.random.default_rng(seed)
    axes = rng.normal(size=(joints, 3))
    angles = 0.4 + 0.3 * np.sin(np.arange(frames)[:, None] * 0.1 + rng.uniform(0, 6, joints))
    return quat.from_axis_angle(np.broadcast_to(axes / np.linalg.norm(axes, axis=1, keepdims=True), (frames, joints, 3)), angles)


@pytest.mark.parametrize("name", CMU_WITH_TPOSE)
def test_cmu_clips_start_with_a_calibration_frame(name):
    check = check_leading_frame(_rotations(name))
    assert check.found and check.frames == SEGMENTS[name]
    # The measured margins the thresholds sit between (core/calibration.py's docstring).
    assert check.rest_fraction >= 0.74 > REST_FRACTION
    assert check.jump_deg > 7.5 * check.usual_step_deg > FAR_FACTOR * check.usual_step_deg


@pytest.mark.parametrize("name", WITHOUT + [str(path.relative_to(BVH_DIR)) for path in BANDAI])
def test_clips_without_one_are_left_alone(name):
    check = check_leading_frame(_rotations(name))
    assert not check.found and check.frames == 0
    assert check.jump_deg <= 1.01 * check.usual_step_deg or check.rest_fraction < REST_FRACTION


def test_the_bundled_demo_walk_has_one():
    parsed = bvh_codec.read_bvh(REPO / "samples" / "bvh" / "walk_35_01.bvh")
    assert calibration_frames(bvh_codec.local_transforms(parsed, scale=1.0)[1]) == 1


def test_a_rest_frame_is_found_only_when_far_from_frame_1():
    rotations = _walk()
    assert calibration_frames(rotations) == 0
    tposed = rotations.copy()
    tposed[0] = quat.IDENTITY
    assert calibration_frames(tposed) == 1
    # At rest but close to frame 1 (a clip that starts from its rest pose smoothly): not a calibration frame.
    gentle = quat.slerp(np.broadcast_to(quat.IDENTITY, rotations.shape[1:]), rotations[1], np.full(rotations.shape[1], 0.97))
    smooth = rotations.copy()
    smooth[0] = gentle
    assert calibration_frames(smooth) == 0


def test_a_far_first_frame_that_is_not_at_rest_is_motion():
    rotations = _walk()
    jumped = rotations.copy()
    jumped[0] = quat.from_axis_angle(np.array([0.0, 0.0, 1.0]), np.full(rotations.shape[1], 1.2))
    check = check_leading_frame(jumped)
    assert check.jump_deg > FAR_FACTOR * check.usual_step_deg and check.rest_fraction == 0.0
    assert not check.found


def test_rest_is_the_skeletons_rest_rotation():
    rotations = _walk()
    rest = quat.from_axis_angle(np.array([1.0, 0.0, 0.0]), np.full(rotations.shape[1], np.pi / 2))
    posed = quat.multiply(rest[None], rotations)
    posed[0] = rest  # a Z-up import: the roots' rest is +90° about X
    assert calibration_frames(posed) == 0
    assert calibration_frames(posed, rest) == 1


def test_joints_that_never_move_do_not_count():
    rotations = _walk(joints=4)
    still = np.concatenate([rotations, np.broadcast_to(quat.IDENTITY, (rotations.shape[0], 20, 4))], axis=1)
    still[0, :4] = rotations[0]  # frame 0 is motion; the 20 fixed joints are "at rest" in every frame
    assert check_leading_frame(still).rest_fraction == 0.0


@pytest.mark.parametrize("rotations", [np.zeros((0, 3, 4)), np.tile(quat.IDENTITY, (3, 2, 1)), np.full((10, 2, 4), np.nan),
                                       np.tile(quat.IDENTITY, (10, 3, 1))])
def test_short_still_or_broken_clips_have_none(rotations):
    assert calibration_frames(rotations) == 0


def test_drop_leaves_the_rest_as_it_was():
    rotations = _rotations("cmu16/16_23.bvh")
    translations = np.arange(rotations.shape[0] * 3.0).reshape(-1, 1, 3).repeat(rotations.shape[1], axis=1)
    kept_t, kept_r, check = drop_calibration_frame(translations, rotations)
    assert check.found and np.array_equal(kept_r, rotations[4:]) and np.array_equal(kept_t, translations[4:])
    again = drop_calibration_frame(kept_t, kept_r)
    assert not again[2].found and np.array_equal(again[1], kept_r) and len(again[1]) == len(kept_r)


def test_motion_module_reexports_the_one_detection():
    assert motion.calibration_frames is calibration_frames


def test_hand_speed_at_the_start_drops_from_a_t_pose_jump_to_walking():
    """CMU 16_27 at 120 fps: the left hand leaves the T-pose at ~87 m/s (~22 m/s at 30 fps); without it, walking speed."""
    parsed = bvh_codec.read_bvh(BVH_DIR / "cmu16" / "16_27.bvh")
    translations, rotations = bvh_codec.local_transforms(parsed, scale=0.0564444)
    hand = parsed.joint_names.index("LeftHand")
    _, positions = forward_kinematics(parsed.parents, rotations, translations)
    before = np.linalg.norm(positions[1, hand] - positions[0, hand]) * parsed.frames_per_second
    kept_t, kept_r, _ = drop_calibration_frame(translations, rotations)
    _, kept = forward_kinematics(parsed.parents, kept_r, kept_t)
    after = np.linalg.norm(kept[1, hand] - kept[0, hand]) * parsed.frames_per_second
    assert before > 50.0 and after < 5.0


def test_every_shared_and_bundled_file_gets_its_table_entry():
    """All 193 files: CMU clips get their segment (16_23: frames 0–3), the others nothing."""
    assert len(ALL_FILES) == 193
    found = {}
    for path in ALL_FILES:
        parsed = bvh_codec.read_bvh(path)
        frames = calibration_frames(bvh_codec.local_transforms(parsed, scale=1.0)[1], None, parsed.frames_per_second)
        if frames:
            found[_key(path)] = frames
    assert found == SEGMENTS


def test_16_23_holds_the_right_arm_out_until_frame_3():
    parsed = bvh_codec.read_bvh(BVH_DIR / "cmu16" / "16_23.bvh")
    rotations = bvh_codec.local_transforms(parsed, scale=1.0)[1]
    check = check_leading_frame(rotations, None, parsed.frames_per_second)
    assert check.frames == 4 and frames_phrase(check.frames) == "frames 0–3"
    assert check.leave_deg > 80.0 and check.leave_deg > 15.0 * check.usual_joint_step_deg > LEAVE_FACTOR * check.usual_joint_step_deg
    assert "frames 0–3 are a calibration pose" in check.describe()
    arm = parsed.joint_names.index("RightArm")
    angle = np.degrees(2.0 * np.arccos(np.clip(np.abs(rotations[:6, arm, 3]), 0.0, 1.0)))
    assert np.all(angle[1:4] < 0.5) and angle[4] > 80.0  # at rest (T-pose) through frame 3, down at frame 4
    # Without a rate the bound assumes CMU's 120 fps; at 30 fps the same data would be cut at 0.1 s = 3 frames.
    assert calibration_frames(rotations) == 4 and calibration_frames(rotations, None, 30.0) == 1


def test_a_joint_easing_out_of_rest_does_not_extend_it():
    """16_27's left hand sits at rest to frame 3 and then moves 1.0°: motion, not a held calibration."""
    check = check_leading_frame(_rotations("cmu16/16_27.bvh"))
    assert check.frames == 1 and check.leave_deg == 0.0
    assert "frame 0 is a calibration pose" in check.describe() and "holds" not in check.describe()


def test_131_thumb_flips_do_not_count():
    """CMU 131's thumbs turn 179–180° in one frame; the clips have no calibration frame at all."""
    for name in ("131_01.bvh", "131_02.bvh", "131_03.bvh"):
        rotations = _rotations(name)
        steps = np.degrees(2.0 * np.arccos(np.clip(np.abs(np.sum(rotations[1:] * rotations[:-1], axis=-1)), 0.0, 1.0)))
        assert steps.max() > 179.0
        assert calibration_frames(rotations) == 0


def _segmented(held: int, frames: int = 90, joints: int = 6, seed: int = 5) -> np.ndarray:
    """A smooth walk with a calibration frame 0, and joint 0 held at rest through frame ``held - 1``.

    Joint 0's own motion is turned 69° further from rest, so it leaves the rest pose with one big step.
    """
    rotations = _walk(frames, joints, seed)
    rotations[:, 0] = quat.multiply(quat.from_axis_angle(np.array([0.0, 0.0, 1.0]), np.radians(69.0)), rotations[:, 0])
    rotations[0] = quat.IDENTITY
    rotations[1:held, 0] = quat.IDENTITY
    return rotations


@settings(max_examples=40, deadline=None)
@given(held=st.integers(1, 12), flips=st.lists(st.tuples(st.integers(0, 89), st.integers(0, 5)), max_size=40))
def test_a_segment_is_found_as_long_as_a_joint_holds_and_q_and_minus_q_are_one_rotation(held, flips):
    rotations = _segmented(held)
    # An Euler flip that is the same rotation arrives as -q: it must change nothing.
    flipped = rotations.copy()
    for frame, joint in flips:
        flipped[frame, joint] *= -1.0
    check = check_leading_frame(flipped)
    assert check.found and check.frames == held
    translations = np.zeros(rotations.shape[:2] + (3,))
    _, kept, _ = drop_calibration_frame(translations, flipped)
    assert np.array_equal(kept, flipped[held:]) and calibration_frames(kept) == 0


@settings(max_examples=25, deadline=None)
@given(held=st.integers(2, 12), rate=st.sampled_from([24.0, 30.0, 60.0, 120.0]))
def test_the_segment_never_runs_past_the_bound(held, rate):
    bound = int(SEGMENT_SECONDS * rate + 1e-9)
    frames = calibration_frames(_segmented(held), None, rate)
    assert frames == (held if held <= bound else 1)


def test_a_held_joint_that_eases_out_or_never_leaves_does_not_extend_it():
    rotations = _segmented(1)
    eased = rotations.copy()
    # Joint 0 at rest in frames 1–4, then back to its motion over eight frames: no jump.
    target = rotations[12, 0]
    eased[1:5, 0] = quat.IDENTITY
    eased[5:13, 0] = quat.slerp(np.broadcast_to(quat.IDENTITY, (8, 4)), np.broadcast_to(target, (8, 4)), np.arange(1, 9) / 8.0)
    assert calibration_frames(eased) == 1
    still = rotations.copy()
    still[1:, 0] = quat.IDENTITY  # joint 0 never moves again: it does not count as moving at all
    still[1:30, 1] = quat.IDENTITY  # joint 1 held for 0.24 s at 120 fps, past the bound
    assert calibration_frames(still) == 1


def test_rest_can_be_held_in_euler_channels_that_read_180_180_180(tmp_path):
    """A held joint whose channels read 180 180 180 (ZXY: the same rotation as 0 0 0) still holds its rest."""
    lines = ["HIERARCHY", "ROOT Hips", "{", "  OFFSET 0 0 0", "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"]
    names = ["Spine", "Neck", "LeftArm", "RightArm"]
    for name in names:
        lines += [f"  JOINT {name}", "  {", "    OFFSET 0 10 0", "    CHANNELS 3 Zrotation Xrotation Yrotation",
                  "    End Site", "    {", "      OFFSET 0 5 0", "    }", "  }"]
    lines += ["}", "MOTION", "Frames: 120", "Frame Time: 0.00833333"]
    rng = np.random.default_rng(2)
    phases = rng.uniform(0.0, 6.0, (len(names) + 1, 3))
    for frame in range(120):
        angles = 20.0 + 15.0 * np.sin(frame * 0.08 + phases)
        if frame == 0:
            angles[:] = 0.0
        elif frame < 4:
            angles[4] = (180.0, 180.0, 180.0) if frame == 2 else (0.0, 0.0, 0.0)  # RightArm held at rest
        lines.append(" ".join(["0", "90", "0"] + [f"{value:.4f}" for value in angles.ravel()]))
    path = tmp_path / "held.bvh"
    path.write_text("\n".join(lines) + "\n")
    parsed = bvh_codec.read_bvh(path)
    rotations = bvh_codec.local_transforms(parsed, scale=1.0)[1]
    check = check_leading_frame(rotations, None, parsed.frames_per_second)
    assert check.found and check.frames == 4
