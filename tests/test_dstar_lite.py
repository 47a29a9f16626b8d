"""D* Lite against independent oracles, and the unknown-terrain driver.

Oracles: networkx Dijkstra on a graph built here, independently of GridGraph, from the
cost array with the Moving AI movement rules and the same integer edge formula; brute force
over all simple paths of tiny explicit graphs.
"""

from __future__ import annotations

import itertools
import math
import random

import networkx as nx
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from boss_tutorial.search import COST_SCALE, DIAGONAL_COST, STRAIGHT_COST, ExplicitGraph, Trace
from boss_tutorial.search.dstar_lite import DStarLite
from boss_tutorial.search.graph import EdgeChange
from boss_tutorial.search.trace import TraceReplay
from boss_tutorial.sim.unknown_terrain import run_unknown_terrain
from boss_tutorial.world import GridGraph

INF = math.inf
MULTIPLIERS = (1.0, 1.0, 2.5, 10.0, 253.0, INF)  # free, dangerous, very dangerous, lethal


# -- oracles ----------------------------------------------------------------------------
def nx_grid(cost: np.ndarray) -> nx.DiGraph:
    """The 8-connected grid of ``cost`` with Moving AI's rules, built from scratch."""
    h, w = cost.shape
    G = nx.DiGraph()
    for y in range(h):
        for x in range(w):
            G.add_node(y * w + x)
            if not math.isfinite(cost[y, x]):
                continue
            for dx in (-1, 0, 1):
                for dy in (-1, 0, 1):
                    tx, ty = x + dx, y + dy
                    if (dx, dy) == (0, 0) or not (0 <= tx < w and 0 <= ty < h):
                        continue
                    if not math.isfinite(cost[ty, tx]):
                        continue
                    diagonal = dx != 0 and dy != 0
                    if diagonal and not (math.isfinite(cost[y, tx])
                                         and math.isfinite(cost[ty, x])):
                        continue  # no corner cutting
                    base = DIAGONAL_COST if diagonal else STRAIGHT_COST
                    mean = (cost[y, x] + cost[ty, tx]) / 2.0
                    length = math.sqrt(2.0) if diagonal else 1.0
                    c = base if mean == 1.0 else max(
                        base, math.ceil(COST_SCALE * length * mean - 1e-9))
                    G.add_edge(y * w + x, ty * w + tx, weight=c)
    return G


def oracle_cost(cost: np.ndarray, s, t) -> float:
    if s == t:
        return 0
    try:
        return nx.dijkstra_path_length(nx_grid(cost), s, t)
    except nx.NetworkXNoPath:
        return INF


def brute_force_cost(graph: ExplicitGraph, s, t) -> float:
    """Cheapest simple path by enumerating every ordering of intermediate states."""
    if s == t:
        return 0
    others = [v for v in graph.states if v not in (s, t)]
    best = INF
    for k in range(len(others) + 1):
        for mid in itertools.permutations(others, k):
            seq = (s, *mid, t)
            c = sum(graph.cost(a, b) for a, b in zip(seq, seq[1:]))
            best = min(best, c)
    return best


def path_cost(graph, path) -> float:
    return sum(graph.cost(a, b) for a, b in zip(path, path[1:]))


def check_result(planner, r, expected, where):
    """The reported cost equals the oracle, is never too low, and the path is real."""
    assert not (r.cost < expected), f"{where}: too-low cost {r.cost} < optimal {expected}"
    assert r.cost == expected, f"{where}: cost {r.cost}, oracle {expected}"
    if expected == INF:
        assert r.status == "no_path" and r.path == []
    else:
        assert r.status == "solved"
        assert r.path[0] == planner.start and r.path[-1] == planner.goal
        assert path_cost(planner.graph, r.path) == r.cost
        assert planner.rhs.get(planner.start, INF) == r.cost


def random_grid(rng, w, h, density=0.25):
    cost = np.ones((h, w))
    for y in range(h):
        for x in range(w):
            u = rng.random()
            if u < density:
                cost[y, x] = INF
            elif u < density + 0.15:
                cost[y, x] = rng.choice((2.5, 10.0, 253.0))
    return cost


