"""Anytime D* (AD*; Likhachev, Ferguson, Gordon, Stentz & Thrun, ICAPS 2005).

AD* combines ARA* (an inflated heuristic gives a first solution fast, then epsilon falls
and each episode reuses the previous one's work) with D* Lite (a backward search from the
goal, so the values g and rhs are costs *to the goal* and survive the robot's moves and
repairs after edge costs change). It is the planner Boss ran on its (x, y, theta, v)
lattice in parking lots and for error recovery. The paper's pseudo-code, as on the
lecture slides (design choices §6.3)::

    key(s):  if g(s) > rhs(s): return [rhs(s) + eps * h(s_start, s) ; rhs(s)]
             else:             return [g(s)   +       h(s_start, s) ; g(s)]

    UpdateState(s):
      if s was not visited before: g(s) = inf
      if s != s_goal: rhs(s) = min_{s' in Succ(s)} c(s, s') + g(s')
      if s in OPEN: remove s from OPEN
      if g(s) != rhs(s):
          if s not in CLOSED: insert s into OPEN with key(s)
          else:               insert s into INCONS

    ComputeOrImprovePath():
      while min_{s in OPEN} key(s) < key(s_start) or rhs(s_start) != g(s_start):
          remove the state s with the minimum key from OPEN
          if g(s) > rhs(s): g(s) = rhs(s); CLOSED = CLOSED + {s}
                            for all s' in Pred(s): UpdateState(s')
          else:             g(s) = inf            # slide text: "g(s) = 1" (typo, or ∞ lost)
                            for all s' in Pred(s) + {s}: UpdateState(s')

    Main(): g = rhs = inf, rhs(s_goal) = 0, eps = eps_0, insert s_goal; ComputeOrImprovePath()
      publish an eps-suboptimal solution; forever:
        if edge costs changed: for every changed edge (u, v): UpdateState(u)
        if the changes were significant: increase eps or replan from scratch
        elif eps > 1: decrease eps
        move INCONS into OPEN; re-key all of OPEN; CLOSED = {}
        ComputeOrImprovePath(); publish an eps-suboptimal solution
        if eps = 1: wait for changes in edge costs

Only over-consistent states (g > rhs: a cheaper path was found) get the inflated key: an
under-consistent state (g < rhs: its old path got dearer) carries a g that is too *low*,
and every state that relied on it must hear so before the search may stop; inflating its
key would postpone it past the stopping test and publish a too-low cost (design choices
§6.5, point 6). The whole of OPEN is re-keyed at every episode (eager re-keying), so a
moved start needs no ``k_m`` as in D* Lite (design choices §6.5, point 3).

Incremental rhs, as in D* Lite's optimised version. UpdateState(s') recomputes rhs(s') as a
minimum over all successors; when s is expanded as over-consistent only g(s) fell, so for
its predecessors that minimum is ``min(rhs(s'), c(s', s) + g(s))``, and a predecessor whose
rhs does not change needs nothing at all; after an under-consistent expansion only the
predecessors whose rhs came through s (``rhs(s') = c(s', s) + g_old(s)``) rescan their
successors. Edge changes follow the same rule (:meth:`AnytimeDStar.update_edges`): a
cheaper edge (u, v) gives ``min(rhs(u), c + g(v))``, a dearer one a rescan only where
rhs(u) came through it. The answers are the paper's; the work per expansion falls from a
rescan of every predecessor's successors (64 edge reads on a grid, 104 on the lattice) to
one read per predecessor.

Exact keys. Costs are integers (:mod:`.costs`) and so is every key: epsilon is stored as
an exact fraction ``p / q`` (``epsilon=2.5`` is 5/2) and the first key component is
multiplied by ``q``: ``[q*rhs + p*h ; rhs]`` orders states exactly as ``[rhs + eps*h ;
rhs]`` does, with no rounding at all (float keys give too-low costs, section 6.5 point 1;
``floor(eps*h)`` would be exact too but breaks the eps-consistency of the inflated
heuristic by up to one unit). All keys of an episode share one ``q``, because OPEN is
re-keyed whenever epsilon changes. Traces and :meth:`AnytimeDStar.key_in_cost_units`
divide by ``q`` so that people read keys in cost units.

:meth:`AnytimeDStar.key`, :meth:`AnytimeDStar.update_state` and
:meth:`AnytimeDStar.move_incons_to_open` are ordinary methods the search calls through
``self``, so an exercise can replace one of them in a subclass.
"""

