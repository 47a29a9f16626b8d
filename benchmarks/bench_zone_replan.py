"""The stack's lattice repair beside a fresh plan: AD* kept vs plan_parking on the same map.

The scenario is :func:`boss_tutorial.sim.final_event.parking_lot_scenario` (Boss plans
its way to spot 61.10 of the Red Zone Center Lot; a car stands across the aisle, beyond
the 10 m sensor range when Boss plans), with the car where the scenario puts it and at a
few other places along Boss's path, with the tracker (the car's cells confirmed as Boss
comes closer: several repairs) and with perfect perception (all of it at once). Every time
the stack finds its committed path blocked and repairs it with the kept AD* search
(:mod:`boss_tutorial.sim.lattice_repair`), a fresh :func:`plan_parking` runs right after,
in the same process, on the same map (the kept graph's), from the same start to the same
goal, with the same expansion budget: the peer. The table gives both expansion counts and
CPU times (``time.process_time``: the repair's is the whole ``KeptPlan.follow`` call of
that cycle, map update and AD*'s edge updates included; the fresh plan's builds its graph
and heuristic tables), and their ratios. A ``failed`` repair ran out of budget at
epsilon 1 (the stack then plans afresh, as the peer does).

Run: ``PYTHONPATH=. python benchmarks/bench_zone_replan.py``.
"""

from __future__ import annotations

import time
from dataclasses import replace

from boss_tutorial.motion.lattice import plan_parking
from boss_tutorial.motion.lattice.primitives import REVERSE
from boss_tutorial.sim import lattice_repair
from boss_tutorial.sim.final_event import LOT_CAR, LOT_SENSOR_RANGE_M, parking_lot_scenario
from boss_tutorial.sim.stack import Stack, StackParams
from boss_tutorial.world.inflation import Box

#: Car footprints (centre x, y, heading, length, width): the scenario's, then others
#: along the aisle and at the spot's approach, and a 1 m box.
CARS = [LOT_CAR, (-291.8, 308.0, 0.0, 4.8, 1.9), (-293.5, 311.5, 0.8, 4.8, 1.9),
        (-296.5, 313.8, 1.57, 4.8, 1.9), (-292.5, 301.0, 0.3, 4.8, 1.9),
        (-291.8, 305.0, 0.0, 1.0, 1.0)]


def _fresh(kept, lattice, budget):
    g = kept.graph
    start, goal = kept.planner.start, kept.planner.goal
    t0 = time.process_time()
    plan = plan_parking(g.costmap, g.pose(start), g.pose(goal), lattice=lattice,
                        obstacles=g.costmap, max_expansions=budget,
                        start_direction="reverse" if g.coords[start][3] == REVERSE
                        else "forward")
    return plan, time.process_time() - t0


def run(car, perception):
    """Rows (time, status, changes, repair expansions, repair s, fresh expansions, fresh s)
    of one run, and whether Boss parked without touching the car."""
    params = StackParams(sensor_range_m=LOT_SENSOR_RANGE_M, perception=perception)
    stack = Stack(replace(parking_lot_scenario(), obstacles=[Box(*car)]), params)
    rows, follow = [], lattice_repair.KeptPlan.follow

    def timed(kept, *args, **kw):
        t0 = time.process_time()
        check = follow(kept, *args, **kw)
        cpu = time.process_time() - t0
        if check.status != "free":
            plan, fresh_s = _fresh(kept, stack._lattice, params.lattice_expansions)
            rows.append((stack.time, check.status, check.changes,
                         check.result.expansions if check.result is not None else 0, cpu,
                         plan.result.expansions, fresh_s))
        return check

    lattice_repair.KeptPlan.follow = timed
    try:
        while stack.time < 60.0 and not stack.checkpoints_reached:
            stack.step()
    finally:
        lattice_repair.KeptPlan.follow = follow
    clean = not any("COLLISION" in e for r in stack.log for e in r.events)
    return rows, bool(stack.checkpoints_reached) and clean


def main():
    print(f"{'car (x, y, heading)':>24} {'perception':>10} {'t':>5} {'status':>8} "
          f"{'changes':>7} {'AD* exp':>7} {'fresh':>6} {'ratio':>5} {'AD* ms':>7} "
          f"{'fresh ms':>8} {'ratio':>5}")
    for car in CARS:
        for perception in ("tracker", "perfect"):
            rows, ok = run(car, perception)
            label = f"({car[0]:.1f}, {car[1]:.1f}, {car[2]:.2f})"
            if car[3] < 2:
                label += " 1 m"
            for t, status, changes, n, cpu, m, fresh_s in rows:
                print(f"{label:>24} {perception:>10} {t:5.1f} {status:>8} {changes:7d} "
                      f"{n:7d} {m:6d} {n / m:5.2f} {1e3 * cpu:7.1f} {1e3 * fresh_s:8.1f} "
                      f"{cpu / fresh_s:5.2f}")
            if not rows:
                print(f"{label:>24} {perception:>10}   (the path was never blocked)")
            if not ok:
                print(f"{label:>24} {perception:>10}   NOT PARKED CLEANLY")


if __name__ == "__main__":
    main()
