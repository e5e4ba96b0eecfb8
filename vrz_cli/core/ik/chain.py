"""Serial kinematic chains of rotational joints and their forward kinematics.

A :class:`Chain` is what the iterative solvers (:mod:`.jacobian`, :mod:`.ccd`)
work on. Quaternions x, y, z, w; angles radians; lengths in the caller's
unit; "world" is the space of the chain's base frame (skel space for a
chain made from a :class:`~vrz_cli.core.skeleton.Skeleton`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from vrz_cli.core import quat
from vrz_cli.core.ik._common import AXIS_INDEX, UNIT_AXES, float_array, multiply_axis
from vrz_cli.core.skeleton import Skeleton, forward_kinematics
from vrz_cli.errors import BadDataError, UsageError

__all__ = ["Chain", "ChainPose", "chain_local_rotations", "forward", "limb_chain"]


@dataclass(frozen=True, eq=False)
class Chain:
    """A serial kinematic chain of rotational joints.

    Joint ``j`` hangs off joint ``j − 1`` (joint 0 off the chain's base frame)
    at the joint-local translation ``offsets[j]`` (J, 3), expressed in the
    parent joint's frame (for joint 0: in the base frame, placed in world by
    ``base_position`` (3,) and ``base_rotation`` (4,)). ``end_offset`` (3,) is
    the end effector in the last joint's frame.

    **Degrees of freedom.** ``joint_axes[j]`` names joint ``j``'s rotational
    DOFs as joint-local coordinate axes applied in order, e.g. ``"XYZ"`` (a
    ball joint), ``"X"`` (a hinge), ``"XZ"`` or ``""`` (fixed). A joint's
    local rotation is ``rest_rotations[j] · R_a(θ₁) · R_b(θ₂) · …`` — with
    three axes that is ``rest · quat.from_euler(θ, joint_axes[j])``, the
    intrinsic (BVH) Euler convention. DOFs are numbered joint by joint in
    that order; ``D = sum(len(axes))``. ``lower_limits``/``upper_limits``
    (D,) radians bound each DOF (±inf by default).

    The chain's **reach**, ``sum |offsets[1:]| + |end_offset|``, is the
    largest distance from joint 0 to the end effector; solver tolerances are
    relative to it.
    """

    offsets: np.ndarray
    joint_axes: tuple[str, ...]
    end_offset: np.ndarray | None = None
    lower_limits: np.ndarray | None = None
    upper_limits: np.ndarray | None = None
    rest_rotations: np.ndarray | None = None
    base_position: np.ndarray | None = None
    base_rotation: np.ndarray | None = None
    dof_joints: np.ndarray = field(init=False, repr=False)
    dof_axis_indices: np.ndarray = field(init=False, repr=False)
    reach: float = field(init=False)

    def __post_init__(self) -> None:
        offsets = float_array("offsets", self.offsets, 3)
        if offsets.ndim != 2 or offsets.shape[0] == 0:
            raise UsageError(f"offsets must be (J, 3) with J >= 1, got shape {offsets.shape!r}")
        joint_count = offsets.shape[0]
        if isinstance(self.joint_axes, str) or len(self.joint_axes) != joint_count:
            raise UsageError(f"joint_axes needs one axis string per joint ({joint_count}), got {self.joint_axes!r}")
        axes = tuple(str(names).upper() for names in self.joint_axes)
        for names in axes:
            if any(name not in AXIS_INDEX for name in names) or len(set(names)) != len(names):
                raise UsageError(f"joint axes must be distinct letters of 'XYZ', got {names!r}")
        dof_joints = np.array([j for j, names in enumerate(axes) for _ in names], dtype=np.int64)
        dof_axis_indices = np.array([AXIS_INDEX[name] for names in axes for name in names], dtype=np.int64)
        dof_count = len(dof_joints)
        if dof_count == 0:
            raise UsageError(f"a chain needs at least one rotational DOF, got joint_axes {self.joint_axes!r}")
        end_offset = np.zeros(3) if self.end_offset is None else float_array("end_offset", self.end_offset, 3)
        if end_offset.shape != (3,):
            raise UsageError(f"end_offset must be a 3-vector, got {self.end_offset!r}")

        def limits(name, value, default):
            if value is None:
                return np.full(dof_count, default)
            try:
                array = np.asarray(value, dtype=np.float64)
            except (TypeError, ValueError):
                raise UsageError(f"{name} must be numeric, got {value!r}") from None
            if array.shape != (dof_count,) or np.any(np.isnan(array)):
                raise UsageError(f"{name} must be ({dof_count},) radians without NaN, got {value!r}")
            return array

        lower = limits("lower_limits", self.lower_limits, -np.inf)
        upper = limits("upper_limits", self.upper_limits, np.inf)
        if np.any(lower > upper):
            raise UsageError(f"lower_limits must not exceed upper_limits, got {lower!r} and {upper!r}")
        if self.rest_rotations is None:
            rest = quat.identity((joint_count,))
        else:
            rest = quat.normalize(float_array("rest_rotations", self.rest_rotations, 4))
            if rest.shape != (joint_count, 4):
                raise UsageError(f"rest_rotations must be ({joint_count}, 4), got shape {rest.shape!r}")
        base_position = np.zeros(3) if self.base_position is None else float_array("base_position", self.base_position, 3)
        base_rotation = quat.IDENTITY.copy() if self.base_rotation is None else quat.normalize(
            float_array("base_rotation", self.base_rotation, 4))
        if base_position.shape != (3,) or base_rotation.shape != (4,):
            raise UsageError(f"base_position must be (3,) and base_rotation (4,), got {self.base_position!r}, {self.base_rotation!r}")
        reach = float(np.linalg.norm(offsets[1:], axis=-1).sum() + np.linalg.norm(end_offset))
        if reach <= 0.0:
            raise BadDataError(f"chain has zero reach: offsets {offsets!r}, end_offset {end_offset!r}")
        for name, value in (
            ("offsets", offsets), ("joint_axes", axes), ("end_offset", end_offset), ("lower_limits", lower),
            ("upper_limits", upper), ("rest_rotations", rest), ("base_position", base_position),
            ("base_rotation", base_rotation), ("dof_joints", dof_joints), ("dof_axis_indices", dof_axis_indices),
            ("reach", reach),
        ):
            if isinstance(value, np.ndarray):
                value = value.copy()
                value.setflags(write=False)
            object.__setattr__(self, name, value)

    @property
    def joint_count(self) -> int:
        return int(self.offsets.shape[0])

    @property
    def dof_count(self) -> int:
        return int(self.dof_joints.shape[0])

    def joint_dofs(self, joint: int) -> np.ndarray:
        """DOF indices of ``joint``, in application order."""
        return np.flatnonzero(self.dof_joints == joint)

    def rest_angles(self) -> np.ndarray:
        """(D,) the rest pose (all angles 0) clamped into the limits."""
        return np.clip(np.zeros(self.dof_count), self.lower_limits, self.upper_limits)

    @classmethod
    def from_skeleton(
        cls,
        skeleton: Skeleton,
        joints: Sequence[int | str],
        joint_axes: Sequence[str],
        *,
        end_offset=None,
        lower_limits=None,
        upper_limits=None,
    ) -> "Chain":
        """The chain along ``joints`` (indices or names, root side first) of ``skeleton``.

        Each joint must be the parent of the next. Offsets and rest rotations
        are the skeleton's joint-local rest transforms, so angles are
        rotations on top of the rest pose and :func:`chain_local_rotations`
        gives joint-local rotations to write back. The base frame is the rest
        skel-space frame of the first joint's parent (skel space for a root).
        ``end_offset`` is in the last joint's frame (default: at the joint).
        """
        indices = []
        for joint in joints:
            if isinstance(joint, str):
                if joint not in skeleton.joint_names:
                    raise UsageError(f"no joint named {joint!r} in the skeleton")
                indices.append(skeleton.joint_names.index(joint))
            else:
                index = int(joint)
                if not 0 <= index < skeleton.joint_count:
                    raise UsageError(f"joint index {joint!r} out of range 0..{skeleton.joint_count - 1}")
                indices.append(index)
        if not indices:
            raise UsageError("a chain needs at least one joint")
        for parent, child in zip(indices, indices[1:]):
            if skeleton.parents[child] != parent:
                raise UsageError(
                    f"joint {skeleton.joint_names[child]!r} is not a child of {skeleton.joint_names[parent]!r}"
                )
        base_parent = int(skeleton.parents[indices[0]])
        if base_parent < 0:
            base_position, base_rotation = np.zeros(3), quat.IDENTITY.copy()
        else:
            world_rotations, world_positions = forward_kinematics(
                skeleton.parents, skeleton.rest_rotations[None], skeleton.rest_translations[None]
            )
            base_position, base_rotation = world_positions[0, base_parent], world_rotations[0, base_parent]
        return cls(
            offsets=skeleton.rest_translations[indices],
            joint_axes=tuple(joint_axes),
            end_offset=end_offset,
            lower_limits=lower_limits,
            upper_limits=upper_limits,
            rest_rotations=skeleton.rest_rotations[indices],
            base_position=base_position,
            base_rotation=base_rotation,
        )


def limb_chain(
    upper_length: float,
    lower_length: float,
    end_length: float = 0.0,
    *,
    hinge_limits: tuple[float, float] = (0.0, 2.8),
    ball_limits: tuple[float, float] = (-0.5 * math.pi, 0.5 * math.pi),
) -> Chain:
    """A 7-DOF limb chain in the rest frame of :func:`solve_limb`'s defaults.

    Root joint "XYZ" at the base origin, upper bone of ``upper_length`` along
    −Y, hinge "X" (positive angles bend like an H-Anim knee), lower bone of
    ``lower_length`` along −Y, end joint "XYZ", end effector ``end_length``
    further along −Y (0: at the end joint). Ball-joint DOFs share
    ``ball_limits``, the hinge has ``hinge_limits`` (radians).
    """
    lower = np.array([ball_limits[0]] * 3 + [hinge_limits[0]] + [ball_limits[0]] * 3, dtype=np.float64)
    upper = np.array([ball_limits[1]] * 3 + [hinge_limits[1]] + [ball_limits[1]] * 3, dtype=np.float64)
    return Chain(
        offsets=np.array([[0.0, 0.0, 0.0], [0.0, -float(upper_length), 0.0], [0.0, -float(lower_length), 0.0]]),
        joint_axes=("XYZ", "X", "XYZ"),
        end_offset=np.array([0.0, -float(end_length), 0.0]),
        lower_limits=lower,
        upper_limits=upper,
    )


@dataclass(frozen=True, eq=False)
class ChainPose:
    """Forward kinematics of a chain: world positions (…, J, 3) and rotations (…, J, 4) of
    every joint, and the end effector's ``end_position`` (…, 3) and ``end_rotation`` (…, 4)."""

    positions: np.ndarray
    rotations: np.ndarray
    end_position: np.ndarray
    end_rotation: np.ndarray


