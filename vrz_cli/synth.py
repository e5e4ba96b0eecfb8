"""The ``synth`` step: answer a navigation, pose or style query on a stored motion graph.

Reads the ``MotionGraph`` prim of a graph asset back (no rebuild: nodes,
edges, alignments and foot pins are all stored, :mod:`vrz_cli.usd.graph_prim`),
answers the query by A* (:func:`vrz_cli.graph.synthesize`) and writes a copy
of the asset with the synthesised SkelAnimation added to its motion layer
and bound to the skeleton.

Conventions: Y up, metres, seconds; quaternions x, y, z, w (w last); a
clip's frame ``f`` is its time code ``f``. Headings are radians about +Y in
the library (the CLI takes degrees). The humanoid starts with the start
node's root at the origin, heading 0.
"""

from __future__ import annotations

import logging
import math
import os
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vrz_cli.core.limits import check_frame_rate, check_joint_samples
from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.graph import MotionGraph, NavigationQuery, PoseQuery, StyleQuery, synthesize
from vrz_cli.graph.search import STEP_SEARCH_OPTIONS as SEARCH_OPTIONS
from vrz_cli.usd.graph_prim import check_graph_output, has_clip, read_motion_graph, write_synthesis
from vrz_cli.usd.stage import Asset, StageSettings, make_identifier, motion_layer_format

logger = logging.getLogger(__name__)

__all__ = ["SynthOptions", "SynthResult", "synth", "start_node_for"]



@dataclass(frozen=True)
class SynthOptions:
    """Options of ``vrz synth``: exactly one of ``goal``, ``pose``, ``style``.

    ``goal`` (x, z) metres with optional ``goal_heading`` radians about +Y;
    ``pose`` "CLIP:FRAME" (clip name or index, native frame); ``style`` an
    edge label held for ``style_duration`` seconds. ``start`` is a node
    index or "CLIP:FRAME" (the nearest node of that clip; default node 0).
    ``xi`` weighs position against heading in Ξ_Δ; ``tolerance`` metres
    (and ``heading_tolerance`` radians) say when a goal is met. ``name`` is
    the new SkelAnimation's name.
    """

    goal: tuple[float, float] | None = None
    goal_heading: float | None = None
    pose: str | None = None
    style: str | None = None
    start: str | None = None
    xi: float = 0.8
    tolerance: float = 0.3
    heading_tolerance: float = math.radians(20.0)
    style_duration: float = 2.0
    name: str = "synth"
    force: bool = False


@dataclass(frozen=True)
class SynthResult:
    """What ``synth`` wrote and how the answer went: the clip, its path through the graph, Ξ_Q, travel (m), errors."""

    asset_path: Path
    animation_path: str
    query: str
    start_node: int
    frames: int
    frames_per_second: float
    duration: float
    edges: int
    transitions: int
    quality: float
    travel: float
    residual_error: float
    position_error: float
    reached: bool
    end: tuple[float, float, float]
    search_seconds: float

    def summary_lines(self) -> list[str]:
        """The lines ``vrz synth`` prints."""
        return [
            f"{self.asset_path}: {self.query} from node {self.start_node}: clip {self.animation_path.rsplit('/', 1)[-1]}, "
            f"{self.frames} frames at {self.frames_per_second:g} fps ({self.duration:.2f} s)",
            f"  path of {self.edges} edges ({self.transitions} transitions, Ξ_Q {self.quality:.3f}), "
            f"{self.travel:.2f} m of root travel, ends at x {self.end[1]:.2f} m, z {self.end[2]:.2f} m",
            f"  {'reached' if self.reached else 'not reached'}; residual error {self.residual_error:.3f}",
        ]


def _clip_index(graph: MotionGraph, text: str) -> int:
    names = [clip.name for clip in graph.clips]
    if text in names:
        return names.index(text)
    try:
        index = int(text)
    except ValueError:
        raise UsageError(f"no clip {text!r} in the graph (clips: {', '.join(names)})") from None
    if not 0 <= index < len(names):
        raise UsageError(f"clip index {index!r} is outside 0…{len(names) - 1}")
    return index


def _clip_frame(graph: MotionGraph, text: str, what: str) -> tuple[int, int]:
    clip_text, separator, frame_text = str(text).rpartition(":")
    if not separator:
        raise UsageError(f"{what} must be CLIP:FRAME, got {text!r}", parameters=(what,))
    clip = _clip_index(graph, clip_text)
    try:
        frame = int(frame_text)
    except ValueError:
        raise UsageError(f"{what} frame must be an integer, got {frame_text!r}", parameters=(what,)) from None
    if not 0 <= frame < graph.clips[clip].frame_count:
        raise UsageError(f"{what} frame {frame!r} is outside clip {graph.clips[clip].name!r} (0…{graph.clips[clip].frame_count - 1})",
                         parameters=(what,))
    return clip, frame


