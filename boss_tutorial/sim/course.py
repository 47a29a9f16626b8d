"""A small course for the whole stack: four roads meeting at a four-way stop [edu].

The course is written as a real DARPA RNDF (and MDF) text, generated here from a few
numbers and parsed by :func:`boss_tutorial.world.rndf.read_rndf`, so the mission planner
reads exactly what it would read from a DARPA file. Everything is straight, so that what
happens is easy to follow::

                       2.2 ^  ^ 2.1         North Road: two lanes northbound
                           |  |             (an obstacle blocks lane 2.1)
        3.2  <-------------+  +------------  4.1       West / East Road: one lane
        3.1  ------------->+  +------------> 4.2       each way, stop lines at the
                           |  |                        intersection (four-way stop)
                       1.2 v  ^ 1.1         South Road: Boss starts on 1.1

Lanes are ``lane_width_ft`` (13 ft, 3.96 m) wide; waypoints every ``spacing_m``. The stop
waypoints lie one lane width from the intersection centre, as in
:class:`boss_tutorial.behavior.four_way.FourWayStop`, whose geometry (stop-line polygons,
intersection box, scripted cars) the simulation reuses.

Mission: checkpoint 1 on the South Road, 2 just after the intersection on lane 2.1,
3 near the end of lane 2.1, behind the obstacle.

With ``back_road=True`` a fifth, two-way road (segment 5, the Back Road) joins the far end
of the West Road to the far end of the South Road around the south-west, with three
rounded corners: the network then has a loop, so a barrier across the South Road leaves
another way north (U-turn, Back Road, West Road, the four-way stop, a left turn). Its
exits are plain turns without stop signs. (The way round by the East Road would end in a
right turn at the intersection, whose radius, half a lane width, no car can drive.)

Coordinates: the RNDF is written in latitude / longitude about ``ORIGIN_LATLON``;
:func:`read_rndf` projects it back to local metres about the mean of all its points, so
the intersection centre ends up near, not exactly at, (0, 0). Everything downstream
(lanes, obstacle, scripted car) is placed from the parsed network, never from the numbers
written here.

Examples
--------
>>> net, mission = load_small_course()
>>> sorted(net.lanes), mission.checkpoints
(['1.1', '1.2', '2.1', '2.2', '3.1', '3.2', '4.1', '4.2'], [1, 2, 3])
>>> sorted(net.stops)
['1.1.12', '3.1.9', '4.1.9']
>>> net, _ = load_small_course(back_road=True)
>>> len(net.segments), sorted(e for e in net.graph.successors("1.2.12"))
(5, ['5.2.1'])
"""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

import numpy as np

from ..world.mdf import Mission, read_mdf
from ..world.rndf import FOOT, RoadNetwork, WGS84_A, WGS84_E2, read_rndf

#: Latitude / longitude the course is written about (the former George AFB, Victorville).
ORIGIN_LATLON = (34.5820, -117.3790)


def _inverse_projection(lat0: float, lon0: float):
    """metres (east, north) -> (lat, lon) for the equirectangular projection of rndf.py."""
    phi = math.radians(lat0)
    s2 = math.sin(phi) ** 2
    kx = WGS84_A / math.sqrt(1 - WGS84_E2 * s2) * math.cos(phi) * math.pi / 180.0
    ky = WGS84_A * (1 - WGS84_E2) / (1 - WGS84_E2 * s2) ** 1.5 * math.pi / 180.0
    return lambda x, y: (lat0 + y / ky, lon0 + x / kx)


def _stations(a: float, b: float, spacing: float) -> list:
    """Values from ``a`` to ``b`` every ``spacing`` on the multiples of ``spacing`` (ends
    included)."""
    step = spacing if b > a else -spacing
    inner = np.arange(math.floor(a / spacing) * spacing + step if b > a
                      else math.ceil(a / spacing) * spacing + step, b, step)
    inner = [float(v) for v in inner if abs(v - a) > 0.3 * spacing and abs(v - b) > 0.3 * spacing
             and (v - a) * (b - v) > 0]
    return [float(a)] + inner + [float(b)]


