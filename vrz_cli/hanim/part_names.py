"""H-Anim names for the parts of a recognised humanoid: trunk, legs and feet, arms and fingers, head.

:mod:`vrz_cli.hanim.recognise` finds the :class:`Body` (the two limb pairs, the
spine path, the head chain) and the pose's directions (:class:`Scene`); the
functions here turn that into joint names, each with a confidence and a
reason, in a :class:`Draft`. A name is given once: the first part to claim a
joint keeps it. Names are HAnim 2.0 joints of LOA 2 wherever the skeleton
has the detail (eyes: LOA 3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from vrz_cli.hanim import name_hints

SPINE_ALL = ("vl5", "vl4", "vl3", "vl2", "vl1", "vt12", "vt11", "vt10", "vt9", "vt8", "vt7", "vt6", "vt5", "vt4",
             "vt3", "vt2", "vt1")
"""Every vertebra from the pelvis to the arm fork (LOA 3–4), bottom first."""
# By joint count: what the presets give (1–3 as Biovision, Mixamo and VRM), LOA 2's column (6).
SPINE_BY_COUNT = {1: ("vl5",), 2: ("vl5", "vl1"), 3: ("vl5", "vl1", "vt6"), 4: ("vl5", "vl3", "vl1", "vt6"),
                  5: ("vl5", "vl3", "vl1", "vt10", "vt6"), 6: ("vl5", "vl3", "vl1", "vt10", "vt6", "vt1")}
NECK_ALL = ("vc7", "vc6", "vc5", "vc4", "vc3", "vc2", "vc1")
NECK_BY_COUNT = {1: ("vc4",), 2: ("vc4", "vc2"), 3: ("vc6", "vc4", "vc2")}
FINGERS = {
    1: ("carpometacarpal_1", "metacarpophalangeal_1", "carpal_interphalangeal_1"),
    **{digit: (f"carpometacarpal_{digit}", f"metacarpophalangeal_{digit}", f"carpal_proximal_interphalangeal_{digit}",
               f"carpal_distal_interphalangeal_{digit}") for digit in (2, 3, 4, 5)},
}
"""Joints of each digit from the wrist out (1: thumb … 5: little finger), without the ``l_``/``r_``."""
_FINGER_WORDS = ((1, {"thumb"}), (2, {"index"}), (3, {"middle", "mid"}), (4, {"ring"}), (5, {"pinky", "little"}))


@dataclass(frozen=True)
class Limb:
    """One limb: its main line from the fork (markers left out) and the indices of its three joints in it."""

    fork: int
    line: tuple[int, ...]
    root: int                  # hip / shoulder
    middle: int                # knee / elbow
    end: int                   # ankle / wrist (-1: the chain ends at the middle joint)
    cost: float

    def joint(self, which: str) -> int:
        """The joint index of ``"root"``, ``"middle"`` or ``"end"`` (-1 when there is none)."""
        index = {"root": self.root, "middle": self.middle, "end": self.end}[which]
        return self.line[index] if index >= 0 else -1

    def fit(self) -> float:
        """How well the limb's bone lengths fit a limb's, as a factor in [0.5, 1]."""
        return max(0.5, math.exp(-self.cost / 12))


@dataclass(frozen=True)
class Body:
    """A reading of the skeleton as a humanoid: leg and arm pairs, the spine (leg fork … arm fork) and the
    head chain from the arm fork; ``cost`` sums the limbs' fit (lower is better)."""

    legs: tuple[Limb, Limb]
    arms: tuple[Limb, Limb]
    spine: tuple[int, ...]
    head: tuple[int, ...]
    cost: float


@dataclass(frozen=True, eq=False)
class Scene:
    """What the naming needs besides the body: the tree, its branches and markers, joint names (for hints),
    the pose's positions, its unit left axis, the pelvis position (the midline) and, when they can be
    trusted, which joints move vertices."""

    names: list[str]
    tree: object
    branches: object
    markers: frozenset[int]
    positions: np.ndarray
    left: np.ndarray
    midline: np.ndarray
    weighted: list[bool] | None = None


