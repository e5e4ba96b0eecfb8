"""import-bvh, export-bvh and export-gltf on every real BVH file, plus the conventions."""

from __future__ import annotations

import logging

import numpy as np
import pytest

import vrz_cli  # noqa: F401
from conftest import BVH_DIR, all_bvh_files
from support.gltf_tools import assert_valid_glb
from vrz_cli.io import bvh
from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.export_bvh import export_bvh
from vrz_cli.export_gltf import ExportGltfOptions, export_gltf
from vrz_cli.import_bvh import ImportBvhOptions, add_bvh_clip, import_bvh
from vrz_cli.core.skeleton import forward_kinematics
from vrz_cli.validate import validate_path

BVH_FILES = all_bvh_files()


def _world_positions(bvh_file):
    translations, rotations = bvh.local_transforms(bvh_file)
    return forward_kinematics(bvh_file.parents, rotations, translations)[1]


@pytest.mark.parametrize("path", BVH_FILES, ids=lambda p: p.name)
def test_every_shared_bvh_imports_validates_exports_and_round_trips(path, tmp_path):
    result = import_bvh(path, tmp_path, ImportBvhOptions(skin="smooth"))
    findings = validate_path(result.asset_path)
    assert [str(f) for f in findings if f.severity == "error"] == []

    glb = tmp_path / f"{path.stem}.glb"
    exported = export_gltf(result.asset_path, glb, ExportGltfOptions(validate=False))
    report, loaded = assert_valid_glb(glb)
    assert report.errors == 0
    source = bvh.read_bvh(path)
    assert loaded["skins"] == 1 and loaded["skin_joint_counts"] == [len(source.joint_names)]
    assert loaded["animations"] == 1
    assert loaded["vertex_count"] == exported.vertices > 0

    round_trip = tmp_path / f"{path.stem}_rt.bvh"
    export_bvh(result.asset_path, round_trip)
    again = bvh.read_bvh(round_trip)
    assert again.joint_names == source.joint_names
    assert again.channels == source.channels
    assert again.frame_count == source.frame_count
    original, restored = _world_positions(source), _world_positions(again)
    height = np.ptp(original[0], axis=0).max()
    assert np.abs(original - restored).max() <= 1e-5 * height


def test_usd_rotations_are_w_first_quatf_of_the_euler_channels(tmp_path):
    """Independent check of the quaternion layout trap: Gf.Quatf read back from USD."""
    from pxr import Gf, Usd, UsdSkel

    text = """HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Spine
  {
    OFFSET 0 10 0
    CHANNELS 3 Yrotation Xrotation Zrotation
    End Site
    {
      OFFSET 0 5 0
    }
  }
}
MOTION
Frames: 1
Frame Time: 0.0333333
1 2 3 30 -45 60 10 20 -70
"""
    source = tmp_path / "two.bvh"
    source.write_text(text)
    result = import_bvh(source, tmp_path / "out", ImportBvhOptions(units="m", skin=None))
    stage = Usd.Stage.Open(str(result.asset_path))
    assert stage.GetTimeCodesPerSecond() == 30.0
    animation = UsdSkel.Animation(stage.GetPrimAtPath(f"/Two/Motion/{result.clip}"))
    rotations = animation.GetRotationsAttr().Get(0)
    assert animation.GetTranslationsAttr().GetTimeSamples()[0] == 0.0

    def axis_matrix(axis, degrees):
        c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
        return {"X": np.array([[1, 0, 0], [0, c, -s], [0, s, c]]),
                "Y": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
                "Z": np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])}[axis]

    expected_root = axis_matrix("Z", 30) @ axis_matrix("X", -45) @ axis_matrix("Y", 60)
    expected_spine = axis_matrix("Y", 10) @ axis_matrix("X", 20) @ axis_matrix("Z", -70)
    for quaternion, expected in zip(rotations, (expected_root, expected_spine)):
        assert isinstance(quaternion, Gf.Quatf)
        # Gf matrices act on row vectors: transpose to compare with column-vector matrices.
        matrix = np.array(Gf.Matrix3d(Gf.Rotation(Gf.Quatd(quaternion.GetReal(), Gf.Vec3d(quaternion.GetImaginary())))))
        assert np.allclose(matrix.T, expected, atol=1e-6)
    translations = animation.GetTranslationsAttr().Get(0)
    assert tuple(translations[0]) == pytest.approx((1, 2, 3))


