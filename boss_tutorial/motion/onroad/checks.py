"""Collision checks of the on-road planner: geometry, the static world (a cost map),
the cars' predictions in space and time, the lead car, and the road's cost map.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...world.costmap import CostMap
from ...world.inflation import (
    Footprint,
    Polygon,
    box_polygon,
    distance_transform,
    inflation_costs,
    rasterize,
)
from ...world.tracks import Lane, Prediction, Track, predict
from ..vehicle import Trajectory, wrap_angle
from .params import REJ_DYNAMIC, REJ_GAP, Candidate, EgoState, OnRoadParams, _as_lane, _finite

# --------------------------------------------------------------------------- geometry
def lane_curvature(lane: Lane, s, h: float = 1.0):
    """Curvature (1/m) of a lane centre-line at arc length ``s``: ``dtheta/ds`` by central
    differences of :meth:`Lane.heading_at` over ``+-h`` metres (``Lane`` has no curvature
    of its own).

    Examples
    --------
    >>> lane = Lane.arc((0.0, 0.0), 50.0, -math.pi / 2, math.pi / 2)
    >>> round(float(lane_curvature(lane, 30.0)), 4)
    0.02
    """
    s = np.asarray(s, dtype=float)
    lo = np.clip(s - h, 0.0, lane.length)
    hi = np.clip(s + h, 0.0, lane.length)
    hi = np.where(hi - lo < 1e-9, lo + 1e-9, hi)
    dth = wrap_angle(lane.heading_at(hi) - lane.heading_at(lo))
    return dth / (hi - lo)


def offset_pose(lane: Lane, s: float, d: float) -> tuple:
    """World pose ``(x, y, theta)`` at station ``s`` of ``lane``, ``d`` metres to its left."""
    x, y, th = (float(v) for v in lane.pose_at(s))
    return (x - d * math.sin(th), y + d * math.cos(th), th)


def to_local(pose, point) -> tuple:
    """``point = (x, y, theta)`` in the frame of ``pose`` (origin at it, x along its heading)."""
    x0, y0, th0 = pose
    c, s = math.cos(th0), math.sin(th0)
    dx, dy = point[0] - x0, point[1] - y0
    return (c * dx + s * dy, -s * dx + c * dy, float(wrap_angle(point[2] - th0)))


def _segment_distances(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance from each point (n, 2) to each segment a_j b_j (m, 2): shape (n, m)."""
    ab = b - a
    ap = points[:, None, :] - a[None, :, :]
    u = np.clip(np.einsum("nmk,mk->nm", ap, ab) / np.einsum("mk,mk->m", ab, ab), 0.0, 1.0)
    foot = a[None] + u[..., None] * ab[None]
    return np.hypot(*(points[:, None, :] - foot).transpose(2, 0, 1))


def polygons_overlap(p: np.ndarray, q: np.ndarray) -> bool:
    """Separating-axis test for two convex polygons (vertices (n, 2), (m, 2)).

    Examples
    --------
    >>> a = box_polygon(0.0, 0.0, 0.0, 2.0, 2.0)
    >>> polygons_overlap(a, box_polygon(1.5, 0.0, 0.5, 2.0, 2.0)), \\
    ...     polygons_overlap(a, box_polygon(3.5, 0.0, 0.0, 2.0, 2.0))
    (True, False)
    """
    for poly in (p, q):
        e = np.roll(poly, -1, axis=0) - poly
        normals = np.column_stack([-e[:, 1], e[:, 0]])
        pp, qq = p @ normals.T, q @ normals.T
        if np.any((pp.max(axis=0) < qq.min(axis=0)) | (qq.max(axis=0) < pp.min(axis=0))):
            return False
    return True


def polygon_distance(p: np.ndarray, q: np.ndarray) -> float:
    """Clearance (m) between two convex polygons; 0 when they overlap.

    Examples
    --------
    >>> polygon_distance(box_polygon(0.0, 0.0, 0.0, 2.0, 2.0), box_polygon(4.0, 0.0, 0.0, 2.0, 2.0))
    2.0
    """
    if polygons_overlap(p, q):
        return 0.0
    d1 = _segment_distances(p, q, np.roll(q, -1, axis=0)).min()
    d2 = _segment_distances(q, p, np.roll(p, -1, axis=0)).min()
    return float(min(d1, d2))


