"""What the iterative solvers share: the result type, problem set-up, pose errors, stall kicks and restarts.

Goals are flattened to (N, ·) here and the result is reshaped to the goals'
leading shape. Errors are dimensionless: position error divided by the
chain's reach, rotation error as a rotation vector in radians.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vrz_cli.core import quat
from vrz_cli.core.ik._common import check_count, check_number, float_array, rotation_vector
from vrz_cli.core.ik.chain import Chain, angle_batch, chain_local_rotations, kinematics
from vrz_cli.errors import UsageError

__all__ = ["IKResult"]

# A solver step whose largest DOF change is below this (radians) has stalled.
STALLED_STEP = 1e-10
# A goal whose error has not dropped below this factor of its last
# reference for _RESTART_PATIENCE iterations counts as stuck.
_PROGRESS = 0.99
_RESTART_PATIENCE = 20
# Size of the deterministic perturbation that moves a stalled chain off a
# singular pose (radians per DOF).
_KICK_ANGLE = 0.1


@dataclass(frozen=True, eq=False)
class IKResult:
    """Result of an iterative solve; arrays have the goals' leading shape (…).

    * ``angles`` (…, D): DOF angles in radians (within the chain's limits).
    * ``local_rotations`` (…, J, 4): the matching joint-local rotations (x, y, z, w).
    * ``end_position`` (…, 3), ``end_rotation`` (…, 4): the end effector in world.
    * ``position_error`` (…): distance from the end effector to the goal, in
      the chain's length unit.
    * ``orientation_error`` (…): angle in radians between the end effector's
      and the goal's rotation (0 without an orientation goal).
    * ``iterations`` (…) int: iterations used (0 if the start already met the
      tolerance; the maximum when it did not converge).
    * ``converged`` (…) bool: ``position_error <= tolerance × reach`` and, with
      an orientation goal, ``orientation_error <= tolerance``.

    An unconverged goal returns the best pose seen (smallest weighted error).
    """

    angles: np.ndarray
    local_rotations: np.ndarray
    end_position: np.ndarray
    end_rotation: np.ndarray
    position_error: np.ndarray
    orientation_error: np.ndarray
    iterations: np.ndarray
    converged: np.ndarray


@dataclass(frozen=True, eq=False)
class Problem:
    shape: tuple[int, ...]
    goal_position: np.ndarray
    goal_rotation: np.ndarray | None
    initial_angles: np.ndarray


def make_problem(chain: Chain, goal_position, goal_rotation, initial_angles, tolerance, max_iterations) -> Problem:
    goal = float_array("goal_position", goal_position, 3)
    shapes = [goal.shape[:-1]]
    rotation = None
    if goal_rotation is not None:
        rotation = quat.normalize(float_array("goal_rotation", goal_rotation, 4))
        shapes.append(rotation.shape[:-1])
    angles = None
    if initial_angles is not None:
        angles = angle_batch(chain, initial_angles, "initial_angles")
        shapes.append(angles.shape[:-1])
    try:
        shape = np.broadcast_shapes(*shapes)
    except ValueError:
        raise UsageError(f"goal and initial-angle batch shapes do not broadcast: {shapes!r}") from None
    check_number("tolerance", tolerance, positive=True)
    check_count("max_iterations", max_iterations)
    count = int(np.prod(shape, dtype=np.int64))
    goal = np.broadcast_to(goal, (*shape, 3)).reshape(count, 3)
    if rotation is not None:
        rotation = np.broadcast_to(rotation, (*shape, 4)).reshape(count, 4)
    if angles is None:
        angles = np.broadcast_to(chain.rest_angles(), (count, chain.dof_count))
    else:
        angles = np.broadcast_to(angles, (*shape, chain.dof_count)).reshape(count, chain.dof_count)
    angles = np.clip(angles, chain.lower_limits, chain.upper_limits)
    return Problem(tuple(shape), goal, rotation, np.array(angles))


def pose_errors(chain, state, goal_position, goal_rotation, orientation_weight):
    """Dimensionless 3- or 6-D error (position / reach, weighted rotation vector) and both norms."""
    position_delta = goal_position - state.end_position
    position_error = np.linalg.norm(position_delta, axis=-1)
    if goal_rotation is None:
        return position_delta / chain.reach, position_error, np.zeros_like(position_error)
    rotation_delta = rotation_vector(quat.multiply(goal_rotation, quat.conjugate(state.end_rotation)))
    error = np.concatenate((position_delta / chain.reach, orientation_weight * rotation_delta), axis=-1)
    return error, position_error, np.linalg.norm(rotation_delta, axis=-1)


def _converged(chain, position_error, orientation_error, tolerance) -> np.ndarray:
    return (position_error <= tolerance * chain.reach) & (orientation_error <= tolerance)


def kick(chain: Chain, angles: np.ndarray) -> np.ndarray:
    """A deterministic nudge off a singular pose: each DOF moves towards the middle of its range.

    DOFs without finite limits alternate in sign so the chain bends rather
    than rotating rigidly.
    """
    lower, upper = chain.lower_limits, chain.upper_limits
    finite = np.isfinite(lower) & np.isfinite(upper)
    middle = np.where(finite, 0.5 * (np.where(finite, lower, 0.0) + np.where(finite, upper, 0.0)), 0.0)
    pattern = np.where(np.arange(chain.dof_count) % 2 == 0, 1.0, -1.0)
    direction = np.sign(middle - angles)
    direction = np.where(finite & (direction != 0.0), direction, pattern)
    size = np.minimum(_KICK_ANGLE, 0.25 * (upper - lower))
    return direction * size


def _restart_angles(chain: Chain, restart: int) -> np.ndarray:
    """The ``restart``-th restart pose (D,): uniform in the limits (±π where unlimited), fixed seed.

    The pose depends on the restart number only, not on the goal or the
    batch, so a goal's result does not depend on what it was batched with.
    """
    generator = np.random.default_rng(restart)
    lower = np.where(np.isfinite(chain.lower_limits), chain.lower_limits, -np.pi)
    upper = np.where(np.isfinite(chain.upper_limits), chain.upper_limits, np.pi)
    return lower + generator.random(chain.dof_count) * (upper - lower)


class Tracker:
    """Per-goal bookkeeping: active set, iterations, best pose, convergence, restarts."""

    def __init__(self, chain: Chain, problem: Problem, restarts: int):
        count = problem.initial_angles.shape[0]
        self.chain = chain
        self.angles = problem.initial_angles.copy()
        self.best_angles = self.angles.copy()
        self.best_cost = np.full(count, np.inf)
        self.iterations = np.zeros(count, dtype=np.int64)
        self.converged = np.zeros(count, dtype=bool)
        self.active = np.arange(count)
        self.restarts = restarts
        self.restarts_used = np.zeros(count, dtype=np.int64)
        self.progress_cost = np.full(count, np.inf)
        self.stale = np.zeros(count, dtype=np.int64)
        self._restart_poses: dict[int, np.ndarray] = {}

    def measure(self, problem: Problem, orientation_weight: float, tolerance: float):
        """FK and pose errors of the active goals, recorded with :meth:`update`.

        Returns ``(active, angles, goal_rotation, state, error, keep)`` for the
        goals that were active (``keep`` masks the ones still unconverged), or
        None when no goal is active.
        """
        active = self.active
        if active.size == 0:
            return None
        angles = self.angles[active]
        goal_rotation = None if problem.goal_rotation is None else problem.goal_rotation[active]
        state = kinematics(self.chain, angles)
        error, position_error, orientation_error = pose_errors(
            self.chain, state, problem.goal_position[active], goal_rotation, orientation_weight
        )
        keep = self.update(error, position_error, orientation_error, tolerance)
        return active, angles, goal_rotation, state, error, keep

    def update(self, error, position_error, orientation_error, tolerance) -> np.ndarray:
        """Record the active goals' errors; drop the converged ones. Returns the still-active mask."""
        active = self.active
        cost = np.sum(error * error, axis=-1)
        better = cost < self.best_cost[active]
        self.best_cost[active[better]] = cost[better]
        self.best_angles[active[better]] = self.angles[active[better]]
        progressed = cost < _PROGRESS * self.progress_cost[active]
        self.progress_cost[active[progressed]] = cost[progressed]
        self.stale[active] = np.where(progressed, 0, self.stale[active] + 1)
        done = _converged(self.chain, position_error, orientation_error, tolerance)
        self.converged[active[done]] = True
        self.best_angles[active[done]] = self.angles[active[done]]
        self.active = active[~done]
        return ~done

    def advance(self, active: np.ndarray, new_angles: np.ndarray) -> np.ndarray:
        """Store the next angles of ``active`` goals; goals stuck for too long restart.

        Returns the indices of the goals that restarted.
        """
        self.iterations[active] += 1
        stuck = (self.stale[active] >= _RESTART_PATIENCE) & (self.restarts_used[active] < self.restarts)
        if np.any(stuck):
            for restart in np.unique(self.restarts_used[active[stuck]]):
                chosen = stuck & (self.restarts_used[active] == restart)
                if int(restart) not in self._restart_poses:
                    self._restart_poses[int(restart)] = _restart_angles(self.chain, int(restart))
                new_angles[chosen] = self._restart_poses[int(restart)]
            goals = active[stuck]
            self.restarts_used[goals] += 1
            self.stale[goals] = 0
            self.progress_cost[goals] = np.inf
        self.angles[active] = new_angles
        return active[stuck]

    def result(self, problem: Problem, orientation_weight: float) -> IKResult:
        chain = self.chain
        state = kinematics(chain, self.best_angles)
        _, position_error, orientation_error = pose_errors(
            chain, state, problem.goal_position, problem.goal_rotation, orientation_weight
        )
        shape = problem.shape
        return IKResult(
            angles=self.best_angles.reshape(*shape, chain.dof_count),
            local_rotations=chain_local_rotations(chain, self.best_angles).reshape(*shape, chain.joint_count, 4),
            end_position=state.end_position.reshape(*shape, 3),
            end_rotation=state.end_rotation.reshape(*shape, 4),
            position_error=position_error.reshape(shape),
            orientation_error=orientation_error.reshape(shape),
            iterations=self.iterations.reshape(shape),
            converged=self.converged.reshape(shape),
        )
