"""``vrz map``, structural naming on import, and retarget between recognised humanoids without --map."""

from __future__ import annotations

import logging

import pytest
from click.testing import CliRunner

from conftest import BVH_DIR, SHARED_DATA
from vrz_cli import hanim
from vrz_cli.cli import cli
from vrz_cli.import_bvh import ImportBvhOptions, import_bvh
from vrz_cli.import_character import import_character
from vrz_cli.hanim_skeleton import HanimSkeletonOptions, hanim_skeleton
from vrz_cli.retarget import RetargetOptions, retarget
from vrz_cli.usd.stage import Asset
from vrz_cli.usd.skel import find_skeleton_prim

BANDAI = BVH_DIR / "bandai1" / "dataset-1_walk_normal_001.bvh"
VRM = SHARED_DATA / "gltf" / "vrm"


def run(*args):
    return CliRunner().invoke(cli, [str(arg) for arg in args])


def test_map_writes_a_reviewable_file_that_loads_as_a_mapping(tmp_path):
    out = tmp_path / "bandai.toml"
    result = run("map", BANDAI, "-o", out)
    assert result.exit_code == 0, result.output
    text = out.read_text()
    assert '"UpperLeg_L" = "l_hip"' in text and "# 0." in text and "joint_Root" in text
    mapping = hanim.load_mapping_file(out)
    names = ["joint_Root", "Hips", "UpperLeg_L", "Foot_R"]
    assert hanim.map_joint_names(names, mapping) == ("", "humanoid_root", "l_hip", "r_talocrural")
    check = run("map", "--check", out, BVH_DIR / "bandai1" / "dataset-1_bow_sad_001.bvh")
    assert check.exit_code == 0, check.output
    assert "unmapped joints (1): joint_Root" in check.output
    assert "disagreements with the structure (0)" in check.output


def test_map_loa1_and_base(tmp_path):
    result = run("map", BVH_DIR / "35_17.bvh", "-o", tmp_path / "a.toml", "--loa", "1", "--base", "cmu-mb")
    assert result.exit_code == 0, result.output
    text = (tmp_path / "a.toml").read_text()
    assert 'base = "cmu-mb"' in text and "from preset cmu-mb (agrees)" in text
    assert "vl1" not in text.split("[joints]")[1].replace("# ", "#").split("#")[0]
    hanim.load_mapping_file(tmp_path / "a.toml")


def test_check_reports_a_swapped_mapping(tmp_path):
    swapped = tmp_path / "swapped.toml"
    swapped.write_text('base = "cmu-mb"\n[joints]\nLeftUpLeg = "r_hip"\nRightUpLeg = "l_hip"\n')
    result = run("map", "--check", swapped, BVH_DIR / "35_17.bvh")
    assert result.exit_code == 0, result.output
    assert "left/right swapped" in result.output


@pytest.mark.parametrize("name", ["khronos/Fox.glb", "khronos/RiggedSimple_blender42.glb"])
def test_map_refuses_non_humanoids_and_writes_nothing(tmp_path, name):
    out = tmp_path / "x.toml"
    result = run("map", SHARED_DATA / "gltf" / name, "-o", out)
    assert result.exit_code == 1
    assert "error: not recognised as a humanoid: " in result.output
    assert "Traceback" not in result.output and not out.exists()


def test_map_degenerate_bvh(tmp_path):
    bvh = tmp_path / "zero.bvh"
    bvh.write_text("HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 3 Xrotation Yrotation Zrotation\n"
                   " JOINT b\n {\n  OFFSET 0 0 0\n  CHANNELS 3 Xrotation Yrotation Zrotation\n"
                   "  End Site\n  {\n   OFFSET 0 0 0\n  }\n }\n JOINT c\n {\n  OFFSET 0 0 0\n"
                   "  CHANNELS 3 Xrotation Yrotation Zrotation\n  End Site\n  {\n   OFFSET 0 0 0\n  }\n }\n}\n"
                   "MOTION\nFrames: 1\nFrame Time: 0.04\n0 0 0 0 0 0 0 0 0\n")
    result = run("map", bvh, "-o", tmp_path / "z.toml")
    assert result.exit_code == 1, result.output
    assert "not recognised as a humanoid: " in result.output


def test_map_output_exists_is_usage(tmp_path):
    out = tmp_path / "m.toml"
    out.write_text("")
    assert run("map", BANDAI, "-o", out).exit_code == 2
    assert run("map", BANDAI, "-o", out, "--force").exit_code == 0


@pytest.fixture(scope="module")
def assets(tmp_path_factory):
    folder = tmp_path_factory.mktemp("recognised")
    import_bvh(BANDAI, folder, ImportBvhOptions(skin=None))
    import_bvh(BVH_DIR / "131_01.bvh", folder, ImportBvhOptions(skin=None))
    for name in ("cryptovoxels", "debug_robot"):
        import_character(VRM / f"{name}.vrm", folder / name)
    import_character(SHARED_DATA / "gltf" / "khronos" / "Fox.glb", folder / "fox")
    hanim_skeleton(folder / "loa1", HanimSkeletonOptions(loa=1, skin=None))
    return folder