@dataclass
class Draft:
    """Names, confidences and reasons per joint, filled part by part; ``warnings`` for the reviewer."""

    names: list[str]
    confidence: list[float]
    reasons: list[str]
    warnings: list[str] = field(default_factory=list)

    @classmethod
    def empty(cls, count: int) -> "Draft":
        return cls([""] * count, [0.0] * count, ["not part of the humanoid (helper, prop or extra joint)"] * count)

    def put(self, joint: int, name: str, confidence: float, reason: str) -> None:
        """Name ``joint`` unless it has a name already (or there is no joint or name)."""
        if joint < 0 or not name or self.names[joint]:
            return
        self.names[joint] = name
        self.confidence[joint] = round(max(0.0, min(1.0, confidence)), 3)
        self.reasons[joint] = reason


def pick(by_count: dict, full: tuple[str, ...], count: int) -> tuple[str, ...]:
    """Names for ``count`` joints of a column: the table's, else spread evenly over ``full`` (first kept)."""
    if count in by_count:
        return by_count[count]
    if count >= len(full):
        return full + ("",) * (count - len(full))
    if count <= 1:
        return full[:count]
    return tuple(full[round(i * (len(full) - 1) / (count - 1))] for i in range(count))


def name_trunk(draft: Draft, scene: Scene, body: Body, legs: tuple[Limb, Limb], confidence: float) -> None:
    """``humanoid_root``, ``sacroiliac`` and the vertebrae up to the arm fork.

    The pelvis is the leg fork, or the tree's root next to it on the spine
    path (the H-Anim references: the root holds the spine, ``sacroiliac`` the
    legs). Per-side pelvis bones (CMU's ``LHipJoint``/``RHipJoint``) give
    ``sacroiliac`` to the left one, as the ``cmu-mb`` preset does.
    """
    parents = scene.tree.parents
    spine = list(body.spine)
    depth = {}
    for joint in spine:
        steps, walker = 0, joint
        while parents[walker] >= 0 and steps <= len(parents):
            walker = parents[walker]
            steps += 1
        depth[joint] = steps
    top = min(spine, key=lambda joint: depth[joint])
    root_index = 1 if spine.index(top) == 1 and top != spine[-1] else 0
    draft.put(spine[root_index], "humanoid_root", confidence, "pelvis: where the legs and the spine meet")
    if root_index == 1:
        draft.put(spine[0], "sacroiliac", confidence * 0.95, "pelvis: the joint both legs hang from")
    else:
        before = list(legs[0].line[:legs[0].root])
        if before:
            draft.put(before[0], "sacroiliac", confidence * 0.8, "pelvis: bone from the root to the left hip")
        for joint in legs[1].line[:legs[1].root]:
            draft.reasons[joint] = "pelvis: bone from the root to the right hip (H-Anim has one pelvis joint)"
    vertebrae = spine[root_index + 1:]
    for joint, label in zip(vertebrae, pick(SPINE_BY_COUNT, SPINE_ALL, len(vertebrae))):
        draft.put(joint, label, confidence * 0.9, "spine: between the pelvis and the arm fork")


def big_toe(scene: Scene, limb: Limb) -> list[int]:
    """The joints after the ankle along the big toe.

    A foot that fans out (LOA 4: medial and lateral columns, then five toes)
    is followed, at each fork with two or more real branches, into the one
    ending nearest the body's midline; other feet along their main line.
    """
    tree, branches, markers, positions = scene.tree, scene.branches, scene.markers, scene.positions
    previous, joint = limb.joint("middle"), limb.joint("end")
    toes: list[int] = []
    while len(toes) < 16:
        options = [u for u in tree.neighbours[joint] if u != previous and u not in markers]
        if not options:
            break
        lines = {u: branches.main_line(joint, u, markers) for u in options}
        real = [u for u in options if len(lines[u]) >= 2]
        if len(real) >= 2:
            chosen = min(real, key=lambda u: abs(float((positions[lines[u][-1]] - scene.midline) @ scene.left)))
        else:
            chosen = max(options, key=lambda u: branches.reach(joint, u))
        toes.append(chosen)
        previous, joint = joint, chosen
    return toes


