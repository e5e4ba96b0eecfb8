"""Building a motion graph: strategies propose transitions, duplicates merge, pruning keeps one strongly connected part.

Pure numpy; conventions as in :mod:`vrz_cli.graph.clip` (Y up, metres,
seconds, radians). The method is that of Kovar, Gleicher and Pighin (2002)
with the metrics of Wang and Bodenheimer (2003) as VRZula formulates them
(:mod:`vrz_cli.graph.features`, :mod:`vrz_cli.graph.cost`). Each kept
transition gets its alignment (the rigid 2D transform that moves the target
clip into the source's space) and its foot pin (:mod:`vrz_cli.graph.blend`).
With ``speed_bound`` a transition whose blend changes speed faster than the
clips ever do is rejected, and the graph pruned again (:func:`_smooth_transitions`).
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Sequence

import numpy as np

from vrz_cli.core.parallel import local_workers
from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.graph.candidates import candidate_search
from vrz_cli.graph.clip import Clip, heading_and_tilt, rotate_xz
from vrz_cli.graph.cost import DEFAULT_BLEND_WINDOW, DEFAULT_THRESHOLDS, AnalysisGrid, analysis_grid
from vrz_cli.graph.features import ROOT_WEIGHTS, check_metric, resolve_weights
from vrz_cli.graph.graph import MotionGraph, PruneReport
from vrz_cli.graph.smoothness import smooth_candidates
from vrz_cli.graph.strategies import (
    SD_VARIANTS,
    STRATEGIES,
    complete_search,
    cycle_search,
    direction_search,
    largest_component,
    random_search,
    suggested_threshold,
)

logger = logging.getLogger(__name__)

__all__ = ["build_motion_graph"]


def _merge_duplicates(transitions: dict[str, np.ndarray], clips: Sequence[Clip], window: float) -> np.ndarray:
    """Indices of transitions kept after merging proximal duplicates (same clips, both ends within ``window`` s).

    Vectorised suppression on a grid of ``window``-sized cells: each cell
    keeps its cheapest transition, then a survivor is dropped if a cheaper
    survivor in a neighbouring cell lies within ``window`` at both ends.
    Ties go to the earlier strategy.
    """
    count = transitions["theta"].shape[0]
    if count == 0:
        return np.zeros(0, dtype=np.int64)
    rank = np.empty(count, dtype=np.int64)
    rank[np.lexsort((transitions["order"], transitions["theta"]))] = np.arange(count)
    rates = np.array([clip.frames_per_second for clip in clips])
    source_reach = np.maximum(1, np.rint(window * rates[transitions["source_clip"]])).astype(np.int64)
    target_reach = np.maximum(1, np.rint(window * rates[transitions["target_clip"]])).astype(np.int64)
    source_cell = transitions["source_frame"] // source_reach
    target_cell = transitions["target_frame"] // target_reach
    span = int(max(source_cell.max(), target_cell.max())) + 3
    pair = transitions["source_clip"] * len(clips) + transitions["target_clip"]

    def key(pairs, source, target):
        return (pairs * span + source + 1) * span + target + 1

    keys = key(pair, source_cell, target_cell)
    by_rank = np.argsort(rank)
    _, first = np.unique(keys[by_rank], return_index=True)
    survivors = np.sort(by_rank[first])
    survivor_keys = keys[survivors]
    order = np.argsort(survivor_keys)
    sorted_keys = survivor_keys[order]
    dropped = np.zeros(survivors.size, dtype=bool)
    for step_source in (-1, 0, 1):
        for step_target in (-1, 0, 1):
            if step_source == 0 and step_target == 0:
                continue
            wanted = key(pair[survivors], source_cell[survivors] + step_source, target_cell[survivors] + step_target)
            position = np.minimum(np.searchsorted(sorted_keys, wanted), sorted_keys.size - 1)
            other = survivors[order[position]]
            exists = sorted_keys[position] == wanted
            close = (np.abs(transitions["source_frame"][other] - transitions["source_frame"][survivors]) <= source_reach[survivors]) & (
                np.abs(transitions["target_frame"][other] - transitions["target_frame"][survivors]) <= target_reach[survivors])
            dropped |= exists & close & (rank[other] < rank[survivors])
    return survivors[~dropped]


def _transition_geometry(grid: AnalysisGrid, transitions: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Alignment (heading, x, z) and pin (joint, seconds) of transitions, vectorised over all of them.

    The heading aligns the target's root at the blend start with the
    source's at t1; the translation puts the target's pinned contact point,
    at the end of the pinned interval, onto the source's at t1. A contact
    point planted at both ends of the blend (in the source at t1 and in the
    target at t2; the ankle first, else the toe) is pinned for the whole
    window; otherwise the candidate's point is pinned while it stays planted
    in both clips (:mod:`vrz_cli.graph.blend` then eases it out).
    """
    clips = grid.clips
    blend_window = grid.blend_window
    offsets, _, _, runs, _ = grid.native_contacts
    count = transitions["source_clip"].shape[0]
    source_clip, target_clip = transitions["source_clip"], transitions["target_clip"]
    source_frame, target_frame, start_frame = transitions["source_frame"], transitions["target_frame"], transitions["start_frame"]
    foot, point = transitions["foot"], transitions["point"]
    rates = np.array([clip.frames_per_second for clip in clips])
    # Planted at both ends: (N, P) per contact point; the first such point is pinned over the whole window.
    both_ends = (runs[offsets[source_clip] + source_frame, foot] > 0) & (runs[offsets[target_clip] + target_frame, foot] > 0)
    whole = both_ends.any(axis=1)
    point = np.where(whole, np.argmax(both_ends, axis=1), point)
    source_run = runs[offsets[source_clip] + source_frame, foot, point]
    target_run = runs[offsets[target_clip] + start_frame, foot, point]
    pin_duration = np.where(whole, blend_window, np.minimum.reduce([
        np.maximum(source_run - 1, 0) / rates[source_clip],
        np.maximum(target_run - 1, 0) / rates[target_clip],
        np.full(count, blend_window),
    ]))
    contact_table = np.array([[list(side) for side in clips[0].contact_joints()]]).reshape(2, -1)
    pin_joint = contact_table[foot, point]
    chain = grid.chain
    root_column = int(chain.column([clips[0].root_joint])[0])
    source_index = chain.offsets[source_clip] + source_frame
    source_translations, source_rotations = chain.translations[source_index], chain.rotations[source_index]
    source_heading = heading_and_tilt(source_rotations[:, root_column])[0]
    source_point = chain.world_positions(source_translations, source_rotations, pin_joint)
    start_times = target_frame / rates[target_clip] - blend_window
    _, start_rotations = chain.sample(target_clip, start_times, slice(root_column, root_column + 1))
    target_heading = heading_and_tilt(start_rotations[:, 0])[0]
    pin_translations, pin_rotations = chain.sample(target_clip, start_times + pin_duration)
    target_point = chain.world_positions(pin_translations, pin_rotations, pin_joint)
    heading = source_heading - target_heading
    x, z = rotate_xz(heading, target_point[:, 0], target_point[:, 2])
    alignment = np.stack((heading, source_point[:, 0] - x, source_point[:, 2] - z), axis=-1)
    return {"alignment": alignment, "pin_joint": pin_joint, "pin_duration": pin_duration}


