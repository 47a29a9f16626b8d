"""Boss drives a mission on the 2007 Urban Challenge Final Event road network [edu].

The RNDF is DARPA's (:func:`boss_tutorial.world.rndf.load_course` ``("final_event")``);
the mission is the course's own (``final_event_course_mission.mdf``: DARPA's three Final
Event missions were not published with the RNDF). It is chosen to be as short as what it
must show allows, on the west and middle of the course::

    start zone (68): enter, park in spot 68.1 (checkpoint 76), back out, leave (lattice)
    Challenge Ln (2.1, checkpoint 47) -> stop line -> Main Circle (3.1, checkpoint 1)
    Main Circle west side (30.2, two lanes one way): a slower car ahead, passed by a lane
        change into 30.1 and back
    Sabre Blvd (7.2, checkpoint 2): an oncoming car on 7.1 (tracked, no reaction needed)
    full mission: a barrier across Sabre Blvd past checkpoint 2 -> the evidence grid
        confirms it, the blockage is reported, the mission planner re-routes: U-turn,
        Main Circle again, George Blvd (6.1 -> 6.2), Montana St, Utah St north to the
        Washington St four-way stop (cars with precedence), right turn
    short mission: on along Sabre Blvd, South Nevada, Washington St east to the same
        four-way stop from the west (the same two cars with precedence), checkpoint 20
    full mission: Washington St (checkpoints 20, 89), the Carolina Ave four-way stop
        (a car with precedence), checkpoints 30, 32, Texas Ave (79), the Texas Ave /
        Idaho St three-way stop, Idaho St (36)

The scripted cars start their scripts when Boss comes near (a trigger, logged by the
stack), so that the cars with precedence are at their stop lines before Boss, whatever
Boss's pace.

:func:`parking_lot_scenario` is a short run of its own in the Red Zone Center Lot (zone
61): a car stands across the aisle Boss planned its way to the spot through, and Boss's
world model learns of it only on the way (the committed lattice path is checked every
cycle and repaired with Anytime D*: :mod:`boss_tutorial.sim.lattice_repair`).

Examples
--------
>>> sc = final_event_scenario(short=True)
>>> sc.mission.checkpoints, sc.start_lane, len(sc.obstacles)
([76, 47, 1, 2, 20], '5.1', 0)
>>> final_event_scenario().mission.checkpoints
[76, 47, 1, 2, 20, 89, 30, 32, 79, 36]
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from ..paths import data_path
from ..world.inflation import Box
from ..world.mdf import read_mdf
from ..world.rndf import load_course
from .scenario import LaneCar, Scenario

#: The course's own mission file (not DARPA's), in the package data.
MISSION_FILE = "final_event_course_mission.mdf"
#: Checkpoints of the shortened mission: the zone, the pass, a four-way stop.
SHORT_CHECKPOINTS = (76, 47, 1, 2, 20)
#: Station (m) of the barrier's centre along lane 7.2 (Sabre Blvd), past checkpoint 2.
BARRIER_STATION_M = 212.0
#: :func:`parking_lot_scenario`: the spot's checkpoint (spot 61.10) and the one after it
#: (spot 62.1, in the next lot: the route must leave zone 61 by an exit).
LOT_CHECKPOINTS = (140, 101)
#: The sensor range (m) :func:`parking_lot_scenario` is meant to be run with
#: (``StackParams(sensor_range_m=LOT_SENSOR_RANGE_M)``): the parked car lies beyond it when
#: Boss plans at the zone's entry.
LOT_SENSOR_RANGE_M = 10.0
#: The car parked across the aisle (footprint centre, heading, length, width).
LOT_CAR = (-291.8, 305.0, 0.0, 4.8, 1.9)


def _station(net, wid: str) -> float:
    """Station (m) of waypoint ``wid`` along its lane's polyline."""
    lid = net.graph.nodes[wid]["lane"]
    pts = np.array([w.xy for w in net.lanes[lid].waypoints])
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
    return float(s[[w.id for w in net.lanes[lid].waypoints].index(wid)])


def _stop_car(net, track_id, lanes, via, stop_wp, *, lead_m, speed, wait, trigger):
    """A car ``lead_m`` metres before stop waypoint ``stop_wp`` (on ``lanes[0]``) when its
    clock starts; it stops with its front bumper 1 m before the line and waits."""
    car = LaneCar(track_id, lanes, 0.0, speed, via=via)
    s_stop = _station(net, stop_wp) - car.length / 2 - 1.0
    return replace(car, s0=s_stop - lead_m, stop_s=s_stop, wait=wait, trigger=trigger)


def _near(net, wid: str, r: float) -> tuple:
    x, y = net.xy(wid)
    return (float(x), float(y), float(r))


