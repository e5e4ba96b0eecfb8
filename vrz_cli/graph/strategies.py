"""Construction strategies of motion graphs: S0, SR, SC and SD, and the strongly-connected pruning.

Pure numpy; conventions as in :mod:`vrz_cli.graph.clip` (Y up, metres,
seconds). Every strategy proposes (row, column) sample pairs of the analysis
grid (:class:`vrz_cli.graph.cost.AnalysisGrid`) with their Θ.

**Footskate-clean frames.** A transition needs the same single foot planted
(:mod:`vrz_cli.graph.contacts`) at t1 in the source and at the blend start
in the target; each candidate moves by up to ±ε at both ends to the clean
pair of least ``Θ + slide_weight · residual foot speed`` with Θ below the
threshold, or is rejected.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from vrz_cli.errors import UsageError
from vrz_cli.graph.clip import Clip, root_frames
from vrz_cli.graph.blocks import DistanceBlocks, block_ranges, settled_minima_in
from vrz_cli.graph.cost import AnalysisGrid, direct_theta
from vrz_cli.core.parallel import shared_jobs

__all__ = [
    "STRATEGIES",
    "DIRECTION_CLASSES",
    "complete_search",
    "tile_minima",
    "collect_minima",
    "random_search",
    "cycle_search",
    "direction_search",
    "direction_pairs",
    "SD_VARIANTS",
    "suggested_threshold",
    "strongly_connected_components",
    "largest_component",
]

STRATEGIES = ("S0", "SR", "SC", "SD")
"""S0 complete search, SR random pairs, SC cycles (end back to start), SD direction classes."""

DIRECTION_CLASSES = ("sharp_left", "left", "straight", "right", "sharp_right")
"""The gait-segment classes of SD, by heading change, left first."""

SD_VARIANTS = ("vrz", "thesis")
"""How SD picks candidates: ``vrz`` several representatives per ordered class pair, same class included;
``thesis`` (VRZula) one random representative pair per ordered pair of different classes."""


def tile_minima(grid: AnalysisGrid, ranges: Sequence[tuple[int, int]], jobs: Sequence[tuple[int, int]], *, threshold: float,
                epsilon: int, slide_weight: float, block: int, fast_acos: bool = False, chord_bound: bool = False) -> list:
    """Settled local minima of Θ below ``threshold`` in the block pairs ``jobs`` (indices into ``ranges``), both orientations.

    Each job ``(first, second)`` evaluates the blocks (first, second) and
    (second, first) from one window of D (:class:`DistanceBlocks`, halo
    ``max(1, epsilon)``; ``fast_acos`` and ``chord_bound`` as there). Returns a list of ``(rows, columns, theta)`` parts for :func:`collect_minima`.
    """
    halo = max(1, int(epsilon))
    engine = DistanceBlocks(grid, block, halo, fast_acos=fast_acos, chord_bound=chord_bound)
    # With the chord bound, Θ only where a clean pair lies within ε + 1 samples: a minimum further from one settles on
    # nothing, and the local-minimum test of one within ε reads its neighbours, within ε + 1.
    reach = grid.contact_reach(int(epsilon) + 1) if chord_bound else None
    found = []
    for first, second in jobs:
        i0, i1 = ranges[first]
        j0, j1 = ranges[second]
        theta, mirrored = engine.theta_pair(i0, i1, j0, j1, halo=halo, limit=threshold, reach=reach)
        for values, row0, column0 in ((theta, i0, j0), (mirrored, j0, i0)):
            if values is None:
                continue
            result = settled_minima_in(grid, values, row0, column0, halo, threshold, epsilon, slide_weight)
            if result is not None:
                found.append(result)
    return found


def collect_minima(found: Sequence[tuple[np.ndarray, np.ndarray, np.ndarray]]):
    """``(rows, columns, theta)`` of the parts of :func:`tile_minima`, sorted, each pair once (the least Θ)."""
    if not found:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
    rows = np.concatenate([item[0] for item in found])
    columns = np.concatenate([item[1] for item in found])
    values = np.concatenate([item[2] for item in found])
    # Neighbouring minima often settle on the same clean pair; keep one.
    order = np.lexsort((values, columns, rows))
    rows, columns, values = rows[order], columns[order], values[order]
    first = np.ones(rows.size, dtype=bool)
    first[1:] = (rows[1:] != rows[:-1]) | (columns[1:] != columns[:-1])
    return rows[first], columns[first], values[first]


def complete_search(grid: AnalysisGrid, threshold: float, *, epsilon: int, slide_weight: float, block: int = 256,
                     workers: int = 1):
    """S0, exact: every local minimum of Θ below ``threshold`` over all sample pairs, blockwise, settled on clean frames.

    The reference of the candidate search (:func:`vrz_cli.graph.candidates.candidate_search`), which is S0's default.
    """
    ranges = block_ranges(grid.size, block)
    jobs = [(first, second) for first in range(len(ranges)) for second in range(first, len(ranges))]
    common = dict(threshold=threshold, epsilon=epsilon, slide_weight=slide_weight, block=block)
    # The shared tables are built once, before the workers read them.
    grid.float32_tables, grid.sample_contacts  # noqa: B018
    found = shared_jobs(lambda share: tile_minima(grid, ranges, share, **common), jobs, workers)
    return collect_minima(found)


def _settle_on_contacts(grid: AnalysisGrid, rows: np.ndarray, columns: np.ndarray, limit: float, epsilon: int,
                        slide_weight: float):
    """Move each transition by up to ±epsilon samples at both ends onto footskate-clean frames.

    Clean means the same single foot planted at the source frame and at the
    target's blend start (:meth:`AnalysisGrid.contact_pairs`). In each
    neighbourhood the clean pair with the least ``Θ + slide_weight · slide``
    wins, so the pinned foot is as still as possible where the pin begins
    and ends. Returns ``(rows, columns, theta)`` of winners below ``limit``;
    transitions without a clean pair nearby are rejected.
    """
    rows = np.asarray(rows, dtype=np.int64)
    columns = np.asarray(columns, dtype=np.int64)
    if rows.size == 0:
        return rows, columns, np.zeros(0)
    steps = np.arange(-epsilon, epsilon + 1)
    step_count = steps.size * steps.size
    chunk = max(1, 65536 // step_count)
    kept_rows, kept_columns, kept_theta = [], [], []
    for start in range(0, rows.size, chunk):
        trial_rows, trial_columns, owner = _window_pairs(rows[start:start + chunk], columns[start:start + chunk], epsilon, epsilon)
        safe_rows = np.clip(trial_rows, 0, grid.size - 1)
        safe_columns = np.clip(trial_columns, 0, grid.size - 1)
        usable = grid.valid_pairs(trial_rows, trial_columns)
        usable &= grid.clip_of[safe_rows] == grid.clip_of[rows[start:start + chunk]][owner]
        usable &= grid.clip_of[safe_columns] == grid.clip_of[columns[start:start + chunk]][owner]
        winners = _cheapest_clean(grid, safe_rows[usable], safe_columns[usable], owner[usable], limit, slide_weight)
        kept_rows.append(winners[0])
        kept_columns.append(winners[1])
        kept_theta.append(winners[2])
    return np.concatenate(kept_rows), np.concatenate(kept_columns), np.concatenate(kept_theta)


def _cheapest_clean(grid: AnalysisGrid, rows: np.ndarray, columns: np.ndarray, owner: np.ndarray, limit: float,
                    slide_weight: float):
    """Per owner, the clean (row, column) pair of least ``Θ + slide_weight · slide``, if its Θ is below ``limit``."""
    clean, _, _, slide = grid.contact_pairs(rows, columns)
    rows, columns, owner, slide = rows[clean], columns[clean], owner[clean], slide[clean]
    if rows.size == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
    theta = direct_theta(grid, rows, columns)
    score = theta + slide_weight * slide
    order = np.lexsort((columns, rows, score, owner))
    first = np.ones(order.size, dtype=bool)
    first[1:] = owner[order][1:] != owner[order][:-1]
    best = order[first]
    below = theta[best] < limit
    return rows[best][below], columns[best][below], theta[best][below]


def _valid_samples(grid: AnalysisGrid) -> tuple[np.ndarray, np.ndarray]:
    return np.flatnonzero(grid.row_valid), np.flatnonzero(grid.column_valid)


def random_search(grid: AnalysisGrid, threshold: float, rng: np.random.Generator, *, max_edges: int, max_tries: int,
                   epsilon: int, slide_weight: float, batch: int = 4096):
    """SR: random sample pairs until ``max_edges`` clean transitions below θ or ``max_tries`` pairs drawn."""
    valid_rows, valid_columns = _valid_samples(grid)
    found_rows, found_columns, found_theta = [], [], []
    accepted = tried = 0
    while accepted < max_edges and tried < max_tries:
        count = min(batch, max_tries - tried)
        rows = valid_rows[rng.integers(0, valid_rows.size, count)]
        columns = valid_columns[rng.integers(0, valid_columns.size, count)]
        tried += count
        keep = grid.valid_pairs(rows, columns)
        rows, columns = rows[keep], columns[keep]
        theta = direct_theta(grid, rows, columns)
        below = theta < threshold
        rows, columns, theta = _settle_on_contacts(grid, rows[below], columns[below], threshold, epsilon, slide_weight)
        take = min(max_edges - accepted, rows.size)
        found_rows.append(rows[:take])
        found_columns.append(columns[:take])
        found_theta.append(theta[:take])
        accepted += take
    if not found_rows:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
    return np.concatenate(found_rows), np.concatenate(found_columns), np.concatenate(found_theta)


def _best_clean_in_windows(grid: AnalysisGrid, rows: np.ndarray, columns: np.ndarray, owner: np.ndarray, limit: float,
                           slide_weight: float):
    """Per owner, the best valid, footskate-clean (row, column) pair below ``limit`` (see :func:`_cheapest_clean`)."""
    inside = grid.valid_pairs(rows, columns)
    return _cheapest_clean(grid, rows[inside], columns[inside], owner[inside], limit, slide_weight)


def _window_pairs(row_centres: np.ndarray, column_centres: np.ndarray, row_radius: int, column_radius: int,
                  row_shift: int = 0, column_shift: int = 0):
    """All (row, column) pairs in rectangles around centre pairs, with the index of their rectangle."""
    row_steps = np.arange(-row_radius, row_radius + 1) + row_shift
    column_steps = np.arange(-column_radius, column_radius + 1) + column_shift
    step_rows, step_columns = (values.ravel() for values in np.meshgrid(row_steps, column_steps, indexing="ij"))
    rows = (np.asarray(row_centres)[:, None] + step_rows[None, :]).ravel()
    columns = (np.asarray(column_centres)[:, None] + step_columns[None, :]).ravel()
    owner = np.repeat(np.arange(len(row_centres)), step_rows.size)
    return rows, columns, owner


def cycle_search(grid: AnalysisGrid, limit: float, *, window: float, slide_weight: float):
    """SC: per clip, the best clean transition from its last ``window`` seconds back to its first."""
    half = grid.half
    span = max(0, int(round(window * grid.rate)))
    row_centres, column_centres = [], []
    for index in range(len(grid.clips)):
        start = int(grid.starts[index])
        stop = start + int(np.count_nonzero(grid.clip_of == index))
        last_row = stop - 1 - 2 * half
        first_column = start + 2 * half
        if last_row < start:
            continue
        # Rectangle [last_row − span, last_row] × [first_column, first_column + span].
        row_centres.append(last_row - span // 2)
        column_centres.append(first_column + span // 2)
    if not row_centres:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
    radius = span // 2
    rows, columns, owner = _window_pairs(np.array(row_centres), np.array(column_centres), radius, radius)
    owner_clip = grid.clip_of[np.clip(np.array(row_centres), 0, grid.size - 1)]
    same = (grid.clip_of[np.clip(rows, 0, grid.size - 1)] == owner_clip[owner]) & (grid.clip_of[np.clip(columns, 0, grid.size - 1)] == owner_clip[owner])
    return _best_clean_in_windows(grid, rows[same], columns[same], owner[same], limit, slide_weight)


def _gait_segments(grid: AnalysisGrid) -> dict[str, np.ndarray]:
    """Segments between touch-downs, per clip: start/end samples, the feet touching down there, heading change (rad)."""
    parts: dict[str, list[np.ndarray]] = {"start": [], "end": [], "start_foot": [], "end_foot": [], "turn": []}
    for index, clip in enumerate(grid.clips):
        foot_planted = grid.contacts[index].any(axis=2)
        touchdown = np.zeros(foot_planted.shape, dtype=bool)
        touchdown[1:] = foot_planted[1:] & ~foot_planted[:-1]
        events = np.flatnonzero(touchdown.any(axis=1))
        if events.size < 2:
            continue
        event_feet = np.argmax(touchdown[events], axis=1)
        heading = _smoothed_heading(clip)[events]
        offset = int(grid.starts[index])
        last = offset + int(np.count_nonzero(grid.clip_of == index)) - 1
        samples = np.clip(np.rint(events / clip.frames_per_second * grid.rate).astype(np.int64) + offset, offset, last)
        parts["start"].append(samples[:-1])
        parts["end"].append(samples[1:])
        parts["start_foot"].append(event_feet[:-1])
        parts["end_foot"].append(event_feet[1:])
        parts["turn"].append(np.diff(heading))
    return {key: (np.concatenate(values) if values else np.zeros(0)) for key, values in parts.items()}


def _smoothed_heading(clip: Clip, seconds: float = 1.0) -> np.ndarray:
    """(F,) unwrapped root heading averaged over ``seconds`` (about one stride), which cancels the pelvis's sway."""
    heading = np.unwrap(root_frames(clip)[:, 0])
    reach = max(1, int(round(0.5 * seconds * clip.frames_per_second)))
    padded = np.concatenate((np.full(reach, heading[0]), heading, np.full(reach, heading[-1])))
    sums = np.concatenate(([0.0], np.cumsum(padded)))
    width = 2 * reach + 1
    return (sums[width:] - sums[:-width]) / width


