"""Sensor streams simulated from real motion, with the ground truth kept (pure numpy).

No real sensor recordings are available to test the tracker on, so they are
made from motion capture: each sensor's global orientation is the world
rotation of its joint, turned by a fixed random rotation per sensor (its
reference frame, s̃ = M · q̃, or its mounting on the bone, s̃ = q̃ · M), plus
noise, drop-outs and biased samples:

* **Drop-outs** follow a two-state Markov chain per sensor (ok ⇄ failed):
  with a failed fraction p and a mean drop-out of L frames the chain leaves
  "failed" with probability 1/L per frame and "ok" with p / ((1 − p) L); it
  starts in its stationary distribution. Sensors are independent.
* **Biased samples**: right before and right after every drop-out, 1–5
  frames whose orientation is off by 10–40° about a random axis (one bias
  per burst), flagged valid as real hardware would.
* **Noise**: a random rotation per sample, normal in each world axis.

Time 0 is the calibration: the user in the dresspose. The motion then
starts with a lead-in that blends from the dresspose into the first mocap
frame (a user moves into the motion, not teleports). Resampled (slerp) to
the sensor rate. Quaternions x, y, z, w; angles radians; times seconds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vrz_cli.core import quat
from vrz_cli.core.skeleton import forward_kinematics
from vrz_cli.errors import UsageError

__all__ = ["MOUNTINGS", "SimulationOptions", "SimulatedStream", "simulate", "markov_dropouts", "resample"]

MOUNTINGS = ("reference", "mount")
"""Values of :attr:`SimulationOptions.mounting`: the side the fixed per-sensor rotation is on."""

# The original's figures: a frontal pelvis sensor failing 15.7 % of the time, the dorsal one 3.4 %, and at
# least one of the other sensors failing 6.5 % of the time (six of them: 1 − (1 − p)⁶ = 0.065).
OTHER_SENSOR_DROPOUT = 1.0 - (1.0 - 0.065) ** (1.0 / 6.0)
_LEADING_JUMP = math.radians(30.0)


@dataclass(frozen=True)
class SimulationOptions:
    """Parameters of :func:`simulate`.

    ``rate`` Hz; ``noise`` rad (standard deviation per axis); ``dropout_seconds``
    the mean drop-out length; ``bias_degrees`` and ``bias_frames`` the ranges
    of the biased bursts; ``lead_in`` seconds from the dresspose to the first
    frame; ``clean`` turns noise, drop-outs and bias off.
    """

    rate: float = 60.0
    seed: int = 0
    noise: float = math.radians(0.3)
    mounting: str = "reference"
    dropout_seconds: float = 0.25
    bias_degrees: tuple[float, float] = (10.0, 40.0)
    bias_frames: tuple[int, int] = (1, 5)
    lead_in: float = 1.0
    clean: bool = False


@dataclass(frozen=True, eq=False)
class SimulatedStream:
    """A simulated stream of F frames for S sensors, and the truth.

    ``times`` (F,) s; ``samples`` (F, S, 4) x y z w (identity where not
    ``valid``); ``valid`` (F, S); ``biased`` (F, S) the biased samples;
    ``calibration`` (S, 4) at ``calibration_time``; ``mounting`` (S, 4);
    ``truth_world`` and ``truth_local`` (F, J, 4), ``truth_translations``
    (F, J, 3) joint-local translations.
    """

    times: np.ndarray
    samples: np.ndarray
    valid: np.ndarray
    biased: np.ndarray
    calibration: np.ndarray
    calibration_time: float
    mounting: np.ndarray
    truth_world: np.ndarray
    truth_local: np.ndarray
    truth_translations: np.ndarray


def resample(local_rotations: np.ndarray, local_translations: np.ndarray, source_rate: float, times: np.ndarray):
    """Joint-local motion (N, J, ·) sampled at ``source_rate`` Hz, at ``times`` (s): slerp and lerp, clamped at the ends."""
    frames = local_rotations.shape[0]
    position = np.clip(np.asarray(times, dtype=np.float64) * source_rate, 0.0, frames - 1)
    lower = np.floor(position).astype(np.int64)
    upper = np.minimum(lower + 1, frames - 1)
    weight = (position - lower)[:, None]
    a, b = local_rotations[lower], local_rotations[upper]
    rotations = quat.slerp(a, b, np.broadcast_to(weight, a.shape[:-1]))
    translations = local_translations[lower] * (1.0 - weight[..., None]) + local_translations[upper] * weight[..., None]
    return rotations, translations


def random_rotations(rng: np.random.Generator, count: int) -> np.ndarray:
    """Uniformly distributed unit quaternions (normalised 4-D normal samples)."""
    q = rng.normal(size=(count, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def markov_dropouts(rng: np.random.Generator, frames: int, fraction: float, mean_frames: float) -> np.ndarray:
    """(frames,) bool, True while failed: a two-state Markov chain with failed ``fraction`` and mean run ``mean_frames``."""
    if fraction <= 0.0 or frames == 0:
        return np.zeros(frames, dtype=bool)
    if fraction >= 1.0:
        return np.ones(frames, dtype=bool)
    leave_failed = 1.0 / max(mean_frames, 1.0)
    leave_ok = fraction * leave_failed / (1.0 - fraction)
    failed = np.zeros(frames, dtype=bool)
    state_failed = rng.random() < fraction
    frame = 0
    # Run lengths of a Markov chain are geometric: draw them instead of a coin per frame.
    while frame < frames:
        length = int(rng.geometric(leave_failed if state_failed else leave_ok))
        if state_failed:
            failed[frame:frame + length] = True
        frame += length
        state_failed = not state_failed
    return failed


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(start, stop) of the True runs of a bool array."""
    padded = np.concatenate(([False], mask, [False])).astype(np.int8)
    edges = np.flatnonzero(np.diff(padded))
    return list(zip(edges[::2].tolist(), edges[1::2].tolist()))