def test_import_records_structural_names(assets):
    asset = Asset.open(assets / BANDAI.stem)
    prim = find_skeleton_prim(asset)
    assert prim.GetAttribute("hanim:convention").Get() == "structure"
    names = list(prim.GetAttribute("hanim:joints").Get())
    assert {"humanoid_root", "l_hip", "r_talocrural", "skullbase", "l_radiocarpal"} <= set(names)
    result = run("info", assets / BANDAI.stem)
    assert "recognised by structure" in result.output


@pytest.mark.parametrize("target", ["cryptovoxels", "debug_robot", "loa1"])
def test_bandai_retargets_without_map(assets, target, tmp_path):
    result = retarget(assets / BANDAI.stem, assets / target, tmp_path / "out", RetargetOptions(report=True))
    clip = result.report["clips"][0]
    assert set(clip["foot_slip"]) == {"left", "right"}
    for side, slip in clip["foot_slip"].items():
        assert slip["target_after_mps"] <= 0.02, (side, slip)
    # The folded rest pose is replaced by a standing frame: the pelvis follows the source's orientation.
    assert clip["plausibility"]["orientation"]["pelvis"]["max_deg"] < 10.0


def test_retarget_refuses_the_fox(assets, tmp_path):
    result = run("retarget", assets / BANDAI.stem, "--to", assets / "fox", "-o", tmp_path / "out")
    assert result.exit_code == 1
    assert "the target skeleton is not recognised as a humanoid" in result.output
    assert not (tmp_path / "out").exists()


def test_retarget_warns_about_a_swapped_map(assets, tmp_path, caplog):
    """A --map pairing the target's left leg with the source's right one contradicts both structures."""
    pairs = tmp_path / "pairs.toml"
    pairs.write_text('[joints]\nHips = "Hips"\nLeft_leg = "RightHip"\nRight_leg = "LeftHip"\n'
                     'Left_knee = "RightKnee"\nRight_knee = "LeftKnee"\n')
    with caplog.at_level(logging.WARNING, logger="vrz_cli"):
        retarget(assets / "131_01", assets / "cryptovoxels", tmp_path / "out", RetargetOptions(mapping_file=str(pairs)))
    messages = [record.getMessage() for record in caplog.records]
    assert any("left and right swapped" in message and "Left_leg (l_hip) = RightHip (r_hip)" in message
               for message in messages), messages


def test_retarget_with_a_consistent_map_does_not_warn(assets, tmp_path, caplog):
    pairs = tmp_path / "pairs.toml"
    pairs.write_text('[joints]\nHips = "Hips"\nLeft_leg = "LeftHip"\nRight_leg = "RightHip"\n')
    with caplog.at_level(logging.WARNING, logger="vrz_cli"):
        retarget(assets / "131_01", assets / "cryptovoxels", tmp_path / "out", RetargetOptions(mapping_file=str(pairs)))
    assert not any("swapped" in record.getMessage() for record in caplog.records)


@pytest.mark.parametrize("name, reason", [("sinusoidal.bvh", "the joints form a single chain (4 joints"),
                                          ("usdBVHAnim_test_bvh.bvh", "the joints form a single chain (2 joints")])
def test_map_refuses_chains_with_exit_1(tmp_path, name, reason):
    result = run("map", BVH_DIR / name, "-o", tmp_path / "x.toml")
    assert result.exit_code == 1
    assert f"vrz map: error: not recognised as a humanoid: {reason}" in result.output
    assert not (tmp_path / "x.toml").exists()


def test_non_humanoid_import_keeps_going_and_retarget_refuses_it(assets, tmp_path):
    imported = import_bvh(BVH_DIR / "sinusoidal.bvh", tmp_path, ImportBvhOptions(skin=None))
    assert imported.convention == ""
    result = run("retarget", tmp_path / "sinusoidal", "--to", assets / "cryptovoxels", "-o", tmp_path / "out")
    assert result.exit_code == 1
    assert "the source skeleton is not recognised as a humanoid: the joints form a single chain" in result.output


def test_map_of_an_asset_reads_its_source_names(assets, tmp_path):
    out = tmp_path / "asset.toml"
    assert run("map", assets / BANDAI.stem, "-o", out).exit_code == 0
    mapping = hanim.load_mapping_file(out)
    assert hanim.map_joint_names(["UpperArm_R"], mapping) == ("r_shoulder",)


def test_map_bad_loa_and_base_are_usage_errors(tmp_path):
    assert run("map", BANDAI, "-o", tmp_path / "a.toml", "--loa", "3").exit_code == 2
    assert run("map", BANDAI, "-o", tmp_path / "a.toml", "--base", "nope").exit_code == 2
    assert run("map", BANDAI).exit_code == 2
    assert run("map", BANDAI, "-o", tmp_path / "a.toml", "--check", tmp_path / "a.toml").exit_code == 2
