"""Search tables of a motion graph: every edge's root path, and macro edges (chains between branching nodes).

Conventions as in :mod:`vrz_cli.graph.clip`: Y up, metres, seconds, radians.
A root frame is (heading rad about +Y, x m, z m); the body faces
(sin heading, cos heading) on the floor. Edge paths are relative to the
edge's source node's root frame; a macro's path to its first node's frame.
The tables are built once per graph (vectorised) and kept while the graph
lives; macro edges are made lazily, node by node, as a search meets them.
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass

import numpy as np

from vrz_cli.core.quat import wrap_angle
from vrz_cli.graph.clip import compose_rigid, invert_rigid, root_frames, smoothstep
from vrz_cli.graph.graph import MotionGraph

__all__ = ["HEADING_BIN", "SAMPLE_SPACING", "Macro", "SearchTables", "search_tables", "compose_frame"]

HEADING_BIN = math.radians(15.0)
"""Heading bins of the search's state grid, and the heading half of a macro near-duplicate test, radians."""
SAMPLE_SPACING = 0.1
"""Seconds between root-path samples of clip edges."""


@dataclass(frozen=True, eq=False, slots=True)
class Macro:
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


class SearchTables:
    """Per-graph search tables: edge displacements and root paths (built vectorised), macro edges (lazily)."""

    def __init__(self, graph: MotionGraph):
        self.graph = graph
        self.out = graph.out_edges
        # Per-edge lists for the search's Python loops (the graph's Edge objects take seconds to build on dense graphs).
        self.edge_targets = graph.edge_targets.tolist()
        self.edge_transition = (np.asarray(graph.edge_kinds) == "transition").tolist()
        self.edge_costs = graph.edge_costs.tolist()
        self.edge_durations = graph.edge_durations.tolist()
        self.frames = [root_frames(clip) for clip in graph.clips]
        times, paths, offsets = self._edge_paths(graph)
        self.path_times, self.path_frames, self.path_offsets = times, paths, offsets
        self.displacement = paths[offsets[1:] - 1]
        # Each edge's root path in a circle (centre (x, z) and radius, metres): a one-edge macro's, which the search
        # tests for every child it considers; for all edges at once (every edge has at least one sample), a few
        # hundredths of a second on 2·10⁵ edges against about 20 µs of numpy calls per macro a query builds.
        counts = np.diff(offsets)
        centres = np.add.reduceat(paths[:, 1:], offsets[:-1], axis=0) / counts[:, None]
        spread = np.hypot(paths[:, 1] - np.repeat(centres[:, 0], counts), paths[:, 2] - np.repeat(centres[:, 1], counts))
        self.edge_centres, self.edge_radii = centres.tolist(), np.maximum.reduceat(spread, offsets[:-1]).tolist()
        steps = np.hypot(np.diff(paths[:, 1]), np.diff(paths[:, 2]))
        spans = np.diff(times)
        inside = np.ones(steps.size, dtype=bool)
        inside[offsets[1:-1] - 1] = False  # differences across two edges' samples are no speeds
        speeds = steps[inside] / np.maximum(spans[inside], 1e-9)
        self.top_speed = float(max(np.max(speeds, initial=0.0), 1e-3))
        rates = [clip.frames_per_second for clip in graph.clips]
        self.cruise_speed = _cruise_speed(graph, self.frames, rates)
        self.turn_radius = _turn_radius(self.frames, rates)
        self.macros: dict[int, list[Macro]] = {}
        self.macro_reach: dict[int, float] = {}
        """Per node whose macros are built: how far from it (m, in its root frame) their root paths reach at most,
        each path's circle centre distance plus radius."""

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
        # From the graph's arrays: building its Edge objects takes seconds on graphs of 10⁵ edges.
        count = graph.edge_count
        kinds = np.asarray(graph.edge_kinds) == "transition"
        sources = np.asarray(graph.edge_sources, dtype=np.int64)
        targets = np.asarray(graph.edge_targets, dtype=np.int64)
        source_clip, source_frame = graph.node_clips[sources], graph.node_frames[sources]
        target_clip, target_frame = graph.node_clips[targets], graph.node_frames[targets]
        rates = np.array([clip.frames_per_second for clip in graph.clips])
        frame_offsets = np.concatenate(([0], np.cumsum([clip.frame_count for clip in graph.clips]))).astype(np.int64)
        all_frames = np.concatenate(self.frames)
        start_frames = all_frames[frame_offsets[source_clip] + source_frame]
        stride = np.maximum(1, np.rint(SAMPLE_SPACING * rates[source_clip])).astype(np.int64)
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
            edge_of = owner[blend_samples]
            window = np.asarray(graph.edge_blend_windows, dtype=np.float64)[edge_of]
            offset = position[blend_samples] / 4.0 * window
            alignment = np.asarray(graph.edge_alignments, dtype=np.float64).reshape(-1, 3)[edge_of]
            counts = np.array([clip.frame_count for clip in graph.clips], dtype=np.int64)
            source_path = _interpolated_frames(all_frames, frame_offsets, counts, rates, source_clip[edge_of],
                                               source_frame[edge_of] / rates[source_clip[edge_of]] + offset)
            target_path = compose_rigid(alignment, _interpolated_frames(
                all_frames, frame_offsets, counts, rates, target_clip[edge_of],
                target_frame[edge_of] / rates[target_clip[edge_of]] - window + offset))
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

    def macros_from(self, node: int) -> list[Macro]:
        """The macro edges leaving ``node``, cheapest first, without near-duplicates.

        Two macros are near-duplicates when they end within a quarter metre,
        7.5° and 0.1 s of each other; the cheaper (fewer Θ, then shorter)
        stays. Libraries of similar clips offer many such parallel ways, and
        they only multiply the search.
        """
        cached = self.macros.get(node)
        if cached is None:
            # Chains first (their ends, durations and Θ from the edges' displacements, no paths), the near-duplicates
            # dropped, and only the kept ones built: a node of a dense graph has dozens of out-edges, most of them
            # near-duplicates.
            chains = sorted((self._chain(node, first) for first in self.out[node]), key=lambda chain: chain[:3])
            kept: list[tuple] = []
            half_bin = HEADING_BIN / 2
            for chain in chains:
                _, duration, _, end, _ = chain
                if not any(abs(end[1] - other[3][1]) < 0.25 and abs(end[2] - other[3][2]) < 0.25
                           and abs(duration - other[1]) < 0.1 and abs(wrap_angle(end[0] - other[3][0])) < half_bin
                           for other in kept):
                    kept.append(chain)
            cached = [self._macro(chain) for chain in kept]
            self.macros[node] = cached
            self.macro_reach[node] = max((math.hypot(*macro.centre) + macro.radius for macro in cached), default=0.0)
        return cached

    def _chain(self, node: int, first_edge: int) -> tuple:
        """(Θ, duration, edges, end frame, end node) of the chain of edges from ``node`` through ``first_edge``."""
        targets = self.edge_targets
        chain = [first_edge]
        visited = {node}
        current = targets[first_edge]
        while len(self.out[current]) == 1 and current not in visited:
            visited.add(current)
            following = self.out[current][0]
            chain.append(following)
            current = targets[following]
        quality = duration = 0.0
        end = (0.0, 0.0, 0.0)
        for edge_index in chain:
            if self.edge_transition[edge_index]:
                quality += self.edge_costs[edge_index]
            duration += self.edge_durations[edge_index]
            end = compose_frame(end, tuple(self.displacement[edge_index].tolist()))
        return quality, duration, tuple(chain), end, int(current)

    def _macro(self, chain_entry: tuple) -> Macro:
        quality, _, chain, end, end_node = chain_entry
        if len(chain) == 1:
            # One edge (the common case on dense graphs): its own samples.
            times, path = self.edge_path(chain[0])
            transition = self.edge_transition[chain[0]]
            cost = self.edge_costs[chain[0]]
            centre, radius = tuple(self.edge_centres[chain[0]]), self.edge_radii[chain[0]]
            return Macro(
                edges=chain, end_node=end_node, end=end, duration=self.edge_durations[chain[0]], quality=quality, times=times,
                path=path, sample_edge=np.zeros(times.size, dtype=np.int64), sample_offset=times,
                centre=centre, radius=radius,
                transition_starts=(0.0,) if transition else (), transition_costs=(cost,) if transition else (),
            )
        # The chain's samples in one gather and one transform: each edge's own samples (a later edge's first sample
        # repeats the previous edge's last, so it is left out), moved by the chain's frame at the edge's start (the
        # displacements composed as _chain composes them for ``end``).
        transform, elapsed = (0.0, 0.0, 0.0), 0.0
        indices, transforms, elapsed_at, lengths = [], [], [], []
        transition_starts, transition_costs = [], []
        for position, edge_index in enumerate(chain):
            start, stop = int(self.path_offsets[edge_index]) + (0 if position == 0 else 1), int(self.path_offsets[edge_index + 1])
            indices.append(np.arange(start, stop))
            transforms.append(transform)
            elapsed_at.append(elapsed)
            lengths.append(stop - start)
            if self.edge_transition[edge_index]:
                transition_starts.append(elapsed)
                transition_costs.append(self.edge_costs[edge_index])
            transform = compose_frame(transform, tuple(self.displacement[edge_index].tolist()))
            elapsed += self.edge_durations[edge_index]
        samples = np.concatenate(indices)
        counts = np.array(lengths)
        sample_offset = self.path_times[samples]
        path = compose_rigid(np.repeat(np.array(transforms), counts, axis=0), self.path_frames[samples])
        centre = path[:, 1:].mean(axis=0)
        radius = float(np.max(np.hypot(path[:, 1] - centre[0], path[:, 2] - centre[1])))
        return Macro(
            edges=chain, end_node=end_node, end=end, duration=elapsed, quality=quality,
            times=sample_offset + np.repeat(elapsed_at, counts), path=path,
            sample_edge=np.repeat(np.arange(len(chain)), counts), sample_offset=sample_offset,
            centre=(float(centre[0]), float(centre[1])), radius=radius,
            transition_starts=tuple(transition_starts), transition_costs=tuple(transition_costs),
        )


