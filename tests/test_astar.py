"""A* against independent oracles: Moving AI optimal lengths and networkx Dijkstra."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from oracles import nx_cost, nx_grid, path_cost, random_costs

from boss_tutorial.paths import data_path
from boss_tutorial.search.astar import state_tables
from boss_tutorial.search import (
    NO_PATH, SOLVED, ExplicitGraph, PlanResult, Trace, astar, dijkstra,
)
from boss_tutorial.world import GridGraph, read_map, read_scen

MOVINGAI_SETS = [
    # (map, every k-th problem): all of arena and den312d, samples of the larger maps
    ("dao/arena", 1),
    ("dao/den312d", 1),
    ("cities/Berlin_0_256", 10),
    ("random/random512-10-0", 40),
    ("random/random512-40-0", 60),
    ("mazes/maze512-1-0", 600),
]


@pytest.mark.parametrize("name,every", MOVINGAI_SETS, ids=[n for n, _ in MOVINGAI_SETS])
def test_movingai_optimal_lengths(name, every):
    m = read_map(data_path("movingai", "maps", f"{name}.map"))
    problems = read_scen(data_path("movingai", "scenarios", f"{name}.map.scen"))[::every]
    grid = GridGraph.from_movingai(m)
    assert problems, "no problems read"
    wrong = []
    for p in problems:
        r = astar(grid, grid.state(*p.start), grid.state(*p.goal))
        assert r.success, f"line {p.line}: {r.reason}"
        length = grid.path_length(r.path)
        # the integer cost agrees with the exact length to the rounding of the diagonals
        assert abs(r.cost_m - length) < 1e-4 * max(1.0, length)
        if abs(length - p.optimal_length) > p.tolerance:
            wrong.append((p.line, length, p.optimal_length))
    assert not wrong, f"{len(wrong)} of {len(problems)} lengths differ, first: {wrong[:3]}"


def test_path_is_connected_and_avoids_lethal_cells():
    grid = GridGraph.from_strings(["....#....",
                                   ".##.#.##.",
                                   ".#..#..#.",
                                   ".#.###.#.",
                                   "........."])
    r = astar(grid, grid.state(0, 0), grid.state(8, 0))
    assert r.path[0] == grid.state(0, 0) and r.path[-1] == grid.state(8, 0)
    assert all(not grid.is_lethal(s) for s in r.path)
    assert path_cost(grid, r.path) == r.cost


def random_problem(seed, h, w):
    """A random h x w cost grid and two random free cells of it: ``(cost, grid, s, g)``,
    or None when every cell is lethal."""
    rng = np.random.default_rng(seed)
    cost = random_costs(rng, h, w)
    free = np.argwhere(np.isfinite(cost))
    if len(free) < 1:
        return None
    (sy, sx), (gy, gx) = free[rng.integers(len(free))], free[rng.integers(len(free))]
    grid = GridGraph(cost)
    return cost, grid, grid.state(int(sx), int(sy)), grid.state(int(gx), int(gy))


@settings(max_examples=60, deadline=None, derandomize=True)
@given(seed=st.integers(0, 10**6), h=st.integers(1, 12), w=st.integers(1, 12))
def test_astar_equals_networkx_dijkstra(seed, h, w):
    problem = random_problem(seed, h, w)
    if problem is None:  # every cell lethal
        return
    cost, grid, s, g = problem
    expected = nx_cost(nx_grid(cost), s, g)
    r = astar(grid, s, g)
    d = dijkstra(grid, s, g)
    assert r.cost == expected == d.cost
    assert r.success == (expected < math.inf)
    if r.success:
        assert path_cost(grid, r.path) == r.cost
        assert r.expansions <= d.expansions  # a consistent h never expands more
    else:
        assert r.status == NO_PATH and r.path == [] and "no path" in r.reason


@settings(max_examples=30, deadline=None, derandomize=True)
@given(seed=st.integers(0, 10**6))
def test_trace_expansions_are_the_expanded_states_in_order(seed):
    rng = np.random.default_rng(seed)
    cost = random_costs(rng, 10, 10)
    free = np.argwhere(np.isfinite(cost))
    (sy, sx), (gy, gx) = free[0], free[-1]
    grid = GridGraph(cost)
    s, g = grid.state(int(sx), int(sy)), grid.state(int(gx), int(gy))
    trace = Trace()
    r = astar(grid, s, g, trace=trace)
    expanded = trace.expansions()
    assert len(expanded) == r.expansions == len(set(expanded))
    assert expanded[0] == s
    if r.success:
        assert expanded[-1] == g
        # f-values of expansions never decrease with a consistent heuristic
        keys = [e["key"] for e in trace.of_kind("expand")]
        assert keys == sorted(keys)
        # each expansion's g is the optimal cost-to-come (the CLOSED invariant)
        G = nx_grid(cost)
        for e in trace.of_kind("expand")[:15]:
            assert e["g"] == nx_cost(G, s, e.state)
        assert trace.solutions()[-1]["path"] == r.path
    # the same search without a trace gives the same answer
    assert astar(grid, s, g).path == r.path


def test_brute_force_on_tiny_explicit_graphs():
    # every simple path enumerated by networkx: the cheapest is what A* finds
    import itertools

    import networkx as nx
    rng = np.random.default_rng(5)
    for _ in range(40):
        n = 6
        edges = [(u, v, int(rng.integers(0, 9))) for u, v in itertools.permutations(range(n), 2)
                 if rng.random() < 0.35]
        G = nx.DiGraph()
        G.add_nodes_from(range(n))
        G.add_weighted_edges_from(edges)
        graph = ExplicitGraph(edges)
        for s, t in [(0, n - 1), (1, 2)]:
            if s not in graph.states or t not in graph.states:
                continue
            paths = list(nx.all_simple_paths(G, s, t)) if s != t else [[s]]
            best = min((sum(G[a][b]["weight"] for a, b in zip(p, p[1:])) for p in paths),
                       default=math.inf)
            assert astar(graph, s, t).cost == best


def test_start_equals_goal():
    grid = GridGraph.from_strings(["...", "..."])
    r = astar(grid, 4, 4)
    assert r.status == SOLVED and r.path == [4] and r.cost == 0 and r.expansions == 1


def test_no_path_is_a_result_not_an_exception():
    grid = GridGraph.from_strings([".#.", ".#.", ".#."])
    r = astar(grid, grid.state(0, 0), grid.state(2, 2))
    assert isinstance(r, PlanResult) and not r
    assert r.status == NO_PATH and r.path == [] and r.cost == math.inf
    assert r.expansions == 3 and "no path" in r.reason


def test_diagonal_corner_cutting_is_not_allowed():
    grid = GridGraph.from_strings([".#", "#."])
    assert astar(grid, grid.state(0, 0), grid.state(1, 1)).status == NO_PATH


def test_dangerous_cells_cost_more_and_are_avoided_when_cheaper():
    grid = GridGraph.from_strings(["...", "~~~", "..."], dangerous_cost=10.0)
    r = astar(grid, grid.state(1, 0), grid.state(1, 2))
    assert r.cost == 2 * math.ceil(13860 * 5.5)  # straight through: (1+10)/2 per half
    grid = GridGraph.from_strings([".....", ".~~~.", "....."], dangerous_cost=10.0)
    r = astar(grid, grid.state(1, 0), grid.state(3, 2))
    assert all(grid.costmap.cost[y, x] == 1 for x, y in grid.path_xy(r.path))


@pytest.mark.parametrize("start,goal,message", [
    ((5, 0), (0, 0), "start state 5 is outside"),
    ((0, 0), (-1, 0), "goal state -1 is outside"),
    ((1, 0), (0, 0), "start (1, 0) is on a lethal cell"),
    ((0, 0), (1, 0), "goal (1, 0) is on a lethal cell"),
])
def test_bad_start_or_goal_is_a_clear_error(start, goal, message):
    grid = GridGraph.from_strings([".#", ".."])
    s = start[1] * 2 + start[0] if start[0] < 2 else 5
    g = goal[1] * 2 + goal[0]
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        astar(grid, s, g)


def test_bad_budget_is_a_clear_error():
    grid = GridGraph.from_strings(["..."])
    for bad in (0, -3, 1.5, True):
        with pytest.raises(ValueError, match="max_expansions"):
            astar(grid, 0, 2, max_expansions=bad)
    with pytest.raises(ValueError, match="time_limit"):
        astar(grid, 0, 2, time_limit=float("nan"))


def test_budget_exhausted():
    grid = GridGraph(np.ones((30, 30)))
    r = astar(grid, 0, grid.num_states - 1, heuristic=lambda a, b: 0, max_expansions=10)
    assert r.status == "budget_exhausted" and r.expansions == 10 and r.path == []
    assert astar(grid, 0, grid.num_states - 1, time_limit=60).success


def test_negative_or_nan_costs_are_rejected():
    with pytest.raises(ValueError, match="negative"):
        GridGraph(np.array([[1.0, -2.0]]))
    with pytest.raises(ValueError, match="NaN"):
        GridGraph(np.array([[1.0, float("nan")]]))
    with pytest.raises(ValueError, match="cost must be >= 0"):
        ExplicitGraph([("a", "b", -1)])
    with pytest.raises(ValueError, match="NaN"):
        ExplicitGraph([("a", "b", float("nan"))])
    with pytest.raises(ValueError, match="integer"):
        ExplicitGraph([("a", "b", 1.5)])


class _Renamed:
    """A grid seen through hashable names: A* must take its dictionary path."""

    def __init__(self, grid):
        self.grid = grid

    def successors(self, s):
        return [(("cell", v), c) for v, c in self.grid.successors(s[1])]

    predecessors = successors

    def heuristic(self, a, b):
        return self.grid.heuristic(a[1], b[1])


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10**6), h=st.integers(1, 10), w=st.integers(1, 10))
def test_flat_array_and_dictionary_paths_agree_with_the_oracle(seed, h, w):
    """The same loop over flat tables (dense ids) and over dictionaries (any states)."""
    problem = random_problem(seed, h, w)
    if problem is None:  # every cell lethal
        return
    cost, grid, s, g = problem
    assert isinstance(state_tables(grid, s, g)[0], list)  # dense ids: flat arrays
    explicit = ExplicitGraph([(u, v, c) for u in range(grid.num_states)
                              for v, c in grid.successors(u)] + [(s, s, 0), (g, g, 0)],
                             heuristic=grid.heuristic)
    assert not isinstance(state_tables(explicit, s, g)[0], list)
    expected = nx_cost(nx_grid(cost), s, g)
    dense = astar(grid, s, g)
    generic = astar(explicit, s, g)
    named = astar(_Renamed(grid), ("cell", s), ("cell", g))
    numpy_ids = astar(grid, np.int64(s), np.int64(g))  # not plain ints: dictionaries
    for r in (dense, generic, named, numpy_ids):
        assert r.cost == expected
    if dense.success:
        assert path_cost(grid, dense.path) == path_cost(explicit, generic.path) == expected
        assert [v for _, v in named.path] == dense.path == numpy_ids.path
        assert named.expansions == dense.expansions == numpy_ids.expansions


def test_grid_heuristic_to_equals_the_two_argument_heuristic():
    grid = GridGraph(np.ones((7, 9)))
    for goal in (0, 31, 62):
        h = grid.heuristic_to(goal)
        assert [h(s) for s in range(63)] == [grid.heuristic(s, goal) for s in range(63)]
    # a heuristic given by the caller wins over the graph's own
    r = astar(grid, 0, 62, heuristic=lambda a, b: 0)
    assert r.cost == astar(grid, 0, 62).cost and r.expansions > astar(grid, 0, 62).expansions


class _NumpyCosts:
    """A grid that numbers its states 0..n-1 but gives numpy integer costs and heuristic
    values: A*'s packed keys must not shift a numpy int64 (which wraps to garbage)."""

    def __init__(self, grid):
        self.grid, self.num_states = grid, grid.num_states

    def successors(self, s):
        return [(v, np.int64(c)) for v, c in self.grid.successors(s)]

    def heuristic(self, a, b):
        return np.int64(self.grid.heuristic(a, b))


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10**6), h=st.integers(2, 9), w=st.integers(2, 9))
def test_numpy_costs_and_float_heuristics_give_the_oracle_cost(seed, h, w):
    problem = random_problem(seed, h, w)
    if problem is None:  # every cell lethal
        return
    cost, grid, s, g = problem
    expected = nx_cost(nx_grid(cost), s, g)
    numpy_graph = astar(_NumpyCosts(grid), s, g)
    halved = astar(grid, s, g, heuristic=lambda a, b: 0.5 * grid.heuristic(a, b))
    assert numpy_graph.cost == halved.cost == astar(grid, s, g).cost == expected


