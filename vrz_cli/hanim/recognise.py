"""Structure-first H-Anim recognition: which joint of any humanoid skeleton is which, without a naming map.

:func:`recognise` takes a joint tree (parents), the rest pose's world joint
positions (metres or any unit; only proportions and directions are used)
and optionally end-site lengths, per-joint "moves vertices" flags and a few
frames of world positions from a motion. It finds:

1. **Limbs by topology and bone lengths** (:mod:`vrz_cli.hanim.topology`):
   pairs of matching branches of one joint (twins); the legs and the arms
   are two twin pairs joined by the spine path, the head the remaining
   branch at the arm fork. Each limb's hip–knee–ankle (shoulder–elbow–wrist)
   is the pair of consecutive long bones that fits a limb's proportions, so
   pelvis bones, clavicles, twist joints and end markers fall into place;
   the names of the parts come from :mod:`vrz_cli.hanim.part_names`.
2. **Up, front and sides from a pose**: up runs from the legs to the arm
   fork, the legs must point away from it (else the next pose is tried: a
   motion frame when the rest pose lies down or is all zero; a quadruped such
   as the shared Fox has a horizontal spine and is refused). The front is
   where the toes point (else the knees bend to, else what the names say,
   else +Z, glTF's front); left is up × front, as in H-Anim (+Y up, +Z
   front, left at +X).
3. **Names as a check**: side tokens (``Left``, ``_L``, ``.L``, ``lThigh``)
   confirm the sides or, against a geometric answer, lower its confidence
   with a warning; end, twist and IK names mark helper joints.

The result (:class:`Recognition`) gives every joint an HAnim 2.0 name (``""``
for helpers, props, tails, fingers it cannot tell apart), a confidence in
[0, 1] and a reason. Anything that is not a biped raises
:class:`NotHumanoidError` ("not recognised as a humanoid: <reason>").
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np

from vrz_cli import hanim
from vrz_cli.errors import BadDataError
from vrz_cli.hanim import name_hints
from vrz_cli.hanim.naming import Naming
from vrz_cli.hanim.part_names import Body, Draft, Limb, Scene, name_arm, name_head, name_leg, name_trunk
from vrz_cli.hanim.topology import (Branches, build_tree, component_of, fan_index, find_twins, fit_pair,
                                    path_between)

logger = logging.getLogger(__name__)

#: ``hanim:convention`` of names found by this recogniser.
METHOD = "structure"
#: Skeletons above this many joints are refused (time and memory stay bounded).
MAX_JOINTS = 4096
#: The legs must point away from the spine within this angle (degrees) of straight down.
MAX_LEG_ANGLE = 55.0
#: At most this many twin pairs are tried as legs and as arms.
_MAX_TWINS = 8


class NotHumanoidError(BadDataError):
    """The skeleton is not a biped the recogniser can name: ``"not recognised as a humanoid: <reason>"``."""

    def __init__(self, reason: str, **kwargs):
        self.reason = reason
        super().__init__(f"not recognised as a humanoid: {reason}", **kwargs)


@dataclass(frozen=True)
class Recognition:
    """H-Anim names found by structure: per joint ``hanim_joints`` ("" unmapped), ``confidence`` and ``reasons``.

    ``pose`` says which pose gave the directions ("rest pose", "motion
    frame 12") and ``frame`` its clip frame (-1: the rest pose); ``facing``
    how the front (and so left and right) was told; ``warnings`` what a
    reviewer should look at.
    """

    joint_names: tuple[str, ...]
    hanim_joints: tuple[str, ...]
    confidence: tuple[float, ...]
    reasons: tuple[str, ...]
    pose: str
    facing: str
    warnings: tuple[str, ...] = ()
    frame: int = -1

    def naming(self) -> Naming:
        """The names as a :class:`~vrz_cli.hanim.naming.Naming` with convention :data:`METHOD`."""
        return Naming(METHOD, self.hanim_joints)

    def at_loa(self, loa: int) -> "Recognition":
        """Only the names that exist at ``loa`` (1: the 18 LOA-1 joints); the others become unmapped."""
        allowed = set(hanim.joint_names(loa))
        keep = [name if name in allowed else "" for name in self.hanim_joints]
        reasons = [reason if name else (reason if not old else f"{old} is above LOA {loa}")
                   for name, old, reason in zip(keep, self.hanim_joints, self.reasons)]
        return Recognition(self.joint_names, tuple(keep), tuple(c if n else 0.0 for n, c in zip(keep, self.confidence)),
                           tuple(reasons), self.pose, self.facing, self.warnings, self.frame)

    def mapped(self) -> dict[str, str]:
        """Source joint → H-Anim name, mapped joints only."""
        return {source: target for source, target in zip(self.joint_names, self.hanim_joints) if target}

    def summary(self) -> str:
        """One line: joints mapped, LOA-1 coverage, mean confidence, pose and facing."""
        mapped = [c for name, c in zip(self.hanim_joints, self.confidence) if name]
        loa1 = set(hanim.joint_names(1)) & set(self.hanim_joints)
        mean = sum(mapped) / len(mapped) if mapped else 0.0
        return (f"{len(mapped)} of {len(self.hanim_joints)} joints named by structure ({len(loa1)}/18 LOA-1, "
                f"mean confidence {mean:.2f}; directions from the {self.pose}, front from {self.facing})")


def _unit(vector: np.ndarray) -> np.ndarray | None:
    norm = math.sqrt(float(vector @ vector))
    return vector / norm if norm > 1e-12 else None


def _check_parents(parents: list[int]) -> None:
    count = len(parents)
    children: list[list[int]] = [[] for _ in range(count)]
    roots = []
    for joint, parent in enumerate(parents):
        if parent < -1 or parent >= count or parent == joint:
            raise NotHumanoidError(f"joint {joint} has the invalid parent {parent!r}")
        if parent < 0:
            roots.append(joint)
        else:
            children[parent].append(joint)
    seen = 0
    stack = list(roots)
    while stack:
        joint = stack.pop()
        seen += 1
        stack.extend(children[joint])
    if seen != count:
        raise NotHumanoidError("the joint parents form a cycle")


def _trusted_weights(tree, weighted):
    """``weighted`` as a list of bools when most joints with children move vertices, else None (a VRM whose
    mesh is a small gizmo skinned to a few bones says nothing about the others)."""
    if weighted is None:
        return None
    weighted = [bool(value) for value in np.asarray(weighted).reshape(-1)]
    if len(weighted) != len(tree.neighbours):
        return None
    inner = [joint for joint, others in enumerate(tree.neighbours) if len(others) > 1]
    if not inner or sum(weighted[joint] for joint in inner) < 0.5 * len(inner):
        return None
    return weighted


def _markers(tree, names, weighted) -> frozenset[int]:
    """Leaf joints that are end markers, twist or IK helpers: not followed along limbs or the head.

    ``weighted``: trusted per-joint weights (:func:`_trusted_weights`) or None.
    """
    result = set()
    for joint, others in enumerate(tree.neighbours):
        if len(others) != 1 or tree.tip_lengths[joint] > 0.0:
            continue
        if (weighted is not None and not weighted[joint]) or name_hints.is_marker_name(names[joint]):
            result.add(joint)
    if weighted is not None:
        # Exporters continue leaves with chains of bones that move nothing (HeadEnd_end_end…): three or
        # more unweighted joints in a row ending in a leaf are all markers. (A lone unweighted distal
        # finger joint before its end marker is a real joint.)
        for leaf in list(result):
            run, joint, previous = [leaf], leaf, -1
            while True:
                previous, joint = joint, tree.neighbours[joint][0] if previous == -1 else next(
                    (other for other in tree.neighbours[joint] if other != previous), -1)
                if joint < 0 or len(tree.neighbours[joint]) != 2 or weighted[joint]:
                    break
                run.append(joint)
            if len(run) >= 3:
                result.update(run)
    # Marker chains named as such: a joint whose only way on is into markers is one too.
    changed = True
    while changed:
        changed = False
        for joint, others in enumerate(tree.neighbours):
            if joint in result or len(others) != 2 or tree.tip_lengths[joint] > 0.0:
                continue
            if any(other in result for other in others) and name_hints.is_marker_name(names[joint]):
                result.add(joint)
                changed = True
    return frozenset(result)


def _limbs(tree, branches, fork, firsts, markers, *, ratio, end_ratio) -> tuple:
    """The two limbs of a twin pair, their chains read alike (:func:`~vrz_cli.hanim.topology.fit_pair`)."""
    lines = [branches.main_line(fork, first, markers) for first in firsts]
    fans = [fan_index(branches, fork, line, markers) for line in lines]
    fits = fit_pair(tree, fork, lines, ratio=ratio, end_ratio=end_ratio, fans=fans)
    return tuple(None if fit is None else Limb(fork, tuple(line), fit.root, fit.middle, fit.end, fit.cost)
                 for line, fit in zip(lines, fits))


def _hypotheses(tree, branches, twins, markers) -> list[Body]:
    found = []
    for legs in twins[:_MAX_TWINS]:
        for arms in twins[:_MAX_TWINS]:
            if legs.fork == arms.fork:
                continue
            spine = path_between(tree, legs.fork, arms.fork)
            if spine is None or spine[1] in (legs.first, legs.second) or spine[-2] in (arms.first, arms.second):
                continue
            others = [u for u in tree.neighbours[arms.fork] if u not in (arms.first, arms.second, spine[-2])]
            if not others:
                continue
            head_first = max(others, key=lambda u: branches.reach(arms.fork, u))
            head = branches.main_line(arms.fork, head_first, markers)
            if head and head[0] in markers:
                continue
            leg_pair = _limbs(tree, branches, legs.fork, (legs.first, legs.second), markers, ratio=1.0, end_ratio=0.4)
            arm_pair = _limbs(tree, branches, arms.fork, (arms.first, arms.second), markers, ratio=1.15,
                              end_ratio=0.75)
            if None in leg_pair or None in arm_pair:
                continue
            cost = sum(limb.cost for limb in leg_pair + arm_pair)
            if any(tree.parents[joint] < 0 for joint in branches.joints_beyond(arms.fork, head_first)):
                # A "head" holding the tree's root is more likely a helper root above the pelvis.
                cost += 5.0
            found.append(Body(leg_pair, arm_pair, tuple(spine), tuple(head), cost))
    found.sort(key=lambda hypothesis: hypothesis.cost)
    return found


def _leg_end(limb: Limb) -> int:
    return limb.joint("end") if limb.end >= 0 else limb.joint("middle")


def _upright(hypothesis: Body, positions: np.ndarray) -> tuple[float, np.ndarray | None]:
    """Cosine between the spine's up and the legs' down (1: straight), and the up direction."""
    hips = np.mean([positions[limb.joint("root")] for limb in hypothesis.legs], axis=0)
    up = _unit(positions[hypothesis.spine[-1]] - hips)
    down = _unit(np.sum([_unit(positions[_leg_end(limb)] - positions[limb.joint("root")]) if
                         _unit(positions[_leg_end(limb)] - positions[limb.joint("root")]) is not None else np.zeros(3)
                         for limb in hypothesis.legs], axis=0))
    if up is None or down is None:
        return -1.0, None
    return float(-up @ down), up


def _side_votes(names, joints) -> int:
    """+1 per joint whose name says left, -1 per right."""
    total = 0
    for joint in joints:
        said = name_hints.side(names[joint])
        total += 1 if said == "left" else -1 if said == "right" else 0
    return total


def _limb_centre(limb: Limb, positions: np.ndarray) -> np.ndarray:
    return np.mean(positions[list(limb.line[limb.root:])], axis=0)


def _facing(hypothesis, positions, up, names) -> tuple[np.ndarray, str, float]:
    """The front direction (unit, ⊥ up), how it was found and how sure that is."""
    legs = hypothesis.legs
    votes = []
    for limb in legs:
        if limb.end >= 0 and limb.end + 1 < len(limb.line):
            # The far end of the foot: the first joint after the ankle may sit behind it (LOA 4's talus).
            ankle, toe = positions[limb.line[limb.end]], positions[limb.line[-1]]
            foot = toe - ankle
            flat = foot - (foot @ up) * up
            if np.linalg.norm(flat) > 0.3 * np.linalg.norm(foot) > 0.0:
                votes.append(flat / np.linalg.norm(flat))
    if len(votes) == 2 and float(votes[0] @ votes[1]) > 0.3:
        return _unit(votes[0] + votes[1]), "the toes", 0.97
    lateral = _limb_centre(legs[0], positions) - _limb_centre(legs[1], positions)
    lateral = _unit(lateral - (lateral @ up) * up)
    bends = []
    for limb in legs:
        if limb.end < 0:
            continue
        hip, knee, ankle = (positions[limb.joint(which)] for which in ("root", "middle", "end"))
        offset = knee - (hip + ankle) / 2
        offset = offset - (offset @ up) * up
        if lateral is not None:
            offset = offset - (offset @ lateral) * lateral
        if np.linalg.norm(offset) > 0.02 * np.linalg.norm(ankle - hip):
            bends.append(offset / np.linalg.norm(offset))
    if len(bends) == 2 and float(bends[0] @ bends[1]) > 0.5:
        return _unit(bends[0] + bends[1]), "the knees' bend", 0.85
    if lateral is not None:
        side_words = _side_votes(names, legs[0].line) - _side_votes(names, legs[1].line)
        side_words += _side_votes(names, hypothesis.arms[0].line) - _side_votes(names, hypothesis.arms[1].line)
        if side_words:
            # Names say which twin is left: the front is the one that puts it at up × front.
            left = lateral if side_words > 0 else -lateral
            return _unit(np.cross(left, up)), _BY_NAMES, 0.8
    default = np.array([0.0, 0.0, 1.0])
    flat = _unit(default - (default @ up) * up)
    if flat is None:
        flat = _unit(np.cross(up, np.array([1.0, 0.0, 0.0])))
    return flat, "the default +Z (no toes, knee bend or side names to tell)", 0.5


def _attachment(limb: Limb, positions: np.ndarray) -> np.ndarray:
    """Where a limb meets the trunk: its joints up to the hip or shoulder (crossed arms or legs do not move it)."""
    return np.mean(positions[list(limb.line[:limb.root + 1])], axis=0)


def _sided(limbs, positions, left) -> tuple[tuple[Limb, Limb], float]:
    """The pair as (left, right) and how far apart their attachments are along ``left`` (pose units)."""
    a, b = limbs
    separation = float((_attachment(a, positions) - _attachment(b, positions)) @ left)
    if abs(separation) <= 1e-9:
        separation = float((_limb_centre(a, positions) - _limb_centre(b, positions)) @ left)
    return ((a, b), separation) if separation >= 0 else ((b, a), -separation)


def recognise(joint_names, parents, rest_positions, *, tip_lengths=None, motion=None, weighted=None,
              frame_numbers=None) -> Recognition:
    """Name the joints of a humanoid skeleton by its structure (see the module docstring).

    ``rest_positions``: (J, 3) world joint positions of the rest pose, any
    unit, any up axis; ``tip_lengths``: (J,) end-site lengths (0 where none);
    ``motion``: (F, J, 3) world positions of a few frames, tried in order when
    the rest pose does not stand upright; ``weighted``: (J,) bools, joints
    that move vertices (an unweighted leaf is an end marker);
    ``frame_numbers``: the clip frame of each ``motion`` frame (for the
    report; default 0, 1, …). Raises
    :class:`NotHumanoidError` for anything that is not a biped.
    """
    names = [str(name) for name in joint_names]
    parents = [int(parent) for parent in np.asarray(parents).reshape(-1)]
    count = len(parents)
    if count != len(names):
        raise NotHumanoidError(f"{len(names)} joint names for {count} joints")
    if count < 2:
        raise NotHumanoidError(f"only {count} joint{'s' if count != 1 else ''}")
    if count > MAX_JOINTS:
        raise NotHumanoidError(f"{count} joints, more than the {MAX_JOINTS} a humanoid skeleton is checked for")
    _check_parents(parents)
    rest = np.asarray(rest_positions, dtype=np.float64).reshape(count, 3)
    poses, frames_of = [("rest pose", rest)], [-1]
    if motion is not None:
        frames = np.asarray(motion, dtype=np.float64).reshape(-1, count, 3)
        picks = sorted({0, *(int(i) for i in np.linspace(0, len(frames) - 1, min(len(frames), 6)))})
        numbers = list(range(len(frames))) if frame_numbers is None else [int(n) for n in frame_numbers]
        poses += [(f"motion frame {numbers[i]}", frames[i]) for i in picks]
        frames_of += [numbers[i] for i in picks]
    finite = [index for index, (_, pose) in enumerate(poses) if np.all(np.isfinite(pose))]
    poses, frames_of = [poses[index] for index in finite], [frames_of[index] for index in finite]
    extents = [float(np.ptp(pose, axis=0).max()) if len(pose) else 0.0 for _, pose in poses]
    usable = [index for index, extent in enumerate(extents) if extent > 1e-9]
    if not usable:
        raise NotHumanoidError("every joint is at the same point (all offsets are zero)" if poses else
                               "the joint positions are not finite")
    length_pose = poses[usable[0]][1]
    tips = None if tip_lengths is None else [float(value) for value in np.asarray(tip_lengths).reshape(count)]
    tree = build_tree(parents, length_pose.tolist(), tips)
    roots = [joint for joint, parent in enumerate(parents) if parent < 0]
    components = sorted((component_of(tree, root) for root in roots), key=len, reverse=True)
    joints = components[0]
    if all(len(tree.neighbours[joint]) <= 2 for joint in joints):
        raise NotHumanoidError(f"the joints form a single chain ({len(joints)} joints, no branches for legs and arms)")
    if max(tree.lengths[joint] for joint in joints) <= 0.0:
        raise NotHumanoidError("every bone has zero length")
    branches = Branches(tree, joints)
    weighted = _trusted_weights(tree, weighted)
    markers = _markers(tree, names, weighted)
    twins = find_twins(branches, joints)
    if len(twins) < 2:
        raise NotHumanoidError("no two pairs of matching limbs (legs and arms)" if not twins else
                               "only one pair of matching limbs (legs and arms need two)")
    hypotheses = _hypotheses(tree, branches, twins, markers)
    if not hypotheses:
        raise NotHumanoidError("no spine joins two pairs of limbs with a head beyond the arms")
    # Every hypothesis is read in every usable pose; the one upright in most poses wins (a raised pair
    # of arms can pass for legs in one frame, never in most), then the better limb fit.
    threshold = math.cos(math.radians(MAX_LEG_ANGLE))
    tally = []
    best_cosine = -2.0
    for rank, hypothesis in enumerate(hypotheses):
        upright_in = []
        for index in usable:
            label, pose = poses[index]
            cosine, up = _upright(hypothesis, pose)
            if up is None:
                continue
            best_cosine = max(best_cosine, cosine)
            head_up = float((pose[hypothesis.head[-1]] - pose[hypothesis.spine[-1]]) @ up) >= 0.0
            if cosine >= threshold and head_up:
                upright_in.append((index, up))
        if upright_in:
            tally.append((len(upright_in), -hypothesis.cost, -rank, hypothesis, upright_in[0]))
    if not tally:
        angle = math.degrees(math.acos(max(-1.0, min(1.0, best_cosine)))) if best_cosine > -2 else 180.0
        raise NotHumanoidError(f"the legs do not hang below an upright spine ({angle:.0f}° from straight down in the "
                               f"best reading; a quadruped or a lying rest pose without motion?)")
    _, _, _, hypothesis, (index, up) = max(tally, key=lambda item: item[:3])
    label, pose = poses[index]
    return _assign(names, tree, branches, markers, hypothesis, pose, up, label, len(hypotheses), frames_of[index],
                   weighted)


_BY_NAMES = "the joint names (no toes or knee bend to tell)"


def _assign(names, tree, branches, markers, body: Body, pose, up, label, alternatives, frame,
            weighted) -> Recognition:
    """Name every part of ``body`` read in ``pose`` (see :mod:`vrz_cli.hanim.part_names`)."""
    count = len(names)
    draft = Draft.empty(count)
    front, facing, side_confidence = _facing(body, pose, up, names)
    left = np.cross(up, front)
    legs, leg_gap = _sided(body.legs, pose, left)
    arms, arm_gap = _sided(body.arms, pose, left)
    structure = 0.97 if alternatives == 1 else 0.93
    words = (_side_votes(names, legs[0].line) - _side_votes(names, legs[1].line)
             + _side_votes(names, arms[0].line) - _side_votes(names, arms[1].line))
    if words < 0 and facing != _BY_NAMES:
        draft.warnings.append(f"the joint names say left and right the other way round from the structure "
                              f"(front from {facing}); the structure is used: check for a mirrored rig")
        side_confidence *= 0.75
    elif words > 0:
        side_confidence = min(1.0, side_confidence + 0.02)
    trunk = set(body.spine + body.head)
    scene = Scene(names, tree, branches, markers, pose, left, pose[body.spine[0]], weighted)
    name_trunk(draft, scene, body, legs, structure)
    for limb, side in zip(legs, ("left", "right")):
        name_leg(draft, scene, limb, side, structure * side_confidence)
    for limb, side in zip(arms, ("left", "right")):
        name_arm(draft, scene, limb, side, structure * side_confidence)
    name_head(draft, scene, body, structure)
    for joint in range(count):
        if draft.names[joint]:
            continue
        if joint in markers:
            draft.reasons[joint] = "end marker or helper (leaf named or weighted as one)"
        elif joint in trunk:
            draft.reasons[joint] = "on the trunk, no H-Anim joint left for it"
    if leg_gap <= 1e-9 or arm_gap <= 1e-9:
        draft.warnings.append("the limbs of a pair lie on top of each other in the pose: left and right are a guess")
    return Recognition(tuple(names), tuple(draft.names), tuple(draft.confidence), tuple(draft.reasons), label, facing,
                       tuple(draft.warnings), frame)


def recognise_skeleton(skeleton, *, tips=(), rotations=None, translations=None, weighted=None,
                       joint_names=None, frames: int = 6) -> Recognition:
    """:func:`recognise` for a :class:`~vrz_cli.core.skeleton.Skeleton` (rest pose by forward kinematics).

    ``tips``: ``(joint, offset)`` end sites (only their lengths are used);
    ``rotations``/``translations``: (F, J, 4)/(F, J, 3) joint-local motion, of
    which up to ``frames`` evenly spaced frames are tried when the rest pose
    does not stand; ``joint_names``: the names to read hints from (default:
    the skeleton's source names).
    """
    from vrz_cli.core.skeleton import forward_kinematics

    count = skeleton.joint_count
    _, rest = forward_kinematics(skeleton.parents, skeleton.rest_rotations[None], skeleton.rest_translations[None])
    tip_lengths = np.zeros(count)
    for joint, offset in tips:
        tip_lengths[int(joint)] = max(tip_lengths[int(joint)], float(np.linalg.norm(offset)))
    motion = picks = None
    if rotations is not None and translations is not None and len(rotations):
        picks = np.unique(np.linspace(0, len(rotations) - 1, min(len(rotations), frames)).round().astype(int))
        _, motion = forward_kinematics(skeleton.parents, np.asarray(rotations)[picks], np.asarray(translations)[picks])
    names = joint_names if joint_names is not None else (skeleton.source_names or skeleton.joint_names)
    return recognise(names, skeleton.parents, rest[0], tip_lengths=tip_lengths, motion=motion, weighted=weighted,
                     frame_numbers=None if motion is None else picks)


def with_structure(naming: Naming, skeleton, *, explicit: bool = False, what: str = "skeleton", **inputs) -> Naming:
    """``naming`` when a preset or mapping file named the joints, else the names :func:`recognise_skeleton` finds.

    This is the detection order of every importer: the presets (names), then
    the structure. A skeleton that is no humanoid keeps ``naming`` (a debug
    line says why). ``inputs`` go to :func:`recognise_skeleton`.
    """
    if explicit or naming.convention:
        return naming
    try:
        recognition = recognise_skeleton(skeleton, **inputs)
    except NotHumanoidError as error:
        # Props, morph-only meshes and animals are common imports: not worth a line by default.
        logger.debug("%s: no naming preset fits and %s", what, error.message)
        return naming
    logger.info("%s: no naming preset fits; %s", what, recognition.summary())
    for warning in recognition.warnings:
        logger.warning("%s: %s", what, warning)
    return recognition.naming()
