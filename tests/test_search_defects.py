"""Regression tests for the search defects of issue 10: each reproducer, as reported.

Silent wrong answers (D* Lite after a move off the path), hangs (budgets and absurd epsilon
schedules), inconsistent heuristics that were reported as optimal, and calls that raised a
raw error or changed the planner before rejecting its input.
"""

from __future__ import annotations

import math
import threading
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oracles import SuccessorCounter
from boss_tutorial.paths import data_path
from boss_tutorial.search import SOLVED, ExplicitGraph, astar
from boss_tutorial.search.anytime_dstar import AnytimeDStar
from boss_tutorial.search.ara_star import ARAStar
from boss_tutorial.search.budget import MAX_EPISODES, check_budget, check_schedule
from boss_tutorial.search.dstar_lite import DStarLite
from boss_tutorial.search.graph import EdgeChange, check_edge_changes
from boss_tutorial.world import GridGraph, read_map

INF = math.inf


def finishes(fn, within=20.0):
    """Run ``fn()`` in a thread; return its result, failing if it is still running after
    ``within`` seconds (a bound against hangs, not a timing measurement)."""
    out = {}

    def run():
        try:
            out["value"] = fn()
        except BaseException as e:  # noqa: BLE001 -- re-raised in the test's thread
            out["error"] = e

    t = threading.Thread(target=run, daemon=True)
    t.start()
    t.join(within)
    assert not t.is_alive(), f"still running after {within} s"
    if "error" in out:
        raise out["error"]
    return out["value"]


# -- 1. D* Lite after move_start off the planned path ------------------------------------
def test_dstar_lite_move_off_the_path_is_optimal():
    g = GridGraph.from_strings(["....", "....", "...."])
    p = DStarLite(g, g.state(2, 0), g.state(0, 2))
    p.plan()
    p.move_start(g.state(0, 0))
    r = p.plan()
    assert r.status == SOLVED and r.cost == astar(g, g.state(0, 0), g.state(0, 2)).cost == 27720
    assert g.state(1, 1) not in r.path


def test_dstar_lite_is_not_broken_for_good_by_a_block_and_a_move():
    g = GridGraph.from_strings([".~", "#.", "..", ".."])
    p = DStarLite(g, g.state(0, 2), g.state(0, 0))
    p.plan()
    p.update_edges(g.block([(1, 0)]))
    p.move_start(g.state(1, 2))
    assert p.plan().status == "no_path"      # A*: no path (the goal is walled in)
    assert p.plan().status == "no_path"      # and again
    p.update_edges(g.free([(1, 0)]))         # later plans still work
    r = p.plan()
    assert r.cost == astar(g, g.state(1, 2), g.state(0, 0)).cost


def test_k_m_catches_up_once_for_several_moves():
    grid = GridGraph.from_strings(["......", "......"])
    p = DStarLite(grid, grid.state(0, 0), grid.state(5, 0))
    p.plan()
    p.move_start(grid.state(1, 1))
    p.move_start(grid.state(2, 0))
    assert p.k_m == 0                       # nothing searched yet
    r = p.plan()
    assert p.k_m == grid.heuristic(grid.state(0, 0), grid.state(2, 0))  # h(s_last, s_start)
    assert p.s_last == grid.state(2, 0) and r.cost == 3 * 13860


# -- 2. budgets hold whatever the schedule -------------------------------------------------
def test_ara_star_time_limit_holds_while_episodes_expand_nothing():
    grid = GridGraph.from_movingai(read_map(data_path("movingai/maps/dao/den312d.map")))
    free = [s for s in range(grid.num_states) if not grid.is_lethal(s)]
    with pytest.raises(ValueError, match="49001 episodes"):   # the schedule
        ARAStar(grid, free[0], free[-1], epsilon=50, epsilon_step=0.001)
    # 9,801 episodes, nearly all of which expand nothing: the old code checked the clock
    # only between expansions and ran about 9 s past a 0.1 s limit.
    planner = ARAStar(grid, free[0], free[-1], epsilon=50, epsilon_step=0.005)
    r = finishes(lambda: planner.plan(time_limit=0.1), within=5)
    assert r.status in (SOLVED, "budget_exhausted") and planner.epsilon > 1


