"""Candidate search for S0: a coarse pass picks the grid tiles, then chord-bounded Θ on them.

Pure numpy (scipy's ``cKDTree`` only for the k-d tree tiles); conventions as
in :mod:`vrz_cli.graph.clip` (Y up, metres, seconds, quaternions x, y, z, w).
The complete search (:func:`vrz_cli.graph.strategies.complete_search`)
evaluates Θ over every pair of the analysis grid; this one evaluates it only
on tiles of the grid that a cheaper pass says can hold a transition.

**Coarse pass (default, :func:`coarse_tiles`).** Θ on every ``stride``-th
sample (stride 4 where it divides ``half``: 16× fewer pairs) is Θ of the
grid at those samples, since the three Θ samples ``a, a + half, a + 2·half``
fall on the strided grid too. It runs through the chord-bounded engine with
the limit ``θ + margin`` (:data:`DEFAULT_COARSE_MARGIN`); every tile pair
within ``stride`` samples of a valid coarse pair below the limit is searched,
whole, with its halo. A heuristic: a valley of Θ below θ whose coarse samples
all stay above θ + margin is missed. On bandai1 it keeps 1,755 of 6,216 tile
pairs, and finds 99.87 % of the exact transitions (docs/benchmarks.md).

**Contact reach (every tile, exact).** A transition is settled on a clean
pair, one foot planted alone at both ends on a contact point they share,
within ε samples of a local minimum (:func:`vrz_cli.graph.blocks.settled_minima_in`).
Clean pairs are unions of products of row and column sets (one per foot and
point), so a tile pair with none within ε (:func:`contact_reachable`) is not
searched, the coarse pass skips the pairs that stand only for such tile
pairs, and inside a tile Θ is computed only where a clean pair lies within
ε + 1 (a minimum further from one settles on nothing; the minimum test of
one within ε reads its neighbours). Gestures and idles stand on both feet:
on bandai1 839 of the 1,755 tile pairs the coarse pass keeps have no clean
pair in reach. The transitions found are the same.

**Chord bound (every tile).** In the block engine
(:class:`vrz_cli.graph.blocks.DistanceBlocks`, ``chord_bound``), the chord
``√(2(1 − x))`` of each joint's angle bounds the angle ``acos x`` from below
(within 1 % under 0.5 rad), so ``velocity + Σ_k 2 w_k √2·√(1 − x_k)`` bounds D
and through Θ's three views bounds Θ per sample pair; the arccos (most of the
engine's cost) runs only on the D samples that a Θ with a bound below θ
reads, and every Θ below θ comes out as without the bound. ``fast_acos``
(default on) takes the joint angles from a polynomial
(:func:`vrz_cli.graph.blocks.fast_arccos`), which moves Θ by under 10⁻⁶.

**k-d tree tiles (``margin=None``, :func:`candidate_tiles`).** A guaranteed
alternative to the coarse pass: each analysis sample ``i`` gets an embedding
``e(i)`` with ``‖e(i) − e(j)‖ ≤ D(i, j)`` (the weighted root feature, then per
weighted joint ``k`` with weight ``c_k = 2 w_k``

* ``c_k · q_k`` where every sample's quaternion lies within 45° of the
  joint's mean (the grid's hemisphere, :meth:`AnalysisGrid._needs_abs` false):
  the chord ``‖q − q'‖ = 2 sin(φ/2) ≤ φ = acos(q·q')``;
* ``c_k/√2 · vec(q qᵀ)`` (the 10 entries of the symmetric outer product,
  off-diagonal ones times √2) elsewhere: sign-free, ``‖·‖ = sin φ ≤ φ`` with
  ``φ = acos|q·q'|``),

so the Euclidean distance of the embeddings bounds D from below. Θ's row
feature is ``Q(a) = (u_s e(a + s·h))_s`` and its column feature ``T(b) = (u_s
e(b − (2 − s)·h))_s`` (``h`` = half, ``u`` = :data:`vrz_cli.graph.cost.SAMPLE_WEIGHTS`),
so ``‖Q(a) − T(b)‖ ≤ Θ(a, b)`` (:func:`frame_features`). For a row tile with
features in a ball (centre ``c``, radius ``ρ``), every column ``b`` with
``Θ(a, b) < θ`` has ``‖T(b) − c‖ < θ + ρ``: one sparse k-d tree pass over the
tile balls gives every tile pair that can hold a transition, and the result
is the complete search's (up to ``fast_acos``). But the bound is loose (about
a quarter of Θ: the Euclidean norm of 36 terms against their sum), so on a
library of similar motions nearly every tile survives (94 % on bandai1).

:func:`transition_recall` measures a search against the exact one.

**Scale out.** With ``scheduler`` (a Dask scheduler address) the fine tile
pairs are shared out over the cluster's workers (the coarse pass runs
locally); the grid goes to each worker once. The result does not depend on
where the tiles ran.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, replace

import numpy as np

from vrz_cli.core.parallel import shared_jobs
from vrz_cli.errors import UsageError
from vrz_cli.graph.blocks import DistanceBlocks, block_ranges
from vrz_cli.graph.cost import SAMPLE_WEIGHTS, AnalysisGrid

logger = logging.getLogger(__name__)

__all__ = [
    "DEFAULT_COARSE_MARGIN",
    "DEFAULT_TILE",
    "CandidateStats",
    "frame_embedding",
    "frame_features",
    "candidate_tiles",
    "coarse_stride",
    "coarse_tiles",
    "candidate_search",
    "contact_reachable",
    "transition_recall",
]

DEFAULT_TILE = 256
"""Side of the grid tiles (samples) that the candidate query keeps or drops and the block engine evaluates."""

DEFAULT_COARSE_MARGIN = 0.05
"""Added to θ on the coarse grid (:func:`coarse_tiles`): a tile pair is searched when a coarse Θ comes below θ + margin."""

_COARSE_BLOCK = 256
"""Side of the coarse grid's blocks (coarse samples), whatever the fine tile."""

