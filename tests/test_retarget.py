"""Retargeting: onto other skeletons, feet on the ground, bones kept, errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from conftest import BVH_DIR
from vrz_cli.cli import cli
from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.import_bvh import ImportBvhOptions, import_bvh
from vrz_cli.hanim_skeleton import HanimSkeletonOptions, hanim_skeleton
from vrz_cli.retarget import RetargetOptions, retarget
from vrz_cli.core.skeleton import forward_kinematics
from vrz_cli.usd.stage import Asset
from vrz_cli.usd.skel import animation_in_skeleton_order, find_clip, find_skeleton_prim, read_animation, read_skeleton

WALKS = ["35_01_first210.bvh", "cmu16/16_23.bvh", "cmu16/16_27.bvh", "cmu16/16_34.bvh"]


@pytest.fixture(scope="module")
def assets(tmp_path_factory):
    folder = tmp_path_factory.mktemp("retarget")
    for name in ("35_17.bvh", "131_01.bvh", *WALKS):
        import_bvh(BVH_DIR / name, folder, ImportBvhOptions(skin=None))
    hanim_skeleton(folder / "loa1", HanimSkeletonOptions(loa=1, skin=None))
    hanim_skeleton(folder / "loa2", HanimSkeletonOptions(loa=2, skin=None))
    return folder


def _world(asset_path):
    asset = Asset.open(asset_path)
    skel_prim = find_skeleton_prim(asset)
    skeleton = read_skeleton(skel_prim)
    animation = read_animation(find_clip(asset, skel_prim, None))
    translations, rotations = animation_in_skeleton_order(animation, skeleton.joint_paths(), skeleton)
    hanim = list(skel_prim.GetAttribute("hanim:joints").Get())
    return skeleton, hanim, forward_kinematics(skeleton.parents, rotations, translations)[1]


@pytest.mark.parametrize("walk", WALKS)
def test_foot_slip_after_cleanup_on_walks(walk, assets, tmp_path):
    stem = walk.rsplit("/", 1)[-1][:-4]
    result = retarget(assets / stem, assets / "loa1", tmp_path / "out", RetargetOptions(report=True))
    clip = result.report["clips"][0]
    assert set(clip["foot_slip"]) == {"left", "right"}, "both feet detected and measured"
    for side, slip in clip["foot_slip"].items():
        assert slip["contact_frames"] > 10, f"{side}: no contacts detected"
        assert slip["target_after_mps"] <= max(0.02, 0.2 * slip["source_mps"]), (side, slip)
    assert clip["bone_length_error_m"] < 1e-9
    saved = json.loads((tmp_path / "out" / "retarget-report.json").read_text())
    assert saved["clips"][0]["clip"] == clip["clip"]


def test_same_topology_reproduces_bone_directions(assets, tmp_path):
    """CMU 35_17 onto the 3dsMax-release skeleton (different names and offsets, same layout)."""
    out = tmp_path / "out"
    result = retarget(assets / "35_17", assets / "131_01", out, RetargetOptions(cleanup=False))
    source, source_hanim, source_positions = _world(assets / "35_17" / "35_17.usda")
    # The T-pose frame 0 is left out (core/calibration.py): target frame f is source frame f + 1.
    assert result.report["clips"][0]["calibration_frames_skipped"] == 1
    source_positions = source_positions[1:]
    target, target_hanim, target_positions = _world(out)
    for parent, child in [("l_shoulder", "l_elbow"), ("l_elbow", "l_radiocarpal"), ("r_hip", "r_knee"), ("r_knee", "r_talocrural")]:
        a = source_positions[:, source_hanim.index(child)] - source_positions[:, source_hanim.index(parent)]
        b = target_positions[:, target_hanim.index(child)] - target_positions[:, target_hanim.index(parent)]
        cosine = np.sum(a * b, axis=1) / np.linalg.norm(a, axis=1) / np.linalg.norm(b, axis=1)
        assert np.degrees(np.arccos(np.clip(cosine, -1, 1))).max() < 0.5, (parent, child)


def test_different_topology_and_rest_pose(assets, tmp_path):
    """CMU (31 joints, T-pose) onto H-Anim LOA-2 (71 joints, arms down): mapped bones follow the source."""
    out = tmp_path / "out"
    result = retarget(assets / "35_17", assets / "loa2", out, RetargetOptions(cleanup=False, report=True))
    clip = result.report["clips"][0]
    assert len(clip["unmapped_target_joints"]) > 30, "LOA-2 fingers and vertebrae have no CMU partner"
    source, source_hanim, source_positions = _world(assets / "35_17" / "35_17.usda")
    source_positions = source_positions[clip["calibration_frames_skipped"]:]
    target, target_hanim, target_positions = _world(out)
    frames = np.arange(0, source_positions.shape[0], 2)
    for parent, child in [("l_shoulder", "l_elbow"), ("l_knee", "l_talocrural")]:
        a = source_positions[frames, source_hanim.index(child)] - source_positions[frames, source_hanim.index(parent)]
        b = target_positions[: len(frames), target_hanim.index(child)] - target_positions[: len(frames), target_hanim.index(parent)]
        cosine = np.sum(a * b, axis=1) / np.linalg.norm(a, axis=1) / np.linalg.norm(b, axis=1)
        assert np.degrees(np.arccos(np.clip(cosine, -1, 1))).max() < 1.0
    assert target_positions.shape[0] == len(frames), "120 fps source resampled to the reference's 60"


def test_cli_retarget_writes_validated_asset_and_glb(assets, tmp_path):
    out = tmp_path / "walk_on_loa1"
    runner = CliRunner()
    result = runner.invoke(cli, ["retarget", str(assets / "35_01_first210"), "--to", str(assets / "loa1"), "-o", str(out), "--report"])
    assert result.exit_code == 0, result.stderr
    assert "foot slip during contact" in result.stdout and "unmapped target joints" in result.stdout
    assert runner.invoke(cli, ["validate", str(out)]).exit_code == 0
    glb = tmp_path / "walk.glb"
    assert runner.invoke(cli, ["export-gltf", str(out), "-o", str(glb)]).exit_code == 0
    from pxr import Usd

    stage = Usd.Stage.Open(str(Asset.resolve_root(out)))
    clip = next(p for p in stage.Traverse() if p.GetTypeName() == "SkelAnimation")
    contacts = clip.GetAttribute("vrz:contact:left")
    assert contacts and len(contacts.GetTimeSamples()) == len(clip.GetAttribute("rotations").GetTimeSamples())


def test_errors(assets, tmp_path):
    with pytest.raises(UsageError):
        retarget(assets / "35_17", assets / "loa1", assets / "loa1")
    mapping = tmp_path / "map.toml"
    mapping.write_text('[joints]\n"humanoid_root" = "Hips"\n"l_hip" = "NoSuchJoint"\n')
    with pytest.raises(BadDataError) as raised:
        retarget(assets / "35_17", assets / "loa1", tmp_path / "a", RetargetOptions(mapping_file=str(mapping)))
    assert "NoSuchJoint" in str(raised.value) and ":3" in str(raised.value)
    assert not (tmp_path / "a").exists()
    from pxr import Usd, Vt

    # A target whose joints carry no H-Anim names shares nothing with the source.
    stripped = tmp_path / "stripped"
    import shutil

    shutil.copytree(assets / "loa1", stripped)
    stage = Usd.Stage.Open(str(stripped / "loa1.usda"))
    skel = next(p for p in stage.Traverse() if p.GetTypeName() == "Skeleton")
    stage.SetEditTarget(Usd.EditTarget(stage.GetLayerStack()[-1]))
    skel.GetAttribute("hanim:joints").Set(Vt.TokenArray([""] * 18))
    stage.GetEditTarget().GetLayer().Save()
    with pytest.raises(BadDataError, match="no joints in common"):
        retarget(assets / "35_17", stripped, tmp_path / "b")
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(UsageError):
        retarget(assets / "35_17", empty, tmp_path / "c")


@pytest.mark.parametrize("character", ["valid/Asian_F_1_Casual.glb", "vrm/cryptovoxels.vrm", "vrm/debug_robot.vrm",
                                       "vrm/modifier_shapekey_vrm0.vrm"])
def test_walk_onto_glTF_and_VRM_characters(character, assets, tmp_path):
    from support.gltf_tools import assert_valid_glb
    from vrz_cli.export_gltf import ExportGltfOptions, export_gltf
    from vrz_cli.import_character import import_character

    from conftest import SHARED_DATA

    target = tmp_path / "character"
    import_character(SHARED_DATA / "gltf" / character, target)
    out = tmp_path / "out"
    result = retarget(assets / "35_01_first210", target, out, RetargetOptions(report=True))
    clip = result.report["clips"][0]
    assert clip["bone_length_error_m"] < 1e-6
    assert set(clip["foot_slip"]) == {"left", "right"}, "both feet detected and measured"
    for side, slip in clip["foot_slip"].items():
        assert slip["target_after_mps"] <= max(0.02, 0.2 * slip["source_mps"]), (side, slip)
    glb = tmp_path / "playing.glb"
    exported = export_gltf(out, glb, ExportGltfOptions(clip=result.clips[0], validate=False))
    report, loaded = assert_valid_glb(glb)
    assert report.errors == 0 and exported.animations == 1 and loaded["animations"] == 1


def test_cesium_man_with_the_shipped_naming_map(assets, tmp_path):
    """Cesium Man's joints are unnamed; samples/maps/CesiumMan.toml gives them H-Anim names on import."""
    from conftest import REPO
    from vrz_cli.import_character import ImportCharacterOptions, import_character

    target = tmp_path / "cesium"
    import_character(REPO / "samples" / "gltf" / "CesiumMan.glb", target,
                     ImportCharacterOptions(mapping_file=str(REPO / "samples" / "maps" / "CesiumMan.toml")))
    result = retarget(assets / "35_01_first210", target, tmp_path / "out", RetargetOptions(report=True))
    clip = result.report["clips"][0]
    assert clip["unmapped_target_joints"] == ["node12"]
    assert set(clip["foot_slip"]) == {"left", "right"}, "both feet detected and measured"
    for side, slip in clip["foot_slip"].items():
        assert slip["target_after_mps"] <= max(0.02, 0.2 * slip["source_mps"]), (side, slip)