@pytest.mark.parametrize("cls", [ARAStar, AnytimeDStar])
def test_huge_epsilon_with_an_expansion_budget_does_not_hang(cls):
    g = GridGraph.from_strings(["....", "....", "...."])
    with pytest.raises(ValueError, match="episodes"):
        cls(g, 0, 11, epsilon=1e6)           # 2 million episodes of step 0.5
    p = cls(g, 0, 11, epsilon=1e6, epsilon_step=1e5)  # 11 episodes: fine
    r = finishes(lambda: p.plan(max_expansions=100))
    assert r.status == SOLVED


@pytest.mark.parametrize("cls", [ARAStar, AnytimeDStar])
@pytest.mark.parametrize("kw,match", [
    ({"epsilon": 1e308}, "epsilon must be at most"),
    ({"epsilon": 10**400}, "epsilon must be at most"),
    ({"epsilon": 3, "epsilon_step": 1e-300}, "episodes"),
    ({"epsilon": float("nan")}, "epsilon must be a finite number"),
    ({"epsilon": 0.5}, "epsilon must be a finite number >= 1"),
])
def test_absurd_schedules_are_clear_errors(cls, kw, match):
    g = GridGraph.from_strings(["...."])
    with pytest.raises(ValueError, match=match):
        finishes(lambda: cls(g, 0, 3, **kw), within=5)


@pytest.mark.parametrize("cls", [ARAStar, AnytimeDStar, DStarLite])
def test_time_limit_of_the_wrong_type_names_the_argument(cls):
    g = GridGraph.from_strings(["...."])
    p = cls(g, 0, 3)
    with pytest.raises(TypeError, match="time_limit"):
        p.plan(time_limit="1")
    with pytest.raises(ValueError, match="max_expansions"):
        p.plan(max_expansions="5")
    assert p.plan(max_expansions=np.int64(100), time_limit=np.float64(5)).cost == 3 * 13860


@settings(max_examples=60, deadline=None, derandomize=True)
@given(eps=st.floats(1, 1e12, allow_nan=False), step=st.floats(1e-12, 1e3, allow_nan=False))
def test_every_accepted_schedule_is_short(eps, step):
    """The class of defect: no accepted schedule has more than MAX_EPISODES episodes."""
    try:
        e, s = check_schedule(eps, step)
    except ValueError:
        return
    assert 1 + math.ceil((e - 1) / s) <= MAX_EPISODES


@settings(max_examples=40, deadline=None, derandomize=True)
@given(eps=st.sampled_from([1.0, 2.0, 7.5, 40.0]), step=st.sampled_from([0.01, 0.1, 0.5]),
       budget=st.integers(1, 50))
def test_any_expansion_budget_ends_the_call(eps, step, budget):
    g = GridGraph.from_strings(["......", ".####.", "......"])
    for cls in (ARAStar, AnytimeDStar):
        p = cls(g, 0, g.state(5, 2), epsilon=eps, epsilon_step=step)
        r = finishes(lambda p=p: p.plan(max_expansions=budget), within=10)
        assert r.expansions <= budget


def test_check_budget_accepts_numpy_numbers():
    check_budget(np.int64(3), np.float32(0.5))
    with pytest.raises(ValueError, match="max_expansions"):
        check_budget(2.0, None)


# -- 3. inconsistent heuristics do not claim optimality ------------------------------------
def test_ara_star_flags_a_closed_state_that_improves_at_epsilon_one():
    h = {"S": 0, "B": 5, "A": 0, "G": 0}   # h(B) = 5 > c(B, A) + h(A) = 1
    graph = ExplicitGraph([("S", "B", 1), ("S", "A", 5), ("B", "A", 1), ("A", "G", 10)],
                          heuristic=lambda s, goal: h[s])
    r = ARAStar(graph, "S", "G", epsilon=1.0).plan()
    assert r.status == SOLVED and r.heuristic_inconsistent and r.epsilon == INF
    assert "NOT proven optimal" in r.reason
    consistent = ARAStar(ExplicitGraph([("S", "A", 1), ("A", "G", 1)]), "S", "G").plan()
    assert not consistent.heuristic_inconsistent and consistent.epsilon == 1.0


