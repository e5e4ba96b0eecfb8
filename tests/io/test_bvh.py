"""Tests for the BVH codec (vrz_cli.io.bvh) on real CMU/peer files and hand-written cases."""

from __future__ import annotations

import logging
import math
import os
import re
import time

import numpy as np
import pytest
from conftest import BVH_DIR
from hypothesis import given, settings
from hypothesis import strategies as st

from vrz_cli.io import bvh
from vrz_cli.io.bvh import (
    BvhEndSite,
    BvhFile,
    format_bvh,
    local_transforms,
    parse_bvh,
    read_bvh,
    sanitize_joint_names,
    snap_frame_rate,
    write_bvh,
)
from vrz_cli.errors import ParseError, UsageError
from vrz_cli.core.skeleton import Skeleton, forward_kinematics


CMU_MB = {"ZYX": 31}
CMU_MAX = {"ZYX": 19, "ZXY": 12}
# name: (frames, joints, channels, end sites, fps, rotation orders) as stated in SOURCES.md
EXPECTED = {
    "01_01.bvh": (2752, 31, 96, 7, 120.0, CMU_MB),
    "131_01.bvh": (994, 31, 96, 7, 120.0, CMU_MAX),
    "131_02.bvh": (1247, 31, 96, 7, 120.0, CMU_MAX),
    "131_03.bvh": (1102, 31, 96, 7, 120.0, CMU_MAX),
    "35_17.bvh": (168, 31, 96, 7, 120.0, CMU_MB),
    "35_01_first210.bvh": (210, 31, 96, 7, 120.0, CMU_MB),
    "bvhio_example.bvh": (2, 18, 57, 5, 30.0, {"ZXY": 18}),
    "sinusoidal.bvh": (120, 4, 15, 0, 60.0, {"XYZ": 4}),
    "usdBVHAnim_test_bvh.bvh": (20, 2, 9, 1, 24.0, {"XYZ": 2}),
    "cmu16/16_27.bvh": (244, 31, 96, 7, 120.0, CMU_MB),
    "cmu16/16_23.bvh": (300, 31, 96, 7, 120.0, CMU_MB),
    "cmu16/16_43.bvh": (211, 31, 96, 7, 120.0, CMU_MB),
    "cmu16/16_41.bvh": (161, 31, 96, 7, 120.0, CMU_MB),
    "cmu16/16_50.bvh": (131, 31, 96, 7, 120.0, CMU_MB),
    "cmu16/16_34.bvh": (348, 31, 96, 7, 120.0, CMU_MB),
    "cmu16/16_57.bvh": (269, 31, 96, 7, 120.0, CMU_MB),
}


def rotation_orders(bvh_file: BvhFile) -> dict[str, int]:
    counts: dict[str, int] = {}
    for names in bvh_file.channels:
        order = "".join(name[0] for name in names if name.endswith("rotation"))
        counts[order] = counts.get(order, 0) + 1
    return counts


# -- independent rotation helpers (deliberately not vrz_cli.core.quat) ------------


def axis_matrix(axis: str, degrees: float) -> np.ndarray:
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    if axis == "X":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "Y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def hamilton(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    )


def matrix_from_xyzw(q) -> np.ndarray:
    """Columns are the images of the basis vectors under v ↦ q v q*."""
    x, y, z, w = (float(value) for value in q)
    conjugate = (-x, -y, -z, w)
    columns = []
    for basis in np.eye(3):
        rotated = hamilton(hamilton((x, y, z, w), (*basis, 0.0)), conjugate)
        columns.append(rotated[:3])
    return np.array(columns).T


def world_positions(bvh_file: BvhFile) -> np.ndarray:
    translations, rotations = local_transforms(bvh_file)
    return forward_kinematics(bvh_file.parents, rotations, translations)[1]


def skeleton_height(bvh_file: BvhFile) -> float:
    skeleton = Skeleton(
        joint_names=sanitize_joint_names(bvh_file.joint_names),
        parents=bvh_file.parents,
        rest_translations=bvh_file.offsets,
        rest_rotations=np.tile([0.0, 0.0, 0.0, 1.0], (bvh_file.joint_count, 1)),
    )
    return skeleton.height()


def reformat(bvh_file: BvhFile, **kwargs) -> str:
    translations, rotations = local_transforms(bvh_file)
    return format_bvh(
        bvh_file.joint_names, bvh_file.parents, bvh_file.offsets, bvh_file.channels, bvh_file.end_sites,
        translations, rotations, bvh_file.frame_time, **kwargs,
    )


def where(error: ParseError) -> tuple[str, int]:
    source, _, line = error.where.rpartition(":")
    return source, int(line)