# --------------------------------------------------------------------------- world
@dataclass
class StaticWorld:
    """The static cost map with what the planner derives from it once per cycle.

    Attributes
    ----------
    costmap : CostMap
        ``inf`` cells are lethal (obstacles, off-road), ``> 1`` dangerous.
    distance : ndarray
        Distance (m) from each cell centre to the nearest lethal cell centre.
    centre_cost : ndarray
        Normalised obstacle cost in [0, 1] for the footprint *centre* in each cell: the
        inflation multiplier (design choices §0.4) or the map's own dangerous cost, whichever is
        larger, mapped by ``(c - 1) / (dangerous_cost - 1)``.
    inflation_cost, map_cost : ndarray
        Its two parts, the inflation alone and the map's own cost alone.
    """

    costmap: CostMap
    footprint: Footprint
    dangerous_cost: float = 50.0

    def __post_init__(self):
        cm = self.costmap
        lethal = np.isinf(cm.cost)
        self.distance = (distance_transform(lethal, cm.resolution) if lethal.any()
                         else np.full(cm.cost.shape, np.inf))
        self.inflation_cost = self._inflation(self.distance)
        own = np.where(np.isinf(cm.cost), self.dangerous_cost, cm.cost)
        self.map_cost = np.clip((own - 1.0) / (self.dangerous_cost - 1.0), 0.0, 1.0)
        self.centre_cost = np.maximum(self.inflation_cost, self.map_cost)

    def _inflation(self, distance) -> np.ndarray:
        """Normalised inflation cost in [0, 1] of a footprint centre ``distance`` m from
        the nearest lethal cell: ``(c - 1) / (dangerous_cost - 1)``."""
        centre = Footprint(self.footprint.length, self.footprint.width,
                           self.footprint.rear_overhang, "center")
        c = inflation_costs(np.asarray(distance, dtype=float), centre.r_in, centre.r_circ,
                            dangerous_cost=self.dangerous_cost)
        c = np.where(np.isinf(c), self.dangerous_cost, c)
        return np.clip((c - 1.0) / (self.dangerous_cost - 1.0), 0.0, 1.0)

    def cell_of(self, x, y):
        """Cell indices (ix, iy) of world points (clipped to the map) and an inside mask."""
        cm = self.costmap
        ix = np.floor((np.asarray(x) - cm.origin[0]) / cm.resolution).astype(int)
        iy = np.floor((np.asarray(y) - cm.origin[1]) / cm.resolution).astype(int)
        inside = (ix >= 0) & (ix < cm.width) & (iy >= 0) & (iy < cm.height)
        return np.clip(ix, 0, cm.width - 1), np.clip(iy, 0, cm.height - 1), inside

    def footprint_hits(self, polygon: np.ndarray) -> bool:
        """True if the convex polygon overlaps a lethal cell or leaves the map."""
        cm = self.costmap
        r = cm.resolution
        lo = np.floor((polygon.min(axis=0) - cm.origin) / r).astype(int)
        hi = np.floor((polygon.max(axis=0) - cm.origin) / r).astype(int)
        if lo[0] < 0 or lo[1] < 0 or hi[0] >= cm.width or hi[1] >= cm.height:
            return True  # off the map: unknown space is not driven into
        sub = np.isinf(cm.cost[lo[1]:hi[1] + 1, lo[0]:hi[0] + 1])
        if not sub.any():
            return False
        origin = (cm.origin[0] + lo[0] * r, cm.origin[1] + lo[1] * r)
        mask = rasterize(Polygon(polygon), sub.shape, r, origin)
        return bool((mask & sub).any())

    def first_collision(self, poses: np.ndarray, margin: float) -> int:
        """Index of the first pose (rear axle, (n, 3)) whose footprint grown by ``margin``
        touches a lethal cell, or -1. Poses far from every lethal cell are skipped by the
        distance map (exact: the skip keeps a cell diagonal of slack)."""
        fp = self.footprint
        shift = fp.length / 2 - fp.rear_overhang
        cx = poses[:, 0] + shift * np.cos(poses[:, 2])
        cy = poses[:, 1] + shift * np.sin(poses[:, 2])
        ix, iy, inside = self.cell_of(cx, cy)
        slack = self.costmap.resolution * math.sqrt(2)
        r_out = math.hypot(fp.length / 2 + margin, fp.width / 2 + margin)
        near = ~inside | (self.distance[iy, ix] < r_out + slack)
        # In a narrow lane every pose is "near" a curb by the circle around the whole
        # footprint; three smaller circles cover it too (its thirds along its length), and
        # a pose whose three circles are each clear of every lethal cell is clear (exact,
        # with the same slack): only the rest is rasterised.
        n = 3
        L, Wd = fp.length + 2 * margin, fp.width + 2 * margin
        r_part = math.hypot(L / (2 * n), Wd / 2)
        cm = self.costmap
        x0, y0 = cm.origin
        x1, y1 = x0 + cm.width * cm.resolution, y0 + cm.height * cm.resolution
        clear = np.ones(len(poses), dtype=bool)
        for j in range(n):
            u = -L / 2 + L * (j + 0.5) / n           # along the footprint from its centre
            px, py = cx + u * np.cos(poses[:, 2]), cy + u * np.sin(poses[:, 2])
            jx, jy, _ = self.cell_of(px, py)
            within = ((px - r_part > x0) & (px + r_part < x1) & (py - r_part > y0)
                      & (py + r_part < y1))          # the circle lies inside the map
            clear &= within & (self.distance[jy, jx] >= r_part + slack)
        near &= ~clear
        for k in np.flatnonzero(near):
            poly = box_polygon(cx[k], cy[k], poses[k, 2], fp.length + 2 * margin,
                               fp.width + 2 * margin)
            if self.footprint_hits(poly):
                return int(k)
        return -1

    def mean_cost(self, poses: np.ndarray) -> float:
        """Mean normalised obstacle cost at the footprint centres of ``poses``."""
        fp = self.footprint
        shift = fp.length / 2 - fp.rear_overhang
        ix, iy, inside = self.cell_of(poses[:, 0] + shift * np.cos(poses[:, 2]),
                                      poses[:, 1] + shift * np.sin(poses[:, 2]))
        return float(np.where(inside, self.centre_cost[iy, ix], 1.0).mean())

    def mean_cost_beyond_curbs(self, poses: np.ndarray, lanes, lane_width_m: float) -> float:
        """:meth:`mean_cost` less what the lanes' own curbs cost: the obstacle term.

        A lane of width ``W`` has its curbs ``W/2`` from its centre-line (as
        :func:`road_costmap` draws them). A footprint centre ``|d|`` from the nearest
        centre-line of ``lanes`` is then ``W/2 - |d|`` from a curb, which costs
        :meth:`_inflation` of that; only the inflation above it counts (the map's own
        dangerous cost counts in full). So the curbs of the lane do not push Boss off
        its centre-line (in a 4 m lane a curb's inflation is at its maximum there),
        while an obstacle nearer than the curbs still does.
        """
        fp = self.footprint
        shift = fp.length / 2 - fp.rear_overhang
        cx = poses[:, 0] + shift * np.cos(poses[:, 2])
        cy = poses[:, 1] + shift * np.sin(poses[:, 2])
        ix, iy, inside = self.cell_of(cx, cy)
        pts = np.column_stack([cx, cy])
        d = np.min([_segment_distances(pts, ln.points[:-1], ln.points[1:]).min(axis=1)
                    for ln in lanes], axis=0)
        curb = self._inflation(np.maximum(0.0, lane_width_m / 2 - d))
        # the map's own dangerous cells count in full
        c = np.maximum(self.inflation_cost[iy, ix] - curb, self.map_cost[iy, ix])
        return float(np.where(inside, c, 1.0).mean())


