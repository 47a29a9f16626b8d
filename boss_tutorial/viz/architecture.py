"""Boss's architecture as a block diagram, each box naming the notebook that teaches it.

The layers follow the lecture slides ("Boss and his architecture") and Urmson et al.,
*Autonomous driving in urban environments: Boss and the Urban Challenge* (2008):
perception feeds a world model; mission planning chooses the roads, the behavioral
executive applies the rules of the road, and motion planning turns a goal into a safe
trajectory for the vehicle.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

#: (name, x, y, width, height, colour, notebook label, contents)
BOXES = [
    ("Perception", 0.02, 0.62, 0.22, 0.30, "#c6dbef", "07",
     "vehicle state\nroad world model\nmoving obstacles\nstatic obstacles\nroad blockages"),
    ("World model", 0.02, 0.12, 0.22, 0.38, "#c7e9c0", "07",
     "road network (RNDF)\nstatic cost map:\nfree / dangerous / lethal\ntracked vehicles with\n"
     "predicted positions\nBoss himself"),
    ("Mission planning", 0.34, 0.70, 0.28, 0.22, "#fdd0a2", "08",
     "route through the road network\nvalue function to checkpoints\nre-route on blockages"),
    ("Behavioral executive", 0.34, 0.38, 0.28, 0.24, "#fcbba1", "09",
     "lane driving, intersections\n(precedence, the 10 s rule)\nzones, U-turns\n"
     "error recovery: never gives up"),
    ("Motion planning", 0.34, 0.04, 0.28, 0.26, "#dadaeb", "05, 06, 10, 11",
     "trajectory generation + lookup table\nvelocity profiles\non-road planner (lane centre)\n"
     "lattice planner (x, y, θ, v)"),
    ("Search", 0.72, 0.04, 0.26, 0.26, "#e5e5e5", "01-04",
     "A*, ARA*, D* Lite,\nAnytime D* (AD*)\non the lattice"),
    ("Vehicle", 0.72, 0.70, 0.26, 0.22, "#f0f0f0", "12",
     "Chevrolet Tahoe, 17 sensors\n10 x 2.16 GHz Core 2 Duo\nwhole stack: notebook 12"),
]

ARROWS = [
    ("Perception", "World model", "s", "n"),
    ("World model", "Mission planning", "e", "w"),
    ("World model", "Behavioral executive", "e", "w"),
    ("World model", "Motion planning", "e", "w"),
    ("Mission planning", "Behavioral executive", "s", "n"),
    ("Behavioral executive", "Motion planning", "s", "n"),
    ("Motion planning", "Search", "e", "w"),
    ("Motion planning", "Vehicle", "e", "s"),
    ("Behavioral executive", "Mission planning", "n", "s"),
]


def _anchor(box, side):
    _, x, y, w, h, *_ = box
    return {"n": (x + w / 2, y + h), "s": (x + w / 2, y), "e": (x + w, y + h / 2),
            "w": (x, y + h / 2)}[side]


def draw_architecture(ax=None, highlight: str | None = None):
    """Draw the architecture on ``ax`` (a new figure if None); ``highlight`` names a box.

    Returns the axes.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> ax = draw_architecture(highlight="Mission planning")
    >>> plt.close(ax.figure)
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(11, 6.5))
    names = {b[0]: b for b in BOXES}
    if highlight is not None and highlight not in names:
        raise ValueError(f"unknown box {highlight!r}; choose one of {sorted(names)}")
    for name, x, y, w, h, colour, nb, text in BOXES:
        lit = name == highlight
        ax.add_patch(FancyBboxPatch((x, y), w, h, boxstyle="round,pad=0.008,rounding_size=0.015",
                                    fc=colour, ec="#d62728" if lit else "#555555",
                                    lw=3 if lit else 1.2))
        ax.text(x + w / 2, y + h - 0.035, name, ha="center", va="top", fontsize=11,
                weight="bold")
        ax.text(x + w / 2, y + h / 2 - 0.03, text, ha="center", va="center", fontsize=8.2,
                linespacing=1.25)
        ax.text(x + w - 0.006, y + 0.008, f"notebook {nb}", ha="right", va="bottom",
                fontsize=7.5, style="italic", color="#333333")
    for a, b, sa, sb in ARROWS:
        start, end = _anchor(names[a], sa), _anchor(names[b], sb)
        if (a, b) == ("Behavioral executive", "Mission planning"):
            start, end = (start[0] + 0.06, start[1]), (end[0] + 0.06, end[1])
            style = dict(color="#a50f15", ls="--")
        elif (a, b) == ("Mission planning", "Behavioral executive"):
            start, end = (start[0] - 0.06, start[1]), (end[0] - 0.06, end[1])
            style = dict(color="#333333")
        else:
            style = dict(color="#333333")
        ax.add_patch(FancyArrowPatch(start, end, arrowstyle="-|>", mutation_scale=14,
                                     lw=1.3, connectionstyle="arc3,rad=0.0", **style))
    ax.text(0.545, 0.655, "blockage reports", fontsize=7.5, color="#a50f15", ha="left",
            va="center")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.axis("off")
    return ax
