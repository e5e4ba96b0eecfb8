"""``vrz track`` and ``vrz track simulate`` end to end: real mocap, real assets, real USD; bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest

from conftest import BVH_DIR, REPO
from support.cli_tools import run, single_error_line
from vrz_cli.core import tracking as engine
from vrz_cli.core.skeleton import forward_kinematics
from vrz_cli.import_bvh import ImportBvhOptions, import_bvh
from vrz_cli.io.sensor_stream import read_truth
from vrz_cli.track import TrackOptions, track_stream
from vrz_cli.usd.skel import find_skeleton_prim, read_animation
from vrz_cli.usd.stage import Asset
from vrz_cli.usd.tracking import read_sensor_states

MAP = REPO / "samples" / "tracking" / "sensors.toml"
BANDAI_MAP = REPO / "samples" / "tracking" / "bandai-hanim.toml"
WALK = REPO / "samples" / "bvh" / "walk_35_01.bvh"
BANDAI = BVH_DIR / "bandai1" / "dataset-1_bye_happy_001.bvh"


@pytest.fixture(scope="module")
def walk(tmp_path_factory):
    folder = tmp_path_factory.mktemp("track")
    asset = import_bvh(WALK, folder / "assets", ImportBvhOptions(skin=None)).asset_path.parent
    result = run("track", "simulate", WALK, "--map", MAP, "-o", folder / "walk.csv", "--seed", 2)
    assert result.exit_code == 0, result.output + result.stderr
    clean = run("track", "simulate", WALK, "--map", MAP, "-o", folder / "clean.jsonl", "--clean")
    assert clean.exit_code == 0, clean.stderr
    return folder, asset


def test_simulate_writes_a_stream_and_its_ground_truth(walk):
    folder, _ = walk
    text = (folder / "walk.csv").read_text()
    assert "time,sensor,qw,qx,qy,qz,px,py,pz,valid,calibration" in text
    assert ",0,0\n" in text                      # drop-outs flagged invalid
    truth = read_truth(folder / "walk.truth.npz")
    assert truth["world"].shape[1] == len(truth["hanim_joints"]) == 31
    assert "skullbase" in [str(name) for name in truth["hanim_joints"]]


def test_tracking_a_clean_stream_reproduces_the_ground_truth(walk, tmp_path):
    folder, asset = walk
    result = track_stream(folder / "clean.jsonl", asset, MAP, tmp_path / "out", TrackOptions(report=True))
    truth = result.report["truth"]
    assert truth["max_degrees"] < 1e-4
    assert result.report["jumps_per_minute"] == 0.0
    assert set(result.filled) == {"LeftUpLeg", "LeftLeg", "LeftFoot", "RightUpLeg", "RightLeg", "RightFoot"}
    assert "Head" in result.tracked and "Hips" in result.tracked and "LeftHand" in result.held
    report = json.loads((tmp_path / "out" / "track-report.json").read_text())
    assert report["sensors"]["head"]["time_fraction"]["valid"] == 1.0


def test_the_tracked_clip_and_sensor_states_are_in_the_motion_layer(walk, tmp_path):
    from pxr import UsdSkel

    folder, asset = walk
    result = run("track", folder / "walk.csv", "--to", asset, "--map", MAP, "-o", tmp_path / "out",
                 "--recovery", "damped", "--reacquire", "6", "--report")
    assert result.exit_code == 0, result.stderr
    assert "jumps per minute" in result.output and "sacroiliac: no valid data" in result.output
    opened = Asset.open(tmp_path / "out")
    stage = opened.stage
    animation = stage.GetPrimAtPath(f"{opened.default_prim.GetPath()}/Motion/tracked")
    assert animation.IsA(UsdSkel.Animation)
    # Written into the motion layer, bound to the skeleton.
    motion_layer = opened.layer("motion")
    assert motion_layer.GetPrimAtPath(animation.GetPath())
    skel = find_skeleton_prim(opened)
    assert UsdSkel.BindingAPI(skel).GetAnimationSourceRel().GetTargets()[0] == animation.GetPath()
    sensors, samples = read_sensor_states(animation)
    assert sensors == ["head", "pelvis_front", "pelvis_back", "back", "l_upperarm", "r_upperarm", "l_forearm",
                       "r_forearm"]
    assert samples[0][0] == 0.0 and len(samples) > 1
    assert {state for _, states in samples for state in states} <= {"valid", "unstable", "invalid"}
    assert "invalid" in {state for _, states in samples for state in states}
    data = read_animation(animation)
    assert data["rotations"].shape[0] == len(data["times"]) > 100
    # The imported clip is still there beside the new one.
    clips = [prim.GetName() for prim in stage.Traverse() if prim.IsA(UsdSkel.Animation)]
    assert sorted(clips) == ["tracked", "walk_35_01"]
    report = json.loads((tmp_path / "out" / "track-report.json").read_text())
    assert report["options"]["recovery"] == "damped" and "lag_ms" in report["truth"]
    assert report["jumps_per_minute"] < report["raw_jumps_per_minute"]


def test_tracking_a_bandai_clip_with_the_joint_map(tmp_path):
    asset = import_bvh(BANDAI, tmp_path / "assets", ImportBvhOptions(skin=None, mapping_file=str(BANDAI_MAP))).asset_path.parent
    stream = tmp_path / "bye.csv"
    result = run("track", "simulate", BANDAI, "--joint-map", BANDAI_MAP, "--map", MAP, "-o", stream, "--clean")
    assert result.exit_code == 0, result.stderr
    tracked = track_stream(stream, asset, MAP, tmp_path / "out")
    assert tracked.report["truth"]["max_degrees"] < 1e-4
    assert "Chest" in tracked.tracked          # vt1 on this skeleton


def test_an_existing_output_is_refused_and_kept(walk, tmp_path):
    folder, asset = walk
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "mine.txt").write_text("keep")
    result = run("track", folder / "walk.csv", "--to", asset, "--map", MAP, "-o", tmp_path / "out")
    assert result.exit_code == 2
    single_error_line(result, "track")
    assert (tmp_path / "out" / "mine.txt").read_text() == "keep"


def test_a_map_with_joints_the_skeleton_lacks_is_one_error_listing_them(walk, tmp_path):
    folder, asset = walk
    bad_map = tmp_path / "m.toml"
    bad_map.write_text(MAP.read_text().replace('joint = ["vt1", "vt6"]', 'joint = "vt1"')
                       .replace('joint = "l_elbow"', 'joint = "vc7"'))
    result = run("track", folder / "walk.csv", "--to", asset, "--map", bad_map, "-o", tmp_path / "out")
    assert result.exit_code == 1
    line = single_error_line(result, "track")
    assert "back → vt1" in line and "l_forearm → vc7" in line
    assert not (tmp_path / "out").exists()


def test_a_bad_stream_is_one_error_with_its_line_and_nothing_written(walk, tmp_path):
    folder, asset = walk
    lines = (folder / "walk.csv").read_text().splitlines()
    lines[20] = lines[20].replace(lines[20].split(",")[1], "ghost", 1)
    bad = tmp_path / "bad.csv"
    bad.write_text("\n".join(lines) + "\n")
    result = run("track", bad, "--to", asset, "--map", MAP, "-o", tmp_path / "out")
    assert result.exit_code == 1
    line = single_error_line(result, "track")
    assert "unknown sensor id 'ghost'" in line and line.endswith("bad.csv:21)")
    assert not (tmp_path / "out").exists()


def test_bad_options_are_usage_errors(walk, tmp_path):
    folder, asset = walk
    result = run("track", folder / "walk.csv", "--to", asset, "--map", MAP, "-o", tmp_path / "out", "--rho", "0")
    assert result.exit_code == 2
    result = run("track", "simulate", WALK, "--map", MAP, "-o", tmp_path / "s.txt")
    assert result.exit_code == 2 and "must be .csv" in single_error_line(result, "track simulate")
    result = run("track", "simulate", WALK, "--map", MAP, "-o", folder / "walk.csv")
    assert result.exit_code == 2 and "--force" in single_error_line(result, "track simulate")


def test_the_tracked_world_rotations_match_the_formula(walk, tmp_path):
    # The clip as stored (float32, resampled to the asset's 120 Hz) against the truth at the stream's frames.
    folder, asset = walk
    result = track_stream(folder / "clean.jsonl", asset, MAP, tmp_path / "out")
    opened = Asset.open(result.asset_path)
    animation = opened.stage.GetPrimAtPath(f"{opened.default_prim.GetPath()}/Motion/tracked")
    data = read_animation(animation)
    truth = read_truth(folder / "clean.truth.npz")
    skeleton_prim = find_skeleton_prim(opened)
    from vrz_cli.usd.skel import read_skeleton

    skeleton = read_skeleton(skeleton_prim)
    world, _ = forward_kinematics(skeleton.parents, data["rotations"][::2], data["translations"][::2])
    head = list(skeleton.joint_names).index("Head")
    count = min(len(world), len(truth["world"]))
    error = engine.rotation_angle(world[:count, head], truth["world"][:count, head])
    assert float(np.max(error)) < 1e-5


def test_a_truth_of_another_skeleton_is_skipped_beside_the_stream_and_refused_when_named(walk, tmp_path, caplog):
    folder, _ = walk
    other = import_bvh(BANDAI, tmp_path / "assets", ImportBvhOptions(skin=None, mapping_file=str(BANDAI_MAP))).asset_path.parent
    with caplog.at_level("WARNING", logger="vrz_cli"):
        result = track_stream(folder / "walk.csv", other, MAP, tmp_path / "out")
    assert "truth" not in result.report and "another skeleton" in caplog.text
    named = run("track", folder / "walk.csv", "--to", other, "--map", MAP, "-o", tmp_path / "out2",
                "--truth", folder / "walk.truth.npz")
    assert named.exit_code == 1 and "another skeleton" in single_error_line(named, "track")
    assert not (tmp_path / "out2").exists()
