"""Incremental planners in any order a user may call them, against a fresh A*.

A robot can be pushed, relocalise, or be placed anywhere by a student's widget, so the
start moves to *any* free cell (on the path or not, reachable or not), edge costs change
(cells blocked, freed, made dangerous), and ``plan()`` is called once, twice or not at
all in between. After every ``plan()`` the answer must equal a fresh A* on the current
map: the same status and cost, and a path that starts at the start, ends at the goal,
uses only edges the graph has and costs what the planner reports. Anytime answers
(epsilon > 1) must be within the bound they report.

Issue 10 found D* Lite wrong after moves off the path (31 of 2,770 random moves); these
are the tests that would have found it.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from oracles import nx_cost, nx_grid

from boss_tutorial.search import NO_PATH, SOLVED, astar
from boss_tutorial.search.anytime_dstar import AnytimeDStar
from boss_tutorial.search.ara_star import ARAStar
from boss_tutorial.search.dstar_lite import DStarLite
from boss_tutorial.world import GridGraph

INF = math.inf
MULTIPLIERS = (1.0, 1.0, 2.0, 5.0, INF)  # free, dangerous, lethal


def grid_strategy():
    """A small random grid of free, dangerous and lethal cells."""
    return st.tuples(st.integers(2, 7), st.integers(2, 7), st.integers(0, 10**9))


def make_grid(spec):
    w, h, seed = spec
    rng = np.random.default_rng(seed)
    u = rng.random((h, w))
    cost = np.ones((h, w))
    cost[u < 0.35] = rng.choice((2.0, 5.0, 25.0), size=(h, w))[u < 0.35]
    cost[u < 0.2] = INF
    cost[0, 0] = cost[h - 1, w - 1] = 1.0
    return GridGraph(cost)


OPERATION = st.one_of(
    st.tuples(st.just("plan"), st.just(0), st.just(0)),
    st.tuples(st.just("plan"), st.just(0), st.just(0)),
    st.tuples(st.just("move"), st.integers(0, 10**6), st.just(0)),
    st.tuples(st.just("set"), st.integers(0, 10**6), st.integers(0, len(MULTIPLIERS) - 1)),
    st.tuples(st.just("set2"), st.integers(0, 10**6), st.integers(0, len(MULTIPLIERS) - 1)),
)


def fresh_astar(grid, start, goal):
    """A fresh A* on the current map (``inf`` when there is no path)."""
    r = astar(grid, start, goal)
    return r.cost if r.status == SOLVED else INF


def check_answer(grid, planner, r, where, bound_ok=False):
    """Compare ``r`` with a fresh A* (and networkx Dijkstra as a second oracle)."""
    s, t = planner.start, planner.goal
    optimal = fresh_astar(grid, s, t)
    assert optimal == nx_cost(nx_grid(grid.costmap.cost), s, t), where
    if optimal == INF:
        assert r.status == NO_PATH and r.path == [] and r.cost == INF, (where, r)
        return
    assert r.status == SOLVED, (where, r)
    path = r.path
    assert path[0] == s and path[-1] == t, (where, path)
    total = 0
    for a, b in zip(path, path[1:]):
        c = grid.cost(a, b)
        assert c < INF, (where, "the path uses a missing edge", a, b)
        total += c
    assert total == r.cost, (where, total, r.cost)
    if bound_ok:
        assert r.epsilon >= 1 and r.cost <= r.epsilon * optimal + 1e-9, (where, r, optimal)
    else:
        assert r.cost == optimal and r.epsilon == 1.0, (where, r.cost, optimal, r.reason)
    assert not getattr(r, "heuristic_inconsistent", False), where


def run_operations(grid, planner, ops, bound_ok=False):
    """Apply ``ops`` to ``planner``; check every plan() against a fresh A*."""
    free_cells = lambda: [s for s in range(grid.num_states) if not grid.is_lethal(s)]  # noqa: E731
    r = planner.plan()
    check_answer(grid, planner, r, "first plan", bound_ok)
    for i, (op, a, b) in enumerate(ops):
        where = f"step {i}: {op} {a} {b}"
        if op == "plan":
            r = planner.plan()
            check_answer(grid, planner, r, where, bound_ok)
        elif op == "move":
            cells = free_cells()
            planner.move_start(cells[a % len(cells)])
        else:  # set one cell, or a 2 x 2 block, to a multiplier
            x, y = grid.xy(a % grid.num_states)
            cells = [(x, y)] if op == "set" else [
                (cx, cy) for cx in (x, x + 1) for cy in (y, y + 1)
                if cx < grid.width and cy < grid.height]
            keep = {grid.xy(planner.start), grid.xy(planner.goal)}  # the robot and the goal
            cells = [c for c in cells if c not in keep]
            if cells:
                planner.update_edges(grid.set_cells(cells, MULTIPLIERS[b]))
    r = planner.plan()
    check_answer(grid, planner, r, "last plan", bound_ok)


@settings(max_examples=250, deadline=None, derandomize=True)
@given(spec=grid_strategy(), ends=st.tuples(st.integers(0, 10**6), st.integers(0, 10**6)),
       ops=st.lists(OPERATION, max_size=14))
def test_dstar_lite_in_any_order_matches_a_fresh_astar(spec, ends, ops):
    grid = make_grid(spec)
    free = [s for s in range(grid.num_states) if not grid.is_lethal(s)]
    start, goal = free[ends[0] % len(free)], free[ends[1] % len(free)]
    run_operations(grid, DStarLite(grid, start, goal), ops)


@settings(max_examples=120, deadline=None, derandomize=True)
@given(spec=grid_strategy(), ends=st.tuples(st.integers(0, 10**6), st.integers(0, 10**6)),
       ops=st.lists(OPERATION, max_size=12))
def test_adstar_epsilon_one_in_any_order_matches_a_fresh_astar(spec, ends, ops):
    grid = make_grid(spec)
    free = [s for s in range(grid.num_states) if not grid.is_lethal(s)]
    start, goal = free[ends[0] % len(free)], free[ends[1] % len(free)]
    run_operations(grid, AnytimeDStar(grid, start, goal, epsilon=1.0), ops)


@settings(max_examples=120, deadline=None, derandomize=True)
@given(spec=grid_strategy(), ends=st.tuples(st.integers(0, 10**6), st.integers(0, 10**6)),
       ops=st.lists(OPERATION, max_size=12),
       eps=st.sampled_from([1.5, 2.0, 3.0]), budget=st.integers(1, 6))
def test_adstar_anytime_in_any_order_stays_within_its_bound(spec, ends, ops, eps, budget):
    """Budgeted calls publish epsilon > 1 answers: each within the bound it reports; a
    call without a budget converges to the optimum."""
    grid = make_grid(spec)
    free = [s for s in range(grid.num_states) if not grid.is_lethal(s)]
    start, goal = free[ends[0] % len(free)], free[ends[1] % len(free)]
    planner = AnytimeDStar(grid, start, goal, epsilon=eps, epsilon_step=0.5)
    for i, (op, a, b) in enumerate(ops):
        if op == "plan":
            r = planner.plan(max_expansions=budget)
            if r.status != "budget_exhausted":
                check_answer(grid, planner, r, f"budgeted step {i}", bound_ok=True)
                assert r.status == NO_PATH or r.epsilon <= eps
        elif op == "move":
            cells = [s for s in range(grid.num_states) if not grid.is_lethal(s)]
            planner.move_start(cells[a % len(cells)])
        else:
            x, y = grid.xy(a % grid.num_states)
            if (x, y) not in {grid.xy(planner.start), grid.xy(planner.goal)}:
                planner.update_edges(grid.set_cells([(x, y)], MULTIPLIERS[b]))
    check_answer(grid, planner, planner.plan(), "converged")


@settings(max_examples=100, deadline=None, derandomize=True)
@given(spec=grid_strategy(), ends=st.tuples(st.integers(0, 10**6), st.integers(0, 10**6)),
       eps=st.sampled_from([1.0, 1.5, 2.0, 4.0]), budgets=st.lists(st.integers(1, 5),
                                                                    max_size=6))
def test_ara_star_resumed_in_any_slices_matches_a_fresh_astar(spec, ends, eps, budgets):
    """ARA* is not incremental (no moves, no edge changes): what applies is calling
    plan() in budget slices, and twice; every answer within its bound, the last optimal."""
    grid = make_grid(spec)
    free = [s for s in range(grid.num_states) if not grid.is_lethal(s)]
    start, goal = free[ends[0] % len(free)], free[ends[1] % len(free)]
    planner = ARAStar(grid, start, goal, epsilon=eps, epsilon_step=0.5)
    for i, n in enumerate(budgets):
        r = planner.plan(max_expansions=n)
        if r.status == SOLVED:
            check_answer(grid, planner, r, f"slice {i}", bound_ok=True)
    check_answer(grid, planner, planner.plan(), "converged")
    check_answer(grid, planner, planner.plan(), "plan twice")


class AlwaysRekey(DStarLite):
    """D* Lite as the paper writes it: the lazy re-keying test on every expansion."""

    @property
    def keys_exact(self):
        return False


BUDGETED = st.one_of(OPERATION, st.tuples(st.just("slice"), st.integers(1, 6), st.just(0)))


def _state(planner):
    return (dict(planner.g), dict(planner.rhs), dict(planner.OPEN.key_of), planner.k_m,
            planner.start)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(spec=grid_strategy(), ends=st.tuples(st.integers(0, 10**6), st.integers(0, 10**6)),
       ops=st.lists(BUDGETED, max_size=14))
def test_dstar_lite_skips_the_rekeying_test_only_where_it_cannot_fire(spec, ends, ops):
    """While ``keys_exact`` holds, every key in U is its state's key now, and skipping the
    test changes nothing: the same expansions, g, rhs and U as the paper's loop, in any
    order of moves, edge changes, whole plans and budget slices."""
    grid, twin = make_grid(spec), make_grid(spec)
    free = [s for s in range(grid.num_states) if not grid.is_lethal(s)]
    start, goal = free[ends[0] % len(free)], free[ends[1] % len(free)]
    fast, paper = DStarLite(grid, start, goal), AlwaysRekey(twin, start, goal)
    for i, (op, a, b) in enumerate([("plan", 0, 0)] + ops + [("plan", 0, 0)]):
        where = f"step {i}: {op} {a} {b}"
        if fast.keys_exact:
            for s, k in fast.OPEN.key_of.items():
                assert k == fast.calculate_key(s), (where, s, k)
        if op in ("plan", "slice"):
            budget = a if op == "slice" else None
            r1, r2 = fast.plan(max_expansions=budget), paper.plan(max_expansions=budget)
            assert (r1.status, r1.cost, r1.path, r1.expansions) == \
                   (r2.status, r2.cost, r2.path, r2.expansions), where
        elif op == "move":
            cells = [s for s in range(grid.num_states) if not grid.is_lethal(s)]
            fast.move_start(cells[a % len(cells)])
            paper.move_start(cells[a % len(cells)])
        else:
            x, y = grid.xy(a % grid.num_states)
            cells = [(x, y)] if op == "set" else [
                (cx, cy) for cx in (x, x + 1) for cy in (y, y + 1)
                if cx < grid.width and cy < grid.height]
            keep = {grid.xy(fast.start), grid.xy(fast.goal)}
            cells = [c for c in cells if c not in keep]
            if cells:
                fast.update_edges(grid.set_cells(cells, MULTIPLIERS[b]))
                paper.update_edges(twin.set_cells(cells, MULTIPLIERS[b]))
        assert _state(fast) == _state(paper), where


def test_keys_exact_until_the_first_move_or_edge_change():
    grid = make_grid((6, 6, 3))
    planner = DStarLite(grid, 0, grid.num_states - 1)
    planner.plan()
    assert planner.keys_exact
    planner.move_start(planner.next_step())
    assert not planner.keys_exact  # a move: the keys in U were made for the old start
    planner.catch_up_start()
    stale = [s for s, k in planner.OPEN.key_of.items() if k != planner.calculate_key(s)]
    assert stale and all(planner.OPEN.key_of[s] < planner.calculate_key(s) for s in stale)
    # Edges change, the robot stays: the grid's octile h does not read the map, so it
    # keeps h_start and the keys stay exact ...
    other = DStarLite(grid, 0, grid.num_states - 1)
    other.plan()
    other.update_edges(grid.set_cells([grid.xy(other.extract_path()[0][2])], 5.0))
    assert other.keys_exact
    assert all(k == other.calculate_key(s) for s, k in other.OPEN.key_of.items())

    # ... while a graph that makes its heuristic function anew (a lattice's h reads the
    # map) turns the test back on
    class Remade(GridGraph):
        def heuristic_from(self, start):
            return lambda s: self.heuristic(start, s)

    remade = Remade(make_grid((6, 6, 3)).costmap.copy())
    third = DStarLite(remade, 0, remade.num_states - 1)
    third.plan()
    third.update_edges(remade.set_cells([remade.xy(third.extract_path()[0][2])], 5.0))
    assert not third.keys_exact
