"""Grader for the mission-planning exercise (``solutions/08_mission_planning_exercises.ipynb``).

``grade_value_function(my_value_function)``
    ``my_value_function(graph, goal)`` must return a dict ``node -> V(node)``, the integer
    cost to go from every node to ``goal`` over the edges' ``"cost"`` attribute of a
    :class:`networkx.DiGraph` (a backward Dijkstra from the goal). Nodes that cannot reach
    the goal may be left out or given ``math.inf``; edges of cost ``math.inf`` are absent.
    The grader compares with :func:`boss_tutorial.mission.value_function` on graphs from
    the smallest up: a 3-node line, a diamond, a graph with an unreachable node, a removed
    (infinite-cost) edge, a planning graph with a blockage, and DARPA's sample RNDF.
"""

from __future__ import annotations

import math

import networkx as nx

from ..mission import MissionPlanner, value_function
from ..world.mdf import load_mission
from ..world.rndf import load_course
from .grading import run_cases


def _graph(edges):
    G = nx.DiGraph()
    for u, v, c in edges:
        G.add_edge(u, v, cost=c)
    return G


def value_function_cases():
    """``(name, graph, goal)`` from the smallest to the largest."""
    cases = [
        ("3-node line a -> b -> c, goal c", _graph([("a", "b", 2), ("b", "c", 3)]), "c"),
        # the first value found for a (via b, 6) is not the best one (via c, 3)
        ("diamond a -> {b, c} -> d, goal d",
         _graph([("a", "b", 1), ("b", "d", 5), ("a", "c", 2), ("c", "d", 1)]), "d"),
    ]
    G = _graph([("a", "b", 4), ("b", "c", 4), ("c", "b", 4), ("d", "a", 1)])
    G.add_edge("c", "e", cost=7)
    cases.append(("a node that cannot reach the goal (e has no way to b), goal b", G, "b"))
    G = _graph([("a", "b", 1), ("b", "c", 1), ("a", "c", 5)])
    G.add_edge("b", "c", cost=math.inf)  # removed by a blockage
    cases.append(("a removed edge b -> c (cost inf), goal c", G, "c"))
    G = _graph([("s", "a", 3), ("a", "g", 3), ("s", "b", 2), ("b", "a", 2), ("b", "g", 9),
                ("g", "s", 1), ("a", "s", 1)])
    cases.append(("a graph with cycles, goal g", G, "g"))
    net = load_course("sample")
    planner = MissionPlanner(net, load_mission("sample", net))
    cases.append(("DARPA sample RNDF, goal checkpoint 1 (waypoint 4.1.3)", planner.graph,
                  planner.checkpoint_node(0)))
    blocked = planner.graph.copy()
    for u, v in (("4.1.2", "4.1.3"), ("13.1.7", "4.2.5")):
        blocked.edges[u, v]["cost"] = math.inf
    cases.append(("DARPA sample RNDF with two edges removed, goal checkpoint 1", blocked,
                  planner.checkpoint_node(0)))
    return cases


def _explain(graph, goal, expected, node):
    """A sentence on how the expected value of ``node`` is made up."""
    if node not in expected:
        return f"{node!r} cannot reach {goal!r}: leave it out (or give it math.inf)"
    # the best first step: c(node, m) + V(m) == V(node)
    for m in graph.successors(node):
        c = graph.edges[node, m]["cost"]
        if m in expected and c != math.inf and c + expected[m] == expected[node]:
            return f"the best way leaves {node!r} to {m!r}: c = {c}, then V({m!r}) = {expected[m]}"
    return ""  # the goal itself


def grade_value_function(my_value_function, verbose: bool = True):
    """Run ``my_value_function(graph, goal) -> dict`` on several graphs, smallest first."""

    def make(name, graph, goal):
        def case():
            expected = value_function(graph, goal)
            out = my_value_function(graph.copy(), goal)
            if not isinstance(out, dict):
                raise AssertionError(f"return a dict node -> value, got {type(out).__name__}")
            got = {n: v for n, v in out.items() if v != math.inf}
            extra = sorted(set(got) - set(graph.nodes), key=str)
            if extra:
                raise AssertionError(f"{extra[0]!r} is not a node of the graph")
            for node in sorted(graph.nodes, key=lambda n: (expected.get(n, math.inf), str(n))):
                want, have = expected.get(node, math.inf), got.get(node, math.inf)
                if want != have:
                    why = _explain(graph, goal, expected, node)
                    raise AssertionError(f"V({node!r}) = {have}, expected {want}"
                                         + (f" ({why})" if why else ""))
                if have != math.inf and (isinstance(have, bool) or have != int(have)):
                    raise AssertionError(f"V({node!r}) = {have!r}: costs are integers")
        return name, case

    return run_cases("value function (backward Dijkstra)",
                     [make(*c) for c in value_function_cases()],
                     hint="start from the goal with V = 0 in a heap; pop the smallest V(n), "
                          "and relax the edges *entering* n (graph.predecessors(n)): "
                          "V(m) = min(V(m), c(m, n) + V(n)); skip a node popped twice and "
                          "edges of cost math.inf",
                     verbose=verbose)