SMALL = """HIERARCHY
ROOT Hips
{
	OFFSET 0 0 0
	CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
	JOINT Chest
	{
		OFFSET 0 5 0
		CHANNELS 3 Zrotation Xrotation Yrotation
		End Site
		{
			OFFSET 0 2 0
		}
	}
}
MOTION
Frames: 3
Frame Time: 0.04
1 2 3 10 20 30 5 6 7
1 2 3 11 21 31 5 6 7
1 2 3 12 22 32 5 6 7
"""
SMALL_FRAMES_LINE = 17
SMALL_FIRST_ROW_LINE = 19


# -- real files -------------------------------------------------------------


BANDAI = "bandai1"


def test_expected_table_covers_every_shared_file():
    found = {path.relative_to(BVH_DIR).as_posix() for path in BVH_DIR.rglob("*.bvh")}
    assert found - {name for name in found if name.startswith(f"{BANDAI}/")} == set(EXPECTED)


def test_bandai_library_parses_with_its_stated_skeleton():
    # SOURCES.md: 174 files, one skeleton of 22 joints with 6 channels each, 30 fps.
    paths = sorted((BVH_DIR / BANDAI).glob("*.bvh"))
    assert len(paths) == 174
    for path in paths:
        parsed = read_bvh(path)
        assert (parsed.joint_count, parsed.channel_count) == (22, 132), path.name
        assert tuple(parsed.joint_names[:2]) == ("joint_Root", "Hips"), path.name
        assert parsed.frames_per_second == pytest.approx(30.0, abs=1e-3), path.name
        assert np.isfinite(parsed.motion).all(), path.name


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_shared_files_parse_with_stated_counts(name):
    frames, joints, channels, end_sites, fps, orders = EXPECTED[name]
    parsed = read_bvh(BVH_DIR / name)
    assert parsed.source == os.fspath(BVH_DIR / name)
    assert (parsed.frame_count, parsed.joint_count, parsed.channel_count) == (frames, joints, channels)
    assert len(parsed.end_sites) == end_sites
    assert parsed.frames_per_second == fps
    assert rotation_orders(parsed) == orders
    assert parsed.motion.shape == (frames, channels)
    assert np.isfinite(parsed.motion).all()
    assert np.all(parsed.parents < np.arange(joints))
    assert parsed.parents[0] == -1


def test_cmu_first_rows_and_lines_match_the_text():
    path = BVH_DIR / "01_01.bvh"
    parsed = read_bvh(path)
    lines = path.read_text().split("\n")
    np.testing.assert_array_equal(parsed.motion[0], np.array(lines[parsed.motion_line - 1].split(), dtype=float))
    np.testing.assert_array_equal(parsed.motion[-1], np.array(lines[parsed.motion_line + 2750].split(), dtype=float))
    for index, line_number in enumerate(parsed.joint_lines):
        assert lines[line_number - 1].split()[-1] == parsed.joint_names[index]
    assert lines[parsed.end_sites[0].line - 1].strip() == "End Site"
    assert parsed.joint_names[0] == "Hips" and "LFingers" in parsed.joint_names
    assert parsed.channels[0] == ("Xposition", "Yposition", "Zposition", "Zrotation", "Yrotation", "Xrotation")
    np.testing.assert_array_equal(parsed.channel_columns()[:3], [0, 6, 9])


def test_cmu_3dsmax_mixed_orders_per_joint():
    parsed = read_bvh(BVH_DIR / "131_01.bvh")
    by_name = dict(zip(parsed.joint_names, parsed.channels))
    assert by_name["LeftHip"] == ("Zrotation", "Yrotation", "Xrotation")
    assert by_name["LeftCollar"] == ("Zrotation", "Yrotation", "Xrotation")
    arm = ("LeftShoulder", "LeftElbow", "LeftWrist", "lhand", "LFingers", "LThumb")
    assert {by_name[name] for name in arm} == {("Zrotation", "Xrotation", "Yrotation")}


def _timed(function) -> float:
    start = time.perf_counter()
    function()
    return time.perf_counter() - start


def test_parse_01_01_is_fast():
    raw = (BVH_DIR / "01_01.bvh").read_bytes()
    best = min(_timed(lambda: parse_bvh(raw)) for _ in range(3))
    # The target is well under 0.1 s; the bound leaves room for a loaded CI machine.
    assert best < 0.5, f"parsing 01_01 took {best:.3f} s"


