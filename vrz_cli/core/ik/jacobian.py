"""Jacobian IK of serial chains: transpose, pseudo-inverse and damped least squares (SVD), with a null-space task.

See :func:`solve_jacobian`. Quaternions x, y, z, w; angles radians; goals
in the chain's world space.
"""

from __future__ import annotations

import logging

import numpy as np

from vrz_cli.core.ik._common import check_count, check_number
from vrz_cli.core.ik.chain import Chain, Kinematics, angle_batch
from vrz_cli.core.ik.solver import STALLED_STEP, IKResult, Tracker, kick, make_problem
from vrz_cli.core.vectors import cross
from vrz_cli.errors import UsageError

logger = logging.getLogger(__name__)

__all__ = ["JACOBIAN_METHODS", "solve_jacobian"]

JACOBIAN_METHODS = ("dls", "pinv", "transpose")
# Levenberg–Marquardt adaptation of the damping: the factor (times
# ``damping``) shrinks after a step that lowered the error and grows after
# one that raised it, within these bounds.
_DAMPING_DOWN = 0.5
_DAMPING_UP = 4.0
_MIN_DAMPING_FACTOR = 1e-4
_MAX_DAMPING_FACTOR = 1e4
# Largest dimensionless error the transpose method aims at in one step.
_TRANSPOSE_ERROR_CLAMP = 0.5


def _jacobian(chain: Chain, state: Kinematics, with_orientation: bool, orientation_weight: float) -> np.ndarray:
    """(N, 3 or 6, D) geometric Jacobian, position rows divided by the reach."""
    lever = state.end_position[:, None, :] - state.positions[:, chain.dof_joints]
    linear = cross(state.dof_axes, lever) / chain.reach
    if not with_orientation:
        return np.swapaxes(linear, 1, 2)
    return np.swapaxes(np.concatenate((linear, orientation_weight * state.dof_axes), axis=-1), 1, 2)


# Singular values below this fraction of the largest count as zero (pinv,
# null-space projector). The SVD comes from J Jᵀ, whose eigenvalues are σ²,
# so σ is resolved down to about √ε σ_max; this stays well above that.
_RANK_TOLERANCE = 1e-7


def _jacobian_step(method, jacobian, error, damping, gain, null_space_step):
    """One Δθ (N, D) of the given method; ``null_space_step`` (N, D) or None is projected.

    ``damping`` is λ (N,) for "dls". The SVD J = U Σ Vᵀ is taken from the
    eigen-decomposition J Jᵀ = U Σ² Uᵀ of the small (3×3 or 6×6) Gram matrix,
    with vᵢ = Jᵀ uᵢ / σᵢ, so no (D × D) matrix is formed.
    """
    jacobian_t = np.swapaxes(jacobian, 1, 2)
    if method == "transpose":
        gradient = np.einsum("ndm,nm->nd", jacobian_t, error)
        if gain is not None:
            return gain * gradient
        # Buss's step length: the α minimising |e − α J Jᵀ e| to first order.
        predicted = np.einsum("nmd,nd->nm", jacobian, gradient)
        denominator = np.sum(predicted * predicted, axis=-1)
        safe = np.where(denominator > 0.0, denominator, 1.0)
        alpha = np.where(denominator > 0.0, np.sum(error * predicted, axis=-1) / safe, 0.0)
        return alpha[:, None] * gradient
    squared, left = np.linalg.eigh(jacobian @ jacobian_t)
    squared = np.clip(squared, 0.0, None)
    significant = squared > (_RANK_TOLERANCE ** 2) * np.maximum(squared[:, -1:], 1e-300)
    projected = np.einsum("nmk,nm->nk", left, error)
    if method == "pinv":
        factors = np.where(significant, 1.0 / np.where(significant, squared, 1.0), 0.0)
    else:
        # Σ σᵢ/(σᵢ² + λ²) (uᵢᵀe) vᵢ = Σ (uᵢᵀe)/(σᵢ² + λ²) Jᵀuᵢ
        factors = 1.0 / (squared + (damping * damping)[:, None])
    step = np.einsum("ndm,nm->nd", jacobian_t, np.einsum("nmk,nk->nm", left, factors * projected))
    if null_space_step is not None:
        # (I − J⁺J) z: remove z's part in the row space of J, Σ vᵢ vᵢᵀ z.
        inverse = np.where(significant, 1.0 / np.where(significant, squared, 1.0), 0.0)
        row_part = np.einsum("nmk,nk->nm", left, inverse * np.einsum("nmk,nm->nk", left, np.einsum("nmd,nd->nm", jacobian, null_space_step)))
        step = step + null_space_step - np.einsum("ndm,nm->nd", jacobian_t, row_part)
    return step


def _limit_step(step: np.ndarray, max_step: float) -> np.ndarray:
    largest = np.max(np.abs(step), axis=-1, initial=0.0)
    scale = np.where(largest > max_step, max_step / np.where(largest > 0.0, largest, 1.0), 1.0)
    return step * scale[:, None]


