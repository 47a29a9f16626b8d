"""Reading a path off a backward search (D* Lite, AD*): follow argmin c(s, s') + g(s').

A backward search stores g(s), the cost from s *to the goal*. The robot at s_start moves
to the successor s' that minimises c(s, s') + g(s'), and so on until the goal: no parent
pointers are needed, which is why the start can move freely (Koenig & Likhachev 2002).
"""

from __future__ import annotations

import math

INF = math.inf


def best_successor(graph, g, s) -> tuple:
    """``(argmin, min)`` over the successors s' of ``s`` of c(s, s') + g(s').

    ``g`` is read as ``g[s']``: a planner's :class:`~boss_tutorial.search.tables.StateValues`
    or its ``table`` (``inf`` for a state without a value), or a dictionary of every
    state. Ties go to the first successor in the graph's order, so the path is
    deterministic.

    Examples
    --------
    >>> from boss_tutorial.search import ExplicitGraph
    >>> graph = ExplicitGraph([("s", "a", 1), ("s", "b", 1), ("a", "t", 5), ("b", "t", 2)])
    >>> best_successor(graph, {"a": 5, "b": 2, "t": 0}, "s")
    ('b', 3)
    """
    best, best_value = None, INF
    for s2, c in graph.successors(s):
        v = c + g[s2]
        if v < best_value:
            best, best_value = s2, v
    return best, best_value


def greedy_path(graph, g, start, goal, edge_costs: list | None = None) -> tuple:
    """Follow argmin c(s, s') + g(s') from ``start`` to ``goal``; return ``(path, cost)``.

    ``cost`` is the sum of the edge costs walked; pass a list as ``edge_costs`` to have the
    cost of each edge appended to it as well. ``g`` is read as in :func:`best_successor`.

    Raises
    ------
    RuntimeError
        If the walk revisits a state or reaches a dead end (it cannot once the search has
        finished with a finite cost at the start).

    Examples
    --------
    >>> from boss_tutorial.search import ExplicitGraph
    >>> graph = ExplicitGraph([("s", "a", 1), ("s", "b", 1), ("a", "t", 5), ("b", "t", 2)])
    >>> greedy_path(graph, {"a": 5, "b": 2, "t": 0}, "s", "t")
    (['s', 'b', 't'], 3)
    """
    s, path, cost, seen = start, [start], 0, {start}
    while s != goal:
        s2, value = best_successor(graph, g, s)
        if s2 is None or value == INF:
            raise RuntimeError(f"path extraction reached a dead end at {s!r}")
        if s2 in seen:
            raise RuntimeError(f"path extraction loops at {s2!r}")
        c = value - g[s2]
        cost += c
        if edge_costs is not None:
            edge_costs.append(c)
        s = s2
        seen.add(s)
        path.append(s)
    return path, cost


def path_edge_costs(graph, path) -> list:
    """The cost of each edge along ``path`` (``inf`` where the graph has no such edge).

    Examples
    --------
    >>> from boss_tutorial.search import ExplicitGraph
    >>> path_edge_costs(ExplicitGraph([("s", "a", 1), ("a", "t", 5)]), ["s", "a", "t"])
    [1, 5]
    """
    costs = []
    for a, b in zip(path, path[1:]):
        best = INF
        for s2, c in graph.successors(a):
            if s2 == b and c < best:
                best = c
        costs.append(best)
    return costs
