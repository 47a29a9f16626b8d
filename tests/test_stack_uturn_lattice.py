"""A U-turn the K-turn cannot do: error recovery turns Boss round on the lattice.

The scenario: :func:`boss_tutorial.sim.scenario.blocked_road_scenario` with a car parked
in lane 1.2 (``parked_y=-40.5``), beside where Boss stops before the barrier. The K-turn
(:func:`boss_tutorial.motion.onroad.plan_uturn`) has no room there and is BLOCKED; the
executive's U_TURN recovery levels give the lattice planner turned-round goals in lane
1.2, and its multi-point turn (with reverse primitives) takes Boss round behind the car.

Before this, the U_TURN state recovered with the ZONE ladder, whose goals all lay 15 m
straight ahead (in the barrier): Boss stood still and cycled through the three ZONE
levels some sixty times until the time ran out, checkpoint 2 never reached.

Oracles: the obstacles' true polygons against Boss's footprint by brute-force point
sampling (tests/oracles.py), at every pose of the path Boss drove; lane geometry by
scalar projection.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from boss_tutorial.behavior.executive import (
    Action,
    BehavioralExecutive,
    Goal,
    Observation,
    State,
)
from boss_tutorial.behavior.recovery import UTURN_LEVELS, RecoveryAction
from boss_tutorial.motion.onroad import EgoState
from boss_tutorial.sim.drive import TURN_STATIONS
from boss_tutorial.sim.scenario import blocked_road_scenario
from boss_tutorial.sim.stack import Stack, StackParams, run_stack
from oracles import ego_box
from test_stack import _overlap

T_LIMIT = 100.0
PARKED_Y = -40.5
STOP_POSE = (26.18, -8.72, math.pi / 2)     # where Boss stands before the barrier


@pytest.fixture(scope="module")
def run():
    return run_stack(blocked_road_scenario(parked_y=PARKED_Y), t_max=T_LIMIT)


def _wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def _driven_poses(run):
    """Every pose Boss passed through: the cycle poses, and for a lattice manoeuvre every
    pose of the committed path between one cycle's pose and the next."""
    out = []
    for a, b in zip(run.log, run.log[1:]):
        out.append(np.array(a.ego[:3]))
        if a.motion in ("lattice", "uturn") and len(a.trajectory) > 1:
            path = a.trajectory
            same = lambda p, q: np.allclose(p, q[:3], atol=1e-9)   # noqa: E731
            i0 = next((i for i, p in enumerate(path) if same(p, a.ego)), None)
            if i0 is None:
                continue
            i1 = next((j for j in range(i0, len(path)) if same(path[j], b.ego)), None)
            out.extend(path[i0:(i1 or i0) + 1])
    return out


# --------------------------------------------------------------------------- the run
def test_the_k_turn_is_blocked_and_the_lattice_turns_boss_round(run):
    ev = [e for _, e in run.events]
    assert any(e.startswith("behavior: U_TURN -> ERROR_RECOVERY (planner BLOCKED") for e in ev)
    assert any(e.startswith("U-turn on the lattice into lane 1.2") for e in ev)
    assert "now in lane 1.2 (U-turn from 1.1)" in ev
    assert any("U-turn done by the lattice planner" in e for e in ev)
    k_turn = [r for r in run.log if r.motion == "uturn"]
    assert k_turn and all(r.status == "BLOCKED" for r in k_turn)


def test_boss_then_drives_the_opposite_lane_its_way(run):
    t_done = next(t for t, e in run.events if "U-turn done by the lattice planner" in e)
    lane = run.scenario.network.lanes["1.2"]
    from boss_tutorial.world.tracks import Lane
    centre = Lane([w.xy for w in lane.waypoints])
    after = [r for r in run.log if r.time >= t_done and r.lane == "1.2"]
    assert len(after) >= 4
    for r in after:
        s, d = centre.project(r.ego[0], r.ego[1])
        assert abs(_wrap(r.ego[2] - float(centre.heading_at(s)))) < 0.35, r.time
        assert abs(d) < 1.0, r.time
        assert r.state == State.LANE_KEEP.value
    lanes = [r.lane for r in run.log]
    order = [ln for i, ln in enumerate(lanes) if i == 0 or ln != lanes[i - 1]]
    assert order == ["1.1", "1.2", "5.2", "3.1", "2.1"]


