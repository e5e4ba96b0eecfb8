"""A generated mannequin: per-bone geometry for skeleton-only motion.

A BVH file has joints and no skin. To show it as a character, every bone gets
a tapered capsule sized from its length and from the skeleton's overall size,
and the capsules are bound to the skeleton in one of three skinning modes:
``rigid``
    Each capsule is closed and bound with weight 1 to the joint it hangs
    from. Bending a joint makes neighbouring pieces overlap or part.
``stitched``
    The rigid capsules plus one open tube (a *strip*) per joint, joining the
    ring of the parent capsule nearest the joint to the ring of the child
    capsule nearest the joint. A strip's vertices are copies of those two
    rings with the rings' rigid binding, so the strip stretches over the
    joint when it bends and no gap opens. Capsules leaving one point with no
    capsule before them (CMU's hips) are stitched to the most upward one.
``smooth`` (the default)
    One mesh: the strips share their rings with the capsules and the caps at
    joints are left out, so parent and child tubes are one surface. Weights
    blend from the parent's joint to the child's joint with a smoothstep over
    a zone of ``±blend_zone`` of each bone's length around every joint.

This module holds the public build (:func:`build_mannequin`, :class:`MannequinMesh`,
:data:`SKIN_MODES`) and the skin weights of each mode. The bones, their sizes
and ring frames are laid out by :mod:`vrz_cli.core.mannequin_bones`; the
capsules, strips and their UV chart coordinates are made by
:mod:`vrz_cli.core.mannequin_capsules`; the chart packing lives in
:mod:`vrz_cli.core.uv` and the head's rules in :mod:`vrz_cli.core.head_placement`.

Spaces and units: all geometry is in skel space at the rest pose, in the
skeleton's own units (``metersPerUnit`` of the asset says what one unit is).
Rest positions come from :func:`vrz_cli.core.skeleton.forward_kinematics`;
quaternions are x, y, z, w (w last, :mod:`vrz_cli.core.quat`). The shape depends on
the joints' rest *positions* only, never on how their local frames are
rotated, so two skeletons with equal rest positions get equal meshes.
Nothing is random: equal input gives byte-equal output.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from vrz_cli.core import quat
from vrz_cli.core.mannequin_bones import Bones, bone_layout, bone_radii, placement_roots, ring_frames, skeleton_size
from vrz_cli.core.mannequin_capsules import capsule_geometry, compact, non_degenerate
from vrz_cli.core.triangles import vertex_normals
from vrz_cli.core.mesh import SkinnedMesh
from vrz_cli.core.skeleton import Skeleton, forward_kinematics
from vrz_cli.core.uv import pack_charts, split_corners
from vrz_cli.errors import BadDataError, UsageError

_LOG = logging.getLogger(__name__)

SKIN_MODES = ("rigid", "stitched", "smooth")
# The mode the steps that generate a mannequin use unless told otherwise.
DEFAULT_SKIN_MODE = "smooth"

_AXIS_INDEX = {"X": 0, "Y": 1, "Z": 2}
# The figure's front for each up axis: +Z for Y-up (glTF, BVH), -Y for Z-up.
# Turning a Y-up skeleton into Z-up (+90° about X) maps one onto the other, so
# the mesh turns with it. Ring seams start on this side.
_FORWARD = {"X": np.array([0.0, 0.0, 1.0]), "Y": np.array([0.0, 0.0, 1.0]), "Z": np.array([0.0, -1.0, 0.0])}


MANNEQUIN_PRIM = "Mannequin"
# Light grey, linear RGB: neutral under any viewer's default light.
MANNEQUIN_COLOR = (0.72, 0.72, 0.76)


@dataclass(frozen=True, eq=False)
class MannequinMesh(SkinnedMesh):
    """The mannequin: a :class:`~vrz_cli.core.mesh.SkinnedMesh` in skel space at the rest pose, plus how it was built.

    ``points`` (V, 3) float64 are in the skeleton's units. ``normals`` (V, 3)
    are unit vertex normals. ``triangles`` (T, 3) int64 wind counter-clockwise
    seen from outside (right-handed), so glTF front faces point out.
    ``joint_indices`` (V, 4) int64 and ``joint_weights`` (V, 4) float64 hold
    up to four influences per vertex sorted by weight, heaviest first; unused
    slots are joint 0 with weight 0 and every row sums to 1. ``uvs`` (V, 2) in
    [0, 1], or ``None`` when not asked for, give every piece a chart of its
    own (see :func:`build_mannequin`).
    ``piece_joint`` (V,) int64 names the joint whose piece each vertex belongs
    to (for a strip vertex: the piece of the ring it was copied from).
    ``mode`` is one of :data:`SKIN_MODES`.
    """

    piece_joint: np.ndarray | None = None
    mode: str = "smooth"


def build_mannequin(
    skeleton: Skeleton,
    *,
    mode: str = "smooth",
    tips: Sequence[tuple[int, np.ndarray]] = (),
    up_axis: str = "Y",
    segments_around: int = 12,
    with_uvs: bool = True,
    blend_zone: float = 0.25,
) -> MannequinMesh:
    """Build mannequin geometry for ``skeleton`` at its rest pose.

    ``tips`` are end sites as ``(joint index, offset)``: the offset (3,) is in
    that joint's local frame at rest, skeleton units, as in a BVH ``End
    Site``. ``up_axis`` ("X", "Y" or "Z") is the skeleton's vertical, used for
    its size and to find the head. ``segments_around`` is the number of
    vertices on every ring. ``blend_zone`` is the half-width of the smooth
    blend around each joint as a fraction of each bone's length (0 < x <= 0.5).
    With ``with_uvs`` every capsule (with, in ``smooth`` mode, the strip
    below its first ring; in ``stitched`` mode every strip on its own) is
    unrolled into a chart of its own: ``u`` runs around the bone, ``v`` along
    its profile from the start pole to the end pole, each ring as wide as its
    circumference, so areas keep their size (a sinusoidal projection). The
    charts are packed into the unit square at one scale by
    :func:`vrz_cli.core.uv.pack_charts`. Each chart is cut along ring
    vertex 0, and vertices shared by two charts or on the cut are copied, so
    every per-vertex array is remapped; normals are computed before the
    copies, so seams do not show in shading.

    Raises :class:`UsageError` for bad options and :class:`BadDataError` for a
    skeleton or tips that cannot be meshed.
    """
    if mode not in SKIN_MODES:
        raise UsageError(f"unknown skin mode {mode!r}; expected one of {', '.join(SKIN_MODES)}")
    up_name = str(up_axis).upper()
    if up_name not in _AXIS_INDEX:
        raise UsageError(f"up axis must be X, Y or Z, got {up_axis!r}")
    if isinstance(segments_around, bool) or not isinstance(segments_around, (int, np.integer)) or segments_around < 3:
        raise UsageError(f"segments_around must be an integer of at least 3, got {segments_around!r}")
    if not isinstance(blend_zone, (int, float, np.floating, np.integer)) or not 0.0 < float(blend_zone) <= 0.5:
        raise UsageError(f"blend_zone must lie in (0, 0.5], got {blend_zone!r}")
    if skeleton.joint_count == 0:
        raise BadDataError("cannot build a mannequin for a skeleton without joints")

    world_rotations, world_positions = forward_kinematics(
        skeleton.parents, skeleton.rest_rotations[None], skeleton.rest_translations[None]
    )
    world_rotations, world_positions = world_rotations[0], world_positions[0]
    if not np.all(np.isfinite(world_positions)):
        raise BadDataError("skeleton rest pose has non-finite joint positions")
    tip_joints, tip_positions = _tip_positions(tips, skeleton.joint_count, world_rotations, world_positions)

    up = np.zeros(3)
    up[_AXIS_INDEX[up_name]] = 1.0
    forward = _FORWARD[up_name]
    # Only end sites with a length count (a zero-length End Site gets no bone either).
    real_tips = np.linalg.norm(tip_positions - world_positions[tip_joints], axis=1) > 0.0
    placement = placement_roots(skeleton.parents, tip_joints[real_tips])
    size = skeleton_size(np.concatenate((world_positions[~placement], tip_positions)), _AXIS_INDEX[up_name])

    bones = bone_layout(skeleton.parents, world_positions, tip_joints, tip_positions, size, up, placement)
    lengths = np.linalg.norm(bones.ends - bones.starts, axis=1)
    directions = (bones.ends - bones.starts) / lengths[:, None]
    proximal_radii, distal_radii = bone_radii(bones, lengths, directions, size, up)
    first_axes, second_axes = ring_frames(bones, directions, forward, up)

    geometry = capsule_geometry(
        bones, lengths, directions, first_axes, second_axes, proximal_radii, distal_radii, int(segments_around), mode
    )
    points, vertex_bone, vertex_axial, fallback_normals, triangles, corner_chart, corner_uv, corner_seam = geometry
    keep = non_degenerate(points, triangles, size)
    triangles, corner_chart, corner_uv, corner_seam = triangles[keep], corner_chart[keep], corner_uv[keep], corner_seam[keep]
    points, vertex_bone, vertex_axial, fallback_normals, triangles = compact(
        points, vertex_bone, vertex_axial, fallback_normals, triangles
    )
    normals = vertex_normals(points, triangles, fallback_normals)
    piece_joint = bones.proximal_joint[vertex_bone]
    if mode == "smooth":
        # The body's hub does not blend into a placement root above it (that joint is not part of the body).
        body_parents = np.where((skeleton.parents >= 0) & placement[np.maximum(skeleton.parents, 0)], -1, skeleton.parents)
        joint_indices, joint_weights = _smooth_weights(
            bones, body_parents, lengths, vertex_bone, vertex_axial, float(blend_zone)
        )
    else:
        joint_indices = np.zeros((len(points), 4), dtype=np.int64)
        joint_indices[:, 0] = piece_joint
        joint_weights = np.zeros((len(points), 4))
        joint_weights[:, 0] = 1.0

    uvs = None
    if with_uvs:
        corner_charts = np.broadcast_to(corner_chart[:, None], triangles.shape)
        mapping, triangles, first_corner = split_corners(triangles, corner_charts, corner_seam)
        # A chart's extremes are vertices, so packing one corner per new
        # vertex gives the same layout as packing them all.
        uvs = pack_charts(corner_charts.reshape(-1)[first_corner], corner_uv.reshape(-1, 2)[first_corner])
        points, normals = points[mapping], normals[mapping]
        joint_indices, joint_weights = joint_indices[mapping], joint_weights[mapping]
        piece_joint = piece_joint[mapping]
    _LOG.debug("mannequin (%s): %d bones, %d vertices, %d triangles", mode, bones.count, len(points), len(triangles))
    return MannequinMesh(
        name=MANNEQUIN_PRIM,
        points=np.ascontiguousarray(points, dtype=np.float64),
        normals=np.ascontiguousarray(normals, dtype=np.float64),
        triangles=np.ascontiguousarray(triangles, dtype=np.int64),
        joint_indices=np.ascontiguousarray(joint_indices, dtype=np.int64),
        joint_weights=np.ascontiguousarray(joint_weights, dtype=np.float64),
        uvs=None if uvs is None else np.ascontiguousarray(uvs, dtype=np.float64),
        display_color=MANNEQUIN_COLOR,
        piece_joint=np.ascontiguousarray(piece_joint, dtype=np.int64),
        mode=mode,
    )


def _tip_positions(
    tips: Sequence[tuple[int, np.ndarray]], joint_count: int, world_rotations: np.ndarray, world_positions: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Skel-space positions of end sites given as (joint, local offset) pairs."""
    tip_joints = np.zeros(len(tips), dtype=np.int64)
    tip_offsets = np.zeros((len(tips), 3))
    for number, tip in enumerate(tips):
        try:
            joint, offset = tip
            joint_index = int(joint)
            offset_array = np.asarray(offset, dtype=np.float64).reshape(3)
        except (TypeError, ValueError) as exc:
            raise BadDataError(f"tip {number} must be (joint index, 3-vector offset), got {tip!r}") from exc
        if not 0 <= joint_index < joint_count:
            raise BadDataError(f"tip {number} names joint {joint!r}, outside 0..{joint_count - 1}")
        if not np.all(np.isfinite(offset_array)):
            raise BadDataError(f"tip {number} has a non-finite offset {offset_array.tolist()!r}")
        tip_joints[number] = joint_index
        tip_offsets[number] = offset_array
    tip_positions = world_positions[tip_joints] + quat.rotate(world_rotations[tip_joints], tip_offsets)
    return tip_joints, tip_positions.reshape(-1, 3)


