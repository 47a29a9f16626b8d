"""The mission planner: a value function over the road network, routes, blockages.

Slides: "Mission planning: computes the best route through the road network, generates
checkpoints, uses gradient value function over the road network, is easily updated".
Design: design choices §8.

The idea
--------
The mission (an MDF) is an ordered list of checkpoints. For the next checkpoint ``c_k`` the
planner computes the **value function** ``V(n)``, the cost to go from every node ``n`` of
the road graph to ``c_k``, with one backward Dijkstra search from ``c_k`` over the
reversed edges. The best route from anywhere then follows the gradient of ``V``: from ``n``
take the successor ``m`` minimising ``c(n, m) + V(m)``. Because ``V`` is known
everywhere, the behavioral layer can also compare *local* options (which lane, U-turn or
go on, which exit) by ``c(n, m) + V(m)`` without planning again. On reaching ``c_k`` the
planner moves on to ``c_{k+1}`` and computes its ``V``; on a blockage it raises the
blocked edges' costs and recomputes: "easily updated", since one Dijkstra over the
~10^3-10^4 nodes of a course takes milliseconds.

The planning graph
------------------
:func:`build_planning_graph` copies the road graph of :mod:`boss_tutorial.world.rndf`
and adds the two manoeuvres an RNDF does not list. Edge costs are **travel times**
in integer units of ``1 / COST_SCALE`` seconds (``search.costs.edge_cost`` of the time in
seconds, rounded up), so they trade distance against manoeuvres [edu, design choices §8.1 table]:

=============  ===================================================  ==============
kind           from -> to                                            time (s)
=============  ===================================================  ==============
``lane``       ``s.l.w -> s.l.w+1``                                  length / v_lim
``exit``       exit waypoint -> entry                                length / v_turn
                                                                     + t_intersection
                                                                     (+ t_stop at a stop)
``lane_change`` ``s.l.w`` -> the nearest waypoint at least d_lc       t_lc + length / v_lim
               ahead in an adjacent same-direction lane
``uturn``      ``s.l.w`` -> the nearest waypoint of the adjacent     t_uturn
               opposite-direction lane
``zone``,      through a zone, straight line                         length / v_zone * f_zone
``spot``
=============  ===================================================  ==============

``v_lim`` is the segment's maximum speed from the MDF (``v_default`` when it gives none).

**Adjacency rule.** Two lanes of a segment are *adjacent* when their numbers are
consecutive (``N.L`` and ``N.L+1``: DARPA numbers the lanes of a segment across the road)
and their centre-lines are at most ``max_adjacent_gap_m`` apart (the median distance from
one lane's waypoints to the other lane's polyline). Adjacent lanes whose directions agree
(positive dot product of their start-to-end vectors) get lane-change edges both ways;
adjacent lanes in opposite directions get U-turn edges both ways.

Blockages and their memory [edu, design choices §8.3]
------------------------------------------
A blockage reported on edge ``e`` at time ``t_block`` adds a penalty to its cost::

    c_e(t) = c_e0 + P_block * beta(t - t_block)
    beta(dt) = 1                                 for dt < T_hold
             = exp(-(dt - T_hold) / tau)         afterwards

so the blockage is believed for ``T_hold`` seconds and then forgotten gradually, letting
the car try the road again (DARPA could clear an obstacle). When the penalty falls below
``forget_below_s`` seconds the blockage is dropped and the edge gets its base cost back.
With ``remove=True`` the edge is removed (infinite cost) during ``T_hold`` and then decays
the same way. A new report of the same edge restarts its memory. Whether Boss decayed
blockages or marked them permanently is not known from the sources at hand.

Interface for the behavioral executive
--------------------------------------
``planner = MissionPlanner(network, mission)`` and then, every cycle or on events:

``planner.route(from_node, time)``
    a :class:`Route` (a :class:`~boss_tutorial.search.result.PlanResult` with ``unit ==
    "s"``): the node path from ``from_node`` through every remaining checkpoint in order,
    its cost (``Route.cost_s`` seconds = ``cost / COST_SCALE``), or status
    ``"no_path"`` with a reason naming the checkpoint that cannot be reached;
``planner.route_between(a, b, time)``
    the best route between any two nodes, ignoring the mission (the value function of
    ``b`` is cached, so one planner answers many queries);
``planner.next_action(from_node, time)``
    ``(next node, edge kind)`` of the best route, e.g. ``("3.2.7", "uturn")``;
``planner.report_blockage(u, v, time)``
    the executive saw edge ``(u, v)`` blocked at ``time`` (seconds);
``planner.arrive(node)``
    the car reached ``node``; when it is the next checkpoint the mission advances.

Example
-------
>>> from boss_tutorial.world.mdf import load_mission
>>> from boss_tutorial.world.rndf import load_course
>>> net = load_course("sample")
>>> planner = MissionPlanner(net, load_mission("sample", net))
>>> r = planner.route("1.1.1", time=0.0)
>>> r.status, r.path[0], r.path[-1] == net.checkpoints[planner.checkpoints[-1]]
('solved', '1.1.1', True)
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field

import networkx as nx
import numpy as np

from ..search.costs import COST_SCALE, INF, edge_cost
from ..search.queue import PriorityQueue
from ..search.result import NO_PATH, SOLVED, Iteration, PlanResult
from ..world.mdf import Mission
from ..world.rndf import RoadNetwork, natural_key


@dataclass(frozen=True)
class MissionParams:
    """Parameters of the planning graph and the blockage memory [edu, design choices §8 defaults].

    Times in seconds, speeds in m/s, distances in metres.
    """

    v_default: float = 10.0
    v_turn: float = 4.5
    t_intersection: float = 3.0
    t_stop: float = 5.0
    t_lane_change: float = 5.0
    d_lane_change: float = 20.0
    t_uturn: float = 45.0
    v_zone: float = 2.5
    f_zone: float = 1.5
    max_adjacent_gap_m: float = 25.0
    lane_changes: bool = True
    uturns: bool = True
    P_block: float = 3600.0
    T_hold: float = 300.0
    tau: float = 600.0
    forget_below_s: float = 1.0

    def __post_init__(self):
        for name in ("v_default", "v_turn", "v_zone", "f_zone", "tau"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"MissionParams.{name} must be a positive number, got {value!r}")
        for name in ("t_intersection", "t_stop", "t_lane_change", "d_lane_change", "t_uturn",
                     "max_adjacent_gap_m", "P_block", "T_hold", "forget_below_s"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"MissionParams.{name} must be a finite number >= 0, "
                                 f"got {value!r}")


def check_time(time, name: str = "time") -> float:
    """A time in seconds as a float, or a clear error: every time entering the planner
    passes here, because a NaN compares false with everything (``blockage_penalty(nan)``
    was 0, so a route "at NaN" drove through a removed edge).

    Raises
    ------
    TypeError
        If ``time`` is not a real number (``"10"``, ``None``, ``True``).
    ValueError
        If it is NaN or infinite.

    Examples
    --------
    >>> check_time(3)
    3.0
    >>> check_time(float("nan"))
    Traceback (most recent call last):
    ...
    ValueError: time must be a finite number of seconds, got nan
    """
    if isinstance(time, bool) or not isinstance(time, numbers.Real):
        raise TypeError(f"{name} must be a number of seconds, got {time!r} "
                        f"({type(time).__name__})")
    if not math.isfinite(time):
        raise ValueError(f"{name} must be a finite number of seconds, got {time!r}")
    return float(time)


@dataclass(repr=False)  # keep PlanResult's short repr, which prints the cost in ``unit``
class Route(PlanResult):
    """A mission route: a :class:`~boss_tutorial.search.result.PlanResult` whose cost is a
    travel time. ``unit`` is ``"s"`` and :attr:`cost_s` reads it in seconds (the inherited
    ``cost_m`` gives the same number: "cost in ``unit``")."""

    unit: str = "s"

    @property
    def cost_s(self) -> float:
        """The route's travel time in seconds (``cost / COST_SCALE``)."""
        return self.cost / self.scale


