"""A* search, line by line as on the lecture slide (and Dijkstra as A* with h = 0).

The slide's pseudo-code::

    g(s_start) = 0; all other g-values are infinite; OPEN = {s_start};
    while (s_goal is not expanded)
        remove s with the smallest [f(s) = g(s) + h(s)] from OPEN;
        insert s into CLOSED;
        for every successor s' of s such that s' not in CLOSED
            if g(s') > g(s) + c(s, s')
                g(s') = g(s) + c(s, s');
                insert s' into OPEN;

OPEN is a binary heap (``heapq``). Python's heap cannot lower a key in place, so
"insert s' into OPEN" pushes a new entry and the old one, now stale, is skipped when it is
popped: a state popped while already in CLOSED is simply ignored (lazy deletion). Ties in
f are broken towards the larger g, which is closer to the goal and expands fewer states.

Speed without a second copy: the one loop below reads ``g[s]``, ``parent[s]`` and
``CLOSED[s]`` the same way on every graph, and OPEN holds one integer per entry.

* A state is a small integer. A graph that numbers its states ``0 .. num_states - 1`` (a
  grid: ``y * width + x``) keeps g, parent and CLOSED in flat Python lists, the cheapest
  lookups Python has. Any other graph (named states, lattice
  states) is searched through a :class:`NumberedGraph` view that numbers states as the
  search meets them, as SBPL's environments do; results and traces name the graph's own
  states.
* A heap entry is the key ``(f, -g)`` packed into one integer
  (:func:`~boss_tutorial.search.keys.pack_key`: exact, since Python integers do not
  overflow) with the state's id in its lowest bits. Popping compares integers, not tuples:
  the heap's sifting is most of A*'s time on a grid.
* The heuristic is asked for once per goal as a one-argument function
  (:func:`heuristic_towards`): the grid works out the goal's row and column once.

With these, A* on the 512 x 512 Moving AI maps and random grids runs at 2.1-2.6 times the
speed of networkx's ``astar_path`` (``benchmarks/bench_astar.py``).
"""

from __future__ import annotations

import math
import numbers
import time
from heapq import heappop, heappush

from .graph import zero_heuristic
from .keys import KEY_BITS, pack_key, unpack_key
from .tables import is_dense
from .result import BUDGET_EXHAUSTED, NO_PATH, SOLVED, Iteration, PlanResult

INF = math.inf


def check_budget(max_expansions, time_limit) -> None:
    """Raise ``ValueError`` for a budget that is not a positive number (or None)."""
    if max_expansions is not None and (
        isinstance(max_expansions, bool) or not isinstance(max_expansions, int)
        or max_expansions < 1
    ):
        raise ValueError(f"max_expansions must be a positive integer, got {max_expansions!r}")
    if time_limit is not None and not (time_limit > 0):  # also rejects NaN
        raise ValueError(f"time_limit must be a positive number of seconds, got {time_limit!r}")


def validate_endpoints(graph, start, goal) -> None:
    """Let the graph reject a bad start or goal with a clear message."""
    validate = getattr(graph, "validate_state", None)
    if validate is not None:
        validate(start, "start")
        validate(goal, "goal")


class _Table(dict):
    """A dictionary with a default for missing states, read like a flat array: ``t[s]``."""

    __slots__ = ("default",)

    def __init__(self, default):
        super().__init__()
        self.default = default

    def __missing__(self, s):
        return self.default


def state_tables(graph, start, goal) -> tuple:
    """Empty ``g``, ``parent`` and ``CLOSED`` tables for one search of ``graph``.

    When the graph numbers its states ``0 .. num_states - 1`` (as a grid numbers its cells,
    ``y * width + x``), they are flat arrays indexed by state: list indexing is the fastest
    lookup Python has. For any other graph (names, lattice tuples) they are dictionaries
    read the same way, ``g[s]`` giving ``inf`` and ``CLOSED[s]`` false for a state never
    seen.

    Examples
    --------
    >>> from boss_tutorial.search import ExplicitGraph
    >>> g, parent, CLOSED = state_tables(ExplicitGraph([("A", "B", 1)]), "A", "B")
    >>> g["B"], CLOSED["B"]
    (inf, False)
    """
    if is_dense(graph, start, goal):
        n = graph.num_states
        return [INF] * n, [None] * n, [False] * n  # (a list reads faster than a bytearray)
    return _Table(INF), _Table(None), _Table(False)


class _Numbering(dict):
    """State -> id, giving each state the next id when it is first asked for."""

    __slots__ = ("states",)

    def __init__(self):
        super().__init__()
        self.states = []  # id -> state

    def __missing__(self, s):
        i = self[s] = len(self.states)
        self.states.append(s)
        return i