def test_every_checkpoint_is_reached_in_the_time_budget(run):
    assert run.finished and run.reason == "mission complete", run.reason
    assert [c for c, _, _ in run.checkpoints_reached] == [1, 2, 3]
    assert run.log[-1].time < 95.0


def test_recovery_is_one_short_episode_that_never_wraps(run):
    recs = [r.action.recovery for r in run.log if r.action.recovery is not None]
    turning = [a for a in recs if a.context == "U_TURN"]
    assert turning and max(a.attempt for a in turning) <= 3
    assert all(a.cycle == 0 for a in recs)


def test_boss_never_touches_an_obstacle(run):
    polys = [ob.polygon().vertices for ob in run.scenario.obstacles]
    poses = _driven_poses(run)
    assert len(poses) > len(run.log)          # the lattice path's poses are in
    for pose in poses:
        for k, poly in enumerate(polys):
            assert not _overlap(ego_box(pose), poly), f"obstacle {k} at {pose}"
    assert not any("COLLISION" in e for _, e in run.events)


# --------------------------------------------------------------------------- the glue
_STACKS = {}


def _stack():
    """A stack with perfect perception, Boss standing where the K-turn is impossible."""
    if "s" not in _STACKS:
        _STACKS["s"] = Stack(blocked_road_scenario(parked_y=PARKED_Y),
                             StackParams(perception="perfect"))
    stack = _STACKS["s"]
    stack.ego, stack.lane_id = EgoState(*STOP_POSE, 0.0, 0.0), "1.1"
    stack.committed, stack.uturn_target, stack.blocked_spans = None, None, {}
    return stack


def _recovery_action(context, level, cycle=0):
    from boss_tutorial.behavior.recovery import LEVEL_TABLES
    spec = LEVEL_TABLES[context][level - 1]
    rec = RecoveryAction(context, level, cycle, cycle * len(LEVEL_TABLES[context]) + level,
                         spec, None)
    return Action(time=0.0, state=State.ERROR_RECOVERY, speed_cap=2.0, planner="lattice",
                  goal=Goal("recovery", 0, None, spec.goal), recovery=rec)


def test_road_level_6_tries_the_k_turn_then_the_lattice():
    """Regression: at ROAD recovery level 6 a K-turn with no room was BLOCKED and the
    ladder went on to level 7, whose goals lie ahead (in the barrier)."""
    stack = _stack()
    cm = stack._costmap_window(stack._visible())
    events, failures = [], []
    kind, status, why, _, _ = stack._motion(_recovery_action("ROAD", 6), 35.0, [], cm,
                                            failures, events)
    assert (kind, status) == ("lattice", "OK"), why
    assert events[0].startswith("K-turn BLOCKED") and "lattice" in events[0]
    assert stack.uturn_target == "1.2"
    end = stack.committed[1][-1]
    assert abs(_wrap(end[2] + math.pi / 2)) < 0.2     # facing south, along lane 1.2


def test_the_u_turn_state_reports_a_failed_k_turn_as_blocked():
    """The U_TURN state itself does not switch planners: BLOCKED goes to the executive,
    whose U_TURN ladder then asks for turned-round goals (and the log says so)."""
    stack = _stack()
    act = Action(time=0.0, state=State.U_TURN, speed_cap=2.0, planner="lattice",
                 goal=Goal("u_turn", None, None, "turn around"))
    cm = stack._costmap_window(stack._visible())
    kind, status, why, _, _ = stack._motion(act, 35.0, [], cm, [], [])
    assert (kind, status) == ("uturn", "BLOCKED") and "K-turn" in why
    assert stack.uturn_target is None


@settings(max_examples=40, deadline=None)
@given(st.floats(5.0, 70.0), st.floats(-0.8, 0.8), st.floats(-0.4, 0.4),
       st.integers(1, len(UTURN_LEVELS)), st.integers(0, 3),
       st.none() | st.tuples(st.floats(0.0, 80.0), st.floats(0.5, 10.0)))
