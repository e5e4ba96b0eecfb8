"""``vrz import-osim``: OpenSim models into assets, read back as the same muscle model, and bad input."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import SHARED_DATA
from support.cli_tools import run, single_error_line
from support.tools import require_data
from vrz_cli.core import muscle_path as mp
from vrz_cli.core import osim_kinematics as ok
from vrz_cli.import_osim import ImportOsimOptions, import_osim, model_musculature, skeleton_names
from vrz_cli.io.osim import read_osim

OPENSIM = SHARED_DATA / "opensim"
GAIT = OPENSIM / "gait2392_thelen2003muscle.osim"
ARM = OPENSIM / "arm26.osim"


@pytest.fixture(scope="module")
def gait_asset(tmp_path_factory):
    folder = tmp_path_factory.mktemp("osim") / "gait"
    result = run("import-osim", require_data(GAIT), "-o", folder)
    assert result.exit_code == 0, result.stderr
    assert "92 muscles" in result.stdout and "322 attachment sites" in result.stdout
    return folder


def _open(folder):
    from vrz_cli.usd.skel import find_skeleton_prim, read_skeleton
    from vrz_cli.usd.stage import Asset

    asset = Asset.open(folder)
    return asset, read_skeleton(find_skeleton_prim(asset))


def test_skeleton_has_hanim_names_and_opensim_sources(gait_asset):
    asset, skeleton = _open(gait_asset)
    names = dict(zip(skeleton.source_names, skeleton.joint_names))
    assert names["pelvis"] == "humanoid_root" and names["femur_r"] == "r_hip" and names["tibia_r"] == "r_knee"
    assert names["talus_l"] == "l_talocrural" and names["toes_r"] == "r_metatarsophalangeal"
    assert names["torso"] == "vl5" and names["calcn_r"] == "r_talocalcaneonavicular"
    # the rest pose is OpenSim's default pose: the skeleton reproduces the body frames
    from vrz_cli.core.skeleton import local_to_world_matrices, trs_matrices

    world = local_to_world_matrices(skeleton.parents, trs_matrices(skeleton.rest_translations, skeleton.rest_rotations))
    model = read_osim(GAIT)
    np.testing.assert_allclose(world, ok.body_transforms(model.kinematics, {})[0], atol=1e-6)


def test_sites_and_action_lines_in_the_musculature_layer(gait_asset):
    from pxr import Sdf

    layer = Sdf.Layer.FindOrOpen(str(gait_asset / "musculature.usda"))
    kinds = {}
    lines = 0

    def visit(path):
        nonlocal lines
        spec = layer.GetPrimAtPath(path)
        if spec and spec.typeName == "HAnimSite":
            kind = spec.attributes["hanim:siteKind"].default
            kinds[kind] = kinds.get(kind, 0) + 1
        if spec and spec.typeName == "ActionLine":
            lines += 1
            assert spec.attributes["muscle:maxIsometricForce"].default > 0

    layer.Traverse(layer.pseudoRoot.path, visit)
    assert kinds == {"muscleAttachment": 322} and lines == 92
    skeleton_layer = Sdf.Layer.FindOrOpen(str(gait_asset / "skeleton.usda"))
    found = []
    skeleton_layer.Traverse(skeleton_layer.pseudoRoot.path,
                            lambda p: found.append(p) if skeleton_layer.GetPrimAtPath(p) and
                            skeleton_layer.GetPrimAtPath(p).typeName == "ActionLine" else None)
    assert found == []  # muscles live only in the musculature layer


def test_validate_accepts_the_asset(gait_asset):
    result = run("validate", gait_asset)
    assert result.exit_code == 0, result.stdout + result.stderr
    assert "0 errors" in result.stdout + result.stderr


def test_reader_returns_the_same_muscles(gait_asset):
    from vrz_cli.usd.musculature import read_musculature

    asset, skeleton = _open(gait_asset)
    read = read_musculature(asset.stage, skeleton.joint_names)
    model = read_osim(GAIT)
    names, _ = skeleton_names(model.kinematics, True)
    direct = model_musculature(model, names)
    assert read.muscle_names == direct.muscle_names
    soleus = read.action_lines[read.muscle_names.index("soleus_r")]
    assert soleus.max_isometric_force == pytest.approx(3549.0) and soleus.tendon_slack_length == pytest.approx(0.25)
    poses = ok.random_poses(model.kinematics, 300, seed=4)
    world = ok.body_transforms(model.kinematics, poses)
    recovered = mp.coordinates_from_transforms(read, world)
    # offsets are float in USD: micrometres at most
    np.testing.assert_allclose(mp.path_lengths(read, world, poses), mp.path_lengths(direct, world, poses), atol=1e-6)
    knee = recovered["knee_angle_r"]
    np.testing.assert_allclose(knee, poses["knee_angle_r"], atol=1e-9)


def test_arm26_keeps_wrap_objects_and_warns_once(tmp_path):
    result = run("import-osim", require_data(ARM), "-o", tmp_path / "arm")
    assert result.exit_code == 0, result.stderr
    warnings = [line for line in result.stderr.splitlines() if "WARNING" in line]
    assert len(warnings) == 1 and "MarkerSet (3 Marker)" in warnings[0]
    from vrz_cli.usd.musculature import read_musculature

    asset, skeleton = _open(tmp_path / "arm")
    read = read_musculature(asset.stage, skeleton.joint_names)
    assert sorted(w.kind for w in read.wrap_objects) == ["cylinder", "cylinder", "ellipsoid", "ellipsoid"]
    trilong = read.action_lines[read.muscle_names.index("TRIlong")]
    assert [w.wrap_object for w in trilong.wraps] == ["TRI", "TRIlonghh", "TRIlongglen"]
    assert trilong.points[0].segment == "base" and trilong.points[-1].segment == "r_elbow"


def test_motion_file_becomes_a_clip(tmp_path):
    motion = tmp_path / "flex.mot"
    rows = "\n".join(f"{t / 100:.2f}\t{-60 * t / 10:.3f}\t{30 * t / 10:.3f}" for t in range(11))
    motion.write_text("flex\nversion=1\nnRows=11\nnColumns=3\ninDegrees=yes\nendheader\n"
                      f"time\tknee_angle_r\t/jointset/hip_r/hip_flexion_r/value\n{rows}\n")
    result = import_osim(GAIT, tmp_path / "gait", ImportOsimOptions(motion=motion))
    assert result.frames == 11
    from vrz_cli.usd.skel import find_animations

    asset, _ = _open(tmp_path / "gait")
    assert asset.time_codes_per_second == pytest.approx(100.0)
    assert len(find_animations(asset.stage)) == 1


def test_not_xml_is_one_line_and_writes_nothing(tmp_path):
    bad = tmp_path / "model.osim"
    bad.write_bytes(b"\x00\x01 not xml at all")
    result = run("import-osim", bad, "-o", tmp_path / "out")
    assert result.exit_code == 1
    assert "not an XML file" in single_error_line(result, "import-osim")
    assert not (tmp_path / "out").exists()


def test_missing_body_names_muscle_and_body(tmp_path):
    bad = tmp_path / "arm.osim"
    bad.write_text(require_data(ARM).read_text().replace(
        "<socket_parent_frame>/bodyset/r_ulna_radius_hand</socket_parent_frame>",
        "<socket_parent_frame>/bodyset/r_radius</socket_parent_frame>", 1))
    result = run("import-osim", bad, "-o", tmp_path / "out")
    assert result.exit_code == 1
    line = single_error_line(result, "import-osim")
    assert "'TRIlong'" in line and "'r_radius'" in line and "arm.osim:" in line
    assert not (tmp_path / "out").exists()


def test_unknown_version_and_existing_output(tmp_path):
    bad = tmp_path / "old.osim"
    bad.write_text(require_data(ARM).read_text().replace('Version="40000"', 'Version="20302"', 1))
    result = run("import-osim", bad, "-o", tmp_path / "out")
    assert result.exit_code == 1 and "unsupported OpenSim document version 20302" in single_error_line(
        result, "import-osim")
    (tmp_path / "taken").mkdir()
    (tmp_path / "taken" / "mine.txt").write_text("keep")
    result = run("import-osim", ARM, "-o", tmp_path / "taken")
    assert result.exit_code == 2
    single_error_line(result, "import-osim")
    assert (tmp_path / "taken" / "mine.txt").read_text() == "keep"


@pytest.mark.parametrize(("text", "message"), [
    ("time\tknee\n0\t1\n", "no 'endheader' line"),
    ("endheader\ntime\tnothing_known\n0\t1\n", "no column names a coordinate"),
    ("endheader\ntime\tknee_angle_r\n0\t1\n0.1\n", "row has 1 values for 2 columns"),
    ("endheader\ntime\tknee_angle_r\n0\tnan\n", "not finite"),
    ("endheader\nknee_angle_r\ttime\n0\t1\n", "the first column must be 'time'"),
], ids=["no-header", "no-coordinate", "short-row", "nan", "no-time"])
def test_bad_motion_files_are_one_line(tmp_path, text, message):
    motion = tmp_path / "bad.mot"
    motion.write_text(text)
    result = run("import-osim", GAIT, "--motion", motion, "-o", tmp_path / "out")
    assert result.exit_code == 1
    line = single_error_line(result, "import-osim")
    assert message in line and "bad.mot" in line
    assert not (tmp_path / "out").exists()


def test_missing_file_and_fifo_are_refused(tmp_path):
    import os

    result = run("import-osim", tmp_path / "nope.osim", "-o", tmp_path / "out")
    assert result.exit_code == 2 and "not found" in single_error_line(result, "import-osim")
    fifo = tmp_path / "model.osim"
    os.mkfifo(fifo)  # a real FIFO without a writer: must be refused, not waited on
    result = run("import-osim", fifo, "-o", tmp_path / "out")
    assert result.exit_code == 1 and "FIFO" in single_error_line(result, "import-osim")
    assert not (tmp_path / "out").exists()
