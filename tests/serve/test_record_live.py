"""Recording remote controllers into the motion layer, the journal after ``kill -9``, and live layers."""

from __future__ import annotations

import asyncio
import hashlib
import json
import math
import signal
import sys
import time

import numpy as np
import pytest

from support.serve_tools import ServeProcess, client, next_json, running_server
from vrz_cli.server import protocol
from vrz_cli.server.journal import JOURNAL_NAME
from vrz_cli.usd.live import read_scene
from vrz_cli.usd.stage import Asset

JOINTS = 31


def _rotation(angle: float) -> np.ndarray:
    rotations = np.zeros((JOINTS, 4), dtype=np.float32)
    rotations[:, 0] = math.sin(angle / 2)
    rotations[:, 3] = math.cos(angle / 2)
    return rotations


async def _puppeteer(origin: str, frames: int, rate: float = 120.0) -> dict:
    """Acquire avatar 0's motion and send ``frames`` poses (rotation about X by 0.01 rad per frame)."""
    async with client(origin) as (connection, _):
        await connection.send(json.dumps({"type": "controller", "avatar": 0, "entity": "motion", "action": "acquire"}))
        reply = await next_json(connection, "controller")
        start = time.monotonic()
        for index in range(frames):
            translations = np.zeros((JOINTS, 3), dtype=np.float32)
            translations[0] = (0.0, 1.0, 0.001 * index)
            await connection.send(protocol.pack_pose(0, index, 0.0, 0.0, _rotation(0.01 * index), translations,
                                                     np.zeros(0, dtype=np.float32)))
            await asyncio.sleep(max(0.0, start + (index + 1) / rate - time.monotonic()))
        await asyncio.sleep(0.3)
        return reply


def _file_digests(folder) -> dict:
    return {path.name: hashlib.sha256(path.read_bytes()).hexdigest() for path in folder.iterdir() if path.is_file()}


def _recorded_clip(folder, name: str = "recorded"):
    scene = read_scene(Asset.open(folder))
    return scene.clip(name)


def test_record_writes_the_controllers_motion_as_a_clip_on_stop_and_nothing_else(walk_copy, tmp_path):
    before = _file_digests(walk_copy)

    async def scenario():
        async with running_server([walk_copy], tmp_path, record=True) as server:
            reply = await _puppeteer(server.origin, 60)
            assert (walk_copy / JOURNAL_NAME).is_file()
        return reply

    assert asyncio.run(scenario())["granted"] is True
    after = _file_digests(walk_copy)
    assert JOURNAL_NAME not in after
    assert {name for name in before if before[name] != after.get(name)} == {"motion.usda"}
    clip = _recorded_clip(walk_copy)
    assert clip is not None and clip.frames_per_second == 120.0
    assert 45 <= clip.frame_count <= 75
    # The last frame holds the last pose sent (rotation 0.59 rad about X).
    np.testing.assert_allclose(clip.rotations[-1, 1], _rotation(0.59)[1], atol=1e-5)
    np.testing.assert_allclose(clip.translations[-1, 0], (0.0, 1.0, 0.059), atol=1e-5)


def test_without_record_nothing_is_written(walk_copy, tmp_path):
    before = _file_digests(walk_copy)

    async def scenario():
        async with running_server([walk_copy], tmp_path) as server:
            await _puppeteer(server.origin, 20)

    asyncio.run(scenario())
    assert _file_digests(walk_copy) == before


def test_the_journal_survives_kill_9_and_is_replayed_on_the_next_start(walk_copy, tmp_path):
    served = ServeProcess([walk_copy], tmp_path, "--record")
    try:
        asyncio.run(_puppeteer(served.origin, 120))
        # The killed server loses at most the last second: the journal is on disk already.
        served.process.send_signal(signal.SIGKILL)
        served.process.wait(timeout=30)
    finally:
        if served.process.poll() is None:
            served.process.kill()
    journal = walk_copy / JOURNAL_NAME
    assert journal.is_file() and journal.stat().st_size > 100 * (8 + 28 * JOINTS)
    assert _recorded_clip(walk_copy) is None

    again = ServeProcess([walk_copy], tmp_path)
    code, out, err = again.stop(signal.SIGTERM)
    assert code == 0, err
    assert "replayed a recording journal into walk_35_01:recorded" in out
    assert not journal.exists()
    clip = _recorded_clip(walk_copy)
    assert clip is not None and 110 <= clip.frame_count <= 130
    np.testing.assert_allclose(clip.rotations[-1, 5], _rotation(1.19)[5], atol=1e-5)


