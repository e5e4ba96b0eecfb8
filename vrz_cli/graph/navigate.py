"""Navigation on motion graphs: weighted A* over macro edges with multi-pass unfolding, landmarks, styles and obstacles.

Conventions as in :mod:`vrz_cli.graph.clip`: Y up, metres, seconds,
radians; a root frame is (heading, x, z) and the body faces (sin heading,
cos heading). A goal is met when the root's horizontal distance to it is
within ``tolerance`` metres (and, with a goal heading, the heading within
``heading_tolerance``); the residual error is ``Ξ_Δ = ξ·|v_d − v| + (1 − ξ)·|log(q_d q⁻¹)|``.

The search is weighted A* over macro edges (:mod:`vrz_cli.graph.paths`).
The heuristic is a lower-bound-like estimate of the remaining travel over the
graph's top root speed, times ``greed``: the straight distance, or with a
goal heading the length of the shortest **Dubins path** (forward motion with
a bounded turning radius, the graph's own tight turning radius) to the goal
pose, less the tolerances. States are binned by root cell and 15° heading;
each bin admits ``nodes_per_cell`` nodes. A pass stops after
``max_expansions``; unfolding restarts from the state with the least
estimated remainder; a pose goal whose pass ran out without getting closer
searches from the same start again, twice as far. Every query is bounded by ``budget`` expansions in all,
so its time is bounded for any graph; :class:`NavigationOutcome` says when
the budget ran out.

A **style** makes macro edges with edges of other labels cost
``off_style_weight`` per second more. A :class:`~vrz_cli.graph.floor_plan.FloorPlan`
makes the search reject every macro edge whose root path (samples and the
segments between them) comes within the plan's radius plus
:data:`OBSTACLE_MARGIN` of an obstacle. **Landmarks** (``via``) are walked
through in order, each leg a search from the end of the previous (through
its last macro edge, so each leg ends on a node); the last leg goes to the
goal and is cut where the goal is met.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, field

import numpy as np

from vrz_cli.core.quat import wrap_angle
from vrz_cli.errors import UsageError
from vrz_cli.graph.clip import compose_rigid
from vrz_cli.graph.floor_plan import FloorPlan
from vrz_cli.graph.paths import HEADING_BIN, Macro, SearchTables, compose_frame

__all__ = ["OBSTACLE_MARGIN", "POSE_HIT_SECONDS", "NavigationQuery", "NavigationOutcome", "LegOutcome", "navigate", "dubins_length",
           "turn_and_go_length", "turn_and_go_remaining", "navigation_error"]

OBSTACLE_MARGIN = 0.05
POSE_HIT_SECONDS = 1.0
"""Seconds of path cost a pose goal met at the edge of both tolerances costs more than one met exactly (see :func:`_closeness`):
the search then prefers arrivals near the pose to the first that scrapes in."""
"""Metres the search keeps beyond the inflated obstacles: the blended root may stray this far from its sampled path."""


@dataclass(frozen=True)
class NavigationQuery:
    """Walk to (``x``, ``z``) metres, optionally arriving with ``heading`` radians (about +Y).

    ``via`` are landmarks (x, z) metres walked through first, each met within
    ``via_tolerance`` metres (default ``tolerance``; one number, or one per
    landmark). ``style`` is an edge label to
    keep to (others cost ``off_style_weight`` per second of cost more);
    ``obstacles`` a floor plan the root path must keep clear of.
    """

    x: float
    z: float
    heading: float | None = None
    tolerance: float = 0.3
    heading_tolerance: float = math.radians(20.0)
    via: tuple[tuple[float, float], ...] = ()
    via_tolerance: float | tuple[float, ...] | None = None
    style: str | None = None
    off_style_weight: float = 20.0
    obstacles: FloorPlan | None = field(default=None, compare=False)


@dataclass(frozen=True)
class LegOutcome:
    """One leg of a navigation: its landmark (x, z) m, whether it was met, its distance error (m), expansions, budget hit."""

    target: tuple[float, float]
    reached: bool
    position_error: float
    expansions: int
    budget_hit: bool


@dataclass(frozen=True)
class NavigationOutcome:
    """The search's answer: edges, cut time on the last edge, final frame (heading, x, z), and what happened per leg."""

    edges: tuple[int, ...]
    stop_time: float | None
    frame: tuple[float, float, float]
    passes: int
    expansions: int
    budget_hit: bool
    legs: tuple[LegOutcome, ...]
    off_style_seconds: float


