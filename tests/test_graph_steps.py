"""The motion-graph steps on real CMU walks: build-graph, synth and graph-eval through USD assets and the CLI."""

from __future__ import annotations

import json
import math
import zlib
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from conftest import BVH_DIR
from support.gltf_tools import assert_valid_glb
from vrz_cli import graph_steps as gs
from vrz_cli.graph import motion_graph as mg
from vrz_cli.core import quat
from vrz_cli.cli import cli
from vrz_cli.errors import UsageError
from vrz_cli.import_bvh import ImportBvhOptions, import_bvh
from vrz_cli.usd.stage import Asset
from vrz_cli.usd.skel import read_animation

WALKS = ("16_23", "16_27", "16_34")


def run(*args):
    return CliRunner().invoke(cli, [str(arg) for arg in args])


def _single_error_line(result, command: str) -> str:
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith(f"vrz {command}: error: ")
    assert "Traceback" not in result.stderr
    return lines[0]


def _cut_bvh(source: Path, target: Path, first: int, count: int) -> Path:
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
def walk_graph(walk_assets, tmp_path_factory) -> gs.BuildGraphResult:
    output = tmp_path_factory.mktemp("graph") / "walks"
    return gs.build_graph(walk_assets, output, gs.BuildGraphOptions(strategy="S0", cycle=True, labels=(("16_*", "walk"),)))


@pytest.fixture(scope="module")
def loaded(walk_graph) -> gs.LoadedGraph:
    return gs.read_motion_graph(Asset.open(walk_graph.asset_path))


# ---------------------------------------------------------------------------
# build-graph


def test_build_graph_writes_clips_skeleton_and_graph_prim(walk_graph, walk_assets):
    from pxr import UsdSkel

    asset = Asset.open(walk_graph.asset_path)
    stage = asset.stage
    prim = stage.GetPrimAtPath("/Walks/MotionGraph")
    assert prim.GetTypeName() == "MotionGraph"
    targets = [str(path) for path in prim.GetRelationship("graph:clips").GetTargets()]
    assert targets == [f"/Walks/Motion/clip_{name}" for name in WALKS]
    for target, name in zip(targets, WALKS):
        source = Asset.open(walk_assets[WALKS.index(name)])
        imported = read_animation(source.stage.GetPrimAtPath(f"{source.default_prim.GetPath()}/Motion/clip_{name}"))
        stored = read_animation(stage.GetPrimAtPath(target))
        # The calibration T-pose (frame 0) is left out; the rest is the imported motion.
        assert stored["translations"].shape[0] == imported["translations"].shape[0] - 1
        assert np.array_equal(stored["translations"], imported["translations"][1:])
        assert stage.GetPrimAtPath(target).GetAttribute("vrz:label").Get() == "walk"
    skeleton = UsdSkel.Skeleton(stage.GetPrimAtPath("/Walks/Skeleton"))
    assert UsdSkel.BindingAPI(skeleton.GetPrim()).GetAnimationSourceRel().GetTargets()[0] == targets[0]
    mesh = stage.GetPrimAtPath("/Walks/Mannequin")
    assert mesh and [str(path) for path in mesh.GetRelationship("skel:skeleton").GetTargets()] == ["/Walks/Skeleton"]
    # Each step wrote its own layer: the graph prim only in graph.usda, the clips only in motion.usda.
    assert asset.layer("graph").GetPrimAtPath("/Walks/MotionGraph") and not asset.layer("motion").GetPrimAtPath("/Walks/MotionGraph")
    assert asset.layer("motion").GetPrimAtPath(targets[0]) and not asset.layer("graph").GetPrimAtPath(targets[0])
    assert walk_graph.strategies == ("S0", "SC") and walk_graph.dropped_frames == (1, 1, 1)
    assert walk_graph.pruned is not None and walk_graph.pruned.removed_nodes > 0


