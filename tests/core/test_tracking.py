"""The tracker of :mod:`vrz_cli.core.tracking` on streams simulated from real mocap, and its state machine alone."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import BVH_DIR, REPO
from vrz_cli.core import quat
from vrz_cli.core import tracking as engine
from vrz_cli.core import tracking_batch
from vrz_cli.core import tracking_metrics as metrics
from vrz_cli.core.skeleton import forward_kinematics
from vrz_cli.io.sensor_stream import read_sensor_map
from vrz_cli.track import PELVIS, SimulateOptions, simulate_motion

MAP = REPO / "samples" / "tracking" / "sensors.toml"
BANDAI_MAP = REPO / "samples" / "tracking" / "bandai-hanim.toml"
CMU_WALK = REPO / "samples" / "bvh" / "walk_35_01.bvh"
CLIPS = [(CMU_WALK, None), (BVH_DIR / "01_01.bvh", None),
         (BVH_DIR / "bandai1" / "dataset-1_walk_normal_001.bvh", BANDAI_MAP),
         (BVH_DIR / "bandai1" / "dataset-1_bye_happy_001.bvh", BANDAI_MAP)]


def setup(path, joint_map=None, **simulation):
    mapping = read_sensor_map(MAP)
    motion, naming, joints, simulated = simulate_motion(
        path, mapping, SimulateOptions(joint_map=None if joint_map is None else str(joint_map), **simulation))
    skeleton = motion.skeleton
    rig = engine.build_rig(skeleton.joint_names, skeleton.parents, skeleton.rest_translations, skeleton.rest_rotations,
                           mapping.ids, joints, follow_joint=naming.hanim_joints.index(PELVIS))
    return rig, skeleton, simulated


def tracked_world(rig, skeleton, result):
    local = engine.full_pose(rig, result.rotations, result.root)
    translations = np.broadcast_to(skeleton.rest_translations, (len(local), *skeleton.rest_translations.shape))
    return forward_kinematics(skeleton.parents, local, translations)[0][:, list(rig.order)]


@pytest.mark.parametrize("path, joint_map", CLIPS[:1] + CLIPS[2:3])
@pytest.mark.parametrize("side", engine.OFFSET_SIDES)
@pytest.mark.parametrize("recovery", engine.RECOVERY_MODES)
def test_clean_streams_equal_the_ground_truth(path, joint_map, side, recovery):
    rig, skeleton, simulated = setup(path, joint_map, clean=True, mounting=side, seed=3)
    calibration = engine.calibrate(rig, simulated.calibration, simulated.calibration_time, side)
    options = engine.TrackerOptions(recovery=recovery, offset_side=side)
    result = tracking_batch.track(rig, calibration, simulated.times, simulated.samples, simulated.valid, options)
    error = engine.rotation_angle(tracked_world(rig, skeleton, result), simulated.truth_world[:, list(rig.order)])
    assert float(error.max()) < 1e-6
    assert np.all(result.states == engine.VALID) and not result.held.any()
    # The mounting rotations are far from the identity: the calibration does the work.
    assert np.degrees(engine.rotation_angle(simulated.mounting, quat.IDENTITY)).min() > 5.0


def test_the_formula_is_exact_only_for_its_offset_side():
    # The original's product order is exact for a per-sensor reference frame; a mount on the bone breaks it.
    rig, skeleton, simulated = setup(CMU_WALK, clean=True, mounting="mount", seed=3)
    calibration = engine.calibrate(rig, simulated.calibration, simulated.calibration_time, "reference")
    result = tracking_batch.track(rig, calibration, simulated.times, simulated.samples, simulated.valid, engine.TrackerOptions())
    error = engine.rotation_angle(tracked_world(rig, skeleton, result), simulated.truth_world[:, list(rig.order)])
    assert math.degrees(float(error.max())) > 5.0


@pytest.fixture(scope="module")
def noisy():
    rig, skeleton, simulated = setup(CLIPS[1][0], seed=1)
    return rig, skeleton, simulated, engine.calibrate(rig, simulated.calibration, simulated.calibration_time)


@pytest.mark.parametrize("options", [
    engine.TrackerOptions(), engine.TrackerOptions(recovery="damped"), engine.TrackerOptions(recovery="none"),
    engine.TrackerOptions(reacquire_frames=6), engine.TrackerOptions(recovery="damped", reacquire_frames=4),
    engine.TrackerOptions(robust=False), engine.TrackerOptions(tau_rate=math.radians(20.0), rho=math.radians(2.0)),
], ids=["rho", "damped", "none", "reacquire", "damped-reacquire", "raw", "fast-tau"])
def test_batch_and_live_engines_agree(noisy, options):
    rig, _, simulated, calibration = noisy
    result = tracking_batch.track(rig, calibration, simulated.times, simulated.samples, simulated.valid, options)
    live = engine.LiveTracker(rig, calibration, options)
    outputs, states, held = [], [], []
    for frame, time in enumerate(simulated.times):
        samples = [tuple(simulated.samples[frame, s]) if simulated.valid[frame, s] else None for s in range(rig.sensor_count)]
        outputs.append(list(live.step(time, samples)))
        states.append(list(live.states))
        held.append(list(live.held))
    assert np.max(engine.rotation_angle(np.array(outputs), result.rotations)) < 1e-9
    assert np.array_equal(np.array(states), result.states)
    assert np.array_equal(np.array(held), result.held)
    # There were events: drop-outs, rejections and recoveries.
    assert (result.states == engine.INVALID).any()
    assert (result.states == engine.UNSTABLE).any() == options.robust


def test_robust_mapping_has_fewer_jumps_than_the_raw_one(noisy):
    rig, skeleton, simulated, calibration = noisy
    truth = simulated.truth_world[:, list(rig.order)]
    jumps = {}
    for name, options in {"raw": engine.TrackerOptions(robust=False), "rho": engine.TrackerOptions(),
                          "damped": engine.TrackerOptions(recovery="damped")}.items():
        result = tracking_batch.track(rig, calibration, simulated.times, simulated.samples, simulated.valid, options)
        jumps[name] = metrics.jumps_per_minute(tracked_world(rig, skeleton, result), simulated.times, truth)
    assert jumps["rho"] < 0.5 * jumps["raw"]
    assert jumps["damped"] < 0.5 * jumps["rho"]


def test_lag_and_jumps_of_rho_and_damped_recovery_on_the_same_data():
    # The lag around drop-outs is measured for both (benchmarks/bench_track.py reports it on more clips; on a
    # few minutes of data the difference is within the measure's spread); the jumps the damped mode removes.
    worlds, truths, windows, offset = {"rho": [], "damped": []}, [], {"rho": [], "damped": []}, 0
    jumps = {"rho": 0, "damped": 0}
    for index, (path, joint_map) in enumerate(CLIPS):
        rig, skeleton, simulated = setup(path, joint_map, seed=index)
        calibration = engine.calibrate(rig, simulated.calibration, simulated.calibration_time)
        truth = simulated.truth_world[:, list(rig.order)]
        truths.append(truth)
        for mode in worlds:
            options = engine.TrackerOptions(recovery=mode, reacquire_frames=6)
            result = tracking_batch.track(rig, calibration, simulated.times, simulated.samples, simulated.valid, options)
            world = tracked_world(rig, skeleton, result)
            worlds[mode].append(world)
            jumps[mode] += int(metrics.jump_frames(world, simulated.times, truth).sum())
            windows[mode] += [(j, a + offset, b + offset, c + offset) for j, a, b, c in metrics.recovery_windows(result.held, 30)]
        offset += len(truth)
    truth = np.concatenate(truths)
    times = np.arange(len(truth)) / 60.0
    lags = {mode: metrics.lag_ms(np.concatenate(worlds[mode]), truth, times, windows[mode]) for mode in worlds}
    assert lags["rho"] is not None and lags["damped"] is not None
    assert 0.0 <= lags["rho"] < 100.0 and 0.0 <= lags["damped"] < 100.0
    assert jumps["damped"] < 0.3 * jumps["rho"]


def test_the_redundant_pelvis_sensor_cuts_the_time_without_pelvis_data():
    rig, _, simulated = setup(BVH_DIR / "01_01.bvh", seed=7, dropout_seconds=0.2)
    calibration = engine.calibrate(rig, simulated.calibration, simulated.calibration_time)
    options = engine.TrackerOptions(reacquire_frames=6)
    result = tracking_batch.track(rig, calibration, simulated.times, simulated.samples, simulated.valid, options)
    position = next(n for n, members in enumerate(rig.joint_sensors) if len(members) == 2)
    front, back = rig.joint_sensors[position]
    alone = [float(np.mean(~simulated.valid[:, s])) for s in (front, back)]
    both = float(np.mean(result.held[:, position]))
    assert alone[0] > 0.08 and alone[1] > 0.01
    assert both < 0.25 * min(alone)


# -- the state machine on one synthetic sensor ----------------------------------------------------------------
def one_joint_rig():
    # A root and one child; the sensor on the child, the root untracked and still.
    return engine.build_rig(("root", "arm"), [-1, 0], np.zeros((2, 3)), np.tile(quat.IDENTITY, (2, 1)), ("s",), [1])


def about_z(degrees):
    return quat.from_axis_angle(np.array([0.0, 0.0, 1.0]), np.radians(np.asarray(degrees, dtype=float)))


def run(degrees, valid=None, **options):
    rig = one_joint_rig()
    calibration = engine.calibrate(rig, quat.IDENTITY[None], 0.0)
    samples = about_z(degrees)[:, None]
    valid = np.ones((len(degrees), 1), dtype=bool) if valid is None else np.asarray(valid)[:, None]
    times = (np.arange(len(degrees)) + 1) / 60.0
    result = tracking_batch.track(rig, calibration, times, samples, valid, engine.TrackerOptions(**options))
    return np.degrees(engine.rotation_angle(result.rotations[:, 0], quat.IDENTITY)), result


def test_a_jump_of_tau_or_more_is_rejected_and_the_joint_held():
    angles, result = run([1, 2, 40, 41, 3, 4])
    assert angles == pytest.approx([1, 2, 2, 2, 3, 4])
    assert result.states[:, 0].tolist() == [engine.VALID, engine.VALID, engine.UNSTABLE, engine.UNSTABLE,
                                            engine.VALID, engine.VALID]
    assert result.held[:, 0].tolist() == [False, False, True, True, False, False]


def test_after_an_unstable_phase_rho_limits_the_catch_up():
    # A drop-out while the arm turns 30°: on return the joint moves ρ = 5° per frame towards the sensor.
    angles, result = run([0, 1, 2, 20, 30, 31, 32, 33, 34, 35, 36, 37], valid=[1, 1, 1, 0, 1, 1, 1, 1, 1, 1, 1, 1])
    assert angles[:4] == pytest.approx([0, 1, 2, 2])
    assert np.diff(angles[3:]).max() == pytest.approx(5.0)
    assert angles[-1] == pytest.approx(37.0)
    assert result.states[3, 0] == engine.INVALID and result.states[4, 0] == engine.UNSTABLE
    assert result.states[-1, 0] == engine.VALID


def test_damped_recovery_keeps_the_output_continuous_and_converges():
    degrees = np.concatenate((np.arange(0, 10), np.full(10, 0), np.arange(40, 100)))
    valid = np.ones(len(degrees), dtype=bool)
    valid[10:20] = False
    angles, _ = run(degrees.tolist(), valid=valid, recovery="damped")
    assert np.abs(np.diff(angles)).max() < 10.0          # no jump at the release
    assert angles[-1] == pytest.approx(99.0, abs=0.05)


def test_hardware_invalid_samples_are_invalid_and_tau_grows_with_time():
    angles, result = run([0, 50, 50, 50], valid=[1, 0, 0, 1])
    assert result.states[1:3, 0].tolist() == [engine.INVALID, engine.INVALID]
    assert result.states[3, 0] == engine.UNSTABLE     # 50° > τ₀ after 3 frames: rejected
    # With Δτ = 1000°/s three frames add 50°: τ ≈ 85°, the sample is accepted.
    angles, result = run([0, 50, 50, 50], valid=[1, 0, 0, 1], tau_rate=math.radians(1000.0))
    assert result.states[3, 0] != engine.INVALID and not result.held[3, 0]


def test_reacquire_accepts_a_sensor_that_moved_beyond_tau_while_missing():
    degrees = [0, 60, 61, 62, 63, 64, 65, 66]
    _, locked = run(degrees, valid=[1, 0, 1, 1, 1, 1, 1, 1])
    assert locked.held[2:, 0].all()
    angles, again = run(degrees, valid=[1, 0, 1, 1, 1, 1, 1, 1], reacquire_frames=3)
    assert again.held[2:4, 0].all() and not again.held[4:, 0].any()


def test_bad_options_and_maps_are_refused():
    from vrz_cli.errors import UsageError

    with pytest.raises(UsageError, match="recovery"):
        engine.TrackerOptions(recovery="fast").checked()
    with pytest.raises(UsageError, match="rho"):
        engine.TrackerOptions(rho=0.0).checked()
    with pytest.raises(UsageError, match="reacquire_frames"):
        engine.TrackerOptions(reacquire_frames=-1).checked()
    with pytest.raises(UsageError):
        engine.build_rig(("a",), [-1], np.zeros((1, 3)), quat.IDENTITY[None], ("s",), [3])
