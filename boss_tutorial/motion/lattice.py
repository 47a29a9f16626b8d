"""The (x, y, theta, v) state lattice for zones, parking lots and error recovery.

Off the road there are no lanes to follow, so Boss planned in parking lots (and to get
unstuck) with a lattice planner: a graph whose states are poses on a grid of positions
and headings plus a velocity, whose edges are short, drivable *motion primitives*, searched
backwards from the goal with Anytime D* (lecture slides, "Unstructured planning";
``boss_spec.md`` section 5). This module is the lattice; the search is
:class:`~boss_tutorial.search.AnytimeDStar`, unchanged.

What is Boss's and what is ours
-------------------------------
Boss's [brief]: a lattice in (x, y, theta, v), searched with AD*, a heuristic that is the
max of an obstacle-aware and a free-space (non-holonomic) term, the cost map of free,
dangerous and lethal cells, the same planner for error recovery. Boss's exact
resolutions and primitive set are not public [paper, unverified]. Everything below is
**[edu]** (after SBPL's ``environment_navxythetalat``, [code]):

* **States** ``(ix, iy, itheta, iv)``: the cell of the vehicle's reference point (the rear
  axle by default), one of 16 headings and a velocity class ``iv``: ``FORWARD`` (the last
  motion drove forward at ``v_forward`` = +2 m/s), ``REVERSE`` (it backed up at
  -``v_reverse`` = -1 m/s) or ``STOPPED`` (v = 0: the car came to rest here, the state a
  parking goal is in). A ``STOPPED`` state has no successors. States are numbered with
  integer ids as they are first generated (a dict from coordinates to id and a list back),
  as SBPL does; planners see the ids.
* **Headings** are the 16 directions of the small integer vectors (1, 0), (2, 1), (1, 1),
  (1, 2), ... (0, 26.57, 45, 63.43, 90, ... degrees): a *non-uniform* set, so that the
  straight primitive of every heading ends exactly on a cell centre (with uniform 22.5
  degree headings a car could not drive straight from one lattice point to another;
  ``boss_spec.md`` section 5.1).
* **Primitives** are built in closed form: straight segments and constant-curvature arcs
  (a straight piece then an arc, or an arc then a straight piece, solved from a 2 x 2
  linear system like SBPL's ``genmprim_unicycle.m``), curvature at most ``kappa_max`` =
  0.19 1/m, per heading: a short and a long straight move, a turn to each neighbouring
  heading, and the reverse of every forward primitive (the same curve driven backwards).
  No turn in place. Headings 4..15 are exact 90 degree rotations of headings 0..3.
* **Edge cost** (section 5.3), in integer units of ``COST_SCALE`` per second:
  ``ceil(base * m) + penalty``, ``base = ceil(COST_SCALE * length / |v| * mult)`` with
  ``mult`` the reverse multiplier (3) for reverse primitives, ``m`` the largest cost
  multiplier of the cells the reference point sweeps (start and end cells included:
  SBPL's rule that keeps the 2-D heuristic consistent), infinite if any of them is lethal
  or any cell of the swept footprint is an obstacle, and ``penalty`` the
  direction-switch penalty (5 s) when the motion's direction differs from the state's.
* **Heuristics** (section 5.4), ``h(a, b)``, a lower bound of the cost from ``a`` to
  ``b``: ``h_2D``, Dijkstra on the grid over the primitives' displacements with the
  cheapest base cost of each displacement times the larger multiplier of its two cells
  (a relaxation of the lattice that forgets the heading: obstacle-aware); ``h_FS``, the
  exact free-space lattice cost from a Dijkstra on the empty lattice from the origin,
  capped at the window cost ``C`` and never below the Euclidean time; and their max. All
  are exact shortest-path costs of relaxations (or caps or maxima of them), hence
  admissible and consistent in the same integer units.

Coordinates: cell ``(ix, iy)`` of the cost map covers
``[x0 + ix r, x0 + (ix + 1) r] x [y0 + iy r, ...]``; a state's position is its cell centre.
"""

from __future__ import annotations

import heapq
import math
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

from ..search.costs import COST_SCALE, edge_cost, heuristic_cost
from ..search.graph import EdgeChange
from ..world.costmap import CostMap
from ..world.inflation import Footprint, Polygon, rasterize
from ..world.mprim import MotionPrimitive, MprimSet, theta_to_disc

INF = math.inf
FORWARD, REVERSE, STOPPED = 0, 1, 2
DIRECTION_NAMES = ("forward", "reverse", "stopped")

#: The 16 headings as small integer direction vectors (counter-clockwise from +x).
HEADING_VECTORS = ((1, 0), (2, 1), (1, 1), (1, 2), (0, 1), (-1, 2), (-1, 1), (-2, 1),
                   (-1, 0), (-2, -1), (-1, -1), (-1, -2), (0, -1), (1, -2), (1, -1), (2, -1))
NUM_HEADINGS = len(HEADING_VECTORS)


