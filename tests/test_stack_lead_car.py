"""A slower lead car ahead of Boss, the tracker in the loop (sim.scenario.lead_car_scenario).

Oracle: the scripted car's true pose (recomputed here from its script, not read from the
stack) against Boss's logged poses: the true bumper-to-bumper gap.
"""

import math

import pytest

from boss_tutorial.behavior.distance_keeping import FollowParams
from boss_tutorial.behavior.executive import State
from boss_tutorial.sim.stack import lead_car_scenario, run_stack


@pytest.fixture(scope="module")
def run():
    return run_stack(lead_car_scenario(), t_max=30.0)


def _true_gaps(run):
    car = run.scenario.lane_cars[0]
    out = []
    for r in run.log:
        x, y, th = car.pose(run.scenario.network, r.time)
        bx, by, bth = r.ego[:3]
        fx, fy = bx + 4.1 * math.cos(bth), by + 4.1 * math.sin(bth)   # Boss's front bumper
        # the car is ahead along Boss's heading: gap = along-track distance - half length
        along = (x - fx) * math.cos(bth) + (y - fy) * math.sin(bth)
        out.append((r.time, along - car.length / 2))
    return out


def test_boss_keeps_its_distance_behind_the_slower_car(run):
    states = [r.state for r in run.log]
    assert State.DISTANCE_KEEP.value in states
    gaps = _true_gaps(run)
    d_min = FollowParams().d_min
    # the velocity profile ends d_min behind where the lead could stop (its position bounds
    # the profile, not only its speed): with the tracker's noise the true gap never falls
    # below d_min (7.3 m at the closest here)
    assert min(g for _, g in gaps) >= d_min, min(gaps, key=lambda p: p[1])
    assert not any("COLLISION" in e for _, e in run.events)
    # the executive's lead is a track (an id of the tracker's), never the scripted car's
    assert all(tr.id != 11 for r in run.log for tr in r.tracks)


def test_boss_stops_at_its_line_and_goes_only_once_the_car_has_crossed(run):
    car = run.scenario.lane_cars[0]
    t_stop = next(r.time for r in run.log if r.state == State.STOP.value)
    t_go = next(r.time for r in run.log if r.state == State.PROCEED.value)
    assert t_stop < t_go
    # when Boss proceeds, the car is beyond the intersection box on lane 2.1
    x, y, _ = car.pose(run.scenario.network, t_go)
    assert y - run.scenario.center[1] > run.scenario.geo.lane_width + car.length / 2


def test_the_lead_survives_a_noisy_heading_and_its_gap_and_speed_are_conservative():
    # on the Final Event one filter update turned the slower car's track by 60 deg: it
    # stopped being the lead for two cycles, Boss sped up and the true gap fell to 5.35 m
    from boss_tutorial.sim.stack import Stack
    from boss_tutorial.world.tracks import Track

    stack = Stack(lead_car_scenario())
    lane = stack.lanes[stack.lane_id]
    s = 10.0
    heading = float(lane.heading_at(s + 20.0))

    def track(turn, id_=7, speed=3.0):
        x, y, _ = (float(v) for v in lane.pose_at(s + 20.0))
        return Track(id_, (x, y, heading + turn), speed=speed, observed_moving=True)

    def lead(tracks):
        return stack._observation(s, stack._next_node(s), tracks, []).lead

    front = stack.vehicle.length_m - stack.vehicle.rear_overhang_m
    first = lead([track(0.0)])
    margin = 2 * stack.p.tracker.sigma_m
    assert first.gap == pytest.approx(20.0 - 4.8 / 2 - front - margin)
    turned = lead([track(math.radians(60))])              # one noisy update
    assert turned is not None and turned.speed == pytest.approx(3.0 * 0.5)
    assert lead([track(math.pi)]) is None                 # driving towards Boss: not a lead
    stack._lead_id = None
    assert lead([track(math.radians(60), id_=8)]) is None  # a new track must face the lane
