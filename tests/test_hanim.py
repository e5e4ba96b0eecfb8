"""Tests for the H-Anim tables, names, mapping presets, mapping files and reference skeleton."""

from __future__ import annotations

import importlib.util
import json
import re
import struct
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vrz_cli.hanim import names as hanim
from vrz_cli.hanim import tables as hanim_data
from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.core.skeleton import forward_kinematics

REPO = Path(__file__).resolve().parents[1]
REFERENCE = REPO.parent / "shared" / "reference"
DATA = REPO.parent / "shared" / "data"
BVH_DIR = DATA / "bvh"
VRM_DIR = DATA / "gltf" / "vrm"

EXPECTED_COUNTS = {0: 1, 1: 18, 2: 71, 3: 94, 4: 146}
LOAS = list(EXPECTED_COUNTS)

# Real BVH files and the convention each one uses. sinusoidal.bvh and
# usdBVHAnim_test_bvh.bvh are synthetic rigs (base/child1…, Root/Foo).
BVH_CONVENTIONS = {
    "01_01.bvh": "cmu-mb",
    "35_17.bvh": "cmu-mb",
    "35_01_first210.bvh": "cmu-mb",
    **{f"cmu16/16_{take}.bvh": "cmu-mb" for take in ("23", "27", "34", "41", "43", "50", "57")},
    "131_01.bvh": "cmu-3dsmax",
    "131_02.bvh": "cmu-3dsmax",
    "131_03.bvh": "cmu-3dsmax",
    "bvhio_example.bvh": "biovision",
}
SYNTHETIC_BVH = ("sinusoidal.bvh", "usdBVHAnim_test_bvh.bvh")

_JOINT_LINE = re.compile(r"^\s*(ROOT|JOINT)\s+(\S+)", re.MULTILINE)


def bvh_hierarchy(path: Path) -> tuple[list[str], list[int]]:
    """Joint names (ROOT/JOINT lines) and parent indices from a BVH header."""
    text = path.read_text(encoding="latin-1").split("MOTION")[0]
    names: list[str] = []
    parents: list[int] = []
    stack: list[int | None] = []
    pending: int | None = None
    for token in re.findall(r"ROOT\s+\S+|JOINT\s+\S+|End Site|\{|\}", text):
        if token == "{":
            stack.append(pending)
            pending = None
        elif token == "}":
            stack.pop()
        elif token == "End Site":
            pending = None
        else:
            names.append(token.split()[1])
            enclosing = [index for index in stack if index is not None]
            parents.append(enclosing[-1] if enclosing else -1)
            pending = len(names) - 1
    regex_names = [match.group(2) for match in _JOINT_LINE.finditer(text)]
    assert regex_names == names
    return names, parents


def require(path: Path) -> Path:
    if not path.exists():
        pytest.skip(f"test data {path} not available")
    return path


def table_parents(loa: int) -> dict[str, str | None]:
    return {joint.name: joint.parent for joint in hanim.joints(loa)}


def hanim_ancestors(name: str, loa: int) -> list[str]:
    parents = table_parents(loa)
    result = []
    current = parents.get(name)
    while current is not None:
        result.append(current)
        current = parents[current]
    return result


def is_hanim_ancestor(ancestor: str, descendant: str) -> bool:
    """Whether ``ancestor`` is above ``descendant`` in some LOA table that has both."""
    for loa in LOAS:
        names = set(hanim.joint_names(loa))
        if ancestor in names and descendant in names:
            return ancestor in hanim_ancestors(descendant, loa)
    return False


def assert_hierarchy_consistent(names: list[str], parents: list[int], targets: tuple[str, ...]) -> None:
    """Each mapped joint's nearest mapped source ancestor maps to an H-Anim ancestor of it."""
    for index, target in enumerate(targets):
        if not target:
            continue
        ancestor = parents[index]
        while ancestor >= 0 and not targets[ancestor]:
            ancestor = parents[ancestor]
        if ancestor >= 0:
            assert is_hanim_ancestor(targets[ancestor], target), (names[index], target, targets[ancestor])
    # The converse: an H-Anim ancestor comes from a source ancestor. The one
    # documented exception is CMU's LHipJoint, a left-leg bone given the
    # pelvis joint sacroiliac, which is above both hips.
    source_ancestors = []
    for index in range(len(names)):
        chain, current = set(), parents[index]
        while current >= 0:
            chain.add(current)
            current = parents[current]
        source_ancestors.append(chain)
    for upper, upper_target in enumerate(targets):
        for lower, lower_target in enumerate(targets):
            if not upper_target or not lower_target or upper == lower:
                continue
            if is_hanim_ancestor(upper_target, lower_target) and upper not in source_ancestors[lower]:
                assert (names[upper], upper_target) == ("LHipJoint", "sacroiliac"), (names[upper], names[lower])