@dataclass
class _Reach:
    """A point the search reached: the edges up to it, cut time on the last one, world frame there, costs."""

    edges: tuple[int, ...]
    stop_time: float | None
    frame: tuple[float, float, float]
    quality: float
    duration: float
    node: int | None


@dataclass(frozen=True)
class _Leg:
    x: float
    z: float
    heading: float | None
    tolerance: float
    heading_tolerance: float
    through: bool


def navigation_error(frame, query, xi: float) -> tuple[float, float, float]:
    """(Ξ_Δ, distance m, heading error rad) of a root frame (heading, x, z) against a query or leg."""
    distance = math.hypot(frame[1] - query.x, frame[2] - query.z)
    if query.heading is None:
        return distance, distance, 0.0
    heading_error = abs(wrap_angle(query.heading - frame[0]))
    return xi * distance + (1.0 - xi) * heading_error, distance, heading_error


def met(frame, query) -> bool:
    if math.hypot(frame[1] - query.x, frame[2] - query.z) > query.tolerance:
        return False
    return query.heading is None or abs(wrap_angle(query.heading - frame[0])) <= query.heading_tolerance


_TAU = 2.0 * math.pi
_acos, _atan2, _cos, _hypot, _sin, _sqrt = math.acos, math.atan2, math.cos, math.hypot, math.sin, math.sqrt


def turn_and_go_length(start, x: float, z: float, radius: float) -> float:
    """Length (m) of the shortest forward path of turning radius ``radius`` m from root frame ``start`` to the point (x, z).

    Turn towards the point on a circle of ``radius``, then walk straight (the
    Dubins path to a point of free heading). A point inside that circle is
    reached by the other circle's turn, an upper estimate. At least the
    straight distance. Behind the body it adds up to half a circle: the
    plain distance would let the search flood everything around the start
    before it turns.
    """
    return turn_and_go_remaining(x, z, radius, 0.0)(start)


def turn_and_go_remaining(x: float, z: float, radius: float, tolerance: float):
    """``remaining(start)``: :func:`turn_and_go_length` from root frame ``start`` to (x, z) less ``tolerance`` m, at least 0.

    A function bound to the point: the search calls it for every child state
    of every position query, so the formula sits in it, not behind a second call.
    """
    # The math functions as module names, for the same reason.
    def remaining(start) -> float:
        dx, dz = x - start[1], z - start[2]
        distance = _hypot(dx, dz)
        if radius <= 0.0 or distance < 1e-12:
            length = distance
        else:
            heading = start[0]
            cosine, sine = _cos(heading), _sin(heading)
            forward = sine * dx + cosine * dz  # along the facing (sin h, cos h)
            side = cosine * dx - sine * dz  # to the body's left is +X at heading 0
            side = abs(side)
            offset = side - radius  # the goal relative to the centre of the turning circle on its side
            if forward * forward + offset * offset < radius * radius:
                offset = -side - radius  # inside that circle: turn the other way round (mirrored: beyond the far side)
            centre_distance = _hypot(forward, offset)
            squared = centre_distance * centre_distance - radius * radius
            straight = _sqrt(squared) if squared > 0.0 else 0.0
            turn = (_atan2(offset, forward) + _atan2(radius, straight)) % _TAU
            if turn > _TAU - 1e-9:
                turn = 0.0  # straight ahead, up to rounding
            length = radius * turn + straight
            if length < distance:
                length = distance
        value = length - tolerance
        return value if value > 0.0 else 0.0

    return remaining