_SLACK = 1e-4
"""Added to the query radius: the float32 Θ and the float64 bound round differently (as the block engine's bound)."""


@dataclass(frozen=True)
class CandidateStats:
    """What the candidate search did: tiles of the grid, tile pairs kept by the query, and their share of all pairs."""

    tiles: int
    tile_pairs: int
    candidate_pairs: int
    total_pairs: int
    searched_pairs: int | None = None
    """Of the ``tile_pairs``, those searched: the ones a clean transition can reach (:func:`contact_reachable`)."""

    @property
    def fraction(self) -> float:
        """Candidate tile pairs over all tile pairs (1.0: the query pruned nothing)."""
        return self.candidate_pairs / max(1, self.total_pairs)


def frame_embedding(grid: AnalysisGrid, sample: int = 0) -> np.ndarray:
    """(N, E) float64 embedding of every analysis sample with ``‖e(i) − e(j)‖ ≤ D(i, j)`` (see the module docstring).

    ``sample`` picks the root feature of Θ's sample (the thesis metric has one per sample).
    """
    rotations = grid.features.rotations.astype(np.float64)
    weights = 2.0 * grid.features.weights
    needs_abs = grid._needs_abs()
    roots = grid.root_tables[0]
    parts = [roots[min(sample, roots.shape[0] - 1)].astype(np.float64)]
    upper = np.triu_indices(4)
    scale = np.where(upper[0] == upper[1], 1.0, math.sqrt(2.0))
    for joint in range(rotations.shape[1]):
        quaternion = rotations[:, joint]
        if needs_abs[joint]:
            outer = quaternion[:, upper[0]] * quaternion[:, upper[1]]
            parts.append(weights[joint] / math.sqrt(2.0) * scale * outer)
        else:
            parts.append(weights[joint] * quaternion)
    return np.concatenate(parts, axis=1)