# --------------------------------------------------------------------------- moving cars
def _trajectory_poses(tr: Trajectory, step: float) -> np.ndarray:
    """Rear-axle poses every ``step`` metres along ``tr`` (and at its end)."""
    n = max(2, int(math.ceil(tr.length_m / step)) + 1)
    s = np.linspace(0.0, tr.length_m, n)
    return np.column_stack([np.interp(s, tr.s_m, tr.x_m), np.interp(s, tr.s_m, tr.y_m),
                            np.interp(s, tr.s_m, tr.theta_rad)]), s


def _continuation(lane: Lane, s_goal: float, d: float, dist) -> np.ndarray:
    """Poses ``dist`` metres past the goal along the offset curve ``d`` of ``lane``."""
    dist = np.atleast_1d(np.asarray(dist, dtype=float))
    x, y, th = lane.pose_at(s_goal + dist)
    x, y, th = np.asarray(x), np.asarray(y), np.asarray(th)
    return np.column_stack([x - d * np.sin(th), y + d * np.cos(th), th])


def _ego_poses_at(cand: Candidate, lane: Lane, s_goal: float, d: float,
                  t: np.ndarray) -> np.ndarray:
    """Ego rear-axle poses at times ``t``: along the trajectory by the profile, then along
    the goal's offset curve at the final speed (standing if the profile stops)."""
    tr, prof = cand.trajectory, cand.profile
    T = prof.total_time_s
    inside = t <= T
    s_in, _ = prof.at_time(np.minimum(t, T if math.isfinite(T) else t.max()))
    s_in = np.minimum(np.asarray(s_in, dtype=float), tr.length_m)
    poses = np.column_stack([np.interp(s_in, tr.s_m, tr.x_m), np.interp(s_in, tr.s_m, tr.y_m),
                             np.interp(s_in, tr.s_m, tr.theta_rad)])
    if (~inside).any() and prof.v_final_mps > 0:
        extra = prof.v_final_mps * (t[~inside] - T)
        poses[~inside] = _continuation(lane, s_goal, d, extra)
    return poses