def dubins_length(start, goal, radius: float) -> float:
    """Length (m) of the shortest forward path of turning radius ``radius`` m from root frame ``start`` to ``goal``.

    Frames are (heading rad, x m, z m) facing (sin heading, cos heading). The
    six Dubins words (LSL, RSR, LSR, RSL, RLR, LRL); at least the straight distance.
    """
    # Module names for the math functions and comparisons for min(): this runs for every child of every heading query.
    dx, dz = goal[1] - start[1], goal[2] - start[2]
    distance = _hypot(dx, dz)
    if radius <= 0.0:
        return distance
    # In (z, x) the heading is the usual counter-clockwise angle from the first axis.
    d = distance / radius
    theta = _atan2(dx, dz) if distance > 1e-12 else 0.0
    alpha = (start[0] - theta) % _TAU
    beta = (goal[0] - theta) % _TAU
    sa, ca, sb, cb = _sin(alpha), _cos(alpha), _sin(beta), _cos(beta)
    cab = _cos(alpha - beta)
    best = math.inf
    squared = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sa - sb)  # LSL
    if squared >= 0.0:
        turn = _atan2(cb - ca, d + sa - sb)
        length = (-alpha + turn) % _TAU + _sqrt(squared) + (beta - turn) % _TAU
        if length < best:
            best = length
    squared = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sb - sa)  # RSR
    if squared >= 0.0:
        turn = _atan2(ca - cb, d - sa + sb)
        length = (alpha - turn) % _TAU + _sqrt(squared) + (-beta + turn) % _TAU
        if length < best:
            best = length
    squared = -2.0 + d * d + 2.0 * cab + 2.0 * d * (sa + sb)  # LSR
    if squared >= 0.0:
        p = _sqrt(squared)
        turn = _atan2(-ca - cb, d + sa + sb) - _atan2(-2.0, p)
        length = (-alpha + turn) % _TAU + p + (-beta + turn) % _TAU
        if length < best:
            best = length
    squared = d * d - 2.0 + 2.0 * cab - 2.0 * d * (sa + sb)  # RSL
    if squared >= 0.0:
        p = _sqrt(squared)
        turn = _atan2(ca + cb, d - sa - sb) - _atan2(2.0, p)
        length = (alpha - turn) % _TAU + p + (beta - turn) % _TAU
        if length < best:
            best = length
    value = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0  # RLR
    if abs(value) <= 1.0:
        p = (_TAU - _acos(value)) % _TAU
        t = (alpha - _atan2(ca - cb, d - sa + sb) + p / 2.0) % _TAU
        length = t + p + (alpha - beta - t + p) % _TAU
        if length < best:
            best = length
    value = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0  # LRL
    if abs(value) <= 1.0:
        p = (_TAU - _acos(value)) % _TAU
        t = (-alpha - _atan2(ca - cb, d + sa - sb) + p / 2.0) % _TAU
        length = t + p + (beta - alpha - t + p) % _TAU
        if length < best:
            best = length
    if best == math.inf:
        return distance
    length = radius * best
    return length if length > distance else distance


