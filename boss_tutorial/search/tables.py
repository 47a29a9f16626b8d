"""g and rhs of the incremental planners: one value per state, infinity where none is set.

D* Lite and AD* read ``rhs(s')`` of every predecessor of every state they expand, and
``g(s')`` of every successor when they rescan one: several reads per expansion, the most
frequent operation of the search after the heap's. Where they keep the values decides
much of their speed:

* on a graph that numbers its states ``0 .. num_states - 1`` (a grid numbers its cells
  ``y * width + x``) the values live in a flat Python list, read as ``table[s]``: about
  twice as fast as ``dict.get(s, inf)`` (24 against 46 ns a read, measured on the course's
  machine; D* Lite's first search on a 512 x 512 grid took 15 % less time with lists), the
  same choice A* makes for its g (:func:`~boss_tutorial.search.astar.state_tables`);
* on any other graph (named states, a lattice's ids) in a dictionary that answers
  infinity for a state it has not seen (and then remembers it).

The planners' loops read that ``table`` directly. People, exercises and drawings read
the values through :class:`StateValues`, a dictionary-like view over it: ``g[s]`` (inf
for a state never set), ``g.get(s, inf)``, ``g[s] = v``, and ``items()``, ``len`` and
``in`` over the states with a *finite* value (the paper's "g = inf" is "no value yet").

Examples
--------
>>> from boss_tutorial.world import GridGraph
>>> grid = GridGraph.from_strings(["...", "..."])
>>> g = StateValues.for_graph(grid, grid.state(0, 0), grid.state(2, 1))
>>> g[4] = 7
>>> type(g.table).__name__, g[4], g[0], g.get(0, "none"), dict(g), 4 in g, 0 in g
('list', 7, inf, 'none', {4: 7}, True, False)
>>> g[6]
Traceback (most recent call last):
...
KeyError: '6 is not a state of the graph (states are 0 .. 5)'
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import MutableMapping

INF = math.inf


def _infinity() -> float:
    return INF


def is_dense(graph, *states) -> bool:
    """Whether ``graph`` numbers its states ``0 .. num_states - 1`` and ``states`` are such
    numbers (a grid and its cells; a named or lattice graph is not)."""
    n = getattr(graph, "num_states", None)
    return (type(n) is int and all(type(s) is int and 0 <= s < n for s in states))


class StateValues(MutableMapping):
    """A value per state of one graph, ``inf`` where none is set (D* Lite's and AD*'s g, rhs).

    Parameters
    ----------
    table : list or dict
        A list with one entry per state (a dense graph) or a dictionary whose missing
        states read as ``inf`` (any other graph); made by :meth:`for_graph`.

    Attributes
    ----------
    table : list or dict
        The values themselves, read and written by the planners' loops as ``table[s]``.

    Examples
    --------
    >>> from boss_tutorial.search import ExplicitGraph
    >>> rhs = StateValues.for_graph(ExplicitGraph([("A", "B", 1)]), "A", "B")
    >>> rhs["B"] = 0
    >>> rhs["A"], rhs["B"], list(rhs.items()), len(rhs)
    (inf, 0, [('B', 0)], 1)
    """

    __slots__ = ("table", "_n")

    def __init__(self, table):
        self.table = table
        self._n = len(table) if isinstance(table, list) else None

    @classmethod
    def for_graph(cls, graph, start, goal) -> "StateValues":
        """Infinite values for every state of ``graph``: a flat list if ``graph`` numbers its
        states densely (and ``start``, ``goal`` are such numbers), else a dictionary."""
        if is_dense(graph, start, goal):
            return cls([INF] * graph.num_states)
        return cls(defaultdict(_infinity))

    def _check(self, s) -> None:
        """A list is indexed by state: refuse what is not one (``-1`` would read the last)."""
        if not (type(s) is int and 0 <= s < self._n):
            raise KeyError(f"{s!r} is not a state of the graph (states are 0 .. {self._n - 1})")

    def __getitem__(self, s):
        if self._n is not None:
            self._check(s)
            return self.table[s]
        return self.table.get(s, INF)

    def __setitem__(self, s, value) -> None:
        if self._n is not None:
            self._check(s)
        self.table[s] = value

    def __delitem__(self, s) -> None:
        """Forget the value of ``s`` (it reads ``inf`` again)."""
        self[s] = INF

    def get(self, s, default=None):
        """The value of ``s`` if it is finite, else ``default`` (``g.get(s, inf)`` is g(s))."""
        try:
            value = self[s]
        except KeyError:
            return default
        return default if value == INF else value

    def __contains__(self, s) -> bool:
        """Whether ``s`` has a finite value."""
        return self.get(s) is not None

    def __iter__(self):
        """The states with a finite value."""
        if self._n is not None:
            return (s for s, v in enumerate(self.table) if v != INF)
        return (s for s, v in list(self.table.items()) if v != INF)

    def __len__(self) -> int:
        return sum(1 for _ in self)

    def __repr__(self) -> str:
        return f"StateValues({dict(self)!r})"