def back_road_centre(west_m: float, south_m: float, *, gap_m: float = 6.0,
                     radius_m: float = 15.0, out_m: float = 30.0, step_m: float = 5.0):
    """Centre-line of the Back Road (West Road end -> South Road start).

    It leaves the West Road's centre-line (y = 0) ``gap_m`` past its end heading west,
    turns left three times on arcs of ``radius_m`` (south, east, north) around a
    rectangle ``out_m`` beyond both roads, and ends ``gap_m`` before the South Road's
    start (x = 0) heading north. Points about every ``step_m``. (Built as the mirror
    image, x -> -x, of the same road drawn to the east with right turns.)

    Returns
    -------
    ndarray (n, 2)

    Examples
    --------
    >>> c = back_road_centre(80.0, 110.0)
    >>> [round(float(v), 1) for v in c[0]], [round(float(v), 1) for v in c[-1]]
    ([-86.0, 0.0], [0.0, -116.0])
    """
    east_m = west_m
    x0, y0 = east_m + gap_m, 0.0                   # start, heading east
    xe, ye = 0.0, -south_m - gap_m                 # end, heading north
    xr, yb = east_m + out_m, -south_m - out_m      # the east and south sides
    R = radius_m
    pieces = [((x0, y0), (xr - R, y0)),            # east along y = 0
              ("arc", (xr - R, y0 - R), math.pi / 2, 0.0),
              ((xr, y0 - R), (xr, yb + R)),        # south along x = xr
              ("arc", (xr - R, yb + R), 0.0, -math.pi / 2),
              ((xr - R, yb), (xe + R, yb)),        # west along y = yb
              ("arc", (xe + R, yb + R), -math.pi / 2, -math.pi),
              ((xe, yb + R), (xe, ye))]            # north along x = 0
    pts = []
    for piece in pieces:
        if piece[0] == "arc":
            _, (cx, cy), a0, a1 = piece
            n = max(int(math.ceil(abs(a1 - a0) * R / step_m)), 2)
            ang = np.linspace(a0, a1, n + 1)[1:-1]
            pts += [(cx + R * math.cos(a), cy + R * math.sin(a)) for a in ang]
        else:
            (ax, ay), (bx, by) = piece
            n = max(int(math.ceil(math.hypot(bx - ax, by - ay) / step_m)), 1)
            pts += [(ax + (bx - ax) * i / n, ay + (by - ay) * i / n) for i in range(n + 1)]
    return np.array(pts) * np.array([-1.0, 1.0]) + 0.0     # the mirror image (no -0.0)


def _offset(points: np.ndarray, d: float) -> np.ndarray:
    """The polyline shifted ``d`` metres to its right (vertex normals averaged)."""
    t = np.gradient(points, axis=0)
    t /= np.linalg.norm(t, axis=1)[:, None]
    right = np.column_stack([t[:, 1], -t[:, 0]])
    return points + d * right


