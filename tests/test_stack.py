"""The whole stack on the small course (boss_tutorial.sim.stack): checked on its log.

Oracles: the scripted cars' and obstacles' true geometry (recomputed here from the
scenario, not from the stack), a brute-force point-sampling footprint overlap test, the
executive's own transition table, and a second run for determinism.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from oracles import box, ego_box, inside, samples
from boss_tutorial.behavior.executive import GOAL_KINDS, TRANSITIONS, Action, State
from boss_tutorial.behavior.recovery import ROAD_LEVELS
from boss_tutorial.sim.stack import StackParams, run_stack, small_scenario

T_LIMIT = 70.0


@pytest.fixture(scope="module")
def run():
    return run_stack(small_scenario(), t_max=T_LIMIT)


@pytest.fixture(scope="module")
def blocked_run():
    # perfect perception: the ladder's timing is the subject here, not the tracker's
    sc = replace(small_scenario("road", checkpoints=[3]), start_lane="2.1", start_station=50.0)
    return run_stack(sc, t_max=30.0, params=StackParams(perception="perfect"))


# --------------------------------------------------------------------------- oracles
def _overlap(p, q):
    return bool(inside(samples(p), q).any() or inside(samples(q), p).any())


def _car_box(sc, car, t):
    u, _ = car.station(t, sc.geo)
    x, y, th = sc.geo.pose(car.approach, u)
    return box(x + sc.center[0], y + sc.center[1], th, sc.geo.car_length, sc.geo.car_width)


def _poses_between(run):
    """Boss's poses at every cycle and half-way between cycles."""
    out = []
    for a, b in zip(run.log, run.log[1:]):
        out.append((a.time, np.array(a.ego[:3])))
        mid = (np.array(a.ego[:3]) + np.array(b.ego[:3])) / 2
        mid[2] = a.ego[2] + ((b.ego[2] - a.ego[2] + math.pi) % (2 * math.pi) - math.pi) / 2
        out.append(((a.time + b.time) / 2, mid))
    return out


# --------------------------------------------------------------------------- the scripted run
def test_reaches_every_checkpoint_in_order_within_the_time_limit(run):
    assert run.finished and run.reason == "mission complete"
    reached = [e for _, e in run.events if e.startswith("checkpoint")]
    assert [e.split()[1] for e in reached] == ["1", "2", "3"]
    assert run.log[-1].time < 60.0
    assert run.planner.done


def test_no_layer_failed_and_no_recovery_was_needed(run):
    assert all(not r.failures for r in run.log)
    assert all(r.state != State.ERROR_RECOVERY.value for r in run.log)
    assert not any("COLLISION" in e for _, e in run.events)


def test_boss_never_overlaps_the_obstacle_or_the_other_car(run):
    sc = run.scenario
    obstacles = [ob.polygon().vertices for ob in sc.obstacles]
    for t, pose in _poses_between(run):
        ego = ego_box(pose)
        for ob in obstacles:
            assert not _overlap(ego, ob), f"overlaps the obstacle at t = {t}"
        for car in sc.cars:
            assert not _overlap(ego, _car_box(sc, car, t)), f"overlaps the car at t = {t}"


def test_the_overlap_oracle_itself_detects_an_overlap():
    a = box(0.0, 0.0, 0.0, 4.0, 2.0)
    assert _overlap(a, box(3.0, 0.5, 0.3, 4.0, 2.0))
    assert not _overlap(a, box(5.0, 0.0, 0.0, 4.0, 2.0))


def test_waits_at_the_stop_line_while_the_other_car_has_precedence(run):
    sc = run.scenario
    car = sc.cars[0]
    times = {s: [r.time for r in run.log if r.state == s.value]
             for s in (State.STOP, State.WAIT_PRECEDENCE, State.PROCEED)}
    t_stop, t_go = times[State.STOP][0], times[State.PROCEED][0]
    # the car was at its line first
    assert car.arrive + sc.geo.approach_time < t_stop
    # Boss stood still at its stop line from the stop until it proceeded
    standing = [r for r in run.log if t_stop < r.time < t_go]
    assert standing and all(r.ego[4] == 0.0 for r in standing)
    assert len({(round(r.ego[0], 6), round(r.ego[1], 6)) for r in standing}) == 1
    front_y = standing[0].ego[1] + 4.1
    assert sc.center[1] - sc.geo.lane_width - 1.0 < front_y < sc.center[1] - sc.geo.lane_width
    # it waited for precedence while the car stood at its line, and went after the car
    # had left its polygon (rear past the stop line, u - L/2 > 0) and the box
    assert any(car.arrive < t < car.depart for t in times[State.WAIT_PRECEDENCE])
    u_go, _ = car.station(t_go, sc.geo)
    assert u_go - sc.geo.car_length / 2 > 2 * sc.geo.lane_width
    assert t_go > car.depart


