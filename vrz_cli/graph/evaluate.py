"""Evaluation of motion graphs: navigation errors over a grid of goals around the start.

Conventions as in :mod:`vrz_cli.graph.search`: Y up, metres, seconds,
radians. The humanoid starts with the start node's root at the origin with
heading 0; a goal's error is the horizontal distance from the root's final
position to it, computed from the edges' root paths (no motion is
assembled).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from vrz_cli.errors import UsageError
from vrz_cli.graph.graph import MotionGraph
from vrz_cli.graph.search import NavigationQuery, synthesize

__all__ = ["NavigationErrorGrid", "navigation_errors", "navigation_error_grid"]


@dataclass(frozen=True, eq=False)
class NavigationErrorGrid:
    """Navigation errors over a grid of goals around the start.

    ``x`` (R,) and ``z`` (R,) are the goal coordinates in metres; ``errors``
    (R, R) the final root distance to goal (x[j], z[i]) at ``errors[i, j]``,
    metres (a heat map with z down the rows). ``mean_error`` is their mean,
    ``reached`` the fraction of goals met within ``tolerance``.
    ``query_ms`` (R·R,) are the wall-clock times of the queries in
    milliseconds and ``path_seconds`` (R·R,) the durations of their paths, in
    row-major goal order.
    """

    x: np.ndarray
    z: np.ndarray
    errors: np.ndarray
    mean_error: float
    reached: float
    tolerance: float
    query_ms: np.ndarray
    path_seconds: np.ndarray


def navigation_errors(graph: MotionGraph, axis: np.ndarray, *, tolerance: float, start_node: int = 0,
                      **search_options) -> NavigationErrorGrid:
    """Navigate from the origin to every goal (axis[j], axis[i]), metres, with :func:`vrz_cli.graph.search.synthesize`.

    One query runs first and is not timed: it builds the graph's search
    tables, so the timings are those of queries on a graph already in use.
    ``search_options`` go to every query.
    """
    axis = np.asarray(axis, dtype=np.float64)
    errors = np.zeros((axis.size, axis.size))
    times = np.zeros(errors.size)
    durations = np.zeros(errors.size)
    reached = 0
    synthesize(graph, NavigationQuery(0.0, 0.0), motion=False)
    for row, goal_z in enumerate(axis):
        for column, goal_x in enumerate(axis):
            started = time.perf_counter()
            answer = synthesize(graph, NavigationQuery(float(goal_x), float(goal_z), tolerance=tolerance),
                                start_node=start_node, motion=False, **search_options)
            times[row * axis.size + column] = (time.perf_counter() - started) * 1000.0
            durations[row * axis.size + column] = answer.duration
            errors[row, column] = answer.position_error
            reached += answer.reached
    return NavigationErrorGrid(x=axis.copy(), z=axis.copy(), errors=errors, mean_error=float(errors.mean()),
                               reached=reached / errors.size, tolerance=float(tolerance), query_ms=times,
                               path_seconds=durations)


def navigation_error_grid(
    graph: MotionGraph,
    *,
    extent: float = 20.0,
    resolution: int = 9,
    start_node: int = 0,
    tolerance: float = 0.3,
    **search_options,
) -> NavigationErrorGrid:
    """Navigate from the origin to every goal of a ``resolution`` × ``resolution`` grid (:func:`navigation_errors`).

    The goals span a square of side ``extent`` metres centred on the start
    (x and z from −extent/2 to +extent/2). The humanoid starts at the origin
    with heading 0. Errors are the final horizontal root distances in metres.
    """
    if not (extent > 0.0 and math.isfinite(extent)):
        raise UsageError(f"extent must be a positive number of metres, got {extent!r}")
    if int(resolution) < 1:
        raise UsageError(f"resolution must be at least 1, got {resolution!r}")
    count = int(resolution)
    axis = np.linspace(-0.5 * extent, 0.5 * extent, count) if count > 1 else np.zeros(1)
    return navigation_errors(graph, axis, tolerance=tolerance, start_node=start_node, **search_options)
