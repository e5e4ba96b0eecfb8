"""Measures of a tracked stream: time in each sensor state, events, jumps, error and lag against ground truth.

Pure numpy. Rotations are global (skel-space) joint rotations, x, y, z, w;
times seconds; angles radians unless a name says degrees.

* A **jump** is a frame in which any tracked joint turns more than 10° per
  1/60 s (600°/s, scaled to the frame's duration) beyond what the ground
  truth itself turns in that frame (the whole turn when there is no truth).
* **Lag** is the peak of the normalised cross-correlation between the
  tracked and the true rotation signals (rotation vectors relative to the
  truth at each window's start), over the windows that follow each
  drop-out, refined by a parabola through the peak: the delay at which the
  output best matches the truth, in milliseconds.
"""

from __future__ import annotations

import math

import numpy as np

from vrz_cli.core.tracking import STATE_NAMES, rotation_angle

__all__ = ["JUMP_DEGREES_AT_60HZ", "state_fractions", "entries_per_minute", "jumps_per_minute", "errors",
           "recovery_windows", "lag_ms"]

JUMP_DEGREES_AT_60HZ = 10.0


def state_fractions(states: np.ndarray) -> np.ndarray:
    """(S, 3) fraction of frames in each state of :data:`STATE_NAMES` per sensor."""
    states = np.asarray(states)
    if states.shape[0] == 0:
        return np.zeros((states.shape[1], len(STATE_NAMES)))
    return np.stack([np.mean(states == code, axis=0) for code in range(len(STATE_NAMES))], axis=1)


def entries_per_minute(states: np.ndarray, code: int, duration: float) -> np.ndarray:
    """(S,) how often per minute each sensor enters state ``code`` from another state."""
    states = np.asarray(states)
    entries = np.sum((states[1:] == code) & (states[:-1] != code), axis=0) + (states[0] == code if len(states) else 0)
    return entries / max(duration / 60.0, 1e-12)


def _turns(world: np.ndarray) -> np.ndarray:
    return rotation_angle(world[:-1], world[1:])


def jump_frames(world: np.ndarray, times: np.ndarray, truth: np.ndarray | None = None) -> np.ndarray:
    """(F-1,) bool: frames with a jump on any joint of ``world`` (F, T, 4)."""
    if world.shape[0] < 2:
        return np.zeros(0, dtype=bool)
    turn = _turns(world)
    if truth is not None:
        turn = turn - _turns(truth)
    limit = math.radians(JUMP_DEGREES_AT_60HZ) * np.diff(times) * 60.0
    return np.any(turn > limit[:, None], axis=1)


def jumps_per_minute(world: np.ndarray, times: np.ndarray, truth: np.ndarray | None = None) -> float:
    duration = float(times[-1] - times[0]) if len(times) > 1 else 0.0
    return float(np.sum(jump_frames(world, times, truth)) / max(duration / 60.0, 1e-12))


def errors(world: np.ndarray, truth: np.ndarray) -> dict:
    """Angular error of each joint (F, T) against the truth: mean, 95th percentile and maximum in degrees."""
    error = np.degrees(rotation_angle(world, truth))
    return {"mean_degrees": float(np.mean(error)), "p95_degrees": float(np.percentile(error, 95)),
            "max_degrees": float(np.max(error)), "per_joint_mean_degrees": np.mean(error, axis=0).tolist()}


def recovery_windows(held: np.ndarray, frames_after: int) -> list[tuple[int, int, int, int]]:
    """(joint, hold start, release, stop) of each run of held frames, the window ending ``frames_after`` after it."""
    windows = []
    held = np.asarray(held, dtype=bool)
    for joint in range(held.shape[1]):
        column = np.concatenate(([0], held[:, joint].astype(np.int8), [0]))
        edges = np.flatnonzero(np.diff(column))
        for start, release in zip(edges[::2].tolist(), edges[1::2].tolist()):
            if release < held.shape[0]:
                windows.append((joint, start, release, min(held.shape[0], release + frames_after)))
    return windows


def lag_ms(world: np.ndarray, truth: np.ndarray, times: np.ndarray, windows, max_lag_frames: int = 60) -> float | None:
    """Delay (ms) of ``world`` behind ``truth`` (F, T, 4) around drop-outs, by the cross-correlation peak.

    Per window (:func:`recovery_windows`: from a hold's release to a while
    after it; the hold itself is the same in every mode) the signals are the
    joint's rotation angle away from the true rotation at the hold's start,
    tracked and true; the normalised cross-correlation summed over all
    windows peaks at the delay.
    """
    pieces = []
    for joint, start, release, stop in windows:
        if release < max_lag_frames or stop - release < 4:
            continue
        # The hold is the same in every mode; the recovery after the release is what a mode adds.
        reference = truth[start, joint]
        tracked = rotation_angle(world[release:stop, joint], reference)
        true = rotation_angle(truth[release - max_lag_frames:stop, joint], reference)
        pieces.append((tracked, true))
    if not pieces:
        return None
    scores = []
    for lag in range(max_lag_frames + 1):
        dot = norm_a = norm_b = 0.0
        for tracked, true in pieces:
            a = tracked - tracked.mean()
            b = true[max_lag_frames - lag:len(true) - lag]
            b = b - b.mean()
            dot += float(np.sum(a * b))
            norm_a += float(np.sum(a * a))
            norm_b += float(np.sum(b * b))
        scores.append(dot / math.sqrt(norm_a * norm_b) if norm_a > 0 and norm_b > 0 else 0.0)
    scores = np.array(scores)
    peak = int(np.argmax(scores))
    refined = float(peak)
    if 0 < peak < len(scores) - 1:
        left, middle, right = scores[peak - 1], scores[peak], scores[peak + 1]
        curvature = left - 2.0 * middle + right
        if curvature < 0.0:
            refined = peak + 0.5 * (left - right) / curvature
    frame_time = float(np.median(np.diff(times))) if len(times) > 1 else 0.0
    return refined * frame_time * 1000.0