def wrap(a: float) -> float:
    """Wrap an angle to [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def heading_angles() -> list:
    """The 16 heading angles (rad) of :data:`HEADING_VECTORS`, in [0, 2 pi).

    Examples
    --------
    >>> [round(math.degrees(a), 2) for a in heading_angles()[:5]]
    [0.0, 26.57, 45.0, 63.43, 90.0]
    """
    return [math.atan2(b, a) % (2.0 * math.pi) for a, b in HEADING_VECTORS]


# -- primitives in closed form ------------------------------------------------------------
def _pose_on_curve(s, theta0, straight_first, l, kappa, length):
    """Pose at arc length ``s`` of straight(l)+arc or arc+straight(l), from (0, 0, theta0)."""
    arc = length - l
    if straight_first:
        if s <= l:
            return s * math.cos(theta0), s * math.sin(theta0), theta0
        x0, y0, t = l * math.cos(theta0), l * math.sin(theta0), s - l
    else:
        x0 = y0 = 0.0
        t = min(s, arc)
    if kappa == 0.0:
        th = theta0
        x, y = x0 + t * math.cos(th), y0 + t * math.sin(th)
    else:
        th = theta0 + kappa * t
        x = x0 + (math.sin(th) - math.sin(theta0)) / kappa
        y = y0 - (math.cos(th) - math.cos(theta0)) / kappa
    if not straight_first and s > arc:
        x, y = x + (s - arc) * math.cos(th), y + (s - arc) * math.sin(th)
    return x, y, th


def solve_turn(theta0: float, theta1: float, x: float, y: float, r_min: float):
    """A forward path from (0, 0, theta0) to (x, y, theta1): straight then arc, or arc then
    straight, with turning radius ``>= r_min``; ``None`` if neither exists.

    Returns
    -------
    (straight_first, l, kappa, length) or None

    Examples
    --------
    >>> sf, l, k, length = solve_turn(0.0, math.pi / 2, 6.0, 6.0, 5.0)
    >>> sf, round(l, 6), round(1 / k, 6), round(length, 4)   # a quarter circle of radius 6
    (True, 0.0, 6.0, 9.4248)
    """
    dth = wrap(theta1 - theta0)
    if abs(dth) < 1e-12:
        return None
    s0, c0, s1, c1 = math.sin(theta0), math.cos(theta0), math.sin(theta1), math.cos(theta1)
    best = None
    for straight_first in (True, False):
        # straight first:  (x, y) = l (c0, s0) + R (s1 - s0, c0 - c1)
        # arc first:       (x, y) = R (s1 - s0, c0 - c1) + l (c1, s1)
        ux, uy = (c0, s0) if straight_first else (c1, s1)
        ax, ay = s1 - s0, c0 - c1
        det = ux * ay - uy * ax
        if abs(det) < 1e-12:
            continue
        l = (x * ay - y * ax) / det
        R = (ux * y - uy * x) / det
        if l < -1e-9 or R * dth <= 0 or abs(R) < r_min - 1e-9:
            continue
        l = max(l, 0.0)
        length = l + abs(R * dth)
        if best is None or length < best[3] - 1e-12:
            best = (straight_first, l, 1.0 / R, length)
    return best


@dataclass(frozen=True)
class Primitive:
    """A motion primitive of the lattice, with what the search needs precomputed.

    Attributes
    ----------
    index : int
        Position in :attr:`Lattice.primitives`.
    start_heading, end_heading : int
        Heading indices.
    dx, dy : int
        Cell offset of the end state from the start state.
    direction : int
        ``FORWARD`` or ``REVERSE``.
    length_m : float
        Arc length of the reference point's path.
    kappa : float
        Curvature of its arc (0 for a straight move), 1/m, positive to the left.
    cost_mult : float
        Multiplier of the base cost (the reverse multiplier or 1).
    base_cost : int
        ``ceil(COST_SCALE * length / |v| * cost_mult)``: time in units of 1/COST_SCALE s.
    poses : ndarray (m, 3)
        Poses along the way, x, y in metres from the start cell centre, theta absolute.
    center_cells : ndarray (k, 2)
        Cell offsets ``(dx, dy)`` the reference point sweeps, start and end included.
    footprint_cells : ndarray (k, 2)
        Cell offsets the vehicle footprint overlaps along all poses (start and end too).
    """

    index: int
    start_heading: int
    end_heading: int
    dx: int
    dy: int
    direction: int
    length_m: float
    kappa: float
    cost_mult: float
    base_cost: int
    poses: np.ndarray
    center_cells: np.ndarray
    footprint_cells: np.ndarray


def footprint_cells(footprint: Footprint, poses, resolution: float) -> np.ndarray:
    """Cell offsets (relative to the cell of the origin) that the footprint overlaps at any
    of ``poses`` (x, y from the centre of cell (0, 0), theta), as an (k, 2) array."""
    poses = np.asarray(poses, dtype=float)
    reach = float(np.max(np.abs(poses[:, :2]))) + footprint.length + footprint.width
    w = int(math.ceil(reach / resolution)) + 1
    shape = (2 * w + 1, 2 * w + 1)
    origin = (-(w + 0.5) * resolution, -(w + 0.5) * resolution)
    mask = np.zeros(shape, dtype=bool)
    for pose in poses:
        mask |= rasterize(Polygon(footprint.polygon(pose)), shape, resolution, origin)
    ys, xs = np.nonzero(mask)
    return np.stack([xs - w, ys - w], axis=1).astype(np.int64)


def _dense_poses(theta0, curve, resolution):
    straight_first, l, kappa, length = curve
    n = max(2, int(math.ceil(length / (resolution / 4.0))) + 1)
    return np.array([_pose_on_curve(s, theta0, straight_first, l, kappa, length)
                     for s in np.linspace(0.0, length, n)])


def _center_cells(poses, resolution, dx, dy):
    cells = {(0, 0), (dx, dy)}
    for x, y, _ in poses:
        cells.add((math.floor(x / resolution + 0.5), math.floor(y / resolution + 0.5)))
    return np.array(sorted(cells), dtype=np.int64)


def _rotate90(x, y, times):
    for _ in range(times % 4):
        x, y = -y, x
    return x, y


class Lattice:
    """The state lattice: headings, motion primitives and the free-space heuristic.

    Build one with :func:`car_lattice`. A lattice knows nothing of a map;
    :class:`LatticeGraph` puts it on a cost map.

    Parameters
    ----------
    resolution : float
        Cell size (m).
    primitives : list of Primitive
        Per start heading, indexed by position.
    footprint : Footprint
    v_forward, v_reverse : float
        Nominal speeds (m/s, both > 0; reverse drives at -v_reverse).
    switch_penalty : int
        Integer cost added when a motion's direction differs from the state's.
    hfs_cap : int
        h_FS is exact for every state whose free-space cost from the reference state is
        at most ``hfs_cap`` (integer units): the table's "window", measured in cost rather
        than in metres; beyond it h_FS = max(cap, Euclidean).
    kappa_max : float
        The curvature bound the primitives were built with (1/m).
    """

    def __init__(self, resolution, primitives, footprint, v_forward, v_reverse,
                 switch_penalty, hfs_cap, kappa_max):
        self.resolution = float(resolution)
        self.primitives = list(primitives)
        self.footprint = footprint
        self.v_forward = float(v_forward)
        self.v_reverse = float(v_reverse)
        self.switch_penalty = int(switch_penalty)
        self.kappa_max = float(kappa_max)
        self.angles = heading_angles()
        self.by_start = [[] for _ in range(NUM_HEADINGS)]
        self.by_end = [[] for _ in range(NUM_HEADINGS)]
        for p in self.primitives:
            self.by_start[p.start_heading].append(p)
            self.by_end[p.end_heading].append(p)
        self.pose_cells = [footprint_cells(footprint, [(0.0, 0.0, a)], resolution)
                           for a in self.angles]
        # h_2D: the cheapest base cost of every displacement (symmetric in d and -d)
        cheapest: dict = {}
        for p in self.primitives:
            for d in ((p.dx, p.dy), (-p.dx, -p.dy)):
                cheapest[d] = min(cheapest.get(d, INF), p.base_cost)
        self.displacements = sorted(cheapest.items())
        self.hfs_cap = int(hfs_cap)
        self._hfs_tables: dict = {}

    # -- discretisation ----------------------------------------------------------------
    def heading_index(self, theta: float) -> int:
        """The nearest heading bin of ``theta`` (rad)."""
        return theta_to_disc(theta, NUM_HEADINGS, self.angles)

    # -- the free-space heuristic ------------------------------------------------------
    def euclidean_cost(self, dx: int, dy: int) -> int:
        """Time to drive the straight distance between two cell centres at v_forward."""
        return heuristic_cost(math.hypot(dx, dy) * self.resolution / self.v_forward)

    def hfs_table(self, heading: int, direction: int) -> dict:
        """Exact free-space costs from ``(0, 0, heading, direction)``, ``heading`` in 0..3,
        for every state with cost <= ``hfs_cap``: a dict ``(dx, dy, j, iv) -> cost``.

        A Dijkstra on the empty, unbounded lattice, stopped when the smallest cost in OPEN
        exceeds the cap, so every state it did not settle costs more than the cap.
        Computed once per (heading, direction) and cached.
        """
        key = (heading, direction)
        table = self._hfs_tables.get(key)
        if table is not None:
            return table
        table = {}
        start = (0, 0, heading, direction)
        OPEN = [(0, start)]
        best = {start: 0}
        cap, penalty, by_start = self.hfs_cap, self.switch_penalty, self.by_start
        while OPEN:
            g, s = heapq.heappop(OPEN)
            if g > cap:
                break
            if s in table:
                continue
            table[s] = g
            x, y, j, iv = s
            if iv == STOPPED:
                continue
            for p in by_start[j]:
                c = g + p.base_cost + (penalty if p.direction != iv else 0)
                if c > cap:
                    continue
                q = (x + p.dx, y + p.dy, p.end_heading)
                for s2 in (q + (p.direction,), q + (STOPPED,)):
                    if c < best.get(s2, INF):
                        best[s2] = c
                        heapq.heappush(OPEN, (c, s2))
        self._hfs_tables[key] = table
        return table

    def h_fs(self, a: tuple, b: tuple) -> int:
        """Free-space lower bound of the cost from state ``a`` to ``b`` (coordinates).

        ``max(min(d_FS(a, b), cap), euclidean)``, with ``d_FS`` read from the table of
        ``a``'s heading rotated back to 0..3 (the primitive set is invariant under 90
        degree rotations). A ``STOPPED`` state has no successors: from it only itself
        is reachable, so the bound is 0.
        """
        ax, ay, ath, av = a
        bx, by, bth, bv = b
        if av == STOPPED:
            return 0
        turns = ath // 4
        dx, dy = _rotate90(bx - ax, by - ay, -turns)
        d = self.hfs_table(ath % 4, av).get((dx, dy, (bth - 4 * turns) % NUM_HEADINGS, bv),
                                            INF)
        return max(min(d, self.hfs_cap), self.euclidean_cost(bx - ax, by - ay))

    # -- export ------------------------------------------------------------------------
    def to_mprim(self) -> MprimSet:
        """The primitives as an SBPL ``.mprim`` set with the non-uniform heading list.

        ``additionalactioncostmult`` is the integer cost multiplier (1 forward, the
        reverse multiplier rounded up for reverse primitives).
        """
        prims, counts = [], [0] * NUM_HEADINGS
        for p in self.primitives:
            prims.append(MotionPrimitive(
                counts[p.start_heading], p.start_heading, (p.dx, p.dy, p.end_heading),
                int(math.ceil(p.cost_mult)), p.poses.copy(),
                abs(1.0 / p.kappa) if p.kappa else 0.0))
            counts[p.start_heading] += 1
        prims.sort(key=lambda m: (m.start_angle, m.prim_id))
        return MprimSet(self.resolution, NUM_HEADINGS, prims, list(self.angles),
                        1.0 / self.kappa_max)


def car_lattice(resolution: float = 0.5, *, footprint: Footprint | None = None,
                v_forward: float = 2.0, v_reverse: float = 1.0, reverse_mult: float = 3.0,
                switch_penalty_s: float = 5.0, kappa_max: float = 0.19,
                long_straight_m: float = 2.0, hfs_cap_s: float = 16.0,
                reverse: bool = True) -> Lattice:
    """A lattice of car-like primitives, 16 headings, forward and reverse [edu].

    Per heading: a short straight move (one step of the heading's integer vector), a long
    one (the smallest multiple of it at least ``long_straight_m`` long), a turn to each
    neighbouring heading (the shortest straight+arc or arc+straight to a cell centre with
    radius >= 1 / ``kappa_max``) and, with ``reverse``, each of these driven backwards.

    Parameters
    ----------
    resolution : float
        Cell size (m), 0.25 .. 2.
    footprint : Footprint, optional
        Default ``Footprint(reference="rear_axle")``: 5.1 x 2.0 m, the state's position is
        the rear axle (the point whose path has the primitive's curvature).
    v_forward, v_reverse : float
        Nominal speeds in m/s (spec 5: +2.0 and -1.0).
    reverse_mult : float
        Cost multiplier of reverse motions (spec 5: 3).
    switch_penalty_s : float
        Direction-switch penalty in seconds (spec 5: 5 s).
    kappa_max : float
        Largest curvature (1/m); Boss's steering limit is about 0.19 1/m.
    long_straight_m : float
        Length of the long straight move.
    hfs_cap_s : float
        h_FS is exact up to this free-space cost in seconds (16 s: every state the car
        reaches within 32 m of forward driving, or the equivalent with turns, reversing
        and direction switches; 58 000 states at 0.5 m, built in a fraction of a second).
        Spec 5 speaks of a 30-40 m window: a window in metres would cut paths that leave
        it and overestimate, a window in cost is exact where it is defined.
    reverse : bool
        Include reverse primitives.

    Returns
    -------
    Lattice

    Raises
    ------
    ValueError
        For a non-positive or non-finite parameter, or a resolution that leaves no
        turning primitive within reach.

    Examples
    --------
    >>> lat = car_lattice(1.0)
    >>> len(lat.primitives), [len(ps) for ps in lat.by_start][:4]
    (128, [8, 8, 8, 8])
    >>> max(abs(p.kappa) for p in lat.primitives) <= 0.19
    True
    """
    for name, value in (("resolution", resolution), ("v_forward", v_forward),
                        ("v_reverse", v_reverse), ("reverse_mult", reverse_mult),
                        ("kappa_max", kappa_max), ("long_straight_m", long_straight_m),
                        ("hfs_cap_s", hfs_cap_s)):
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value) or value <= 0:
            raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    if not (isinstance(switch_penalty_s, (int, float)) and math.isfinite(switch_penalty_s)
            and switch_penalty_s >= 0):
        raise ValueError(f"switch_penalty_s must be a finite number >= 0, "
                         f"got {switch_penalty_s!r}")
    if not 0.25 <= resolution <= 2.0:
        raise ValueError(f"resolution must be in [0.25, 2] m, got {resolution!r}")
    footprint = Footprint(reference="rear_axle") if footprint is None else footprint
    if not isinstance(footprint, Footprint):
        raise TypeError(f"footprint must be a Footprint, got {type(footprint).__name__}")
    r = float(resolution)
    angles = heading_angles()
    r_min = 1.0 / kappa_max
    # forward primitives of headings 0..3: (straight_first, l, kappa, length, dx, dy, j)
    base = []
    for k in range(4):
        a, b = HEADING_VECTORS[k]
        step = math.hypot(a, b) * r
        n_long = max(2, int(math.ceil(long_straight_m / step - 1e-9)))
        for n in (1, n_long):
            base.append((k, (True, n * step, 0.0, n * step), n * a, n * b, k))
        for j in ((k + 1) % NUM_HEADINGS, (k - 1) % NUM_HEADINGS):
            best = None
            reach = int(math.ceil(3.0 * r_min / r)) + 2
            for dx in range(-reach, reach + 1):
                for dy in range(-reach, reach + 1):
                    sol = solve_turn(angles[k], angles[j], dx * r, dy * r, r_min)
                    if sol is not None and (best is None or sol[3] < best[0][3] - 1e-9):
                        best = (sol, dx, dy)
            if best is None:
                raise ValueError(f"no turn from heading {k} to {j} within reach at "
                                 f"resolution {r}")
            base.append((k, best[0], best[1], best[2], j))
    # rotate to all 16 headings; then the reverse of each
    forward = []
    for turns in range(4):
        for k, curve, dx, dy, j in base:
            theta0 = angles[k]
            poses = _dense_poses(theta0, curve, r)
            px, py = _rotate90(poses[:, 0], poses[:, 1], turns)
            rot = np.column_stack([px, py, (poses[:, 2] + turns * math.pi / 2)])
            rdx, rdy = _rotate90(dx, dy, turns)
            forward.append(((k + 4 * turns) % 16, (j + 4 * turns) % 16, rdx, rdy,
                            curve[3], curve[2], rot))
    specs = [(s, e, dx, dy, FORWARD, length, kappa, poses)
             for s, e, dx, dy, length, kappa, poses in forward]
    if reverse:
        for s, e, dx, dy, length, kappa, poses in forward:
            back = poses[::-1].copy()
            back[:, 0] -= poses[-1, 0]
            back[:, 1] -= poses[-1, 1]
            # the same curve driven backwards with the same steering curvature kappa
            specs.append((e, s, -dx, -dy, REVERSE, length, kappa, back))
    prims = []
    for i, (s, e, dx, dy, direction, length, kappa, poses) in enumerate(
            sorted(specs, key=lambda t: (t[0], t[4], t[1], t[2], t[3]))):
        # snap the end exactly onto the lattice point (removes float noise ~1e-15)
        poses = poses.copy()
        poses[:, 2] = np.mod(poses[:, 2], 2 * math.pi)
        poses[poses[:, 2] > 2 * math.pi - 1e-9, 2] = 0.0
        poses[0] = (0.0, 0.0, angles[s])
        poses[-1] = (dx * r, dy * r, angles[e])
        speed = v_forward if direction == FORWARD else v_reverse
        mult = 1.0 if direction == FORWARD else float(reverse_mult)
        prims.append(Primitive(
            i, s, e, dx, dy, direction, float(length), float(kappa), mult,
            edge_cost(length / speed, mult), poses, _center_cells(poses, r, dx, dy),
            footprint_cells(footprint, poses, r)))
    return Lattice(r, prims, footprint, v_forward, v_reverse,
                   edge_cost(switch_penalty_s), heuristic_cost(hfs_cap_s), kappa_max)


# -- the lattice on a cost map -------------------------------------------------------------
class LatticeGraph:
    """The lattice on a cost map: the graph interface for A* and AnytimeDStar.

    Parameters
    ----------
    lattice : Lattice
    costmap : CostMap
        Cost multipliers the reference point pays (1 free, > 1 dangerous, inf lethal),
        e.g. ``inflate(obstacles, lattice.footprint)``. Same resolution as the lattice.
    obstacles : CostMap, optional
        The map the swept footprint is checked against (its ``inf`` cells are
        obstacles), e.g. the map ``inflate`` was built from. Default: the lethal cells of
        ``costmap`` (right for a map that is not inflated).
    heuristic : {"max", "2d", "fs", "zero"}
        ``max(h_2D, h_FS)`` (the default), one of them alone, or 0 (Dijkstra).

    Attributes
    ----------
    ids : dict
        ``(ix, iy, itheta, iv) -> id``; ``coords[id]`` goes back.

    Raises
    ------
    TypeError, ValueError
        For maps that are not CostMaps, of another resolution or shape, or an unknown
        heuristic.

    Examples
    --------
    >>> from boss_tutorial.search import astar
    >>> lat = car_lattice(1.0, footprint=Footprint(2.0, 1.0, 0.5, "rear_axle"),
    ...                   hfs_cap_s=8.0)
    >>> graph = LatticeGraph(lat, CostMap(np.ones((8, 12))))
    >>> s = graph.state(2, 4, 0, FORWARD)
    >>> g = graph.state(8, 4, 0, STOPPED)
    >>> r = astar(graph, s, g)
    >>> r.status, r.cost, graph.heuristic(s, g) == r.cost   # h_FS is exact in free space
    ('solved', 41580, True)
    >>> r.cost / COST_SCALE   # seconds: 6 m at 2 m/s
    3.0
    """

    HEURISTICS = ("max", "2d", "fs", "zero")

    def __init__(self, lattice: Lattice, costmap: CostMap, *, obstacles: CostMap | None = None,
                 heuristic: str = "max"):
        if not isinstance(lattice, Lattice):
            raise TypeError(f"lattice must be a Lattice, got {type(lattice).__name__}")
        self._check_map(costmap, "costmap", lattice)
        if obstacles is not None:
            self._check_map(obstacles, "obstacles", lattice, like=costmap)
        if heuristic not in self.HEURISTICS:
            raise ValueError(f"heuristic must be one of {self.HEURISTICS}, got {heuristic!r}")
        self.lattice = lattice
        self.heuristic_mode = heuristic
        self.width, self.height = costmap.width, costmap.height
        self.resolution = lattice.resolution
        self.origin = tuple(costmap.origin)
        reach = 1
        for p in lattice.primitives:
            reach = max(reach, int(np.abs(p.footprint_cells).max()),
                        int(np.abs(p.center_cells).max()))
        self.pad = reach + 1
        self.pw = self.width + 2 * self.pad
        pw = self.pw
        self._center_flat = [p.center_cells[:, 1] * pw + p.center_cells[:, 0]
                             for p in lattice.primitives]
        self._fp_flat = [p.footprint_cells[:, 1] * pw + p.footprint_cells[:, 0]
                         for p in lattice.primitives]
        self._pose_flat = [c[:, 1] * pw + c[:, 0] for c in lattice.pose_cells]
        self.ids: dict = {}
        self.coords: list = []
        self._seen = np.zeros((self.height, self.width, NUM_HEADINGS), dtype=bool)
        self._set_maps(costmap, obstacles)

    # -- maps ---------------------------------------------------------------------------
    @staticmethod
    def _check_map(m, name, lattice, like=None):
        if not isinstance(m, CostMap):
            raise TypeError(f"{name} must be a CostMap, got {type(m).__name__}")
        if abs(m.resolution - lattice.resolution) > 1e-9:
            raise ValueError(f"{name} resolution {m.resolution} m differs from the lattice "
                             f"resolution {lattice.resolution} m")
        if like is not None and (m.cost.shape != like.cost.shape
                                 or tuple(m.origin) != tuple(like.origin)):
            raise ValueError(f"{name} must have the shape {like.cost.shape} and origin "
                             f"{tuple(like.origin)} of the cost map")

    def _padded(self, values, fill):
        out = np.full((self.height + 2 * self.pad, self.pw), fill, dtype=values.dtype)
        out[self.pad:self.pad + self.height, self.pad:self.pad + self.width] = values
        return out.ravel()

    def _set_maps(self, costmap, obstacles):
        self.costmap = costmap
        self.obstacles = obstacles
        lethal = np.isinf((obstacles if obstacles is not None else costmap).cost)
        self._mult = self._padded(costmap.cost.astype(float), INF)
        self._lethal = self._padded(lethal, True)
        self._mcost: dict = {}
        self._h2d: OrderedDict = OrderedDict()

    # -- states -------------------------------------------------------------------------
    def state(self, ix: int, iy: int, itheta: int, iv: int = FORWARD) -> int:
        """The id of state ``(ix, iy, itheta, iv)``, numbering it if it is new.

        Raises
        ------
        ValueError
            If the cell is outside the map or the heading / velocity index is invalid.
        """
        for name, v in (("ix", ix), ("iy", iy), ("itheta", itheta), ("iv", iv)):
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
                raise ValueError(f"{name} must be an integer, got {v!r}")
        if not (0 <= ix < self.width and 0 <= iy < self.height):
            raise ValueError(f"cell ({ix}, {iy}) is outside the {self.width} x {self.height} "
                             f"map")
        if not 0 <= itheta < NUM_HEADINGS:
            raise ValueError(f"itheta must be in 0..{NUM_HEADINGS - 1}, got {itheta}")
        if iv not in (FORWARD, REVERSE, STOPPED):
            raise ValueError(f"iv must be FORWARD (0), REVERSE (1) or STOPPED (2), got {iv}")
        return self._id((int(ix), int(iy), int(itheta), int(iv)))

    def _id(self, c: tuple) -> int:
        i = self.ids.get(c)
        if i is None:
            i = self.ids[c] = len(self.coords)
            self.coords.append(c)
            self._seen[c[1], c[0], c[2]] = True
        return i

    def pose(self, s: int) -> tuple:
        """World pose ``(x, y, theta)`` of state ``s`` (its cell centre)."""
        ix, iy, ith, _ = self.coords[s]
        r = self.resolution
        return (self.origin[0] + (ix + 0.5) * r, self.origin[1] + (iy + 0.5) * r,
                self.lattice.angles[ith])

    def snap(self, x: float, y: float, theta: float, iv: int = FORWARD) -> int:
        """The state nearest the world pose: its cell and nearest heading bin.

        Raises
        ------
        ValueError
            If the pose is not finite or lies outside the map.
        """
        for name, v in (("x", x), ("y", y), ("theta", theta)):
            if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)) \
                    or not math.isfinite(v):
                raise ValueError(f"pose {name} must be a finite number, got {v!r}")
        r = self.resolution
        ix = math.floor((x - self.origin[0]) / r)
        iy = math.floor((y - self.origin[1]) / r)
        if not (0 <= ix < self.width and 0 <= iy < self.height):
            raise ValueError(f"pose ({x}, {y}) m lies outside the map")
        return self.state(ix, iy, self.lattice.heading_index(theta), iv)

    def collides(self, s: int) -> bool:
        """Whether the vehicle at state ``s`` is in collision (footprint on an obstacle
        cell or reference point on a lethal cost cell)."""
        ix, iy, ith, _ = self.coords[s]
        base = (iy + self.pad) * self.pw + ix + self.pad
        return bool(self._lethal[base + self._pose_flat[ith]].any()
                    or self._mult[base] == INF)

    def validate_state(self, s, role: str = "state") -> None:
        """Raise ``ValueError`` naming ``role`` unless ``s`` is a state id whose vehicle
        pose is collision-free."""
        if isinstance(s, bool) or not isinstance(s, (int, np.integer)) \
                or not 0 <= s < len(self.coords):
            raise ValueError(f"{role} {s!r} is not a state id of this lattice graph "
                             f"(make one with graph.state(...) or graph.snap(...))")
        if self.collides(s):
            x, y, th = self.pose(s)
            raise ValueError(f"{role} state {self.coords[s]} at ({x:.2f} m, {y:.2f} m, "
                             f"{math.degrees(th):.1f} deg) is in collision: its footprint "
                             f"or cell is on a lethal/obstacle cell")

    # -- edges --------------------------------------------------------------------------
    def _map_cost(self, base: int, p: Primitive, mult=None, lethal=None) -> float:
        """``ceil(base_cost * m)`` of primitive ``p`` from flat padded cell ``base``."""
        mult = self._mult if mult is None else mult
        lethal = self._lethal if lethal is None else lethal
        m = float(mult[base + self._center_flat[p.index]].max())
        if m == INF or lethal[base + self._fp_flat[p.index]].any():
            return INF
        return p.base_cost if m == 1.0 else math.ceil(p.base_cost * m - 1e-9)

    def _edge_map_cost(self, base: int, p: Primitive) -> float:
        key = (base, p.index)
        c = self._mcost.get(key)
        if c is None:
            c = self._mcost[key] = self._map_cost(base, p)
        return c

    def successors(self, s: int):
        """Pairs ``(s2, cost)``: every primitive from ``s`` whose cost is finite, to the
        moving end state and to the ``STOPPED`` end state."""
        ix, iy, ith, iv = self.coords[s]
        if iv == STOPPED:
            return []
        base = (iy + self.pad) * self.pw + ix + self.pad
        penalty = self.lattice.switch_penalty
        out = []
        for p in self.lattice.by_start[ith]:
            c = self._edge_map_cost(base, p)
            if c == INF:
                continue
            if p.direction != iv:
                c += penalty
            q = (ix + p.dx, iy + p.dy, p.end_heading)
            out.append((self._id(q + (p.direction,)), c))
            out.append((self._id(q + (STOPPED,)), c))
        return out

    def predecessors(self, s: int):
        """Pairs ``(s0, cost)``: every state with a finite-cost primitive into ``s``."""
        qx, qy, qth, qv = self.coords[s]
        penalty = self.lattice.switch_penalty
        out = []
        for p in self.lattice.by_end[qth]:
            if qv != STOPPED and p.direction != qv:
                continue
            ix, iy = qx - p.dx, qy - p.dy
            if not (0 <= ix < self.width and 0 <= iy < self.height):
                continue
            c = self._edge_map_cost((iy + self.pad) * self.pw + ix + self.pad, p)
            if c == INF:
                continue
            for iv in (FORWARD, REVERSE):
                out.append((self._id((ix, iy, p.start_heading, iv)),
                            c + (penalty if iv != p.direction else 0)))
        return out

    def cost(self, u: int, v: int) -> float:
        """The cost of edge (u, v) (``inf`` if there is none)."""
        best = INF
        for s2, c in self.successors(u):
            if s2 == v and c < best:
                best = c
        return best

    def edge_primitive(self, u: int, v: int) -> Primitive:
        """The cheapest primitive that drives from state ``u`` to state ``v``.

        Raises
        ------
        ValueError
            If there is no finite edge from ``u`` to ``v``.
        """
        ix, iy, ith, iv = self.coords[u]
        qx, qy, qth, qv = self.coords[v]
        base = (iy + self.pad) * self.pw + ix + self.pad
        best, best_c = None, INF
        for p in self.lattice.by_start[ith]:
            if (ix + p.dx, iy + p.dy, p.end_heading) != (qx, qy, qth):
                continue
            if qv != STOPPED and p.direction != qv:
                continue
            c = self._edge_map_cost(base, p) + (
                self.lattice.switch_penalty if p.direction != iv else 0)
            if c < best_c:
                best, best_c = p, c
        if best is None:
            raise ValueError(f"no edge from {self.coords[u]} to {self.coords[v]}")
        return best

    # -- heuristics ---------------------------------------------------------------------
    def h2d_table(self, ix: int, iy: int) -> np.ndarray:
        """h_2D from (and, by symmetry, to) cell ``(ix, iy)``: an array (height, width).

        Dijkstra over the cells with the lattice's displacements; the step ``p -> p + d``
        costs ``ceil(c_min(d) * max(m(p), m(p + d)))`` (c_min: the cheapest base cost of
        a primitive with displacement d or -d), impossible onto or from a lethal cell.
        Every lattice edge costs at least its step here, so the result is a lower bound
        and consistent. Cached (the last few reference cells).
        """
        key = (ix, iy)
        table = self._h2d.get(key)
        if table is not None:
            self._h2d.move_to_end(key)
            return table
        w, h = self.width, self.height
        mult = self.costmap.cost
        dist = np.full((h, w), INF)
        if mult[iy, ix] != INF:
            steps = self.lattice.displacements
            dist_l = dist.tolist()
            mult_l = mult.tolist()
            dist_l[iy][ix] = 0
            OPEN = [(0, ix, iy)]
            while OPEN:
                d, x, y = heapq.heappop(OPEN)
                if d > dist_l[y][x]:
                    continue
                mp = mult_l[y][x]
                for (dx, dy), c in steps:
                    x2, y2 = x + dx, y + dy
                    if 0 <= x2 < w and 0 <= y2 < h:
                        mq = mult_l[y2][x2]
                        if mq == INF:
                            continue
                        m = mp if mp > mq else mq
                        d2 = d + (c if m == 1.0 else math.ceil(c * m - 1e-9))
                        if d2 < dist_l[y2][x2]:
                            dist_l[y2][x2] = d2
                            heapq.heappush(OPEN, (d2, x2, y2))
            dist = np.array(dist_l, dtype=float)
        self._h2d[key] = dist
        if len(self._h2d) > 8:
            self._h2d.popitem(last=False)
        return dist

    def h_2d(self, a: int, b: int) -> float:
        """Obstacle-aware lower bound of the cost from ``a`` to ``b`` (may be ``inf``)."""
        ax, ay = self.coords[a][:2]
        bx, by = self.coords[b][:2]
        for cell, other in (((ax, ay), (bx, by)), ((bx, by), (ax, ay))):
            table = self._h2d.get(cell)
            if table is not None:
                v = table[other[1], other[0]]
                return INF if v == INF else int(v)
        # neither cached: the planner keeps one argument fixed (b for A*, a for AD*)
        if self._last_b == (bx, by) and self._last_a != (ax, ay):
            v = self.h2d_table(bx, by)[ay, ax]
        else:
            self._last_a, self._last_b = (ax, ay), (bx, by)
            v = self.h2d_table(ax, ay)[by, bx]
        return INF if v == INF else int(v)

    _last_a = _last_b = None

    def h_fs(self, a: int, b: int) -> int:
        """Free-space lower bound of the cost from ``a`` to ``b`` (see Lattice.h_fs)."""
        return self.lattice.h_fs(self.coords[a], self.coords[b])

    def heuristic(self, a: int, b: int):
        """h(a, b): the chosen heuristic, a consistent lower bound of the cost a -> b."""
        if a == b:
            return 0
        mode = self.heuristic_mode
        if mode == "zero":
            return 0
        if mode == "fs":
            return self.h_fs(a, b)
        h2 = self.h_2d(a, b)
        if mode == "2d":
            return h2
        return max(h2, self.h_fs(a, b))

    # -- changes of the map ------------------------------------------------------------
    def update_map(self, costmap: CostMap | None = None,
                   obstacles: CostMap | None = None) -> list:
        """Replace the cost map and/or the obstacle map; return the changed edges.

        Only edges with a numbered endpoint are reported (a state never generated has
        never been looked at by a planner). Pass the list to
        ``AnytimeDStar.update_edges``. The h_2D tables are rebuilt lazily.

        Parameters
        ----------
        costmap, obstacles : CostMap, optional
            New maps of the same shape, origin and resolution; ``None`` keeps the current
            one. If the graph was built without ``obstacles``, the footprint is checked
            against the new costmap's lethal cells.

        Returns
        -------
        list of EdgeChange

        Raises
        ------
        TypeError, ValueError
            For maps of another type, resolution, shape or origin (nothing changes then).
        """
        new_cost = self.costmap if costmap is None else costmap
        self._check_map(new_cost, "costmap", self.lattice, like=self.costmap)
        new_obs = self.obstacles if obstacles is None else obstacles
        if new_obs is not None:
            self._check_map(new_obs, "obstacles", self.lattice, like=self.costmap)
        old_mult, old_lethal = self._mult, self._lethal
        old_lethal_2d = np.isinf((self.obstacles if self.obstacles is not None
                                  else self.costmap).cost)
        new_lethal_2d = np.isinf((new_obs if new_obs is not None else new_cost).cost)
        changed = (self.costmap.cost != new_cost.cost) | (old_lethal_2d != new_lethal_2d)
        old_cache = self._mcost
        self._set_maps(new_cost, new_obs)
        if not changed.any():
            self._mcost = old_cache
            return []
        cy, cx = np.nonzero(changed)
        changes = []
        lat, pad, pw = self.lattice, self.pad, self.pw
        penalty = lat.switch_penalty
        for p in lat.primitives:
            offs = np.unique(np.concatenate([p.center_cells, p.footprint_cells]), axis=0)
            sx = (cx[:, None] - offs[None, :, 0]).ravel()
            sy = (cy[:, None] - offs[None, :, 1]).ravel()
            ok = (sx >= 0) & (sx < self.width) & (sy >= 0) & (sy < self.height)
            sx, sy = sx[ok], sy[ok]
            ex, ey = sx + p.dx, sy + p.dy
            inside = (ex >= 0) & (ex < self.width) & (ey >= 0) & (ey < self.height)
            seen = self._seen[sy, sx, p.start_heading]
            seen[inside] |= self._seen[ey[inside], ex[inside], p.end_heading]
            if not seen.any():
                continue
            starts = np.unique(np.stack([sx[seen], sy[seen]], axis=1), axis=0)
            for ix, iy in starts.tolist():
                base = (iy + pad) * pw + ix + pad
                key = (base, p.index)
                old = old_cache.pop(key, None)
                if old is None:
                    old = self._map_cost(base, p, old_mult, old_lethal)
                new = self._map_cost(base, p)
                if old == new:
                    continue
                q = (ix + p.dx, iy + p.dy, p.end_heading)
                for iv in (FORWARD, REVERSE):
                    u = (ix, iy, p.start_heading, iv)
                    extra = penalty if iv != p.direction else 0
                    for v in (q + (p.direction,), q + (STOPPED,)):
                        if u in self.ids or v in self.ids:
                            changes.append(EdgeChange(self._id(u), self._id(v),
                                                      old + extra, new + extra))
        # keep the cached costs of untouched edges
        for key, c in old_cache.items():
            self._mcost.setdefault(key, c)
        return changes

    # -- reading a path ------------------------------------------------------------------
    def path_primitives(self, path) -> list:
        """The primitive of every step of ``path`` (a list of state ids)."""
        return [self.edge_primitive(u, v) for u, v in zip(path, path[1:])]

    def path_poses(self, path) -> np.ndarray:
        """Dense world poses along ``path``: an array (n, 4) of x, y, theta, direction
        (+1 forward, -1 reverse)."""
        if not path:
            return np.zeros((0, 4))
        rows = []
        x0, y0, th0 = self.pose(path[0])
        rows.append((x0, y0, th0, 1.0 if self.coords[path[0]][3] != REVERSE else -1.0))
        for u, v in zip(path, path[1:]):
            p = self.edge_primitive(u, v)
            ux, uy, _ = self.pose(u)
            sign = 1.0 if p.direction == FORWARD else -1.0
            for px, py, pth in p.poses[1:]:
                rows.append((ux + px, uy + py, pth, sign))
        return np.array(rows)


# -- parking and recovery ---------------------------------------------------------------------
@dataclass
class ParkingPlan:
    """What :func:`plan_parking` returns.

    Attributes
    ----------
    result : PlanResult
        The planner's answer (path of state ids, integer cost, epsilon bound, expansions).
    graph : LatticeGraph
    planner : AnytimeDStar
        Keep it to replan after :meth:`LatticeGraph.update_map` or to move the start.
    start, goal : int
        State ids; ``goal`` is a ``STOPPED`` state.
    poses : ndarray (n, 4)
        Dense x, y, theta, direction (+1 / -1) along the path (empty if none).
    snap_error : (float, float)
        Distance (m) and heading difference (rad) between the requested goal pose and the
        lattice goal state.
    """

    result: object
    graph: LatticeGraph
    planner: object
    start: int
    goal: int
    poses: np.ndarray
    snap_error: tuple

    @property
    def cost_seconds(self) -> float:
        """The path cost in seconds (``inf`` without a path)."""
        return self.result.cost / COST_SCALE


def _check_pose(pose, name):
    try:
        values = [float(v) for v in pose]
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be (x, y, theta) numbers, got {pose!r}") from None
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise ValueError(f"{name} must be three finite numbers (x, y, theta), got {pose!r}")
    return values


def plan_parking(costmap: CostMap, start_pose, goal_pose, *, lattice: Lattice | None = None,
                 obstacles: CostMap | None = None, start_direction: str = "forward",
                 epsilon: float = 3.0, epsilon_step: float = 0.5, heuristic: str = "max",
                 max_expansions: int | None = None, time_limit: float | None = None,
                 trace=None) -> ParkingPlan:
    """Plan from ``start_pose`` to come to rest at ``goal_pose`` with AD* on the lattice.

    The goal pose is snapped to the nearest lattice state (its cell, nearest heading) in
    the ``STOPPED`` velocity class; the snapping error is at most half a cell diagonal
    and half a heading bin, and is returned (``boss_spec.md`` section 5, edge cases).

    Parameters
    ----------
    costmap : CostMap
        Multipliers for the reference point (an inflated map).
    start_pose, goal_pose : (x, y, theta)
        World metres and radians.
    lattice : Lattice, optional
        Default ``car_lattice(costmap.resolution)``.
    obstacles : CostMap, optional
        Map for the footprint check (see :class:`LatticeGraph`).
    start_direction : {"forward", "reverse"}
        The direction the vehicle last drove (a change costs the switch penalty).
    epsilon, epsilon_step : float
        AD*'s initial inflation and its decrement.
    heuristic : {"max", "2d", "fs", "zero"}
    max_expansions, time_limit
        AD*'s budget for this call.
    trace : Trace, optional

    Returns
    -------
    ParkingPlan

    Raises
    ------
    ValueError
        For a pose that is not three finite numbers, outside the map, or in collision,
        an unknown direction, or bad planner parameters.

    Examples
    --------
    >>> fp = Footprint(2.0, 1.0, 0.5, "rear_axle")
    >>> lat = car_lattice(1.0, footprint=fp, hfs_cap_s=8.0)
    >>> plan = plan_parking(CostMap(np.ones((8, 12))), (2.5, 4.5, 0.0), (8.5, 4.5, 0.0),
    ...                     lattice=lat)
    >>> plan.result.status, plan.cost_seconds, plan.result.epsilon
    ('solved', 3.0, 1.0)
    """
    from ..search.anytime_dstar import AnytimeDStar

    start_pose = _check_pose(start_pose, "start_pose")
    goal_pose = _check_pose(goal_pose, "goal_pose")
    directions = {"forward": FORWARD, "reverse": REVERSE}
    if start_direction not in directions:
        raise ValueError(f"start_direction must be 'forward' or 'reverse', "
                         f"got {start_direction!r}")
    lattice = car_lattice(costmap.resolution) if lattice is None else lattice
    graph = LatticeGraph(lattice, costmap, obstacles=obstacles, heuristic=heuristic)
    start = graph.snap(*start_pose, directions[start_direction])
    goal = graph.snap(*goal_pose, STOPPED)
    gx, gy, gth = graph.pose(goal)
    snap_error = (math.hypot(gx - goal_pose[0], gy - goal_pose[1]),
                  abs(wrap(gth - goal_pose[2])))
    planner = AnytimeDStar(graph, start, goal, epsilon=epsilon, epsilon_step=epsilon_step,
                           trace=trace)
    result = planner.plan(max_expansions=max_expansions, time_limit=time_limit)
    poses = graph.path_poses(result.path) if result.path else np.zeros((0, 4))
    return ParkingPlan(result, graph, planner, start, goal, poses, snap_error)


def recovery_goals(pose, level: int, *, ahead_m: float = 10.0) -> list:
    """Goal poses for the lattice planner at an error-recovery level [edu].

    Boss's error recovery "uses the same lattice planner, has error level, never gives
    up" [brief]; the levels themselves belong to the behavioral executive
    (:mod:`boss_tutorial.behavior.recovery`, ``ROAD_LEVELS``: 8 levels, reverse at 5,
    U-turn at 6). This helper's ``level`` is a *search width*, not the executive's level
    number: it only turns a width into goal poses for the lattice, more permissive as the
    width grows:

    * width 1: straight ahead ``ahead_m`` (a way around the blockage, same direction;
      the kind of goal of the executive's levels 1-3);
    * width 2: the width-1 goal, then 3 m to the left and right of it (leave the lane;
      like the executive's level 4);
    * width >= 3: also a U-turn: the current position facing the opposite way (like the
      executive's level 6). The executive's reverse goal (level 5) is not produced here.

    Parameters
    ----------
    pose : (x, y, theta)
    level : int
        The search width, >= 1.
    ahead_m : float
        How far ahead the forward goals lie (m, > 0).

    Returns
    -------
    list of (x, y, theta)
        Ordered by preference.

    Raises
    ------
    ValueError
        For a pose that is not three finite numbers or a level below 1.

    Examples
    --------
    >>> [tuple(round(v, 2) for v in g) for g in recovery_goals((0.0, 0.0, 0.0), 3)]
    [(10.0, 0.0, 0.0), (10.0, 3.0, 0.0), (10.0, -3.0, 0.0), (0.0, 0.0, 3.14)]
    """
    x, y, th = _check_pose(pose, "pose")
    if isinstance(level, bool) or not isinstance(level, (int, np.integer)) or level < 1:
        raise ValueError(f"level must be an integer >= 1, got {level!r}")
    if not (isinstance(ahead_m, (int, float)) and math.isfinite(ahead_m) and ahead_m > 0):
        raise ValueError(f"ahead_m must be a positive number, got {ahead_m!r}")
    c, s = math.cos(th), math.sin(th)
    ax, ay = x + ahead_m * c, y + ahead_m * s
    goals = [(ax, ay, th)]
    if level >= 2:
        goals += [(ax - 3.0 * s, ay + 3.0 * c, th), (ax + 3.0 * s, ay - 3.0 * c, th)]
    if level >= 3:
        goals.append((x, y, wrap(th + math.pi) if wrap(th + math.pi) != -math.pi
                      else math.pi))
    return goals
