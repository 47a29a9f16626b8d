"""Boss on the 2007 Final Event road network (sim.final_event), and the stack's parts the
Final Event needs: intersections read from the RNDF, the windowed road map, zones, passing.

Oracles: the scripted cars' true poses recomputed here from their scripts (and the trigger
times the run logged), the RNDF's own geometry (spots, stop waypoints), a brute-force
point-sampling footprint overlap test, the whole-course road map of
``motion.onroad.road_costmap`` for the windows, rasterising every pose for the collision
skip.
"""

import math
import time

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from oracles import ego_box, inside, samples
from boss_tutorial.behavior.distance_keeping import FollowParams
from boss_tutorial.behavior.executive import BehavioralExecutive, LeadVehicle, Observation
from boss_tutorial.behavior.lane_change import TrackInLane
from boss_tutorial.motion.onroad import road_costmap
from boss_tutorial.motion.onroad.checks import StaticWorld
from boss_tutorial.sim.final_event import SHORT_CHECKPOINTS, final_event_scenario
from boss_tutorial.sim.intersections import find_intersections
from boss_tutorial.sim.roadmap import RoadMap
from boss_tutorial.sim.scenario import LaneCar
from boss_tutorial.sim.stack import Stack, StackParams, run_stack
from boss_tutorial.world.costmap import CostMap
from boss_tutorial.world.evidence import EvidenceGrid
from boss_tutorial.world.inflation import Footprint, box_polygon
from boss_tutorial.world.tracks import Lane

WALL = {}


@pytest.fixture(scope="module")
def run():
    sc = final_event_scenario(short=True)
    t0 = time.perf_counter()
    r = run_stack(sc, t_max=sc.t_budget)
    WALL["short"] = time.perf_counter() - t0
    return r


# --------------------------------------------------------------------------- oracles
def _true_car(run, car, t):
    """The car's true footprint centre and heading at ``t`` from its script, or None
    before its script started."""
    t0 = run.car_clock[car.track_id]
    if t0 is None or t < t0:
        return None
    return car.pose(run.scenario.network, t, t0)


def _car(run, track_id):
    return next(c for c in run.scenario.lane_cars if c.track_id == track_id)


def _state_times(run, state):
    return [r.time for r in run.log if r.state == state]


# --------------------------------------------------------------------------- the mission
def test_the_shortened_mission_completes_within_its_budget(run):
    sc = run.scenario
    assert run.finished, run.reason
    assert run.log[-1].time + run.dt <= sc.t_budget
    print(f"\nshortened Final Event mission: {run.log[-1].time + run.dt:.1f} s simulated in "
          f"{WALL.get('short', float('nan')):.1f} s wall")


def test_its_checkpoints_are_reached_in_order_where_they_are(run):
    times = run.checkpoint_times()
    assert [c for c, _, _ in times] == list(SHORT_CHECKPOINTS)
    ts = [t for _, _, t in times]
    assert None not in ts and ts == sorted(ts) and len(set(ts)) == len(ts)
    net = run.scenario.network
    by_time = {r.time: r for r in run.log}
    for cid, wp, t in times:
        assert wp == net.checkpoints[cid]
        x, y, th = by_time[t].ego[:3]
        front = np.array([x + 4.1 * math.cos(th), y + 4.1 * math.sin(th)])
        # the front bumper is at the checkpoint (it counts once the bumper reaches it)
        assert np.hypot(*(front - net.xy(wp))) < 6.0, (cid, front, net.xy(wp))
    table = run.checkpoint_table()
    assert all(str(c) in table for c in SHORT_CHECKPOINTS)


def test_no_collision_with_any_car(run):
    cars = run.scenario.lane_cars
    for r in run.log[1:]:
        pts = samples(ego_box(r.ego))
        for car in cars:
            pose = _true_car(run, car, r.time)
            if pose is None:
                continue
            box = box_polygon(*pose, car.length, car.width)
            assert not inside(pts, box).any(), (r.time, car.track_id)
    assert not any("COLLISION" in e for _, e in run.events)