def _add_geometry(grid: AnalysisGrid, transitions: dict[str, np.ndarray], used: np.ndarray) -> None:
    """Fill ``alignment``, ``pin_joint`` and ``pin_duration`` of the transitions ``used`` (:func:`_transition_geometry`)."""
    count = transitions["theta"].shape[0]
    transitions.setdefault("alignment", np.zeros((count, 3)))
    transitions.setdefault("pin_joint", np.full(count, -1, dtype=np.int64))
    transitions.setdefault("pin_duration", np.zeros(count))
    # In chunks: the forward kinematics of every transition at once would
    # hold gigabytes for a long library of similar clips.
    for start in range(0, used.size, 32768):
        chunk = used[start:start + 32768]
        geometry = _transition_geometry(grid, {key: value[chunk] for key, value in transitions.items()})
        for key, value in geometry.items():
            transitions[key][chunk] = value


def _smooth_transitions(grid: AnalysisGrid, transitions: dict[str, np.ndarray]) -> np.ndarray:
    """(N,) booleans: the transitions whose blend is no rougher than the clips (the transition-smoothness goal).

    A transition is kept when, over its blend and both seams at the clips'
    rate, the body root's largest per-frame speed change is at most the
    root's largest within the clips, and every joint's at most the largest
    of any joint within them (:func:`vrz_cli.graph.smoothness.smooth_candidates`).
    The blend is measured without the pin, which turns only the pinned
    leg, so the figure is exact for every joint above and beside it. The root
    is the plain blend, so the alignment decides it: where the pelvis sits
    over the planted foot differently in the two poses (10 cm becomes 0.22
    m/s per frame at 30 fps) or their velocities differ, the blend is
    rougher than any clip frame.
    """
    clips = grid.clips
    rate = clips[0].frames_per_second
    # The window as the graph stores it (float32), so the figure is the one measured on the stored graph.
    window = float(np.float32(grid.blend_window))
    return smooth_candidates(clips, transitions["source_clip"], transitions["source_frame"], transitions["target_clip"],
                             transitions["target_frame"], transitions["alignment"], window, rate)


