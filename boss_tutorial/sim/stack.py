"""The whole stack in a closed loop: world model, mission, behavior, motion, vehicle [edu].

Spec section 9 (the integration loop, [edu]); lecture slides "Boss and his architecture".
Every cycle of ``dt`` seconds (0.5 s here, so that a run takes seconds)::

    world    <- scripted cars move (their scripts start on triggers); simulated
                detections -> the tracker's tracks and their predictions; range returns
                from static obstacles -> evidence grid -> cells confirmed over
                ``confirm_s`` enter the cost map; a lane they block is a road blockage.
                The cost map is a window about Boss (:mod:`.roadmap`: a course a
                kilometre across is never rasterised whole)
    mission  <- checkpoint reached or blockage reported -> the value function is
                recomputed (MissionPlanner caches it per cost version); route from the
                next waypoint (from the current edge's start when that edge is blocked)
    behavior <- BehavioralExecutive.tick(observation) -> Action (goal, speed cap, planner)
    motion   <- on-road planner along the goal lane's centre-line (design choices §4), or the
                lattice planner / K-turn for lattice goals (design choices §5)
    vehicle  <- the ego follows the chosen trajectory exactly for dt (kinematic) [edu]

The road network may be any RNDF: its intersections are read from its stop lines and
exits (:mod:`.intersections`; the executive gets the one whose stop line Boss approaches,
however many there are), exits and stops may lie mid-lane, a route into a zone is driven
with the lattice planner (:mod:`.zone`: enter, park in the spot, back out, leave), and a
slower lead car is passed by a lane change when the segment has an adjacent lane the same
way (``Observation.pass_lane``). :mod:`.final_event` is a mission on the 2007 Final Event
course.

Nothing here re-implements a layer: :class:`~boss_tutorial.mission.MissionPlanner`,
:class:`~boss_tutorial.behavior.BehavioralExecutive`, :func:`~boss_tutorial.motion.onroad.plan`,
:func:`~boss_tutorial.motion.lattice.plan_parking` and
:func:`~boss_tutorial.motion.onroad.plan_uturn` are called as they are. What this module
adds is the glue Boss's other processes provided: localisation on the road network (which
lane, which waypoint), the observation the executive reads, the translation of the
executive's goal into a planner call, and the log.

Never stuck silently. A layer that raises or cannot plan is written to the cycle's
``failures`` as ``(layer, reason)``; the cycle goes on with a safe stand-in (keep the
last route; stand still), the motion planner's ``BLOCKED`` reaches the executive, whose
error recovery escalates and never gives up (:mod:`boss_tutorial.behavior.recovery`).

[edu] simplifications, all of them deliberate: perception is simulated within
``sensor_range_m`` (:mod:`boss_tutorial.world.tracker` for the cars: noisy detections,
misses, false alarms, a point-model Kalman-filter tracker; :mod:`boss_tutorial.world.evidence`
for static obstacles); ``StackParams(perception="perfect")`` gives the true poses instead.
The ego follows the planned trajectory exactly; the world model reports a lane blockage
as soon as its confirmed obstacle cells leave less than a car width in the lane (the
slides list "road blockages - clearly impassable zones" among perception's outputs; error
recovery's blockage report at its U-turn level is wired too); a U-turn the route asks for
is a K-turn (:func:`~boss_tutorial.motion.onroad.plan_uturn`) from a standstill (Boss
brakes in its lane first) followed at the executive's cap, after which localisation puts
Boss in the opposite lane; when the K-turn has no room, error recovery's U_TURN levels
give the lattice planner turned-round goals in that lane (a multi-point turn, after which
localisation does the same); the lattice planner plans once per zone or recovery goal,
and the rest of its path is checked against the world model every cycle and repaired
with the same AD* search when something stands on it (:mod:`.lattice_repair`; Boss kept
AD* running and replanning at its own rate, this loop repairs only a blocked path).

Examples
--------
>>> run = run_stack(small_scenario(), t_max=3.0)
>>> [r.state for r in run.log][:2], run.log[0].events[0]
(['ROAD.LANE_KEEP', 'ROAD.LANE_KEEP'], 'start on lane 1.1, route through 3 checkpoint(s)')
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..behavior.executive import Action, BehavioralExecutive, Goal, IntersectionView
from ..behavior.executive import LeadVehicle, Observation, State
from ..behavior.lane_change import TrackInLane
from ..behavior.precedence import IntersectionTrack
from ..mission.planner import MissionPlanner
from ..motion.onroad import CostWeights, EgoState, OnRoadParams, polygons_overlap
from ..motion.vehicle import VehicleParams
from ..world.evidence import EvidenceGrid
from ..world.tracker import SensorParams, Tracker, TrackerParams
from ..world.tracks import Lane, predict
from .drive import MotionGlue
from .intersections import find_intersections
from .localise import RoadLocalisation, _wrap
from .roadmap import road_map
from .world import WorldGlue
from .zone import ZoneGlue
from .record import CycleRecord, StackRun
from .scenario import Scenario, blocked_road_scenario, lead_car_scenario, small_scenario

__all__ = ["CycleRecord", "Scenario", "Stack", "StackParams", "StackRun", "run_stack",
           "small_scenario", "blocked_road_scenario", "lead_car_scenario"]

APPROACH_OF = {(0, 1): "S", (0, -1): "N", (1, 0): "W", (-1, 0): "E"}


# --------------------------------------------------------------------------- the stack
@dataclass(frozen=True)
class StackParams:
    """Parameters of the loop [edu].

    Attributes
    ----------
    dt : float
        Cycle time (s).
    sensor_range_m : float
        Static obstacles closer than this to Boss's front are in the world model.
    pref_lookahead_m : float
        A lane change on the route within this distance makes its lane the preferred one.
    window_m, window_behind_m : float
        Side of the local cost-map window the planners get (m) and how much of it lies
        behind Boss (the planners look ahead: look-ahead plus braking distance).
    resolution_m : float
        Cost-map cell (m).
    onroad : OnRoadParams or None
        On-road planner parameters (default: 0.5 m offset step, lane width of the course).
    lattice_expansions : int
        AD* expansion budget of one lattice plan.
    turn_expansions : int
        AD* expansion budget of a U-turn on the lattice (the U_TURN recovery levels: a
        multi-point turn searches much more of the lattice than a zone manoeuvre does).
    weights : CostWeights
        On-road cost weights (the planner's defaults: its obstacle cost leaves out what
        the lane's own curbs cost, so a 4 m lane's curb inflation does not pull Boss off
        the lane centre).
    shoulder_m : float
        Drivable shoulder beside the outer lanes before the curb (m).
    switch_within_m : float
        Boss counts as being in another lane once within this distance of its centre.
    settle_m : float
        A new lane change is asked for only once Boss is this close to its lane's centre
        (and heading along it): one manoeuvre at a time.
    perception : {"tracker", "perfect"}
        ``"tracker"`` (default): the world model's moving obstacles are the confirmed
        tracks of :class:`~boss_tutorial.world.tracker.Tracker`, fed by simulated noisy
        detections of the scripted cars (``sensor``; range ``sensor_range_m``); it never
        reads their true poses. ``"perfect"``: the true poses (the [edu] shortcut).
    sensor : SensorParams
        The simulated detector (its ``range_m`` is replaced by ``sensor_range_m``).
    tracker : TrackerParams
    seed : int
        Seed of the detector's noise, misses and false alarms (runs are repeatable).
    pass_room_m : float
        A slower lead car is passed by a lane change only with this much road left on
        both lanes (m).
    confirm_s : float
        With the tracker, static obstacles enter the cost map from an
        :class:`~boss_tutorial.world.evidence.EvidenceGrid` of simulated range returns:
        a cell counts once hit in scans at least this many seconds apart; lane blockages
        are read from those cells (never from the scripted obstacle list).
    """

    dt: float = 0.5
    sensor_range_m: float = 60.0
    pref_lookahead_m: float = 60.0
    window_m: float = 80.0
    window_behind_m: float = 15.0
    resolution_m: float = 0.5
    onroad: OnRoadParams | None = None
    lattice_expansions: int = 6000
    turn_expansions: int = 24000
    weights: CostWeights = CostWeights()
    shoulder_m: float = 1.0
    switch_within_m: float = 1.0
    settle_m: float = 0.6
    perception: str = "tracker"
    sensor: SensorParams = SensorParams()
    tracker: TrackerParams = TrackerParams()
    seed: int = 0
    confirm_s: float = 1.0
    pass_room_m: float = 90.0


class Stack(RoadLocalisation, WorldGlue, ZoneGlue, MotionGlue):
    """The integration loop on one scenario. Call :meth:`step` or use :func:`run_stack`."""

    def __init__(self, scenario: Scenario, params: StackParams | None = None):
        self.sc = scenario
        self.p = params or StackParams()
        if not (self.p.dt > 0 and math.isfinite(self.p.dt)):
            raise ValueError(f"dt must be a positive number of seconds, got {self.p.dt!r}")
        if self.p.perception not in ("tracker", "perfect"):
            raise ValueError(f"perception must be 'tracker' or 'perfect', got "
                             f"{self.p.perception!r}")
        self.tracker = Tracker(self.p.tracker)
        self._rng = np.random.default_rng(self.p.seed)
        self._sensor = replace(self.p.sensor, range_m=self.p.sensor_range_m)
        net = scenario.network
        self.net = net
        self.W = scenario.lane_width_m
        self.vehicle = VehicleParams()
        self.onroad_params = self.p.onroad or OnRoadParams(lane_width_m=self.W,
                                                           offset_step_m=1.0, sharp=False)
        self.lanes = {lid: Lane([w.xy for w in ln.waypoints], lane_id=lid)
                      for lid, ln in net.lanes.items()}
        self.planner = MissionPlanner(net, scenario.mission)
        self.executive = BehavioralExecutive(report_blockage=self._executive_blockage)
        # static world: the road's geometry (its cost map is made window by window) and
        # the evidence grid (only the cells hit are stored)
        self.roadmap = road_map(net, self.W, self.p.shoulder_m, self.p.resolution_m)
        self.obstacle_polys = [ob.polygon().vertices for ob in scenario.obstacles]
        self.evidence = EvidenceGrid(None, self.p.resolution_m, (0.0, 0.0),
                                     confirm_s=self.p.confirm_s)
        self.intersections = find_intersections(net) if scenario.geo is None else []
        self._intersection_of = {w: x for x in self.intersections for w in x.stops}
        self.car_clock: dict = {}        # scripted car -> when its script started
        self._wp_index: dict = {}
        self._chain_cache: dict = {}
        self._exit_taken = None          # the exit Boss took last (for blockage reports)
        self.proceed_from = None         # (lane, stop waypoint) Boss last proceeded from
        self.zone = None                 # the zone manoeuvre under way (sim.zone)
        self.station_now = None
        self.checkpoints_reached: list = []
        self._lattice = None
        self._lead_id = None             # the track that was the lead vehicle last cycle
        # Boss
        lane = self.lanes[scenario.start_lane]
        x, y, th = (float(v) for v in lane.pose_at(scenario.start_station))
        self.ego = EgoState(x, y, th, 0.0, 0.0)
        self.lane_id = scenario.start_lane
        self.route_s = 0.0
        self.time = 0.0
        self.k = 0
        self.log: list = []
        self.route: list = []
        self.status = "OK"
        self.prev_offset = None
        self.prev_lane_goal = None
        self.reported: set = set()
        self.pending_events: list = []
        self.passed_stop: set = set()
        self.committed = None          # [key, poses (n, 4), index, KeptPlan or None] of a
                                       # lattice manoeuvre (sim.lattice_repair)
        self.done = False
        self.reason = ""
        self._settled = True
        self.blocked_spans: dict = {}     # lane -> [(s0, s1)] seen blocked by the world model
        self._blocking: dict = {}         # obstacle -> the lanes it blocks (static)
        self._lane_car_paths: dict = {}   # scripted lane car -> its centre-line
        self.uturn_target = None          # the lane a K-turn under way ends in

    # ------------------------------------------------------------------ mission
    def _reach_checkpoint(self, cp: str, events, how: str = "") -> None:
        """Tell the mission planner Boss reached checkpoint waypoint ``cp``; log it."""
        cid = self.planner.checkpoints[self.planner.k]
        self.planner.arrive(cp)
        self.checkpoints_reached.append((cid, cp, self.time))
        events.append(f"checkpoint {cid} reached ({cp}{how}): value function recomputed")

    def _mission(self, s: float, events, failures) -> str:
        cp_done = False
        if not self.planner.done:
            cp = self.planner.checkpoint_node(self.planner.k)
            lane = self.net.graph.nodes[cp]["lane"]
            if self.zone is not None and lane == self.zone.spot:
                # a spot's checkpoint: reached when Boss stands parked in the spot
                if self.executive.state == State.PARK and self._manoeuvre_done():
                    self._reach_checkpoint(cp, events, f", parked in spot {lane}")
                    cp_done = True
            elif lane == self.lane_id and self.zone is None:
                i = [w.id for w in self.net.lanes[lane].waypoints].index(cp)
                front = s + self.vehicle.length_m - self.vehicle.rear_overhang_m
                if front >= self.lanes[lane].s[i]:
                    self._reach_checkpoint(cp, events)
                    cp_done = True
        if self.planner.done:
            if cp_done:
                events.append("mission complete")
            return self._next_node(s) if self.zone is None else self._zone_node()
        node = self._next_node(s) if self.zone is None else self._zone_node()
        # Boss may stand before a blockage whose edge ends at the next waypoint: routing
        # from that waypoint would start past the blockage and never see it (nor offer the
        # U-turn), so then route from the edge's start, behind Boss.
        # (Not once Boss is past every blockage the world model saw in its lane: after a
        # U-turn into a lane the same barrier blocks, the edge's start lies behind it.)
        edge = self._edge(node)
        spans = self.blocked_spans.get(self.lane_id)
        before = spans is None or any(s1 >= s for _, s1 in spans)
        start = edge[0] if edge is not None and tuple(edge) in self.reported and before \
            else node
        try:
            r = self.planner.route(start, self.time)
        except Exception as err:       # a bug in a layer must not stop the car silently
            failures.append(("mission", f"{type(err).__name__}: {err}"))
            return node
        if r.success:
            self.route = list(r.path)
        else:
            failures.append(("mission", r.reason + "; keeping the last route"))
        return node

    def _preferred_lane(self, node: str):
        if not self.route:
            return None, False
        i = self.route.index(node) if node in self.route else 0
        dist = 0.0
        G = self.planner.graph
        for a, b in zip(self.route[i:], self.route[i + 1:]):
            kind = G.edges[a, b]["kind"]
            if kind == "lane_change":
                return self._lane_index(self.net.graph.nodes[b]["lane"]), False
            if kind == "uturn" and a == self.route[i]:
                if not self.planner.done and a == self.planner.checkpoint_node(self.planner.k):
                    return None, False     # the checkpoint first, then turn around
                return None, True
            dist += G.edges[a, b]["length"]
            if dist > self.p.pref_lookahead_m:
                break
        return None, False

    # ------------------------------------------------------------------ observation
    def _observation(self, s, node, tracks, events) -> Observation:
        ex = self.executive
        chain, _ = self._chain(self.lane_id)
        vp = self.vehicle
        front_off = vp.length_m - vp.rear_overhang_m
        # lead vehicle: a track ahead in Boss's lane, driving the same way (within 45 deg;
        # last cycle's lead keeps the role while it is not driving towards Boss: a track's
        # heading is its filtered velocity's, and one noisy update can turn it by 60 deg).
        # What Boss keeps its distance to is conservative [edu]: the gap less the tracker's
        # position uncertainty (2 sigma), the speed along the lane (the heading's error
        # only lowers it).
        lead, lead_id = None, None
        margin = 2 * self.p.tracker.sigma_m if self.p.perception == "tracker" else 0.0
        for tr in tracks:
            ts, td = chain.project(tr.pose[0], tr.pose[1])
            turn = abs(_wrap(tr.pose[2] - float(chain.heading_at(ts))))
            same = turn < math.pi / 4 or (tr.id == self._lead_id and turn < math.pi / 2)
            if same and abs(td) < self.W / 2 and ts > s:
                gap = ts - tr.length / 2 - (s + front_off) - margin
                if lead is None or gap < lead.gap:
                    lead = LeadVehicle(gap=gap, speed=tr.speed * math.cos(turn),
                                       queued=False)
                    lead_id = tr.id
        self._lead_id = lead_id
        # stop line and intersection
        stop_d, view = None, None
        sp = self._stop_point(self.lane_id) if self.zone is None else None
        intersection_state = ex.state.context == "INTERSECTION"
        if sp is not None and s <= sp + 1.0:
            stop_d = sp - s
        if stop_d is not None or intersection_state:
            view = (self._intersection_view(tracks) if self.sc.geo is not None
                    else self._rndf_intersection_view(tracks))
        pref, u_turn = self._preferred_lane(node)
        if ex.state != State.LANE_CHANGE and not self._settled:
            pref = None                        # one manoeuvre at a time
        pref_id = self._lane_of_index(pref)
        if pref_id is not None and pref_id != self.lane_id:
            # [edu] the world model knows where the target lane is blocked: do not ask
            # for a change that would end in the blockage (design choices §7.4, "blocked point")
            s_t, _ = self.lanes[pref_id].project(self.ego.x, self.ego.y)
            reach = s_t + max(self.ego.v * self.executive.lane_change_params.T_lc, 20.0) + 10
            if any(b1 >= s_t - 5.0 and b0 <= reach
                   for b0, b1 in self.blocked_spans.get(pref_id, [])):
                pref = None
        adjacent = ()
        pref_id = self._lane_of_index(pref)
        if pref_id is not None and pref_id != self.lane_id:
            tl = self.lanes[pref_id]
            s_me, _ = tl.project(self.ego.x, self.ego.y)
            adjacent = tuple(TrackInLane(self.route_s + tl.project(*tr.pose[:2])[0] - s_me,
                                         tr.speed, tr.length, tr.id)
                             for tr in tracks if abs(tl.project(*tr.pose[:2])[1]) < self.W / 2)
        pass_lane = None
        if pref is None and lead is not None and ex.state.context == "ROAD":
            pass_lane = self._pass_lane(s)
            if pass_lane is not None:
                tl = self.lanes[pass_lane]
                s_me, _ = tl.project(self.ego.x, self.ego.y)
                adjacent = tuple(TrackInLane(self.route_s + tl.project(*tr.pose[:2])[0] -
                                             s_me, tr.speed, tr.length, tr.id)
                                 for tr in tracks
                                 if abs(tl.project(*tr.pose[:2])[1]) < self.W / 2)
                pass_lane = self._lane_index(pass_lane)
        deadline = max(self._lane_end_s(self.lane_id) - s, 0.0)
        goal_reached = False
        if ex.state == State.PROCEED and self.proceed_from is not None:
            lane0, wp0 = self.proceed_from
            goal_reached = ((self.lane_id != lane0 and s >= vp.rear_overhang_m) or
                            (self.lane_id == lane0 and s >= self._wp_station(wp0) +
                             self._crossing_distance(wp0)))
        elif ex.state == State.PROCEED:
            goal_reached = s >= vp.rear_overhang_m
        elif self._manoeuvre_done():
            # the end of a lattice manoeuvre (also backing up): the executive drives on but
            # keeps its recovery level; only 10 m of progress along the route resets it
            goal_reached = True
        seg = self.net.lanes[self.lane_id].segment
        limit = self.sc.mission.speed_limits.get(seg)
        return Observation(time=self.time, ego_speed=self.ego.v, route_s=self.route_s,
                           edge=self._edge(node), lane=self._lane_index(self.lane_id),
                           speed_limit=limit.max_mps if limit else 10.0, lead=lead,
                           stop_line_distance=stop_d, intersection=view,
                           preferred_lane=pref, adjacent_tracks=adjacent,
                           merge_deadline=deadline, u_turn=u_turn,
                           zone_ahead=self.zone is None and self._zone_ahead(s),
                           zone_has_spot=self._zone_has_spot(), pass_lane=pass_lane,
                           planner_status="BLOCKED" if self.status == "BLOCKED" else
                           ("SLOW" if self.status == "SLOW" else "OK"),
                           goal_reached=goal_reached)

    def _intersection_view(self, tracks) -> IntersectionView:
        geo, (cx, cy) = self.sc.geo, self.sc.center
        lines = {}
        for lid in sorted(self.net.lanes):
            if self.net.lanes[lid].waypoints[-1].id in self.net.stops:
                d = np.round(self._direction(lid)).astype(int)
                lines[lid] = APPROACH_OF[(int(d[0]), int(d[1]))]
        shift = np.array([cx, cy])
        polys = {a: np.array(geo.polygon(a)) + shift for a in lines.values()}
        box = np.array(geo.intersection()) + shift
        seen = []
        for tr in tracks:
            fp = tr.footprint()
            line = next((a for a, poly in polys.items() if polygons_overlap(fp, poly)), None)
            inside = polygons_overlap(fp, box)
            if line is not None or inside:
                seen.append(IntersectionTrack(tr.id, line, inside, tr.speed))
        return IntersectionView(tuple(sorted(lines.values())), lines.get(self.lane_id, "S"),
                                tuple(seen), crossing_distance=2 * self.W + 5.1)

    def _rndf_intersection_view(self, tracks) -> IntersectionView | None:
        """The intersection of Boss's stop line (or the one it proceeds from), read from
        the RNDF (:mod:`boss_tutorial.sim.intersections`), with the tracks in its
        waiting areas and its box."""
        wp = self._stop_wp(self.lane_id)
        if self.executive.state in (State.PROCEED,) and self.proceed_from is not None:
            wp = self.proceed_from[1]
        x = self._intersection_of.get(wp)
        if x is None:
            return None
        seen = []
        for tr in tracks:
            fp = tr.footprint()
            line = next((w for w, poly in x.areas.items() if polygons_overlap(fp, poly)),
                        None)
            inside = polygons_overlap(fp, x.box)
            if line is not None or inside:
                seen.append(IntersectionTrack(tr.id, line, inside, tr.speed))
        return IntersectionView(x.stops, wp, tuple(seen),
                                crossing_distance=self._crossing_distance(wp))

    def _crossing_distance(self, wp: str) -> float:
        """How far Boss drives from stop waypoint ``wp`` until it has crossed: to the
        route's next waypoint after it, plus a car length."""
        nxt = None
        if wp in self.route:
            i = self.route.index(wp)
            nxt = self.route[i + 1] if i + 1 < len(self.route) else None
        elif self.route and self.planner.graph.has_edge(wp, self.route[0]):
            nxt = self.route[0]
        d = math.dist(self.net.xy(wp), self.net.xy(nxt)) if nxt else 2 * self.W
        return min(d, 30.0) + self.vehicle.length_m

    def _manoeuvre_done(self) -> bool:
        """The lattice manoeuvre under way has reached its last pose."""
        return self.committed is not None and self.committed[2] >= len(self.committed[1]) - 1

    def _zone_has_spot(self) -> bool:
        if self.zone is not None:
            return self.zone.spot is not None
        ex = self._zone_entry()
        visit = self._plan_visit(ex[1]) if ex is not None else None
        return visit is not None and visit.spot is not None

    def _pass_lane(self, s: float):
        """A lane Boss may pass a slower lead car in: the adjacent lane of its segment
        that runs the same way, with room left on both lanes to pass and come back
        (``pass_room_m``), and no blockage seen in it."""
        me = self.net.lanes[self.lane_id]
        room = self.p.pass_room_m
        if self._lane_end_s(self.lane_id) - s < room:
            return None
        for lid in self._segment_lanes(self.lane_id):
            other = self.net.lanes[lid]
            if abs(other.number - me.number) != 1 or not self._same_direction(lid,
                                                                              self.lane_id):
                continue
            s_t, d_t = self.lanes[lid].project(self.ego.x, self.ego.y)
            if self.lanes[lid].length - s_t < room or abs(d_t) > 2.5 * self.W:
                continue
            if self.blocked_spans.get(lid):
                continue
            return lid
        return None

    # ------------------------------------------------------------------ one cycle
    def step(self) -> CycleRecord:
        """Run one cycle and append its record to :attr:`log`."""
        events, failures = list(self.pending_events), []
        self.pending_events = []
        t = self.time
        ego0 = (self.ego.x, self.ego.y, self.ego.theta, self.ego.kappa, self.ego.v)
        # world
        self._triggers(t, events)
        tracks, truth = self._perceive(t)
        predictions = [predict(tr, 6.0, 0.5) for tr in tracks]
        visible = self._visible()
        if self.p.perception == "perfect":
            self._detect_blockages(visible, events)
        else:
            self._sense_static(events)
        costmap = self._costmap_window(visible)
        # localisation + mission
        s, d = self._localise(events) if self.zone is None else self._zone_station()
        self.station_now = s
        self._settled = (abs(d) <= self.p.settle_m and abs(_wrap(
            self.ego.theta - float(self.lanes[self.lane_id].heading_at(max(s, 0.0))))) < 0.1)
        if self.k == 0:
            r0 = self.planner.route(self._next_node(s), t)
            events.insert(0, f"start on lane {self.lane_id}, route through "
                          f"{len(self.planner.checkpoints)} checkpoint(s)"
                          if r0.success else f"start: {r0.reason}")
        node = self._mission(s, events, failures)
        # behavior
        obs = self._observation(s, node, tracks, events)
        n_before = len(self.executive.log)
        try:
            action = self.executive.tick(obs)
        except Exception as err:
            failures.append(("behavior", f"{type(err).__name__}: {err}"))
            action = Action(t, self.executive.state, Goal("lane", obs.lane, obs.route_s,
                                                          "stand-in: stop"), 0.0, "on_road",
                            reason="executive failed: stop")
        for _, a, b, why in self.executive.log[n_before:]:
            events.append(f"behavior: {a} -> {b} ({why})")
        if action.state == State.PROCEED and self.executive.log[n_before:]:
            wp = self._stop_wp(self.lane_id)
            if wp is not None:
                self.passed_stop.add(wp)
                self.proceed_from = (self.lane_id, wp)
        for _, a, b, _why in self.executive.log[n_before:]:
            self._zone_events(str(a), str(b), events)
        pending = self.pending_events
        events += pending
        self.pending_events = []
        # motion
        kind, status, why, _, result = self._motion(action, s, tracks, costmap, failures,
                                                    events)
        if status == "BLOCKED" and (not self.log or self.log[-1].status != "BLOCKED"):
            failures.append(("motion", f"{kind} planner BLOCKED: {why}"))
        self.status = status
        # vehicle
        path = self._advance(kind, result, action.speed_cap)
        # a sanity check of the whole loop: Boss must never touch anything
        fp = self.ego_footprint()
        for i in visible:
            if polygons_overlap(fp, self.obstacle_polys[i]):
                events.append(f"COLLISION with obstacle {i}")
        for tr in self._cars(t + self.p.dt):
            if polygons_overlap(fp, tr.footprint()):
                events.append(f"COLLISION with car {tr.id}")
        rec = CycleRecord(self.k, t, ego0, self.lane_id, s, obs.route_s, node,
                          list(self.route), obs, action, str(action.state.value), kind,
                          status, why, path, result, tracks, predictions, visible, events,
                          failures, truth, tuple(map(float, costmap.origin)),
                          tuple(costmap.cost.shape), float(costmap.resolution))
        self.log.append(rec)
        self.k += 1
        self.time = round((self.k) * self.p.dt, 9)
        if self.planner.done:
            self.done, self.reason = True, "mission complete"
        return rec


