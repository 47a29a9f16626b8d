"""A committed lattice plan, checked every cycle and repaired with Anytime D* [edu].

Boss planned its zone and error-recovery manoeuvres on the (x, y, theta, v) lattice with
Anytime D* and kept that search as its world model changed (Urmson et al. 2008;
Likhachev & Ferguson 2009): when an obstacle appears on the path ahead, AD* repairs the
search it has instead of starting again (Likhachev, Ferguson, Gordon, Stentz & Thrun
2005). :class:`KeptPlan` is what the stack keeps of a
:func:`~boss_tutorial.motion.lattice.plan_parking` result while Boss drives it: the
lattice graph, its AD* search, the state path and where each edge of that path ends
among the dense poses Boss follows. Each cycle, :meth:`KeptPlan.follow`

1. gives the graph the world model's map of its own extent
   (:meth:`~boss_tutorial.motion.lattice.LatticeGraph.update_map`: same cells, same
   frame) and keeps the edges that changed for AD*; a map that did not change costs one
   array comparison and nothing else;
2. reads the cost of every edge of the path still ahead from the graph: infinite where
   the primitive's swept footprint meets an obstacle cell (the graph's own collision
   check; nothing else is checked here);
3. if one is infinite: moves AD*'s start to Boss's pose snapped to the lattice
   (``move_start``), gives AD* the changed edges (``update_edges``) and lets it repair
   (``plan``) within the expansion budget, at the epsilon it had reached.

Examples
--------
A car-like lattice on an empty 14 x 24 m map; the plan drives straight along y = 6.5 m:

>>> import numpy as np
>>> from boss_tutorial.motion.lattice import car_lattice, plan_parking
>>> from boss_tutorial.world.costmap import CostMap
>>> from boss_tutorial.world.inflation import Footprint
>>> lat = car_lattice(1.0, footprint=Footprint(2.0, 1.0, 0.5, "rear_axle"),
...                   hfs_cap_s=8.0)
>>> free = CostMap(np.ones((14, 24)))
>>> kept = KeptPlan(plan_parking(free, (2.5, 6.5, 0.0), (20.5, 6.5, 0.0), lattice=lat))
>>> kept.follow(free, 0, (2.5, 6.5, 0.0), max_expansions=5000).status   # nothing new
'free'

A block appears across the path, 10 m ahead: AD* repairs the path around it.

>>> cost = free.cost.copy(); cost[5:8, 12] = np.inf
>>> check = kept.follow(CostMap(cost), 0, (2.5, 6.5, 0.0), max_expansions=5000)
>>> check.status, check.blocked_at, check.ahead_m, check.result.status
('repaired', (10.5, 6.5), 8.0, 'solved')
>>> at_block = np.abs(kept.poses[:, 0] - 12.5) < 0.6        # the new path beside it
>>> float(np.abs(kept.poses[at_block, 1] - 6.5).min())
2.0
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..motion.lattice.primitives import FORWARD, REVERSE
from ..world.costmap import CostMap

INF = math.inf


@dataclass
class Check:
    """What one cycle's :meth:`KeptPlan.follow` found and did.

    Attributes
    ----------
    status : {"free", "repaired", "failed"}
        The rest of the path is free (nothing done beyond the map update); it was blocked
        and AD* repaired it (:attr:`KeptPlan.poses` is the new path); it was blocked and
        AD* found no path within the budget (the caller plans afresh or stops).
    changes : int
        Edge changes this cycle's map update found (a free path) or that AD* was given
        for the repair (every change since the last one).
    blocked_at : (float, float) or None
        Where the first blocked edge of the path starts (world metres).
    ahead_m : float or None
        How far along the path from Boss that is.
    result : PlanResult or None
        AD*'s repair (None unless blocked).
    wall_s : float
        Wall-clock seconds of the cycle's :meth:`KeptPlan.follow` (the map update, AD*'s
        edge updates, the check and the repair).
    """

    status: str
    changes: int = 0
    blocked_at: tuple | None = None
    ahead_m: float | None = None
    result: object = None
    wall_s: float = 0.0

    def event(self) -> str:
        """The line the stack logs for a blocked path (short; no wall time, so that runs
        log the same text)."""
        x, y = self.blocked_at
        head = f"lattice path blocked at ({x:.1f}, {y:.1f}), {self.ahead_m:.1f} m ahead: "
        if self.status == "repaired":
            return (head + f"AD* repaired it in {self.result.expansions} expansions "
                           f"({self.changes} edge changes)")
        why = "start off the map or in collision" if self.result is None else self.result.status
        return head + f"no AD* repair ({why}): a fresh plan"


class KeptPlan:
    """A lattice plan being driven, with the AD* search that made it (see the module).

    Parameters
    ----------
    plan : ParkingPlan
        A solved :func:`~boss_tutorial.motion.lattice.plan_parking` result (its graph
        and planner are kept and changed by :meth:`follow`).

    Attributes
    ----------
    graph, planner
        The plan's LatticeGraph and AnytimeDStar.
    path : list of int
        The state path being followed.
    poses : ndarray (n, 4)
        Its dense poses (x, y, theta, direction), what Boss drives along.
    ends : ndarray of int
        ``ends[k]``: the row of :attr:`poses` where edge ``k`` of the path ends.
    repairs : list of Check
        Every cycle that found the path blocked, in order (for replays and tests).
    pending : list of EdgeChange
        Changes of the graph AD* has not been told of yet: while the path is free the
        graph follows the map each cycle but AD* is left alone (it reads the graph only
        when it plans); a repair gives it all of them at once.

    Raises
    ------
    ValueError
        For a plan without a path.
    """

    def __init__(self, plan):
        if not plan.result.path or len(plan.result.path) < 2:
            raise ValueError(f"plan must have a path of two states or more, got status "
                             f"{plan.result.status!r}")
        self.graph, self.planner = plan.graph, plan.planner
        # Repair at the epsilon the search has reached (1, within the stack's budget):
        # AD*'s default rule calls a batch of more than 40 changed edges significant and
        # raises epsilon back to its initial value, and one car's cells change thousands,
        # so every repair would re-run the whole epsilon schedule and cost more than a
        # fresh plan. A repair that runs out of budget is followed by a fresh plan,
        # which starts at the initial epsilon.
        self.planner.significant_change = None
        self.repairs: list = []
        self.pending: list = []       # edge changes AD* has not been given yet
        self._adopt(list(plan.result.path), plan.poses)

    def _adopt(self, path, poses=None) -> None:
        self.path = path
        self.poses = self.graph.path_poses(path) if poses is None else poses
        prims = self.graph.path_primitives(path)
        self.ends = np.cumsum([len(p.poses) - 1 for p in prims])

    def first_blocked(self, row: int):
        """The index of the first edge of the path still ahead of pose row ``row``
        whose cost in the graph is infinite, or None."""
        k0 = int(np.searchsorted(self.ends, row, side="right"))
        cost = self.graph.cost
        for k in range(k0, len(self.path) - 1):
            if cost(self.path[k], self.path[k + 1]) == INF:
                return k
        return None

    def follow(self, costmap: CostMap, row: int, pose, *,
               max_expansions: int | None) -> Check:
        """One cycle: the new map into the graph and AD*, the rest of the path checked,
        and repaired if it is blocked (see the module).

        Parameters
        ----------
        costmap : CostMap
            The world model's map over the graph's extent (shape, origin and resolution
            of ``graph.costmap``); it is both the cost and the obstacle map, as in the
            stack's :func:`plan_parking` call.
        row : int
            The row of :attr:`poses` Boss stands at.
        pose : (x, y, theta)
            Boss's rear-axle pose (the repair's start, snapped to the lattice).
        max_expansions : int or None
            AD*'s budget for the repair (None: no limit).

        Returns
        -------
        Check

        Raises
        ------
        TypeError, ValueError
            For a map that does not match the graph's (nothing changes then).
        """
        t0 = time.perf_counter()
        graph = self.graph
        changes = []
        if not np.array_equal(costmap.cost, graph.costmap.cost):
            changes = graph.update_map(costmap, obstacles=costmap)
            self.pending += changes
        k = self.first_blocked(row) if changes else None
        if k is None:
            return Check("free", len(changes), wall_s=time.perf_counter() - t0)
        x, y, _ = graph.pose(self.path[k])
        start_row = self.ends[k - 1] if k > 0 else 0
        seg = np.hypot(*np.diff(self.poses[:, :2], axis=0).T)
        ahead = float(seg[row:start_row].sum()) if start_row > row else 0.0
        check = Check("failed", len(self.pending), (round(x, 2), round(y, 2)), ahead)
        self.repairs.append(check)
        direction = FORWARD if self.poses[row, 3] > 0 else REVERSE
        try:
            # the start first: AD*'s edge updates key the states with h from the start
            self.planner.move_start(graph.snap(*pose, direction))
        except ValueError:         # Boss's snapped pose is off the map or in collision
            check.wall_s = time.perf_counter() - t0
            return check
        self.planner.update_edges(self.pending)
        self.pending = []
        check.result = self.planner.plan(max_expansions=max_expansions)
        check.wall_s = time.perf_counter() - t0
        path = check.result.path
        if check.result.success and path and len(path) > 1:
            self._adopt(list(path))
            check.status = "repaired"
        return check
