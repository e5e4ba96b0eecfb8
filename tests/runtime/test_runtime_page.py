"""The runtime page in headless Chromium against a real ``vrz serve`` (a subprocess on 127.0.0.1).

Assets come from ``vrz demo`` (a mocap walk with the mannequin, the
textured CesiumMan, and the walk with a speaking head's morph targets).
A second viewer (a ``websockets`` client) records every pose the server
sends, so what the page drew can be checked against the server's pose of
the same sequence.
"""

from __future__ import annotations

import json
import re
import signal
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from PIL import Image

from runtime.runtime_tools import ARTIFACTS, Viewer, browser_problem, drive, glb_world_position, keep_artifact, require_browser
from vrz_cli.cli import cli

pytestmark = pytest.mark.slow
HAND = "LeftHand"


@pytest.fixture(scope="module")
def demo(tmp_path_factory) -> Path:
    if browser_problem() is not None:
        require_browser()
    folder = tmp_path_factory.mktemp("runtime-demo") / "demo"
    result = CliRunner().invoke(cli, ["demo", "-o", str(folder), "--no-validate"])
    assert result.exit_code == 0, result.output
    return folder


class Serve:
    """``vrz serve`` as a subprocess; ``url`` the page's URL with the token, ``started`` its start (epoch s)."""

    def __init__(self, assets: list[Path], cache: Path, *extra: str):
        self.started = time.time()
        self.process = subprocess.Popen(
            [sys.executable, "-c", "from vrz_cli.cli import main; main()", "serve", *map(str, assets),
             "--port", "0", "--cache", str(cache), *extra],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self.process.stdout.readline()
        match = re.search(r"(http://127\.0\.0\.1:(\d+)/#token=(\S+))", line)
        if not match:
            self.stop()
            pytest.fail(f"vrz serve printed {line!r}; stderr: {self.process.stderr.read()[-2000:]}", pytrace=False)
        self.printed = time.time()
        self.url, self.port, self.token = match.group(1), int(match.group(2)), match.group(3)

    def stop(self) -> None:
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGINT)
            try:
                self.process.wait(20)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(5)

    def __enter__(self) -> "Serve":
        return self

    def __exit__(self, *exc) -> None:
        self.stop()


def _glb(port: int, url: str, folder: Path) -> Path:
    path = folder / Path(url).name
    with urllib.request.urlopen(f"http://127.0.0.1:{port}{url}", timeout=30) as response:
        path.write_bytes(response.read())
    return path


def test_page_animates_the_served_pose(demo, tmp_path):
    require_browser()
    assets = [demo / "walk_35_01", demo / "CesiumMan", demo / "walk_35_01_speaking"]
    with Serve(assets, tmp_path / "cache") as serve, Viewer(serve.port, serve.token) as viewer:
        report = drive("animate", serve.url, tmp_path / "shots", {"avatar": 0, "joint": HAND, "width": 1280, "height": 720})
        applied = report["state"]
        snapshot = viewer.snapshot
        glb = _glb(serve.port, snapshot["avatars"][0]["glb"], tmp_path)
        joints = snapshot["avatars"][0]["joints"]
        held = report["held"]
        pose = viewer.pose(0, held["sequence"])
    assert report["page_errors"] == []
    # Every avatar loaded with its skin's joints matched to the snapshot's in order; the speaking one
    # has its morph targets found by name.
    avatars = {avatar["name"]: avatar for avatar in report["avatars"]}
    assert set(avatars) == {"walk_35_01", "CesiumMan", "walk_35_01_speaking"}
    for avatar in avatars.values():
        assert avatar["loaded"] and avatar["jointMapping"] == "order" and avatar["bones"] == avatar["joints"] > 0
    assert avatars["walk_35_01_speaking"]["morphTargets"] > 0
    # The hand moves between the two readings, and the page drew later sequences and more frames.
    first, second = np.array(report["first"]["position"]), np.array(report["second"]["position"])
    assert np.linalg.norm(second - first) > 0.01
    assert report["second"]["sequence"] > report["first"]["sequence"] > 0
    assert held["frames"] > report["second"]["frames"] > report["first"]["frames"] > 0
    # Paused, the page holds the server's pose of the sequence it reports: the hand within 1 mm of
    # that pose's forward kinematics on the served GLB, placed where the page put the avatar.
    assert pose is not None, f"the second viewer never got sequence {held['sequence']}"
    expected = glb_world_position(glb, joints.index(HAND), *pose) + np.array(avatars["walk_35_01"]["placement"])
    assert np.linalg.norm(np.array(held["position"]) - expected) < 0.001, (held["position"], expected.tolist())
    assert applied["receivedDeltas"] > 0 and applied["lastAppliedSequence"] >= held["sequence"]
    # The screenshots show the motion (they differ) and are kept.
    shots = tmp_path / "shots"
    a = np.asarray(Image.open(shots / "first.png").convert("RGB"), dtype=np.int16)
    b = np.asarray(Image.open(shots / "second.png").convert("RGB"), dtype=np.int16)
    assert a.shape == (720, 1280, 3) and np.abs(a - b).max(axis=2).astype(bool).sum() > 500
    assert a.std() > 10   # not a blank canvas
    keep_artifact(shots / "held.png", "runtime_page.png")
    (ARTIFACTS / "first_frame.json").write_text(json.dumps({
        "serve_start_to_url_s": serve.printed - serve.started,
        "serve_start_to_first_frame_s": report["first_frame_epoch_ms"] / 1000 - serve.started,
        "page_load_to_first_frame_s": report["first_frame_ms"] / 1000,
    }, indent=1) + "\n")