# -- random edge changes and moves on grids (hypothesis) ---------------------------------
def run_random_grid_episode(seed, rounds=7):
    rng = random.Random(seed)
    w, h = rng.randint(3, 9), rng.randint(3, 9)
    cost = random_grid(rng, w, h, rng.choice((0.1, 0.25, 0.4)))
    free = [(x, y) for y in range(h) for x in range(w) if math.isfinite(cost[y, x])]
    if len(free) < 2:
        cost[0, 0] = cost[h - 1, w - 1] = 1.0
        free = [(0, 0), (w - 1, h - 1)]
    sx, sy = rng.choice(free)
    gx, gy = rng.choice(free)
    grid = GridGraph(cost)
    planner = DStarLite(grid, grid.state(sx, sy), grid.state(gx, gy))
    for step in range(rounds):
        r = planner.plan()
        expected = oracle_cost(grid.costmap.cost, planner.start, planner.goal)
        check_result(planner, r, expected, f"seed {seed} round {step}")
        # move the robot: along the path, or jump anywhere free (k_m must cope with both)
        if r.path and len(r.path) > 1 and rng.random() < 0.7:
            planner.move_start(r.path[min(len(r.path) - 1, rng.randint(1, 3))])
        elif rng.random() < 0.5:
            free_now = [s for s in range(grid.num_states) if not grid.is_lethal(s)]
            planner.move_start(rng.choice(free_now))
        changes = []
        for _ in range(rng.randint(1, 6)):
            x, y = rng.randrange(w), rng.randrange(h)
            changes += grid.set_cells([(x, y)], rng.choice(MULTIPLIERS))
        planner.update_edges(changes)
    r = planner.plan()
    check_result(planner, r, oracle_cost(grid.costmap.cost, planner.start, planner.goal),
                 f"seed {seed} final")


@settings(max_examples=60, deadline=None, derandomize=True)
@given(seed=st.integers(0, 10**9))
def test_random_changes_and_moves_match_dijkstra(seed):
    run_random_grid_episode(seed)


@settings(max_examples=40, deadline=None, derandomize=True)
@given(seed=st.integers(0, 10**9))
def test_moves_without_edge_changes_keep_the_keys_heuristic_from_the_new_start(seed):
    # the keys read h(s_start, s) through a function kept per start (h_start): a move with
    # no edge change in between must make it again
    rng = random.Random(seed)
    w, h = rng.randint(3, 9), rng.randint(3, 9)
    cost = random_grid(rng, w, h, 0.2)
    cost[0, 0] = cost[h - 1, w - 1] = 1.0
    grid = GridGraph(cost)
    planner = DStarLite(grid, 0, grid.num_states - 1)
    free = [s for s in range(grid.num_states) if not grid.is_lethal(s)]
    for step in range(5):
        r = planner.plan()
        check_result(planner, r, oracle_cost(grid.costmap.cost, planner.start, planner.goal),
                     f"seed {seed} move {step}")
        planner.move_start(rng.choice(free))
        assert all(planner.h_start(s) == grid.heuristic(planner.start, s) for s in free)


def test_many_fixed_seeds_match_dijkstra():
    for seed in range(40):
        run_random_grid_episode(seed, rounds=5)


def test_spec_scenario_move_three_steps_toggle_eight_cells():
    """design choices §6 test 3: move 3 steps, toggle 8 random cells, 90 replans."""
    n = 0
    for seed in range(30):
        rng = random.Random(1000 + seed)
        cost = random_grid(rng, 14, 14, 0.2)
        cost[0, 0] = cost[13, 13] = 1.0
        grid = GridGraph(cost)
        planner = DStarLite(grid, 0, grid.num_states - 1)
        for _ in range(3):
            r = planner.plan()
            check_result(planner, r, oracle_cost(grid.costmap.cost, planner.start,
                                                 planner.goal), f"seed {seed}")
            n += 1
            for _ in range(3):
                s = planner.next_step()
                if s is not None:
                    planner.move_start(s)
            changes = []
            for _ in range(8):
                x, y = rng.randrange(14), rng.randrange(14)
                if grid.state(x, y) in (planner.start, planner.goal):
                    continue
                m = 1.0 if grid.is_lethal(grid.state(x, y)) else INF
                changes += grid.set_cells([(x, y)], m)
            planner.update_edges(changes)
    assert n == 90


# -- brute force on tiny explicit graphs ----------------------------------------------------
def tiny_graph(rng, n):
    """A random digraph on n states, its costs and a consistent heuristic.

    Costs only ever change to values >= the base cost (or inf), so the truncated
    shortest-path distance of the base graph stays consistent and admissible.
    """
    base = {}
    for u in range(n):
        for v in range(n):
            if u != v and rng.random() < 0.45:
                base[(u, v)] = rng.randint(1, 9)
    G = nx.DiGraph()
    G.add_nodes_from(range(n))
    G.add_weighted_edges_from((u, v, c) for (u, v), c in base.items())
    dist = dict(nx.all_pairs_dijkstra_path_length(G))
    cap = rng.randint(0, 12)

    def h(a, b):
        return min(dist[a].get(b, INF), cap)

    edges = [(u, v, c) for (u, v), c in base.items()]
    # every state appears in the graph even without edges
    edges += [(u, u, INF) for u in range(n)]
    return ExplicitGraph(edges, h), base


