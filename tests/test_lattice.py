"""The (x, y, theta, v) lattice: primitives, edges, heuristics and AD* on it.

Oracle: an explicit networkx graph of the whole lattice on small maps, built here from
the primitives' cell lists with the edge-cost rule (after SBPL's environment_navxythetalat)
written out again (not with LatticeGraph's tables), searched with Dijkstra.
"""

from __future__ import annotations

import math

import networkx as nx
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from boss_tutorial.motion.lattice import (
    FORWARD,
    NUM_HEADINGS,
    REVERSE,
    STOPPED,
    LatticeGraph,
    _pose_on_curve,
    car_lattice,
    center_cells,
    plan_parking,
    recovery_goals,
    solve_turn,
    start_enclosed,
)
from boss_tutorial.search import AnytimeDStar, EdgeChange, astar
from boss_tutorial.search.costs import COST_SCALE, edge_cost
from boss_tutorial.world.costmap import CostMap
from boss_tutorial.world.inflation import Box, Footprint, inflate, obstacle_map

SMALL_CAR = Footprint(2.0, 1.0, 0.5, "rear_axle")


@pytest.fixture(scope="module")
def small_lattice():
    return car_lattice(1.0, footprint=SMALL_CAR, hfs_cap_s=6.0)


@pytest.fixture(scope="module")
def car_lattice_1m():
    return car_lattice(1.0, hfs_cap_s=10.0)


