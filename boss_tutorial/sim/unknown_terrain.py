"""A robot crossing unknown terrain: the experiment D* Lite was made for.

The world is a true :class:`~boss_tutorial.world.GridGraph` the robot cannot see. The
robot keeps its own map, a second ``GridGraph`` (all free at first, the *freespace
assumption*, or partly known), and repeats:

1. sense every cell within ``sensor_radius`` (Chebyshev distance: radius 1 = its eight
   neighbours) and write the true costs it finds into its map;
2. if its map changed, hand the changed edges to the planner and replan: D* Lite and AD*
   repair their previous search, A* starts again from scratch;
3. move one step along the current path.

This is the setting of Koenig & Likhachev's D* Lite paper (AAAI 2002): a robot that senses
its eight neighbours on a random grid, where D* Lite expands far fewer states in total than
repeated A* from scratch. Because the robot senses the cell it is about to enter before it
moves, it never enters a cell that is lethal in the true world.

Examples
--------
>>> from boss_tutorial.world import GridGraph
>>> world = GridGraph.from_strings(["......",
...                                 ".####.",
...                                 "......"])
>>> run = run_unknown_terrain(world, world.state(0, 1), world.state(5, 1))
>>> run.reached_goal, run.n_moves, run.n_replans
(True, 7, 4)
>>> [world.xy(s) for s in run.trajectory][:3]
[(0, 1), (0, 2), (1, 2)]
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..search.astar import astar
from ..search.dstar_lite import DStarLite
from ..search.trace import Trace
from ..world.grid import GridGraph

PLANNERS = ("dstar_lite", "adstar", "astar")


@dataclass
class RunStep:
    """What happened at one step of the run (step 0: before the first move).

    Attributes
    ----------
    position : int
        The robot's cell (state id) at this step.
    revealed : list of (x, y)
        Cells sensed for the first time at this step.
    changed : list of (x, y)
        Cells whose cost in the robot's map changed (a subset of ``revealed``).
    replanned : bool
        Whether the planner was called at this step.
    expansions : int
        States the planner expanded at this step (0 without a replan).
    cost : float
        Planned cost from ``position`` to the goal in the robot's map (integer units).
    path : list
        The planned path from ``position`` (empty when there is none).
    touched : list
        The states the replan expanded, in order (empty without a replan, or when the
        run was made with ``record_touched=False``).
    """

    position: int
    revealed: list
    changed: list
    replanned: bool
    expansions: int
    cost: float
    path: list
    touched: list = field(default_factory=list)


@dataclass
class RunResult:
    """The outcome of :func:`run_unknown_terrain`.

    Attributes
    ----------
    planner : str
    reached_goal : bool
    steps : list of RunStep
        ``steps[0]`` is the start (first sensing and first plan), then one per move.
    trajectory : list
        The cells the robot occupied, start first.
    travelled_cost : float
        Sum of the true edge costs along the trajectory.
    reason : str
        Why the run ended.
    known : GridGraph
        The robot's map at the end.
    """

    planner: str
    reached_goal: bool
    steps: list
    trajectory: list
    travelled_cost: float
    reason: str
    known: GridGraph

    @property
    def n_moves(self) -> int:
        """Number of moves the robot made."""
        return len(self.trajectory) - 1

    @property
    def replan_expansions(self) -> list:
        """Expansions of every planner call, the initial plan first."""
        return [st.expansions for st in self.steps if st.replanned]

    @property
    def n_replans(self) -> int:
        """Planner calls, the initial plan included."""
        return len(self.replan_expansions)

    @property
    def total_expansions(self) -> int:
        """All expansions of the run."""
        return sum(self.replan_expansions)


class _Incremental:
    """D* Lite or AD*: one planner object kept for the whole run."""

    def __init__(self, cls, known, start, goal, record, options):
        self.trace = Trace(kinds={"expand"}) if record else None
        self.planner = cls(known, start, goal, trace=self.trace, **options)

    def plan(self, position, changes):
        n0 = len(self.trace) if self.trace is not None else 0
        if position != self.planner.start:
            self.planner.move_start(position)
        if changes is not None:
            self.planner.update_edges(changes)
        result = self.planner.plan()
        touched = self.trace.expansions()[n0:] if self.trace is not None else []
        return result, touched

    def moved(self, position):
        self.planner.move_start(position)


class _FromScratch:
    """A* from scratch on the robot's current map at every replan."""

    def __init__(self, known, goal, record):
        self.known, self.goal, self.record = known, goal, record

    def plan(self, position, changes):
        trace = Trace(kinds={"expand"}) if self.record else None
        result = astar(self.known, position, self.goal, trace=trace)
        return result, (trace.expansions() if trace is not None else [])

    def moved(self, position):
        pass


def _load_adstar():
    try:
        from ..search.anytime_dstar import AnytimeDStar
    except ImportError as err:  # written by another module of the course
        raise ImportError(
            "planner 'adstar' needs boss_tutorial.search.anytime_dstar.AnytimeDStar, "
            f"which could not be imported ({err})") from err
    return AnytimeDStar