@settings(max_examples=80, deadline=None, derandomize=True)
@given(seed=st.integers(0, 10**9))
def test_tiny_explicit_graphs_match_brute_force(seed):
    rng = random.Random(seed)
    n = rng.randint(2, 6)
    graph, base = tiny_graph(rng, n)
    start, goal = rng.randrange(n), rng.randrange(n)
    planner = DStarLite(graph, start, goal)
    for step in range(6):
        r = planner.plan()
        check_result(planner, r, brute_force_cost(graph, planner.start, planner.goal),
                     f"seed {seed} step {step}")
        if rng.random() < 0.6:
            planner.move_start(r.path[1] if len(r.path) > 1 else rng.randrange(n))
        changes = []
        for (u, v), c in base.items():
            if rng.random() < 0.3:
                changes += graph.set_cost(u, v, rng.choice((c, c + rng.randint(1, 9), INF)))
        planner.update_edges(changes)


# -- hand-made cases -----------------------------------------------------------------------
WALL = ["....#....",
        "....#....",
        "....#....",
        "........."]


def test_goal_unreachable_then_reachable_again():
    grid = GridGraph.from_strings(WALL)
    planner = DStarLite(grid, grid.state(0, 0), grid.state(8, 0))
    r = planner.plan()
    check_result(planner, r, oracle_cost(grid.costmap.cost, planner.start, planner.goal),
                 "open")
    planner.update_edges(grid.block([(4, 3)]))      # close the gap under the wall
    r = planner.plan()
    assert r.status == "no_path" and r.cost == INF and r.path == []
    assert planner.next_step() is None
    planner.update_edges(grid.free([(4, 3)]))       # and open it again
    r = planner.plan()
    check_result(planner, r, oracle_cost(grid.costmap.cost, planner.start, planner.goal),
                 "reopened")
    assert r.cost == 6 * DIAGONAL_COST + 2 * STRAIGHT_COST  # 3 diagonals, 2 steps, 3 diagonals


def test_no_path_terminates():
    grid = GridGraph.from_strings(["..#..", "..#..", "..#.."])
    planner = DStarLite(grid, grid.state(0, 0), grid.state(4, 2))
    r = planner.plan()
    assert r.status == "no_path" and not r and r.cost == INF
    assert "rhs(s_start)" in r.reason
    assert r.expansions == len([s for s in planner.g if planner.g[s] < INF])
    assert planner.plan().expansions == 0  # nothing left to do


def test_start_equals_goal():
    grid = GridGraph.from_strings(["...", "..."])
    planner = DStarLite(grid, 2, 2)
    r = planner.plan()
    assert (r.status, r.path, r.cost, r.expansions) == ("solved", [2], 0, 0)
    assert planner.next_step() is None


def test_cost_is_read_from_rhs_not_g():
    """Subtle point 2: the optimised loop can stop with g(s_start) = inf."""
    grid = GridGraph.from_strings(["....."])
    planner = DStarLite(grid, grid.state(0, 0), grid.state(4, 0))
    r = planner.plan()
    assert planner.g.get(planner.start, INF) == INF      # the paper's test would say no path
    assert planner.rhs[planner.start] == 4 * STRAIGHT_COST == r.cost
    assert r.status == "solved" and len(r.path) == 5


def test_k_m_grows_only_when_edges_change():
    grid = GridGraph.from_strings(["......", "......"])
    planner = DStarLite(grid, grid.state(0, 0), grid.state(5, 0))
    planner.plan()
    planner.move_start(grid.state(1, 0))
    planner.move_start(grid.state(2, 0))
    assert planner.k_m == 0 and planner.s_last == grid.state(0, 0)
    planner.update_edges(grid.block([(4, 0)]))
    assert planner.k_m == 2 * STRAIGHT_COST and planner.s_last == grid.state(2, 0)
    planner.update_edges([])                       # nothing changed: k_m stays
    assert planner.k_m == 2 * STRAIGHT_COST
    check_result(planner, planner.plan(), oracle_cost(grid.costmap.cost, planner.start,
                                                      planner.goal), "after block")


def test_repeated_changes_of_one_edge_are_merged():
    g = ExplicitGraph([("A", "B", 5), ("B", "C", 5), ("A", "C", 20)])
    planner = DStarLite(g, "A", "C")
    planner.plan()
    changes = g.set_cost("A", "C", 3) + g.set_cost("A", "C", 30)   # down, then up
    planner.update_edges(changes)
    r = planner.plan()
    assert (r.path, r.cost) == (["A", "B", "C"], 10)


