"""Static obstacles from detections: an evidence grid with a confirmation time, and the
lane blockages it implies [edu].

Slides: perception outputs "static obstacles" into the world model's cost map and "road
blockages - clearly impassable zones". Here a simulated range sensor returns noisy points
on the surfaces of the static obstacles within its range (:func:`obstacle_returns`); an
:class:`EvidenceGrid` counts, per cost-map cell, the scans that hit it, and a cell becomes
an obstacle only once it has been hit in ``min_hits`` scans spread over at least
``confirm_s`` seconds (one noisy scan never closes a road). :func:`blocked_spans` then
reads the confirmed cells lane by lane: a stretch of lane where the cells leave less than
a car width free is blocked.

Examples
--------
>>> import numpy as np
>>> g = EvidenceGrid((10, 10), 1.0, (0.0, 0.0), confirm_s=1.0, min_hits=2)
>>> g.scan(0.0, np.array([[3.5, 4.5]])); int(g.confirmed().sum())
0
>>> g.scan(1.0, np.array([[3.5, 4.5]])); [tuple(map(float, p)) for p in g.confirmed_points()]
[(3.5, 4.5)]
"""

from __future__ import annotations

import math

import numpy as np

from .tracks import Lane


def fill_polygon(poly: np.ndarray, step: float) -> np.ndarray:
    """Points filling a convex quadrilateral (corners in order) every ~``step`` m."""
    poly = np.asarray(poly, dtype=float)
    a, b, d = poly[0], poly[1], poly[3]
    nu = max(int(math.ceil(np.hypot(*(b - a)) / step)), 1) + 1
    nv = max(int(math.ceil(np.hypot(*(d - a)) / step)), 1) + 1
    u, v = np.meshgrid(np.linspace(0, 1, nu), np.linspace(0, 1, nv))
    return a + u.ravel()[:, None] * (b - a) + v.ravel()[:, None] * (d - a)


def project_many(lane: Lane, pts: np.ndarray) -> tuple:
    """:meth:`Lane.project` of many points at once: arrays ``(s, d)``."""
    a, b = lane.points[:-1], lane.points[1:]
    ab = b - a
    rel = pts[:, None, :] - a[None, :, :]                         # (n, m, 2)
    u = np.clip(np.einsum("nmk,mk->nm", rel, ab) / np.einsum("mk,mk->m", ab, ab), 0, 1)
    foot = a[None] + u[..., None] * ab[None]
    dist = np.hypot(*(pts[:, None, :] - foot).transpose(2, 0, 1))
    i = np.argmin(dist, axis=1)
    n = np.arange(len(pts))
    cross = ab[i, 0] * rel[n, i, 1] - ab[i, 1] * rel[n, i, 0]
    s = lane.s[i] + u[n, i] * (lane.s[i + 1] - lane.s[i])
    return s, np.where(cross < 0, -dist[n, i], dist[n, i])


def obstacle_returns(sensor_xy, polygons, rng: np.random.Generator, *, range_m: float,
                     sigma_m: float = 0.1, p_return: float = 0.8,
                     step_m: float = 0.5) -> np.ndarray:
    """One scan of a simulated range sensor over static obstacles.

    Every obstacle is sampled on a grid of ``step_m`` over its footprint (a point model of
    its surface); each sample within ``range_m`` of the sensor returns with probability
    ``p_return``, blurred by Gaussian noise of ``sigma_m`` per axis.

    Returns
    -------
    ndarray (n, 2)
    """
    out = []
    sx, sy = sensor_xy
    for poly in polygons:
        pts = fill_polygon(poly, step_m)
        near = np.hypot(pts[:, 0] - sx, pts[:, 1] - sy) <= range_m
        keep = near & (rng.random(len(pts)) < p_return)
        if keep.any():
            out.append(pts[keep] + rng.normal(0.0, sigma_m, (int(keep.sum()), 2)))
    return np.vstack(out) if out else np.zeros((0, 2))


