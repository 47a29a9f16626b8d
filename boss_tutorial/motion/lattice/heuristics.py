"""The lattice's two heuristics: obstacle-aware h_2D and free-space h_FS.

Both are lower bounds of the cost between two lattice states, in the edge costs' integer
units, and both are exact shortest-path costs of a *relaxation* of the lattice (a graph in
which every lattice edge has a path that costs no more), hence admissible and consistent;
so is their max (Likhachev & Ferguson 2009; Ferguson, Howard & Likhachev 2008).

* **h_2D** forgets the heading: an 8-connected Dijkstra over the map's cells, a step
  between neighbouring cells costing ``floor(s * max(m(p), m(q)))`` with ``s`` the
  straight or diagonal step cost of :func:`h2d_step_costs`, and no step onto a lethal
  cell. It knows the walls, not the car. It is computed lazily from its source cell
  (:class:`GridDijkstra`): only as far out as the search asks.
* **h_FS** forgets the map: the exact cost on the empty lattice, from a Dijkstra on the
  lattice itself (:func:`free_space_costs`), up to a cap. It knows the car, not the walls.
"""

from __future__ import annotations

import heapq
import math

import numpy as np

INF = math.inf
SQRT2 = math.sqrt(2.0)
_NEIGHBOURS = ((1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1))


def _grid_path(cells, goal, straight, diagonal):
    """Cheapest 8-connected path from (0, 0) to ``goal`` inside the set ``cells``."""
    dist = {(0, 0): 0}
    OPEN = [(0, (0, 0))]
    while OPEN:
        d, c = heapq.heappop(OPEN)
        if c == goal:
            return d
        if d > dist[c]:
            continue
        for dx, dy in _NEIGHBOURS:
            q = (c[0] + dx, c[1] + dy)
            if q in cells:
                nd = d + (diagonal if dx and dy else straight)
                if nd < dist.get(q, INF):
                    dist[q] = nd
                    heapq.heappush(OPEN, (nd, q))
    return INF


def h2d_step_costs(lattice) -> tuple:
    """Integer costs ``(straight, diagonal)`` of h_2D's grid steps, at most what the
    lattice pays.

    Every primitive's reference point sweeps a chain of 8-connected centre cells from its
    start cell to its end cell. The step costs are the largest integers for which the
    cheapest such chain inside every primitive's own centre cells costs at most its base
    cost; the chain's cells all have multipliers at most the edge's ``m``, so every
    lattice edge has a grid path that costs no more than it, and the grid Dijkstra is a
    lower bound. (For the car lattice: 3209 per 0.5 m cell, 7.4 % below the forward
    driving time, because a straight move at 26.57 degrees passes a cell corner and the
    grid needs a straight and a diagonal step, 2.414 cells, for its 2.236.)

    Raises
    ------
    ValueError
        If a primitive's centre cells do not join its start to its end.
    """
    chains = []
    for p in lattice.primitives:
        if (p.dx, p.dy) == (0, 0):
            continue
        cells = {tuple(c) for c in p.center_cells.tolist()}
        length = _grid_path(cells, (p.dx, p.dy), 1.0, SQRT2)
        if length == INF:
            raise ValueError(f"primitive {p.index}: its centre cells do not join its start "
                             f"to its end cell ({p.dx}, {p.dy})")
        chains.append((p, cells, length))
    if not chains:
        return 0, 0
    unit = min(p.base_cost / length for p, _, length in chains)
    straight = int(math.floor(unit - 1e-9))
    diagonal = int(math.floor(unit * SQRT2 - 1e-9))
    # check in exact integers that no chain costs more than its primitive
    while straight > 0 and any(_grid_path(cells, (p.dx, p.dy), straight, diagonal)
                               > p.base_cost for p, cells, _ in chains):
        straight, diagonal = straight - 1, diagonal - 1
    return max(straight, 0), max(diagonal, 0)


