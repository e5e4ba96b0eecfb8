"""CMU's T-pose frames through the steps: import-bvh reports (and on request drops) them; retarget, build-graph
and the demo leave them out unless asked to keep them. A file may hold the pose for a segment (16_23: frames 0–3,
the right arm out) or frame 0 alone (16_27). The detection itself: tests/core/test_calibration.py."""

from __future__ import annotations

import json

import numpy as np
import pytest
from pxr import UsdSkel

from conftest import BVH_DIR
from support.cli_tools import run
from vrz_cli.build_graph import BuildGraphOptions, build_graph
from vrz_cli.core.calibration import calibration_frames
from vrz_cli.core.skeleton import forward_kinematics
from vrz_cli.demo import run_demo
from vrz_cli.hanim_skeleton import HanimSkeletonOptions, hanim_skeleton
from vrz_cli.import_bvh import ImportBvhOptions, add_bvh_clip, import_bvh
from vrz_cli.retarget import RetargetOptions, retarget
from vrz_cli.usd.skel import animation_in_skeleton_order, find_clip, find_skeleton_prim, read_animation, read_skeleton
from vrz_cli.usd.stage import Asset

WALK = BVH_DIR / "cmu16" / "16_27.bvh"
HELD = BVH_DIR / "cmu16" / "16_23.bvh"  # the right arm held out (T-pose) through frame 3


def _clip(asset_path, clip=None):
    """(translations, rotations, skeleton) of a clip of an asset, in skeleton order."""
    asset = Asset.open(asset_path)
    skel_prim = find_skeleton_prim(asset)
    skeleton = read_skeleton(skel_prim)
    translations, rotations = animation_in_skeleton_order(read_animation(find_clip(asset, skel_prim, clip)),
                                                          skeleton.joint_paths(), skeleton)
    return translations, rotations, skeleton


@pytest.fixture(scope="module")
def imported(tmp_path_factory):
    folder = tmp_path_factory.mktemp("calibration")
    kept = import_bvh(WALK, folder / "kept", ImportBvhOptions(skin=None))
    dropped = import_bvh(WALK, folder / "dropped", ImportBvhOptions(skin=None, drop_calibration_frame=True))
    hanim_skeleton(folder / "loa1", HanimSkeletonOptions(loa=1, skin=None))
    return folder, kept, dropped


def test_import_reports_and_drops_on_request(imported, caplog):
    folder, kept, dropped = imported
    assert kept.calibration_frame == "kept" and dropped.calibration_frame == "dropped"
    assert kept.frames == 244 and dropped.frames == 243
    assert "calibration frame 0 kept" in kept.summary_lines()[0]
    assert "calibration frame 0 dropped" in dropped.summary_lines()[0]
    kept_t, kept_r, _ = _clip(kept.asset_path)
    dropped_t, dropped_r, _ = _clip(dropped.asset_path)
    assert np.array_equal(dropped_r, kept_r[1:]) and np.array_equal(dropped_t, kept_t[1:])
    assert calibration_frames(kept_r) == 1 and calibration_frames(dropped_r) == 0


def test_a_file_without_one_says_nothing(tmp_path):
    result = import_bvh(BVH_DIR / "131_03.bvh", tmp_path, ImportBvhOptions(skin=None, drop_calibration_frame=True))
    assert result.calibration_frame == "" and "calibration" not in result.summary_lines()[0]
    assert result.frames == 1102


def test_cli_summary_log_and_manifest(tmp_path):
    result = run("import-bvh", WALK, BVH_DIR / "131_03.bvh", "-o", tmp_path / "out", "--skin", "none")
    assert result.exit_code == 0, result.stderr
    assert "(244 frames, 2.03 s, cmu-mb; calibration frame 0 kept)" in result.stdout
    assert "frame 0 is a calibration pose (74% of the moving joints at rest" in result.stderr
    records = {record["input"].rsplit("/", 1)[-1]: record
               for record in map(json.loads, (tmp_path / "out" / "manifest.jsonl").read_text().splitlines())}
    assert records["16_27.bvh"]["calibration_frame"] == "kept" and "calibration_frame" not in records["131_03.bvh"]
    dropped = run("import-bvh", WALK, "-o", tmp_path / "dropped", "--skin", "none", "--drop-calibration-frame")
    assert dropped.exit_code == 0 and "(243 frames, 2.02 s, cmu-mb; calibration frame 0 dropped)" in dropped.stdout