def test_stored_graph_equals_a_fresh_build_on_the_stored_clips(loaded, walk_graph):
    graph = loaded.graph
    assert (graph.node_count, graph.edge_count, graph.transition_count) == (walk_graph.nodes, walk_graph.edges, walk_graph.transitions)
    fresh = mg.build_motion_graph(graph.clips, strategies=("S0", "SC"), joint_weights=np.array(graph.parameters["joint_weights"]))
    stored, expected = graph.to_arrays(), fresh.to_arrays()
    assert sorted(stored) == sorted(expected)
    for key in expected:
        assert np.array_equal(stored[key], expected[key]), key
    # Alignments and pins come back as built, so synthesis needs no recomputation.
    assert np.array_equal(graph.edge_alignments, fresh.edge_alignments)
    assert np.array_equal(graph.edge_pin_joints, fresh.edge_pin_joints)
    transitions = graph.edge_kinds == "transition"
    assert np.all(graph.edge_pin_joints[transitions] >= 0) and set(graph.edge_strategies[transitions]) <= {"S0", "SC"}
    assert graph.parameters["analysis_rate"] == fresh.parameters["analysis_rate"]


def test_posture_weights_from_hanim_names_match_the_core_defaults(loaded):
    from_bvh = mg.clip_from_bvh(BVH_DIR / "cmu16" / "16_23.bvh")
    assert np.allclose(gs.posture_weights(loaded.info), mg.default_joint_weights(from_bvh), rtol=0, atol=1e-12)
    assert loaded.info.feet == from_bvh.foot_joints and loaded.info.toes == from_bvh.toe_joints


def test_calibration_frame_detection():
    rng = np.random.default_rng(3)
    small_steps = quat.from_axis_angle(np.array([1.0, 0.0, 0.0]), np.cumsum(rng.uniform(0.0, 0.02, (60, 5)), axis=0))
    assert gs.calibration_frames(small_steps) == 0
    calibrated = small_steps.copy()
    calibrated[0] = quat.from_axis_angle(np.array([0.0, 0.0, 1.0]), np.full(5, 1.2))
    assert gs.calibration_frames(calibrated) == 1


def test_build_graph_cli_reports_what_was_built_and_pruned(walk_assets, tmp_path):
    result = run("build-graph", *walk_assets[:2], "--strategy", "SD", "--cycle", "--seed", "4", "--blend", "0.3s",
                 "--label", "clip_16_23=walk", "-o", tmp_path / "sd")
    assert result.exit_code == 0, result.stderr
    assert "motion graph (SD+SC)" in result.stdout and "pruned to the largest of" in result.stdout
    assert "clip clip_16_23: label walk" in result.stdout and "clip clip_16_27: label clip_16_27" in result.stdout
    asset = Asset.open(tmp_path / "sd")
    prim = asset.stage.GetPrimAtPath("/Sd/MotionGraph")
    assert list(prim.GetAttribute("graph:strategies").Get()) == ["SD", "SC"]
    assert prim.GetAttribute("graph:seed").Get() == 4


def test_clips_at_another_rate_are_resampled_to_the_first_assets(walk_assets, tmp_path):
    slow = import_bvh(Path(__file__).parent / "golden" / "graph_build" / "input" / "walk_16_27.bvh", tmp_path,
                      ImportBvhOptions(skin=None)).asset_path  # 61 frames at 30 fps
    result = gs.build_graph([walk_assets[0], slow], tmp_path / "library", gs.BuildGraphOptions(cycle=True))
    asset = Asset.open(result.asset_path)
    assert asset.time_codes_per_second == 120.0
    resampled = read_animation(asset.stage.GetPrimAtPath("/Library/Motion/walk_16_27"))
    assert resampled["translations"].shape[0] == 60 * 4 + 1
    source = Asset.open(slow)
    original = read_animation(source.stage.GetPrimAtPath("/Walk_16_27/Motion/walk_16_27"))
    assert np.allclose(resampled["translations"][::4], original["translations"], atol=1e-6)


def test_different_skeletons_are_refused_with_a_hint(walk_assets, tmp_path):
    other = import_bvh(BVH_DIR / "35_01_first210.bvh", tmp_path, ImportBvhOptions(skin=None)).asset_path
    result = run("build-graph", walk_assets[0], other, "-o", tmp_path / "mixed")
    assert result.exit_code == 1
    line = _single_error_line(result, "build-graph")
    assert "different skeletons" in line and "vrz retarget" in line and line.endswith(f"({other})")
    assert not (tmp_path / "mixed").exists()


