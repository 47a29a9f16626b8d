"""A blocked road ends (issue 10): Boss reports it, turns around and completes the mission.

The scenario (:func:`boss_tutorial.sim.scenario.blocked_road_scenario`): a barrier across
both lanes of the South Road, checkpoints on both sides of it, and a loop (the Back Road)
as the only other way. Oracles: the barrier's true polygon with a brute-force
point-sampling overlap test (from test_stack), the planning graph's edge kinds, and a
scalar re-computation of the world model's lane-blockage test.
"""

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from boss_tutorial.behavior.executive import State
from boss_tutorial.sim.scenario import BLOCKED_COURSE, blocked_road_scenario
from boss_tutorial.sim.stack import Stack, run_stack
from boss_tutorial.world.evidence import fill_polygon as _fill
from boss_tutorial.world.evidence import project_many as _project_many
from boss_tutorial.world.inflation import Box
from boss_tutorial.world.tracks import Lane
from oracles import ego_box
from test_stack import _overlap, _poses_between

T_LIMIT = 100.0


@pytest.fixture(scope="module")
def run():
    return run_stack(blocked_road_scenario(), t_max=T_LIMIT)


def test_the_mission_completes_through_every_checkpoint_in_order(run):
    assert run.finished and run.reason == "mission complete", run.reason
    reached = [e.split()[1] for _, e in run.events if e.startswith("checkpoint")]
    assert reached == ["1", "2", "3"]
    assert run.log[-1].time < 90.0


def test_the_blockage_is_reported_then_boss_turns_around_and_takes_the_loop(run):
    G = run.planner.graph
    t_block = next(t for t, e in run.events if "blocks lane 1.1" in e)
    t_uturn = next(t for t, e in run.events if "-> U_TURN" in e)
    assert t_block <= t_uturn
    # the route at the U-turn turns around: a U-turn edge from lane 1.1 to lane 1.2
    at = next(r for r in run.log if r.time == t_uturn)
    kinds = [(G.edges[a, b]["kind"], a, b) for a, b in zip(at.route, at.route[1:])]
    assert any(k == "uturn" and a.startswith("1.1.") and b.startswith("1.2.")
               for k, a, b in kinds)
    # checkpoint 1 (south of the barrier) was reached before turning around
    t_cp1 = next(t for t, e in run.events if e.startswith("checkpoint 1"))
    assert t_cp1 <= t_uturn
    lanes = [r.lane for r in run.log]
    order = [lane for i, lane in enumerate(lanes) if i == 0 or lane != lanes[i - 1]]
    assert order == ["1.1", "1.2", "5.2", "3.1", "2.1"]
    # the four-way stop on the way: a full stop, then proceed
    states = {r.state for r in run.log}
    assert {State.U_TURN.value, State.STOP.value, State.PROCEED.value} <= states


def test_error_recovery_is_short_and_the_ladder_never_wraps(run):
    n_rec = sum(r.state == State.ERROR_RECOVERY.value for r in run.log)
    assert n_rec <= 4
    assert all(r.action.recovery.cycle == 0 for r in run.log if r.action.recovery)


def test_boss_never_touches_the_barrier(run):
    barrier = run.scenario.obstacles[0].polygon().vertices
    for t, pose in _poses_between(run):
        assert not _overlap(ego_box(pose), barrier), f"overlaps the barrier at t = {t}"
    assert not any("COLLISION" in e for _, e in run.events)


def test_bad_barrier_position_is_rejected():
    with pytest.raises(ValueError, match="barrier_y"):
        blocked_road_scenario(barrier_y=10.0)
    with pytest.raises(ValueError, match="barrier_y"):
        blocked_road_scenario(barrier_y=float("nan"))


# --------------------------------------------------------------------------- the world model
@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.floats(-30, 30), st.floats(-30, 30)), min_size=2, max_size=6,
                unique=True),
       st.lists(st.tuples(st.floats(-40, 40), st.floats(-40, 40)), min_size=1, max_size=20))
def test_project_many_agrees_with_lane_project(points, queries):
    pts = np.array(points)
    if np.any(np.hypot(*np.diff(pts, axis=0).T) < 1e-3):
        return
    lane = Lane(pts)
    q = np.array(queries)
    s, d = _project_many(lane, q)
    for (x, y), si, di in zip(q, s, d):
        s1, d1 = lane.project(x, y)
        assert abs(abs(di) - abs(d1)) < 1e-6
        if abs(d1) > 1e-6:         # at a tie between two segments either foot is nearest
            assert abs(si - s1) < 1e-6 or abs(abs(di) - abs(d1)) < 1e-9