@dataclass(frozen=True, eq=False)
class Kinematics:
    positions: np.ndarray
    rotations: np.ndarray
    dof_axes: np.ndarray
    end_position: np.ndarray
    end_rotation: np.ndarray


def kinematics(chain: Chain, angles: np.ndarray) -> Kinematics:
    """FK of (N, D) angles, with each DOF's world rotation axis (N, D, 3) for the Jacobian."""
    count = angles.shape[0]
    positions = np.empty((count, chain.joint_count, 3))
    rotations = np.empty((count, chain.joint_count, 4))
    dof_axes = np.empty((count, chain.dof_count, 3))
    parent_rotation = np.broadcast_to(chain.base_rotation, (count, 4))
    parent_position = np.broadcast_to(chain.base_position, (count, 3))
    rest_is_identity = np.all(chain.rest_rotations == quat.IDENTITY, axis=-1)
    for joint in range(chain.joint_count):
        position = parent_position + quat.rotate(parent_rotation, chain.offsets[joint])
        running = parent_rotation if rest_is_identity[joint] else quat.multiply(parent_rotation, chain.rest_rotations[joint])
        for dof in chain.joint_dofs(joint):
            axis_index = int(chain.dof_axis_indices[dof])
            dof_axes[:, dof] = quat.rotate(running, UNIT_AXES[axis_index])
            running = multiply_axis(running, axis_index, angles[:, dof])
        positions[:, joint] = position
        rotations[:, joint] = running
        parent_rotation, parent_position = running, position
    end_position = parent_position + quat.rotate(parent_rotation, chain.end_offset)
    return Kinematics(positions, rotations, dof_axes, end_position, np.array(parent_rotation))