def sense(true_grid: GridGraph, known: GridGraph, sensed: np.ndarray, position: int,
          radius: int) -> tuple:
    """Sense the cells within ``radius`` of ``position`` and update ``known``.

    Parameters
    ----------
    true_grid, known : GridGraph
        The hidden world and the robot's map (``known`` is changed in place).
    sensed : bool array (height, width)
        Cells sensed so far (changed in place).
    position : int
        The robot's cell.
    radius : int
        Chebyshev sensor radius in cells.

    Returns
    -------
    (revealed, changed, edge_changes)
        Cells seen for the first time, those of them whose cost was wrong in ``known``, and
        the list of :class:`~boss_tutorial.search.graph.EdgeChange` of ``known``.
    """
    x0, y0 = true_grid.xy(position)
    revealed, by_cost = [], {}
    true_cost, known_cost = true_grid.costmap.cost, known.costmap.cost
    for y in range(max(0, y0 - radius), min(true_grid.height, y0 + radius + 1)):
        for x in range(max(0, x0 - radius), min(true_grid.width, x0 + radius + 1)):
            if sensed[y, x]:
                continue
            sensed[y, x] = True
            revealed.append((x, y))
            c = float(true_cost[y, x])
            if c != known_cost[y, x]:
                by_cost.setdefault(c, []).append((x, y))
    changes, changed = [], []
    for c in sorted(by_cost):
        changes += known.set_cells(by_cost[c], c)
        changed += by_cost[c]
    return revealed, sorted(changed, key=lambda p: (p[1], p[0])), changes


def run_unknown_terrain(true_grid: GridGraph, start: int, goal: int, *,
                        planner: str = "dstar_lite", known: GridGraph | None = None,
                        sensor_radius: int = 1, max_steps: int | None = None,
                        record_touched: bool = True, planner_options=None) -> RunResult:
    """Drive a robot from ``start`` to ``goal`` through terrain it discovers as it goes.

    Parameters
    ----------
    true_grid : GridGraph
        The hidden world (not changed).
    start, goal : int
        State ids; neither may be lethal in the true world.
    planner : {"dstar_lite", "adstar", "astar"}
        D* Lite and AD* (``search.anytime_dstar.AnytimeDStar``) keep their search between
        replans; "astar" replans from scratch each time the map changes.
    known : GridGraph, optional
        The robot's prior map (same size; copied, not changed). Default: all free.
    sensor_radius : int
        Cells within this Chebyshev distance are sensed (1 = the eight neighbours).
    max_steps : int, optional
        Give up after this many moves (default ``10 * number of cells``, a guard only).
    record_touched : bool
        Keep the states each replan expanded (for drawing); off for big experiments.
    planner_options : dict, optional
        Extra keyword arguments of the planner's constructor (e.g. AD*'s epsilon).

    Returns
    -------
    RunResult

    Raises
    ------
    ValueError
        For an unknown planner, a bad radius or step limit, a ``known`` map of another
        size, or a start/goal that is outside the map or lethal.
    ImportError
        For ``planner="adstar"`` when AD* is not available.
    """
    if planner not in PLANNERS:
        raise ValueError(f"planner must be one of {PLANNERS}, got {planner!r}")
    if isinstance(sensor_radius, bool) or not isinstance(sensor_radius, int) \
            or sensor_radius < 1:
        raise ValueError(f"sensor_radius must be an integer >= 1, got {sensor_radius!r}")
    if max_steps is None:
        max_steps = 10 * true_grid.num_states
    if isinstance(max_steps, bool) or not isinstance(max_steps, int) or max_steps < 0:
        raise ValueError(f"max_steps must be an integer >= 0, got {max_steps!r}")
    true_grid.validate_state(start, "start")
    true_grid.validate_state(goal, "goal")
    if known is None:
        known = GridGraph(np.ones((true_grid.height, true_grid.width)))
    else:
        if (known.height, known.width) != (true_grid.height, true_grid.width):
            raise ValueError(
                f"known map is {known.width} x {known.height}, the world "
                f"{true_grid.width} x {true_grid.height}")
        known = known.copy()
    known.validate_state(start, "start")
    known.validate_state(goal, "goal")
    options = dict(planner_options or {})
    if planner == "astar" and options:
        raise ValueError(f"planner 'astar' takes no planner_options, got {sorted(options)}")

    sensed = np.zeros((true_grid.height, true_grid.width), dtype=bool)
    position = start
    # The first look happens before the planner exists, so it needs no edge updates.
    revealed, changed, _ = sense(true_grid, known, sensed, position, sensor_radius)
    if planner == "astar":
        driver = _FromScratch(known, goal, record_touched)
    else:
        cls = DStarLite if planner == "dstar_lite" else _load_adstar()
        driver = _Incremental(cls, known, start, goal, record_touched, options)
    result, touched = driver.plan(position, None)
    steps = [RunStep(position, revealed, changed, True, result.expansions, result.cost,
                     list(result.path), touched)]
    trajectory, travelled = [position], 0
    path = list(result.path)
    reason = ""
    while True:
        if position == goal:
            reason = f"reached the goal in {len(trajectory) - 1} moves"
            break
        if not path:
            reason = f"no path to the goal in the robot's map ({result.reason})"
            break
        if len(trajectory) - 1 >= max_steps:
            reason = f"gave up after max_steps = {max_steps} moves"
            break
        nxt = path[1]
        travelled += true_grid.cost(position, nxt)  # finite: nxt was sensed beforehand
        position = nxt
        trajectory.append(position)
        revealed, changed, changes = sense(true_grid, known, sensed, position, sensor_radius)
        if changes:
            result, touched = driver.plan(position, changes)
            path = list(result.path)
            steps.append(RunStep(position, revealed, changed, True, result.expansions,
                                 result.cost, list(path), touched))
        else:
            driver.moved(position)
            path = path[1:]
            cost = steps[-1].cost - known.cost(trajectory[-2], position) \
                if steps[-1].cost != math.inf else math.inf
            steps.append(RunStep(position, revealed, changed, False, 0, cost, list(path)))
    return RunResult(planner, position == goal, steps, trajectory, travelled, reason, known)
