"""Zone driving in the stack: enter a zone, park in a spot, back out, leave [edu].

Boss's executive has a zone context (ZONE.NAVIGATE, PARK, UNPARK, EXIT: design choices
§7.1); in a zone there are no lanes and the lattice planner (:mod:`boss_tutorial.motion.
lattice`) plans every manoeuvre. :class:`ZoneGlue` is the part of
:class:`~boss_tutorial.sim.stack.Stack` that gives the lattice its goals there, read from
the RNDF and the route:

=================  ============================================================
state              lattice goal (rear-axle pose)
=================  ============================================================
ZONE.NAVIGATE      the spot's approach: front bumper at the spot's first waypoint,
                   heading along the spot (or the exit pose, without a spot)
ZONE.PARK          front bumper at the spot's second waypoint (its checkpoint)
ZONE.UNPARK        back to the approach pose
ZONE.EXIT          on the exit lane, ``exit_in_m`` past its entry, heading along it
=================  ============================================================

Boss drives up to the zone's entry on its lane like up to a dead end (it stops with its
front bumper before the lane's last point), and the executive enters the zone once Boss
stands there. The checkpoint of the spot is reached when Boss stands parked; the zone is
left when Boss stands on the exit lane, and localisation puts it on that lane.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass
class ZoneVisit:
    """A zone manoeuvre under way.

    Attributes
    ----------
    zone : int
    entry : str
        Perimeter point Boss entered by.
    spot : str or None
        The spot (``"Z.S"``) whose checkpoint the route visits, if any.
    exit_point, exit_lane, exit_entry : str
        Perimeter point the route leaves by, the lane it enters and its waypoint there.
    """

    zone: int
    entry: str
    spot: str | None
    exit_point: str
    exit_lane: str
    exit_entry: str


class ZoneGlue:
    """Zone goals for the lattice planner (a part of the stack; see the module)."""

    exit_in_m: float = 6.0

    def _zone_entry(self):
        """``(u, v)`` when the route leaves Boss's lane into a zone, else None."""
        ex = self._route_exit(self.lane_id)
        if ex is not None and self.net.graph.nodes[ex[1]]["kind"] == "perimeter":
            return ex
        return None

    def _zone_ahead(self, s: float) -> bool:
        """Boss stands at the end of its lane where the route enters a zone."""
        ex = self._zone_entry()
        if ex is None or self.ego.v > 0.5:
            return False
        front = s + self.vehicle.length_m - self.vehicle.rear_overhang_m
        return front >= self._wp_station(ex[0]) - 2.0

    def _plan_visit(self, entry) -> ZoneVisit | None:
        """The zone visit the route makes from perimeter point ``entry``."""
        nodes = self.net.graph.nodes
        zone = int(nodes[entry]["lane"].split(".")[0])
        route = self.route
        i = route.index(entry) if entry in route else 0
        spot, exit_point = None, None
        for a, b in zip(route[i:], route[i + 1:]):
            if nodes[a]["kind"] == "spot" and spot is None:
                spot = nodes[a]["lane"]
            if nodes[a]["kind"] == "perimeter" and nodes[b]["kind"] == "lane":
                exit_point, exit_entry = a, b
                break
        if exit_point is None:
            return None
        return ZoneVisit(zone, entry, spot, exit_point, nodes[exit_entry]["lane"], exit_entry)

    def _spot_poses(self, spot: str) -> tuple:
        """Rear-axle poses ``(approach, parked)`` for spot ``"Z.S"``."""
        z = self.net.zones[int(spot.split(".")[0])]
        sp = next(p for p in z.spots if p.id == spot)
        a = np.array(sp.waypoints[0].xy, dtype=float)
        b = np.array(sp.waypoints[1].xy, dtype=float)
        th = math.atan2(*(b - a)[::-1])
        t = np.array([math.cos(th), math.sin(th)])
        front = self.vehicle.length_m - self.vehicle.rear_overhang_m
        ax, ay = a - front * t
        px, py = b - front * t
        return (float(ax), float(ay), th), (float(px), float(py), th)

    def _exit_pose(self, visit: ZoneVisit) -> tuple:
        lane = self.lanes[visit.exit_lane]
        s = self._wp_station(visit.exit_entry) + self.exit_in_m
        x, y, th = lane.pose_at(min(s, lane.length))
        return float(x), float(y), float(th)

    def _zone_goal(self, action):
        """The lattice goal of a zone state (see the module), and why there is none."""
        v = self.zone
        if v is None:
            return None, "no zone visit under way"
        st = action.state.value
        if st == "ZONE.EXIT" or (st == "ZONE.NAVIGATE" and v.spot is None):
            return self._exit_pose(v), ""
        if v.spot is None:
            return None, f"zone {v.zone}: the route visits no spot"
        approach, parked = self._spot_poses(v.spot)
        if st == "ZONE.PARK":
            return parked, ""
        return approach, ""            # NAVIGATE and UNPARK

    def _zone_node(self) -> str:
        """The node the mission planner routes from while Boss is in the zone."""
        v = self.zone
        if v.spot is not None and not self.planner.done:
            cp = self.planner.checkpoint_node(self.planner.k)
            if self.net.graph.nodes[cp]["lane"] == v.spot:
                return cp
        return v.exit_point

    def _zone_events(self, before, after, events) -> None:
        """Start and end a zone visit on the executive's transitions."""
        if after == "ZONE.NAVIGATE" and before != after:
            ex = self._zone_entry()
            self.zone = self._plan_visit(ex[1]) if ex is not None else None
            if self.zone is not None:
                events.append(f"zone {self.zone.zone}: entered at {ex[1]}"
                              + (f", spot {self.zone.spot}" if self.zone.spot else "")
                              + f", leaving by {self.zone.exit_point}")
        if before == "ZONE.EXIT" and after == "ROAD.LANE_KEEP" and self.zone is not None:
            events.append(f"zone {self.zone.zone}: left onto lane {self.zone.exit_lane}")
            self.lane_id = self.zone.exit_lane
            self.zone = None
            self.committed = None

    def _zone_station(self) -> tuple:
        """(station, offset) while in a zone: the lanes do not apply; the last station on
        the entry lane is kept (the log's ``station``)."""
        return (self.station_now if self.station_now is not None else 0.0), 0.0