def angle_batch(chain: Chain, angles, name: str = "angles") -> np.ndarray:
    return float_array(name, angles, chain.dof_count)


def forward(chain: Chain, angles) -> ChainPose:
    """World positions and rotations of a chain's joints for DOF ``angles`` (…, D) radians.

    World is the space of the chain's base frame (skel space for a chain made
    by :meth:`Chain.from_skeleton`). Quaternions x, y, z, w.
    """
    angles = angle_batch(chain, angles)
    shape = angles.shape[:-1]
    state = kinematics(chain, angles.reshape(-1, chain.dof_count))
    joints = chain.joint_count
    return ChainPose(
        positions=state.positions.reshape(*shape, joints, 3),
        rotations=state.rotations.reshape(*shape, joints, 4),
        end_position=state.end_position.reshape(*shape, 3),
        end_rotation=state.end_rotation.reshape(*shape, 4),
    )


def chain_local_rotations(chain: Chain, angles) -> np.ndarray:
    """(…, J, 4) joint-local rotations ``rest · R_a(θ₁) · …`` for DOF ``angles`` (…, D) radians."""
    angles = angle_batch(chain, angles)
    result = np.empty((*angles.shape[:-1], chain.joint_count, 4))
    for joint, names in enumerate(chain.joint_axes):
        dofs = chain.joint_dofs(joint)
        result[..., joint, :] = quat.multiply(chain.rest_rotations[joint], quat.from_euler(angles[..., dofs], names))
    return result