def name_leg(draft: Draft, scene: Scene, limb: Limb, side: str, confidence: float) -> None:
    """Hip, knee, ankle and the toe joints of one leg (``side``: "left" or "right")."""
    s, word = ("l_" if side == "left" else "r_"), f"{side} leg"
    confidence *= limb.fit()
    draft.put(limb.joint("root"), f"{s}hip", confidence, f"{word}: first of its two long bones (thigh)")
    draft.put(limb.joint("middle"), f"{s}knee", confidence, f"{word}: between thigh and shin")
    if limb.end < 0:
        draft.warnings.append(f"the {word} ends at the knee: no ankle or toes in the joint tree")
        return
    draft.put(limb.joint("end"), f"{s}talocrural", confidence, f"{word}: end of the shin (ankle)")
    toes = big_toe(scene, limb)
    labels = {1: ("metatarsophalangeal",), 2: ("metatarsophalangeal", "tarsal_interphalangeal")}.get(
        len(toes), ("tarsometatarsal", "metatarsophalangeal", "tarsal_interphalangeal"))
    offset = max(0, len(toes) - len(labels))
    ankle = scene.positions[limb.joint("end")]
    first, last = (math.dist(scene.positions[toes[i]], ankle) for i in (0, -1)) if toes else (0.0, 0.0)
    if len(toes) >= 3 and first > 0.5 * last:
        # The first joint after the ankle is already at the ball of the foot: the rest are toe bones.
        labels, offset = ("metatarsophalangeal", "tarsal_interphalangeal"), 0
    for index, joint in enumerate(toes):
        if offset <= index < offset + len(labels):
            draft.put(joint, s + labels[index - offset], confidence * 0.95, f"{word}: foot joint after the ankle")


def name_arm(draft: Draft, scene: Scene, limb: Limb, side: str, confidence: float) -> None:
    """Clavicle (and scapula), shoulder, elbow, wrist and the fingers of one arm."""
    s, word = ("l_" if side == "left" else "r_"), f"{side} arm"
    confidence *= limb.fit()
    for joint, label in zip(limb.line[:limb.root], ("sternoclavicular", "acromioclavicular")):
        draft.put(joint, s + label, confidence * 0.95, f"{word}: before the upper arm (clavicle)")
    draft.put(limb.joint("root"), f"{s}shoulder", confidence, f"{word}: first of its two long bones (upper arm)")
    draft.put(limb.joint("middle"), f"{s}elbow", confidence, f"{word}: between upper arm and forearm")
    if limb.end < 0:
        return
    draft.put(limb.joint("end"), f"{s}radiocarpal", confidence, f"{word}: end of the forearm (wrist)")
    name_fingers(draft, scene, limb, s, confidence)


def _finger_digits(scene: Scene, lines: list[list[int]]) -> tuple[dict[int, list[int]], str, bool]:
    """Digit → finger chain, the reason, and whether structure and names disagreed."""
    hinted: dict[int, list[int]] = {}
    for line in lines:
        words = {token for joint in line for token in name_hints.tokens(scene.names[joint])}
        for digit, keys in _FINGER_WORDS:
            if words & keys:
                hinted.setdefault(digit, line)
    if len(lines) == 5:
        # The thumb's base stands apart from the other four; they follow by their distance from it.
        bases = np.array([scene.positions[line[0]] for line in lines])
        total = bases.sum(axis=0)
        thumb = max(range(5), key=lambda i: math.dist(bases[i], (total - bases[i]) / 4))
        order = sorted((i for i in range(5) if i != thumb), key=lambda i: math.dist(bases[i], bases[thumb]))
        digits = {1: lines[thumb], **{digit: lines[i] for digit, i in zip((2, 3, 4, 5), order)}}
        if hinted and any(hinted[digit] is not digits[digit] for digit in hinted):
            return hinted, "finger, told apart by its name", True
        return digits, "finger, told apart by where it leaves the palm", False
    if hinted and len(hinted) == len(lines):
        return hinted, "finger, told apart by its name", False
    return {}, "", False


