"""Graph search on any graph: A*, ARA*, D* Lite and Anytime D* (AD*).

Everything here works on the graph interface of :mod:`.graph` with integer costs
(:mod:`.costs`), returns a :class:`.result.PlanResult` and records a :class:`.trace.Trace`
when given one. Nothing in this package imports the rest of ``boss_tutorial``.
"""

from .anytime_dstar import AnytimeDStar, SignificantChange
from .ara_star import ARAStar, ara_star
from .astar import astar, dijkstra
from .costs import COST_SCALE, DIAGONAL_COST, INF, STRAIGHT_COST, edge_cost, heuristic_cost
from .graph import EdgeChange, ExplicitGraph, Graph, zero_heuristic
from .queue import PriorityQueue
from .result import BUDGET_EXHAUSTED, NO_PATH, SOLVED, Iteration, PlanResult
from .trace import Event, Snapshot, Trace, TraceReplay

__all__ = [
    "AnytimeDStar", "SignificantChange", "ARAStar", "ara_star", "astar", "dijkstra", "COST_SCALE", "DIAGONAL_COST", "INF", "STRAIGHT_COST", "edge_cost",
    "heuristic_cost", "EdgeChange", "ExplicitGraph", "Graph", "zero_heuristic",
    "PriorityQueue", "BUDGET_EXHAUSTED", "NO_PATH", "SOLVED", "Iteration", "PlanResult",
    "Event", "Snapshot", "Trace", "TraceReplay",
]
