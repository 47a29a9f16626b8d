"""The priority queue, traces and results that every planner shares."""

import math
import random

import pytest

from boss_tutorial.search import (
    COST_SCALE, PlanResult, PriorityQueue, Trace, TraceReplay, edge_cost, heuristic_cost,
)
from boss_tutorial.search.costs import to_metres


def _queue_against_a_model(rng, make_key, steps: int, at_top: float) -> None:
    """Random pushes, removes and pops against a dictionary sorted by (key, state); with
    probability ``at_top`` the state is the one at the top (re-keyed or removed there:
    D* Lite's lazy re-keying and AD*'s expansion take the heap's fast paths)."""
    q, model = PriorityQueue(), {}
    for _ in range(steps):
        op = rng.random()
        top = q.peek()[1]
        s = top if (top is not None and rng.random() < at_top) else rng.randrange(40)
        if op < 0.5:
            key = make_key(rng)
            q.push(s, key)
            model[s] = key
        elif op < 0.72:
            q.remove(s)
            model.pop(s, None)
        elif model:
            best = min(model.items(), key=lambda kv: (kv[1], kv[0]))
            assert q.top_key() == best[1] and q.peek() == (best[1], best[0])
            assert q.top() == best[0] and q.pop() == best and model.pop(best[0]) == best[1]
        assert len(q) == len(model) and all((t in q) == (t in model) for t in range(40))
    assert [k for _, k in q.items()] == sorted(model.values())
    assert dict(q.items()) == model and len(q._heap) >= len(model)


@pytest.mark.parametrize("at_top", [0.0, 0.6])
@pytest.mark.parametrize("make_key", [lambda r: (r.randrange(50), r.randrange(5)),
                                      lambda r: r.random() * 9],  # the mission planner's
                         ids=["tuple keys", "float keys"])
def test_priority_queue_against_a_sorted_model(make_key, at_top):
    _queue_against_a_model(random.Random(3), make_key, 3000, at_top)


def test_priority_queue_rebuild_and_empty():
    q = PriorityQueue()
    assert q.top_key() == (math.inf, math.inf)
    with pytest.raises(KeyError):
        q.pop()
    for s in range(5):
        q.push(s, (s, 0))
    q.rebuild(lambda s: (-s, 0))
    assert [q.pop()[0] for _ in range(5)] == [4, 3, 2, 1, 0]


def test_queue_handles_many_states():
    q = PriorityQueue()
    for s in range(20000):
        q.push(s, (20000 - s, 0))
    assert q.pop() == (19999, (1, 0))


def test_trace_replay_rebuilds_sets():
    t = Trace()
    t.record("iteration", None, index=0, epsilon=2.0)
    t.record("open_insert", 1, key=(5, 0))
    t.record("open_insert", 2, key=(6, 0))
    t.record("expand", 1, g=0, key=(5, 0))
    t.record("closed_insert", 1)
    t.record("incons_insert", 3)
    t.record("iteration", None, index=1, epsilon=1.0)
    t.record("incons_to_open", None, states=[3])
    t.record("closed_clear", None)
    replay = TraceReplay(t, stride=2)
    s = replay.at(4)
    assert s.OPEN == {2: (6, 0)} and s.CLOSED == {1} and s.epsilon == 2.0
    s = replay.at(len(t) - 1)
    assert set(s.OPEN) == {2, 3} and s.INCONS == set() and s.CLOSED == set()
    assert s.epsilon == 1.0 and s.expanded_by_iteration == [[1], []]
    assert replay.at(-1).OPEN == {}
    with pytest.raises(IndexError):
        replay.at(len(t))
    with pytest.raises(ValueError, match="unknown trace event kind"):
        t.record("explode", 1)
    only = Trace(kinds=["expand"])
    only.record("open_insert", 1, key=1)
    only.record("expand", 1)
    assert len(only) == 1


def test_costs_round_edges_up_and_heuristics_down():
    assert edge_cost(1.0) == COST_SCALE and edge_cost(0.5) == COST_SCALE // 2
    assert edge_cost(1e-9) == 1  # any positive length costs at least one unit
    assert edge_cost(2 ** 0.5) == 19601 and heuristic_cost(2 ** 0.5) == 19600
    assert heuristic_cost(0) == 0 and to_metres(13860) == 1.0
    for bad in (-1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError):
            edge_cost(bad)
        with pytest.raises(ValueError):
            heuristic_cost(bad)


def test_plan_result_reads_well():
    r = PlanResult(status="solved", path=[1, 2], cost=2 * COST_SCALE, epsilon=1.0)
    assert r and r.cost_m == 2.0 and "2.0000 m" in repr(r)


def test_state_values_on_a_grid_and_on_named_states():
    from boss_tutorial.search import ExplicitGraph
    from boss_tutorial.search.tables import StateValues
    from boss_tutorial.world import GridGraph

    grid = GridGraph.from_strings(["...", ".#."])
    g = StateValues.for_graph(grid, 0, 5)
    assert isinstance(g.table, list) and len(g.table) == grid.num_states
    assert g[3] == math.inf and g.get(3) is None and g.get(3, math.inf) == math.inf
    g[3], g[0] = 7, 0
    assert dict(g) == {0: 0, 3: 7} and len(g) == 2 and 3 in g and 1 not in g
    assert g == {0: 0, 3: 7} and list(g.items()) == [(0, 0), (3, 7)]
    del g[3]
    assert 3 not in g and g[3] == math.inf
    for bad in (-1, 6, 2.0, "a", True):  # -1 must not read the last cell
        with pytest.raises(KeyError, match="not a state of the graph"):
            g[bad]
        with pytest.raises(KeyError):
            g[bad] = 1
        assert g.get(bad, "none") == "none" and bad not in g

    named = StateValues.for_graph(ExplicitGraph([("A", "B", 1)]), "A", "B")
    assert not isinstance(named.table, list)
    named["B"] = 0
    assert named["A"] == math.inf and dict(named) == {"B": 0} and "A" not in named
    named.table["C"]  # the search reads unknown states: inf, and remembered
    assert dict(named) == {"B": 0} and len(named) == 1
    assert repr(named) == "StateValues({'B': 0})"
