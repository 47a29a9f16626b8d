"""The grid graph: Moving AI rules, the octile heuristic, and edge changes."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from oracles import nx_grid, random_costs

from boss_tutorial.search import DIAGONAL_COST, STRAIGHT_COST, EdgeChange
from boss_tutorial.world import DANGEROUS, FREE, LETHAL, CostMap, GridGraph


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
