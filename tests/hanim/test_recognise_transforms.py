"""The recogniser on skeletons changed so that only structure can answer: renamed, mirrored, re-rooted,
with helper roots and twist bones; and degenerate skeletons, refused with a reason, never a crash."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import BVH_DIR, SHARED_DATA
from hanim.test_recognise import loa1_score, load_bvh, load_character
from vrz_cli.core.skeleton import forward_kinematics
from vrz_cli.hanim.naming import resolve_naming
from vrz_cli.hanim.recognise import NotHumanoidError, recognise

SOURCES = ["bvh:35_17.bvh", "bvh:131_01.bvh", "bvh:bvhio_example.bvh", "gltf:valid/Asian_F_1_Casual.glb",
           "gltf:vrm/cryptovoxels.vrm", "gltf:vrm/debug_robot.vrm"]


def _case(source):
    kind, name = source.split(":")
    if kind == "bvh":
        skeleton, inputs = load_bvh(BVH_DIR / name)
        truth = resolve_naming(skeleton.source_names).hanim_joints
        tips = np.zeros(skeleton.joint_count)
        for joint, offset in inputs["tips"]:
            tips[joint] = np.linalg.norm(offset)
    else:
        skeleton, inputs, truth = load_character(SHARED_DATA / "gltf" / name)
        tips = np.zeros(skeleton.joint_count)
        # Which joints move vertices is structure too (end-marker chains move none).
        _WEIGHTED[source] = inputs["weighted"]
    _, rest = forward_kinematics(skeleton.parents, skeleton.rest_rotations[None], skeleton.rest_translations[None])
    return list(skeleton.source_names), [int(p) for p in skeleton.parents], rest[0], tips, list(truth)


_WEIGHTED: dict = {}


def _PARENTS_OF(parents, joint):
    return parents[joint]


def _renamed(names):
    return [f"j{index}" for index in range(len(names))]


def _mirrored(positions, truth):
    """Reflect across the sagittal plane: the joint on the left is now on the right."""
    flipped = positions * np.array([-1.0, 1.0, 1.0])
    swap = {"l_": "r_", "r_": "l_"}
    truth = [swap[t[:2]] + t[2:] if t[:2] in swap else t for t in truth]
    if "sacroiliac" in truth and truth[truth.index("sacroiliac")] and "l_hip" in truth:
        # CMU's per-side pelvis bones: sacroiliac is the one leading to the left hip, now the other one.
        return flipped, truth, True
    return flipped, truth, False


def _with_helpers(names, parents, positions, tips, truth):
    """A helper root far below the pelvis, and a twist leaf on every thigh, upper arm and forearm."""
    names = ["Reference", *names]
    parents = [-1, *[p + 1 if p >= 0 else 0 for p in parents]]
    positions = np.vstack([positions[:1] * 0 + np.array([0.0, -3.0, 2.0]), positions])
    tips = np.concatenate([[0.0], tips])
    truth = ["", *truth]
    for limb in ("l_hip", "r_hip", "l_shoulder", "r_shoulder", "l_elbow", "r_elbow"):
        if limb not in truth:
            continue
        joint = truth.index(limb)
        child = next(i for i, p in enumerate(parents) if p == joint)
        names.append(f"twist{len(names)}")
        parents.append(joint)
        positions = np.vstack([positions, (positions[joint] + positions[child]) / 2])
        tips = np.concatenate([tips, [0.0]])
        truth.append("")
    return names, parents, positions, tips, truth


def _rerooted(parents, new_root):
    """The same tree with ``new_root`` as its root (parent links along the old root path reversed)."""
    parents = list(parents)
    path = [new_root]
    while parents[path[-1]] >= 0:
        path.append(parents[path[-1]])
    for child, parent in zip(path, path[1:]):
        parents[parent] = child
    parents[new_root] = -1
    return parents


def _with_extras(names, parents, positions, tips, truth):
    """A tail of five joints behind the pelvis and a sword in the right hand: extras, never limbs."""
    names, parents, tips, truth = list(names), list(parents), np.asarray(tips, dtype=float), list(truth)
    positions = np.asarray(positions, dtype=float)
    pelvis, hand = truth.index("humanoid_root"), truth.index("r_radiocarpal")
    up = positions[truth.index("skullbase")] - positions[pelvis]
    size = float(np.linalg.norm(up))
    back = -np.array([0.0, 0.0, 1.0]) * size * 0.12 - up * 0.05
    previous = pelvis
    for index in range(5):
        names.append(f"tail{index}")
        parents.append(previous)
        positions = np.vstack([positions, positions[previous] + back])
        previous = len(names) - 1
    names += ["sword_grip", "sword_tip"]
    parents += [hand, len(names) - 2]
    positions = np.vstack([positions, positions[hand] + [0.0, -0.02, 0.03], positions[hand] + [0.0, -0.02, 0.03 + 0.5 * size]])
    tips = np.concatenate([tips, np.zeros(7)])
    truth += [""] * 7
    return names, parents, positions, tips, truth


def _a_pose(parents, positions, truth):
    """Each arm turned rigidly about its shoulder to hang 45° out from straight down (whatever the rest had)."""
    positions = np.array(positions, dtype=float)
    children = {}
    for joint, parent in enumerate(parents):
        children.setdefault(parent, []).append(joint)
    for side, sign in (("l_", 1.0), ("r_", -1.0)):
        shoulder, wrist = truth.index(side + "shoulder"), truth.index(side + "radiocarpal")
        current = positions[wrist] - positions[shoulder]
        current /= np.linalg.norm(current)
        outward = np.sign(positions[shoulder][0] - positions[truth.index("humanoid_root")][0]) or sign
        goal = np.array([outward, -1.0, 0.0]) / np.sqrt(2.0)
        axis = np.cross(current, goal)
        sine, cosine = np.linalg.norm(axis), float(current @ goal)
        if sine < 1e-9:
            continue
        k = axis / sine
        cross = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
        rotation = np.eye(3) + sine * cross + (1.0 - cosine) * cross @ cross
        stack = list(children.get(shoulder, []))
        while stack:
            joint = stack.pop()
            positions[joint] = positions[shoulder] + rotation @ (positions[joint] - positions[shoulder])
            stack.extend(children.get(joint, []))
    return positions


CHANGES = ["renamed", "mirrored", "renamed+mirrored", "helpers", "rerooted", "rerooted-foot", "renamed+extras",
           "renamed+a-pose"]
# bvhio's rig has no toes and no knee bend: mirrored with its names kept, only the names tell the
# sides (test_mirrored_rig_without_feet_keeps_its_names_sides).
STRUCTURE_CASES = [(source, change) for source in SOURCES for change in CHANGES
                   if not (change == "mirrored" and "bvhio" in source)]


@pytest.mark.parametrize(("source", "change"), STRUCTURE_CASES)
def test_structure_alone_names_the_loa1_joints(source, change):
    names, parents, positions, tips, truth = _case(source)
    if "helpers" in change:
        names, parents, positions, tips, truth = _with_helpers(names, parents, positions, tips, truth)
    if "mirrored" in change:
        positions, truth, per_side_pelvis = _mirrored(positions, truth)
        if per_side_pelvis:
            old = truth.index("sacroiliac")
            new = _PARENTS_OF(parents, truth.index("l_hip"))
            if new != old and not truth[new]:
                truth[old], truth[new] = "", "sacroiliac"
    if "renamed" in change:
        names = _renamed(names)
    if change == "rerooted":
        # Root the tree at the arm fork: the spine now runs down to the pelvis.
        parents = _rerooted(parents, parents[truth.index("l_shoulder")])
    if change == "rerooted-foot":
        parents = _rerooted(parents, truth.index("l_talocrural"))
    if "extras" in change:
        names, parents, positions, tips, truth = _with_extras(names, parents, positions, tips, truth)
    if "a-pose" in change:
        positions = _a_pose(parents, positions, truth)
    weighted = _WEIGHTED.get(source)
    if weighted is not None and len(weighted) != len(names):
        # Helpers and extras move no vertices (a helper root goes first, the rest at the end).
        front = 1 if "helpers" in change else 0
        weighted = np.concatenate([np.zeros(front, dtype=bool), weighted,
                                   np.zeros(len(names) - len(weighted) - front, dtype=bool)])
    found = recognise(names, parents, positions, tip_lengths=tips, weighted=weighted)
    correct, present, wrong = loa1_score(truth, found.hanim_joints)
    assert (correct, wrong) == (present, 0), [(n, t, f) for n, t, f in zip(names, truth, found.hanim_joints) if t != f]
    if "helpers" in change or "extras" in change:
        extras = ("twist", "Reference", "tail", "sword")
        assert all(name == "" for name, joint in zip(found.hanim_joints, names) if joint.startswith(extras))


def test_mirrored_rig_without_feet_keeps_its_names_sides():
    names, parents, positions, tips, truth = _case("bvh:bvhio_example.bvh")
    mirrored, _, _ = _mirrored(positions, truth)
    found = recognise(names, parents, mirrored, tip_lengths=tips)
    correct, present, wrong = loa1_score(truth, found.hanim_joints)
    assert (correct, wrong) == (present, 0)


def test_mirrored_rig_with_names_left_in_place_warns():
    names, parents, positions, tips, truth = _case("bvh:35_17.bvh")
    positions, truth, _ = _mirrored(positions, truth)
    found = recognise(names, parents, positions, tip_lengths=tips)
    assert loa1_score(truth, found.hanim_joints)[0] >= 17
    assert any("other way round" in warning for warning in found.warnings)


def _refused(names, parents, positions, match):
    with pytest.raises(NotHumanoidError, match=r"^not recognised as a humanoid: " + match):
        recognise(names, parents, positions)


def test_all_offsets_zero():
    names, parents, positions, _, _ = _case("bvh:35_17.bvh")
    _refused(names, parents, np.zeros_like(positions), "every joint is at the same point")


def test_single_chain():
    _refused([f"j{i}" for i in range(20)], [-1, *range(19)], np.c_[np.zeros(20), np.arange(20.0), np.zeros(20)],
             "the joints form a single chain")


def test_one_joint():
    _refused(["root"], [-1], np.zeros((1, 3)), "only 1 joint")


def test_ten_thousand_joints():
    rng = np.random.default_rng(1)
    parents = [-1, *(int(rng.integers(0, i)) for i in range(1, 10_000))]
    _refused([f"j{i}" for i in range(10_000)], parents, rng.normal(size=(10_000, 3)), "10000 joints")


def test_random_trees_never_crash():
    rng = np.random.default_rng(7)
    for count in (2, 3, 5, 12, 40, 200):
        for _ in range(20):
            parents = [-1, *(int(rng.integers(0, i)) for i in range(1, count))]
            try:
                recognise([f"j{i}" for i in range(count)], parents, rng.normal(size=(count, 3)))
            except NotHumanoidError as error:
                assert str(error).startswith("not recognised as a humanoid: ")


def test_invalid_parents_and_cycles():
    _refused(["a", "b", "c"], [-1, 5, 0], np.eye(3), "joint 1 has the invalid parent")
    _refused(["a", "b", "c"], [-1, 2, 1], np.eye(3), "the joint parents form a cycle")


def test_non_finite_positions():
    names, parents, positions, _, _ = _case("bvh:35_17.bvh")
    _refused(names, parents, np.full_like(positions, np.nan), "the joint positions are not finite")