def test_clip_shorter_than_the_blend_window_is_refused(tmp_path):
    short = _cut_bvh(BVH_DIR / "cmu16" / "16_23.bvh", tmp_path / "short.bvh", 1, 24)
    asset = import_bvh(short, tmp_path, ImportBvhOptions(skin=None)).asset_path
    result = run("build-graph", asset, "-o", tmp_path / "library")
    assert result.exit_code == 1
    assert "shorter than the blend window" in _single_error_line(result, "build-graph")
    assert not (tmp_path / "library").exists()


def test_no_transition_under_theta_suggests_a_threshold(walk_assets, tmp_path):
    result = run("build-graph", walk_assets[0], "--threshold", "0.001", "-o", tmp_path / "library")
    assert result.exit_code == 1
    line = _single_error_line(result, "build-graph")
    suggested = float(line.split("try a threshold near ")[1].split()[0])
    assert 0.001 < suggested < 2.0
    assert not (tmp_path / "library").exists()


@pytest.mark.parametrize("arguments, message", [
    (("--strategy", "S0", "--edges", "10"), "--edges"),
    (("--label", "nothing*=walk"), "matches no clip"),
    (("--label", "walk"), "CLIP=LABEL"),
    (("--blend", "soon"), "seconds"),
])
def test_bad_build_options_are_usage_errors(walk_assets, tmp_path, arguments, message):
    result = run("build-graph", walk_assets[0], *arguments, "-o", tmp_path / "library")
    assert result.exit_code == 2
    assert message in _single_error_line(result, "build-graph")


# ---------------------------------------------------------------------------
# synth


@pytest.fixture(scope="module")
def navigation(walk_graph, tmp_path_factory) -> gs.SynthResult:
    output = tmp_path_factory.mktemp("synth") / "to_goal"
    return gs.synth(walk_graph.asset_path, output, gs.SynthOptions(goal=(2.0, 4.0), name="to_goal"))


def test_synth_walks_to_the_goal_in_a_bound_clip(navigation, loaded):
    from pxr import UsdSkel

    assert navigation.reached and navigation.position_error <= 0.3 and navigation.transitions >= 1
    stage = Asset.open(navigation.asset_path).stage
    animation = stage.GetPrimAtPath(navigation.animation_path)
    assert animation.IsA(UsdSkel.Animation)
    assert UsdSkel.BindingAPI(stage.GetPrimAtPath("/To_goal/Skeleton")).GetAnimationSourceRel().GetTargets()[0] == animation.GetPath()
    motion = read_animation(animation)
    assert motion["translations"].shape[0] == navigation.frames
    root = motion["translations"][:, loaded.info.root_joint]
    # The stored motion ends where the search said it would (float32 storage).
    assert math.hypot(root[-1, 0] - 2.0, root[-1, 2] - 4.0) == pytest.approx(navigation.position_error, abs=1e-5)
    # Path joins and blends keep the root continuous: no frame moves it faster than the source clips do.
    steps = np.linalg.norm(np.diff(root, axis=0), axis=-1)
    source_steps = max(float(np.max(np.linalg.norm(np.diff(clip.local_translations[:, clip.root_joint], axis=0), axis=-1)))
                       for clip in loaded.graph.clips)
    assert float(steps.max()) <= 1.5 * source_steps
    # The copy keeps the graph and the input clips.
    assert stage.GetPrimAtPath("/To_goal/MotionGraph").GetTypeName() == "MotionGraph"
    assert all(stage.GetPrimAtPath(f"/To_goal/Motion/clip_{name}") for name in WALKS)


def test_synth_path_follows_graph_edges(navigation):
    asset = Asset.open(navigation.asset_path)
    graph = gs.read_motion_graph(asset).graph
    path = list(asset.stage.GetPrimAtPath(navigation.animation_path).GetAttribute("vrz:graphPath").Get())
    assert len(path) == navigation.edges and graph.edges[path[0]].source == navigation.start_node
    for earlier, later in zip(path, path[1:]):
        assert graph.edges[earlier].target == graph.edges[later].source


def test_synthesised_clip_plays_in_gltf(navigation, tmp_path):
    result = run("export-gltf", navigation.asset_path.parent, "--clip", "to_goal", "--no-validate", "-o", tmp_path / "walk.glb")
    assert result.exit_code == 0, result.stderr
    assert_valid_glb(tmp_path / "walk.glb")
    data = (tmp_path / "walk.glb").read_bytes()
    document = json.loads(data[20:20 + int.from_bytes(data[12:16], "little")])
    assert [animation.get("name") for animation in document["animations"]] == ["to_goal"]
    times = document["accessors"][document["animations"][0]["samplers"][0]["input"]]
    assert times["count"] == navigation.frames
    assert times["max"][0] == pytest.approx(navigation.duration, abs=1e-4)