class UnreachableCheckpointError(ValueError):
    """A checkpoint of the mission cannot be reached; names it and where it was asked for."""

    def __init__(self, message, checkpoint_id=None, node=None, from_node=None):
        super().__init__(message)
        self.checkpoint_id, self.node, self.from_node = checkpoint_id, node, from_node


# --------------------------------------------------------------------------- value function
def value_function(graph: nx.DiGraph, goal, weight: str = "cost", trace=None) -> dict:
    """Cost to go from every node to ``goal``: Dijkstra backwards from the goal.

    The search starts at ``goal`` with ``V(goal) = 0`` and relaxes the edges *entering*
    each expanded node, so ``V(m) = min over edges (m, n) of c(m, n) + V(n)``. Edges
    whose cost is ``INF`` (removed by a blockage) are skipped.

    Parameters
    ----------
    graph : networkx.DiGraph
        Edges carry an integer cost in ``weight``.
    goal : node
        The checkpoint node.
    weight : str
        The edge attribute to use (``"cost"`` for current costs, ``"base_cost"``).
    trace : search.trace.Trace, optional
        Records ``open_insert`` and ``expand`` events (with ``g`` = V).

    Returns
    -------
    dict
        ``node -> V(node)`` for every node that can reach ``goal`` (integers). A node
        missing from the dict cannot reach the goal: its value is ``INF``.

    Raises
    ------
    ValueError
        If ``goal`` is not a node of the graph.

    Examples
    --------
    >>> g = nx.DiGraph()
    >>> g.add_weighted_edges_from([("a", "b", 2), ("b", "c", 3), ("a", "c", 7)], weight="cost")
    >>> value_function(g, "c")
    {'c': 0, 'b': 3, 'a': 5}
    """
    if goal not in graph:
        raise ValueError(f"goal {goal!r} is not a node of the road graph")
    V = {goal: 0}
    OPEN = PriorityQueue()
    OPEN.push(goal, 0)
    CLOSED = set()
    if trace is not None:
        trace.record("open_insert", goal, key=0)
    while OPEN:
        n, v_n = OPEN.pop()
        CLOSED.add(n)
        if trace is not None:
            trace.record("expand", n, g=v_n, key=v_n)
        for m in graph.predecessors(n):  # edge m -> n, read backwards
            if m in CLOSED:
                continue
            c = graph.edges[m, n][weight]
            if c == INF:
                continue
            if v_n + c < V.get(m, INF):
                V[m] = v_n + c
                OPEN.push(m, V[m])
                if trace is not None:
                    trace.record("open_insert", m, key=V[m])
    return V