class _Guide:
    """Per-leg heuristic and checks: remaining-travel estimate, style cost and obstacle test of macro edges."""

    def __init__(self, tables: SearchTables, leg: _Leg, style_mask: np.ndarray | None, off_style_weight: float,
                 floor: FloorPlan | None):
        self.tables, self.leg = tables, leg
        self.style_mask, self.off_style_weight = style_mask, off_style_weight
        self.floor = floor if floor is not None and floor.shape_count else None
        self.radius = tables.turn_radius
        # The heading tolerance lets the goal pose turn; an arc of that angle at the turning radius is slack too.
        self.slack = leg.tolerance + (self.radius * leg.heading_tolerance if leg.heading is not None else 0.0)
        self._off: dict[int, float] = {}
        self._clear: dict[tuple, bool] = {}
        self.remaining = self._remaining_function()

    def _remaining_function(self):
        """``remaining(frame)``: estimated metres still to walk from root frame ``frame`` (bound to this leg: it runs
        for every child of every expansion)."""
        leg, radius = self.leg, self.radius
        if leg.heading is None:
            return turn_and_go_remaining(leg.x, leg.z, radius, leg.tolerance)
        goal, slack = (leg.heading, leg.x, leg.z), self.slack

        def remaining(frame) -> float:
            value = dubins_length(frame, goal, radius) - slack
            return value if value > 0.0 else 0.0
        return remaining

    def off_style(self, macro: Macro) -> float:
        """Seconds of the macro's edges outside the style."""
        if self.style_mask is None:
            return 0.0
        key = id(macro)
        value = self._off.get(key)
        if value is None:
            durations = self.tables.edge_durations
            value = float(sum(durations[index] for index in macro.edges if not self.style_mask[index]))
            self._off[key] = value
        return value

    def clear(self, macro: Macro, frame, upto: int | None = None) -> bool:
        """Whether the macro placed at ``frame`` (its samples up to ``upto``) keeps clear of the inflated obstacles."""
        floor = self.floor
        if floor is None:
            return True
        cosine, sine = math.cos(frame[0]), math.sin(frame[0])
        centre_x = frame[1] + cosine * macro.centre[0] + sine * macro.centre[1]
        centre_z = frame[2] - sine * macro.centre[0] + cosine * macro.centre[1]
        if not floor.may_touch(centre_x, centre_z, macro.radius, OBSTACLE_MARGIN):
            return True
        path = macro.path if upto is None else macro.path[:upto + 1]
        points = np.stack((frame[1] + cosine * path[:, 1] + sine * path[:, 2],
                           frame[2] - sine * path[:, 1] + cosine * path[:, 2]), axis=-1)
        return floor.path_clear(points, OBSTACLE_MARGIN)


def _cut_along(macro: Macro, world, leg: _Leg, xi: float):
    """(sample, frame, Ξ_Δ) of the earliest sample of the macro, placed at ``world``, where the leg is met; or None."""
    cosine, sine = math.cos(world[0]), math.sin(world[0])
    path = macro.path
    x = world[1] + cosine * path[:, 1] + sine * path[:, 2]
    z = world[2] - sine * path[:, 1] + cosine * path[:, 2]
    heading = world[0] + path[:, 0]
    distance = np.hypot(x - leg.x, z - leg.z)
    if leg.heading is None:
        error = distance
        hit = distance <= leg.tolerance
    else:
        heading_error = np.abs(np.angle(np.exp(1j * (leg.heading - heading))))
        error = xi * distance + (1.0 - xi) * heading_error
        hit = (distance <= leg.tolerance) & (heading_error <= leg.heading_tolerance)
    hits = np.flatnonzero(hit)
    if hits.size == 0:
        return None
    sample = int(hits[0])
    if leg.heading is not None:
        # A pose goal: of the samples that meet it, the one nearest the pose in units of the tolerances (the
        # first would sit on the tolerances' edge; a fraction of a macro further costs little).
        closeness = (distance[hits] / leg.tolerance) ** 2 + (heading_error[hits] / max(leg.heading_tolerance, 1e-9)) ** 2
        sample = int(hits[int(np.argmin(closeness))])
    return sample, (float(heading[sample]), float(x[sample]), float(z[sample])), float(error[sample])


def _closeness(frame, leg: _Leg) -> float:
    """How far a root frame is from a pose goal in units of the tolerances: 0 on the pose, 1 at both tolerances' edge."""
    distance = math.hypot(frame[1] - leg.x, frame[2] - leg.z) / leg.tolerance
    heading = abs(wrap_angle(leg.heading - frame[0])) / max(leg.heading_tolerance, 1e-9)
    return 0.5 * (distance * distance + heading * heading)


