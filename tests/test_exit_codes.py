"""One exit-code table for every subcommand (README "Exit codes", vrz_cli/errors.py).

For each subcommand: an existing output (without ``--force``) is 2, a missing
input is 2, an input or output the kernel refuses (permission denied) is 2,
bad data is 1, and a bad option value is 2 — each with one
``vrz <cmd>: error:`` line on stderr and no traceback. The inputs are real:
files cut short or filled with garbage, entries made unreadable, outputs
under ``/sys`` (where nobody, not even root, may create files).
"""

from __future__ import annotations

import random
import shutil
from pathlib import Path

import pytest

from conftest import BVH_DIR, SHARED_DATA
from support import hostile
from vrz_cli.build_graph import BuildGraphOptions, build_graph
from support.cli_tools import run
from vrz_cli.cli import cli
from vrz_cli.hanim_skeleton import HanimSkeletonOptions, hanim_skeleton
from vrz_cli.import_bvh import ImportBvhOptions, import_bvh

REPO = Path(__file__).resolve().parent.parent
SAMPLES = REPO / "samples"
MUSCLES = SAMPLES / "muscles" / "hanim_loa2.toml"
SENSORS = SAMPLES / "tracking" / "sensors.toml"
OSIM = SHARED_DATA / "opensim" / "arm26.osim"


def _track_stream(world, unreadable: bool = False) -> Path:
    """A sensor stream simulated on the world's BVH (made once), or an unreadable one."""
    from vrz_cli.track import simulate_stream

    if unreadable:
        path = world.root / "secret.csv"
        return path if path.exists() else hostile.unreadable_file(path, "time,sensor,qw,qx,qy,qz\n")
    path = world.root / "track.csv"
    if not path.exists():
        simulate_stream(world.bvh, path, SENSORS)
    return path
DENIED = Path("/sys/vrz-exit-code-test")  # sysfs refuses new files to everyone: EACCES


class World:
    """Inputs of every kind, made once per module."""

    def __init__(self, root: Path):
        self.root = root
        self.bvh = root / "walk.bvh"
        shutil.copy(BVH_DIR / "35_17.bvh", self.bvh)
        self.broken_bvh = root / "broken.bvh"
        self.broken_bvh.write_text("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 zero\n}\n")
        self.unreadable_bvh = hostile.unreadable_file(root / "secret.bvh")
        self.vrm = root / "robot.vrm"
        shutil.copy(SAMPLES / "gltf" / "debug_robot.vrm", self.vrm)
        self.garbage_glb = root / "garbage.glb"
        self.garbage_glb.write_bytes(b"glTF\x02\x00\x00\x00" + random.Random(3).randbytes(200))
        self.unreadable_glb = hostile.unreadable_file(root / "secret.glb", "glTF")
        self.asset = import_bvh(self.bvh, root / "assets", ImportBvhOptions(skin=None)).asset_path.parent
        self.reference = hanim_skeleton(root / "reference", HanimSkeletonOptions(loa=1, skin=None)).asset_path.parent
        self.corrupt = root / "corrupt" / "walk"
        shutil.copytree(self.asset, self.corrupt)
        (self.corrupt / "walk.usda").write_bytes(random.Random(5).randbytes(2000))
        self.unreadable = root / "unreadable" / "walk"
        shutil.copytree(self.asset, self.unreadable)
        (self.unreadable / "walk.usda").unlink()
        hostile.unreadable_file(self.unreadable / "walk.usda", "#usda 1.0\n")
        walks = root / "walks"
        walks.mkdir()
        clips = [import_bvh(SAMPLES / "bvh" / f"walk_{name}.bvh", walks, ImportBvhOptions(skin=None)).asset_path.parent
                 for name in ("16_23", "16_27")]
        self.clips = clips
        self.graph = build_graph(clips, root / "walkgraph", BuildGraphOptions(strategy="S0", cycle=True)).asset_path.parent
        self.taken = root / "taken"  # an existing output of each kind, per case below
        self.taken.mkdir()
        self.broken_osim = root / "broken.osim"
        self.broken_osim.write_text(OSIM.read_text(encoding="utf-8")[:5000], encoding="utf-8")  # cut inside an element
        self.unreadable_osim = hostile.unreadable_file(root / "secret.osim", "<OpenSimDocument/>")
        self.text_file = root / "secret.txt"
        hostile.unreadable_file(self.text_file, "hello")

    def existing(self, kind: str) -> Path:
        """An output that exists: a vrz asset made by the step of ``kind`` (so only ``--force`` may replace it)."""
        name = kind.replace("-", "_")
        target = self.taken / name
        if kind == "import-bvh":
            if not target.exists():
                import_bvh(self.bvh, target, ImportBvhOptions(skin=None))  # target/walk: the output of walk.bvh
            return target
        if not target.exists():
            shutil.copytree(self.asset, target)
            (target / "walk.usda").rename(target / f"{name}.usda")
        return target