def descend(graph: nx.DiGraph, V: dict, start, goal, weight: str = "cost") -> list:
    """Follow the gradient of ``V`` from ``start`` to ``goal``.

    From ``n`` take the successor ``m`` with the smallest ``c(n, m) + V(m)`` (ties: the
    smaller ``V(m)``, then the smaller id). On an exact value function this is a shortest
    path.

    Returns
    -------
    list
        The nodes from ``start`` to ``goal``; empty when ``start`` cannot reach ``goal``.

    Examples
    --------
    >>> g = nx.DiGraph()
    >>> g.add_weighted_edges_from([("a", "b", 2), ("b", "c", 3), ("a", "c", 7)], weight="cost")
    >>> descend(g, value_function(g, "c"), "a", "c")
    ['a', 'b', 'c']
    """
    if start not in V:
        return []
    path, seen = [start], {start}
    while path[-1] != goal:
        n = path[-1]
        best = None
        for m in graph.successors(n):
            c = graph.edges[n, m][weight]
            if c == INF or m not in V:
                continue
            key = (c + V[m], V[m], _sort_key(m))
            if best is None or key < best[0]:
                best = (key, m)
        if best is None or best[1] in seen:  # only with a value function of another graph
            raise ValueError(f"V is not the value function of this graph: the descent from "
                             f"{start!r} is stuck at {n!r}")
        path.append(best[1])
        seen.add(best[1])
    return path