def _prune(clips: Sequence[Clip], arrays: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray, PruneReport]:
    """Nodes and edges (booleans) of the largest strongly connected component of a :func:`_graph_arrays` graph; its report."""
    node_count = arrays["node_clips"].shape[0]
    keep_node, components = largest_component(node_count, arrays["sources"], arrays["targets"])
    keep_edge = keep_node[arrays["sources"]] & keep_node[arrays["targets"]]
    removed_clip = ~keep_edge & (arrays["kind"] == 0)
    remaining = set(arrays["node_clips"][keep_node].tolist())
    report = PruneReport(
        components=components,
        kept_nodes=int(keep_node.sum()),
        removed_nodes=int(node_count - keep_node.sum()),
        removed_edges=int((~keep_edge).sum()),
        removed_transitions=int((~keep_edge & (arrays["kind"] == 1)).sum()),
        removed_clip_seconds=float(arrays["duration"][removed_clip].sum()),
        clips_without_nodes=tuple(clip.name for index, clip in enumerate(clips) if index not in remaining),
    )
    return keep_node, keep_edge, report


def _graph_arrays(clips: Sequence[Clip], transitions: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Nodes and edges as arrays: every clip cut at its transition frames (and its ends), plus the transitions.

    Edges: clip edges first (kind 0), then transitions (kind 1) in the order
    of ``transitions``; ``transition`` indexes the transition of each edge (−1
    for clip edges).
    """
    frame_counts = np.array([clip.frame_count for clip in clips], dtype=np.int64)
    span = int(frame_counts.max()) + 1
    all_clips = np.concatenate((np.arange(len(clips)), np.arange(len(clips)), transitions["source_clip"], transitions["target_clip"]))
    all_frames = np.concatenate((np.zeros(len(clips), np.int64), frame_counts - 1, transitions["source_frame"], transitions["target_frame"]))
    keys = np.unique(all_clips * span + all_frames)
    node_clips, node_frames = keys // span, keys % span
    consecutive = np.flatnonzero(node_clips[1:] == node_clips[:-1])
    rates = np.array([clip.frames_per_second for clip in clips])
    clip_durations = (node_frames[consecutive + 1] - node_frames[consecutive]) / rates[node_clips[consecutive]]
    transition_count = transitions["source_clip"].shape[0]
    return {
        "node_clips": node_clips,
        "node_frames": node_frames,
        "sources": np.concatenate((consecutive, np.searchsorted(keys, transitions["source_clip"] * span + transitions["source_frame"]))),
        "targets": np.concatenate((consecutive + 1, np.searchsorted(keys, transitions["target_clip"] * span + transitions["target_frame"]))),
        "kind": np.concatenate((np.zeros(consecutive.size, np.int64), np.ones(transition_count, np.int64))),
        "duration": np.concatenate((clip_durations, np.full(transition_count, 0.0))),
        "transition": np.concatenate((np.full(consecutive.size, -1, np.int64), np.arange(transition_count))),
    }


def _edge_arrays(clips: Sequence[Clip], arrays: dict[str, np.ndarray], transitions: dict[str, np.ndarray],
                 keep_edge: np.ndarray, renumber: np.ndarray, blend_window: float) -> dict[str, np.ndarray]:
    """The kept edges as the parallel ``edge_*`` arrays of :class:`MotionGraph`, sorted by (source, kind, target)."""
    kept = np.flatnonzero(keep_edge)
    order = kept[np.lexsort((arrays["targets"][kept], arrays["kind"][kept], renumber[arrays["sources"][kept]]))]
    transition = arrays["transition"][order]
    is_transition = transition >= 0
    index = np.where(is_transition, transition, 0)
    labels = np.array([clip.label for clip in clips], dtype=object)
    clip_labels = labels[arrays["node_clips"][arrays["sources"][order]]]
    if transitions["source_clip"].size:
        source_labels = labels[transitions["source_clip"][index]]
        target_labels = labels[transitions["target_clip"][index]]
    else:
        source_labels = target_labels = np.full(order.size, "", dtype=object)
    mixed = source_labels + ">" + target_labels
    transition_labels = np.where(source_labels == target_labels, source_labels, mixed)

    def pick(key: str, empty):
        """The transitions' ``key`` values on transition edges, ``empty`` on clip edges."""
        where = is_transition if np.ndim(empty) == 0 else is_transition[:, None]
        values = transitions[key][index] if transitions[key].size else np.broadcast_to(empty, (order.size,) + np.shape(empty))
        return np.where(where, values, empty)

    return {
        "edge_sources": renumber[arrays["sources"][order]],
        "edge_targets": renumber[arrays["targets"][order]],
        "edge_kinds": np.where(is_transition, "transition", "clip"),
        "edge_costs": pick("theta", 0.0),
        "edge_durations": np.where(is_transition, float(blend_window), arrays["duration"][order]),
        "edge_blend_windows": np.where(is_transition, float(blend_window), 0.0),
        "edge_labels": np.where(is_transition, transition_labels, clip_labels).astype(str),
        "edge_alignments": pick("alignment", np.zeros(3)),
        "edge_pin_feet": pick("foot", -1),
        "edge_pin_joints": pick("pin_joint", -1),
        "edge_pin_durations": pick("pin_duration", 0.0),
        "edge_strategies": np.where(is_transition, pick("strategy", ""), "").astype(str),
    }


def build_motion_graph(
    clips: Sequence[Clip],
    *,
    strategies: Sequence[str] = ("S0", "SC"),
    threshold: float | None = None,
    cycle_threshold: float | None = None,
    blend_window: float = DEFAULT_BLEND_WINDOW,
    analysis_rate: float = 30.0,
    seed: int = 0,
    max_edges: int = 1000,
    max_tries: int = 100000,
    joint_weights=None,
    velocity_weight: float | None = None,
    minimum_jump: float = 0.5,
    epsilon: float = 0.075,
    merge_window: float = 0.1,
    cycle_window: float = 1.2,
    direction_bins_degrees: Sequence[float] = (-15.0, -5.0, 5.0, 15.0),
    representatives: int | tuple[int, int] = (32, 4),
    metric: str = "vrz",
    sd: str = "vrz",
    slide_weight: float = 1.0,
    prune: bool = True,
    workers: int | None = None,
    block: int = 256,
    exact: bool = False,
    scheduler: str | None = None,
    speed_bound: bool = True,
) -> MotionGraph:
    """Build a motion graph from clips that share one skeleton.

    ``strategies`` (any of :data:`STRATEGIES`, applied together):

    * ``S0`` complete search: every local minimum of Θ over all sample pairs
      below ``threshold`` (blockwise float32 on the analysis grid); by
      default through the candidate search of :mod:`vrz_cli.graph.candidates`
      (a coarse pass on every 4th sample picks the grid tiles, a chord
      bound skips the arccos where Θ cannot be below θ; with
      ``scheduler``, a Dask scheduler address, on that cluster), with
      ``exact`` over every tile by the reference engine;
    * ``SR`` random pairs (seeded) until ``max_edges`` transitions or
      ``max_tries`` pairs;
    * ``SC`` cycles: the best transition from the last ``cycle_window`` seconds
      of each clip back to its first, below ``cycle_threshold`` (default θ);
    * ``SD`` direction classes: gait segments between touch-downs, classed by
      pelvis heading change with ``direction_bins_degrees`` into
      :data:`DIRECTION_CLASSES`; best transitions between random
      representatives of every ordered class pair (``representatives`` =
      sources per class pair, targets per source; an int means both).
      ``sd="thesis"`` instead draws one random representative pair per
      ordered pair of different classes, as VRZula does
      (:func:`vrz_cli.graph.strategies.direction_pairs`).

    ``metric`` is the posture metric (:data:`vrz_cli.graph.features.METRICS`):
    ``vrz`` (root velocity, vrz's joint weights) or ``thesis`` (the root
    position term and Lee et al.'s joint set, VRZula's reading of Wang and
    Bodenheimer). ``threshold`` and ``velocity_weight`` default to the
    metric's (:data:`vrz_cli.graph.cost.DEFAULT_THRESHOLDS`,
    :data:`vrz_cli.graph.features.ROOT_WEIGHTS`).

    ``threshold`` is θ_max for Θ (radians of weighted joint rotation plus
    ``velocity_weight`` × m/s of root velocity difference; the default suits
    CMU locomotion: two walks of one subject match at about 0.2–0.4).
    Every transition is moved by up to ``epsilon`` seconds at both ends onto
    frames where the same single foot is planted (else rejected), preferring
    a still foot (``Θ + slide_weight × foot speed`` in s/m is minimised; see
    :meth:`AnalysisGrid.contact_pairs`), proximal
    duplicates within ``merge_window`` seconds are merged, and with ``prune``
    the graph is cut to its largest strongly connected component
    (:attr:`MotionGraph.pruned` reports the rest). With ``speed_bound``
    (the default) a transition of the pruned graph is rejected when its
    blend changes the root's speed per frame more than the root ever does in
    the clips, or any joint's more than any joint ever does
    (:func:`_smooth_transitions`; ``parameters["rough"]`` counts them), and
    the rest is pruned again until every transition left has been tested. ``analysis_rate`` (Hz) is
    the requested rate of the analysis grid; ``minimum_jump`` seconds bars
    no-op jumps within a clip; ``workers`` threads (default: up to 2, the
    CPU count) share the complete search in ``block``-sample blocks. The
    result does not depend on ``workers`` and is deterministic for a given
    ``seed``.
    """
    started = time.perf_counter()
    # The thesis metric's Θ has other units: its own default θ and λ.
    check_metric(metric)
    if sd not in SD_VARIANTS:
        raise UsageError(f"sd must be one of {list(SD_VARIANTS)!r}, got {sd!r}", parameters=("sd",))
    threshold = DEFAULT_THRESHOLDS[metric] if threshold is None else threshold
    velocity_weight = ROOT_WEIGHTS[metric] if velocity_weight is None else velocity_weight
    strategies = tuple(dict.fromkeys(str(name).upper() for name in strategies))
    unknown = [name for name in strategies if name not in STRATEGIES]
    if unknown or not strategies:
        raise UsageError(f"unknown strategies {unknown!r}; choose from {STRATEGIES!r}")
    for name, value in (("threshold", threshold), ("epsilon", epsilon), ("merge_window", merge_window),
                        ("minimum_jump", minimum_jump), ("slide_weight", slide_weight), ("cycle_window", cycle_window)):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0.0):
            raise UsageError(f"{name} must be a non-negative number, got {value!r}")
    if threshold <= 0.0:
        raise UsageError(f"threshold must be positive, got {threshold!r}")
    if isinstance(representatives, (int, np.integer)):
        representatives = (int(representatives), int(representatives))
    representatives = tuple(int(value) for value in representatives)
    if int(max_edges) < 0 or int(max_tries) < 0 or len(representatives) != 2 or min(representatives) < 1:
        raise UsageError(f"max_edges, max_tries must be >= 0 and representatives >= 1, got {max_edges!r}, {max_tries!r}, {representatives!r}")
    if workers is not None and int(workers) < 1 or int(block) < 16:
        raise UsageError(f"workers must be >= 1 and block >= 16, got {workers!r} and {block!r}")
    clips = tuple(clips)
    if workers is None:
        workers = local_workers()
    grid = analysis_grid(clips, blend_window=float(blend_window), analysis_rate=float(analysis_rate), joint_weights=joint_weights,
                          velocity_weight=float(velocity_weight), minimum_jump=float(minimum_jump), metric=metric)
    cycle_limit = float(threshold if cycle_threshold is None else cycle_threshold)
    epsilon_samples = int(round(epsilon * grid.rate))
    # Only SR and SD draw: numpy.random (about 10 ms of import) is not loaded for S0 and SC.
    rng = np.random.default_rng(seed) if {"SR", "SD"} & set(strategies) else None
    found: list[tuple[str, np.ndarray, np.ndarray, np.ndarray]] = []
    timings: dict[str, float] = {"grid": time.perf_counter() - started}
    candidate_stats = None
    for name in strategies:
        began = time.perf_counter()
        if name == "S0" and exact:
            rows, columns, theta = complete_search(grid, threshold, epsilon=epsilon_samples, slide_weight=slide_weight,
                                                    block=block, workers=workers)
        elif name == "S0":
            rows, columns, theta, candidate_stats = candidate_search(grid, threshold, epsilon=epsilon_samples,
                                                                     slide_weight=slide_weight, tile=block,
                                                                     workers=workers, scheduler=scheduler)
        elif name == "SR":
            rows, columns, theta = random_search(grid, threshold, rng, max_edges=int(max_edges), max_tries=int(max_tries),
                                                  epsilon=epsilon_samples, slide_weight=slide_weight)
        elif name == "SC":
            rows, columns, theta = cycle_search(grid, cycle_limit, window=cycle_window, slide_weight=slide_weight)
        else:
            rows, columns, theta = direction_search(grid, threshold, rng, bins_degrees=direction_bins_degrees,
                                                     representatives=representatives, epsilon=max(epsilon_samples, 1) * 2,
                                                     slide_weight=slide_weight, sd=sd)
        found.append((name, rows, columns, theta))
        timings[name] = time.perf_counter() - began
        logger.debug("strategy %s: %d transitions in %.3f s", name, rows.size, timings[name])
    rows = np.concatenate([item[1] for item in found])
    columns = np.concatenate([item[2] for item in found])
    if rows.size == 0:
        suggestion = suggested_threshold(grid, np.random.default_rng(seed))
        raise BadDataError(
            f"no transitions under θ = {threshold!r} with strategies {list(strategies)!r}; "
            f"try a threshold near {suggestion:.3g} (the 5th percentile of Θ over these clips)"
        )
    theta = np.concatenate([item[3] for item in found])
    strategy_of = np.concatenate([np.full(item[1].size, item[0]) for item in found])
    strategy_order = np.concatenate([np.full(item[1].size, order) for order, item in enumerate(found)])
    source_clip, source_frame, target_clip, target_frame, start_frame = grid.native_transition_frames(rows, columns)
    _, foot, point, _ = grid.contact_pairs(rows, columns)
    transitions = {
        "source_clip": source_clip, "source_frame": source_frame, "target_clip": target_clip,
        "target_frame": target_frame, "start_frame": start_frame, "theta": theta, "foot": foot, "point": point,
        "strategy": strategy_of, "order": strategy_order,
    }
    kept = _merge_duplicates(transitions, clips, merge_window)
    transitions = {key: value[kept] for key, value in transitions.items()}
    timings["merge"] = time.perf_counter() - started - sum(timings.values())
    # With speed_bound: prune, test the kept transitions not tested yet, drop the rough ones, prune again,
    # until every kept transition has been tested (the test needs alignments, so only the kept ones get them).
    _add_geometry(grid, transitions, np.zeros(0, dtype=np.int64))
    tested = np.zeros(kept.size, dtype=bool)
    smooth = np.ones(kept.size, dtype=bool)
    while True:
        live = np.flatnonzero(smooth)
        arrays = _graph_arrays(clips, {key: value[live] for key, value in transitions.items()})
        keep_node, keep_edge, report = _prune(clips, arrays) if prune else (
            np.ones(arrays["node_clips"].shape[0], dtype=bool), np.ones(arrays["sources"].shape[0], dtype=bool), None)
        used = live[arrays["transition"][keep_edge & (arrays["kind"] == 1)]]
        untested = used[~tested[used]]
        if not speed_bound or untested.size == 0:
            break
        began = time.perf_counter()
        _add_geometry(grid, transitions, untested)
        smooth[untested] = _smooth_transitions(grid, {key: value[untested] for key, value in transitions.items()})
        tested[untested] = True
        timings["smoothness"] = timings.get("smoothness", 0.0) + time.perf_counter() - began
    rough = int(np.count_nonzero(~smooth))
    transitions = {key: value[live] for key, value in transitions.items()}
    if report is not None:
        logger.info(
            "pruned to the largest of %d strongly connected components: removed %d nodes, %d edges (%d transitions, %.2f s of clips)",
            report.components, report.removed_nodes, report.removed_edges, report.removed_transitions, report.removed_clip_seconds,
        )
    if prune and not np.any(keep_edge & (arrays["kind"] == 1)):
        suggestion = suggested_threshold(grid, np.random.default_rng(seed))
        raise BadDataError(
            f"the {rows.size} transitions under θ = {threshold!r} form no cycle, so pruning would leave a graph "
            f"without transitions; try a threshold near {suggestion:.3g} (the 5th percentile of Θ) or add SC"
        )
    timings["prune"] = time.perf_counter() - started - sum(timings.values())
    renumber = np.cumsum(keep_node) - 1
    if not speed_bound:
        # Alignments and pins only for the transitions that survived pruning.
        _add_geometry(grid, transitions, arrays["transition"][keep_edge & (arrays["kind"] == 1)])
    timings["geometry"] = time.perf_counter() - started - sum(timings.values())
    edge_arrays = _edge_arrays(clips, arrays, transitions, keep_edge, renumber, grid.blend_window)
    node_clips, node_frames = arrays["node_clips"][keep_node], arrays["node_frames"][keep_node]
    parameters = {
        "threshold": float(threshold),
        "cycle_threshold": cycle_limit,
        "blend_window": float(grid.blend_window),
        "analysis_rate": grid.rate,
        "requested_analysis_rate": float(analysis_rate),
        "seed": int(seed),
        "max_edges": int(max_edges),
        "max_tries": int(max_tries),
        "velocity_weight": float(velocity_weight),
        "joint_weights": tuple(float(value) for value in resolve_weights(clips[0], joint_weights, metric)),
        "metric": metric,
        "sd": sd,
        "minimum_jump": float(minimum_jump),
        "epsilon": float(epsilon),
        "merge_window": float(merge_window),
        "cycle_window": float(cycle_window),
        "direction_bins_degrees": tuple(float(value) for value in direction_bins_degrees),
        "representatives": representatives,
        "slide_weight": float(slide_weight),
        "candidates": {item[0]: int(item[1].size) for item in found},
        "exact": bool(exact),
        "candidate_tiles": None if candidate_stats is None else {
            "tiles": candidate_stats.tiles, "kept": candidate_stats.candidate_pairs, "all": candidate_stats.total_pairs},
        "merged": int(rows.size - kept.size),
        "speed_bound": bool(speed_bound),
        "rough": rough,
    }
    timings["total"] = time.perf_counter() - started
    logger.debug("motion graph built in %.3f s: %s", timings["total"], timings)
    return MotionGraph(
        clips=clips,
        node_clips=node_clips,
        node_frames=node_frames,
        **edge_arrays,
        strategies=strategies,
        parameters=parameters,
        pruned=report,
    )
