"""Drawing ARA*: each episode's expansions in its own colour, INCONS, bounds per episode.

Everything here reads a :class:`~boss_tutorial.search.trace.Trace` (replayed with
:class:`~boss_tutorial.search.trace.TraceReplay`) or a
:class:`~boss_tutorial.search.result.PlanResult`; nothing here plans.

* :func:`draw_episodes` draws a snapshot: the states expanded in episode 0, 1, 2, ... in
  their own colours (a later episode drawn over an earlier one), OPEN, INCONS states as
  magenta crosses while they are put aside, the states that came back from INCONS to OPEN
  as magenta rings, and the last published path with its bound epsilon'.
* :func:`animate_ara` animates a whole run with frames at every INCONS insertion, every
  INCONS -> OPEN move and every published solution, the rest spread over the expansions.
* :func:`plot_anytime` plots cost and bound against cumulative expansions.
"""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..search.costs import COST_SCALE
from ..search.trace import TraceReplay
from .grid import COLORS, draw_grid
from .animate import make_animation

#: Colours of the episodes' expansions: none is the amber of dangerous cells, the green of
#: OPEN or the magenta of INCONS.
EPISODE_COLORS = ("#4292c6", "#8c6bb1", "#8c510a", "#525252", "#17becf", "#bcbd22",
                  "#f781bf", "#969696")


def cell_marker_size(ax, grid) -> float:
    """Scatter marker area (points^2) of a square that fills one cell of ``ax``."""
    fig, bbox = ax.figure, ax.get_position()
    pts = min(fig.get_figwidth() * bbox.width / grid.width,
              fig.get_figheight() * bbox.height / grid.height) * 72
    return max(0.5, pts ** 2)


def episode_color(i: int) -> str:
    """The colour of episode ``i`` (cycling through :data:`EPISODE_COLORS`)."""
    return EPISODE_COLORS[i % len(EPISODE_COLORS)]


def _episode_epsilons(replay: TraceReplay) -> dict:
    return {e.data["index"]: e.data["epsilon"] for e in replay.events if e.kind == "iteration"}


def _returned(snapshot, replay: TraceReplay) -> list:
    """States moved from INCONS to OPEN at the start of the snapshot's episode and still in
    OPEN (not yet re-expanded)."""
    for e in reversed(replay.events[:snapshot.index + 1]):
        if e.kind == "incons_to_open":
            return [s for s in e.data["states"] if s in snapshot.OPEN]
        if e.kind == "iteration":
            return []
    return []


def draw_episodes(ax, grid, snapshot, replay, *, start=None, goal=None, title=None,
                  legend=True, show_open=True):
    """Draw one ARA* snapshot with each episode's expansions in its own colour.

    Parameters
    ----------
    ax : matplotlib Axes
    grid : GridGraph
    snapshot : Snapshot
        From ``replay.at(i)``.
    replay : TraceReplay
        The replay the snapshot came from (for the episodes' epsilons and INCONS moves).
    start, goal : state, optional
    title : str, optional
        Defaults to the episode, its epsilon and the last published cost and bound.
    legend : bool
    show_open : bool
        Draw OPEN (green) too.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from boss_tutorial.search import Trace, TraceReplay
    >>> from boss_tutorial.search.ara_star import ara_star
    >>> from boss_tutorial.world import GridGraph
    >>> grid = GridGraph.from_strings(["....", ".##.", "...."])
    >>> t = Trace(); r = ara_star(grid, 0, 11, trace=t)
    >>> replay = TraceReplay(t)
    >>> fig, ax = plt.subplots()
    >>> draw_episodes(ax, grid, replay.at(len(replay) - 1), replay, start=0, goal=11)
    >>> plt.close(fig)
    """
    epsilons = _episode_epsilons(replay)
    sol = snapshot.solution
    path = sol.data["path"] if sol is not None else None
    # terrain, path, start and goal from draw_grid; the ARA* layers are drawn here as
    # smaller markers so that the terrain colour stays visible around them
    draw_grid(ax, grid, start=start, goal=goal, path=path, legend=False)
    size = cell_marker_size(ax, grid)
    handles = []
    classes = grid.costmap.classes()
    if (classes == 1).any():
        handles.append(Patch(color=COLORS["dangerous"], label="dangerous"))
    if (classes == 2).any():
        handles.append(Patch(color=COLORS["lethal"], label="lethal"))

    def layer(states, label, handle, **style):
        states = sorted(states)
        if states:
            xy = np.array([grid.xy(s) for s in states], dtype=float)
            ax.scatter(xy[:, 0], xy[:, 1], **style)
        handles.append(handle(label))

    for i, states in enumerate(snapshot.expanded_by_iteration[:snapshot.iteration + 1]):
        if states or i == snapshot.iteration:
            colour = episode_color(i)
            layer(set(states), f"expanded in episode {i} (ε={epsilons.get(i, math.nan):g})",
                  lambda label, c=colour: Patch(color=c, label=label),
                  s=size * 0.5, marker="s", c=colour, zorder=2 + 0.01 * i, linewidths=0)
    if show_open:
        layer(snapshot.OPEN, "OPEN",
              lambda label: Line2D([], [], marker="o", ls="", ms=5, color=COLORS["OPEN"],
                                   mec="#238b45", label=label),
              s=size * 0.12, marker="o", c=COLORS["OPEN"], edgecolors="#238b45",
              linewidths=0.6, zorder=3)
    layer(snapshot.INCONS, "INCONS (put aside)",
          lambda label: Line2D([], [], marker="X", ls="", ms=7, color=COLORS["INCONS"],
                               label=label),
          s=size * 0.3, marker="X", c=COLORS["INCONS"], zorder=8, linewidths=0)
    layer(_returned(snapshot, replay), "from INCONS, back in OPEN",
          lambda label: Line2D([], [], marker="o", ls="", ms=8, mfc="none", mew=1.6,
                               color=COLORS["INCONS"], label=label),
          s=size * 0.5, marker="o", facecolors="none", edgecolors=COLORS["INCONS"],
          zorder=8, linewidths=1.6)
    if path:
        handles.append(Line2D([], [], color=COLORS["path"], lw=2.2, label="published path"))
    if start is not None:
        handles.append(Line2D([], [], marker="o", ls="", color=COLORS["start"], label="start"))
    if goal is not None:
        handles.append(Line2D([], [], marker="*", ls="", ms=12, color=COLORS["goal"],
                              mec="black", label="goal"))
    if legend:
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8,
                  frameon=False)
    if title is None:
        title = episode_title(snapshot)
    ax.set_title(title, fontsize=10)


