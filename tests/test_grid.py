"""The grid graph: Moving AI rules, the octile heuristic, and edge changes."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from oracles import nx_grid, random_costs

from boss_tutorial.search import DIAGONAL_COST, STRAIGHT_COST, EdgeChange, astar
from boss_tutorial.world import DANGEROUS, FREE, LETHAL, CostMap, GridGraph
from boss_tutorial.world.costmap import MAX_CELLS, MAX_MULTIPLIER
from boss_tutorial.world.grid import MOVES


def edges_of(grid):
    return {(u, v): c for u in range(grid.num_states) for v, c in grid.successors(u)}


@settings(max_examples=40, deadline=None, derandomize=True)
@given(seed=st.integers(0, 10**6), h=st.integers(1, 9), w=st.integers(1, 9))
def test_edges_equal_the_independent_oracle(seed, h, w):
    cost = random_costs(np.random.default_rng(seed), h, w)
    grid = GridGraph(cost)
    G = nx_grid(cost)
    assert edges_of(grid) == {(u, v): d["weight"] for u, v, d in G.edges(data=True)}
    # predecessors are successors reversed (costs are symmetric)
    for u in range(grid.num_states):
        for v, c in grid.predecessors(u):
            assert dict(grid.successors(v))[u] == c


@settings(max_examples=40, deadline=None, derandomize=True)
@given(seed=st.integers(0, 10**6), changes=st.integers(1, 6))
def test_edge_changes_report_exactly_what_changed(seed, changes):
    rng = np.random.default_rng(seed)
    cost = random_costs(rng, 7, 8)
    grid = GridGraph(cost)
    for _ in range(changes):
        before = edges_of(grid)
        cells = [(int(rng.integers(8)), int(rng.integers(7))) for _ in range(rng.integers(1, 4))]
        value = [1.0, 3.0, math.inf][rng.integers(3)]
        reported = grid.set_cells(cells, value)
        for x, y in cells:
            cost[y, x] = value
        after = edges_of(grid)
        assert after == {(u, v): d["weight"] for u, v, d in nx_grid(cost).edges(data=True)}
        truth = {(u, v): (before.get((u, v), math.inf), after.get((u, v), math.inf))
                 for u, v in before.keys() | after.keys()
                 if before.get((u, v)) != after.get((u, v))}
        assert {(c.u, c.v): (c.old, c.new) for c in reported} == truth
        assert len(reported) == len(truth)


def test_blocking_a_cell_removes_its_edges_and_corner_cutting_diagonals():
    grid = GridGraph(np.ones((3, 3)))
    centre = grid.state(1, 1)
    changes = grid.block([(1, 1)])
    assert all(isinstance(c, EdgeChange) and c.new == math.inf for c in changes)
    assert grid.successors(centre) == []
    # the diagonal (0,1) -> (1,0) passes the blocked centre: gone
    assert grid.cost(grid.state(0, 1), grid.state(1, 0)) == math.inf
    # freeing it restores every edge
    restored = grid.free([(1, 1)])
    assert sorted((c.u, c.v) for c in restored) == sorted((c.u, c.v) for c in changes)
    assert edges_of(grid) == edges_of(GridGraph(np.ones((3, 3))))


def test_a_rejected_change_leaves_the_map_unchanged():
    grid = GridGraph(np.ones((3, 3)))
    before = edges_of(grid)
    for cells, value, msg in [([(0, 0), (5, 5)], math.inf, "outside"),
                              ([(0, 0)], -1.0, "negative"),
                              ([(0, 0)], float("nan"), "NaN"),
                              ([(0, 0)], 0.5, "below 1")]:
        with pytest.raises(ValueError, match=msg):
            grid.set_cells(cells, value)
        assert edges_of(grid) == before and (grid.costmap.cost == 1).all()


@settings(max_examples=40, deadline=None, derandomize=True)
@given(seed=st.integers(0, 10**6))
def test_octile_heuristic_is_admissible_consistent_and_exact_on_free_grids(seed):
    rng = np.random.default_rng(seed)
    cost = random_costs(rng, 8, 8)
    grid = GridGraph(cost)
    free = GridGraph(np.ones((8, 8)))
    import networkx as nx
    lengths = dict(nx.all_pairs_dijkstra_path_length(nx_grid(np.ones((8, 8)))))
    goal = int(rng.integers(64))
    for s in range(64):
        assert free.heuristic(s, goal) == lengths[s][goal]  # exact on free terrain
        assert grid.heuristic(s, s) == 0
        for t, c in grid.successors(s):  # consistency: h(s) <= c(s, t) + h(t)
            assert grid.heuristic(s, goal) <= c + grid.heuristic(t, goal)


def test_costs_and_classes():
    assert (STRAIGHT_COST, DIAGONAL_COST) == (13860, 19601)
    cm = CostMap.from_strings([".~#"])
    assert cm.classes().tolist() == [[FREE, DANGEROUS, LETHAL]]
    with pytest.raises(ValueError, match="unknown cell character 'x'"):
        CostMap.from_strings([".x"])
    with pytest.raises(ValueError, match="one length"):
        CostMap.from_strings(["..", "."])
    with pytest.raises(ValueError, match="resolution"):
        CostMap(np.ones((2, 2)), resolution=0)
    grid = GridGraph.from_strings(["...."])
    with pytest.raises(ValueError, match="outside"):
        grid.state(4, 0)
    assert grid.xy(grid.state(3, 0)) == (3, 0)


# -- issue 10: silent wrong answers -------------------------------------------------------

def test_a_huge_multiplier_is_rejected_not_wrapped_to_a_negative_cost():
    # a multiplier of 1e16 used to become a negative int64 edge cost: A* "solved" at -1.8e19
    with pytest.raises(ValueError, match=r"above the largest multiplier 1e\+06"):
        GridGraph.from_strings(["...", ".~.", "..."], dangerous_cost=1e16)
    grid = GridGraph.from_strings(["...", ".~.", "..."], dangerous_cost=MAX_MULTIPLIER)
    r = astar(grid, grid.state(0, 1), grid.state(2, 1))
    assert r.success and r.cost > 0 and grid.xy(r.path[1]) != (1, 1)
    # the largest multiplier prices an edge exactly, in Python integers
    c = grid.cost(grid.state(0, 1), grid.state(1, 1))
    assert c == math.ceil(13860 * (1 + MAX_MULTIPLIER) / 2 - 1e-9)
    with pytest.raises(ValueError, match="above the largest multiplier"):
        grid.set_cells([(0, 0)], 7e14)


@settings(max_examples=30, deadline=None)
@given(m=st.floats(min_value=1.0, max_value=MAX_MULTIPLIER), move=st.integers(0, 7))
def test_every_accepted_multiplier_gives_a_positive_edge_cost_that_fits_int64(m, move):
    dx, dy = MOVES[move]
    cost = np.ones((3, 3))
    cost[1 + dy, 1 + dx] = m
    grid = GridGraph(cost)
    c = grid.cost(grid.state(1, 1), grid.state(1 + dx, 1 + dy))
    assert isinstance(c, int) and 13860 <= c < 2 ** 63 // MAX_CELLS
    assert c == nx_grid(cost)[4][(1 + dy) * 3 + 1 + dx]["weight"]


def test_a_map_of_absurd_size_is_a_clear_error():
    huge = np.broadcast_to(1.0, (10**6, 10**6))  # no memory behind it
    with pytest.raises(ValueError, match="more than MAX_CELLS"):
        GridGraph(huge)
    with pytest.raises(ValueError, match="more than MAX_CELLS"):
        CostMap(np.zeros((1, MAX_CELLS + 1), dtype=bool))


def snapshot(grid):
    """Everything a planner can see of a grid: costs, and every cell's edges."""
    return grid.costmap.cost.copy(), edges_of(grid)


