"""Tests for the H-Anim reference skeletons (vrz_cli.hanim.reference)."""

from __future__ import annotations

import numpy as np
import pytest
from support.hanim_tools import EXPECTED_COUNTS, LOAS, hanim_ancestors, mirror

from vrz_cli import hanim
from vrz_cli.core.skeleton import forward_kinematics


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
        twin = positions[mirror(name)]
        np.testing.assert_allclose(twin, position * np.array([-1.0, 1.0, 1.0]), atol=1e-12)
        if not name.startswith(("l_", "r_")):
            assert position[0] == 0.0
    site_positions = dict(zip((site.name for site in reference.sites), reference.site_world_positions()))
    for name, position in site_positions.items():
        np.testing.assert_allclose(site_positions[mirror(name)], position * np.array([-1.0, 1.0, 1.0]), atol=1e-12)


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