def test_the_slower_car_is_passed_by_a_lane_change_and_the_gap_never_below_d_min(run):
    """Stations along lane 30.2's centre-line (from the RNDF) of the car's and Boss's true
    positions: Boss follows it in 30.2 at d_min or more, drives beside it in 30.1 and ends
    up ahead of it (it is curved: straight-line distances would mislead)."""
    lead = _car(run, 31)
    net = run.scenario.network
    lane = Lane([w.xy for w in net.lanes["30.2"].waypoints])
    d_min = FollowParams().d_min
    behind, beside, ahead = False, False, False
    for r in run.log:
        pose = _true_car(run, lead, r.time)
        if pose is None:
            continue
        sc, dc = lane.project(*pose[:2])
        bx, by, bth = r.ego[:3]
        sb, db = lane.project(bx + 1.55 * math.cos(bth), by + 1.55 * math.sin(bth))
        if not (0.0 < sc < lane.length and abs(dc) < 1.0 and 0.0 < sb < lane.length):
            continue                                   # the car is not on 30.2 (yet)
        gap = (sc - lead.length / 2) - (sb + 2.55)      # Boss's centre +- 2.55 m
        if abs(db) < 1.5 and gap > 0:                   # behind it in its lane
            assert gap >= d_min, (r.time, gap)
            behind = True
        if abs(db) > 3.0 and abs(sb - sc) < 5.0:
            beside = beside or behind
        if gap + 5.1 + lead.length < 0:                 # Boss's rear past its front
            ahead = ahead or beside
    assert behind and beside and ahead, (behind, beside, ahead)
    reasons = [why for _, a, b, why in run.transitions() if b == "ROAD.LANE_CHANGE"]
    assert any("pass by a lane change" in why for why in reasons), reasons
    lanes = [r.lane for r in run.log]
    i = lanes.index("30.1")
    assert "30.2" in lanes[:i] and "30.2" in lanes[i:]         # out of 30.2 and back


def test_precedence_at_the_four_way_stop(run):
    """The two cars at their lines before Boss stopped leave first; Boss goes after."""
    stop = next(r for r in run.log if r.state == "INTERSECTION.STOP" and r.lane == "11.1")
    go = next(r for r in run.log if r.state == "INTERSECTION.PROCEED" and r.lane == "11.1")
    assert stop.time < go.time
    for tid in (41, 42):
        car = _car(run, tid)
        t0 = run.car_clock[tid]
        arrive, depart = t0 + car.arrival_time(), t0 + car.arrival_time() + car.wait
        assert arrive < stop.time, (tid, arrive, stop.time)          # it had precedence
        assert depart <= go.time, (tid, depart, go.time)             # and went first
    view = go.observation.intersection
    assert view.ego_line == "11.1.4"
    assert set(view.stop_lines) == {"11.1.4", "11.2.23", "14.1.11", "14.2.11"}
    # Boss waited for them: it stood at the line for several seconds
    assert go.time - stop.time >= 3.0


def test_the_zone_is_entered_parked_in_and_left_with_the_lattice_planner(run):
    order = []
    for r in run.log:
        if r.state.startswith("ZONE") and (not order or order[-1] != r.state):
            order.append(r.state)
    assert order == ["ZONE.NAVIGATE", "ZONE.PARK", "ZONE.UNPARK", "ZONE.EXIT"]
    assert all(r.motion == "lattice" for r in run.log if r.state.startswith("ZONE"))
    # parked: when checkpoint 76 is reached Boss stands in spot 68.1, front bumper at its
    # second waypoint (the RNDF's geometry), heading along the spot
    net = run.scenario.network
    cid, wp, t = run.checkpoint_times()[0]
    assert cid == 76 and wp == "68.1.2"
    r = next(r for r in run.log if r.time == t)
    a, b = (np.array(w.xy) for w in net.zones[68].spots[0].waypoints)
    th = math.atan2(*(b - a)[::-1])
    front = np.array(r.ego[:2]) + 4.1 * np.array([math.cos(r.ego[2]), math.sin(r.ego[2])])
    assert np.hypot(*(front - b)) < 0.8 and abs(math.remainder(r.ego[2] - th, 2 * math.pi)) < 0.3
    i = run.log.index(r)
    assert run.log[i - 1].state == "ZONE.PARK" and r.state == "ZONE.UNPARK"  # parked, then out
    # and it left on the exit lane, on the road again
    after = [r for r in run.log if r.time > t and r.state == "ROAD.LANE_KEEP"]
    assert after and after[0].lane == "2.1"


def test_the_oncoming_car_is_tracked_and_kept_clear_of(run):
    """Within 40 m the car is tracked once the tracker has confirmed it (within 1.5 s:
    the two close at some 15 m/s) and not lost after that but for one cycle."""
    car = _car(run, 32)
    near = []                                    # (time, seen) within 40 m
    for r in run.log:
        pose = _true_car(run, car, r.time)
        if pose is None:
            continue
        if math.dist(pose[:2], r.ego[:2]) < 40.0:
            near.append((r.time, any(math.dist(tr.pose[:2], pose[:2]) < 2.5
                                     for tr in r.tracks)))
            # it drives the other way, beside Boss: never in front of Boss in its lane
            assert math.cos(pose[2] - r.ego[2]) < -0.7
    first = next(t for t, seen in near if seen)
    assert len(near) >= 4 and first - near[0][0] <= 1.5, near
    after = [seen for t, seen in near if t >= first]
    assert sum(after) >= len(after) - 1, near