def test_replanning_expands_fewer_states_than_the_first_plan():
    rng = random.Random(7)
    cost = random_grid(rng, 40, 40, 0.15)
    cost[0, 0] = cost[39, 39] = 1.0
    grid = GridGraph(cost)
    planner = DStarLite(grid, 0, grid.num_states - 1)
    first = planner.plan()
    middle = len(first.path) // 2
    planner.move_start(first.path[middle])           # the robot drives half way
    planner.update_edges(grid.block([grid.xy(first.path[middle + 2])]))  # and sees a rock
    second = planner.plan()
    check_result(planner, second, oracle_cost(grid.costmap.cost, planner.start,
                                              planner.goal), "replan")
    assert second.expansions < first.expansions / 3


# -- API, budget, validation, trace -----------------------------------------------------------
def test_budget_resumes_to_the_same_answer():
    rng = random.Random(3)
    cost = random_grid(rng, 12, 12, 0.2)
    cost[0, 0] = cost[11, 11] = 1.0
    whole = DStarLite(GridGraph(cost), 0, 143).plan()
    planner = DStarLite(GridGraph(cost), 0, 143)
    total, calls = 0, 0
    while True:
        r = planner.plan(max_expansions=5)
        total += r.expansions
        calls += 1
        assert r.expansions <= 5
        if r.status != "budget_exhausted":
            break
        assert r.path == [] and r.cost == INF
    assert (r.status, r.cost, r.path) == (whole.status, whole.cost, whole.path)
    assert total == whole.expansions and calls > 1


def test_bad_input_raises_and_leaves_the_planner_unchanged():
    grid = GridGraph.from_strings(["..#", "..."])
    with pytest.raises(ValueError, match="start"):
        DStarLite(grid, grid.state(2, 0), 0)
    with pytest.raises(ValueError, match="goal"):
        DStarLite(grid, 0, 99)
    planner = DStarLite(grid, 0, grid.state(2, 1))
    planner.plan()
    with pytest.raises(ValueError, match="start"):
        planner.move_start(grid.state(2, 0))
    assert planner.start == 0
    good = EdgeChange(0, 1, STRAIGHT_COST, 2 * STRAIGHT_COST)
    rhs_before, km_before = dict(planner.rhs), planner.k_m
    planner.move_start(1)
    with pytest.raises(ValueError, match="cost"):
        planner.update_edges([good, EdgeChange(1, 0, STRAIGHT_COST, -3)])
    with pytest.raises(ValueError, match="integer"):
        planner.update_edges([EdgeChange(1, 0, STRAIGHT_COST, 1.5)])
    with pytest.raises(ValueError, match="EdgeChange"):
        planner.update_edges([(0, 1)])
    assert planner.rhs == rhs_before and planner.k_m == km_before
    for bad in (0, -1, 2.5, True):
        with pytest.raises(ValueError, match="max_expansions"):
            planner.plan(max_expansions=bad)
    with pytest.raises(ValueError, match="time_limit"):
        planner.plan(time_limit=float("nan"))


def test_trace_records_the_run_and_does_not_change_it():
    rng = random.Random(11)
    cost = random_grid(rng, 10, 8, 0.2)
    cost[0, 0] = cost[7, 9] = 1.0
    results = []
    for trace in (None, Trace()):
        grid = GridGraph(cost.copy())
        planner = DStarLite(grid, 0, grid.num_states - 1, trace=trace)
        r1 = planner.plan()
        planner.move_start(r1.path[1])
        planner.update_edges(grid.block([grid.xy(r1.path[3])]))
        r2 = planner.plan()
        results.append((r1.cost, r1.path, r1.expansions, r2.cost, r2.path, r2.expansions))
    assert results[0] == results[1]
    assert len(trace.expansions()) == results[1][2] + results[1][5]
    iterations = trace.of_kind("iteration")
    assert [e["index"] for e in iterations] == [0, 1]
    assert iterations[1]["k_m"] == planner.k_m > 0
    assert len(trace.of_kind("edge_change")) > 0 and len(trace.of_kind("start_moved")) == 1
    # the replay ends with exactly the planner's U, g and rhs
    snap = TraceReplay(trace).at(len(trace) - 1)
    assert snap.OPEN == planner.OPEN.key_of
    assert {s: v for s, v in snap.g.items() if v < INF} == \
        {s: v for s, v in planner.g.items() if v < INF}
    assert {s: v for s, v in snap.rhs.items() if v < INF} == \
        {s: v for s, v in planner.rhs.items() if v < INF}
    assert snap.solution["cost"] == results[1][3]