def frame_features(grid: AnalysisGrid, dimensions: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Row features ``Q`` and column features ``T`` (N, dimensions) with ``‖Q(a) − T(b)‖ ≤ Θ(a, b)``, float32.

    With ``dimensions`` the stacked three-sample features are projected on
    that many leading principal axes of a regular subsample of them
    (deterministic); None keeps every axis.
    """
    size, half = grid.size, grid.half
    samples = np.arange(size)
    rows, columns = [], []
    shared = frame_embedding(grid) if grid.root_tables[0].shape[0] == 1 else None
    for sample, weight in enumerate(SAMPLE_WEIGHTS):
        embedding = shared if shared is not None else frame_embedding(grid, sample)
        rows.append(weight * embedding[np.clip(samples + sample * half, 0, size - 1)])
        columns.append(weight * embedding[np.clip(samples - (2 - sample) * half, 0, size - 1)])
    queries = np.concatenate(rows, axis=1, dtype=np.float32)
    targets = np.concatenate(columns, axis=1, dtype=np.float32)
    if dimensions is None or dimensions >= queries.shape[1]:
        return queries, targets
    dimensions = int(dimensions)
    stride = max(1, (2 * size) // 8192)
    subsample = np.concatenate((queries[::stride], targets[::stride]))
    subsample = subsample.astype(np.float64) - subsample.mean(axis=0, dtype=np.float64)
    # The principal axes from the small covariance matrix (an SVD of the samples costs seconds).
    _, axes = np.linalg.eigh(subsample.T @ subsample)
    projection = axes[:, ::-1][:, :dimensions]
    return (queries @ projection).astype(np.float32), (targets @ projection).astype(np.float32)


def _tile_balls(grid: AnalysisGrid, members: np.ndarray, cell: int, rows: bool):
    """Balls around the row (``rows``) or column features of ``members`` (sorted samples) by ``member // cell``.

    Returns ``(cells, centres (C, 3E), radii (C,))``. The stacked features of
    :func:`frame_features` are never materialised: a ball's centre is the
    per-sample means side by side, and ``‖Q − c‖² = Σ_s u_s² ‖e_s − m_s‖²``.
    """
    size, half = grid.size, grid.half
    cells = members // cell
    present, starts = np.unique(cells, return_index=True)
    counts = np.diff(np.append(starts, cells.size))
    shared = frame_embedding(grid) if grid.root_tables[0].shape[0] == 1 else None
    centres, squared = [], np.zeros(members.size)
    for sample, weight in enumerate(SAMPLE_WEIGHTS):
        embedding = shared if shared is not None else frame_embedding(grid, sample)
        shift = sample * half if rows else -(2 - sample) * half
        values = embedding[np.clip(members + shift, 0, size - 1)]
        mean = np.add.reduceat(values, starts, axis=0) / counts[:, None]
        values -= np.repeat(mean, counts, axis=0)
        squared += weight * weight * np.einsum("ne,ne->n", values, values)
        centres.append(weight * mean)
    return present, np.concatenate(centres, axis=1), np.sqrt(np.maximum.reduceat(squared, starts))


def candidate_tiles(grid: AnalysisGrid, threshold: float, *, tile: int = DEFAULT_TILE,
                    cell: int | None = None) -> tuple[np.ndarray, np.ndarray, CandidateStats]:
    """Unordered tile pairs ``(first ≤ second)`` that can hold a Θ below ``threshold`` in either orientation.

    Tile ``t`` covers samples ``[t·tile, (t + 1)·tile)``. The valid rows and
    columns are grouped in cells of ``cell`` samples (default: the tile),
    each bounded by a ball of its features (:func:`frame_features`, every
    axis); two k-d trees over the ball centres give every pair of cells whose
    balls come within θ (one sparse pass, ``cKDTree.sparse_distance_matrix``;
    never a samples × samples matrix), and a tile pair is a candidate when
    one of its cell pairs is.
    """
    from scipy.spatial import cKDTree

    tile = int(tile)
    cell = tile if cell is None else max(1, min(int(cell), tile))
    tiles = (grid.size + tile - 1) // tile
    empty = np.zeros(0, np.int64)
    stats = CandidateStats(tiles=tiles, tile_pairs=0, candidate_pairs=0, total_pairs=tiles * tiles)
    valid_rows, valid_columns = np.flatnonzero(grid.row_valid), np.flatnonzero(grid.column_valid)
    if valid_rows.size == 0 or valid_columns.size == 0:
        return empty, empty, stats
    row_cells, row_centres, row_radii = _tile_balls(grid, valid_rows, cell, rows=True)
    column_cells, column_centres, column_radii = _tile_balls(grid, valid_columns, cell, rows=False)
    reach = float(threshold) + _SLACK
    found = cKDTree(row_centres).sparse_distance_matrix(
        cKDTree(column_centres), reach + float(row_radii.max()) + float(column_radii.max()), output_type="ndarray")
    near = found["v"] < reach + row_radii[found["i"]] + column_radii[found["j"]]
    row_tiles = row_cells[found["i"][near]] * cell // tile
    column_tiles = column_cells[found["j"][near]] * cell // tile
    if row_tiles.size == 0:
        return empty, empty, stats
    directed = np.unique(row_tiles * tiles + column_tiles)
    rows, columns = directed // tiles, directed % tiles
    keys = np.unique(np.minimum(rows, columns) * tiles + np.maximum(rows, columns))
    stats = CandidateStats(tiles=tiles, tile_pairs=int(keys.size), candidate_pairs=int(directed.size), total_pairs=tiles * tiles)
    return keys // tiles, keys % tiles, stats


class _StridedGrid:
    """Every ``stride``-th sample of an analysis grid, for :class:`DistanceBlocks`: Θ on it at (i, j) is the grid's Θ at
    (stride·i, stride·j), since ``stride`` divides ``half``."""

    def __init__(self, grid: AnalysisGrid, stride: int):
        left, right, velocities, squared, weights, needs_abs = grid.float32_tables
        roots, root_squared = grid.root_tables
        self.float32_tables = (np.ascontiguousarray(left[:, ::stride]), np.ascontiguousarray(right[:, :, ::stride]),
                               velocities[::stride], squared[::stride], weights, needs_abs)
        self.root_tables = (np.ascontiguousarray(roots[:, ::stride]), np.ascontiguousarray(root_squared[:, ::stride]))
        self.half = grid.half // stride
        self.size = int(self.root_tables[0].shape[1])


def coarse_stride(grid: AnalysisGrid) -> int | None:
    """The stride of the coarse pass: the largest of 4, 3, 2 that divides ``grid.half`` (None: no coarse pass)."""
    return next((stride for stride in (4, 3, 2) if grid.half % stride == 0), None)


def _tile_members(low: np.ndarray, high: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The fine tiles some of these coarse samples stand for, and which sample stands for which: ``(tiles (T,),
    members (T, S) float32 0/1)``, sample ``s`` standing for tiles ``low[s]`` and ``high[s]``."""
    present = np.unique(np.concatenate((low, high)))
    members = (low[None, :] == present[:, None]) | (high[None, :] == present[:, None])
    return present, members.astype(np.float32)


def _coarse_reach(grid: AnalysisGrid, low: np.ndarray, high: np.ndarray, tile: int, epsilon: int):
    """Codes of the coarse samples (as a row, as a column) sharing a bit exactly when a tile pair the coarse pair stands
    for is :func:`contact_reachable` (in either orientation)."""
    rows, columns = (codes.astype(np.int64) for codes in _tile_codes(grid, block_ranges(grid.size, tile), epsilon))
    bits = int(max(rows.max(initial=0), columns.max(initial=0))).bit_length()
    # Per coarse sample the OR over the (one or two) tiles it stands for; R(p) & C(q) or R(q) & C(p) as one AND.
    as_row, as_column = rows[low] | rows[high], columns[low] | columns[high]
    codes = as_row | (as_column << bits), as_column | (as_row << bits)
    return tuple(code.astype(np.uint8) for code in codes) if 2 * bits <= 8 else codes


def _coarse_hits(grid: AnalysisGrid, coarse: _StridedGrid, stride: int, ranges, jobs, limit: float, tile: int,
                 epsilon: int | None = None) -> list:
    """Directed fine tile pairs (``row tile · tiles + column tile``) near the valid coarse pairs below ``limit``, per part.

    With ``epsilon``, only pairs that stand for a :func:`contact_reachable` tile pair (the rest would be dropped).
    """
    engine = DistanceBlocks(coarse, ranges[0][1] - ranges[0][0], 0, fast_acos=True, chord_bound=True)
    tiles = (grid.size + tile - 1) // tile
    # A coarse sample stands for the fine samples within ±stride: the tiles of the fine samples stride before and
    # after it (the one it lies in among them).
    fine = np.arange(coarse.size) * stride
    low = np.clip(fine - stride, 0, grid.size - 1) // tile
    high = np.clip(fine + stride, 0, grid.size - 1) // tile
    reach = None if epsilon is None else _coarse_reach(grid, low, high, tile, epsilon)
    if reach is not None:
        # Per coarse block, the OR of its samples' codes: a block pair whose ORs share no bit is skipped whole.
        block_rows, block_columns = (np.bitwise_or.reduceat(codes, [start for start, _ in ranges]) for codes in reach)
    found = []
    for first, second in jobs:
        i0, i1 = ranges[first]
        j0, j1 = ranges[second]
        if reach is not None and not block_rows[first] & block_columns[second]:
            continue  # no pair of the block pair stands for a reachable tile pair, in either orientation
        theta, mirrored = engine.theta_pair(i0, i1, j0, j1, halo=0, limit=limit, reach=reach)
        for values, row0, column0 in ((theta, i0, j0), (mirrored, j0, i0)):
            if values is None:
                continue
            values = np.ascontiguousarray(values)
            rows = np.arange(row0, row0 + values.shape[0])
            columns = np.arange(column0, column0 + values.shape[1])
            grid.mask_invalid(values, rows * stride, columns * stride)
            hits = values < limit
            if not hits.any():
                continue
            # The tile pairs the hits stand for, by two small products instead of four shifted copies of every hit:
            # (row tiles × rows) · hits · (columns × column tiles) counts the hits behind each tile pair.
            row_tiles, row_members = _tile_members(low[rows], high[rows])
            column_tiles, column_members = _tile_members(low[columns], high[columns])
            touched_rows, touched_columns = np.nonzero(row_members @ hits.astype(np.float32) @ column_members.T)
            found.append(row_tiles[touched_rows] * tiles + column_tiles[touched_columns])
    return found


def _unsampled_clip_tiles(grid: AnalysisGrid, stride: int, tile: int) -> np.ndarray:
    """Directed tile pairs that pair every tile with the tiles of clips the coarse grid never samples.

    A clip whose valid rows (or columns) hold no multiple of ``stride`` (a
    clip barely longer than the blend window) has no coarse pair to stand
    for it, so its tiles are searched against every tile, as the exact search does.
    """
    tiles = (grid.size + tile - 1) // tile
    on_coarse = np.arange(grid.size) % stride == 0
    found = [np.zeros(0, np.int64)]
    for valid, as_row in ((grid.row_valid, True), (grid.column_valid, False)):
        sampled = np.unique(grid.clip_of[valid & on_coarse])
        missed = np.unique(np.flatnonzero(valid & ~np.isin(grid.clip_of, sampled)) // tile)
        if missed.size:
            every = np.arange(tiles)
            pairs = missed[:, None] * tiles + every[None, :] if as_row else every[:, None] * tiles + missed[None, :]
            found.append(pairs.ravel())
    return np.concatenate(found)


def coarse_tiles(grid: AnalysisGrid, threshold: float, *, tile: int = DEFAULT_TILE, margin: float = DEFAULT_COARSE_MARGIN,
                 workers: int = 1, epsilon: int | None = None) -> tuple[np.ndarray, np.ndarray, CandidateStats]:
    """Unordered tile pairs ``(first ≤ second)`` where Θ on the coarse grid comes below ``threshold + margin``.

    The coarse grid is every :func:`coarse_stride`-th sample (16× fewer
    pairs at stride 4), evaluated by the chord-bounded engine; a tile pair is
    a candidate when a valid coarse pair within ``stride`` samples of it has
    Θ below ``threshold + margin``, and the tiles of a clip the coarse grid
    never samples are candidates with every tile. A heuristic (Θ can dip below θ between
    coarse samples that all stay above θ + margin); the search's recall
    against the exact one is measured (docs/benchmarks.md). Without a stride
    (``half`` not a multiple of 2 or 3) every tile pair is a candidate. With
    ``epsilon`` (the search's settling reach, samples) the coarse pairs that stand only for tile pairs no clean
    transition can reach (:func:`contact_reachable`) are not evaluated: the reachable tile pairs come out the same.
    """
    tile = int(tile)
    tiles = (grid.size + tile - 1) // tile
    stride = coarse_stride(grid)
    if stride is None:
        firsts, seconds = np.triu_indices(tiles)
        return firsts, seconds, CandidateStats(tiles=tiles, tile_pairs=int(firsts.size), candidate_pairs=tiles * tiles,
                                               total_pairs=tiles * tiles)
    coarse = _StridedGrid(grid, stride)
    ranges = block_ranges(coarse.size, _COARSE_BLOCK)
    jobs = [(first, second) for first in range(len(ranges)) for second in range(first, len(ranges))]
    limit = float(threshold) + float(margin)
    found = shared_jobs(lambda share: _coarse_hits(grid, coarse, stride, ranges, share, limit, tile, epsilon), jobs, workers)
    found.append(_unsampled_clip_tiles(grid, stride, tile))
    directed = np.unique(np.concatenate(found))
    rows, columns = directed // tiles, directed % tiles
    keys = np.unique(np.minimum(rows, columns) * tiles + np.maximum(rows, columns))
    return keys // tiles, keys % tiles, CandidateStats(tiles=tiles, tile_pairs=int(keys.size),
                                                       candidate_pairs=int(directed.size), total_pairs=tiles * tiles)


def contact_reachable(grid: AnalysisGrid, ranges, firsts: np.ndarray, seconds: np.ndarray, epsilon: int) -> np.ndarray:
    """(K,) bool: which tile pairs ``(firsts[k], seconds[k])`` (indices into ``ranges``) can hold a transition at all.

    A transition is settled on a clean pair (one foot planted alone at both
    ends, on a contact point they share: :meth:`AnalysisGrid.contact_pairs`)
    within ``epsilon`` samples of a local minimum inside the tile pair, in
    either orientation. A tile pair without such a pair within that reach
    yields nothing, whatever Θ is there; on bandai1 that is 839 of the 1,755
    tile pairs the coarse pass keeps (gestures and idles stand on both feet,
    and the grid lays slow clips out together). Exact: it only drops what
    the search would find empty.
    """
    rows, columns = _tile_codes(grid, ranges, epsilon)
    firsts, seconds = np.asarray(firsts, dtype=np.int64), np.asarray(seconds, dtype=np.int64)
    return ((rows[firsts] & columns[seconds]) | (rows[seconds] & columns[firsts])) != 0


def _tile_codes(grid: AnalysisGrid, ranges, epsilon: int) -> tuple[np.ndarray, np.ndarray]:
    """Per tile of ``ranges``, as rows and as columns: the OR of the contact codes within its samples ± ``epsilon``."""
    starts = [start for start, _ in ranges]
    return tuple(np.bitwise_or.reduceat(codes, starts) for codes in grid.contact_reach(epsilon))


def candidate_search(grid: AnalysisGrid, threshold: float, *, epsilon: int, slide_weight: float, tile: int = DEFAULT_TILE,
                     workers: int = 1, scheduler: str | None = None, fast_acos: bool = True,
                     margin: float | None = DEFAULT_COARSE_MARGIN):
    """S0 by candidate tiles: ``(rows, columns, theta, stats)`` (see the module docstring).

    ``margin`` picks the tiles by the coarse pass (:func:`coarse_tiles`);
    None by the k-d tree bound (:func:`candidate_tiles`), which keeps every
    tile that can hold a transition. ``workers`` processes (threads where the
    platform cannot fork) share the tiles locally; with ``scheduler`` (a Dask scheduler address,
    ``tcp://host:port``) the cluster's workers share the fine tiles.
    """
    from vrz_cli.graph.strategies import collect_minima

    if int(tile) < 16:
        raise UsageError(f"tile must be >= 16, got {tile!r}", parameters=("tile",))
    tile = int(tile)
    grid.float32_tables, grid.sample_contacts, grid.root_tables  # noqa: B018  (built once, before any thread reads them)
    if margin is None or grid.metric != "vrz":
        firsts, seconds, stats = candidate_tiles(grid, threshold, tile=tile)
    else:
        firsts, seconds, stats = coarse_tiles(grid, threshold, tile=tile, margin=float(margin), workers=workers,
                                              epsilon=int(epsilon))
    ranges = block_ranges(grid.size, tile)
    reachable = contact_reachable(grid, ranges, firsts, seconds, int(epsilon))
    firsts, seconds = firsts[reachable], seconds[reachable]
    stats = replace(stats, searched_pairs=int(firsts.size))
    logger.debug("candidate search: %d of %d tile pairs (%.1f %% of the directed pairs), %d of them with clean pairs",
                 stats.tile_pairs, stats.tiles * (stats.tiles + 1) // 2, 100.0 * stats.fraction, stats.searched_pairs)
    jobs = list(zip(firsts.tolist(), seconds.tolist()))
    common = dict(threshold=float(threshold), epsilon=int(epsilon), slide_weight=float(slide_weight), block=tile,
                  fast_acos=bool(fast_acos), chord_bound=True)
    if scheduler:
        found = _on_cluster(scheduler, grid, ranges, jobs, common)
    else:
        from vrz_cli.graph.strategies import tile_minima

        # Interleaved shares keep the load balanced.
        found = shared_jobs(lambda share: tile_minima(grid, ranges, share, **common), jobs, workers)
    rows, columns, theta = collect_minima(found)
    return rows, columns, theta, stats


def _on_cluster(scheduler: str, grid: AnalysisGrid, ranges, jobs, common: dict) -> list:
    """The tiles on a Dask cluster: the grid scattered once to every worker, the jobs in interleaved shares."""
    from vrz_cli.batch import dask_client
    from vrz_cli.graph.strategies import tile_minima

    grid.float32_tables, grid.sample_contacts, grid.root_tables  # noqa: B018  (shipped built)
    with dask_client(scheduler) as client:
        threads = sum(client.nthreads().values()) or 1
        share_count = max(1, min(len(jobs), 4 * threads))
        shared = client.scatter(grid, broadcast=True)
        shares = [jobs[index::share_count] for index in range(share_count)]
        futures = [client.submit(tile_minima, shared, ranges, share, pure=False, **common) for share in shares]
        parts = client.gather(futures)
    return [item for part in parts for item in part]


def transition_recall(reference: tuple[np.ndarray, np.ndarray], found: tuple[np.ndarray, np.ndarray]) -> float:
    """Fraction of the ``reference`` transitions (rows, columns) that are also in ``found`` (1.0 for an empty reference)."""
    reference_rows, reference_columns = (np.asarray(values, dtype=np.int64) for values in reference)
    found_rows, found_columns = (np.asarray(values, dtype=np.int64) for values in found)
    if reference_rows.size == 0:
        return 1.0
    span = int(max(reference_rows.max(initial=0), reference_columns.max(initial=0), found_rows.max(initial=0),
                   found_columns.max(initial=0))) + 1
    hits = np.isin(reference_rows * span + reference_columns, found_rows * span + found_columns)
    return float(np.count_nonzero(hits)) / reference_rows.size