def _sort_key(node):
    try:
        return (0, natural_key(node))
    except (AttributeError, ValueError):
        return (1, str(node))


# --------------------------------------------------------------------------- planning graph
def _lane_direction(points: np.ndarray, i: int) -> np.ndarray:
    """Unit direction of travel at waypoint ``i`` of a lane polyline."""
    j0, j1 = (i, i + 1) if i + 1 < len(points) else (i - 1, i)
    if j0 < 0:
        return np.zeros(2)
    d = points[j1] - points[j0]
    norm = np.linalg.norm(d)
    return d / norm if norm > 0 else np.zeros(2)


def _distance_to_polyline(p: np.ndarray, poly: np.ndarray) -> float:
    if len(poly) == 1:
        return float(np.linalg.norm(p - poly[0]))
    a, b = poly[:-1], poly[1:]
    d = b - a
    t = np.clip(np.einsum("ij,ij->i", p - a, d) / np.maximum(np.einsum("ij,ij->i", d, d),
                                                             1e-12), 0.0, 1.0)
    return float(np.min(np.linalg.norm(p - (a + t[:, None] * d), axis=1)))


def adjacent_lanes(network: RoadNetwork, max_gap_m: float = 25.0) -> list:
    """Pairs of adjacent lanes: ``(lane_a, lane_b, "same" | "opposite", gap_m)``.

    Adjacent = consecutive lane numbers in one segment and centre-lines at most
    ``max_gap_m`` apart (median distance of ``a``'s waypoints to ``b``'s polyline).

    Examples
    --------
    >>> from boss_tutorial.world.rndf import load_course
    >>> [(a, b, d) for a, b, d, _ in adjacent_lanes(load_course("sample"))][:3]
    [('1.1', '1.2', 'same'), ('3.1', '3.2', 'opposite'), ('4.1', '4.2', 'opposite')]
    """
    pairs = []
    for seg in network.segments.values():
        for a, b in zip(seg.lanes, seg.lanes[1:]):
            pa = np.array([w.xy for w in a.waypoints])
            pb = np.array([w.xy for w in b.waypoints])
            gap = float(np.median([_distance_to_polyline(p, pb) for p in pa]))
            if gap > max_gap_m:
                continue
            da, db = pa[-1] - pa[0], pb[-1] - pb[0]
            pairs.append((a.id, b.id, "same" if float(np.dot(da, db)) > 0 else "opposite", gap))
    return pairs


def _speed_of(owner_id: int, limits: dict, default: float) -> float:
    limit = limits.get(owner_id)  # a SpeedLimit's max_mps is > 0 (the MDF reader checks)
    return limit.max_mps if limit is not None else default


