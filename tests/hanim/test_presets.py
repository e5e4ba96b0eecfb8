"""Tests for the naming presets, convention detection and joint-name mapping (vrz_cli.hanim.presets)."""

from __future__ import annotations

import json
import struct
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from support.hanim_tools import BVH_CONVENTIONS, SYNTHETIC_BVH, assert_hierarchy_consistent, bvh_hierarchy, require

from vrz_cli import hanim
from vrz_cli.errors import BadDataError, UsageError

REPO = Path(__file__).resolve().parents[2]
DATA = REPO.parent / "shared" / "data"
BVH_DIR = DATA / "bvh"
VRM_DIR = DATA / "gltf" / "vrm"


# ---------------------------------------------------------------------------
# Presets and detection
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("preset", list(hanim.PRESETS.values()), ids=list(hanim.PRESETS))
def test_presets_are_one_to_one_onto_known_joints(preset):
    targets = list(preset.joints.values())
    assert len(targets) == len(set(targets))
    assert all(hanim.is_known_joint(target) for target in targets)
    assert preset.description
    assert not set(preset.joints) & set(preset.unmapped)
    for source, target in preset.entries().items():
        # Every spelling the preset lists resolves to its own target, strictly and leniently.
        assert hanim.map_joint_names([source], preset) == (target,)
        assert hanim.map_joint_names([source.upper()], preset) == (target,)


def test_preset_names():
    assert {"cmu-mb", "cmu-3dsmax", "biovision", "vrm", "mixamo"} <= set(hanim.PRESETS)
    assert all(name == preset.name for name, preset in hanim.PRESETS.items())
    assert hanim.preset_names() == tuple(hanim.PRESETS)
    assert hanim.preset("vrm0") is hanim.PRESETS["vrm0"]
    with pytest.raises(UsageError, match="unknown joint-name convention 'nope'"):
        hanim.preset("nope")


@pytest.mark.parametrize("command", ["import-bvh", "import-character"])
def test_cli_convention_choices_are_the_presets(command):
    import click

    from vrz_cli.cli import cli

    loaded = cli.get_command(click.Context(cli), command)
    option = next(param for param in loaded.params if param.name == "convention")
    assert list(option.type.choices) == ["auto", *hanim.preset_names()]


@pytest.mark.parametrize("relative", sorted(BVH_CONVENTIONS))
def test_presets_cover_every_joint_of_the_real_bvh_files(relative):
    names, parents = bvh_hierarchy(require(BVH_DIR / relative))
    convention = BVH_CONVENTIONS[relative]
    preset = hanim.PRESETS[convention]
    targets = hanim.map_joint_names(names, preset)
    assert len(targets) == len(names)
    unmapped = {name for name, target in zip(names, targets) if not target}
    assert unmapped == ({"RHipJoint"} if convention.startswith("cmu") else set())
    assert unmapped <= preset.unmapped
    mapped = [target for target in targets if target]
    assert len(mapped) == len(set(mapped))
    assert all(hanim.is_known_joint(target) for target in mapped)
    assert_hierarchy_consistent(names, parents, targets)
    # Every LOA-1 joint is there, so the file fills an LOA-1 humanoid.
    if convention.startswith("cmu"):
        assert hanim.missing_joints(mapped, 1) == ()


@pytest.mark.parametrize("relative", sorted(BVH_CONVENTIONS))
def test_detect_convention_on_real_bvh_files(relative):
    names, _ = bvh_hierarchy(require(BVH_DIR / relative))
    convention, fraction = hanim.detect_convention(names)
    assert convention == BVH_CONVENTIONS[relative]
    assert fraction == 1.0


@pytest.mark.parametrize("relative", SYNTHETIC_BVH)
def test_detect_convention_rejects_synthetic_rigs(relative):
    names, _ = bvh_hierarchy(require(BVH_DIR / relative))
    convention, fraction = hanim.detect_convention(names)
    assert convention is None
    assert fraction < hanim.DETECTION_THRESHOLD


