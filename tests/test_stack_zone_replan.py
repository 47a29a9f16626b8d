"""A car appears across Boss's committed lattice path in a parking lot: Boss sees it on
the path and repairs the path with the Anytime D* search that made it (sim.lattice_repair).

The scenario (:func:`boss_tutorial.sim.final_event.parking_lot_scenario`): Boss enters
the Red Zone Center Lot of the Final Event RNDF and plans its way to spot 61.10; a car
stands across the aisle, beyond the sensor range when Boss plans. Oracles: the car's true
polygon with a brute-force point-sampling footprint test (tests/oracles.py) at every pose
Boss passed through, a fresh :func:`plan_parking` on the repair's map from the repair's
start (its expansions and its optimal cost), and on small maps a brute-force footprint
test of the path against the map's cells.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from boss_tutorial.motion.lattice import car_lattice, plan_parking
from boss_tutorial.motion.lattice.primitives import REVERSE
from boss_tutorial.sim.final_event import LOT_CAR, LOT_SENSOR_RANGE_M, parking_lot_scenario
from boss_tutorial.sim.lattice_repair import KeptPlan
from boss_tutorial.sim.stack import Stack, StackParams
from boss_tutorial.world.costmap import CostMap
from boss_tutorial.world.inflation import Box, Footprint
from oracles import box, ego_box, inside, samples

T_LIMIT = 60.0


def _fresh(kept, lattice, budget):
    """The oracle: a fresh plan_parking on the kept graph's (new) map, from AD*'s start
    to its goal, with the same budget."""
    g = kept.graph
    start, goal = kept.planner.start, kept.planner.goal
    direction = "reverse" if g.coords[start][3] == REVERSE else "forward"
    plan = plan_parking(g.costmap, g.pose(start), g.pose(goal), lattice=lattice,
                        obstacles=g.costmap, start_direction=direction,
                        max_expansions=budget)
    assert (plan.start, plan.goal) == (start, goal)
    return plan


def _drive(perception: str, car: bool = True):
    """Run the lot until Boss has parked: the stack, every pose Boss passed through, and
    each repair with the oracle's fresh plan made right after it."""
    params = StackParams(sensor_range_m=LOT_SENSOR_RANGE_M, perception=perception)
    stack = Stack(parking_lot_scenario(car), params)
    driven, repairs = [stack.ego.pose], []
    while stack.time < T_LIMIT - 1e-9 and not stack.checkpoints_reached:
        before = stack.committed
        kept0 = before[3] if before is not None and len(before) > 3 else None
        n0 = len(kept0.repairs) if kept0 is not None else 0
        poses0, i0 = (before[1], before[2]) if before is not None else (None, 0)
        stack.step()
        c = stack.committed
        if c is not None:           # the lattice poses driven this cycle
            first = i0 if c[1] is poses0 else 0
            driven += [tuple(p[:3]) for p in c[1][first:c[2] + 1]]
        driven.append(stack.ego.pose)
        if kept0 is not None and len(kept0.repairs) > n0:
            assert len(kept0.repairs) == n0 + 1          # one check per cycle
            repairs.append((stack.log[-1], kept0.repairs[-1],
                            _fresh(kept0, stack._lattice, params.lattice_expansions),
                            kept0.graph.pose(kept0.path[0]), kept0.poses))
    return stack, driven, repairs


@pytest.fixture(scope="module", params=["tracker", "perfect"])
def lot(request):
    return _drive(request.param)


def test_boss_never_touches_the_car(lot):
    stack, driven, _ = lot
    car = box(*LOT_CAR)
    assert len(driven) > 50
    for pose in driven:
        assert not inside(samples(ego_box(pose)), car).any(), pose
    assert not any("COLLISION" in e for r in stack.log for e in r.events)


def test_the_blocked_path_is_repaired_by_the_kept_ad_star_cheaper_than_a_fresh_plan(lot):
    stack, _, repairs = lot
    assert repairs, "the committed path was never found blocked"
    for rec, check, fresh, _, _ in repairs:
        assert rec.state == "ZONE.NAVIGATE"
        assert check.status == "repaired" and check.changes > 0
        assert check.result.success and check.result.expansions > 0
        assert fresh.result.success
        # the repair costs fewer expansions than planning again on the same map ...
        assert check.result.expansions < fresh.result.expansions, \
            (check.result.expansions, fresh.result.expansions)
        # ... and, both converged at epsilon 1, finds a path as good (an optimal one)
        assert check.result.epsilon == fresh.result.epsilon == 1
        assert check.result.cost == fresh.result.cost
        # logged, and the motion reason says so
        assert check.event() in rec.events
        assert f"AD* repaired it in {check.result.expansions} expansions" in check.event()
        assert rec.motion_reason.startswith("lattice plan repaired by AD*")
        assert rec.status == "OK"


