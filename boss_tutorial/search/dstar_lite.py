"""D* Lite (Koenig & Likhachev, AAAI 2002), the optimised version, for a robot that moves.

D* Lite searches **backwards**, from the goal towards the robot, so the values it keeps,
g(s) and the one-step look-ahead rhs(s), are costs *to the goal*. They stay valid when the
robot moves (the goal does not), so after an edge cost changes only the states whose
cost-to-goal changed have to be repaired. A state is *consistent* when g = rhs,
*over-consistent* when g > rhs (a cheaper path appeared) and *under-consistent* when
g < rhs (its path got more expensive).

The optimised version (the paper's Figure 4, design choices §6.2)::

    Key(s) = [min(g(s), rhs(s)) + h(s_start, s) + k_m ; min(g(s), rhs(s))]

    UpdateVertex(u):
      if g(u) != rhs(u) and u in U: U.Update(u, Key(u))
      elif g(u) != rhs(u) and u not in U: U.Insert(u, Key(u))
      elif g(u) = rhs(u) and u in U: U.Remove(u)

    ComputeShortestPath():
      while U.TopKey() < Key(s_start) or rhs(s_start) > g(s_start):
        u = U.Top(); k_old = U.TopKey(); k_new = Key(u)
        if k_old < k_new: U.Update(u, k_new)                  # lazy re-keying
        elif g(u) > rhs(u):                                   # over-consistent
          g(u) = rhs(u); U.Remove(u)
          for s in Pred(u): if s != s_goal: rhs(s) = min(rhs(s), c(s, u) + g(u))
                            UpdateVertex(s)
        else:                                                 # under-consistent
          g_old = g(u); g(u) = inf
          for s in Pred(u) + {u}:
            if rhs(s) = c(s, u) + g_old and s != s_goal: rhs(s) = min_s' c(s, s') + g(s')
            UpdateVertex(s)

What differs from the lecture slide (which shows the *basic* version, the paper's Figure 3,
without a moving robot):

* ``k_m`` is added to the first key component. When the robot has moved from ``s_last``
  to ``s_start``, ``k_m += h(s_last, s_start)`` and ``s_last = s_start`` before the next
  search, so the keys already in U stay lower bounds of the keys they would get now
  (``h(s_last, s) <= h(s_last, s_start) + h(s_start, s)``); they are fixed lazily when they
  reach the top (``k_old < k_new``) instead of re-keying the whole queue. The paper writes
  these two lines where edge costs change, because its Main() searches only then; here
  :meth:`DStarLite.plan` may search after any move (the robot was pushed, relocalised,
  placed by a widget), so they run before every search too. Without them the stopping
  test compares the start's key with stale keys that may be *above* their true values
  and stops early, with a wrong path labelled optimal.
* rhs is updated incrementally (the ``min(rhs(s), c + g(u))`` line and the ``c_old`` test on
  edge changes) instead of a full minimum over successors each time.
* (Speed, not semantics.) ``UpdateVertex(s)`` is called only for a predecessor whose rhs
  changed: with g(s) and rhs(s) as they were, s already is where it belongs (in U exactly
  when inconsistent). A key equal to the one s has in U is not pushed again, and
  ``Key(s_start)`` is recomputed only when g or rhs of the start changed. Before the
  robot's first move every key in U is exact (``k_m = 0``, and every change of g or rhs
  re-keyed its state), so ``k_old < k_new`` cannot hold: those searches skip that test
  and its ``Key(u)`` per expansion (:attr:`DStarLite.keys_exact`).
* The loop runs while ``rhs(s_start) > g(s_start)``, not ``!=``: the start may stay
  over-consistent, with ``g(s_start) = inf`` and a correct rhs. So this module reads the
  cost from ``rhs(s_start)`` and reports "no path" when ``rhs(s_start) = inf``, although the
  paper's own comment tests ``g(s_start)`` (design choices §6.5, point 2). The robot
  moves to ``argmin c(s_start, s') + g(s')``.

Costs and heuristics are integers (:mod:`.costs`), so keys compare exactly: with float
costs, keys that are mathematically equal differ in the last bit and the loop can stop one
expansion early with a too-low cost (section 6.5, point 1).

:meth:`DStarLite.calculate_key` and :meth:`DStarLite.update_vertex` are ordinary methods
that the search calls through ``self``, so a subclass (an exercise) can replace them.
"""

from __future__ import annotations

import math
import time
from functools import partial
from collections.abc import Iterable