def test_costs_too_large_for_exact_keys_are_refused_not_misordered():
    class Huge(_NumpyCosts):  # dense ids: 64 key bits
        def successors(self, s):
            return [(v, c << 46) for v, c in self.grid.successors(s)]
    grid = GridGraph(np.ones((1, 40)))
    with pytest.raises(ValueError, match="too large for exact keys"):
        astar(Huge(grid), 0, 39, heuristic=lambda a, b: 0)  # 10 steps pass 2**63
    assert astar(Huge(grid), 0, 3, heuristic=lambda a, b: 0).cost == 3 * 13860 << 46
    big = 2**300  # named states: 256 key bits, refused past them as well
    graph = ExplicitGraph([("S", "A", big), ("A", "G", big), ("S", "G", 3 * big)])
    with pytest.raises(ValueError, match="too large for exact keys"):
        astar(graph, "S", "G")


def test_float_costs_through_the_view_are_exact():
    """Fractional float costs (named states): scaled to exact integers, so the search sums
    them exactly, and the cost comes back as a float; floats would round the sum."""
    edges = {"S": [("A", 0.1), ("G", 0.30000000000000004)], "A": [("G", 0.2)], "G": []}

    class FloatGraph:
        def successors(self, s):
            return edges[s]

        def heuristic(self, a, b):
            return 0.0

    graph = FloatGraph()
    r = astar(graph, "S", "G")
    assert r.path == ["S", "A", "G"] and r.cost == 0.30000000000000004  # 0.1 + 0.2 exact
    t = Trace()
    astar(graph, "S", "G", trace=t)
    assert [e["value"] for e in t.events if e.kind == "set_g"][:2] == [0, 0.1]


