"""Error recovery with escalating levels that never gives up (design choices §7.5 and 7.6).

* [brief] Boss's error recovery "has error level" and "never gives up"; it uses the same
  (x, y, theta, v) lattice planner as unstructured driving and is "usable for blockages,
  jammed roads, unpredictable situations".
* [edu] the level tables below, the trigger (planner BLOCKED, or less than 1 m of progress
  along the route in 10 s), the reset (10 m of progress along the route beyond the point
  where Boss got stuck) and the blockage report at the U-turn level. The exact list of
  Boss's levels is [paper, unverified].

"Never gives up" is a modulo counter: after the last level the next failure wraps to
level 1 of the same table (one more *cycle*), so :meth:`ErrorRecovery.failed` always
returns an action to try and there is no "give up" value at all.

Blockages go to the mission planner through a callback ``report_blockage(edge, time)``
(design choices §7.6), so this module does not import the mission planner.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Hashable

from .checks import check_number as _num




@dataclass(frozen=True)
class RecoveryLevel:
    """One rung of the recovery ladder [edu].

    Attributes
    ----------
    level : int
        1, 2, ... within its table.
    name : str
        Short name, for diagrams.
    planner : str
        ``"on_road"`` or ``"lattice"``: which motion planner gets the goal.
    goal : str
        What kind of goal the planner is given.
    offset : float or None
        Goal station relative to where Boss got stuck (m, along the route; negative:
        behind), or None for goals that are not along the lane.
    lane_offset : int
        Lanes to the left (+) or right (-) of the current one, for the goal.
    allow_dangerous : bool
        DANGEROUS cells (curbs, ...) become traversable with a cost.
    report_blockage : bool
        Reaching this level reports a blockage to the mission planner.
    """

    level: int
    name: str
    planner: str
    goal: str
    offset: float | None = None
    lane_offset: int = 0
    allow_dangerous: bool = False
    report_blockage: bool = False


#: Design choices §7.5, road driving [edu].
ROAD_LEVELS = (
    RecoveryLevel(1, "lane +10 m", "on_road", "goal 10 m down the lane, widened lateral "
                  "range", 10.0),
    RecoveryLevel(2, "lane +20 m", "on_road", "goal 20 m down the lane", 20.0),
    RecoveryLevel(3, "lane +30 m", "on_road", "goal 30 m down the lane", 30.0),
    RecoveryLevel(4, "adjacent lane", "on_road", "goal in the adjacent same-direction "
                  "lane", 20.0, lane_offset=1),
    RecoveryLevel(5, "reverse", "lattice", "goal behind the vehicle (reverse)", -10.0),
    RecoveryLevel(6, "U-turn", "lattice", "U-turn into the opposing lane (temporary zone)",
                  None, lane_offset=-1, report_blockage=True),
    RecoveryLevel(7, "curbs allowed", "lattice", "levels 1-6 again with DANGEROUS cells "
                  "traversable", 20.0, allow_dangerous=True),
    RecoveryLevel(8, "shake free", "lattice", "random nearby reachable pose", None,
                  allow_dangerous=True),
)

#: Design choices §7.5, inside an intersection [edu].
INTERSECTION_LEVELS = (
    RecoveryLevel(1, "other exit", "on_road", "an alternative exit of the intersection"),
    RecoveryLevel(2, "inside goal", "lattice", "a goal inside the intersection"),
    RecoveryLevel(3, "as a zone", "lattice", "treat the intersection as a zone "
                  "(lattice to the exit)"),
    RecoveryLevel(4, "relaxed", "lattice", "the zone with DANGEROUS cells traversable",
                  allow_dangerous=True),
)

#: Design choices §7.5, in a parking zone [edu].
ZONE_LEVELS = (
    RecoveryLevel(1, "nearby pose", "lattice", "an alternative goal pose around the "
                  "target"),
    RecoveryLevel(2, "random pose", "lattice", "a random reachable pose in the zone"),
    RecoveryLevel(3, "relaxed", "lattice", "the target with DANGEROUS cells traversable",
                  allow_dangerous=True),
)

#: Design choices §7.5, a U-turn the K-turn cannot do [edu]: the lattice planner in a
#: temporary zone over both lanes, to goals that leave Boss turned round (poses in the
#: opposite lane, facing its way; ``sim.drive.TURN_STATIONS`` says where).
UTURN_LEVELS = (
    RecoveryLevel(1, "turn nearby", "lattice", "turned round in the opposite lane, abeam "
                  "or 5 m on or back, facing no blockage seen"),
    RecoveryLevel(2, "turn farther", "lattice", "turned round in the opposite lane, 10 "
                  "to 15 m on or back, facing no blockage seen"),
    RecoveryLevel(3, "relaxed", "lattice", "levels 1-2 again, blockages or not, with "
                  "DANGEROUS cells traversable", allow_dangerous=True),
)

LEVEL_TABLES = {"ROAD": ROAD_LEVELS, "INTERSECTION": INTERSECTION_LEVELS,
                "ZONE": ZONE_LEVELS, "U_TURN": UTURN_LEVELS}


@dataclass(frozen=True)
class RecoveryAction:
    """What error recovery asks the motion planner to try next.

    Attributes
    ----------
    context : str
        ``"ROAD"``, ``"INTERSECTION"``, ``"ZONE"`` or ``"U_TURN"``.
    level : int
        The rung of the ladder, 1..len(table).
    cycle : int
        How many times the ladder has wrapped around (0 on the first pass).
    attempt : int
        Failures in this episode, 1, 2, ... (never bounded).
    spec : RecoveryLevel
    goal_station : float or None
        Absolute route station of the goal, when the goal is along the route.
    """

    context: str
    level: int
    cycle: int
    attempt: int
    spec: RecoveryLevel
    goal_station: float | None


class ProgressMonitor:
    """Says "stuck" when the route station gained less than ``min_progress`` in ``t_stuck``.

    Progress is measured *along the route* (a Euclidean test lets
    recovery oscillate between two poses and look like progress) [edu].

    Examples
    --------
    >>> m = ProgressMonitor(t_stuck=10.0, min_progress=1.0)
    >>> m.update(0.0, 0.0), m.update(9.0, 0.5), m.update(10.0, 0.6)
    (False, False, True)
    >>> m.update(11.0, 2.0)          # 1 m gained: the clock restarts
    False
    """

    def __init__(self, t_stuck: float = 10.0, min_progress: float = 1.0):
        self.t_stuck = _num("t_stuck", t_stuck, 0.0)
        self.min_progress = _num("min_progress", min_progress, 0.0)
        self._anchor: tuple | None = None   # (time, station) of the last real progress
        self._last = -math.inf              # time of the last update

    def state(self) -> tuple:
        """What :meth:`restore` needs to undo later calls."""
        return (self._anchor, self._last)

    def restore(self, state: tuple) -> None:
        """Go back to a :meth:`state`."""
        self._anchor, self._last = state

    def reset(self, time: float, route_s: float) -> None:
        """Start measuring afresh from (``time``, ``route_s``)."""
        self._anchor = (_num("time", time, 0.0), _num("route_s", route_s))
        self._last = self._anchor[0]

    def update(self, time: float, route_s: float) -> bool:
        """Take one cycle; return True when Boss is stuck."""
        time, route_s = _num("time", time, 0.0), _num("route_s", route_s)
        if time < self._last:
            raise ValueError(f"time went backwards: {time} < {self._last}")
        self._last = time
        if self._anchor is None:
            self._anchor = (time, route_s)
        t0, s0 = self._anchor
        if route_s - s0 >= self.min_progress:
            self._anchor = (time, route_s)
            return False
        return time - t0 >= self.t_stuck - 1e-9


class ErrorRecovery:
    """The escalating, cycling recovery ladder.

    Parameters
    ----------
    report_blockage : callable, optional
        ``report_blockage(edge, time)``, called when a level with ``report_blockage``
        is reached (once per pass through the ladder).
    d_reset : float
        Progress along the route (m) beyond the stuck point that ends the episode.
    tables : dict, optional
        Context -> tuple of RecoveryLevel; defaults to :data:`LEVEL_TABLES`.

    Examples
    --------
    >>> reports = []
    >>> rec = ErrorRecovery(report_blockage=lambda edge, t: reports.append((edge, t)))
    >>> [rec.failed(t, 100.0, "ROAD", edge=("a", "b")).level for t in range(10)]
    [1, 2, 3, 4, 5, 6, 7, 8, 1, 2]
    >>> reports
    [(('a', 'b'), 5.0)]
    >>> rec.progress(110.0), rec.level
    (True, 0)
    """

    def __init__(self, report_blockage: Callable[[Hashable, float], None] | None = None,
                 d_reset: float = 10.0, tables: dict | None = None):
        if report_blockage is not None and not callable(report_blockage):
            raise TypeError("report_blockage must be callable(edge, time) or None")
        self.report_blockage = report_blockage
        self.d_reset = _num("d_reset", d_reset, 0.0)
        self.tables = dict(tables or LEVEL_TABLES)
        for ctx, table in self.tables.items():
            if not table:
                raise ValueError(f"the level table of {ctx!r} is empty")
        self.reset()

    def reset(self) -> None:
        """End the episode: back to level 0 (normal driving)."""
        self.level = 0
        self.cycle = 0
        self.attempt = 0
        self.context: str | None = None
        self.stuck_station: float | None = None
        self.history: list = []       # RecoveryAction per failure of this episode
        self.blockages: list = []     # (edge, time) reported in this episode

    @property
    def active(self) -> bool:
        """True during a recovery episode."""
        return self.level > 0

    def failed(self, time: float, route_s: float, context: str = "ROAD",
               edge: Hashable = None) -> RecoveryAction:
        """The current attempt failed (or Boss just got stuck): escalate one level.

        Parameters
        ----------
        time : float
            Seconds (>= 0).
        route_s : float
            Boss's station along the route (m).
        context : str
            ``"ROAD"``, ``"INTERSECTION"``, ``"ZONE"`` or ``"U_TURN"``; a change of
            context starts a new episode.
        edge : hashable, optional
            The road-network edge Boss is on, for the blockage report.

        Returns
        -------
        RecoveryAction
            Always an action: there is no "give up".

        Raises
        ------
        ValueError, TypeError
            Unknown context, NaN or negative time, NaN station.
        Exception
            Whatever ``report_blockage`` raises; the ladder is then left exactly as it
            was (the call is atomic).
        """
        time = _num("time", time, 0.0)
        route_s = _num("route_s", route_s)
        if context not in self.tables:
            raise ValueError(f"unknown context {context!r}; expected one of "
                             f"{sorted(self.tables)}")
        # Work out the next rung first and change nothing until the blockage report (a
        # callback that may raise) has gone through: the call is all or nothing, so
        # ``level``, ``history`` and ``current()`` always agree.
        new_episode = self.level == 0 or context != self.context
        level, cycle = (0, 0) if new_episode else (self.level, self.cycle)
        attempt = 1 if new_episode else self.attempt + 1
        stuck = route_s if new_episode else self.stuck_station
        table = self.tables[context]
        if level == len(table):                       # wrap around: never give up
            level, cycle = 1, cycle + 1
        else:
            level += 1
        spec = table[level - 1]
        if spec.report_blockage and self.report_blockage is not None:
            self.report_blockage(edge, time)          # may raise: nothing is changed yet
        if new_episode:
            self.reset()
        self.context, self.stuck_station = context, stuck
        self.level, self.cycle, self.attempt = level, cycle, attempt
        if spec.report_blockage and self.report_blockage is not None:
            self.blockages.append((edge, time))
        goal = None if spec.offset is None else stuck + spec.offset
        action = RecoveryAction(context, level, cycle, attempt, spec, goal)
        self.history.append(action)
        return action

    def current(self) -> RecoveryAction | None:
        """The action being tried, or None when not recovering."""
        return self.history[-1] if self.history else None

    def progress(self, route_s: float) -> bool:
        """Report Boss's station; end the episode (return True) after ``d_reset`` metres."""
        route_s = _num("route_s", route_s)
        if self.active and route_s - self.stuck_station >= self.d_reset:
            self.reset()
            return True
        return False
