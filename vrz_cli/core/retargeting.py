"""Motion retargeting between skeletons, pure numpy (VRZula's method plus footskate cleanup).

Inputs are :class:`~vrz_cli.core.skeleton.Skeleton` rest poses and joint-local
animation arrays: translations (F, J, 3) in metres, rotations (F, J, 4,
x y z w), skel space Y up. Nothing here knows about USD.

The method:

1. **Rest-pose alignment** (:func:`matched_rest_pose`). The target is posed
   like the source's rest pose, parents first, in world space only (no
   joint's own axes: Rocketbox bones run along X, VRM's along Y). A joint
   inherits its parent's change; a mapped limb joint then swings by the
   shortest arc so its bone points along the source's (Kabsch over several
   child bones), which adds no twist about the bone; torso and head keep
   their rest world orientation, turned by the heading difference of the two
   rests; clavicles, feet and toes inherit (:func:`rest_policy`). The
   alignment ``C`` of a joint is ``W_t0 · P_t⁻¹``, ``P_t`` its world rotation
   in that pose.
2. **Transfer.** A mapped target joint takes the source's world rotation
   change from its aligned rest: ``W_t = W_s · W_s0⁻¹ · C⁻¹ · W_t0``. Joints
   without a partner keep their rest rotation; chains of different length map
   by their mapped ends, the local rotations absorb the difference.
3. **Reach and twist.** Where arm proportions differ, a two-bone IK brings
   each wrist to within :data:`REACH_TOLERANCE` arm lengths of the source's
   place relative to the shoulder (:func:`reach_like_source`). Then every
   limb joint (not torso and head) keeps its swing and takes the source
   partner's twist about the bone (:mod:`vrz_cli.core.retarget_twist`): a
   swing composed from a different rest pose (arms down against a T-pose)
   adds twist the source never had.
4. **Root.** The point between the hip joints follows the source's, scaled by
   the leg-length ratio (thigh + shank, target / source) from the ground
   plane; the root keeps its posed offset to it, and the clip moves up or down
   so its lowest foot (the lowest sole point, with soles) reaches the floor
   (:func:`_root_positions`).
5. **Footskate cleanup** (:func:`vrz_cli.core.retarget_feet.cleanup_footskate`).
   With the target's soles (points of the skinned feet) a foot is planted
   while its sole is near the floor and its ankle slow; the ankle is then
   pinned at its mean position (blended in and out over a few frames) and
   raised or lowered so that the lowest sole point touches the floor, no sole
   goes below the floor at any frame, and the pelvis comes down where a
   straight leg cannot reach; analytical two-bone IK (:mod:`vrz_cli.core.ik`),
   each frame's knee swivel kept, the foot's world rotation kept.

There is no spacetime optimisation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vrz_cli.core import ik
from vrz_cli.core import motion
from vrz_cli.core import quat
# The contacts and the footskate cleanup live in retarget_feet; re-exported here, where callers import the method.
from vrz_cli.core.retarget_feet import (CONTACT_HEIGHT_FACTOR, CONTACT_SPEED_FACTOR, cleanup_footskate, contact_slip,
                                        detect_contacts, lowest_heights)
from vrz_cli.core.retarget_twist import bone_axes, transfer_twists
from vrz_cli.errors import BadDataError
from vrz_cli.core.skeleton import Skeleton, depth_levels, forward_kinematics, partial_forward_kinematics

__all__ = [
    "ARM_CHAINS", "CONTACT_HEIGHT_FACTOR", "CONTACT_SPEED_FACTOR", "Correspondence", "FOOT_CHAINS", "FOOT_SUFFIXES",
    "REACH_TOLERANCE", "alignment_rotations", "cleanup_footskate", "contact_slip", "correspond", "detect_contacts",
    "foot_joints", "leg_length", "matched_rest_pose", "reach_like_source", "rest_policy", "transfer",
]

FOOT_CHAINS = {"left": ("l_hip", "l_knee", "l_talocrural"), "right": ("r_hip", "r_knee", "r_talocrural")}


@dataclass(frozen=True)
class Correspondence:
    """Target joint index → source joint index pairs, plus what could not be paired."""

    pairs: dict[int, int]
    unmapped_target: tuple[str, ...]
    unmapped_source: tuple[str, ...]
    ambiguous: tuple[str, ...] = ()


def correspond(source_names, source_hanim, target_names, target_hanim, explicit: dict[str, str] | None = None) -> Correspondence:
    """Pair joints by shared H-Anim names, or by ``explicit`` target → source joint names."""
    source_index = {name: index for index, name in enumerate(source_names)}
    pairs: dict[int, int] = {}
    ambiguous: list[str] = []
    if explicit:
        target_index = {name: index for index, name in enumerate(target_names)}
        for target_name, source_name in explicit.items():
            pairs[target_index[target_name]] = source_index[source_name]
    else:
        by_hanim: dict[str, list[int]] = {}
        for index, name in enumerate(source_hanim):
            if name:
                by_hanim.setdefault(name, []).append(index)
        for index, name in enumerate(target_hanim):
            candidates = by_hanim.get(name, []) if name else []
            if len(candidates) == 1:
                pairs[index] = candidates[0]
            elif len(candidates) > 1:
                ambiguous.append(target_names[index])
    used = set(pairs.values())
    return Correspondence(
        pairs=pairs,
        unmapped_target=tuple(name for index, name in enumerate(target_names) if index not in pairs),
        unmapped_source=tuple(name for index, name in enumerate(source_names) if index not in used),
        ambiguous=tuple(ambiguous),
    )


def _is_ancestor(parents: np.ndarray, ancestor: int, joint: int) -> bool:
    while joint >= 0:
        if joint == ancestor:
            return True
        joint = parents[joint]
    return False


def _nearest_mapped_ancestor(parents: np.ndarray, joint: int, mapped: set[int]) -> int:
    joint = parents[joint]
    while joint >= 0 and joint not in mapped:
        joint = parents[joint]
    return joint


def _kabsch(source_directions: np.ndarray, target_directions: np.ndarray) -> np.ndarray:
    """The rotation (x y z w) best turning unit ``source_directions`` onto ``target_directions``."""
    covariance = target_directions.T @ source_directions
    u, _, vt = np.linalg.svd(covariance)
    correction = np.diag([1.0, 1.0, np.sign(np.linalg.det(u @ vt)) or 1.0])
    return quat.from_matrix(u @ correction @ vt)


FOOT_SUFFIXES = ("talocrural", "talocalcaneonavicular", "cuneonavicular", "transversetarsal", "tarsometatarsal",
                 "metatarsophalangeal", "tarsal_interphalangeal", "tarsal_proximal_interphalangeal",
                 "tarsal_distal_interphalangeal", "subtalar", "calcaneocuboid")
"""H-Anim foot joints (name suffixes)."""


def rest_policy(hanim: str) -> str:
    """How a mapped target joint meets the source's rest pose in :func:`matched_rest_pose`.

    ``"keep"``: its rest world orientation (torso and head: ``humanoid_root``,
    ``sacroiliac``, the vertebrae, ``skullbase``); ``"inherit"``: its rest
    local rotation under the parent's change (clavicles, feet and toes);
    ``"aim"``: inherit, then swing so the bone points along the source's
    (the limbs, and any joint without an H-Anim name).
    """
    if hanim in ("humanoid_root", "sacroiliac", "skullbase") or (hanim[:2] in ("vl", "vt", "vc") and hanim[2:].isdigit()):
        return "keep"
    side, _, rest = hanim.partition("_")
    if side in ("l", "r") and (rest in FOOT_SUFFIXES or rest in ("sternoclavicular", "acromioclavicular")):
        return "inherit"
    return "aim"


def _yaw(rotation: np.ndarray) -> np.ndarray:
    """The rotation about +Y that turns +Z (projected on the floor) as ``rotation`` does."""
    forward = np.array([0.0, 0.0, 1.0])
    return _yaw_between(forward, quat.rotate(rotation, forward))


def _yaw_between(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The rotation about +Y turning ``u`` onto ``v``, both projected on the floor (identity if either is vertical)."""
    if np.hypot(u[0], u[2]) < 1e-9 or np.hypot(v[0], v[2]) < 1e-9:
        return quat.IDENTITY.copy()
    angle = np.arctan2(v[0], v[2]) - np.arctan2(u[0], u[2])
    return quat.from_axis_angle(np.array([0.0, 1.0, 0.0]), float(angle))