def _reach_in_macro(macro: Macro, sample: int, prefix_edges, prefix_quality, prefix_duration, frame) -> _Reach:
    position = int(macro.sample_edge[sample])
    offset = float(macro.sample_offset[sample])
    elapsed = float(macro.times[sample])
    quality = prefix_quality + sum(cost for start, cost in zip(macro.transition_starts, macro.transition_costs) if start < elapsed - 1e-12)
    edges = prefix_edges + macro.edges[:position + 1]
    return _Reach(edges=edges, stop_time=offset, frame=frame, quality=quality, duration=prefix_duration + elapsed, node=None)


def _navigate_pass(tables: SearchTables, guide: _Guide, start_node: int, start_frame, leg: _Leg, *, xi, quality_weight,
                   duration_weight, greed, cell, nodes_per_cell, max_expansions, prefix: _Reach):
    """One A* pass from (start_node, start_frame).

    Returns (goal reach or None, (estimated remainder, closest node reach),
    (Ξ_Δ, reach of least Ξ_Δ), expansions).
    """
    rate = duration_weight / tables.cruise_speed
    start_reach = _Reach(prefix.edges, prefix.stop_time, start_frame, prefix.quality, prefix.duration, start_node)
    best_remaining = (guide.remaining(start_frame), start_reach)
    best_error = (navigation_error(start_frame, leg, xi)[0], start_reach)
    if met(start_frame, leg):
        return start_reach, best_remaining, best_error, 0

    def key_of(frame) -> tuple[int, int, int]:
        # round() of a float is already an int.
        return round(frame[1] / cell), round(frame[2] / cell), round(frame[0] / HEADING_BIN) % 24

    # State i: (parent state, macro that led here, node, frame, quality, duration, extra cost, bin key); paths rebuilt
    # from parents.
    states: list[tuple] = [(-1, None, start_node, start_frame, prefix.quality, prefix.duration, 0.0, key_of(start_frame))]

    def path_of(index: int) -> tuple[int, ...]:
        pieces = []
        while index > 0:
            parent, macro = states[index][0], states[index][1]
            pieces.append(macro.edges)
            index = parent
        return prefix.edges + tuple(edge for piece in reversed(pieces) for edge in piece)

    def reach_of(index: int) -> _Reach:
        _, _, node, frame, quality, duration, _, _ = states[index]
        return _Reach(path_of(index), None, frame, quality, duration, node)

    def cost_of(quality: float, duration: float, extra: float) -> float:
        return quality_weight * quality + duration_weight * duration + extra

    # Bins of root cell and heading admit a few distinct nodes each. Dense
    # graphs of similar clips offer many near-identical ways into one bin;
    # searching all of them is what makes a search blow up.
    closed: dict[tuple[int, int, int], list[int]] = {}
    # Entries (f, −g, counter, kind, index): among equal estimates the deeper state first (ties are common on
    # dense graphs, and breadth-first among them floods the start's surroundings); kind 1 is a goal hit.
    heap = [(cost_of(prefix.quality, prefix.duration, 0.0) + greed * rate * best_remaining[0], 0.0, 0, 0, 0)]
    counter = 0
    hits: list[tuple] = []
    expansions = 0
    goal_reach = None
    best_remaining_index = best_error_index = None
    off_weight = guide.off_style_weight * duration_weight
    # The hot loop (every expansion of every query): names bound once, and the style and obstacle checks
    # only called when the query has them.
    styled, floored = guide.style_mask is not None, guide.floor is not None
    remaining_of, position_goal = guide.remaining, leg.heading is None
    goal_x, goal_z, tolerance, heuristic_rate = leg.x, leg.z, leg.tolerance, greed * rate
    heappush, heappop, hypot, cos, sin = heapq.heappush, heapq.heappop, math.hypot, math.cos, math.sin
    macros_from, macro_reach = tables.macros_from, tables.macro_reach
    least_remaining, least_error = best_remaining[0], best_error[0]
    while heap and expansions < max_expansions:
        _, _, _, kind, index = heappop(heap)
        if kind == 1:
            goal_reach = hits[index]
            break
        _, _, node, frame, quality, duration, extra, key = states[index]
        visitors = closed.setdefault(key, [])
        if node in visitors or len(visitors) >= nodes_per_cell:
            continue
        visitors.append(node)
        expansions += 1
        heading, x, z = frame
        cosine, sine = cos(heading), sin(heading)
        macros = macros_from(node)
        # No macro of a node further from the goal than the macros reach comes near it: their circles' tests skipped
        # (the margin covers rounding, so no test that would pass is skipped).
        goal_beyond = hypot(x - goal_x, z - goal_z) > macro_reach[node] + tolerance + 1e-6
        for macro in macros:
            end = macro.end
            child_heading, child_x, child_z = heading + end[0], x + cosine * end[1] + sine * end[2], z - sine * end[1] + cosine * end[2]
            child_frame = (child_heading, child_x, child_z)
            child_key = (round(child_x / cell), round(child_z / cell), round(child_heading / HEADING_BIN) % 24)  # key_of, inline
            visitors = closed.get(child_key)
            end_node = macro.end_node
            child_open = visitors is None or (end_node not in visitors and len(visitors) < nodes_per_cell)
            if goal_beyond:
                near_goal = False
            else:
                centre = macro.centre
                near_goal = hypot(x + cosine * centre[0] + sine * centre[1] - goal_x,
                                  z - sine * centre[0] + cosine * centre[1] - goal_z) <= macro.radius + tolerance
            if not (child_open or near_goal):
                continue
            clear = guide.clear(macro, frame) if floored else True
            child_extra = extra + off_weight * guide.off_style(macro) if styled else extra
            if near_goal:
                hit = _cut_along(macro, frame, leg, xi)
                if hit is not None and (clear or (not leg.through and guide.clear(macro, frame, hit[0]))):
                    sample, hit_frame, _ = hit
                    if leg.through:
                        reach = _Reach(path_of(index) + macro.edges, None, child_frame, quality + macro.quality,
                                       duration + macro.duration, end_node)
                        hit_cost = cost_of(reach.quality, reach.duration, child_extra)
                    else:
                        reach = _reach_in_macro(macro, sample, path_of(index), quality, duration, hit_frame)
                        hit_cost = cost_of(reach.quality, reach.duration, child_extra)
                        if not position_goal:
                            hit_cost += duration_weight * POSE_HIT_SECONDS * _closeness(hit_frame, leg)
                    hits.append(reach)
                    counter += 1
                    heappush(heap, (hit_cost, -hit_cost, counter, 1, len(hits) - 1))
            if not (child_open and clear):
                continue
            child_quality = quality + macro.quality
            child_duration = duration + macro.duration
            child_index = len(states)
            states.append((index, macro, end_node, child_frame, child_quality, child_duration, child_extra, child_key))
            remaining = remaining_of(child_frame)
            if remaining < least_remaining:
                least_remaining, best_remaining_index = remaining, child_index
            error = (hypot(child_x - goal_x, child_z - goal_z) if position_goal
                     else navigation_error(child_frame, leg, xi)[0])
            if error < least_error:
                least_error, best_error_index = error, child_index
            counter += 1
            child_cost = quality_weight * child_quality + duration_weight * child_duration + child_extra
            heappush(heap, (child_cost + heuristic_rate * remaining, -child_cost, counter, 0, child_index))
    if goal_reach is None:
        # The goal may sit in the heap already, cheaper than anything left unexpanded.
        goals = [entry for entry in heap if entry[3] == 1]
        if goals:
            goal_reach = hits[min(goals)[4]]
    if best_remaining_index is not None:
        best_remaining = (least_remaining, reach_of(best_remaining_index))
    if best_error_index is not None:
        best_error = (least_error, reach_of(best_error_index))
    return goal_reach, best_remaining, best_error, expansions