def test_a_layer_rewritten_by_speech_sync_is_reloaded_and_pushed_within_a_second(walk_copy, tmp_path):
    async def scenario():
        async with running_server([walk_copy], tmp_path) as server:
            async with client(server.origin) as (connection, snapshot):
                process = await asyncio.create_subprocess_exec(
                    sys.executable, "-c", "from vrz_cli.cli import main; main()", "speech-sync", str(walk_copy),
                    "--text", "Hello there.", "--add-face", "-o", str(walk_copy),
                    stdout=asyncio.subprocess.PIPE, stderr=asyncio.subprocess.PIPE)
                changed = None
                waiter = asyncio.ensure_future(process.communicate())
                deadline = time.monotonic() + 120
                while time.monotonic() < deadline:
                    message = await next_json(connection, "snapshot", timeout=120)
                    if message["avatars"][0]["blend_shapes"]:
                        changed = message
                        break
                pushed = time.monotonic()
                out, err = await waiter
                finished = time.monotonic()
                reloads = list(server.worker.reloads)
        return snapshot, changed, process.returncode, err, pushed, finished, reloads

    snapshot, changed, code, err, pushed, finished, reloads = asyncio.run(scenario())
    assert code == 0, err
    assert snapshot["avatars"][0]["blend_shapes"] == []
    assert changed is not None
    avatar = changed["avatars"][0]
    assert len(avatar["blend_shapes"]) == 15 and "jawOpen" in avatar["blend_shapes"]
    assert avatar["glb"] != snapshot["avatars"][0]["glb"]
    # Within a second of the writer finishing (its own exit included).
    assert pushed - finished < 1.0
    # Only what speech-sync wrote was reloaded: its layer and the root layer's time range.
    assert reloads and all(set(entities) <= {"speech", "root"} for entities in reloads)
    glb = (tmp_path / "cache" / avatar["glb"].split("/")[-1]).read_bytes()
    length = int.from_bytes(glb[12:16], "little")
    document = json.loads(glb[20:20 + length])
    assert any(primitive.get("targets") for mesh in document["meshes"] for primitive in mesh["primitives"])


def test_walk_to_synthesises_on_the_graph_and_streams_the_walk(walk_asset, walk_graph, tmp_path):
    async def scenario():
        async with running_server([walk_asset], tmp_path, graph=walk_graph) as server:
            async with client(server.origin) as (connection, _):
                await connection.send(json.dumps({"type": "walk_to", "avatar": 0, "x": 1.0, "z": 2.0}))
                walk = snapshot = None
                poses = []
                while walk is None or snapshot is None or len(poses) < 10:
                    message = await asyncio.wait_for(connection.recv(), 60)
                    if isinstance(message, bytes):
                        if walk is not None and snapshot is not None:
                            poses.append(protocol.unpack_pose(message))
                        continue
                    decoded = json.loads(message)
                    if decoded["type"] == "walk":
                        walk = decoded
                    elif decoded["type"] == "snapshot" and decoded["avatars"][0]["clip"] == "walk_to":
                        snapshot = decoded
            async with running_server([walk_asset], tmp_path) as plain:
                async with client(plain.origin) as (connection, _):
                    await connection.send(json.dumps({"type": "walk_to", "avatar": 0, "x": 1.0, "z": 2.0}))
                    unavailable = await next_json(connection, "error")
        return walk, snapshot, poses, unavailable

    walk, snapshot, poses, unavailable = asyncio.run(scenario())
    assert walk["reached"] is True and walk["frame_count"] > 30
    avatar = snapshot["avatars"][0]
    assert avatar["clip"] == "walk_to" and "walk_to" in [clip["name"] for clip in avatar["clips"]]
    assert all(pose["clip_time"] < walk["frame_count"] / 120 for pose in poses)
    assert unavailable["code"] == "unavailable"
    # The walk's first frames start near the origin and move towards the goal.
    assert np.linalg.norm(poses[0]["translations"][0, [0, 2]]) < 1.0