def test_the_run_is_deterministic_in_its_first_minute(run):
    again = run_stack(final_event_scenario(short=True), t_max=20.0)
    n = len(again.log) - 1                 # the last record says where the run stopped
    assert [r.summary() for r in again.log[:n]] == [r.summary() for r in run.log[:n]]


# --------------------------------------------------------------------------- intersections
def test_the_final_event_has_its_two_four_way_stops():
    xs = find_intersections(final_event_scenario(short=True).network)
    four = [x.stops for x in xs if len(x.stops) == 4]
    assert four == [("11.1.4", "11.2.23", "14.1.11", "14.2.11"),
                    ("11.1.17", "11.2.10", "12.1.24", "12.2.12")]
    for x in xs:
        for w, area in x.areas.items():       # a stop waypoint lies at its area's front
            assert np.min(np.hypot(*(area - x.areas[w].mean(axis=0)).T)) > 0
        assert len(x.box) >= 3


def _stack_at(lane, wp_before, back_m=20.0):
    """A stack with Boss ``back_m`` before waypoint ``wp_before`` on ``lane``, routed."""
    sc = final_event_scenario(short=False)
    stack = Stack(sc)
    ln = stack.lanes[lane]
    s = stack._wp_station(wp_before) - back_m
    x, y, th = ln.pose_at(s)
    from boss_tutorial.motion.onroad import EgoState
    stack.ego = EgoState(float(x), float(y), float(th), 0.0, 0.0)
    stack.lane_id = lane
    stack.planner.k = stack.planner.checkpoints.index(89 if wp_before == "11.1.17" else 20)
    node = stack._next_node(s)
    stack.route = list(stack.planner.route(node, 0.0).path)
    stack.station_now = s
    return stack


@pytest.mark.parametrize("lane, stop, others", [
    ("11.1", "11.1.4", {"11.2.23", "14.1.11", "14.2.11"}),
    ("11.1", "11.1.17", {"11.2.10", "12.1.24", "12.2.12"}),
])
def test_each_intersection_boss_approaches_has_its_own_stop_lines(lane, stop, others):
    stack = _stack_at(lane, stop)
    assert stack._stop_wp(lane) == stop
    view = stack._rndf_intersection_view([])
    assert view.ego_line == stop and set(view.stop_lines) == others | {stop}
    # a car waiting at one of the other lines is seen at that line
    x = stack._intersection_of[stop]
    w = sorted(others)[0]
    c = x.areas[w].mean(axis=0)
    from boss_tutorial.world.tracks import Track
    a, b = x.areas[w][0], x.areas[w][1]
    th = math.atan2(*(b - a)[::-1])
    tr = Track(5, (float(c[0]), float(c[1]), th), speed=0.0, length=4.0, width=1.8)
    view = stack._rndf_intersection_view([tr])
    assert [(t.track_id, t.stop_line) for t in view.tracks] == [(5, w)]


def test_a_stop_behind_boss_on_its_lane_is_not_its_next_stop():
    stack = _stack_at("11.1", "11.1.17")
    stack.station_now = stack._wp_station("11.1.4") + 10.0     # past the first stop
    assert stack._stop_wp("11.1") == "11.1.17"


# --------------------------------------------------------------------------- road map
def _course_lanes():
    return [Lane([(0.0, 0.0), (40.0, 0.0), (60.0, 25.0)]), Lane([(10.0, -20.0), (12.0, 30.0)])]


@settings(max_examples=25, deadline=None)
@given(ix=st.integers(-30, 150), iy=st.integers(-60, 80), w=st.integers(1, 90),
       h=st.integers(1, 90), tile=st.sampled_from([7, 16, 64]))
def test_a_window_of_the_road_map_equals_the_whole_course_map_inside_it(ix, iy, w, h, tile):
    lanes, W = _course_lanes(), 5.0
    whole = road_costmap(lanes, W, resolution_m=0.5, pad_m=4.0)
    rm = RoadMap(lanes, [W / 2] * len(lanes), resolution=0.5, tile=tile)
    win = rm.window(ix, iy, w, h)
    assert win.origin == (ix * 0.5, iy * 0.5) and win.cost.shape == (h, w)
    ox, oy = (int(round(v / 0.5)) for v in whole.origin)
    for j in range(h):
        for i in range(w):
            gx, gy = ix + i - ox, iy + j - oy
            if 0 <= gx < whole.width and 0 <= gy < whole.height:
                assert win.cost[j, i] == whole.cost[gy, gx], (i, j)
            else:                                  # beyond the whole map: off-road
                assert np.isinf(win.cost[j, i])