from .astar import validate_endpoints
from .budget import check_budget
from .graph import check_edge_changes, heuristic_violation
from .queue import PriorityQueue
from .tables import StateValues
from .result import BUDGET_EXHAUSTED, NO_PATH, SOLVED, Iteration, PlanResult
from .greedy import best_successor, greedy_path

INF = math.inf


class DStarLite:
    """D* Lite, optimised version, searching from ``goal`` back to a moving ``start``.

    Parameters
    ----------
    graph : Graph
        ``successors(s)``, ``predecessors(s)`` (pairs of state and integer cost) and a
        consistent integer ``heuristic(a, b)``. The graph is read live: change it (e.g.
        ``GridGraph.block``), then pass the returned changes to :meth:`update_edges`.
    start, goal : state
        The robot's position and its goal; checked with ``graph.validate_state``.
    trace : Trace, optional
        Records ``iteration`` (with ``k_m``), ``expand``, ``open_insert``, ``open_remove``,
        ``set_g``, ``set_rhs``, ``edge_change``, ``start_moved`` and ``solution``.

    Attributes
    ----------
    g, rhs : StateValues
        Cost-to-goal estimate and one-step look-ahead, infinity where none is set; read
        like dictionaries (``planner.g[s]``, ``planner.rhs.get(s, inf)``). On a grid the
        values are a flat list (:mod:`.tables`), which the search reads directly.
    OPEN : PriorityQueue
        The paper's U: the locally inconsistent states, keyed by :meth:`calculate_key`.
    k_m : int
        The key modifier: the heuristic distance the robot has moved, summed at each
        moment edge costs changed.
    start, goal, s_last : state
        ``s_last`` is where the robot was when edge costs last changed.
    keys_exact : bool
        True until the robot first moves (or an edge change alters the heuristic): every
        key in U is then its state's key now, and the search skips the lazy re-keying test.

    Raises
    ------
    ValueError
        If the graph rejects ``start`` or ``goal``.

    Examples
    --------
    >>> from boss_tutorial.search import ExplicitGraph
    >>> g = ExplicitGraph([("A", "B", 1), ("B", "D", 1), ("A", "C", 1), ("C", "D", 3)])
    >>> planner = DStarLite(g, "A", "D")
    >>> r = planner.plan()
    >>> r.status, r.path, r.cost
    ('solved', ['A', 'B', 'D'], 2)
    >>> planner.update_edges(g.set_cost("B", "D", 5))   # the road through B gets worse
    >>> r = planner.plan()
    >>> r.path, r.cost, r.expansions
    (['A', 'C', 'D'], 4, 2)
    """

    def __init__(self, graph, start, goal, *, trace=None):
        validate_endpoints(graph, start, goal)
        self.graph = graph
        self.start = start
        self.goal = goal
        self.trace = trace
        self.calls = 0
        self.initialize()

    # -- the paper's procedures ---------------------------------------------------------
    def initialize(self) -> None:
        """Initialize(): U empty, k_m = 0, g = rhs = inf, rhs(s_goal) = 0, goal in U."""
        self.s_last = self.start
        self.k_m = 0
        self.h_start = self._h_initial = self.heuristic_from_start()
        self.g = StateValues.for_graph(self.graph, self.start, self.goal)
        self.rhs = StateValues.for_graph(self.graph, self.start, self.goal)
        self.rhs[self.goal] = 0
        self.OPEN = PriorityQueue()
        key = self.calculate_key(self.goal)
        self.OPEN.push(self.goal, key)
        if self.trace is not None:
            self.trace.record("set_rhs", self.goal, value=0)
            self.trace.record("open_insert", self.goal, key=key)

    def calculate_key(self, s) -> tuple:
        """Key(s) = [min(g, rhs) + h(s_start, s) + k_m ; min(g, rhs)].

        Examples
        --------
        >>> from boss_tutorial.search import ExplicitGraph
        >>> planner = DStarLite(ExplicitGraph([(0, 1, 4)], lambda a, b: 0), 0, 1)
        >>> planner.calculate_key(1), planner.calculate_key(0)
        ((0, 0), (inf, inf))
        """
        g, rhs = self.g.table[s], self.rhs.table[s]
        m = g if g < rhs else rhs
        return (m + self.h_start(s) + self.k_m, m)

    def heuristic_from_start(self):
        """``h(s_start, s)`` as a function of ``s`` (kept as ``self.h_start``, made again
        when the start moves or edges change): the graph's ``heuristic_from(s_start)``
        where it has one (the grid's looks its tables up once: a fifth of the search's
        time went into the two-argument heuristic), else ``heuristic(s_start, s)``."""
        heuristic_from = getattr(self.graph, "heuristic_from", None)
        if heuristic_from is not None:
            return heuristic_from(self.start)
        return partial(self.graph.heuristic, self.start)

    @property
    def keys_exact(self) -> bool:
        """Whether every key in U is its state's key now, so that the lazy re-keying test
        cannot fire: true from Initialize() while ``k_m = 0`` and ``h_start`` is the
        function the first keys were made with. A move gives a new ``h_start``; so does
        an edge change on a graph whose heuristic reads the map (a lattice's), while a
        grid hands back the same octile function. Every change of g or rhs re-keys its
        state (UpdateVertex), so only h and k_m can make a key in U stale."""
        return self.k_m == 0 and self.h_start is self._h_initial

    def key(self, s) -> tuple:
        """The key of ``s`` (the name the slides use); see :meth:`calculate_key`."""
        return self.calculate_key(s)

    def update_vertex(self, u) -> None:
        """UpdateVertex(u): put an inconsistent u in U with its key, take a consistent u out.

        (The optimised version: rhs(u) is *not* recomputed here; the callers keep it
        up to date.)
        """
        OPEN = self.OPEN
        if self.g.table[u] != self.rhs.table[u]:
            key = self.calculate_key(u)
            if OPEN.key_of.get(u) != key:  # insert, or update the key of a queued u
                OPEN.push(u, key)
                if self.trace is not None:
                    self.trace.record("open_insert", u, key=key)
        elif u in OPEN:
            OPEN.remove(u)
            if self.trace is not None:
                self.trace.record("open_remove", u)

    # The under-consistent branch and edge increases need rhs(s) = min_s' c(s, s') + g(s').
    def _min_successor_rhs(self, s):
        """``min over s' in Succ(s) of c(s, s') + g(s')``, the rhs the pseudo-code
        recomputes (the minimum :func:`~.greedy.best_successor` finds)."""
        return best_successor(self.graph, self.g.table, s)[1]

    def _set_rhs(self, s, value) -> None:
        self.rhs.table[s] = value
        if self.trace is not None:
            self.trace.record("set_rhs", s, value=value)

    def catch_up_start(self) -> None:
        """``k_m = k_m + h(s_last, s_start); s_last = s_start`` (the paper's Main()).

        Called before every search and every edge update, so that each key in U was
        computed for the current ``s_last`` and stays a lower bound of its true key. A
        no-op when the robot has not moved since (``h(s, s) = 0``).
        """
        if self.s_last != self.start:
            self.k_m += self.graph.heuristic(self.s_last, self.start)
            self.s_last = self.start

    def compute_shortest_path(self, max_expansions=None, deadline=None) -> tuple:
        """ComputeShortestPath(): expand states until the start's cost is known.

        Parameters
        ----------
        max_expansions : int, optional
            Stop after this many expansions (the loop can be resumed by calling again).
        deadline : float, optional
            A ``time.perf_counter()`` value after which to stop.

        Returns
        -------
        (bool, int)
            Whether the loop finished, and how many states it expanded.
        """
        self.catch_up_start()  # keys in U must be lower bounds for the current start
        # Until the robot first moves every key in U is exact: each change of g or rhs
        # re-keys the state. Then `k_old < Key(u)` cannot hold, and the test, a Key()
        # computation per expansion, is skipped (see keys_exact).
        rekey = not self.keys_exact
        OPEN, goal = self.OPEN, self.goal
        g, rhs = self.g.table, self.rhs.table  # g(s) is g[s] (a flat list on a grid)
        predecessors = self.graph.predecessors
        key = self.calculate_key
        update_vertex = self.update_vertex
        trace = self.trace
        recording = trace is not None
        budget = INF if max_expansions is None else max_expansions
        expansions = 0
        start = self.start
        start_values, k_start = None, None
        while True:
            g_start, rhs_start = g[start], rhs[start]
            if (g_start, rhs_start) != start_values:  # Key(s_start) changes with them only
                start_values, k_start = (g_start, rhs_start), key(start)
            k_old, u = OPEN.peek()  # U.TopKey() and U.Top() in one look
            if not (k_old < k_start or rhs_start > g_start):
                return True, expansions
            if expansions >= budget or (
                deadline is not None and (expansions & 63) == 0
                and time.perf_counter() > deadline
            ):
                return False, expansions
            if rekey and k_old < (k_new := key(u)):  # stale, and lower thanks to k_m
                OPEN.push(u, k_new)  # U.Update(u, k_new)
                if recording:
                    trace.record("open_insert", u, key=k_new)
                continue
            g_u, rhs_u = g[u], rhs[u]
            expansions += 1
            if recording:
                trace.record("expand", u, g=g_u, rhs=rhs_u, key=k_old)
            if g_u > rhs_u:  # over-consistent: its cost-to-goal is now known
                g[u] = rhs_u
                OPEN.remove(u)
                if recording:
                    trace.record("set_g", u, value=rhs_u)
                for s, c in predecessors(u):
                    v = c + rhs_u
                    if v < rhs[s] and s != goal:
                        rhs[s] = v
                        if recording:
                            trace.record("set_rhs", s, value=v)
                        # (an unchanged rhs leaves s where it was in U: no UpdateVertex)
                        update_vertex(s)
            else:  # under-consistent: forget g(u) and repair whoever relied on it
                g_old = g_u
                g[u] = INF
                if recording:
                    trace.record("set_g", u, value=INF)
                for s, c in predecessors(u):
                    if s != goal and rhs[s] == c + g_old:  # rhs(s) relied on g(u)
                        v = self._min_successor_rhs(s)
                        if v != rhs[s]:
                            rhs[s] = v
                            if recording:
                                trace.record("set_rhs", s, value=v)
                            update_vertex(s)
                # u itself: no self-edge, so only UpdateVertex(u) applies.
                update_vertex(u)

    # -- the robot's side of Main() -------------------------------------------------------
    def move_start(self, s) -> None:
        """The robot moved to ``s`` (any state, on the path or not): the new ``s_start``.

        ``k_m`` is not changed here but before the next search or edge update
        (:meth:`catch_up_start`), by the heuristic distance from ``s_last``: several moves
        in a row add ``h(s_last, s)`` once, as in the paper.

        Raises
        ------
        ValueError
            If the graph rejects ``s`` (the planner is unchanged).
        """
        validate = getattr(self.graph, "validate_state", None)
        if validate is not None:
            validate(s, "start")
        self.start = s
        self.h_start = self.heuristic_from_start()
        if self.trace is not None:
            self.trace.record("start_moved", s)

    def update_edges(self, changes: Iterable) -> None:
        """Tell the planner that edge costs changed (the graph already has the new costs).

        Implements the paper's edge update: ``k_m += h(s_last, s_start)``, ``s_last =
        s_start``, then for every changed directed edge (u, v) with old cost ``c_old``::

            if c_old > c(u, v): if u != s_goal: rhs(u) = min(rhs(u), c(u, v) + g(v))
            elif rhs(u) = c_old + g(v): if u != s_goal: rhs(u) = min_s' c(u, s') + g(s')
            UpdateVertex(u)

        Parameters
        ----------
        changes : iterable of EdgeChange
            ``(u, v, old, new)`` as returned by ``GridGraph.set_cells`` / ``block`` /
            ``free`` or ``ExplicitGraph.set_cost``. When one edge appears several times
            (several calls in a row), its first ``old`` and last ``new`` are used.

        Raises
        ------
        ValueError
            If ``changes`` is not a list of 4-tuples, an end is not a state of the graph,
            a cost is negative, NaN or not an integer, or the graph does not have the new
            cost (:func:`~boss_tutorial.search.graph.check_edge_changes`); nothing is
            changed then.
        """
        changed = check_edge_changes(self.graph, changes)  # everything, before any change
        if not changed:
            return
        h = self.graph.heuristic  # the paper's two lines (as in catch_up_start)
        self.k_m += h(self.s_last, self.start)
        self.s_last = self.start
        self.h_start = self.heuristic_from_start()  # (a lattice's h reads the map)
        g, rhs, goal = self.g.table, self.rhs.table, self.goal
        recording = self.trace is not None
        for u, v, c_old, c_new in changed:
            if recording:
                self.trace.record("edge_change", None, u=u, v=v, old=c_old, new=c_new)
            if u != goal:
                g_v = g[v]
                if c_old > c_new:
                    if c_new + g_v < rhs[u]:
                        self._set_rhs(u, c_new + g_v)
                elif rhs[u] == c_old + g_v:
                    self._set_rhs(u, self._min_successor_rhs(u))
            self.update_vertex(u)

    # -- planning and reading the answer --------------------------------------------------
    def plan(self, *, max_expansions=None, time_limit=None) -> PlanResult:
        """Run ComputeShortestPath and return the path from the current start.

        Parameters
        ----------
        max_expansions : int, optional
            Expansion budget of this call. When it runs out the result has status
            ``"budget_exhausted"``; calling :meth:`plan` again continues the search.
        time_limit : float, optional
            Time budget of this call in seconds.

        Returns
        -------
        PlanResult
            ``cost`` is ``rhs(s_start)`` (equal to the sum of the edge costs of ``path``);
            ``"no_path"`` when ``rhs(s_start)`` is infinite. ``expansions`` counts this
            call only. If the heuristic is visibly inconsistent along the path
            (:func:`~boss_tutorial.search.graph.heuristic_violation`), the path may not
            be optimal: then ``epsilon`` is ``inf`` (no bound), ``heuristic_inconsistent``
            is True and ``reason`` says where.

        Raises
        ------
        ValueError
            If the budget is not a positive number (a ``TypeError`` too if it is not a
            number at all).
        RuntimeError
            If the greedy path does not reach the goal (a broken invariant, e.g. an
            inconsistent heuristic or edge changes that were not reported).
        """
        check_budget(max_expansions, time_limit)
        deadline = None if time_limit is None else time.perf_counter() + time_limit
        recording = self.trace is not None
        if recording:
            self.trace.record("iteration", None, index=self.calls, epsilon=1.0, k_m=self.k_m)
        self.calls += 1
        done, expansions = self.compute_shortest_path(max_expansions, deadline)
        if not done:
            return PlanResult(
                status=BUDGET_EXHAUSTED, epsilon=INF, expansions=expansions,
                iterations=[Iteration(1.0, INF, INF, expansions, [])],
                reason=f"budget exhausted after {expansions} expansions; call plan() again "
                       f"to continue the search",
            )
        cost = self.rhs[self.start]
        if cost == INF:
            return PlanResult(
                status=NO_PATH, epsilon=INF, expansions=expansions,
                iterations=[Iteration(1.0, INF, INF, expansions, [])],
                reason=f"no path: rhs(s_start) is infinite after {expansions} expansions",
            )
        costs: list = []
        path, path_cost = self.extract_path(costs)
        violation = heuristic_violation(
            path, costs, self.h_start, towards="start")
        if path_cost != cost and violation is None:
            raise RuntimeError(
                f"the greedy path costs {path_cost} but rhs(s_start) = {cost}: the planner "
                f"was not told about every edge change, or the heuristic is inconsistent")
        cost = path_cost  # (equal, unless the heuristic is inconsistent)
        bound = 1.0 if violation is None else INF
        if recording:
            self.trace.record("solution", None, path=path, cost=cost, epsilon=1.0, bound=bound)
        if violation is not None:  # the stopping test proved nothing: no optimality claim
            return PlanResult(
                status=SOLVED, path=path, cost=cost, epsilon=INF, expansions=expansions,
                iterations=[Iteration(1.0, INF, cost, expansions, path)],
                heuristic_inconsistent=True,
                reason=f"a path, NOT proven optimal: the heuristic is inconsistent along "
                       f"it ({violation}); {expansions} expansions")
        return PlanResult(
            status=SOLVED, path=path, cost=cost, epsilon=1.0, expansions=expansions,
            iterations=[Iteration(1.0, 1.0, cost, expansions, path)],
            reason=f"optimal path found after {expansions} expansions (k_m = {self.k_m})",
        )

    def best_successor(self, s) -> tuple:
        """``(argmin, min)`` over the successors s' of ``s`` of c(s, s') + g(s')."""
        return best_successor(self.graph, self.g.table, s)

    def extract_path(self, edge_costs: list | None = None) -> tuple:
        """Follow argmin c(s, s') + g(s') from the start to the goal; ``(path, cost)``.

        Raises
        ------
        RuntimeError
            If the walk revisits a state or reaches a dead end (it cannot after a finished
            :meth:`compute_shortest_path` with a finite ``rhs(s_start)``).
        """
        return greedy_path(self.graph, self.g.table, self.start, self.goal, edge_costs)

    def next_step(self):
        """Where the robot should move next (``None`` at the goal or with no path).

        Call it after :meth:`plan`: the move is argmin c(s_start, s') + g(s').
        """
        if self.start == self.goal or self.rhs.get(self.start, INF) == INF:
            return None
        s2, value = self.best_successor(self.start)
        return None if value == INF else s2
