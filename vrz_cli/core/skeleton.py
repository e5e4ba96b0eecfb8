"""Skeletons and forward kinematics, pure numpy.

A skeleton is a list of joints ordered parents first. Joint-local transforms
are translation + rotation (+ optional scale) relative to the parent joint;
the root's parent is the skeleton space (UsdSkel "skel space"). Quaternions
are x, y, z, w (see :mod:`vrz_cli.core.quat`). Positions are in the asset's units
(``metersPerUnit`` says what one unit is).

Forward kinematics is vectorised over frames and over all joints of one tree
depth at a time, so its cost is O(depth) numpy calls, never a per-frame loop.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vrz_cli.core import quat


@dataclass(frozen=True, eq=False)
class Skeleton:
    """Topology and rest pose of a skeleton.

    ``joint_names`` are unique, valid USD identifiers. ``parents[i] < i`` for
    every non-root joint and -1 for roots. ``rest_translations`` (J, 3) and
    ``rest_rotations`` (J, 4, x y z w) are joint-local. ``source_names`` keep
    the names as they were in the input file, before sanitising.
    """

    joint_names: tuple[str, ...]
    parents: np.ndarray
    rest_translations: np.ndarray
    rest_rotations: np.ndarray
    source_names: tuple[str, ...] = field(default=())

    def __post_init__(self) -> None:
        count = len(self.joint_names)
        parents = np.asarray(self.parents, dtype=np.int64)
        if parents.shape != (count,):
            raise ValueError(f"parents has shape {parents.shape}, expected ({count},)")
        if count and np.any(parents >= np.arange(count)):
            raise ValueError("joints must be ordered parents first")
        object.__setattr__(self, "parents", parents)
        object.__setattr__(self, "rest_translations", np.asarray(self.rest_translations, dtype=np.float64).reshape(count, 3))
        object.__setattr__(self, "rest_rotations", np.asarray(self.rest_rotations, dtype=np.float64).reshape(count, 4))
        if not self.source_names:
            object.__setattr__(self, "source_names", tuple(self.joint_names))

    @property
    def joint_count(self) -> int:
        return len(self.joint_names)

    def joint_paths(self) -> list[str]:
        """UsdSkel joint path tokens (``Hips/Spine/Neck``), parents first."""
        paths: list[str] = []
        for index, name in enumerate(self.joint_names):
            parent = self.parents[index]
            paths.append(name if parent < 0 else f"{paths[parent]}/{name}")
        return paths

    def children(self) -> list[list[int]]:
        result: list[list[int]] = [[] for _ in self.joint_names]
        for index, parent in enumerate(self.parents):
            if parent >= 0:
                result[parent].append(index)
        return result

    def rest_world_positions(self) -> np.ndarray:
        """(J, 3) joint positions in skel space at the rest pose."""
        _, positions = forward_kinematics(self.parents, self.rest_rotations[None], self.rest_translations[None])
        return positions[0]

    def height(self) -> float:
        """Vertical extent (Y) of the rest pose joints, a size measure for tolerances."""
        positions = self.rest_world_positions()
        if len(positions) == 0:
            return 0.0
        extent = positions.max(axis=0) - positions.min(axis=0)
        return float(extent[1]) if extent[1] > 0 else float(np.linalg.norm(extent))


def depth_levels(parents: np.ndarray) -> list[np.ndarray]:
    """Joint indices grouped by tree depth: roots first, then their children, …"""
    parents = np.asarray(parents)
    depth = np.zeros(len(parents), dtype=np.int64)
    for index, parent in enumerate(parents):
        if parent >= 0:
            depth[index] = depth[parent] + 1
    if len(parents) == 0:
        return []
    return [np.flatnonzero(depth == level) for level in range(int(depth.max()) + 1)]


def forward_kinematics(
    parents: np.ndarray,
    local_rotations: np.ndarray,
    local_translations: np.ndarray,
    local_scales: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """World (skel-space) rotations and positions of every joint.

    ``local_rotations`` (F, J, 4, x y z w) and ``local_translations`` (F, J, 3)
    are joint-local. ``local_scales`` (F, J, 3) are optional; a parent's scale
    scales its children's translations (non-uniform scale with rotated
    children is approximated as in glTF/UsdSkel TRS without shear).

    Returns ``(world_rotations (F, J, 4), world_positions (F, J, 3))``.
    """
    local_rotations = np.asarray(local_rotations, dtype=np.float64)
    local_translations = np.asarray(local_translations, dtype=np.float64)
    world_rotations = np.empty_like(local_rotations)
    world_positions = np.empty_like(local_translations)
    world_scales = None
    if local_scales is not None:
        local_scales = np.asarray(local_scales, dtype=np.float64)
        world_scales = np.empty_like(local_scales)
    for level in depth_levels(parents):
        level_parents = parents[level]
        is_root = level_parents < 0
        if np.all(is_root):
            world_rotations[:, level] = local_rotations[:, level]
            world_positions[:, level] = local_translations[:, level]
            if world_scales is not None:
                world_scales[:, level] = local_scales[:, level]
            continue
        # One tree level never mixes roots and children except in forests
        # whose roots all sit at level 0, so the parent lookup is safe here.
        parent_rotations = world_rotations[:, level_parents]
        offsets = local_translations[:, level]
        if world_scales is not None:
            offsets = offsets * world_scales[:, level_parents]
            world_scales[:, level] = world_scales[:, level_parents] * local_scales[:, level]
        world_rotations[:, level] = quat.multiply(parent_rotations, local_rotations[:, level])
        world_positions[:, level] = world_positions[:, level_parents] + quat.rotate(parent_rotations, offsets)
    return world_rotations, world_positions


def partial_forward_kinematics(
    parents: np.ndarray, local_rotations: np.ndarray, local_translations: np.ndarray, joints
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`forward_kinematics` for ``joints`` and their ancestors only.

    Returns full-size (F, J, 4) and (F, J, 3) arrays; entries of joints
    outside that set are NaN. For callers that need a few chains (legs) of a
    large skeleton (fingers, face joints).
    """
    parents = np.asarray(parents)
    needed: set[int] = set()
    for joint in joints:
        while joint >= 0 and joint not in needed:
            needed.add(int(joint))
            joint = parents[joint]
    keep = np.array(sorted(needed), dtype=np.int64)
    position = {joint: index for index, joint in enumerate(keep)}
    sub_parents = np.array([position[parents[joint]] if parents[joint] >= 0 else -1 for joint in keep], dtype=np.int64)
    sub_rotations, sub_positions = forward_kinematics(sub_parents, local_rotations[:, keep], local_translations[:, keep])
    world_rotations = np.full(local_rotations.shape, np.nan)
    world_positions = np.full(local_translations.shape, np.nan)
    world_rotations[:, keep] = sub_rotations
    world_positions[:, keep] = sub_positions
    return world_rotations, world_positions