def course_rndf(*, lane_width_ft: float = 13.0, spacing_m: float = 10.0,
                south_m: float = 110.0, north_m: float = 190.0, west_m: float = 80.0,
                east_m: float = 80.0, checkpoints_y=(-60.0, 20.0, 180.0),
                back_road: bool = False) -> tuple:
    """The RNDF and MDF texts of the small course.

    Parameters
    ----------
    lane_width_ft : float
        Lane width as the RNDF writes it (feet).
    spacing_m : float
        Waypoint spacing (m).
    south_m, north_m, west_m, east_m : float
        Length of each road from the intersection centre (m).
    checkpoints_y : three floats
        Northing (m) of checkpoints 1 (South Road, lane 1.1), 2 and 3 (lane 2.1); each is
        put on the nearest waypoint.
    back_road : bool
        Add segment 5, the two-way Back Road from the West Road's end to the South
        Road's start (:func:`back_road_centre`).

    Returns
    -------
    (str, str)
        RNDF text, MDF text.

    Raises
    ------
    ValueError
        For non-positive sizes or checkpoints that do not lie on their road.
    """
    for name, v in (("lane_width_ft", lane_width_ft), ("spacing_m", spacing_m),
                    ("south_m", south_m), ("north_m", north_m), ("west_m", west_m),
                    ("east_m", east_m)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ValueError(f"{name} must be a positive number, got {v!r}")
    W = lane_width_ft * FOOT
    if min(south_m, north_m, west_m, east_m) < W + 2 * spacing_m:
        raise ValueError("every road must be at least one lane width + two waypoint "
                         "spacings long")
    h = W / 2
    ys = _stations(-south_m, -W, spacing_m)            # South Road, northbound
    yn = _stations(W, north_m, spacing_m)              # North Road, northbound
    xw = _stations(-west_m, -W, spacing_m)             # West Road, eastbound
    xe = _stations(W, east_m, spacing_m)               # East Road, eastbound
    lanes = {
        "1.1": [(h, y) for y in ys],
        "1.2": [(-h, y) for y in reversed(ys)],
        "2.1": [(h, y) for y in yn],
        "2.2": [(-h, y) for y in yn],
        "3.1": [(x, -h) for x in xw],
        "3.2": [(x, h) for x in reversed(xw)],
        "4.1": [(x, h) for x in reversed(xe)],
        "4.2": [(x, -h) for x in xe],
    }

    if back_road:
        centre = back_road_centre(west_m, south_m)
        lanes["5.1"] = [tuple(map(float, p)) for p in _offset(centre, h)]
        lanes["5.2"] = [tuple(map(float, p)) for p in _offset(centre, -h)[::-1]]

    def last(lane):
        return f"{lane}.{len(lanes[lane])}"

    stops = {"1.1": last("1.1"), "3.1": last("3.1"), "4.1": last("4.1")}
    # straight through, right and left turns from every approach with a stop
    exits = {"1.1": ["2.1.1", "2.2.1", "4.2.1", "3.2.1"],
             "3.1": ["4.2.1", "1.2.1", "2.2.1"],
             "4.1": ["3.2.1", "2.1.1", "1.2.1"]}
    if back_road:
        exits.update({"3.2": ["5.1.1"], "5.1": ["1.1.1"], "1.2": ["5.2.1"],
                      "5.2": ["3.1.1"]})
        # the detour's left turn onto the North Road, into its right-hand lane (radius
        # 1.5 lane widths; into lane 2.2 it would be half as wide)
        exits["3.1"] = exits["3.1"] + ["2.1.1"]
    segments = (1, 2, 3, 4, 5) if back_road else (1, 2, 3, 4)
    cps = {}
    for cid, (lane, y) in enumerate(zip(("1.1", "2.1", "2.1"), checkpoints_y), start=1):
        pts = lanes[lane]
        j = int(np.argmin([abs(p[1] - y) for p in pts]))
        if abs(pts[j][1] - y) > spacing_m:
            raise ValueError(f"checkpoint {cid} at y = {y} m is not on lane {lane}")
        cps.setdefault(lane, []).append((f"{lane}.{j + 1}", cid))
    to_ll = _inverse_projection(*ORIGIN_LATLON)
    names = {1: "South_Road", 2: "North_Road", 3: "West_Road", 4: "East_Road",
             5: "Back_Road"}
    out = ["RNDF_name\tboss_tutorial_small_course", f"num_segments\t{len(segments)}",
           "num_zones\t0",
           "format_version\t1.0", "creation_date\t2026-12-13",
           "/* generated by boss_tutorial.sim.course [edu] */"]
    for seg in segments:
        out += [f"segment\t{seg}", "num_lanes\t2", f"segment_name\t{names[seg]}"]
        for k in (1, 2):
            lid = f"{seg}.{k}"
            pts = lanes[lid]
            out += [f"lane\t{lid}", f"num_waypoints\t{len(pts)}",
                    f"lane_width\t{lane_width_ft:g}",
                    "left_boundary\tdouble_yellow" if seg != 2 else "left_boundary\tsolid_white",
                    "right_boundary\tsolid_white"]
            out += [f"checkpoint\t{w}\t{c}" for w, c in cps.get(lid, [])]
            if lid in stops:
                out.append(f"stop\t{stops[lid]}")
            out += [f"exit\t{last(lid)}\t{dst}" for dst in exits.get(lid, [])]
            for i, (x, y) in enumerate(pts, start=1):
                lat, lon = to_ll(x, y)
                out.append(f"{lid}.{i}\t{lat:.8f}\t{lon:.8f}")
            out.append("end_lane")
        out.append("end_segment")
    out.append("end_file")
    mdf = ["MDF_name\tboss_tutorial_small_mission", "RNDF\tboss_tutorial_small_course",
           "format_version\t1.0", "creation_date\t2026-12-13", "checkpoints",
           f"num_checkpoints\t{len(checkpoints_y)}"]
    mdf += [str(c) for c in range(1, len(checkpoints_y) + 1)]
    mdf += ["end_checkpoints", "speed_limits", f"num_speed_limits\t{len(segments)}"]
    mdf += [f"{seg}\t5\t22" for seg in segments]     # 22 mph = 9.83 m/s
    mdf += ["end_speed_limits", "end_file"]
    return "\n".join(out) + "\n", "\n".join(mdf) + "\n"


def load_small_course(**kwargs) -> tuple:
    """Write the course's RNDF and MDF to a temporary folder and parse them.

    Parameters
    ----------
    **kwargs
        Passed to :func:`course_rndf`.

    Returns
    -------
    (RoadNetwork, Mission)
    """
    rndf_text, mdf_text = course_rndf(**kwargs)
    with tempfile.TemporaryDirectory() as tmp:
        rndf_path = Path(tmp) / "small_course.rndf"
        mdf_path = Path(tmp) / "small_course.mdf"
        rndf_path.write_text(rndf_text, encoding="ascii")
        mdf_path.write_text(mdf_text, encoding="ascii")
        net: RoadNetwork = read_rndf(rndf_path)
        mission: Mission = read_mdf(mdf_path, net)
    return net, mission
