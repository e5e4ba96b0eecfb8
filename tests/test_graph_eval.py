"""The graph-eval step on a graph of CMU subject 16's walks: report, heat maps, sweeps; the colour map."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from support.cli_tools import run
from support.graph_assets import walk_assets, walk_graph  # noqa: F401 (fixtures)
from support.png_tools import png_pixels
from vrz_cli.errors import UsageError
from vrz_cli.graph_eval import GraphEvalOptions, colour_map, graph_eval


def test_graph_eval_writes_heat_maps_and_tables_on_the_walking_database(walk_graph, tmp_path):
    result = run("graph-eval", walk_graph.asset_path.parent, "--resolution", "5", "--sweep", "2", "-o", tmp_path / "report")
    assert result.exit_code == 0, result.stderr
    report = json.loads((tmp_path / "report" / "report.json").read_text())
    database = report["databases"][0]
    assert report["unit"] == "m" and report["extent"] == 20.0
    assert set(database["sweeps"]) == {"S0+SC", "SR+SC", "SD+SC"}
    for family, rows in database["sweeps"].items():
        assert len(rows) == 2
        sizes = [row["edges"] for row in rows if "edges" in row]
        assert sizes, family
        for row in rows:
            if "edges" in row:
                assert 0.0 <= row["mean_error"] <= row["max_error"] and 0.0 <= row["reached"] <= 1.0
                assert row["build_s"] > 0.0 and row["query_median_ms"] > 0.0
    # Every strategy reaches the target error within the sweep on these walks (seeded, so deterministic).
    assert set(database["at_target"]) == {"S0+SC", "SR+SC", "SD+SC"}
    for family, row in database["at_target"].items():
        assert row["mean_error"] <= report["target_error"]
    stored = database["stored"]
    assert stored["edges"] == walk_graph.edges and stored["reached"] >= 0.9
    markdown = (tmp_path / "report" / "report.md").read_text()
    assert "Smallest graph per strategy with mean error ≤ 0.1 m" in markdown and "| S0+SC |" in markdown
    heat = png_pixels(tmp_path / "report" / stored["image"])
    assert heat.shape == (5 * 24, 5 * 24 + 18, 3)
    # The centre goal is the start: error 0, the dark end of the colour map, outlined in white.
    assert tuple(heat[2 * 24 + 12, 2 * 24 + 12]) == tuple(colour_map(np.array(0.0)))
    assert tuple(heat[2 * 24, 2 * 24 + 5]) == (255, 255, 255)
    for family in database["sweeps"]:
        assert (tmp_path / "report" / f"walks_{family.replace('+', '_')}.png").is_file()
    assert png_pixels(tmp_path / "report" / database["plot"]).shape == (320, 480, 3)


def test_graph_eval_in_skeleton_heights(walk_graph, tmp_path):
    options = GraphEvalOptions(extent=6.0, resolution=3, tolerance=0.2, unit="height", sweep=1)
    result = graph_eval([walk_graph.asset_path], tmp_path / "report", options)
    stored = result.report["databases"][0]["stored"]
    assert result.report["unit_note"] == "skeleton rest heights"
    assert stored["mean_error"] <= stored["max_error"] <= 6.0 * math.sqrt(2) / 2
    with pytest.raises(UsageError, match="not empty"):
        graph_eval([walk_graph.asset_path], tmp_path / "report", options)
    with pytest.raises(UsageError, match="unit"):
        graph_eval([walk_graph.asset_path], tmp_path / "other", GraphEvalOptions(unit="furlong"))


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(-1.0, 2.0), min_size=2, max_size=20))
def test_colour_map_brightens_with_the_error(values):
    ordered = np.sort(np.array(values))
    colours = colour_map(ordered).astype(np.float64)
    luminance = colours @ np.array([0.299, 0.587, 0.114])
    assert np.all(np.diff(luminance) >= -1.0)  # rounding to uint8 only
    assert np.array_equal(colour_map(np.array([-5.0, 7.0])), colour_map(np.array([0.0, 1.0])))