def _ego_box(pose, fp: Footprint, margin: float = 0.0) -> np.ndarray:
    shift = fp.length / 2 - fp.rear_overhang
    x, y, th = pose
    return box_polygon(x + shift * math.cos(th), y + shift * math.sin(th), th,
                       fp.length + 2 * margin, fp.width + 2 * margin)


@dataclass
class _Moving:
    track: Track
    prediction: Prediction
    boxes: list          # footprints at each t_k
    s_m: np.ndarray      # station on the desired lane at each t_k
    d_m: np.ndarray      # lateral offset on the desired lane at each t_k
    same_direction: bool
    oncoming: bool


def _relative_heading(track: Track, lane: Lane) -> float:
    """|track heading - lane heading| at the track's projection, in [0, pi]."""
    s, _ = lane.project(track.pose[0], track.pose[1])
    return abs(float(wrap_angle(track.pose[2] - lane.heading_at(s))))


def collision_window_s(track: Track, lane, params: OnRoadParams | None = None) -> float:
    """How far ahead a predicted overlap with ``track`` rejects a trajectory (s).

    ``T_safe_s`` for most cars; the whole ``horizon_s`` for an oncoming one (moving, heading
    within 45 degrees of the opposite of the lane's), which closes at the sum of both speeds
    and would drive into a Boss that has stopped.

    Examples
    --------
    >>> lane = Lane([(0.0, 0.0), (100.0, 0.0)])
    >>> p = OnRoadParams()
    >>> collision_window_s(Track("a", (50.0, 0.0, math.pi), speed=8.0), lane, p)
    6.0
    >>> collision_window_s(Track("b", (50.0, 0.0, 0.0), speed=8.0), lane, p)
    3.0
    """
    params = OnRoadParams() if params is None else params
    lane = _as_lane(lane, "lane")
    oncoming = _relative_heading(track, lane) > 3 * math.pi / 4 and track.is_moving
    return params.horizon_s if oncoming else params.T_safe_s


def _moving(tracks, lane: Lane, params: OnRoadParams) -> list:
    out = []
    for tr in tracks:
        if not isinstance(tr, Track):
            raise TypeError(f"tracks must be Track objects, got {type(tr).__name__}")
        pr = predict(tr, params.horizon_s, params.dt_s)
        sd = np.array([lane.project(x, y) for x, y in zip(pr.x, pr.y)])
        rel = _relative_heading(tr, lane)
        out.append(_Moving(tr, pr, [tr.footprint(p) for p in pr.poses()], sd[:, 0], sd[:, 1],
                           rel < math.pi / 4, rel > 3 * math.pi / 4 and tr.is_moving))
    return out


def _lead_for(cand_d: float, s_e: float, movers: list, fp: Footprint, margin: float):
    """The nearest same-direction car ahead whose lateral band overlaps the goal's."""
    front = fp.length - fp.rear_overhang
    best = None
    for m in movers:
        if not m.same_direction:
            continue
        half = (fp.width + m.track.width) / 2 + margin
        if abs(m.d_m[0] - cand_d) >= half or m.s_m[0] <= s_e:
            continue
        gap = m.s_m[0] - s_e - front - m.track.length / 2
        if best is None or gap < best[0]:
            best = (gap, m)
    return best


