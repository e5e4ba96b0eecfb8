"""Throughput of the tracker, batch and live, measured in one run (CPU time, so a busy machine does not decide).

The goals of the issue: batch ≥ 200,000 frames/s for 8 sensors, live ≤ 0.05 ms per frame; the original
needed 0.12 ms per frame. The stream: CMU 01_01 simulated with drop-outs and bias, repeated to 200,000 frames.
"""

from __future__ import annotations

import time

import numpy as np

from conftest import BVH_DIR, REPO
from vrz_cli.core import tracking as engine
from vrz_cli.io.sensor_stream import read_sensor_map
from vrz_cli.track import PELVIS, SimulateOptions, simulate_motion

MAP = REPO / "samples" / "tracking" / "sensors.toml"


def test_batch_and_live_throughput_for_eight_sensors():
    mapping = read_sensor_map(MAP)
    motion, naming, joints, simulated = simulate_motion(BVH_DIR / "01_01.bvh", mapping, SimulateOptions(seed=5))
    skeleton = motion.skeleton
    rig = engine.build_rig(skeleton.joint_names, skeleton.parents, skeleton.rest_translations, skeleton.rest_rotations,
                           mapping.ids, joints, follow_joint=naming.hanim_joints.index(PELVIS))
    assert rig.sensor_count == 8
    calibration = engine.calibrate(rig, simulated.calibration, simulated.calibration_time)
    repeats = 200_000 // len(simulated.times) + 1
    samples = np.tile(simulated.samples, (repeats, 1, 1))
    valid = np.tile(simulated.valid, (repeats, 1))
    times = (np.arange(len(samples)) + 1) / 60.0
    options = engine.TrackerOptions()
    batch = min(_cpu(lambda: engine.track(rig, calibration, times, samples, valid, options)) for _ in range(3))
    frames_per_second = len(times) / batch
    live_frames = 5000
    rows = [[tuple(samples[f, s].tolist()) if valid[f, s] else None for s in range(8)] for f in range(live_frames)]

    def live():
        step = engine.LiveTracker(rig, calibration, options).step
        for frame in range(live_frames):
            step(times[frame], rows[frame])

    per_frame_ms = 1000.0 * min(_cpu(live) for _ in range(3)) / live_frames
    print(f"batch {frames_per_second:,.0f} frames/s, live {per_frame_ms:.4f} ms per frame (CPU time)")
    assert frames_per_second >= 200_000
    assert per_frame_ms <= 0.05


def _cpu(function) -> float:
    started = time.process_time()
    function()
    return time.process_time() - started