# -- round trips ------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_round_trip_reproduces_world_positions(name):
    original = read_bvh(BVH_DIR / name)
    text = reformat(original)
    again = parse_bvh(text)
    assert again.joint_names == original.joint_names
    assert again.channels == original.channels
    np.testing.assert_array_equal(again.parents, original.parents)
    np.testing.assert_allclose(again.offsets, original.offsets, atol=1e-6)
    assert [site.parent for site in again.end_sites] == [site.parent for site in original.end_sites]
    assert again.frame_time == original.frame_time
    assert again.frame_count == original.frame_count
    tolerance = 1e-5 * skeleton_height(original)
    assert tolerance > 0
    error = np.abs(world_positions(again) - world_positions(original)).max()
    assert error <= tolerance, f"{name}: world positions differ by {error} > {tolerance}"


def test_round_trip_unwraps_angles_at_gimbal_lock():
    # 16_43 ends near ZYX gimbal lock, where root Z and X swing through ±180°.
    original = read_bvh(BVH_DIR / "cmu16" / "16_43.bvh")
    again = parse_bvh(reformat(original))
    steps = np.abs(np.diff(again.motion, axis=0))
    assert steps.max() < 180.0
    root_rotation = again.motion[:, 3:6]
    assert np.ptp(root_rotation[:, 0]) > 150.0  # the swing is kept, not wrapped back
    np.testing.assert_allclose(world_positions(again), world_positions(original), atol=1e-5 * skeleton_height(original))


LAYOUTS = """HIERARCHY
ROOT Base
{
	OFFSET 1 2 3
	CHANNELS 3 Yrotation Xrotation Zrotation
	JOINT Slider
	{
		OFFSET 0 4 0
		CHANNELS 4 Yposition Zrotation Xposition Xrotation
		JOINT Hinge
		{
			OFFSET 0 3 0
			CHANNELS 1 Xrotation
			End Site
			{
				OFFSET 0 1 0
			}
		}
		JOINT Pair
		{
			OFFSET 2 0 0
			CHANNELS 2 Yrotation Zrotation
		}
	}
}
ROOT Other
{
	OFFSET -5 0 0
	CHANNELS 0
}
MOTION
Frames: 3
Frame Time: 0.0333333
10 20 30 1.5 40 0.25 50 60 70 80
-170 175 10 2.5 -40 0.5 -150 65 175 -179
170 -175 -10 3.5 120 0.75 100 -95 -175 179
"""


def test_round_trip_of_partial_and_interleaved_channel_layouts():
    original = parse_bvh(LAYOUTS)
    assert original.channel_columns().tolist() == [0, 3, 7, 8, 10]
    again = parse_bvh(reformat(original, precision=9))
    assert again.channels == original.channels
    np.testing.assert_allclose(world_positions(again), world_positions(original), atol=1e-6)
    # 1- and 2-axis joints (columns 3 on) have unique angles up to 360°: written as read.
    np.testing.assert_allclose(np.cos(np.radians(again.motion[:, 3:])), np.cos(np.radians(original.motion[:, 3:])), atol=1e-9)
    np.testing.assert_allclose(again.motion[:, [3, 5]], original.motion[:, [3, 5]])


ORDERS = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"]
angle = st.floats(min_value=-179.0, max_value=179.0, allow_nan=False)


@settings(max_examples=40, deadline=None, derandomize=True, database=None)
@given(
    order=st.sampled_from(ORDERS),
    angles=st.lists(st.tuples(angle, st.one_of(angle, st.sampled_from([89.9999, -90.0, 90.0])), angle), min_size=1, max_size=6),
)
def test_random_rotations_survive_format_and_parse(order, angles):
    names = " ".join(f"{axis}rotation" for axis in order)
    rows = "\n".join(" ".join(f"{value:.6f}" for value in row) for row in angles)
    text = f"HIERARCHY\nROOT J\n{{\nOFFSET 0 0 0\nCHANNELS 3 {names}\n}}\nMOTION\nFrames: {len(angles)}\nFrame Time: 0.01\n{rows}\n"
    original = parse_bvh(text)
    again = parse_bvh(reformat(original, precision=9))
    _, first = local_transforms(original)
    _, second = local_transforms(again)
    dots = np.abs(np.sum(first * second, axis=-1))
    assert np.all(dots > 1 - 1e-12)


# -- rotation semantics -------------------------------------------------------

ANGLES = (30.0, -50.0, 70.0)


def forest_with_orders(orders: list[str], angles=ANGLES) -> str:
    blocks = []
    for index, order in enumerate(orders):
        names = " ".join(f"{axis}rotation" for axis in order)
        blocks.append(f"ROOT R{index}\n{{\n\tOFFSET 0 0 0\n\tCHANNELS {len(order)} {names}\n}}\n")
    row = " ".join(" ".join(f"{value}" for value in angles[: len(order)]) for order in orders)
    return "HIERARCHY\n" + "".join(blocks) + f"MOTION\nFrames: 1\nFrame Time: 0.01\n{row}\n"


