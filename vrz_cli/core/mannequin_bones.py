"""The mannequin's bones: which links get a capsule, how thick each is, and how its rings are turned.

Used by :func:`vrz_cli.core.mannequin.build_mannequin`. Positions are skel
space at the rest pose, in the skeleton's units; directions are unit vectors
in skel space; quaternions are x, y, z, w (:mod:`vrz_cli.core.quat`).

A bone is the segment from a joint to one of its children, or to an end site
(a *tip*); the piece for a joint spans to each of its children, as H-Anim
attaches a segment to a joint. A joint with several children (hips, chest)
gets one capsule per child bone, which together read as a pelvis or torso.
Bones shorter than 0.1 % of the skeleton's size (zero offsets such as CMU's
``LHipJoint``, coincident joints) get no geometry; the bones beyond them are
linked to the bone before them as if the short link were not there.

Sizes: a bone's radius at its proximal end grows with the length of bone it
carries (its own and all beyond it) relative to the skeleton's size (the
vertical extent of joints and tips), so the lower spine is thick and a finger
thin; it tapers to 80 % at the distal end unless a child is thicker. The end
bone reaching highest and pointing up is taken for the head and made round
and heavy (its neck thickens). A childless joint without an end site gets a
small round knob.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vrz_cli.core import head_placement, quat

# Bones shorter than this fraction of the skeleton size count as zero length.
_ZERO_BONE = 1e-3
# Proximal radius = size * clip(scale * (downstream length / size) ** exponent).
# A bone that carries much of the body beyond it (the lower spine carries
# arms and head) is thick, a finger tip is thin.
_RADIUS_SCALE = 0.066
_RADIUS_EXPONENT = 0.8
_RADIUS_LIMITS = (0.004, 0.1)
# Distal radius as a fraction of the proximal one, unless a child is thicker.
_TAPER = 0.8
# The topmost end bone pointing up is a head (:func:`vrz_cli.core.head_placement.crown_bone`),
# round and heavy (:data:`~vrz_cli.core.head_placement.CROWN_RADIUS`, :data:`~vrz_cli.core.head_placement.CROWN_LOAD`).
# Childless joints without a tip get a short stub along their incoming bone:
# (fraction of the incoming bone, minimum and maximum fraction of the size).
_NUB_LENGTH = (0.3, 0.01, 0.05)
# A knob's radius relative to its length: wider than half, so it reads as round.
_NUB_RADIUS = 0.6


@dataclass(frozen=True, eq=False)
class Bones:
    """Bones of the mannequin, ordered so a bone's parent bone comes first.

    ``proximal_joint`` is the joint a bone is bound to; ``distal_joint`` is
    the joint at its far end, -1 for tips and stubs. ``parent_bone`` is the
    bone ending where this one starts, -1 when there is none. ``is_stub``
    marks the short made-up bones of childless joints without a tip.
    ``sibling_anchor`` joins bones without a parent bone that leave the same
    point (CMU's hips: three zero-length links from one joint): each gets the
    index of the most upward one, whose start ring it is stitched to; -1 for
    every other bone. Positions are skel space, skeleton units.
    """

    proximal_joint: np.ndarray
    distal_joint: np.ndarray
    parent_bone: np.ndarray
    starts: np.ndarray
    ends: np.ndarray
    is_stub: np.ndarray
    sibling_anchor: np.ndarray

    @property
    def count(self) -> int:
        return int(self.proximal_joint.shape[0])


def skeleton_size(positions: np.ndarray, up_index: int) -> float:
    """Size measure in skeleton units: the vertical extent of joints and tips.

    At least half the bounding-box diagonal, so a figure lying flat or a
    horizontal chain is not taken for a tiny one; 1 for a single point.
    """
    extent = positions.max(axis=0) - positions.min(axis=0)
    size = max(float(extent[up_index]), 0.5 * float(np.linalg.norm(extent)))
    return size if size > 0.0 else 1.0


def placement_roots(parents: np.ndarray, tip_joints: np.ndarray) -> np.ndarray:
    """(J,) bool: roots that only place the body, with no bone of their own.

    A root with one child joint and no end site, whose child branches (the
    pelvis: legs and spine), is a reference joint above the body: Bandai
    Namco's ``joint_Root`` (its child's OFFSET holds where the take starts,
    metres away), a game rig's floor-level ``root``. The link to its child is
    placement, not anatomy, so it gets no capsule and does not count in the
    figure's size. A chain's root (its child does not branch) keeps its bone.
    """
    joint_count = len(parents)
    has_parent = parents >= 0
    child_counts = np.bincount(parents[has_parent], minlength=joint_count)
    tip_counts = np.bincount(tip_joints, minlength=joint_count)
    first_child = np.full(joint_count, -1)
    children = np.flatnonzero(has_parent)
    first_child[parents[children]] = children  # only read where a root has one child
    placement = (~has_parent) & (child_counts == 1) & (tip_counts == 0)
    placement[placement] = child_counts[first_child[placement]] >= 2
    return placement


def bone_layout(
    parents: np.ndarray,
    world_positions: np.ndarray,
    tip_joints: np.ndarray,
    tip_positions: np.ndarray,
    size: float,
    up: np.ndarray,
    placement: np.ndarray,
) -> Bones:
    """Bones from joint links, tips and stubs for childless joints, parents first.

    ``placement`` marks roots whose link to their child is no bone (:func:`placement_roots`).
    """
    joint_count = len(parents)
    threshold = _ZERO_BONE * size
    has_parent = parents >= 0
    link_lengths = np.zeros(joint_count)
    link_lengths[has_parent] = np.linalg.norm(world_positions[has_parent] - world_positions[parents[has_parent]], axis=1)
    is_link_bone = has_parent & (link_lengths > threshold)
    is_link_bone[has_parent] &= ~placement[parents[has_parent]]
    tip_lengths = np.linalg.norm(tip_positions - world_positions[tip_joints], axis=1)
    valid_tips = tip_lengths > threshold
    child_counts = np.bincount(parents[has_parent], minlength=joint_count)
    tip_counts = np.bincount(tip_joints[valid_tips], minlength=joint_count)
    needs_stub = (child_counts == 0) & (tip_counts == 0)

    # Link bones first (ordered by their distal joint), then tips and stubs
    # of each joint; sort keys 2j and 2j+1 put every bone after its parent.
    link_distal = np.flatnonzero(is_link_bone)
    stub_joints = np.flatnonzero(needs_stub)
    proximal = np.concatenate((parents[link_distal], tip_joints[valid_tips], stub_joints))
    distal = np.concatenate((link_distal, np.full(int(valid_tips.sum()) + len(stub_joints), -1)))
    keys = np.concatenate((2 * link_distal, 2 * tip_joints[valid_tips] + 1, 2 * stub_joints + 1))
    ends = np.concatenate((world_positions[link_distal], tip_positions[valid_tips], np.zeros((len(stub_joints), 3))))
    is_stub = np.concatenate((np.zeros(len(link_distal) + int(valid_tips.sum()), dtype=bool), np.ones(len(stub_joints), dtype=bool)))
    order = np.argsort(keys, kind="stable")
    proximal, distal, ends, is_stub = proximal[order], distal[order], ends[order], is_stub[order]
    bone_of_link = np.full(joint_count, -1)
    bone_of_link[distal[distal >= 0]] = np.flatnonzero(distal >= 0)
    # The bone arriving at each joint: its own link, or, across a zero-length
    # link, the one arriving at its parent.
    incoming = np.full(joint_count, -1)
    for joint in range(joint_count):
        if bone_of_link[joint] >= 0:
            incoming[joint] = bone_of_link[joint]
        elif parents[joint] >= 0:
            incoming[joint] = incoming[parents[joint]]
    starts = world_positions[proximal]
    parent_bone = incoming[proximal]

    for bone in np.flatnonzero(is_stub):
        arriving = parent_bone[bone]
        if arriving >= 0:
            along = ends[arriving] - starts[arriving]
            arriving_length = float(np.linalg.norm(along))
            direction = along / arriving_length
            length = float(np.clip(_NUB_LENGTH[0] * arriving_length, _NUB_LENGTH[1] * size, _NUB_LENGTH[2] * size))
        else:
            direction, length = up, _NUB_LENGTH[2] * size
        ends[bone] = starts[bone] + direction * length
    sibling_anchor = _sibling_anchors(parents, is_link_bone, proximal, parent_bone, starts, ends, up)
    return Bones(
        proximal_joint=proximal.astype(np.int64),
        distal_joint=distal.astype(np.int64),
        parent_bone=parent_bone.astype(np.int64),
        starts=starts,
        ends=ends,
        is_stub=is_stub,
        sibling_anchor=sibling_anchor,
    )


def _sibling_anchors(
    parents: np.ndarray,
    has_length: np.ndarray,
    proximal: np.ndarray,
    parent_bone: np.ndarray,
    starts: np.ndarray,
    ends: np.ndarray,
    up: np.ndarray,
) -> np.ndarray:
    """For parentless bones sharing a start point: the most upward of them (see :class:`Bones`)."""
    # The joint each joint coincides with at the top of its zero-length links.
    base = np.arange(len(parents))
    for joint in range(len(parents)):
        if parents[joint] >= 0 and not has_length[joint]:
            base[joint] = base[parents[joint]]
    anchors = np.full(len(proximal), -1, dtype=np.int64)
    loose = np.flatnonzero(parent_bone < 0)
    if len(loose) < 2:
        return anchors
    groups = base[proximal[loose]]
    directions = ends[loose] - starts[loose]
    upness = (directions @ up) / np.linalg.norm(directions, axis=1)
    # Most upward first, ties to the lower bone index: a deterministic anchor.
    order = np.lexsort((loose, -upness, groups))
    first_of_group = np.ones(len(order), dtype=bool)
    first_of_group[1:] = groups[order][1:] != groups[order][:-1]
    anchor_of_sorted = loose[order][np.maximum.accumulate(np.where(first_of_group, np.arange(len(order)), 0))]
    is_member = ~first_of_group
    anchors[loose[order][is_member]] = anchor_of_sorted[is_member]
    return anchors


def bone_radii(
    bones: Bones, lengths: np.ndarray, directions: np.ndarray, size: float, up: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Proximal and distal radii (skeleton units) of every bone."""
    bone_count = bones.count
    crown = head_placement.crown_bone(bones.ends, bones.distal_joint, directions, up)
    downstream = lengths.copy()
    if crown >= 0:
        downstream[crown] *= head_placement.CROWN_LOAD
    for bone in range(bone_count - 1, -1, -1):
        parent = bones.parent_bone[bone]
        if parent >= 0:
            downstream[parent] += downstream[bone]
    proximal = size * np.clip(_RADIUS_SCALE * (downstream / size) ** _RADIUS_EXPONENT, *_RADIUS_LIMITS)
    if crown >= 0:
        proximal[crown] = min(max(proximal[crown], head_placement.CROWN_RADIUS * lengths[crown]), _RADIUS_LIMITS[1] * size)

    thickest_child = np.zeros(bone_count)
    has_parent = bones.parent_bone >= 0
    np.maximum.at(thickest_child, bones.parent_bone[has_parent], proximal[has_parent])
    distal = np.maximum(_TAPER * proximal, np.minimum(proximal, thickest_child))
    if crown >= 0:
        distal[crown] = proximal[crown]
    # A stub is a round knob no thicker than the end of the bone it caps.
    stubs = np.flatnonzero(bones.is_stub)
    knob = _NUB_RADIUS * lengths[stubs]
    arriving = bones.parent_bone[stubs]
    knob = np.where(arriving >= 0, np.minimum(knob, distal[np.maximum(arriving, 0)]), knob)
    proximal[stubs] = knob
    distal[stubs] = knob
    return proximal, distal


