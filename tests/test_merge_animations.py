"""Animations on one timeline merge: ``import-character --merge-animations auto|never|all``.

Khronos Cesium Man stores its walk as 19 one-joint animations on one 2 s
timeline (COLLADA2GLTF). By default they become one clip, ``walk``, which
the Skeleton binds, so a player shows the figure walking. Clips keep keying
only the joints they drive.
"""

from __future__ import annotations

import json
import struct

import numpy as np
import pytest
from pxr import UsdSkel

from conftest import REPO, SHARED_DATA
from support.cli_tools import RIGGED_GLB, run, single_error_line
from vrz_cli.core.gait import gait_name
from vrz_cli.core.skeleton import forward_kinematics
from vrz_cli.errors import UsageError
from vrz_cli.export_gltf import ExportGltfOptions, export_gltf
from vrz_cli.import_character import ImportCharacterOptions, import_character
from vrz_cli.io import bvh as bvh_codec
from vrz_cli.io.gltf.animation import MERGE_MODES, animation_groups
from vrz_cli.io.gltf.character import ReadOptions, read_character
from vrz_cli.io.gltf.read import read_gltf
from vrz_cli.usd.skel import animation_in_skeleton_order, read_animation, read_skeleton
from vrz_cli.usd.stage import Asset

CESIUM = SHARED_DATA / "gltf" / "khronos" / "CesiumMan.glb"
FOX = SHARED_DATA / "gltf" / "khronos" / "Fox.glb"


def _motion(asset_path):
    # The stage is returned: prims expire with it.
    stage = Asset.open(asset_path).stage
    skel_prim = stage.GetPrimAtPath(stage.GetDefaultPrim().GetPath().AppendChild("Skeleton"))
    clips = [prim for prim in stage.Traverse() if prim.IsA(UsdSkel.Animation)]
    bound = UsdSkel.BindingAPI(skel_prim).GetAnimationSourceRel().GetTargets()
    return stage, skel_prim, clips, [str(path) for path in bound]


@pytest.fixture(scope="module")
def cesium(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cesium")
    merged = import_character(CESIUM, folder / "merged")
    separate = import_character(CESIUM, folder / "separate", ImportCharacterOptions(merge_animations="never"))
    return folder, merged, separate


def test_cesium_man_becomes_one_bound_walk_clip(cesium):
    folder, merged, _ = cesium
    assert merged.clips == ("walk",) and merged.merged == (("walk", 19),)
    assert "1 clips at 24 fps (walk: 19 animations merged)" in merged.summary_lines()[0]
    stage, skel_prim, clips, bound = _motion(folder / "merged")
    assert [prim.GetName() for prim in clips] == ["walk"] and bound == [str(clips[0].GetPath())]
    assert list(clips[0].GetCustomDataByKey("vrz:sourceAnimations")) == list(range(19))
    assert len(UsdSkel.Animation(clips[0]).GetJointsAttr().Get()) == 19


def test_the_merged_clip_is_every_animation_at_once(cesium):
    """Each joint of ``walk`` moves exactly as that joint's own animation does (imported with ``never``)."""
    folder, _, _ = cesium
    stage, skel_prim, (walk,), _ = _motion(folder / "merged")
    skeleton = read_skeleton(skel_prim)
    merged_t, merged_r = animation_in_skeleton_order(read_animation(walk), skeleton.joint_paths(), skeleton)
    separate_stage, _, clips, _ = _motion(folder / "separate")
    moved = 0
    for prim in clips:
        animation = read_animation(prim)
        (token,) = animation["joints"]
        joint = skeleton.joint_paths().index(str(token))
        assert np.allclose(animation["translations"][:, 0], merged_t[:, joint], atol=1e-6)
        assert np.allclose(np.abs(np.sum(animation["rotations"][:, 0] * merged_r[:, joint], axis=-1)), 1.0, atol=1e-6)
        moved += int(np.ptp(animation["rotations"][:, 0], axis=0).max() > 1e-3)
    assert moved >= 15  # the legs, arms, spine: not one joint at a time any more


def test_the_walk_moves_the_feet_through_a_stride(cesium):
    folder, _, _ = cesium
    stage, skel_prim, (walk,), _ = _motion(folder / "merged")
    skeleton = read_skeleton(skel_prim)
    translations, rotations = animation_in_skeleton_order(read_animation(walk), skeleton.joint_paths(), skeleton)
    _, positions = forward_kinematics(skeleton.parents, rotations, translations)
    lowest = int(np.argmin(positions[0, :, 1]))
    # The lowest foot swings back and forth by well over a foot length over the cycle.
    assert np.ptp(positions[:, lowest, [0, 2]], axis=0).max() > 0.3
    assert gait_name(skeleton.parents, translations, rotations) == "walk"


def test_separate_clips_key_only_their_own_joint(cesium):
    folder, _, separate = cesium
    assert separate.clips == tuple(f"animation{index}" for index in range(19)) and separate.merged == ()
    stage, _, clips, bound = _motion(folder / "separate")
    assert len(clips) == 19 and bound == [str(clips[0].GetPath())]
    for prim in clips:
        animation = UsdSkel.Animation(prim)
        assert len(animation.GetJointsAttr().Get()) == 1
        assert len(animation.GetRotationsAttr().Get(0.0)) == 1 and len(animation.GetTranslationsAttr().Get(10.0)) == 1


def test_the_merged_walk_exports_as_one_valid_animation(cesium, tmp_path):
    folder, _, _ = cesium
    glb = tmp_path / "walk.glb"
    result = export_gltf(folder / "merged", glb, ExportGltfOptions(validate=None))
    assert result.animations == 1
    if result.validator_errors is not None:
        assert result.validator_errors == 0
    document = read_gltf(glb).json
    assert [animation.get("name") for animation in document["animations"]] == ["walk"]


def test_animations_on_the_same_nodes_stay_apart():
    """Fox: Survey, Walk and Run all drive the same joints; auto keeps three clips, all makes one (the later wins)."""
    auto = read_character(FOX, ReadOptions())
    assert [clip.name for clip in auto.clips] == ["Survey", "Walk", "Run"]
    assert all(clip.joints is None or len(clip.joints) > 10 for clip in auto.clips)
    everything = read_character(FOX, ReadOptions(merge_animations="all"))
    assert len(everything.clips) == 1 and everything.clips[0].source_animations == (0, 1, 2)
    assert everything.clips[0].frame_count == max(clip.frame_count for clip in auto.clips)


def test_groups_need_one_time_span_and_disjoint_nodes():
    spans = [(0.0, 2.0, {1}), (0.0, 2.0, {2}), (0.0, 2.0, {2, 3}), (0.0, 1.0, {4}), (0.01, 2.0, {5}), (0.0, 0.0, set()),
             (0.0, 1.0, {6})]
    assert animation_groups(spans, "auto", 0.5 / 24) == [[0, 1, 4], [2], [3, 6], [5]]
    assert animation_groups(spans, "auto", 0.001) == [[0, 1], [2], [3, 6], [4], [5]]
    assert animation_groups(spans, "never", 0.1) == [[index] for index in range(len(spans))]
    assert animation_groups(spans, "all", 0.1) == [list(range(len(spans)))]
    assert animation_groups([], "all", 0.1) == []
    with pytest.raises(UsageError) as caught:
        animation_groups(spans, "some", 0.1)
    assert caught.value.parameters == ("merge_animations",)
    assert MERGE_MODES[0] == "auto" and ImportCharacterOptions().merge_animations == "auto"


def _glb(document: dict, binary: bytes) -> bytes:
    text = json.dumps(document).encode()
    text += b" " * (-len(text) % 4)
    binary += b"\0" * (-len(binary) % 4)
    body = struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(binary), b"BIN\0") + binary
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


