"""The road's cost map, built window by window around Boss [edu].

The Final Event course is about 2 x 1.2 km: a cost map of all of it at 0.5 m is ten
million cells, of which a planner reads the 160 x 160 around Boss. :class:`RoadMap` keeps
the road's geometry instead (lane centre-lines with their half widths, zone perimeters)
and computes the cells of a window when one is asked for, in tiles that are kept once
computed (Boss drives on, the tiles behind it are not recomputed when it turns back).

Every cell lies on one global lattice: cell ``(i, j)`` covers ``[i r, (i + 1) r) x
[j r, (j + 1) r)``, so a window is a slice of the map one would get for the whole course at
once (:func:`boss_tutorial.motion.onroad.road_costmap`, whose origin is a multiple of the
resolution too): a cell is road (cost 1) when it lies within its half width of some
centre-line or inside a zone's perimeter, off-road (lethal) otherwise.

An RNDF lane is a polyline of sparse waypoints, and a car cannot follow a polyline's
corner: :func:`road_map` paves the inside of every corner (:func:`polyline_corners`) and
of every exit's turn, and :func:`round_corners` gives the planner a reference line with
the corners replaced by arcs that lie on that paved road.

Examples
--------
>>> from boss_tutorial.world.tracks import Lane
>>> rm = RoadMap([Lane([(0.0, 0.0), (10.0, 0.0)])], [2.0], resolution=1.0)
>>> cm = rm.window(4, -3, 1, 6)          # the column x = 4.5 m, rows y = -2.5 .. 2.5
>>> np.isinf(cm.cost[:, 0]).tolist()
[True, False, False, False, False, True]
"""

from __future__ import annotations

import math

import numpy as np

from ..world.costmap import CostMap