def test_every_rotation_order_composes_left_to_right():
    orders = ORDERS + ["X", "Y", "Z", "ZX", "YZ", "XY"]
    parsed = parse_bvh(forest_with_orders(orders))
    assert np.all(parsed.parents == -1)
    _, rotations = local_transforms(parsed)
    for joint, order in enumerate(orders):
        expected = np.eye(3)
        for axis, degrees in zip(order, ANGLES):
            expected = expected @ axis_matrix(axis, degrees)
        np.testing.assert_allclose(matrix_from_xyzw(rotations[0, joint]), expected, atol=1e-12, err_msg=order)


def test_zxy_is_not_confused_with_its_reverse():
    parsed = parse_bvh(forest_with_orders(["ZXY"]))
    _, rotations = local_transforms(parsed)
    reverse = axis_matrix("Y", ANGLES[2]) @ axis_matrix("X", ANGLES[1]) @ axis_matrix("Z", ANGLES[0])
    assert np.abs(matrix_from_xyzw(rotations[0, 0]) - reverse).max() > 0.1


def test_rotations_are_unit_and_hemisphere_continuous():
    rows = "\n".join(f"0 0 0 {angle_value} 0 0" for angle_value in range(0, 721, 30))
    text = f"HIERARCHY\nROOT A\n{{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n}}\nMOTION\nFrames: 25\nFrame Time: 0.1\n{rows}\n"
    _, rotations = local_transforms(parse_bvh(text))
    np.testing.assert_allclose(np.linalg.norm(rotations, axis=-1), 1.0, atol=1e-12)
    assert np.all(np.sum(rotations[1:] * rotations[:-1], axis=-1) > 0)


def test_translations_use_offsets_position_channels_and_scale():
    parsed = parse_bvh(SMALL)
    translations, rotations = local_transforms(parsed, scale=0.5)
    assert translations.shape == (3, 2, 3) and rotations.shape == (3, 2, 4)
    np.testing.assert_allclose(translations[:, 0], [[0.5, 1.0, 1.5]] * 3)
    np.testing.assert_allclose(translations[:, 1], [[0.0, 2.5, 0.0]] * 3)


def test_partial_position_channels_replace_only_their_axis():
    text = "HIERARCHY\nROOT A\n{\nOFFSET 1 2 3\nCHANNELS 1 Yposition\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n9\n"
    translations, _ = local_transforms(parse_bvh(text))
    np.testing.assert_allclose(translations[0, 0], [1.0, 9.0, 3.0])
    translations, _ = local_transforms(parse_bvh(text), position_channels="add")
    np.testing.assert_allclose(translations[0, 0], [1.0, 11.0, 3.0])


def six_channels_everywhere() -> str:
    offsets = [(0.0, 0.0, 0.0), (0.0, 10.0, 0.0), (3.0, 4.0, 0.0), (0.0, 0.0, 7.0)]
    lines = ["HIERARCHY"]
    for index, offset in enumerate(offsets):
        keyword = "ROOT" if index == 0 else "JOINT"
        lines += [f"{keyword} J{index}", "{", "OFFSET %g %g %g" % offset,
                  "CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation"]
    lines += ["}"] * len(offsets)
    rows = []
    for frame in range(4):
        values = []
        for index, offset in enumerate(offsets):
            position = (frame * 2.0, 90.0, frame * -1.0) if index == 0 else offset
            values += [*position, 10.0 * frame + index, -15.0 * index, 7.0 * frame]
        rows.append(" ".join(f"{value:g}" for value in values))
    lines += ["MOTION", "Frames: 4", "Frame Time: 0.01", *rows]
    return "\n".join(lines) + "\n"


def test_replace_keeps_bone_lengths_and_add_doubles_them():
    parsed = parse_bvh(six_channels_everywhere())
    offset_lengths = np.linalg.norm(parsed.offsets[1:], axis=-1)
    for mode, factor in (("replace", 1.0), ("add", 2.0)):
        translations, rotations = local_transforms(parsed, position_channels=mode)
        _, positions = forward_kinematics(parsed.parents, rotations, translations)
        bones = np.linalg.norm(positions[:, 1:] - positions[:, parsed.parents[1:]], axis=-1)
        np.testing.assert_allclose(bones, np.broadcast_to(factor * offset_lengths, bones.shape), rtol=1e-12)
    translations, _ = local_transforms(parsed)
    np.testing.assert_allclose(translations[:, 0], [[0, 90, 0], [2, 90, -1], [4, 90, -2], [6, 90, -3]])


