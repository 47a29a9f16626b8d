"""The lattice on a cost map: the graph A* and AD* search.

A state is ``(ix, iy, itheta, iv)``: the cell of the reference point, a heading index and
a velocity class (``FORWARD``, ``REVERSE`` or ``STOPPED``, the class a plan ends in; it
has no successors). Planners see integer ids, computed from the coordinates,
``id = ((iy * width + ix) * headings + itheta) * 3 + iv``, so a successor's id is the
state's id plus a constant of the primitive (:attr:`LatticeGraph.coords` goes back).

Edge cost (after SBPL's ``environment_navxythetalat``): ``ceil(base * m) + penalty``,
``m`` the largest cost multiplier of the primitive's centre cells (start and end cells
included: SBPL's rule that keeps the 2-D heuristic consistent), infinite if one of them is
lethal or a footprint cell is an obstacle, ``penalty`` the lattice's switch penalty when
the motion's direction differs from the state's.

Speed: edge costs are computed in bulk with numpy, for the primitives of one heading over
a block of ``TILE_ROWS`` map rows at a time, when the search first needs that heading in
that block (a primitive's footprint is checked with one slice of a precomputed "any
obstacle in the next L cells" map per row of its swept cells); each state's successor
and predecessor lists are built once from them and kept until the map changes. The
heuristic's tables are built per fixed end (:meth:`LatticeGraph.heuristic_to` for A*'s
goal, :meth:`LatticeGraph.heuristic_from` for AD*'s start) before the search, and each
value is kept.
"""

from __future__ import annotations

import math

import numpy as np

from ...search.graph import EdgeChange
from ...world.costmap import CostMap
from .heuristics import GridDijkstra, free_space_grid
from .primitives import FORWARD, REVERSE, STOPPED, Lattice, Primitive

