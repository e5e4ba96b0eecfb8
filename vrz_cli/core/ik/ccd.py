"""Quaternion cyclic coordinate descent (CCD) with position and orientation goals.

See :func:`solve_ccd`. Quaternions x, y, z, w; angles radians; goals in the
chain's world space.
"""

from __future__ import annotations

import logging

import numpy as np

from vrz_cli.core import quat
from vrz_cli.core.ik._common import AXIS_INDEX, DEGENERATE, UNIT_AXES, check_count, compose_axes, rotation_vector, twist_angle
from vrz_cli.core.ik.chain import Chain
from vrz_cli.core.ik.solver import STALLED_STEP, IKResult, Tracker, kick, make_problem
from vrz_cli.core.vectors import cross, dot, reject, unit

logger = logging.getLogger(__name__)

__all__ = ["solve_ccd"]


def _joint_angles_from_rotation(rotation: np.ndarray, axes: str) -> np.ndarray:
    """DOF angles (N, k) whose product ``R_a(θ₁) R_b(θ₂) …`` best matches unit quaternions (N, 4).

    Three axes: exact Euler decomposition (middle angle in [-π/2, π/2]). Two
    axes: the Euler decomposition with the missing axis last, which is then
    dropped. One axis: the twist about it.
    """
    if len(axes) == 3:
        return quat.to_euler(rotation, axes)
    if len(axes) == 2:
        missing = next(name for name in "XYZ" if name not in axes)
        return quat.to_euler(rotation, axes + missing)[:, :2]
    return twist_angle(rotation, UNIT_AXES[AXIS_INDEX[axes]])[:, None]


def _reach_hinge_angles(axis, pivot, anchor, end_position, goal_position, current, lower, upper, degenerate):
    """Hinge angles (N,) setting ``|end − anchor|`` to ``|goal − anchor|``, and where that is defined (N,) bool.

    Turning the hinge (unit world ``axis`` at ``pivot``) by t moves the end
    effector to ``pivot + R(t) v``, so ``|end − anchor|²`` is
    ``|a|² + |v|² + 2 (A + B cos t + C sin t)`` with ``a = pivot − anchor``.
    Of the two solutions the one within the limits that fits best, then the
    smaller turn, wins; an unattainable distance gets the closest one.
    """
    lever = end_position - pivot
    offset = pivot - anchor
    along = dot(lever, axis)[:, None] * axis
    radial = lever - along
    constant = dot(offset, along)
    cosine = dot(offset, radial)
    sine = dot(offset, cross(axis, radial))
    wanted = 0.5 * (dot(goal_position - anchor, goal_position - anchor) - dot(offset, offset) - dot(lever, lever))
    amplitude = np.hypot(cosine, sine)
    settable = amplitude > degenerate * degenerate
    safe_amplitude = np.where(settable, amplitude, 1.0)
    phase = np.arctan2(sine, cosine)
    spread = np.arccos(np.clip((wanted - constant) / safe_amplitude, -1.0, 1.0))
    best = None
    for candidate in (current + quat.wrap_angle(phase + spread), current + quat.wrap_angle(phase - spread)):
        candidate = np.clip(candidate, lower, upper)
        turn = candidate - current
        misfit = np.abs(constant + cosine * np.cos(turn) + sine * np.sin(turn) - wanted)
        if best is None:
            best = (candidate, misfit, np.abs(turn))
            continue
        better = (misfit < best[1] - 1e-15) | ((np.abs(misfit - best[1]) <= 1e-15) & (np.abs(turn) < best[2]))
        best = (np.where(better, candidate, best[0]), np.where(better, misfit, best[1]), np.where(better, np.abs(turn), best[2]))
    return best[0], settable


