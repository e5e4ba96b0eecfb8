"""``vrz track live --serve``: a real ``vrz serve`` subprocess, track live as a subprocess fed by a python-osc VMC
sender on loopback, and a websockets viewer checking the broadcast poses against the tracker's own output."""

from __future__ import annotations

import contextlib
import json
import os
import socket
import subprocess
import sys
import time

import numpy as np
import pytest
from websockets.sync.client import connect

from conftest import REPO
from support.cli_tools import run, single_error_line
from support.serve_tools import TOKEN, ServeProcess, ws_url
from support.vmc_tools import vmc_frame
from vrz_cli.io.sensor_stream import read_sensor_map, read_stream
from vrz_cli.server.protocol import unpack_pose
from vrz_cli.track import SimulateOptions, load_target, simulate_stream

MAP = REPO / "samples" / "tracking" / "sensors.toml"
WALK = REPO / "samples" / "bvh" / "walk_35_01.bvh"


@pytest.fixture(scope="module")
def served(walk_asset, tmp_path_factory):
    folder = tmp_path_factory.mktemp("track-serve")
    process = ServeProcess([walk_asset], folder)
    yield process
    process.stop()


@pytest.fixture(scope="module")
def clean_stream(tmp_path_factory):
    folder = tmp_path_factory.mktemp("track-serve-stream")
    simulate_stream(WALK, folder / "clean.csv", MAP, SimulateOptions(clean=True))
    mapping = read_sensor_map(MAP)
    return mapping, read_stream(folder / "clean.csv", mapping.ids)


@contextlib.contextmanager
def viewer(origin: str):
    """A websockets client after hello; yields (connection, snapshot)."""
    with connect(ws_url(origin), origin=origin, compression=None, max_size=1 << 24) as connection:
        connection.send(json.dumps({"type": "hello", "protocol": 1, "token": TOKEN}))
        yield connection, next_json(connection, "snapshot")


def next_json(connection, kind: str, timeout: float = 10.0) -> dict:
    deadline = time.monotonic() + timeout
    while True:
        message = connection.recv(timeout=max(deadline - time.monotonic(), 0.001))
        if isinstance(message, str) and json.loads(message).get("type") == kind:
            return json.loads(message)


def fresh_pose(connection, since: float) -> dict:
    """The first pose frame the server stamped at ``since`` or later (its clock is this machine's monotonic one)."""
    deadline = time.monotonic() + 10.0
    while time.monotonic() < deadline:
        message = connection.recv(timeout=5.0)
        if isinstance(message, bytes):
            pose = unpack_pose(message)
            if pose["server_time"] >= since:
                return pose
    raise TimeoutError(f"no pose stamped after {since}")


def free_udp_port() -> int:
    probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    probe.bind(("127.0.0.1", 0))
    port = probe.getsockname()[1]
    probe.close()
    return port


def test_track_live_drives_the_served_avatar(served, walk_asset, clean_stream, tmp_path):
    mapping, stream = clean_stream
    with viewer(served.origin) as (watcher, snapshot):
        drive_and_check(served, walk_asset, mapping, stream, tmp_path, watcher, snapshot)