class GridDijkstra:
    """h_2D from one source cell: an 8-connected Dijkstra that runs only as far as asked.

    :meth:`distance` settles cells in order of cost until it settles the one asked for,
    and keeps OPEN for the next question, so the search pays only for the cells it reads.
    The grid is undirected (a step costs the same both ways), so the distance from the
    source to a cell is also the distance from the cell to the source.

    Parameters
    ----------
    mult : list of float
        Cost multipliers on a padded, flattened grid whose border cells are ``inf``.
    row : int
        Length of a padded row.
    source : int
        Flat index of the source cell.
    steps : (int, int)
        Straight and diagonal step costs (:func:`h2d_step_costs`).

    Examples
    --------
    >>> inf = math.inf
    >>> mult = [inf] * 5 + [inf, 1.0, 1.0, 1.0, inf] + [inf] * 5     # one row of 3 cells
    >>> d = GridDijkstra(mult, 5, 6, (10, 14))
    >>> d.distance(8), d.distance(7), d.settled
    (20, 10, 3)
    """

    def __init__(self, mult, row: int, source: int, steps):
        self.mult = mult
        straight, diagonal = steps
        self.neighbours = [(dy * row + dx, diagonal if dx and dy else straight)
                           for dx, dy in _NEIGHBOURS]
        # per cell of the padded grid, flat: the best distance so far and whether it is
        # settled (final)
        self.dist = [INF] * len(mult)
        self.dist[source] = 0
        self.done = bytearray(len(mult))
        self.OPEN = [(0, source)] if mult[source] != INF else []
        self.settled = 0

    def distance(self, cell: int):
        """The grid cost between the source and ``cell`` (``inf`` if unreachable)."""
        if self.done[cell]:
            return self.dist[cell]
        mult, dist, done, OPEN = self.mult, self.dist, self.done, self.OPEN
        neighbours = self.neighbours
        pop, push, floor = heapq.heappop, heapq.heappush, math.floor
        while OPEN:
            d, c = pop(OPEN)
            if done[c]:
                continue
            done[c] = 1
            self.settled += 1
            mc = mult[c]
            for off, s in neighbours:
                q = c + off
                mq = mult[q]
                if mq == INF or done[q]:
                    continue
                m = mc if mc > mq else mq
                nd = d + (s if m == 1.0 else floor(s * m))
                if nd < dist[q]:
                    dist[q] = nd
                    push(OPEN, (nd, q))
            if c == cell:
                return d
        return INF


def free_space_costs(lattice, heading: int, direction: int) -> dict:
    """Exact free-space costs from ``(0, 0, heading, direction)``: a dict
    ``(dx, dy, j, iv) -> cost`` of every state with cost <= ``lattice.hfs_cap``.

    A Dijkstra on the empty, unbounded lattice, stopped when the smallest cost in OPEN
    exceeds the cap, so every state it did not settle costs more than the cap.
    """
    from .primitives import STOPPED

    table = {}
    start = (0, 0, heading, direction)
    OPEN = [(0, start)]
    best = {start: 0}
    cap, penalty = lattice.hfs_cap, lattice.switch_penalty
    moves = [[(p.base_cost, p.direction, p.dx, p.dy, p.end_heading) for p in ps]
             for ps in lattice.by_start]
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
        for base, d, dx, dy, j2 in moves[j]:
            c = g + base + (penalty if d != iv else 0)
            if c > cap:
                continue
            for s2 in ((x + dx, y + dy, j2, d), (x + dx, y + dy, j2, STOPPED)):
                if c < best.get(s2, INF):
                    best[s2] = c
                    heapq.heappush(OPEN, (c, s2))
    return table


