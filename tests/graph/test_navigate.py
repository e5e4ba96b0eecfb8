"""Navigation on a graph of CMU subject 16's walks: heuristics, heading goals, landmarks, obstacles, styles, time bounds."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import BVH_DIR
from vrz_cli import graph as mg
from vrz_cli.errors import UsageError
from vrz_cli.graph.floor_plan import FloorPlan, footprint_radius, plan_route
from vrz_cli.graph.navigate import dubins_length, turn_and_go_length
from vrz_cli.graph.paths import search_tables
from vrz_cli.graph.queries import edge_styles
from vrz_cli.graph.search import DEFAULT_BUDGET, STEP_SEARCH_OPTIONS

STYLES = {"16_23": "brisk", "16_27": "calm", "16_34": "calm"}


@pytest.fixture(scope="module")
def walks() -> tuple[mg.Clip, ...]:
    """Three walks of subject 16, styled: 16_23 brisk, 16_27 and 16_34 calm."""
    return tuple(mg.clip_from_bvh(BVH_DIR / "cmu16" / f"{name}.bvh", label="walk", style=style)
                 for name, style in STYLES.items())


@pytest.fixture(scope="module")
def graph(walks) -> mg.MotionGraph:
    """S0+SC at twice the default θ: a dense graph that turns."""
    return mg.build_motion_graph(walks, strategies=("S0", "SC"), threshold=0.9)


def _root_path(graph: mg.MotionGraph, answer) -> np.ndarray:
    return answer.local_translations[:, graph.clips[0].root_joint][:, [0, 2]]


# ---------------------------------------------------------------------------
# Heuristics


_frames = st.tuples(st.floats(-math.pi, math.pi), st.floats(-10, 10), st.floats(-10, 10))


@settings(max_examples=300, deadline=None)
@given(_frames, _frames, st.floats(0.2, 3.0))
def test_dubins_to_a_pose_is_at_least_the_way_to_its_point(start, goal, radius):
    straight = math.hypot(goal[1] - start[1], goal[2] - start[2])
    pose = dubins_length(start, goal, radius)
    point = turn_and_go_length(start, goal[1], goal[2], radius)
    assert pose >= straight - 1e-9 and point >= straight - 1e-9
    # Outside both turning circles the point's length is exact, so a pose (one more condition) is never shorter.
    cosine, sine = math.cos(start[0]), math.sin(start[0])
    dx, dz = goal[1] - start[1], goal[2] - start[2]
    forward, side = sine * dx + cosine * dz, abs(cosine * dx - sine * dz)
    if math.hypot(forward, side - radius) > radius + 1e-6:
        assert pose >= point - 1e-6


def test_turn_and_go_length_cases():
    assert turn_and_go_length((0.0, 0.0, 0.0), 0.0, 10.0, 1.0) == pytest.approx(10.0)  # straight ahead
    assert turn_and_go_length((0.0, 0.0, 0.0), 2.0, 0.0, 1.0) == pytest.approx(math.pi)  # half a circle to the left
    assert turn_and_go_length((0.0, 0.0, 0.0), -2.0, 0.0, 1.0) == pytest.approx(math.pi)  # mirrored
    behind = turn_and_go_length((0.0, 0.0, 0.0), 0.0, -10.0, 1.0)
    assert 10.0 + 2.0 < behind < 10.0 + math.pi + 1.0  # turning round costs about a half circle
    assert turn_and_go_length((math.pi / 2, 0.0, 0.0), 10.0, 0.0, 1.0) == pytest.approx(10.0)  # facing +X


def test_search_tables_speeds_come_from_the_clips(graph):
    tables = search_tables(graph)
    # Subject 16 walks at 1.3-1.8 m/s; the single fastest sample is far above that.
    assert 1.0 < tables.cruise_speed < 2.0 <= tables.top_speed
    assert 0.2 <= tables.turn_radius <= 5.0


def test_macro_edges_hold_their_chains_samples(graph):
    # Every macro edge of every node, one edge or a chain: its path is its edges' root paths placed one after the
    # other, it ends at its end frame, and its circle holds every sample (the search's near-goal and obstacle tests
    # rely on that circle).
    tables = search_tables(graph)
    macros = [macro for node in range(graph.node_count) for macro in tables.macros_from(node)]
    assert macros and any(len(macro.edges) > 1 for macro in macros) and any(len(macro.edges) == 1 for macro in macros)
    for macro in macros:
        frame = (0.0, 0.0, 0.0)
        pieces = []
        for position, edge in enumerate(macro.edges):
            times, path = tables.edge_path(edge)
            pieces.append(mg.compose_rigid(np.array(frame), path)[0 if position == 0 else 1:])
            frame = tuple(float(value) for value in mg.compose_rigid(np.array(frame), tables.displacement[edge]))
        np.testing.assert_allclose(macro.path, np.concatenate(pieces), atol=1e-9)
        np.testing.assert_allclose(macro.path[-1], macro.end, atol=1e-9)
        np.testing.assert_allclose(macro.end, frame, atol=1e-9)
        assert macro.times.shape == macro.sample_edge.shape == macro.sample_offset.shape == (macro.path.shape[0],)
        assert np.all(np.diff(macro.times) >= 0.0) and macro.times[-1] == pytest.approx(macro.duration)
        spread = np.hypot(macro.path[:, 1] - macro.centre[0], macro.path[:, 2] - macro.centre[1])
        assert float(spread.max()) <= macro.radius + 1e-9


# ---------------------------------------------------------------------------
# Headings


def test_heading_goals_on_a_grid_are_met_within_tolerance(graph):
    tolerance, heading_tolerance = 0.3, math.radians(15.0)
    errors, reached, total = [], 0, 0
    for x in (-4.0, 0.0, 4.0):
        for z in (-4.0, 4.0):
            for heading in (0.0, math.pi / 2, math.pi, -math.pi / 2):
                query = mg.NavigationQuery(x, z, heading=heading, tolerance=tolerance, heading_tolerance=heading_tolerance)
                answer = mg.synthesize(graph, query, motion=False, **STEP_SEARCH_OPTIONS)
                total += 1
                if answer.reached:
                    reached += 1
                    assert answer.position_error <= tolerance and answer.heading_error <= heading_tolerance
                errors.append(math.degrees(answer.heading_error))
    assert reached >= 0.95 * total
    assert float(np.median(errors)) <= 8.0


def test_a_missed_pose_goal_is_searched_again_with_wider_bins(graph, monkeypatch):
    from vrz_cli.graph import navigate

    widths = []
    search_pass = navigate._navigate_pass

    def spy(*args, **kwargs):
        widths.append(kwargs["nodes_per_cell"])
        return search_pass(*args, **kwargs)

    monkeypatch.setattr(navigate, "_navigate_pass", spy)
    narrow, wide = STEP_SEARCH_OPTIONS["nodes_per_cell"], STEP_SEARCH_OPTIONS["retry_nodes_per_cell"]
    assert wide > narrow
    # Out of reach, so every pass misses. A pose goal's second pass has the wider bins.
    mg.synthesize(graph, mg.NavigationQuery(0.0, 1e5, heading=0.0), motion=False, budget=4000, **STEP_SEARCH_OPTIONS)
    assert widths[:2] == [narrow, wide] and set(widths[1:]) == {wide}
    # A position goal never: neither while it unfolds towards the goal, nor once a pass stalls (a goal walled in).
    widths.clear()
    mg.synthesize(graph, mg.NavigationQuery(0.0, 1e5), motion=False, budget=4000, **STEP_SEARCH_OPTIONS)
    assert len(widths) >= 2 and set(widths) == {narrow}
    walls = (np.array([[-2.0, 6.0], [2.0, 6.0], [2.0, 6.3], [-2.0, 6.3]]),
             np.array([[-2.0, 8.0], [2.0, 8.0], [2.0, 8.3], [-2.0, 8.3]]),
             np.array([[-2.0, 6.0], [-1.7, 6.0], [-1.7, 8.3], [-2.0, 8.3]]),
             np.array([[1.7, 6.0], [2.0, 6.0], [2.0, 8.3], [1.7, 8.3]]))
    widths.clear()
    answer = mg.synthesize(graph, mg.NavigationQuery(0.0, 7.2, obstacles=FloorPlan(np.zeros((0, 3)), walls, 0.3)),
                           motion=False, budget=4000, **STEP_SEARCH_OPTIONS)
    assert not answer.reached and widths and set(widths) == {narrow}


def test_pose_greed_inflates_only_legs_with_a_heading(graph, monkeypatch):
    from vrz_cli.graph import navigate

    greeds = []
    search_pass = navigate._navigate_pass

    def spy(*args, **kwargs):
        greeds.append((args[4].heading is not None, kwargs["greed"]))
        return search_pass(*args, **kwargs)

    monkeypatch.setattr(navigate, "_navigate_pass", spy)
    assert STEP_SEARCH_OPTIONS["pose_greed"] != 2.0  # the default greed, so the check below can tell them apart
    # A landmark (a position leg) first, then the pose: each leg's passes use its own inflation.
    mg.synthesize(graph, mg.NavigationQuery(3.0, 3.0, heading=math.pi / 2, via=((1.0, 2.0),)), motion=False,
                  **STEP_SEARCH_OPTIONS)
    assert {heading for heading, _ in greeds} == {False, True}
    assert all(greed == (STEP_SEARCH_OPTIONS["pose_greed"] if heading else 2.0) for heading, greed in greeds)
    # Without pose_greed a pose leg keeps greed.
    greeds.clear()
    mg.synthesize(graph, mg.NavigationQuery(3.0, 3.0, heading=math.pi / 2), motion=False, greed=1.5)
    assert greeds and {greed for _, greed in greeds} == {1.5}
    with pytest.raises(UsageError, match="pose_greed"):
        mg.synthesize(graph, mg.NavigationQuery(3.0, 3.0, heading=0.0), motion=False, pose_greed=0.5)


def test_heading_goal_holds_on_the_assembled_motion(graph):
    query = mg.NavigationQuery(3.0, 3.0, heading=math.pi / 2, tolerance=0.3, heading_tolerance=math.radians(15.0))
    answer = mg.synthesize(graph, query, **STEP_SEARCH_OPTIONS)
    assert answer.reached
    root = graph.clips[0].root_joint
    heading, _ = mg.heading_and_tilt(answer.local_rotations[-1, root])
    assert abs(math.remainder(float(heading) - math.pi / 2, 2 * math.pi)) <= math.radians(15.0)
    end = answer.local_translations[-1, root]
    assert math.hypot(end[0] - 3.0, end[2] - 3.0) <= 0.3


# ---------------------------------------------------------------------------
# Landmarks and obstacles


def test_via_points_are_met_in_order(graph):
    via = ((2.0, 3.0), (-2.0, 5.0))
    query = mg.NavigationQuery(0.0, 8.0, via=via, tolerance=0.3)
    answer = mg.synthesize(graph, query, **STEP_SEARCH_OPTIONS)
    assert answer.reached and [leg.reached for leg in answer.legs] == [True, True, True]
    path = _root_path(graph, answer)
    after = 0
    for x, z in via:
        # A frame-by-frame root passes within the tolerance (and a little for the frame spacing) of each landmark, in order.
        near = np.flatnonzero(np.hypot(path[after:, 0] - x, path[after:, 1] - z) <= 0.3 + 0.03)
        assert near.size, f"landmark {(x, z)} missed after frame {after}"
        after += int(near[0])
    assert math.hypot(path[-1, 0], path[-1, 1] - 8.0) <= 0.3


@pytest.mark.parametrize("circles, polygons, goal", [
    ([[0.0, 3.0, 0.8]], [[[-3.0, 5.0], [1.0, 5.0], [1.0, 5.6], [-3.0, 5.6]]], (0.0, 7.0)),
    ([[0.3, 2.5, 0.6], [0.4, 5.0, 0.5]], [], (0.5, 6.5)),
    ([], [[[-2.5, 3.0], [2.5, 3.0], [2.5, 3.5], [-2.5, 3.5]]], (-1.0, 6.0)),
])
def test_obstacles_are_never_entered(graph, circles, polygons, goal):
    radius = footprint_radius(graph.clips)
    floor = FloorPlan(np.array(circles, dtype=float).reshape(-1, 3), tuple(np.array(polygon) for polygon in polygons), radius)
    landmarks = plan_route(floor, (0.0, 0.0), goal)
    query = mg.NavigationQuery(goal[0], goal[1], via=tuple(map(tuple, landmarks[:-1])), obstacles=floor)
    answer = mg.synthesize(graph, query, **STEP_SEARCH_OPTIONS)
    assert answer.reached
    path = _root_path(graph, answer)
    # The synthesised root, frame to frame with the segments between frames, stays out of the inflated shapes.
    clearance = floor.segment_clearance(path[:-1], path[1:])
    assert float(clearance.min()) >= radius
    # Without the floor plan the same search walks straight through (the test can fail).
    straight = mg.synthesize(graph, mg.NavigationQuery(goal[0], goal[1]), **STEP_SEARCH_OPTIONS)
    straight_path = _root_path(graph, straight)
    assert float(floor.segment_clearance(straight_path[:-1], straight_path[1:]).min()) < radius


# ---------------------------------------------------------------------------
# Styles


def _off_style_seconds(graph, answer, style) -> float:
    styles = edge_styles(graph)
    total = 0.0
    for position, index in enumerate(answer.path):
        last = position == len(answer.path) - 1
        played = graph.edges[index].duration if not last or answer.stop_time is None else answer.stop_time
        total += played if styles[index] != style else 0.0
    return total


def test_navigation_keeps_to_its_style(graph):
    styles = edge_styles(graph)
    start = int(graph.edges[int(np.flatnonzero((styles == "calm") & (graph.edge_kinds == "clip"))[0])].source)
    goals = [(3.0, 4.0), (-3.0, 5.0), (0.0, 7.0)]
    off_free, off_styled = [], []
    for x, z in goals:
        free = mg.synthesize(graph, mg.NavigationQuery(x, z), start_node=start, motion=False, **STEP_SEARCH_OPTIONS)
        styled = mg.synthesize(graph, mg.NavigationQuery(x, z, style="calm"), start_node=start, motion=False, **STEP_SEARCH_OPTIONS)
        assert styled.reached
        assert styled.off_style_seconds == pytest.approx(_off_style_seconds(graph, styled, "calm"), abs=1e-9)
        off_free.append(_off_style_seconds(graph, free, "calm"))
        off_styled.append(styled.off_style_seconds)
    assert sum(off_styled) <= 0.5
    assert sum(off_styled) <= sum(off_free)


def test_unknown_style_is_refused(graph):
    with pytest.raises(UsageError, match="calm"):
        mg.synthesize(graph, mg.NavigationQuery(1.0, 1.0, style="angry"))


# ---------------------------------------------------------------------------
# Time bounds


def test_an_unreachable_goal_costs_bounded_time(graph):
    # The bound on a query's time is its expansion budget (counted, so the test does not depend on the machine's
    # load). 100 km: beyond what the budget can walk (a straight cyclic walk covers 500 m easily).
    budget = 4000
    answer = mg.synthesize(graph, mg.NavigationQuery(0.0, 1e5), motion=False, budget=budget, **STEP_SEARCH_OPTIONS)
    assert not answer.reached and answer.expansions <= budget and answer.budget_hit
    assert DEFAULT_BUDGET >= budget
    # A goal walled in: the search spends at most its budget, then answers with the best clear path.
    walls = (np.array([[-2.0, 6.0], [2.0, 6.0], [2.0, 6.3], [-2.0, 6.3]]),
             np.array([[-2.0, 8.0], [2.0, 8.0], [2.0, 8.3], [-2.0, 8.3]]),
             np.array([[-2.0, 6.0], [-1.7, 6.0], [-1.7, 8.3], [-2.0, 8.3]]),
             np.array([[1.7, 6.0], [2.0, 6.0], [2.0, 8.3], [1.7, 8.3]]))
    floor = FloorPlan(np.zeros((0, 3)), walls, 0.3)
    answer = mg.synthesize(graph, mg.NavigationQuery(0.0, 7.2, obstacles=floor), budget=budget, **STEP_SEARCH_OPTIONS)
    assert not answer.reached and answer.expansions <= budget
    path = _root_path(graph, answer)
    assert float(floor.segment_clearance(path[:-1], path[1:]).min()) >= 0.3


def test_style_reach_per_style(graph):
    from vrz_cli.graph.evaluate import style_reach

    axis = np.linspace(-3.0, 3.0, 3)
    rows = style_reach(graph, axis, tolerance=0.3, **STEP_SEARCH_OPTIONS)
    assert [row.style for row in rows] == ["brisk", "calm"]
    for row in rows:
        assert row.goals == 9 and 0 <= row.reached <= 9
        assert row.area_m2 == pytest.approx(row.reached / 9 * 36.0)
        assert row.query_median_ms <= row.query_p99_ms
        assert row.style in edge_styles(graph)[list(graph.out_edges[row.start_node])].tolist()
    # Each style's goals count only when reached without a second off it: the start goal at least.
    assert all(row.reached >= 1 for row in rows)