def test_a_repaired_path_starts_at_boss_and_misses_the_car_once_it_is_known(lot):
    stack, _, repairs = lot
    car = box(*LOT_CAR)
    lat = stack._lattice
    for rec, check, _, first, poses in repairs:
        # AD*'s new start: Boss's pose that cycle, snapped to the lattice
        x, y, th = rec.ego[:3]
        assert math.dist(first[:2], (x, y)) <= lat.resolution * math.sqrt(2) / 2 + 1e-9
        assert abs(math.remainder(first[2] - th, 2 * math.pi)) <= \
            math.pi / lat.num_headings + 1e-9
        assert tuple(poses[0, :3]) == pytest.approx(first)
        # the block was ahead of Boss on the old path
        assert check.ahead_m >= 0 and check.blocked_at is not None
    # the last repair is made with the car known: its path misses it (with perfect
    # perception the whole car appears at once: one repair)
    last = repairs[-1][4]
    assert not any(inside(samples(ego_box(p)), car).any() for p in last)
    if stack.p.perception == "perfect":
        assert len(repairs) == 1


def test_boss_still_parks_in_its_spot(lot):
    stack, _, _ = lot
    assert stack.checkpoints_reached and stack.checkpoints_reached[0][:2] == (140, "61.10.2")
    net = stack.net
    spot = next(s for s in net.zones[61].spots if s.id == "61.10")
    a, b = (np.array(w.xy) for w in spot.waypoints)
    th = math.atan2(*(b - a)[::-1])
    t = stack.checkpoints_reached[0][2]
    x, y, heading = next(r for r in stack.log if r.time == t).ego[:3]   # standing parked
    front = np.array([x, y]) + 4.1 * np.array([math.cos(heading), math.sin(heading)])
    assert np.hypot(*(front - b)) < 0.8
    assert abs(math.remainder(heading - th, 2 * math.pi)) < 0.3


def test_the_graph_map_is_the_world_model_in_the_graph_frame(lot):
    """Where the cycle's cost-map window and the kept graph's extent overlap, the map the
    stack gives the graph equals the window (one global cell lattice)."""
    stack, _, _ = lot
    kept = stack.committed[3]
    graph_map = stack._map_like(kept.graph)
    window = stack._costmap_window(stack._visible())
    r = window.resolution
    (gx, gy), (wx, wy) = ((round(v / r) for v in m.origin) for m in (graph_map, window))
    x0, y0 = max(gx, wx), max(gy, wy)
    x1 = min(gx + graph_map.width, wx + window.width)
    y1 = min(gy + graph_map.height, wy + window.height)
    assert x1 - x0 > 20 and y1 - y0 > 20
    np.testing.assert_array_equal(graph_map.cost[y0 - gy:y1 - gy, x0 - gx:x1 - gx],
                                  window.cost[y0 - wy:y1 - wy, x0 - wx:x1 - wx])


def test_without_the_car_the_committed_path_is_followed_untouched():
    stack, driven, repairs = _drive("tracker", car=False)
    assert not repairs
    assert stack.checkpoints_reached[0][:2] == (140, "61.10.2")
    nav = [r for r in stack.log if r.state == "ZONE.NAVIGATE"]
    assert nav[0].motion_reason.startswith("lattice plan solved")
    assert {r.motion_reason for r in nav[1:]} == {"following the lattice plan"}
    assert not any("lattice path" in e for r in stack.log for e in r.events)


# --------------------------------------------------------------------------- KeptPlan
LAT = car_lattice(1.0, footprint=Footprint(2.0, 1.0, 0.5, "rear_axle"), hfs_cap_s=8.0)
FREE = CostMap(np.ones((14, 24)))
START, GOAL = (2.5, 6.5, 0.0), (20.5, 6.5, 0.0)


def _footprint_hits(poses, cost, shrink=0.9):
    """Brute force: does the (slightly shrunk) 2 x 1 m footprint at any of ``poses``
    cover a lethal cell of ``cost`` (1 m cells, origin 0)?"""
    for x, y, th in np.asarray(poses)[:, :3]:
        s = 1.0 - 0.5                                  # rear axle -> centre
        poly = box(x + s * math.cos(th), y + s * math.sin(th), th, 2.0 * shrink,
                   1.0 * shrink)
        pts = samples(poly, 9)
        ix, iy = np.floor(pts[:, 0]).astype(int), np.floor(pts[:, 1]).astype(int)
        ok = (ix >= 0) & (ix < cost.shape[1]) & (iy >= 0) & (iy < cost.shape[0])
        if not ok.all() or np.isinf(cost[iy[ok], ix[ok]]).any():
            return True
    return False