def final_event_scenario(short: bool = False, checkpoints=None) -> Scenario:
    """The Final Event mission (or its shortened version for the test suite) [edu].

    Parameters
    ----------
    short : bool
        The shortened mission (:data:`SHORT_CHECKPOINTS`): the zone, the stop line of
        Challenge Ln, the pass on Main Circle, the oncoming car on Sabre Blvd and the
        Washington St / Utah St four-way stop (approached from the west, two cars with
        precedence). No barrier.
    checkpoints : list of int, optional
        Replace the mission's checkpoint list (a prefix of it, say).

    Returns
    -------
    Scenario
        With ``t_budget``: simulated seconds the mission must be completed in.
    """
    if not isinstance(short, (bool, np.bool_)):
        raise TypeError(f"short must be True or False, got {short!r}")
    net = load_course("final_event")
    mission = read_mdf(data_path(MISSION_FILE), net)
    if short:
        mission = replace(mission, checkpoints=list(SHORT_CHECKPOINTS), checkpoint_lines=[])
    if checkpoints is not None:
        mission = replace(mission, checkpoints=list(checkpoints), checkpoint_lines=[])
    cars = [
        # the slower lead car on Main Circle west side (two lanes one way): Boss passes it
        LaneCar(31, ("30.2", "3.1"), 12.0, 2.5, via=(("30.2.7", "3.1.1"),),
                trigger=_near(net, "3.1.10", 70.0)),
        # the oncoming car on Sabre Blvd (westbound, Boss eastbound)
        LaneCar(32, ("7.1", "3.1"), 75.0, 6.0, via=(("7.1.6", "3.1.5"),),
                trigger=_near(net, "3.1.4", 25.0)),
    ]
    # Washington St / Utah St: a car from the north (14.1, straight on south) and one from
    # the east (11.2, straight on west) are at their stop lines before Boss, who comes from
    # the west (short mission) or the south (full mission)
    four_way = "11.1.4" if short else "14.2.11"
    trig = _near(net, four_way, 75.0)
    cars += [
        _stop_car(net, 41, ("14.1",), (), "14.1.11", lead_m=10.0, speed=5.0, wait=12.0,
                  trigger=trig),
        _stop_car(net, 42, ("11.2",), (), "11.2.23", lead_m=8.0, speed=5.0, wait=16.0,
                  trigger=trig),
    ]
    obstacles = []
    if not short:
        # a barrier across both lanes of Sabre Blvd past checkpoint 2
        lane = net.lanes["7.2"]
        pts = np.array([w.xy for w in lane.waypoints])
        s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
        k = int(np.searchsorted(s, BARRIER_STATION_M)) - 1
        u = (BARRIER_STATION_M - s[k]) / (s[k + 1] - s[k])
        x, y = pts[k] + u * (pts[k + 1] - pts[k])
        th = math.atan2(*(pts[k + 1] - pts[k])[::-1])
        # centred between the two lanes (7.1 lies to the left of 7.2)
        W = lane.width_m
        cx, cy = x - W / 2 * math.sin(th), y + W / 2 * math.cos(th)
        obstacles.append(Box(float(cx), float(cy), th, 1.5, 2 * W + 1.0))
        # Washington St / Carolina Ave: a car from the south (12.2, straight on north)
        cars.append(_stop_car(net, 43, ("12.2",), (), "12.2.12", lead_m=10.0, speed=5.0,
                              wait=14.0, trigger=_near(net, "11.1.17", 75.0)))
    W = net.lanes["5.1"].width_m
    return Scenario(net, mission, obstacles, [], None, None, start_lane="5.1",
                    start_station=8.0, lane_width_m=W, lane_cars=cars,
                    name=("Final Event, shortened mission" if short else
                          "Final Event mission"),
                    t_budget=240.0 if short else 900.0)


def parking_lot_scenario(car: bool = True) -> Scenario:
    """Boss parks in spot 61.10 of the Red Zone Center Lot; a car stands across its way
    [edu].

    Boss starts on lane 1.1 (45 m from its start, no other traffic), drives east and
    enters zone 61 at perimeter point 61.0.7, where the lattice planner plans its way to
    the approach of spot 61.10 (a left turn into the lot, north along the aisle, a left
    turn to the spot: some 25 m). A car (:data:`LOT_CAR`, a static obstacle) stands
    across that aisle, some 10 m from Boss's front when it plans. Run with
    ``StackParams(sensor_range_m=LOT_SENSOR_RANGE_M)``, the world model learns of it only
    on the way (the evidence grid's cells confirmed as Boss comes closer, or all of it at
    once with perfect perception), after the plan was made: Boss must see it on its
    committed path and drive round it. The mission (:data:`LOT_CHECKPOINTS`) goes on to
    the next lot; the tests stop once Boss has parked.

    Parameters
    ----------
    car : bool
        With the car (default), or an empty lot.

    Returns
    -------
    Scenario

    Examples
    --------
    >>> sc = parking_lot_scenario()
    >>> sc.mission.checkpoints, sc.start_lane, len(sc.obstacles), sc.lane_cars
    ([140, 101], '1.1', 1, [])
    """
    if not isinstance(car, (bool, np.bool_)):
        raise TypeError(f"car must be True or False, got {car!r}")
    sc = final_event_scenario(checkpoints=list(LOT_CHECKPOINTS))
    return replace(sc, start_lane="1.1", start_station=45.0, lane_cars=[],
                   obstacles=[Box(*LOT_CAR)] if car else [],
                   name="Red Zone Center Lot" + (", a car across the aisle" if car else ""),
                   t_budget=60.0)
