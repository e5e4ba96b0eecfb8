"""The batch engine of :mod:`vrz_cli.core.tracking`: many frames at once, numpy where the state machine allows.

A joint's frames are *fast* when it uses the same sensors as in the frame
before, none rejected by τ, its target does not jump (damped mode) and the
joint is settled: there the output is the mapping itself, three quaternion
products over all frames. Everywhere else the scalar state machine of
:mod:`vrz_cli.core.tracking` steps frame by frame, except that runs of held
frames, damped runs without new discontinuities and the τ searches after a
rejection are evaluated at once. A Python loop remains for the ρ catch-up:
each of its frames depends on the previous output. The results equal
:class:`~vrz_cli.core.tracking.LiveTracker`'s (tests/core/test_tracking.py).
"""

from __future__ import annotations

import math

import numpy as np

from vrz_cli.core import quat
from vrz_cli.core.tracking import (INVALID, UNSTABLE, VALID, Calibration, TrackerOptions, TrackingResult, TrackingRig,
                                   _initial_output)
from vrz_cli.core.tracking_state import SETTLED_ANGLE, SETTLED_SPEED, JointState, conj, joint_step, mul
from vrz_cli.errors import UsageError

__all__ = ["track"]

_SEARCH_WINDOW = 16     # frames examined at first when looking for the end of a rejection (doubling)
_DAMP_MIN = 16          # shortest damped run evaluated in closed form; shorter ones are stepped
_DAMP_RUN = 64          # longest piece of a damped run evaluated at once


# The batch engine stores quaternions component-major, (4, F): each component a contiguous row, which makes
# the Hamilton products several times faster than on the strided (F, 4) layout.
def _cmul(a, b):
    """:func:`vrz_cli.core.tracking_state.mul` of component-major quaternions (4, …), as one array."""
    return np.array(mul(a, b))


def _cconj(a):
    return np.array(conj(a))


def _cwithin(a, b, limit):
    """Component-major :func:`_within`: rotation angle between ``a`` and ``b`` below ``limit`` (arrays)."""
    dot = np.abs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3])
    return dot > np.cos(np.minimum(limit, math.pi) * 0.5)


def _accepted_frames(times, samples, valid, calibration_sample, calibration_time, options: TrackerOptions):
    """Per frame, whether one sensor's sample (``samples`` (4, F)) passes the τ test (numpy; a loop over rejections only)."""
    frames = len(times)
    if not options.robust:
        return valid.copy()
    previous = np.concatenate((calibration_sample[:, None], samples[:, :-1]), axis=1)
    previous_times = np.concatenate(([calibration_time], times[:-1]))
    previous_valid = np.concatenate(([True], valid[:-1]))
    consecutive = valid & previous_valid & (
        _cwithin(previous, samples, options.tau0 + (times - previous_times) * options.tau_rate))
    run = None
    if options.reacquire_frames:
        # run[f]: frames of mutually consistent valid samples ending at f (0 when invalid). A frame that breaks
        # the run is never preceded by an invalid one inside it, so run = frames since the last break, inclusive.
        index = np.arange(frames)
        last_break = np.maximum.accumulate(np.where(~consecutive, index, -1))
        run = np.where(valid, np.where(last_break >= 0, index - last_break + 1, index + 1), 0)
    accepted = consecutive.copy()
    breaks = np.flatnonzero(~consecutive)
    frame = 0
    while True:
        position = int(np.searchsorted(breaks, frame))
        if position >= breaks.size:
            break
        rejected = int(breaks[position])
        if rejected == 0:
            reference, reference_time = calibration_sample, calibration_time
        else:
            reference, reference_time = samples[:, rejected - 1], times[rejected - 1]
        found = -1
        start = rejected
        width = _SEARCH_WINDOW
        while start < frames and found < 0:
            stop = min(frames, start + width)
            width *= 2
            window = slice(start, stop)
            ok = valid[window] & _cwithin(reference, samples[:, window],
                                          options.tau0 + (times[window] - reference_time) * options.tau_rate)
            if run is not None:
                ok |= valid[window] & (run[window] >= options.reacquire_frames)
            hits = np.flatnonzero(ok)
            if hits.size:
                found = start + int(hits[0])
            start = stop
        if found < 0:
            accepted[rejected:] = False
            break
        accepted[rejected:found] = False
        accepted[found] = True
        frame = found + 1
        if frame >= frames:
            break
    return accepted


