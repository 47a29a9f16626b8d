"""Traces: what a planner did, event by event, for animations, tables and tests.

A planner takes an optional ``trace`` argument. When it is a :class:`Trace`, the planner
calls ``trace.record(kind, state, **data)`` at each step of the algorithm; when it is
``None`` the planner skips the call, so the hot loop pays one ``is not None`` test.
Drawing code never plans: it replays a trace with :class:`TraceReplay`, which rebuilds the
sets OPEN, CLOSED and INCONS and the values g, rhs and key as they were after any event.

Event kinds (and the data each carries)
---------------------------------------
``iteration``       a search episode begins: ``index``, ``epsilon``
``expand``          a state is removed from OPEN and expanded: ``g``, ``key`` (and ``rhs``)
``open_insert``     a state enters OPEN or changes key there: ``key``
``open_remove``     a state leaves OPEN without being expanded
``closed_insert``   a state enters CLOSED
``closed_clear``    CLOSED is emptied (ARA*, AD* between episodes)
``incons_insert``   a state is put aside in INCONS
``incons_remove``   a state leaves INCONS without going to OPEN (it became consistent)
``incons_to_open``  every INCONS state moves to OPEN: ``states``
``open_rekey``      every OPEN state gets a new key: ``keys`` (a dict)
``set_g``           ``value``: g(s) changed
``set_rhs``         ``value``: rhs(s) changed
``set_v``           ``value``: v(s) changed (ARA*'s value at expansion)
``epsilon``         the inflation changed: ``value``
``edge_change``     an edge cost changed: ``u``, ``v``, ``old``, ``new`` (state is None)
``start_moved``     the robot moved: the state is the new start
``solution``        a solution is published: ``path``, ``cost``, ``epsilon``, ``bound``

Examples
--------
>>> t = Trace()
>>> t.record("open_insert", 7, key=(3, 0))
>>> t.record("expand", 7, g=0, key=(3, 0))
>>> t.expansions()
[7]
>>> TraceReplay(t).at(0).OPEN
{7: (3, 0)}
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Hashable

EVENT_KINDS = frozenset(
    {
        "iteration", "expand", "open_insert", "open_remove", "closed_insert",
        "closed_clear", "incons_insert", "incons_remove", "incons_to_open", "open_rekey",
        "set_g", "set_rhs", "set_v", "epsilon", "edge_change", "start_moved", "solution",
    }
)


@dataclass(frozen=True)
class Event:
    """One recorded step: its ``kind``, the ``state`` it concerns and its ``data``."""

    kind: str
    state: Hashable | None
    data: dict

    def __getitem__(self, name: str) -> Any:
        return self.data[name]


class Trace:
    """A recorder of planner events.

    Parameters
    ----------
    kinds : iterable of str, optional
        Record only these kinds (all by default); a long run can keep just ``expand``.
    """

    def __init__(self, kinds=None):
        if kinds is not None:
            unknown = set(kinds) - EVENT_KINDS
            if unknown:
                raise ValueError(f"unknown trace event kinds: {sorted(unknown)}")
        self._kinds = None if kinds is None else frozenset(kinds)
        self.events: list[Event] = []

    def record(self, kind: str, state=None, **data) -> None:
        """Append one event (planners call this; nobody else needs to)."""
        if self._kinds is not None and kind not in self._kinds:
            return
        if kind not in EVENT_KINDS:
            raise ValueError(f"unknown trace event kind {kind!r}")
        self.events.append(Event(kind, state, data))

    def __len__(self) -> int:
        return len(self.events)

    def __iter__(self):
        return iter(self.events)

    def __getitem__(self, i):
        return self.events[i]

    def of_kind(self, *kinds: str) -> list[Event]:
        """The events of the given kinds, in order."""
        return [e for e in self.events if e.kind in kinds]

    def expansions(self) -> list:
        """The expanded states, in order of expansion."""
        return [e.state for e in self.events if e.kind == "expand"]

    def solutions(self) -> list[Event]:
        """The published solutions, in order."""
        return self.of_kind("solution")


@dataclass
class Snapshot:
    """The planner's bookkeeping after some event, rebuilt from a trace.

    ``OPEN`` maps each state to its key; ``CLOSED`` and ``INCONS`` are sets; ``g``, ``rhs``
    and ``v`` hold every value set so far (missing means infinity); ``expanded`` is the list
    of states expanded in the current iteration; ``last`` is the event just applied.
    """

    index: int = -1
    OPEN: dict = field(default_factory=dict)
    CLOSED: set = field(default_factory=set)
    INCONS: set = field(default_factory=set)
    g: dict = field(default_factory=dict)
    rhs: dict = field(default_factory=dict)
    v: dict = field(default_factory=dict)
    epsilon: float = 1.0
    iteration: int = 0
    expanded: list = field(default_factory=list)
    expanded_by_iteration: list = field(default_factory=lambda: [[]])
    start: Hashable | None = None
    solution: Event | None = None
    last: Event | None = None

    def copy(self) -> "Snapshot":
        return Snapshot(
            self.index, dict(self.OPEN), set(self.CLOSED), set(self.INCONS), dict(self.g),
            dict(self.rhs), dict(self.v), self.epsilon, self.iteration, list(self.expanded),
            [list(x) for x in self.expanded_by_iteration], self.start, self.solution,
            self.last,
        )

    def open_table(self) -> list:
        """``(state, key)`` rows of OPEN sorted by key, as a planner would pop them."""
        return sorted(self.OPEN.items(), key=lambda item: item[1])

    def value(self, name: str, s) -> float:
        """``g``, ``rhs`` or ``v`` of ``s`` (infinity when never set)."""
        return getattr(self, name).get(s, math.inf)


class TraceReplay:
    """Replays a :class:`Trace`, giving the :class:`Snapshot` after any event.

    Snapshots are checkpointed every ``stride`` events, so stepping back and forth in a
    widget is fast even for long traces.
    """

    def __init__(self, trace: Trace, stride: int = 500):
        self.events = list(trace.events)
        self.stride = stride
        self._checkpoints: list[Snapshot] = [Snapshot()]
        snap = Snapshot()
        for i, event in enumerate(self.events):
            self.apply(snap, event, i)
            if (i + 1) % stride == 0:
                self._checkpoints.append(snap.copy())

    def __len__(self) -> int:
        return len(self.events)

    @staticmethod
    def apply(snap: Snapshot, e: Event, index: int) -> None:
        """Apply event ``e`` to ``snap`` in place."""
        k, s = e.kind, e.state
        if k == "expand":
            snap.OPEN.pop(s, None)
            snap.expanded.append(s)
            snap.expanded_by_iteration[-1].append(s)
        elif k == "open_insert":
            snap.OPEN[s] = e.data.get("key")
            snap.INCONS.discard(s)
        elif k == "open_remove":
            snap.OPEN.pop(s, None)
        elif k == "closed_insert":
            snap.CLOSED.add(s)
        elif k == "closed_clear":
            snap.CLOSED.clear()
        elif k == "incons_insert":
            snap.INCONS.add(s)
        elif k == "incons_remove":
            snap.INCONS.discard(s)
        elif k == "incons_to_open":
            for t in e.data.get("states", ()):
                snap.INCONS.discard(t)
                snap.OPEN.setdefault(t, None)
            snap.INCONS.clear()
        elif k == "open_rekey":
            snap.OPEN.update(e.data.get("keys", {}))
        elif k == "set_g":
            snap.g[s] = e.data["value"]
        elif k == "set_rhs":
            snap.rhs[s] = e.data["value"]
        elif k == "set_v":
            snap.v[s] = e.data["value"]
        elif k == "epsilon":
            snap.epsilon = e.data["value"]
        elif k == "iteration":
            snap.iteration = e.data.get("index", snap.iteration + 1)
            # expanded_by_iteration[i] lists the states expanded in episode i
            while len(snap.expanded_by_iteration) < snap.iteration + 1:
                snap.expanded_by_iteration.append([])
            snap.epsilon = e.data.get("epsilon", snap.epsilon)
            snap.expanded = []
        elif k == "start_moved":
            snap.start = s
        elif k == "solution":
            snap.solution = e
        snap.index = index
        snap.last = e

    def at(self, i: int) -> Snapshot:
        """The snapshot after event ``i`` (``-1``: before any event)."""
        if not -1 <= i < len(self.events):
            raise IndexError(f"event index {i} outside -1..{len(self.events) - 1}")
        c = (i + 1) // self.stride
        snap = self._checkpoints[c].copy()
        for j in range(c * self.stride, i + 1):
            self.apply(snap, self.events[j], j)
        return snap

    def expansion_indices(self) -> list[int]:
        """Indices of the ``expand`` events: natural frames for an animation."""
        return [i for i, e in enumerate(self.events) if e.kind == "expand"]
