"""Search and synthesis on motion graphs: the entry point :func:`synthesize` for navigation, pose and style queries.

Conventions as in :mod:`vrz_cli.graph.clip`: Y up, metres, seconds,
radians, quaternions x, y, z, w. The humanoid starts with the start node's
root frame (heading and horizontal position of its root, see
:func:`vrz_cli.graph.clip.root_frames`) placed at ``start_position``
(x, z) with ``start_heading`` (default: the origin and heading 0, so the
start node's root twist about Y is taken as the world's zero; the body then
faces +Z).

Costs (VRZula): a path's cost is ``quality_weight · Ξ_Q + duration_weight ·
Ξ_D`` with Ξ_Q the sum of Θ over its transitions and Ξ_D its duration in
seconds. The jobs live in their own modules:

* :mod:`~vrz_cli.graph.paths`: root paths of edges and macro edges (the search tables);
* :mod:`~vrz_cli.graph.navigate`: navigation by A* (headings, landmarks, styles, obstacles, the expansion budget);
* :mod:`~vrz_cli.graph.queries`: pose and style queries, the edges' styles;
* :mod:`~vrz_cli.graph.assemble`: the motion of a path;
* :mod:`~vrz_cli.graph.floor_plan`: obstacles and the floor path planner.

An unreachable goal yields the best path found and its residual error.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from vrz_cli.errors import UsageError
from vrz_cli.graph.assemble import assemble_motion, path_costs, path_end
from vrz_cli.graph.graph import MotionGraph
from vrz_cli.graph.navigate import LegOutcome, NavigationQuery, met, navigate, navigation_error
from vrz_cli.graph.paths import search_tables
from vrz_cli.graph.queries import PoseQuery, StyleQuery, StyleSegment, pose_search, style_mask, style_search

logger = logging.getLogger(__name__)

__all__ = [
    "STEP_SEARCH_OPTIONS",
    "DEFAULT_BUDGET",
    "NavigationQuery",
    "PoseQuery",
    "StyleQuery",
    "Synthesis",
    "synthesize",
    "assemble_motion",
]

STEP_SEARCH_OPTIONS = {"nodes_per_cell": 4, "retry_nodes_per_cell": 32, "pose_greed": 2.5}
"""Search settings of the ``synth`` and ``graph-eval`` steps on stored graphs.

Four nodes per (cell, heading) bin instead of the default two: nodes of a
dense graph lie a few centimetres apart, and with two the start bin fills
before the search has left it. A goal with a heading missed in the first
pass is searched again with 32: a pose is met by few of the ways into a bin
(the phase and speed of the step matter, not only where and which way). On
the 60 Bandai walks at θ that met 97 of the 100 grid poses instead of 77;
answers found in the first pass are unchanged. A goal with a heading is
searched with greed 2.5 instead of 2: on the four benchmark graphs its
queries took half the time or less (median and p99), the Bandai walks at θ
met all 100 grid poses, and the paths' mean cost (Θ + seconds) changed by
−4 to +9 % (docs/design.md). Position goals keep greed 2: at 2.5 and 3 their
paths got worse and cmu16's queries slower.
"""

DEFAULT_BUDGET = 24000
"""Expansions a navigation leg (or a style segment) may spend in all passes together: the bound on a query's time.