def matched_rest_pose(source: Skeleton, target: Skeleton, pairs: dict[int, int], target_hanim=None) -> np.ndarray:
    """World rotations (Jt, 4) of the target posed like the source's rest pose: step 1 of the module docstring.

    Joints are visited parents first. A joint inherits its parent's change
    (its rest local rotation under the parent's matched rotation), then a
    mapped limb joint swings, by the shortest arc, so that its bone points
    along the source's (Kabsch over several child bones), which adds no twist
    about the bone. Torso, head and feet (H-Anim names, see
    :func:`_keeps_rest_orientation`) keep their rest world orientation, turned
    only by the heading difference of the roots: both rests stand upright on
    flat feet, while joint positions along the spine and the offset of the hip
    joints below the pelvis differ from rig to rig and say nothing about the
    pose. A mapped root without H-Anim names takes the heading of the
    best-fit rotation of its child bones.
    """
    target_hanim = tuple(target_hanim) if target_hanim is not None else ("",) * target.joint_count
    source_world, source_positions = forward_kinematics(source.parents, source.rest_rotations[None], source.rest_translations[None])
    target_world, target_positions = forward_kinematics(target.parents, target.rest_rotations[None], target.rest_translations[None])
    source_world, source_positions = source_world[0], source_positions[0]
    target_world, target_positions = target_world[0], target_positions[0]
    mapped = set(pairs)
    children: dict[int, list[int]] = {joint: [] for joint in mapped}
    for joint in mapped:
        ancestor = _nearest_mapped_ancestor(target.parents, joint, mapped)
        if ancestor >= 0 and _is_ancestor(source.parents, pairs[ancestor], pairs[joint]):
            children[ancestor].append(joint)

    def bones(joint: int) -> tuple[list[np.ndarray], list[np.ndarray]]:
        """Unit source bones and unit target bones (in the target joint's rest frame) to the mapped children."""
        source_bones, target_bones = [], []
        for child in children.get(joint, []):
            source_bone = source_positions[pairs[child]] - source_positions[pairs[joint]]
            target_bone = target_positions[child] - target_positions[joint]
            if np.linalg.norm(source_bone) > 1e-9 and np.linalg.norm(target_bone) > 1e-9:
                source_bones.append(source_bone / np.linalg.norm(source_bone))
                local = quat.rotate(quat.conjugate(target_world[joint]), target_bone)
                target_bones.append(local / np.linalg.norm(local))
        return source_bones, target_bones

    heading = quat.IDENTITY.copy()
    lookup = {name: index for index, name in enumerate(target_hanim) if name}
    hips = (lookup.get("l_hip"), lookup.get("r_hip"))
    roots = [joint for joint in mapped if _nearest_mapped_ancestor(target.parents, joint, mapped) < 0]
    if all(hip is not None and hip in pairs for hip in hips):
        target_lateral = target_positions[hips[0]] - target_positions[hips[1]]
        source_lateral = source_positions[pairs[hips[0]]] - source_positions[pairs[hips[1]]]
        heading = _yaw_between(target_lateral, source_lateral)
    elif roots:
        source_bones, target_bones = bones(roots[0])
        if len(source_bones) >= 2 and np.linalg.matrix_rank(np.array(source_bones), tol=1e-6) >= 2:
            world_bones = quat.rotate(target_world[roots[0]][None], np.array(target_bones))
            heading = _yaw(_kabsch(world_bones, np.array(source_bones)))

    matched = np.empty_like(target_world)
    for joint in range(target.joint_count):
        parent = target.parents[joint]
        inherited = quat.multiply(matched[parent], target.rest_rotations[joint]) if parent >= 0 else \
            quat.multiply(heading, target.rest_rotations[joint])
        if joint not in mapped:
            matched[joint] = inherited
            continue
        policy = rest_policy(target_hanim[joint])
        if policy == "keep" or (parent < 0 and not any(target_hanim)):
            matched[joint] = quat.multiply(heading, target_world[joint])
            continue
        source_bones, target_bones = bones(joint)
        if not source_bones or policy == "inherit":
            matched[joint] = inherited
            continue
        current = quat.rotate(inherited[None], np.array(target_bones))
        if len(source_bones) >= 2 and np.linalg.matrix_rank(np.array(source_bones), tol=1e-6) >= 2:
            turn = _kabsch(current, np.array(source_bones))
        else:
            turn = quat.between_vectors(current[0], source_bones[0])
        matched[joint] = quat.normalize(quat.multiply(turn, inherited))
    return matched


