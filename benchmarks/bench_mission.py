"""The stack's missions, timed: simulated seconds per wall-clock second.

Runs each mission to completion (or its time limit), once with the default perception
(simulated detections, the tracker, the evidence grid) and once with perfect perception as
the peer, in the same process, and prints the simulated time, the wall time, their ratio,
the checkpoints reached and the tracker's share of the cost. The missions:

* the small course of notebook 12 (:func:`boss_tutorial.sim.scenario.small_scenario`);
* the blocked-road mission (:func:`boss_tutorial.sim.scenario.blocked_road_scenario`:
  checkpoint 1, a barrier across the South Road, a U-turn, the Back Road, the four-way
  stop, checkpoints 2 and 3);
* the Final Event mission (:func:`boss_tutorial.sim.final_event.final_event_scenario`: ten
  checkpoints on the 2007 Final Event road network, the start zone's parking spot, a slower
  car passed by a lane change, an oncoming car, a barrier and the re-route, two four-way
  stops with cars that have precedence), within its time budget.

Run: ``.venv/bin/python benchmarks/bench_mission.py [--mission small|blocked|final|all]``.
"""

from __future__ import annotations

import argparse
import time

from boss_tutorial.sim.final_event import final_event_scenario
from boss_tutorial.sim.stack import StackParams, blocked_road_scenario, run_stack, small_scenario


def timed(scenario, perception: str, t_max: float):
    t0 = time.perf_counter()
    run = run_stack(scenario, t_max=t_max, params=StackParams(perception=perception))
    wall = time.perf_counter() - t0
    return run, wall


MISSIONS = {
    "small": ("small course (notebook 12)", small_scenario, 70.0),
    "blocked": ("blocked road: U-turn, Back Road", blocked_road_scenario, 120.0),
    "final": ("Final Event, 10 checkpoints", final_event_scenario,
              final_event_scenario().t_budget),
}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mission", choices=("small", "blocked", "final", "all"), default="all")
    args = ap.parse_args(argv)
    names = list(MISSIONS) if args.mission == "all" else [args.mission]
    print(f"{'mission':<34}{'perception':<12}{'result':<22}{'sim s':>7}{'wall s':>8}"
          f"{'sim/wall':>9}{'checkpoints':>13}")
    for key in names:
        name, make, t_max = MISSIONS[key]
        walls = {}
        for perception in ("tracker", "perfect"):
            run, wall = timed(make(), perception, t_max)
            sim = run.log[-1].time + run.dt
            walls[perception] = wall
            reached = sum(t is not None for _, _, t in run.checkpoint_times())
            total = len(run.planner.checkpoints)
            print(f"{name:<34}{perception:<12}{run.reason[:21]:<22}{sim:>7.1f}{wall:>8.1f}"
                  f"{sim / wall:>9.2f}{f'{reached} / {total}':>13}")
        print(f"{'':<34}tracker / perfect wall time: {walls['tracker'] / walls['perfect']:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