def name_fingers(draft: Draft, scene: Scene, limb: Limb, s: str, confidence: float) -> None:
    """The fingers at the wrist (or at a single palm joint after it), when five or named.

    A finger whose first joint sits on the palm joint (CMU's ``FingerBase``)
    starts at the metacarpal; others (VRM, Mixamo) at the knuckle, and a
    fourth joint from the knuckle is the tip (Mixamo's ``*4``).
    """
    tree, markers, positions = scene.tree, scene.markers, scene.positions
    wrist, elbow = limb.joint("end"), limb.joint("middle")
    previous = limb.line[limb.end - 1] if limb.end > 0 else elbow
    fan_at = wrist
    outward = [u for u in tree.neighbours[wrist] if u != previous and u not in markers]
    if len(outward) == 1:
        further = [u for u in tree.neighbours[outward[0]] if u != wrist and u not in markers]
        if len(further) >= 2:
            fan_at, outward = outward[0], further
    lines = [[j for j in scene.branches.main_line(fan_at, u, markers) if j not in markers] for u in outward]
    lines = [line for line in lines if line]
    if scene.weighted is not None:
        # A branch at the hand that moves no vertices is a prop (a weapon's grip), not a finger.
        lines = [line for line in lines if any(scene.weighted[joint] for joint in line)]
    digits, reason, disagreed = _finger_digits(scene, lines)
    if disagreed:
        draft.warnings.append(f"{s[0]} hand: finger order from the structure differs from the names; names used")
    palm_scale = max(math.dist(positions[wrist], positions[elbow]) * 0.25, 1e-9)
    for digit, line in digits.items():
        labels = FINGERS[digit]
        if digit != 1:
            on_palm = math.dist(positions[line[0]], positions[fan_at]) < 0.2 * palm_scale
            labels = labels[:len(line)] if on_palm and len(line) < 4 else labels if on_palm else labels[1:]
        for joint, label in zip(line, labels):
            draft.put(joint, s + label, confidence * 0.85, reason)


def name_head(draft: Draft, scene: Scene, body: Body, confidence: float) -> None:
    """Neck vertebrae, ``skullbase``, and the eyes (a pair of branches either side) and jaw (by name).

    The skull is the first joint above the neck that branches (eyes, jaw),
    else the chain's last joint, unless that is a tipless leaf much longer
    than the bone before it: a head-top marker (Mixamo's ``HeadTop_End``).
    """
    tree, markers, positions = scene.tree, scene.markers, scene.positions
    head = [joint for joint in body.head if joint not in markers]
    if not head:
        return
    skull_index = len(head) - 1
    for index, joint in enumerate(head):
        below = head[index - 1] if index else body.spine[-1]
        onward = [u for u in tree.neighbours[joint] if u not in markers and u != below]
        if len(onward) >= 2 and (index > 0 or len(head) == 1):
            skull_index = index
            break
    else:
        last = head[-1]
        if (len(head) >= 3 and len(tree.neighbours[last]) == 1 and tree.tip_lengths[last] == 0.0
                and tree.lengths[last] > 1.3 * tree.lengths[head[-2]] > 0.0):
            skull_index = len(head) - 2
    neck = head[:skull_index]
    for joint, label in zip(neck, pick(NECK_BY_COUNT, NECK_ALL, len(neck))):
        draft.put(joint, label, confidence * 0.9, "neck: between the arm fork and the head")
    skull = head[skull_index]
    draft.put(skull, "skullbase", confidence * 0.95, "head: end of the chain above the arm fork")
    below = head[skull_index - 1] if skull_index > 0 else body.spine[-1]
    others = [u for u in tree.neighbours[skull] if u not in markers and u != below]
    sides = [(float((positions[u] - positions[skull]) @ scene.left), u) for u in others]
    lefts = [u for value, u in sides if value > 1e-6]
    rights = [u for value, u in sides if value < -1e-6]
    if len(lefts) == 1 and len(rights) == 1:
        reason = "head: the pair of short branches either side (eyes)"
        draft.put(lefts[0], "l_eyeball_joint", confidence * 0.7, reason)
        draft.put(rights[0], "r_eyeball_joint", confidence * 0.7, reason)
    for u in others:
        if name_hints.part(scene.names[u]) == "jaw":
            draft.put(u, "temporomandibular", confidence * 0.7, "head: branch named as the jaw")