def test_every_u_turn_recovery_level_asks_for_turned_round_goals(s, d, dth, level, cycle,
                                                                  span):
    """Property: wherever Boss stands in lane 1.1 and at every U_TURN level of every
    cycle, the lattice gets goals on lane 1.2's centre-line facing along it, at the
    level's stations about the point abeam of Boss (the ZONE ladder gave a pose ahead);
    levels 1 and 2 leave out exactly the goals with a blockage seen at or ahead of them
    in lane 1.2, level 3 none."""
    stack = _stack()
    x, y, th = (float(v) for v in stack.lanes["1.1"].pose_at(s))
    stack.ego = EgoState(x - d, y, th + dth, 0.0, 0.0)    # lane 1.1 runs north (+y)
    stack.blocked_spans = {} if span is None else {"1.2": [(span[0], span[0] + span[1])]}
    goal, why = stack._lattice_goal(_recovery_action("U_TURN", level, cycle), s)
    assert goal is not None and goal[0] == "turn" and goal[1] == "1.2", why
    opp = stack.lanes["1.2"]
    s0, _ = opp.project(stack.ego.x, stack.ego.y)
    rows = TURN_STATIONS.get(level) or TURN_STATIONS[1] + TURN_STATIONS[2]
    want = [ds for ds in rows if 0.0 <= s0 + ds <= opp.length]
    if span is not None and level < 3:            # the span ends at or past the goal
        want = [ds for ds in want if span[0] + span[1] < s0 + ds]
    assert len(goal[2]) == len(want)
    assert goal[2] or (span is not None and level < 3)
    for (gx, gy, gth), ds in zip(goal[2], want):
        sg, dg = opp.project(gx, gy)
        assert abs(dg) < 1e-6 and abs(sg - (s0 + ds)) < 1e-6
        assert abs(_wrap(gth - float(opp.heading_at(sg)))) < 1e-6
        assert abs(_wrap(gth - stack.ego.theta)) > math.pi / 2    # turned round


# --------------------------------------------------------------------------- the executive
def _obs(t, route_s, **kw):
    return Observation(time=t, ego_speed=0.0, route_s=route_s, edge=("1.1.4", "1.1.5"),
                       **kw)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(["OK", "BLOCKED"]), st.floats(-15.0, 15.0)),
                min_size=1, max_size=30))
def test_u_turn_recovery_ends_only_when_turned_round(steps):
    """Property: once the K-turn failed, the U_TURN ladder keeps escalating on BLOCKED,
    is never ended by the route station's back and forth (a multi-point turn), never
    goes back to the K-turn, and ends in lane keeping when its goal is reached."""
    ex = BehavioralExecutive()
    t = 0.0
    ex.tick(_obs(t, 0.0, u_turn=True))
    assert ex.state == State.U_TURN
    t += 0.5
    a = ex.tick(_obs(t, 0.0, planner_status="BLOCKED", u_turn=True))
    assert ex.state == State.ERROR_RECOVERY and a.recovery.context == "U_TURN"
    s, n_blocked = 0.0, 1
    for status, ds in steps:
        t += 10.5                                 # long enough to count as stuck
        s += ds
        a = ex.tick(_obs(t, s, planner_status=status))
        n_blocked += status == "BLOCKED"
        assert ex.state == State.ERROR_RECOVERY
        assert a.recovery.context == "U_TURN" and a.recovery.attempt == n_blocked
        assert a.recovery.level == (n_blocked - 1) % len(UTURN_LEVELS) + 1
    a = ex.tick(_obs(t + 0.5, s, goal_reached=True))
    assert ex.state == State.LANE_KEEP and not ex.recovery.active
    assert ex.log[-1][3] == "U-turn done by the lattice planner"


def test_bad_parked_car_position_is_rejected():
    with pytest.raises(ValueError, match="parked_y"):
        blocked_road_scenario(parked_y=-20.0)          # past the barrier
    with pytest.raises(ValueError, match="parked_y"):
        blocked_road_scenario(parked_y=float("nan"))


