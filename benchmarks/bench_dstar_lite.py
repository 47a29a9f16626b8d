"""D* Lite against A* from scratch: one replan on big maps, and a robot in unknown terrain.

(a) On a 512 x 512 grid with 20 % random obstacles (fixed seed) and on a Moving AI city map,
    both planners make the first plan; then the robot drives a quarter of the way and a
    wall of cells appears across its path a few cells ahead. D* Lite repairs its search;
    A* plans again from scratch from the robot's cell. One table: problem, phase, planner,
    expansions, wall time (the best of 3 fresh runs), and the ratios to A* from scratch in
    the same run (time and expansions), initial plan and repair. Targets: the replan
    expands >= 5x fewer states; the initial plan within 2x of A*'s time; a repair with
    >= 3x fewer expansions faster.
(b) The experiment of Koenig & Likhachev's D* Lite paper (AAAI 2002): random grids of
    several sizes and obstacle densities, a robot that senses its eight neighbours, unit
    (free) costs, the freespace assumption; the total expansions of D* Lite and of A*
    replanning from scratch each time the map changes, summed over fixed-seed trials.

Run: ``make benchmarks`` or ``.venv/bin/python benchmarks/bench_dstar_lite.py [--trials N]``.
"""

from __future__ import annotations

import argparse
import time
from functools import partial
from pathlib import Path

import numpy as np

from boss_tutorial.paths import benchmark_dir
from boss_tutorial.search import astar
from boss_tutorial.search.dstar_lite import DStarLite
from boss_tutorial.sim.unknown_terrain import run_unknown_terrain
from boss_tutorial.world import GridGraph, read_map, read_scen

ROOT = Path(__file__).resolve().parents[1]
BENCH = benchmark_dir("movingai")  # the package's data, or $BOSS_TUTORIAL_DATA


def random_world(size: int, density: float, rng) -> np.ndarray:
    cost = np.where(rng.random((size, size)) < density, np.inf, 1.0)
    return cost


def wall_across(grid: GridGraph, path: list, i: int, half_width: int) -> list:
    """Cells of a wall through path[i], perpendicular to the path's direction there."""
    (x0, y0), (x1, y1) = grid.xy(path[i - 1]), grid.xy(path[i])
    dx, dy = x1 - x0, y1 - y0
    px, py = -dy, dx  # perpendicular
    # a diagonal line of lethal cells is closed too: no corner cutting between them
    cells = [(x1 + k * px, y1 + k * py) for k in range(-half_width, half_width + 1)]
    return [(x, y) for x, y in cells if 0 <= x < grid.width and 0 <= y < grid.height]


def timed(fn):
    """``(result, (wall seconds, CPU seconds))``: on a shared machine the CPU time of the
    process is the steadier of the two."""
    t0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    return out, (time.perf_counter() - t0, time.process_time() - c0)


def repair(planner, robot, changes):
    """D* Lite's side of a replan: the robot moved, the wall appeared, plan again."""
    planner.move_start(robot)
    planner.update_edges(changes)
    return planner.plan()