def _points_in_polygon(pts: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Even-odd rule: which of ``pts`` (n, 2) lie inside the polygon (m, 2)."""
    x, y = pts[:, 0], pts[:, 1]
    inside = np.zeros(len(pts), dtype=bool)
    for (x0, y0), (x1, y1) in zip(poly, np.roll(poly, -1, axis=0)):
        crosses = (y0 > y) != (y1 > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            xc = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
        inside ^= crosses & (x < xc)
    return inside


class RoadMap:
    """Road geometry, and its cost map for any window of the global cell lattice.

    Parameters
    ----------
    lanes : sequence of Lane
        Centre-lines (lanes and the straight connectors of exits).
    half_widths : sequence of float
        Half of the drivable width about each centre-line (m, > 0).
    zones : sequence of (m, 2) arrays, optional
        Polygons whose inside is drivable (zone perimeters, paved corners).
    resolution : float
        Cell size (m).
    tile : int
        Tiles of ``tile x tile`` cells are computed and kept.

    Raises
    ------
    ValueError
        For no lanes, a count of half widths that differs, a non-positive half width,
        resolution or tile.
    """

    def __init__(self, lanes, half_widths, zones=(), *, resolution: float = 0.5,
                 tile: int = 64):
        lanes, half_widths = list(lanes), [float(w) for w in half_widths]
        if not lanes:
            raise ValueError("RoadMap needs at least one lane")
        if len(half_widths) != len(lanes):
            raise ValueError(f"half_widths has {len(half_widths)} entries for "
                             f"{len(lanes)} lanes")
        if not all(math.isfinite(w) and w > 0 for w in half_widths):
            raise ValueError(f"half widths must be positive numbers, got {half_widths}")
        if not (isinstance(resolution, (int, float)) and math.isfinite(resolution)
                and resolution > 0):
            raise ValueError(f"resolution must be a positive number, got {resolution!r}")
        if isinstance(tile, bool) or not isinstance(tile, int) or tile < 1:
            raise ValueError(f"tile must be a positive integer, got {tile!r}")
        a = np.vstack([ln.points[:-1] for ln in lanes])
        b = np.vstack([ln.points[1:] for ln in lanes])
        self._a, self._b = a, b
        self._hw = np.concatenate([np.full(len(ln.points) - 1, w)
                                   for ln, w in zip(lanes, half_widths)])
        lo, hi = np.minimum(a, b) - self._hw[:, None], np.maximum(a, b) + self._hw[:, None]
        self._lo, self._hi = lo, hi
        self.zones = [np.asarray(z, dtype=float) for z in zones]
        self.resolution = float(resolution)
        self.tile = tile
        self._tiles: dict = {}
        self.tiles_computed = 0

    def _tile(self, ti: int, tj: int) -> np.ndarray:
        """Lethal mask (tile, tile) of tile (ti, tj): rows are y, columns x."""
        key = (ti, tj)
        if key in self._tiles:
            return self._tiles[key]
        r, n = self.resolution, self.tile
        x0, y0 = ti * n * r, tj * n * r
        x1, y1 = x0 + n * r, y0 + n * r
        near = np.flatnonzero((self._hi[:, 0] >= x0) & (self._lo[:, 0] <= x1)
                              & (self._hi[:, 1] >= y0) & (self._lo[:, 1] <= y1))
        xs = x0 + (np.arange(n) + 0.5) * r
        ys = y0 + (np.arange(n) + 0.5) * r
        X, Y = np.meshgrid(xs, ys)
        cells = np.column_stack([X.ravel(), Y.ravel()])
        free = np.zeros(len(cells), dtype=bool)
        if len(near):
            a, b, hw = self._a[near], self._b[near], self._hw[near]
            ab = b - a
            rel = cells[:, None, :] - a[None]
            t = np.clip(np.einsum("nmk,mk->nm", rel, ab) /
                        np.maximum(np.einsum("mk,mk->m", ab, ab), 1e-12), 0.0, 1.0)
            d = np.hypot(*(rel - t[..., None] * ab[None]).transpose(2, 0, 1))
            free = np.any(d <= hw[None], axis=1)
        for z in self.zones:
            if (z[:, 0].max() >= x0 and z[:, 0].min() <= x1 and z[:, 1].max() >= y0
                    and z[:, 1].min() <= y1):
                free |= _points_in_polygon(cells, z)
        mask = ~free.reshape(n, n)
        self._tiles[key] = mask
        self.tiles_computed += 1
        return mask

    def window(self, ix0: int, iy0: int, width: int, height: int) -> CostMap:
        """The road's cost map on cells ``ix0 .. ix0 + width - 1`` (x) by ``iy0 ..``
        (y) of the global lattice: 1 on the road, ``inf`` off it.

        Raises
        ------
        ValueError
            For a width or height below 1.
        """
        if width < 1 or height < 1:
            raise ValueError(f"a window needs at least one cell, got {width} x {height}")
        n = self.tile
        ti0, tj0 = ix0 // n, iy0 // n
        ti1, tj1 = (ix0 + width - 1) // n, (iy0 + height - 1) // n
        rows = [np.hstack([self._tile(ti, tj) for ti in range(ti0, ti1 + 1)])
                for tj in range(tj0, tj1 + 1)]
        big = np.vstack(rows)
        ox, oy = ix0 - ti0 * n, iy0 - tj0 * n
        lethal = big[oy:oy + height, ox:ox + width]
        r = self.resolution
        return CostMap(np.where(lethal, np.inf, 1.0), r, (ix0 * r, iy0 * r))

    def cell(self, x: float, y: float) -> tuple:
        """The global cell ``(ix, iy)`` holding point ``(x, y)``."""
        r = self.resolution
        return int(math.floor(x / r)), int(math.floor(y / r))


def road_map(net, lane_width_m: float, shoulder_m: float = 1.0,
             resolution_m: float = 0.5, corner_m: float = 12.0) -> RoadMap:
    """The :class:`RoadMap` of an RNDF: every lane (its RNDF width, else
    ``lane_width_m``, plus a ``shoulder_m`` shoulder each side [edu]), the straight
    connector of every exit (as wide as the wider of its two lanes), the zones'
    perimeters and, at every exit between lanes, the paved corner: the quadrilateral of
    the exit's two waypoints and the points ``corner_m`` back along the lane it leaves
    and ahead along the lane it enters [edu] (a turn cuts its corner).

    Examples
    --------
    >>> from boss_tutorial.world.rndf import load_course
    >>> rm = road_map(load_course("final_event"), 3.66)
    >>> ix, iy = rm.cell(*load_course("final_event").xy("11.1.4"))
    >>> float(rm.window(ix, iy, 1, 1).cost[0, 0])       # a stop line is on the road
    1.0
    """
    from ..world.tracks import Lane

    def width(node):
        lane = net.graph.nodes[node]["lane"]
        return (net.lanes[lane].width_m or lane_width_m) if lane in net.lanes else 0.0

    lanes, half = [], []
    for lid, ln in net.lanes.items():
        lanes.append(Lane([w.xy for w in ln.waypoints], lane_id=lid))
        half.append((ln.width_m or lane_width_m) / 2 + shoulder_m)
    for e in net.exits:
        a, b = net.xy(e.src), net.xy(e.dst)
        if math.dist(a, b) > 1e-6:
            lanes.append(Lane([a, b]))
            half.append(max(width(e.src), width(e.dst), lane_width_m) / 2 + shoulder_m)
    areas = [np.array([w.xy for w in z.perimeter.points]) for z in net.zones.values()]
    by_id = {ln.lane_id: ln for ln in lanes if ln.lane_id is not None}
    for e in net.exits:
        la, lb = (net.graph.nodes[w]["lane"] for w in (e.src, e.dst))
        if la not in by_id or lb not in by_id:
            continue
        a, b = by_id[la], by_id[lb]
        ia = [w.id for w in net.lanes[la].waypoints].index(e.src)
        ib = [w.id for w in net.lanes[lb].waypoints].index(e.dst)
        back = a.position_at(max(a.s[ia] - corner_m, 0.0))
        ahead = b.position_at(min(b.s[ib] + corner_m, b.length))
        quad = np.array([back, net.xy(e.src), net.xy(e.dst), ahead], dtype=float)
        u, w = quad[1] - quad[0], quad[3] - quad[0]
        if abs(u[0] * w[1] - u[1] * w[0]) > 1.0:        # not a straight line
            areas.append(quad)
    for ln in by_id.values():
        areas += polyline_corners(ln.points, corner_m)
    return RoadMap(lanes, half, areas, resolution=resolution_m)


def polyline_corners(points, corner_m: float = 12.0, min_turn_rad: float = 0.05) -> list:
    """The paved inside of every corner of a lane's polyline [edu]: the triangle of the
    corner waypoint and the points ``corner_m`` back and ahead along its two segments (at
    most half of each, so that neighbouring corners do not overlap, and at least half
    the shorter one: the ends of the arc tangent to both segments that
    :func:`boss_tutorial.sim.drive.corner_speed` takes for the road's curve).

    An RNDF lane is a polyline of sparse waypoints; the road between them is a curve, and
    a car that follows it cuts each corner of the polyline on its inside. Only the band
    of half a lane width (plus the shoulder) about the polyline would leave a car no room
    to turn there (the inside of a corner is a sharp notch), so the triangle that a curve
    tangent to both segments sweeps through is road too. Corners that turn less than
    ``min_turn_rad`` add nothing.

    Examples
    --------
    >>> [t.round(1).tolist() for t in polyline_corners([(0, 0), (20, 0), (20, 20)])]
    [[[10.0, 0.0], [20.0, 0.0], [20.0, 10.0]]]
    """
    pts = np.asarray(points, dtype=float)
    out = []
    for i in range(1, len(pts) - 1):
        u, w = pts[i] - pts[i - 1], pts[i + 1] - pts[i]
        lu, lw = float(np.hypot(*u)), float(np.hypot(*w))
        if lu < 1e-9 or lw < 1e-9:
            continue
        turn = abs(math.atan2(u[0] * w[1] - u[1] * w[0], float(u @ w)))
        if turn < min_turn_rad:
            continue
        arc = min(lu, lw) / 2           # where the arc tangent to both segments meets them
        back = pts[i] - u / lu * max(min(corner_m, lu / 2), arc)
        ahead = pts[i] + w / lw * max(min(corner_m, lw / 2), arc)
        out.append(np.array([back, pts[i], ahead]))
    return out


def round_corners(lane, step_m: float = 1.0):
    """The lane's polyline with every corner replaced by the arc tangent to both of its
    segments at half the shorter one from the corner [edu]: the curve
    :func:`boss_tutorial.sim.drive.corner_speed` assumes and :func:`polyline_corners` pave.

    The on-road planner places its goals along the reference line with the line's
    heading; on a polyline the heading turns gradually between segment midpoints while
    the position follows the segments, so a goal just before a corner points across the
    road and every trajectory to it leaves the lane. On the rounded line position and
    heading agree.

    Examples
    --------
    >>> from boss_tutorial.world.tracks import Lane
    >>> r = round_corners(Lane([(0.0, 0.0), (20.0, 0.0), (20.0, 20.0)]))
    >>> round(r.length, 2), [round(float(v), 2) for v in r.pose_at(r.length / 2)]
    (35.7, [17.07, 2.93, 0.79])
    """
    from ..world.tracks import Lane

    pts = lane.points
    out = [pts[0]]
    for i in range(1, len(pts) - 1):
        u, w = pts[i] - pts[i - 1], pts[i + 1] - pts[i]
        lu, lw = float(np.hypot(*u)), float(np.hypot(*w))
        u, w = u / lu, w / lw
        turn = math.atan2(u[0] * w[1] - u[1] * w[0], float(u @ w))
        if abs(turn) < 1e-3:
            out.append(pts[i])
            continue
        a = min(lu, lw) / 2
        R = a / math.tan(abs(turn) / 2)
        side = math.copysign(1.0, turn)
        centre = pts[i] - a * u + side * R * np.array([-u[1], u[0]])
        th0 = math.atan2(u[1], u[0])
        n = max(2, int(math.ceil(R * abs(turn) / step_m)) + 1)
        th = th0 + np.linspace(0.0, turn, n)
        out += list(centre + side * R * np.column_stack([np.sin(th), -np.cos(th)]))
    out.append(pts[-1])
    keep = [out[0]]
    for p in out[1:]:
        if np.hypot(*(p - keep[-1])) > 1e-6:
            keep.append(p)
    return Lane(np.array(keep), lane_id=lane.lane_id)