def solve_jacobian(
    chain: Chain,
    goal_position,
    goal_rotation=None,
    *,
    method: str = "dls",
    initial_angles=None,
    damping: float = 0.1,
    adaptive_damping: bool = True,
    gain: float | None = None,
    orientation_weight: float = 1.0,
    null_space_target=None,
    null_space_gain: float = 0.1,
    max_step: float = 0.5,
    tolerance: float = 1e-4,
    max_iterations: int = 200,
    restarts: int = 0,
) -> IKResult:
    """Iterative Jacobian IK of a serial chain, batched over goals.

    ``goal_position`` (…, 3) world; ``goal_rotation`` (…, 4, x y z w) world,
    optional, for the end effector's rotation. Each iteration linearises the
    end effector's pose in the DOF angles (geometric Jacobian, columns
    ``aᵢ × (p_end − pᵢ)`` and ``aᵢ`` for world DOF axis ``aᵢ`` at pivot ``pᵢ``)
    and steps the angles by Δθ:

    * ``"transpose"``: Δθ = α Jᵀ e with the gain α = ``gain``, or Buss's
      optimal α = ⟨e, J Jᵀ e⟩ / |J Jᵀ e|² when ``gain`` is None; e is
      clamped to length 0.5 first (Buss's target clamping);
    * ``"pinv"``: Δθ = J⁺ e = Σ (uᵢᵀ e)/σᵢ vᵢ (σᵢ below 10⁻⁷ σ_max dropped);
    * ``"dls"``: Δθ = Σ σᵢ/(σᵢ² + λ²) (uᵢᵀ e) vᵢ, equal to
      Jᵀ (J Jᵀ + λ² I)⁻¹ e. λ = ``damping``; with ``adaptive_damping``
      (default) λ starts at ``damping`` and adapts per goal as in
      Levenberg–Marquardt: halved after a step that lowered the error,
      quadrupled (and the step taken back) after one that raised it. Near a
      reachable goal the steps become nearly undamped and converge fast; an
      unreachable goal gets damped gradient steps that stretch the chain
      towards it without oscillating.

    The SVD J = U Σ Vᵀ comes from the eigen-decomposition of J Jᵀ (3×3 or
    6×6). The error e stacks the position error divided by the chain's reach
    and, with a rotation goal, ``orientation_weight`` × the rotation vector
    (axis × angle, radians) of ``q_goal · q_end⁻¹`` from the quaternion
    logarithm; J is scaled the same way, so ``damping`` is dimensionless.

    ``null_space_target`` (D,) or (…, D) radians adds the secondary task
    (I − J⁺J) z with z = ``null_space_gain`` (target − θ), e.g. a
    comfortable pose to stay near; only for "pinv" and "dls". It acts while
    the solver iterates (until the goal is met). With it, adaptive damping
    keeps every step (a null-space motion raises the error at second order
    on purpose) and scales z down while the damping is raised.

    **Joint limits** are limit-aware: DOFs sitting at a limit that the step
    would push further out are dropped from the Jacobian and the step is
    recomputed; the result is then clamped per DOF, so every returned angle
    lies within the limits. Steps are scaled so that no DOF moves more than
    ``max_step`` radians. A stalled solve (zero step, e.g. a straight chain
    whose goal lies along it) is nudged off the singular pose
    deterministically. With ``restarts`` > 0, a goal whose error has not
    dropped by 1 % in 20 iterations (a local minimum, typically against
    joint limits) restarts from a fixed pseudo-random pose within the
    limits, up to ``restarts`` times; iterations count across restarts.

    Starts from ``initial_angles`` (D,)/(…, D) or the rest pose; stops per goal
    when the position error is at most ``tolerance`` × reach and the
    orientation error at most ``tolerance`` radians, or after
    ``max_iterations``. Returns an :class:`IKResult`; same inputs give
    bit-identical results.
    """
    if method not in JACOBIAN_METHODS:
        raise UsageError(f"method must be one of {JACOBIAN_METHODS!r}, got {method!r}")
    damping = check_number("damping", damping, positive=True)
    orientation_weight = check_number("orientation_weight", orientation_weight, positive=True)
    null_space_gain = check_number("null_space_gain", null_space_gain)
    max_step = check_number("max_step", max_step, positive=True)
    restarts = check_count("restarts", restarts)
    if gain is not None:
        gain = check_number("gain", gain, positive=True)
    if null_space_target is not None and method == "transpose":
        raise UsageError(f"null_space_target needs method 'pinv' or 'dls', got {method!r}")
    problem = make_problem(chain, goal_position, goal_rotation, initial_angles, tolerance, max_iterations)
    count = problem.initial_angles.shape[0]
    target = None
    if null_space_target is not None:
        target = angle_batch(chain, null_space_target, "null_space_target")
        try:
            target = np.broadcast_to(target, (*problem.shape, chain.dof_count)).reshape(count, chain.dof_count)
        except ValueError:
            raise UsageError(f"null_space_target of shape {target.shape!r} does not match the goals {problem.shape!r}") from None
    with_orientation = problem.goal_rotation is not None
    lower, upper = chain.lower_limits, chain.upper_limits
    tracker = Tracker(chain, problem, restarts)
    error_size = 6 if with_orientation else 3
    damping_factor = np.ones(count)
    previous_cost = np.full(count, np.inf)
    previous_angles = np.zeros((count, chain.dof_count))
    previous_error = np.zeros((count, error_size))
    previous_jacobian = np.zeros((count, error_size, chain.dof_count))
    for iteration in range(max_iterations + 1):
        measured = tracker.measure(problem, orientation_weight, tolerance)
        if measured is None:
            break
        active, angles, _, state, error, keep = measured
        if iteration == max_iterations or not np.any(keep):
            break
        active, angles, error = active[keep], angles[keep], error[keep]
        jacobian = _jacobian(chain, state, with_orientation, orientation_weight)[keep]
        damping_per_goal = None
        if method == "dls":
            if adaptive_damping:
                # Levenberg–Marquardt: a step that raised the error is taken
                # back and retried with more damping; a good one lowers it.
                cost = np.sum(error * error, axis=-1)
                worse = cost > previous_cost[active]
                if target is None:
                    retry = active[worse]
                    angles, error, jacobian = angles.copy(), error.copy(), jacobian.copy()
                    angles[worse], error[worse] = previous_angles[retry], previous_error[retry]
                    jacobian[worse] = previous_jacobian[retry]
                    accepted = active[~worse]
                    previous_angles[accepted], previous_error[accepted] = angles[~worse], error[~worse]
                    previous_jacobian[accepted] = jacobian[~worse]
                    previous_cost[accepted] = cost[~worse]
                else:
                    # A null-space motion raises the error at second order
                    # on purpose; taking it back would freeze it, so steps
                    # are kept and only the damping adapts.
                    previous_cost[active] = cost
                factor = np.where(worse, np.minimum(damping_factor[active] * _DAMPING_UP, _MAX_DAMPING_FACTOR),
                                  np.maximum(damping_factor[active] * _DAMPING_DOWN, _MIN_DAMPING_FACTOR))
                damping_factor[active] = factor
                damping_per_goal = damping * factor
            else:
                damping_per_goal = np.full(len(active), damping)
        null_step = None
        if target is not None:
            null_step = null_space_gain * (target[active] - angles)
            if damping_per_goal is not None and adaptive_damping:
                # The secondary motion is only first-order free; when steps
                # keep failing it shrinks with the growing damping.
                null_step *= np.minimum(1.0, 1.0 / damping_factor[active])[:, None]
        if method == "transpose":
            # Buss's target clamping: aim at most a fixed distance along the
            # error, so a far or unreachable goal does not make the
            # gradient step overshoot and oscillate.
            size = np.sqrt(np.sum(error * error, axis=-1))
            error = error * np.minimum(1.0, _TRANSPOSE_ERROR_CLAMP / np.maximum(size, 1e-300))[:, None]
        step = _jacobian_step(method, jacobian, error, damping_per_goal, gain, null_step)
        free = np.ones(angles.shape, dtype=bool)
        redo = np.arange(len(active))
        for _ in range(3):
            # DOFs at a limit that the step pushes outwards leave the
            # Jacobian; only the goals where that happens are recomputed.
            outwards = ((angles[redo] <= lower) & (step[redo] < 0.0)) | ((angles[redo] >= upper) & (step[redo] > 0.0))
            blocked = free[redo] & outwards
            hit = np.any(blocked, axis=-1)
            if not np.any(hit):
                break
            redo = redo[hit]
            free[redo] &= ~blocked[hit]
            mask = free[redo]
            step[redo] = _jacobian_step(
                method, jacobian[redo] * mask[:, None, :], error[redo],
                None if damping_per_goal is None else damping_per_goal[redo], gain,
                None if null_step is None else null_step[redo] * mask,
            )
        step = _limit_step(step * free, max_step)
        stalled = np.max(np.abs(step), axis=-1, initial=0.0) < STALLED_STEP
        if np.any(stalled):
            step[stalled] = kick(chain, angles[stalled])
            # A nudge or a restart may raise the error; it is not a step to take back.
            previous_cost[active[stalled]] = np.inf
        restarted = tracker.advance(active, np.clip(angles + step, lower, upper))
        previous_cost[restarted] = np.inf
        damping_factor[restarted] = 1.0
    result = tracker.result(problem, orientation_weight)
    logger.debug("solve_jacobian %s: %d of %d goals converged", method, int(result.converged.sum()), count)
    return result