def _navigate_leg(tables, guide, start: _Reach, leg: _Leg, *, xi, quality_weight, duration_weight, greed, cell,
                  nodes_per_cell, retry_nodes_per_cell, max_expansions, max_passes, budget):
    """Passes of A* with unfolding for one leg. Returns (goal reach or None, best node reach, best-Ξ_Δ reach, passes, expansions).

    A pose goal missed in its first pass is searched again with ``retry_nodes_per_cell`` nodes per bin (see below).
    """
    prefix = start
    best_error = (navigation_error(start.frame, leg, xi)[0], start)
    best_remaining = (guide.remaining(start.frame), start)
    spent = passes = 0
    pass_size = max_expansions
    while passes < max_passes and spent < budget:
        passes += 1
        size = min(pass_size, budget - spent)
        goal, closest, least_error, expansions = _navigate_pass(
            tables, guide, prefix.node, prefix.frame, leg, xi=xi, quality_weight=quality_weight,
            duration_weight=duration_weight, greed=greed, cell=cell, nodes_per_cell=nodes_per_cell,
            max_expansions=size, prefix=prefix)
        spent += expansions
        if least_error[0] < best_error[0]:
            best_error = least_error
        if goal is not None:
            return goal, best_remaining[1], best_error[1], passes, spent
        if leg.heading is not None and nodes_per_cell < retry_nodes_per_cell and spent < budget:
            # A pose goal missed in its first pass: search the same start again with wider bins before unfolding.
            # A pose is met by few of the ways into a bin (the step's phase and speed matter, not only where and
            # which way), and unfolding commits to a path that may leave it out of reach. On the Bandai walks at
            # θ this raised the grid poses met from 77 to 97 of 100; a dense graph that meets its poses in the
            # first pass keeps its speed.
            nodes_per_cell = retry_nodes_per_cell
            continue
        if closest[0] < best_remaining[0] - 1e-3:
            best_remaining = closest
        elif leg.heading is not None and expansions >= size and spent < budget:
            # A pose goal stalled with the pass cut short: search the same start again, twice as far (within the
            # budget). Unfolding towards the least Dubins estimate often lands beside the pose facing elsewhere;
            # on the Bandai walks at θ this raised the pose goals met from 48 to 70 of 100. Position goals stop
            # here instead: a goal out of reach would go on to spend the whole budget. (One more pass with the
            # wider bins met the Bandai walks' one unmet grid goal, but on three straight walks it made a 20 × 20
            # grid of mostly unreachable goals take 12 times as long.)
            pass_size = 2 * size
            continue
        else:
            break
        # Unfold: commit the path to the state with the least estimated remainder and search again from there.
        prefix = closest[1]
    return None, best_remaining[1], best_error[1], passes, spent


