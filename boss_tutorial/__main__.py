"""``python -m boss_tutorial``: the course's notebooks, its data, and a demo without Jupyter.

Examples
--------
>>> main(["notebooks"])  # doctest: +ELLIPSIS
boss_tutorial 0.2.0: the lecture notebooks (in notebooks/ of the course repository)
  00_urban_challenge_and_boss  ...
"""

from __future__ import annotations

import argparse
import sys

from . import __version__

#: The lecture notebooks, in reading order, with what each teaches (the README's table).
NOTEBOOKS = (
    ("00_urban_challenge_and_boss", "the three challenges, Boss, its architecture, the slide map"),
    ("01_astar", "from Dijkstra to A*, integer costs, a Moving AI map"),
    ("02_ara_star", "weighted A*, ARA* with INCONS and a decreasing epsilon, the bound epsilon'"),
    ("03_dstar_lite", "g, rhs, keys and k_m; a robot in unknown terrain; the paper's experiment"),
    ("04_anytime_dstar", "AD*: over- and under-consistent states, INCONS, replanning"),
    ("05_trajectory_generation", "bicycle model, curvature polynomials, Newton, lookup table"),
    ("06_velocity_profiles", "four profile types and choosing the fastest safe one"),
    ("07_world_model", "free, dangerous and lethal cells; inflation; moving obstacles"),
    ("08_mission_planning", "DARPA's road network, the value function, blockages"),
    ("09_behavioral_executive", "the state machine, precedence and the 10 s rule, error recovery"),
    ("10_on_road_planning", "goals along the centre-line, smooth and sharp trajectories, scoring"),
    ("11_lattice_planning", "the (x, y, theta, v) lattice, its heuristics, AD* in a parking lot"),
    ("12_whole_stack", "mission, behavior and motion planning driving a course together"),
    ("13_final_event", "a mission on the 2007 Final Event network, replayed from its log"),
)


def list_notebooks() -> None:
    print(f"boss_tutorial {__version__}: the lecture notebooks (in notebooks/ of the course "
          f"repository)")
    width = max(len(name) for name, _ in NOTEBOOKS)
    for name, what in NOTEBOOKS:
        print(f"  {name:<{width}}  {what}")
    print("Exercises are in exercises/ (answers in solutions/); open them with `make lab`.")


def list_data() -> None:
    from .paths import ENV_VAR, benchmark_dir, package_data_dir

    root = benchmark_dir()
    print(f"data folder: {root}")
    if root != package_data_dir():
        print(f"  (from ${ENV_VAR}; files it lacks come from {package_data_dir()})")
    for p in sorted(package_data_dir().rglob("*")):
        if p.is_file():
            print(f"  {p.relative_to(package_data_dir())}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m boss_tutorial",
        description="The planning stack of Boss, step by step: list the course's notebooks and "
                    "data, or run a demo that plans on a Moving AI map and writes a PNG.")
    ap.add_argument("--version", action="version", version=f"boss_tutorial {__version__}")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND")
    sub.add_parser("notebooks", help="list the lecture notebooks in reading order (the default)")
    sub.add_parser("data", help="list the data files the package ships, and where they are")
    sub.add_parser("demo", add_help=False,
                   help="plan with A* and Dijkstra on a Moving AI map and write a PNG "
                        "(see: demo --help)")
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["demo"]:  # the demo parses its own arguments (--out, --map, --help)
        from .demo import main as demo_main

        demo_main(argv[1:])
        return 0
    args = ap.parse_args(argv)
    if args.command in (None, "notebooks"):
        list_notebooks()
    else:
        list_data()
    return 0


if __name__ == "__main__":
    sys.exit(main())
