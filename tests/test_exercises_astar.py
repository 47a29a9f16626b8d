"""The A* graders pass the reference, spot a stub and fail plausible wrong answers."""

import heapq
import math

from boss_tutorial.exercises.astar import grade_astar, grade_heuristic
from boss_tutorial.search import DIAGONAL_COST, STRAIGHT_COST, astar


def reference_astar(graph, start, goal):
    r = astar(graph, start, goal)
    return r.path, r.cost


def stops_when_goal_is_generated(graph, start, goal):
    """A classic mistake: return as soon as the goal is pushed, before it is expanded."""
    if start == goal:
        return [start], 0
    g, parent, CLOSED = {start: 0}, {start: None}, set()
    OPEN = [(graph.heuristic(start, goal), start)]
    while OPEN:
        _, s = heapq.heappop(OPEN)
        if s in CLOSED:
            continue
        CLOSED.add(s)
        for s2, c in graph.successors(s):
            if s2 not in CLOSED and g[s] + c < g.get(s2, math.inf):
                g[s2], parent[s2] = g[s] + c, s
                if s2 == goal:
                    path = [s2]
                    while parent[path[-1]] is not None:
                        path.append(parent[path[-1]])
                    return path[::-1], g[s2]
                heapq.heappush(OPEN, (g[s2] + graph.heuristic(s2, goal), s2))
    return [], math.inf


def octile(grid, a, b):
    (ax, ay), (bx, by) = grid.xy(a), grid.xy(b)
    dx, dy = abs(ax - bx), abs(ay - by)
    return STRAIGHT_COST * (max(dx, dy) - min(dx, dy)) + DIAGONAL_COST * min(dx, dy)


def manhattan(grid, a, b):
    (ax, ay), (bx, by) = grid.xy(a), grid.xy(b)
    return STRAIGHT_COST * (abs(ax - bx) + abs(ay - by))


def stub(*args):
    raise NotImplementedError("exercise: write this part")


def test_reference_passes():
    assert grade_astar(reference_astar, verbose=False).passed
    assert grade_heuristic(octile, verbose=False).passed


def test_stub_is_reported_as_not_written(capsys):
    r = grade_astar(stub)
    assert not r.passed and not r.implemented
    assert "not written yet" in capsys.readouterr().out
    assert not grade_heuristic(stub, verbose=False).implemented


def test_stopping_at_generation_fails_on_a_small_case():
    r = grade_astar(stops_when_goal_is_generated, verbose=False)
    assert r.implemented and not r.passed
    first_failure = next(name for name, ok, _ in r.results if not ok)
    assert "grid" in first_failure


def test_wrong_return_values_fail():
    assert not grade_astar(lambda g, s, t: None, verbose=False).passed
    assert not grade_astar(lambda g, s, t: ([s], 0), verbose=False).passed


def test_bad_heuristics_fail_with_the_reason():
    r = grade_heuristic(manhattan, verbose=False)
    assert not r.passed and "not admissible" in r.results[0][2]
    r = grade_heuristic(lambda g, a, b: 0, verbose=False)
    assert not r.passed and "0 everywhere" in r.results[0][2]
    r = grade_heuristic(lambda g, a, b: octile(g, a, b) / 2, verbose=False)
    assert not r.passed and "integer" in r.results[0][2]
    r = grade_heuristic(lambda g, a, b: 2 * octile(g, a, b), verbose=False)
    assert not r.passed
