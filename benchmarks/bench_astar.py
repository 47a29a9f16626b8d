"""A* against networkx's ``astar_path`` on the same graphs and the same queries.

Both planners search the same integer-cost 8-connected grid with the same octile
heuristic: ours through GridGraph, networkx through a DiGraph with the same nodes (state
ids) and edge weights. Graph construction is not timed for either (see bench_grid.py).
The two alternate query by query in one process, so a busy machine slows both alike;
times are CPU seconds, each query's best of ``--rounds`` runs per planner (3). Prints one
table: per problem set, the time of each, the ratio networkx / project (above 1: the
project is faster), the project's expansions per second and whether every path cost
agrees.

Run: ``make benchmarks`` or ``python benchmarks/bench_astar.py [--queries N] [--rounds R]``.
"""

from __future__ import annotations

import argparse
import platform
import time

import networkx as nx
import numpy as np

from boss_tutorial.paths import benchmark_dir
from boss_tutorial.search import astar
from boss_tutorial.world import GridGraph, read_map, read_scen

BENCH = benchmark_dir("movingai")  # the package's data, or $BOSS_TUTORIAL_DATA
MAPS = ["random/random512-10-0", "random/random512-40-0", "mazes/maze512-1-0"]


def to_networkx(grid: GridGraph) -> nx.DiGraph:
    G = nx.DiGraph()
    G.add_nodes_from(range(grid.num_states))
    G.add_weighted_edges_from((u, v, c) for u in range(grid.num_states)
                              for v, c in grid.successors(u))
    return G


def run(name: str, grid: GridGraph, queries: list, rounds: int) -> None:
    G = to_networkx(grid)
    ours = theirs = 0.0
    expansions = 0
    same = True
    for s, g in queries:
        # A, B, A, B, ...: each planner's best of `rounds` CPU times for this query, so a
        # burst of load on the shared machine slows one round, not the figure
        t_ours, t_theirs = [], []
        for _ in range(rounds):
            t0 = time.process_time()
            r = astar(grid, s, g)
            t_ours.append(time.process_time() - t0)
            t0 = time.process_time()
            try:
                path = nx.astar_path(G, s, g, heuristic=grid.heuristic, weight="weight")
                cost = nx.path_weight(G, path, "weight")
            except nx.NetworkXNoPath:
                cost = float("inf")
            t_theirs.append(time.process_time() - t0)
        ours, theirs = ours + min(t_ours), theirs + min(t_theirs)
        expansions += r.expansions
        same &= cost == r.cost
    print(f"| {name:<30} | {len(queries):>3} | {ours:>9.2f} | {theirs:>9.2f} | "
          f"{theirs / ours:>5.2f}x | {expansions / ours:>10,.0f} | {'yes' if same else 'NO':>4} |",
          flush=True)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--queries", type=int, default=12, help="queries per map")
    ap.add_argument("--rounds", type=int, default=3,
                    help="runs of each query by each planner (the best counts)")
    args = ap.parse_args(argv)
    print(f"A* vs networkx.astar_path, CPU time, best of {args.rounds} per query "
          f"({platform.processor() or platform.machine()}, Python {platform.python_version()}, "
          f"networkx {nx.__version__})")
    print(f"| {'problem':<30} | {'n':>3} | {'project s':>9} | {'nx s':>9} | {'ratio':>6} | "
          f"{'exp/s':>10} | same |")
    print(f"|{'-' * 32}|{'-' * 5}|{'-' * 11}|{'-' * 11}|{'-' * 8}|{'-' * 12}|{'-' * 6}|")
    for name in MAPS:
        m = read_map(BENCH / "maps" / f"{name}.map")
        scen = read_scen(BENCH / "scenarios" / f"{name}.map.scen")
        picked = scen[-1::-max(1, len(scen) // args.queries)][: args.queries]  # long ones
        grid = GridGraph.from_movingai(m)
        run(name.split("/")[1], grid, [(grid.state(*p.start), grid.state(*p.goal))
                                       for p in picked], args.rounds)
    for name, dangerous in [("random 512x512, 25% lethal", 0.0),
                            ("... and 10% dangerous (x3)", 0.1)]:
        rng = np.random.default_rng(0)
        cost = np.where(rng.random((512, 512)) < 0.25, np.inf, 1.0)
        cost[rng.random((512, 512)) < dangerous] = 3.0
        grid = GridGraph(cost)
        free = np.flatnonzero(np.isfinite(cost.ravel()))
        queries = [(int(a), int(b)) for a, b in rng.choice(free, size=(args.queries, 2))]
        run(name, grid, queries, args.rounds)


if __name__ == "__main__":
    main()