def episode_title(snapshot, scale: int = COST_SCALE) -> str:
    """``episode k, ε = ...`` and the last published cost and bound ε'."""
    text = f"episode {snapshot.iteration}, ε = {snapshot.epsilon:g}"
    sol = snapshot.solution
    if sol is not None:
        text += (f"\npublished (ε = {sol.data['epsilon']:g}): cost "
                 f"{sol.data['cost'] / scale:.2f}, bound ε' = {sol.data['bound']:.3f}")
    else:
        text += "\nno solution published yet"
    return text


def ara_frames(replay: TraceReplay, max_frames: int = 60) -> list:
    """Event indices to show: every INCONS insertion, INCONS -> OPEN move and solution,
    then evenly spaced expansions up to ``max_frames`` in all."""
    must = [i for i, e in enumerate(replay.events)
            if e.kind in ("incons_insert", "incons_to_open", "solution")]
    must = must[:max_frames]
    expand = [i for i, e in enumerate(replay.events) if e.kind == "expand"]
    room = max(0, max_frames - len(must))
    if len(expand) > room:
        pick = np.linspace(0, len(expand) - 1, room).round().astype(int) if room else []
        expand = [expand[k] for k in sorted(set(pick))]
    return sorted(set(must) | set(expand))


def animate_ara(grid, trace, *, start=None, goal=None, max_frames: int = 60,
                figsize=(7.5, 4.6), interval: int = 300) -> FuncAnimation:
    """Animate an ARA* run with :func:`draw_episodes` (at most ``max_frames`` frames).

    Returns the ``FuncAnimation`` (its figure is already closed, so no static duplicate
    shows); render it with :func:`boss_tutorial.viz.to_html`.
    """
    replay = TraceReplay(trace)
    frames = ara_frames(replay, max_frames)
    fig, ax = plt.subplots(figsize=figsize)
    n_expand = np.cumsum([e.kind == "expand" for e in replay.events])

    def what(e):
        if e.kind == "incons_insert":
            return f"{grid.xy(e.state)} improved while CLOSED: put into INCONS"
        if e.kind == "incons_to_open":
            return f"new episode: {len(e.data['states'])} INCONS states back into OPEN"
        if e.kind == "solution":
            return f"solution published, bound ε' = {e.data['bound']:.3f}"
        return f"expand {grid.xy(e.state)}"

    def update(k):
        ax.clear()
        i = frames[k]
        snap = replay.at(i)
        title = (episode_title(snap) +
                 f"\nexpansion {int(n_expand[i])}: {what(replay.events[i])}")
        draw_episodes(ax, grid, snap, replay, start=start, goal=goal, title=title)
        return []

    return make_animation(fig, update, len(frames), interval, layout_frame=len(frames) - 1)


def plot_anytime(ax, result, *, optimal=None, scale: int = COST_SCALE, label=None):
    """Cost (left axis, metres) and bound ε' (right axis) against cumulative expansions.

    One marker per published solution (episodes that only confirm the previous path show
    as repeated points). Returns the twin axes of the bound.

    Parameters
    ----------
    ax : matplotlib Axes
    result : PlanResult
        An ARA* result (its ``iterations``).
    optimal : float, optional
        The optimal cost, drawn as a dashed line.
    """
    xs, costs, bounds, eps = [], [], [], []
    total = 0
    for it in result.iterations:
        total += it.expansions
        if it.cost < math.inf:
            xs.append(total)
            costs.append(it.cost / scale)
            bounds.append(it.bound)
            eps.append(it.epsilon)
    ax.step(xs, costs, where="post", color=COLORS["path"], marker="o",
            label=label or "published cost")
    if optimal is not None:
        ax.axhline(optimal / scale, color="grey", ls="--", lw=1, label="optimal cost")
    ax.set_xlabel("cumulative expansions")
    ax.set_ylabel("path cost [m]", color=COLORS["path"])
    ax2 = ax.twinx()
    ax2.step(xs, bounds, where="post", color=COLORS["start"], marker="s", label="bound ε'")
    ax2.plot(xs, eps, ls="", marker="x", color="black", label="ε searched with")
    ax2.set_ylabel("ε (crosses) and bound ε' (squares)", color=COLORS["start"])
    ax2.set_ylim(0.95, max(eps + bounds) * 1.05 if eps else 2)
    lines = ax.get_legend_handles_labels()
    lines2 = ax2.get_legend_handles_labels()
    ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], fontsize=8, loc="upper center",
              bbox_to_anchor=(0.5, -0.2), ncol=4, frameon=False)
    return ax2
