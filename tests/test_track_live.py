"""``vrz track live`` on loopback with real UDP sockets: a python-osc VMC client and a DTrack2 ASCII sender."""

from __future__ import annotations

import json
import socket
import threading
import time

import numpy as np
import pytest

from conftest import REPO
from support.cli_tools import run, single_error_line
from support.vmc_tools import vmc_frame
from vrz_cli.core import quat
from vrz_cli.core import tracking as engine
from vrz_cli.core.skeleton import forward_kinematics
from vrz_cli.errors import BadDataError
from vrz_cli.import_bvh import ImportBvhOptions, import_bvh
from vrz_cli.io.dtrack import format_dtrack
from vrz_cli.io.sensor_stream import read_sensor_map, read_stream, read_truth
from vrz_cli.io.vmc import parse_vmc
from vrz_cli.track import SimulateOptions, simulate_stream
from vrz_cli.track_live import LiveOptions, LiveSession

MAP = REPO / "samples" / "tracking" / "sensors.toml"
WALK = REPO / "samples" / "bvh" / "walk_35_01.bvh"


@pytest.fixture(scope="module")
def walk(tmp_path_factory):
    folder = tmp_path_factory.mktemp("live")
    asset = import_bvh(WALK, folder / "assets", ImportBvhOptions(skin=None)).asset_path.parent
    simulate_stream(WALK, folder / "clean.csv", MAP, SimulateOptions(clean=True))
    mapping = read_sensor_map(MAP)
    return folder, asset, mapping, read_stream(folder / "clean.csv", mapping.ids), read_truth(folder / "clean.truth.npz")


def start(session):
    outcome = {}

    def target():
        try:
            outcome["result"] = session.run()
        except Exception as error:  # reported by the test
            outcome["error"] = error

    thread = threading.Thread(target=target, daemon=True)
    thread.start()
    return thread, outcome


def check_last_pose(output, walk, frame):
    """The last pose written equals the truth of the frame that was sent last (held there)."""
    folder, asset, mapping, stream, truth = walk
    lines = output.read_text().splitlines()
    header = json.loads(lines[0])
    assert header["quaternion"] == "wxyz" and header["sensors"] == list(mapping.ids)
    poses = [json.loads(line) for line in lines[1:]]
    # The last frame that had every sensor (after the sender stopped, frames hold the pose as invalid).
    last = [pose for pose in poses if pose["states"] == ["valid"] * len(mapping.ids)][-1]
    assert poses[-1]["rotations"] == last["rotations"]
    rotations = np.array([[q[1], q[2], q[3], q[0]] for q in last["rotations"]])
    from vrz_cli.track import load_target

    skeleton = load_target(asset).skeleton
    world, _ = forward_kinematics(skeleton.parents, rotations[None], skeleton.rest_translations[None])
    for name in ("Head", "LeftForeArm", "RightArm", "Spine1"):
        joint = list(skeleton.joint_names).index(name)
        assert float(engine.rotation_angle(world[0, joint], truth["world"][frame, joint])) < 1e-5
    return len(lines) - 1


