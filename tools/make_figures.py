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
BENCH = ROOT.parent / "shared" / "benchmarks"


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


FIGURE_MAKERS = {
    "architecture.png": architecture,
    "astar_vs_dijkstra.png": astar_vs_dijkstra,
}


def main() -> int:
    FIGURES.mkdir(exist_ok=True)
    for name, make in FIGURE_MAKERS.items():
        make(FIGURES / name)
        print(f"wrote figures/{name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