def test_the_road_map_keeps_its_tiles_and_a_zone_is_drivable():
    zone = np.array([(100.0, 100.0), (120.0, 100.0), (120.0, 130.0), (100.0, 130.0)])
    rm = RoadMap(_course_lanes(), [2.5, 2.5], [zone], resolution=0.5, tile=32)
    a = rm.window(190, 190, 60, 80).cost.copy()
    n = rm.tiles_computed
    assert np.array_equal(rm.window(190, 190, 60, 80).cost, a) and rm.tiles_computed == n
    inside = rm.window(int(110 / 0.5), int(115 / 0.5), 1, 1).cost[0, 0]
    outside = rm.window(int(125 / 0.5), int(115 / 0.5), 1, 1).cost[0, 0]
    assert inside == 1.0 and np.isinf(outside)
    with pytest.raises(ValueError, match="half_widths"):
        RoadMap(_course_lanes(), [2.5])
    with pytest.raises(ValueError, match="at least one cell"):
        rm.window(0, 0, 0, 3)


def test_an_unbounded_evidence_grid_confirms_like_a_bounded_one():
    pts = np.array([[3.2, 4.7], [103.4, -55.1]])
    big = EvidenceGrid(None, 0.5, (0.0, 0.0), confirm_s=1.0)
    small = EvidenceGrid((40, 40), 0.5, (0.0, 0.0), confirm_s=1.0)
    for t in (0.0, 0.5, 1.0):
        big.scan(t, pts)
        small.scan(t, pts)
    assert np.array_equal(small.confirmed_points(), [[3.25, 4.75]])
    assert sorted(map(tuple, big.confirmed_points())) == [(3.25, 4.75), (103.25, -55.25)]
    assert big.confirmed_window(0, 0, 40, 40).sum() == 1
    with pytest.raises(ValueError, match="unbounded"):
        big.confirmed()


# --------------------------------------------------------------------------- collision skip
def _first_hit_rasterising(world, poses, margin, skip_far=False):
    """Brute force: rasterise every pose's footprint (``skip_far``: but skip those whose
    centre is farther than the footprint's circumscribed radius from every lethal cell,
    the check's older skip, which also lets a footprint off the map pass)."""
    fp = world.footprint
    shift = fp.length / 2 - fp.rear_overhang
    r = world.costmap.resolution
    r_out = math.hypot(fp.length / 2 + margin, fp.width / 2 + margin)
    for k, (x, y, th) in enumerate(poses):
        cx, cy = x + shift * math.cos(th), y + shift * math.sin(th)
        if skip_far:
            ix, iy, inside = world.cell_of(cx, cy)
            if inside and world.distance[iy, ix] >= r_out + r * math.sqrt(2):
                continue
        box = box_polygon(cx, cy, th, fp.length + 2 * margin, fp.width + 2 * margin)
        if world.footprint_hits(box):
            return k
    return -1


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10_000), margin=st.sampled_from([0.0, 0.25, 0.5]))
def test_the_collision_skip_finds_the_same_first_collision_as_rasterising_every_pose(seed,
                                                                                     margin):
    rng = np.random.default_rng(seed)
    cost = np.ones((60, 60))
    for _ in range(rng.integers(1, 6)):
        x, y = rng.integers(0, 60, 2)
        cost[max(y - 1, 0):y + 2, max(x - 1, 0):x + 2] = np.inf
    world = StaticWorld(CostMap(cost, 0.5, (0.0, 0.0)), Footprint(5.1, 2.0, 1.0, "rear_axle"))
    # footprints well inside the map: exactly what rasterising every pose finds
    inner = np.column_stack([rng.uniform(8, 22, 40), rng.uniform(8, 22, 40),
                             rng.uniform(-math.pi, math.pi, 40)])
    assert world.first_collision(inner, margin) == _first_hit_rasterising(world, inner, margin)
    # near the map's edges: what the older skip alone finds
    edge = np.column_stack([rng.uniform(1, 29, 40), rng.uniform(1, 29, 40),
                            rng.uniform(-math.pi, math.pi, 40)])
    assert world.first_collision(edge, margin) == _first_hit_rasterising(world, edge, margin,
                                                                         skip_far=True)


# --------------------------------------------------------------------------- passing
def _obs(t, lead_speed, pass_lane=1, limit=9.0, adjacent=()):
    return Observation(time=t, ego_speed=8.0, route_s=10 * t, lane=0, speed_limit=limit,
                       lead=LeadVehicle(gap=15.0, speed=lead_speed), pass_lane=pass_lane,
                       adjacent_tracks=adjacent)


@settings(max_examples=40, deadline=None)
@given(lead_speed=st.floats(0.0, 9.0), pass_lane=st.sampled_from([None, 1]),
       limit=st.floats(4.0, 13.0))
