"""Simulated sensor streams: the Markov drop-outs tuned to the original's figures, biased samples, the truth."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import REPO
from vrz_cli.core import quat
from vrz_cli.core import tracking_sim as sim
from vrz_cli.core.tracking import rotation_angle
from vrz_cli.io.sensor_stream import read_sensor_map
from vrz_cli.track import SimulateOptions, simulate_motion

WALK = REPO / "samples" / "bvh" / "walk_35_01.bvh"
MAP = REPO / "samples" / "tracking" / "sensors.toml"


@pytest.mark.parametrize("fraction", [0.157, 0.034, sim.OTHER_SENSOR_DROPOUT])
def test_markov_drop_outs_have_the_fraction_and_mean_length(fraction):
    rng = np.random.default_rng(11)
    failed = sim.markov_dropouts(rng, 2_000_000, fraction, 15.0)
    assert failed.mean() == pytest.approx(fraction, rel=0.08)
    runs = sim._runs(failed)
    assert np.mean([stop - start for start, stop in runs]) == pytest.approx(15.0, rel=0.08)


def test_at_least_one_of_six_other_sensors_fails_six_and_a_half_percent_of_the_time():
    rng = np.random.default_rng(12)
    failed = np.stack([sim.markov_dropouts(rng, 1_000_000, sim.OTHER_SENSOR_DROPOUT, 15.0) for _ in range(6)])
    assert failed.any(axis=0).mean() == pytest.approx(0.065, abs=0.004)


def test_simulated_stream_has_mountings_noise_bias_and_the_truth():
    mapping = read_sensor_map(MAP)
    motion, naming, joints, stream = simulate_motion(WALK, mapping, SimulateOptions(seed=4, dropout_seconds=0.1))
    sensors = len(mapping.ids)
    assert stream.samples.shape == (len(stream.times), sensors, 4)
    assert np.allclose(np.diff(stream.times), 1 / 60)
    # Ground truth: the world rotations of the joints, from which the samples are made by a fixed rotation.
    truth = stream.truth_world[:, joints]
    clean = quat.multiply(stream.mounting, truth)
    error = np.degrees(rotation_angle(clean, stream.samples))
    ordinary = stream.valid & ~stream.biased
    assert 0.05 < float(np.median(error[ordinary])) < 1.5            # noise of 0.3° per axis
    assert float(error[ordinary].max()) < 5.0
    biased = error[stream.biased]
    assert biased.size and biased.min() > 5.0 and biased.max() < 45.0
    # Biased samples sit right before or after a drop-out, 1–5 frames of them.
    for sensor in range(sensors):
        for frame in np.flatnonzero(stream.biased[:, sensor]):
            window = ~stream.valid[max(0, frame - 5):frame + 6, sensor]
            assert window.any()
    assert (~stream.valid).any()


def test_clean_streams_have_nothing_but_the_mountings():
    mapping = read_sensor_map(MAP)
    _, _, joints, stream = simulate_motion(WALK, mapping, SimulateOptions(clean=True))
    assert stream.valid.all() and not stream.biased.any()
    assert float(np.max(rotation_angle(quat.multiply(stream.mounting, stream.truth_world[:, joints]), stream.samples))) < 1e-12
    # The lead-in starts at the dresspose: the first frame is close to the calibration.
    assert math.degrees(float(np.max(rotation_angle(stream.calibration, stream.samples[0])))) < 5.0