def navigate(tables: SearchTables, start_node: int, start_frame, query: NavigationQuery, *, xi, quality_weight,
             duration_weight, greed, pose_greed, cell, nodes_per_cell, retry_nodes_per_cell, max_expansions, max_passes,
             budget, style_mask: np.ndarray | None) -> NavigationOutcome:
    """Answer a navigation query from ``start_node`` placed at root frame ``start_frame`` (module docstring).

    ``budget`` bounds the expansions of each leg; ``style_mask`` (E,) bool marks
    the style's edges (None: no style). A leg with a goal heading missed in
    its first pass is searched again with ``retry_nodes_per_cell`` nodes per
    bin; its heuristic is inflated by ``pose_greed``, the other legs' by ``greed``.
    """
    if query.via_tolerance is None or np.ndim(query.via_tolerance) == 0:
        via_tolerances = [query.tolerance if query.via_tolerance is None else float(query.via_tolerance)] * len(query.via)
    else:
        via_tolerances = [float(value) for value in query.via_tolerance]
        if len(via_tolerances) != len(query.via):
            raise UsageError(f"via_tolerance needs one tolerance per landmark ({len(query.via)}), got {len(via_tolerances)}",
                             parameters=("via_tolerance",))
    if not all(math.isfinite(value) and value > 0.0 for value in via_tolerances):
        raise UsageError(f"via_tolerance must be positive metres, got {query.via_tolerance!r}", parameters=("via_tolerance",))
    legs = [_Leg(float(x), float(z), None, tolerance, 0.0, True) for (x, z), tolerance in zip(query.via, via_tolerances)]
    legs.append(_Leg(float(query.x), float(query.z), query.heading, float(query.tolerance), float(query.heading_tolerance), False))
    reach = _Reach((), None, tuple(float(value) for value in start_frame), 0.0, 0.0, int(start_node))
    outcomes: list[LegOutcome] = []
    passes = expansions = 0
    budget_hit = False
    for position, leg in enumerate(legs):
        guide = _Guide(tables, leg, style_mask, query.off_style_weight, query.obstacles)
        goal, closest, least_error, leg_passes, spent = _navigate_leg(
            tables, guide, reach, leg, xi=xi, quality_weight=quality_weight, duration_weight=duration_weight,
            greed=greed if leg.heading is None else pose_greed, cell=cell, nodes_per_cell=nodes_per_cell,
            retry_nodes_per_cell=retry_nodes_per_cell,
            max_expansions=max_expansions, max_passes=max_passes, budget=budget)
        passes += leg_passes
        expansions += spent
        leg_budget_hit = goal is None and spent >= budget
        budget_hit |= leg_budget_hit
        last = position == len(legs) - 1
        if goal is not None:
            reach = goal
        elif last:
            reach = _closest_cut(tables, reach, least_error, leg, xi, guide)
        else:
            reach = closest  # a node state: the next leg starts there
        outcomes.append(LegOutcome((leg.x, leg.z), goal is not None, math.hypot(reach.frame[1] - leg.x, reach.frame[2] - leg.z),
                                   spent, leg_budget_hit))
    off_style = 0.0
    if style_mask is not None:
        off_style = _off_style_seconds(tables, reach.edges, reach.stop_time, style_mask)
    return NavigationOutcome(edges=reach.edges, stop_time=reach.stop_time, frame=reach.frame, passes=passes,
                             expansions=expansions, budget_hit=budget_hit, legs=tuple(outcomes), off_style_seconds=off_style)