def direction_pairs(grid: AnalysisGrid, rng: np.random.Generator, *, bins_degrees: Sequence[float],
                    representatives: tuple[int, int], sd: str = "vrz"):
    """SD's candidate pairs before settling: ``(rows, columns, source classes, target classes)``.

    Gait segments are classed by smoothed pelvis heading change
    (:func:`_smoothed_heading`, classes :data:`DIRECTION_CLASSES`). A pair
    leaves a source segment at its closing touch-down (row) and enters a
    target segment whose opening touch-down starts the blend (column); the
    target opens with the foot the source closes with, so one foot can stay
    planted through the blend.

    ``sd="vrz"``: for every ordered class pair (same class included),
    ``representatives[0]`` random source segments each try
    ``representatives[1]`` random target segments. ``sd="thesis"`` (VRZula):
    one random (source, target) pair per ordered pair of *different* classes,
    drawn uniformly from the foot-compatible pairs; ``representatives`` is
    not used.
    """
    if sd not in SD_VARIANTS:
        raise UsageError(f"sd must be one of {list(SD_VARIANTS)!r}, got {sd!r}", parameters=("sd",))
    empty = np.zeros(0, np.int64)
    segments = _gait_segments(grid)
    if segments["start"].size == 0:
        return empty, empty, empty, empty
    # np.digitize over increasing bins numbers the sharpest right turn 0;
    # flip so class indices follow DIRECTION_CLASSES (left first).
    classes = len(DIRECTION_CLASSES) - 1 - np.digitize(np.degrees(segments["turn"]), np.asarray(bins_degrees, dtype=np.float64))
    source_count, target_count = representatives
    found: list[tuple[int, int, int, int]] = []
    for source_class in range(len(DIRECTION_CLASSES)):
        sources = np.flatnonzero(classes == source_class)
        if sources.size == 0:
            continue
        for target_class in range(len(DIRECTION_CLASSES)):
            if sd == "thesis":
                if target_class == source_class:
                    continue
                targets = np.flatnonzero(classes == target_class)
                compatible = segments["end_foot"][sources][:, None] == segments["start_foot"][targets][None, :]
                pair_sources, pair_targets = np.nonzero(compatible)
                if pair_sources.size == 0:
                    continue
                pick = int(rng.integers(0, pair_sources.size))
                chosen = [(int(sources[pair_sources[pick]]), int(targets[pair_targets[pick]]))]
            else:
                chosen = []
                for source in rng.choice(sources, size=min(source_count, sources.size), replace=False):
                    targets = np.flatnonzero((classes == target_class) & (segments["start_foot"] == segments["end_foot"][source]))
                    if targets.size == 0:
                        continue
                    chosen += [(int(source), int(target))
                               for target in rng.choice(targets, size=min(target_count, targets.size), replace=False)]
            for source, target in chosen:
                found.append((int(segments["end"][source]), int(segments["start"][target]) + 2 * grid.half,
                              source_class, target_class))
    if not found:
        return empty, empty, empty, empty
    rows, columns, source_classes, target_classes = (np.array(values, dtype=np.int64) for values in zip(*found))
    return rows, columns, source_classes, target_classes


