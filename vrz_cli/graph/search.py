"""Search and synthesis on motion graphs: navigation, pose and style queries by A*.

Conventions as in :mod:`vrz_cli.graph.clip`: Y up, metres, seconds,
radians, quaternions x, y, z, w. The humanoid starts with the start node's
root frame (heading and horizontal position of its root, see
:func:`vrz_cli.graph.clip.root_frames`) placed at ``start_position``
(x, z) with ``start_heading`` (default: the origin and heading 0, so the
start node's root twist about Y is taken as the world's zero; which way the
body then walks depends on the clip's root axes).

Costs (VRZula): a path's cost is ``quality_weight · Ξ_Q + duration_weight ·
Ξ_D`` with Ξ_Q the sum of Θ over its transitions and Ξ_D its duration in
seconds. A navigation goal is met when the root's horizontal distance to it
is within ``tolerance`` metres (and, with a goal heading, the heading within
``heading_tolerance``); the residual error is ``Ξ_Δ = ξ·|v_d − v| + (1 − ξ)·|log(q_d q⁻¹)|``
with ``v`` positions in metres and the heading term the angle in radians (only
with a goal heading; without one Ξ_Δ is the distance).

The search is weighted A* over *macro edges*: chains of graph edges between
nodes where the motion can branch, so search depth counts decisions, not
clip pieces; a node's macro edges that end within a quarter metre, 7.5° and
0.1 s of a cheaper one are dropped. The heuristic is the remaining distance
over the graph's top root speed (a lower bound on the remaining duration),
multiplied by ``greed`` ≥ 1 for speed (bounded sub-optimality). States are
binned by root cell (``cell`` metres) and heading (15°); each bin admits
``nodes_per_cell`` distinct nodes. A pass stops after ``max_expansions``;
multi-pass unfolding then restarts from the state that came closest and
repeats until the goal is met, nothing improves or ``max_passes`` is spent.
An unreachable goal yields the best path found and its residual error.

The module is longer than most (about 890 lines) because the A*, its root-path
tables and the motion assembly share those tables; the evaluation over a
grid of goals is :mod:`vrz_cli.graph.evaluate`.
"""

from __future__ import annotations

import heapq
import logging
import math
import weakref
from dataclasses import dataclass

import numpy as np

from vrz_cli.errors import UsageError
from vrz_cli.core.quat import wrap_angle
from vrz_cli.graph.blend import blend_at, blend_transition
from vrz_cli.graph.clip import (
    JointFrames,
    apply_rigid_to_root,
    compose_rigid,
    heading_and_tilt,
    invert_rigid,
    root_frames,
    sample_clip,
    smoothstep,
)
from vrz_cli.graph.features import feature_distance, posture_features, resolve_weights
from vrz_cli.graph.graph import MotionGraph

logger = logging.getLogger(__name__)

__all__ = [
    "STEP_SEARCH_OPTIONS",
    "NavigationQuery",
    "PoseQuery",
    "StyleQuery",
    "Synthesis",
    "synthesize",
    "assemble_motion",
]

STEP_SEARCH_OPTIONS = {"nodes_per_cell": 4}
"""Search settings of the ``synth`` and ``graph-eval`` steps on stored graphs.

Four nodes per (cell, heading) bin instead of the default two: nodes of a
dense graph lie a few centimetres apart, and with two the start bin fills
before the search has left it.
"""

_HEADING_BIN = math.radians(15.0)
_SAMPLE_SPACING = 0.1


@dataclass(frozen=True)
class NavigationQuery:
    """Walk to (``x``, ``z``) metres, optionally arriving with ``heading`` radians (about +Y)."""

    x: float
    z: float
    heading: float | None = None
    tolerance: float = 0.3
    heading_tolerance: float = math.radians(20.0)


@dataclass(frozen=True)
class PoseQuery:
    """Reach a posture like frame ``frame`` of clip ``clip`` (indices into the graph's clips).

    Candidates are all frames on the graph's clip edges whose posture
    distance to the target is within ``threshold`` (default the graph's θ).
    """

    clip: int
    frame: int
    threshold: float | None = None


@dataclass(frozen=True)
class StyleQuery:
    """Reach edges labelled ``style`` and stay on them for ``duration`` seconds."""

    style: str
    duration: float = 2.0


@dataclass(frozen=True, eq=False)
class Synthesis:
    """A query's answer.

    ``path`` are edge indices; the last one is played for ``stop_time``
    seconds (``None``: to its end). ``local_translations`` (F, J, 3) metres
    and ``local_rotations`` (F, J, 4, x y z w) at ``frames_per_second`` are
    the motion (empty with ``motion=False``). ``end`` is the root's final
    (heading rad, x m, z m); ``residual_error`` Ξ_Δ (navigation), the posture
    distance (pose) or the missing style seconds (style); ``reached`` says
    whether the goal was met. ``quality`` is Ξ_Q, ``duration`` Ξ_D in seconds.
    """

    path: tuple[int, ...]
    stop_time: float | None
    local_translations: np.ndarray
    local_rotations: np.ndarray
    frames_per_second: float
    end: np.ndarray
    residual_error: float
    position_error: float
    heading_error: float
    reached: bool
    quality: float
    duration: float
    passes: int
    expansions: int


# ---------------------------------------------------------------------------
# Edge and macro-edge geometry


