"""The one graph interface every planner uses.

A planner sees a graph only through three methods:

``successors(s)``
    an iterable of ``(s2, cost)`` pairs, the edges leaving ``s``;
``predecessors(s)``
    an iterable of ``(s0, cost)`` pairs, the edges entering ``s``;
``heuristic(a, b)``
    an integer lower bound of the cost from ``a`` to ``b``, consistent:
    ``heuristic(a, c) <= cost(a, b) + heuristic(b, c)`` and ``heuristic(s, s) == 0``.

States are hashable (ints for grid cells, tuples for lattice states) and costs are
integers (see :mod:`boss_tutorial.search.costs`). A graph may also offer
``validate_state(s, role)``, which raises ``ValueError`` naming ``role`` ("start",
"goal") when ``s`` is not a usable state; planners call it at the door.

:class:`ExplicitGraph` is the simplest graph of all: a dictionary of edges. Tests use it
for brute-force checks, notebooks for hand-sized examples.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Hashable, Iterable
from typing import Callable, Protocol, runtime_checkable

State = Hashable


@runtime_checkable
class Graph(Protocol):
    """What a planner needs of a graph."""

    def successors(self, s: State) -> Iterable[tuple[State, int]]: ...

    def predecessors(self, s: State) -> Iterable[tuple[State, int]]: ...

    def heuristic(self, a: State, b: State) -> int: ...


def zero_heuristic(a: State, b: State) -> int:
    """The heuristic that knows nothing: turns A* into Dijkstra's algorithm."""
    return 0


def check_cost(cost, where: str = "edge") -> None:
    """Raise ``ValueError`` unless ``cost`` is a non-negative integer (or ``math.inf``).

    Any real number type is accepted (``int``, ``float``, numpy's ``int64`` and
    ``float64``), as long as its value is a whole number.

    Examples
    --------
    >>> import numpy as np
    >>> check_cost(np.int64(3)); check_cost(4.0); check_cost(math.inf)
    >>> check_cost(2.5)
    Traceback (most recent call last):
    ...
    ValueError: edge cost must be an integer (round up with search.costs.edge_cost), got 2.5
    """
    kind = type(cost)
    if kind is int or kind is float:  # the common case, without the slower ABC check
        pass
    elif isinstance(cost, bool) or not isinstance(cost, numbers.Real):
        raise ValueError(f"{where} cost must be a number, got {cost!r}")
    if cost != cost:  # NaN
        raise ValueError(f"{where} cost is NaN")
    if cost < 0:
        raise ValueError(f"{where} cost must be >= 0, got {cost!r}")
    if cost != math.inf and cost != int(cost):
        raise ValueError(
            f"{where} cost must be an integer (round up with search.costs.edge_cost), got {cost!r}"
        )


def has_state(graph, s) -> bool:
    """Whether ``s`` is a state of ``graph`` at all (lethal or not).

    Edge changes name states that may be lethal (a blocked cell loses its edges), so
    ``validate_state``, which rejects lethal starts, is not the test here. A graph answers
    with its own ``has_state(s)`` when it has one; a graph of dense integer ids
    ``0 .. num_states - 1`` (``GridGraph``) by that range, so that ``-1`` is not taken
    for the last cell; any other graph accepts every hashable ``s``.

    Examples
    --------
    >>> g = ExplicitGraph([("A", "B", 1)])
    >>> has_state(g, "A"), has_state(g, "Z")
    (True, False)
    """
    own = getattr(graph, "has_state", None)
    if own is not None:
        return bool(own(s))
    n = getattr(graph, "num_states", None)
    if isinstance(n, numbers.Integral):
        return ((type(s) is int or not isinstance(s, bool) and isinstance(s, numbers.Integral))
                and 0 <= s < n)
    try:
        hash(s)
    except TypeError:
        return False
    return True