def direction_search(grid: AnalysisGrid, threshold: float, rng: np.random.Generator, *, bins_degrees: Sequence[float],
                      representatives: tuple[int, int], epsilon: int, slide_weight: float, sd: str = "vrz"):
    """SD: best clean transitions near the candidate pairs of :func:`direction_pairs` (``sd`` picks the variant).

    The heading is averaged over about a stride (:func:`_smoothed_heading`),
    so a segment's class says where the walk is going, not how the pelvis
    sways within the step. Each candidate moves by up to ±epsilon samples at
    both ends; the best clean pair below ``threshold`` per candidate is kept.
    """
    row_centres, column_centres, _, _ = direction_pairs(grid, rng, bins_degrees=bins_degrees,
                                                        representatives=representatives, sd=sd)
    if row_centres.size == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
    rows, columns, owner = _window_pairs(row_centres, column_centres, epsilon, epsilon)
    return _best_clean_in_windows(grid, rows, columns, owner, threshold, slide_weight)


def suggested_threshold(grid: AnalysisGrid, rng: np.random.Generator, samples: int = 20000) -> float:
    """The 5th percentile of Θ over random valid sample pairs."""
    valid_rows, valid_columns = _valid_samples(grid)
    if valid_rows.size == 0 or valid_columns.size == 0:
        return float("nan")
    rows = valid_rows[rng.integers(0, valid_rows.size, samples)]
    columns = valid_columns[rng.integers(0, valid_columns.size, samples)]
    keep = grid.valid_pairs(rows, columns)
    if not np.any(keep):
        return float("nan")
    return float(np.percentile(direct_theta(grid, rows[keep], columns[keep]), 5.0))