_STACK = {}


def _blocked_stack():
    if "stack" not in _STACK:
        _STACK["stack"] = Stack(blocked_road_scenario())
    return _STACK["stack"]


def _oracle_blocked_lanes(stack, poly, need):
    """Lanes the polygon leaves less than ``need`` metres free in: each lane's strip
    sampled on a 0.2 m grid of the polygon, scalar projections."""
    h = stack.W / 2
    out = set()
    for lid, lane in stack.lanes.items():
        ds = []
        for x, y in _fill(poly, 0.2):
            s, d = lane.project(float(x), float(y))
            if 1e-6 < s < lane.length - 1e-6 and abs(d) <= h:
                ds.append(d)
        if ds and max(h - max(ds), min(ds) + h) < need:
            out.add(lid)
    return out


@settings(max_examples=25, deadline=None)
@given(st.floats(-60.0, 40.0), st.floats(-100.0, 100.0), st.floats(0.0, math.pi),
       st.floats(0.5, 3.0), st.floats(0.5, 10.0))
def test_lane_blockage_matches_a_brute_force_check(x, y, theta, length, width):
    """Regression: on a curved lane the world model projected an obstacle's corners
    with the lane continued straight past its ends and reported the whole Back Road
    blocked by a barrier on the South Road."""
    stack = _blocked_stack()
    poly = Box(x, y, theta, length, width).polygon().vertices
    stack.obstacle_polys.append(poly)
    try:
        i = len(stack.obstacle_polys) - 1
        got = {lid for lid, *_ in stack._lanes_blocked_by(i)}
    finally:
        stack.obstacle_polys.pop()
        stack._blocking.pop(len(stack.obstacle_polys), None)
    need = stack.vehicle.width_m + 2 * stack.onroad_params.static_margin_m
    want = _oracle_blocked_lanes(stack, poly, need)
    # the 0.25 m and 0.2 m samplings may disagree on a sliver at a strip's edge only
    assert got <= want | _oracle_blocked_lanes(stack, poly, need + 0.3)
    assert want <= got | (want - _oracle_blocked_lanes(stack, poly, need - 0.3))


def test_the_barrier_blocks_the_south_road_only():
    stack = _blocked_stack()
    assert {lid for lid, *_ in stack._lanes_blocked_by(0)} == {"1.1", "1.2"}
    assert BLOCKED_COURSE["back_road"]


def test_route_starts_behind_boss_when_its_edge_is_blocked():
    """Regression (issue 10): standing before a blockage on the edge into the next
    waypoint, the mission planner routed from that waypoint, past the blockage, and
    never offered the U-turn. A fresh stack (no obstacle seen), Boss placed on lane 1.1
    half-way between 1.1.3 and 1.1.4, and edge 1.1.3 -> 1.1.4 reported blocked."""
    stack = Stack(blocked_road_scenario())
    stack.obstacle_polys, stack.sc = [], replace(stack.sc, obstacles=[])
    stack.planner.arrive(stack.planner.checkpoint_node(0))          # checkpoint 1 done
    lane = stack.lanes["1.1"]
    s_mid = (lane.s[2] + lane.s[3]) / 2
    x, y, th = (float(v) for v in lane.pose_at(s_mid))
    stack.ego = replace(stack.ego, x=x, y=y, theta=th)
    stack.planner.report_blockage("1.1.3", "1.1.4", 0.0)
    stack.reported.add(("1.1.3", "1.1.4"))
    events, failures = [], []
    node = stack._mission(s_mid, events, failures)
    assert node == "1.1.4" and not failures
    assert stack.route[0] == "1.1.3"                 # routed from behind Boss
    G = stack.planner.graph
    assert G.edges[stack.route[0], stack.route[1]]["kind"] == "uturn"
    pref, u_turn = stack._preferred_lane(node)
    assert u_turn


def test_localisation_follows_a_k_turn_into_the_opposite_lane():
    """Regression: after a K-turn Boss stayed 'in' lane 1.1 heading south, and the
    on-road planner was BLOCKED ever after."""
    stack = Stack(blocked_road_scenario())
    opp = stack.lanes["1.2"]
    s = opp.length / 2
    x, y, th = (float(v) for v in opp.pose_at(s))
    stack.ego = replace(stack.ego, x=x, y=y, theta=th)
    events = []
    stack._localise(events)
    assert stack.lane_id == "1.1"                    # no K-turn under way: no switch
    stack.uturn_target = "1.2"
    stack._localise(events)
    assert stack.lane_id == "1.2" and stack.uturn_target is None
    assert any("U-turn from 1.1" in e for e in events)