def _dynamic_check(cand: Candidate, ego: EgoState, lane: Lane, gl: Lane, s_g: float, d: float,
                   movers: list, fp: Footprint, params: OnRoadParams, lead, s_e: float):
    """Space-time check of ``cand.profile``: returns (rejection, reason, conflict time, phi)."""
    t = np.arange(int(round(params.horizon_s / params.dt_s)) + 1) * params.dt_s
    poses = _ego_poses_at(cand, gl, s_g, d, t)
    cand.t_s, cand.poses = t, poses
    if not movers:
        return "", "", math.nan, 0.0
    phi = np.zeros(len(t))
    front = fp.length - fp.rear_overhang
    for k in range(len(t)):
        box = _ego_box(poses[k], fp)
        for m in movers:
            kk = min(k, len(m.boxes) - 1)
            other = box_polygon(m.prediction.x[kk], m.prediction.y[kk], m.prediction.theta[kk],
                                m.track.length + 2 * params.dynamic_margin_m,
                                m.track.width + 2 * params.dynamic_margin_m)
            clear = polygon_distance(box, m.boxes[kk])
            phi[k] = max(phi[k], math.exp(-clear / params.phi_scale_m))
            # an oncoming car closes at the sum of both speeds and a stopped Boss cannot
            # get out of its way: check it over the whole horizon, not only T_safe
            t_check = params.horizon_s if m.oncoming else params.T_safe_s  # collision_window_s
            if t[k] <= t_check + 1e-9 and polygons_overlap(box, other):
                return (REJ_DYNAMIC, f"{REJ_DYNAMIC} with track {m.track.id!r} at "
                        f"t = {t[k]:.1f} s (margin {params.dynamic_margin_m:.1f} m)",
                        float(t[k]), float(phi.mean()))
    if lead is not None:
        m = lead[1]
        sd = np.array([lane.project(x, y) for x, y, _ in poses])
        gap = m.s_m[:len(t)] - m.track.length / 2 - (sd[:, 0] + front)
        bad = (t <= params.T_safe_s + 1e-9) & (gap < params.min_gap_m)
        if bad.any():
            k = int(np.argmax(bad))
            return (REJ_GAP, f"{REJ_GAP}: gap to track {m.track.id!r} falls to {gap[k]:.1f} m "
                    f"< {params.min_gap_m:.1f} m at t = {t[k]:.1f} s", float(t[k]),
                    float(phi.mean()))
    return "", "", math.nan, float(phi.mean())


# --------------------------------------------------------------------------- road map
def road_costmap(lanes, lane_width_m: float = 4.0, obstacles=(), *, resolution_m: float = 0.25,
                 pad_m: float = 2.0) -> CostMap:
    """A cost map of a road [edu scene helper]: cells farther than half a lane width from
    every lane centre-line are lethal (off-road: curbs), obstacles are lethal.

    Parameters
    ----------
    lanes : sequence of Lane
    lane_width_m : float
    obstacles : sequence of Box, Polygon or Circle (:mod:`boss_tutorial.world.inflation`)
    resolution_m : float
    pad_m : float
        Margin of off-road cells around the road's bounding box.

    Examples
    --------
    >>> cm = road_costmap([Lane([(0.0, 0.0), (10.0, 0.0)])], 4.0, resolution_m=1.0, pad_m=1.0)
    >>> cm.classes()[:, 5].tolist()   # rows y = -3..3 at x = 4.5 m: curb, road, curb
    [2, 0, 0, 0, 0, 2]
    """
    lanes = [_as_lane(ln, f"lane {i}") for i, ln in enumerate(lanes)]
    if not lanes:
        raise ValueError("road_costmap needs at least one lane")
    W = _finite(lane_width_m, "lane_width_m")
    res = _finite(resolution_m, "resolution_m")
    if W <= 0 or res <= 0:
        raise ValueError("lane width and resolution must be > 0")
    pts = np.vstack([ln.points for ln in lanes])
    lo = np.floor((pts.min(axis=0) - W / 2 - pad_m) / res) * res
    hi = np.ceil((pts.max(axis=0) + W / 2 + pad_m) / res) * res
    w, h = int(round((hi[0] - lo[0]) / res)), int(round((hi[1] - lo[1]) / res))
    xs = lo[0] + (np.arange(w) + 0.5) * res
    ys = lo[1] + (np.arange(h) + 0.5) * res
    X, Y = np.meshgrid(xs, ys)
    cells = np.column_stack([X.ravel(), Y.ravel()])
    dist = np.full(len(cells), np.inf)
    for ln in lanes:
        for i in range(0, len(cells), 20000):
            chunk = cells[i:i + 20000]
            dist[i:i + 20000] = np.minimum(dist[i:i + 20000], _segment_distances(
                chunk, ln.points[:-1], ln.points[1:]).min(axis=1))
    lethal = (dist > W / 2).reshape(h, w)
    for ob in obstacles:
        lethal |= rasterize(ob, (h, w), res, (float(lo[0]), float(lo[1])))
    return CostMap(np.where(lethal, np.inf, 1.0), res, (float(lo[0]), float(lo[1])))