def strongly_connected_components(node_count: int, sources: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """(node_count,) component index of every node (Tarjan's algorithm, iterative, no recursion).

    Components are numbered in the order Tarjan completes them (reverse
    topological order of the condensation).
    """
    sources = np.asarray(sources, dtype=np.int64)
    targets = np.asarray(targets, dtype=np.int64)
    order = np.argsort(sources, kind="stable")
    sorted_targets = targets[order].tolist()
    starts = np.searchsorted(sources[order], np.arange(node_count + 1)).tolist()
    index_of = [-1] * node_count
    low = [0] * node_count
    on_stack = [False] * node_count
    component = [-1] * node_count
    stack: list[int] = []
    counter = 0
    components = 0
    for root in range(node_count):
        if index_of[root] >= 0:
            continue
        # Each frame is [node, next edge position]; the explicit stack replaces recursion.
        work = [[root, starts[root]]]
        index_of[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack[root] = True
        while work:
            frame = work[-1]
            node, position = frame
            if position < starts[node + 1]:
                frame[1] = position + 1
                child = sorted_targets[position]
                if index_of[child] < 0:
                    index_of[child] = low[child] = counter
                    counter += 1
                    stack.append(child)
                    on_stack[child] = True
                    work.append([child, starts[child]])
                elif on_stack[child]:
                    low[node] = min(low[node], index_of[child])
                continue
            work.pop()
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[node])
            if low[node] == index_of[node]:
                while True:
                    member = stack.pop()
                    on_stack[member] = False
                    component[member] = components
                    if member == node:
                        break
                components += 1
    return np.array(component, dtype=np.int64)


def largest_component(node_count: int, sources: np.ndarray, targets: np.ndarray) -> tuple[np.ndarray, int]:
    """Nodes of the largest strongly connected component (ties: the one holding the lowest node), and the component count."""
    component = strongly_connected_components(node_count, sources, targets)
    sizes = np.bincount(component, minlength=1)
    first_node = np.full(sizes.size, node_count)
    np.minimum.at(first_node, component, np.arange(node_count))
    best = int(np.lexsort((first_node, -sizes))[0])
    return component == best, int(sizes.size)