def test_bad_sources_and_targets(assets, tmp_path):
    from pxr import Sdf, Usd, UsdSkel

    from vrz_cli.usd.stage import StageSettings

    with Asset.create(tmp_path / "bare", StageSettings()):
        pass
    with pytest.raises(BadDataError, match="no skeleton"):
        retarget(assets / "35_17", tmp_path / "bare", tmp_path / "a")

    def broken_copy(name, edit):
        import shutil

        folder = tmp_path / name
        shutil.copytree(assets / "35_17", folder)
        stage = Usd.Stage.Open(str(Asset.resolve_root(folder)))
        motion_layer = next(layer for layer in stage.GetLayerStack() if Path(layer.identifier).stem == "motion")
        stage.SetEditTarget(Usd.EditTarget(motion_layer))
        clip = next(p for p in stage.Traverse() if p.IsA(UsdSkel.Animation))
        edit(UsdSkel.Animation(clip))
        motion_layer.Save()
        return folder

    def clear_samples(animation):
        for attribute in (animation.GetRotationsAttr(), animation.GetTranslationsAttr()):
            attribute.Clear()

    def poison(animation):
        values = list(animation.GetTranslationsAttr().Get(3))
        values[2] = (float("nan"), 0.0, 0.0)
        animation.GetTranslationsAttr().Set(values, 3.0)

    with pytest.raises(BadDataError, match="zero frames"):
        retarget(broken_copy("empty_clip", clear_samples), assets / "loa1", tmp_path / "b")
    with pytest.raises(BadDataError, match="NaN"):
        retarget(broken_copy("nan_clip", poison), assets / "loa1", tmp_path / "c")
    assert not any((tmp_path / name).exists() for name in ("a", "b", "c"))