# -- primitives ------------------------------------------------------------------------------
def test_solve_turn_reaches_its_end_pose():
    for th0, th1, x, y in [(0.0, 0.4636, 4.0, 1.0), (0.0, -0.4636, 4.0, -1.0),
                           (0.7854, 1.1071, 2.0, 3.0), (0.0, math.pi / 2, 9.0, 7.0)]:
        sol = solve_turn(th0, th1, x, y, 5.0)
        assert sol is not None
        sf, l, kappa, length = sol
        assert l >= 0 and abs(kappa) <= 1 / 5.0 + 1e-12
        ex, ey, eth = _pose_on_curve(length, th0, sf, l, kappa, length)
        assert (ex, ey) == pytest.approx((x, y), abs=1e-9)
        assert math.remainder(eth - th1, 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
    assert solve_turn(0.0, 0.4636, 1.0, 0.2, 5.0) is None   # too tight for radius 5


@pytest.mark.parametrize("resolution", [0.5, 1.0])
def test_primitives_are_car_like_and_end_on_the_lattice(resolution):
    lat = car_lattice(resolution)
    r = resolution
    assert len(lat.primitives) == 16 * 8
    assert [len(ps) for ps in lat.by_start] == [8] * 16
    for p in lat.primitives:
        assert (p.dx, p.dy) != (0, 0)                       # no turn in place
        assert abs(p.kappa) <= 0.19 + 1e-12
        x, y, th = p.poses[-1]
        assert (x, y) == pytest.approx((p.dx * r, p.dy * r), abs=1e-9)
        assert th == pytest.approx(lat.angles[p.end_heading], abs=1e-9)
        assert p.poses[0, :2] == pytest.approx((0, 0), abs=1e-9)
        assert p.poses[0, 2] == pytest.approx(lat.angles[p.start_heading], abs=1e-9)
        steps = np.diff(p.poses[:, :2], axis=0)
        dist = np.hypot(steps[:, 0], steps[:, 1])
        assert dist.sum() == pytest.approx(p.length_m, rel=1e-3)
        assert dist.max() <= r / 4 + 1e-9
        # the car moves along its heading (forward) or against it (reverse)
        sign = 1.0 if p.direction == FORWARD else -1.0
        mid = 0.5 * (p.poses[1:, 2] + p.poses[:-1, 2])
        mid = np.where(np.abs(p.poses[1:, 2] - p.poses[:-1, 2]) > math.pi, mid + math.pi, mid)
        along = sign * (steps[:, 0] * np.cos(mid) + steps[:, 1] * np.sin(mid))
        assert np.all(along > 0.99 * dist)
        speed = 2.0 if p.direction == FORWARD else 1.0
        mult = 1.0 if p.direction == FORWARD else 3.0
        assert p.base_cost == edge_cost(p.length_m / speed, mult)
        cells = {tuple(c) for c in p.center_cells}
        assert (0, 0) in cells and (p.dx, p.dy) in cells
    # every forward primitive has its reverse: the same curve driven backwards
    fwd = {(p.start_heading, p.end_heading, p.dx, p.dy) for p in lat.primitives
           if p.direction == FORWARD}
    rev = {(p.end_heading, p.start_heading, -p.dx, -p.dy) for p in lat.primitives
           if p.direction == REVERSE}
    assert fwd == rev
    # headings k + 4 are the 90 degree rotations of heading k
    for k in range(NUM_HEADINGS):
        a = sorted((p.direction, p.end_heading - k, p.dx, p.dy) for p in lat.by_start[k])
        b = sorted((p.direction, p.end_heading - k - 4, p.dy, -p.dx)
                   for p in lat.by_start[(k + 4) % 16])
        a = [(d, e % 16, x, y) for d, e, x, y in a]
        b = [(d, e % 16, x, y) for d, e, x, y in b]
        assert sorted(a) == sorted(b)


def test_footprint_cells_cover_the_car():
    lat = car_lattice(0.5)
    cells = {tuple(c) for c in lat.pose_cells[0]}
    # rear axle at the centre of cell (0, 0): the car spans x in [-1.0, 4.1], y in [-1, 1]
    xs = sorted({c[0] for c in cells})
    ys = sorted({c[1] for c in cells})
    assert (xs[0], xs[-1], ys[0], ys[-1]) == (-2, 8, -2, 2)
    assert len(cells) == 11 * 5


# -- the oracle --------------------------------------------------------------------------------
def oracle_graph(lat, cost, lethal):
    """Every edge of the lattice on the map, from the primitives' cell lists."""
    h, w = cost.shape
    G = nx.DiGraph()
    pen = lat.switch_penalty
    for ix in range(w):
        for iy in range(h):
            for p in lat.primitives:
                cc = p.center_cells + (ix, iy)
                fc = p.footprint_cells + (ix, iy)
                if not all(0 <= x < w and 0 <= y < h for x, y in np.vstack([cc, fc])):
                    continue
                m = max(cost[y, x] for x, y in cc)
                if m == math.inf or any(lethal[y, x] for x, y in fc):
                    continue
                c = p.base_cost if m == 1 else math.ceil(p.base_cost * m - 1e-9)
                end = (ix + p.dx, iy + p.dy, p.end_heading)
                for iv in (FORWARD, REVERSE):
                    cost_uv = c + (pen if iv != p.direction else 0)
                    for v in (end + (p.direction,), end + (STOPPED,)):
                        u = (ix, iy, p.start_heading, iv)
                        if cost_uv < G.get_edge_data(u, v, {"w": math.inf})["w"]:
                            G.add_edge(u, v, w=cost_uv)
    return G


def random_map(seed, w=10, h=10):
    rng = np.random.default_rng(seed)
    cost = np.ones((h, w))
    cost[rng.random((h, w)) < 0.08] = math.inf
    cost[rng.random((h, w)) < 0.15] = 2.5
    return CostMap(cost, resolution=1.0)


def free_state(graph, rng, iv=FORWARD):
    while True:
        s = graph.state(int(rng.integers(graph.width)), int(rng.integers(graph.height)),
                        int(rng.integers(16)), iv)
        if not graph.collides(s):
            return s


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_edges_heuristics_and_adstar_against_networkx(small_lattice, seed):
    lat = small_lattice
    cm = random_map(seed)
    G = oracle_graph(lat, cm.cost, np.isinf(cm.cost))
    graph = LatticeGraph(lat, cm)
    # 1. the graph's edges are exactly the oracle's, both ways
    for u in list(G.nodes)[::7]:
        s = graph.state(*u)
        got = {graph.coords[v]: c for v, c in graph.successors(s)}
        assert got == {v: d["w"] for v, d in G[u].items()}
        got = {graph.coords[v]: c for v, c in graph.predecessors(s)}
        assert got == {v: d["w"] for v, d in G.pred[u].items()}
    rng = np.random.default_rng(seed)
    start = free_state(graph, rng)
    start_c = graph.coords[start]
    dist = nx.single_source_dijkstra_path_length(G, start_c, weight="w")
    # 2. admissible and consistent from the vehicle (AD*'s use: h(s_start, s))
    for mode in ("max", "2d", "fs"):
        graph.heuristic_mode = mode
        h = {u: graph.heuristic(start, graph.state(*u)) for u in G.nodes}
        for u, d in dist.items():
            assert h[u] <= d, (mode, u)
        for u, v, d in G.edges(data="w"):
            assert h[v] <= h[u] + d, (mode, u, v)
    graph.heuristic_mode = "max"
    # 3. AD* at epsilon = 1 (and from epsilon = 3) finds the Dijkstra cost
    goals = [u for u, d in sorted(dist.items(), key=lambda t: (t[1], t[0]))
             if u[3] == STOPPED and d > 0]
    goal_c = goals[len(goals) // 2]
    goal = graph.state(*goal_c)
    for eps in (1.0, 3.0):
        planner = AnytimeDStar(graph, start, goal, epsilon=eps)
        r = planner.plan()
        assert r.status == "solved" and r.cost == dist[goal_c] and r.epsilon == 1.0
        assert sum(graph.cost(a, b) for a, b in zip(r.path, r.path[1:])) == r.cost
        for it in r.iterations:
            assert it.cost <= it.bound * dist[goal_c] + 1e-6
    # 4. admissible towards a fixed goal too (A*'s use: h(s, s_goal)) and A* agrees
    to_goal = nx.single_source_dijkstra_path_length(G.reverse(copy=False), goal_c, weight="w")
    for u, d in to_goal.items():
        assert graph.heuristic(graph.state(*u), goal) <= d
    assert astar(graph, start, goal).cost == dist[goal_c]
    # 5. an obstacle appears on the path: the repaired AD* equals a fresh Dijkstra
    path_cells = [graph.coords[s][:2] for s in r.path[1:-1]]
    x, y = path_cells[len(path_cells) // 2]
    new = cm.cost.copy()
    new[y, x] = math.inf
    changes = graph.update_map(CostMap(new, 1.0))
    assert changes and all(ch.new != ch.old for ch in changes)
    planner.update_edges(changes)
    r2 = planner.plan()
    G2 = oracle_graph(lat, new, np.isinf(new))
    for u in [graph.coords[s] for s in range(0, len(graph.coords), 5)]:
        got = {graph.coords[v]: c for v, c in graph.successors(graph.state(*u))}
        assert got == {v: d["w"] for v, d in G2[u].items()} if u in G2 else got == {}
    try:
        best = nx.dijkstra_path_length(G2, start_c, goal_c, weight="w")
    except (nx.NetworkXNoPath, nx.NodeNotFound):
        best = math.inf
    if best == math.inf:
        assert r2.status == "no_path"
    else:
        assert r2.status == "solved" and r2.cost == best
        g2 = LatticeGraph(lat, CostMap(new, 1.0))   # ids are per graph: number again
        fresh = AnytimeDStar(g2, g2.state(*start_c), g2.state(*goal_c), epsilon=1.0).plan()
        assert fresh.cost == best


def test_free_space_cost_equals_hfs(car_lattice_1m):
    lat = car_lattice_1m
    graph = LatticeGraph(lat, CostMap(np.ones((64, 64))), heuristic="fs")
    rng = np.random.default_rng(5)
    checked = 0
    for th, iv in [(0, FORWARD), (1, FORWARD), (6, REVERSE), (11, FORWARD)]:
        start = graph.state(32, 32, th, iv)
        # reachable targets with d_FS <= cap, from the table (rotated for headings >= 4)
        table = lat.hfs_table(th % 4, iv)
        keys = sorted(table)
        for i in rng.choice(len(keys), size=4, replace=False):
            dx, dy, j, v = keys[i]
            for _ in range(th // 4):
                dx, dy = -dy, dx
            j = (j + 4 * (th // 4)) % 16
            goal = graph.state(32 + dx, 32 + dy, j, v)
            if goal == start:
                continue
            r = astar(graph, start, goal)
            assert r.cost == graph.h_fs(start, goal) == table[keys[i]]
            assert graph.h_2d(start, goal) <= r.cost
            checked += 1
    assert checked >= 12
    # beyond the cap h_FS falls back to max(cap, Euclidean): still below the true cost
    start, far = graph.state(32, 32, 0, FORWARD), graph.state(10, 32, 8, STOPPED)
    r = AnytimeDStar(graph, start, far, epsilon=2.0).plan()
    assert graph.h_fs(start, far) == max(lat.hfs_cap, lat.euclidean_cost(-22, 0)) < r.cost
    assert lat.hfs_table(0, FORWARD).get((-22, 0, 8, STOPPED)) is None  # beyond the cap


def test_heuristic_max_expands_fewest_on_a_u_shaped_obstacle(car_lattice_1m):
    om = obstacle_map([Box(20, 14, 0, 1, 14), Box(15.5, 7.5, 0, 10, 1), Box(15.5, 20.5, 0, 10, 1)],
                      32, 28, 1.0)
    counts, costs = {}, set()
    for mode in ("max", "2d", "fs"):
        graph = LatticeGraph(car_lattice_1m, om, heuristic=mode)
        r = astar(graph, graph.snap(14.5, 14.5, 0.0), graph.snap(27.5, 14.5, 0.0, STOPPED))
        counts[mode] = r.expansions
        costs.add(r.cost)
    assert len(costs) == 1
    assert counts["max"] <= min(counts["2d"], counts["fs"])


# -- footprint, reverse parking ----------------------------------------------------------------
def gap_map(gap_m):
    lo, hi = 6.0 - gap_m / 2, 6.0 + gap_m / 2
    return obstacle_map([Box(8.0, lo / 2, 0, 0.5, lo), Box(8.0, (12 + hi) / 2, 0, 0.5, 12 - hi)],
                        16.0, 12.0, 0.5)


@pytest.mark.parametrize("gap, car, passes", [
    (1.8, Footprint(reference="rear_axle"), False),
    (3.0, Footprint(reference="rear_axle"), True),
    (1.8, Footprint(0.1, 0.1, 0.05, "rear_axle"), True),   # a point robot wrongly passes
])
def test_footprint_matters(gap, car, passes):
    lat = car_lattice(0.5, footprint=car, hfs_cap_s=4.0)
    plan = plan_parking(gap_map(gap), (2.25, 6.25, 0.0), (11.75, 6.25, 0.0), lattice=lat,
                        epsilon=2.0)
    assert plan.result.status == ("solved" if passes else "no_path")
    if passes:
        xs = plan.poses[:, 0]
        assert xs.min() < 8.0 < xs.max()


def slot_lot():
    walls = [Box(7.75, 12.5, 0, 0.5, 7.0), Box(11.25, 12.5, 0, 0.5, 7.0)]
    return obstacle_map(walls, 20.0, 16.0, 0.5)


def test_reverse_parking_backs_in():
    lat = car_lattice(0.5, hfs_cap_s=8.0)
    om = slot_lot()
    cm = inflate(om, lat.footprint, dangerous_cost=2.0, k_decay=2.0)
    goal = (9.75, 13.25, -math.pi / 2)     # facing out of the dead-end slot
    plan = plan_parking(cm, (4.25, 4.25, 0.0), goal, lattice=lat, obstacles=om)
    r = plan.result
    assert r.status == "solved" and r.epsilon == 1.0
    prims = plan.graph.path_primitives(r.path)
    assert prims[-1].direction == REVERSE
    reverse = [p for p in prims if p.direction == REVERSE]
    assert sum(p.length_m for p in reverse) >= 3.0
    # the cost includes the reverse multiplier: each reverse edge >= 3 x length / 1 m/s
    for u, v in zip(r.path, r.path[1:]):
        p = plan.graph.edge_primitive(u, v)
        if p.direction == REVERSE:
            assert plan.graph.cost(u, v) >= 3.0 * p.length_m * COST_SCALE
    assert r.cost == sum(plan.graph.cost(u, v) for u, v in zip(r.path, r.path[1:]))
    assert plan.snap_error[0] <= 0.5 * math.sqrt(2) * 0.25 + 1e-9 and plan.snap_error[1] < 1e-9
    assert plan.poses[-1, 3] == -1.0
    # a car that cannot reverse cannot park facing out
    forward_only = car_lattice(0.5, hfs_cap_s=8.0, reverse=False)
    plan2 = plan_parking(cm, (4.25, 4.25, 0.0), goal, lattice=forward_only, obstacles=om,
                         max_expansions=60000)
    assert plan2.result.status == "no_path"


# -- bad input -------------------------------------------------------------------------------
def test_bad_input_gives_clear_errors(small_lattice):
    cm = CostMap.from_strings(["......", "......", "......", "......", ".....#"])
    with pytest.raises(ValueError, match="goal state .* is in collision"):
        plan_parking(cm, (1.5, 2.5, 0.0), (5.5, 4.5, 0.0), lattice=small_lattice)
    with pytest.raises(ValueError, match="start_pose must be three finite numbers"):
        plan_parking(cm, (math.nan, 2.5, 0.0), (3.5, 2.5, 0.0), lattice=small_lattice)
    with pytest.raises(ValueError, match="lies outside the map"):
        plan_parking(cm, (1.5, 2.5, 0.0), (30.5, 2.5, 0.0), lattice=small_lattice)
    with pytest.raises(ValueError, match="start_direction"):
        plan_parking(cm, (1.5, 2.5, 0.0), (3.5, 2.5, 0.0), lattice=small_lattice,
                     start_direction="sideways")
    with pytest.raises(ValueError, match="resolution 0.5 m differs from the lattice"):
        LatticeGraph(small_lattice, CostMap(np.ones((4, 4)), resolution=0.5))
    with pytest.raises(ValueError, match="heuristic must be one of"):
        LatticeGraph(small_lattice, cm, heuristic="octile")
    graph = LatticeGraph(small_lattice, cm)
    with pytest.raises(ValueError, match="not a state id"):
        graph.validate_state(len(graph.coords), "start")
    with pytest.raises(ValueError, match="outside"):
        graph.state(6, 0, 0)
    with pytest.raises(ValueError, match="itheta"):
        graph.state(1, 1, 16)
    s = graph.state(1, 2, 0)
    before = graph.costmap
    with pytest.raises(ValueError, match="must have the shape"):
        graph.update_map(CostMap(np.ones((3, 3))))
    assert graph.costmap is before and graph.successors(s)
    # an edge change naming an id that is no state of the lattice (an AD* repair's input)
    plan = plan_parking(cm, (1.5, 2.5, 0.0), (3.5, 2.5, 0.0), lattice=small_lattice)
    g_before = dict(plan.planner.g)
    for bad in (len(plan.graph.coords), -1, (1, 2)):
        with pytest.raises(ValueError, match="is not a state of the graph"):
            plan.planner.update_edges([EdgeChange(plan.start, bad, 1, 2)])
    assert dict(plan.planner.g) == g_before and graph.has_state(s) and not graph.has_state(-1)
    with pytest.raises(ValueError, match=r"resolution must be a number in \[0.25, 2\] m"):
        car_lattice(-1.0)
    with pytest.raises(ValueError, match="level must be an integer >= 1"):
        recovery_goals((0, 0, 0), 0)


def test_recovery_goals_escalate():
    g1 = recovery_goals((5.0, 5.0, math.pi / 2), 1)
    g3 = recovery_goals((5.0, 5.0, math.pi / 2), 3, ahead_m=8.0)
    assert g1[0] == pytest.approx((5.0, 15.0, math.pi / 2))
    assert len(g3) == 4 and g3[-1][:2] == (5.0, 5.0)
    assert abs(math.remainder(g3[-1][2] - (-math.pi / 2), 2 * math.pi)) < 1e-12
    assert g3[1] == pytest.approx((2.0, 13.0, math.pi / 2))


def test_path_legs_split_at_every_switch():
    """viz.lattice.path_legs: legs partition the path, alternate direction, and agree
    with path_summary (metres per direction, switches + 1 legs) on random drives."""
    import itertools

    from boss_tutorial.viz.lattice import path_legs, path_summary

    graph = LatticeGraph(car_lattice(0.5), CostMap(np.ones((80, 80)), resolution=0.5))
    rng = np.random.default_rng(3)
    for _ in range(20):
        path = [graph.state(40, 40, int(rng.integers(16)), FORWARD)]
        for _ in range(int(rng.integers(1, 12))):
            moving = [v for v, _ in graph.successors(path[-1]) if graph.coords[v][3] != STOPPED]
            path.append(moving[int(rng.integers(len(moving)))])
        dirs = [graph.coords[v][3] for v in path[1:]]
        legs = path_legs(graph, path)
        expect = [(("forward" if d == FORWARD else "reverse"), len(list(g)))
                  for d, g in itertools.groupby(dirs)]
        assert [(leg["direction"], leg["primitives"]) for leg in legs] == expect
        assert legs[0]["first"] == 0 and legs[-1]["last"] == len(path) - 1
        assert all(a["last"] == b["first"] for a, b in zip(legs, legs[1:]))
        summary = path_summary(graph, path)
        assert len(legs) == summary["switches"] + 1
        for name in ("forward", "reverse"):
            total = sum(leg["length_m"] for leg in legs if leg["direction"] == name)
            assert total == pytest.approx(summary[f"{name}_m"], abs=0.01 * len(legs))


# -- the swept-cell rule is exact and rotation-symmetric ----------------------------------------
def _turned(cells, times):
    out = {tuple(c) for c in np.asarray(cells).tolist()}
    for _ in range(times):
        out = {(-y, x) for x, y in out}
    return out


@pytest.mark.parametrize("resolution", [0.5, 1.0])
def test_rotating_a_primitive_rotates_its_swept_cells(resolution):
    lat = car_lattice(resolution, footprint=SMALL_CAR if resolution == 1.0 else None)
    assert lat.symmetry == 4
    for p in lat.primitives:
        for t in (1, 2, 3):
            dx, dy = _turned([(p.dx, p.dy)], t).pop()
            twin = [q for q in lat.by_start[(p.start_heading + 4 * t) % 16]
                    if (q.dx, q.dy, q.end_heading, q.direction)
                    == (dx, dy, (p.end_heading + 4 * t) % 16, p.direction)]
            assert len(twin) == 1
            assert {tuple(c) for c in twin[0].center_cells.tolist()} == _turned(p.center_cells, t)
            assert {tuple(c) for c in twin[0].footprint_cells.tolist()} \
                == _turned(p.footprint_cells, t)


def test_a_diagonal_through_cell_corners_charges_all_four_cells():
    # the straight move at 45 degrees passes the corners (0.5, 0.5), ...: with float noise
    # one pose lands at -0.5000000000000002 and its mirror at -0.4999999999999998
    for noise in (0.0, 2e-16, -2e-16):
        cells = {tuple(c) for c in center_cells(
            [(0, 0, 0), (-0.5 + noise, -0.5 - noise, 0), (-1, -1, 0)], 1.0, -1, -1).tolist()}
        assert cells == {(0, 0), (-1, 0), (0, -1), (-1, -1)}
    lat = car_lattice(1.0, footprint=SMALL_CAR, hfs_cap_s=4.0)
    diag = [p for p in lat.primitives if (p.dx, p.dy) == (1, 1) and p.direction == FORWARD]
    assert {tuple(c) for c in diag[0].center_cells.tolist()} == {(0, 0), (0, 1), (1, 0), (1, 1)}


@given(st.floats(-3, 3), st.floats(-3, 3), st.sampled_from([0.25, 0.5, 1.0]),
       st.integers(0, 3))
@settings(max_examples=200, deadline=None)
def test_centre_cell_rule_commutes_with_quarter_turns(x, y, r, t):
    px, py = x * r, y * r
    for _ in range(t):
        px, py = -py, px
    turned = center_cells([(px, py, 0.0)], r, 0, 0)
    plain = center_cells([(x * r, y * r, 0)], r, 0, 0)
    assert {tuple(c) for c in turned.tolist()} == _turned(plain, t)


# -- h_2D: a true 8-connected Dijkstra, admissible, no jumping over walls ----------------------
def grid_oracle(cost, steps):
    """8-connected Dijkstra on the cells with networkx: step = floor(s * max multiplier)."""
    h, w = cost.shape
    G = nx.Graph()
    for y in range(h):
        for x in range(w):
            for dx, dy in ((1, 0), (0, 1), (1, 1), (1, -1)):
                x2, y2 = x + dx, y + dy
                if 0 <= x2 < w and 0 <= y2 < h and math.isfinite(cost[y, x]) \
                        and math.isfinite(cost[y2, x2]):
                    s = steps[1] if dx and dy else steps[0]
                    m = max(cost[y, x], cost[y2, x2])
                    G.add_edge((x, y), (x2, y2), w=s if m == 1 else math.floor(s * m))
    return G


def walled_lot():
    """A 1 m wall with one door, in a lot of 0.5 m cells: realistic walls, not specks."""
    walls = [Box(10.0, 4.0, 0, 1.0, 8.0), Box(10.0, 15.5, 0, 1.0, 7.0)]
    return obstacle_map(walls, 20.0, 19.0, 0.5)


def test_h2d_is_the_grid_dijkstra_and_does_not_jump_walls():
    lat = car_lattice(0.5, hfs_cap_s=4.0)
    om = walled_lot()
    graph = LatticeGraph(lat, om, heuristic="2d")
    a, b = graph.snap(5.25, 4.25, 0.0), graph.snap(15.25, 4.25, 0.0, STOPPED)
    G = grid_oracle(om.cost, lat.h2d_steps)
    d = nx.single_source_dijkstra_path_length(G, graph.coords[b][:2], weight="w")
    for s in range(0, len(graph.coords), 97):
        x, y = graph.coords[s][:2]
        assert graph.h_2d(s, b) == d.get((x, y), math.inf)
    # through the door at y = 8..12 m, not through the wall: about 2 x 6.4 m of 10 m
    straight = lat.h2d_steps[0] * 20                  # 20 cells of 0.5 m in a line
    assert graph.h_2d(a, b) > 1.25 * straight
    # the step costs are at most what any primitive pays per cell of its chain
    assert lat.h2d_steps == (3209, 4538)


def test_h2d_and_max_are_admissible_on_lots_with_walls(small_lattice):
    om = obstacle_map([Box(5.0, 3.0, 0, 1.0, 6.0), Box(2.0, 8.5, 0, 4.0, 1.0)], 10.0, 10.0, 1.0)
    G = oracle_graph(small_lattice, om.cost, np.isinf(om.cost))
    graph = LatticeGraph(small_lattice, om)
    goals = [(8, 2, 4, STOPPED), (1, 1, 0, STOPPED), (8, 8, 8, STOPPED)]
    checked = 0
    for goal_c in goals:
        to_goal = nx.single_source_dijkstra_path_length(G.reverse(copy=False), goal_c, weight="w")
        goal = graph.state(*goal_c)
        for mode in ("2d", "max"):
            graph.heuristic_mode = mode
            for u, d in to_goal.items():
                if u != goal_c:
                    assert graph.heuristic(graph.state(*u), goal) <= d, (mode, u)
                    checked += 1
    assert checked > 500


def test_the_heuristic_has_a_huge_role_on_a_walled_lot(car_lattice_1m):
    # a 40 x 30 m lot with two 20 m walls, 1 m thick: the way is an S between them
    om = obstacle_map([Box(14, 10, 0, 1.0, 20.0), Box(26, 20, 0, 1.0, 20.0)], 40.0, 30.0, 1.0)
    counts = {}
    for mode in ("zero", "2d", "fs", "max"):
        graph = LatticeGraph(car_lattice_1m, om, heuristic=mode)
        r = astar(graph, graph.snap(5.5, 5.5, math.pi / 2),
                  graph.snap(35.5, 25.5, math.pi / 2, STOPPED))
        counts[mode] = (r.expansions, r.cost)
    assert len({c for _, c in counts.values()}) == 1
    assert counts["max"][0] <= min(counts["2d"][0], counts["fs"][0])
    assert counts["max"][0] < 0.6 * counts["zero"][0]     # 6227 of 12426 when written


# -- a boxed-in start is reported at once --------------------------------------------------------
def boxed_in():
    box = np.ones((12, 16))
    box[3:9, 2] = box[3:9, 8] = box[3, 2:9] = box[8, 2:9] = math.inf
    return CostMap(box)


def test_an_enclosed_start_is_reported_at_once(small_lattice):
    plan = plan_parking(boxed_in(), (4.5, 5.5, 0.0), (12.5, 5.5, 0.0), lattice=small_lattice)
    assert plan.result.status == "no_path" and plan.result.expansions == 0
    assert plan.result.reason.startswith("start enclosed: the ")
    # the planner is still usable: AD* itself agrees, after exhausting the goal's side
    assert plan.planner.plan().status == "no_path"
    # an open box is not enclosed, and the plan goes out through the door
    open_box = boxed_in().cost.copy()
    open_box[4:8, 8] = 1.0
    plan = plan_parking(CostMap(open_box), (4.5, 5.5, 0.0), (12.5, 5.5, 0.0),
                        lattice=small_lattice)
    assert plan.result.status == "solved"


@given(st.integers(0, 10**6))
@settings(max_examples=25, deadline=None)
def test_start_enclosed_never_wrong(small_lattice, seed):
    lat = small_lattice
    rng = np.random.default_rng(seed)
    cost = np.ones((9, 9))
    cost[rng.random((9, 9)) < rng.uniform(0.1, 0.5)] = math.inf
    graph = LatticeGraph(lat, CostMap(cost), heuristic="zero")
    start = free_state(graph, rng)
    goal = graph.state(int(rng.integers(9)), int(rng.integers(9)), int(rng.integers(16)), STOPPED)
    n = start_enclosed(graph, start, goal, max_states=400)
    seen, frontier = {start}, [start]
    while frontier:
        s = frontier.pop()
        for s2, _ in graph.successors(s):
            if s2 not in seen:
                seen.add(s2)
                frontier.append(s2)
    if n:
        assert goal not in seen and n == len(seen)
    elif len(seen) <= 400:
        assert goal in seen


# -- parameters are bounded --------------------------------------------------------------------
@pytest.mark.parametrize("kwargs, message", [
    ({"kappa_max": 1e-6}, r"kappa_max must be a number in \[0.05, 2\] 1/m at resolution 0.5 m"),
    ({"long_straight_m": 1e6}, r"long_straight_m must be a number in \[0.5, 20\] m, got 1000000.0"),
    ({"hfs_cap_s": 1e4}, r"hfs_cap_s must be a number in \[0.001, 20\] s"),
    ({"v_forward": math.inf}, r"v_forward must be a number in \[0.001, 20\] m/s"),
    ({"switch_penalty_s": -1}, r"switch_penalty_s must be a number in \[0, 600\] s"),
    ({"reverse_mult": 0.5}, r"reverse_mult must be a number in \[1, 100\]"),
])
def test_car_lattice_parameters_are_bounded(kwargs, message):
    with pytest.raises(ValueError, match=message):
        car_lattice(0.5, **kwargs)


def test_update_map_reports_every_changed_edge_a_planner_has_seen():
    lat = car_lattice(0.5, hfs_cap_s=4.0)
    walls = [Box(8.0, 3.0, 0, 1.0, 6.0)]
    om = obstacle_map(walls, 16.0, 12.0, 0.5)
    cm = inflate(om, lat.footprint, dangerous_cost=2.0, k_decay=2.0)
    plan = plan_parking(cm, (2.25, 8.25, 0.0), (10.75, 8.25, 0.0), lattice=lat, obstacles=om)
    graph = plan.graph
    om2 = obstacle_map(walls + [Box(8.0, 9.0, 0, 1.0, 1.0)], 16.0, 12.0, 0.5)
    cm2 = inflate(om2, lat.footprint, dangerous_cost=2.0, k_decay=2.0)
    seen = sorted(graph.generated())
    before = {s: dict(graph.successors(s)) for s in seen}
    changes = graph.update_map(costmap=cm2, obstacles=om2)
    fresh = LatticeGraph(lat, cm2, obstacles=om2)
    reported = {(ch.u, ch.v): (ch.old, ch.new) for ch in changes}
    expected = {}
    for s in seen:
        after = dict(fresh.successors(s))
        assert dict(graph.successors(s)) == after          # no stale list is kept
        for v in set(before[s]) | set(after):
            old, new = before[s].get(v, math.inf), after.get(v, math.inf)
            if old != new:
                expected[(s, v)] = (old, new)
    assert expected and all(reported.get(e) == c for e, c in expected.items())
    assert all(old != new for old, new in reported.values())
    repaired = (plan.planner.update_edges(changes), plan.planner.plan())[1]
    assert repaired.cost == astar(fresh, plan.start, plan.goal).cost
    # AD*'s values after the repair: rhs is the one-step look-ahead everywhere it searched
    p = plan.planner
    for s in set(p.g) | set(p.rhs):
        if s != p.goal:
            best = min((c + p.g.get(s2, math.inf) for s2, c in graph.successors(s)),
                       default=math.inf)
            assert p.rhs.get(s, math.inf) == best, s


# -- the heuristic's one-time tables (issue 15) -------------------------------------------------
def counting_free_space_grid(monkeypatch):
    """Count the h_FS grids the graph builds: a list of (reference, towards)."""
    from boss_tutorial.motion.lattice import graph as graph_module

    built, real = [], graph_module.free_space_grid

    def counted(lattice, ref, towards, width, height):
        built.append((tuple(ref), towards))
        return real(lattice, ref, towards, width, height)

    monkeypatch.setattr(graph_module, "free_space_grid", counted)
    return built


def test_each_planner_builds_only_its_own_fixed_ends_table(small_lattice, monkeypatch):
    """AD* asks for h(s_start, s) and A* for h(s, s_goal). AD*'s first key, h(start, goal),
    used to make the goal the fixed end: it built A*'s h_FS grid towards the goal (the
    dearer one, 25 ms on notebook 11's lot) and then the start's it really reads."""
    built = counting_free_space_grid(monkeypatch)
    graph = LatticeGraph(small_lattice, random_map(3, w=14, h=10))
    rng = np.random.default_rng(3)
    start, goal = free_state(graph, rng), free_state(graph, rng, STOPPED)
    planner = AnytimeDStar(graph, start, goal, epsilon=2.0)
    planner.plan()
    assert built == [(graph.coords[start], False)]
    moved = free_state(graph, rng)
    planner.move_start(moved)         # the new start's table, built when the robot moves
    planner.plan()
    assert built == [(graph.coords[start], False), (graph.coords[moved], False)]
    built.clear()
    astar(graph, start, goal)
    assert built == [(graph.coords[goal], True)]


@settings(max_examples=25, deadline=None, derandomize=True)
@given(seed=st.integers(0, 10**6), towards=st.booleans())
def test_free_space_grid_equals_the_table_lookup(small_lattice, seed, towards):
    """The whole-map h_FS grid (numpy, sliced by end heading) against Lattice.h_fs (one
    dictionary lookup per state) for every state of a small map."""
    from boss_tutorial.motion.lattice.heuristics import free_space_grid

    lat = small_lattice
    rng = np.random.default_rng(seed)
    w, h = 9, 7
    ref = (int(rng.integers(w)), int(rng.integers(h)), int(rng.integers(16)),
           int(rng.integers(3)))
    grid = free_space_grid(lat, ref, towards, w, h).reshape(h, w, 16, 3)
    for iy in range(h):
        for ix in range(w):
            for ith in range(16):
                for iv in range(3):
                    s = (ix, iy, ith, iv)
                    expected = lat.h_fs(s, ref) if towards else lat.h_fs(ref, s)
                    assert grid[iy, ix, ith, iv] == expected, (s, ref, towards)


@settings(max_examples=30, deadline=None, derandomize=True)
@given(seed=st.integers(0, 10**6), mode=st.sampled_from(["max", "2d", "fs"]),
       calls=st.lists(st.tuples(st.sampled_from(["to", "from", "pair", "rpair", "map"]),
                                st.integers(0, 5), st.integers(0, 11)),
                      min_size=1, max_size=30))
def test_kept_heuristic_values_do_not_depend_on_the_order_of_questions(small_lattice, seed,
                                                                       mode, calls):
    """heuristic_to, heuristic_from and heuristic(a, b) keep values per fixed end; asked in
    any order and orientation, and after the map changes, they return h(a, b) =
    max(h_2D, h_FS) (or one of them), computed afresh from a new graph's h_2d and h_fs."""
    cm = random_map(seed % 50, w=12, h=9)
    graph = LatticeGraph(small_lattice, cm, heuristic=mode)
    oracle = LatticeGraph(small_lattice, cm, heuristic=mode)
    rng = np.random.default_rng(seed)
    ends = [free_state(graph, rng, iv) for iv in (FORWARD, STOPPED, REVERSE, FORWARD,
                                                  STOPPED, REVERSE)]
    others = ends + [free_state(graph, rng, iv) for iv in (FORWARD, STOPPED, REVERSE)] + [
        int(rng.integers(len(graph.coords))) for _ in range(3)]  # a few in collision too

    def expected(a, b):
        if a == b:
            return 0
        h2, hf = oracle.h_2d(a, b), oracle.h_fs(a, b)
        return {"max": max(h2, hf), "2d": h2, "fs": hf}[mode]

    asked = []
    for how, i, j in calls:
        ref, other = ends[i], others[j]
        if how == "map":   # a dangerous band across the map: h_2D changes, h_FS does not
            cost = cm.cost.copy()
            cost[:, (i + j) % 12][np.isfinite(cost[:, (i + j) % 12])] = 4.0
            cm = CostMap(cost, resolution=1.0)
            graph.update_map(cm)
            oracle = LatticeGraph(small_lattice, cm, heuristic=mode)
            for a, b in asked:          # what was asked before must not be answered stale
                assert graph.heuristic(a, b) == expected(a, b), ("after update_map", a, b)
            continue
        asked.append((other, ref) if how in ("to", "pair") else (ref, other))
        if how == "to":
            assert graph.heuristic_to(ref)(other) == expected(other, ref)
        elif how == "from":
            assert graph.heuristic_from(ref)(other) == expected(ref, other)
        elif how == "pair":
            assert graph.heuristic(other, ref) == expected(other, ref)
        else:
            assert graph.heuristic(ref, other) == expected(ref, other)


@pytest.mark.parametrize("mode", ["max", "2d"])
def test_update_map_forgets_kept_heuristic_values(small_lattice, mode):
    """h_2D reads the map: after update_map every kept value is recomputed (a dangerous
    band across a free map makes the way from one side to the other dearer)."""
    graph = LatticeGraph(small_lattice, CostMap(np.ones((9, 14)), resolution=1.0),
                         heuristic=mode)
    a, b = graph.state(1, 4, 0, FORWARD), graph.state(12, 4, 0, STOPPED)
    h_from, h_to = graph.heuristic_from(a), graph.heuristic_to(b)
    before = (graph.heuristic(a, b), h_from(b), h_to(a))
    cost = np.ones((9, 14))
    cost[:, 6:8] = 6.0
    graph.update_map(CostMap(cost, resolution=1.0))
    fresh = LatticeGraph(small_lattice, CostMap(cost, resolution=1.0), heuristic=mode)
    after = fresh.heuristic(a, b)
    assert after > before[0]
    assert graph.heuristic(a, b) == graph.heuristic_from(a)(b) == after
    assert graph.heuristic_to(b)(a) == after