def _smoothstep(edge_position: np.ndarray) -> np.ndarray:
    """0 below -1, 1 above 1, C¹ smooth in between, 0.5 at 0."""
    t = np.clip(0.5 * (edge_position + 1.0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def _smooth_weights(
    bones: Bones,
    parents: np.ndarray,
    lengths: np.ndarray,
    vertex_bone: np.ndarray,
    vertex_axial: np.ndarray,
    blend_zone: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Influences blending each bone's joint into its neighbours across each joint.

    Near its proximal joint a bone blends towards the joint above its own
    (the parent of the joint it is bound to), near its distal joint towards
    that joint; each share is ½ at the joint and falls to 0 at
    ``blend_zone × length`` into the bone, so the weight of the joint below
    rises monotonically along a limb from 0 through ½ to 1.
    """
    bone_length = lengths[vertex_bone]
    zone = blend_zone * bone_length
    own_joint = bones.proximal_joint[vertex_bone]
    proximal_target = parents[own_joint]
    distal_target = bones.distal_joint[vertex_bone]
    proximal_share = np.where(proximal_target >= 0, 1.0 - _smoothstep(vertex_axial / zone), 0.0)
    distal_share = np.where(distal_target >= 0, 1.0 - _smoothstep((bone_length - vertex_axial) / zone), 0.0)
    # The two zones never overlap inside a bone (blend_zone <= 0.5), so at
    # most one share is non-zero; the guard keeps rows summing to 1 anyway.
    total = proximal_share + distal_share
    over = total > 1.0
    proximal_share = np.where(over, proximal_share / np.where(over, total, 1.0), proximal_share)
    distal_share = np.where(over, distal_share / np.where(over, total, 1.0), distal_share)
    own_share = 1.0 - proximal_share - distal_share

    candidate_joints = np.stack((own_joint, np.maximum(proximal_target, 0), np.maximum(distal_target, 0)), axis=1)
    candidate_weights = np.stack((own_share, proximal_share, distal_share), axis=1)
    order = np.argsort(-candidate_weights, axis=1, kind="stable")
    sorted_weights = np.take_along_axis(candidate_weights, order, axis=1)
    sorted_joints = np.take_along_axis(candidate_joints, order, axis=1)
    sorted_joints = np.where(sorted_weights > 0.0, sorted_joints, 0)
    joint_indices = np.zeros((len(vertex_bone), 4), dtype=np.int64)
    joint_weights = np.zeros((len(vertex_bone), 4))
    joint_indices[:, :3] = sorted_joints
    joint_weights[:, :3] = sorted_weights
    return joint_indices, joint_weights