def build_planning_graph(network: RoadNetwork, speed_limits: dict | None = None,
                         params: MissionParams = MissionParams()) -> nx.DiGraph:
    """The road graph with travel-time costs, lane-change and U-turn edges.

    Parameters
    ----------
    network : RoadNetwork
        From :func:`boss_tutorial.world.rndf.read_rndf`.
    speed_limits : dict, optional
        ``segment or zone id -> SpeedLimit`` (from the MDF).
    params : MissionParams

    Returns
    -------
    networkx.DiGraph
        Node attributes as in the road graph; edge attributes ``kind``, ``length`` (m),
        ``base_cost`` (integer time, ``COST_SCALE`` per second), ``cost`` (the current
        cost, ``base_cost`` until a blockage) and ``blocked_since`` (None).

    Examples
    --------
    >>> from boss_tutorial.world.rndf import load_course
    >>> G = build_planning_graph(load_course("sample"))
    >>> e = G.edges["1.1.1", "1.1.2"]
    >>> e["base_cost"] == edge_cost(e["length"] / 10.0)     # 10 m/s without an MDF
    True
    >>> sorted({k for *_, k in G.edges(data="kind")})
    ['exit', 'lane', 'lane_change', 'spot', 'uturn', 'zone']
    """
    limits = speed_limits or {}
    road = network.graph
    G = nx.DiGraph(name=road.graph.get("name"))
    G.add_nodes_from(road.nodes(data=True))

    def add(u, v, kind, length, seconds):
        c = edge_cost(seconds)
        G.add_edge(u, v, kind=kind, length=length, base_cost=c, cost=c, blocked_since=None)

    for u, v, d in road.edges(data=True):
        kind, length = d["kind"], d["length"]
        if kind == "lane":
            seconds = length / _speed_of(network.lanes[road.nodes[u]["lane"]].segment, limits,
                                         params.v_default)
        elif kind == "exit":
            seconds = length / params.v_turn + params.t_intersection
            if road.nodes[u]["is_stop"]:
                seconds += params.t_stop
        else:  # zone, spot
            zone_id = int(road.nodes[u]["lane"].split(".")[0])
            v_zone = min(params.v_zone, _speed_of(zone_id, limits, params.v_zone))
            seconds = length / v_zone * params.f_zone
        add(u, v, kind, length, seconds)

    for a, b, direction, _ in adjacent_lanes(network, params.max_adjacent_gap_m):
        if direction == "same" and not params.lane_changes:
            continue
        if direction == "opposite" and not params.uturns:
            continue
        for src, dst in ((a, b), (b, a)):
            lane_src, lane_dst = network.lanes[src], network.lanes[dst]
            P = np.array([w.xy for w in lane_src.waypoints])
            Q = np.array([w.xy for w in lane_dst.waypoints])
            v_lim = _speed_of(lane_src.segment, limits, params.v_default)
            for i, w in enumerate(lane_src.waypoints):
                if direction == "opposite":
                    j = int(np.argmin(np.linalg.norm(Q - P[i], axis=1)))
                    length = float(np.linalg.norm(Q[j] - P[i]))
                    add(w.id, lane_dst.waypoints[j].id, "uturn", length, params.t_uturn)
                    continue
                ahead = (Q - P[i]) @ _lane_direction(P, i)
                candidates = np.flatnonzero(ahead >= params.d_lane_change)
                if len(candidates) == 0:
                    continue
                j = int(candidates[np.argmin(ahead[candidates])])
                length = float(np.linalg.norm(Q[j] - P[i]))
                dst_id = lane_dst.waypoints[j].id
                if G.has_edge(w.id, dst_id):
                    continue
                add(w.id, dst_id, "lane_change", length, params.t_lane_change + length / v_lim)
    return G


# --------------------------------------------------------------------------- blockages
def blockage_penalty(dt: float, params: MissionParams = MissionParams(),
                     remove: bool = False) -> float:
    """Penalty (seconds) of a blockage reported ``dt`` seconds ago [edu, design choices §8.3].

    ``P_block`` (``inf`` when ``remove``) while ``dt < T_hold``, then
    ``P_block * exp(-(dt - T_hold) / tau)``; 0 once that falls below ``forget_below_s``
    and for ``dt < 0`` (a report from the future has not happened yet).

    Examples
    --------
    >>> p = MissionParams()
    >>> blockage_penalty(0.0, p), blockage_penalty(300.0 + 600.0, p) == 3600 * math.exp(-1)
    (3600.0, True)
    >>> blockage_penalty(10.0, p, remove=True), blockage_penalty(1e6, p)
    (inf, 0.0)
    """
    dt = check_time(dt, "dt")
    if dt < 0:
        return 0.0
    if dt < params.T_hold:
        return INF if remove else float(params.P_block)
    penalty = params.P_block * math.exp(-(dt - params.T_hold) / params.tau)
    return penalty if penalty >= params.forget_below_s else 0.0