def test_a_slower_lead_is_passed_only_with_a_pass_lane_and_only_when_slow(lead_speed,
                                                                           pass_lane, limit):
    ex = BehavioralExecutive()
    ex.tick(_obs(0.0, lead_speed, pass_lane, limit))          # -> DISTANCE_KEEP
    a = ex.tick(_obs(0.5, lead_speed, pass_lane, limit))
    slow = ex.params.v_stopped <= lead_speed < ex.params.pass_below * limit
    if pass_lane is not None and slow:
        assert a.state.value == "ROAD.LANE_CHANGE" and a.goal.lane == 1
    else:
        assert a.state.value == "ROAD.DISTANCE_KEEP"


def test_no_pass_when_the_pass_lane_is_occupied_and_a_bad_pass_lane_is_refused():
    ex = BehavioralExecutive()
    beside = (TrackInLane(12.0, 8.0, 4.8, 3),)                 # a car right beside Boss
    ex.tick(_obs(0.0, 2.0, adjacent=beside))
    assert ex.tick(_obs(0.5, 2.0, adjacent=beside)).state.value == "ROAD.DISTANCE_KEEP"
    with pytest.raises(TypeError, match="pass_lane"):
        ex.tick(_obs(1.0, 2.0, pass_lane="1"))


# --------------------------------------------------------------------------- scripts
@settings(max_examples=40, deadline=None)
@given(s0=st.floats(0.0, 50.0), stop=st.floats(0.0, 100.0), wait=st.floats(0.0, 20.0),
       v=st.floats(0.5, 10.0))
def test_a_car_with_a_stop_drives_stops_waits_and_drives_on(s0, stop, wait, v):
    car = LaneCar(1, ("1.1",), s0, v, stop_s=stop, wait=wait)
    ts = np.linspace(0.0, 60.0, 241)
    s = np.array([car.station(t)[0] for t in ts])
    assert np.all(np.diff(s) >= -1e-9)                          # never backwards
    if stop > s0:
        t_a = car.arrival_time()
        held = (ts >= t_a + 1e-6) & (ts < t_a + wait - 1e-6)
        assert np.allclose(s[held], stop)
        assert all(car.station(t)[1] == 0.0 for t in ts[held])
        late = ts > t_a + wait + 1e-6
        assert np.allclose(s[late], stop + v * (ts[late] - t_a - wait))


def test_a_lane_car_leaves_the_course_at_the_end_of_its_lanes():
    # past the end of its chain a scripted car used to drive on along the last segment's
    # direction, off the network (on the Final Event the slower car crossed Boss's turn)
    from boss_tutorial.sim.scenario import lead_car_scenario

    stack = Stack(lead_car_scenario(speed=5.0))
    car = stack.sc.lane_cars[0]
    length = car.path(stack.net).length
    t_end = (length - car.s0) / car.speed
    for t in np.linspace(0.0, t_end - 1e-6, 7):
        (tr,) = [tr for tr in stack._cars(float(t)) if tr.id == car.track_id]
        s, d = tr.lane.project(tr.pose[0], tr.pose[1])
        assert abs(d) < 1e-6 and s <= length + 1e-9
    for t in (t_end + 0.1, t_end + 10.0, t_end + 1000.0):
        assert all(tr.id != car.track_id for tr in stack._cars(t))
# --------------------------------------------------------------------------- corners
def _corner_arc(p0, p1, p2, n=60):
    """The arc tangent to both segments of the corner p1 at half the shorter one from it
    (what ``corner_speed`` drives), as (n, 3) poses (x, y, heading)."""
    p0, p1, p2 = (np.asarray(p, dtype=float) for p in (p0, p1, p2))
    u, w = p1 - p0, p2 - p1
    lu, lw = np.hypot(*u), np.hypot(*w)
    u, w = u / lu, w / lw
    a = min(lu, lw) / 2
    turn = math.atan2(u[0] * w[1] - u[1] * w[0], float(u @ w))
    R = a / math.tan(abs(turn) / 2)
    side = math.copysign(1.0, turn)                      # +1: a left turn
    start = p1 - a * u
    centre = start + side * R * np.array([-u[1], u[0]])
    th0 = math.atan2(u[1], u[0])
    th = th0 + np.linspace(0.0, turn, n)
    pts = centre + side * R * np.column_stack([np.sin(th), -np.cos(th)])
    return np.column_stack([pts, th])


@settings(max_examples=40, deadline=None)
@given(l1=st.floats(6.0, 80.0), l2=st.floats(6.0, 80.0), turn=st.floats(0.1, 1.9),
       left=st.booleans())