def test_blocked_lane_is_reported_and_boss_changes_lanes_around_it(run):
    sc = run.scenario
    ob = sc.obstacles[0]
    events = run.events
    t_block = next(t for t, e in events if "blocks lane 2.1" in e)
    t_change = next(t for t, e in events if "-> ROAD.LANE_CHANGE" in e)
    assert t_change == t_block
    # reported before Boss got close, and the route then changes lanes
    at = next(r for r in run.log if r.time == t_block)
    assert ob.y - at.ego[1] > 40.0
    kinds = [run.planner.graph.edges[a, b]["kind"] for a, b in zip(at.route, at.route[1:])]
    assert "lane_change" in kinds
    beside = [r for r in run.log if abs(r.ego[1] + 1.55 - ob.y) < ob.length / 2 + 3.0]
    assert beside and all(r.lane == "2.2" for r in beside)
    assert all(r.ego[0] < ob.x - 2.0 for r in beside)
    # back in lane 2.1 for the last checkpoint
    assert run.log[-1].lane == "2.1"


def test_every_cycle_has_a_valid_state_and_action(run, blocked_run):
    for r_ in (run, blocked_run):
        for r in r_.log:
            assert r.state in {s.value for s in State}
            assert isinstance(r.action, Action)
            assert r.action.goal.kind in GOAL_KINDS
            assert r.action.speed_cap >= 0 and r.action.planner in ("on_road", "lattice")
            assert r.status in ("OK", "SLOW", "BLOCKED", "HOLD")
        for _, a, b, _ in r_.executive.log:
            assert b in TRANSITIONS[a]


def test_two_runs_give_the_same_log(run):
    again = run_stack(small_scenario(), t_max=T_LIMIT)
    assert [r.summary() for r in again.log] == [r.summary() for r in run.log]


# --------------------------------------------------------------------------- never gives up
def test_blocked_road_error_recovery_takes_over_and_the_log_says_why(blocked_run):
    log = blocked_run.log
    assert not blocked_run.finished and "time limit" in blocked_run.reason
    assert any(r.state == State.ERROR_RECOVERY.value for r in log)
    failures = [f for r in log for f in r.failures]
    assert failures and all(layer in ("motion", "mission", "behavior") for layer, _ in failures)
    assert all(why for _, why in failures)
    levels = [r.action.recovery.level for r in log if r.action.recovery is not None]
    assert max(levels) >= 6                   # reached the U-turn level
    assert any("error recovery reported a blockage" in e for _, e in blocked_run.events)
    # the ladder cycles: within one episode it wraps from the last level back to level 1
    recs = [r.action.recovery for r in log if r.action.recovery is not None]
    assert any(a.cycle >= 1 and a.level == 1 for a in recs)
    sc = blocked_run.scenario
    barrier = sc.obstacles[0].polygon().vertices
    assert all(not _overlap(ego_box(p), barrier) for _, p in _poses_between(blocked_run))



def test_reaching_a_recovery_goal_keeps_the_escalation_level(blocked_run):
    """Regression: backing up to its recovery goal and driving on must not start the ladder
    over; the next failure escalates (only 10 m of progress along the route resets it)."""
    log = blocked_run.log
    drive_on = [t for t, e in blocked_run.events if "recovery goal reached" in e]
    assert drive_on
    for t in drive_on:
        before = [r.action.recovery for r in log if r.time <= t and r.action.recovery]
        after = [r.action.recovery for r in log if r.time > t and r.action.recovery]
        if after:
            assert after[0].attempt == before[-1].attempt + 1
            assert after[0].level == before[-1].level % len(ROAD_LEVELS) + 1

def test_bad_input_is_rejected():
    with pytest.raises(ValueError, match="t_max"):
        run_stack(small_scenario(), t_max=0.0)
    with pytest.raises(ValueError, match="obstacle"):
        small_scenario("wall")


def test_boss_stops_with_its_front_bumper_half_a_metre_before_the_first_stop_line():
    # the on-road planner's reference is a rounded stretch of the chain; its stop must keep
    # its distance before the chain's end (it had moved to the stretch's end, and Boss
    # stood with its front bumper on the line)
    from boss_tutorial.sim.final_event import final_event_scenario
    from boss_tutorial.sim.stack import Stack
    from boss_tutorial.world.tracks import Lane

    stack = Stack(final_event_scenario(short=True))
    while stack.time < 45.0 and stack.executive.state != State.STOP:
        stack.step()
    assert stack.executive.state == State.STOP and stack.lane_id == "2.1"
    net = stack.net
    ids = [w.id for w in net.lanes["2.1"].waypoints]
    line = Lane([net.xy(w) for w in ids])
    front = stack.vehicle.length_m - stack.vehicle.rear_overhang_m
    x, y, th = stack.ego.x, stack.ego.y, stack.ego.theta
    s_front, _ = line.project(x + front * math.cos(th), y + front * math.sin(th))
    s_line = float(line.s[ids.index("2.1.4")])                # the stop line
    assert s_line - s_front == pytest.approx(0.5, abs=0.15)
