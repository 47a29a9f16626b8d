"""AD* side by side with A* from scratch (and D* Lite when it is there): expansions, times.

Two maps: a 512 x 512 grid with 20 % random lethal cells (fixed seed), and a Moving AI
map (the longest problem of ``dao/lak303d``). On each: the initial plan, then replanning
after a block of cells is added across the path, a quarter of the way from the robot
(the place a car's sensors reveal new obstacles).

Targets (notebook 04, issue 4):

* replanning after the local change expands >= 5x fewer states than A* from scratch;
* AD*'s first solution at epsilon 3 comes >= 10x sooner (expansions and time) than its
  epsilon = 1 solution, on the 512 x 512 grid;
* the initial plan at epsilon = 1 within 2x of A*'s wall time, and a repair at epsilon 1
  that expands >= 3x fewer states than A* also faster (issue 15).

The table gives, on every row, the wall time and expansions as ratios to A* from scratch
on the same map and phase in the same run (time/A* < 1: faster than A*). Each time is the
best of 3 fresh runs (a shared machine), except the anytime run 3 -> 1 and its repair,
which continue one planner and are timed once.

Usage::

    python benchmarks/bench_anytime_dstar.py [--quick]
"""

from __future__ import annotations

import argparse
import importlib
import math
import sys
import time
from functools import partial
from pathlib import Path

import numpy as np

from boss_tutorial.paths import benchmark_dir
from boss_tutorial.search import astar
from boss_tutorial.search.anytime_dstar import AnytimeDStar
from boss_tutorial.world import GridGraph, read_map, read_scen

ROOT = Path(__file__).resolve().parents[1]
BENCHMARKS = benchmark_dir()  # the package's data, or $BOSS_TUTORIAL_DATA


def random_grid(n: int, p: float, seed: int):
    rng = np.random.default_rng(seed)
    cost = np.where(rng.random((n, n)) < p, math.inf, 1.0)
    cost[:3, :3] = 1.0
    cost[-3:, -3:] = 1.0
    grid = GridGraph(cost)
    return grid, grid.state(1, 1), grid.state(n - 2, n - 2)


def movingai_problem():
    name = "dao/lak303d"
    m = read_map(BENCHMARKS / "movingai" / "maps" / f"{name}.map")
    problems = read_scen(BENCHMARKS / "movingai" / "scenarios" / f"{name}.map.scen")
    p = max(problems, key=lambda q: q.optimal_length)
    grid = GridGraph.from_movingai(m)
    return grid, grid.state(*p.start), grid.state(*p.goal), f"{name} (line {p.line})"


ROUNDS = 3  # each planner's time is the best of this many fresh runs (a shared machine)


def timed(fn, rounds: int = ROUNDS):
    """``(result, best wall seconds)`` of ``rounds`` calls of ``fn`` (each from scratch)."""
    best = math.inf
    for _ in range(rounds):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return out, best


def repair(planner, changes):
    """An incremental planner's side of a replan: the edges changed, plan again."""
    planner.update_edges(changes)
    return planner.plan()


def block_across(grid, path, fraction=0.25, half_width=6):
    """Lethal cells across ``path`` at ``fraction`` of its length, perpendicular to it."""
    i = max(1, int(len(path) * fraction))
    (x0, y0), (x1, y1) = grid.xy(path[i - 1]), grid.xy(path[i + 1])
    dx, dy = x1 - x0, y1 - y0
    px, py = -dy, dx  # perpendicular direction
    norm = max(abs(px), abs(py)) or 1
    px, py = round(px / norm), round(py / norm)
    x, y = grid.xy(path[i])
    cells = set()
    for k in range(-half_width, half_width + 1):
        for off in (0, 1):  # two cells thick so diagonals cannot slip through
            cx = x + k * px + off * (1 if px == 0 else 0)
            cy = y + k * py + off * (1 if py == 0 else 0)
            if 0 <= cx < grid.width and 0 <= cy < grid.height:
                cells.add((cx, cy))
    return sorted(cells)


def dstar_lite_class():
    try:
        return importlib.import_module("boss_tutorial.search.dstar_lite").DStarLite
    except (ImportError, AttributeError):
        return None


