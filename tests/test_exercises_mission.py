"""The value-function grader passes the reference, spots a stub, fails plausible mistakes."""

import heapq
import math
from collections import deque

from boss_tutorial.exercises.mission import grade_value_function, value_function_cases
from boss_tutorial.mission import value_function


def reference(graph, goal):
    return value_function(graph, goal)


def with_inf_entries(graph, goal):
    """Also correct: unreachable nodes given math.inf explicitly."""
    V = value_function(graph, goal)
    return {n: V.get(n, math.inf) for n in graph.nodes}


def forward_dijkstra(graph, goal):
    """A classic mistake: cost *from* the goal (successors) instead of *to* it."""
    V, OPEN, done = {goal: 0}, [(0, goal)], set()
    while OPEN:
        v, n = heapq.heappop(OPEN)
        if n in done:
            continue
        done.add(n)
        for m in graph.successors(n):
            c = graph.edges[n, m]["cost"]
            if c != math.inf and v + c < V.get(m, math.inf):
                V[m] = v + c
                heapq.heappush(OPEN, (V[m], m))
    return V


def first_value_wins(graph, goal):
    """Breadth-first: a node keeps the first value found, not the smallest."""
    V, todo = {goal: 0}, deque([goal])
    while todo:
        n = todo.popleft()
        for m in graph.predecessors(n):
            c = graph.edges[m, n]["cost"]
            if m not in V and c != math.inf:
                V[m] = V[n] + c
                todo.append(m)
    return V


def unreachable_as_zero(graph, goal):
    V = value_function(graph, goal)
    return {n: V.get(n, 0) for n in graph.nodes}


def stub(graph, goal):
    raise NotImplementedError("exercise: write this part")


def test_reference_passes(capsys):
    assert grade_value_function(reference).passed
    assert "7/7 cases passed" in capsys.readouterr().out
    assert grade_value_function(with_inf_entries, verbose=False).passed


def test_stub_is_reported_as_not_written(capsys):
    r = grade_value_function(stub)
    assert not r.passed and not r.implemented
    assert "not written yet" in capsys.readouterr().out


def test_wrong_answers_fail_on_the_smallest_case_with_a_hint():
    names = [name for name, _, _ in value_function_cases()]
    expected_first_failure = {
        forward_dijkstra: names[0],  # the 3-node line already shows it
        first_value_wins: names[1],  # the diamond
        unreachable_as_zero: names[2],  # the unreachable node
    }
    for wrong, first in expected_first_failure.items():
        r = grade_value_function(wrong, verbose=False)
        assert not r.passed and r.implemented, wrong.__name__
        failed = [(name, msg) for name, ok, msg in r.results if not ok]
        assert failed[0][0] == first, wrong.__name__
        assert "hint:" in failed[0][1] and "expected" in failed[0][1]


def test_diamond_message_explains_the_best_way():
    r = grade_value_function(first_value_wins, verbose=False)
    msg = dict((n, m) for n, ok, m in r.results if not ok)[value_function_cases()[1][0]]
    assert "V('a') = 6, expected 3" in msg and "to 'c'" in msg