from __future__ import annotations

import math
import numbers
import time
from collections.abc import Iterable
from dataclasses import dataclass
from functools import partial
from fractions import Fraction

from .astar import validate_endpoints
from .budget import check_budget, check_epsilon, check_schedule
from .graph import check_edge_changes, heuristic_violation
from .queue import PriorityQueue
from .tables import StateValues
from .result import BUDGET_EXHAUSTED, NO_PATH, SOLVED, Iteration, PlanResult
from .greedy import best_successor, greedy_path

INF = math.inf
ON_SIGNIFICANT = ("raise_epsilon", "replan")


@dataclass(frozen=True)
class SignificantChange:
    """The rule that decides whether edge changes are *significant* (AD*'s main loop).

    The paper leaves the rule to the application. This one [edu] says: changes are
    significant when **more than** ``max_edges`` directed edges changed at once, or when
    an edge of the current (last published) path got dearer by **more than** ``path_rise``
    times its old cost (a blocked edge, new cost infinite, always counts). A significant
    change makes AD* raise epsilon back to its initial value (a quick, loose repair first)
    or, with ``on_significant="replan"``, start again from scratch.

    Parameters
    ----------
    max_edges : int or None
        Threshold on the number of changed directed edges (``None``: no threshold).
    path_rise : float or None
        Threshold on the relative cost rise of an edge on the current path (``None``: the
        path is not looked at).

    Examples
    --------
    >>> from boss_tutorial.search import EdgeChange
    >>> rule = SignificantChange(max_edges=2, path_rise=0.5)
    >>> path = ["A", "B", "C"]
    >>> rule([EdgeChange("B", "C", 10, 14)], path)   # +40% on the path: not significant
    False
    >>> rule([EdgeChange("B", "C", 10, 16)], path)   # +60% on the path
    True
    >>> rule([EdgeChange("X", "Y", 1, 5)] * 3, path)  # three edges > max_edges = 2
    True
    """

    max_edges: int | None = 40
    path_rise: float | None = 0.5

    def __post_init__(self):
        if self.max_edges is not None and (
            isinstance(self.max_edges, bool) or not isinstance(self.max_edges, int)
            or self.max_edges < 0
        ):
            raise ValueError(f"max_edges must be a non-negative integer or None, "
                             f"got {self.max_edges!r}")
        if self.path_rise is not None and not (
            isinstance(self.path_rise, numbers.Real) and not isinstance(self.path_rise, bool)
            and self.path_rise >= 0 and math.isfinite(self.path_rise)
        ):
            raise ValueError(f"path_rise must be a finite number >= 0 or None, "
                             f"got {self.path_rise!r}")

    def __call__(self, changes, path) -> bool:
        """Whether ``changes`` (a list of EdgeChange) are significant for ``path``."""
        if self.max_edges is not None and len(changes) > self.max_edges:
            return True
        if self.path_rise is None or len(path) < 2:
            return False
        on_path = set(zip(path, path[1:]))
        for u, v, old, new in changes:
            if (u, v) in on_path and new > old * (1 + self.path_rise):
                return True
        return False


