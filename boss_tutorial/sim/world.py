"""The world model of the stack: scripted cars, perception, the local cost map [edu].

:class:`WorldGlue` is the part of :class:`~boss_tutorial.sim.stack.Stack` that moves the
scripted cars, turns them into tracks (the tracker fed by simulated detections, or their
true poses), builds the cost map window the planners get around Boss (the road from a
:class:`~boss_tutorial.sim.roadmap.RoadMap`, the static obstacles from the evidence grid
or, with perfect perception, from the scenario) and reports the lane blockages the
obstacles imply to the mission planner.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from ..world.costmap import CostMap
from ..world.evidence import blocked_spans, fill_polygon, obstacle_returns, project_many
from ..world.inflation import box_polygon, rasterize
from ..world.tracker import simulate_detections
from ..world.tracks import Lane, Track
from .localise import _wrap


class WorldGlue:
    """Cars, perception, cost map and blockages (a part of the stack; see the module)."""

    def _cars(self, t: float) -> list:
        """Tracks of the scripted cars at ``t`` (the world model's moving obstacles)."""
        geo, tracks = self.sc.geo, []
        for car in self.sc.cars:
            cx, cy = self.sc.center
            u, v = car.station(t, geo)
            x, y, th = geo.pose(car.approach, u)
            x0, y0, _ = geo.pose(car.approach, -200.0)
            x1, y1, _ = geo.pose(car.approach, 200.0)
            path = Lane([(x0 + cx, y0 + cy), (x1 + cx, y1 + cy)])
            tracks.append(Track(car.track_id, (x + cx, y + cy, th), speed=v,
                                length=geo.car_length, width=geo.car_width,
                                is_moving=v > 0, lane=path, observed_moving=True))
        for car in self.sc.lane_cars:
            t0 = self.car_clock.get(car.track_id, 0.0 if car.trigger is None else None)
            if t0 is None:
                continue                      # its script has not started
            path = self._lane_car_paths.setdefault(car.track_id, car.path(self.net))
            s, v = car.station(t - t0)
            if s > path.length:
                continue                      # past the end of its lanes: it has left
            x, y, th = car.pose(self.net, t, t0)
            tracks.append(Track(car.track_id, (x, y, th), speed=v, length=car.length,
                                width=car.width, is_moving=v > 0, lane=path,
                                observed_moving=True))
        return tracks

    def _triggers(self, t: float, events) -> None:
        """Start the script of every car whose trigger Boss's front has reached."""
        f = self._front()
        for car in self.sc.lane_cars:
            if car.trigger is None or car.track_id in self.car_clock:
                continue
            x, y, r = car.trigger
            if math.hypot(f[0] - x, f[1] - y) <= r:
                self.car_clock[car.track_id] = t
                events.append(f"script: car {car.track_id} starts (Boss within {r:g} m of "
                              f"({x:.0f}, {y:.0f}))")

    def _perceive(self, t: float) -> tuple:
        """The world model's moving obstacles at ``t`` and the true ones: ``(tracks,
        truth)``. With the tracker, the tracks come from detections only."""
        truth = self._cars(t)
        if self.p.perception == "perfect":
            return truth, truth
        objects = [(tr.id, tr.pose[0], tr.pose[1]) for tr in truth]
        dets = simulate_detections(self.ego.pose, objects, t, self._rng, self._sensor)
        tracks = [self._on_lane(tr) for tr in self.tracker.step(t, dets)]
        return tracks, truth

    def _on_lane(self, tr: Track) -> Track:
        """The track with the lane it drives along (for its prediction), if any: the
        nearest lane within half a lane width whose heading agrees within 45 deg."""
        best, best_d = None, self.W / 2
        for lane in self.lanes.values():
            s, d = lane.project(tr.pose[0], tr.pose[1])
            if abs(d) < best_d and 0 < s < lane.length and \
                    abs(_wrap(tr.pose[2] - float(lane.heading_at(s)))) < math.pi / 4:
                best, best_d = lane, abs(d)
        return replace(tr, lane=best) if best is not None else tr

    def _half_width(self, lane_id: str) -> float:
        """Half the RNDF width of a lane (the scenario's lane width when it gives none)."""
        return (self.net.lanes[lane_id].width_m or self.W) / 2

    def _front(self) -> np.ndarray:
        vp = self.vehicle
        d = vp.length_m - vp.rear_overhang_m
        return np.array([self.ego.x + d * math.cos(self.ego.theta),
                         self.ego.y + d * math.sin(self.ego.theta)])

    def _visible(self) -> list:
        f = self._front()
        return [i for i, poly in enumerate(self.obstacle_polys)
                if np.min(np.hypot(*(poly - f).T)) <= self.p.sensor_range_m]

    def ego_footprint(self, pose=None) -> np.ndarray:
        """Boss's footprint polygon at a rear-axle pose (default: now)."""
        vp = self.vehicle
        x, y, th = self.ego.pose if pose is None else pose
        s = vp.length_m / 2 - vp.rear_overhang_m
        return box_polygon(x + s * math.cos(th), y + s * math.sin(th), th, vp.length_m,
                           vp.width_m)

    def _window_cells(self, behind_m: float | None = None) -> tuple:
        """``(ix0, iy0, n)``: the global cells of the window around Boss (most of it
        ahead; ``behind_m`` of it behind Boss, default ``window_behind_m``)."""
        half = self.p.window_m / 2
        ahead = half - (self.p.window_behind_m if behind_m is None else behind_m)
        cx = self.ego.x + ahead * math.cos(self.ego.theta)
        cy = self.ego.y + ahead * math.sin(self.ego.theta)
        r = self.roadmap.resolution
        return (int(math.floor((cx - half) / r)), int(math.floor((cy - half) / r)),
                int(round(2 * half / r)))

    def _costmap_window(self, visible, cells=None, behind_m=None) -> CostMap:
        """The local cost map the planners get: the road and the static obstacles (those
        visible with perfect perception, the evidence grid's confirmed cells with the
        tracker), in a window about Boss (``behind_m`` of it behind him: see
        :meth:`_window_cells`), or over ``cells = (ix0, iy0, width, height)`` of the
        global cell lattice."""
        if cells is None:
            ix0, iy0, n = self._window_cells(behind_m)
            cells = (ix0, iy0, n, n)
        ix0, iy0, w, h = cells
        cm = self.roadmap.window(ix0, iy0, w, h)
        cost = cm.cost
        if self.p.perception == "perfect":
            for i in visible:
                cost[rasterize(self.sc.obstacles[i], cost.shape, cm.resolution,
                               cm.origin)] = np.inf
        else:
            cost[self.evidence.confirmed_window(ix0, iy0, w, h)] = np.inf
        return cm

    def _map_like(self, graph) -> CostMap:
        """This cycle's world-model map over a lattice graph's extent (the window of the
        cycle that planned it: every window is a slice of one global cell lattice, so
        the cells are the same and :meth:`LatticeGraph.update_map` accepts it)."""
        r = self.roadmap.resolution
        ix0, iy0 = (int(round(v / r)) for v in graph.origin)
        return self._costmap_window(self._visible(), (ix0, iy0, graph.width, graph.height))

    def _lanes_blocked_by(self, i: int) -> list:
        """``(lane, s0, s1, free)`` for every lane obstacle ``i`` leaves less than a car
        width (+ margins) free in: the station span it covers and the widest free strip
        (m). Static obstacles do not move, so this is computed once per obstacle."""
        if i in self._blocking:
            return self._blocking[i]
        need = self.vehicle.width_m + 2 * self.onroad_params.static_margin_m
        pts = fill_polygon(self.obstacle_polys[i], 0.25)
        out = []
        for lid, lane in self.lanes.items():
            h = self._half_width(lid)
            s, d = project_many(lane, pts)
            inside = (s > 1e-6) & (s < lane.length - 1e-6) & (np.abs(d) <= h)
            if not inside.any():
                continue                           # not in this lane
            d_in = d[inside]
            free = max(h - float(d_in.max()), float(d_in.min()) + h)
            if free < need:
                out.append((lid, float(s[inside].min()), float(s[inside].max()), free))
        self._blocking[i] = out
        return out

    def _detect_blockages(self, visible, events) -> None:
        """Perfect perception: a visible obstacle that leaves less than a car width (+
        margins) free in a lane blocks it: report the lane edges within 5 m of it."""
        need = self.vehicle.width_m + 2 * self.onroad_params.static_margin_m
        for i in visible:
            for lid, s0, s1, free in self._lanes_blocked_by(i):
                self._report_span(lid, s0, s1, free, need, events, f"obstacle {i}")

    def _sense_static(self, events) -> None:
        """Tracker mode: one scan of range returns into the evidence grid, then the lane
        blockages its confirmed cells imply, reported to the mission planner."""
        f = self._front()
        pts = obstacle_returns(f, self.obstacle_polys, self._rng,
                               range_m=self.p.sensor_range_m)
        n_before = len(self.evidence.confirmed_cells)
        self.evidence.scan(self.time, pts)
        if len(self.evidence.confirmed_cells) == n_before:
            return                 # nothing new confirmed: the blockages are as they were
        conf = self.evidence.confirmed_points()
        need = self.vehicle.width_m + 2 * self.onroad_params.static_margin_m
        lo, hi = conf.min(axis=0) - self.W, conf.max(axis=0) + self.W
        for lid, lane in self.lanes.items():
            p = lane.points
            if (p[:, 0].max() < lo[0] or p[:, 0].min() > hi[0] or p[:, 1].max() < lo[1]
                    or p[:, 1].min() > hi[1]):
                continue                   # the lane's box misses the confirmed cells
            for s0, s1, free in blocked_spans(lane, conf, self._half_width(lid), need):
                self._report_span(lid, s0, s1, free, need, events,
                                  f"an obstacle seen for {self.p.confirm_s:g} s")

    def _report_span(self, lid, s0, s1, free, need, events, what) -> None:
        """Report the edges of lane ``lid`` within 5 m of span (s0, s1) as blocked."""
        lane = self.lanes[lid]
        wps = self.net.lanes[lid].waypoints
        edges = [(a.id, b.id) for a, b, sa, sb in zip(wps, wps[1:], lane.s, lane.s[1:])
                 if sb >= s0 - 5.0 and sa <= s1 + 5.0]
        spans = self.blocked_spans.setdefault(lid, [])
        if (s0, s1) not in spans:
            spans.append((s0, s1))
        new = [e for e in edges if e not in self.reported]
        for u, v in new:
            self.planner.report_blockage(u, v, self.time)
            self.reported.add((u, v))
        if new:
            events.append(f"world model: {what} blocks lane {lid} (free {max(free, 0.0):.1f}"
                          f" m < {need:.1f} m); blockage reported on "
                          f"{', '.join(f'{u}->{v}' for u, v in new)}")

    #: How far from Boss's front an obstacle may be and still back error recovery's
    #: blockage report (m) [edu].
    EVIDENCE_RANGE_M = 30.0

    def _obstacle_evidence(self) -> str | None:
        """What the world model holds that could block the road near Boss: a static
        obstacle (seen with perfect perception; confirmed cells of the evidence grid with
        the tracker) or a stopped car within :attr:`EVIDENCE_RANGE_M` of its front, or
        None."""
        f, r = self._front(), self.EVIDENCE_RANGE_M
        if self.p.perception == "perfect":
            near = [i for i, poly in enumerate(self.obstacle_polys)
                    if np.min(np.hypot(*(poly - f).T)) <= r]
            if near:
                return f"obstacle {near[0]} within {r:g} m"
        elif self.evidence.confirmed_cells:
            pts = self.evidence.confirmed_points()
            if np.min(np.hypot(*(pts - f).T)) <= r:
                return f"obstacle cells seen within {r:g} m"
        for tr in self.log[-1].tracks if self.log else ():
            if not tr.is_moving and math.dist(tr.pose[:2], f) <= r:
                return f"stopped car {tr.id} within {r:g} m"
        return None

    def _executive_blockage(self, edge, time) -> None:
        """Error recovery's report (design choices §7.6) -> the mission planner, when the
        world model holds evidence of an obstacle near Boss: a plan that failed with
        nothing in the way (a turn the planner could not find a trajectory through) is
        not a blocked road, and reporting it would send Boss on a detour it does not
        need."""
        if edge is None or not self.planner.graph.has_edge(*edge):
            self.pending_events.append(f"behavior: blockage report without a road edge "
                                       f"({edge!r}) ignored")
            return
        why = self._obstacle_evidence()
        if why is None:
            self.pending_events.append(f"behavior: blockage report on {edge[0]}->{edge[1]} "
                                       f"ignored: no obstacle near Boss in the world model")
            return
        self.planner.report_blockage(edge[0], edge[1], time)
        self.reported.add(tuple(edge))
        self.pending_events.append(f"behavior: error recovery reported a blockage on "
                                   f"{edge[0]}->{edge[1]} ({why})")

    # ------------------------------------------------------------------ mission
