"""Tests for the H-Anim tables and names (vrz_cli.hanim.names, vrz_cli.hanim.tables)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest
from support.hanim_tools import EXPECTED_COUNTS, LOAS, hanim_ancestors, mirror, table_parents

from vrz_cli import hanim
from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.hanim import tables as hanim_data

REPO = Path(__file__).resolve().parents[2]
REFERENCE = REPO.parent / "shared" / "reference"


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


@pytest.mark.parametrize("loa", LOAS)
def test_tables_are_left_right_symmetric(loa):
    by_name = {joint.name: joint for joint in hanim.joints(loa)}
    for joint in by_name.values():
        twin = by_name[mirror(joint.name)]
        assert twin.parent == mirror(joint.parent)
        assert twin.segment == mirror(joint.segment)
        assert twin.segment_aliases == tuple(mirror(alias) for alias in joint.segment_aliases)
        if joint.name.startswith(("l_", "r_")):
            assert twin.sites == tuple(mirror(site) for site in joint.sites)
        else:
            assert sorted(map(mirror, joint.sites)) == sorted(joint.sites)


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
    from support.tools import require_data

    source = require_data(REFERENCE / "hanim-2.0-hierarchy.md")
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