def alignment_rotations(source: Skeleton, target: Skeleton, pairs: dict[int, int], target_hanim=None) -> dict[int, np.ndarray]:
    """Alignment rotation ``C`` (x y z w, world) of every mapped target joint: ``C⁻¹ · W_t0`` is the
    joint's world rotation in :func:`matched_rest_pose`."""
    target_world, _ = forward_kinematics(target.parents, target.rest_rotations[None], target.rest_translations[None])
    matched = matched_rest_pose(source, target, pairs, target_hanim)
    return {joint: quat.multiply(target_world[0, joint], quat.conjugate(matched[joint])) for joint in pairs}


def leg_length(skeleton: Skeleton, hanim_names) -> float:
    """Mean thigh + shank length (metres) of the skeleton's H-Anim legs, from the rest pose."""
    positions = skeleton.rest_world_positions()
    lookup = {name: index for index, name in enumerate(hanim_names) if name}
    legs = []
    for hip, knee, ankle in FOOT_CHAINS.values():
        if hip in lookup and knee in lookup and ankle in lookup:
            a, b, c = positions[lookup[hip]], positions[lookup[knee]], positions[lookup[ankle]]
            legs.append((b - a, c - b))
    if not legs:
        raise BadDataError("skeleton has no H-Anim legs (l_hip/l_knee/l_talocrural) to measure leg length")
    return motion.leg_length(legs)