def test_live_vmc_over_loopback(walk, tmp_path):
    from pythonosc.udp_client import SimpleUDPClient

    folder, asset, mapping, stream, truth = walk
    listener = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    listener.bind(("127.0.0.1", 0))
    listener.settimeout(2.0)
    session = LiveSession(asset, MAP, tmp_path / "poses.jsonl", LiveOptions(
        vmc_port=0, send=f"127.0.0.1:{listener.getsockname()[1]}", duration=1.2, calibration_time=5.0,
        record=str(tmp_path / "record.jsonl")))
    assert session.address[0] == "127.0.0.1"
    thread, outcome = start(session)
    client = SimpleUDPClient("127.0.0.1", session.address[1])
    raw = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    client.send(vmc_frame(mapping, stream.calibration, [True] * 8, 0.0))
    assert session.calibrated.wait(5.0)
    raw.sendto(b"\x00garbage", session.address)
    raw.sendto(b"/VMC/Ext/Tra/Pos\x00\x00\x00\x00,sf\x00", session.address)
    last = 40
    for frame in range(last + 1):
        client.send(vmc_frame(mapping, stream.samples[frame], stream.valid[frame], stream.times[frame]))
        time.sleep(0.005)
    client.send(vmc_frame(mapping, stream.samples[5], stream.valid[5], 0.01))        # time going backwards
    unknown = vmc_frame(mapping, stream.samples[0], [True] * 8, 10.0)
    raw.sendto(unknown.dgram.replace(b"Head\x00", b"Hexd\x00"), session.address)
    zero = vmc_frame(mapping, np.zeros((8, 4)), [True] * 8, 11.0)         # zero quaternions: unusable
    client.send(zero)
    deadline = time.monotonic() + 0.6
    while time.monotonic() < deadline:                       # hold the last pose
        client.send(vmc_frame(mapping, stream.samples[last], stream.valid[last], 20.0))
        time.sleep(0.01)
    thread.join(10.0)
    assert "error" not in outcome, outcome.get("error")
    result = outcome["result"]
    assert result.frames >= 5 and result.malformed >= 2 and result.unknown >= 1 and result.backwards >= 1
    assert result.invalid_samples >= 8 and result.gaps >= 1
    assert result.sent == result.frames
    written = check_last_pose(tmp_path / "poses.jsonl", walk, last)
    assert written == result.frames
    received = []
    try:
        while True:
            received.append(listener.recv(65536))
    except socket.timeout:
        pass
    assert received
    samples, malformed = parse_vmc(received[-1])
    assert malformed == 0 and {"root", "Hips", "Head", "LeftUpperArm", "LeftLowerLeg"} <= {s.name for s in samples}
    # The raw samples were recorded as a stream vrz track reads.
    recorded = read_stream(tmp_path / "record.jsonl", mapping.ids)
    assert np.allclose(np.abs(np.sum(recorded.calibration * stream.calibration, axis=-1)), 1.0, atol=1e-6)


def test_live_dtrack_over_loopback(walk, tmp_path):
    folder, asset, mapping, stream, truth = walk
    session = LiveSession(asset, MAP, tmp_path / "poses.jsonl", LiveOptions(dtrack_port=0, send="", duration=1.0))
    thread, outcome = start(session)
    sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)

    def send(counter, samples, valid):
        bodies = [(spec.dtrack, 1.0 if ok else -1.0, (10.0, 1500.0, 20.0), quat.to_matrix(sample))
                  for spec, sample, ok in zip(mapping.sensors, samples, valid)]
        sender.sendto(format_dtrack(counter, 1000.0 + counter / 60.0, bodies), session.address)

    send(1, stream.calibration, [True] * 8)
    assert session.calibrated.wait(5.0)
    sender.sendto(b"6d 1 [0 1.0][0 0 0 0 0 0][1 2 3]\r\n", session.address)      # malformed line
    last = 30
    for frame in range(last + 1):
        send(2 + frame, stream.samples[frame], stream.valid[frame])
        time.sleep(0.005)
    send(10, stream.samples[3], stream.valid[3])                                   # frame counter backwards
    deadline = time.monotonic() + 0.5
    counter = 100
    while time.monotonic() < deadline:
        send(counter, stream.samples[last], stream.valid[last])
        counter += 1
        time.sleep(0.01)
    thread.join(10.0)
    assert "error" not in outcome, outcome.get("error")
    result = outcome["result"]
    assert result.protocol == "dtrack" and result.malformed >= 1 and result.backwards >= 1 and result.sent == 0
    check_last_pose(tmp_path / "poses.jsonl", walk, last)


def test_live_calibration_waits_for_every_sensor(walk, tmp_path):
    folder, asset, mapping, stream, truth = walk
    session = LiveSession(asset, MAP, tmp_path / "poses.jsonl", LiveOptions(dtrack_port=0, send="", calibration_time=0.3))
    thread, outcome = start(session)
    sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sender.sendto(format_dtrack(1, 0.0, [(0, 1.0, (0, 0, 0), np.eye(3))]), session.address)
    thread.join(5.0)
    assert isinstance(outcome.get("error"), BadDataError)
    assert "'pelvis_front'" in str(outcome["error"]) and "'head'" not in str(outcome["error"])
    assert not (tmp_path / "poses.jsonl").exists()           # nothing half-written


def test_live_usage_errors(walk, tmp_path):
    folder, asset, *_ = walk
    result = run("track", "live", "--to", asset, "--map", MAP, "-o", tmp_path / "p.jsonl", "--vmc", "39570",
                 "--dtrack", "39571")
    assert result.exit_code == 2 and "exactly one of --vmc" in single_error_line(result, "track live")
    result = run("track", "live", "--to", asset, "--map", MAP, "-o", tmp_path / "p.jsonl", "--vmc", "39570",
                 "--send", "nowhere")
    assert result.exit_code == 2 and "HOST:PORT" in single_error_line(result, "track live")