def start_node_for(graph: MotionGraph, text: str | None) -> int:
    """Node index from ``start``: an integer, or CLIP:FRAME (that clip's node nearest the frame)."""
    if text is None:
        return 0
    if ":" not in str(text):
        try:
            node = int(text)
        except ValueError:
            raise UsageError(f"start must be a node index or CLIP:FRAME, got {text!r}", parameters=("start",)) from None
        if not 0 <= node < graph.node_count:
            raise UsageError(f"start node {node!r} is not a node of the graph (0…{graph.node_count - 1})", parameters=("start",))
        return node
    clip, frame = _clip_frame(graph, text, "start")
    candidates = np.flatnonzero(graph.node_clips == clip)
    if candidates.size == 0:
        raise UsageError(f"clip {graph.clips[clip].name!r} has no nodes left after pruning")
    return int(candidates[np.argmin(np.abs(graph.node_frames[candidates] - frame))])


def _query(graph: MotionGraph, options: SynthOptions):
    given = [options.goal is not None, options.pose is not None, options.style is not None]
    if sum(given) != 1:
        raise UsageError("give exactly one of goal, pose and style", parameters=("goal", "pose", "style"))
    if options.goal is not None:
        x, z = (float(value) for value in options.goal)
        if not (math.isfinite(x) and math.isfinite(z)):
            raise UsageError(f"goal needs finite coordinates, got {options.goal!r}", parameters=("goal",))
        query = NavigationQuery(x, z, heading=options.goal_heading, tolerance=float(options.tolerance),
                                       heading_tolerance=float(options.heading_tolerance))
        heading = "" if options.goal_heading is None else f", heading {math.degrees(options.goal_heading):.4g}°"
        return query, f"navigate to ({x:g}, {z:g}){heading}"
    if options.pose is not None:
        clip, frame = _clip_frame(graph, options.pose, "pose")
        return PoseQuery(clip, frame), f"pose {graph.clips[clip].name}:{frame}"
    labels = sorted(set(graph.edge_labels.tolist()) - {""})
    if options.style not in labels:
        raise UsageError(f"no edges labelled {options.style!r} (labels: {', '.join(labels)})")
    if not (options.style_duration > 0.0 and math.isfinite(options.style_duration)):
        raise UsageError(f"style_duration must be positive, got {options.style_duration!r}", parameters=("style_duration",))
    # The answer's frames are allocated at the graph's rate: bounded before the search.
    rate = check_frame_rate(graph.frames_per_second, what="the graph's frame rate", error=BadDataError)
    check_joint_samples(math.ceil(options.style_duration * rate) + 1, graph.clips[0].joint_count,
                        f"a style clip of {options.style_duration:g} s", error=UsageError)
    return StyleQuery(options.style, float(options.style_duration)), f"style {options.style} for {options.style_duration:g} s"


def synth(graph_asset: str | os.PathLike, output: str | os.PathLike, options: SynthOptions = SynthOptions()) -> SynthResult:
    """Answer a query on the stored graph of ``graph_asset``; write ``output``, a copy with the new clip bound."""
    output = Path(output)
    check_graph_output(output, options.force, [Path(graph_asset)])
    source = Asset.open(graph_asset)
    loaded = read_motion_graph(source)
    graph = loaded.graph
    query, description = _query(graph, options)
    start = start_node_for(graph, options.start)
    started = time.perf_counter()
    answer = synthesize(graph, query, start_node=start, xi=float(options.xi), **SEARCH_OPTIONS)
    search_seconds = time.perf_counter() - started
    logger.debug("query answered in %.4f s (%d passes, %d expansions)", search_seconds, answer.passes, answer.expansions)
    if not answer.reached:
        unit = {NavigationQuery: "m", StyleQuery: "s of the style missing"}.get(type(query), "(posture distance)")
        logger.warning("%s: goal not reached; the best path found leaves a residual error of %.4g %s",
                       description, answer.residual_error, unit)
    name = make_identifier(options.name, "clip_")
    if has_clip(source, name):
        raise UsageError(f"the asset has a clip named {name!r} already; choose another name", where=graph_asset, parameters=("name",))
    translations, rotations = answer.local_translations, answer.local_rotations
    frames = int(translations.shape[0])
    samples = (sum(clip.frame_count for clip in graph.clips) + frames) * graph.clips[0].joint_count
    settings = StageSettings(up_axis="Y", meters_per_unit=1.0, time_codes_per_second=source.time_codes_per_second,
                             motion_format=motion_layer_format("auto", samples))
    with Asset.create(output, settings, force=options.force) as asset:
        animation_path = write_synthesis(asset, source, loaded, name, translations, rotations, {
            "query": description, "startNode": start, "reached": bool(answer.reached),
            "residualError": float(answer.residual_error), "quality": float(answer.quality),
            "duration": float(answer.duration),
        }, answer.path)
        asset.update_time_range(0, max(source.stage.GetEndTimeCode(), frames - 1))
        asset_path = asset.root_path
    root_xz = translations[:, graph.clips[0].root_joint][:, [0, 2]]
    travel = float(np.sum(np.linalg.norm(np.diff(root_xz, axis=0), axis=-1))) if frames > 1 else 0.0
    return SynthResult(
        asset_path=output / asset_path.name, animation_path=animation_path, query=description, start_node=start,
        frames=frames, frames_per_second=answer.frames_per_second, duration=(frames - 1) / answer.frames_per_second,
        edges=len(answer.path), transitions=sum(graph.edges[index].kind == "transition" for index in answer.path),
        quality=float(answer.quality), travel=travel, residual_error=float(answer.residual_error),
        position_error=float(answer.position_error), reached=bool(answer.reached),
        end=tuple(float(value) for value in answer.end), search_seconds=search_seconds,
    )