def drive_and_check(served, walk_asset, mapping, stream, tmp_path, watcher, snapshot):
    from pythonosc.udp_client import SimpleUDPClient

    avatar = snapshot["avatars"][0]
    assert avatar["controllers"] == []
    port = free_udp_port()
    output = tmp_path / "poses.jsonl"
    command = [sys.executable, "-c", "from vrz_cli.cli import main; main()", "track", "live", "--to", str(walk_asset),
               "--map", str(MAP), "--vmc", str(port), "-o", str(output), "--send", "", "--duration", "3",
               "--calibration-time", "20", "--serve", f"{served.origin}/#token={TOKEN}"]
    tracker = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               env={**os.environ, "PYTHONUNBUFFERED": "1"})
    try:
        # The controller is acquired (and the UDP port bound) before calibration starts.
        deadline = time.monotonic() + 60
        while "motion" not in snapshot["avatars"][0]["controllers"]:
            assert time.monotonic() < deadline and tracker.poll() is None, tracker.stderr.read()
            snapshot = next_json(watcher, "snapshot", timeout=60)
        sender = SimpleUDPClient("127.0.0.1", port)
        sender.send(vmc_frame(mapping, stream.calibration, [True] * 8, 0.0))
        time.sleep(0.1)
        last = 40
        for frame in range(last + 1):
            sender.send(vmc_frame(mapping, stream.samples[frame], stream.valid[frame], stream.times[frame]))
            time.sleep(0.005)
        hold = time.monotonic() + 0.5
        while time.monotonic() < hold:                   # the last pose, held
            sender.send(vmc_frame(mapping, stream.samples[last], stream.valid[last], 20.0))
            time.sleep(0.01)
        time.sleep(0.1)
        pose = fresh_pose(watcher, time.monotonic())
        # A second controller of the same entity is refused while track live holds it.
        with connect(ws_url(served.origin), origin=served.origin, compression=None) as second:
            second.send(json.dumps({"type": "hello", "protocol": 1, "token": TOKEN}))
            next_json(second, "snapshot")
            second.send(json.dumps({"type": "controller", "avatar": 0, "entity": "motion", "action": "acquire"}))
            refusal = next_json(second, "controller")
        assert refusal["granted"] is False and "has a controller" in refusal["reason"]
        out, err = tracker.communicate(timeout=60)
    finally:
        if tracker.poll() is None:
            tracker.kill()
            tracker.communicate()
    assert tracker.returncode == 0, err
    assert "poses sent to vrz serve as the motion controller of" in out
    # The broadcast pose is the tracker's last pose (its file), in the server's joint order, to float32.
    lines = output.read_text().splitlines()
    header = json.loads(lines[0])
    written = json.loads(lines[-1])
    assert pose["avatar"] == 0 and pose["rotations"].shape[0] == len(avatar["joints"])
    order = [header["joints"].index(name) for name in avatar["joints"]]
    expected = np.array([[q[1], q[2], q[3], q[0]] for q in written["rotations"]])[order]
    signs = np.sign(np.sum(expected * pose["rotations"], axis=1))[:, None]
    assert np.abs(pose["rotations"] * signs - expected).max() < 1e-6
    root = int(np.flatnonzero(np.array(avatar["parents"]) < 0)[0])
    assert np.abs(pose["translations"][root] - np.array(written["root_translation"])).max() < 1e-5
    skeleton = load_target(walk_asset).skeleton
    assert set(header["joints"]) == set(skeleton.joint_names)
    # Released on exit: the avatar plays its clip again.
    snapshot = next_json(watcher, "snapshot")
    while snapshot["avatars"][0]["controllers"]:
        snapshot = next_json(watcher, "snapshot")


def test_track_live_wrong_token_is_one_error_line(served, walk_asset, tmp_path):
    result = run("track", "live", "--to", walk_asset, "--map", MAP, "--vmc", free_udp_port(), "-o",
                 tmp_path / "p.jsonl", "--send", "", "--serve", f"{served.origin}/#token=wrong-token")
    assert result.exit_code == 1
    assert "bad_token" in single_error_line(result, "track live")
    assert not (tmp_path / "p.jsonl").exists()


def test_track_live_refused_when_the_motion_is_held(served, walk_asset, tmp_path):
    token_file = tmp_path / "token"
    token_file.write_text(TOKEN + "\n")
    with viewer(served.origin) as (holder, snapshot):
        holder.send(json.dumps({"type": "controller", "avatar": 0, "entity": "motion", "action": "acquire"}))
        assert next_json(holder, "controller")["granted"] is True
        name = snapshot["avatars"][0]["name"]
        result = run("track", "live", "--to", walk_asset, "--map", MAP, "--vmc", free_udp_port(), "-o",
                     tmp_path / "p.jsonl", "--send", "", "--serve", served.origin, "--serve-token-file", token_file,
                     "--avatar", name)
        assert result.exit_code == 1
        line = single_error_line(result, "track live")
        assert "refused the motion controller" in line and "has a controller" in line
        result = run("track", "live", "--to", walk_asset, "--map", MAP, "--vmc", free_udp_port(), "-o",
                     tmp_path / "p.jsonl", "--send", "", "--serve", served.origin, "--serve-token-file", token_file,
                     "--avatar", "nobody")
        assert result.exit_code == 1 and "no avatar 'nobody'" in single_error_line(result, "track live")
    result = run("track", "live", "--to", walk_asset, "--map", MAP, "--vmc", free_udp_port(), "-o",
                 tmp_path / "p.jsonl", "--send", "", "--serve", served.origin)
    assert result.exit_code == 2 and "#token" in single_error_line(result, "track live")
    closed = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    closed.bind(("127.0.0.1", 0))            # bound, never listening: the connection is refused
    try:
        result = run("track", "live", "--to", walk_asset, "--map", MAP, "--vmc", free_udp_port(), "-o",
                     tmp_path / "p.jsonl", "--send", "", "--serve",
                     f"http://127.0.0.1:{closed.getsockname()[1]}/#token={TOKEN}")
    finally:
        closed.close()
    assert result.exit_code == 2 and "cannot connect to ws://127.0.0.1:" in single_error_line(result, "track live")