def _split_rigged(tmp_path, names) -> object:
    """RiggedSimple with its one animation split into one animation per node (COLLADA2GLTF style), named ``names``."""
    doc = read_gltf(RIGGED_GLB)
    document = json.loads(json.dumps(doc.json))
    (animation,) = document["animations"]
    by_node: dict[int, list] = {}
    for channel in animation["channels"]:
        by_node.setdefault(channel["target"]["node"], []).append(channel)
    animations = []
    for position, (node, channels) in enumerate(sorted(by_node.items())):
        samplers = [animation["samplers"][channel["sampler"]] for channel in channels]
        entry = {"samplers": samplers,
                 "channels": [{"sampler": index, "target": channel["target"]} for index, channel in enumerate(channels)]}
        if names[position]:
            entry["name"] = names[position]
        animations.append(entry)
    document["animations"] = animations
    path = tmp_path / "split.glb"
    path.write_bytes(_glb(document, bytes(doc.buffers[0])))
    return path


@pytest.mark.parametrize("names, expected", [
    (["Bend_Root", "Bend_Spine", "Bend_Neck", "Bend_Head"], "Bend"),
    (["Wave", "Wave", "Wave", "Wave"], "Wave"),
    (["Idle", "Bend", "", ""], "Idle"),
    (["", "", "", ""], "animation0"),  # a bending cylinder neither walks nor runs
])
def test_merged_clip_names(tmp_path, names, expected):
    path = _split_rigged(tmp_path, names)
    character = read_character(path, ReadOptions())
    assert [clip.name for clip in character.clips] == [expected]
    separate = read_character(path, ReadOptions(merge_animations="never"))
    assert len(separate.clips) == 4 and all(len(clip.joints) == 1 for clip in separate.clips)
    # Merged or not, every joint moves the same.
    for clip in separate.clips:
        joint = clip.joints[0]
        assert np.allclose(clip.rotations[:, joint], character.clips[0].rotations[:, joint], atol=1e-9)


def test_gait_names_runs_and_still_clips():
    parsed = bvh_codec.read_bvh(SHARED_DATA / "bvh" / "35_17.bvh")
    translations, rotations = bvh_codec.local_transforms(parsed, scale=0.0564444)
    assert gait_name(parsed.parents, translations[1:], rotations[1:]) == "run"
    walk = bvh_codec.read_bvh(REPO / "samples" / "bvh" / "walk_35_01.bvh")
    translations, rotations = bvh_codec.local_transforms(walk, scale=0.0564444)
    assert gait_name(walk.parents, translations[1:], rotations[1:]) == "walk"
    still = np.repeat(rotations[1:2], 30, axis=0)
    assert gait_name(walk.parents, np.repeat(translations[1:2], 30, axis=0), still) is None


def test_cli_merge_option(tmp_path):
    result = run("import-character", CESIUM, "-o", tmp_path / "never", "--merge-animations", "never")
    assert result.exit_code == 0, result.stderr
    assert "19 clips at 24 fps" in result.stdout
    result = run("import-character", CESIUM, "-o", tmp_path / "auto")
    assert result.exit_code == 0 and "1 clips at 24 fps (walk: 19 animations merged)" in result.stdout
    bad = run("import-character", CESIUM, "-o", tmp_path / "bad", "--merge-animations", "some")
    assert bad.exit_code == 2
    assert "--merge-animations" in single_error_line(bad, "import-character")
    assert not (tmp_path / "bad").exists()


def test_library_rejects_an_unknown_mode_before_reading(tmp_path):
    with pytest.raises(UsageError) as caught:
        import_character(CESIUM, tmp_path / "x", ImportCharacterOptions(merge_animations="both"))
    assert caught.value.parameters == ("merge_animations",) and not (tmp_path / "x").exists()
