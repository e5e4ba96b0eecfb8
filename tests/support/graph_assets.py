"""Graph assets for the motion-graph step tests: CMU subject 16's walks imported, a graph built over them."""

from __future__ import annotations

from pathlib import Path

import pytest

from conftest import BVH_DIR
from vrz_cli.build_graph import BuildGraphOptions, BuildGraphResult, build_graph
from vrz_cli.import_bvh import ImportBvhOptions, import_bvh
from vrz_cli.usd.graph_prim import LoadedGraph, read_motion_graph
from vrz_cli.usd.stage import Asset

WALKS = ("16_23", "16_27", "16_34")


def cut_bvh(source: Path, target: Path, first: int, count: int) -> Path:
    """``count`` motion frames of ``source`` from frame ``first`` (0-based, after the header), header unchanged."""
    lines = source.read_text().splitlines()
    motion = lines.index("MOTION")
    frames = lines[motion + 3:][first:first + count]
    target.write_text("\n".join(lines[:motion + 1] + [f"Frames: {len(frames)}", lines[motion + 2]] + frames) + "\n")
    return target


@pytest.fixture(scope="module")
def walk_assets(tmp_path_factory) -> list[Path]:
    """CMU subject 16's three walks as assets (the first with the mannequin), T-pose frame included as imported."""
    folder = tmp_path_factory.mktemp("walks")
    return [import_bvh(BVH_DIR / "cmu16" / f"{name}.bvh", folder, ImportBvhOptions(skin="smooth" if index == 0 else None)).asset_path
            for index, name in enumerate(WALKS)]


@pytest.fixture(scope="module")
def walk_graph(walk_assets, tmp_path_factory) -> BuildGraphResult:
    output = tmp_path_factory.mktemp("graph") / "walks"
    return build_graph(walk_assets, output, BuildGraphOptions(strategy="S0", cycle=True, labels=(("16_*", "walk"),)))


@pytest.fixture(scope="module")
def loaded(walk_graph) -> LoadedGraph:
    return read_motion_graph(Asset.open(walk_graph.asset_path))