def check_edge_changes(graph, changes) -> list:
    """Validate a batch of edge changes for D* Lite or AD*; return the real changes.

    Everything is checked before the planner changes anything: ``changes`` must be an
    iterable of ``EdgeChange(u, v, old, new)``, both ends states of the graph
    (:func:`has_state`), both costs valid (:func:`check_cost`), and, when the graph can
    say (a method ``graph.cost(u, v)``), the graph must already have the new cost. An edge listed
    several times counts once, with its first ``old`` and last ``new``; edges whose cost
    did not change in the end are dropped.

    Raises
    ------
    ValueError
        Naming the offending element.

    Examples
    --------
    >>> g = ExplicitGraph([("A", "B", 1)])
    >>> check_edge_changes(g, g.set_cost("A", "B", 4) + g.set_cost("A", "B", 5))
    [EdgeChange(u='A', v='B', old=1, new=5)]
    >>> check_edge_changes(g, [("A", "Z", 1, 2)])
    Traceback (most recent call last):
    ...
    ValueError: edge change ('A', 'Z', 1, 2): 'Z' is not a state of the graph
    """
    if changes is None or isinstance(changes, (str, bytes)) or not isinstance(changes, Iterable):
        raise ValueError(f"changes must be a list of EdgeChange, got {changes!r}")
    merged: dict = {}
    n = getattr(graph, "num_states", None)
    dense = type(n) is int and getattr(graph, "has_state", None) is None
    for ch in changes:
        if type(ch) is not EdgeChange and not (isinstance(ch, tuple) and len(ch) == 4):
            raise ValueError(f"an edge change must be EdgeChange(u, v, old, new), got {ch!r}")
        u, v, old, new = ch
        # (the common cases first, written out: a grid's robot passes dozens per step)
        if not (dense and type(u) is int and type(v) is int and 0 <= u < n and 0 <= v < n):
            for end in (u, v):
                if not has_state(graph, end):
                    raise ValueError(f"edge change {tuple(ch)!r}: {end!r} is not a state of "
                                     f"the graph")
        if not (type(old) is int and old >= 0 or old == math.inf):
            check_cost(old, f"old cost of edge ({u!r}, {v!r})")
        if not (type(new) is int and new >= 0 or new == math.inf):
            check_cost(new, f"new cost of edge ({u!r}, {v!r})")
        first = merged.get((u, v))
        if first is None:
            merged[(u, v)] = ch if type(ch) is EdgeChange else EdgeChange(u, v, old, new)
        else:
            merged[(u, v)] = EdgeChange(u, v, first.old, new)
    changed = [ch for ch in merged.values() if ch.old != ch.new]
    cost_of = getattr(graph, "cost", None)
    if callable(cost_of):  # (a graph may well have a ``cost`` that is not this method)
        for u, v, _, new in changed:
            try:
                now = cost_of(u, v)
            except (IndexError, KeyError, TypeError, ValueError):
                raise ValueError(f"edge ({u!r}, {v!r}) is not an edge of the graph") from None
            if now != new:
                raise ValueError(
                    f"edge ({u!r}, {v!r}) costs {now} in the graph, not the new cost {new}: "
                    f"change the graph first, then pass the changes it returned")
    return changed


def heuristic_violation(path, edge_costs, h, *, towards: str = "goal") -> str | None:
    """A sentence naming where ``h`` is visibly inconsistent along ``path``, else ``None``.

    A forward search (A*, ARA*) reads ``h(s)`` as a lower bound of the cost from ``s`` to
    the goal (``towards="goal"``); a backward search (D* Lite, AD*) reads ``h(s) =
    h(s_start, s)`` as a lower bound of the cost from the start to ``s``
    (``towards="start"``). Consistency asks ``h = 0`` at the reference end and
    ``h(a) <= c(a, b) + h(b)`` across every edge (in the search's direction). A planner
    that returns a path along which this fails cannot claim optimality: with such a
    heuristic its stopping test proves nothing. (Consistency can fail elsewhere, off the
    path, unseen; this is only what the path shows.)

    Parameters
    ----------
    path : list
        The states of the returned path, start first.
    edge_costs : list of int
        ``edge_costs[i]`` is the cost of the edge ``path[i] -> path[i + 1]``.
    h : callable
        ``h(s) -> int``, as described above.
    towards : {"goal", "start"}
        Which end ``h`` measures the distance to.

    Examples
    --------
    >>> heuristic_violation(["a", "b", "c"], [1, 1], {"a": 2, "b": 1, "c": 0}.get) is None
    True
    >>> heuristic_violation(["a", "b", "c"], [1, 1], {"a": 5, "b": 1, "c": 0}.get)
    "h('a') = 5 exceeds c('a', 'b') + h('b') = 2"
    >>> heuristic_violation(["a", "b"], [1], {"a": 0, "b": 3}.get, towards="start")
    "h('b') = 3 exceeds h('a') + c('a', 'b') = 1"
    """
    if towards not in ("goal", "start"):
        raise ValueError(f"towards must be 'goal' or 'start', got {towards!r}")
    if not path:
        return None
    hs = [h(s) for s in path]
    if towards == "goal":
        if hs[-1] != 0:
            return f"h({path[-1]!r}) = {hs[-1]} at the goal, not 0"
        for i, c in enumerate(edge_costs):
            if hs[i] > c + hs[i + 1]:
                return (f"h({path[i]!r}) = {hs[i]} exceeds c({path[i]!r}, {path[i + 1]!r}) "
                        f"+ h({path[i + 1]!r}) = {c + hs[i + 1]}")
        return None
    if hs[0] != 0:
        return f"h({path[0]!r}) = {hs[0]} at the start, not 0"
    for i, c in enumerate(edge_costs):
        if hs[i + 1] > hs[i] + c:
            return (f"h({path[i + 1]!r}) = {hs[i + 1]} exceeds h({path[i]!r}) + "
                    f"c({path[i]!r}, {path[i + 1]!r}) = {hs[i] + c}")
    return None