class NumberedGraph:
    """Any graph, its states numbered 0, 1, 2, ... as a search first meets them.

    OPEN keeps a state's id in the low bits of one integer (:func:`astar`), so A* searches
    over small integer ids. A grid has them (``y * width + x``); any other graph (named
    states, tuples) is searched through this view, which numbers states as SBPL's
    environments do, when they are first generated. ``states[i]`` is the state of id ``i``.

    Costs reach the search as Python ints (a numpy integer would overflow a packed key).
    A graph of fractional float costs (the course's integer costs are the rule; notebook 03
    shows why) is searched exactly too: from its first expansion on, every cost and
    heuristic value is scaled by ``2**FLOAT_BITS``, which turns every float of at least
    ``2**-(FLOAT_BITS - 52)`` into an exact integer, and :meth:`unscale` turns the results
    back. Sums are then exact (floats would round them).

    Examples
    --------
    >>> from boss_tutorial.search import ExplicitGraph
    >>> view = NumberedGraph(ExplicitGraph([("A", "B", 2), ("A", "C", 5)]))
    >>> a = view.id["A"]; view.successors(a), view.states
    ([(1, 2), (2, 5)], ['A', 'B', 'C'])
    """

    #: The scale of a graph of float costs, in bits.
    FLOAT_BITS = 128
    #: Key bits for a search through a view: room for scaled float costs.
    KEY_BITS = 256

    def __init__(self, graph):
        self.graph = graph
        self.id = _Numbering()
        self.states = self.id.states
        self.scale_bits = 0  # FLOAT_BITS once fractional costs were met
        self._expanded = 0

    def successors(self, i: int) -> list:
        ID, scale_bits, cost = self.id, self.scale_bits, self._cost
        self._expanded += 1
        edges = self.graph.successors(self.states[i])
        if not scale_bits:
            out = [(ID[s2], c if type(c) is int else cost(c)) for s2, c in edges]
            if not self.scale_bits:
                return out
            edges = self.graph.successors(self.states[i])  # scaling began: read them again
        return [(ID[s2], cost(c)) for s2, c in edges]

    def _cost(self, c) -> int:
        """An edge cost as an exact Python int in the search's units."""
        if isinstance(c, bool) or not isinstance(c, numbers.Real) or not (0 <= c < math.inf):
            raise ValueError(f"edge costs must be finite numbers >= 0, got {c!r}")
        if isinstance(c, int) and not self.scale_bits:  # an int subclass, numpy's ints
            return int(c)
        if not self.scale_bits and not float(c).is_integer():
            if self._expanded > 1:  # integer keys are in OPEN already: cannot rescale them
                raise ValueError(f"fractional cost {c!r} after integer ones: give a graph "
                                 f"integer costs (search.costs.edge_cost rounds up)")
            self.scale_bits = self.FLOAT_BITS
        if isinstance(c, float):
            scaled = math.ldexp(c, self.scale_bits)  # exact: a power-of-two scaling
            if scaled != int(scaled):
                raise ValueError(f"cost {c!r} is too small to be scaled exactly")
            return int(scaled)
        return int(c) << self.scale_bits

    def heuristic_towards(self, h):
        """The one-state heuristic ``h`` of the graph's states, read on ids, in the
        search's integer units (rounded down, which keeps it admissible and consistent
        with integer costs: ``h(a) <= c + h(b)`` gives ``floor(h(a)) <= c + floor(h(b))``)."""
        states = self.states

        def h_of_id(i):
            v = h(states[i])
            if type(v) is int and not self.scale_bits:
                return v
            if isinstance(v, bool) or not isinstance(v, numbers.Real) or not math.isfinite(v):
                raise ValueError(f"heuristic values must be finite numbers, got {v!r}")
            if isinstance(v, float):
                return math.floor(math.ldexp(v, self.scale_bits))
            return int(v) << self.scale_bits
        return h_of_id

    def unscale(self, v):
        """A cost of the search as the graph states it (an int, or a float)."""
        if not self.scale_bits or v == INF:
            return v
        return v / (1 << self.scale_bits)