# ---------------------------------------------------------------------------
# Tables
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("loa", LOAS)
def test_joint_count_per_loa(loa):
    assert len(hanim.joints(loa)) == EXPECTED_COUNTS[loa]
    assert len(set(hanim.joint_names(loa))) == EXPECTED_COUNTS[loa]


@pytest.mark.parametrize("loa", LOAS)
def test_parents_come_before_children_and_root_is_humanoid_root(loa):
    seen: set[str] = set()
    for joint in hanim.joints(loa):
        if joint.parent is None:
            assert joint.name == "humanoid_root"
        else:
            assert joint.parent in seen, joint
        seen.add(joint.name)
    assert hanim.joint_names(loa)[0] == "humanoid_root"


def test_loa1_joints_are_the_standard_set():
    assert set(hanim.joint_names(1)) == {
        "humanoid_root", "sacroiliac", "vl5", "skullbase",
        *(f"{side}{stem}" for side in ("l_", "r_") for stem in (
            "hip", "knee", "talocrural", "metatarsophalangeal", "shoulder", "elbow", "radiocarpal")),
    }  # fmt: skip


def test_every_joint_survives_to_the_next_loa_except_the_loa4_foot_renames():
    for loa in range(4):
        dropped = set(hanim.joint_names(loa)) - set(hanim.joint_names(loa + 1))
        if loa < 3:
            assert dropped == set()
        else:
            assert dropped == {
                f"{side}{stem}"
                for side in ("l_", "r_")
                for stem in ("tarsometatarsal", "metatarsophalangeal", "tarsal_interphalangeal")
            }
            assert dropped == set(hanim.LOA4_FOOT_RENAMES)
            for old in dropped:
                assert hanim.LOA4_FOOT_RENAMES[old] == old + "_1"
                assert hanim.joint_at_loa(old, 4) == old + "_1"
                assert hanim.joint_at_loa(old + "_1", 3) == old


def test_lower_loa_parents_stay_ancestors_at_higher_loa():
    for loa in range(4):
        lower = table_parents(loa)
        for name, parent in lower.items():
            if parent is None:
                continue
            upper_name = hanim.joint_at_loa(name, loa + 1)
            upper_parent = hanim.joint_at_loa(parent, loa + 1)
            assert upper_parent in hanim_ancestors(upper_name, loa + 1), (loa, name, parent)


def _mirror(name: str | None) -> str | None:
    if name is None:
        return None
    if name.startswith("l_"):
        return "r_" + name[2:]
    if name.startswith("r_"):
        return "l_" + name[2:]
    return name


@pytest.mark.parametrize("loa", LOAS)
def test_tables_are_left_right_symmetric(loa):
    by_name = {joint.name: joint for joint in hanim.joints(loa)}
    for joint in by_name.values():
        twin = by_name[_mirror(joint.name)]
        assert twin.parent == _mirror(joint.parent)
        assert twin.segment == _mirror(joint.segment)
        assert twin.segment_aliases == tuple(_mirror(alias) for alias in joint.segment_aliases)
        if joint.name.startswith(("l_", "r_")):
            assert twin.sites == tuple(_mirror(site) for site in joint.sites)
        else:
            assert sorted(map(_mirror, joint.sites)) == sorted(joint.sites)


@pytest.mark.parametrize("loa", LOAS)
def test_every_segment_alias_and_site_of_the_tables_is_known(loa):
    for joint in hanim.joints(loa):
        assert hanim.is_known_joint(joint.name)
        assert hanim.is_known_segment(joint.segment)
        for alias in joint.segment_aliases:
            assert hanim.is_known_segment(alias)
        for site in joint.sites:
            assert hanim.is_known_site(site)
            assert hanim.site_kind(site) == ("end_effector" if site == "skull_tip" else "landmark")