class ExplicitGraph:
    """A directed graph given by its edges, with an optional heuristic.

    Parameters
    ----------
    edges : iterable of (u, v, cost)
        Directed edges with non-negative integer costs.
    heuristic : callable, optional
        ``h(a, b) -> int``; defaults to the zero heuristic.

    Raises
    ------
    ValueError
        If a cost is negative, NaN or not an integer.

    Examples
    --------
    >>> g = ExplicitGraph([("A", "B", 2), ("B", "C", 3), ("A", "C", 7)])
    >>> sorted(g.successors("A"))
    [('B', 2), ('C', 7)]
    >>> g.set_cost("A", "C", 4)
    [EdgeChange(u='A', v='C', old=7, new=4)]
    """

    def __init__(
        self,
        edges: Iterable[tuple[State, State, int]] = (),
        heuristic: Callable[[State, State], int] | None = None,
    ):
        self._succ: dict[State, dict[State, int]] = {}
        self._pred: dict[State, dict[State, int]] = {}
        self._h = heuristic or zero_heuristic
        edges = list(edges)
        for u, v, c in edges:
            check_cost(c, f"edge ({u!r}, {v!r})")
        for u, v, c in edges:
            self._add(u, v, c)

    def _add(self, u, v, c):
        self._succ.setdefault(u, {})
        self._succ.setdefault(v, {})
        self._pred.setdefault(u, {})
        self._pred.setdefault(v, {})
        if c == math.inf:
            self._succ[u].pop(v, None)
            self._pred[v].pop(u, None)
        else:
            self._succ[u][v] = int(c)
            self._pred[v][u] = int(c)

    @property
    def states(self) -> list:
        """Every state that appears in an edge."""
        return list(self._succ)

    def successors(self, s):
        return self._succ.get(s, {}).items()

    def predecessors(self, s):
        return self._pred.get(s, {}).items()

    def heuristic(self, a, b):
        return self._h(a, b)

    def cost(self, u, v) -> float:
        """The cost of edge (u, v), ``math.inf`` if there is none."""
        return self._succ.get(u, {}).get(v, math.inf)

    def has_state(self, s) -> bool:
        """Whether ``s`` appears in an edge of the graph."""
        try:
            return s in self._succ
        except TypeError:  # unhashable
            return False

    def validate_state(self, s, role: str = "state") -> None:
        if not self.has_state(s):
            raise ValueError(f"{role} {s!r} is not a state of this graph")

    def set_cost(self, u, v, cost) -> list:
        """Set the cost of edge (u, v) (``math.inf`` removes it); return the change.

        Returns
        -------
        list of EdgeChange
            One element if the cost changed, none otherwise.
        """
        check_cost(cost, f"edge ({u!r}, {v!r})")
        old = self.cost(u, v)
        if old == cost:
            return []
        self._add(u, v, cost)
        return [EdgeChange(u, v, old, cost)]


class EdgeChange(tuple):
    """A directed edge whose cost changed: ``(u, v, old, new)``; ``inf`` means no edge."""

    __slots__ = ()

    def __new__(cls, u, v, old, new):
        return tuple.__new__(cls, (u, v, old, new))

    u = property(lambda self: self[0])
    v = property(lambda self: self[1])
    old = property(lambda self: self[2])
    new = property(lambda self: self[3])

    def __repr__(self):
        return f"EdgeChange(u={self[0]!r}, v={self[1]!r}, old={self[2]!r}, new={self[3]!r})"