def _packable(f, g, key_limit, s, id_bits) -> tuple:
    """``(f, g)`` as Python ints that :func:`pack_key` packs exactly: a numpy integer or
    whole float converted, a fractional f (from a float heuristic) rounded down, which is
    ``g + floor(h)``; or a ``ValueError`` saying why not (also for a state id ``s`` that
    does not fit in ``id_bits`` bits)."""
    if type(s) is not int or s >> id_bits:
        raise ValueError(f"state {s!r}: a graph whose start and goal are ints >= 0 must have "
                         f"only such states, below 2**{id_bits}")
    if not (isinstance(g, numbers.Integral) or isinstance(g, float) and g.is_integer()):
        raise ValueError(f"A* needs integer edge costs (search.costs.edge_cost rounds up), "
                         f"got g = {g!r}")
    if isinstance(f, bool) or not isinstance(f, numbers.Real) or not math.isfinite(f):
        raise ValueError(f"A* needs finite heuristic values, got f = {f!r}")
    if not -key_limit < int(g) < key_limit:
        raise ValueError(f"g = {g} is too large for exact keys (at most {key_limit} - 1)")
    return math.floor(f), int(g)


class _NamedTrace:
    """Records a trace of a search over ids with the graph's own states and units."""

    __slots__ = ("trace", "view")

    def __init__(self, trace, view):
        self.trace, self.view = trace, view

    def record(self, kind, state, **data):
        if self.view.scale_bits:
            data = {k: (self.view.unscale(v) if k in ("value", "g", "key") else v)
                    for k, v in data.items()}
        self.trace.record(kind, None if state is None else self.view.states[state], **data)


def heuristic_towards(graph, goal, heuristic=None):
    """The heuristic towards ``goal`` as a function of one state, ``h(s)``.

    A graph may offer ``heuristic_to(goal)``, a version with the goal worked out once (the
    grid's octile distance); otherwise this is ``heuristic(s, goal)`` (``heuristic``
    defaulting to ``graph.heuristic``).
    """
    if heuristic is None:
        heuristic_to = getattr(graph, "heuristic_to", None)
        if heuristic_to is not None:
            return heuristic_to(goal)
        heuristic = graph.heuristic
    return lambda s: heuristic(s, goal)


def reconstruct_path(parent, goal) -> list:
    """Follow parent pointers back from ``goal``; return the path start -> goal."""
    path = [goal]
    while parent[path[-1]] is not None:
        path.append(parent[path[-1]])
    path.reverse()
    return path


