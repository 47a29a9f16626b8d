"""An 8-connected grid graph over a :class:`CostMap`, with Moving AI's movement rules.

States are integers ``s = y * width + x`` (SBPL numbers its states the same way), so the
planners can keep g-values and parents in flat arrays indexed by state;
:meth:`GridGraph.xy` and :meth:`GridGraph.state` translate for people. Movement rules
(those behind the Moving AI optimal lengths):

* a straight step costs 1 cell and a diagonal step sqrt(2) cells;
* a diagonal step is allowed only when both cells it passes between are not lethal
  (no corner cutting);
* an edge touching a lethal cell does not exist; an edge between cells with multipliers
  ``m_a`` and ``m_b`` costs ``ceil(COST_SCALE * length * (m_a + m_b) / 2)``, so costs are
  symmetric and every edge costs at least its free-terrain cost.

How the graph is stored
-----------------------
Nothing is stored per edge. Each cell keeps one byte, its *move mask*: bit ``d`` is set when
the edge along move ``d`` of :data:`MOVES` exists. Moving along move ``d`` adds the same
offset to the state id everywhere on the map (``dy * width + dx``), so the successors of a
cell whose edges all cost the free-terrain price are ``s + offset`` for the moves in its
mask: one of 256 small functions, shared by all maps of that width, writes the list out
(:func:`successor_function`). Only cells next to dangerous terrain compute their edge
costs from the multipliers, on first use, and keep the function of their pattern of
``(offset, cost)`` pairs, which many cells share. A 2048 x 2048 map is then two bytes
per cell, a reference per cell and the cost map itself, built by a few numpy passes.

The heuristic is the octile distance in the same integer units, ``STRAIGHT_COST *
(max - min) + DIAGONAL_COST * min`` of the |dx|, |dy|: exactly the free-terrain cost, hence
admissible and consistent.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from ..search.costs import COST_SCALE, DIAGONAL_COST, INF, STRAIGHT_COST
from ..search.graph import EdgeChange
from .costmap import LETHAL_COST, CostMap, check_multipliers

#: The eight moves (dx, dy): four straight, then four diagonal. Bit d of a move mask is move d.
MOVES = ((1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1))
SQRT2 = math.sqrt(2.0)
#: Free-terrain cost and length (in cells) of each move.
BASE_COSTS = tuple(DIAGONAL_COST if dx and dy else STRAIGHT_COST for dx, dy in MOVES)
LENGTHS = tuple(SQRT2 if dx and dy else 1.0 for dx, dy in MOVES)


def edge_cost_between(m_a: float, m_b: float, move: int) -> int:
    """Integer cost of move ``move`` between cells of multipliers ``m_a`` and ``m_b``.

    ``ceil(COST_SCALE * length * (m_a + m_b) / 2)``, and never below the free-terrain
    cost (the tiny epsilon keeps float noise from rounding a free edge up by one unit).

    Examples
    --------
    >>> edge_cost_between(1.0, 1.0, 4), edge_cost_between(1.0, 2.0, 0)
    (19601, 20790)
    """
    base = BASE_COSTS[move]
    mean = (m_a + m_b) / 2.0
    if mean == 1.0:
        return base
    return max(base, math.ceil(COST_SCALE * LENGTHS[move] * mean - 1e-9))


_SUCCESSOR_FUNCTIONS: dict = {}  # ((offset, cost), ...) -> its successor function
_MAX_COMPILED = 20_000  # beyond this many patterns, functions loop instead of compiling


def successor_function(pairs: tuple):
    """``lambda s: [(s + offset, cost), ...]`` for the ``(offset, cost)`` pairs, shared.

    Moving along move ``d`` adds ``dy * width + dx`` to the state id anywhere on the map,
    so a cell's successors are ``s + offset`` for the moves it has, with its edge costs:
    many cells share one pattern of ``(offset, cost)`` pairs. Each pattern's list is
    written out once as a small function from constants, which builds it in half the time
    of a loop over the pairs (``successors`` is the call every search makes most) and lets
    cells share one object instead of keeping a list each. (Past ``_MAX_COMPILED`` patterns,
    a map of nearly continuous costs, the function loops over the pairs instead.)

    Examples
    --------
    >>> successor_function(((1, 13860), (10, 13860)))(23)
    [(24, 13860), (33, 13860)]
    """
    fn = _SUCCESSOR_FUNCTIONS.get(pairs)
    if fn is None:
        if len(_SUCCESSOR_FUNCTIONS) < _MAX_COMPILED:
            body = ", ".join(f"(s + {int(off)}, {int(c)})" for off, c in pairs)
            fn = eval(f"lambda s: [{body}]")  # (only integers in the source)
        else:
            def fn(s, pairs=pairs):
                return [(s + off, c) for off, c in pairs]
        _SUCCESSOR_FUNCTIONS[pairs] = fn
    return fn


def plain_successor_functions(width: int) -> list:
    """For each of the 256 move masks, the successors of a free-terrain cell with those
    moves, as a function of its state id (:func:`successor_function`).

    Examples
    --------
    >>> east_and_south = 1 | 4  # bits 0 and 2 of MOVES: (1, 0) and (0, 1)
    >>> plain_successor_functions(10)[east_and_south](23)
    [(24, 13860), (33, 13860)]
    """
    offsets = [dy * width + dx for dx, dy in MOVES]
    return [successor_function(tuple((offsets[d], BASE_COSTS[d]) for d in range(8)
                                     if mask >> d & 1)) for mask in range(256)]


class GridGraph:
    """The 8-connected grid graph of a cost map.

    Parameters
    ----------
    costmap : CostMap or array of shape (height, width)
        Cost multipliers: 1 free, > 1 dangerous, ``inf`` lethal. A ``CostMap`` is used
        as it is (not copied): change it through :meth:`set_cells`, which keeps the graph
        in step with it.

    Raises
    ------
    ValueError
        For a cost map with NaN, negative, below-1 or too large multipliers, or more cells
        than :data:`~boss_tutorial.world.costmap.MAX_CELLS`.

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
    >>> grid.successors(grid.state(0, 0))  # (neighbour, cost): east, south
    [(1, 13860), (4, 13860)]
    """

    def __init__(self, costmap):
        if not isinstance(costmap, CostMap):
            costmap = CostMap(costmap)
        self.costmap = costmap
        self.width = w = costmap.width
        self.height = costmap.height
        self.num_states = self.width * self.height
        #: state-id offset of each move: the same everywhere on the map
        self.offsets = tuple(dy * w + dx for dx, dy in MOVES)
        # the successors of a cell with free-terrain edges, as a function of s, per mask
        self._move_sets = plain_successor_functions(w)
        mask, plain = self._masks(costmap.cost)
        self._mask = bytearray(mask.tobytes())    # one byte per cell: which moves exist
        self._plain = bytearray(plain.tobytes())  # 1 where every edge costs the free price
        # successor functions of the other cells, found on first use (None: not yet)
        self._priced = [None] * self.num_states
        self._edge_costs = {}  # (m_a, m_b, move) -> edge_cost_between(m_a, m_b, move)
        self._h_towards = {}   # goal -> heuristic_to(goal): the map's costs never change it

    # -- construction -----------------------------------------------------------------
    @classmethod
    def from_strings(cls, rows, dangerous_cost: float = 5.0) -> "GridGraph":
        """A grid from text rows: ``.`` free, ``~`` dangerous, ``#``/``@`` lethal."""
        return cls(CostMap.from_strings(rows, dangerous_cost))

    @classmethod
    def from_movingai(cls, m) -> "GridGraph":
        """A grid from a :class:`~boss_tutorial.world.movingai.MovingAIMap`."""
        return cls(CostMap.from_passable(m.passable))

    @staticmethod
    def _masks(cost: np.ndarray):
        """Every cell's move mask and plain flag, with one numpy pass per move."""
        h, w = cost.shape
        ok = np.isfinite(cost)
        free = cost == 1.0
        mask = np.zeros((h, w), dtype=np.uint8)
        priced = ok & ~free  # a dangerous cell prices all its edges
        for d, (dx, dy) in enumerate(MOVES):
            ys = slice(max(0, -dy), h - max(0, dy))  # cells whose move d stays on the map
            xs = slice(max(0, -dx), w - max(0, dx))
            yt = slice(max(0, dy), h - max(0, -dy))  # ... and where move d takes them
            xt = slice(max(0, dx), w - max(0, -dx))
            valid = ok[ys, xs] & ok[yt, xt]
            if dx and dy:  # no corner cutting: both side cells must be passable
                valid &= ok[ys, xt] & ok[yt, xs]
            mask[ys, xs] |= valid.view(np.uint8) << d
            priced[ys, xs] |= valid & ~free[yt, xt]  # an edge into dangerous terrain
        return mask, (~priced).view(np.uint8)

    def _cell_mask(self, x: int, y: int) -> tuple:
        """Move mask and plain flag of one cell, computed directly (used after edits)."""
        cost, w, h = self.costmap.cost, self.width, self.height
        m_s = float(cost[y, x])
        if m_s == INF:
            return 0, 1
        mask, plain = 0, m_s == 1.0
        for d, (dx, dy) in enumerate(MOVES):
            tx, ty = x + dx, y + dy
            if not (0 <= tx < w and 0 <= ty < h) or cost[ty, tx] == INF:
                continue
            if dx and dy and (cost[y, tx] == INF or cost[ty, x] == INF):
                continue
            mask |= 1 << d
            plain = plain and cost[ty, tx] == 1.0
        return mask, int(plain)

    def _priced_function(self, s: int):
        """The successor function of a cell next to dangerous terrain, its costs from the
        multipliers (:func:`successor_function`)."""
        item = self.costmap.cost.item  # the multiplier of a state, as a Python float
        m_s, mask = item(s), self._mask[s]
        known = self._edge_costs  # a map has few distinct multipliers: price each pair once
        pairs = []
        for d, off in enumerate(self.offsets):
            if mask >> d & 1:
                key = (m_s, item(s + off), d)
                c = known.get(key)
                if c is None:
                    c = known[key] = edge_cost_between(*key)
                pairs.append((off, c))
        return successor_function(tuple(pairs))

    # -- the graph interface ------------------------------------------------------------
    def successors(self, s: int) -> list:
        """``(neighbour, cost)`` pairs of the edges leaving ``s``, a new list each call."""
        if self._plain[s]:
            return self._move_sets[self._mask[s]](s)
        fn = self._priced[s]
        if fn is None:
            fn = self._priced[s] = self._priced_function(s)
        return fn(s)

    #: ``(neighbour, cost)`` pairs of the edges entering ``s``: costs are symmetric, so
    #: they are the edges leaving ``s``, reversed.
    predecessors = successors

    def heuristic(self, a: int, b: int) -> int:
        """Octile distance from ``a`` to ``b`` in integer cost units (exact on free cells)."""
        ay, ax = divmod(a, self.width)
        by, bx = divmod(b, self.width)
        dx = ax - bx if ax > bx else bx - ax
        dy = ay - by if ay > by else by - ay
        if dx > dy:
            return STRAIGHT_COST * (dx - dy) + DIAGONAL_COST * dy
        return STRAIGHT_COST * (dy - dx) + DIAGONAL_COST * dx

    def heuristic_to(self, goal: int):
        """The octile heuristic towards ``goal`` as a one-argument function ``h(s)``.

        Same values as ``heuristic(s, goal)``, with the goal's cell worked out once: A*
        calls it for every state it puts into OPEN.

        Examples
        --------
        >>> grid = GridGraph.from_strings(["....", "...."])
        >>> h = grid.heuristic_to(grid.state(3, 1))
        >>> h(grid.state(0, 0)) == grid.heuristic(grid.state(0, 0), grid.state(3, 1))
        True
        """
        if type(self).heuristic is not GridGraph.heuristic:
            # a subclass with a heuristic of its own (and no heuristic_to): use that one
            return lambda s: self.heuristic(s, goal)
        h = self._h_towards.get(goal)
        if h is None:  # (a few kept: D* Lite asks again after every edge change)
            if len(self._h_towards) >= 4:
                self._h_towards.pop(next(iter(self._h_towards)))
            h = self._h_towards[goal] = self._octile_towards(goal)
        return h

    def _octile_towards(self, goal: int):
        gy, gx = divmod(goal, self.width)
        width, straight, extra = self.width, STRAIGHT_COST, DIAGONAL_COST - STRAIGHT_COST
        # |x - gx| of every column and |y - gy| of every row, looked up instead of computed
        DX = [abs(x - gx) for x in range(self.width)]
        DY = [abs(y - gy) for y in range(self.height)]

        def h(s: int) -> int:
            dx = DX[s % width]
            dy = DY[s // width]
            # straight * max + (diagonal - straight) * min, the octile distance
            return straight * dx + extra * dy if dx > dy else straight * dy + extra * dx
        return h

    def heuristic_from(self, start: int):
        """The heuristic from ``start`` as a one-argument function: ``h(s) = heuristic(start,
        s)``. D* Lite's keys read h(s_start, s) for every state they put into U.

        The octile distance is symmetric, so this is :meth:`heuristic_to` of ``start``
        (and for a subclass with a heuristic of its own, that heuristic).

        Examples
        --------
        >>> grid = GridGraph.from_strings(["....", "...."])
        >>> h = grid.heuristic_from(grid.state(3, 1))
        >>> h(grid.state(0, 0)) == grid.heuristic(grid.state(3, 1), grid.state(0, 0))
        True
        """
        if type(self).heuristic is not GridGraph.heuristic:
            return lambda s: self.heuristic(start, s)
        return self.heuristic_to(start)

    def cost(self, u: int, v: int) -> float:
        """Cost of edge (u, v); ``inf`` if it does not exist."""
        for t, c in self.successors(u):
            if t == v:
                return c
        return INF

    # -- states for people ----------------------------------------------------------------
    def state(self, x: int, y: int) -> int:
        """The state id of cell (x, y)."""
        if not (_is_int(x) and _is_int(y)):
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
        if not _is_int(s):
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
            Integer cell coordinates on the map.
        multiplier : float
            1 = free, > 1 = dangerous, ``inf`` = lethal.

        Returns
        -------
        list of EdgeChange
            Every directed edge whose cost changed, with its old and new cost (``inf``
            for an edge that disappeared or appeared), grouped by ``u`` in increasing order.
            Feed these to D* Lite or AD*.

        Raises
        ------
        TypeError
            For a cell that is not a pair of integers, or a multiplier that is not a number.
        ValueError
            For a cell outside the map or a NaN, negative, below-1 or too large multiplier.
            Everything is checked before anything changes: after an error the map and
            the graph are exactly as they were.

        Examples
        --------
        >>> grid = GridGraph.from_strings(["...", "...", "..."])
        >>> changes = grid.set_cells([(1, 1)], float("inf"))
        >>> len(changes)  # 8 edges out of the centre, 8 in, 4 diagonals past it both ways
        24
        >>> grid.set_cells([(1, 1), (1.5, 1)], 1.0)
        Traceback (most recent call last):
        ...
        TypeError: cells[1]: cell coordinates must be integers, got (1.5, 1)
        >>> grid.is_lethal(grid.state(1, 1))  # the rejected call changed nothing
        True
        """
        cells = self._checked_cells(cells)
        if isinstance(multiplier, bool) or not isinstance(multiplier, numbers.Real):
            raise TypeError(f"new cell cost must be a number, got {multiplier!r}")
        multiplier = float(multiplier)
        check_multipliers(np.array([multiplier]), "new cell cost")
        # -- everything is valid: apply --
        w, h = self.width, self.height
        touched = sorted({(y + dy) * w + x + dx for x, y in cells
                          for dx in (-1, 0, 1) for dy in (-1, 0, 1)
                          if 0 <= x + dx < w and 0 <= y + dy < h})
        before = {u: self.successors(u) for u in touched}
        for x, y in cells:
            self.costmap.cost[y, x] = multiplier
        changes = []
        for u in touched:
            y, x = divmod(u, w)
            self._mask[u], self._plain[u] = self._cell_mask(x, y)
            self._priced[u] = None
            old, new = dict(before[u]), dict(self.successors(u))
            for v in old.keys() | new.keys():
                a, b = old.get(v, INF), new.get(v, INF)
                if a != b:
                    changes.append(EdgeChange(u, v, a, b))
        return changes

    def _checked_cells(self, cells) -> list:
        """``cells`` as a list of in-map (x, y) int pairs, or a clear error naming the bad one."""
        if isinstance(cells, (str, bytes)) or not hasattr(cells, "__iter__"):
            raise TypeError(f"cells must be an iterable of (x, y) pairs, got {cells!r}")
        out = []
        for i, cell in enumerate(cells):
            try:
                x, y = cell
            except (TypeError, ValueError):
                raise TypeError(f"cells[{i}]: a cell must be an (x, y) pair, got {cell!r}") \
                    from None
            if not (_is_int(x) and _is_int(y)):
                raise TypeError(
                    f"cells[{i}]: cell coordinates must be integers, got ({x!r}, {y!r})")
            if not (0 <= x < self.width and 0 <= y < self.height):
                raise ValueError(f"cells[{i}]: cell ({x}, {y}) is outside the "
                                 f"{self.width} x {self.height} map")
            out.append((int(x), int(y)))
        return out

    def block(self, cells) -> list:
        """Make ``cells`` lethal; return the changed edges."""
        return self.set_cells(cells, LETHAL_COST)

    def free(self, cells) -> list:
        """Make ``cells`` free; return the changed edges."""
        return self.set_cells(cells, 1.0)

    def copy(self) -> "GridGraph":
        return GridGraph(self.costmap.copy())


def _is_int(v) -> bool:
    """An integer and not a bool (``True`` is not a coordinate)."""
    return isinstance(v, (int, np.integer)) and not isinstance(v, bool)
