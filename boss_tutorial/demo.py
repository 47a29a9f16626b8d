"""A headless demo: plan with A* and Dijkstra on a Moving AI map and write a PNG.

Run ``make demo`` or ``python -m boss_tutorial.demo [--out PATH]``. It reads
``den312d.map`` from ``../shared/benchmarks`` beside the project when that folder is
there, and otherwise makes a random map, so it works from any installation.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .search import Trace, astar, dijkstra  # noqa: E402
from .viz.grid import draw_grid  # noqa: E402
from .world import GridGraph, read_map, read_scen  # noqa: E402

BENCH = Path(__file__).resolve().parents[1].parent / "shared" / "benchmarks" / "movingai"


def load_problem():
    """The map and a long problem of den312d, or a random stand-in."""
    if BENCH.is_dir():
        m = read_map(BENCH / "maps" / "dao" / "den312d.map")
        scen = read_scen(BENCH / "scenarios" / "dao" / "den312d.map.scen")
        p = max(scen, key=lambda q: q.optimal_length)
        return GridGraph.from_movingai(m), p.start, p.goal, f"{m.name} (Moving AI)", \
            p.optimal_length
    rng = np.random.default_rng(0)
    cost = np.where(rng.random((60, 60)) < 0.25, np.inf, 1.0)
    cost[1, 1] = cost[58, 58] = 1.0
    return GridGraph(cost), (1, 1), (58, 58), "random 60 x 60 map", None


def main(argv=None) -> Path:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="build/demo_astar.png", help="where to write the PNG")
    args = ap.parse_args(argv)
    grid, start_xy, goal_xy, name, optimal = load_problem()
    start, goal = grid.state(*start_xy), grid.state(*goal_xy)
    fig, axes = plt.subplots(1, 2, figsize=(11, 5.2))
    for ax, label, plan in [(axes[0], "Dijkstra", dijkstra), (axes[1], "A*", astar)]:
        trace = Trace(kinds=["expand"])
        r = plan(grid, start, goal, trace=trace)
        length = grid.path_length(r.path)
        print(f"{label:8} {r.status}: length {length:.4f}, {r.expansions} expansions")
        draw_grid(ax, grid, start=start, goal=goal, path=r.path, CLOSED=trace.expansions(),
                  legend=ax is axes[1],
                  title=f"{label}: length {length:.2f}, {r.expansions} expansions")
    if optimal is not None:
        print(f"optimal length from the scenario file: {optimal}")
    fig.suptitle(f"{name}: {start_xy} -> {goal_xy}")
    fig.tight_layout()
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=90)
    plt.close(fig)
    print(f"wrote {out.resolve()}")
    return out


if __name__ == "__main__":
    main()