class EvidenceGrid:
    """Per-cell hit counts over scans, with a confirmation time.

    Only the cells that were hit are stored (a dict), so the grid may be unbounded: a
    course a kilometre across costs what its obstacles' surfaces cost.

    Parameters
    ----------
    shape : (rows, cols) or None
        With a shape, points outside it are ignored and :meth:`confirmed` is a mask of
        that shape; ``None``: unbounded (ask for a window with :meth:`confirmed_window`).
    resolution : float
        Cell size (m).
    origin : (x, y)
        World position of cell (0, 0)'s corner.
    confirm_s : float
        A cell is confirmed once its first and latest hits are at least this far apart.
    min_hits : int
        ... and it was hit in at least this many scans.
    """

    def __init__(self, shape, resolution: float, origin, *, confirm_s: float = 1.0,
                 min_hits: int = 2):
        if not (isinstance(confirm_s, (int, float)) and math.isfinite(confirm_s)
                and confirm_s >= 0):
            raise ValueError(f"confirm_s must be a number >= 0, got {confirm_s!r}")
        if isinstance(min_hits, bool) or not isinstance(min_hits, int) or min_hits < 1:
            raise ValueError(f"min_hits must be an integer >= 1, got {min_hits!r}")
        if not (isinstance(resolution, (int, float)) and math.isfinite(resolution)
                and resolution > 0):
            raise ValueError(f"resolution must be a positive number, got {resolution!r}")
        self.shape = None if shape is None else (int(shape[0]), int(shape[1]))
        self.resolution = float(resolution)
        self.origin = (float(origin[0]), float(origin[1]))
        self.confirm_s, self.min_hits = float(confirm_s), min_hits
        self.cells: dict = {}          # (row, col) -> [hits, first time, last time]
        self.confirmed_cells: set = set()   # a confirmed cell stays confirmed

    def scan(self, time: float, points: np.ndarray) -> None:
        """Add one scan's points (each cell counts once per scan)."""
        if len(points) == 0:
            return
        ix = np.floor((points[:, 0] - self.origin[0]) / self.resolution).astype(int)
        iy = np.floor((points[:, 1] - self.origin[1]) / self.resolution).astype(int)
        ok = np.ones(len(ix), dtype=bool)
        if self.shape is not None:
            ok = (ix >= 0) & (iy >= 0) & (ix < self.shape[1]) & (iy < self.shape[0])
        for r, c in {(int(a), int(b)) for a, b in zip(iy[ok], ix[ok])}:
            rec = self.cells.get((r, c))
            if rec is None:
                rec = self.cells[(r, c)] = [0, time, time]
            rec[0] += 1
            rec[2] = time
            if rec[0] >= self.min_hits and rec[2] - rec[1] >= self.confirm_s - 1e-9:
                self.confirmed_cells.add((r, c))

    @property
    def hits(self) -> np.ndarray:
        """Hit counts as an array of the grid's shape (a bounded grid only)."""
        if self.shape is None:
            raise ValueError("an unbounded EvidenceGrid has no hits array; read .cells")
        out = np.zeros(self.shape, dtype=np.int32)
        for (r, c), rec in self.cells.items():
            out[r, c] = rec[0]
        return out

    def confirmed(self) -> np.ndarray:
        """Boolean mask of the confirmed obstacle cells (a bounded grid only)."""
        if self.shape is None:
            raise ValueError("an unbounded EvidenceGrid has no shape: use confirmed_window")
        return self.confirmed_window(0, 0, self.shape[1], self.shape[0])

    def confirmed_window(self, ix0: int, iy0: int, width: int, height: int) -> np.ndarray:
        """Mask (height, width) of the confirmed cells in columns ``ix0 ..`` and rows
        ``iy0 ..``."""
        out = np.zeros((height, width), dtype=bool)
        for r, c in self.confirmed_cells:
            if iy0 <= r < iy0 + height and ix0 <= c < ix0 + width:
                out[r - iy0, c - ix0] = True
        return out

    def confirmed_points(self, mask: np.ndarray | None = None) -> np.ndarray:
        """Centres (n, 2) of the confirmed cells (of ``mask``, a bounded grid's mask,
        when given)."""
        r = self.resolution
        if mask is not None:
            iy, ix = np.nonzero(mask)
        elif self.confirmed_cells:
            iy, ix = np.array(sorted(self.confirmed_cells)).T
        else:
            return np.zeros((0, 2))
        return np.column_stack([self.origin[0] + (ix + 0.5) * r, self.origin[1] + (iy + 0.5) * r])


def blocked_spans(lane: Lane, points: np.ndarray, half_width: float, need: float,
                  bin_m: float = 2.0) -> list:
    """Stretches of ``lane`` the obstacle ``points`` leave less than ``need`` metres free.

    The points inside the lane's strip (``|d| <= half_width``, station within the lane)
    are binned by station every ``bin_m``; a bin whose points leave a free strip (beside
    them, on the wider side) narrower than ``need`` is blocked. Adjacent blocked bins
    merge.

    Returns
    -------
    list of (s0, s1, free)
        Station span (m) covered by the blocking points and the widest free strip there.
    """
    if len(points) == 0:
        return []
    s, d = project_many(lane, points)
    inside = (s > 1e-6) & (s < lane.length - 1e-6) & (np.abs(d) <= half_width)
    if not inside.any():
        return []
    s, d = s[inside], d[inside]
    bins = np.floor(s / bin_m).astype(int)
    out = []
    for b in np.unique(bins):
        m = bins == b
        free = max(half_width - float(d[m].max()), float(d[m].min()) + half_width)
        if free < need:
            s0, s1 = float(s[m].min()), float(s[m].max())
            if out and s0 - out[-1][1] <= bin_m:
                out[-1] = (out[-1][0], s1, min(out[-1][2], free))
            else:
                out.append((s0, s1, free))
    return out