def test_cmu_spot_checks():
    names, _ = bvh_hierarchy(require(BVH_DIR / "35_17.bvh"))
    mapped = dict(zip(names, hanim.map_joint_names(names, "cmu-mb")))
    assert mapped["Hips"] == "humanoid_root"
    assert mapped["LeftUpLeg"] == "l_hip"
    assert mapped["LeftLeg"] == "l_knee"
    assert mapped["LeftFoot"] == "l_talocrural"
    assert mapped["LeftToeBase"] == "l_metatarsophalangeal"
    assert mapped["LowerBack"] == "vl5"
    assert mapped["Head"] == "skullbase"
    assert mapped["LeftShoulder"] == "l_sternoclavicular"
    assert mapped["LeftArm"] == "l_shoulder"
    assert mapped["LeftForeArm"] == "l_elbow"
    assert mapped["LeftHand"] == "l_radiocarpal"
    assert mapped["RightHand"] == "r_radiocarpal"
    names, _ = bvh_hierarchy(require(BVH_DIR / "01_01.bvh"))
    mapped = dict(zip(names, hanim.map_joint_names(names, "cmu-mb")))
    assert mapped["LFingers"] == "l_metacarpophalangeal_2"
    assert mapped["RFingers"] == "r_metacarpophalangeal_2"
    names, _ = bvh_hierarchy(require(BVH_DIR / "131_01.bvh"))
    mapped = dict(zip(names, hanim.map_joint_names(names, "cmu-3dsmax")))
    assert mapped["LeftShoulder"] == "l_shoulder"
    assert mapped["LeftCollar"] == "l_sternoclavicular"
    assert mapped["LeftAnkle"] == "l_talocrural"
    assert mapped["lowerback"] == "vl5"


def test_cmu_conventions_are_told_apart_by_their_scores():
    mb_names, _ = bvh_hierarchy(require(BVH_DIR / "01_01.bvh"))
    max_names, _ = bvh_hierarchy(require(BVH_DIR / "131_01.bvh"))
    for names, right, wrong in ((mb_names, "cmu-mb", "cmu-3dsmax"), (max_names, "cmu-3dsmax", "cmu-mb")):
        right_count = sum(bool(t) for t in hanim.map_joint_names(names, right))
        wrong_count = sum(bool(t) for t in hanim.map_joint_names(names, wrong))
        assert right_count >= 30 and wrong_count <= 15


def vrm_humanoid(path: Path) -> tuple[str, list[str], list[int]]:
    """VRM version, human bone names and each bone's parent bone index (-1 for none)."""
    raw = require(path).read_bytes()
    (json_length,) = struct.unpack("<I", raw[12:16])
    document = json.loads(raw[20 : 20 + json_length])
    extensions = document["extensions"]
    if "VRMC_vrm" in extensions:
        version = "vrm"
        bones = {name: entry["node"] for name, entry in extensions["VRMC_vrm"]["humanoid"]["humanBones"].items()}
    else:
        version = "vrm0"
        bones = {entry["bone"]: entry["node"] for entry in extensions["VRM"]["humanoid"]["humanBones"]}
    node_parent = {child: index for index, node in enumerate(document["nodes"]) for child in node.get("children", [])}
    names = sorted(bones, key=lambda name: bones[name])
    bone_of_node = {bones[name]: index for index, name in enumerate(names)}
    parents = []
    for name in names:
        node = node_parent.get(bones[name])
        while node is not None and node not in bone_of_node:
            node = node_parent.get(node)
        parents.append(bone_of_node[node] if node is not None else -1)
    return version, names, parents


@pytest.mark.parametrize("file_name", ["debug_robot.vrm", "cryptovoxels.vrm", "modifier_shapekey_vrm0.vrm"])
def test_vrm_presets_map_every_human_bone_consistently(file_name):
    version, names, parents = vrm_humanoid(VRM_DIR / file_name)
    targets = hanim.map_joint_names(names, version)
    assert all(targets), dict(zip(names, targets))
    assert len(set(targets)) == len(targets)
    assert_hierarchy_consistent(names, parents, targets)
    convention, fraction = hanim.detect_convention(names)
    assert fraction == 1.0
    assert convention in {"vrm", "vrm0"}


def test_vrm_versions_differ_in_the_thumb():
    vrm1_thumb = ["leftThumbMetacarpal", "leftThumbProximal", "leftThumbDistal"]
    vrm0_thumb = ["leftThumbProximal", "leftThumbIntermediate", "leftThumbDistal"]
    chain = ("l_carpometacarpal_1", "l_metacarpophalangeal_1", "l_carpal_interphalangeal_1")
    assert hanim.map_joint_names(vrm1_thumb, "vrm") == chain
    assert hanim.map_joint_names(vrm0_thumb, "vrm0") == chain
    version, names, _ = vrm_humanoid(VRM_DIR / "debug_robot.vrm")
    assert hanim.detect_convention(names)[0] == version == "vrm"
    assert hanim.detect_convention([*names, "leftThumbIntermediate"])[0] == "vrm"
    vrm0_names = [
        name.replace("ThumbProximal", "ThumbIntermediate").replace("ThumbMetacarpal", "ThumbProximal") for name in names
    ]
    assert hanim.detect_convention(vrm0_names)[0] == "vrm0"


