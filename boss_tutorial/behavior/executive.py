"""The behavioral executive: a state machine that gives the motion planner a goal every tick.

Spec section 7.1. Provenance:

* [brief] the executive "accounts in actual traffic, encodes rules of the roads,
  implements error recovery system"; Boss's three contexts (lane driving, intersection
  handling, zones) are from the papers' overview.
* [edu] the sub-states, the transition table :data:`TRANSITIONS`, the thresholds in
  :class:`ExecutiveParams` and the speed caps are an educational design, chosen so the
  machine is small, readable and testable on scripted inputs.

Every call of :meth:`BehavioralExecutive.tick` returns an :class:`Action` (a goal, a
speed cap and the planner to use). There is no state without an action: that is the
executive's share of "never gives up". Every transition it takes is an entry of
:data:`TRANSITIONS`, which is also what :mod:`boss_tutorial.viz.behavior` draws.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from enum import Enum
from typing import Callable, Hashable

import numpy as np

from .distance_keeping import FollowParams, follow_speed
from .lane_change import LaneChangeParams, TrackInLane, merge_feasible
from .precedence import (
    FULL_STOP_S,
    IntersectionPrecedence,
    IntersectionTrack,
    PrecedenceDecision,
    PrecedenceParams,
)
from .precedence import REASON_SETTLING as _SETTLING
from .recovery import ErrorRecovery, ProgressMonitor, RecoveryAction
from .yielding import ConflictTrack, time_to_clear, yield_gap_ok
from .checks import check_number as _num


class State(str, Enum):
    """States of the executive, named ``CONTEXT.SUBSTATE`` as in design choices §7.1."""

    LANE_KEEP = "ROAD.LANE_KEEP"
    DISTANCE_KEEP = "ROAD.DISTANCE_KEEP"
    LANE_CHANGE = "ROAD.LANE_CHANGE"
    PASS = "ROAD.PASS"
    APPROACH = "INTERSECTION.APPROACH"
    STOP = "INTERSECTION.STOP"
    WAIT_PRECEDENCE = "INTERSECTION.WAIT_PRECEDENCE"
    WAIT_CLEAR = "INTERSECTION.WAIT_CLEAR"
    PROCEED = "INTERSECTION.PROCEED"
    ZONE_NAVIGATE = "ZONE.NAVIGATE"
    PARK = "ZONE.PARK"
    UNPARK = "ZONE.UNPARK"
    ZONE_EXIT = "ZONE.EXIT"
    U_TURN = "U_TURN"
    ERROR_RECOVERY = "ERROR_RECOVERY"

    @property
    def context(self) -> str:
        """``"ROAD"``, ``"INTERSECTION"``, ``"ZONE"``, ``"U_TURN"`` or ``"ERROR_RECOVERY"``."""
        return self.value.split(".")[0]

    def __str__(self) -> str:
        return self.value


S = State
_ROAD = (S.LANE_KEEP, S.DISTANCE_KEEP, S.LANE_CHANGE, S.PASS)
#: States that may trigger error recovery, and the state to resume after it [edu].
RESUME = {S.LANE_KEEP: S.LANE_KEEP, S.DISTANCE_KEEP: S.LANE_KEEP,
          S.LANE_CHANGE: S.LANE_KEEP, S.PASS: S.LANE_KEEP, S.APPROACH: S.APPROACH,
          S.PROCEED: S.PROCEED, S.ZONE_NAVIGATE: S.ZONE_NAVIGATE, S.PARK: S.PARK,
          S.UNPARK: S.UNPARK, S.ZONE_EXIT: S.ZONE_EXIT, S.U_TURN: S.U_TURN}
#: The recovery ladder each state uses (a U-turn has its own: turned-round goals for the
#: lattice planner in a temporary zone, when the K-turn cannot be done).
RECOVERY_CONTEXT = {**{s: "ROAD" for s in _ROAD}, S.APPROACH: "INTERSECTION",
                    S.PROCEED: "INTERSECTION", S.ZONE_NAVIGATE: "ZONE", S.PARK: "ZONE",
                    S.UNPARK: "ZONE", S.ZONE_EXIT: "ZONE", S.U_TURN: "U_TURN"}
#: Contexts whose manoeuvres drive back and forth: no progress along the route is not
#: being stuck there (the motion planner's BLOCKED is what escalates).
_BACK_AND_FORTH = ("ZONE", "U_TURN")

#: Every transition the executive may take (design choices §7.1) [edu]. Staying is always allowed.
TRANSITIONS = {
    S.LANE_KEEP: {S.DISTANCE_KEEP, S.LANE_CHANGE, S.APPROACH, S.ZONE_NAVIGATE, S.U_TURN,
                  S.ERROR_RECOVERY},
    S.DISTANCE_KEEP: {S.LANE_KEEP, S.LANE_CHANGE, S.PASS, S.APPROACH, S.ZONE_NAVIGATE,
                      S.U_TURN, S.ERROR_RECOVERY},
    S.LANE_CHANGE: {S.LANE_KEEP, S.APPROACH, S.ZONE_NAVIGATE, S.U_TURN, S.ERROR_RECOVERY},
    S.PASS: {S.LANE_KEEP, S.APPROACH, S.ZONE_NAVIGATE, S.U_TURN, S.ERROR_RECOVERY},
    S.APPROACH: {S.STOP, S.LANE_KEEP, S.ERROR_RECOVERY},
    S.STOP: {S.APPROACH, S.WAIT_PRECEDENCE},
    S.WAIT_PRECEDENCE: {S.WAIT_CLEAR, S.PROCEED},
    S.WAIT_CLEAR: {S.WAIT_PRECEDENCE, S.PROCEED},
    S.PROCEED: {S.LANE_KEEP, S.ERROR_RECOVERY},
    S.ZONE_NAVIGATE: {S.PARK, S.ZONE_EXIT, S.ERROR_RECOVERY},
    S.PARK: {S.UNPARK, S.ERROR_RECOVERY},
    S.UNPARK: {S.ZONE_EXIT, S.ERROR_RECOVERY},
    S.ZONE_EXIT: {S.LANE_KEEP, S.ERROR_RECOVERY},
    S.U_TURN: {S.LANE_KEEP, S.ERROR_RECOVERY},
    S.ERROR_RECOVERY: set(RESUME.values()) | {S.U_TURN},
}

PLANNER_STATUSES = ("OK", "SLOW", "BLOCKED")
GOAL_KINDS = ("lane", "stop_line", "intersection_exit", "zone_pose", "parking_spot",
              "zone_exit", "u_turn", "recovery")




@dataclass(frozen=True)
class LeadVehicle:
    """The vehicle ahead in Boss's lane.

    Attributes
    ----------
    gap : float
        Bumper-to-bumper gap (m).
    speed : float
        m/s (>= 0).
    stopped_for : float
        Seconds it has been stationary (0 when moving).
    queued : bool
        It is waiting in a queue at an intersection: never pass it (design choices §7.3).
    """

    gap: float
    speed: float = 0.0
    stopped_for: float = 0.0
    queued: bool = False

    def __post_init__(self):
        _num("lead.gap", self.gap)
        _num("lead.speed", self.speed, 0.0)
        _num("lead.stopped_for", self.stopped_for, 0.0)


@dataclass(frozen=True)
class IntersectionView:
    """The intersection Boss is approaching, as the road and world models see it.

    Attributes
    ----------
    stop_lines : tuple
        Every stop line of the intersection.
    ego_line : hashable
        Boss's stop line.
    tracks : tuple of IntersectionTrack
        The tracks near the intersection this cycle.
    cross_traffic : tuple of ConflictTrack
        Tracks approaching Boss's path on lanes *without* a stop (two-way stops, merges):
        Boss yields to them (design choices §7.3, Yield) [edu].
    crossing_distance : float
        Distance Boss drives from its stop line until it has cleared the conflict zone (m).
    """

    stop_lines: tuple
    ego_line: Hashable
    tracks: tuple = ()
    cross_traffic: tuple = ()
    crossing_distance: float = 14.0


@dataclass(frozen=True)
class Observation:
    """Everything the executive reads in one cycle (plain data, easy to script).

    Attributes
    ----------
    time : float
        Seconds; strictly increasing from tick to tick.
    ego_speed : float
        m/s.
    route_s : float
        Boss's station along the mission route (m), for progress and goals.
    edge : hashable
        Road-network edge Boss is on (for blockage reports).
    lane : int
        Current lane index.
    speed_limit : float
        m/s.
    lead : LeadVehicle or None
    stop_line_distance : float or None
        Distance along the route to the next stop line (m), None when there is none.
    intersection : IntersectionView or None
        The next intersection, with its tracks.
    preferred_lane : int or None
        The lane the mission planner's value function prefers.
    adjacent_tracks : tuple of TrackInLane
        Tracks in the lane Boss would change into or pass in (stations along it).
    merge_deadline : float
        Distance to where a lane change must be finished (m).
    zone_ahead : bool
        The route enters a zone here.
    zone_has_spot : bool
        The zone goal includes a parking spot.
    u_turn : bool
        The mission planner's value function says turn around.
    oncoming_conflict : bool
        An oncoming track is predicted inside Boss's lane within T_def (design choices §7.7).
    pass_lane : int or None
        An adjacent lane running the same way that a slower lead vehicle may be passed
        in (room left to pass and come back), when there is one [edu].
    planner_status : str
        ``"OK"``, ``"SLOW"`` or ``"BLOCKED"`` from the motion planner.
    goal_reached : bool
        The motion planner reached the goal of the last action.
    """

    time: float
    ego_speed: float = 0.0
    route_s: float = 0.0
    edge: Hashable = None
    lane: int = 0
    speed_limit: float = 13.4
    lead: LeadVehicle | None = None
    stop_line_distance: float | None = None
    intersection: IntersectionView | None = None
    preferred_lane: int | None = None
    adjacent_tracks: tuple = ()
    merge_deadline: float = math.inf
    zone_ahead: bool = False
    zone_has_spot: bool = True
    u_turn: bool = False
    oncoming_conflict: bool = False
    pass_lane: int | None = None
    planner_status: str = "OK"
    goal_reached: bool = False

    def validate(self) -> None:
        """Raise ``ValueError``/``TypeError`` naming the first bad field.

        Every field is checked, so that a tick that would fail half-way (a lane of None
        read only in ERROR_RECOVERY, an unhashable stop line read only by the precedence
        logic) fails here, before the executive changes anything.
        """
        _num("time", self.time, 0.0)
        _num("ego_speed", self.ego_speed, 0.0)
        _num("route_s", self.route_s)
        _num("speed_limit", self.speed_limit, 0.0)
        _num("merge_deadline", self.merge_deadline, 0.0, allow_inf=True)
        _lane_index("lane", self.lane)
        if self.preferred_lane is not None:
            _lane_index("preferred_lane", self.preferred_lane)
        if self.pass_lane is not None:
            _lane_index("pass_lane", self.pass_lane)
        _hashable("edge", self.edge)
        for name in ("zone_ahead", "zone_has_spot", "u_turn", "oncoming_conflict",
                     "goal_reached"):
            value = getattr(self, name)
            if not isinstance(value, (bool, np.bool_)):
                raise TypeError(f"{name} must be True or False, got {value!r}")
        if self.stop_line_distance is not None:
            _num("stop_line_distance", self.stop_line_distance)
        if self.lead is not None and not isinstance(self.lead, LeadVehicle):
            raise TypeError(f"lead must be a LeadVehicle or None, got "
                            f"{type(self.lead).__name__}")
        if not isinstance(self.planner_status, str) or \
                self.planner_status not in PLANNER_STATUSES:
            raise ValueError(f"planner_status must be one of {PLANNER_STATUSES}, got "
                             f"{self.planner_status!r}")
        for k, tr in enumerate(_sequence("adjacent_tracks", self.adjacent_tracks)):
            if not isinstance(tr, TrackInLane):
                raise TypeError(f"adjacent_tracks[{k}] must be a TrackInLane, got "
                                f"{type(tr).__name__}")
        if self.intersection is not None:
            view = self.intersection
            if not isinstance(view, IntersectionView):
                raise TypeError("intersection must be an IntersectionView or None")
            lines = tuple(_sequence("intersection.stop_lines", view.stop_lines))
            for k, line in enumerate(lines):
                _hashable(f"intersection.stop_lines[{k}]", line)
            if len(set(lines)) != len(lines):
                raise ValueError(f"intersection.stop_lines must be distinct, got {lines}")
            _hashable("intersection.ego_line", view.ego_line)
            if view.ego_line not in lines:
                raise ValueError(f"intersection.ego_line {view.ego_line!r} is not one of "
                                 f"its stop_lines {lines}")
            for k, tr in enumerate(_sequence("intersection.tracks", view.tracks)):
                if not isinstance(tr, IntersectionTrack):
                    raise TypeError(f"intersection.tracks[{k}] must be an "
                                    f"IntersectionTrack")
                _hashable(f"intersection.tracks[{k}].stop_line", tr.stop_line)
                if tr.stop_line is not None and tr.stop_line not in lines:
                    raise ValueError(f"intersection.tracks[{k}].stop_line {tr.stop_line!r}"
                                     f" is not one of {lines}")
            for k, tr in enumerate(_sequence("intersection.cross_traffic",
                                             view.cross_traffic)):
                if not isinstance(tr, ConflictTrack):
                    raise TypeError(f"intersection.cross_traffic[{k}] must be a "
                                    f"ConflictTrack")
            _num("intersection.crossing_distance", view.crossing_distance, 0.0)


def _lane_index(name: str, value) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an integer lane index, got {value!r}")
    return int(value)


def _hashable(name: str, value) -> None:
    try:
        hash(value)
    except TypeError:
        raise TypeError(f"{name} must be hashable (an id), got {value!r}") from None


def _sequence(name: str, value) -> tuple | list:
    if not isinstance(value, (tuple, list)):
        raise TypeError(f"{name} must be a tuple or list, got {value!r}")
    return value


@dataclass(frozen=True)
class Goal:
    """A goal for the motion planner.

    Attributes
    ----------
    kind : str
        One of :data:`GOAL_KINDS`.
    lane : int or None
    station : float or None
        Route station of the goal (m), when it lies along the route.
    description : str
    """

    kind: str
    lane: int | None
    station: float | None
    description: str


@dataclass(frozen=True)
class Action:
    """What the executive tells the motion planner this tick.

    Attributes
    ----------
    time : float
    state : State
    goal : Goal
    speed_cap : float
        m/s, >= 0 (0: hold at the stop point).
    planner : str
        ``"on_road"`` or ``"lattice"``.
    lane_change_allowed, pass_allowed : bool
    recovery : RecoveryAction or None
    precedence : PrecedenceDecision or None
    reason : str
        Why the executive is in this state, for people.
    """

    time: float
    state: State
    goal: Goal
    speed_cap: float
    planner: str
    lane_change_allowed: bool = False
    pass_allowed: bool = False
    recovery: RecoveryAction | None = None
    precedence: PrecedenceDecision | None = None
    reason: str = ""


@dataclass(frozen=True)
class ExecutiveParams:
    """Thresholds of the state machine [edu unless noted].

    Attributes
    ----------
    L_stop : float
        Start the intersection approach this far before the stop line (m).
    stop_tolerance : float
        Boss is "at" its stop line within this distance (m).
    v_stopped : float
        Speed below which Boss is stopped (m/s; default 0.1).
    t_stop : float
        Full stop lasts this long before precedence is evaluated (s):
        :data:`~boss_tutorial.behavior.precedence.FULL_STOP_S`, the one rule the
        scripted four-way stop uses too.
    T_stopped : float
        A lead vehicle stopped this long (not queued) is passed (s; default 10).
    pass_below : float
        A moving lead vehicle slower than this fraction of the speed limit is passed by
        a lane change into ``Observation.pass_lane`` when the gap there allows it
        (default 0.6) [edu].
    t_stuck, min_progress : float
        Error recovery triggers below ``min_progress`` m of progress in ``t_stuck`` s.
    lookahead : float
        Lane goals are this far down the route (m).
    b_comfort : float
        Deceleration used for the approach speed cap (m/s^2).
    v_zone : float
        Zone speed: about 15 mph (Boss drove parking lots at about 15 mph).
    v_slow : float
        Speed for parking, U-turns and recovery manoeuvres (m/s).
    v_defensive : float
        Speed cap under an oncoming conflict (design choices §7.7).
    a_cross : float
        Acceleration assumed when computing the time to clear a conflict zone (m/s^2).
    t_margin : float
        Margin of the yield test (s).
    """

    L_stop: float = 30.0
    stop_tolerance: float = 1.0
    v_stopped: float = 0.1
    t_stop: float = FULL_STOP_S
    T_stopped: float = 10.0
    pass_below: float = 0.6
    t_stuck: float = 10.0
    min_progress: float = 1.0
    lookahead: float = 50.0
    b_comfort: float = 2.0
    v_zone: float = 6.7
    v_slow: float = 2.0
    v_defensive: float = 3.0
    a_cross: float = 1.5
    t_margin: float = 2.0

    def __post_init__(self):
        for name in self.__dataclass_fields__:
            _num(name, getattr(self, name), 0.0)


class BehavioralExecutive:
    """Boss's behavioral executive as a tick-driven state machine.

    Parameters
    ----------
    report_blockage : callable, optional
        ``report_blockage(edge, time)``: how error recovery tells the mission planner
        about a blocked road (design choices §7.6).
    params : ExecutiveParams, optional
    precedence_params : PrecedenceParams, optional
    follow_params : FollowParams, optional
    lane_change_params : LaneChangeParams, optional

    Attributes
    ----------
    state : State
    log : list of (time, from_state, to_state, reason)
        Every transition taken.

    Examples
    --------
    >>> ex = BehavioralExecutive()
    >>> a = ex.tick(Observation(time=0.0, ego_speed=10.0))
    >>> a.state.value, a.goal.kind, a.speed_cap
    ('ROAD.LANE_KEEP', 'lane', 13.4)
    >>> a = ex.tick(Observation(time=0.1, ego_speed=10.0, lead=LeadVehicle(gap=20.0,
    ...                                                                    speed=8.0)))
    >>> a.state.value, round(a.speed_cap, 2)
    ('ROAD.DISTANCE_KEEP', 10.58)
    """

    def __init__(self, report_blockage: Callable[[Hashable, float], None] | None = None,
                 params: ExecutiveParams | None = None,
                 precedence_params: PrecedenceParams | None = None,
                 follow_params: FollowParams | None = None,
                 lane_change_params: LaneChangeParams | None = None):
        self.params = params or ExecutiveParams()
        self.precedence_params = precedence_params or PrecedenceParams()
        self.follow_params = follow_params or FollowParams()
        self.lane_change_params = lane_change_params or LaneChangeParams()
        self.recovery = ErrorRecovery(report_blockage=report_blockage)
        self.monitor = ProgressMonitor(self.params.t_stuck, self.params.min_progress)
        self.state = State.LANE_KEEP
        self.resume_state: State | None = None
        self.precedence: IntersectionPrecedence | None = None
        self.target_lane: int | None = None
        self.stop_since: float | None = None
        self.time: float | None = None
        self.log: list = []
        self._reason = "start: driving in the lane"

    # ------------------------------------------------------------------ transitions
    def _go(self, new: State, obs: Observation, reason: str) -> None:
        if new == self.state:
            return
        if new not in TRANSITIONS[self.state]:  # a bug in this module, never the input
            raise RuntimeError(f"transition {self.state} -> {new} is not in TRANSITIONS")
        self.log.append((obs.time, self.state, new, reason))
        self.state = new
        self._reason = reason
        self.monitor.reset(obs.time, obs.route_s)

    def _merge(self, obs: Observation):
        return merge_feasible(obs.route_s, obs.ego_speed, obs.adjacent_tracks,
                              obs.merge_deadline, self.lane_change_params)

    def _road(self, obs: Observation) -> None:
        p, st = self.params, self.state
        if obs.u_turn:
            return self._go(S.U_TURN, obs, "the mission planner says turn around")
        if obs.zone_ahead:
            return self._go(S.ZONE_NAVIGATE, obs, "the route enters a zone")
        if (obs.stop_line_distance is not None and obs.intersection is not None
                and obs.stop_line_distance <= p.L_stop):
            view = obs.intersection
            self.precedence = IntersectionPrecedence(view.stop_lines, view.ego_line,
                                                     self.precedence_params)
            return self._go(S.APPROACH, obs, f"stop line {obs.stop_line_distance:.1f} m "
                            "ahead")
        lead_near = obs.lead is not None and obs.lead.gap <= self.follow_params.follow_range
        wants_lane = obs.preferred_lane is not None and obs.preferred_lane != obs.lane
        if st == S.LANE_KEEP:
            if lead_near:
                return self._go(S.DISTANCE_KEEP, obs, "lead vehicle within range")
            if wants_lane and self._merge(obs).feasible:
                self.target_lane = obs.preferred_lane
                return self._go(S.LANE_CHANGE, obs, "better lane and the gap is ok")
        elif st == S.DISTANCE_KEEP:
            if not lead_near:
                return self._go(S.LANE_KEEP, obs, "no lead vehicle within range")
            if (obs.lead.stopped_for >= p.T_stopped and not obs.lead.queued
                    and self._merge(obs).feasible):
                return self._go(S.PASS, obs, f"lead stopped for {obs.lead.stopped_for:.0f}"
                                " s and not queued: pass")
            if wants_lane and self._merge(obs).feasible:
                self.target_lane = obs.preferred_lane
                return self._go(S.LANE_CHANGE, obs, "better lane and the gap is ok")
            lead = obs.lead
            if (obs.pass_lane is not None and obs.pass_lane != obs.lane and not lead.queued
                    and p.v_stopped <= lead.speed < p.pass_below * obs.speed_limit
                    and self._merge(obs).feasible):
                self.target_lane = obs.pass_lane
                return self._go(S.LANE_CHANGE, obs, f"lead at {lead.speed:.1f} m/s, below "
                                f"{p.pass_below:g} x the limit: pass by a lane change")
        elif st == S.LANE_CHANGE:
            if obs.lane == self.target_lane or obs.goal_reached:
                return self._go(S.LANE_KEEP, obs, "lane change done")
            if not self._merge(obs).feasible:
                return self._go(S.LANE_KEEP, obs, "lane change aborted: gap closed")
        elif st == S.PASS:
            if obs.goal_reached:
                return self._go(S.LANE_KEEP, obs, "pass done")

    def _intersection(self, obs: Observation) -> None:
        p, st = self.params, self.state
        seen = obs.intersection is not None
        if seen:
            self.precedence.observe(obs.time, obs.intersection.tracks)
        elif self.precedence.ego_arrival is not None:
            # ``intersection=None`` is "no information this cycle", never "no cars": the
            # car that arrived first may still be there, and nobody was seen standing still
            self.precedence.unobserved(obs.time)
        if st == S.APPROACH:
            if obs.stop_line_distance is None:
                self.precedence = None
                return self._go(S.LANE_KEEP, obs, "no stop line ahead any more")
            if not seen:  # Boss's arrival is counted on a cycle the intersection is seen
                self._reason = "no intersection information this cycle: approach and hold"
                return None
            if (abs(obs.stop_line_distance) <= p.stop_tolerance
                    and obs.ego_speed < p.v_stopped):
                # Boss's arrival time is when it stopped; from now on motion is counted
                self.stop_since = obs.time
                self.precedence.ego_arrived(obs.time)
                return self._go(S.STOP, obs, "stopped at the stop line")
        elif st == S.STOP:
            if obs.ego_speed >= p.v_stopped:
                self.precedence.cancel_arrival()
                return self._go(S.APPROACH, obs, "rolled: stop again")
            if obs.time - self.stop_since < p.t_stop - 1e-9:
                return None
            self._go(S.WAIT_PRECEDENCE, obs, f"full stop for {p.t_stop:.0f} s")
            st = S.WAIT_PRECEDENCE  # precedence is evaluated in this same cycle
        if st in (S.WAIT_PRECEDENCE, S.WAIT_CLEAR):
            if not seen:
                self._reason = "no intersection information this cycle: hold at the line"
                return None
            d = self.precedence.decide()
            if d.go:
                view = obs.intersection
                t_clear = time_to_clear(view.crossing_distance, obs.ego_speed, p.a_cross,
                                        p.v_zone)
                ok, t_min = yield_gap_ok(view.cross_traffic, t_clear, p.t_margin)
                if ok:
                    return self._go(S.PROCEED, obs, d.reason)
                why = (f"yielding: cross traffic arrives in {t_min:.1f} s, Boss needs "
                       f"{t_clear:.1f} + {p.t_margin:.0f} s")
                if st == S.WAIT_CLEAR:
                    self._reason = why
                    return None
                return self._go(S.WAIT_CLEAR, obs, why)
            if st == S.WAIT_PRECEDENCE and not d.ahead and d.reason != _SETTLING:
                return self._go(S.WAIT_CLEAR, obs, d.reason)
            if st == S.WAIT_CLEAR and d.ahead:
                return self._go(S.WAIT_PRECEDENCE, obs, d.reason)
        elif st == S.PROCEED:
            if obs.goal_reached:
                self.precedence = None
                return self._go(S.LANE_KEEP, obs, "intersection crossed")

    def _zone(self, obs: Observation) -> None:
        if not obs.goal_reached:
            return
        st = self.state
        if st == S.ZONE_NAVIGATE:
            if obs.zone_has_spot:
                return self._go(S.PARK, obs, "at the parking spot's approach")
            return self._go(S.ZONE_EXIT, obs, "no spot: head for the exit")
        if st == S.PARK:
            return self._go(S.UNPARK, obs, "parked at the checkpoint")
        if st == S.UNPARK:
            return self._go(S.ZONE_EXIT, obs, "out of the spot")
        if st == S.ZONE_EXIT:
            return self._go(S.LANE_KEEP, obs, "left the zone")
        if st == S.U_TURN:
            return self._go(S.LANE_KEEP, obs, "U-turn done")

    def _recover(self, obs: Observation) -> None:
        stuck = self.monitor.update(obs.time, obs.route_s)
        if obs.u_turn and self.recovery.context == "ROAD":
            self.recovery.reset()
            return self._go(S.U_TURN, obs, "re-routed by the mission planner: U-turn")
        if self.recovery.context == "U_TURN":
            # Every goal of this ladder leaves Boss turned round, so reaching one ends the
            # U-turn; until then the route station means nothing (a multi-point turn goes
            # back and forth), so neither progress nor its lack counts.
            if obs.goal_reached:
                self.recovery.reset()
                return self._go(S.LANE_KEEP, obs, "U-turn done by the lattice planner")
            stuck = False
        elif self.recovery.progress(obs.route_s):
            self.recovery.reset()
            return self._go(self.resume_state, obs, "recovered: progress made")
        if obs.goal_reached:
            # Reaching a recovery goal (backing up, a shifted goal) is not yet success: drive
            # on, but keep the level, so that if the road is still blocked the next failure
            # escalates (towards the U-turn and the blockage report) instead of starting over.
            return self._go(self.resume_state, obs, "recovery goal reached: drive on")
        if obs.planner_status == "BLOCKED" or stuck:
            self.recovery.failed(obs.time, obs.route_s, self.recovery.context, obs.edge)
            self.monitor.reset(obs.time, obs.route_s)
            self._reason = f"recovery attempt failed: escalate to level {self.recovery.level}"

    def _maybe_trigger_recovery(self, obs: Observation) -> bool:
        st = self.state
        if st not in RESUME:
            return False                  # waiting at a stop line is not being stuck
        stuck = self.monitor.update(obs.time, obs.route_s)
        lead_near = (obs.lead is not None
                     and obs.lead.gap <= self.follow_params.follow_range)
        # waiting behind traffic is not a failure: the lead vehicle decides our pace; nor is
        # holding at the stop line while the intersection cannot be seen
        blind_at_line = (st == S.APPROACH and obs.intersection is None
                         and obs.stop_line_distance is not None
                         and abs(obs.stop_line_distance) <= self.params.stop_tolerance)
        following = st == S.DISTANCE_KEEP or (st == S.APPROACH and lead_near) or blind_at_line
        if following:  # time spent waiting is not counted against progress afterwards
            self.monitor.reset(obs.time, obs.route_s)
        if obs.planner_status == "BLOCKED" or (stuck and not following
                                               and RECOVERY_CONTEXT[st] not in _BACK_AND_FORTH):
            why = "planner BLOCKED" if obs.planner_status == "BLOCKED" else "no progress"
            self.resume_state = RESUME[st]
            self.recovery.failed(obs.time, obs.route_s, RECOVERY_CONTEXT[st], obs.edge)
            self._go(S.ERROR_RECOVERY, obs, f"{why} in {st}")
            return True
        return False

    # ------------------------------------------------------------------ the tick
    def tick(self, obs: Observation) -> Action:
        """Take one cycle of observations; return the action for the motion planner.

        Raises
        ------
        ValueError, TypeError
            A malformed observation (NaN, negative time or speed, a time that does not
            increase, an unknown planner status, a lane that is not an integer, an
            unhashable id, a field of the wrong type); the executive is left unchanged.
        Exception
            Whatever ``report_blockage`` raises, with the executive left unchanged.
        """
        if not isinstance(obs, Observation):
            raise TypeError(f"tick() takes an Observation, got {type(obs).__name__}")
        obs.validate()
        if self.time is not None and obs.time <= self.time:
            raise ValueError(f"observation time must increase: {obs.time} after "
                             f"{self.time}")
        if self.precedence is not None and obs.intersection is not None:
            known = (self.precedence.ego_line,) + self.precedence.occupancy.stop_lines
            for k, tr in enumerate(obs.intersection.tracks):
                if tr.stop_line is not None and tr.stop_line not in known:
                    raise ValueError(f"intersection.tracks[{k}].stop_line "
                                     f"{tr.stop_line!r} is not a stop line of the "
                                     f"intersection being handled {known}")
        # The one call out of the executive that can fail after this point is the
        # blockage report (the mission planner's callback); ErrorRecovery.failed is atomic,
        # and the little state changed before it is put back, so a failed tick changes
        # nothing. (Precedence is only observed on paths that make no such call.)
        saved = (self.state, self.resume_state, self.target_lane, self.stop_since,
                 self.time, len(self.log), self._reason, self.monitor.state())
        self.time = obs.time
        try:
            if self.state == S.ERROR_RECOVERY:
                self._recover(obs)
            elif not self._maybe_trigger_recovery(obs):
                ctx = self.state.context
                if ctx == "ROAD":
                    self._road(obs)
                elif ctx == "INTERSECTION":
                    self._intersection(obs)
                else:
                    self._zone(obs)
        except BaseException:
            (self.state, self.resume_state, self.target_lane, self.stop_since, self.time,
             n_log, self._reason, monitor) = saved
            del self.log[n_log:]
            self.monitor.restore(monitor)
            raise
        return self._action(obs)

    # ------------------------------------------------------------------ actions
    def _action(self, obs: Observation) -> Action:
        p, st = self.params, self.state
        limit = obs.speed_limit
        if obs.oncoming_conflict and st.context in ("ROAD", "INTERSECTION"):
            limit = min(limit, p.v_defensive)       # design choices §7.7 defensive driving [edu]
        ahead = obs.route_s + p.lookahead
        lane_goal = Goal("lane", obs.lane, ahead, "keep the lane")
        common = dict(time=obs.time, state=st, reason=self._reason)
        if st == S.LANE_KEEP:
            return Action(goal=lane_goal, speed_cap=limit, planner="on_road",
                          lane_change_allowed=True, **common)
        if st == S.DISTANCE_KEEP:
            lead = obs.lead
            v = limit if lead is None else follow_speed(lead.speed, lead.gap,
                                                         obs.ego_speed, limit,
                                                         self.follow_params)
            return Action(goal=lane_goal, speed_cap=v, planner="on_road",
                          lane_change_allowed=True, **common)
        if st == S.LANE_CHANGE:
            return Action(goal=Goal("lane", self.target_lane, ahead, "change lanes"),
                          speed_cap=limit, planner="on_road", lane_change_allowed=True,
                          **common)
        if st == S.PASS:
            return Action(goal=Goal("lane", obs.lane + 1, ahead, "pass the stopped "
                                    "vehicle"), speed_cap=limit, planner="on_road",
                          pass_allowed=True, **common)
        if st in (S.APPROACH, S.STOP, S.WAIT_PRECEDENCE, S.WAIT_CLEAR):
            d = max(obs.stop_line_distance or 0.0, 0.0)
            v = 0.0 if st != S.APPROACH else min(limit, math.sqrt(2 * p.b_comfort * d))
            if st == S.APPROACH and obs.lead is not None:   # queue behind the lead
                v = min(v, follow_speed(obs.lead.speed, obs.lead.gap, obs.ego_speed, limit,
                                        self.follow_params))
            dec = self.precedence.decisions[-1] if (self.precedence is not None and
                                                    self.precedence.decisions) else None
            return Action(goal=Goal("stop_line", obs.lane, obs.route_s + d,
                                    "stop at the stop line"), speed_cap=v,
                          planner="on_road", precedence=dec, **common)
        if st == S.PROCEED:
            return Action(goal=Goal("intersection_exit", None, None, "cross the "
                                    "intersection"), speed_cap=min(limit, p.v_zone),
                          planner="on_road", **common)
        if st == S.ZONE_NAVIGATE:
            return Action(goal=Goal("zone_pose", None, None, "drive to the parking spot"
                                    if obs.zone_has_spot else "drive through the zone"),
                          speed_cap=p.v_zone, planner="lattice", **common)
        if st in (S.PARK, S.UNPARK):
            what = "pull into the spot" if st == S.PARK else "back out of the spot"
            return Action(goal=Goal("parking_spot", None, None, what), speed_cap=p.v_slow,
                          planner="lattice", **common)
        if st == S.ZONE_EXIT:
            return Action(goal=Goal("zone_exit", None, None, "leave the zone"),
                          speed_cap=p.v_zone, planner="lattice", **common)
        if st == S.U_TURN:
            return Action(goal=Goal("u_turn", None, None, "turn around in a temporary "
                                    "zone"), speed_cap=p.v_slow, planner="lattice",
                          **common)
        rec = self.recovery.current()               # ERROR_RECOVERY: always has a level
        spec = rec.spec
        return Action(goal=Goal("recovery", obs.lane + spec.lane_offset, rec.goal_station,
                                spec.goal), speed_cap=p.v_slow, planner=spec.planner,
                      recovery=rec, **common)

