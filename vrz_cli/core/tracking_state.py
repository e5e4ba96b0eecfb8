"""The tracker's state machine, one sample and one joint at a time, in plain Python floats.

The τ test of one sensor sample (:func:`accept_sample`, updating the last
accepted sample s̃^λ and its time t^λ) and one frame of one joint
(:func:`joint_step`: the ρ speed limit, or the critically damped offset with
velocity-aware holds), as :mod:`vrz_cli.core.tracking` describes them; with
the scalar quaternion arithmetic they need. :class:`vrz_cli.core.tracking.LiveTracker`
runs them every frame, :func:`vrz_cli.core.tracking_batch.track` only around events.

Quaternions are tuples (x, y, z, w), unit, Hamilton products in vrz's
convention (:mod:`vrz_cli.core.quat`: ``mul(a, b)`` applies ``b`` first).
Angles are in radians, times and ``dt`` in seconds, rotation vectors
angle · axis (rad).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from vrz_cli.core.quat import multiply_components

if TYPE_CHECKING:
    from vrz_cli.core.tracking import TrackerOptions

SETTLED_ANGLE = 1e-3   # rad: a damped offset below this is dropped (a 0.06° step, below the sensors' noise)
SETTLED_SPEED = 1e-2   # rad/s
_SNAP_ANGLE = math.radians(0.5)   # a damped-mode discontinuity below this is taken at once


# -- scalar quaternion helpers (tuples x, y, z, w): the live engine's and the event loop's arithmetic ------------
mul = multiply_components


def conj(a):
    return (-a[0], -a[1], -a[2], a[3])


def _angle(a, b):
    """Rotation angle between unit quaternions, as :func:`vrz_cli.core.tracking.rotation_angle`."""
    x, y, z, w = mul(conj(a), b)
    return 2.0 * math.atan2(math.sqrt(x * x + y * y + z * z), abs(w))


def _within(a, b, limit: float) -> bool:
    """Whether the rotation angle between unit quaternions is below ``limit``: |a · b| > cos(limit / 2)."""
    dot = abs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3])
    return dot > math.cos(min(limit, math.pi) * 0.5)


def _slerp(a, b, t):
    dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
    if dot < 0.0:
        b, dot = (-b[0], -b[1], -b[2], -b[3]), -dot
    theta = math.acos(min(1.0, dot))
    sin_theta = math.sin(theta)
    if sin_theta < 1e-6:
        wa, wb = 1.0 - t, t
    else:
        wa, wb = math.sin((1.0 - t) * theta) / sin_theta, math.sin(t * theta) / sin_theta
    q = (wa * a[0] + wb * b[0], wa * a[1] + wb * b[1], wa * a[2] + wb * b[2], wa * a[3] + wb * b[3])
    n = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    return (q[0] / n, q[1] / n, q[2] / n, q[3] / n)


def _rotvec(q):
    """Rotation vector (angle · axis, rad) of a unit quaternion, the shorter way."""
    x, y, z, w = q
    if w < 0.0:
        x, y, z, w = -x, -y, -z, -w
    s = math.sqrt(x * x + y * y + z * z)
    if s < 1e-15:
        return [2.0 * x, 2.0 * y, 2.0 * z]
    k = 2.0 * math.atan2(s, w) / s
    return [x * k, y * k, z * k]


def _exp(v):
    angle = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    if angle < 1e-15:
        return (0.5 * v[0], 0.5 * v[1], 0.5 * v[2], 1.0)
    s = math.sin(0.5 * angle) / angle
    return (v[0] * s, v[1] * s, v[2] * s, math.cos(0.5 * angle))


def blend(quaternions):
    """Normalised mean of unit quaternions, each aligned to the first's hemisphere."""
    first = quaternions[0]
    if len(quaternions) == 1:
        return first
    sx, sy, sz, sw = first
    for q in quaternions[1:]:
        sign = 1.0 if q[0] * first[0] + q[1] * first[1] + q[2] * first[2] + q[3] * first[3] >= 0.0 else -1.0
        sx += sign * q[0]
        sy += sign * q[1]
        sz += sign * q[2]
        sw += sign * q[3]
    n = math.sqrt(sx * sx + sy * sy + sz * sz + sw * sw)
    return (sx / n, sy / n, sz / n, sw / n)


# -- the state machine, one step ---------------------------------------------------------------------------------
@dataclass
class SensorState:
    reference: tuple
    reference_time: float
    previous: tuple
    previous_time: float
    previous_valid: bool = True
    run: int = 0


