"""Regenerate the images in figures/ from the library (``make figures``).

Each figure is drawn by a function below from the library's own planners and drawing
code; the README and the notebooks show them. Deterministic: fixed seeds and maps.
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
FIGURES = ROOT / "figures"


def architecture(path):
    from boss_tutorial.viz.architecture import draw_architecture

    fig, ax = plt.subplots(figsize=(11, 6.5))
    draw_architecture(ax)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def astar_vs_dijkstra(path):
    from boss_tutorial.demo import main

    main(["--out", str(path)])


def final_event(path):
    from boss_tutorial.viz.roads import draw_network
    from boss_tutorial.world.mdf import load_mission
    from boss_tutorial.world.rndf import load_course

    final = load_course("final_event")
    mission = load_mission("final_event", final)
    fig, ax = plt.subplots(figsize=(10, 6.2))
    draw_network(final, ax, checkpoints=mission.checkpoints,
                 title="DARPA Urban Challenge Final Event road network (RNDF), with a mission")
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def dstar_lite_robot(path):
    import numpy as np

    from boss_tutorial.sim.unknown_terrain import run_unknown_terrain
    from boss_tutorial.viz.dstar import draw_robot_step
    from boss_tutorial.world import GridGraph

    rng = np.random.default_rng(3)
    size = 30
    cost = np.where(rng.random((size, size)) < 0.3, np.inf, 1.0)
    cost[:2, :2] = cost[-2:, -2:] = 1.0
    world = GridGraph(cost)
    goal = size * size - 1
    run = run_unknown_terrain(world, 0, goal, planner="dstar_lite")
    fig, axes = plt.subplots(1, 2, figsize=(11, 5))
    draw_robot_step(axes[0], world, run, 9, goal=goal, legend=False)
    draw_robot_step(axes[1], world, run, len(run.steps) - 1, goal=goal)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def lookup_table_fan(path):
    from boss_tutorial.motion import load_default_table
    from boss_tutorial.viz import trajectories as vt

    table = load_default_table()
    fig, ax = plt.subplots(figsize=(7, 4))
    vt.draw_fan(ax, table.fan(kappa0=0.0, theta_rad=0.0),
                title="precomputed trajectories of the lookup table (θ_f = 0, κ0 = 0)")
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


FIGURE_MAKERS = {
    "architecture.png": architecture,
    "astar_vs_dijkstra.png": astar_vs_dijkstra,
    "final_event_network.png": final_event,
    "dstar_lite_robot.png": dstar_lite_robot,
    "lookup_table_fan.png": lookup_table_fan,
}


def main() -> int:
    FIGURES.mkdir(exist_ok=True)
    for name, make in FIGURE_MAKERS.items():
        make(FIGURES / name)
        print(f"wrote figures/{name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