def test_clips_added_into_an_asset_are_dropped_too(tmp_path):
    library = import_bvh(BVH_DIR / "cmu16" / "16_23.bvh", tmp_path, ImportBvhOptions(skin=None, drop_calibration_frame=True))
    added = add_bvh_clip(WALK, library.asset_path, ImportBvhOptions(drop_calibration_frame=True))
    assert added.calibration_frame == "dropped" and added.frames == 243
    assert "calibration frame 0 dropped" in added.summary_lines()[0]
    _, rotations, _ = _clip(library.asset_path, added.clip)
    assert rotations.shape[0] == 243 and calibration_frames(rotations) == 0


def test_retarget_leaves_it_out_unless_kept(imported, tmp_path):
    folder, kept, dropped = imported
    skipped = retarget(folder / "kept" / "16_27", folder / "loa1", tmp_path / "skipped")
    kept_too = retarget(folder / "kept" / "16_27", folder / "loa1", tmp_path / "kept",
                        RetargetOptions(keep_calibration_frame=True))
    retarget(folder / "dropped" / "16_27", folder / "loa1", tmp_path / "clean")
    assert skipped.report["clips"][0]["calibration_frames_skipped"] == 1
    assert kept_too.report["clips"][0]["calibration_frames_skipped"] == 0
    assert "; calibration frame 0 left out)" in skipped.summary_lines()[0]
    assert "calibration" not in kept_too.summary_lines()[0]
    # Skipping at retarget time is the same as dropping at import.
    skipped_t, skipped_r, skeleton = _clip(tmp_path / "skipped")
    clean_t, clean_r, _ = _clip(tmp_path / "clean")
    assert np.allclose(skipped_t, clean_t, atol=1e-6) and np.allclose(skipped_r, clean_r, atol=1e-6)
    kept_t, kept_r, _ = _clip(tmp_path / "kept")
    # The start of each: the hands leave a T-pose at tens of m/s only when it is kept.
    hands = [skeleton.joint_names.index(name) for name in skeleton.joint_names if "wrist" in name.lower() or "radiocarpal" in name]
    hands = hands or list(range(skeleton.joint_count))

    def start_speed(translations, rotations):
        _, positions = forward_kinematics(skeleton.parents, rotations, translations)
        return float(np.linalg.norm(positions[1, hands] - positions[0, hands], axis=-1).max() * 60.0)

    assert start_speed(kept_t, kept_r) > 15.0 > 5.0 > start_speed(skipped_t, skipped_r)


def test_retarget_cli_keep_flag(imported, tmp_path):
    folder, _, _ = imported
    result = run("retarget", folder / "kept" / "16_27", "--to", folder / "loa1", "-o", tmp_path / "out", "--keep-calibration-frame")
    assert result.exit_code == 0, result.stderr
    assert "calibration frame 0 left out" not in result.stdout


def test_build_graph_keep_option(imported, tmp_path):
    folder, _, _ = imported
    left_out = build_graph([folder / "kept" / "16_27"], tmp_path / "left_out", BuildGraphOptions(cycle=True, threshold=3.0))
    kept = build_graph([folder / "kept" / "16_27"], tmp_path / "kept", BuildGraphOptions(cycle=True, threshold=3.0, keep_calibration_frame=True))
    assert left_out.dropped_frames == (1,) and kept.dropped_frames == (0,)
    assert "calibration frame 0 left out" in "\n".join(left_out.summary_lines())
    cli = run("build-graph", folder / "kept" / "16_27", "--cycle", "--threshold", "3", "--keep-calibration-frame", "-o", tmp_path / "cli")
    assert cli.exit_code == 0, cli.stderr
    assert "calibration frame 0 left out" not in cli.stdout


def test_the_demo_shows_no_t_pose_and_cesium_man_walking(tmp_path):
    report = run_demo(tmp_path / "demo", validate=False)
    assert not report.failed
    text = "\n".join(report.lines)
    assert "(walk: 19 animations merged)" in text and "209 frames at 120 fps" in text
    # Every clip the demo wrote (the CMU walks, their retargets, the graph library, the synthesised walk).
    checked = 0
    for folder in sorted(path for path in (tmp_path / "demo").iterdir() if (path / f"{path.name}.usda").is_file()):
        stage = Asset.open(folder).stage
        for prim in (prim for prim in stage.Traverse() if prim.IsA(UsdSkel.Animation)):
            assert calibration_frames(read_animation(prim)["rotations"]) == 0, (folder.name, prim.GetName())
            checked += 1
    assert checked >= 6
    stage = Asset.open(tmp_path / "demo" / "CesiumMan").stage
    skel = next(prim for prim in stage.Traverse() if prim.IsA(UsdSkel.Skeleton))
    assert [path.name for path in UsdSkel.BindingAPI(skel).GetAnimationSourceRel().GetTargets()] == ["walk"]