def forget_time(params: MissionParams = MissionParams()) -> float:
    """Seconds after the report when a blockage is forgotten entirely.

    Examples
    --------
    >>> round(forget_time(), 1)          # 300 + 600 ln(3600 / 1)
    5213.2
    """
    if params.P_block < params.forget_below_s:  # gone as soon as the hold ends
        return params.T_hold
    if params.forget_below_s == 0:  # exp never reaches 0
        return INF
    return params.T_hold + params.tau * math.log(params.P_block / params.forget_below_s)


@dataclass
class Blockage:
    """A remembered blockage of edge ``(u, v)``, reported at ``time``."""

    u: object
    v: object
    time: float
    remove: bool = False


# --------------------------------------------------------------------------- planner
@dataclass
class MissionPlanner:
    """Routes a mission's checkpoints over a road network, with blockage memory.

    Parameters
    ----------
    network : RoadNetwork
    mission : Mission or list of int
        The MDF, or checkpoint ids in order (then no speed limits).
    params : MissionParams, optional

    Raises
    ------
    ValueError
        If a checkpoint id is not in the network (naming it and its MDF line).

    Attributes
    ----------
    graph : networkx.DiGraph
        The planning graph (:func:`build_planning_graph`); its ``cost`` attribute is the
        cost at the time of the last call.
    checkpoints : list of int
        Checkpoint ids in order; ``checkpoints[k]`` is next.
    k : int
        Index of the next checkpoint.
    blockages : dict
        ``(u, v) -> Blockage``, the blockage memory.
    """

    network: RoadNetwork
    mission: object
    params: MissionParams = field(default_factory=MissionParams)

    def __post_init__(self):
        if isinstance(self.mission, Mission):
            ids, lines = list(self.mission.checkpoints), list(self.mission.checkpoint_lines)
            limits, where = self.mission.speed_limits, self.mission.path
        else:
            ids, lines, limits, where = list(self.mission), [], {}, None
        for i, cid in enumerate(ids):
            if cid not in self.network.checkpoints:
                at = f" ({where}:{lines[i]})" if where and i < len(lines) else ""
                raise ValueError(f"checkpoint {cid!r}{at} is not a checkpoint of RNDF "
                                 f"{self.network.name!r}")
        if not ids:
            raise ValueError("a mission needs at least one checkpoint")
        self.checkpoints, self._lines, self._where = ids, lines, where
        self.graph = build_planning_graph(self.network, limits, self.params)
        self.k = 0
        self.blockages: dict = {}
        self.version = 0  # bumped whenever an edge cost changes
        self._V_cache: dict = {}
        self._time = None
        self.last_expansions = 0

    # -- checkpoints
    def checkpoint_node(self, index: int) -> str:
        """The waypoint of the ``index``-th checkpoint of the mission."""
        return self.network.checkpoints[self.checkpoints[index]]

    @property
    def done(self) -> bool:
        """True when every checkpoint has been reached."""
        return self.k >= len(self.checkpoints)

    def arrive(self, node) -> bool:
        """Tell the planner the car is at ``node``; advance the mission at its checkpoint."""
        if not self.done and node == self.checkpoint_node(self.k):
            self.k += 1
            return True
        return False

    # -- costs and blockages
    def report_blockage(self, u, v, time: float, remove: bool = False) -> None:
        """Remember that edge ``(u, v)`` was seen blocked at ``time`` (seconds).

        Raises
        ------
        ValueError
            If ``(u, v)`` is not an edge of the planning graph or ``time`` is not finite.
        TypeError
            If ``time`` is not a number.
        """
        if not self.graph.has_edge(u, v):
            raise ValueError(f"blockage on ({u!r}, {v!r}): no such edge in the road graph")
        time = check_time(time, "blockage time")
        self.blockages[(u, v)] = Blockage(u, v, time, bool(remove))
        self._time = None  # force the costs to be refreshed

    def clear_blockage(self, u, v) -> None:
        """Forget the blockage of ``(u, v)`` now (the road was seen clear)."""
        self.blockages.pop((u, v), None)
        self._time = None

    def update_costs(self, time: float) -> int:
        """Set every edge's ``cost`` for ``time``; return how many edges changed.

        Raises ``TypeError`` / ``ValueError`` (see :func:`check_time`) for a time that is
        not a finite number, before anything is changed."""
        time = check_time(time)
        if self._time == time:
            return 0
        self._time = time
        changed = 0
        for (u, v), b in list(self.blockages.items()):
            d = self.graph.edges[u, v]
            penalty = blockage_penalty(time - b.time, self.params, b.remove)
            if penalty == 0.0 and time >= b.time:
                del self.blockages[(u, v)]  # forgotten
            new = INF if penalty == INF else d["base_cost"] + (edge_cost(penalty) if penalty
                                                                else 0)
            since = b.time if penalty else None
            if new != d["cost"]:
                d["cost"], changed = new, changed + 1
            d["blocked_since"] = since
        # edges whose blockage was forgotten or cleared since the last call
        for u, v, d in self.graph.edges(data=True):
            if d["cost"] != d["base_cost"] and (u, v) not in self.blockages:
                d["cost"], d["blocked_since"], changed = d["base_cost"], None, changed + 1
        if changed:
            self.version += 1
        return changed

    def edge_cost(self, u, v, time: float):
        """The cost of edge ``(u, v)`` at ``time`` (integer, or ``INF`` when removed)."""
        if not self.graph.has_edge(u, v):
            raise ValueError(f"({u!r}, {v!r}) is not an edge of the road graph")
        self.update_costs(time)
        return self.graph.edges[u, v]["cost"]

    # -- value function and routes
    def value_function(self, time: float = 0.0, index: int | None = None,
                       trace=None) -> dict:
        """``V`` towards checkpoint ``index`` (default: the next one) at ``time``."""
        index = self.k if index is None else index
        if not 0 <= index < len(self.checkpoints):
            raise ValueError(f"checkpoint index {index} is outside the mission "
                             f"(0..{len(self.checkpoints) - 1})")
        return self.value_function_to(self.checkpoint_node(index), time, trace)

    def value_function_to(self, goal, time: float = 0.0, trace=None) -> dict:
        """``V`` towards any node ``goal`` of the road graph at ``time``.

        One Dijkstra per goal, cached until an edge cost changes (a blockage reported,
        decayed or cleared), so routing many times to the same node costs one search.
        """
        time = check_time(time)
        if goal not in self.graph:
            raise ValueError(f"goal {goal!r} is not a node of the road graph")
        self.update_costs(time)
        cached = self._V_cache.get(goal)
        if cached is not None and cached[0] == self.version and trace is None:
            self.last_expansions = 0
            return cached[1]
        V = value_function(self.graph, goal, "cost", trace)
        self._V_cache[goal] = (self.version, V)
        self.last_expansions = len(V)  # Dijkstra expands every node that reaches the goal
        return V

    def route_between(self, from_node, to_node, time: float = 0.0) -> Route:
        """The best route from ``from_node`` to ``to_node`` at ``time``, ignoring the mission.

        Any two nodes of the road graph; the value function of ``to_node`` is cached (see
        :meth:`value_function_to`), so one planner answers many queries: building a
        ``MissionPlanner`` per target re-builds the planning graph each time.

        Returns
        -------
        Route
            ``path``, ``cost`` (integer time, ``COST_SCALE`` per second; ``cost_s`` in
            seconds), status ``"no_path"`` when ``to_node`` cannot be reached.

        Raises
        ------
        ValueError
            If either node is not in the road graph or ``time`` is not finite.

        Examples
        --------
        >>> from boss_tutorial.world.rndf import load_course
        >>> p = MissionPlanner(load_course("sample"), [1])
        >>> r = p.route_between("1.1.1", "2.1.5")
        >>> r.status, r.path[0], r.path[-1], r.unit, r.cost_s == r.cost / COST_SCALE
        ('solved', '1.1.1', '2.1.5', 's', True)
        """
        time = check_time(time)
        for name, node in (("from_node", from_node), ("to_node", to_node)):
            if node not in self.graph:
                raise ValueError(f"{name} {node!r} is not a node of the road graph")
        V = self.value_function_to(to_node, time)
        if from_node not in V:
            return Route(status=NO_PATH, expansions=self.last_expansions, epsilon=1.0,
                         reason=f"{to_node} cannot be reached from {from_node}")
        path = descend(self.graph, V, from_node, to_node, "cost")
        cost = V[from_node]
        return Route(status=SOLVED, path=path, cost=cost, epsilon=1.0,
                     expansions=self.last_expansions,
                     iterations=[Iteration(1.0, 1.0, cost, self.last_expansions, path)],
                     reason=f"{from_node} -> {to_node}, {cost / COST_SCALE:.1f} s")

    def route(self, from_node, time: float = 0.0, strict: bool = False) -> Route:
        """The best route from ``from_node`` through the remaining checkpoints in order.

        Returns
        -------
        Route
            ``path`` (nodes, the checkpoints included), ``cost`` (integer time,
            ``COST_SCALE`` per second; ``cost_s`` in seconds, ``unit == "s"``), one
            ``Iteration`` per checkpoint leg. Status ``"no_path"`` when a checkpoint
            cannot be reached; ``reason`` names it.

        Raises
        ------
        ValueError
            If ``from_node`` is not a node of the road graph, or ``time`` is NaN or
            infinite.
        TypeError
            If ``time`` is not a number.
        UnreachableCheckpointError
            With ``strict=True``, instead of returning ``"no_path"``.
        """
        time = check_time(time)
        if from_node not in self.graph:
            raise ValueError(f"from_node {from_node!r} is not a node of the road graph")
        path, cost, iterations = [from_node], 0, []
        for index in range(self.k, len(self.checkpoints)):
            self.last_expansions = 0
            V = self.value_function(time, index)
            goal = self.checkpoint_node(index)
            if path[-1] not in V:
                cid = self.checkpoints[index]
                at = (f", asked for at {self._where}:{self._lines[index]}"
                      if self._where and index < len(self._lines) else "")
                reason = (f"checkpoint {cid} (waypoint {goal}, mission entry {index + 1}"
                          f"{at}) cannot be reached from {path[-1]}")
                if strict:
                    raise UnreachableCheckpointError(reason, cid, goal, path[-1])
                return Route(status=NO_PATH, expansions=0, iterations=iterations,
                             reason=reason, epsilon=1.0)
            leg = descend(self.graph, V, path[-1], goal, "cost")
            iterations.append(Iteration(1.0, 1.0, V[path[-1]], self.last_expansions, leg))
            cost += V[path[-1]]
            path += leg[1:]
        return Route(status=SOLVED, path=path, cost=cost, epsilon=1.0,
                     expansions=sum(it.expansions for it in iterations),
                     iterations=iterations,
                     reason=f"route through {len(self.checkpoints) - self.k} "
                            f"checkpoint(s), {cost / COST_SCALE:.1f} s")

    def next_action(self, from_node, time: float = 0.0):
        """``(next node, edge kind)`` of the best route, or ``None`` at the last checkpoint."""
        r = self.route(from_node, time)
        if not r.success:
            return None
        for a, b in zip(r.path, r.path[1:]):
            if a != b:
                return b, self.graph.edges[a, b]["kind"]
        return None