def test_mixamo_names_with_namespace_sanitised_or_bare_map_alike():
    preset = hanim.PRESETS["mixamo"]
    prefixed = list(preset.entries())
    expected = hanim.map_joint_names(prefixed, preset)
    assert expected[prefixed.index("mixamorig:Hips")] == "humanoid_root"
    assert expected[prefixed.index("mixamorig:LeftHandIndex1")] == "l_metacarpophalangeal_2"
    for variant in (
        [name.replace(":", "_") for name in prefixed],
        [name.split(":", 1)[1] for name in prefixed],
        [name.replace("mixamorig:", "mixamorig1:") for name in prefixed],
        [name.replace("mixamorig:", "mixamorig2_") for name in prefixed],
    ):
        assert hanim.map_joint_names(variant, preset) == expected
        assert hanim.detect_convention(variant) == ("mixamo", 1.0)


def test_duplicate_claims_keep_the_most_exact_match(caplog):
    names = ["Hips", "mixamorig:Hips", "mixamorig_Spine"]
    assert hanim.map_joint_names(names, "mixamo") == ("", "humanoid_root", "vl5")
    assert "already taken" in caplog.text
    # Among equally good matches the earlier joint wins.
    assert hanim.map_joint_names(["LFingers", "LeftHandIndex1"], "cmu-mb") == ("l_metacarpophalangeal_2", "")


def test_lenient_matching_never_guesses_between_entries():
    preset = hanim.MappingPreset("mixed", "two spellings", {"Spine": "vl5", "spine": "vl1", "Neck": "vc4"})
    assert hanim.map_joint_names(["Spine", "spine", "NECK"], preset) == ("vl5", "vl1", "vc4")
    assert hanim.map_joint_names(["SPINE"], preset) == ("",)
    assert hanim.map_joint_names(["mixed:Spine"], preset) == ("",)


def test_map_joint_names_accepts_names_and_dicts():
    assert hanim.map_joint_names(["Hips", "X"], "cmu-mb") == ("humanoid_root", "")
    assert hanim.map_joint_names(["pelvis", "X"], {"pelvis": "humanoid_root"}) == ("humanoid_root", "")
    with pytest.raises(UsageError, match="'no-such-preset'"):
        hanim.map_joint_names(["Hips"], "no-such-preset")
    with pytest.raises(BadDataError, match="'hips'"):
        hanim.map_joint_names(["Hips"], {"Hips": "hips"})
    with pytest.raises(BadDataError, match="'l_hip'"):
        hanim.map_joint_names(["A"], {"A": "l_hip", "B": "l_hip"})


def test_detect_convention_edge_cases():
    assert hanim.detect_convention([]) == (None, 0.0)
    assert hanim.detect_convention(["foo", "bar", "baz"]) == (None, 0.0)
    half = ["Hips", "LowerBack", "Spine1", "a", "b", "c"]
    convention, fraction = hanim.detect_convention(half)
    assert convention is None and fraction == pytest.approx(0.5)


# Names a skeleton could carry: preset spellings, lenient variants, and noise.
_POOL = sorted({name for preset in hanim.PRESETS.values() for name in preset.entries()})
_joint_name = st.one_of(
    st.sampled_from(_POOL),
    st.sampled_from(_POOL).map(str.lower),
    st.sampled_from(_POOL).map(lambda name: name.replace(":", "_")),
    st.text(alphabet="abcXYZ_:09 ", min_size=0, max_size=8),
)


@settings(max_examples=150, deadline=None)
@given(names=st.lists(_joint_name, max_size=40), preset=st.sampled_from(sorted(hanim.PRESETS)))
def test_map_joint_names_never_drops_or_reorders(names, preset):
    result = hanim.map_joint_names(names, preset)
    assert len(result) == len(names)
    singles = [hanim.map_joint_names([name], preset)[0] for name in names]
    for target, single in zip(result, singles):
        assert target in ("", single)
    mapped = [target for target in result if target]
    assert len(mapped) == len(set(mapped))
    # Every H-Anim name some joint resolves to is given to exactly one of them.
    assert set(mapped) == {single for single in singles if single}
    # Order in, order out: reversing the input reverses the output when no
    # two joints compete for one H-Anim name.
    if len([s for s in singles if s]) == len({s for s in singles if s}):
        assert hanim.map_joint_names(names[::-1], preset) == result[::-1]