def test_local_transforms_rejects_bad_arguments():
    parsed = parse_bvh(SMALL)
    with pytest.raises(UsageError, match="'sideways'"):
        local_transforms(parsed, position_channels="sideways")
    with pytest.raises(UsageError):
        local_transforms(parsed, scale=float("nan"))


# -- text variants -----------------------------------------------------------


def test_crlf_cr_and_lf_give_the_same_result_and_lines():
    results = [parse_bvh(SMALL.replace("\n", ending)) for ending in ("\n", "\r\n", "\r")]
    for parsed in results[1:]:
        np.testing.assert_array_equal(parsed.motion, results[0].motion)
        assert parsed.joint_lines == results[0].joint_lines == (2, 6)
        assert parsed.motion_line == results[0].motion_line == SMALL_FIRST_ROW_LINE
    with pytest.raises(ParseError) as caught:
        parse_bvh(SMALL.replace("5 6 7\n1 2 3 12", "5 6\n1 2 3 12").replace("\n", "\r\n"))
    assert where(caught.value)[1] == SMALL_FIRST_ROW_LINE + 1


def test_messy_but_valid_text():
    text = (
        "\ufeffhierarchy\n\n"
        "root  Hips  \t\n"
        "{\n"
        "\tOFFSET\t0.0\t-1e-05\t+.5   \n"
        "\tchannels 3 xposition YPOSITION zPosition\n"
        "\tJOINT Left Arm {\n"
        "\t\tOFFSET 1E+01 .25 -3.\n"
        "\t\tCHANNELS 2 Zrotation Xrotation\n"
        "\t\tend site\n"
        "\t\t{ \n"
        "\t\t\tOFFSET 0 0 1\n"
        "\t\t}}\n"
        "}\n\n"
        "MOTION\n"
        "Frames:4\n"
        "Frame Time:\t.0083333\n\n"
        "1e-05\t2 3 4 5  \n"
        "\n"
        "  .5 -.5 +1 1E2 -2.5e+1\n"
        "1 2 3 4 5\n"
        "1 2 3 4 5"
    )
    parsed = parse_bvh(text, name="messy.bvh")
    assert parsed.source == "messy.bvh"
    assert parsed.joint_names == ("Hips", "Left Arm")
    assert parsed.channels[0] == ("Xposition", "Yposition", "Zposition")
    np.testing.assert_array_equal(parsed.offsets, [[0.0, -1e-05, 0.5], [10.0, 0.25, -3.0]])
    assert parsed.frames_per_second == 120.0
    assert parsed.frame_time == 0.0083333
    assert parsed.motion_line == 20
    np.testing.assert_array_equal(parsed.motion[:2], [[1e-05, 2, 3, 4, 5], [0.5, -0.5, 1, 100, -25]])
    assert parsed.frame_count == 4
    assert parsed.end_sites[0].parent == 1 and parsed.end_sites[0].line == 10


def test_bytes_in_latin1_and_utf8():
    utf8 = SMALL.replace("Chest", "Brust\u00fc").encode("utf-8")
    assert parse_bvh(utf8).joint_names[1] == "Brust\u00fc"
    latin1 = SMALL.replace("Chest", "Brust\u00fc").encode("latin-1")
    assert parse_bvh(latin1).joint_names[1] == "Brust\u00fc"


def test_forest_roots_without_position_channels_and_odd_names():
    text = (
        "HIERARCHY\n"
        "ROOT mixamorig:Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n"
        " JOINT Left Arm\n {\n  OFFSET 1 0 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n }\n"
        " JOINT Left Arm\n {\n  OFFSET -1 0 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n }\n"
        "}\n"
        "ROOT Prop\n{\n OFFSET 5 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n}\n"
        "MOTION\nFrames: 1\nFrame Time: 0.033333\n"
        "0 0 0 0 0 0 0 0 0 1 2 3 0 0 0\n"
    )
    parsed = parse_bvh(text)
    assert parsed.joint_names == ("mixamorig:Hips", "Left Arm", "Left Arm", "Prop")
    assert parsed.parents.tolist() == [-1, 0, 0, -1]
    assert parsed.frames_per_second == 30.0
    assert sanitize_joint_names(parsed.joint_names) == ("mixamorig_Hips", "Left_Arm", "Left_Arm_2", "Prop")
    translations, _ = local_transforms(parsed)
    np.testing.assert_allclose(translations[0, 0], [0, 0, 0])  # root without position channels keeps its OFFSET
    np.testing.assert_allclose(translations[0, 3], [1, 2, 3])