def test_pose_and_style_queries(walk_graph, loaded, tmp_path):
    pose = gs.synth(walk_graph.asset_path, tmp_path / "pose", gs.SynthOptions(pose="clip_16_27:120"))
    assert pose.reached and pose.residual_error <= loaded.graph.parameters["threshold"]
    style = gs.synth(walk_graph.asset_path, tmp_path / "style", gs.SynthOptions(style="walk", style_duration=1.5, start="clip_16_23:100"))
    assert style.reached and style.residual_error == 0.0 and style.duration >= 1.5 - 1e-9
    assert style.start_node == gs.start_node_for(loaded.graph, "clip_16_23:100")
    assert loaded.graph.node_clips[style.start_node] == 0


def test_unreachable_goal_yields_the_best_path_and_its_residual(walk_graph, tmp_path):
    result = run("synth", walk_graph.asset_path.parent, "--navigate", "0,400", "-o", tmp_path / "far")
    assert result.exit_code == 0, result.stderr
    assert "not reached; residual error" in result.stdout
    warning = [line for line in result.stderr.splitlines() if "WARNING" in line]
    assert len(warning) == 1 and "goal not reached" in warning[0]
    residual = float(result.stdout.split("residual error ")[1].split()[0])
    assert 0.3 < residual < 400.0
    assert (tmp_path / "far" / "far.usda").is_file()


def test_navigation_with_a_heading(walk_graph, tmp_path):
    result = run("synth", walk_graph.asset_path.parent, "--navigate", "3,3,90", "--xi", "0.5", "-o", tmp_path / "turn")
    assert result.exit_code == 0, result.stderr
    assert "navigate to (3, 3), heading 90°" in result.stdout


@pytest.mark.parametrize("arguments, message", [
    (("--navigate", "1,1", "--style", "walk"), "exactly one"),
    ((), "exactly one"),
    (("--navigate", "1"), "X,Z"),
    (("--pose", "clip_16_99:3"), "no clip"),
    (("--pose", "clip_16_23:99999"), "outside clip"),
    (("--style", "run"), "no edges labelled"),
    (("--navigate", "1,1", "--from", "100000"), "not a node"),
    (("--navigate", "1,1", "--name", "clip_16_23"), "already"),
])
def test_bad_synth_requests_are_usage_errors(walk_graph, tmp_path, arguments, message):
    result = run("synth", walk_graph.asset_path.parent, *arguments, "-o", tmp_path / "out")
    assert result.exit_code == 2
    assert message in _single_error_line(result, "synth")
    assert not (tmp_path / "out").exists()


def test_synth_needs_a_graph(walk_assets, tmp_path):
    result = run("synth", walk_assets[0], "--navigate", "1,1", "-o", tmp_path / "out")
    assert result.exit_code == 1
    assert "no MotionGraph prim" in _single_error_line(result, "synth")


def test_library_errors_are_typed(walk_graph, walk_assets, tmp_path):
    (tmp_path / "existing").mkdir()
    with pytest.raises(UsageError, match="output exists"):
        gs.synth(walk_graph.asset_path, tmp_path / "existing", gs.SynthOptions(goal=(1.0, 1.0)))
    with pytest.raises(UsageError, match="not an input asset"):
        gs.synth(walk_graph.asset_path, walk_graph.asset_path.parent, gs.SynthOptions(goal=(1.0, 1.0), force=True))
    with pytest.raises(UsageError, match="not an input asset"):
        gs.build_graph(walk_assets, walk_assets[0].parent, gs.BuildGraphOptions(force=True))
    with pytest.raises(UsageError, match="named after a layer"):
        gs.build_graph(walk_assets, tmp_path / "graph", gs.BuildGraphOptions())
    with pytest.raises(UsageError, match="--strategy"):
        gs.build_graph(walk_assets, tmp_path / "library", gs.BuildGraphOptions(strategy="S9"))
    assert not (tmp_path / "library").exists()


