"""Where Boss is on the road network: the road geometry and localisation of the stack [edu].

:class:`RoadLocalisation` is the part of :class:`~boss_tutorial.sim.stack.Stack` that
answers "which lane, which station, which waypoint next" from Boss's pose and the parsed
RNDF, and how the lanes continue through the route's exits. It reads the stack's
``net``, ``lanes``, ``planner``, ``route``, ``ego``, ``lane_id``, ``W`` and ``p``.
"""

from __future__ import annotations

import math

import numpy as np

from ..world.tracks import Lane


def _wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


class RoadLocalisation:
    """Road geometry and localisation (a part of the stack; see the module)."""

    # ------------------------------------------------------------------ road geometry
    def _segment_lanes(self, lane_id: str) -> list:
        seg = self.net.lanes[lane_id].segment
        return [ln.id for ln in self.net.segments[seg].lanes]

    def _direction(self, lane_id: str) -> np.ndarray:
        p = self.lanes[lane_id].points
        d = p[-1] - p[0]
        return d / np.linalg.norm(d)

    def _same_direction(self, a: str, b: str) -> bool:
        return float(self._direction(a) @ self._direction(b)) > 0

    def _route_exit(self, lane_id: str):
        """The exit ``(u, v)`` by which the route leaves ``lane_id`` (the first one ahead),
        or None. ``u`` is a waypoint of ``lane_id`` (anywhere along it: the Final Event's
        lanes have exits mid-lane); ``v`` a lane waypoint or a zone's perimeter point."""
        G, nodes, route = self.planner.graph, self.net.graph.nodes, self.route
        if route and lane_id == self.lane_id and nodes[route[0]]["lane"] != lane_id:
            # Boss may be in the exit already: it ends at the route's first node
            for u in G.predecessors(route[0]):
                if nodes[u]["lane"] == lane_id and G.edges[u, route[0]]["kind"] == "exit":
                    return u, route[0]
        on = False
        for a, b in zip(route, route[1:]):
            if nodes[a]["lane"] == lane_id:
                on = True
                if G.edges[a, b]["kind"] == "exit":
                    return a, b
                if nodes[b]["lane"] != lane_id:
                    return None            # left by a lane change or a U-turn
            elif on:
                return None
        return None

    def _next_lane(self, lane_id: str):
        """The lane the route continues on after leaving ``lane_id`` by an exit (or None,
        also when the exit enters a zone)."""
        ex = self._route_exit(lane_id)
        if ex is None:
            return None
        lane = self.net.graph.nodes[ex[1]]["lane"]
        return lane if lane in self.lanes else None

    def _wp_station(self, wid: str) -> float:
        """Station of waypoint ``wid`` along its lane (m)."""
        lid = self.net.graph.nodes[wid]["lane"]
        ids = self._wp_index.setdefault(lid, {w.id: i for i, w in
                                              enumerate(self.net.lanes[lid].waypoints)})
        return float(self.lanes[lid].s[ids[wid]])

    def _lane_end_s(self, lane_id: str) -> float:
        """Station where the route leaves ``lane_id`` by an exit (else its length)."""
        ex = self._route_exit(lane_id)
        return self._wp_station(ex[0]) if ex is not None else self.lanes[lane_id].length

    def _chain(self, lane_id: str, max_lanes: int = 3):
        """The centre-line of ``lane_id`` up to the route's exit, continued through the
        exits the route takes (a Lane), and the station where ``lane_id`` is left on it.

        The chain starts at ``lane_id``'s first waypoint, so stations along it are
        stations of ``lane_id`` until the exit."""
        key = (lane_id, tuple(self.route))
        if self._chain_cache.get("key") == key:
            return self._chain_cache["value"]
        pts, cur, n, start = [], lane_id, 0, 0
        end_s = None
        while True:
            ids = [w.id for w in self.net.lanes[cur].waypoints]
            ex = self._route_exit(cur) if n < max_lanes - 1 else None
            stop = ids.index(ex[0]) + 1 if ex is not None else len(ids)
            lane_pts = self.lanes[cur].points[start:stop]
            pts += [p for p in lane_pts if not pts or np.hypot(*(p - pts[-1])) > 1e-6]
            if end_s is None:
                end_s = float(self.lanes[cur].s[stop - 1])
            n += 1
            if ex is None or self.net.graph.nodes[ex[1]]["lane"] not in self.lanes:
                break
            cur = self.net.graph.nodes[ex[1]]["lane"]
            start = [w.id for w in self.net.lanes[cur].waypoints].index(ex[1])
        if len(pts) < 2:                 # the exit is the lane's first waypoint
            pts = list(self.lanes[lane_id].points[:2])
        value = (Lane(np.array(pts), lane_id=lane_id), end_s)
        self._chain_cache = {"key": key, "value": value}
        return value

    @staticmethod
    def _truncate(lane: Lane, s_end: float) -> Lane:
        s_end = max(min(s_end, lane.length), 0.5)
        keep = [p for p, s in zip(lane.points, lane.s) if s < s_end - 0.05]
        x, y = lane.position_at(s_end)
        return Lane(np.array(keep + [(float(x), float(y))]), lane_id=lane.lane_id)

    def _stop_wp(self, lane_id: str):
        """The next stop waypoint on ``lane_id`` Boss has not passed, up to where the
        route leaves the lane (or None)."""
        end = self._lane_end_s(lane_id)
        behind = -math.inf
        if lane_id == self.lane_id and self.station_now is not None:
            vp = self.vehicle
            behind = self.station_now + vp.length_m - vp.rear_overhang_m - 2.0
        for wid in self.net.lanes[lane_id].stops:
            st = self._wp_station(wid)
            if wid not in self.passed_stop and behind <= st <= end + 1e-6:
                return wid
        return None

    def _stop_point(self, lane_id: str):
        """Rear-axle station on ``lane_id`` where Boss stands at its next stop line (front
        bumper 0.5 m before it), or None when there is none before the route leaves the
        lane."""
        wid = self._stop_wp(lane_id)
        if wid is None:
            return None
        vp = self.vehicle
        return self._wp_station(wid) - (vp.length_m - vp.rear_overhang_m) - 0.5

    def _dead_end(self, lane_id: str, max_lanes: int = 3) -> bool:
        """True when the chain of ``lane_id`` (:meth:`_chain`) ends where Boss must stop:
        a lane without an exit (the road ends) or the entry of a zone."""
        G, nodes, cur = self.planner.graph, self.net.graph.nodes, lane_id
        for _ in range(max_lanes):
            ex = self._route_exit(cur)
            if ex is None:
                last = self.net.lanes[cur].waypoints[-1].id
                return not any(G.edges[last, v]["kind"] == "exit"
                               for v in G.successors(last))
            if nodes[ex[1]]["lane"] not in self.lanes:
                return True
            cur = nodes[ex[1]]["lane"]
        return False

    def _lane_index(self, lane_id: str) -> int:
        return self.net.lanes[lane_id].number - 1

    def _lane_of_index(self, index) -> str | None:
        seg = self.net.lanes[self.lane_id].segment
        lid = f"{seg}.{index + 1}" if index is not None and index >= 0 else None
        return lid if lid in self.lanes else None

    # ------------------------------------------------------------------ localisation
    @staticmethod
    def _station(lane: Lane, x: float, y: float) -> tuple:
        """``lane.project`` continued straight beyond both ends (negative before the
        start, beyond ``length`` after the end)."""
        s, d = lane.project(x, y)
        for end, sgn in ((0, -1), (-1, 1)):
            a = lane.points[end]
            t = lane.points[end] - lane.points[end - sgn] if sgn > 0 else \
                lane.points[1] - lane.points[0]
            t = t / np.linalg.norm(t)
            along = float((np.array([x, y]) - a) @ t)
            if (sgn > 0 and s >= lane.length - 1e-9 and along > 0) or \
                    (sgn < 0 and s <= 1e-9 and along < 0):
                return (lane.length + along if sgn > 0 else along), d
        return s, d

    def _localise(self, events) -> tuple:
        """Update the lane Boss is on; return (station, lateral offset) on it."""
        if self.uturn_target is not None:
            # a K-turn ends in the opposite lane: Boss is in it once heading along it
            tgt = self.lanes[self.uturn_target]
            s2, d2 = tgt.project(self.ego.x, self.ego.y)
            if abs(_wrap(self.ego.theta - float(tgt.heading_at(s2)))) < math.pi / 4 \
                    and abs(d2) < self.W:
                events.append(f"now in lane {self.uturn_target} (U-turn from "
                              f"{self.lane_id})")
                self.lane_id, self.uturn_target = self.uturn_target, None
        chain, end_s = self._chain(self.lane_id)
        s, d = self._station(chain, self.ego.x, self.ego.y)
        if s > end_s + 0.05:        # past the waypoint where the route leaves the lane
            ex = self._route_exit(self.lane_id)
            nxt = self._next_lane(self.lane_id)
            if nxt is not None:
                s_v = self._wp_station(ex[1])
                ids = [w.id for w in self.net.lanes[nxt].waypoints]
                i = ids.index(ex[1])
                rest = Lane(self.lanes[nxt].points[i:], lane_id=nxt) if i < len(ids) - 1 \
                    else self.lanes[nxt]
                s2, d2 = self._station(rest, self.ego.x, self.ego.y)
                if s2 >= -self.W:          # the entry lane is no farther than the box
                    events.append(f"entered lane {nxt} from {self.lane_id}")
                    self.lane_id = nxt
                    self._exit_taken = ex
                    s, d = (s_v + s2 if i < len(ids) - 1 else s2), d2
        # beside another same-direction lane of the segment (hysteresis 0.3 m)
        best, best_d = self.lane_id, min(abs(d), self.p.switch_within_m)
        for lid in self._segment_lanes(self.lane_id):
            if lid == self.lane_id or not self._same_direction(lid, self.lane_id):
                continue
            s2, d2 = self.lanes[lid].project(self.ego.x, self.ego.y)
            if abs(d2) < best_d and -1.0 <= s2 <= self.lanes[lid].length + 1.0:
                best, best_d = lid, abs(d2)
        if best != self.lane_id:
            events.append(f"now in lane {best} (was {self.lane_id})")
            self.lane_id = best
            s, d = self._station(self.lanes[best], self.ego.x, self.ego.y)
        return s, d

    def _next_node(self, s: float) -> str:
        lane = self.lanes[self.lane_id]
        wps = self.net.lanes[self.lane_id].waypoints
        ex = self._route_exit(self.lane_id)
        last = [w.id for w in wps].index(ex[0]) if ex is not None else len(wps) - 1
        for w, sw in zip(wps[:last + 1], lane.s[:last + 1]):
            if sw > s + 0.5:
                return w.id
        if ex is not None:
            return ex[1]
        return wps[-1].id

    def _edge(self, node: str):
        lane = self.net.graph.nodes[node]["lane"]
        if lane not in self.lanes:
            return None                    # a zone's node: no road edge
        wps = [w.id for w in self.net.lanes[lane].waypoints]
        i = wps.index(node)
        taken = getattr(self, "_exit_taken", None)
        if taken is not None and taken[1] == node:
            return taken
        if i > 0:
            return (wps[i - 1], node)
        preds = [u for u in self.planner.graph.predecessors(node)
                 if self.planner.graph.edges[u, node]["kind"] == "exit"]
        return (preds[0], node) if preds else None