def table_arrays(lattice, heading, direction):
    """The h_FS table of ``(heading, direction)`` as arrays dx, dy, j, iv, cost (kept),
    sorted by end heading ``j`` and velocity class ``iv`` (see :func:`table_rows`)."""
    cache = lattice.__dict__.setdefault("_hfs_arrays", {})
    key = (heading, direction)
    if key not in cache:
        table = lattice.hfs_table(heading, direction)
        keys = np.array(list(table), dtype=np.int64).reshape(-1, 4)
        cost = np.fromiter(table.values(), dtype=np.int64, count=len(table))
        order = np.lexsort((keys[:, 3], keys[:, 2]))   # by j, then iv
        keys, cost = keys[order], cost[order]
        # where each (j, iv) group begins: table_rows() slices instead of masking
        group = keys[:, 2] * 3 + keys[:, 3]
        bounds = np.searchsorted(group, np.arange(3 * lattice.num_headings + 1))
        cache[key] = ((keys[:, 0], keys[:, 1], keys[:, 2], keys[:, 3], cost), bounds)
    return cache[key][0]


def table_rows(lattice, heading, direction, j, iv):
    """The entries of :func:`table_arrays` that end in heading ``j``, class ``iv``:
    arrays dx, dy, cost (a slice of the sorted table, no copy)."""
    table_arrays(lattice, heading, direction)
    (dx, dy, _, _, cost), bounds = lattice._hfs_arrays[(heading, direction)]
    a, b = bounds[j * 3 + iv], bounds[j * 3 + iv + 1]
    return dx[a:b], dy[a:b], cost[a:b]


def _turn(dx, dy, t):
    for _ in range(t % 4):
        dx, dy = -dy, dx
    return dx, dy


def free_space_grid(lattice, ref: tuple, towards: bool, width: int, height: int):
    """h_FS between ``ref`` and every state of a ``width`` x ``height`` map at once: a
    flat array indexed by state id (``((iy * width + ix) * N + itheta) * 3 + iv``) of
    ``lattice.h_fs(s, ref)`` if ``towards`` (A*'s use) else ``lattice.h_fs(ref, s)``
    (AD*'s use), built with numpy from the lattice's tables (a few milliseconds).
    """
    from .primitives import STOPPED

    n, sym = lattice.num_headings, lattice.symmetry
    rx, ry, rth, rv = ref
    out = np.full((height, width, n, 3), lattice.hfs_cap, dtype=np.int64)
    turns = range(n // sym) if sym else [0]
    classes = range(sym) if sym else range(n)
    if towards:
        # every start heading k + t * sym, read from the table of class k turned t times:
        # the entries that end in the reference's heading (turned back) and class
        for k in classes:
            for t in turns:
                for iv in (0, 1):
                    dx, dy, c = table_rows(lattice, k, iv, (rth - t * (sym or 0)) % n, rv)
                    tx, ty = _turn(dx, dy, t)
                    ax, ay = rx - tx, ry - ty
                    inside = (ax >= 0) & (ax < width) & (ay >= 0) & (ay < height)
                    out[ay[inside], ax[inside], (k + t * (sym or 0)) % n, iv] = c[inside]
    elif rv != STOPPED:
        k, t = lattice.canonical(rth)
        dx, dy, j, v, c = table_arrays(lattice, k, rv)
        tx, ty = _turn(dx, dy, t)
        bx, by = rx + tx, ry + ty
        inside = (bx >= 0) & (bx < width) & (by >= 0) & (by < height)
        out[by[inside], bx[inside], (j[inside] + t * (sym or 0)) % n, v[inside]] = c[inside]
    # never below the straight-line bound (computed like Lattice.euclidean_cost)
    gx, gy = np.meshgrid(np.arange(width) - rx, np.arange(height) - ry)
    euclid = np.floor(np.sqrt(gx * gx + gy * gy) * lattice.cost_per_cell + 1e-9)
    np.maximum(out, euclid.astype(np.int64)[:, :, None, None], out=out)
    if towards:
        out[:, :, :, STOPPED] = 0
    elif rv == STOPPED:
        out[:] = 0
    return out.ravel()