def test_names_are_sanitised_and_originals_kept(tmp_path):
    from pxr import Sdf, Usd, UsdSkel

    text = """HIERARCHY
ROOT mixamorig:Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Left Arm
  {
    OFFSET 1 0 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 1 0 0
    }
  }
  JOINT Left Arm
  {
    OFFSET 0 1 0
    CHANNELS 3 Zrotation Xrotation Yrotation
  }
}
MOTION
Frames: 2
Frame Time: .0083333
0 0 0 0 0 0 0 0 0 0 0 0
0 1 0 0 0 0 0 0 90 0 0 0
"""
    source = tmp_path / "odd names.bvh"
    source.write_text(text)
    result = import_bvh(source, tmp_path / "out", ImportBvhOptions(units="m", skin=None))
    stage = Usd.Stage.Open(str(result.asset_path))
    skel = UsdSkel.Skeleton(stage.GetPrimAtPath(f"{stage.GetDefaultPrim().GetPath()}/Skeleton"))
    joints = list(skel.GetJointsAttr().Get())
    assert all(Sdf.Path.IsValidNamespacedIdentifier(token.replace("/", ":")) for token in joints)
    topology = UsdSkel.Topology(joints)
    assert list(topology.GetParentIndices()) == [-1, 0, 0], "the hierarchy must not go flat"
    assert len(set(joints)) == 3
    originals = list(skel.GetPrim().GetAttribute("hanim:sourceJointNames").Get())
    assert originals == ["mixamorig:Hips", "Left Arm", "Left Arm"]
    assert stage.GetTimeCodesPerSecond() == 120.0
    sites = [prim for prim in stage.Traverse() if prim.GetTypeName() == "HAnimSite"]
    assert len(sites) == 1 and sites[0].GetName().endswith("_tip")


def test_cmu_unit_is_detected_and_logged(tmp_path, caplog):
    from pxr import Usd, UsdGeom

    with caplog.at_level(logging.INFO, logger="vrz_cli"):
        result = import_bvh(BVH_DIR / "35_17.bvh", tmp_path, ImportBvhOptions(skin=None))
    assert result.unit == "cmu"
    assert any("detected unit 'cmu'" in record.getMessage() for record in caplog.records)
    stage = Usd.Stage.Open(str(result.asset_path))
    assert UsdGeom.GetStageMetersPerUnit(stage) == 1.0
    assert stage.GetRootLayer().pseudoRoot.HasInfo("upAxis")
    skel = stage.GetPrimAtPath(f"{stage.GetDefaultPrim().GetPath()}/Skeleton")
    from vrz_cli.usd.skel import read_skeleton

    height = read_skeleton(skel).height()
    assert 1.3 < height < 2.0, f"a CMU subject in metres should be human sized, got {height}"
    assert skel.GetAttribute("hanim:convention").Get() == "cmu-mb"


def test_units_and_scale_options(tmp_path):
    from pxr import Usd

    from vrz_cli.usd.skel import read_skeleton

    centimetres = import_bvh(BVH_DIR / "35_17.bvh", tmp_path / "cm", ImportBvhOptions(units="cm", skin=None))
    scaled = import_bvh(BVH_DIR / "35_17.bvh", tmp_path / "scale", ImportBvhOptions(scale=0.01, skin=None))
    heights = []
    for result in (centimetres, scaled):
        stage = Usd.Stage.Open(str(result.asset_path))
        heights.append(read_skeleton(stage.GetPrimAtPath(f"{stage.GetDefaultPrim().GetPath()}/Skeleton")).height())
    assert heights[0] == pytest.approx(heights[1])
    with pytest.raises(UsageError):
        import_bvh(BVH_DIR / "35_17.bvh", tmp_path / "both", ImportBvhOptions(units="cm", scale=0.01))


def test_z_up_conversion_rotates_the_motion(tmp_path):
    from pxr import Usd, UsdGeom

    from vrz_cli.usd.skel import animation_in_skeleton_order, read_animation, read_skeleton

    def world(result):
        stage = Usd.Stage.Open(str(result.asset_path))
        root = stage.GetDefaultPrim().GetPath()
        skeleton = read_skeleton(stage.GetPrimAtPath(f"{root}/Skeleton"))
        animation = read_animation(stage.GetPrimAtPath(f"{root}/Motion/{result.clip}"))
        translations, rotations = animation_in_skeleton_order(animation, skeleton.joint_paths(), skeleton)
        return UsdGeom.GetStageUpAxis(stage), forward_kinematics(skeleton.parents, rotations, translations)[1]

    y_axis, y_world = world(import_bvh(BVH_DIR / "35_17.bvh", tmp_path / "y", ImportBvhOptions(skin=None)))
    z_axis, z_world = world(import_bvh(BVH_DIR / "35_17.bvh", tmp_path / "z", ImportBvhOptions(up_axis="Z", skin=None)))
    assert (y_axis, z_axis) == ("Y", "Z")
    # +90° about X: (x, y, z) -> (x, -z, y)
    expected = np.stack((y_world[..., 0], -y_world[..., 2], y_world[..., 1]), axis=-1)
    assert np.allclose(z_world, expected, atol=1e-5)


