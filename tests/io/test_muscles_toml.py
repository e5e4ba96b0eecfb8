"""Muscle files (vrz_cli.io.muscles_toml): the shipped sample, binding to skeletons, and every fault as one error."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from support.cli_tools import REPO

from vrz_cli import hanim
from vrz_cli.core import quat
from vrz_cli.core.muscle_path import Musculature, path_lengths
from vrz_cli.errors import BadDataError
from vrz_cli.io.muscles_toml import bind_muscles, read_muscle_file, segment_joints

SAMPLE = REPO / "samples" / "muscles" / "hanim_loa2.toml"


def test_sample_has_about_fifty_leg_and_arm_muscles_on_loa2_segments():
    muscles = read_muscle_file(SAMPLE)
    names = [entry.name for entry in muscles.muscles]
    assert len(names) == 52
    assert {"r_vas_lat", "l_vas_lat", "r_soleus", "l_BIClong", "r_TRIlong", "r_glut_max2"} <= set(names)
    segments = {point.segment for entry in muscles.muscles for point in entry.points}
    loa2 = {joint.segment for joint in hanim.joints(2)}
    assert segments <= loa2
    assert all(entry.number("max_isometric_force") > 0 and entry.parameters["source"].split()[0] in ("gait2392", "arm26")
               for entry in muscles.muscles)


def test_sample_binds_to_the_reference_with_plausible_rest_lengths():
    reference = hanim.reference_skeleton(2)
    skeleton = reference.to_skeleton()
    models, entries = bind_muscles(read_muscle_file(SAMPLE), skeleton.joint_names, skeleton.joint_names,
                                   quat.identity((skeleton.joint_count,)))
    musculature = Musculature(skeleton.joint_names, models)
    world = np.broadcast_to(np.eye(4), (1, skeleton.joint_count, 4, 4)).copy()
    world[0, :, :3, 3] = reference.rest_positions
    lengths = path_lengths(musculature, world)[0]
    by_name = dict(zip(musculature.muscle_names, lengths))
    # Mirror images have the same length; the lengths are those of real muscle-tendon units (0.05–0.6 m).
    for name, length in by_name.items():
        if name.startswith("r_"):
            assert abs(length - by_name["l_" + name[2:]]) < 1e-9, name
    assert 0.05 < lengths.min() and lengths.max() < 0.6
    assert 0.35 < by_name["r_semiten"] < 0.55 and 0.2 < by_name["r_soleus"] < 0.4


def test_skeleton_axes_offsets_are_turned_into_joint_frames():
    path = REPO / "samples" / "muscles" / "hanim_loa2.toml"
    muscles = read_muscle_file(path)
    turned = quat.from_axis_angle(np.array([0.0, 1.0, 0.0]), np.full(71, 0.7))
    skeleton = hanim.reference_skeleton(2).to_skeleton()
    models, _ = bind_muscles(muscles, skeleton.joint_names, skeleton.joint_names, turned)
    offset = np.asarray(muscles.muscles[0].points[0].offset)
    np.testing.assert_allclose(quat.rotate(turned[0], np.asarray(models[0].points[0].location)), offset, atol=1e-12)


def test_segments_map_to_the_joints_that_move_them():
    lookup = segment_joints(["humanoid_root", "sacroiliac", "r_hip", "r_knee"])
    assert lookup["r_thigh"] == 2 and lookup["r_calf"] == 3 and lookup["pelvis"] == 1 and lookup["r_hip"] == 2


def _write(tmp_path, text: str) -> Path:
    path = tmp_path / "m.toml"
    path.write_text(text)
    return path


GOOD_POINTS = 'points = [{ segment = "r_thigh", offset = [0, 0, 0] }, { segment = "r_calf", offset = [0, 0.1, 0] }]\n'


@pytest.mark.parametrize("text,expected,line", [
    ('format = "other"\n', "format must be 'vrz-muscles'", None),
    ('version = 9\n[[muscle]]\nname = "a"\n' + GOOD_POINTS, "unknown muscle file version 9", None),
    ('axes = "world"\n', "axes must be one of", None),
    ('muscles = 1\n', "unknown key 'muscles'", None),
    ('', "no [[muscle]] entries", None),
    ('[[muscle]]\nname = "a b"\n' + GOOD_POINTS, "name must be an identifier", 2),
    ('[[muscle]]\nname = "a"\n' + GOOD_POINTS + '[[muscle]]\nname = "a"\n' + GOOD_POINTS, "two muscles are named 'a'", 2),
    ('[[muscle]]\nname = "a"\nmax_isometric_force = -3\n' + GOOD_POINTS, "max_isometric_force must be ≥ 0", 2),
    ('[[muscle]]\nname = "a"\ntwist_weight = 1.5\n' + GOOD_POINTS, "twist_weight must be ≥ 0 and ≤ 1", 2),
    ('[[muscle]]\nname = "a"\nradius = 0\n' + GOOD_POINTS, "radius must be > 0", 2),
    ('[[muscle]]\nname = "a"\nstiffness = nan\n' + GOOD_POINTS, "stiffness must be a finite number", 2),
    ('[[muscle]]\nname = "a"\npoints = [{ segment = "r_thigh" }, { segment = "r_calf", offset = [0, 0, 0] }]\n',
     "point 1: must be", 2),
    ('[[muscle]]\nname = "a"\npoints = [{ segment = "", offset = [0, 0, 0] }, { segment = "r_calf", offset = [0, 0, 0] }]\n',
     "segment must be a name", 2),
    ('[[muscle]]\nname = "a"\npoints = [{ segment = "r_thigh", offset = [0, 0, "x"] }, { segment = "r_calf", offset = [0, 0, 0] }]\n',
     "offset must be 3 finite numbers", 2),
    ('[defaults]\nshape = "cube"\n[[muscle]]\nname = "a"\n' + GOOD_POINTS, "shape must be one of", None),
    ('name = \n', "invalid TOML", 1),
])
def test_bad_files_are_one_error_with_file_and_line(tmp_path, text, expected, line):
    with pytest.raises(BadDataError) as error:
        read_muscle_file(_write(tmp_path, text))
    assert expected in error.value.message
    where = str(error.value.where)
    assert where.endswith("m.toml") if line is None else where.endswith(f"m.toml:{line}"), where


def test_missing_segment_is_named_with_the_muscle(tmp_path):
    muscles = read_muscle_file(_write(tmp_path, '[[muscle]]\nname = "r_x"\n'
                                      'points = [{ segment = "r_thigh", offset = [0, 0, 0] }, { segment = "tail", offset = [0, 0, 0] }]\n'))
    skeleton = hanim.reference_skeleton(1).to_skeleton()
    with pytest.raises(BadDataError, match="muscle 'r_x': segment 'tail'"):
        bind_muscles(muscles, skeleton.joint_names, skeleton.joint_names, quat.identity((skeleton.joint_count,)))


_names = st.from_regex(r"[a-z][a-z0-9_]{0,12}", fullmatch=True)
_offsets = st.lists(st.floats(-1.0, 1.0, allow_nan=False), min_size=3, max_size=3)


@settings(max_examples=40, deadline=None)
@given(muscles=st.dictionaries(_names, st.tuples(
    st.lists(st.tuples(st.sampled_from(["pelvis", "r_thigh", "r_calf", "l_hip"]), _offsets), min_size=2, max_size=6),
    st.floats(0.0, 5000.0), st.sampled_from(["fusiform", "fan"]), st.floats(0.0, 1.0)), min_size=1, max_size=5))
def test_written_files_read_back(tmp_path_factory, muscles):
    lines = ['format = "vrz-muscles"', "version = 1"]
    for name, (points, force, shape, twist) in muscles.items():
        lines += ["[[muscle]]", f'name = "{name}"', f"max_isometric_force = {force!r}", f'shape = "{shape}"',
                  f"twist_weight = {twist!r}", "points = ["]
        lines += [f'  {{ segment = "{segment}", offset = [{", ".join(repr(v) for v in offset)}] }},' for segment, offset in points]
        lines.append("]")
    path = tmp_path_factory.mktemp("round") / "m.toml"
    path.write_text("\n".join(lines) + "\n")
    read = read_muscle_file(path)
    assert [entry.name for entry in read.muscles] == list(muscles)
    for entry, (points, force, shape, twist) in zip(read.muscles, muscles.values()):
        assert [(p.segment, list(p.offset)) for p in entry.points] == [(s, list(o)) for s, o in points]
        assert entry.number("max_isometric_force") == force and entry.shape == shape
        assert entry.number("twist_weight") == twist
        assert entry.line == lines.index(f'name = "{entry.name}"') + 1