def run_stack(scenario: Scenario | None = None, *, t_max: float = 90.0,
              params: StackParams | None = None) -> StackRun:
    """Run the stack on ``scenario`` until the mission is complete or ``t_max`` seconds.

    Parameters
    ----------
    scenario : Scenario, optional
        Default :func:`small_scenario`.
    t_max : float
        Simulated seconds at most (the run never hangs).
    params : StackParams, optional

    Returns
    -------
    StackRun

    Raises
    ------
    ValueError
        For a non-positive ``t_max``.
    """
    if not (isinstance(t_max, (int, float)) and math.isfinite(t_max) and t_max > 0):
        raise ValueError(f"t_max must be a positive number of seconds, got {t_max!r}")
    stack = Stack(scenario or small_scenario(), params)
    while not stack.done and stack.time < t_max - 1e-9:
        stack.step()
    reason = stack.reason or f"time limit {t_max:g} s reached"
    if stack.log and not stack.done:
        stack.log[-1].events.append(f"stopped: {reason}")
    clock = {car.track_id: stack.car_clock.get(car.track_id, 0.0 if car.trigger is None
                                               else None)
             for car in stack.sc.lane_cars}
    return StackRun(stack.sc, stack.log, stack.planner, stack.executive, stack.done, reason,
                    stack.p.dt, list(stack.checkpoints_reached), clock)
