"""ARA* against A* on 512 x 512 grids: the first solution, then every episode.

For each map: A* (``search.astar``, optimal) and ARA* from epsilon = 3 with step 0.5.
One table: per map, the expansions and time of A* (the peer); of ARA*'s first solution
(epsilon = 3) with its cost and bound; of the whole ARA* run down to epsilon' = 1; and the
ratios of each to A*. Then each map's episodes (epsilon, expansions, cost in cells, bound
epsilon'). Times are the best of ``--repeat`` runs.

Usage::

    python benchmarks/bench_ara_star.py [--repeat 3] [--epsilon 3.0] [--step 0.5]
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np

from boss_tutorial.paths import benchmark_dir
from boss_tutorial.search import astar
from boss_tutorial.search.ara_star import ARAStar
from boss_tutorial.world import GridGraph, read_map, read_scen

ROOT = Path(__file__).resolve().parents[1]
BENCH = benchmark_dir("movingai")  # the package's data, or $BOSS_TUTORIAL_DATA


def best_time(fn, repeat):
    best, out = math.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def longest_problem(name):
    problems = read_scen(BENCH / "scenarios" / f"{name}.map.scen")
    p = max(problems, key=lambda p: p.optimal_length)
    return p


def random_grid(seed=2007, size=512):
    """A 512 x 512 grid: 20 % lethal cells, 20 % dangerous (multiplier 2 to 5)."""
    rng = np.random.default_rng(seed)
    u = rng.random((size, size))
    cost = np.ones((size, size))
    danger = u < 0.4
    cost[danger] = rng.choice([2.0, 3.0, 5.0], size=(size, size))[danger]
    cost[u < 0.2] = math.inf
    cost[:2, :2] = cost[-2:, -2:] = 1.0
    return GridGraph(cost), 0, size * size - 1, None


def movingai(name):
    m = read_map(BENCH / "maps" / f"{name}.map")
    grid = GridGraph.from_movingai(m)
    p = longest_problem(name)
    return grid, grid.state(*p.start), grid.state(*p.goal), p.optimal_length


def run(label, grid, s, g, repeat, epsilon, step) -> tuple:
    """Table rows for one map (A*, ARA*'s first solution, all of ARA*) and its episodes."""
    t_astar, a = best_time(lambda: astar(grid, s, g), repeat)
    t_full, r = best_time(
        lambda: ARAStar(grid, s, g, epsilon=epsilon, epsilon_step=step).plan(), repeat)
    first = r.iterations[0]
    t_first, r1 = best_time(
        lambda: ARAStar(grid, s, g, epsilon=epsilon, epsilon_step=step).plan(
            max_expansions=first.expansions + 1), repeat)
    assert r1.cost == first.cost and r.cost == a.cost, "ARA* disagrees with A*"
    rows = [(label, "A* (optimal), the peer", a.expansions, t_astar, a.cost, 1.0),
            (label, f"ARA* first (eps={first.epsilon:g})", first.expansions, t_first,
             first.cost, first.bound),
            (label, f"ARA* all {len(r.iterations)} episodes", r.expansions, t_full, r.cost,
             r.epsilon)]
    episodes = ", ".join(f"eps {it.epsilon:g}: {it.expansions} exp., cost "
                         f"{it.cost / a.scale:.2f}, bound {it.bound:.3f}" for it in r.iterations)
    return [(row, a.expansions, t_astar, a.scale) for row in rows], f"{label}: {episodes}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--epsilon", type=float, default=3.0)
    ap.add_argument("--step", type=float, default=0.5)
    args = ap.parse_args(argv)
    cases = [("random512-10-0", lambda: movingai("random/random512-10-0")),
             ("maze512-1-0", lambda: movingai("mazes/maze512-1-0")),
             ("random 20%+20% dang.", random_grid)]
    print(f"ARA* (epsilon {args.epsilon:g}, step {args.step:g}) beside A* on the same problem "
          f"(the longest of each Moving AI map; a random 512 x 512 grid, 20 % lethal, 20 % "
          f"dangerous); best of {args.repeat} runs; ratios = ARA* / A* (below 1: less than A*)")
    print(f"| {'problem':<20} | {'planner':<24} | {'expansions':>10} | {'time s':>7} | "
          f"{'cost cells':>10} | {'bound':>6} | {'exp/A*':>6} | {'time/A*':>7} |")
    print(f"|{'-' * 22}|{'-' * 26}|{'-' * 12}|{'-' * 9}|{'-' * 12}|{'-' * 8}|{'-' * 8}|"
          f"{'-' * 9}|")
    notes = []
    for label, make in cases:
        grid, s, g, _ = make()
        rows, note = run(label, grid, s, g, args.repeat, args.epsilon, args.step)
        notes.append(note)
        for (name, who, n, t, c, b), n_a, t_a, scale in rows:
            print(f"| {name:<20} | {who:<24} | {n:>10,} | {t:>7.3f} | {c / scale:>10.3f} | "
                  f"{b:>6.3f} | {n / n_a:>6.3f} | {t / t_a:>7.3f} |", flush=True)
    print("Episodes (expansions, cost in cells, bound epsilon'):")
    for note in notes:
        print(f"  {note}")


if __name__ == "__main__":
    main()