def run_map(label, grid, start, goal, rows):
    # -- initial plan ------------------------------------------------------------------
    a, t_a = timed(lambda: astar(grid, start, goal))
    rows.append((label, "initial", "A* (from scratch)", a.expansions, t_a, a.cost, 1.0))
    ad1, t_ad1 = timed(lambda: AnytimeDStar(grid, start, goal, epsilon=1.0).plan())
    rows.append((label, "initial", "AD* epsilon = 1", ad1.expansions, t_ad1, ad1.cost, 1.0))
    full = AnytimeDStar(grid, start, goal, epsilon=3.0, epsilon_step=0.5).plan()
    n_first = full.iterations[0].expansions
    first, t_first = timed(lambda: AnytimeDStar(grid, start, goal, epsilon=3.0).plan(
        max_expansions=n_first))
    rows.append((label, "initial", "AD* first solution, epsilon = 3", first.expansions,
                 t_first, first.cost, first.epsilon))
    planner = AnytimeDStar(grid, start, goal, epsilon=3.0, epsilon_step=0.5)
    anytime, t_any = timed(planner.plan, rounds=1)  # (kept: it is repaired below)
    rows.append((label, "initial", "AD* anytime 3 -> 1 (total)", anytime.expansions, t_any,
                 anytime.cost, anytime.epsilon))
    DStarLite = dstar_lite_class()
    if DStarLite is not None:
        r, t = timed(lambda: DStarLite(grid, start, goal).plan())
        rows.append((label, "initial", "D* Lite", r.expansions, t, r.cost, 1.0))

    # -- a block of cells across the path ----------------------------------------------
    cells = block_across(grid, anytime.path)
    # The repairs at epsilon 1 (AD* and D* Lite), each the best of ROUNDS: every round plans
    # afresh on the old map (not timed), blocks the cells, times the repair, frees them.
    t_rp = t_dsl = math.inf
    for _ in range(ROUNDS):
        plain = AnytimeDStar(grid, start, goal, epsilon=1.0, significant_change=None)
        plain.plan()
        dsl = DStarLite(grid, start, goal) if DStarLite is not None else None
        if dsl is not None:
            dsl.plan()
        changes = grid.block(cells)
        rp, t = timed(partial(repair, plain, changes), rounds=1)
        t_rp = min(t_rp, t)
        if dsl is not None:
            r_dsl, t = timed(partial(repair, dsl, changes), rounds=1)
            t_dsl = min(t_dsl, t)
        grid.free(cells)
    changes = grid.block(cells)
    a2, t_a2 = timed(lambda: astar(grid, start, goal))
    rows.append((label, "replan", f"A* (from scratch), {len(cells)} cells blocked",
                 a2.expansions, t_a2, a2.cost, 1.0))
    planner.update_edges(changes)  # significant: epsilon back to 3
    n_rep = None

    def repair_first():
        nonlocal n_rep
        r = planner.plan(max_expansions=10**9)
        n_rep = r
        return r

    _, t_rep = timed(repair_first, rounds=1)
    first_rep = n_rep.iterations[0]
    rows.append((label, "replan", "AD* repair, first solution (epsilon = 3)",
                 first_rep.expansions, float("nan"), first_rep.cost, first_rep.bound))
    rows.append((label, "replan", "AD* repair, anytime 3 -> 1 (total)", n_rep.expansions,
                 t_rep, n_rep.cost, n_rep.epsilon))

    rows.append((label, "replan", "AD* repair at epsilon = 1", rp.expansions, t_rp, rp.cost,
                 1.0))
    if DStarLite is not None:
        rows.append((label, "replan", "D* Lite repair", r_dsl.expansions, t_dsl, r_dsl.cost,
                     1.0))
    assert n_rep.cost == rp.cost == a2.cost, (n_rep.cost, rp.cost, a2.cost)
    grid.free(cells)  # leave the map as it was
    return dict(a=a, a_time=t_a, ad1=ad1, ad1_time=t_ad1, first=first, first_time=t_first,
                a2=a2, a2_time=t_a2, repair_plain=rp, repair_plain_time=t_rp, repair=n_rep,
                repair_first=first_rep)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="a 256 x 256 grid instead of 512")
    args = ap.parse_args(argv)
    n = 256 if args.quick else 512
    rows = []
    grid, s, g = random_grid(n, 0.20, seed=2007)
    big = run_map(f"random {n}x{n} 20%", grid, s, g, rows)
    mgrid, ms, mg, name = movingai_problem()
    mov = run_map(name, mgrid, ms, mg, rows)

    # ratios to A* from scratch on the same map and phase, in this run
    astar_row = {(r[0], r[1]): r for r in rows if r[2].startswith("A* (from scratch)")}
    print(f"{'map':<28} {'phase':<8} {'planner':<44} {'expansions':>10} {'time (s)':>9} "
          f"{'time/A*':>8} {'A* exp/exp':>10} {'cost (m)':>9} {'bound':>6}")
    for label, phase, planner, exp, t, cost, bound in rows:
        a = astar_row[(label, phase)]
        ts = "-" if t != t else f"{t:.3f}"
        tr = "-" if t != t else f"{t / a[4]:.2f}"
        print(f"{label:<28} {phase:<8} {planner:<44} {exp:>10} {ts:>9} {tr:>8} "
              f"{a[3] / max(1, exp):>10.1f} {cost / 13860:>9.2f} {bound:>6.3f}")

    print()
    ok = True

    def ratio(label, num, den, target):
        nonlocal ok
        r = num / den if den else math.inf
        verdict = "ok" if r >= target else "BELOW TARGET"
        ok &= r >= target
        print(f"{label:<72} {r:>8.1f}x  (target >= {target}x) {verdict}")

    for name, res in (("random", big), ("movingai", mov)):
        if res is None:
            continue
        ratio(f"[{name}] replan: A* expansions / AD* repair at eps 1 expansions",
              res["a2"].expansions, res["repair_plain"].expansions, 5)
        ratio(f"[{name}] replan: A* expansions / AD* first repaired solution (eps 3)",
              res["a2"].expansions, res["repair_first"].expansions, 5)
    for name, res in (("random", big), ("movingai", mov)):
        ratio(f"[{name}] initial plan: A* time / AD* eps = 1 time (goal >= 0.5, i.e. "
              f"within 2x)", res["a_time"], res["ad1_time"], 0.5)
        if res["a2"].expansions >= 3 * res["repair_plain"].expansions:
            ratio(f"[{name}] repair at eps 1 with >= 3x fewer expansions: A* time / AD* "
                  f"time", res["a2_time"], res["repair_plain_time"], 1)
    ratio("[random] AD* eps = 1 expansions / AD* first solution at eps 3 expansions",
          big["ad1"].expansions, big["first"].expansions, 10)
    ratio("[random] AD* eps = 1 time / AD* first solution at eps 3 time",
          big["ad1_time"], big["first_time"], 10)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