class AnytimeDStar:
    """Anytime D* from ``goal`` back to a moving ``start``, epsilon falling to 1.

    Parameters
    ----------
    graph : Graph
        ``successors(s)``, ``predecessors(s)`` (pairs of state and integer cost) and a
        consistent integer ``heuristic(a, b)``. The graph is read live: change it (e.g.
        ``GridGraph.block``), then pass the returned changes to :meth:`update_edges`.
    start, goal : state
        The robot's position and its goal; checked with ``graph.validate_state``.
    epsilon : float
        The initial inflation epsilon_0 (finite, >= 1); stored as an exact fraction.
    epsilon_step : float
        How much epsilon falls from one episode to the next (> 0); the last episode is
        always at exactly 1.
    significant_change : SignificantChange, callable or None
        Decides whether a batch of edge changes is significant: a
        :class:`SignificantChange` (the default, ``max_edges=40, path_rise=0.5``), any
        ``f(changes, path) -> bool`` (``path`` is the last published path), or ``None``
        (never significant).
    on_significant : {"raise_epsilon", "replan"}
        What a significant change does: raise epsilon back to ``epsilon`` and repair, or
        throw the search away and plan from scratch.
    trace : Trace, optional
        Records ``iteration``, ``epsilon``, ``expand``, ``open_insert`` / ``open_remove``,
        ``closed_insert`` / ``closed_clear``, ``incons_insert`` / ``incons_remove``,
        ``incons_to_open``, ``open_rekey``, ``set_g``, ``set_rhs``, ``edge_change``,
        ``start_moved`` and ``solution``. Keys are recorded in cost units (divided by q).

    Attributes
    ----------
    g, rhs : StateValues
        Cost-to-goal estimate and one-step look-ahead, infinity where none is set; read
        like dictionaries (``planner.g[s]``, ``planner.rhs.get(s, inf)``). On a grid the
        values are a flat list (:mod:`.tables`), which the search reads directly.
    OPEN : PriorityQueue
        Inconsistent states not yet expanded in this episode, by :meth:`key`.
    CLOSED, INCONS : set
        States expanded (as over-consistent) in this episode; inconsistent states of
        CLOSED, put aside until the next episode.
    epsilon : float
        The current inflation; ``eps_num / eps_den`` is the same number exactly.
    path : list
        The last published path (empty before the first one).

    Raises
    ------
    ValueError
        If the graph rejects ``start`` or ``goal``, or ``epsilon`` is below 1, NaN,
        infinite or above ``budget.MAX_EPSILON``, or ``epsilon_step`` is not positive and
        finite, or the schedule has more than ``budget.MAX_EPISODES`` episodes, or
        ``on_significant`` is unknown.
    TypeError
        If ``epsilon`` or ``epsilon_step`` is not a number, or ``significant_change`` is
        not callable.

    Examples
    --------
    >>> from boss_tutorial.search import ExplicitGraph
    >>> g = ExplicitGraph([("A", "B", 1), ("B", "D", 1), ("A", "C", 1), ("C", "D", 3)])
    >>> planner = AnytimeDStar(g, "A", "D", epsilon=2.0, epsilon_step=1.0)
    >>> r = planner.plan()
    >>> r.status, r.path, r.cost, r.epsilon, [it.epsilon for it in r.iterations]
    ('solved', ['A', 'B', 'D'], 2, 1.0, [2.0, 1.0])
    >>> planner.update_edges(g.set_cost("B", "D", 5))   # the road through B gets worse
    >>> r = planner.plan()
    >>> r.path, r.cost, planner.epsilon
    (['A', 'C', 'D'], 4, 1.0)
    """

    def __init__(self, graph, start, goal, *, epsilon=3.0, epsilon_step=0.5,
                 significant_change=SignificantChange(), on_significant="raise_epsilon",
                 trace=None):
        validate_endpoints(graph, start, goal)
        eps0, step = check_schedule(epsilon, epsilon_step)  # bounded: see .budget
        if significant_change is not None and not callable(significant_change):
            raise TypeError(f"significant_change must be a SignificantChange, a callable "
                            f"f(changes, path) -> bool or None, got {significant_change!r}")
        if on_significant not in ON_SIGNIFICANT:
            raise ValueError(f"on_significant must be one of {ON_SIGNIFICANT}, "
                             f"got {on_significant!r}")
        self.graph = graph
        self.start = start
        self.goal = goal
        self.epsilon0 = eps0
        self.epsilon_step = step
        self.significant_change = significant_change
        self.on_significant = on_significant
        self.trace = trace
        self.episodes = 0       # search episodes begun so far (the trace's iteration index)
        self.replans = 0        # times a significant change made AD* start from scratch
        self.initialize()

    # -- epsilon as an exact fraction ----------------------------------------------------
    @property
    def epsilon(self) -> float:
        """The current inflation factor (``eps_num / eps_den`` exactly)."""
        return self.eps_num / self.eps_den

    def set_epsilon(self, value) -> None:
        """Set epsilon (an exact fraction >= 1); OPEN must be re-keyed before searching."""
        eps = check_epsilon(value)
        self.eps_num, self.eps_den = eps.numerator, eps.denominator
        if self.trace is not None:
            self.trace.record("epsilon", None, value=self.epsilon)

    # -- the paper's procedures ----------------------------------------------------------
    def initialize(self) -> None:
        """Main()'s first lines: g = rhs = inf, rhs(s_goal) = 0, eps = eps_0, OPEN = {s_goal}."""
        self.g = StateValues.for_graph(self.graph, self.start, self.goal)
        self.rhs = StateValues.for_graph(self.graph, self.start, self.goal)
        self.rhs[self.goal] = 0
        self.OPEN = PriorityQueue()
        self.CLOSED: set = set()
        self.INCONS: set = set()
        self.path: list = []
        self.set_epsilon(self.epsilon0)
        self.prepare_heuristic()
        key = self.key(self.goal)
        self.OPEN.push(self.goal, key)
        # bookkeeping of the main loop (see plan())
        self._in_episode = False      # an episode began and its search has not finished
        self._decrease_next = False   # the next episode may lower epsilon
        self._pending = True          # edges changed or the start moved: a new episode
        self._converged = False       # the last episode ended at epsilon = 1 or no path
        self._last_status = None
        self._violation = None        # where the heuristic was seen inconsistent, if it was
        if self.trace is not None:
            self.trace.record("set_rhs", self.goal, value=0)
            self.trace.record("open_insert", self.goal, key=self.key_in_cost_units(key))

    def h(self, s) -> int:
        """h(s_start, s): the heuristic from the robot to ``s`` (a backward search)."""
        return self.h_start(s)

    def prepare_heuristic(self) -> None:
        """``h(s_start, s)`` as a function of ``s``, kept as ``self.h_start`` and made
        again when the start moves or edges change: the graph's ``heuristic_from(s_start)``
        where it has one (the grid looks its tables up once; the lattice builds its
        per-state tables now, outside the search, and not for the goal, A*'s end), else
        ``heuristic(s_start, s)``."""
        heuristic_from = getattr(self.graph, "heuristic_from", None)
        if heuristic_from is not None:
            self.h_start = heuristic_from(self.start)
        else:
            self.h_start = partial(self.graph.heuristic, self.start)

    def key(self, s) -> tuple:
        """key(s), scaled by ``eps_den``: exact integers, ordered like the paper's keys.

        Over-consistent (g > rhs): ``[q*rhs + p*h(s_start, s) ; rhs]``, i.e. q times
        ``rhs + eps*h``; otherwise ``[q*(g + h(s_start, s)) ; g]``, h *not* inflated.
        (``eps = p / q`` with ``p = eps_num``, ``q = eps_den``.)

        Examples
        --------
        >>> from boss_tutorial.search import ExplicitGraph
        >>> graph = ExplicitGraph([("S", "A", 5), ("A", "G", 10)],
        ...                       lambda a, b: 0 if a == b else 8)
        >>> planner = AnytimeDStar(graph, "S", "G", epsilon=2.5)   # p / q = 5 / 2
        >>> planner.rhs["A"] = 10                # over-consistent: g = inf > rhs = 10
        >>> k = planner.key("A"); k, planner.key_in_cost_units(k)   # 10 + 2.5 * 8 = 30
        ((60, 10), (30.0, 10))
        >>> planner.g["A"], planner.rhs["A"] = 10, 12    # under-consistent: 10 + 8 = 18
        >>> k = planner.key("A"); k, planner.key_in_cost_units(k)
        ((36, 10), (18.0, 10))
        """
        g, rhs = self.g.table[s], self.rhs.table[s]
        h = self.h_start(s)
        if g > rhs:
            return (self.eps_den * rhs + self.eps_num * h, rhs)
        return (self.eps_den * (g + h), g)

    def key_in_cost_units(self, key) -> tuple:
        """A key as people read it: the first component divided by ``eps_den``."""
        k1, k2 = key
        return (k1 / self.eps_den if k1 != INF else INF, k2)

    def update_state(self, s, rhs_is_current: bool = False) -> None:
        """UpdateState(s): recompute rhs(s), then put s in OPEN, INCONS or nowhere.

        A state that became consistent while waiting in INCONS leaves INCONS (SBPL's
        ``UpdateSetMembership``, design choices §6.5, point 7): moving it back to
        OPEN would be harmless but wasteful. ``rhs_is_current=True`` skips the minimum
        over successors: the search passes it after it has lowered rhs(s) incrementally.
        """
        rhs, trace = self.rhs.table, self.trace
        if not rhs_is_current and s != self.goal:
            best = self._min_successor_rhs(s)
            if best != rhs[s]:
                rhs[s] = best
                if trace is not None:
                    trace.record("set_rhs", s, value=best)
        OPEN = self.OPEN
        if self.g.table[s] != rhs[s]:
            if s not in self.CLOSED:
                key = self.key(s)
                if OPEN.key_of.get(s) != key:  # insert, or re-key s if it is queued
                    OPEN.push(s, key)
                    if trace is not None:
                        trace.record("open_insert", s, key=self.key_in_cost_units(key))
            elif s not in self.INCONS:
                self.INCONS.add(s)
                if trace is not None:
                    trace.record("incons_insert", s)
        else:
            if s in OPEN:
                OPEN.remove(s)
                if trace is not None:
                    trace.record("open_remove", s)
            if s in self.INCONS:
                self.INCONS.remove(s)
                if trace is not None:
                    trace.record("incons_remove", s)

    def _min_successor_rhs(self, s):
        """``min over s' in Succ(s) of c(s, s') + g(s')``, the rhs the pseudo-code
        recomputes (the minimum :func:`~.greedy.best_successor` finds)."""
        return best_successor(self.graph, self.g.table, s)[1]

    def compute_or_improve_path(self, max_expansions=None, deadline=None) -> tuple:
        """ComputeOrImprovePath(): expand states until s_start's value is eps-good.

        Parameters
        ----------
        max_expansions : int, optional
            Stop after this many expansions (calling again continues the search).
        deadline : float, optional
            A ``time.perf_counter()`` value after which to stop.

        Returns
        -------
        (bool, int)
            Whether the loop finished, and how many states it expanded.
        """
        OPEN, CLOSED, goal = self.OPEN, self.CLOSED, self.goal
        g, rhs = self.g.table, self.rhs.table  # g(s) is g[s] (a flat list on a grid)
        predecessors = self.graph.predecessors
        update_state, key = self.update_state, self.key
        trace = self.trace
        recording = trace is not None
        budget = INF if max_expansions is None else max_expansions
        expansions = 0
        start = self.start
        start_values, k_start = None, None
        while True:
            g_start, rhs_start = g[start], rhs[start]
            if (g_start, rhs_start) != start_values:  # key(s_start) changes with them only
                start_values, k_start = (g_start, rhs_start), key(start)
            k, s = OPEN.peek()
            # (OPEN can empty while s_start waits in INCONS: the paper's loop would pop
            # from an empty OPEN there; SBPL stops too.)
            if s is None or not (k < k_start or rhs_start != g_start):
                return True, expansions
            if expansions >= budget or (
                deadline is not None and (expansions & 63) == 0
                and time.perf_counter() > deadline
            ):
                return False, expansions
            OPEN.remove(s)
            g_s, rhs_s = g[s], rhs[s]
            expansions += 1
            if recording:
                trace.record("expand", s, g=g_s, rhs=rhs_s, key=self.key_in_cost_units(k))
            if g_s > rhs_s:  # over-consistent: its cost-to-goal improves to rhs(s)
                g[s] = rhs_s
                CLOSED.add(s)
                if recording:
                    trace.record("set_g", s, value=rhs_s)
                    trace.record("closed_insert", s)
                # UpdateState(s') for s' in Pred(s). Only g(s) fell, so the minimum over
                # successors is min(rhs(s'), c(s', s) + g(s)), as in D* Lite's optimised
                # version: no rescan of every successor of every predecessor, and nothing
                # to do when rhs(s') does not change.
                for s2, c in predecessors(s):
                    v = c + rhs_s
                    if v < rhs[s2] and s2 != goal:
                        rhs[s2] = v
                        if recording:
                            trace.record("set_rhs", s2, value=v)
                        update_state(s2, rhs_is_current=True)
            else:  # under-consistent: forget g(s) (the paper's infinity, the slide's "1")
                g_old = g_s
                g[s] = INF
                if recording:
                    trace.record("set_g", s, value=INF)
                # Only a predecessor whose rhs came through s needs the full minimum.
                for s2, c in predecessors(s):
                    if rhs[s2] == c + g_old:
                        update_state(s2)
                update_state(s)  # s itself: now over-consistent, back into OPEN
        return True, expansions

    def move_incons_to_open(self) -> None:
        """OPEN = OPEN + INCONS, INCONS = {}, then re-key every state of OPEN with key(s).

        The eager re-keying uses the current epsilon and the current s_start, which is why
        AD* needs no k_m.
        """
        moved = list(self.INCONS)
        for s in moved:
            self.OPEN.push(s, self.key(s))
        self.INCONS.clear()
        self.OPEN.rebuild(self.key)  # every key again: epsilon or s_start may have changed
        if self.trace is not None:
            self.trace.record("incons_to_open", None, states=moved)
            self.trace.record("open_rekey", None, keys={
                s: self.key_in_cost_units(k) for s, k in self.OPEN.key_of.items()})

    def begin_episode(self) -> None:
        """Start a search episode: INCONS into OPEN, re-key all of OPEN, CLOSED = {}."""
        if self.trace is not None:
            self.trace.record("iteration", None, index=self.episodes, epsilon=self.epsilon)
        self.episodes += 1
        self._in_episode, self._converged, self._pending = True, False, False
        self._decrease_next = False  # (set again when this episode publishes)
        self.move_incons_to_open()
        self.CLOSED.clear()
        if self.trace is not None:
            self.trace.record("closed_clear", None)

    # -- what happens to the robot and the world -----------------------------------------
    def move_start(self, s) -> None:
        """The robot moved to ``s``: make it the new s_start.

        No ``k_m``: the next episode re-keys all of OPEN for the new start anyway.

        Raises
        ------
        ValueError
            If the graph rejects ``s`` (the planner is left unchanged).
        """
        validate = getattr(self.graph, "validate_state", None)
        if validate is not None:
            validate(s, "start")
        if s == self.start:
            return
        self.start = s
        self._pending = True
        self.prepare_heuristic()
        if self.trace is not None:
            self.trace.record("start_moved", s)

    def is_significant(self, changes) -> bool:
        """Whether ``changes`` are significant under the planner's rule."""
        rule = self.significant_change
        return bool(rule(changes, self.path)) if rule is not None else False

    def update_edges(self, changes: Iterable) -> None:
        """Tell AD* that edge costs changed (the graph already has the new costs).

        For every changed directed edge (u, v), UpdateState(u): the source's rhs is what
        depends on c(u, v) (design choices §6.5, point 9). As in D* Lite's optimised
        version, rhs(u) is updated incrementally: an edge that got cheaper gives
        ``rhs(u) = min(rhs(u), c_new + g(v))``, no rescan; one that got dearer needs the
        minimum over u's successors only if rhs(u) came through it
        (``rhs(u) == c_old + g(v)``); a u whose rhs does not change needs nothing. Then
        the significant-change rule: if it fires, epsilon goes back to its initial value
        (``on_significant="raise_epsilon"``) or the search restarts from scratch
        (``"replan"``); otherwise the next episode lowers epsilon as usual.

        Parameters
        ----------
        changes : iterable of EdgeChange
            ``(u, v, old, new)`` as returned by ``GridGraph.set_cells`` / ``block`` /
            ``free`` or ``ExplicitGraph.set_cost``. An edge listed several times counts
            once, with its first ``old`` and last ``new`` cost.

        Raises
        ------
        ValueError
            If ``changes`` is not a list of 4-tuples, an end is not a state of the graph
            (``u = -1`` included), a cost is negative, NaN or not an integer, or the graph
            does not have the new cost
            (:func:`~boss_tutorial.search.graph.check_edge_changes`); nothing is changed
            then.
        """
        changed = check_edge_changes(self.graph, changes)  # everything, before any change
        if not changed:
            return
        significant = self.is_significant(changed)  # judged against the path before
        recording = self.trace is not None
        for u, v, old, new in changed:
            if recording:
                self.trace.record("edge_change", None, u=u, v=v, old=old, new=new)
        if significant and self.on_significant == "replan":
            self._restart()
            return
        self.prepare_heuristic()  # (a lattice's h reads the map)
        g, rhs = self.g.table, self.rhs.table
        for u, v, old, new in changed:
            if u == self.goal:
                continue                       # rhs(s_goal) = 0 whatever its edges cost
            rhs_u = rhs[u]
            if new < old:                      # cheaper: a new candidate for the minimum
                value = new + g[v]
                if value < rhs_u:
                    rhs[u] = value
                    if recording:
                        self.trace.record("set_rhs", u, value=value)
                    self.update_state(u, rhs_is_current=True)
            elif rhs_u != INF and rhs_u == old + g[v]:
                self.update_state(u)           # dearer, and rhs(u) came through it
        self._pending = True
        if significant:
            if self.epsilon0 > Fraction(self.eps_num, self.eps_den):
                self.set_epsilon(self.epsilon0)
            self._decrease_next = False

    def _restart(self) -> None:
        """Replan from scratch: forget every value (the trace is told state by state)."""
        if self.trace is not None:
            record = self.trace.record
            for s in list(self.OPEN):
                record("open_remove", s)
            for s in self.INCONS:
                record("incons_remove", s)
            record("closed_clear", None)
            for s, v in self.g.items():
                if v != INF:
                    record("set_g", s, value=INF)
            for s, v in self.rhs.items():
                if v != INF:
                    record("set_rhs", s, value=INF)
        self.replans += 1
        self.initialize()

    # -- the main loop and reading the answer --------------------------------------------
    def plan(self, *, max_expansions=None, time_limit=None) -> PlanResult:
        """Run AD*'s main loop: episodes with falling epsilon until epsilon = 1.

        The first episode after a change or a move repairs with the current epsilon (the
        initial one again after a significant change); each later episode first lowers
        epsilon by ``epsilon_step`` (never below 1, the last at exactly 1), moves INCONS
        into OPEN, re-keys all of OPEN and clears CLOSED. Each finished episode publishes
        a path. A budget that runs out stops the loop; calling :meth:`plan` again
        continues the interrupted episode.

        Parameters
        ----------
        max_expansions : int, optional
            Expansion budget of this call.
        time_limit : float, optional
            Time budget of this call in seconds.

        Returns
        -------
        PlanResult
            The last path published in this call, with its cost (the sum of its current
            edge costs) and ``epsilon`` = the bound it provably satisfies (the [edu]
            epsilon' of :meth:`suboptimality_bound`, <= the episode's epsilon); one
            :class:`Iteration` per episode (also an interrupted one, bound ``inf``).
            ``"budget_exhausted"`` when no episode of this call finished; ``"no_path"``
            when the goal cannot be reached from the start. Calling ``plan`` again with
            nothing changed returns the same path with no expansions. A heuristic seen to
            be inconsistent along the path gives ``epsilon = inf`` (no bound claimed),
            ``heuristic_inconsistent = True`` and a ``reason`` that says where. Both
            budgets are checked between episodes too, so episodes that expand nothing
            cannot run past them.

        Raises
        ------
        ValueError
            If the budget is not a positive number.
        RuntimeError
            If the greedy path does not reach the goal or costs more than g(s_start) (a
            broken invariant, e.g. an edge change that was not reported).
        """
        check_budget(max_expansions, time_limit)
        deadline = None if time_limit is None else time.perf_counter() + time_limit
        budget = INF if max_expansions is None else max_expansions
        if self._converged and not self._pending:
            return self._repeat_result()
        iterations: list = []
        total = 0
        published = None  # (path, cost, bound) of the last solution of this call
        while True:
            if self._pending or not self._in_episode:
                if self._decrease_next and self.epsilon > 1:
                    self.set_epsilon(max(Fraction(1), Fraction(self.eps_num, self.eps_den)
                                         - self.epsilon_step))
                self.begin_episode()
            done, n = self.compute_or_improve_path(
                None if budget == INF else budget - total, deadline)
            total += n
            if not done:
                iterations.append(Iteration(self.epsilon, INF, INF, n, []))
                break
            self._in_episode = False
            self._decrease_next = True
            if self.rhs.get(self.start, INF) == INF:
                iterations.append(Iteration(self.epsilon, INF, INF, n, []))
                self.path = []
                self._last_status, self._converged = NO_PATH, True
                return PlanResult(
                    status=NO_PATH, expansions=total, iterations=iterations,
                    reason=f"no path: rhs(s_start) is infinite after {total} expansions "
                           f"(the goal cannot be reached from the start)")
            costs: list = []
            path, cost = self.extract_path(costs)
            violation = heuristic_violation(  # every bound assumes a consistent heuristic
                path, costs, self.h_start, towards="start")
            if cost > self.g.get(self.start, INF) and violation is None:
                # The paper's theorem: the greedy path costs at most g(s_start) <= eps * g*.
                raise RuntimeError(
                    f"g(s_start) = {self.g.get(self.start, INF)} is below the cost {cost} of "
                    f"the path it leads to: a too-low cost estimate (an inflated "
                    f"under-consistent key? an edge change that was not reported?)")
            bound = self.suboptimality_bound(cost)
            if violation is not None:
                bound = INF  # the stopping test proved nothing
            self.path = path
            self._violation = violation
            published = (path, cost, bound, violation)
            self._last_status = SOLVED
            iterations.append(Iteration(self.epsilon, bound, cost, n, path))
            if self.trace is not None:
                self.trace.record("solution", None, path=path, cost=cost,
                                  epsilon=self.epsilon, bound=bound)
            if self.epsilon == 1:
                self._converged = True
                break
            if total >= budget or (deadline is not None and time.perf_counter() > deadline):
                break  # the next episode waits for the next call
        if published is None:
            return PlanResult(
                status=BUDGET_EXHAUSTED, expansions=total, iterations=iterations,
                reason=f"budget exhausted after {total} expansions, before the episode at "
                       f"epsilon = {self.epsilon:g} finished; call plan() again to continue")
        path, cost, bound, violation = published
        reason = (f"{len(iterations)} episode(s), {total} expansions; "
                  + ("converged at epsilon = 1" if self._converged else
                     f"budget ran out at epsilon = {self.epsilon:g}"))
        if violation is not None:
            reason = (f"a path, NOT proven optimal: the heuristic is inconsistent along it "
                      f"({violation}); " + reason)
        return PlanResult(status=SOLVED, path=path, cost=cost, epsilon=bound,
                          expansions=total, iterations=iterations, reason=reason,
                          heuristic_inconsistent=violation is not None)

    def _repeat_result(self) -> PlanResult:
        """plan() with nothing new to do: the last answer again, no expansions."""
        if self._last_status == NO_PATH:
            return PlanResult(status=NO_PATH, reason="no path (nothing changed since the "
                                                     "last plan())")
        path, cost = self.extract_path()
        if self._violation is not None:
            return PlanResult(status=SOLVED, path=path, cost=cost, epsilon=INF,
                              heuristic_inconsistent=True,
                              reason=f"nothing changed since the last plan(); NOT proven "
                                     f"optimal ({self._violation})")
        bound = self.suboptimality_bound(cost)
        return PlanResult(status=SOLVED, path=path, cost=cost, epsilon=bound,
                          reason="nothing changed since the last plan()")

    def suboptimality_bound(self, cost) -> float:
        """The bound the published cost satisfies: ``min(eps, eps')``, at least 1 [edu].

        ``eps' = cost / min_{s in OPEN + INCONS} (min(g, rhs)(s) + h(s_start, s))``: every
        path from s_start to the goal crosses an inconsistent state (all of which are in
        OPEN or INCONS), so the denominator is a lower bound of the optimal cost. This
        tighter bound is the ARA* analogue (design choices §6.3, marked
        educational); the AD* paper proves ``cost <= eps * optimal``.
        """
        eps = self.epsilon
        if cost == 0:
            return 1.0
        g, rhs, h = self.g.table, self.rhs.table, self.h_start
        lower = INF
        for states in (self.OPEN, self.INCONS):
            for s in states:
                v = min(g[s], rhs[s]) + h(s)
                if v < lower:
                    lower = v
        if lower == INF or lower <= 0:
            return 1.0 if lower == INF else eps
        return max(1.0, min(eps, cost / lower))

    def best_successor(self, s) -> tuple:
        """``(argmin, min)`` over the successors s' of ``s`` of c(s, s') + g(s')."""
        return best_successor(self.graph, self.g.table, s)

    def extract_path(self, edge_costs: list | None = None) -> tuple:
        """Greedily follow argmin c(s, s') + g(s') from s_start to the goal: ``(path, cost)``.

        Raises
        ------
        RuntimeError
            If the walk revisits a state or reaches a dead end.
        """
        return greedy_path(self.graph, self.g.table, self.start, self.goal, edge_costs)

    def next_step(self):
        """Where the robot should move next: argmin c(s_start, s') + g(s') (None at the
        goal or with no path)."""
        if self.start == self.goal or not self.path:
            return None
        s2, value = self.best_successor(self.start)
        return None if value == INF else s2