def test_table_quirks_are_resolved():
    loa4 = {joint.name: joint for joint in hanim.joints(4)}
    assert loa4["l_talocrural"].segment == "l_talus"
    assert loa4["l_talocrural"].segment_aliases == ("l_hindfoot",)
    assert loa4["r_talocrural"].segment_aliases == ("r_hindfoot",)  # the table says l_hindfoot
    assert loa4["l_radiocarpal"].segment == "l_carpal"
    assert loa4["l_radiocarpal"].segment_aliases == ("l_hand",)
    assert loa4["r_midcarpal_2"].segment == "r_trapezoid"  # the table says l_trapezoid
    assert set(hanim_data.FIXES) == {
        (4, "r_talocrural", "segment_alias", "l_hindfoot", "r_hindfoot"),
        (4, "r_midcarpal_2", "segment", "l_trapezoid", "r_trapezoid"),
    }
    loa1 = {joint.name: joint for joint in hanim.joints(1)}
    assert loa1["l_talocrural"].segment == "l_hindfoot"
    assert loa1["l_talocrural"].segment_aliases == ("l_talus",)
    assert loa1["l_metatarsophalangeal"].segment == "l_middistal"
    assert loa1["l_metatarsophalangeal"].segment_aliases == ("l_tarsal_proximal_phalanx",)
    assert loa1["l_radiocarpal"].segment == "l_hand"
    renamed = {joint.name: joint.renamed_from for joint in hanim.joints(4) if joint.renamed_from}
    assert renamed == {
        f"{side}{stem}_1": f"{side}{stem}"
        for side in ("l_", "r_")
        for stem in ("tarsometatarsal", "tarsal_interphalangeal")
    }


def test_joint_loa_is_the_lowest_table_and_agrees_with_the_tags():
    first: dict[str, int] = {}
    for loa in LOAS:
        for name in hanim.joint_names(loa):
            first.setdefault(name, loa)
    for loa in LOAS:
        tags = {row[0]: row[5] for row in hanim_data.TABLES[loa]}
        for joint in hanim.joints(loa):
            assert joint.loa == first[joint.name]
            expected_tag = first[joint.renamed_from] if joint.renamed_from else joint.loa
            assert tags[joint.name] == expected_tag, joint.name


def test_generated_data_matches_the_reference_tables():
    source = REFERENCE / "hanim-2.0-hierarchy.md"
    if not source.exists():
        pytest.skip(f"{source} not available")
    spec = importlib.util.spec_from_file_location("gen_hanim_tables", REPO / "tools" / "gen_hanim_tables.py")
    generator = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(generator)
    shipped = (REPO / "vrz_cli" / "hanim" / "tables.py").read_text(encoding="utf-8")
    assert generator.generate(source) == shipped


@pytest.mark.parametrize("bad", [-1, 5, 2.0, "2", True, None])
def test_bad_loa_is_a_usage_error(bad):
    with pytest.raises(UsageError, match="level of articulation"):
        hanim.joints(bad)
    with pytest.raises(UsageError):
        hanim.reference_skeleton(bad)


def test_missing_joints_lists_what_a_mapping_lacks():
    names = set(hanim.joint_names(1)) - {"sacroiliac", "l_radiocarpal"}
    assert hanim.missing_joints(names, 1) == ("sacroiliac", "l_radiocarpal")
    assert hanim.missing_joints(hanim.joint_names(2), 2) == ()