def local_to_world_matrices(parents: np.ndarray, local_matrices: np.ndarray) -> np.ndarray:
    """Compose (…, J, 4, 4) joint-local matrices (column vectors) into skel space."""
    local_matrices = np.asarray(local_matrices, dtype=np.float64)
    world = np.empty_like(local_matrices)
    for level in depth_levels(parents):
        level_parents = parents[level]
        if np.all(level_parents < 0):
            world[..., level, :, :] = local_matrices[..., level, :, :]
        else:
            world[..., level, :, :] = world[..., level_parents, :, :] @ local_matrices[..., level, :, :]
    return world


def trs_matrices(translations: np.ndarray, rotations: np.ndarray, scales: np.ndarray | None = None) -> np.ndarray:
    """(…, 4, 4) column-vector matrices ``T · R · S`` from TRS arrays."""
    translations = np.asarray(translations, dtype=np.float64)
    matrices = np.zeros((*translations.shape[:-1], 4, 4))
    rotation = quat.to_matrix(rotations)
    if scales is not None:
        rotation = rotation * np.asarray(scales, dtype=np.float64)[..., None, :]
    matrices[..., :3, :3] = rotation
    matrices[..., :3, 3] = translations
    matrices[..., 3, 3] = 1.0
    return matrices


def decompose_matrices(matrices: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Split (…, 4, 4) column-vector TRS matrices into translations, rotations (x y z w) and scales."""
    translations = matrices[..., :3, 3]
    basis = matrices[..., :3, :3]
    scales = np.linalg.norm(basis, axis=-2)
    determinant = np.linalg.det(basis)
    # A mirrored basis is folded into a negative X scale so the rotation stays proper.
    scales[..., 0] = np.where(determinant < 0, -scales[..., 0], scales[..., 0])
    rotation_matrices = basis / np.where(scales == 0, 1.0, scales)[..., None, :]
    return translations, quat.from_matrix(rotation_matrices), scales