def test_zero_frames_and_joints_without_channels():
    text = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nJOINT B\n{\nOFFSET 0 1 0\nCHANNELS 0\n}\n}\nMOTION\nFrames: 0\nFrame Time: 0.1\n"
    parsed = parse_bvh(text)
    assert parsed.channels == ((), ())
    assert parsed.motion.shape == (0, 0)
    translations, rotations = local_transforms(parsed)
    assert translations.shape == (0, 2, 3) and rotations.shape == (0, 2, 4)


def test_bvh_file_is_read_only():
    parsed = parse_bvh(SMALL)
    with pytest.raises(ValueError):
        parsed.motion[0, 0] = 1.0
    with pytest.raises(AttributeError):
        parsed.frame_time = 1.0


# -- errors -------------------------------------------------------------------

BAD_HIERARCHIES = [
    ("Zrotation Xrotation Yrotation\n\t\tEnd", "Zrotation Qrotation Yrotation\n\t\tEnd", 9, "'Qrotation'"),
    ("\t\t\tOFFSET 0 2 0\n", "", 10, "no OFFSET"),
    ("\tOFFSET 0 0 0\n", "", 2, "no OFFSET"),
    ("\t\t}\n\t}\n}\n", "\t\t}\n\t}\n", 15, "unbalanced"),
    ("\t\t}\n\t}\n}\n", "\t\t}\n\t}\n}\n}\n", 16, "unbalanced"),
    ("OFFSET 0 5 0", "OFFSET 0 5", 8, "3 numbers"),
    ("OFFSET 0 5 0", "OFFSET 0 five 0", 8, "'five'"),
    ("OFFSET 0 5 0", "OFFSET 0 nan 0", 8, "'nan'"),
    ("OFFSET 0 5 0", "OFFSET 0 1e999 0", 8, "'1e999'"),
    ("CHANNELS 3 Zrotation", "CHANNELS 99999999 Zrotation", 9, "'99999999'"),
    ("CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 3 Zrotation Zrotation Yrotation", 9, "twice"),
    ("CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 2 Zrotation Xrotation Yrotation", 9, "says 2"),
    ("\tJOINT Chest", "\tBONE Chest", 6, "'BONE'"),
    ("HIERARCHY", "HIERARCHIE", 1, "'HIERARCHY'"),
    ("Frames: 3", "Frames: three", SMALL_FRAMES_LINE, "'Frames:'"),
    ("Frames: 3", "Frames: -3", SMALL_FRAMES_LINE, "'Frames:'"),
    ("Frame Time: 0.04", "Frame Time: 0", SMALL_FRAMES_LINE + 1, "positive"),
    ("Frame Time: 0.04", "Frame Time: inf", SMALL_FRAMES_LINE + 1, "'inf'"),
    ("Frame Time: 0.04\n", "", SMALL_FRAMES_LINE + 1, "'Frame Time:'"),
    ("\t\tEnd Site\n\t\t{\n", "\t\tEnd Site\n", 11, "'{'"),
]


@pytest.mark.parametrize("old, new, line, fragment", BAD_HIERARCHIES)
def test_malformed_text_names_the_line(old, new, line, fragment):
    assert old in SMALL
    with pytest.raises(ParseError) as caught:
        parse_bvh(SMALL.replace(old, new, 1), name="bad.bvh")
    assert where(caught.value) == ("bad.bvh", line)
    assert fragment in caught.value.message


@pytest.mark.parametrize(
    "payload, line",
    [(b"", 1), (b"   \n\n  ", 3), (b"\x00\x01\x02binary\xff\xfe", 1), (b"\x89PNG\r\n\x1a\n\x00\x00", 3), (b"HIERARCHY\n\xff\xfe\x00", 2)],
)
def test_empty_and_binary_input(payload, line):
    with pytest.raises(ParseError) as caught:
        parse_bvh(payload)
    assert where(caught.value) == ("<string>", line)


@pytest.mark.parametrize("cut", [len("HIERARCHY\nROOT Hips\n{\n"), SMALL.index("MOTION"), SMALL.index("Frames")])
def test_truncated_hierarchy(cut):
    with pytest.raises(ParseError):
        parse_bvh(SMALL[:cut])