# --------------------------------------------------------------------------- the car behind
#: Regression: with the car parked behind where Boss stops (parked_y -46 and -48 m), every
#: turned-round goal clear of it lay 10-15 m behind Boss, at the back edge of the cost-map
#: window (15 m behind him, the on-road planner's); AD* found no path to them, level 3 then
#: turned Boss round facing the car, and the mission planner ordered U-turns back and forth
#: between lanes 1.1 and 1.2 until the time ran out. A lattice turn now plans in a window
#: centred on Boss. (-40.5 m, the car beside Boss, is the module's run above.)
@pytest.mark.parametrize("parked_y, perception", [(-46.0, "tracker"), (-48.0, "perfect")])
def test_boss_turns_round_behind_a_car_parked_behind_him(parked_y, perception):
    run = run_stack(blocked_road_scenario(parked_y=parked_y), t_max=T_LIMIT,
                    params=StackParams(perception=perception))
    assert run.finished and run.reason == "mission complete", run.reason
    ev = [e for _, e in run.events]
    # one U-turn, never undone: Boss turns into lane 1.2 once and never back
    assert sum(e.startswith("U-turn on the lattice into lane") for e in ev) == 1
    assert "now in lane 1.2 (U-turn from 1.1)" in ev
    assert not any("U-turn from 1.2" in e for e in ev)
    # by a goal clear of the car (levels 1 and 2), not level 3's goals facing it
    turning = [r.action.recovery for r in run.log if r.action.recovery is not None
               and r.action.recovery.context == "U_TURN"]
    assert turning and max(a.level for a in turning) <= 2
    car = run.scenario.obstacles[1]
    lane = run.scenario.network.lanes["1.2"]
    from boss_tutorial.world.tracks import Lane
    centre = Lane([w.xy for w in lane.waypoints])
    s_car, _ = centre.project(car.x, car.y)
    t_done = next(t for t, e in run.events if "U-turn done by the lattice planner" in e)
    done = next(r for r in run.log if r.time >= t_done)
    assert centre.project(done.ego[0], done.ego[1])[0] > s_car     # turned round past it
    polys = [ob.polygon().vertices for ob in run.scenario.obstacles]
    for pose in _driven_poses(run):
        for k, poly in enumerate(polys):
            assert not _overlap(ego_box(pose), poly), f"obstacle {k} at {pose}"
    assert not any("COLLISION" in e for e in ev)


def test_a_lattice_turn_plans_in_a_window_about_boss():
    """Regression (the glue): Boss at the barrier, the car 4 m behind him in lane 1.2;
    U_TURN level 2's goals lie past the car, 10 and 15 m behind Boss, and the lattice
    reaches the first (on main it found no path: the window ended 15 m behind Boss)."""
    stack = Stack(blocked_road_scenario(parked_y=-46.0), StackParams(perception="perfect"))
    stack.ego, stack.lane_id = EgoState(*STOP_POSE, 0.0, 0.0), "1.1"
    stack.blocked_spans = {}
    stack._detect_blockages(stack._visible(), [])
    cm = stack._costmap_window(stack._visible())
    failures, events = [], []
    kind, status, why, _, _ = stack._motion(_recovery_action("U_TURN", 2), 38.0, [], cm,
                                            failures, events)
    assert (kind, status) == ("lattice", "OK"), (why, failures)
    assert stack.uturn_target == "1.2"
    end = stack.committed[1][-1]
    car = stack.sc.obstacles[1]
    assert end[1] < car.y - car.length / 2 - 1.0          # south of the car (lane 1.2 runs south)
    assert abs(_wrap(end[2] + math.pi / 2)) < 0.2          # facing along lane 1.2


@settings(max_examples=30, deadline=None)
@given(st.floats(5.0, 70.0), st.floats(-0.8, 0.8), st.floats(-0.4, 0.4))
def test_every_turned_round_goal_has_room_in_the_turn_window(s, d, dth):
    """Property (the class of the defect above): wherever Boss stands in lane 1.1, every
    turned-round goal of every level (the stations on and back along lane 1.2), with
    Boss's footprint there, lies at least 10 m inside the cost map the lattice turn
    plans in: room to manoeuvre to it, on both sides of Boss. The on-road planner's
    window (15 m behind Boss) put the goals 10-15 m back at its edge."""
    stack = _stack()
    x, y, th = (float(v) for v in stack.lanes["1.1"].pose_at(s))
    stack.ego = EgoState(x - d, y, th + dth, 0.0, 0.0)
    cm = stack._turn_costmap()
    x0, y0 = cm.origin
    x1, y1 = x0 + cm.width * cm.resolution, y0 + cm.height * cm.resolution
    goals = stack._turned_round_goals("1.2", len(UTURN_LEVELS))    # every station
    assert goals
    for g in goals:
        box = np.asarray(ego_box(g))
        assert box[:, 0].min() - x0 >= 10.0 and x1 - box[:, 0].max() >= 10.0, g
        assert box[:, 1].min() - y0 >= 10.0 and y1 - box[:, 1].max() >= 10.0, g
