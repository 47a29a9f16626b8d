"""An 8-connected grid graph over a :class:`CostMap`, with Moving AI's movement rules.

States are integers ``s = y * width + x`` (SBPL numbers its states the same way), so the
planners index plain dicts by small ints; :meth:`GridGraph.xy` and :meth:`GridGraph.state`
translate for people. Movement rules (those behind the Moving AI optimal lengths):

* a straight step costs 1 cell and a diagonal step sqrt(2) cells;
* a diagonal step is allowed only when both cells it passes between are not lethal
  (no corner cutting);
* an edge touching a lethal cell does not exist; an edge between cells with multipliers
  ``m_a`` and ``m_b`` costs ``ceil(COST_SCALE * length * (m_a + m_b) / 2)``, so costs are
  symmetric and every edge costs at least its free-terrain cost.

The heuristic is the octile distance in the same integer units, ``STRAIGHT_COST *
(max - min) + DIAGONAL_COST * min`` of the |dx|, |dy|: exactly the free-terrain cost, hence
admissible and consistent.
"""

from __future__ import annotations

import math

import numpy as np

from ..search.costs import COST_SCALE, DIAGONAL_COST, INF, STRAIGHT_COST
from ..search.graph import EdgeChange
from .costmap import LETHAL_COST, CostMap, check_multipliers

#: The eight moves (dx, dy): four straight, then four diagonal.
MOVES = ((1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1))
SQRT2 = math.sqrt(2.0)