@pytest.fixture(scope="module")
def world(tmp_path_factory) -> World:
    return World(tmp_path_factory.mktemp("world"))


# (case, subcommand, arguments from the world, expected exit code)
CASES = [
    ("exists", "import-bvh", lambda w: ["import-bvh", w.bvh, "-o", w.existing("import-bvh"), "--skin", "none"], 2),
    ("missing", "import-bvh", lambda w: ["import-bvh", w.root / "nope.bvh", "-o", w.root / "o1"], 2),
    ("unreadable", "import-bvh", lambda w: ["import-bvh", w.unreadable_bvh, "-o", w.root / "o2"], 2),
    ("denied", "import-bvh", lambda w: ["import-bvh", w.bvh, "-o", DENIED, "--skin", "none"], 2),
    ("bad data", "import-bvh", lambda w: ["import-bvh", w.broken_bvh, "-o", w.root / "o3"], 1),
    ("bad option", "import-bvh", lambda w: ["import-bvh", w.bvh, "-o", w.root / "o4", "--scale", "0"], 2),
    ("exists", "import-character", lambda w: ["import-character", w.vrm, "-o", w.existing("import-character")], 2),
    ("missing", "import-character", lambda w: ["import-character", w.root / "nope.vrm", "-o", w.root / "c1"], 2),
    ("unreadable", "import-character", lambda w: ["import-character", w.unreadable_glb, "-o", w.root / "c2"], 2),
    ("denied", "import-character", lambda w: ["import-character", w.vrm, "-o", DENIED], 2),
    ("bad data", "import-character", lambda w: ["import-character", w.garbage_glb, "-o", w.root / "c3"], 1),
    ("bad option", "import-character", lambda w: ["import-character", w.vrm, "-o", w.root / "c4", "--fps", "-24"], 2),
    ("missing", "export-bvh", lambda w: ["export-bvh", w.root / "nope", "-o", w.root / "e1.bvh"], 2),
    ("unreadable", "export-bvh", lambda w: ["export-bvh", w.unreadable, "-o", w.root / "e2.bvh"], 2),
    ("denied", "export-bvh", lambda w: ["export-bvh", w.asset, "-o", DENIED], 2),
    ("bad data", "export-bvh", lambda w: ["export-bvh", w.corrupt, "-o", w.root / "e3.bvh"], 1),
    ("missing", "export-gltf", lambda w: ["export-gltf", w.root / "nope", "-o", w.root / "g1.glb", "--no-validate"], 2),
    ("unreadable", "export-gltf", lambda w: ["export-gltf", w.unreadable, "-o", w.root / "g2.glb", "--no-validate"], 2),
    ("denied", "export-gltf", lambda w: ["export-gltf", w.asset, "-o", DENIED, "--no-validate"], 2),
    ("bad data", "export-gltf", lambda w: ["export-gltf", w.corrupt, "-o", w.root / "g3.glb", "--no-validate"], 1),
    ("exists", "retarget", lambda w: ["retarget", w.asset, "--to", w.reference, "-o", w.existing("retarget")], 2),
    ("missing", "retarget", lambda w: ["retarget", w.root / "nope", "--to", w.reference, "-o", w.root / "r1"], 2),
    ("unreadable", "retarget", lambda w: ["retarget", w.unreadable, "--to", w.reference, "-o", w.root / "r2"], 2),
    ("denied", "retarget", lambda w: ["retarget", w.asset, "--to", w.reference, "-o", DENIED], 2),
    ("bad data", "retarget", lambda w: ["retarget", w.corrupt, "--to", w.reference, "-o", w.root / "r3"], 1),
    ("bad option", "retarget", lambda w: ["retarget", w.asset, "--to", w.reference, "-o", w.root / "r4", "--ground-height", "nan"], 2),
    ("missing", "validate", lambda w: ["validate", w.root / "nope"], 2),
    ("bad data", "validate", lambda w: ["validate", w.corrupt], 1),
    ("missing", "info", lambda w: ["info", w.root / "nope"], 2),
    ("unreadable", "info", lambda w: ["info", w.unreadable], 2),
    ("bad data", "info", lambda w: ["info", w.corrupt], 1),
    ("exists", "hanim skeleton", lambda w: ["hanim", "skeleton", "-o", w.reference], 2),
    ("denied", "hanim skeleton", lambda w: ["hanim", "skeleton", "-o", DENIED], 2),
    ("bad option", "hanim skeleton", lambda w: ["hanim", "skeleton", "--loa", "9", "-o", w.root / "h1"], 2),
    ("exists", "speech-sync", lambda w: ["speech-sync", w.asset, "--text", "Hi.", "-o", w.existing("speech-sync")], 2),
    ("missing", "speech-sync", lambda w: ["speech-sync", w.root / "nope", "--text", "Hi.", "-o", w.root / "s1"], 2),
    ("unreadable", "speech-sync", lambda w: ["speech-sync", w.asset, "--text-file", w.text_file, "-o", w.root / "s2"], 2),
    ("denied", "speech-sync", lambda w: ["speech-sync", w.asset, "--text", "Hi.", "--add-face", "-o", DENIED], 2),
    ("bad data", "speech-sync", lambda w: ["speech-sync", w.corrupt, "--text", "Hi.", "-o", w.root / "s3"], 1),
    ("bad option", "speech-sync", lambda w: ["speech-sync", w.asset, "--text", "Hi.", "-o", w.root / "s4", "--fps", "0"], 2),
    ("exists", "build-graph", lambda w: ["build-graph", *w.clips, "-o", w.existing("build-graph")], 2),
    ("missing", "build-graph", lambda w: ["build-graph", w.root / "nope", "-o", w.root / "b1"], 2),
    ("unreadable", "build-graph", lambda w: ["build-graph", w.unreadable, "-o", w.root / "b2"], 2),
    ("denied", "build-graph", lambda w: ["build-graph", *w.clips, "-o", DENIED], 2),
    ("bad data", "build-graph", lambda w: ["build-graph", w.corrupt, "-o", w.root / "b3"], 1),
    ("bad option", "build-graph", lambda w: ["build-graph", *w.clips, "-o", w.root / "b4", "--threshold", "-1"], 2),
    ("exists", "synth", lambda w: ["synth", w.graph, "--navigate", "1,1", "-o", w.existing("synth")], 2),
    ("missing", "synth", lambda w: ["synth", w.root / "nope", "--navigate", "1,1", "-o", w.root / "y1"], 2),
    ("unreadable", "synth", lambda w: ["synth", w.unreadable, "--navigate", "1,1", "-o", w.root / "y2"], 2),
    ("denied", "synth", lambda w: ["synth", w.graph, "--navigate", "1,1", "-o", DENIED], 2),
    ("bad data", "synth", lambda w: ["synth", w.corrupt, "--navigate", "1,1", "-o", w.root / "y3"], 1),
    ("bad option", "synth", lambda w: ["synth", w.graph, "--navigate", "1,1", "-o", w.root / "y4", "--duration", "0"], 2),
    ("missing", "graph-eval", lambda w: ["graph-eval", w.root / "nope", "-o", w.root / "v1"], 2),
    ("denied", "graph-eval", lambda w: ["graph-eval", w.graph, "--resolution", "2", "--sweep", "1", "-o", DENIED], 2),
    ("bad data", "graph-eval", lambda w: ["graph-eval", w.corrupt, "-o", w.root / "v3"], 1),
    ("bad option", "graph-eval", lambda w: ["graph-eval", w.graph, "-o", w.root / "v4", "--extent", "0"], 2),
    ("exists", "bake-muscles", lambda w: ["bake-muscles", w.asset, "--muscles", MUSCLES, "-o", w.existing("bake-muscles")], 2),
    ("missing", "bake-muscles", lambda w: ["bake-muscles", w.root / "nope", "--muscles", MUSCLES, "-o", w.root / "m1"], 2),
    ("unreadable", "bake-muscles", lambda w: ["bake-muscles", w.unreadable, "--muscles", MUSCLES, "-o", w.root / "m2"], 2),
    ("denied", "bake-muscles", lambda w: ["bake-muscles", w.asset, "--muscles", MUSCLES, "-o", DENIED], 2),
    ("bad data", "bake-muscles", lambda w: ["bake-muscles", w.corrupt, "--muscles", MUSCLES, "-o", w.root / "m3"], 1),
    ("bad option", "bake-muscles", lambda w: ["bake-muscles", w.asset, "--muscles", MUSCLES, "--mesh", "cube", "-o", w.root / "m4"], 2),
    ("exists", "track stream", lambda w: ["track", "stream", _track_stream(w), "--to", w.asset, "--map", SENSORS, "-o", w.existing("track")], 2),
    ("missing", "track stream", lambda w: ["track", "stream", w.root / "nope.csv", "--to", w.asset, "--map", SENSORS, "-o", w.root / "k1"], 2),
    ("unreadable", "track stream", lambda w: ["track", "stream", _track_stream(w, unreadable=True), "--to", w.asset, "--map", SENSORS, "-o", w.root / "k2"], 2),
    ("denied", "track stream", lambda w: ["track", "stream", _track_stream(w), "--to", w.asset, "--map", SENSORS, "-o", DENIED], 2),
    ("bad data", "track stream", lambda w: ["track", "stream", _track_stream(w), "--to", w.corrupt, "--map", SENSORS, "-o", w.root / "k3"], 1),
    ("bad option", "track stream", lambda w: ["track", "stream", _track_stream(w), "--to", w.asset, "--map", SENSORS, "-o", w.root / "k4", "--rho", "0"], 2),
    ("exists", "track simulate", lambda w: ["track", "simulate", w.bvh, "--map", SENSORS, "-o", _track_stream(w)], 2),
    ("missing", "track simulate", lambda w: ["track", "simulate", w.root / "nope.bvh", "--map", SENSORS, "-o", w.root / "k5.csv"], 2),
    ("unreadable", "track simulate", lambda w: ["track", "simulate", w.unreadable_bvh, "--map", SENSORS, "-o", w.root / "k6.csv"], 2),
    ("denied", "track simulate", lambda w: ["track", "simulate", w.bvh, "--map", SENSORS, "-o", DENIED.with_suffix(".csv")], 2),
    ("bad data", "track simulate", lambda w: ["track", "simulate", w.broken_bvh, "--map", SENSORS, "-o", w.root / "k7.csv"], 1),
    ("bad option", "track simulate", lambda w: ["track", "simulate", w.bvh, "--map", SENSORS, "-o", w.root / "k8.csv", "--rate", "0"], 2),
    ("exists", "track live", lambda w: ["track", "live", "--to", w.asset, "--map", SENSORS, "--vmc", "39581", "-o", _track_stream(w)], 2),
    ("missing", "track live", lambda w: ["track", "live", "--to", w.root / "nope", "--map", SENSORS, "--vmc", "39581", "-o", w.root / "k9.jsonl"], 2),
    ("denied", "track live", lambda w: ["track", "live", "--to", w.asset, "--map", SENSORS, "--vmc", "39581", "-o", DENIED], 2),
    ("bad data", "track live", lambda w: ["track", "live", "--to", w.corrupt, "--map", SENSORS, "--vmc", "39581", "-o", w.root / "k10.jsonl"], 1),
    ("bad option", "track live", lambda w: ["track", "live", "--to", w.asset, "--map", SENSORS, "--vmc", "0", "-o", w.root / "k11.jsonl"], 2),
    ("exists", "map", lambda w: ["map", w.bvh, "-o", w.bvh], 2),
    ("missing", "map", lambda w: ["map", w.root / "nope.bvh", "-o", w.root / "p1.toml"], 2),
    ("unreadable", "map", lambda w: ["map", w.unreadable_bvh, "-o", w.root / "p2.toml"], 2),
    ("denied", "map", lambda w: ["map", w.bvh, "-o", DENIED.with_suffix(".toml")], 2),
    ("bad data", "map", lambda w: ["map", w.broken_bvh, "-o", w.root / "p3.toml"], 1),
    ("bad option", "map", lambda w: ["map", w.bvh, "-o", w.root / "p4.toml", "--loa", "3"], 2),
    ("exists", "import-osim", lambda w: ["import-osim", OSIM, "-o", w.existing("import-osim")], 2),
    ("missing", "import-osim", lambda w: ["import-osim", w.root / "nope.osim", "-o", w.root / "q1"], 2),
    ("unreadable", "import-osim", lambda w: ["import-osim", w.unreadable_osim, "-o", w.root / "q2"], 2),
    ("denied", "import-osim", lambda w: ["import-osim", OSIM, "-o", DENIED], 2),
    ("bad data", "import-osim", lambda w: ["import-osim", w.broken_osim, "-o", w.root / "q3"], 1),
    ("missing", "serve", lambda w: ["serve", w.root / "nope", "--port", "0", "--cache", w.root / "s-cache"], 2),
    ("bad data", "serve", lambda w: ["serve", w.corrupt, "--port", "0", "--cache", w.root / "s-cache"], 1),
    ("bad option", "serve", lambda w: ["serve", w.asset, "--port", "70000"], 2),
    ("exists", "demo", lambda w: ["demo", "-o", w.taken], 2),
    ("denied", "demo", lambda w: ["demo", "-o", DENIED], 2),
]


@pytest.mark.parametrize(("case", "command", "arguments", "code"), CASES,
                         ids=[f"{command}-{case}".replace(" ", "_") for case, command, _, _ in CASES])
def test_exit_code_table(world, case, command, arguments, code):
    result = run(*arguments(world))
    assert result.exit_code == code, f"{command} {case}: exit {result.exit_code}\n{result.stderr}"
    # Log lines ("vrz: INFO: …") and validate's totals line are not errors.
    lines = [line for line in result.stderr.splitlines() if not line.startswith("vrz: ") and " checked: " not in line]
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith(f"vrz {command}: error: "), result.stderr
    assert "Traceback" not in result.stderr and "internal error" not in result.stderr


def test_every_subcommand_is_in_the_table():
    import click

    names = set()
    # list_commands/get_command: the lazily loaded commands (vrz_cli/commands) count too, loaded or not.
    context = click.Context(cli)
    for name, command in ((name, cli.get_command(context, name)) for name in cli.list_commands(context)):
        if isinstance(command, click.Group):
            names |= {f"{name} {sub}" for sub in command.commands if sub != "joints"}
        else:
            names.add(name)
    assert names == {command for _, command, _, _ in CASES}