def test_frame_count_mismatch_strict_and_lenient(caplog):
    fewer = SMALL.replace("Frames: 3", "Frames: 5")
    with pytest.raises(ParseError, match="only 3") as caught:
        parse_bvh(fewer)
    assert where(caught.value)[1] == SMALL_FRAMES_LINE
    with caplog.at_level(logging.WARNING, logger="vrz_cli.io.bvh"):
        parsed = parse_bvh(fewer, lenient=True)
    assert parsed.frame_count == 3
    assert "Frames: 5" in caplog.text

    more = SMALL.replace("Frames: 3", "Frames: 2")
    with pytest.raises(ParseError, match="extra") as caught:
        parse_bvh(more)
    assert where(caught.value)[1] == SMALL_FIRST_ROW_LINE + 2
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="vrz_cli.io.bvh"):
        parsed = parse_bvh(more, lenient=True)
    np.testing.assert_array_equal(parsed.motion, parse_bvh(SMALL).motion[:2])
    assert "ignored" in caplog.text


def test_truncated_last_row_strict_and_lenient(caplog):
    truncated = SMALL.rstrip("\n")[:-2]
    with pytest.raises(ParseError, match="has 8 values, expected 9") as caught:
        parse_bvh(truncated)
    assert where(caught.value)[1] == SMALL_FIRST_ROW_LINE + 2
    with caplog.at_level(logging.WARNING, logger="vrz_cli.io.bvh"):
        parsed = parse_bvh(truncated, lenient=True)
    np.testing.assert_array_equal(parsed.motion, parse_bvh(SMALL).motion[:2])
    assert "incomplete last frame row" in caplog.text


def test_wrong_row_length_in_the_middle_is_an_error_even_when_lenient():
    broken = SMALL.replace("1 2 3 11 21 31 5 6 7", "1 2 3 11 21 31 5 6 7 8")
    for lenient in (False, True):
        with pytest.raises(ParseError, match="10 values") as caught:
            parse_bvh(broken, lenient=lenient)
        assert where(caught.value)[1] == SMALL_FIRST_ROW_LINE + 1


@pytest.mark.parametrize("token", ["nan", "NaN", "inf", "-Infinity", "1e400", "abc", "1.2.3", "1e", "--1", "0x10", "1_0", "\x0c"])
def test_bad_motion_values_name_their_line(token):
    text = SMALL.replace("1 2 3 11 21 31 5 6 7", f"1 2 3 11 {token} 31 5 6 7")
    for lenient in (False, True):
        with pytest.raises(ParseError) as caught:
            parse_bvh(text, lenient=lenient)
        assert where(caught.value)[1] == SMALL_FIRST_ROW_LINE + 1


def test_read_bvh_missing_file(tmp_path):
    with pytest.raises(UsageError, match="not found"):
        read_bvh(tmp_path / "missing.bvh")
    path = tmp_path / "small.bvh"
    path.write_text(SMALL.replace("Frames: 3", "Frames: 4"))
    with pytest.raises(ParseError) as caught:
        read_bvh(path)
    assert where(caught.value) == (os.fspath(path), SMALL_FRAMES_LINE)
    assert parse_bvh(path, lenient=True).frame_count == 3


# -- frame rates and names -----------------------------------------------------


@pytest.mark.parametrize(
    "frame_time, fps",
    [
        (0.0083333, 120.0), (0.008333, 120.0), (0.00833, 120.0), (0.033333, 30.0), (0.0333, 30.0),
        (0.04, 25.0), (0.041667, 24.0), (0.041666666666666664, 24.0), (0.016666666666666666, 60.0),
        (0.0166667, 60.0), (0.01, 100.0), (0.008, 125.0), (0.0041667, 240.0), (0.011111, 90.0),
        (0.02, 50.0), (0.1, 10.0), (1.0, 1.0), (2.0, 0.5),
        (0.033367, 30000 / 1001), (0.041708, 24000 / 1001),
        (0.0123, 81.3008), (0.3, 3.33333),
    ],
)
def test_snap_frame_rate(frame_time, fps):
    assert snap_frame_rate(frame_time) == fps


@pytest.mark.parametrize("frame_time", [0.0, -0.01, float("nan"), float("inf"), "fast"])
def test_snap_frame_rate_rejects_bad_values(frame_time):
    with pytest.raises(UsageError):
        snap_frame_rate(frame_time)


def test_sanitize_examples():
    assert sanitize_joint_names(["mixamorig:Hips", "Left Arm", "1abc", "", "ok_1"]) == (
        "mixamorig_Hips", "Left_Arm", "_1abc", "_", "ok_1",
    )
    assert sanitize_joint_names(["a", "a", "a_2", "a"]) == ("a", "a_3", "a_2", "a_4")
    assert sanitize_joint_names(["Hüfte", "Hüfte"]) == ("H_fte", "H_fte_2")