def test_say_serves_the_audio_and_streams_the_visemes_in_time(speaking_asset, walk_asset, tmp_path):
    import http.client

    from vrz_cli.usd.live import live_speech

    expected = live_speech(Asset.open(speaking_asset), "Open wide.", 120.0)

    async def scenario():
        async with running_server([speaking_asset, walk_asset], tmp_path) as server:
            async with client(server.origin) as (connection, snapshot), client(server.origin) as (viewer, _):
                await connection.send(json.dumps({"type": "say", "avatar": 0, "text": "Open wide."}))
                speech = await next_json(viewer, "speech", timeout=30)
                end = speech["weights_start_server_time"] + speech["frame_count"] / speech["frames_per_second"]
                poses = []
                while True:
                    message = await asyncio.wait_for(viewer.recv(), 10)
                    if isinstance(message, bytes):
                        pose = protocol.unpack_pose(message)
                        if pose["avatar"] == 0:
                            poses.append(pose)
                            if pose["server_time"] > end + 0.2:
                                break
                await connection.send(json.dumps({"type": "say", "avatar": 1, "text": "Hi."}))
                faceless = await next_json(connection, "error", timeout=30)
            port = server.port

            def fetch():
                http_connection = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
                http_connection.request("GET", speech["audio"])
                response = http_connection.getresponse()
                return response.status, response.read()

            status, wav = await asyncio.get_running_loop().run_in_executor(None, fetch)
        return snapshot, speech, poses, faceless, status, wav

    snapshot, speech, poses, faceless, status, wav = asyncio.run(scenario())
    names = snapshot["avatars"][0]["blend_shapes"]
    assert speech["avatar"] == 0 and speech["text"] == "Open wide."
    assert speech["frame_count"] == len(expected.weights) and speech["duration"] == pytest.approx(expected.duration)
    assert speech["start_server_time"] - speech["weights_start_server_time"] == pytest.approx(
        expected.preroll_frames / 120.0)
    assert speech["head_joint"] == "Head"
    assert status == 200 and wav[:4] == b"RIFF" and wav == expected.wav
    columns = [names.index(name) for name in expected.names]
    during = 0
    for pose in poses:
        row = math.floor((pose["server_time"] - speech["weights_start_server_time"]) * 120.0)
        if 0 <= row < len(expected.weights):
            np.testing.assert_allclose(pose["weights"][columns], expected.weights[row], atol=1e-6)
            during += 1
    assert during > 0.8 * len(expected.weights)
    assert max(pose["weights"][names.index("jawOpen")] for pose in poses) > 0.2
    assert faceless["code"] == "say_failed" and "viseme" in faceless["message"]


def test_speech_sync_authors_the_audio_as_spatial_at_the_head(speaking_asset):
    from pxr import UsdGeom, UsdMedia

    asset = Asset.open(speaking_asset)
    prim = asset.stage.GetPrimAtPath(asset.default_prim.GetPath().AppendChild("SpeechAudio"))
    audio = UsdMedia.SpatialAudio(prim)
    assert audio.GetAuralModeAttr().Get() == UsdMedia.Tokens.spatial
    assert prim.GetCustomDataByKey("vrz:headJoint") == "Head"
    position = UsdGeom.Xformable(prim).ComputeLocalToWorldTransform(0).ExtractTranslation()
    # The walk's head when the audio starts: about 1.5 m up (the bind pose would put it 0.4 m above the hips).
    assert 1.2 < position[1] < 1.8


def test_a_symlink_where_the_journal_goes_is_never_written_through(walk_copy, tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("keep me\n")
    (walk_copy / JOURNAL_NAME).symlink_to(victim)

    async def scenario():
        async with running_server([walk_copy], tmp_path, record=True) as server:
            async with client(server.origin) as (connection, _):
                await connection.send(json.dumps({"type": "controller", "avatar": 0, "entity": "motion",
                                                  "action": "acquire"}))
                await next_json(connection, "controller")
                await connection.send(protocol.pack_pose(0, 0, 0.0, 0.0, _rotation(0.1), np.zeros((JOINTS, 3), "f4"),
                                                         np.zeros(0, "f4")))
                return await next_json(connection, "error")

    error = asyncio.run(scenario())
    assert error["code"] == "record_failed"
    assert victim.read_text() == "keep me\n"
    assert _recorded_clip(walk_copy) is None