@pytest.mark.parametrize("cls", [DStarLite, AnytimeDStar])
def test_backward_planners_flag_a_heuristic_inconsistent_on_the_path(cls):
    # h(S, G) = 100 is above h(S, A) + c(A, G) = 2: the goal's key proves nothing
    h = {"S": 0, "A": 1, "G": 100}
    graph = ExplicitGraph([("S", "A", 1), ("A", "G", 1)], heuristic=lambda a, b: h[b])
    kw = {"epsilon": 1.0} if cls is AnytimeDStar else {}
    p = cls(graph, "S", "G", **kw)
    r = p.plan()
    assert r.status == SOLVED and r.heuristic_inconsistent and r.epsilon == INF
    assert "NOT proven optimal" in r.reason and "h('G') = 100" in r.reason
    again = p.plan()   # asking again does not restore the claim
    assert again.epsilon == INF and again.heuristic_inconsistent


# -- 4. bad input: clear errors, and the planner left exactly as it was ---------------------
def dstar_snapshot(p):
    return (dict(p.g), dict(p.rhs), dict(p.OPEN.key_of), p.k_m, p.s_last, p.start)


def adstar_snapshot(p):
    return (dict(p.g), dict(p.rhs), dict(p.OPEN.key_of), set(p.CLOSED), set(p.INCONS),
            p.epsilon, p.start, p._pending)


def bad_change_lists(g):
    """Edge-change lists that must be rejected, for a 4 x 3 grid ``g`` (cells 0..11)."""
    real = g.set_cells([(2, 2)], 2.0)           # cell 10 dangerous: real changes
    into_10 = next(ch for ch in real if ch.u == 11 and ch.v == 10)
    return real, [
        None,
        [(0, 99, 13860, 27720)],                 # v off the map
        [(99, 0, 13860, 27720)],                 # u off the map
        [(-1, 10, into_10.old, into_10.new)],    # u = -1: the last cell by negative indexing
        [real[0], (0, 1, 13860, -5)],             # a good one first, then a bad one
        [real[0], (0, 1)],
        [(0, 1, 13860, 2.5)],
        [(0, 1, 13860, 13861)],                   # the graph does not have that cost
        "edges",
    ]


@pytest.mark.parametrize("cls,snapshot", [(DStarLite, dstar_snapshot),
                                          (AnytimeDStar, adstar_snapshot)])
def test_rejected_edge_changes_leave_the_planner_exactly_as_before(cls, snapshot):
    g = GridGraph.from_strings(["....", "....", "...."])
    p = cls(g, g.state(0, 0), g.state(3, 0))
    p.plan()
    p.move_start(g.state(1, 1))  # a pending move: k_m must not be caught up by a bad call
    real, bad_lists = bad_change_lists(g)
    before = snapshot(p)
    for bad in bad_lists:
        with pytest.raises(ValueError):
            p.update_edges(bad)
        assert snapshot(p) == before, bad
    for bad_start in (-1, 12, "x", None, g.state(0, 0) + 0.5):
        with pytest.raises(ValueError):
            p.move_start(bad_start)
        assert snapshot(p) == before, bad_start
    p.update_edges(real)          # the real changes still work afterwards
    r = p.plan()
    assert r.cost == astar(g, g.state(1, 1), g.state(3, 0)).cost


def test_check_edge_changes_merges_and_validates():
    g = ExplicitGraph([("A", "B", 1), ("B", "C", 2)])
    changes = g.set_cost("A", "B", 4) + g.set_cost("A", "B", 1)  # back where it was
    assert check_edge_changes(g, changes) == []
    with pytest.raises(ValueError, match="not a state"):
        check_edge_changes(g, [EdgeChange("A", "Z", 1, 2)])
    with pytest.raises(ValueError, match="not a state"):
        check_edge_changes(g, [EdgeChange(["unhashable"], "A", 1, 2)])