@pytest.fixture(scope="module")
def held(tmp_path_factory):
    folder = tmp_path_factory.mktemp("held")
    kept = import_bvh(HELD, folder / "kept", ImportBvhOptions(skin=None))
    dropped = import_bvh(HELD, folder / "dropped", ImportBvhOptions(skin=None, drop_calibration_frame=True))
    hanim_skeleton(folder / "loa1", HanimSkeletonOptions(loa=1, skin=None))
    return folder, kept, dropped


def test_a_held_segment_is_reported_and_dropped_whole(held):
    folder, kept, dropped = held
    assert kept.calibration_frames == dropped.calibration_frames == 4
    assert kept.frames == 300 and dropped.frames == 296
    assert "calibration frames 0–3 kept" in kept.summary_lines()[0]
    assert "calibration frames 0–3 dropped" in dropped.summary_lines()[0]
    kept_t, kept_r, skeleton = _clip(kept.asset_path)
    dropped_t, dropped_r, _ = _clip(dropped.asset_path)
    assert np.array_equal(dropped_r, kept_r[4:]) and np.array_equal(dropped_t, kept_t[4:])
    assert calibration_frames(kept_r, skeleton.rest_rotations) == 4 and calibration_frames(dropped_r, skeleton.rest_rotations) == 0


def test_no_calibration_means_zero_frames(tmp_path):
    for name in ("131_01.bvh", "sinusoidal.bvh"):
        result = import_bvh(BVH_DIR / name, tmp_path / name, ImportBvhOptions(skin=None, drop_calibration_frame=True))
        assert result.calibration_frame == "" and result.calibration_frames == 0
        assert "; calibration" not in result.summary_lines()[0]


def test_cli_and_manifest_name_the_segment(tmp_path):
    result = run("import-bvh", HELD, WALK, "-o", tmp_path / "out", "--skin", "none", "--drop-calibration-frame")
    assert result.exit_code == 0, result.stderr
    assert "(296 frames, 2.47 s, cmu-mb; calibration frames 0–3 dropped)" in result.stdout
    assert "(243 frames, 2.02 s, cmu-mb; calibration frame 0 dropped)" in result.stdout
    assert "frames 0–3 are a calibration pose" in result.stderr and "leaves by 88.3° at frame 4" in result.stderr
    records = {record["input"].rsplit("/", 1)[-1]: record
               for record in map(json.loads, (tmp_path / "out" / "manifest.jsonl").read_text().splitlines())}
    assert records["16_23.bvh"]["calibration_frame"] == records["16_27.bvh"]["calibration_frame"] == "dropped"
    # The length is recorded when the segment runs past frame 0 (manifests of frame-0-only files read as before).
    assert records["16_23.bvh"]["calibration_frames"] == 4 and "calibration_frames" not in records["16_27.bvh"]


def test_retarget_leaves_the_whole_segment_out(held, tmp_path):
    folder, kept, _ = held
    skipped = retarget(folder / "kept" / "16_23", folder / "loa1", tmp_path / "skipped")
    kept_too = retarget(folder / "kept" / "16_23", folder / "loa1", tmp_path / "kept", RetargetOptions(keep_calibration_frame=True))
    retarget(folder / "dropped" / "16_23", folder / "loa1", tmp_path / "clean")
    assert skipped.report["clips"][0]["calibration_frames_skipped"] == 4
    assert "; calibration frames 0–3 left out)" in skipped.summary_lines()[0]
    assert "calibration" not in kept_too.summary_lines()[0]
    skipped_t, skipped_r, skeleton = _clip(tmp_path / "skipped")
    clean_t, clean_r, _ = _clip(tmp_path / "clean")
    assert np.allclose(skipped_t, clean_t, atol=1e-6) and np.allclose(skipped_r, clean_r, atol=1e-6)
    kept_t, kept_r, _ = _clip(tmp_path / "kept")
    # The right wrist: with the segment kept, the arm drops from the T-pose in one step; without it, the clip starts walking.
    wrist = skeleton.joint_names.index(next(name for name in skeleton.joint_names if "r_radiocarpal" in name or name == "r_wrist"))

    def fastest_start(translations, rotations, frames):
        _, positions = forward_kinematics(skeleton.parents, rotations[:frames], translations[:frames])
        return float(np.linalg.norm(np.diff(positions[:, wrist], axis=0), axis=-1).max() * 60.0)

    assert fastest_start(kept_t, kept_r, 6) > 15.0 > 5.0 > fastest_start(skipped_t, skipped_r, 6)


def test_build_graph_leaves_the_segment_out(held, tmp_path):
    folder, _, _ = held
    built = build_graph([folder / "kept" / "16_23"], tmp_path / "library", BuildGraphOptions(cycle=True, threshold=3.0))
    assert built.dropped_frames == (4,)
    assert "calibration frames 0–3 left out" in "\n".join(built.summary_lines())
