"""Graph search on any graph: A*, ARA*, D* Lite and Anytime D* (AD*).

Everything here works on the graph interface of :mod:`.graph` with integer costs
(:mod:`.costs`), returns a :class:`.result.PlanResult` and records a :class:`.trace.Trace`
when given one. Nothing in this package imports the rest of ``boss_tutorial``.

Modules: :mod:`.astar` (A*, Dijkstra), :mod:`.ara_star` (ARA*), :mod:`.dstar_lite`
(D* Lite), :mod:`.anytime_dstar` (AD*), and what they share: :mod:`.costs`, :mod:`.graph`,
:mod:`.queue`, :mod:`.keys` (keys packed into one integer, A*'s heap), :mod:`.trace`,
:mod:`.result`, :mod:`.greedy` (paths from a backward search).
"""

from .anytime_dstar import AnytimeDStar, SignificantChange
from .ara_star import ARAStar, ara_star
from .astar import astar, dijkstra
from .costs import COST_SCALE, DIAGONAL_COST, INF, STRAIGHT_COST, edge_cost, heuristic_cost
from .dstar_lite import DStarLite
from .graph import EdgeChange, ExplicitGraph, Graph, zero_heuristic
from .queue import PriorityQueue
from .result import BUDGET_EXHAUSTED, NO_PATH, SOLVED, Iteration, PlanResult
from .trace import Event, Snapshot, Trace, TraceReplay

__all__ = [
    "astar", "dijkstra", "ARAStar", "ara_star", "DStarLite", "AnytimeDStar",
    "SignificantChange", "COST_SCALE", "DIAGONAL_COST", "INF", "STRAIGHT_COST", "edge_cost",
    "heuristic_cost", "EdgeChange", "ExplicitGraph", "Graph", "zero_heuristic",
    "PriorityQueue", "BUDGET_EXHAUSTED", "NO_PATH", "SOLVED", "Iteration", "PlanResult",
    "Event", "Snapshot", "Trace", "TraceReplay",
]
