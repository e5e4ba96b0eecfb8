"""Inverse kinematics, pure numpy: analytical limbs, Jacobian solvers and CCD.

Three families of solvers live here:

* **Analytical limbs** (:func:`solve_limb`, :func:`measure_swivel`,
  :func:`solve_two_bone`) for a 7-DOF arm or leg: a 3-DOF shoulder/hip, a
  1-DOF elbow/knee hinge and a 3-DOF wrist/ankle. The hinge angle follows
  from the law of cosines; the one undetermined DOF is an explicit **swivel
  angle**, the rotation of the elbow/knee about the root→goal axis, measured
  from the plane that contains that axis and a pole (reference) direction.
  Goals out of reach are clamped onto the reachable shell.
* **Jacobian solvers** (:func:`solve_jacobian`) for serial chains: Jacobian
  transpose, pseudo-inverse and damped least squares (via the SVD), with an
  optional null-space secondary task, position and orientation goals and
  per-DOF joint limits.
* **Quaternion CCD** (:func:`solve_ccd`) with orientation goals: each joint
  swings the end effector onto the goal direction, then twists about that
  direction to reduce the orientation error.

Conventions (those of :mod:`vrz_cli.core.quat`): quaternions are **x, y, z, w (w
last)**, rotations act on column vectors, angles are radians. Lengths are in
whatever unit the caller uses (metres in vrz); tolerances are relative to a
chain's reach, so nothing depends on the unit. "World" means the space the
caller's positions are given in (skel space for a :class:`Skeleton`).

Every solver is vectorised over a batch of goals: positions (..., 3) and
rotations (..., 4) of any leading shape (typically (F,) frames) are solved in
one call; Python loops run only over joints and iterations, never frames.

Modules: :mod:`.limb` (analytical limb and two-bone IK), :mod:`.chain`
(serial chains and their forward kinematics), :mod:`.jacobian` and
:mod:`.ccd` (the iterative solvers), :mod:`.solver` (what those two share:
result type, set-up, restarts). Vector helpers come from
:mod:`vrz_cli.core.vectors`, quaternions from :mod:`vrz_cli.core.quat`.
"""

from __future__ import annotations

from vrz_cli.core.ik.ccd import solve_ccd
from vrz_cli.core.ik.chain import Chain, ChainPose, chain_local_rotations, forward, limb_chain
from vrz_cli.core.ik.jacobian import JACOBIAN_METHODS, solve_jacobian
from vrz_cli.core.ik.limb import LimbSolution, TwoBoneSolution, measure_swivel, solve_limb, solve_two_bone
from vrz_cli.core.ik.solver import IKResult

__all__ = [
    "JACOBIAN_METHODS",
    "Chain",
    "ChainPose",
    "IKResult",
    "LimbSolution",
    "TwoBoneSolution",
    "chain_local_rotations",
    "forward",
    "limb_chain",
    "measure_swivel",
    "solve_ccd",
    "solve_jacobian",
    "solve_limb",
    "solve_two_bone",
]
