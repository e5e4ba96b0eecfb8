"""The candidate search of S0 (coarse pass or k-d tree picks the tiles, chord-bounded Θ on them) against the exact complete search."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import BVH_DIR
from support.cli_tools import run, single_error_line
from support.graph_assets import walk_assets  # noqa: F401 (fixture)
from vrz_cli import graph as mg
from vrz_cli.graph.candidates import (
    _StridedGrid,
    candidate_search,
    candidate_tiles,
    DEFAULT_COARSE_MARGIN,
    coarse_stride,
    coarse_tiles,
    frame_features,
    transition_recall,
)
from vrz_cli.graph.blocks import DistanceBlocks, block_ranges, fast_arccos
from vrz_cli.graph.cost import analysis_grid, direct_theta
from vrz_cli.graph.strategies import complete_search
from vrz_cli.usd.graph_prim import read_motion_graph
from vrz_cli.usd.stage import Asset

SUBJECT_16 = ("16_23", "16_27", "16_34")
EPSILON = 2  # samples: build_motion_graph's default 0.075 s on the 26.7 Hz grid


@pytest.fixture(scope="module")
def walks() -> tuple[mg.Clip, ...]:
    return tuple(mg.clip_from_bvh(BVH_DIR / "cmu16" / f"{name}.bvh", label="walk") for name in SUBJECT_16)


def _grid(clips, metric: str = "vrz"):
    return analysis_grid(clips, blend_window=0.3, analysis_rate=30.0, joint_weights=None, velocity_weight=None,
                         minimum_jump=0.5, metric=metric)


@pytest.fixture(scope="module")
def grid(walks):
    return _grid(walks)


@pytest.mark.parametrize("metric", ["vrz", "thesis"])
def test_feature_distance_bounds_theta_from_below(walks, metric):
    grid = _grid(walks, metric)
    queries, targets = frame_features(grid)  # every axis, as the search's tile balls
    projected_queries, projected_targets = frame_features(grid, dimensions=16)
    rng = np.random.default_rng(3)
    rows = rng.integers(0, grid.size, 20000)
    columns = rng.integers(0, grid.size, 20000)
    keep = grid.valid_pairs(rows, columns)
    rows, columns = rows[keep], columns[keep]
    theta = direct_theta(grid, rows, columns)
    full = np.linalg.norm(queries[rows] - targets[columns], axis=1)
    projected = np.linalg.norm(projected_queries[rows] - projected_targets[columns], axis=1)
    assert np.all(full <= theta + 1e-5)
    assert np.all(projected <= full + 1e-9)
    # A bound, but not a vacuous one.
    assert np.median(full / theta) > 0.15


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(0.0, 1.0, width=32), min_size=1, max_size=64))
def test_fast_arccos_is_within_3e_7_of_numpy(values):
    values = np.array(values, dtype=np.float32)
    expected = np.arccos(values.astype(np.float64))
    result = fast_arccos(values.copy(), np.empty_like(values), np.empty_like(values))
    assert np.max(np.abs(result - expected)) < 3e-7


def test_candidate_search_finds_the_exact_transitions(grid):
    exact = complete_search(grid, mg.DEFAULT_THRESHOLD, epsilon=EPSILON, slide_weight=1.0, block=128)
    same_engine = candidate_search(grid, mg.DEFAULT_THRESHOLD, epsilon=EPSILON, slide_weight=1.0, fast_acos=False,
                                   margin=None)
    assert exact[0].size > 20
    # Without the polynomial arccos and the coarse pass (k-d tree tiles, chord
    # bound) the result is exactly the complete search's.
    assert np.array_equal(same_engine[0], exact[0]) and np.array_equal(same_engine[1], exact[1])
    assert np.allclose(same_engine[2], exact[2])
    fast = candidate_search(grid, mg.DEFAULT_THRESHOLD, epsilon=EPSILON, slide_weight=1.0, workers=2)
    assert transition_recall(exact[:2], fast[:2]) >= 0.99
    assert transition_recall(fast[:2], exact[:2]) >= 0.99


def test_the_search_does_not_depend_on_its_workers(grid):
    # Two workers are forked processes here; the parts come back in share order, so the result is one process's.
    kwargs = dict(epsilon=EPSILON, slide_weight=1.0, tile=64)
    alone = candidate_search(grid, mg.DEFAULT_THRESHOLD, workers=1, **kwargs)
    shared = candidate_search(grid, mg.DEFAULT_THRESHOLD, workers=2, **kwargs)
    assert alone[0].size > 20
    for ours, theirs in zip(shared[:3], alone[:3]):
        assert np.array_equal(ours, theirs)


@pytest.mark.parametrize("fast_acos", [False, True])
def test_the_chord_bound_keeps_every_theta_below_the_limit(grid, fast_acos):
    limit = mg.DEFAULT_THRESHOLD
    plain = DistanceBlocks(grid, 64, EPSILON, fast_acos=fast_acos)
    pruned = DistanceBlocks(grid, 64, EPSILON, fast_acos=fast_acos, chord_bound=True)
    ranges = block_ranges(grid.size, 64)
    below = skipped = 0
    for first in range(len(ranges)):
        for second in range(first, len(ranges)):
            for ours, theirs in zip(pruned.theta_pair(*ranges[first], *ranges[second], halo=EPSILON, limit=limit),
                                    plain.theta_pair(*ranges[first], *ranges[second], halo=EPSILON)):
                if theirs is None:
                    assert ours is None
                    continue
                low = theirs < limit
                # The same values (to float32 summation order) wherever Θ is below the limit; +inf only where it is not.
                assert np.allclose(ours[low], theirs[low], rtol=0.0, atol=1e-6)
                assert np.all(theirs[np.isinf(ours)] >= limit)
                below += int(np.count_nonzero(low))
                skipped += int(np.count_nonzero(np.isinf(ours) & np.isfinite(theirs)))
    assert below > 100 and skipped > 10 * below


def test_theta_on_the_strided_grid_is_theta_at_the_strided_samples(walks, grid):
    stride = coarse_stride(grid)
    assert stride == 4 and grid.half == 4
    theta, _ = mg.transition_cost_matrix(walks)
    coarse = _StridedGrid(grid, stride)
    size = coarse.size
    strided, mirrored = DistanceBlocks(coarse, size, 0).theta_pair(0, size, 0, size, halo=0)
    assert mirrored is None
    expected = theta[::stride, ::stride]
    valid = np.isfinite(expected) & np.isfinite(strided)
    assert np.count_nonzero(valid) > 0.5 * expected.size
    assert np.allclose(strided[valid], expected[valid], atol=1e-5)


def test_coarse_tiles_keep_the_tiles_of_the_transitions(grid):
    exact = complete_search(grid, mg.DEFAULT_THRESHOLD, epsilon=EPSILON, slide_weight=1.0, block=32)
    firsts, seconds, stats = coarse_tiles(grid, mg.DEFAULT_THRESHOLD, tile=32)
    kept = set(zip(firsts.tolist(), seconds.tolist()))
    assert 0 < stats.tile_pairs < stats.tiles * (stats.tiles + 1) // 2
    tiles_of = [(min(a, b), max(a, b)) for a, b in zip((exact[0] // 32).tolist(), (exact[1] // 32).tolist())]
    assert np.mean([pair in kept for pair in tiles_of]) >= 0.99
    # A margin so low that no coarse Θ is below it keeps nothing.
    assert coarse_tiles(grid, mg.DEFAULT_THRESHOLD, tile=32, margin=-mg.DEFAULT_THRESHOLD)[2].tile_pairs == 0


def test_coarse_tiles_are_the_tiles_of_the_coarse_hits(walks, grid):
    """The definition, from the full Θ matrix: every tile pair holding a fine sample a stride before or after a
    valid coarse pair below θ + margin (a hair either side of the limit, for the float32 engine's rounding).
    16-sample tiles, so that a stride often crosses into the next tile."""
    tile, stride, margin = 16, coarse_stride(grid), DEFAULT_COARSE_MARGIN
    firsts, seconds, stats = coarse_tiles(grid, mg.DEFAULT_THRESHOLD, tile=tile, margin=margin)
    found = set(zip(firsts.tolist(), seconds.tolist()))
    theta, _ = mg.transition_cost_matrix(walks)
    coarse = np.where(np.isnan(theta), np.inf, theta)[::stride, ::stride]

    def tile_pairs(limit: float) -> set:
        rows, columns = np.nonzero(coarse < limit)
        rows, columns = rows * stride, columns * stride
        pairs = set()
        for row_step in (-stride, stride):
            for column_step in (-stride, stride):
                row_tiles = np.clip(rows + row_step, 0, grid.size - 1) // tile
                column_tiles = np.clip(columns + column_step, 0, grid.size - 1) // tile
                pairs |= set(zip(np.minimum(row_tiles, column_tiles).tolist(), np.maximum(row_tiles, column_tiles).tolist()))
        return pairs

    low, high = tile_pairs(mg.DEFAULT_THRESHOLD + margin - 1e-4), tile_pairs(mg.DEFAULT_THRESHOLD + margin + 1e-4)
    assert 0 < len(low) < stats.tiles * (stats.tiles + 1) // 2
    assert low <= found <= high


@pytest.mark.parametrize("threshold", [0.2, 0.3])
def test_dropped_tiles_hold_no_theta_below_the_threshold(walks, grid, threshold):
    tile = 32
    firsts, seconds, stats = candidate_tiles(grid, threshold, tile=tile)
    assert 0 < stats.candidate_pairs < stats.total_pairs
    theta, _ = mg.transition_cost_matrix(walks)
    theta = np.where(np.isnan(theta), np.inf, theta)
    tiles = stats.tiles
    blocks = np.full((tiles * tile, tiles * tile), np.inf, dtype=np.float32)
    blocks[:grid.size, :grid.size] = theta
    lowest = blocks.reshape(tiles, tile, tiles, tile).min(axis=(1, 3))
    kept = np.zeros((tiles, tiles), dtype=bool)
    kept[firsts, seconds] = kept[seconds, firsts] = True
    assert np.all(lowest[~kept] >= threshold)
    assert np.any(lowest[kept] < threshold)
    exact = complete_search(grid, threshold, epsilon=EPSILON, slide_weight=1.0, block=tile)
    fast = candidate_search(grid, threshold, epsilon=EPSILON, slide_weight=1.0, tile=tile, fast_acos=False, margin=None)
    assert exact[0].size > 0
    assert np.array_equal(fast[0], exact[0]) and np.array_equal(fast[1], exact[1])


def test_transition_recall():
    reference = (np.array([1, 2, 3, 4]), np.array([5, 6, 7, 8]))
    assert transition_recall(reference, reference) == 1.0
    assert transition_recall(reference, (np.array([1, 3, 9]), np.array([5, 6, 7]))) == 0.25
    assert transition_recall((np.zeros(0), np.zeros(0)), reference) == 1.0


def test_build_motion_graph_default_and_exact_agree(walks):
    fast = mg.build_motion_graph(walks, strategies=("S0", "SC"))
    exact = mg.build_motion_graph(walks, strategies=("S0", "SC"), exact=True)
    assert exact.parameters["exact"] and not fast.parameters["exact"]
    assert fast.parameters["candidate_tiles"]["kept"] <= fast.parameters["candidate_tiles"]["all"]
    assert np.array_equal(fast.edge_sources, exact.edge_sources) and np.array_equal(fast.edge_targets, exact.edge_targets)
    assert np.allclose(fast.edge_costs, exact.edge_costs, atol=1e-5)


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, protocol="tcp://",
                                  host="127.0.0.1", dashboard_address=None) as local:
        yield local


def test_a_dask_cluster_finds_the_local_transitions(grid, cluster):
    assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
    local = candidate_search(grid, mg.DEFAULT_THRESHOLD, epsilon=EPSILON, slide_weight=1.0)
    remote = candidate_search(grid, mg.DEFAULT_THRESHOLD, epsilon=EPSILON, slide_weight=1.0,
                              scheduler=cluster.scheduler_address)
    for ours, theirs in zip(local[:3], remote[:3]):
        assert np.array_equal(ours, theirs)


def test_build_graph_cli_on_a_scheduler_equals_the_local_build(walk_assets, cluster, tmp_path):
    local = run("build-graph", *walk_assets[:2], "--cycle", "-o", tmp_path / "local")
    assert local.exit_code == 0, local.stderr
    remote = run("build-graph", *walk_assets[:2], "--cycle", "--scheduler", cluster.scheduler_address, "-o", tmp_path / "remote")
    assert remote.exit_code == 0, remote.stderr
    exact = run("build-graph", *walk_assets[:2], "--cycle", "--exact", "-o", tmp_path / "exact")
    assert exact.exit_code == 0, exact.stderr
    graphs = [read_motion_graph(Asset.open(tmp_path / name)).graph for name in ("local", "remote", "exact")]
    for other in graphs[1:]:
        assert np.array_equal(graphs[0].edge_sources, other.edge_sources)
        assert np.array_equal(graphs[0].edge_targets, other.edge_targets)
        assert np.array_equal(graphs[0].node_frames, other.node_frames)


def test_exact_with_a_scheduler_is_a_usage_error(walk_assets, tmp_path):
    both = run("build-graph", walk_assets[0], "--exact", "--scheduler", "tcp://127.0.0.1:9", "-o", tmp_path / "both")
    assert both.exit_code == 2
    assert "scheduler" in single_error_line(both, "build-graph")


def test_clips_the_coarse_grid_never_samples_are_searched_against_every_tile(walks):
    """Excerpts barely longer than the blend window: some have no valid row or column on the coarse grid
    (a multiple of the stride), so no coarse pair can stand for them; their tiles pair with every tile."""
    import dataclasses

    source = walks[0]
    rate = source.frames_per_second
    excerpts = [dataclasses.replace(source, name=f"short_{index}", local_translations=source.local_translations[start:start + length],
                                    local_rotations=source.local_rotations[start:start + length])
                for index, (start, length) in enumerate((100 + 7 * k, int(0.33 * rate) + k) for k in range(8))]
    grid = _grid([*walks, *excerpts])
    stride = coarse_stride(grid)
    on_coarse = np.arange(grid.size) % stride == 0
    unsampled = [clip for clip in range(len(walks) + len(excerpts))
                 if (grid.row_valid & (grid.clip_of == clip)).any()
                 and not (grid.row_valid & on_coarse & (grid.clip_of == clip)).any()]
    assert unsampled, "no excerpt fell between coarse rows; change the excerpts"
    tile = 32
    tiles = (grid.size + tile - 1) // tile
    # No coarse pair passes a limit of 0: only the unsampled clips' tiles are candidates, with every tile.
    firsts, seconds, _ = coarse_tiles(grid, mg.DEFAULT_THRESHOLD, tile=tile, margin=-mg.DEFAULT_THRESHOLD)
    pairs = set(zip(firsts.tolist(), seconds.tolist()))
    for clip in unsampled:
        for row_tile in np.unique(np.flatnonzero(grid.row_valid & (grid.clip_of == clip)) // tile).tolist():
            assert all((min(row_tile, other), max(row_tile, other)) in pairs for other in range(tiles))


@pytest.fixture(scope="module")
def standing_grid(walks):
    """The walks and two clips that stand on both feet (a walk's first frame held 3 s): no clean pair on their rows."""
    import dataclasses

    source = walks[0]
    frames = int(3 * source.frames_per_second)
    standing = [dataclasses.replace(source, name=f"stand_{index}",
                                    local_translations=np.repeat(source.local_translations[index * 40:index * 40 + 1], frames, axis=0),
                                    local_rotations=np.repeat(source.local_rotations[index * 40:index * 40 + 1], frames, axis=0))
                for index in range(2)]
    return _grid([*walks, *standing])


def test_contact_reachable_tile_pairs_are_those_with_a_clean_pair_in_reach(standing_grid):
    from vrz_cli.graph.candidates import contact_reachable

    grid, tile = standing_grid, 32
    ranges = block_ranges(grid.size, tile)
    firsts, seconds = np.triu_indices(len(ranges))
    reachable = contact_reachable(grid, ranges, firsts, seconds, EPSILON)
    source, target = grid.contact_codes
    assert (source == 0).any() and (source != 0).any()  # both kinds of rows, so the check can go either way

    def clean_in_reach(rows_range, columns_range) -> bool:
        rows = np.arange(max(rows_range[0] - EPSILON, 0), min(rows_range[1] + EPSILON, grid.size))
        columns = np.arange(max(columns_range[0] - EPSILON, 0), min(columns_range[1] + EPSILON, grid.size))
        ok = grid.contact_pairs(np.repeat(rows, columns.size), np.tile(columns, rows.size))[0]
        return bool(ok.any())

    expected = [clean_in_reach(ranges[a], ranges[b]) or clean_in_reach(ranges[b], ranges[a])
                for a, b in zip(firsts.tolist(), seconds.tolist())]
    assert reachable.tolist() == expected
    assert 0 < reachable.sum() < reachable.size


def test_tile_pairs_out_of_contact_reach_change_no_transition(standing_grid, monkeypatch):
    from vrz_cli.graph import candidates

    kwargs = dict(epsilon=EPSILON, slide_weight=1.0, tile=32)
    filtered = candidate_search(standing_grid, mg.DEFAULT_THRESHOLD, **kwargs)
    assert filtered[3].searched_pairs < filtered[3].tile_pairs  # the standing clips' tiles were left out
    monkeypatch.setattr(candidates, "contact_reachable", lambda grid, ranges, firsts, seconds, epsilon: np.ones(len(firsts), bool))
    everything = candidate_search(standing_grid, mg.DEFAULT_THRESHOLD, **kwargs)
    assert everything[3].searched_pairs == everything[3].tile_pairs
    assert filtered[0].size > 20
    for ours, theirs in zip(filtered[:3], everything[:3]):
        assert np.array_equal(ours, theirs)


def test_the_coarse_pass_with_contact_reach_keeps_every_reachable_tile_pair(standing_grid):
    from vrz_cli.graph.candidates import contact_reachable

    grid, tile = standing_grid, 32
    ranges = block_ranges(grid.size, tile)
    firsts, seconds, _ = coarse_tiles(grid, mg.DEFAULT_THRESHOLD, tile=tile)
    keep = contact_reachable(grid, ranges, firsts, seconds, EPSILON)
    assert 0 < keep.sum() < keep.size
    pruned_firsts, pruned_seconds, _ = coarse_tiles(grid, mg.DEFAULT_THRESHOLD, tile=tile, epsilon=EPSILON)
    pruned = set(zip(pruned_firsts.tolist(), pruned_seconds.tolist()))
    expected = set(zip(firsts[keep].tolist(), seconds[keep].tolist()))
    assert expected <= pruned <= set(zip(firsts.tolist(), seconds.tolist()))
    assert len(pruned) < len(firsts)  # coarse pairs that stand only for unreachable tiles were skipped