def foot_joints(hanim_names) -> dict[str, tuple[int, int, int]]:
    lookup = {name: index for index, name in enumerate(hanim_names) if name}
    return {side: tuple(lookup[name] for name in chain) for side, chain in FOOT_CHAINS.items() if all(name in lookup for name in chain)}


def transfer(source: Skeleton, source_translations: np.ndarray, source_rotations: np.ndarray, target: Skeleton,
             correspondence: Correspondence, *, source_root: int, target_root: int, leg_ratio: float,
             source_ground: float, target_ground: float, source_pose=None, target_hanim=None,
             legs=None, ground_frames: slice | None = None, soles=None, floor: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Steps 1–4 of the module docstring: target local translations and rotations (F, Jt, ·).

    ``source_pose`` is the source's ``forward_kinematics`` result when the caller has it already.
    ``target_hanim`` are the target's H-Anim joint names (they choose how rest poses align, see
    :func:`matched_rest_pose`); ``legs`` the (left, right) (hip, knee, ankle) joint chains of the source
    and of the target, which place the root (step 4), with the ground measured over the source
    frames ``ground_frames`` (all when None). ``soles`` (per foot side, :func:`vrz_cli.core.retarget_feet.foot_soles`)
    and ``floor`` (metres) let the root stand the lowest sole point, rather than an ankle, on the floor.
    """
    pairs = correspondence.pairs
    frame_count = source_rotations.shape[0]
    if source_pose is None:
        source_pose = forward_kinematics(source.parents, source_rotations, source_translations)
    source_world, source_positions = source_pose
    source_rest_world, _ = forward_kinematics(source.parents, source.rest_rotations[None], source.rest_translations[None])
    target_rest_world, target_rest_positions = forward_kinematics(target.parents, target.rest_rotations[None], target.rest_translations[None])
    alignments = alignment_rotations(source, target, pairs, target_hanim)
    mapped_target = np.array(sorted(pairs), dtype=np.int64)
    mapped_source = np.array([pairs[joint] for joint in mapped_target], dtype=np.int64)
    offsets = quat.multiply(
        quat.multiply(quat.conjugate(source_rest_world[0, mapped_source]), quat.conjugate(np.array([alignments[j] for j in mapped_target]))),
        target_rest_world[0, mapped_target],
    )
    mapped_world = quat.multiply(source_world[:, mapped_source], offsets[None])
    target_world = np.empty((frame_count, target.joint_count, 4))
    # Joints outside every path from a root to a mapped joint (fingers and face
    # joints without partners) keep their rest rotation and need no world pose.
    target_local = np.broadcast_to(target.rest_rotations, (frame_count, target.joint_count, 4)).copy()
    is_mapped = np.zeros(target.joint_count, dtype=bool)
    is_mapped[mapped_target] = True
    on_mapped_path = np.zeros(target.joint_count, dtype=bool)
    for joint in mapped_target:
        while joint >= 0 and not on_mapped_path[joint]:
            on_mapped_path[joint] = True
            joint = target.parents[joint]
    target_world[:, mapped_target] = mapped_world
    for level in depth_levels(target.parents):
        level = level[on_mapped_path[level]]
        if level.size == 0:
            continue
        parents = target.parents[level]
        has_parent = parents >= 0
        parent_world = np.where(has_parent[None, :, None], target_world[:, np.maximum(parents, 0)], quat.IDENTITY)
        mapped_here = is_mapped[level]
        rest_local = np.broadcast_to(target.rest_rotations[level], (frame_count, len(level), 4))
        local = np.where(mapped_here[None, :, None], quat.multiply(quat.conjugate(parent_world), target_world[:, level]), rest_local)
        target_local[:, level] = local
        target_world[:, level] = np.where(mapped_here[None, :, None], target_world[:, level], quat.multiply(parent_world, rest_local))
    translations = np.broadcast_to(target.rest_translations, (frame_count, target.joint_count, 3)).copy()
    if target_hanim is not None:
        target_local = reach_like_source(source, source_positions, target, target_local, translations, pairs, target_hanim)
    # Limbs, clavicles, feet, fingers keep the source's twist about their bones (retarget_twist); torso and head
    # keep their world orientation, which a twist about the spine would turn away from the source's.
    names = tuple(target_hanim) if target_hanim is not None else ("",) * target.joint_count
    twisted = [joint for joint in pairs if rest_policy(names[joint]) != "keep"]
    target_local = transfer_twists(target, target_local, source, source_rotations, pairs, twisted,
                                   bone_axes(source, target, pairs, target_hanim))
    translations[:, target_root] = _root_positions(source, source_positions, target, target_local, translations, target_world,
                                                   source_root=source_root, target_root=target_root, leg_ratio=leg_ratio,
                                                   source_ground=source_ground, target_ground=target_ground, legs=legs,
                                                   ground_frames=ground_frames, toes=_toe_joints(target, target_hanim),
                                                   soles=soles if soles and floor is not None else None, floor=floor)
    target_local[:, on_mapped_path] = quat.make_continuous(target_local[:, on_mapped_path])
    return translations, target_local


ARM_CHAINS = {"left": ("l_shoulder", "l_elbow", "l_radiocarpal"), "right": ("r_shoulder", "r_elbow", "r_radiocarpal")}
REACH_TOLERANCE = 0.05
"""A wrist may sit this many arm lengths from the source's (relative to the shoulder) before
:func:`reach_like_source` moves it."""


def reach_like_source(source: Skeleton, source_positions: np.ndarray, target: Skeleton, target_local: np.ndarray,
                      translations: np.ndarray, pairs: dict[int, int], target_hanim, tolerance: float = REACH_TOLERANCE) -> np.ndarray:
    """Target local rotations (F, Jt, 4) whose wrists reach as far from the shoulders as the source's, in arm lengths.

    Copying bone directions copies the hand's place only on arms of the same
    proportions: CMU's upper arm is 58 % of the arm, the debug robot's 50 %, so
    a bent elbow puts the robot's hand up to 0.16 arm lengths from where the
    source holds it (in front of the belly rather than at the hip). Where the
    wrist's offset from the shoulder, divided by the arm length (upper arm +
    forearm, rest pose), is more than ``tolerance`` from the source's, a two-bone
    IK (:func:`vrz_cli.core.ik.solve_two_bone`, each frame's elbow swivel kept)
    moves it to within ``tolerance``; the hand keeps its world rotation. Arms of
    like proportions are left alone. ``source_positions`` (F, Js, 3) are the
    source's world positions at the same frames, ``translations`` the target's
    joint-local translations, metres.
    """
    names = tuple(target_hanim)
    source_rest, target_rest = source.rest_world_positions(), target.rest_world_positions()
    target_local = target_local.copy()
    for chain in ARM_CHAINS.values():
        if not all(name in names for name in chain):
            continue
        joints = [names.index(name) for name in chain]
        if not all(joint in pairs for joint in joints) or target.parents[joints[1]] != joints[0] or target.parents[joints[2]] != joints[1]:
            continue
        partners = [pairs[joint] for joint in joints]
        source_length = sum(np.linalg.norm(source_rest[partners[k + 1]] - source_rest[partners[k]]) for k in range(2))
        target_length = sum(np.linalg.norm(target_rest[joints[k + 1]] - target_rest[joints[k]]) for k in range(2))
        if source_length < 1e-9 or target_length < 1e-9:
            continue
        world_rotations, world_positions = partial_forward_kinematics(target.parents, target_local, translations, joints)
        shoulder, elbow, wrist = (world_positions[:, joint] for joint in joints)
        wanted = (source_positions[:, partners[2]] - source_positions[:, partners[0]]) / source_length
        offset = (wrist - shoulder) / target_length
        error = np.linalg.norm(offset - wanted, axis=-1)
        active = np.flatnonzero(error > tolerance)
        if active.size == 0:
            continue
        share = (1.0 - tolerance / error[active])[:, None]
        goal = shoulder[active] + target_length * (offset[active] + share * (wanted[active] - offset[active]))
        parent = target.parents[joints[0]]
        solution = ik.solve_two_bone(
            shoulder[active], elbow[active], wrist[active], world_rotations[active, joints[0]], world_rotations[active, joints[1]],
            goal, pole_direction=np.broadcast_to(np.array([0.0, 0.0, -1.0]), goal.shape),
            goal_rotation=world_rotations[active, joints[2]],
            parent_world_rotation=world_rotations[active, parent] if parent >= 0 else None,
        )
        target_local[active, joints[0]] = solution.hip_local_rotation
        target_local[active, joints[1]] = solution.knee_local_rotation
        target_local[active, joints[2]] = solution.ankle_local_rotation
    return target_local


def _toe_joints(target: Skeleton, target_hanim) -> tuple[int, ...]:
    """The target's ``l_``/``r_metatarsophalangeal`` joints (balls of the feet), where named."""
    names = tuple(target_hanim) if target_hanim is not None else ()
    return tuple(names.index(name) for name in ("l_metatarsophalangeal", "r_metatarsophalangeal") if name in names)


def _root_positions(source, source_positions, target, target_local, translations, target_world, *, source_root, target_root,
                    leg_ratio, source_ground, target_ground, legs, ground_frames, toes=(), soles=None, floor=None) -> np.ndarray:
    """(F, 3) local translation of the target root: step 4 of the module docstring.

    With ``legs``, the point midway between the hip joints follows the
    source's, scaled by the leg ratio from the ground, and the root goes where
    its posed offset to that point puts it: rigs place the pelvis joint at
    different heights above the hip joints (H-Anim's ``humanoid_root`` sits
    4.5 cm above them, CMU's ``Hips`` 10 cm), and scaling the root itself
    lifts or sinks the legs by the difference. Then the whole clip moves up or
    down so that over the ground frames the target's lowest foot (ankle or,
    heel up, the ball of the foot: ``toes``, relative to their rest heights)
    just reaches the floor, when the source's lowest ankle stands at
    ``source_ground``: thigh, shank and foot proportions differ too, so a bent
    leg's height does not scale with the leg length. Without legs the root
    follows the source's root.
    """
    frames = ground_frames if ground_frames is not None else slice(None)
    if legs is not None:
        source_legs, target_legs = legs
        follow = 0.5 * (source_positions[:, source_legs[0][0]] + source_positions[:, source_legs[1][0]])
        # Ankles and balls of the feet (toe joints): a foot stands on the floor when the lower of the two
        # is at its rest height, heel down or heel up.
        feet = [chain[2] for chain in target_legs] + list(toes)
        joints = [target_root, *feet, *(chain[0] for chain in target_legs)]
        # The offsets from the root to the hips and feet do not depend on the root's translation.
        _, posed = partial_forward_kinematics(target.parents, target_local, translations, joints)
        hip_middle = 0.5 * (posed[:, target_legs[0][0]] + posed[:, target_legs[1][0]])
        lead = posed[:, target_root] - hip_middle
        if soles:
            # The lowest sole point of either foot, relative to the hips, as if the floor were at target_ground.
            sole_joints = sorted({int(joint) for sole in soles.values() for joint in np.unique(sole.joints)})
            sole_pose = partial_forward_kinematics(target.parents, target_local, translations, sole_joints + joints)
            lowest = np.min([lowest_heights(sole, *sole_pose) for sole in soles.values()], axis=0)
            clearance = lowest - hip_middle[:, 1] - (floor - target_ground)
        else:
            rest_heights = target.rest_world_positions()[feet, 1] - target_ground
            clearance = np.min(posed[:, feet, 1] - hip_middle[:, None, 1] - rest_heights[None], axis=1)
    else:
        follow = source_positions[:, source_root]
        lead = 0.0
    scaled = np.empty_like(follow)
    scaled[:, [0, 2]] = leg_ratio * follow[:, [0, 2]]
    scaled[:, 1] = target_ground + leg_ratio * (follow[:, 1] - source_ground)
    if legs is not None:
        source_lowest = np.min(source_positions[frames][:, [chain[2] for chain in source_legs], 1])
        target_lowest = np.min((scaled[:, 1] + clearance)[frames])
        scaled[:, 1] += target_ground + leg_ratio * (source_lowest - source_ground) - target_lowest
    scaled = scaled + lead
    root_parent = target.parents[target_root]
    if root_parent < 0:
        return scaled
    # The mapped root sits below unmapped joints (an armature): express its
    # world position in the parent's frame, which keeps its rest pose.
    _, parent_positions = partial_forward_kinematics(target.parents, target_local, translations, [root_parent])
    return quat.rotate(quat.conjugate(target_world[:, root_parent]), scaled - parent_positions[:, root_parent])