As many as the default passes may spend (8 × 3000): a smaller budget cuts off
far goals on dense graphs (on CMU subject 16's S0+SC graph at 2θ, 4000 reached
75 % of a 20 m grid of goals, 12000 and more all of them, at the same median time).
"""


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
    ``budget_hit`` says the expansion budget ran out before a goal was met
    (the answer may then be worse than the graph allows); ``legs`` are the
    navigation's legs (landmarks, then the goal), ``off_style_seconds`` the
    seconds of a styled navigation spent off its style, ``segments`` a style
    query's styles in turn.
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
    budget_hit: bool = False
    legs: tuple[LegOutcome, ...] = ()
    off_style_seconds: float = 0.0
    segments: tuple[StyleSegment, ...] = ()


def synthesize(
    graph: MotionGraph,
    query: NavigationQuery | PoseQuery | StyleQuery,
    *,
    start_node: int = 0,
    xi: float = 0.8,
    quality_weight: float = 1.0,
    duration_weight: float = 1.0,
    greed: float = 2.0,
    pose_greed: float | None = None,
    cell: float = 0.5,
    nodes_per_cell: int = 2,
    retry_nodes_per_cell: int | None = None,
    max_expansions: int = 3000,
    max_passes: int = 8,
    budget: int = DEFAULT_BUDGET,
    start_position: tuple[float, float] = (0.0, 0.0),
    start_heading: float = 0.0,
    frames_per_second: float | None = None,
    motion: bool = True,
) -> Synthesis:
    """Answer a query by A* on the graph and synthesise the motion (see the module docstring).

    ``xi`` weighs position against heading in Ξ_Δ; ``quality_weight`` (per
    unit Θ) and ``duration_weight`` (per second) weigh the path cost;
    ``greed`` ≥ 1 inflates the heuristic (``pose_greed`` for a goal with a
    heading; default the same); ``cell`` metres is the state grid,
    whose (cell, 15° heading) bins each admit ``nodes_per_cell`` distinct
    nodes (``retry_nodes_per_cell`` when a pose goal is searched again after
    a miss, :func:`vrz_cli.graph.navigate.navigate`; default the same);
    ``max_expansions`` bounds one pass, ``max_passes`` the unfolding and
    ``budget`` the expansions of a navigation leg or style segment in all. With
    ``motion=False`` only the path and the errors are computed (the end frame
    then comes from the edges' root paths instead of the blended motion).
    """
    if not 0 <= int(start_node) < graph.node_count:
        raise UsageError(f"start_node {start_node!r} is not a node of the graph (0…{graph.node_count - 1})")
    if not 0.0 <= xi <= 1.0:
        raise UsageError(f"xi must lie in [0, 1], got {xi!r}")
    retry_nodes_per_cell = nodes_per_cell if retry_nodes_per_cell is None else retry_nodes_per_cell
    pose_greed = greed if pose_greed is None else pose_greed
    if (min(greed, pose_greed) < 1.0 or cell <= 0.0 or min(nodes_per_cell, retry_nodes_per_cell) < 1 or max_expansions < 1
            or max_passes < 1):
        raise UsageError(
            f"need greed >= 1, pose_greed >= 1, cell > 0, nodes_per_cell >= 1, retry_nodes_per_cell >= 1, "
            f"max_expansions >= 1, max_passes >= 1; got {greed!r}, {pose_greed!r}, {cell!r}, {nodes_per_cell!r}, "
            f"{retry_nodes_per_cell!r}, {max_expansions!r}, {max_passes!r}")
    start_node = int(start_node)
    tables = search_tables(graph)
    rate = graph.frames_per_second if frames_per_second is None else float(frames_per_second)
    start_world = (float(start_heading), float(start_position[0]), float(start_position[1]))
    passes = expansions = 0
    budget_hit = False
    legs: tuple[LegOutcome, ...] = ()
    off_style_seconds = 0.0
    segments: tuple[StyleSegment, ...] = ()
    predicted = None
    if isinstance(query, NavigationQuery):
        mask = None if query.style is None else style_mask(graph, query.style)
        outcome = navigate(
            tables, start_node, start_world, query, xi=xi, quality_weight=quality_weight,
            duration_weight=duration_weight, greed=greed, pose_greed=pose_greed, cell=cell, nodes_per_cell=nodes_per_cell,
            retry_nodes_per_cell=retry_nodes_per_cell,
            max_expansions=max_expansions, max_passes=max_passes, budget=budget, style_mask=mask)
        path, stop_time, predicted = outcome.edges, outcome.stop_time, outcome.frame
        passes, expansions, budget_hit = outcome.passes, outcome.expansions, outcome.budget_hit
        legs, off_style_seconds = outcome.legs, outcome.off_style_seconds
    elif isinstance(query, PoseQuery):
        path, stop_time, residual, reached = pose_search(graph, start_node, query, quality_weight=quality_weight,
                                                         duration_weight=duration_weight)
    elif isinstance(query, StyleQuery):
        path, residual, reached, segments, budget_hit = style_search(
            graph, start_node, query, quality_weight=quality_weight, duration_weight=duration_weight, budget=budget)
        stop_time = None
    else:
        raise UsageError(f"unknown query {query!r}; use NavigationQuery, PoseQuery or StyleQuery")
    if motion:
        translations, rotations, end = assemble_motion(graph, path, stop_time, start_node=start_node,
                                                       start_position=start_position, start_heading=start_heading,
                                                       frames_per_second=rate)
    else:
        translations = np.zeros((0, graph.clips[0].joint_count, 3))
        rotations = np.zeros((0, graph.clips[0].joint_count, 4))
        end = np.array(predicted if predicted is not None else path_end(tables, path, stop_time, start_world))
    quality, duration = path_costs(graph, path, stop_time)
    if isinstance(query, NavigationQuery):
        residual, position_error, heading_error = navigation_error(tuple(end), query, xi)
        reached = met(tuple(end), query) and all(leg.reached for leg in legs[:-1])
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
        budget_hit=bool(budget_hit), legs=legs, off_style_seconds=float(off_style_seconds), segments=segments,
    )