def _cruise_speed(graph: MotionGraph, frames: list[np.ndarray], rates: list[float]) -> float:
    """The graph's usual travel speed, m/s: the median root speed over one-second windows of its clip edges that move.

    Windows lie within the frames the graph's clip edges cover (pruned parts
    of a clip do not count); windows slower than 0.2 m/s (standing) are left
    out. 1 m/s when nothing moves. The navigation heuristic turns metres
    into seconds with it: the single fastest sample (a blend's jump, mocap
    noise) would make every estimate three times too low and the search
    flood the floor around the start.
    """
    clip_edges = np.asarray(graph.edge_kinds) == "clip"
    ends = np.stack((np.asarray(graph.edge_sources)[clip_edges], np.asarray(graph.edge_targets)[clip_edges]), axis=-1).astype(np.int64)
    owner = graph.node_clips[ends[:, 0]]
    speeds = []
    for clip_index, (frame, rate) in enumerate(zip(frames, rates)):
        mine = ends[owner == clip_index]
        covered = np.zeros(frame.shape[0] + 1, dtype=np.int64)
        np.add.at(covered, graph.node_frames[mine[:, 0]], 1)
        np.add.at(covered, graph.node_frames[mine[:, 1]] + 1, -1)
        inside = np.cumsum(covered)[:-1] > 0
        window = max(1, int(round(rate)))
        if frame.shape[0] <= window:
            continue
        both = inside[window:] & inside[:-window] & (np.cumsum(~inside)[window:] == np.cumsum(~inside)[:-window])
        speed = np.hypot(frame[window:, 1] - frame[:-window, 1], frame[window:, 2] - frame[:-window, 2]) * rate / window
        speeds.append(speed[both & (speed > 0.2)])
    speeds = np.concatenate(speeds) if speeds else np.zeros(0)
    return float(np.median(speeds)) if speeds.size else 1.0