@settings(max_examples=200, deadline=None, derandomize=True, database=None)
@given(st.lists(st.text(max_size=8), max_size=30))
def test_sanitize_gives_unique_usd_identifiers(names):
    result = sanitize_joint_names(names)
    assert len(result) == len(names)
    assert len(set(result)) == len(result)
    assert all(re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name) for name in result)
    assert sanitize_joint_names(names) == result
    assert sanitize_joint_names(result) == result


# -- writing ------------------------------------------------------------------


def test_format_is_deterministic_and_conventional():
    parsed = parse_bvh(SMALL)
    text = reformat(parsed)
    assert text == reformat(parse_bvh(SMALL))
    assert "\r" not in text and text.endswith("\n")
    assert "-0.000000" not in text
    lines = text.split("\n")
    assert lines[:4] == ["HIERARCHY", "ROOT Hips", "{", "\tOFFSET 0.000000 0.000000 0.000000"]
    assert "\t\tEnd Site" in lines and "Frame Time: 0.04" in lines and "Frames: 3" in lines
    assert re.fullmatch(r"(-?\d+\.\d{6} ){8}-?\d+\.\d{6}", lines[-2])


def test_format_writes_joints_depth_first():
    # Index order B-first is parents-first but not depth-first: C (child of A) comes after B.
    names = ("A", "B", "C")
    parents = np.array([-1, -1, 0])
    offsets = np.array([[0.0, 0, 0], [5, 0, 0], [0, 1, 0]])
    channels = (("Zrotation",), ("Xposition",), ("Yrotation",))
    translations = np.tile(offsets, (2, 1, 1))
    translations[:, 1, 0] = [5.0, 6.0]
    rotations = np.tile([0.0, 0.0, 0.0, 1.0], (2, 3, 1))
    text = format_bvh(names, parents, offsets, channels, [], translations, rotations, 0.5)
    parsed = parse_bvh(text)
    assert parsed.joint_names == ("A", "C", "B")
    assert parsed.parents.tolist() == [-1, 0, -1]
    np.testing.assert_allclose(parsed.motion[:, 2], [5.0, 6.0])


def test_format_rejects_bad_input():
    parsed = parse_bvh(SMALL)
    translations, rotations = local_transforms(parsed)
    arguments = [parsed.joint_names, parsed.parents, parsed.offsets, parsed.channels, parsed.end_sites, translations, rotations, 0.04]
    for index, bad in [(0, ("Hips", "bad\nname")), (1, np.array([0, -1])), (3, (("Wrotation",), ())), (5, translations[:, :1]), (7, 0.0)]:
        changed = list(arguments)
        changed[index] = bad
        with pytest.raises(UsageError):
            format_bvh(*changed)


def test_unexpressible_rotation_is_reported(caplog):
    names, parents, offsets = ("A",), np.array([-1]), np.zeros((1, 3))
    rotations = np.array([[[0.0, 0.0, math.sin(0.5), math.cos(0.5)]]])
    with caplog.at_level(logging.WARNING, logger="vrz_cli.io.bvh"):
        text = format_bvh(names, parents, offsets, (("Xrotation",),), [], np.zeros((1, 1, 3)), rotations, 0.1)
    assert "cannot express" in caplog.text
    assert parse_bvh(text).channel_count == 1


def test_write_bvh_is_atomic_and_matches_format(tmp_path):
    parsed = parse_bvh(SMALL)
    translations, rotations = local_transforms(parsed)
    arguments = (parsed.joint_names, parsed.parents, parsed.offsets, parsed.channels, parsed.end_sites, translations, rotations, parsed.frame_time)
    target = tmp_path / "out.bvh"
    target.write_text("old contents")
    write_bvh(target, *arguments, precision=4)
    assert target.read_bytes() == format_bvh(*arguments, precision=4).encode()
    assert sorted(path.name for path in tmp_path.iterdir()) == ["out.bvh"]
    with pytest.raises(UsageError):
        write_bvh(target, *arguments[:-1], -1.0)
    assert target.read_bytes() == format_bvh(*arguments, precision=4).encode()
    assert sorted(path.name for path in tmp_path.iterdir()) == ["out.bvh"]
    assert read_bvh(target).frame_count == 3


def test_end_sites_accept_pairs():
    names, parents, offsets = ("A",), np.array([-1]), np.zeros((1, 3))
    text = format_bvh(names, parents, offsets, ((),), [(0, (0.0, 2.0, 0.0))], np.zeros((1, 1, 3)), np.array([[[0, 0, 0, 1.0]]]), 0.1)
    site = parse_bvh(text).end_sites[0]
    assert isinstance(site, BvhEndSite) and site.parent == 0
    np.testing.assert_allclose(site.offset, [0, 2, 0])
    assert bvh.MAX_JOINTS == 4_096