def test_page_reports_applied_sequences(demo, tmp_path):
    """The page's `applied` reports reach the server: a second viewer is told nothing, so read them
    back from what the page says it sent against what the viewer saw the server send."""
    require_browser()
    with Serve([demo / "walk_35_01"], tmp_path / "cache") as serve, Viewer(serve.port, serve.token) as viewer:
        report = drive("animate", serve.url, tmp_path / "shots", {"avatar": 0, "joint": HAND, "gap_ms": 300})
        sent = [sequence for avatar, sequence in viewer.order if avatar == 0]
    assert report["state"]["appliedReports"] > 0
    last = report["state"]["lastReport"]
    assert last["type"] == "applied" and last["avatar"] == 0 and last["rendered_frames"] > 0
    assert min(sent) <= last["sequence"] <= max(sent)


def test_wrong_token_is_refused_on_the_page(demo, tmp_path):
    require_browser()
    with Serve([demo / "walk_35_01"], tmp_path / "cache") as serve:
        url = serve.url.split("#")[0] + "#token=wrong-token-for-this-test"
        report = drive("refused", url, tmp_path / "shots", {})
    state = report["state"]
    assert state["snapshots"] == 0 and state["receivedDeltas"] == 0
    assert any("bad_token" in error or "refused" in error for error in state["errors"]), state["errors"]
    assert report["reconnects"] == 0


def test_enter_vr_under_iwer(demo, tmp_path):
    """?xr=emulate loads IWER (an emulated Quest 3): Enter VR starts an immersive-vr session in the
    local-floor space and frames render with the viewer's eyes 1.6 m above the floor."""
    require_browser()
    with Serve([demo / "walk_35_01"], tmp_path / "cache") as serve:
        url = serve.url.replace("/#", "/?xr=emulate#")
        report = drive("xr", url, tmp_path / "shots", {"avatar": 0, "joint": HAND})
    assert report["page_errors"] == []
    assert report["before"] == {"presenting": False, "button": "ENTER VR"}
    xr = report["xr_later"]
    assert xr["presenting"] and xr["mode"] == "immersive-vr" and xr["referenceSpace"] == "local-floor"
    assert xr["frames"] > report["xr"]["frames"] > 5
    assert xr["viewer"][1] == pytest.approx(1.6, abs=0.01)
    keep_artifact(tmp_path / "shots" / "xr.png", "runtime_xr.png")


def test_say_plays_spatial_speech_with_the_lips(demo, tmp_path):
    """The say box runs speech-sync on the server; the page plays the audio through an HRTF panner at the
    avatar's head, started early by the distance / 343 m/s and the audio latency so that it is heard when
    the lips of its first sound are drawn."""
    require_browser()
    with Serve([demo / "walk_35_01_speaking"], tmp_path / "cache") as serve:
        report = drive("say", serve.url, tmp_path / "shots", {"text": "Hello there."})
    assert report["page_errors"] == []
    assert report["state"]["errors"] == []
    speech = report["speech"]
    assert speech["panningModel"] == "HRTF" and speech["audio"].startswith("/assets/0/") and speech["duration"] > 0.3
    head, listener = np.array(speech["head"]), np.array(report["camera"]["position"])
    assert 1.2 < head[1] < 1.8   # the panner is at the head joint, not the avatar's feet
    assert speech["distance"] == pytest.approx(np.linalg.norm(head - listener), abs=0.05)
    travel = speech["heardLocal"] - speech["sourceStartLocal"]
    assert travel == pytest.approx(speech["latency"] + speech["distance"] / 343.0, abs=1e-6)
    assert speech["lead"] > 0   # scheduled ahead, nothing skipped
    # Heard when drawn: the lips of start_server_time are drawn at that time less the clock offset plus
    # the page's interpolation delay (2 frames of the avatar's rate + 20 ms).
    delay = 2 / report["avatars"][0]["fps"] + 0.02
    lips = speech["startServerTime"] - report["state"]["clockOffset"] + delay
    assert speech["heardLocal"] == pytest.approx(lips, abs=0.02)
    assert abs(speech["heardLocal"] - speech["lipsLocal"]) < 0.001


def test_click_on_the_floor_walks_there(demo, tmp_path):
    """A floor pick sends walk_to in the avatar's own floor frame (its place in the row taken off); with
    --graph the server plans the walk and the avatar plays it."""
    require_browser()
    with Serve([demo / "walk_35_01"], tmp_path / "cache", "--graph", str(demo / "walk_graph")) as serve:
        report = drive("walk", serve.url, tmp_path / "shots", {"x": 1.0, "z": 0.0})
    assert report["page_errors"] == [] and report["state"]["errors"] == []
    placement = report["avatars"][0]["placement"]
    sent = report["sent"]
    assert sent["type"] == "walk_to" and sent["avatar"] == 0
    assert (sent["x"], sent["z"]) == pytest.approx((1.0 - placement[0], 0.0 - placement[2]), abs=1e-6)
    walk = report["state"]["lastWalk"]
    assert walk["type"] == "walk" and walk["avatar"] == 0 and walk["frame_count"] > 0
    assert (walk["x"], walk["z"]) == pytest.approx((sent["x"], sent["z"]), abs=1e-6)