def solve_ccd(
    chain: Chain,
    goal_position,
    goal_rotation=None,
    *,
    initial_angles=None,
    wrist_orients: bool = True,
    hinge_sets_reach: bool = True,
    tolerance: float = 1e-4,
    max_iterations: int = 200,
    restarts: int = 0,
) -> IKResult:
    """Quaternion cyclic coordinate descent with position and orientation goals, batched.

    Each iteration visits the joints from the end effector to the root. At
    joint j (world position pⱼ), with n_c = p_end − pⱼ and n_d = p_goal − pⱼ:

    1. swing: rotate by the shortest arc taking n_c onto n_d (axis n_c × n_d,
       angle between them);
    2. twist (with ``goal_rotation``): rotate about the joint→end axis (n_c
       carried by the swing) by the projection onto it of the rotation vector
       of q_d · q_c⁻¹ (2 log, radians), q_d the goal rotation and q_c the end
       effector's rotation after the swing. The twist leaves the end
       effector where the swing put it.

    Swing and twist alone cannot remove an orientation error about the axis
    perpendicular to both twist axes once the position is reached, so with
    ``wrist_orients`` (default) the joint nearest the end effector that has
    three DOFs (the wrist/ankle) instead turns the end effector fully onto
    the goal rotation; the joints above it then place it. A joint whose end
    effector sits on it (n_c = 0) does the same.

    The joint's new local rotation is projected onto its DOFs (Euler angles
    in its axis order, middle angle in [-π/2, π/2]; see :class:`Chain`) and
    clamped to the limits. A 1-DOF hinge takes the angle that best aligns
    n_c with n_d in the plane perpendicular to its axis. With
    ``hinge_sets_reach`` (default), a hinge hanging off a 3-DOF joint (an
    elbow or knee below its shoulder or hip) instead takes the angle, within
    its limits, that makes the distance from that joint to the end effector
    equal to its distance to the goal (the law-of-cosines step of the
    analytical limb); the ball joint then aims. Plain direction alignment
    often locks a one-sided elbow at its limit. Goals (…, 3)/(…, 4)
    in world, quaternions x, y, z, w; tolerance, stall handling, restarts and
    result as for :func:`solve_jacobian`.
    """
    restarts = check_count("restarts", restarts)
    problem = make_problem(chain, goal_position, goal_rotation, initial_angles, tolerance, max_iterations)
    lower, upper = chain.lower_limits, chain.upper_limits
    tracker = Tracker(chain, problem, restarts)
    joint_dofs = [chain.joint_dofs(joint) for joint in range(chain.joint_count)]
    ball_joints = [joint for joint, names in enumerate(chain.joint_axes) if len(names) == 3]
    orienting_joint = ball_joints[-1] if (wrist_orients and ball_joints and problem.goal_rotation is not None) else -1
    reach_hinges = {
        joint for joint, names in enumerate(chain.joint_axes)
        if hinge_sets_reach and len(names) == 1 and joint > 0 and len(chain.joint_axes[joint - 1]) == 3
    }
    degenerate = DEGENERATE * chain.reach
    for iteration in range(max_iterations + 1):
        measured = tracker.measure(problem, 1.0, tolerance)
        if measured is None:
            break
        active, angles, goal_rotation, state, _, keep = measured
        if iteration == max_iterations or not np.any(keep):
            break
        active, angles = active[keep], angles[keep].copy()
        goal_position = problem.goal_position[active]
        goal_rotation = None if goal_rotation is None else goal_rotation[keep]
        positions, rotations = state.positions[keep], state.rotations[keep]
        end_position, end_rotation = state.end_position[keep], state.end_rotation[keep]
        # Each joint's DOF frame (parent world rotation · rest), all joints at once.
        parents = np.concatenate((np.broadcast_to(chain.base_rotation, (len(active), 1, 4)), rotations[:, :-1]), axis=1)
        frames = quat.multiply(parents, chain.rest_rotations)
        start_angles = angles.copy()
        # Joints above j do not move while j is adjusted, so their frames
        # from this iteration's FK stay valid; the end effector is carried
        # along rigidly by each joint's realised rotation.
        for joint in reversed(range(chain.joint_count)):
            dofs = joint_dofs[joint]
            if dofs.size == 0:
                continue
            axes = chain.joint_axes[joint]
            pivot = positions[:, joint]
            frame = frames[:, joint]
            old_world = rotations[:, joint]
            current_arm = end_position - pivot
            wanted_arm = goal_position - pivot
            current_length = np.linalg.norm(current_arm, axis=-1)
            if len(axes) == 1:
                axis = quat.rotate(frame, UNIT_AXES[AXIS_INDEX[axes]])
                current_flat = reject(current_arm, axis)
                wanted_flat = reject(wanted_arm, axis)
                turn = np.arctan2(dot(axis, cross(current_flat, wanted_flat)), dot(current_flat, wanted_flat))
                flat_length = np.minimum(np.linalg.norm(current_flat, axis=-1), np.linalg.norm(wanted_flat, axis=-1))
                flat = flat_length <= degenerate
                if goal_rotation is None:
                    turn = np.where(flat, 0.0, turn)
                else:
                    spin = dot(rotation_vector(quat.multiply(goal_rotation, quat.conjugate(end_rotation))), axis)
                    turn = np.where(current_length <= degenerate, spin, np.where(flat, 0.0, turn))
                new_angles = angles[:, dofs] + turn[:, None]
                if joint in reach_hinges:
                    reach_angles, settable = _reach_hinge_angles(
                        axis, pivot, positions[:, joint - 1], end_position, goal_position, angles[:, dofs[0]],
                        float(lower[dofs[0]]), float(upper[dofs[0]]), degenerate,
                    )
                    new_angles = np.where(settable[:, None], reach_angles[:, None], new_angles)
            else:
                if joint == orienting_joint:
                    delta = quat.multiply(goal_rotation, quat.conjugate(end_rotation))
                else:
                    swing = quat.between_vectors(current_arm, wanted_arm)
                    short = (current_length <= degenerate) | (np.linalg.norm(wanted_arm, axis=-1) <= degenerate)
                    delta = np.where(short[:, None], quat.IDENTITY, swing)
                    if goal_rotation is not None:
                        swung = quat.multiply(delta, end_rotation)
                        rotation_error = rotation_vector(quat.multiply(goal_rotation, quat.conjugate(swung)))
                        twist_axis = unit(quat.rotate(delta, current_arm))[0]
                        twist = quat.from_axis_angle(twist_axis, dot(rotation_error, twist_axis))
                        delta = quat.multiply(twist, delta)
                        on_joint = current_length <= degenerate
                        if np.any(on_joint):
                            delta[on_joint] = quat.multiply(goal_rotation[on_joint], quat.conjugate(end_rotation[on_joint]))
                wanted_local = quat.multiply(quat.conjugate(frame), quat.multiply(delta, old_world))
                decomposed = _joint_angles_from_rotation(quat.normalize(wanted_local), axes)
                # Each DOF is 2π-periodic: take the representative nearest the current angle.
                new_angles = angles[:, dofs] + quat.wrap_angle(decomposed - angles[:, dofs])
            new_angles = np.clip(new_angles, lower[dofs], upper[dofs])
            angles[:, dofs] = new_angles
            new_world = quat.normalize(compose_axes(frame, axes, new_angles))
            realised = quat.multiply(new_world, quat.conjugate(old_world))
            end_position = pivot + quat.rotate(realised, end_position - pivot)
            end_rotation = quat.normalize(quat.multiply(realised, end_rotation))
        stalled = np.max(np.abs(angles - start_angles), axis=-1, initial=0.0) < STALLED_STEP
        if np.any(stalled):
            angles[stalled] = np.clip(angles[stalled] + kick(chain, angles[stalled]), lower, upper)
        tracker.advance(active, angles)
    result = tracker.result(problem, 1.0)
    logger.debug("solve_ccd: %d of %d goals converged", int(result.converged.sum()), result.converged.size)
    return result