def ring_frames(
    bones: Bones, directions: np.ndarray, forward: np.ndarray, up: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Two unit axes across each bone, so ring vertex 0 of a child lines up with its parent's.

    Root bones start from ``forward`` (or ``up`` when the bone runs along
    forward) projected across the bone; a child bone carries its parent's
    axis over by the shortest rotation between the two bone directions, so
    a strip between their rings does not twist. A sibling joined to an
    anchor carries the anchor's axis over from the anchor's reversed
    direction, since its strip leaves the anchor's start ring backwards.
    """
    bone_count = len(directions)
    first = np.zeros((bone_count, 3))
    root_like = (bones.parent_bone < 0) & (bones.sibling_anchor < 0)
    along_forward = np.abs(directions @ forward) >= 0.9
    first[root_like] = np.where(along_forward[root_like, None], up, forward)
    # Each bone takes its axis from a source bone (its parent, or its
    # anchor walked backwards) by a rotation known up front; the axes are
    # then carried over one tree level at a time, all bones of a level at once.
    source = np.where(bones.parent_bone >= 0, bones.parent_bone, bones.sibling_anchor)
    has_source = source >= 0
    source_directions = np.where((bones.parent_bone >= 0)[:, None], 1.0, -1.0) * directions[np.maximum(source, 0)]
    carry = quat.between_vectors(source_directions, directions)
    # Anchors are root-like, and parent bones come first: one pass in bone
    # order gives every bone its level.
    level = [0] * bone_count
    for bone, origin in enumerate(source.tolist()):
        if origin >= 0:
            level[bone] = level[origin] + 1
    level_array = np.asarray(level, dtype=np.int64)
    order = np.argsort(level_array, kind="stable")
    bounds = np.searchsorted(level_array[order], np.arange(1, int(level_array.max(initial=0)) + 2))
    for start, stop in zip(bounds[:-1].tolist(), bounds[1:].tolist()):
        members = order[start:stop]
        members = members[has_source[members]]
        first[members] = quat.rotate(carry[members], first[source[members]])
    first -= np.sum(first * directions, axis=1, keepdims=True) * directions
    first /= np.linalg.norm(first, axis=1, keepdims=True)
    second = np.cross(directions, first)
    return first, second