class GridGraph:
    """The 8-connected grid graph of a cost map.

    Parameters
    ----------
    costmap : CostMap or array of shape (height, width)
        Cost multipliers: 1 free, > 1 dangerous, ``inf`` lethal.

    Examples
    --------
    >>> from boss_tutorial.search import astar
    >>> grid = GridGraph.from_strings(["....",
    ...                                ".##.",
    ...                                "...."])
    >>> r = astar(grid, grid.state(0, 0), grid.state(3, 2))
    >>> [grid.xy(s) for s in r.path]
    [(0, 0), (1, 0), (2, 0), (3, 0), (3, 1), (3, 2)]
    >>> grid.path_length(r.path)  # no corner cutting past the wall
    5.0
    """

    def __init__(self, costmap):
        if not isinstance(costmap, CostMap):
            costmap = CostMap(np.asarray(costmap, dtype=float))
        self.costmap = costmap
        self.width = costmap.width
        self.height = costmap.height
        self.num_states = self.width * self.height
        self._succ = self._all_successors(costmap.cost)

    # -- construction -----------------------------------------------------------------
    @classmethod
    def from_strings(cls, rows, dangerous_cost: float = 5.0) -> "GridGraph":
        """A grid from text rows: ``.`` free, ``~`` dangerous, ``#``/``@`` lethal."""
        return cls(CostMap.from_strings(rows, dangerous_cost))

    @classmethod
    def from_movingai(cls, m) -> "GridGraph":
        """A grid from a :class:`~boss_tutorial.world.movingai.MovingAIMap`."""
        return cls(CostMap.from_passable(m.passable))

    def _all_successors(self, cost: np.ndarray) -> list:
        """Successor lists of every cell, computed with one numpy pass per move."""
        h, w = cost.shape
        ok = np.isfinite(cost)
        ids = np.arange(h * w).reshape(h, w)
        nbr = np.full((8, h, w), -1, dtype=np.int64)
        cst = np.zeros((8, h, w), dtype=np.int64)
        for d, (dx, dy) in enumerate(MOVES):
            ys = slice(max(0, -dy), h - max(0, dy))
            xs = slice(max(0, -dx), w - max(0, dx))
            yt = slice(max(0, dy), h - max(0, -dy))
            xt = slice(max(0, dx), w - max(0, -dx))
            valid = ok[ys, xs] & ok[yt, xt]
            if dx and dy:  # no corner cutting: both side cells must be passable
                valid &= ok[ys, xt] & ok[yt, xs]
            length = SQRT2 if dx and dy else 1.0
            base = DIAGONAL_COST if dx and dy else STRAIGHT_COST
            with np.errstate(invalid="ignore"):
                mean = (cost[ys, xs] + cost[yt, xt]) / 2.0
                c = np.where(mean == 1.0, base,
                             np.ceil(COST_SCALE * length * np.where(valid, mean, 1.0) - 1e-9))
            nbr[d][ys, xs] = np.where(valid, ids[yt, xt], -1)
            cst[d][ys, xs] = np.maximum(c, base).astype(np.int64)
        nbr_rows = nbr.reshape(8, -1).T.tolist()
        cst_rows = cst.reshape(8, -1).T.tolist()
        return [[(t, c) for t, c in zip(tn, tc) if t >= 0] for tn, tc in zip(nbr_rows, cst_rows)]

    def _cell_successors(self, s: int) -> list:
        """Successor list of one cell, computed directly (used after edits)."""
        cost = self.costmap.cost
        y, x = divmod(s, self.width)
        if not math.isfinite(cost[y, x]):
            return []
        out = []
        for dx, dy in MOVES:
            tx, ty = x + dx, y + dy
            if not (0 <= tx < self.width and 0 <= ty < self.height):
                continue
            if not math.isfinite(cost[ty, tx]):
                continue
            if dx and dy and not (math.isfinite(cost[y, tx]) and math.isfinite(cost[ty, x])):
                continue
            base = DIAGONAL_COST if dx and dy else STRAIGHT_COST
            mean = (cost[y, x] + cost[ty, tx]) / 2.0
            c = base if mean == 1.0 else max(
                base, math.ceil(COST_SCALE * (SQRT2 if dx and dy else 1.0) * mean - 1e-9))
            out.append((ty * self.width + tx, int(c)))
        return out

    # -- the graph interface ------------------------------------------------------------
    def successors(self, s: int) -> list:
        """``(neighbour, cost)`` pairs of the edges leaving ``s``."""
        return self._succ[s]

    def predecessors(self, s: int) -> list:
        """``(neighbour, cost)`` pairs of the edges entering ``s`` (costs are symmetric)."""
        return self._succ[s]

    def heuristic(self, a: int, b: int) -> int:
        """Octile distance from ``a`` to ``b`` in integer cost units (exact on free cells)."""
        ay, ax = divmod(a, self.width)
        by, bx = divmod(b, self.width)
        dx = ax - bx if ax > bx else bx - ax
        dy = ay - by if ay > by else by - ay
        if dx > dy:
            return STRAIGHT_COST * (dx - dy) + DIAGONAL_COST * dy
        return STRAIGHT_COST * (dy - dx) + DIAGONAL_COST * dx

    def cost(self, u: int, v: int) -> float:
        """Cost of edge (u, v); ``inf`` if it does not exist."""
        for t, c in self._succ[u]:
            if t == v:
                return c
        return INF

    # -- states for people ----------------------------------------------------------------
    def state(self, x: int, y: int) -> int:
        """The state id of cell (x, y)."""
        if not (isinstance(x, (int, np.integer)) and isinstance(y, (int, np.integer))):
            raise TypeError(f"cell coordinates must be integers, got ({x!r}, {y!r})")
        if not (0 <= x < self.width and 0 <= y < self.height):
            raise ValueError(
                f"cell ({x}, {y}) is outside the {self.width} x {self.height} map")
        return int(y) * self.width + int(x)

    def xy(self, s: int) -> tuple:
        """The (x, y) cell of state ``s``."""
        y, x = divmod(s, self.width)
        return (x, y)

    def path_xy(self, path) -> list:
        return [self.xy(s) for s in path]

    def is_lethal(self, s: int) -> bool:
        y, x = divmod(s, self.width)
        return not math.isfinite(self.costmap.cost[y, x])

    def validate_state(self, s, role: str = "state") -> None:
        """Raise ``ValueError`` if ``s`` is not a cell of the map or lies on a lethal cell."""
        if isinstance(s, bool) or not isinstance(s, (int, np.integer)):
            raise ValueError(f"{role} must be a state id (use grid.state(x, y)), got {s!r}")
        if not 0 <= s < self.num_states:
            raise ValueError(f"{role} state {s} is outside the {self.width} x {self.height} map")
        if self.is_lethal(s):
            raise ValueError(f"{role} {self.xy(s)} is on a lethal cell")

    def path_length(self, path) -> float:
        """Exact length of a path in cells (straight 1, diagonal sqrt(2)), ignoring costs."""
        n_diag = n_straight = 0
        for a, b in zip(path, path[1:]):
            (ax, ay), (bx, by) = self.xy(a), self.xy(b)
            if ax != bx and ay != by:
                n_diag += 1
            else:
                n_straight += 1
        return n_straight + SQRT2 * n_diag

    # -- changing the world ---------------------------------------------------------------
    def set_cells(self, cells, multiplier: float) -> list:
        """Give ``cells`` (x, y) a new cost multiplier; return the directed edges changed.

        Parameters
        ----------
        cells : iterable of (x, y)
        multiplier : float
            1 = free, > 1 = dangerous, ``inf`` = lethal.

        Returns
        -------
        list of EdgeChange
            Every directed edge whose cost changed, with its old and new cost (``inf``
            for an edge that disappeared or appeared). Feed these to D* Lite or AD*.

        Raises
        ------
        ValueError
            For a cell outside the map or a NaN, negative or below-1 multiplier; the map
            is left unchanged.

        Examples
        --------
        >>> grid = GridGraph.from_strings(["...", "...", "..."])
        >>> changes = grid.set_cells([(1, 1)], float("inf"))
        >>> len(changes)  # 8 edges out of the centre, 8 in, 4 diagonals past it both ways
        24
        """
        cells = [tuple(c) for c in cells]
        check_multipliers(np.array([multiplier], dtype=float), "new cell cost")
        for x, y in cells:
            if not self.costmap.in_bounds(x, y):
                raise ValueError(f"cell ({x}, {y}) is outside the {self.width} x {self.height} map")
        touched = set()
        for x, y in cells:
            for dx in (-1, 0, 1):
                for dy in (-1, 0, 1):
                    if self.costmap.in_bounds(x + dx, y + dy):
                        touched.add((y + dy) * self.width + x + dx)
        for x, y in cells:
            self.costmap.cost[y, x] = multiplier
        changes = []
        for u in sorted(touched):
            old = dict(self._succ[u])
            new_list = self._cell_successors(u)
            new = dict(new_list)
            for v in old.keys() | new.keys():
                a, b = old.get(v, INF), new.get(v, INF)
                if a != b:
                    changes.append(EdgeChange(u, v, a, b))
            self._succ[u] = new_list
        return changes

    def block(self, cells) -> list:
        """Make ``cells`` lethal; return the changed edges."""
        return self.set_cells(cells, LETHAL_COST)

    def free(self, cells) -> list:
        """Make ``cells`` free; return the changed edges."""
        return self.set_cells(cells, 1.0)

    def copy(self) -> "GridGraph":
        return GridGraph(self.costmap.copy())