# ---------------------------------------------------------------------------
# graph-eval


def _png_pixels(path: Path) -> np.ndarray:
    """Decode an unfiltered 8-bit RGB PNG written by :func:`vrz_cli.graph_steps.png_bytes`."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    payload, position = b"", 8
    while position < len(data):
        length = int.from_bytes(data[position:position + 4], "big")
        kind = data[position + 4:position + 8]
        body = data[position + 8:position + 8 + length]
        assert zlib.crc32(kind + body) == int.from_bytes(data[position + 8 + length:position + 12 + length], "big")
        if kind == b"IDAT":
            payload += body
        position += 12 + length
    rows = np.frombuffer(zlib.decompress(payload), dtype=np.uint8).reshape(height, 1 + 3 * width)
    assert np.all(rows[:, 0] == 0)
    return rows[:, 1:].reshape(height, width, 3)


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
    for family, row in database["at_target"].items():
        assert row["mean_error"] <= report["target_error"]
    stored = database["stored"]
    assert stored["edges"] == walk_graph.edges and stored["reached"] >= 0.9
    markdown = (tmp_path / "report" / "report.md").read_text()
    assert "Smallest graph per strategy with mean error ≤ 0.1 m" in markdown and "| S0+SC |" in markdown
    heat = _png_pixels(tmp_path / "report" / stored["image"])
    assert heat.shape == (5 * 24, 5 * 24 + 18, 3)
    # The centre goal is the start: error 0, the dark end of the colour map, outlined in white.
    assert tuple(heat[2 * 24 + 12, 2 * 24 + 12]) == tuple(gs.colour_map(np.array(0.0)))
    assert tuple(heat[2 * 24, 2 * 24 + 5]) == (255, 255, 255)
    for family in database["sweeps"]:
        assert (tmp_path / "report" / f"walks_{family.replace('+', '_')}.png").is_file()
    assert _png_pixels(tmp_path / "report" / database["plot"]).shape == (320, 480, 3)


def test_graph_eval_in_skeleton_heights(walk_graph, tmp_path):
    options = gs.GraphEvalOptions(extent=6.0, resolution=3, tolerance=0.2, unit="height", sweep=1)
    result = gs.graph_eval([walk_graph.asset_path], tmp_path / "report", options)
    stored = result.report["databases"][0]["stored"]
    assert result.report["unit_note"] == "skeleton rest heights"
    assert stored["mean_error"] <= stored["max_error"] <= 6.0 * math.sqrt(2) / 2
    with pytest.raises(UsageError, match="not empty"):
        gs.graph_eval([walk_graph.asset_path], tmp_path / "report", options)
    with pytest.raises(UsageError, match="unit"):
        gs.graph_eval([walk_graph.asset_path], tmp_path / "other", gs.GraphEvalOptions(unit="furlong"))


# ---------------------------------------------------------------------------
# Images


@settings(max_examples=30, deadline=None)
@given(image=arrays(np.uint8, st.tuples(st.integers(1, 12), st.integers(1, 12), st.just(3))))
def test_png_round_trips_and_is_deterministic(image, tmp_path_factory):
    path = tmp_path_factory.mktemp("png") / "image.png"
    gs.write_png(path, image)
    assert np.array_equal(_png_pixels(path), image)
    assert gs.png_bytes(image) == path.read_bytes()


def test_png_decodes_with_openimageio(tmp_path):
    oiio = pytest.importorskip("OpenImageIO")
    image = gs.heat_map(np.array([[0.0, 0.5], [1.0, 3.0]]), 1.0, cell_pixels=4)
    gs.write_png(tmp_path / "map.png", image)
    decoded = oiio.ImageBuf(str(tmp_path / "map.png")).get_pixels(oiio.UINT8)
    assert np.array_equal(decoded, image)


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(-1.0, 2.0), min_size=2, max_size=20))
def test_colour_map_brightens_with_the_error(values):
    ordered = np.sort(np.array(values))
    colours = gs.colour_map(ordered).astype(np.float64)
    luminance = colours @ np.array([0.299, 0.587, 0.114])
    assert np.all(np.diff(luminance) >= -1.0)  # rounding to uint8 only
    assert np.array_equal(gs.colour_map(np.array([-5.0, 7.0])), gs.colour_map(np.array([0.0, 1.0])))