# ---------------------------------------------------------------------------
# Names
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "expected"),
    [
        ("humanoid_root", "humanoid_root"),
        ("HumanoidRoot", "humanoid_root"),
        ("l_ankle", "l_talocrural"),
        ("r_ankle", "r_talocrural"),
        ("l_wrist", "l_radiocarpal"),
        ("vt1", "vt1"),
        ("VT1", "vt1"),
        ("l_midtarsal", "l_tarsometatarsal"),
        ("l_subtalar", "l_talocalcaneonavicular"),
        ("l_metatarsal", "l_metatarsophalangeal"),
        ("l_thumb1", "l_carpometacarpal_1"),
        ("r_index1", "r_metacarpophalangeal_2"),
        ("l_pinky3", "l_carpal_distal_interphalangeal_5"),
        ("L Ankle", "l_talocrural"),
        ("  Humanoid-Root ", "humanoid_root"),
        ("hanim_l_hip", "l_hip"),
        ("L_Tarsometatarsal_1", "l_tarsometatarsal_1"),
        ("Skull Base", "skullbase"),
    ],
)
def test_canonical_joint_name(name, expected):
    assert hanim.canonical_joint_name(name) == expected


@pytest.mark.parametrize("name", ["", "Hips", "LeftUpLeg", "l_hand", "skull_tip", "l_ankles", 42, None])
def test_canonical_joint_name_rejects_unknown_names(name):
    assert hanim.canonical_joint_name(name) is None


def test_lenient_spellings_of_every_joint_and_alias_resolve_to_it():
    for name in hanim.ALL_JOINT_NAMES:
        assert hanim.canonical_joint_name(name.upper()) == name
        assert hanim.canonical_joint_name(name.replace("_", " ")) == name
    for alias, target in hanim.LEGACY_JOINT_ALIASES.items():
        assert hanim.is_known_joint(target)
        assert not hanim.is_known_joint(alias)
        assert hanim.canonical_joint_name(alias) == target
        assert hanim.canonical_joint_name(alias.upper()) == target


def test_is_known_joint_is_exact():
    assert hanim.is_known_joint("l_talocrural")
    assert hanim.is_known_joint("l_tarsometatarsal")
    assert hanim.is_known_joint("l_tarsometatarsal_1")
    assert not hanim.is_known_joint("l_ankle")
    assert not hanim.is_known_joint("L_talocrural")


@pytest.mark.parametrize(
    ("name", "kind"),
    [
        ("skull_tip", "end_effector"),
        ("l_hand_tip", "end_effector"),
        ("l_carpal_distal_phalanx_2_tip", "end_effector"),
        ("r_tarsal_distal_phalanx_tip", "end_effector"),
        ("skull_view", "viewpoint"),
        ("l_eyeball_view", "viewpoint"),
        ("sellion", "landmark"),
        ("sellion_pt", "landmark"),
        ("l_radiale", "landmark"),
        ("l_radiale_pt", "landmark"),
        ("l_hand_pt", "other"),
        ("l_forearm_watch_pt", "other"),
    ],
)
def test_site_kinds(name, kind):
    assert hanim.is_known_site(name)
    assert hanim.site_kind(name) == kind
    assert hanim.USD_SITE_KINDS[kind] in {"endEffector", "viewpoint", "landmark"}


@pytest.mark.parametrize("name", ["foo_tip", "l_hip_tip", "sellion_view", "watch_pt", "skull", "", "l_hand"])
def test_unknown_sites(name):
    assert not hanim.is_known_site(name)
    assert hanim.site_kind(name) is None


def test_segments():
    assert hanim.is_known_segment("l_hindfoot")
    assert hanim.is_known_segment("l_talus")
    assert hanim.is_known_segment("r_trapezoid")
    assert not hanim.is_known_segment("l_talocrural")
    assert hanim.segment_for_joint("skullbase") == "skull"
    assert hanim.segment_for_joint("l_radiocarpal") == "l_hand"
    assert hanim.segment_for_joint("l_radiocarpal", 3) == "l_carpal"
    assert hanim.segment_for_joint("l_talocrural") == "l_hindfoot"
    assert hanim.segment_for_joint("l_talocrural", 4) == "l_talus"
    assert hanim.segment_for_joint("HumanoidRoot") == "sacrum"
    assert hanim.segment_for_joint("l_carpometacarpal_1", 1) is None
    assert hanim.segment_for_joint("LeftHand") is None