def test_set_cells_with_a_bad_cell_leaves_the_grid_unchanged():
    # used to write (1, 1) as lethal, then raise IndexError: A* then planned through it
    grid = GridGraph.from_strings(["...", "...", "..."])
    before = snapshot(grid)
    with pytest.raises(TypeError, match=r"cells\[1\]: cell coordinates must be integers"):
        grid.set_cells([(1, 1), (1.5, 1)], math.inf)
    after = snapshot(grid)
    assert np.array_equal(before[0], after[0]) and before[1] == after[1]
    r = astar(grid, grid.state(0, 0), grid.state(2, 2))
    assert r.path == [grid.state(0, 0), grid.state(1, 1), grid.state(2, 2)]


BAD_CELLS = st.one_of(
    st.tuples(st.integers(-3, 8), st.integers(-3, 8)).filter(
        lambda c: not (0 <= c[0] < 5 and 0 <= c[1] < 4)),                      # off the map
    st.tuples(st.floats(allow_nan=True), st.integers(0, 3)),                    # non-integer
    st.tuples(st.integers(0, 4), st.sampled_from([1.0, 2.5, float("nan"), "1", None])),
    st.tuples(st.booleans(), st.integers(0, 3)),                                # bools
    st.sampled_from([(1,), (1, 2, 3), 7, "ab", None, ()]),                       # wrong shapes
)
BAD_VALUES = st.sampled_from([float("nan"), -1.0, 0.5, 0.0, -math.inf, 1e16, 7e14, "2", None,
                              True, [2.0], complex(2, 0)])