def test_explicit_graph_accepts_numpy_integers():
    g = ExplicitGraph([("A", "B", np.int64(3)), ("B", "C", np.float64(2.0))])
    assert sorted(g.successors("A")) == [("B", 3)] and type(dict(g.successors("A"))["B"]) is int
    assert g.set_cost("A", "B", np.int32(5)) == [EdgeChange("A", "B", 3, 5)]
    with pytest.raises(ValueError, match="integer"):
        ExplicitGraph([("A", "B", np.float64(2.5))])
    with pytest.raises(ValueError, match="number"):
        ExplicitGraph([("A", "B", "3")])
    assert ARAStar(g, "A", "C", epsilon=Fraction(3, 2)).plan().cost == 7


# -- issue 15: the incremental planners do no needless work ---------------------------------
class CountingQueue:
    """Wraps a planner's OPEN and counts pushes of a key the state already has."""

    def __init__(self, queue):
        self.queue, self.repeats, self.pushes = queue, 0, 0

    def __getattr__(self, name):
        return getattr(self.queue, name)

    def __len__(self):
        return len(self.queue)

    def __contains__(self, s):
        return s in self.queue

    def __iter__(self):
        return iter(self.queue)

    def push(self, s, key):
        self.pushes += 1
        self.repeats += self.queue.key_of.get(s) == key
        self.queue.push(s, key)


@pytest.mark.parametrize("cls", [DStarLite, AnytimeDStar])
def test_no_key_is_pushed_unchanged(cls):
    rng = np.random.default_rng(4)
    cost = np.where(rng.random((30, 30)) < 0.2, INF, 1.0)
    cost[0, 0] = cost[-1, -1] = 1.0
    g = GridGraph(cost)
    kw = {"epsilon": 1.0} if cls is AnytimeDStar else {}
    p = cls(g, 0, g.num_states - 1, **kw)
    p.OPEN = CountingQueue(p.OPEN)
    first = p.plan()
    p.move_start(first.path[5])
    p.update_edges(g.block([g.xy(first.path[8])]))
    p.plan()
    assert p.OPEN.pushes > 100 and p.OPEN.repeats == 0


def test_adstar_over_consistent_expansions_scan_no_successor_lists():
    """Issue 15: UpdateState rescanned every predecessor's successors. A first plan expands
    only over-consistent states, whose predecessors now update rhs = min(rhs, c + g)."""
    grid = SuccessorCounter(GridGraph.from_strings(["........", "..####..", "........"]))
    p = AnytimeDStar(grid, grid.state(0, 0), grid.state(7, 2), epsilon=1.0)
    done, n = p.compute_or_improve_path()
    assert done and n > 10 and grid.scans == 0


COSTS = st.one_of(st.integers(-3, 40000), st.sampled_from([INF, -INF, float("nan"), 2.5, "7",
                                                            None, True]))


@settings(max_examples=80, deadline=None, derandomize=True)
@given(changes=st.lists(st.tuples(st.integers(-3, 15), st.integers(-3, 15), COSTS, COSTS),
                        min_size=1, max_size=4),
       cls_index=st.integers(0, 1))
def test_any_rejected_change_list_leaves_the_planner_unchanged(changes, cls_index):
    """The class of defect: whatever the list, either it is accepted or a ValueError leaves
    g, rhs, OPEN (and k_m, CLOSED, INCONS) exactly as they were."""
    cls, snapshot = [(DStarLite, dstar_snapshot), (AnytimeDStar, adstar_snapshot)][cls_index]
    g = GridGraph.from_strings(["....", ".#..", "...."])
    p = cls(g, 0, 11)
    p.plan(max_expansions=4)
    p.move_start(4)
    before = snapshot(p)
    try:
        p.update_edges(changes)
    except ValueError:
        assert snapshot(p) == before


def test_a_graph_whose_cost_is_not_a_method_still_takes_edge_changes():
    """Notebook 03's CellGrid keeps its cost table in ``graph.cost``: not the method the
    edge check calls."""
    inner = ExplicitGraph([("A", "B", 1), ("B", "C", 1), ("A", "C", 5)])

    class Table:
        cost = [[1.0]]  # an attribute, as in the notebook
        successors, predecessors = inner.successors, inner.predecessors
        heuristic, has_state = inner.heuristic, inner.has_state

    p = DStarLite(Table(), "A", "C")
    p.plan()
    p.update_edges(inner.set_cost("B", "C", 9))
    assert p.plan().cost == 5