def test_end_effector_sites():
    assert hanim.end_effector_site("skullbase") == "skull_tip"
    assert hanim.end_effector_site("l_radiocarpal") == "l_hand_tip"
    assert hanim.end_effector_site("l_radiocarpal", 2) == "l_carpal_tip"
    assert hanim.end_effector_site("r_metatarsophalangeal") == "r_middistal_tip"
    assert hanim.end_effector_site("l_carpal_distal_interphalangeal_2") == "l_carpal_distal_phalanx_2_tip"
    for name in hanim.ALL_JOINT_NAMES:
        assert hanim.site_kind(hanim.end_effector_site(name)) == "end_effector"
    with pytest.raises(BadDataError, match="'LeftHand'"):
        hanim.end_effector_site("LeftHand")
    with pytest.raises(BadDataError, match="LOA-1"):
        hanim.end_effector_site("vt6", 1)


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


# ---------------------------------------------------------------------------
# Mapping files
# ---------------------------------------------------------------------------


def write(tmp_path: Path, text: str, name: str = "rig.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_mapping_file_extends_a_preset(tmp_path):
    path = write(
        tmp_path,
        "# vrz joint mapping\n"
        'base = "cmu-mb"\n'
        "\n"
        "[joints]\n"
        '"My Hips" = "humanoid_root"   # replaces Hips\n'
        "Spine3 = \"vt1\"\n"
        "'Left Pinky' = \"l_metacarpophalangeal_5\"\n"
        'RHipJoint = ""\n'
        'LHipJoint = ""\n',
    )
    preset = hanim.load_mapping_file(path)
    assert preset.name == "rig"
    assert "cmu-mb" in preset.description
    assert preset.joints["My Hips"] == "humanoid_root"
    assert "Hips" not in preset.joints
    assert preset.joints["Spine3"] == "vt1"
    assert preset.joints["Left Pinky"] == "l_metacarpophalangeal_5"
    assert preset.joints["LeftUpLeg"] == "l_hip"
    assert preset.aliases["LFingers"] == "LeftHandIndex1"
    assert {"LHipJoint", "RHipJoint"} <= preset.unmapped
    names = ["My Hips", "Hips", "LHipJoint", "Spine3", "LFingers", "Left_Pinky"]
    assert hanim.map_joint_names(names, preset) == (
        "humanoid_root", "", "", "vt1", "l_metacarpophalangeal_2", "l_metacarpophalangeal_5",
    )  # fmt: skip


def test_mapping_file_without_base_and_with_inline_table(tmp_path):
    path = write(
        tmp_path, 'name = "tiny"\ndescription = "two joints"\njoints = { root = "humanoid_root", "lhip" = "l_hip" }\n'
    )
    preset = hanim.load_mapping_file(path)
    assert (preset.name, preset.description) == ("tiny", "two joints")
    assert preset.joints == {"root": "humanoid_root", "lhip": "l_hip"}
    assert preset.aliases == {} and preset.unmapped == frozenset()


def test_mapping_file_entry_replaces_base_entry_with_the_same_target(tmp_path):
    path = write(tmp_path, 'base = "cmu-mb"\n[joints]\nChest = "vt6"\n')
    preset = hanim.load_mapping_file(path)
    assert preset.joints["Chest"] == "vt6"
    assert "Spine1" not in preset.joints
    assert hanim.map_joint_names(["Spine1", "Chest"], preset) == ("", "vt6")


@pytest.mark.parametrize(
    ("text", "line", "message"),
    [
        ('base = "cmu-mb"\n[joints]\nHips = humanoid_root\n', 3, "invalid TOML"),
        ('[joints]\nHips = "humanoid_root"\nHips = "vl5"\n', 3, "invalid TOML"),
        ('# comment\n[joints]\nHips = "humanoid_root"\n"Left Up Leg" = "l_thigh"\n', 4, "joint 'l_thigh'"),
        ('[joints]\nHips = "HumanoidRoot"\n', 2, "did you mean 'humanoid_root'"),
        ('[joints]\nA = "l_hip"\nB = "l_knee"\n\n  C = "l_hip"  # again\n', 5, "mapped from both 'A' and 'C'"),
        ('\n\nbase = "cmu-max"\n[joints]\n', 3, "unknown base preset 'cmu-max'"),
        ('base = 3\n', 1, "'base' must be a string"),
        ('[joints]\nHips = 7\n', 2, "must be a string, got 7"),
        ('\nbones = {}\n', 2, "unknown key 'bones'"),
        ('joints = "Hips"\n', 1, "'joints' must be a table"),
    ],
)
def test_mapping_file_errors_carry_file_and_line(tmp_path, text, line, message):
    path = write(tmp_path, text)
    with pytest.raises(BadDataError, match=re.escape(message)) as raised:
        hanim.load_mapping_file(path)
    assert raised.value.where == f"{path}:{line}"
    assert raised.value.exit_code == 1


def test_mapping_file_that_is_not_utf8(tmp_path):
    path = tmp_path / "latin.toml"
    path.write_bytes(b'[joints]\n"H\xfcfte" = "humanoid_root"\n')
    with pytest.raises(BadDataError, match="UTF-8") as raised:
        hanim.load_mapping_file(path)
    assert raised.value.where == f"{path}:2"


def test_missing_mapping_file_is_a_usage_error(tmp_path):
    with pytest.raises(UsageError) as raised:
        hanim.load_mapping_file(tmp_path / "absent.toml")
    assert raised.value.where == str(tmp_path / "absent.toml")
    assert raised.value.exit_code == 2


# ---------------------------------------------------------------------------
# Reference skeleton
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("loa", LOAS)
def test_reference_skeleton_topology_matches_the_table(loa):
    reference = hanim.reference_skeleton(loa)
    assert reference.joint_names == hanim.joint_names(loa)
    assert reference.rest_positions.shape == (EXPECTED_COUNTS[loa], 3)
    assert np.all(np.isfinite(reference.rest_positions))
    assert reference.parents.dtype == np.int64
    for index, joint in enumerate(hanim.joints(loa)):
        parent = reference.parents[index]
        assert (joint.parent is None) == (parent == -1)
        if parent >= 0:
            assert parent < index and reference.joint_names[parent] == joint.parent


@pytest.mark.parametrize("loa", [1, 2, 3, 4])
def test_reference_skeleton_is_an_adult_standing_on_the_floor(loa):
    reference = hanim.reference_skeleton(loa)
    sites = reference.site_world_positions()
    everything = np.concatenate((reference.rest_positions, sites))
    assert reference.height() == pytest.approx(1.75, abs=0.01)
    assert 0.0 <= everything[:, 1].min() < 0.03
    named = dict(zip(reference.joint_names, reference.rest_positions))
    assert named["l_hip"][1] == pytest.approx(0.52 * 1.75, abs=0.03)
    assert named["l_shoulder"][0] > 0.1  # left side at +X
    assert named["l_radiocarpal"][1] < named["l_elbow"][1] < named["l_shoulder"][1]  # arms hang down
    assert abs(named["l_radiocarpal"][0] - named["l_shoulder"][0]) < 0.05
    toe_tips = [
        position
        for site, position in zip(reference.sites, sites)
        if site.name.startswith("l_") and site.kind == "end_effector" and position[1] < 0.1
    ]
    assert toe_tips and all(position[2] > named["l_talocrural"][2] + 0.1 for position in toe_tips)  # toes forward


@pytest.mark.parametrize("loa", LOAS)
def test_reference_skeleton_is_mirror_symmetric(loa):
    reference = hanim.reference_skeleton(loa)
    positions = dict(zip(reference.joint_names, reference.rest_positions))
    for name, position in positions.items():
        twin = positions[_mirror(name)]
        np.testing.assert_allclose(twin, position * np.array([-1.0, 1.0, 1.0]), atol=1e-12)
        if not name.startswith(("l_", "r_")):
            assert position[0] == 0.0
    site_positions = dict(zip((site.name for site in reference.sites), reference.site_world_positions()))
    for name, position in site_positions.items():
        np.testing.assert_allclose(site_positions[_mirror(name)], position * np.array([-1.0, 1.0, 1.0]), atol=1e-12)


@pytest.mark.parametrize("loa", [1, 2, 3, 4])
def test_reference_skeleton_has_no_zero_length_bones(loa):
    reference = hanim.reference_skeleton(loa)
    lengths = np.linalg.norm(reference.local_translations()[1:], axis=1)
    assert lengths.min() > 0.005
    # Siblings may share a point only at the eye (eyelid and eyeball).
    rounded = {tuple(np.round(position, 6)) for position in reference.rest_positions}
    shared = len(reference.joint_names) - len(rounded)
    assert shared == (2 if loa >= 3 else 0)


@pytest.mark.parametrize("loa", [2, 3, 4])
def test_reference_spine_rises_and_fingers_point_down(loa):
    reference = hanim.reference_skeleton(loa)
    positions = dict(zip(reference.joint_names, reference.rest_positions))
    chain = ["skullbase", *hanim_ancestors("skullbase", loa)][::-1]
    heights = [positions[name][1] for name in chain[1:]]  # from vl5 up to the skull
    assert all(upper > lower for lower, upper in zip(heights, heights[1:]))
    wrist = positions["l_radiocarpal"]
    for joint in hanim.joints(loa):
        if "carp" in joint.name and joint.name.startswith("l_") and joint.name != "l_radiocarpal":
            assert positions[joint.name][1] < wrist[1]
    digits = [positions[f"l_metacarpophalangeal_{digit}"][2] for digit in range(2, 6)]
    assert digits == sorted(digits, reverse=True)  # index in front, little finger behind


@pytest.mark.parametrize("loa", [1, 2, 3, 4])
def test_every_limb_leaf_has_a_tip_site(loa):
    reference = hanim.reference_skeleton(loa)
    parents = set(reference.parents[reference.parents >= 0].tolist())
    head_parts = {
        index
        for index, parent in enumerate(reference.parents)
        if parent >= 0 and reference.joint_names[parent] == "skullbase"
    }
    tips = {site.joint: site for site in reference.sites if site.kind == "end_effector"}
    for index, name in enumerate(reference.joint_names):
        if index in parents or index in head_parts or index == 0:
            continue
        assert index in tips, name
        assert tips[index].name == hanim.end_effector_site(name, loa)
        assert np.linalg.norm(tips[index].offset) > 0.005
    for site in reference.sites:
        assert hanim.site_kind(site.name) == site.kind


def test_reference_sites_unpack_as_name_joint_offset():
    reference = hanim.reference_skeleton(1)
    name, joint, offset = reference.sites[0]
    assert (name, joint) == (reference.sites[0].name, reference.sites[0].joint)
    assert reference.joint_names[joint] == "sacroiliac" and name == "r_iliocristale"
    assert offset.shape == (3,)
    tip = next(site for site in reference.sites if site.name == "l_hand_tip")
    assert tip.kind == "end_effector"
    assert reference.rest_positions[tip.joint][1] - tip.offset[1] > reference.rest_positions[tip.joint][1]


def test_reference_joints_keep_their_positions_across_loas():
    highest = {}
    for loa in LOAS:
        reference = hanim.reference_skeleton(loa)
        for name, position in zip(reference.joint_names, reference.rest_positions):
            if name in highest:
                np.testing.assert_array_equal(highest[name], position)
            highest[name] = position
    for old, new in hanim.LOA4_FOOT_RENAMES.items():
        np.testing.assert_array_equal(highest[old], highest[new])


def test_reference_to_skeleton_reproduces_positions_with_fk():
    reference = hanim.reference_skeleton(4)
    skeleton = reference.to_skeleton()
    assert skeleton.joint_names == reference.joint_names
    np.testing.assert_allclose(skeleton.rest_world_positions(), reference.rest_positions, atol=1e-12)
    _, world = forward_kinematics(skeleton.parents, skeleton.rest_rotations[None], skeleton.rest_translations[None])
    np.testing.assert_allclose(world[0], reference.rest_positions, atol=1e-12)
    assert skeleton.height() == pytest.approx(np.ptp(reference.rest_positions[:, 1]))


def test_reference_loa0_is_a_single_root_at_the_pelvis():
    reference = hanim.reference_skeleton(0)
    assert reference.joint_names == ("humanoid_root",)
    assert reference.parents.tolist() == [-1]
    assert 0.8 < reference.rest_positions[0, 1] < 1.1
    assert reference.sites == ()


def test_reference_skeleton_is_deterministic():
    first, second = hanim.reference_skeleton(4), hanim.reference_skeleton(4)
    assert first.rest_positions.tobytes() == second.rest_positions.tobytes()
    assert [site.name for site in first.sites] == [site.name for site in second.sites]
