"""VMC out to a python-osc receiver on loopback, and the ``vrz serve`` command's bad input."""

from __future__ import annotations

import asyncio
import math
import socket
import threading

import numpy as np
from pythonosc.dispatcher import Dispatcher
from pythonosc.osc_server import BlockingOSCUDPServer

from support.cli_tools import run, single_error_line
from support.serve_tools import running_server
from vrz_cli.io.vmc import unity_bone_names
from vrz_cli.usd.live import read_scene
from vrz_cli.usd.stage import Asset


class _Receiver:
    """A python-osc VMC receiver: each completed frame is (bones {name: (pos, quat)}, root, time)."""

    def __init__(self) -> None:
        self.frames: list[tuple[dict, tuple, float]] = []
        self._bones: dict = {}
        self._root = None
        dispatcher = Dispatcher()
        dispatcher.map("/VMC/Ext/Bone/Pos", self._bone)
        dispatcher.map("/VMC/Ext/Root/Pos", self._root_pose)
        dispatcher.map("/VMC/Ext/T", self._time)
        self.server = BlockingOSCUDPServer(("127.0.0.1", 0), dispatcher)
        self.port = self.server.server_address[1]
        self.thread = threading.Thread(target=self.server.serve_forever, daemon=True)
        self.thread.start()

    def _bone(self, address, name, *values):
        self._bones[name] = (values[:3], values[3:7])

    def _root_pose(self, address, name, *values):
        self._root = (values[:3], values[3:7])

    def _time(self, address, value):
        self.frames.append((self._bones, self._root, value))
        self._bones, self._root = {}, None

    def close(self) -> None:
        self.server.shutdown()
        self.server.server_close()


def test_vmc_bone_messages_carry_the_streamed_pose(walk_asset, tmp_path):
    scene = read_scene(Asset.open(walk_asset))
    clip = scene.clips[0]
    receiver = _Receiver()

    async def scenario():
        async with running_server([walk_asset], tmp_path, vmc=("127.0.0.1", receiver.port)):
            await asyncio.sleep(1.0)

    try:
        asyncio.run(scenario())
    finally:
        receiver.close()
    assert len(receiver.frames) > 60
    bones = unity_bone_names(scene.hanim)
    assert {"Hips", "LeftUpperArm", "RightLowerLeg", "Head"} <= set(bones.values())
    checked = 0
    for received, root, clip_time in receiver.frames:
        position = clip_time * clip.frames_per_second
        if abs(position - round(position)) < 1e-3:
            continue  # float32 time on a frame boundary: either frame may be meant
        frame = min(int(math.floor(position)), clip.frame_count - 1)
        assert set(received) == set(bones.values())
        for joint, name in bones.items():
            (x, y, z), (qx, qy, qz, qw) = received[name]
            # VMC is Unity's left-handed frame: Z mirrored.
            np.testing.assert_allclose((x, y, -z), clip.translations[frame, joint], atol=1e-5)
            np.testing.assert_allclose((-qx, -qy, qz, qw), clip.rotations[frame, joint], atol=1e-5)
        np.testing.assert_allclose(root[1], np.array(clip.rotations[frame, scene.root]) * (-1, -1, 1, 1), atol=1e-5)
        checked += 1
    assert checked > 50


def test_a_bad_token_file_is_one_error_line(walk_asset, tmp_path):
    short = tmp_path / "short"
    short.write_text("abc\n")
    binary = tmp_path / "binary"
    binary.write_bytes(b"\xff" * 40)
    for path in (short, binary):
        result = run("serve", walk_asset, "--token-file", path, "--port", "0")
        assert result.exit_code == 1, result.output
        assert "token" in single_error_line(result, "serve")


def test_bad_usage_is_one_error_line(walk_asset, tmp_path):
    result = run("serve", walk_asset, "--vmc", "nohost", "--port", "0")
    assert result.exit_code == 2
    assert "--vmc" in single_error_line(result, "serve")
    result = run("serve", tmp_path, "--port", "0")
    assert result.exit_code == 2
    assert "not a vrz asset" in single_error_line(result, "serve")


def test_a_port_in_use_is_one_error_line(walk_asset, tmp_path):
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        result = run("serve", walk_asset, "--port", port, "--cache", tmp_path / "cache")
    assert result.exit_code == 2
    assert "cannot listen" in single_error_line(result, "serve")


def test_listening_beyond_loopback_warns(walk_asset, tmp_path, caplog):
    from vrz_cli.serve import ServeOptions, make_server

    with caplog.at_level("WARNING", logger="vrz_cli"):
        make_server([walk_asset], ServeOptions(host="0.0.0.0", port=0, cache=tmp_path / "cache"))
    assert any("0.0.0.0" in record.getMessage() and record.levelname == "WARNING" for record in caplog.records)
    caplog.clear()
    with caplog.at_level("WARNING", logger="vrz_cli"):
        server = make_server([walk_asset], ServeOptions(port=0, cache=tmp_path / "cache", runtime=tmp_path))
    assert not any("0.0.0.0" in record.getMessage() for record in caplog.records)
    assert len(server.token) >= 32