def _turn_radius(frames: list[np.ndarray], rates: list[float]) -> float:
    """A tight turning radius of the clips' root paths, metres: the 10th percentile over one-second windows that turn.

    A window's radius is its path length over its turn (only windows turning
    more than 20°); clamped to 0.2–5 m, 1 m when nothing turns. It shapes the
    Dubins heuristic of heading goals.
    """
    radii = []
    for frame, rate in zip(frames, rates):
        if frame.shape[0] < 3:
            continue
        steps = np.hypot(np.diff(frame[:, 1]), np.diff(frame[:, 2]))
        travelled = np.concatenate(([0.0], np.cumsum(steps)))
        heading = np.unwrap(frame[:, 0])
        window = min(max(1, int(round(rate))), frame.shape[0] - 1)
        length = travelled[window:] - travelled[:-window]
        turn = np.abs(heading[window:] - heading[:-window])
        turning = turn > math.radians(20.0)
        radii.append(length[turning] / turn[turning])
    radii = np.concatenate(radii) if radii else np.zeros(0)
    if radii.size == 0:
        return 1.0
    return float(np.clip(np.percentile(radii, 10.0), 0.2, 5.0))


def _interpolated_frames(all_frames: np.ndarray, offsets: np.ndarray, counts: np.ndarray, rates: np.ndarray,
                         clip_index: np.ndarray, times: np.ndarray) -> np.ndarray:
    """Root (heading, x, z) at ``times`` s of clips, linear between the neighbouring frames' root frames.

    ``all_frames`` are every clip's :func:`~vrz_cli.graph.clip.root_frames`
    concatenated (``offsets`` where each clip starts, ``counts`` its frames);
    times outside a clip hold its end frames, as :func:`vrz_cli.graph.clip.sample_clip`.
    Headings interpolate along the shorter way. Between two frames a slerp's
    heading and this differ by far less than the paths' other approximations
    (the foot pin's shift), and it costs no quaternion work: on a graph of
    250,000 transitions the slerp sampling took 4.5 of the tables' 7.6 s.
    """
    position = np.clip(times * rates[clip_index], 0.0, (counts[clip_index] - 1).astype(np.float64))
    lower = np.minimum(np.floor(position).astype(np.int64), np.maximum(counts[clip_index] - 2, 0))
    fraction = position - lower
    first = all_frames[offsets[clip_index] + lower]
    second = all_frames[offsets[clip_index] + np.minimum(lower + 1, counts[clip_index] - 1)]
    turn = np.angle(np.exp(1j * (second[:, 0] - first[:, 0])))
    heading = np.angle(np.exp(1j * (first[:, 0] + fraction * turn)))
    return np.stack((heading, first[:, 1] + fraction * (second[:, 1] - first[:, 1]),
                     first[:, 2] + fraction * (second[:, 2] - first[:, 2])), axis=-1)


_TABLES: "weakref.WeakKeyDictionary[MotionGraph, SearchTables]" = weakref.WeakKeyDictionary()


def search_tables(graph: MotionGraph) -> SearchTables:
    tables = _TABLES.get(graph)
    if tables is None:
        tables = SearchTables(graph)
        _TABLES[graph] = tables
    return tables


def compose_frame(first: tuple[float, float, float], second: tuple[float, float, float]) -> tuple[float, float, float]:
    cosine, sine = math.cos(first[0]), math.sin(first[0])
    return (first[0] + second[0], first[1] + cosine * second[1] + sine * second[2], first[2] - sine * second[1] + cosine * second[2])