def accept_sample(state: SensorState, sample, time: float, valid: bool, options: TrackerOptions) -> bool:
    """The τ test of one sample (updating s̃^λ, t^λ when it passes)."""
    if not valid:
        state.previous_valid = False
        state.run = 0
        return False
    if not options.robust:
        state.reference, state.reference_time = sample, time
        return True
    accepted = _within(sample, state.reference, options.tau0 + (time - state.reference_time) * options.tau_rate)
    if options.reacquire_frames:
        if state.previous is state.reference:
            # The previous sample was the accepted one: the same test, already made.
            consistent = state.previous_valid and accepted
        else:
            consistent = (state.previous_valid and
                          _within(sample, state.previous, options.tau0 + (time - state.previous_time) * options.tau_rate))
        state.run = state.run + 1 if consistent else 1
        if not accepted and state.run >= options.reacquire_frames:
            accepted = True
    state.previous, state.previous_time, state.previous_valid = sample, time, True
    if accepted:
        state.reference, state.reference_time = sample, time
    return accepted


@dataclass
class JointState:
    out: tuple
    members: int
    recovering: bool = False
    pending: bool = False
    last_target: tuple | None = None
    velocity: list = field(default_factory=lambda: [0.0, 0.0, 0.0])
    before: tuple | None = None
    before_dt: float = 0.0
    holding: bool = False
    offset: list = field(default_factory=lambda: [0.0, 0.0, 0.0])
    speed: list = field(default_factory=lambda: [0.0, 0.0, 0.0])

    @property
    def settled(self) -> bool:
        return not (self.recovering or self.pending)


def joint_step(state: JointState, members: int, target, dt: float, options: TrackerOptions):
    """One frame of one joint: its new rotation (in its state space) and whether it was held."""
    if options.recovery == "damped" and options.robust:
        if members:
            state.before, state.before_dt, state.holding = state.out, dt, False
        elif not state.holding:
            # The speed at the start of a hold: the last frame's turn (kept lazily, it is rarely needed).
            state.holding = True
            state.velocity = [0.0, 0.0, 0.0]
            if state.before is not None and state.before_dt > 0.0:
                change = _rotvec(mul(state.out, conj(state.before)))
                rate = 1.0 / state.before_dt
                state.velocity = [change[0] * rate, change[1] * rate, change[2] * rate]
    return _joint_move(state, members, target, dt, options)


def _joint_move(state: JointState, members: int, target, dt: float, options: TrackerOptions):
    if members == 0:
        state.pending = True
        state.members = 0
        state.last_target = None
        if options.recovery == "damped" and options.robust:
            # Velocity-aware hold: the joint goes on turning as it did, the speed decaying with
            # recovery_time, so less is left to catch up when the sensor returns.
            decay = math.exp(-dt / options.recovery_time)
            v = state.velocity
            v[0], v[1], v[2] = v[0] * decay, v[1] * decay, v[2] * decay
            state.out = mul(_exp([v[0] * dt, v[1] * dt, v[2] * dt]), state.out)
        return state.out, True
    if members != state.members:
        state.pending = True
        state.members = members
    if options.recovery == "damped" and options.robust:
        # Velocity-aware: a target that turns faster than jump_limit per 1/60 s is a discontinuity too
        # (a biased sample that passed the τ test, its end): absorbed into the offset, not shown.
        if state.last_target is not None and not _within(target, state.last_target, options.jump_limit * dt * 60.0):
            state.pending = True
        state.last_target = target
    if not (state.pending or state.recovering) or options.recovery == "none" or not options.robust:
        state.pending = state.recovering = False
        state.out = target
        return target, False
    if options.recovery == "rho":
        state.pending = False
        deviation = _angle(state.out, target)
        if deviation > options.rho:
            state.out = _slerp(state.out, target, options.rho / deviation)
            state.recovering = True
        else:
            state.out = target
            state.recovering = False
        return state.out, False
    # damped: output = exp(offset) · target, the offset decaying critically damped
    if state.pending:
        state.offset = _rotvec(mul(state.out, conj(target)))
        state.pending = False
        if not state.recovering:
            x = state.offset
            if x[0] * x[0] + x[1] * x[1] + x[2] * x[2] < _SNAP_ANGLE ** 2:
                # A step this small (a redundant sensor joining the blend) is taken at once: no recovery.
                state.offset = [0.0, 0.0, 0.0]
                state.out = target
                return target, False
            state.speed = [0.0, 0.0, 0.0]
    omega = 1.0 / options.recovery_time
    decay = math.exp(-omega * dt)
    x, v = state.offset, state.speed
    for axis in range(3):
        kick = (v[axis] + omega * x[axis]) * dt
        x[axis], v[axis] = (x[axis] + kick) * decay, (v[axis] - omega * kick) * decay
    if (x[0] * x[0] + x[1] * x[1] + x[2] * x[2] < SETTLED_ANGLE ** 2
            and v[0] * v[0] + v[1] * v[1] + v[2] * v[2] < SETTLED_SPEED ** 2):
        state.recovering = False
        state.offset, state.speed = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
        state.out = target
    else:
        state.recovering = True
        state.out = mul(_exp(x), target)
    return state.out, False
