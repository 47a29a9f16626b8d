"""Small closed-loop worlds that run the library's planners together, for demos.

:mod:`.unknown_terrain`: a robot crossing unknown terrain, replanning with D* Lite, AD* or
A* from scratch as its sensor reveals cells. :mod:`.stack`: the whole stack (mission,
behavior, motion) driving a small course [edu]; :mod:`.course`: that course as an RNDF/MDF;
:mod:`.scenario`: the scenarios it drives; :mod:`.final_event`: a mission on the 2007
Final Event road network; :mod:`.record`: the log of a run.
"""

from .course import course_rndf, load_small_course
from .stack import (CycleRecord, Scenario, Stack, StackParams, StackRun, blocked_road_scenario,
                    run_stack, small_scenario)
from .final_event import final_event_scenario
from .unknown_terrain import UnitCostGrid, compare_on_random_terrain, run_unknown_terrain, sense

__all__ = ["course_rndf", "load_small_course", "CycleRecord", "Scenario", "Stack",
           "StackParams", "StackRun", "run_stack", "final_event_scenario", "small_scenario",
           "blocked_road_scenario",
           "run_unknown_terrain", "sense", "UnitCostGrid", "compare_on_random_terrain"]
