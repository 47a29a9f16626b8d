"""Scenarios for the whole-stack loop: a course, a mission, obstacles, scripted cars [edu].

:func:`small_scenario` is notebook 12's run on the small course of :mod:`.course`;
:func:`blocked_road_scenario` closes the South Road with a barrier on the course with the
Back Road, so that Boss must report the blockage, turn around and take the long way to its
checkpoints.

Examples
--------
>>> sc = blocked_road_scenario()
>>> sc.mission.checkpoints, sc.start_lane, len(sc.obstacles)
([1, 2, 3], '1.1', 1)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..behavior.four_way import FourWayStop, ScriptedCar
from ..world.inflation import Box
from ..world.tracks import Lane
from .course import load_small_course

@dataclass(frozen=True)
class LaneCar:
    """A scripted car driving along a chain of RNDF lanes [edu].

    It starts at station ``s0`` (m) of the chain's centre-line and drives at ``speed``
    (m/s), ignoring everything else (a script, not a driver). With ``stop_s`` it stops
    there (its footprint centre at that station) and waits ``wait`` seconds before driving
    on: a car with precedence at a stop line, when it gets there before Boss. With
    ``trigger = (x, y, r)`` its clock starts only once Boss's front is within ``r`` metres
    of ``(x, y)`` (the stack logs when); before that the car is not on the course. Once
    its centre passes the end of its chain of lanes it has left the course too (it would
    otherwise drive on along the last segment's direction, off the road network).

    Attributes
    ----------
    track_id : int
    lanes : tuple of str
        RNDF lane ids, in driving order. Consecutive lanes are joined from the first
        lane's waypoint ``via[i]`` (an exit) to the next lane's entry ``via[i]``'s
        destination; without ``via``, end to start.
    s0, speed : float
    length, width : float
    stop_s, wait : float or None, float
    trigger : (x, y, r) or None
    via : tuple of (exit, entry) waypoint ids, optional
        Where the chain leaves each lane and enters the next (mid-lane exits).
    """

    track_id: int
    lanes: tuple
    s0: float
    speed: float
    length: float = 4.8
    width: float = 1.9
    stop_s: float | None = None
    wait: float = 0.0
    trigger: tuple | None = None
    via: tuple = ()

    def path(self, network) -> Lane:
        """The chain's centre-line (a Lane)."""
        pts = []
        for i, lid in enumerate(self.lanes):
            ids = [w.id for w in network.lanes[lid].waypoints]
            a = 0
            if i > 0 and i - 1 < len(self.via):
                a = ids.index(self.via[i - 1][1])
            b = len(ids)
            if i < len(self.via):
                b = ids.index(self.via[i][0]) + 1
            pts += [network.xy(w) for w in ids[a:b]]
        keep = [pts[0]] + [p for a, p in zip(pts, pts[1:]) if math.dist(a, p) > 1e-6]
        return Lane(keep, lane_id=self.lanes[0])

    def station(self, t: float) -> tuple:
        """``(station, speed)`` along the chain ``t`` seconds after the car's clock
        started."""
        s = self.s0 + self.speed * t
        if self.stop_s is None or s <= self.stop_s or self.speed <= 0:
            return s, self.speed
        t_arrive = (self.stop_s - self.s0) / self.speed
        if t < t_arrive + self.wait:
            return self.stop_s, 0.0
        return self.stop_s + self.speed * (t - t_arrive - self.wait), self.speed

    def arrival_time(self) -> float | None:
        """Seconds after its clock starts when the car reaches ``stop_s`` (None: no stop)."""
        if self.stop_s is None or self.speed <= 0:
            return None
        return max(self.stop_s - self.s0, 0.0) / self.speed

    def pose(self, network, t: float, t0: float = 0.0) -> tuple:
        """Footprint centre and heading at time ``t`` when the clock started at ``t0``:
        ``(x, y, theta)``."""
        lane = self.path(network)
        x, y, th = lane.pose_at(self.station(t - t0)[0])
        return float(x), float(y), float(th)


@dataclass
class Scenario:
    """A course, a mission, the static obstacles, the scripted cars and Boss's start.

    Attributes
    ----------
    network, mission
        The parsed RNDF and MDF.
    obstacles : list of Box
        Static obstacles (world metres).
    cars : list of ScriptedCar
        Cars at the small course's four-way stop (their script: arrival, departure).
    geo : FourWayStop or None
        The small course's intersection geometry, about ``center`` (None on an RNDF
        whose intersections the stack reads from its stop lines and exits).
    center : (float, float) or None
        That intersection's centre (m).
    start_lane : str
        RNDF lane Boss starts on, at station ``start_station`` (m), standing.
    lane_cars : list of LaneCar
        Cars that drive along lanes of the network (a lead car, say).
    lane_width_m : float
    name : str
    t_budget : float or None
        Simulated seconds the mission must be completed in (None: not stated).
    """

    network: object
    mission: object
    obstacles: list
    cars: list
    geo: FourWayStop | None
    center: tuple | None
    start_lane: str = "1.1"
    start_station: float = 2.0
    lane_width_m: float = 3.9624
    name: str = "small course"
    lane_cars: list = field(default_factory=list)
    t_budget: float | None = None


def small_scenario(obstacle: str = "lane", car_arrive: float = 10.0, car_depart: float = 19.0,
                   obstacle_y: float = 100.0, checkpoints=None) -> Scenario:
    """The scripted run of notebook 12 [edu].

    Parameters
    ----------
    obstacle : {"lane", "road", "none"}
        ``"lane"``: a 2.8 m wide obstacle on lane 2.1 (lane 2.2 stays free: Boss changes
        lanes); ``"road"``: a barrier across both lanes of the North Road (nothing gets
        through: error recovery runs); ``"none"``.
    car_arrive, car_depart : float
        When the scripted car from the West enters its stop-line polygon and when it
        leaves the stop line (s). ``car_depart = inf``: it never goes.
    obstacle_y : float
        Northing of the obstacle's centre from the intersection centre (m).
    checkpoints : list of int, optional
        Replace the MDF's checkpoint list.

    Returns
    -------
    Scenario

    Raises
    ------
    ValueError
        For an unknown ``obstacle`` kind.
    """
    if obstacle not in ("lane", "road", "none"):
        raise ValueError(f"obstacle must be 'lane', 'road' or 'none', got {obstacle!r}")
    net, mission = load_small_course()
    if checkpoints is not None:
        mission = replace(mission, checkpoints=list(checkpoints), checkpoint_lines=[])
    W = net.lanes["1.1"].width_m
    # the West and East stop waypoints lie at (-W, -W/2) and (W, W/2) about the centre
    a = np.array(net.xy(net.lanes["3.1"].waypoints[-1].id))
    b = np.array(net.xy(net.lanes["4.1"].waypoints[-1].id))
    cx, cy = (a + b) / 2
    obstacles = []
    if obstacle == "lane":
        obstacles.append(Box(cx + W / 2, cy + obstacle_y, math.pi / 2, 4.0, 2.8))
    elif obstacle == "road":
        obstacles.append(Box(cx, cy + obstacle_y, math.pi / 2, 1.5, 2 * W + 1.0))
    cars = [ScriptedCar("W", arrive=car_arrive, depart=car_depart, track_id=7)]
    return Scenario(net, mission, obstacles, cars, FourWayStop(lane_width=W), (cx, cy),
                    lane_width_m=W, name=f"small course, obstacle: {obstacle}")




#: The course of :func:`blocked_road_scenario`: the small course, shortened, plus the Back
#: Road (short roads keep the detour, and so the test that drives it, short).
BLOCKED_COURSE = dict(back_road=True, south_m=80.0, west_m=40.0, north_m=120.0,
                      checkpoints_y=(-50.0, 20.0, 50.0))


def blocked_road_scenario(barrier_y: float = -25.0, cars=None,
                          parked_y: float | None = None) -> Scenario:
    """A barrier closes the South Road; the checkpoints lie beyond it [edu].

    The course (:data:`BLOCKED_COURSE`: shorter roads than notebook 12's, and the Back
    Road) has a loop. Boss starts at the south end of lane 1.1 with the MDF's three
    checkpoints: 1 on lane 1.1 south of the barrier (y = -50 m), 2 and 3 on lane 2.1 north
    of the intersection (20 and 50 m). The
    barrier (1.5 m deep, across both lanes) stands ``barrier_y`` metres north of the
    intersection centre, between checkpoint 1 and the intersection. The only way on is to
    report the blockage, turn around (the mission planner's U-turn edge from lane 1.1 to
    1.2), drive the Back Road and the West Road, stop at the four-way stop and turn left
    onto the North Road.

    Parameters
    ----------
    barrier_y : float
        Northing of the barrier from the intersection centre (m), between checkpoint 1
        (-50 m) and the South Road's stop line.
    cars : list of ScriptedCar, optional
        Cars at the four-way stop (default: none).
    parked_y : float, optional
        Northing (from the intersection centre, m) of a car (4.8 x 1.9 m) parked in lane
        1.2, the lane Boss turns into: at -40.5 m it stands beside where Boss stops
        before the barrier, so the K-turn has no room and the lattice planner must turn
        Boss round (behind the car).

    Returns
    -------
    Scenario

    Raises
    ------
    ValueError
        For a barrier that is not between checkpoint 1 and the stop line, or a parked
        car not between checkpoint 1 and 6 m before the barrier.
    """
    if not (isinstance(barrier_y, (int, float)) and -45.0 <= barrier_y <= -15.0):
        raise ValueError(f"barrier_y must lie between -45 and -15 m (between checkpoint 1 "
                         f"and the stop line), got {barrier_y!r}")
    if parked_y is not None and not (isinstance(parked_y, (int, float))
                                     and -48.0 <= parked_y <= barrier_y - 6.0):
        raise ValueError(f"parked_y must lie between -48 m and 6 m before the barrier "
                         f"({barrier_y - 6.0:g} m), got {parked_y!r}")
    net, mission = load_small_course(**BLOCKED_COURSE)
    W = net.lanes["1.1"].width_m
    a = np.array(net.xy(net.lanes["3.1"].waypoints[-1].id))
    b = np.array(net.xy(net.lanes["4.1"].waypoints[-1].id))
    cx, cy = (a + b) / 2
    obstacles = [Box(cx, cy + barrier_y, math.pi / 2, 1.5, 2 * W + 1.0)]
    name = "small course with the Back Road, South Road blocked"
    if parked_y is not None:
        x = net.xy(net.lanes["1.2"].waypoints[0].id)[0]        # lane 1.2 runs south
        obstacles.append(Box(x, cy + parked_y, -math.pi / 2, 4.8, 1.9))
        name += ", a car parked in the lane to turn into"
    return Scenario(net, mission, obstacles, list(cars or []), FourWayStop(lane_width=W),
                    (cx, cy), start_lane="1.1", start_station=2.0, lane_width_m=W,
                    name=name)


def lead_car_scenario(speed: float = 4.0, gap0: float = 25.0) -> Scenario:
    """Notebook 12's course with a slower car ahead of Boss on the South Road [edu].

    The car starts ``gap0`` metres ahead of Boss on lane 1.1 and drives north through the
    intersection onto lane 2.1 at ``speed`` m/s, without stopping. Boss must keep its
    distance behind it (never closer than ``FollowParams.d_min``), stop at its stop line
    and wait while the car is in the intersection. No obstacle, no car at the West line.
    """
    if not (isinstance(speed, (int, float)) and 0.5 <= speed <= 9.0):
        raise ValueError(f"speed must lie in [0.5, 9] m/s, got {speed!r}")
    sc = small_scenario("none")
    car = LaneCar(11, ("1.1", "2.1"), sc.start_station + gap0, float(speed))
    return replace(sc, cars=[], lane_cars=[car], name="small course, a slower lead car")