def replan_case(name: str, cost: np.ndarray, start: int, goal: int, half_width: int,
                rows: list, rounds: int = 3) -> bool:
    """One problem of (a): rows for the initial plan and the repair, each planner's time
    the best of ``rounds`` fresh runs (small problems take milliseconds, where one run is
    mostly noise on a shared machine); whether the repair met the 5x expansions target."""
    best = {}

    def keep(what, t):
        old = best.get(what, (float("inf"), float("inf")))
        best[what] = (min(old[0], t[0]), min(old[1], t[1]))

    for _ in range(rounds):
        grid = GridGraph(cost.copy())
        first_a, t = timed(partial(astar, grid, start, goal))
        keep("a1", t)
        planner = DStarLite(grid, start, goal)
        first_d, t = timed(planner.plan)
        keep("d1", t)
        path = first_d.path
        robot = path[len(path) // 4]
        ahead = min(len(path) - 2, len(path) // 4 + 6)
        cells = [c for c in wall_across(grid, path, ahead, half_width)
                 if grid.state(*c) not in (robot, goal)]

        changes = grid.block(cells)  # the world changes (not timed: A* sees the same map)
        second_d, t = timed(partial(repair, planner, robot, changes))
        keep("d2", t)
        second_a, t = timed(partial(astar, grid, robot, goal))
        keep("a2", t)
        assert first_a.cost == first_d.cost and second_a.cost == second_d.cost, name
    t_a1, t_d1, t_a2, t_d2 = best["a1"], best["d1"], best["a2"], best["d2"]
    rows.append((name, "initial", "A* from scratch", first_a.expansions, t_a1, first_a, t_a1))
    rows.append((name, "initial", "D* Lite", first_d.expansions, t_d1, first_a, t_a1))
    rows.append((name, "repair", "A* from scratch", second_a.expansions, t_a2, second_a, t_a2))
    rows.append((name, "repair", "D* Lite (move, wall, plan)", second_d.expansions, t_d2,
                 second_a, t_a2))
    return second_a.expansions >= 5 * max(1, second_d.expansions)


def print_table(rows: list) -> None:
    """problem, phase, planner, expansions, wall time, and the ratios to A* from scratch
    on the same problem in this run (time ratio < 1: faster than A*)."""
    print(f"  {'problem':<22} {'phase':<8} {'planner':<28} {'expansions':>10} {'wall s':>8} "
          f"{'wall/A*':>8} {'CPU/A*':>7} {'A* exp/exp':>11}")
    for name, phase, who, exp, (t, c), a, (t_a, c_a) in rows:
        print(f"  {name:<22} {phase:<8} {who:<28} {exp:>10,} {t:>8.3f} {t / t_a:>8.2f} "
              f"{c / max(c_a, 1e-9):>7.2f} {a.expansions / max(1, exp):>11.1f}")


def part_a() -> None:
    print("(a) first plan, then the robot drives 1/4 of the path and a 13-cell wall appears")
    print("    across the path 6 cells ahead: D* Lite repairs, A* plans from scratch. Goals")
    print("    (issue 15): initial plan time/A* <= 2; a repair that expands >= 3x fewer states")
    print("    than A* also takes less time (time/A* < 1). Costs agree on every row.")
    rng = np.random.default_rng(2002)
    cost = random_world(512, 0.20, rng)
    cost[:3, :3] = cost[-3:, -3:] = 1.0
    rows: list = []
    met = [replan_case("random 512x512 20%", cost, 0, 512 * 512 - 1, 6, rows)]
    maps = ["cities/Berlin_0_256", "dao/den312d", "dao/lak303d", "random/random512-40-0",
            "mazes/maze512-1-0"]
    for name in maps:
        m = read_map(BENCH / "maps" / f"{name}.map")
        scen = read_scen(BENCH / "scenarios" / f"{name}.map.scen")[-1]  # the longest problem
        grid = GridGraph.from_movingai(m)
        met.append(replan_case(f"{m.name}", grid.costmap.cost, grid.state(*scen.start),
                               grid.state(*scen.goal), 6, rows))
    print_table(rows)
    initial = [t[0] / t_a[0] for _, phase, who, _, t, _, t_a in rows
               if phase == "initial" and who == "D* Lite"]
    paying = [(t[0] / t_a[0], name) for name, phase, who, exp, t, a, t_a in rows
              if phase == "repair" and who != "A* from scratch"
              and a.expansions >= 3 * max(1, exp)]
    print(f"  initial plan wall/A*: {min(initial):.2f} to {max(initial):.2f} (goal <= 2); "
          f"repairs with >= 3x fewer expansions: {sum(r < 1 for r, _ in paying)} of "
          f"{len(paying)} faster than A*")
    print(f"  target >= 5x fewer expansions met on {sum(met)} of {len(met)} maps. D* Lite "
          f"repairs the states whose\n  cost-to-goal changed: when the wall cuts the one "
          f"corridor the whole search tree ran through\n  (the maze: no path is left), that "
          f"is most of the tree, while A* only explores the robot's pocket.")


def part_b(sizes, densities, trials: int) -> None:
    print()
    print("(b) robot in unknown terrain (Koenig & Likhachev 2002): eight-neighbour sensor, "
          f"unit costs, {trials} solvable random grids per row, fixed seeds")
    print(f"  {'size':>5} {'obst.':>6} {'moves':>7} {'replans':>8} {'D* Lite exp.':>13} "
          f"{'A* exp.':>11} {'A*/D*':>7} {'D* s':>7} {'A* s':>7} {'D*/A* s':>8}  same first cost")
    for size in sizes:
        for density in densities:
            rng = np.random.default_rng(1000 * size + int(100 * density))
            totals = {"dstar_lite": 0, "astar": 0}
            secs = {"dstar_lite": 0.0, "astar": 0.0}
            moves = replans = 0
            same = True
            done = 0
            while done < trials:
                cost = random_world(size, density, rng)
                cost[0, 0] = cost[-1, -1] = 1.0
                world = GridGraph(cost)
                goal = size * size - 1
                if not astar(world, 0, goal):
                    continue  # the paper's experiments use solvable grids
                done += 1
                runs = {}
                for p in totals:
                    t0 = time.perf_counter()
                    runs[p] = run_unknown_terrain(world, 0, goal, planner=p,
                                                  record_touched=False)
                    secs[p] += time.perf_counter() - t0
                    totals[p] += runs[p].total_expansions
                    assert runs[p].reached_goal
                moves += runs["dstar_lite"].n_moves
                replans += runs["dstar_lite"].n_replans
                same &= runs["dstar_lite"].steps[0].cost == runs["astar"].steps[0].cost
            print(f"  {size:>5} {density:>6.0%} {moves / trials:>7.1f} {replans / trials:>8.1f} "
                  f"{totals['dstar_lite']:>13,} {totals['astar']:>11,} "
                  f"{totals['astar'] / totals['dstar_lite']:>6.2f}x "
                  f"{secs['dstar_lite']:>7.2f} {secs['astar']:>7.2f} "
                  f"{secs['dstar_lite'] / secs['astar']:>8.2f}  "
                  f"{'yes' if same else 'NO'}")
    print("  (moves and replans: means per trial of the D* Lite robot; expansions: totals;\n"
          "  seconds: the whole robot run of each planner, sensing and map updates included)")


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=15, help="random grids per row of (b)")
    ap.add_argument("--sizes", type=int, nargs="+", default=[25, 50, 75, 100])
    ap.add_argument("--densities", type=float, nargs="+", default=[0.25, 0.40])
    args = ap.parse_args(argv)
    part_a()
    part_b(args.sizes, args.densities, args.trials)


if __name__ == "__main__":
    main()