def _off_style_seconds(tables: SearchTables, path, stop_time, style_mask) -> float:
    durations = tables.edge_durations
    total = 0.0
    for position, index in enumerate(path):
        played = durations[index] if (position < len(path) - 1 or stop_time is None) else min(stop_time, durations[index])
        if not style_mask[index]:
            total += played
    return total


def _closest_cut(tables: SearchTables, start: _Reach, reach: _Reach, leg: _Leg, xi: float, guide: _Guide) -> _Reach:
    """Refine a reach along its own path after ``start``: stop at the edge sample where Ξ_Δ is least (keeping clear of obstacles)."""
    best_error = navigation_error(start.frame, leg, xi)[0]
    best = start
    frame = start.frame
    quality, duration = start.quality, start.duration
    floor = guide.floor
    for position in range(len(start.edges), len(reach.edges)):
        edge_index = reach.edges[position]
        cost = tables.edge_costs[edge_index] if tables.edge_transition[edge_index] else 0.0
        times, path = tables.edge_path(edge_index)
        world = compose_rigid(np.array(frame), path)
        distance = np.hypot(world[:, 1] - leg.x, world[:, 2] - leg.z)
        if leg.heading is None:
            error = distance
        else:
            error = xi * distance + (1.0 - xi) * np.abs(np.angle(np.exp(1j * (leg.heading - world[:, 0]))))
        if floor is not None:
            # Cut only where the prefix of the edge is clear (the path up to the edge was checked by the search).
            for sample in range(1, error.size):
                if not floor.path_clear(world[sample - 1:sample + 1, 1:], OBSTACLE_MARGIN):
                    error[sample:] = np.inf
                    break
        sample = int(np.argmin(error))
        if error[sample] < best_error - 1e-12:
            best_error = float(error[sample])
            played = float(times[sample])
            best = _Reach(reach.edges[:position + 1], played, tuple(float(value) for value in world[sample]),
                          quality + (cost if played > 0.0 else 0.0), duration + played, None)
        quality += cost
        duration += tables.edge_durations[edge_index]
        frame = compose_frame(frame, tuple(tables.displacement[edge_index]))
    return best
