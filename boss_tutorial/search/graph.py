"""The one graph interface every planner uses.

A planner sees a graph only through three methods (DESIGN.md section 3):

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
    """Raise ``ValueError`` unless ``cost`` is a non-negative integer (or ``math.inf``)."""
    if isinstance(cost, bool) or not isinstance(cost, (int, float)):
        raise ValueError(f"{where} cost must be a number, got {cost!r}")
    if cost != cost:  # NaN
        raise ValueError(f"{where} cost is NaN")
    if cost < 0:
        raise ValueError(f"{where} cost must be >= 0, got {cost!r}")
    if cost != math.inf and cost != int(cost):
        raise ValueError(
            f"{where} cost must be an integer (round up with search.costs.edge_cost), got {cost!r}"
        )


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

    def validate_state(self, s, role: str = "state") -> None:
        if s not in self._succ:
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