def test_a_car_driving_the_arc_of_any_polyline_corner_stays_on_the_road(l1, l2, turn, left):
    """The class of defect behind Boss stuck at sharp RNDF corners: the road map was the
    band about the polyline only, whose inside of a corner is a notch no car's footprint
    gets through. Oracle: the footprint (+ the planner's margin) of a car on the arc
    tangent to both segments, rasterised cell by cell, touches no lethal cell."""
    from boss_tutorial.sim.roadmap import polyline_corners
    assume(min(l1, l2) / 2 / math.tan(turn / 2) >= 1 / 0.19)    # a car can drive it
    th = turn if left else -turn
    p0, p1 = np.array([0.0, 0.0]), np.array([l1, 0.0])
    p2 = p1 + l2 * np.array([math.cos(th), math.sin(th)])
    W = 3.66
    u, w = (p1 - p0) / l1, (p2 - p1) / l2
    lane = Lane([p0 - 10 * u, p0, p1, p2, p2 + 10 * w])   # straight on beyond the corner
    rm = RoadMap([lane], [W / 2 + 1.0], polyline_corners(lane.points), resolution=0.5)
    lo = np.floor(lane.points.min(axis=0) / 0.5).astype(int) - 20
    hi = np.ceil(lane.points.max(axis=0) / 0.5).astype(int) + 20
    cm = rm.window(int(lo[0]), int(lo[1]), int(hi[0] - lo[0]), int(hi[1] - lo[1]))
    world = StaticWorld(cm, Footprint(5.1, 2.0, 1.0, "rear_axle"))
    arc = _corner_arc(p0, p1, p2)
    assert world.first_collision(arc, 0.25) == -1
    # and without the paved corners the road is too narrow for it at sharp corners
    if turn > 1.0 and min(l1, l2) > 30.0:
        bare = RoadMap([lane], [W / 2 + 1.0], resolution=0.5).window(
            int(lo[0]), int(lo[1]), int(hi[0] - lo[0]), int(hi[1] - lo[1]))
        assert StaticWorld(bare, world.footprint).first_collision(arc, 0.25) >= 0


def test_a_rounded_reference_line_points_where_it_goes():
    """On a polyline the heading turns between segment midpoints while the position turns
    at the waypoint: a goal just before a corner points across the road (the Montana St
    -> Utah St failure). On the rounded line heading and direction of travel agree."""
    from boss_tutorial.sim.roadmap import round_corners
    rng = np.random.default_rng(3)
    worst_polyline = 0.0
    for _ in range(20):
        heading = np.cumsum(rng.uniform(-1.5, 1.5, 5))      # turns of up to 86 degrees
        steps = rng.uniform(12.0, 40.0, 5)[:, None] * np.column_stack(
            [np.cos(heading), np.sin(heading)])
        pts = np.vstack([[0.0, 0.0], np.cumsum(steps, axis=0)])
        for lane in (Lane(pts), round_corners(Lane(pts))):
            s = np.linspace(0.5, lane.length - 0.5, 400)
            x, y = lane.position_at(s)
            x2, y2 = lane.position_at(s + 0.05)
            err = np.abs(np.remainder(lane.heading_at(s + 0.025) - np.arctan2(y2 - y, x2 - x)
                                      + np.pi, 2 * np.pi) - np.pi)
            if lane.lane_id is None and len(lane.points) == len(pts):
                worst_polyline = max(worst_polyline, float(err.max()))
            else:
                assert err.max() < 0.1, err.max()
        # and it stays near the polyline (it cuts each corner on its inside)
        r = round_corners(Lane(pts))
        assert max(abs(Lane(pts).project(px, py)[1]) for px, py in r.points) < 6.0
    assert worst_polyline > 0.3            # the polyline itself does not


# --------------------------------------------------------------------------- turns
def _turn(stack, src, dst) -> float:
    """How far (rad) the road turns through exit ``src -> dst``: from the heading of the
    segment into ``src`` to that of the segment out of ``dst``."""
    def heading(wid, into):
        lid = stack.net.graph.nodes[wid]["lane"]
        ids = [w.id for w in stack.net.lanes[lid].waypoints]
        i = ids.index(wid)
        a, b = (ids[i - 1], wid) if (into and i > 0) or i == len(ids) - 1 else (wid, ids[i + 1])
        (x0, y0), (x1, y1) = stack.net.xy(a), stack.net.xy(b)
        return math.atan2(y1 - y0, x1 - x0)
    return abs(math.remainder(heading(dst, False) - heading(src, True), 2 * math.pi))