def test_float_costs_are_refused_with_a_clear_message():
    class Fractional(_NumpyCosts):
        def successors(self, s):
            return [(v, c + 0.5) for v, c in self.grid.successors(s)]
    grid = GridGraph(np.ones((2, 3)))
    with pytest.raises(ValueError, match="integer edge costs"):
        astar(Fractional(grid), 0, 5)


def test_named_states_are_searched_through_ids_and_traced_by_name():
    """A graph of names goes through NumberedGraph: result and trace name its own states,
    and the expanded set is the dense grid's (with a consistent h it does not depend on
    how ties are broken)."""
    grid = GridGraph.from_strings(["......", ".####.", "......", ".#..#."])
    s, g = grid.state(0, 3), grid.state(5, 0)
    t_dense, t_named = Trace(), Trace()
    dense = astar(grid, s, g, trace=t_dense)
    named = astar(_Renamed(grid), ("cell", s), ("cell", g), trace=t_named)
    assert named.path == [("cell", v) for v in dense.path] and named.cost == dense.cost
    assert all(e.state is None or e.state[0] == "cell" for e in t_named.events)
    expanded = [e.state for e in t_named.events if e.kind == "expand"]
    assert {v for _, v in expanded} == {e.state for e in t_dense.events if e.kind == "expand"}
    keys = [e["key"] for e in t_named.events if e.kind == "expand"]
    assert keys == sorted(keys) and all(type(k) is int for k in keys)  # f, unpacked
    assert t_named.events[-1]["path"] == named.path


def test_graphs_of_int_states_are_their_own_ids_and_bad_ids_are_refused():
    """Sparse int states are their own heap ids (no numbering); a negative one is
    refused, not packed into a wrong entry."""
    class Sparse:
        def __init__(self, grid):
            self.grid = grid

        def successors(self, s):
            return [(v * 1000, c) for v, c in self.grid.successors(s // 1000)]

        def heuristic(self, a, b):
            return self.grid.heuristic(a // 1000, b // 1000)

    grid = GridGraph.from_strings(["......", ".####.", "......"])
    s, g = grid.state(0, 2), grid.state(5, 0)
    r, ref = astar(Sparse(grid), s * 1000, g * 1000), astar(grid, s, g)
    assert r.cost == ref.cost and [v // 1000 for v in r.path] == ref.path
    assert r.expansions == ref.expansions
    graph = ExplicitGraph([(0, 1, 1), (1, -2, 1), (-2, 3, 1)])
    with pytest.raises(ValueError, match="state -2"):
        astar(graph, 0, 3)
