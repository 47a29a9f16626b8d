"""Graders for the A* exercises (``solutions/01_astar_exercises.ipynb``).

``grade_astar(my_astar)``
    ``my_astar(graph, start, goal)`` must return ``(path, cost)``: the list of states
    from start to goal and its integer cost, or ``([], math.inf)`` when there is no path.
``grade_heuristic(my_heuristic)``
    ``my_heuristic(grid, a, b)`` must return an integer lower bound of the cost from
    cell ``a`` to cell ``b`` on a GridGraph: admissible, consistent, zero at the goal,
    and informative (not the zero heuristic).
"""

from __future__ import annotations

import math

import numpy as np

from ..search import astar, dijkstra
from ..world import GridGraph
from .grading import run_cases


def _grid_cases():
    """Grids from the smallest to the largest, each with (name, grid, start, goal)."""
    cases = []
    g = GridGraph.from_strings(["."])
    cases.append(("1x1 grid, start == goal", g, 0, 0))
    g = GridGraph.from_strings(["...", "...", "..."])
    cases.append(("3x3 free grid, corner to corner", g, g.state(0, 0), g.state(2, 2)))
    g = GridGraph.from_strings(["....", ".##.", "...."])
    cases.append(("4x3 grid with a wall", g, g.state(0, 1), g.state(3, 1)))
    g = GridGraph.from_strings([".#.", ".#.", ".#."])
    cases.append(("3x3 grid, goal walled off (no path)", g, g.state(0, 0), g.state(2, 0)))
    # Through the dangerous cell the goal is *generated* early at cost 8 cells, but the
    # way round the wall costs 6: only stopping when the goal is expanded finds it.
    g = GridGraph.from_strings([".~.", ".#.", "..."], dangerous_cost=7.0)
    cases.append(("3x3 grid where the goal is first reached the expensive way", g,
                  g.state(0, 0), g.state(2, 0)))
    g = GridGraph.from_strings(["......", ".~~~~.", ".~~~~.", "......"], dangerous_cost=3.0)
    cases.append(("6x4 grid with dangerous cells", g, g.state(0, 1), g.state(5, 2)))
    g = GridGraph.from_strings(["..#....", "..#.##.", "....#..", "##..#.#", "......."])
    cases.append(("7x5 maze", g, g.state(0, 0), g.state(6, 1)))
    rng = np.random.default_rng(7)
    for k in range(4):
        cost = np.ones((14, 14))
        u = rng.random((14, 14))
        cost[u < 0.3] = math.inf
        cost[(u >= 0.3) & (u < 0.45)] = 4.0
        cost[0, 0] = cost[13, 13] = 1.0
        g = GridGraph(cost)
        cases.append((f"random 14x14 grid #{k + 1}", g, 0, g.state(13, 13)))
    return cases


def _path_cost(graph, path):
    total = 0
    for a, b in zip(path, path[1:]):
        c = dict(graph.successors(a)).get(b)
        if c is None:
            raise AssertionError(f"the path steps from {graph.xy(a)} to {graph.xy(b)}, "
                                 f"which is not an edge of the grid")
        total += c
    return total


def grade_astar(my_astar, verbose: bool = True):
    """Run ``my_astar(graph, start, goal) -> (path, cost)`` on grids, smallest first."""

    def make(name, grid, s, g):
        def case():
            expected = astar(grid, s, g)
            out = my_astar(grid, s, g)
            if not (isinstance(out, tuple) and len(out) == 2):
                raise AssertionError(f"return (path, cost), got {out!r}")
            path, cost = out
            if not expected.success:
                if path or cost != math.inf:
                    raise AssertionError(f"there is no path, but you returned "
                                         f"path={path!r}, cost={cost!r}; return ([], math.inf)")
                return
            if cost != expected.cost:
                raise AssertionError(
                    f"cost {cost!r} from {grid.xy(s)} to {grid.xy(g)}, the optimum is "
                    f"{expected.cost} ({expected.cost_m:.3f} cells)")
            if not path or path[0] != s or path[-1] != g:
                raise AssertionError("the path must start at start and end at goal")
            if _path_cost(grid, path) != cost:
                raise AssertionError(f"the path's edges add up to {_path_cost(grid, path)}, "
                                     f"not the cost {cost} you returned")
        return name, case

    return run_cases("A* main loop", [make(*c) for c in _grid_cases()],
                     hint="stop when the goal is *expanded* (popped from OPEN), not when it "
                          "is first generated; skip successors already in CLOSED; push a "
                          "state again when its g improves", verbose=verbose)


def grade_heuristic(my_heuristic, verbose: bool = True):
    """Check ``my_heuristic(grid, a, b)``: integer, zero at the goal, admissible,
    consistent and informative, on grids from the smallest up."""

    def make(name, grid, _s, goal):
        def case():
            truth = {}
            for s in range(grid.num_states):
                if not grid.is_lethal(s):
                    truth[s] = dijkstra(grid, s, goal).cost
            h0 = my_heuristic(grid, goal, goal)
            if h0 != 0:
                raise AssertionError(f"h(goal, goal) must be 0, got {h0!r}")
            for s, d in truth.items():
                h = my_heuristic(grid, s, goal)
                if isinstance(h, bool) or not isinstance(h, (int, np.integer)):
                    raise AssertionError(f"h must be an integer (costs are integers), got "
                                         f"{h!r} at {grid.xy(s)}")
                if h > d:
                    raise AssertionError(
                        f"not admissible: h{grid.xy(s)} = {h} > true cost {d} to the goal "
                        f"{grid.xy(goal)}")
                for t, c in grid.successors(s):
                    ht = my_heuristic(grid, t, goal)
                    if h > c + ht:
                        raise AssertionError(
                            f"not consistent: h{grid.xy(s)} = {h} > c = {c} + "
                            f"h{grid.xy(t)} = {ht}")
            if grid.num_states > 1 and all(my_heuristic(grid, s, goal) == 0 for s in truth):
                raise AssertionError("h is 0 everywhere: admissible, but A* becomes Dijkstra")
        return name, case

    cases = [make(*c) for c in _grid_cases() if c[1].num_states > 1]
    return run_cases("admissible heuristic", cases,
                     hint="on an 8-connected grid a diagonal step covers one cell in x and "
                          "one in y for DIAGONAL_COST; Manhattan distance overestimates",
                     verbose=verbose)