@dataclass(frozen=True, eq=False)
class _Macro:
    """A chain of edges from a branching node to the next, with its root path in the chain's start frame."""

    edges: tuple[int, ...]
    end_node: int
    end: tuple[float, float, float]
    duration: float
    quality: float
    times: np.ndarray
    path: np.ndarray
    sample_edge: np.ndarray
    sample_offset: np.ndarray
    centre: tuple[float, float]
    radius: float
    transition_starts: tuple[float, ...]
    transition_costs: tuple[float, ...]


class _SearchGraph:
    """Per-graph search tables: edge displacements and root paths (built vectorised), macro edges (lazily)."""

    def __init__(self, graph: MotionGraph):
        self.graph = graph
        self.out = graph.out_edges
        self.frames = [root_frames(clip) for clip in graph.clips]
        times, paths, offsets = self._edge_paths(graph)
        self.path_times, self.path_frames, self.path_offsets = times, paths, offsets
        self.displacement = paths[offsets[1:] - 1]
        steps = np.hypot(np.diff(paths[:, 1]), np.diff(paths[:, 2]))
        spans = np.diff(times)
        inside = np.ones(steps.size, dtype=bool)
        inside[offsets[1:-1] - 1] = False  # differences across two edges' samples are no speeds
        speeds = steps[inside] / np.maximum(spans[inside], 1e-9)
        self.top_speed = float(max(np.max(speeds, initial=0.0), 1e-3))
        self.macros: dict[int, list[_Macro]] = {}

    def edge_path(self, edge_index: int) -> tuple[np.ndarray, np.ndarray]:
        start, stop = self.path_offsets[edge_index], self.path_offsets[edge_index + 1]
        return self.path_times[start:stop], self.path_frames[start:stop]

    def _edge_paths(self, graph: MotionGraph) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Root (heading, x, z) along every edge, relative to its source node's root frame, as flat arrays with offsets.

        Clip edges are sampled about every 0.1 s on their own frames (and at
        their last frame); transitions at five points of the blend, where the
        path blends the source's and the aligned target's root frames with
        the blend weight (the foot pin's small shift is left out); a
        transition's last sample is the exact aligned target frame at t2.
        """
        edges = graph.edges
        count = len(edges)
        kinds = np.array([edge.kind == "transition" for edge in edges], dtype=bool)
        sources = np.array([edge.source for edge in edges], dtype=np.int64)
        targets = np.array([edge.target for edge in edges], dtype=np.int64)
        source_clip, source_frame = graph.node_clips[sources], graph.node_frames[sources]
        target_clip, target_frame = graph.node_clips[targets], graph.node_frames[targets]
        rates = np.array([clip.frames_per_second for clip in graph.clips])
        frame_offsets = np.concatenate(([0], np.cumsum([clip.frame_count for clip in graph.clips]))).astype(np.int64)
        all_frames = np.concatenate(self.frames)
        start_frames = all_frames[frame_offsets[source_clip] + source_frame]
        stride = np.maximum(1, np.rint(_SAMPLE_SPACING * rates[source_clip])).astype(np.int64)
        lengths = np.where(kinds, 5, (target_frame - source_frame + stride - 1) // np.maximum(stride, 1) + 1)
        offsets = np.concatenate(([0], np.cumsum(lengths))).astype(np.int64)
        owner = np.repeat(np.arange(count), lengths)
        position = np.arange(offsets[-1]) - offsets[owner]
        times = np.zeros(offsets[-1])
        paths = np.zeros((offsets[-1], 3))
        clip_samples = ~kinds[owner]
        if np.any(clip_samples):
            edge_of = owner[clip_samples]
            frames = np.minimum(source_frame[edge_of] + position[clip_samples] * stride[edge_of], target_frame[edge_of])
            times[clip_samples] = (frames - source_frame[edge_of]) / rates[source_clip[edge_of]]
            world = all_frames[frame_offsets[source_clip[edge_of]] + frames]
            paths[clip_samples] = compose_rigid(invert_rigid(start_frames[edge_of]), world)
        blend_samples = kinds[owner]
        if np.any(blend_samples):
            root = JointFrames.of(graph.clips, [graph.clips[0].root_joint])
            edge_of = owner[blend_samples]
            window = np.array([edges[index].blend_window for index in range(count)])[edge_of]
            offset = position[blend_samples] / 4.0 * window
            alignment = np.array([edges[index].alignment for index in range(count)]).reshape(-1, 3)[edge_of]
            source_path = _root_table_frames(root, source_clip[edge_of], source_frame[edge_of] / rates[source_clip[edge_of]] + offset)
            target_path = compose_rigid(alignment, _root_table_frames(
                root, target_clip[edge_of], target_frame[edge_of] / rates[target_clip[edge_of]] - window + offset))
            weight = smoothstep(offset / window)
            turn = np.angle(np.exp(1j * (target_path[:, 0] - source_path[:, 0])))
            blended = np.stack((
                source_path[:, 0] + weight * turn,
                (1.0 - weight) * source_path[:, 1] + weight * target_path[:, 1],
                (1.0 - weight) * source_path[:, 2] + weight * target_path[:, 2],
            ), axis=-1)
            last = position[blend_samples] == 4
            exact = compose_rigid(alignment, all_frames[frame_offsets[target_clip[edge_of]] + target_frame[edge_of]])
            blended[last] = exact[last]
            times[blend_samples] = offset
            paths[blend_samples] = compose_rigid(invert_rigid(start_frames[edge_of]), blended)
        return times, paths, offsets

    def macros_from(self, node: int) -> list[_Macro]:
        """The macro edges leaving ``node``, cheapest first, without near-duplicates.

        Two macros are near-duplicates when they end within a quarter metre,
        7.5° and 0.1 s of each other; the cheaper (fewer Θ, then shorter)
        stays. Libraries of similar clips offer many such parallel ways, and
        they only multiply the search.
        """
        cached = self.macros.get(node)
        if cached is None:
            candidates = sorted((self._macro(node, first) for first in self.out[node]),
                                key=lambda macro: (macro.quality, macro.duration, macro.edges))
            cached = []
            for macro in candidates:
                if not any(abs(macro.end[1] - kept.end[1]) < 0.25 and abs(macro.end[2] - kept.end[2]) < 0.25
                           and abs(wrap_angle(macro.end[0] - kept.end[0])) < _HEADING_BIN / 2 and abs(macro.duration - kept.duration) < 0.1
                           for kept in cached):
                    cached.append(macro)
            self.macros[node] = cached
        return cached

    def _macro(self, node: int, first_edge: int) -> _Macro:
        edges_list = self.graph.edges
        chain = [first_edge]
        visited = {node}
        current = edges_list[first_edge].target
        while len(self.out[current]) == 1 and current not in visited:
            visited.add(current)
            following = self.out[current][0]
            chain.append(following)
            current = edges_list[following].target
        transform = np.zeros(3)
        elapsed = 0.0
        times, paths, sample_edge, sample_offset = [], [], [], []
        transition_starts, transition_costs = [], []
        quality = 0.0
        for position, edge_index in enumerate(chain):
            edge_times, edge_path = self.edge_path(edge_index)
            keep = slice(0 if position == 0 else 1, None)
            times.append(elapsed + edge_times[keep])
            paths.append(compose_rigid(transform, edge_path[keep]))
            sample_edge.append(np.full(edge_times[keep].size, position))
            sample_offset.append(edge_times[keep])
            edge = edges_list[edge_index]
            if edge.kind == "transition":
                quality += edge.cost
                transition_starts.append(elapsed)
                transition_costs.append(edge.cost)
            transform = compose_rigid(transform, self.displacement[edge_index])
            elapsed += edge.duration
        path = np.concatenate(paths)
        centre = path[:, 1:].mean(axis=0)
        radius = float(np.max(np.hypot(path[:, 1] - centre[0], path[:, 2] - centre[1])))
        return _Macro(
            edges=tuple(chain), end_node=int(current), end=(float(transform[0]), float(transform[1]), float(transform[2])),
            duration=elapsed, quality=quality, times=np.concatenate(times), path=path,
            sample_edge=np.concatenate(sample_edge), sample_offset=np.concatenate(sample_offset),
            centre=(float(centre[0]), float(centre[1])), radius=radius,
            transition_starts=tuple(transition_starts), transition_costs=tuple(transition_costs),
        )


def _root_table_frames(table: JointFrames, clip_index: np.ndarray, times: np.ndarray) -> np.ndarray:
    """Root (heading, x, z) at times of clips, sampled as :func:`vrz_cli.graph.clip.sample_clip` does."""
    translations, rotations = table.sample(clip_index, times)
    heading, _ = heading_and_tilt(rotations[:, 0])
    return np.stack((heading, translations[:, 0, 0], translations[:, 0, 2]), axis=-1)


_SEARCH_TABLES: "weakref.WeakKeyDictionary[MotionGraph, _SearchGraph]" = weakref.WeakKeyDictionary()


def _tables(graph: MotionGraph) -> _SearchGraph:
    tables = _SEARCH_TABLES.get(graph)
    if tables is None:
        tables = _SearchGraph(graph)
        _SEARCH_TABLES[graph] = tables
    return tables


def _compose(first: tuple[float, float, float], second: tuple[float, float, float]) -> tuple[float, float, float]:
    cosine, sine = math.cos(first[0]), math.sin(first[0])
    return (first[0] + second[0], first[1] + cosine * second[1] + sine * second[2], first[2] - sine * second[1] + cosine * second[2])


# ---------------------------------------------------------------------------
# Navigation


@dataclass
class _Reach:
    """A point the search reached: the edges up to it, cut time on the last one, world frame there, costs."""

    edges: tuple[int, ...]
    stop_time: float | None
    frame: tuple[float, float, float]
    quality: float
    duration: float
    node: int | None


def _navigation_error(frame, query: NavigationQuery, xi: float) -> tuple[float, float, float]:
    distance = math.hypot(frame[1] - query.x, frame[2] - query.z)
    if query.heading is None:
        return distance, distance, 0.0
    heading_error = abs(wrap_angle(query.heading - frame[0]))
    return xi * distance + (1.0 - xi) * heading_error, distance, heading_error


def _met(frame, query: NavigationQuery) -> bool:
    if math.hypot(frame[1] - query.x, frame[2] - query.z) > query.tolerance:
        return False
    return query.heading is None or abs(wrap_angle(query.heading - frame[0])) <= query.heading_tolerance


def _cut_along(macro: _Macro, world, query: NavigationQuery, xi: float):
    """(sample, frame, Ξ_Δ) of the earliest sample of the macro, placed at ``world``, where the goal is met; or None."""
    cosine, sine = math.cos(world[0]), math.sin(world[0])
    path = macro.path
    x = world[1] + cosine * path[:, 1] + sine * path[:, 2]
    z = world[2] - sine * path[:, 1] + cosine * path[:, 2]
    heading = world[0] + path[:, 0]
    distance = np.hypot(x - query.x, z - query.z)
    if query.heading is None:
        error = distance
        met = distance <= query.tolerance
    else:
        heading_error = np.abs(np.angle(np.exp(1j * (query.heading - heading))))
        error = xi * distance + (1.0 - xi) * heading_error
        met = (distance <= query.tolerance) & (heading_error <= query.heading_tolerance)
    hits = np.flatnonzero(met)
    if hits.size == 0:
        return None
    sample = int(hits[0])
    return sample, (float(heading[sample]), float(x[sample]), float(z[sample])), float(error[sample])


def _reach_in_macro(macro: _Macro, sample: int, prefix_edges, prefix_quality, prefix_duration, frame) -> _Reach:
    position = int(macro.sample_edge[sample])
    offset = float(macro.sample_offset[sample])
    elapsed = float(macro.times[sample])
    quality = prefix_quality + sum(cost for start, cost in zip(macro.transition_starts, macro.transition_costs) if start < elapsed - 1e-12)
    edges = prefix_edges + macro.edges[:position + 1]
    return _Reach(edges=edges, stop_time=offset, frame=frame, quality=quality, duration=prefix_duration + elapsed, node=None)


def _navigate_pass(tables: _SearchGraph, start_node: int, start_frame, query: NavigationQuery, *, xi, quality_weight,
                   duration_weight, greed, cell, nodes_per_cell, max_expansions, prefix: _Reach):
    """One A* pass from (start_node, start_frame). Returns (goal reach or None, (Ξ_Δ, closest node reach), expansions)."""
    speed = tables.top_speed
    start_error = _navigation_error(start_frame, query, xi)[0]
    best_node = (start_error, _Reach(prefix.edges, prefix.stop_time, start_frame, prefix.quality, prefix.duration, start_node))
    if _met(start_frame, query):
        return best_node[1], best_node, 0
    goal_x, goal_z, tolerance = query.x, query.z, query.tolerance
    rate = duration_weight / speed

    def key_of(frame) -> tuple[int, int, int]:
        return (int(round(frame[1] / cell)), int(round(frame[2] / cell)), int(round(frame[0] / _HEADING_BIN)) % 24)

    # State i: (parent state, macro that led here, node, frame, quality, duration); the path is rebuilt from parents.
    states: list[tuple] = [(-1, None, start_node, start_frame, prefix.quality, prefix.duration)]

    def path_of(index: int) -> tuple[int, ...]:
        pieces = []
        while index > 0:
            parent, macro = states[index][0], states[index][1]
            pieces.append(macro.edges)
            index = parent
        return prefix.edges + tuple(edge for piece in reversed(pieces) for edge in piece)

    def cost_of(quality: float, duration: float) -> float:
        return quality_weight * quality + duration_weight * duration

    # Bins of root cell and heading admit a few distinct nodes each. Dense
    # graphs of similar clips offer many near-identical ways into one bin;
    # searching all of them is what makes a search blow up.
    closed: dict[tuple[int, int, int], list[int]] = {}
    distance = math.hypot(start_frame[1] - goal_x, start_frame[2] - goal_z)
    heap = [(cost_of(prefix.quality, prefix.duration) + greed * rate * max(distance - tolerance, 0.0), 0, 0, 0)]
    counter = 0
    hits: list[tuple] = []
    expansions = 0
    while heap and expansions < max_expansions:
        _, _, kind, index = heapq.heappop(heap)
        if kind == 1:
            parent, macro, sample, frame = hits[index]
            _, _, _, _, quality, duration = states[parent]
            reach = _reach_in_macro(macro, sample, path_of(parent), quality, duration, frame)
            return reach, _as_reach(best_node, states, path_of), expansions
        _, _, node, frame, quality, duration = states[index]
        visitors = closed.setdefault(key_of(frame), [])
        if node in visitors or len(visitors) >= nodes_per_cell:
            continue
        visitors.append(node)
        expansions += 1
        for macro in tables.macros_from(node):
            cosine, sine = math.cos(frame[0]), math.sin(frame[0])
            end = macro.end
            child_frame = (frame[0] + end[0], frame[1] + cosine * end[1] + sine * end[2], frame[2] - sine * end[1] + cosine * end[2])
            child_quality = quality + macro.quality
            child_duration = duration + macro.duration
            centre_x = frame[1] + cosine * macro.centre[0] + sine * macro.centre[1]
            centre_z = frame[2] - sine * macro.centre[0] + cosine * macro.centre[1]
            if math.hypot(centre_x - goal_x, centre_z - goal_z) <= macro.radius + tolerance:
                hit = _cut_along(macro, frame, query, xi)
                if hit is not None:
                    sample, hit_frame, _ = hit
                    elapsed = float(macro.times[sample])
                    hit_quality = quality + sum(cost for begin, cost in zip(macro.transition_starts, macro.transition_costs)
                                                if begin < elapsed - 1e-12)
                    hits.append((index, macro, sample, hit_frame))
                    counter += 1
                    heapq.heappush(heap, (cost_of(hit_quality, duration + elapsed), counter, 1, len(hits) - 1))
            child_key = key_of(child_frame)
            visitors = closed.get(child_key)
            if visitors is not None and (macro.end_node in visitors or len(visitors) >= nodes_per_cell):
                continue
            states.append((index, macro, macro.end_node, child_frame, child_quality, child_duration))
            error = _navigation_error(child_frame, query, xi)[0]
            if error < best_node[0]:
                best_node = (error, len(states) - 1)
            remaining = math.hypot(child_frame[1] - goal_x, child_frame[2] - goal_z) - tolerance
            counter += 1
            heapq.heappush(heap, (cost_of(child_quality, child_duration) + greed * rate * max(remaining, 0.0), counter, 0,
                                  len(states) - 1))
    best_node = _as_reach(best_node, states, path_of)
    # The goal may sit in the heap already, cheaper than anything left unexpanded.
    goals = [entry for entry in heap if entry[2] == 1]
    if goals:
        parent, macro, sample, frame = hits[min(goals)[3]]
        _, _, _, _, quality, duration = states[parent]
        return _reach_in_macro(macro, sample, path_of(parent), quality, duration, frame), best_node, expansions
    return None, best_node, expansions


def _as_reach(best, states, path_of):
    """Turn a (Ξ_Δ, state index) record into (Ξ_Δ, _Reach); records already holding a reach pass through."""
    error, state = best
    if isinstance(state, _Reach):
        return best
    _, _, node, frame, quality, duration = states[state]
    return error, _Reach(path_of(state), None, frame, quality, duration, node)


def _navigate(graph, tables, start_node, start_frame, query: NavigationQuery, *, xi, quality_weight, duration_weight, greed,
              cell, nodes_per_cell, max_expansions, max_passes):
    prefix = _Reach((), None, start_frame, 0.0, 0.0, start_node)
    node, frame = start_node, start_frame
    best = (_navigation_error(start_frame, query, xi)[0], prefix)
    total_expansions = passes = 0
    for passes in range(1, max_passes + 1):
        goal, closest_node, expansions = _navigate_pass(
            tables, node, frame, query, xi=xi, quality_weight=quality_weight, duration_weight=duration_weight,
            greed=greed, cell=cell, nodes_per_cell=nodes_per_cell, max_expansions=max_expansions, prefix=prefix)
        total_expansions += expansions
        if goal is not None:
            return goal, passes, total_expansions
        if closest_node[0] < best[0] - 1e-3:
            best = closest_node
        else:
            break
        # Unfold: commit the path to the closest state and search again from there.
        prefix = closest_node[1]
        node, frame = prefix.node, prefix.frame
    # Unreachable within the budget: end at the closest approach along the best path.
    return _closest_cut(tables, start_frame, best[1], query, xi), passes, total_expansions


def _closest_cut(tables: _SearchGraph, start_frame, reach: _Reach, query: NavigationQuery, xi: float) -> _Reach:
    """Refine a reach along its own path: stop at the edge sample where Ξ_Δ is least."""
    edges_list = tables.graph.edges
    best_error = _navigation_error(start_frame, query, xi)[0]
    best = _Reach((), None, start_frame, 0.0, 0.0, None)
    frame = start_frame
    quality = duration = 0.0
    for position, edge_index in enumerate(reach.edges):
        edge = edges_list[edge_index]
        times, path = tables.edge_path(edge_index)
        world = compose_rigid(np.array(frame), path)
        heading = world[:, 0]
        distance = np.hypot(world[:, 1] - query.x, world[:, 2] - query.z)
        if query.heading is None:
            error = distance
        else:
            error = xi * distance + (1.0 - xi) * np.abs(np.angle(np.exp(1j * (query.heading - heading))))
        sample = int(np.argmin(error))
        if error[sample] < best_error - 1e-12:
            best_error = float(error[sample])
            played = float(times[sample])
            best = _Reach(reach.edges[:position + 1], played, tuple(float(value) for value in world[sample]),
                          quality + (edge.cost if edge.kind == "transition" and played > 0.0 else 0.0), duration + played, None)
        quality += edge.cost if edge.kind == "transition" else 0.0
        duration += edge.duration
        frame = _compose(frame, tuple(tables.displacement[edge_index]))
    if not best.edges:
        return _Reach((), None, start_frame, 0.0, 0.0, reach.node if not reach.edges else None)
    return best


# ---------------------------------------------------------------------------
# Pose and style queries


def _dijkstra(graph: MotionGraph, start_node: int, quality_weight: float, duration_weight: float):
    """Cheapest cost and predecessor edge of every node from ``start_node``."""
    cost = np.full(graph.node_count, np.inf)
    previous = np.full(graph.node_count, -1, dtype=np.int64)
    cost[start_node] = 0.0
    heap = [(0.0, start_node)]
    out = graph.out_edges
    edges = graph.edges
    while heap:
        current_cost, node = heapq.heappop(heap)
        if current_cost > cost[node]:
            continue
        for edge_index in out[node]:
            edge = edges[edge_index]
            step = duration_weight * edge.duration + (quality_weight * edge.cost if edge.kind == "transition" else 0.0)
            if current_cost + step < cost[edge.target] - 1e-12:
                cost[edge.target] = current_cost + step
                previous[edge.target] = edge_index
                heapq.heappush(heap, (current_cost + step, edge.target))
    return cost, previous


def _path_to(graph: MotionGraph, previous: np.ndarray, start_node: int, node: int) -> tuple[int, ...]:
    path = []
    while node != start_node:
        edge_index = int(previous[node])
        if edge_index < 0:
            break
        path.append(edge_index)
        node = graph.edges[edge_index].source
    return tuple(reversed(path))


def _pose_search(graph: MotionGraph, start_node: int, query: PoseQuery, *, quality_weight, duration_weight):
    if not 0 <= query.clip < len(graph.clips) or not 0 <= query.frame < graph.clips[query.clip].frame_count:
        raise UsageError(f"pose query names clip {query.clip!r} frame {query.frame!r}, not in the graph's clips")
    threshold = float(graph.parameters["threshold"] if query.threshold is None else query.threshold)
    parameters = graph.parameters
    weights = resolve_weights(graph.clips[0], np.array(parameters["joint_weights"]))
    rate = float(parameters["analysis_rate"])
    target_clip = graph.clips[query.clip]
    target = posture_features(target_clip, np.array([query.frame / target_clip.frames_per_second]), joint_weights=weights,
                              velocity_weight=float(parameters["velocity_weight"]), velocity_step=1.0 / rate)
    cost, previous = _dijkstra(graph, start_node, quality_weight, duration_weight)
    # The posture distance of every frame of every clip to the target, once per clip.
    distances = {}
    for clip_index in np.unique(graph.node_clips).tolist():
        clip = graph.clips[clip_index]
        features = posture_features(clip, np.arange(clip.frame_count) / clip.frames_per_second, joint_weights=weights,
                                    velocity_weight=float(parameters["velocity_weight"]), velocity_step=1.0 / rate)
        distances[clip_index] = feature_distance(features, np.arange(clip.frame_count), target,
                                                  np.zeros(clip.frame_count, dtype=np.int64))
    best = None
    fallback = None
    for edge_index, edge in enumerate(graph.edges):
        if edge.kind != "clip" or not np.isfinite(cost[edge.source]):
            continue
        clip_index = int(graph.node_clips[edge.source])
        clip = graph.clips[clip_index]
        first, last = int(graph.node_frames[edge.source]), int(graph.node_frames[edge.target])
        frames = np.arange(first, last)
        distance = distances[clip_index][first:last]
        total = cost[edge.source] + duration_weight * (frames - first) / clip.frames_per_second
        inside = np.flatnonzero(distance <= threshold)
        if inside.size:
            pick = int(inside[np.argmin(total[inside])])
            candidate = (float(total[pick]), float(distance[pick]), edge_index, (frames[pick] - first) / clip.frames_per_second)
            if best is None or candidate < best:
                best = candidate
        pick = int(np.argmin(distance))
        candidate = (float(distance[pick]), float(total[pick]), edge_index, (frames[pick] - first) / clip.frames_per_second)
        if fallback is None or candidate < fallback:
            fallback = candidate
    if best is not None:
        total, distance, edge_index, stop_time = best
        reached = True
    elif fallback is not None:
        distance, total, edge_index, stop_time = fallback
        reached = False
    else:
        return (), None, math.inf, False
    path = _path_to(graph, previous, start_node, graph.edges[edge_index].source) + (edge_index,)
    return path, float(stop_time), float(distance), reached


def _style_search(graph: MotionGraph, start_node: int, query: StyleQuery, *, quality_weight, duration_weight, max_expansions):
    """A* over (node, seconds already in style): the goal is ``duration`` contiguous seconds on style edges."""
    goal = float(query.duration)
    if not (goal >= 0.0 and math.isfinite(goal)):
        raise UsageError(f"style duration must be a non-negative number of seconds, got {query.duration!r}")
    edges = graph.edges
    out = graph.out_edges
    counter = 0
    heap = [(duration_weight * goal, counter, 0.0, start_node, 0.0, ())]
    closed: set[tuple[int, int]] = set()
    best = (goal, ())
    expansions = 0
    while heap and expansions < max_expansions:
        _, _, cost, node, inside, path = heapq.heappop(heap)
        if inside >= goal - 1e-9:
            return path, 0.0, True
        key = (node, int(round(min(inside, goal) / 0.1)))
        if key in closed:
            continue
        closed.add(key)
        expansions += 1
        if goal - inside < best[0]:
            best = (goal - inside, path)
        for edge_index in out[node]:
            edge = edges[edge_index]
            step = duration_weight * edge.duration + (quality_weight * edge.cost if edge.kind == "transition" else 0.0)
            in_style = edge.label == query.style
            child_inside = inside + edge.duration if in_style else 0.0
            counter += 1
            remaining = max(goal - child_inside, 0.0)
            heapq.heappush(heap, (cost + step + duration_weight * remaining, counter, cost + step, edge.target,
                                  child_inside, path + (edge_index,)))
    return best[1], best[0], False


# ---------------------------------------------------------------------------
# Motion assembly


def _edge_frames(graph: MotionGraph, edge_index: int, play_time: float, rate: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Frames of an edge played for ``play_time`` s at ``rate``, in its source clip's space, and that clip's frame at t = 0."""
    edge = graph.edges[edge_index]
    clip_index = int(graph.node_clips[edge.source])
    clip = graph.clips[clip_index]
    source_frame = int(graph.node_frames[edge.source])
    count = int(round(play_time * rate))
    if edge.kind == "clip" and abs(rate - clip.frames_per_second) < 1e-9:
        # Same rate: the clip's own frames, no interpolation.
        frames = np.minimum(source_frame + np.arange(count), clip.frame_count - 1)
        translations, rotations = clip.local_translations[frames], clip.local_rotations[frames]
    elif edge.kind == "clip":
        times = source_frame / clip.frames_per_second + np.arange(count) / rate
        translations, rotations = sample_clip(clip, times)
    else:
        blend = blend_transition(
            clip, source_frame, graph.clips[int(graph.node_clips[edge.target])], int(graph.node_frames[edge.target]),
            blend_window=edge.blend_window, alignment=edge.alignment, pin_joint=edge.pin_joint,
            pin_duration=edge.pin_duration, frames_per_second=rate,
        )
        translations, rotations = blend.local_translations[:count], blend.local_rotations[:count]
    return translations, rotations, root_frames(clip, np.array([source_frame]))[0]


def assemble_motion(
    graph: MotionGraph,
    path,
    stop_time: float | None = None,
    *,
    start_node: int | None = None,
    start_position: tuple[float, float] = (0.0, 0.0),
    start_heading: float = 0.0,
    frames_per_second: float | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Concatenate the motion of a path of edges, placed in the world.

    The first edge's source node (or ``start_node`` for an empty path) has
    its root frame put at ``start_position`` (x, z metres) with
    ``start_heading``; every later edge continues where the previous ended.
    The last edge plays for ``stop_time`` seconds (``None``: all of it) and
    the pose reached there closes the motion. Returns ``(local_translations
    (F, J, 3), local_rotations (F, J, 4), end (heading, x, z))``.
    """
    rate = graph.frames_per_second if frames_per_second is None else float(frames_per_second)
    path = [int(index) for index in path]
    for index in path:
        if not 0 <= index < graph.edge_count:
            raise UsageError(f"path names edge {index!r}, not in the graph (0…{graph.edge_count - 1})")
    for earlier, later in zip(path, path[1:]):
        if graph.edges[earlier].target != graph.edges[later].source:
            raise UsageError(f"edges {earlier!r} and {later!r} do not connect")
    tables = _tables(graph)
    world = np.array([start_heading, start_position[0], start_position[1]], dtype=np.float64)
    pieces_t, pieces_r = [], []
    if path:
        node = graph.edges[path[0]].source
    elif start_node is not None:
        node = int(start_node)
    else:
        raise UsageError("an empty path needs a start_node")
    final_frame = None
    for position, edge_index in enumerate(path):
        edge = graph.edges[edge_index]
        is_last = position == len(path) - 1
        play = edge.duration if (not is_last or stop_time is None) else float(np.clip(stop_time, 0.0, edge.duration))
        translations, rotations, source_root = _edge_frames(graph, edge_index, play, rate)
        placement = compose_rigid(world, invert_rigid(source_root))
        if translations.shape[0]:
            root = graph.clips[0].root_joint
            translations = np.array(translations)
            rotations = np.array(rotations)
            translations[:, root], rotations[:, root] = apply_rigid_to_root(placement, translations[:, root], rotations[:, root])
            pieces_t.append(translations)
            pieces_r.append(rotations)
        if is_last:
            final_frame = (edge_index, play, placement)
        world = compose_rigid(world, tables.displacement[edge_index])
        node = edge.target
    # The closing pose: the target node's frame, or the cut point inside the last edge.
    if final_frame is None:
        clip_index = int(graph.node_clips[node])
        clip = graph.clips[clip_index]
        closing_t, closing_r = sample_clip(clip, np.array([graph.node_frames[node] / clip.frames_per_second]))
        placement = compose_rigid(world, invert_rigid(tables.frames[clip_index][int(graph.node_frames[node])]))
    else:
        edge_index, play, placement = final_frame
        edge = graph.edges[edge_index]
        clip = graph.clips[int(graph.node_clips[edge.source])]
        source_frame = int(graph.node_frames[edge.source])
        if edge.kind == "clip":
            closing_t, closing_r = sample_clip(clip, np.array([source_frame / clip.frames_per_second + play]))
        else:
            closing_t, closing_r, _ = blend_at(
                clip, source_frame, graph.clips[int(graph.node_clips[edge.target])], int(graph.node_frames[edge.target]),
                np.array([play]), edge.blend_window, np.asarray(edge.alignment), edge.pin_joint, edge.pin_duration)
    root = graph.clips[0].root_joint
    closing_t, closing_r = np.array(closing_t), np.array(closing_r)
    closing_t[:, root], closing_r[:, root] = apply_rigid_to_root(placement, closing_t[:, root], closing_r[:, root])
    pieces_t.append(closing_t)
    pieces_r.append(closing_r)
    translations = np.concatenate(pieces_t)
    rotations = np.concatenate(pieces_r)
    heading, _ = heading_and_tilt(rotations[-1, root])
    end = np.array([float(heading), translations[-1, root, 0], translations[-1, root, 2]])
    return translations, rotations, end


# ---------------------------------------------------------------------------
# The entry point


def synthesize(
    graph: MotionGraph,
    query: NavigationQuery | PoseQuery | StyleQuery,
    *,
    start_node: int = 0,
    xi: float = 0.8,
    quality_weight: float = 1.0,
    duration_weight: float = 1.0,
    greed: float = 2.0,
    cell: float = 0.5,
    nodes_per_cell: int = 2,
    max_expansions: int = 3000,
    max_passes: int = 8,
    start_position: tuple[float, float] = (0.0, 0.0),
    start_heading: float = 0.0,
    frames_per_second: float | None = None,
    motion: bool = True,
) -> Synthesis:
    """Answer a query by A* on the graph and synthesise the motion (see the module docstring).

    ``xi`` weighs position against heading in Ξ_Δ; ``quality_weight`` (per
    unit Θ) and ``duration_weight`` (per second) weigh the path cost;
    ``greed`` ≥ 1 inflates the heuristic; ``cell`` metres is the state grid;
    ``max_expansions`` bounds one pass, ``max_passes`` the unfolding. With
    ``motion=False`` only the path and the errors are computed (the end frame
    then comes from the edges' root paths instead of the blended motion).
    """
    if not 0 <= int(start_node) < graph.node_count:
        raise UsageError(f"start_node {start_node!r} is not a node of the graph (0…{graph.node_count - 1})")
    if not 0.0 <= xi <= 1.0:
        raise UsageError(f"xi must lie in [0, 1], got {xi!r}")
    if greed < 1.0 or cell <= 0.0 or nodes_per_cell < 1 or max_expansions < 1 or max_passes < 1:
        raise UsageError(
            f"need greed >= 1, cell > 0, nodes_per_cell >= 1, max_expansions >= 1, max_passes >= 1; "
            f"got {greed!r}, {cell!r}, {nodes_per_cell!r}, {max_expansions!r}, {max_passes!r}")
    start_node = int(start_node)
    tables = _tables(graph)
    rate = graph.frames_per_second if frames_per_second is None else float(frames_per_second)
    start_world = (float(start_heading), float(start_position[0]), float(start_position[1]))
    passes = expansions = 0
    if isinstance(query, NavigationQuery):
        reach, passes, expansions = _navigate(
            graph, tables, start_node, start_world, query, xi=xi, quality_weight=quality_weight,
            duration_weight=duration_weight, greed=greed, cell=cell, nodes_per_cell=nodes_per_cell,
            max_expansions=max_expansions, max_passes=max_passes)
        path, stop_time = reach.edges, reach.stop_time
        predicted = reach.frame
    elif isinstance(query, PoseQuery):
        path, stop_time, residual, reached = _pose_search(graph, start_node, query, quality_weight=quality_weight,
                                                          duration_weight=duration_weight)
        predicted = None
    elif isinstance(query, StyleQuery):
        path, residual, reached = _style_search(graph, start_node, query, quality_weight=quality_weight,
                                                duration_weight=duration_weight, max_expansions=max_expansions * 10)
        stop_time = None
        predicted = None
    else:
        raise UsageError(f"unknown query {query!r}; use NavigationQuery, PoseQuery or StyleQuery")
    if motion:
        translations, rotations, end = assemble_motion(graph, path, stop_time, start_node=start_node,
                                                       start_position=start_position, start_heading=start_heading,
                                                       frames_per_second=rate)
    else:
        translations = np.zeros((0, graph.clips[0].joint_count, 3))
        rotations = np.zeros((0, graph.clips[0].joint_count, 4))
        end = np.array(predicted if predicted is not None else _path_end(tables, path, stop_time, start_world))
    quality, duration = _path_costs(graph, path, stop_time)
    if isinstance(query, NavigationQuery):
        residual, position_error, heading_error = _navigation_error(tuple(end), query, xi)
        reached = _met(tuple(end), query)
    else:
        position_error, heading_error = float("nan"), float("nan")
    if not reached:
        logger.info("%s not met after %d passes; the best path found leaves a residual error of %.3g",
                    type(query).__name__, passes, residual)
    return Synthesis(
        path=tuple(int(index) for index in path), stop_time=stop_time, local_translations=translations,
        local_rotations=rotations, frames_per_second=rate, end=np.asarray(end, dtype=np.float64),
        residual_error=float(residual), position_error=float(position_error), heading_error=float(heading_error),
        reached=bool(reached), quality=quality, duration=duration, passes=passes, expansions=expansions,
    )


def _path_costs(graph: MotionGraph, path, stop_time) -> tuple[float, float]:
    quality = duration = 0.0
    for position, edge_index in enumerate(path):
        edge = graph.edges[edge_index]
        last = position == len(path) - 1
        played = edge.duration if (not last or stop_time is None) else min(stop_time, edge.duration)
        if edge.kind == "transition" and played > 0.0:
            quality += edge.cost
        duration += played
    return quality, duration


def _path_end(tables: _SearchGraph, path, stop_time, start_world) -> tuple[float, float, float]:
    frame = start_world
    for position, edge_index in enumerate(path):
        if position == len(path) - 1 and stop_time is not None:
            times, edge_path = tables.edge_path(edge_index)
            sample = int(np.argmin(np.abs(times - stop_time)))
            return _compose(frame, tuple(edge_path[sample]))
        frame = _compose(frame, tuple(tables.displacement[edge_index]))
    return frame