@settings(max_examples=40)
@given(x0=st.integers(3, 20), y0=st.integers(1, 11), w=st.integers(1, 4),
       h=st.integers(1, 6), at=st.floats(0.0, 0.6))
def test_a_blocked_rest_is_never_called_free_and_a_repair_is_optimal_and_clear(x0, y0, w, h,
                                                                              at):
    kept = KeptPlan(plan_parking(FREE, START, GOAL, lattice=LAT))
    row = int(at * (len(kept.poses) - 1))
    pose = tuple(kept.poses[row, :3])
    ends = kept.ends.copy()
    old_poses = kept.poses
    cost = FREE.cost.copy()
    cost[y0:y0 + h, x0:x0 + w] = np.inf
    check = kept.follow(CostMap(cost), row, pose, max_expansions=None)
    # the rest of the path from the start of Boss's edge on, by brute force
    k0 = int(np.searchsorted(ends, row, side="right"))
    rest = old_poses[(ends[k0 - 1] if k0 else 0):]
    if _footprint_hits(rest, cost):
        assert check.status != "free"
    if check.status == "free":
        assert kept.poses is old_poses and not kept.repairs
        return
    try:
        fresh = plan_parking(CostMap(cost), pose, GOAL, lattice=LAT)
    except ValueError:               # Boss's snapped pose or the goal is in the block
        assert check.status == "failed"
        assert check.result is None or not check.result.success
        return
    if check.status == "failed":
        assert not fresh.result.success
        return
    assert fresh.result.success and check.result.epsilon == fresh.result.epsilon == 1
    assert check.result.cost == fresh.result.cost
    assert kept.path[0] == kept.graph.snap(*pose) and kept.path[-1] == fresh.goal
    assert not _footprint_hits(kept.poses, cost)
    assert kept.repairs == [check]


def test_a_map_of_another_shape_is_refused_and_the_plan_is_kept():
    kept = KeptPlan(plan_parking(FREE, START, GOAL, lattice=LAT))
    poses, path = kept.poses, list(kept.path)
    with pytest.raises(ValueError, match="shape"):
        kept.follow(CostMap(np.ones((14, 25))), 0, START, max_expansions=100)
    assert kept.poses is poses and kept.path == path and not kept.repairs
    assert kept.follow(FREE, 0, START, max_expansions=100).status == "free"


def test_a_plan_without_a_path_cannot_be_kept():
    walled = FREE.cost.copy()
    walled[:, 10] = np.inf
    plan = plan_parking(CostMap(walled), START, GOAL, lattice=LAT)
    assert not plan.result.success
    with pytest.raises(ValueError, match="path"):
        KeptPlan(plan)


def test_an_obstacle_behind_boss_on_the_path_driven_is_not_a_block():
    kept = KeptPlan(plan_parking(FREE, START, GOAL, lattice=LAT))
    row = int(kept.ends[-3])               # Boss at the end of the third-last edge
    cost = FREE.cost.copy()
    cost[5:8, 3] = np.inf                  # where Boss started
    check = kept.follow(CostMap(cost), row, tuple(kept.poses[row, :3]), max_expansions=100)
    assert check.status == "free" and check.changes > 0


def test_without_a_repair_or_a_fresh_plan_boss_stops_and_reports_blocked():
    """A car parks on the spot's approach itself while Boss drives there: no repair (the
    goal is taken), no fresh plan (the goal is in collision): Boss stands, BLOCKED, and
    error recovery takes over, as for any lattice plan that fails."""
    stack = Stack(parking_lot_scenario(car=False), StackParams(perception="perfect"))
    while stack.time < 13.0:
        stack.step()
    assert stack.executive.state.value == "ZONE.NAVIGATE" and stack.committed[3] is not None
    x, y, th = stack.committed[1][-1, :3]               # the goal: the spot's approach
    s = 5.1 / 2 - 1.0
    stack.sc.obstacles.append(Box(x + s * math.cos(th), y + s * math.sin(th), th, 5.0, 2.2))
    stack.obstacle_polys.append(stack.sc.obstacles[-1].polygon().vertices)
    rec = stack.step()
    blocked = [e for e in rec.events if e.startswith("lattice path blocked")]
    assert len(blocked) == 1 and "no AD* repair" in blocked[0] and "a fresh plan" in blocked[0]
    assert rec.status == "BLOCKED" and rec.motion_reason == "lattice planner found no path"
    assert any("lattice planner" in why for _, why in rec.failures)
    assert stack.ego.v == 0.0 and stack.committed is None
    nxt = stack.step()
    assert nxt.state == "ERROR_RECOVERY"
