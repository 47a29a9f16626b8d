"""From the executive's action to Boss's motion: the stack's motion and vehicle glue [edu].

:class:`MotionGlue` is the part of :class:`~boss_tutorial.sim.stack.Stack` that turns an
:class:`~boss_tutorial.behavior.executive.Action` into a planner call (the on-road planner
along the goal lane's centre-line, the lattice planner for recovery goals, the K-turn for a
U-turn, and the lattice planner's turned-round goals when the K-turn has no room) and
moves Boss along the chosen trajectory for one cycle.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from ..behavior.executive import Action
from ..motion import onroad
from ..motion.lattice import car_lattice, plan_parking, recovery_goals
from ..motion.onroad import EgoState
from ..motion.velocity import SpeedLimits
from ..search.costs import COST_SCALE
from .lattice_repair import KeptPlan
from .localise import _wrap
from .roadmap import round_corners


def corner_speed(lane, s_from: float, limits: SpeedLimits | None = None,
                 reach_m: float = 60.0) -> float:
    """The fastest speed at station ``s_from`` of ``lane`` from which Boss can slow, at
    the comfortable braking rate, to the curve speed of every corner of the polyline
    within ``reach_m`` ahead [edu].

    An RNDF lane is a polyline: its corners are the road's curves, seen only as a turn
    of its heading between sparse waypoints. A corner that turns by ``theta`` between
    segments ``l1`` and ``l2`` long is driven as an arc tangent to both at half the
    shorter one from the corner, of radius ``R = min(l1, l2) / 2 / tan(theta / 2)``, at
    ``sqrt(a_lat R)``. The on-road planner's velocity profile covers only its look-ahead
    (some 20 m); without this cap Boss reaches a sharp turn too fast to brake along its
    trajectories and finds none feasible.

    Examples
    --------
    >>> from boss_tutorial.world.tracks import Lane
    >>> lane = Lane([(0.0, 0.0), (40.0, 0.0), (40.0, 40.0)])   # a right angle at 40 m
    >>> round(corner_speed(lane, 40.0 - 20.0 / math.tan(math.pi / 4)), 2)   # at the arc
    6.32
    >>> corner_speed(Lane([(0.0, 0.0), (100.0, 0.0)]), 0.0)
    inf
    """
    limits = SpeedLimits() if limits is None else limits
    pts, st = lane.points, lane.s
    v = math.inf
    for i in range(1, len(pts) - 1):
        d = st[i] - s_from
        if d > reach_m:
            break
        u, w = pts[i] - pts[i - 1], pts[i + 1] - pts[i]
        lu, lw = st[i] - st[i - 1], st[i + 1] - st[i]
        turn = abs(math.atan2(u[0] * w[1] - u[1] * w[0], float(u @ w)))
        a = min(lu, lw) / 2                     # tangent length of the arc
        if turn < 1e-3 or d + a < 0:
            continue                            # straight on, or behind Boss
        R = a / math.tan(turn / 2)
        v_arc = math.sqrt(limits.a_lat_max_mps2 * R)
        v = min(v, math.sqrt(v_arc ** 2 + 2 * limits.a_brake_mps2 * max(d - a, 0.0)))
    return v


def _stretch(lane, s0: float, s1: float):
    """The part of ``lane`` between stations ``s0`` and ``s1`` (clipped to the lane)."""
    from ..world.tracks import Lane
    s0, s1 = max(s0, 0.0), min(s1, lane.length)
    if s1 - s0 < 1.0:
        return lane
    inner = [p for p, s in zip(lane.points, lane.s) if s0 + 0.05 < s < s1 - 0.05]
    a, b = lane.position_at(s0), lane.position_at(s1)
    pts = [(float(a[0]), float(a[1]))] + inner + [(float(b[0]), float(b[1]))]
    return Lane(np.array(pts), lane_id=lane.lane_id)


#: Where the U_TURN recovery levels put their turned-round goals: stations along the
#: opposite lane from the point abeam of Boss (m; positive: on in that lane's direction,
#: where Boss drives once turned round), in order of preference [edu]. Levels 1 and 2 leave
#: out a goal that faces a blockage the world model saw in that lane; level 3 (the relaxed
#: level) tries both rows, blockages or not.
TURN_STATIONS = {1: (0.0, 5.0, -5.0), 2: (10.0, -10.0, 15.0, -15.0)}


class MotionGlue:
    """Motion and vehicle (a part of the stack; see the module)."""

    # ------------------------------------------------------------------ motion
    def _limits(self, cap: float) -> SpeedLimits:
        return SpeedLimits(v_max_mps=max(cap, 0.1))

    def _motion(self, action: Action, s: float, tracks, costmap, failures, events=None):
        """Turn the action into a trajectory: (kind, status, reason, poses (n, 4), speeds,
        result). What motion did that a replay should show goes to ``events``."""
        goal = action.goal
        ego = self.ego
        if action.speed_cap <= 1e-9 and ego.v < 0.1:
            return "hold", "HOLD", "speed cap 0: stand still", None, None
        sp = self._stop_point(self.lane_id)
        if (goal.kind == "stop_line" and sp is not None and sp - s <= 0.5 and ego.v < 0.5):
            return "hold", "HOLD", f"at the stop point ({sp - s:+.2f} m)", None, None
        if goal.kind == "u_turn" and self.committed is None and ego.v > 0.5:
            # a K-turn starts from a standstill: brake in the lane first
            return self._brake(s, tracks, costmap, failures)
        if action.planner == "lattice" or goal.kind == "u_turn":
            return self._lattice_motion(action, s, costmap, failures,
                                        [] if events is None else events)
        self.committed = None
        lane_id = self.lane_id
        params = self.onroad_params
        if goal.kind in ("lane", "recovery") and goal.lane is not None:
            target = self._lane_of_index(goal.lane)
            if target is None or not self._same_direction(target, self.lane_id):
                return ("on_road", "BLOCKED", f"no same-direction lane with index {goal.lane} "
                        f"in segment {self.net.lanes[self.lane_id].segment}", None, None)
            lane_id = target
        if goal.kind == "recovery":
            half = self.W / 2 + 1.5
            params = replace(params, offsets_m=tuple(np.arange(-half, half + 1e-9, 0.5)))
        lane, end_s = self._chain(lane_id)
        s_on, _ = lane.project(ego.x, ego.y)
        vp = self.vehicle
        stop_at = None
        if goal.kind == "stop_line" and sp is not None:
            stop_at = sp
        elif self._dead_end(lane_id):
            # [edu] the road ends: stop with the front bumper 0.5 m before its end
            stop_at = lane.length - (vp.length_m - vp.rear_overhang_m) - 0.5
        if stop_at is not None and stop_at - s_on < params.L_max_m:
            lane = self._truncate(lane, stop_at)
        else:
            stop_at = None
        adjacent = ()
        if lane_id != self.lane_id:
            adjacent = (round_corners(self._chain(self.lane_id)[0]),)
        prev = self.prev_offset if self.prev_lane_goal == lane_id else None
        # the speed into the corners ahead (the turn of an exit, a polyline corner)
        cap = min(action.speed_cap, max(corner_speed(lane, s_on), 1.0))
        # the planner's reference line: the stretch about Boss (a lane that loops, as Main
        # Circle does, passes the same place twice), its corners rounded
        to_end = None if stop_at is None else lane.length - stop_at  # (before the chain ends)
        lane = round_corners(_stretch(lane, s_on - 20.0, s_on + params.L_max_m + 40.0))
        if to_end is not None:
            # the stop is that far before the stretch's end too (the chain ends within
            # it): at a stop line and a dead end, the front bumper 0.5 m before the end
            stop_at = max(lane.length - to_end, 0.0)
        try:
            res = onroad.plan(ego, lane, costmap, tracks, adjacent=adjacent,
                              limits=self._limits(cap), params=params,
                              weights=self.p.weights,
                              previous_offset_m=prev, vehicle=self.vehicle,
                              stop_station_m=stop_at)  # every profile stops there
        except Exception as err:
            failures.append(("motion", f"on-road planner: {type(err).__name__}: {err}"))
            return "on_road", "BLOCKED", f"on-road planner failed: {err}", None, None
        self.prev_offset, self.prev_lane_goal = res.chosen.d_goal_m, lane_id
        return "on_road", res.status, res.reason, None, res

    def _brake(self, s: float, tracks, costmap, failures):
        """Come to a stop in the current lane (the on-road planner with a 0.1 m/s cap)."""
        lane, _ = self._chain(self.lane_id)
        s_on, _ = lane.project(self.ego.x, self.ego.y)
        lane = round_corners(_stretch(lane, s_on - 20.0, s_on + 60.0))
        try:
            res = onroad.plan(self.ego, lane, costmap, tracks, limits=self._limits(0.0),
                              params=self.onroad_params, weights=self.p.weights,
                              vehicle=self.vehicle)
        except Exception as err:
            failures.append(("motion", f"on-road planner: {type(err).__name__}: {err}"))
            return "on_road", "BLOCKED", f"on-road planner failed: {err}", None, None
        # BLOCKED here means the lane ahead is closed (the barrier that asks for the
        # U-turn): its result stops before the conflict, which is what braking is for
        status = "SLOW" if res.status == "BLOCKED" else res.status
        return "on_road", status, "braking before the K-turn: " + res.reason, None, res

    def _opposite_lane(self):
        """The first lane of Boss's segment that runs the other way (or None)."""
        opp = [lid for lid in self._segment_lanes(self.lane_id)
               if not self._same_direction(lid, self.lane_id)]
        return opp[0] if opp else None

    def _turned_round_goals(self, lane_id: str, level: int) -> list:
        """Goals that leave Boss turned round [edu]: poses on the centre-line of the
        opposite lane ``lane_id``, facing along it, at the stations of
        :data:`TURN_STATIONS` for U_TURN recovery ``level`` about the point abeam of Boss.

        The lattice planner, with its reverse primitives, finds the multi-point turn to
        one of them where the K-turn's fixed geometry
        (:func:`~boss_tutorial.motion.onroad.plan_uturn`) found none: Boss treated a
        U-turn as a manoeuvre in a temporary zone planned on its lattice (Likhachev &
        Ferguson 2009). Goals off the lane's ends are left out, and at levels 1 and 2 so
        are goals with a blockage the world model saw (``blocked_spans``) at or ahead of
        them in the lane: turned round there, Boss would face it (say, the parked car
        that left the K-turn no room). The course's road map has no DANGEROUS cells (road
        or lethal), so level 3 plans every goal of levels 1 and 2, from wherever Boss
        stands then.

        Examples
        --------
        >>> from boss_tutorial.sim.scenario import blocked_road_scenario
        >>> from boss_tutorial.sim.stack import Stack
        >>> stack = Stack(blocked_road_scenario())     # Boss at y = -45 m, heading north
        >>> [(round(y, 1), round(th, 2)) for _, y, th in stack._turned_round_goals("1.2", 1)]
        [(-45.0, -1.57), (-40.0, -1.57)]

        (Boss stands at the south end of the road: 5 m on along lane 1.2 is past its end.)
        """
        lane = self.lanes[lane_id]
        s0, _ = lane.project(self.ego.x, self.ego.y)
        rows = TURN_STATIONS.get(level) or TURN_STATIONS[1] + TURN_STATIONS[2]
        seen = self.blocked_spans.get(lane_id, []) if level in TURN_STATIONS else []
        return [tuple(float(v) for v in lane.pose_at(s0 + ds)) for ds in rows
                if 0.0 <= s0 + ds <= lane.length
                and not any(s1 >= s0 + ds for _, s1 in seen)]

    def _turn_costmap(self):
        """The cost map a lattice U-turn plans in: the window centred on Boss [edu].

        A turn goes back as far as it goes on: with a blockage beside or just behind
        Boss, the turned-round goals clear of it lie 10-15 m behind him, where the
        on-road planner's window (``window_behind_m``, 15 m) leaves the lattice no room
        to reach them (AD* found no path, and the relaxed level turned Boss round to
        face the blockage).

        Examples
        --------
        >>> from boss_tutorial.sim.scenario import blocked_road_scenario
        >>> from boss_tutorial.sim.stack import Stack
        >>> stack = Stack(blocked_road_scenario())     # Boss at y = -45 m, heading north
        >>> cm = stack._turn_costmap()
        >>> round(cm.origin[1] - stack.ego.y), round(cm.origin[1] + cm.height * cm.resolution
        ...                                          - stack.ego.y)
        (-40, 40)
        """
        return self._costmap_window(self._visible(), behind_m=self.p.window_m / 2)

    def _lattice_goal(self, action: Action, s: float):
        """A goal for a lattice action (a pose, a list of poses, ``("uturn", lane)`` for
        a K-turn or ``("turn", lane, poses)`` for turned-round lattice goals), and why
        there is none."""
        ego = self.ego
        rec = action.recovery
        if action.goal.kind in ("zone_pose", "parking_spot", "zone_exit"):
            return self._zone_goal(action)
        if action.goal.kind == "u_turn" or (rec is not None and (
                rec.spec.name == "U-turn" or rec.context == "U_TURN")):
            opp = self._opposite_lane()
            if opp is None:
                return None, "no opposite-direction lane to turn into"
            if rec is not None and rec.context == "U_TURN":   # the K-turn failed
                return ("turn", opp, self._turned_round_goals(opp, rec.level)), ""
            return ("uturn", opp), ""
        if rec is not None and rec.spec.offset is not None and rec.spec.offset < 0:
            c, sn = math.cos(ego.theta), math.sin(ego.theta)
            d = -rec.spec.offset
            return (ego.x - d * c, ego.y - d * sn, ego.theta), ""
        level = 1 if rec is None else min(rec.level - 5, 3) if rec.level > 5 else 1
        goals = recovery_goals(ego.pose, max(level, 1), ahead_m=15.0)
        return goals, ""

    def _lattice_motion(self, action: Action, s: float, costmap, failures, events):
        key = (action.state, action.goal.description,
               action.recovery.attempt if action.recovery else 0)
        if self.committed is not None and self.committed[0] == key:
            kept = self.committed[3]
            if kept is None:                  # a K-turn, or a plan of no move
                return "lattice", "OK", "following the lattice plan", None, None
            # the rest of the path against this cycle's world model; AD* repairs it
            # if something now stands on it (sim.lattice_repair)
            budget = self.p.lattice_expansions if self.uturn_target is None else \
                self.p.turn_expansions            # a lattice U-turn under way
            check = kept.follow(self._map_like(kept.graph), self.committed[2],
                                self.ego.pose, max_expansions=budget)
            if check.status == "free":
                return "lattice", "OK", "following the lattice plan", None, None
            events.append(check.event())
            if check.status == "repaired":
                self.committed[1:3] = [kept.poses, 0]
                return ("lattice", "OK", f"lattice plan repaired by AD*, "
                        f"{check.result.cost / COST_SCALE:.1f} s", None, None)
            # no repair within the budget: a fresh plan from here, as for a new goal
        goal, why = self._lattice_goal(action, s)
        if goal is None:
            self.committed = None
            return "lattice", "BLOCKED", why, None, None
        if action.goal.kind in ("zone_pose", "parking_spot", "zone_exit") and \
                math.dist(goal[:2], self.ego.pose[:2]) < 0.75 and \
                abs(_wrap(goal[2] - self.ego.theta)) < 0.2:
            # already there (a spot right at the zone's entry): a plan of no move
            self.committed = [key, np.array([[*self.ego.pose, 1.0]] * 2), 1, None]
            return "lattice", "OK", "at the zone goal already", None, None
        if isinstance(goal, tuple) and goal and goal[0] == "uturn":
            done, why = self._k_turn(key, goal[1], costmap, failures)
            if done or action.recovery is None:
                # the U_TURN state: a failed K-turn is BLOCKED, and the executive's U_TURN
                # recovery levels give the lattice turned-round goals
                return "uturn", "OK" if done else "BLOCKED", why, None, None
            # ROAD recovery level 6: the K-turn first (cheaper), then the lattice
            events.append(f"K-turn BLOCKED ({why}): the lattice plans the U-turn")
            goal = ("turn", goal[1], self._turned_round_goals(goal[1], 1))
        turn_into = None
        if isinstance(goal, tuple) and goal and goal[0] == "turn":
            turn_into, goal = goal[1], goal[2]
            if not goal:
                self.committed = None
                return ("lattice", "BLOCKED", f"no turned-round goal in lane {turn_into} "
                        "clear of the blockages seen", None, None)
        goals = goal if isinstance(goal, list) else [goal]
        if turn_into is not None:
            costmap = self._turn_costmap()
        if self._lattice is None:
            self._lattice = car_lattice(self.p.resolution_m)
        reasons = []
        budget = self.p.lattice_expansions if turn_into is None else self.p.turn_expansions
        for g in goals:
            try:
                plan = plan_parking(costmap, self.ego.pose, g, lattice=self._lattice,
                                    obstacles=costmap, max_expansions=budget)
            except ValueError as err:
                reasons.append(f"goal ({g[0]:.1f}, {g[1]:.1f}): {err}")
                continue
            if plan.result.success and len(plan.poses) > 1:
                self.committed = [key, plan.poses, 0, KeptPlan(plan)]
                if turn_into is not None:
                    # localisation puts Boss in that lane once it heads along it
                    self.uturn_target = turn_into
                    n_rev = int(np.sum(np.diff(plan.poses[:, 3]) != 0))
                    events.append(f"U-turn on the lattice into lane {turn_into}: "
                                  f"{n_rev} changes of direction, "
                                  f"{plan.result.expansions} expansions")
                return ("lattice", "OK", f"lattice plan {plan.result.status}, "
                        f"{plan.cost_seconds:.1f} s, eps {plan.result.epsilon:g}", None, None)
            reasons.append(f"goal ({g[0]:.1f}, {g[1]:.1f}): {plan.result.status} "
                           f"({plan.result.reason})")
        self.committed = None
        failures.append(("motion", "lattice planner: " + "; ".join(reasons)))
        return "lattice", "BLOCKED", "lattice planner found no path", None, None

    def _k_turn(self, key, opposite: str, costmap, failures) -> tuple:
        """Plan the K-turn into lane ``opposite`` and commit to it: ``(done, reason)``."""
        try:
            u = onroad.plan_uturn(self.ego, self.lanes[self.lane_id], self.lanes[opposite],
                                  costmap, vehicle=self.vehicle)
        except Exception as err:
            failures.append(("motion", f"K-turn: {type(err).__name__}: {err}"))
            return False, f"K-turn failed: {err}"
        if u.status != "OK":
            self.committed = None
            return False, u.reason
        poses = np.vstack([np.column_stack([lg.poses(), np.full(len(lg.poses()),
                                                                  lg.direction)])
                           for lg in u.legs])
        self.committed = [key, poses, 0, None]
        self.uturn_target = opposite
        return True, u.reason

    # ------------------------------------------------------------------ vehicle
    def _advance(self, kind, result, speed_cap) -> np.ndarray:
        """Move Boss for dt along what motion chose; return the chosen path (n, 3)."""
        dt = self.p.dt
        ego = self.ego
        if kind == "hold" or (result is None and self.committed is None):
            self.ego = EgoState(ego.x, ego.y, ego.theta, ego.kappa, 0.0)
            return np.array([ego.pose])
        if result is not None:
            c = result.chosen
            tr = c.trajectory
            prof = c.profile
            t = c.t_s
            x = np.interp(dt, t, c.poses[:, 0])
            y = np.interp(dt, t, c.poses[:, 1])
            th = c.poses[:, 2]
            k = int(np.clip(np.searchsorted(t, dt) - 1, 0, len(t) - 2))
            u = (dt - t[k]) / (t[k + 1] - t[k])
            theta = float(_wrap(th[k] + u * _wrap(th[k + 1] - th[k])))
            T = prof.total_time_s
            s_now, v = prof.at_time(min(dt, T)) if prof.length_m > 0 else (0.0, 0.0)
            if dt > T and prof.v_final_mps > 0:
                v = prof.v_final_mps
            kappa = float(np.interp(min(float(s_now), tr.length_m), tr.s_m, tr.kappa_per_m))
            step = math.hypot(x - ego.x, y - ego.y)
            self.route_s += step
            self.ego = EgoState(float(x), float(y), theta, kappa, max(float(v), 0.0))
            return np.column_stack([tr.x_m, tr.y_m, tr.theta_rad])
        key, poses, i = self.committed[:3]
        v = max(min(speed_cap, 2.0), 0.5)
        seg = np.hypot(*np.diff(poses[:, :2], axis=0).T)
        budget = v * dt
        start = i
        while i < len(poses) - 1 and budget > 0:
            budget -= seg[i]
            i += 1
        moved = float(np.sum(seg[start:i])) if i > start else 0.0
        sign = poses[i, 3] if i < len(poses) else 1.0
        self.route_s += moved * (1.0 if sign > 0 else -1.0)
        x, y, th = poses[i, :3]
        self.committed[2] = i
        done = i >= len(poses) - 1
        self.ego = EgoState(float(x), float(y), float(_wrap(th)), 0.0, 0.0 if done else v)
        return poses[:, :3]