@settings(max_examples=80, deadline=None)
@given(seed=st.integers(0, 10**6), good=st.lists(st.tuples(st.integers(0, 4), st.integers(0, 3)),
                                                  max_size=4),
       bad=BAD_CELLS, where=st.integers(0, 4), value=st.sampled_from([1.0, 3.0, math.inf]),
       bad_value=BAD_VALUES, which=st.booleans())
def test_a_rejected_set_cells_changes_nothing(seed, good, bad, where, value, bad_value, which):
    grid = GridGraph(random_costs(np.random.default_rng(seed), 4, 5))
    before = snapshot(grid)
    if which:  # a bad cell anywhere in the list
        cells, multiplier = good[:where] + [bad] + good[where:], value
    else:      # good cells, a bad multiplier
        cells, multiplier = good, bad_value
    with pytest.raises((TypeError, ValueError)) as err:
        grid.set_cells(cells, multiplier)
    assert "cell" in str(err.value)
    after = snapshot(grid)
    assert np.array_equal(before[0], after[0]) and before[1] == after[1]
    # and the grid still agrees with the oracle built from its cost map
    assert after[1] == {(u, v): d["weight"] for u, v, d in nx_grid(after[0]).edges(data=True)}


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10**6), h=st.integers(1, 7), w=st.integers(1, 7),
       ops=st.lists(st.tuples(st.sampled_from(["set", "block", "free"]),
                              st.lists(st.tuples(st.integers(0, 6), st.integers(0, 6)),
                                       min_size=0, max_size=5),
                              st.sampled_from([1.0, 1.5, 2.0, 5.0, 1e3, math.inf])),
                    min_size=1, max_size=6))
def test_random_edits_match_a_networkx_graph_rebuilt_from_scratch(seed, h, w, ops):
    """Successors, predecessors and every returned EdgeChange, after each random edit."""
    cost = random_costs(np.random.default_rng(seed), h, w)
    grid = GridGraph(cost)
    G = nx_grid(cost)
    for op, cells, value in ops:
        cells = [(x % w, y % h) for x, y in cells]
        if op == "block":
            reported, value = grid.block(cells), math.inf
        elif op == "free":
            reported, value = grid.free(cells), 1.0
        else:
            reported = grid.set_cells(cells, value)
        for x, y in cells:
            cost[y, x] = value
        G_new = nx_grid(cost)
        truth = {}
        for u, v in set(G.edges) | set(G_new.edges):
            old = G.edges[u, v]["weight"] if G.has_edge(u, v) else math.inf
            new = G_new.edges[u, v]["weight"] if G_new.has_edge(u, v) else math.inf
            if old != new:
                truth[(u, v)] = (old, new)
        assert {(c.u, c.v): (c.old, c.new) for c in reported} == truth
        assert len(reported) == len(truth)
        for s in range(grid.num_states):
            assert sorted(grid.successors(s)) == sorted(
                (v, d["weight"]) for v, d in G_new.succ[s].items())
            assert sorted(grid.predecessors(s)) == sorted(
                (u, d["weight"]) for u, d in G_new.pred[s].items())
        G = G_new


def test_a_subclass_with_its_own_heuristic_gets_it_from_heuristic_to_and_heuristic_from():
    # the one-argument versions read the grid's octile tables only for the octile heuristic
    class Chebyshev(GridGraph):
        def heuristic(self, a, b):
            (ax, ay), (bx, by) = self.xy(a), self.xy(b)
            return 7 * max(abs(ax - bx), abs(ay - by)) + (1 if a < b else 0)  # asymmetric

    grid = Chebyshev.from_strings(["....", "....", "...."])
    plain = GridGraph.from_strings(["....", "....", "...."])
    for fixed in range(grid.num_states):
        to, frm = grid.heuristic_to(fixed), grid.heuristic_from(fixed)
        to_plain, frm_plain = plain.heuristic_to(fixed), plain.heuristic_from(fixed)
        for s in range(grid.num_states):
            assert to(s) == grid.heuristic(s, fixed) and frm(s) == grid.heuristic(fixed, s)
            assert to_plain(s) == frm_plain(s) == plain.heuristic(fixed, s)
