"""The behavioral executive: lane driving, intersection precedence, error recovery.

Slides: "Behavioral executive: accounts in actual traffic, encodes rules of the roads,
implements error recovery system". Spec section 7. Modules, one per concern:

* :mod:`.executive` - the state machine (design choices §7.1) that returns an action every tick;
* :mod:`.precedence` - four-way-stop precedence by stop-line occupancy and the 10 s rule
  (design choices §7.3), never by vehicle identity;
* :mod:`.four_way` - a scripted four-way stop to watch and test precedence [edu];
* :mod:`.distance_keeping` - following a lead vehicle (design choices §7.2) [edu];
* :mod:`.yielding` - gaps in cross traffic that does not stop (design choices §7.3, Yield) [edu];
* :mod:`.lane_change` - merge feasibility with time gaps (design choices §7.4) [edu];
* :mod:`.recovery` - escalating, cycling error recovery and blockage reports (design choices §7.5,
  7.6).

Nothing here imports the mission planner: blockages are reported through a callback
``report_blockage(edge, time)``.
"""

from .distance_keeping import FollowParams, desired_gap, follow_speed
from .executive import (
    GOAL_KINDS,
    TRANSITIONS,
    Action,
    BehavioralExecutive,
    ExecutiveParams,
    Goal,
    IntersectionView,
    LeadVehicle,
    Observation,
    State,
)
from .four_way import FourWayStop, ScriptedCar, simulate_four_way
from .lane_change import LaneChangeParams, MergeCheck, TrackInLane, merge_feasible
from .precedence import (
    IntersectionPrecedence,
    IntersectionTrack,
    OccupancySnapshot,
    PrecedenceDecision,
    PrecedenceParams,
    StopLineOccupancy,
    may_proceed,
)
from .yielding import ConflictTrack, time_to_clear, yield_gap_ok
from .recovery import (
    INTERSECTION_LEVELS,
    LEVEL_TABLES,
    ROAD_LEVELS,
    UTURN_LEVELS,
    ZONE_LEVELS,
    ErrorRecovery,
    ProgressMonitor,
    RecoveryAction,
    RecoveryLevel,
)

__all__ = [
    "FollowParams", "desired_gap", "follow_speed",
    "GOAL_KINDS", "TRANSITIONS", "Action", "BehavioralExecutive", "ExecutiveParams", "Goal",
    "IntersectionView", "LeadVehicle", "Observation", "State",
    "FourWayStop", "ScriptedCar", "simulate_four_way",
    "LaneChangeParams", "MergeCheck", "TrackInLane", "merge_feasible",
    "IntersectionPrecedence", "IntersectionTrack", "OccupancySnapshot",
    "PrecedenceDecision", "PrecedenceParams", "StopLineOccupancy", "may_proceed",
    "INTERSECTION_LEVELS", "LEVEL_TABLES", "ROAD_LEVELS", "UTURN_LEVELS", "ZONE_LEVELS",
    "ErrorRecovery", "ProgressMonitor", "RecoveryAction", "RecoveryLevel",
    "ConflictTrack", "time_to_clear", "yield_gap_ok",
]