def simulate(parents, rest_translations, rest_rotations, local_rotations, local_translations, source_rate: float,
             sensor_joints, dropout_fractions, options: SimulationOptions = SimulationOptions()) -> SimulatedStream:
    """Sensor samples for ``sensor_joints`` (S,) from joint-local motion (N, J, 4) / (N, J, 3) at ``source_rate`` Hz.

    ``dropout_fractions`` (S,): the fraction of time each sensor fails.
    """
    if options.mounting not in MOUNTINGS:
        raise UsageError(f"mounting must be one of {', '.join(MOUNTINGS)}, got {options.mounting!r}",
                         parameters=("mounting",))
    if not (math.isfinite(options.rate) and options.rate > 0.0):
        raise UsageError(f"rate must be positive, got {options.rate!r}", parameters=("rate",))
    if not (math.isfinite(options.lead_in) and options.lead_in >= 0.0):
        raise UsageError(f"lead_in must be zero or positive, got {options.lead_in!r}", parameters=("lead_in",))
    rng = np.random.default_rng(options.seed)
    parents = np.asarray(parents, dtype=np.int64)
    sensor_joints = np.asarray(sensor_joints, dtype=np.int64)
    fractions = np.asarray(dropout_fractions, dtype=np.float64).reshape(len(sensor_joints))
    local_rotations = quat.normalize(np.asarray(local_rotations, dtype=np.float64))
    local_translations = np.asarray(local_translations, dtype=np.float64)
    rest_rotations = quat.normalize(np.asarray(rest_rotations, dtype=np.float64))
    rest_translations = np.asarray(rest_translations, dtype=np.float64)
    # Many mocap files start with a reference frame (a T-pose) a jump away from the motion: drop such frames.
    while local_rotations.shape[0] > 2:
        change = quat.angle_between(local_rotations[0], local_rotations[1])
        if float(np.max(change)) < _LEADING_JUMP:
            break
        local_rotations, local_translations = local_rotations[1:], local_translations[1:]
    step = 1.0 / options.rate
    duration = (local_rotations.shape[0] - 1) / source_rate
    motion_times = np.arange(0.0, duration + 0.5 * step, step)
    motion_rotations, motion_translations = resample(local_rotations, local_translations, source_rate, motion_times)
    lead = int(round(options.lead_in * options.rate))
    if lead:
        weights = (np.arange(1, lead + 1) / (lead + 1))
        weights = weights * weights * (3.0 - 2.0 * weights)   # smoothstep: no velocity jump at either end
        first_r, first_t = motion_rotations[0], motion_translations[0]
        # The dresspose keeps the first frame's root translation (the user stands where the motion starts).
        dress_t = rest_translations.copy()
        roots = parents < 0
        dress_t[roots] = first_t[roots]
        lead_r = quat.slerp(np.broadcast_to(rest_rotations, (lead, *rest_rotations.shape)),
                            np.broadcast_to(first_r, (lead, *first_r.shape)),
                            np.broadcast_to(weights[:, None], (lead, rest_rotations.shape[0])))
        lead_t = dress_t * (1.0 - weights[:, None, None]) + first_t * weights[:, None, None]
        motion_rotations = np.concatenate((lead_r, motion_rotations))
        motion_translations = np.concatenate((lead_t, motion_translations))
    frames = motion_rotations.shape[0]
    times = (np.arange(frames) + 1) * step
    truth_world, _ = forward_kinematics(parents, motion_rotations, motion_translations)
    dress_world, _ = forward_kinematics(parents, rest_rotations[None], rest_translations[None])
    mounting = random_rotations(rng, len(sensor_joints))
    world = truth_world[:, sensor_joints]
    calibration_world = dress_world[0, sensor_joints]
    if options.mounting == "reference":
        samples = quat.multiply(mounting, world)
        calibration = quat.multiply(mounting, calibration_world)
    else:
        samples = quat.multiply(world, mounting)
        calibration = quat.multiply(calibration_world, mounting)
    valid = np.ones((frames, len(sensor_joints)), dtype=bool)
    biased = np.zeros_like(valid)
    if not options.clean:
        noise = rng.normal(scale=options.noise, size=samples.shape[:-1] + (3,))
        samples = quat.multiply(quat.exp(0.5 * noise), samples)
        calibration = quat.multiply(quat.exp(0.5 * rng.normal(scale=options.noise, size=calibration.shape[:-1] + (3,))),
                                    calibration)
        mean_frames = options.dropout_seconds * options.rate
        low, high = (math.radians(value) for value in options.bias_degrees)
        first, last = options.bias_frames
        for sensor in range(len(sensor_joints)):
            failed = markov_dropouts(rng, frames, float(fractions[sensor]), mean_frames)
            for start, stop in _runs(failed):
                for begin, end in ((start - int(rng.integers(first, last + 1)), start),
                                   (stop, stop + int(rng.integers(first, last + 1)))):
                    begin, end = max(begin, 0), min(end, frames)
                    if end <= begin:
                        continue
                    axis = rng.normal(size=3)
                    axis /= np.linalg.norm(axis)
                    bias = quat.from_axis_angle(axis, rng.uniform(low, high))
                    span = slice(begin, end)
                    ok = ~failed[span]
                    samples[span, sensor][ok] = quat.multiply(bias, samples[span, sensor][ok])
                    biased[span, sensor] |= ok
            valid[:, sensor] = ~failed
    samples = np.where(valid[..., None], quat.normalize(samples), quat.IDENTITY)
    return SimulatedStream(
        times=times, samples=samples, valid=valid, biased=biased & valid, calibration=quat.normalize(calibration),
        calibration_time=0.0, mounting=mounting, truth_world=truth_world, truth_local=motion_rotations,
        truth_translations=motion_translations,
    )