# -- the unknown-terrain driver ------------------------------------------------------------
def known_map_at(true_cost, run, step):
    """The robot's map after ``step``, rebuilt from the cells revealed so far."""
    known = np.ones_like(true_cost)
    for st_ in run.steps[: step + 1]:
        for x, y in st_.revealed:
            known[y, x] = true_cost[y, x]
    return known


def solvable_map(seed, size, density):
    rng = random.Random(seed)
    while True:
        cost = random_grid(rng, size, size, density)
        cost[0, 0] = cost[size - 1, size - 1] = 1.0
        if oracle_cost(cost, 0, size * size - 1) < INF:
            return cost


@pytest.mark.parametrize("planner", ["dstar_lite", "astar"])
def test_driver_reaches_the_goal_safely_and_replans_optimally(planner):
    for seed in range(6):
        size = 8 + 3 * seed
        cost = solvable_map(seed, size, 0.3)
        world = GridGraph(cost)
        goal = size * size - 1
        run = run_unknown_terrain(world, 0, goal, planner=planner)
        assert run.reached_goal, run.reason
        assert run.trajectory[0] == 0 and run.trajectory[-1] == goal
        for a, b in zip(run.trajectory, run.trajectory[1:]):
            assert not world.is_lethal(b), "the robot entered a lethal cell"
            assert world.cost(a, b) < INF
        assert run.travelled_cost == path_cost(world, run.trajectory)
        assert run.travelled_cost >= oracle_cost(cost, 0, goal)
        for i, st_ in enumerate(run.steps):
            assert st_.position == run.trajectory[i]
            if st_.replanned:
                expected = oracle_cost(known_map_at(cost, run, i), st_.position, goal)
                assert st_.cost == expected, f"{planner} seed {seed} step {i}"
                assert len(st_.touched) == st_.expansions
        assert np.array_equal(run.known.costmap.cost, known_map_at(cost, run, len(run.steps)))


def test_driver_dstar_lite_and_astar_agree_and_dstar_expands_less():
    totals = {"dstar_lite": 0, "astar": 0}
    for seed in range(5):
        cost = solvable_map(100 + seed, 25, 0.25)
        world = GridGraph(cost)
        runs = {p: run_unknown_terrain(world, 0, 624, planner=p, record_touched=False)
                for p in totals}
        for p, run in runs.items():
            assert run.reached_goal
            totals[p] += run.total_expansions
        # the first plan sees the same map, so both plan the same cost
        assert runs["dstar_lite"].steps[0].cost == runs["astar"].steps[0].cost
    assert totals["dstar_lite"] < totals["astar"]


def test_driver_stops_when_the_goal_is_walled_in():
    world = GridGraph.from_strings([".....", "...##", "...#."])
    run = run_unknown_terrain(world, 0, world.state(4, 2))
    assert not run.reached_goal and "no path" in run.reason
    assert run.steps[-1].cost == INF


def test_driver_with_a_partly_known_map_and_a_bigger_sensor():
    cost = solvable_map(5, 15, 0.3)
    world = GridGraph(cost)
    prior = GridGraph(np.where(np.arange(15)[None, :] < 5, cost, 1.0))  # left third known
    run = run_unknown_terrain(world, 0, 224, known=prior, sensor_radius=2)
    assert run.reached_goal
    assert prior.costmap.cost[0, 10] == 1.0  # the prior map was copied, not changed
    assert {(x, y) for x, y in run.steps[0].revealed} == {
        (x, y) for x in range(3) for y in range(3)}


def test_driver_rejects_bad_input():
    world = GridGraph.from_strings(["..#", "..."])
    with pytest.raises(ValueError, match="planner"):
        run_unknown_terrain(world, 0, 4, planner="dijkstra")
    with pytest.raises(ValueError, match="sensor_radius"):
        run_unknown_terrain(world, 0, 4, sensor_radius=0)
    with pytest.raises(ValueError, match="goal"):
        run_unknown_terrain(world, 0, 2)
    with pytest.raises(ValueError, match="known map"):
        run_unknown_terrain(world, 0, 4, known=GridGraph(np.ones((3, 3))))


def test_driver_with_adstar_if_available():
    pytest.importorskip("boss_tutorial.search.anytime_dstar")
    cost = solvable_map(3, 12, 0.3)
    world = GridGraph(cost)
    run = run_unknown_terrain(world, 0, 143, planner="adstar")
    assert run.reached_goal
    for i, st_ in enumerate(run.steps):
        if st_.replanned:
            assert st_.cost == oracle_cost(known_map_at(cost, run, i), st_.position, 143)