def astar(graph, start, goal, *, heuristic=None, trace=None, max_expansions=None,
          time_limit=None) -> PlanResult:
    """Find a cheapest path from ``start`` to ``goal`` with A*.

    Parameters
    ----------
    graph : Graph
        Anything with ``successors(s)`` and ``heuristic(a, b)`` (see
        :mod:`boss_tutorial.search.graph`), e.g. a :class:`~boss_tutorial.world.GridGraph`.
        A graph whose states are exactly the ints ``0 .. num_states - 1`` says so with a
        ``num_states`` attribute (A* then keeps its tables in flat arrays), and may offer
        ``heuristic_to(goal)``, the heuristic as a function of one state. States that are
        ints ``>= 0`` without a fixed count (a lattice numbers its states as it generates
        them) are their own ids; any other states are numbered (:class:`NumberedGraph`).
    start, goal : state
        Hashable states of ``graph``.
    heuristic : callable, optional
        ``h(s, goal) -> int``; defaults to ``graph.heuristic``. It must be admissible for
        the path to be optimal, and consistent for CLOSED states never to improve.
    trace : Trace, optional
        Records ``open_insert``, ``expand``, ``closed_insert``, ``set_g`` and ``solution``.
    max_expansions : int, optional
        Stop with status ``"budget_exhausted"`` after this many expansions.
    time_limit : float, optional
        Stop with status ``"budget_exhausted"`` after this many seconds.

    Returns
    -------
    PlanResult
        ``status`` is ``"solved"`` with the path and its integer cost, ``"no_path"`` when
        OPEN empties before the goal is expanded, or ``"budget_exhausted"``.

    Raises
    ------
    ValueError
        If the graph rejects ``start`` or ``goal`` (outside the map, on a lethal cell), or
        the budget is not a positive number.

    Examples
    --------
    >>> from boss_tutorial.search import ExplicitGraph
    >>> g = ExplicitGraph([("A", "B", 1), ("B", "D", 1), ("A", "C", 1), ("C", "D", 3)])
    >>> r = astar(g, "A", "D")
    >>> r.status, r.path, r.cost
    ('solved', ['A', 'B', 'D'], 2)
    >>> astar(g, "D", "A").status
    'no_path'
    """
    validate_endpoints(graph, start, goal)
    check_budget(max_expansions, time_limit)
    h = heuristic_towards(graph, goal, heuristic)
    view = None
    dense = is_dense(graph, start, goal)
    # states that are ints >= 0 (a lattice numbering its states as it generates them) are
    # their own ids, with dictionaries for tables; each pushed one is checked below 2**64
    own_ids = not dense and type(start) is int and type(goal) is int and min(start, goal) >= 0
    if not dense and not own_ids:  # search over ids (see NumberedGraph)
        view = graph = NumberedGraph(graph)
        h = view.heuristic_towards(h)
        start, goal = view.id[start], view.id[goal]
        if trace is not None:
            trace = _NamedTrace(trace, view)
    successors = graph.successors
    deadline = None if time_limit is None else time.perf_counter() + time_limit
    budget = -1 if max_expansions is None else max_expansions  # -1: expansions never reach it
    recording = trace is not None

    # g, parent and CLOSED: flat arrays indexed by state (0..n-1 on a grid), dictionaries
    # when the states are numbered as they are met
    g, parent, CLOSED = state_tables(graph, start, goal)
    # OPEN is a heap of integers: the key (f, -g) packed into one integer (pack_key), with
    # the state in the lowest id_bits bits. One integer compares much faster than a tuple.
    id_bits = graph.num_states.bit_length() if dense else 64  # (ids below 2**64)
    id_mask = (1 << id_bits) - 1
    key_bits = KEY_BITS if view is None else view.KEY_BITS  # (room for scaled floats)
    key_limit = 1 << (key_bits - 1)
    g[start] = 0
    h_start = h(start)
    OPEN = [pack_key(*_packable(h_start, 0, key_limit, start, id_bits), bits=key_bits)
            << id_bits | start]
    if recording:
        trace.record("iteration", None, index=0, epsilon=1.0)
        trace.record("set_g", start, value=0)
        trace.record("open_insert", start, key=h_start)
    expansions = 0
    status = NO_PATH

    while OPEN:
        entry = heappop(OPEN)  # the smallest key: smallest f, then largest g
        s = entry & id_mask
        if CLOSED[s]:  # a stale entry: s was reached more cheaply and already expanded
            continue
        if expansions == budget or (
            deadline is not None and (expansions & 255) == 0 and time.perf_counter() > deadline
        ):
            status = BUDGET_EXHAUSTED
            break
        CLOSED[s] = True
        expansions += 1
        g_s = g[s]
        if recording:
            trace.record("expand", s, g=g_s, key=unpack_key(entry >> id_bits, key_bits)[0])
            trace.record("closed_insert", s)
        if s == goal:
            status = SOLVED
            break
        for s2, c in successors(s):
            if CLOSED[s2]:
                continue
            g_new = g_s + c
            if g_new < g[s2]:
                g[s2] = g_new
                parent[s2] = s
                f2 = g_new + h(s2)
                if type(f2) is not int or g_new >= key_limit or s2 >> id_bits:  # (packable?)
                    f2, g_new = _packable(f2, g_new, key_limit, s2, id_bits)
                # pack_key(f2, -g_new), written out: a call per push would cost about 10 %
                heappush(OPEN, ((f2 << key_bits) - g_new) << id_bits | s2)
                if recording:
                    trace.record("set_g", s2, value=g_new)
                    trace.record("open_insert", s2, key=f2)

    if status == SOLVED:
        path = reconstruct_path(parent, goal)
        cost = g[goal]
        if view is not None:
            path, trace = [view.states[i] for i in path], trace and trace.trace
            cost = view.unscale(cost)
        if recording:
            trace.record("solution", None, path=path, cost=cost, epsilon=1.0, bound=1.0)
        return PlanResult(
            status=SOLVED, path=path, cost=cost, epsilon=1.0, expansions=expansions,
            iterations=[Iteration(1.0, 1.0, cost, expansions, path)],
            reason=f"optimal path found after {expansions} expansions",
        )
    if status == BUDGET_EXHAUSTED:
        reason = f"budget exhausted after {expansions} expansions, before the goal was expanded"
    else:
        reason = f"no path: OPEN emptied after {expansions} expansions without reaching the goal"
    return PlanResult(
        status=status, expansions=expansions,
        iterations=[Iteration(1.0, INF, INF, expansions, [])], reason=reason,
    )


def dijkstra(graph, start, goal, **kwargs) -> PlanResult:
    """Dijkstra's algorithm: :func:`astar` with the zero heuristic.

    Examples
    --------
    >>> from boss_tutorial.search import ExplicitGraph
    >>> dijkstra(ExplicitGraph([(0, 1, 5), (1, 2, 5), (0, 2, 11)]), 0, 2).cost
    10
    """
    return astar(graph, start, goal, heuristic=zero_heuristic, **kwargs)
