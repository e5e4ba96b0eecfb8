"""Assets for the server tests: the walk sample imported once per session, copied where a test writes."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from vrz_cli.import_bvh import ImportBvhOptions, import_bvh

WALK_BVH = Path(__file__).resolve().parents[2] / "samples" / "bvh" / "walk_35_01.bvh"


@pytest.fixture(scope="session")
def walk_asset(tmp_path_factory) -> Path:
    """A read-only mocap asset (31 joints, 120 fps, mannequin skin)."""
    folder = tmp_path_factory.mktemp("serve-assets")
    return import_bvh(WALK_BVH, folder, ImportBvhOptions()).asset_path.parent


@pytest.fixture
def walk_copy(walk_asset, tmp_path) -> Path:
    """A copy of the walk asset this test may change."""
    target = tmp_path / "assets" / walk_asset.name
    shutil.copytree(walk_asset, target)
    return target


@pytest.fixture
def runtime(tmp_path) -> Path:
    """A stand-in for the built runtime page: index.html, a script, and a symlink pointing out of the folder."""
    folder = tmp_path / "runtime"
    folder.mkdir()
    (folder / "index.html").write_text("<!doctype html><title>vrz runtime</title>\n")
    (folder / "app.js").write_text("console.log('vrz');\n")
    (folder / ".hidden").write_text("secret\n")
    secret = tmp_path / "outside.txt"
    secret.write_text("outside\n")
    (folder / "link.txt").symlink_to(secret)
    return folder


@pytest.fixture(scope="session")
def walk_graph(tmp_path_factory) -> Path:
    """The demo's motion graph: CMU 16_23 and 16_27 (the bundled samples) with S0 and a cycle."""
    from vrz_cli.build_graph import BuildGraphOptions, build_graph
    from vrz_cli.import_bvh import add_bvh_clip

    folder = tmp_path_factory.mktemp("serve-graph")
    samples = WALK_BVH.parent
    library = import_bvh(samples / "walk_16_23.bvh", folder, ImportBvhOptions(skin=None, drop_calibration_frame=True))
    add_bvh_clip(samples / "walk_16_27.bvh", library.asset_path, ImportBvhOptions(drop_calibration_frame=True))
    graph = build_graph([library.asset_path.parent], folder / "walk_graph",
                        BuildGraphOptions(strategy="S0", cycle=True, labels=(("*", "walk"),)))
    return graph.asset_path.parent


@pytest.fixture(scope="session")
def speaking_asset(walk_asset, tmp_path_factory) -> Path:
    """The walk with a generated head that has said one sentence (the demo's walk_35_01_speaking)."""
    from vrz_cli.speech_sync import SpeechSyncOptions, speech_sync

    output = tmp_path_factory.mktemp("serve-speaking") / "speaking"
    speech_sync(walk_asset, output, SpeechSyncOptions(text="Hello, my name is Bob.", add_face=True))
    return output