def test_position_channels_replace_or_add(tmp_path):
    text = """HIERARCHY
ROOT Hips
{
  OFFSET 0 100 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Knee
  {
    OFFSET 0 -45 0
    CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  }
}
MOTION
Frames: 1
Frame Time: 0.01
0 100 0 0 0 0 0 -45 0 0 0 0
"""
    source = tmp_path / "six.bvh"
    source.write_text(text)
    replaced = bvh.local_transforms(bvh.parse_bvh(text), position_channels="replace")[0]
    added = bvh.local_transforms(bvh.parse_bvh(text), position_channels="add")[0]
    assert replaced[0, 1, 1] == pytest.approx(-45)
    assert added[0, 1, 1] == pytest.approx(-90), "add doubles the bone of a 6-channel file"
    result = import_bvh(source, tmp_path / "out", ImportBvhOptions(units="cm", skin=None))
    assert result.frames_per_second == 100.0


def test_layer_format_option(tmp_path):
    small = import_bvh(BVH_DIR / "35_17.bvh", tmp_path / "a", ImportBvhOptions(skin=None))
    assert (small.asset_path.parent / "motion.usda").is_file()
    large = import_bvh(BVH_DIR / "01_01.bvh", tmp_path / "b", ImportBvhOptions(skin=None))
    assert (large.asset_path.parent / "motion.usdc").is_file()
    forced = import_bvh(BVH_DIR / "01_01.bvh", tmp_path / "c", ImportBvhOptions(skin=None, layer_format="usda"))
    assert (forced.asset_path.parent / "motion.usda").is_file()


def test_into_adds_clips_with_the_same_skeleton(tmp_path):
    from pxr import Usd

    base = import_bvh(BVH_DIR / "cmu16" / "16_23.bvh", tmp_path, ImportBvhOptions(skin=None))
    added = add_bvh_clip(BVH_DIR / "cmu16" / "16_27.bvh", base.asset_path)
    stage = Usd.Stage.Open(str(base.asset_path))
    clips = [prim.GetName() for prim in stage.Traverse() if prim.GetTypeName() == "SkelAnimation"]
    assert clips == ["clip_16_23", "clip_16_27"]
    assert added.frames == 244
    assert stage.GetEndTimeCode() == 299
    with pytest.raises(BadDataError, match="skeleton does not match"):
        add_bvh_clip(BVH_DIR / "35_17.bvh", base.asset_path)
    with pytest.raises(UsageError, match="exists"):
        add_bvh_clip(BVH_DIR / "cmu16" / "16_27.bvh", base.asset_path)


def test_import_output_is_deterministic(tmp_path):
    first = import_bvh(BVH_DIR / "35_17.bvh", tmp_path / "a", ImportBvhOptions(skin="stitched"))
    second = import_bvh(BVH_DIR / "35_17.bvh", tmp_path / "b", ImportBvhOptions(skin="stitched"))
    for file in sorted(first.asset_path.parent.iterdir()):
        assert file.read_bytes() == (second.asset_path.parent / file.name).read_bytes(), file.name
    glb_a, glb_b = tmp_path / "a.glb", tmp_path / "b.glb"
    export_gltf(first.asset_path, glb_a, ExportGltfOptions(validate=False))
    export_gltf(second.asset_path, glb_b, ExportGltfOptions(validate=False))
    assert glb_a.read_bytes() == glb_b.read_bytes()


@pytest.mark.parametrize("mode", ["rigid", "stitched", "smooth"])
def test_skin_modes_export_valid_glbs(mode, tmp_path):
    result = import_bvh(BVH_DIR / "131_03.bvh", tmp_path, ImportBvhOptions(skin=mode))
    glb = tmp_path / f"{mode}.glb"
    export_gltf(result.asset_path, glb, ExportGltfOptions(skin=mode, validate=False))
    report, loaded = assert_valid_glb(glb)
    assert report.errors == 0 and loaded["meshes"] == 1


def test_zero_frames_is_an_error(tmp_path):
    source = tmp_path / "empty_motion.bvh"
    source.write_text("HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n}\nMOTION\nFrames: 0\nFrame Time: 0.01\n")
    with pytest.raises(BadDataError):
        import_bvh(source, tmp_path / "out")
    assert not (tmp_path / "out" / "empty_motion").exists()
