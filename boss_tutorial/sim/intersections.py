"""Intersections read from an RNDF: stop lines, exits, the waiting areas and the box [edu].

An RNDF lists stop waypoints and exits, not intersections. Here an intersection is a
group of exit waypoints and stop waypoints that lie within ``radius_m`` of one another
(joined transitively), with at least one stop among them. Its **stop lines** are its stop
waypoints (their ids are the stop lines the precedence logic of
:mod:`boss_tutorial.behavior.precedence` counts); before each stop line lies its
**waiting area**, a rectangle along the lane (a car in it is queued at that line); the
**box** is the convex hull of its exits' ends, widened by half a lane: a car in it is
crossing. DARPA's rules give the four-way stop's order: first to stop, first to go.

Examples
--------
>>> from boss_tutorial.world.rndf import load_course
>>> net = load_course("final_event")
>>> xs = find_intersections(net)
>>> [x.stops for x in xs if len(x.stops) == 4]
[('11.1.4', '11.2.23', '14.1.11', '14.2.11'), ('11.1.17', '11.2.10', '12.1.24', '12.2.12')]
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import networkx as nx
import numpy as np

from ..world.inflation import box_polygon
from ..world.rndf import natural_key


@dataclass(frozen=True)
class Intersection:
    """One intersection of the road network.

    Attributes
    ----------
    stops : tuple of str
        Its stop waypoints (the stop lines), sorted.
    exits : tuple of (str, str)
        The exits leaving its waypoints.
    areas : dict
        Stop waypoint -> (4, 2) polygon of the waiting area before the line.
    box : ndarray (k, 2)
        The conflict zone (convex polygon).
    """

    stops: tuple
    exits: tuple
    areas: dict
    box: np.ndarray

    @property
    def center(self) -> tuple:
        return tuple(float(v) for v in self.box.mean(axis=0))


def convex_hull(points) -> np.ndarray:
    """Convex hull (counter-clockwise) of 2-D points, Andrew's monotone chain.

    Examples
    --------
    >>> convex_hull([(0, 0), (1, 0), (1, 1), (0, 1), (0.5, 0.5)]).tolist()
    [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
    """
    pts = sorted(set(map(tuple, np.asarray(points, dtype=float).tolist())))
    if len(pts) <= 2:
        return np.array(pts)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def _widen(poly: np.ndarray, margin: float) -> np.ndarray:
    """The polygon's points pushed ``margin`` metres away from its centroid."""
    c = poly.mean(axis=0)
    d = poly - c
    n = np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-9)
    return poly + d / n[:, None] * margin


def find_intersections(net, radius_m: float = 30.0, area_m: float = 9.0) -> list:
    """The intersections of ``net`` (see the module).

    Parameters
    ----------
    net : RoadNetwork
    radius_m : float
        Exit and stop waypoints closer than this belong to one intersection.
    area_m : float
        Length of a stop line's waiting area (m).

    Returns
    -------
    list of Intersection
        Sorted by their first stop line.
    """
    if not (isinstance(radius_m, (int, float)) and math.isfinite(radius_m) and radius_m > 0):
        raise ValueError(f"radius_m must be a positive number, got {radius_m!r}")
    kind = net.graph.nodes
    srcs = sorted({e.src for e in net.exits if kind[e.src]["kind"] == "lane"} | set(net.stops),
                  key=natural_key)
    xy = np.array([net.xy(w) for w in srcs])
    G = nx.Graph()
    G.add_nodes_from(srcs)
    for i in range(len(srcs)):
        d = np.hypot(*(xy[i + 1:] - xy[i]).T)
        G.add_edges_from((srcs[i], srcs[i + 1 + j]) for j in np.flatnonzero(d < radius_m))
    out = []
    for comp in nx.connected_components(G):
        stops = tuple(sorted((w for w in comp if w in net.stops), key=natural_key))
        if not stops:
            continue
        exits = tuple((e.src, e.dst) for e in net.exits if e.src in comp)
        pts = [net.xy(w) for w in comp] + [net.xy(d) for _, d in exits]
        width = max((net.lanes[kind[w]["lane"]].width_m or 4.0) for w in stops)
        hull = convex_hull(pts)
        if len(hull) < 3:        # one stop and nothing else: a small square about it
            x, y = net.xy(stops[0])
            hull = np.array([(x - 1, y - 1), (x + 1, y - 1), (x + 1, y + 1), (x - 1, y + 1)])
        areas = {}
        for w in stops:
            lane = net.lanes[kind[w]["lane"]]
            ids = [p.id for p in lane.waypoints]
            i = ids.index(w)
            a = np.array(net.xy(ids[i - 1] if i > 0 else ids[i + 1]), dtype=float)
            b = np.array(net.xy(w), dtype=float)
            t = (b - a) if i > 0 else (a - b)
            t = t / np.linalg.norm(t)
            th = math.atan2(t[1], t[0])
            c = b - t * (area_m / 2 - 0.5)
            areas[w] = box_polygon(c[0], c[1], th, area_m, lane.width_m or 4.0)
        out.append(Intersection(stops, exits, areas, _widen(hull, width / 2)))
    return sorted(out, key=lambda x: natural_key(x.stops[0]))