def _world_estimates(calibration: Calibration, samples: np.ndarray, sensor: int) -> np.ndarray:
    """(4, F) joint global rotations from one sensor's (4, F) samples."""
    left, right = calibration.left[sensor], calibration.right[sensor]
    result = samples if np.array_equal(left, quat.IDENTITY) else _cmul(left, samples)
    return result if np.array_equal(right, quat.IDENTITY) else _cmul(result, right)


def _blend_frames(candidates: np.ndarray, accepted: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per frame, the blend of the accepted candidates (K, 4, F) as :func:`_blend`, and the member bit mask."""
    count = candidates.shape[0]
    weights = 1 << np.arange(count)
    members = (accepted.T.astype(np.int64) * weights).sum(axis=1)
    if count == 1:
        return candidates[0], members
    first = np.argmax(accepted, axis=0)
    reference = candidates[count - 1].copy()
    for k in range(count - 2, -1, -1):
        reference = np.where(first == k, candidates[k], reference)
    total = np.zeros_like(reference)
    for k in range(count):
        sign = np.where(np.sum(candidates[k] * reference, axis=0) >= 0.0, 1.0, -1.0)
        # The first accepted candidate enters unsigned, the others aligned to it, as in _blend.
        total += np.where(accepted[k], sign * candidates[k], 0.0)
    norm = np.sqrt(np.sum(total * total, axis=0))
    return total / np.where(norm > 0.0, norm, 1.0), members


def _damp(state: JointState, output, targets, recovering, position: int, start: int, stop: int, dt, options) -> int:
    """Frames ``start:stop`` of a damped recovery without new discontinuities, at once (the closed form the
    scalar step follows frame by frame). Returns the next frame to process."""
    omega = 1.0 / options.recovery_time
    elapsed = np.cumsum(dt[start:stop])
    x0, v0 = np.array(state.offset)[:, None], np.array(state.speed)[:, None]
    kick = v0 + omega * x0
    decay = np.exp(-omega * elapsed)
    x = (x0 + kick * elapsed) * decay                     # (3, n) component-major
    v = (v0 - omega * kick * elapsed) * decay
    done = np.flatnonzero((np.sum(x * x, axis=0) < SETTLED_ANGLE ** 2) & (np.sum(v * v, axis=0) < SETTLED_SPEED ** 2))
    count = int(done[0]) if done.size else stop - start
    values = None
    if count:
        offset = x[:, :count]
        angle = np.sqrt(np.sum(offset * offset, axis=0))
        scale = np.where(angle > 1e-15, np.sin(0.5 * angle) / np.where(angle > 1e-15, angle, 1.0), 0.5)
        turn = np.concatenate((offset * scale, np.cos(0.5 * angle)[None]), axis=0)
        values = _cmul(turn, targets[:, start:start + count])
        output[:, start:start + count] = values
        recovering[start:start + count, position] = True
    last = start + count
    if count < stop - start:
        # Settled at this frame: the output takes the target.
        output[:, last] = targets[:, last]
        state.recovering = False
        state.offset, state.speed = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
        previous = tuple(values[:, -1].tolist()) if count else state.out
        state.out = tuple(targets[:, last].tolist())
        state.before, state.before_dt = previous, float(dt[last])
        state.last_target = state.out
        return last + 1
    state.offset, state.speed = x[:, -1].tolist(), v[:, -1].tolist()
    state.before = tuple(values[:, -2].tolist()) if count >= 2 else state.out
    state.before_dt = float(dt[last - 1])
    state.out = tuple(values[:, -1].tolist())
    state.last_target = tuple(targets[:, last - 1].tolist())
    return last


def _extrapolate(state: JointState, output: np.ndarray, start: int, stop: int, dt: np.ndarray, time_constant: float):
    """The velocity-aware hold of frames ``start:stop`` at once: one axis, the speed decaying, the angles adding up."""
    v = np.array(state.velocity)
    speed = float(np.linalg.norm(v))
    if speed < 1e-300:
        output[:, start:stop] = np.asarray(state.out)[:, None]
        return
    steps = dt[start:stop]
    decayed = speed * np.cumprod(np.exp(-steps / time_constant))
    angles = np.cumsum(decayed * steps)
    turns = quat.from_axis_angle(v / speed, angles)
    values = quat.multiply(turns, np.asarray(state.out))
    output[:, start:stop] = values.T
    state.out = tuple(values[-1].tolist())
    state.velocity = (v * (decayed[-1] / speed)).tolist()


def track(rig: TrackingRig, calibration: Calibration, times, samples, valid,
          options: TrackerOptions = TrackerOptions()) -> TrackingResult:
    """Track F frames: ``times`` (F,) seconds, increasing; ``samples`` (F, S, 4, x y z w) unit quaternions
    (anything where ``valid`` (F, S) is False); returns a :class:`TrackingResult`."""
    options = options.checked()
    times = np.asarray(times, dtype=np.float64)
    samples = np.asarray(samples, dtype=np.float64)
    valid = np.asarray(valid, dtype=bool)
    frames = len(times)
    sensors = rig.sensor_count
    if samples.shape != (frames, sensors, 4) or valid.shape != (frames, sensors):
        raise UsageError(f"samples {samples.shape} and valid {valid.shape} must be ({frames}, {sensors}, 4) and "
                         f"({frames}, {sensors})")
    # (S, 4, F), identity where invalid.
    clean = np.ascontiguousarray(np.where(valid[..., None], samples, quat.IDENTITY).transpose(1, 2, 0))
    dt = np.diff(np.concatenate(([calibration.time], times)))
    accepted = np.zeros((frames, sensors), dtype=bool)
    for sensor in range(sensors):
        accepted[:, sensor] = _accepted_frames(times, clean[sensor], valid[:, sensor],
                                               calibration.samples[sensor], calibration.time, options)
    order = rig.order
    rotations = np.empty((len(order), 4, frames))
    held = np.zeros((frames, len(order)), dtype=bool)
    recovering = np.zeros((frames, len(order)), dtype=bool)
    worlds: dict[int, np.ndarray] = {}
    root_rotation = None
    steps = dt.tolist()
    index = np.arange(frames)
    for position, joint in enumerate(order):
        members_list = rig.joint_sensors[position]
        candidates = np.stack([_world_estimates(calibration, clean[s], s) for s in members_list])
        joint_accepted = accepted[:, list(members_list)].T
        target_world, members = _blend_frames(candidates, joint_accepted)
        if position == rig.follow:
            parent_world = None
            targets = target_world
        else:
            anchor = rig.anchors[position]
            if anchor in worlds:
                anchor_world = worlds[anchor]
            elif root_rotation is not None and anchor == rig.root:
                anchor_world = root_rotation
            else:
                anchor_world = rig.dress_world[anchor]
            if anchor == joint:
                parent_world = quat.IDENTITY
                targets = target_world
            else:
                parent_world = _cmul(anchor_world, rig.chains[position])
                targets = _cmul(_cconj(parent_world), target_world)
        everything = (1 << len(members_list)) - 1
        # Fast frames: the same sensors as in the frame before (a joint whose redundant sensor is out for a
        # while runs on the other without events).
        fast = (members != 0) & (members == np.concatenate(([everything], members[:-1])))
        if options.recovery == "damped" and options.robust:
            initial = np.asarray(_initial_output(rig, position))
            previous_targets = np.concatenate((initial[:, None], targets[:, :-1]), axis=1)
            fast &= _cwithin(previous_targets, targets, options.jump_limit * dt * 60.0)
        output = rotations[position]
        state = JointState(out=_initial_output(rig, position), members=everything,
                           last_target=_initial_output(rig, position))
        # The event loop runs on Python lists: per-frame numpy indexing would cost more than the step itself.
        member_codes = members.tolist()
        fast_flags = fast.tolist()
        # For a frame without any accepted sensor: the next frame with one (runs of holds are filled at once).
        next_input = np.minimum.accumulate(np.where(members != 0, index, frames)[::-1])[::-1].tolist()
        event_frames, event_values = [], []
        predicting = options.recovery == "damped" and options.robust
        frame = 0
        # For every frame, the first event at or after it (frames when none is left).
        next_event = np.minimum.accumulate(np.where(~fast, index, frames)[::-1])[::-1].tolist()
        while frame < frames:
            if state.settled:
                stop = next_event[frame]
                if stop > frame:
                    output[:, frame:stop] = targets[:, frame:stop]
                    if predicting:
                        state.before = tuple(targets[:, stop - 2].tolist()) if stop - frame >= 2 else state.out
                        state.before_dt, state.holding = steps[stop - 1], False
                    state.out = tuple(targets[:, stop - 1].tolist())
                    state.last_target = state.out
                    state.members = member_codes[stop - 1]
                    frame = stop
                    continue
            while frame < frames:
                if member_codes[frame] == 0:
                    stop = next_input[frame]
                    value, _ = joint_step(state, 0, None, steps[frame], options)
                    output[:, frame] = value
                    if predicting and stop > frame + 1:
                        _extrapolate(state, output, frame + 1, stop, dt, options.recovery_time)
                    else:
                        output[:, frame + 1:stop] = np.asarray(value)[:, None]
                    held[frame:stop, position] = True
                    recovering[frame:stop, position] = True
                    frame = stop
                    continue
                if predicting and state.recovering and not state.pending and fast_flags[frame]:
                    stop = next_event[frame]
                    # A closed-form run costs some 25 numpy calls: worth it for long runs only; a recovery
                    # settles within about 10 time constants, so a long run is cut into pieces.
                    if stop - frame >= _DAMP_MIN:
                        frame = _damp(state, output, targets, recovering, position, frame,
                                      min(stop, frame + _DAMP_RUN), dt, options)
                        if state.settled and (frame >= frames or fast_flags[frame]):
                            break
                        continue
                value, was_held = joint_step(state, member_codes[frame], tuple(targets[:, frame].tolist()),
                                             steps[frame], options)
                event_frames.append(frame)
                event_values.append(value)
                if was_held:
                    held[frame, position] = True
                if not state.settled:
                    recovering[frame, position] = True
                frame += 1
                if state.settled and (frame >= frames or fast_flags[frame]):
                    break
        if event_frames:
            output[:, event_frames] = np.array(event_values).T
        if position == rig.follow:
            worlds[joint] = output
            root_rotation = _cmul(output, _cconj(rig.follow_chain))
        else:
            worlds[joint] = output if parent_world is quat.IDENTITY else _cmul(parent_world, output)
    states = np.where(valid, UNSTABLE, INVALID).astype(np.int8)
    for position, members_list in enumerate(rig.joint_sensors):
        for sensor in members_list:
            good = accepted[:, sensor] & ~recovering[:, position]
            states[good, sensor] = VALID
    return TrackingResult(rotations=np.ascontiguousarray(rotations.transpose(2, 0, 1)),
                          root=None if root_rotation is None else np.ascontiguousarray(root_rotation.T),
                          states=states, held=held, accepted=accepted)