INF = math.inf
#: Map rows per block of the edge-cost tables (built when the search first enters one).
TILE_ROWS = 16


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
        ``max(h_2D, h_FS)`` (the default), one of them alone, or 0 (Dijkstra). The h_FS
        tables are built here, once per lattice, so that no search pays for them.

    Attributes
    ----------
    coords : StateCoords
        ``coords[id] -> (ix, iy, itheta, iv)``; :meth:`state` goes the other way.

    Raises
    ------
    TypeError, ValueError
        For maps that are not CostMaps, of another resolution or shape, or an unknown
        heuristic.

    Examples
    --------
    >>> from boss_tutorial.search import astar
    >>> from boss_tutorial.search.costs import COST_SCALE
    >>> from boss_tutorial.world.inflation import Footprint
    >>> from boss_tutorial.motion.lattice import car_lattice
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
        self.width, self.height = costmap.width, costmap.height
        self.resolution = lattice.resolution
        self.origin = tuple(costmap.origin)
        reach = 1
        for p in lattice.primitives:
            reach = max(reach, int(np.abs(p.footprint_cells).max(initial=0)),
                        int(np.abs(p.center_cells).max()))
        for cells in lattice.pose_cells:
            reach = max(reach, int(np.abs(cells).max(initial=0)))
        self.pad = reach + 1
        self.pw = self.width + 2 * self.pad
        pw = self.pw
        flat = [(p.center_cells[:, 1] * pw + p.center_cells[:, 0],
                 p.footprint_cells[:, 1] * pw + p.footprint_cells[:, 0])
                for p in lattice.primitives]
        self._center_flat = [c for c, _ in flat]
        self._fp_flat = [f for _, f in flat]
        self._pose_flat = [c[:, 1] * pw + c[:, 0] for c in lattice.pose_cells]
        # per heading, what the cost tables need of each primitive: successors are
        # priced from the start cell, predecessors from the end cell
        # (they depend only on the padded row length: kept with the lattice per length)
        specs = lattice.__dict__.setdefault("_graph_specs", {})
        if pw not in specs:
            specs[pw] = ([[self._spec(p, 0) for p in ps] for ps in lattice.by_start],
                         [[self._spec(p, 1) for p in ps] for ps in lattice.by_end])
        self._out, self._in = specs[pw]
        self._run_lengths = sorted({o1 - o0 + 1 for spec in (self._out, self._in)
                                    for ps in spec for _, runs, _ in ps for o0, o1 in runs})

        self.coords = StateCoords(self.width, self.height, lattice.num_headings)
        # id offset of each primitive's end state (before its velocity class is added)
        n, w = lattice.num_headings, self.width
        self._out_moves = [[(((p.dy * w + p.dx) * n + p.end_heading - k) * 3, p.direction)
                            for p in ps] for k, ps in enumerate(lattice.by_start)]
        self._in_moves = [[(((p.dy * w + p.dx) * n + k - p.start_heading) * 3, p.direction)
                           for p in ps] for k, ps in enumerate(lattice.by_end)]
        self._named: set = set()          # ids handed out by state() and snap()
        self.heuristic_mode = heuristic
        self._set_maps(costmap, obstacles)

    def _spec(self, p, from_end):
        """Primitive ``p``'s centre-cell offsets and footprint runs (flat, padded), seen
        from its start cell or (``from_end``) from its end cell, and its base cost."""
        shift = (p.dy * self.pw + p.dx) if from_end else 0
        runs = []
        for dy in np.unique(p.footprint_cells[:, 1]).tolist():
            xs = np.sort(p.footprint_cells[p.footprint_cells[:, 1] == dy, 0])
            # split the row into runs of consecutive cells
            breaks = np.nonzero(np.diff(xs) > 1)[0]
            for a, b in zip(np.r_[0, breaks + 1], np.r_[breaks, len(xs) - 1]):
                runs.append((dy * self.pw + int(xs[a]) - shift,
                             dy * self.pw + int(xs[b]) - shift))
        return (self._center_flat[p.index] - shift).tolist(), runs, p.base_cost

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
        # a run of L footprint cells in a row hits an obstacle iff the count of lethal
        # cells over it is positive: from prefix counts, once per map and run length L,
        # window[L][b] says whether the L cells from flat cell b hold one (one slice and
        # one "or" per run in _costs)
        prefix = np.concatenate([[0], np.cumsum(self._lethal, dtype=np.int64)])
        self._lethal_window = {length: prefix[length:] > prefix[:-length]
                               for length in self._run_lengths}
        self._mult_list = None            # h_2D's copy of _mult as a list, made on demand
        self._tiles: dict = {}
        self._tiles_in: dict = {}
        self._succ: dict = {}
        self._pred: dict = {}
        # h_2D depends on the map: its searches and every kept value go; the fixed ends
        # (_h_ref) and the h_FS grids (free space: no map) stay
        self._h2d: dict = {}
        self._h_to: dict = {}
        self._h_from: dict = {}
        self._to_fn = self._from_fn = None   # the fixed ends' h functions, made on demand
        if not hasattr(self, "_fs_grids"):
            self._h_ref = (None, None)
            self._fs_grids: dict = {}

    # -- edge costs in bulk ----------------------------------------------------------------
    def _tile(self, iy: int, k: int, inward: bool = False):
        """The cost table of heading ``k`` over the block of ``TILE_ROWS`` map rows
        holding row ``iy``, built on first use: ``(lo, table)``, ``table[b - lo]`` the map
        costs (-1 for none) of heading ``k``'s primitives from flat cell ``b`` or,
        ``inward``, of the primitives that end in ``b`` with heading ``k``. (Per heading:
        a backward search reads few successor lists, and a search that stays in a few
        headings of a block pays only for those.)"""
        t = iy // TILE_ROWS
        tiles = self._tiles_in if inward else self._tiles
        tile = tiles.get((t, k))
        if tile is None:
            y0, y1 = t * TILE_ROWS, min(self.height, (t + 1) * TILE_ROWS)
            lo, n = (y0 + self.pad) * self.pw, (y1 - y0) * self.pw
            tile = tiles[(t, k)] = (lo, self._costs(lo, n, (self._in if inward else
                                                            self._out)[k]))
        return tile

    def _costs(self, lo: int, n: int, specs) -> np.ndarray:
        """Map costs (``_map_cost``, -1 for ``inf``) of the primitives ``specs`` from the
        ``n`` flat cells from ``lo`` on, computed with numpy: an array (n, len(specs))."""
        mult, window = self._mult, self._lethal_window
        out = np.empty((len(specs), n), dtype=np.int64)
        with np.errstate(invalid="ignore"):
            for i, (centers, runs, base) in enumerate(specs):
                m = mult[lo + centers[0]:lo + centers[0] + n].copy()
                for o in centers[1:]:
                    np.maximum(m, mult[lo + o:lo + o + n], out=m)
                hit = np.isinf(m)
                for o0, o1 in runs:
                    hit |= window[o1 - o0 + 1][lo + o0:lo + o0 + n]
                c = np.where(m == 1.0, float(base), np.ceil(base * m - 1e-9))
                c[hit] = -1
                out[i] = c
        return out.T.copy()

    # -- states -------------------------------------------------------------------------
    def flat(self, ix: int, iy: int) -> int:
        """Index of cell ``(ix, iy)`` in the padded, flattened maps."""
        return (iy + self.pad) * self.pw + ix + self.pad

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
        n = self.lattice.num_headings
        if not 0 <= itheta < n:
            raise ValueError(f"itheta must be in 0..{n - 1}, got {itheta}")
        if iv not in (FORWARD, REVERSE, STOPPED):
            raise ValueError(f"iv must be FORWARD (0), REVERSE (1) or STOPPED (2), got {iv}")
        i = ((int(iy) * self.width + int(ix)) * n + int(itheta)) * 3 + int(iv)
        self._named.add(i)
        return i

    def generated(self) -> set:
        """The ids a planner can have seen: those handed out by :meth:`state` and
        :meth:`snap` and those in the successor and predecessor lists built so far."""
        out = set(self._named)
        for lists in (self._succ, self._pred):
            out.update(lists)
            for edges in lists.values():
                out.update(s2 for s2, _ in edges)
        return out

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
        base = self.flat(ix, iy)
        return bool(self._lethal[base + self._pose_flat[ith]].any()
                    or self._mult[base] == INF)

    def has_state(self, s) -> bool:
        """Whether ``s`` is a state id of this graph at all (in collision or not): what
        ``AnytimeDStar.update_edges`` checks of every changed edge's ends.

        Examples
        --------
        >>> from boss_tutorial.motion.lattice import car_lattice
        >>> graph = LatticeGraph(car_lattice(1.0), CostMap(np.ones((4, 5))))
        >>> graph.has_state(0), graph.has_state(len(graph.coords)), graph.has_state(-1)
        (True, False, False)
        """
        return (not isinstance(s, bool) and isinstance(s, (int, np.integer))
                and 0 <= s < len(self.coords))

    def validate_state(self, s, role: str = "state") -> None:
        """Raise ``ValueError`` naming ``role`` unless ``s`` is a state id whose vehicle
        pose is collision-free."""
        if not self.has_state(s):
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
        c = self._map_costs(np.array([base]), p, mult, lethal)[0]
        return INF if c == INF else int(c)

    def _map_costs(self, bases, p: Primitive, mult=None, lethal=None) -> np.ndarray:
        """:meth:`_map_cost` from every flat padded cell of the array ``bases`` at once
        (floats, ``inf`` where there is no edge)."""
        mult = self._mult if mult is None else mult
        lethal = self._lethal if lethal is None else lethal
        m = mult[bases[:, None] + self._center_flat[p.index][None, :]].max(axis=1)
        hit = np.isinf(m) | lethal[bases[:, None] + self._fp_flat[p.index][None, :]].any(axis=1)
        with np.errstate(invalid="ignore"):
            c = np.where(m == 1.0, float(p.base_cost), np.ceil(p.base_cost * m - 1e-9))
        c[hit] = INF
        return c

    def successors(self, s: int):
        """Pairs ``(s2, cost)``: every primitive from ``s`` whose cost is finite, to the
        moving end state and to the ``STOPPED`` end state (built once per state)."""
        out = self._succ.get(s)
        if out is not None:
            return out
        out = []
        iv = s % 3
        if iv != STOPPED:
            rest, ith = divmod(s // 3, self.lattice.num_headings)
            iy, ix = divmod(rest, self.width)
            lo, costs = self._tiles.get((iy // TILE_ROWS, ith)) or self._tile(iy, ith)
            penalty = self.lattice.switch_penalty
            base = s - iv
            cell = (iy + self.pad) * self.pw + ix + self.pad - lo
            for (offset, d), c in zip(self._out_moves[ith], costs[cell].tolist()):
                if c < 0:     # no edge: a lethal cell, an obstacle or the map's edge
                    continue
                if d != iv:
                    c += penalty
                out.append((base + offset + d, c))
                out.append((base + offset + STOPPED, c))
        self._succ[s] = out
        return out

    def predecessors(self, s: int):
        """Pairs ``(s0, cost)``: every state with a finite-cost primitive into ``s``
        (built once per state)."""
        out = self._pred.get(s)
        if out is not None:
            return out
        qv = s % 3
        rest, qth = divmod(s // 3, self.lattice.num_headings)
        qy, qx = divmod(rest, self.width)
        penalty = self.lattice.switch_penalty
        lo, costs = (self._tiles_in.get((qy // TILE_ROWS, qth))
                     or self._tile(qy, qth, inward=True))
        base = s - qv
        out = []
        cell = (qy + self.pad) * self.pw + qx + self.pad - lo
        for (offset, d), c in zip(self._in_moves[qth], costs[cell].tolist()):
            if c < 0 or (qv != STOPPED and d != qv):
                continue
            out.append((base - offset + FORWARD, c + (penalty if d != FORWARD else 0)))
            out.append((base - offset + REVERSE, c + (penalty if d != REVERSE else 0)))
        self._pred[s] = out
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
        base = self.flat(ix, iy)
        best, best_c = None, INF
        for p in self.lattice.by_start[ith]:
            if (ix + p.dx, iy + p.dy, p.end_heading) != (qx, qy, qth):
                continue
            if qv != STOPPED and p.direction != qv:
                continue
            c = self._map_cost(base, p) + (
                self.lattice.switch_penalty if p.direction != iv else 0)
            if c < best_c:
                best, best_c = p, c
        if best is None:
            raise ValueError(f"no edge from {self.coords[u]} to {self.coords[v]}")
        return best

    # -- heuristics ---------------------------------------------------------------------
    def h2d_search(self, ix: int, iy: int) -> GridDijkstra:
        """h_2D's grid Dijkstra from cell ``(ix, iy)`` (kept for the last few cells)."""
        return self._h2d_from(self.flat(ix, iy))

    def _h2d_from(self, key: int) -> GridDijkstra:
        d = self._h2d.get(key)
        if d is None:
            if self._mult_list is None:
                self._mult_list = self._mult.tolist()
            if len(self._h2d) >= 8:
                self._h2d.pop(next(iter(self._h2d)))
            d = self._h2d[key] = GridDijkstra(self._mult_list, self.pw, key,
                                              self.lattice.h2d_steps)
        return d

    def h2d_table(self, ix: int, iy: int) -> np.ndarray:
        """h_2D between cell ``(ix, iy)`` and every cell: an array (height, width) (for
        drawing and tests; the search reads :meth:`h2d_search` lazily)."""
        d = self.h2d_search(ix, iy)
        out = np.array([[d.distance(self.flat(x, y)) for x in range(self.width)]
                        for y in range(self.height)], dtype=float)
        return out

    def h_2d(self, a: int, b: int, ref: int | None = None) -> float:
        """Obstacle-aware lower bound of the cost from ``a`` to ``b`` (may be ``inf``):
        the grid distance between their cells (symmetric). It is read from the grid
        Dijkstra of ``ref`` (``a`` or ``b``) if given, else of whichever cell has one
        (default ``a``'s)."""
        ax, ay = self.coords[a][:2]
        bx, by = self.coords[b][:2]
        fa, fb = self.flat(ax, ay), self.flat(bx, by)
        if ref == b or (ref is None and fb in self._h2d and fa not in self._h2d):
            return self.h2d_search(bx, by).distance(fa)
        return self.h2d_search(ax, ay).distance(fb)

    def h_fs(self, a: int, b: int) -> int:
        """Free-space lower bound of the cost from ``a`` to ``b`` (see Lattice.h_fs)."""
        return self.lattice.h_fs(self.coords[a], self.coords[b])

    def _h_function(self, ref: int, towards: bool):
        """h between the fixed end ``ref`` and any state, as a function of the other
        end's id: ``h(s, ref)`` if ``towards`` else ``h(ref, s)`` (``s != ref``). The
        fixed end's tables (its h_FS grid, its h_2D search) are looked up once, here."""
        mode = self._heuristic_mode
        if mode == "zero":
            return lambda s: 0
        # h_FS of every state at once from the fixed end (numpy), read by id
        h_fs = self._fs_grid(ref, towards).item if mode != "2d" else None
        if mode == "fs":
            return h_fs
        # h_2D from the fixed end's grid Dijkstra, read at the other end's cell
        row, pad, pw, w = 3 * self.lattice.num_headings, self.pad, self.pw, self.width
        ry, rx = divmod(ref // row, w)
        distance = self._h2d_from((ry + pad) * pw + rx + pad).distance

        def h(s):
            oy, ox = divmod(s // row, w)
            h2 = distance((oy + pad) * pw + ox + pad)
            if h_fs is None or h2 == INF:
                return h2
            hf = h_fs(s)
            return h2 if h2 > hf else hf
        return h

    def _fixed_function(self, towards: bool):
        """The current fixed end's :meth:`_h_function` (made again after a map change)."""
        if towards:
            if self._to_fn is None:
                self._to_fn = self._h_function(self._h_ref[1], True)
            return self._to_fn
        if self._from_fn is None:
            self._from_fn = self._h_function(self._h_ref[0], False)
        return self._from_fn

    def _fs_grid(self, ref: int, towards: bool):
        key = (ref, towards)
        grid = self._fs_grids.get(key)
        if grid is None:
            if len(self._fs_grids) >= 4:
                self._fs_grids.pop(next(iter(self._fs_grids)))
            grid = self._fs_grids[key] = free_space_grid(
                self.lattice, self.coords[ref], towards, self.width, self.height)
        return grid

    def heuristic_to(self, goal: int):
        """h(s, goal) as a function of one state: A*'s use (see
        :func:`~boss_tutorial.search.astar.heuristic_towards`).

        The goal becomes the fixed end: its h_FS grid is built here, before the search
        (a few milliseconds of numpy); h_2D's grid Dijkstra from the goal's cell runs
        lazily, only as far out as the search reads. Values are kept. The function
        answers for the map of the moment it was made: ask again after :meth:`update_map`.

        Examples
        --------
        >>> from boss_tutorial.motion.lattice import car_lattice
        >>> from boss_tutorial.world.inflation import Footprint
        >>> lat = car_lattice(1.0, footprint=Footprint(2.0, 1.0, 0.5, "rear_axle"),
        ...                   hfs_cap_s=8.0)
        >>> graph = LatticeGraph(lat, CostMap(np.ones((8, 12))))
        >>> s, g = graph.state(2, 4, 0, FORWARD), graph.state(8, 4, 0, STOPPED)
        >>> h = graph.heuristic_to(g)
        >>> h(s) == graph.heuristic(s, g) == 41580, h(g)
        (True, 0)
        """
        return self._fixed_end(goal, towards=True)

    def heuristic_from(self, start: int):
        """h(start, s) as a function of one state: AD*'s use (it searches from the goal,
        its keys need the heuristic from the robot, s_start, to each state).

        The mirror of :meth:`heuristic_to`: the start's h_FS grid is built here, h_2D
        runs from the start's cell. :class:`~boss_tutorial.search.AnytimeDStar` calls it
        when it starts and whenever the start moves, so its searches read kept values.
        """
        return self._fixed_end(start, towards=False)

    def _fixed_end(self, ref: int, towards: bool):
        if isinstance(ref, bool) or not isinstance(ref, (int, np.integer)) \
                or not 0 <= ref < len(self.coords):
            raise ValueError(f"{'goal' if towards else 'start'} {ref!r} is not a state id "
                             f"of this lattice graph")
        ref_a, ref_b = self._h_ref
        if towards and ref_b != ref:
            self._h_ref, self._h_to, self._to_fn = (ref_a, ref), {}, None
        elif not towards and ref_a != ref:
            self._h_ref, self._h_from, self._from_fn = (ref, ref_b), {}, None
        compute = self._fixed_function(towards)   # the one-time tables, built now
        memo = self._h_to if towards else self._h_from

        def h(s):
            v = memo.get(s)
            if v is None:
                v = memo[s] = 0 if s == ref else compute(s)
            return v
        return h

    def heuristic(self, a: int, b: int):
        """h(a, b): the chosen heuristic, a consistent lower bound of the cost a -> b.

        Each value is computed once per fixed end and kept: A* asks for h(s, goal), AD*
        for h(start, s), so one end stays fixed while the other varies (and h_2D's grid
        Dijkstra runs from the fixed end's cell). :meth:`heuristic_to` and
        :meth:`heuristic_from` name the fixed end; a pair with neither end fixed takes
        ``b`` as the fixed end.
        """
        if a == b:
            return 0
        ref_a, ref_b = self._h_ref
        if b == ref_b:
            v = self._h_to.get(a)
            if v is None:
                v = self._h_to[a] = (self._to_fn or self._fixed_function(True))(a)
            return v
        if a == ref_a:
            v = self._h_from.get(b)
            if v is None:
                v = self._h_from[b] = (self._from_fn or self._fixed_function(False))(b)
            return v
        self._h_ref, self._h_to, self._h_from = (a, b), {}, {}
        self._to_fn = self._from_fn = None
        v = self._h_to[a] = self._fixed_function(True)(a)
        return v

    @property
    def heuristic_mode(self) -> str:
        """Which heuristic :meth:`heuristic` returns (setting it forgets kept values)."""
        return self._heuristic_mode

    @heuristic_mode.setter
    def heuristic_mode(self, mode: str) -> None:
        if mode not in self.HEURISTICS:
            raise ValueError(f"heuristic must be one of {self.HEURISTICS}, got {mode!r}")
        if mode in ("max", "fs"):
            self.lattice.prepare_hfs()
        self._heuristic_mode = mode
        self._h_ref, self._h_to, self._h_from = (None, None), {}, {}
        self._to_fn = self._from_fn = None

    # -- changes of the map ------------------------------------------------------------
    def update_map(self, costmap: CostMap | None = None,
                   obstacles: CostMap | None = None) -> list:
        """Replace the cost map and/or the obstacle map; return the changed edges.

        Only edges whose cost changed and that have a numbered endpoint are reported (a
        state never generated has never been looked at by a planner), so the list is the
        smallest one a planner needs. Pass it to ``AnytimeDStar.update_edges``. The kept
        successor and predecessor lists of those endpoints and the h_2D searches are
        dropped and rebuilt lazily.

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
        numbered = self.generated()      # before _set_maps forgets the lists
        succ, pred, tiles, tiles_in = self._succ, self._pred, self._tiles, self._tiles_in
        self._set_maps(new_cost, new_obs)
        if not changed.any():
            self._succ, self._pred = succ, pred
            self._tiles, self._tiles_in = tiles, tiles_in
            return []
        cy, cx = np.nonzero(changed)
        changes = []
        lat = self.lattice
        penalty = lat.switch_penalty
        seen = np.zeros((self.height, self.width, lat.num_headings), dtype=bool)
        if numbered:
            c = np.array([self.coords[i] for i in numbered], dtype=np.intp)
            seen[c[:, 1], c[:, 0], c[:, 2]] = True
        w, n, pad, pw = self.width, lat.num_headings, self.pad, self.pw
        for p in lat.primitives:
            offs = np.concatenate([p.center_cells, p.footprint_cells])
            sx = (cx[:, None] - offs[None, :, 0]).ravel()
            sy = (cy[:, None] - offs[None, :, 1]).ravel()
            ok = (sx >= 0) & (sx < w) & (sy >= 0) & (sy < self.height)
            sx, sy = sx[ok], sy[ok]
            ex, ey = sx + p.dx, sy + p.dy
            inside = (ex >= 0) & (ex < w) & (ey >= 0) & (ey < self.height)
            hit = seen[sy, sx, p.start_heading]
            hit[inside] |= seen[ey[inside], ex[inside], p.end_heading]
            if not hit.any():
                continue
            cells = np.unique(sy[hit] * w + sx[hit])      # each start cell once
            iy, ix = np.divmod(cells, w)
            bases = (iy + pad) * pw + ix + pad
            # the primitive's old and new cost from every such cell, in bulk
            old = self._map_costs(bases, p, old_mult, old_lethal)
            new = self._map_costs(bases, p)
            moved = old != new
            for cell, c_old, c_new in zip(cells[moved].tolist(), old[moved].tolist(),
                                          new[moved].tolist()):
                c_old = INF if c_old == INF else int(c_old)
                c_new = INF if c_new == INF else int(c_new)
                ux, uy = cell % w, cell // w
                u0 = ((uy * w + ux) * n + p.start_heading) * 3
                v0 = (((uy + p.dy) * w + ux + p.dx) * n + p.end_heading) * 3
                for iv in (FORWARD, REVERSE):
                    extra = penalty if iv != p.direction else 0
                    for v in (v0 + p.direction, v0 + STOPPED):
                        if u0 + iv in numbered or v in numbered:
                            changes.append(EdgeChange(u0 + iv, v, c_old + extra,
                                                      c_new + extra))
        # keep the cost tables of blocks far from the change, and the lists of every
        # state none of whose edges changed
        near = self.pad + 1
        def far(t):
            return (t + 1) * TILE_ROWS + near <= cy.min() or t * TILE_ROWS - near > cy.max()
        self._tiles = {tk: tile for tk, tile in tiles.items() if far(tk[0])}
        self._tiles_in = {tk: tile for tk, tile in tiles_in.items() if far(tk[0])}
        for ch in changes:
            succ.pop(ch.u, None)
            pred.pop(ch.v, None)
        self._succ, self._pred = succ, pred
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


class StateCoords:
    """``coords[id] -> (ix, iy, itheta, iv)``: the coordinates of a state id (a read-only
    sequence over every id of the graph)."""

    __slots__ = ("width", "height", "headings", "size")

    def __init__(self, width: int, height: int, headings: int):
        self.width, self.height, self.headings = width, height, headings
        self.size = width * height * headings * 3

    def __len__(self) -> int:
        return self.size

    def __getitem__(self, s: int) -> tuple:
        if not 0 <= s < self.size:
            raise IndexError(f"state id {s} is not in 0..{len(self) - 1}")
        rest, iv = divmod(s, 3)
        rest, ith = divmod(rest, self.headings)
        iy, ix = divmod(rest, self.width)
        return ix, iy, ith, iv
