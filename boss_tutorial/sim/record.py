"""The log of a whole-stack run: one record per cycle, and the finished run [edu].

Every layer's input, output and verdict of a cycle is kept, so that notebooks, tests and
animations read what happened instead of re-running anything.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..behavior.executive import Action, BehavioralExecutive, Observation
from ..mission.planner import MissionPlanner
from .scenario import Scenario

@dataclass
class CycleRecord:
    """What happened in one cycle (inputs, outputs and verdict of every layer).

    Attributes
    ----------
    k, time : int, float
    ego : (x, y, theta, kappa, v)
        Rear-axle pose at the start of the cycle (m, rad, 1/m, m/s).
    lane, station : str, float
        RNDF lane Boss is on and its station along it (m).
    route_s : float
        Signed odometer along the route (m): what the executive measures progress with.
    node : str
        The next waypoint (the mission planner routes from it).
    route : list of str
        The mission planner's route (nodes) this cycle.
    observation : Observation
    action : Action
    state : str
        The executive's state after the tick (``State.value``).
    motion : str
        ``"on_road"``, ``"lattice"``, ``"uturn"`` or ``"hold"``.
    status : str
        ``"OK"``, ``"SLOW"``, ``"BLOCKED"`` or ``"HOLD"``.
    motion_reason : str
    trajectory : ndarray (n, 3)
        The path the motion layer chose, rear-axle poses (what the ego follows).
    result : OnRoadResult or None
        The on-road planner's full answer (candidates), when it ran.
    tracks : list of Track
        The world model's moving obstacles (the tracker's confirmed tracks, or the true
        cars with ``perception="perfect"``).
    predictions : list of Prediction
    visible_obstacles : list of int
        Indices of the obstacles in the cost map this cycle.
    events : list of str
    failures : list of (layer, reason)
    true_tracks : list of Track
        The scripted cars' true poses this cycle (for evaluation and the collision check;
        no layer reads them with the tracker).
    costmap_origin, costmap_shape, costmap_resolution : tuple, tuple, float
        The local cost-map window the planners got: the world position of its corner
        (m), its ``(rows, columns)`` and its cell size (m).
    """

    k: int
    time: float
    ego: tuple
    lane: str
    station: float
    route_s: float
    node: str
    route: list
    observation: Observation
    action: Action
    state: str
    motion: str
    status: str
    motion_reason: str
    trajectory: np.ndarray
    result: object
    tracks: list
    predictions: list
    visible_obstacles: list
    events: list = field(default_factory=list)
    failures: list = field(default_factory=list)
    true_tracks: list = field(default_factory=list)
    costmap_origin: tuple | None = None
    costmap_shape: tuple | None = None
    costmap_resolution: float | None = None

    def summary(self) -> tuple:
        """A hashable digest for comparing runs (rounded to micrometres)."""
        return (self.k, round(self.time, 6), tuple(round(float(v), 6) for v in self.ego),
                self.lane, self.node, tuple(self.route), self.state, self.action.goal.kind,
                self.action.goal.lane, round(self.action.speed_cap, 6), self.motion,
                self.status, round(float(np.sum(self.trajectory)), 6),
                tuple(self.events), tuple(self.failures))


@dataclass
class StackRun:
    """A finished run: the scenario, the log and what the layers were left with.

    Attributes
    ----------
    checkpoints_reached : list of (int, str, float)
        ``(checkpoint id, waypoint, time)`` of every checkpoint reached, in order.
    car_clock : dict
        Scripted car id -> the time its script started (its trigger; 0 without one).
    """

    scenario: Scenario
    log: list
    planner: MissionPlanner
    executive: BehavioralExecutive
    finished: bool
    reason: str
    dt: float
    checkpoints_reached: list = field(default_factory=list)
    car_clock: dict = field(default_factory=dict)

    def checkpoint_times(self) -> list:
        """``(checkpoint id, waypoint, time or None)`` for every checkpoint of the mission,
        in mission order (None: not reached)."""
        done = list(self.checkpoints_reached)
        out = []
        for i, cid in enumerate(self.planner.checkpoints):
            if i < len(done):
                out.append(done[i])
            else:
                out.append((cid, self.planner.network.checkpoints[cid], None))
        return out

    def checkpoint_table(self) -> str:
        """The checkpoints and when each was reached, one line each."""
        rows = [f"{'#':>3}  {'checkpoint':>10}  {'waypoint':<10}  {'reached':>9}"]
        for i, (cid, wp, t) in enumerate(self.checkpoint_times(), start=1):
            when = f"{t:7.1f} s" if t is not None else "      -  "
            rows.append(f"{i:>3}  {cid:>10}  {wp:<10}  {when:>9}")
        return "\n".join(rows)

    @property
    def events(self) -> list:
        """``(time, event)`` for every event, in order."""
        return [(r.time, e) for r in self.log for e in r.events]

    def events_table(self) -> str:
        """The events as a fixed-width table (one line each)."""
        return "\n".join(f"{t:6.1f} s  {e}" for t, e in self.events)

    def transitions(self) -> list:
        """The executive's transitions ``(time, from, to, reason)``."""
        return [(t, str(a), str(b), why) for t, a, b, why in self.executive.log]