def _route_exits(stack, min_turn_rad=0.35):
    """Every exit between lanes that turns by more than ``min_turn_rad`` (20 degrees) on
    the full mission's routes: the first route, and the re-route once the barrier on
    Sabre Blvd is reported."""
    G, nodes = stack.planner.graph, stack.net.graph.nodes
    first = stack.planner.route("5.1.2", 0.0).path
    for u, v in (("7.1.2", "7.1.3"), ("7.2.4", "7.2.5")):
        stack.planner.report_blockage(u, v, 0.0)
    stack.planner.k = stack.planner.checkpoints.index(20)
    again = stack.planner.route("7.1.3", 0.0).path
    out = []
    for path in (first, again):
        for a, b in zip(path, path[1:]):
            if (G.edges[a, b]["kind"] == "exit" and nodes[a]["lane"] in stack.lanes
                    and nodes[b]["lane"] in stack.lanes and (a, b) not in out
                    and _turn(stack, a, b) > min_turn_rad):
                out.append((a, b))
    return out


def _drive_through(stack, src, dst, back_m=25.0, n_max=40):
    """The motion layer alone (no executive) drives Boss from ``back_m`` before exit
    ``src -> dst`` (at the speed limit, or what the corners ahead allow; from a stand
    at a stop line) until 15 m into the lane it enters. Returns the BLOCKED cycles
    ``(lane, station, rejections)`` and whether it got through."""
    from boss_tutorial.behavior.executive import Action, Goal, State
    from boss_tutorial.motion.onroad import EgoState
    from boss_tutorial.sim.drive import corner_speed
    from boss_tutorial.sim.roadmap import round_corners
    net = stack.net
    la, lb = net.graph.nodes[src]["lane"], net.graph.nodes[dst]["lane"]
    wa = [w.id for w in net.lanes[la].waypoints]
    wb = [w.id for w in net.lanes[lb].waypoints]
    stack.route = wa[:wa.index(src) + 1] + wb[wb.index(dst):]
    stack._chain_cache, stack._exit_taken = {}, None
    stack.passed_stop = set(net.lanes[la].stops)
    stack.lane_id, stack.prev_offset, stack.prev_lane_goal = la, None, None
    lim = stack.sc.mission.speed_limits.get(net.lanes[la].segment)
    cap = lim.max_mps if lim else 10.0
    s_exit = stack._wp_station(src)
    if src in net.stops:             # from a stand at the stop line
        s0, v0 = stack._stop_point(la) or s_exit - 4.6, 0.0
        stack.passed_stop = set(net.lanes[la].stops)
        s0 = max(s0, 0.5)
    else:
        s0 = max(s_exit - back_m, 0.5)
        v0 = min(cap, corner_speed(stack._chain(la)[0], s0))
    # on the lane's rounded centre-line (a polyline's heading is off near its corners)
    ref = round_corners(stack.lanes[la])
    x, y, th = (float(v) for v in ref.pose_at(ref.project(
        *(float(c) for c in stack.lanes[la].position_at(s0)))[0]))
    stack.ego = EgoState(x, y, th, 0.0, v0)
    blocked = []
    for _ in range(n_max):
        s, _ = stack._localise([])
        stack.station_now = s
        if stack.lane_id == lb and s > stack._wp_station(dst) + 15.0:
            return blocked, True
        act = Action(time=0.0, state=State.LANE_KEEP, speed_cap=cap, planner="on_road",
                     goal=Goal("lane", stack._lane_index(stack.lane_id), s + 20.0, "keep"))
        kind, status, why, _, res = stack._motion(act, s, [], stack._costmap_window([]), [])
        if status == "BLOCKED":
            blocked.append((stack.lane_id, round(s, 1), why))
        stack._advance(kind, res, cap)
    return blocked, False


@pytest.fixture(scope="module")
def turn_stack():
    return Stack(final_event_scenario(), StackParams(perception="perfect"))


def test_every_turn_the_mission_takes_has_a_feasible_on_road_plan(turn_stack):
    """The class of defect: at a turn (an exit, the sharp polyline corner it makes) the
    on-road planner found no feasible trajectory. Every exit the full mission's routes
    take, driven by the motion layer alone from its approach: never BLOCKED, and Boss
    gets through into the next lane."""
    exits = _route_exits(turn_stack)
    assert ("13.1.3", "14.2.1") in exits and len(exits) >= 8, exits
    bad = {}
    for src, dst in exits:
        blocked, through = _drive_through(turn_stack, src, dst)
        if blocked or not through:
            bad[(src, dst)] = (through, blocked[:2])
    assert not bad, bad


def test_boss_turns_from_montana_st_onto_utah_st_at_speed(turn_stack):
    """The reproducer of the perfect-perception run's failure (13.1.3 -> 14.2.1): Boss on
    Montana St 24 m before the turn at 8.4 m/s (where it was BLOCKED, every trajectory
    leaving the road to the right within 2.5 m)."""
    from boss_tutorial.motion.onroad import EgoState
    blocked, through = _drive_through(turn_stack, "13.1.3", "14.2.1", back_m=24.0)
    assert through and not blocked, blocked
    stack = turn_stack
    x, y, th = (float(v) for v in stack.lanes["13.1"].pose_at(77.2))
    stack.ego = EgoState(x, y, th, 0.0, 8.4)
    stack.lane_id = "13.1"
    from boss_tutorial.behavior.executive import Action, Goal, State
    act = Action(time=0.0, state=State.LANE_KEEP, speed_cap=8.9, planner="on_road",
                 goal=Goal("lane", 0, 97.0, "keep"))
    _, status, why, _, _ = stack._motion(act, 77.2, [], stack._costmap_window([]), [])
    assert status != "BLOCKED", why


# --------------------------------------------------------------------------- blockage reports
def test_no_blockage_is_reported_on_the_shortened_mission(run):
    """Nothing blocks the shortened mission's roads: neither the world model nor error
    recovery may report a blockage (a failed plan alone is no evidence), and the mission
    planner holds none at the end."""
    assert not any("blockage reported" in e or "error recovery reported" in e
                   for _, e in run.events), [e for _, e in run.events if "blockage" in e]
    assert not run.planner.blockages
    blocked = [r for r in run.log if r.status == "BLOCKED"]
    assert len(blocked) <= 3, [(r.time, r.lane, r.station) for r in blocked]


def test_error_recovery_reports_a_blockage_only_with_an_obstacle_near_boss():
    """Error recovery's U-turn level reports the edge Boss is on; the world model passes
    it on only when it holds an obstacle near Boss (here: the barrier of Sabre Blvd,
    with perfect perception), else the report is logged and dropped."""
    from boss_tutorial.motion.onroad import EgoState
    from boss_tutorial.sim.final_event import BARRIER_STATION_M
    stack = Stack(final_event_scenario(), StackParams(perception="perfect"))
    edge = ("13.1.2", "13.1.3")
    stack._executive_blockage(edge, 10.0)                 # Boss in the start zone
    assert not stack.planner.blockages and edge not in stack.reported
    assert "ignored: no obstacle near Boss" in stack.pending_events[-1]
    x, y, th = (float(v) for v in stack.lanes["7.2"].pose_at(BARRIER_STATION_M - 15.0))
    stack.ego = EgoState(x, y, th, 0.0, 0.0)
    stack._executive_blockage(("7.2.4", "7.2.5"), 11.0)
    assert ("7.2.4", "7.2.5") in stack.planner.blockages
    assert "obstacle 0 within" in stack.pending_events[-1]
    # with the tracker, the evidence is the confirmed cells of the evidence grid
    stack = Stack(final_event_scenario())
    stack.ego = EgoState(x, y, th, 0.0, 0.0)
    stack._executive_blockage(("7.2.4", "7.2.5"), 11.0)
    assert not stack.planner.blockages                    # nothing seen yet
    for t in (0.0, 0.5, 1.0, 1.5):
        stack.time = t
        stack._sense_static([])
    stack._executive_blockage(("7.2.4", "7.2.5"), 12.0)
    assert ("7.2.4", "7.2.5") in stack.planner.blockages


def test_braking_for_a_k_turn_before_the_barrier_is_not_a_failure():
    """Regression (perfect perception): asked for a U-turn at 6 m/s with the barrier
    inside its braking distance, the planner's stop before it was BLOCKED and sent the
    executive into recovery from U_TURN, where no level ever turned Boss round."""
    from boss_tutorial.behavior.executive import Action, Goal, State
    from boss_tutorial.motion.onroad import EgoState
    from boss_tutorial.sim.final_event import BARRIER_STATION_M
    stack = Stack(final_event_scenario(), StackParams(perception="perfect"))
    x, y, th = (float(v) for v in stack.lanes["7.2"].pose_at(BARRIER_STATION_M - 12.0))
    stack.ego = EgoState(x, y, th, 0.0, 6.0)
    stack.lane_id = "7.2"
    stack.route = [w.id for w in stack.net.lanes["7.2"].waypoints]
    act = Action(time=0.0, state=State.U_TURN, speed_cap=2.0, planner="lattice",
                 goal=Goal("u_turn", None, None, "turn around"))
    cm = stack._costmap_window(stack._visible())
    kind, status, why, _, res = stack._motion(act, BARRIER_STATION_M - 12.0, [], cm, [])
    assert kind == "on_road" and status != "BLOCKED", why
    assert res.chosen.profile.v_final_mps == 0.0          # it stops


def test_each_cycle_records_the_cost_map_window_the_replay_draws(run):
    from boss_tutorial.viz.replay import costmap_window
    for r in run.log[::50]:
        x0, y0, side = costmap_window(r)
        assert (x0, y0) == r.costmap_origin and r.costmap_shape == (160, 160)
        assert side == 160 * r.costmap_resolution == 80.0
        assert x0 < r.ego[0] < x0 + side and y0 < r.ego[1] < y0 + side
