"""Drawing the whole stack's run (:mod:`boss_tutorial.sim.stack`): it reads the log, it
never plans.

* :func:`draw_cycle` - one cycle: road, obstacles, route, the other cars and their
  predictions, the on-road fan and the chosen trajectory, Boss, and a state label;
* :func:`draw_course` - the whole course with the mission's route and Boss's trace;
* :func:`draw_timeline` - executive state and speed over time, events marked;
* :func:`animate_run` - the run as an animation of at most 60 frames;
* :func:`layer_of` - which box of the architecture diagram a state lights up.
"""

from __future__ import annotations

import math
import re
import textwrap

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation
from matplotlib.patches import Polygon as PolygonPatch
from matplotlib.transforms import offset_copy

from ..behavior.executive import State
from .onroad import draw_footprint, draw_road
from .roads import draw_network
from .world import draw_predictions

#: A colour per context of the executive.
CONTEXT_COLORS = {"ROAD": "#2ca02c", "INTERSECTION": "#ff7f0e", "ZONE": "#17becf",
                  "U_TURN": "#9467bd", "ERROR_RECOVERY": "#d62728"}
STATE_ORDER = [s.value for s in State]


def layer_of(record) -> str:
    """The architecture box (``viz.architecture``) a cycle's decision came from: the
    layer that changed the plan this cycle (a failure, a mission event, or behavior)."""
    if record.failures:
        layer = record.failures[0][0]
        return {"motion": "Motion planning", "mission": "Mission planning"}.get(
            layer, "Behavioral executive")
    if any(e.startswith(("checkpoint", "world model")) for e in record.events):
        return "Mission planning"
    if any(e.startswith("behavior") for e in record.events):
        return "Behavioral executive"
    return "Motion planning"


def _lanes(run):
    from ..world.tracks import Lane
    net = run.scenario.network
    return [Lane([w.xy for w in ln.waypoints], lane_id=lid) for lid, ln in net.lanes.items()]


def _connectors(run):
    """The straight-through exits (turns are drawn by their lanes only)."""
    from ..world.tracks import Lane
    net = run.scenario.network
    out = []
    for e in net.exits:
        lane = net.lanes.get(net.graph.nodes[e.src].get("lane"))
        ids = [w.id for w in lane.waypoints] if lane is not None else []
        if e.src not in ids[1:]:
            continue            # an exit from a zone's perimeter, or from a lane's start
        a = np.array(lane.waypoints[ids.index(e.src) - 1].xy)
        b = np.array(net.xy(e.src))
        c = np.array(net.xy(e.dst))
        u, v = b - a, c - b
        if abs(u[0] * v[1] - u[1] * v[0]) < 1e-3 * np.linalg.norm(u) * np.linalg.norm(v):
            out.append(Lane([b, c]))
    return out


def draw_cycle(run, k: int, ax=None, *, view_m: float = 60.0, fan: bool = True,
               legend: bool = True, events: bool = True):
    """Draw cycle ``k`` of ``run`` around Boss.

    Parameters
    ----------
    run : StackRun
    k : int
        Index into ``run.log``.
    ax : Axes, optional
    view_m : float
        Side of the square view (m), Boss in its lower part.
    fan : bool
        Draw the on-road planner's candidates (thin) as well as the chosen one.
    legend : bool
        Draw the legend (upper right).
    events : bool
        Write the cycle's events (the last three) under the x-axis label, wrapped to the
        width of the panel.

    Returns
    -------
    matplotlib Axes
    """
    if not 0 <= k < len(run.log):
        raise ValueError(f"cycle {k} is outside the run (0..{len(run.log) - 1})")
    r = run.log[k]
    if ax is None:
        _, ax = plt.subplots(figsize=(6.4, 6.4))
    sc = run.scenario
    W = sc.lane_width_m
    draw_road(ax, _lanes(run) + _connectors(run), W)
    net = sc.network
    for wid in sorted(net.stops):           # stop lines across the lane
        lane = net.lanes[net.graph.nodes[wid]["lane"]]
        p = np.array(net.xy(wid))
        q = np.array(lane.waypoints[-2].xy)
        t = (p - q) / np.linalg.norm(p - q)
        n = np.array([-t[1], t[0]]) * W / 2
        ax.plot(*np.array([p - n, p + n]).T, color="#c0392b", lw=2.5, zorder=2)
    for i, ob in enumerate(sc.obstacles):
        seen = i in r.visible_obstacles
        ax.add_patch(PolygonPatch(ob.polygon().vertices, closed=True, zorder=3,
                                  facecolor="#1a1a1a" if seen else "0.7", edgecolor="k",
                                  label="obstacle (in the world model)" if seen
                                  else "obstacle (not yet seen)"))
    route = [net.xy(n) for n in r.route]
    if len(route) > 1:
        ax.plot(*np.array(route).T, color="#e6a100", lw=6, alpha=0.35, zorder=1,
                label="mission route")
    for tr, pr in zip(r.tracks, r.predictions):
        draw_predictions(tr, pr, ax, every=2, label=f"car {tr.id} + prediction (6 s)")
    if fan and r.result is not None:
        for c in r.result.candidates:
            if c.trajectory is not None and c is not r.result.chosen:
                ax.plot(c.trajectory.x_m, c.trajectory.y_m, lw=0.7, zorder=3,
                        color="0.55" if c.feasible else "#e377c2", alpha=0.8)
    traj = r.trajectory
    if len(traj) > 1:
        ax.plot(traj[:, 0], traj[:, 1], color="#1f77b4", lw=2.4, zorder=6,
                label=f"chosen trajectory ({r.motion})")
    draw_footprint(ax, r.ego[:3], facecolor=CONTEXT_COLORS[State(r.state).context],
                   label="Boss")
    x, y, th = r.ego[:3]
    cx, cy = x + 0.3 * view_m * math.cos(th), y + 0.3 * view_m * math.sin(th)
    ax.set_xlim(cx - view_m / 2, cx + view_m / 2)
    ax.set_ylim(cy - view_m / 2, cy + view_m / 2)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m] (east)")
    ax.set_ylabel("y [m] (north)")
    a = r.action
    ax.set_title(f"t = {r.time:.1f} s   {r.state}\n{a.goal.description}, cap "
                 f"{a.speed_cap:.1f} m/s, v = {r.ego[4]:.1f} m/s, motion {r.status}",
                 fontsize=9)
    if events and r.events:
        # the square view's side in inches (the panel shrinks to it: equal aspect)
        box = ax.get_position()
        fw, fh = ax.figure.get_size_inches()
        side_in = min(box.width * fw, box.height * fh)
        width = max(24, int(side_in * 72 / (0.6 * 7)) - 2)
        text = "\n".join(textwrap.fill(e, width, subsequent_indent="  ")
                         for e in r.events[-3:])
        below = offset_copy(ax.transAxes, ax.figure, y=-38, units="points")
        ax.text(0.0, 0.0, text, transform=below, fontsize=7, va="top", ha="left", zorder=10,
                bbox=dict(facecolor="white", alpha=0.85, edgecolor="0.7"))
    if legend:
        handles, labels = ax.get_legend_handles_labels()
        keep = dict(zip(labels, handles))
        ax.legend(keep.values(), keep.keys(), fontsize=7, loc="upper right", framealpha=0.9)
    return ax


def draw_course(run, ax=None, *, title: str | None = None):
    """The whole course: the road network, the obstacles, the scripted car's path and
    Boss's trace coloured by the executive's context."""
    if ax is None:
        _, ax = plt.subplots(figsize=(6.0, 8.0))
    sc = run.scenario
    draw_network(sc.network, ax, legend=False, title=title or "the small course and "
                 "Boss's run")
    for ob in sc.obstacles:
        ax.add_patch(PolygonPatch(ob.polygon().vertices, closed=True, facecolor="#1a1a1a",
                                  zorder=4))
    xy = np.array([r.ego[:2] for r in run.log])
    ctx = [State(r.state).context for r in run.log]
    for name, color in CONTEXT_COLORS.items():
        m = np.array([c == name for c in ctx])
        if m.any():
            ax.scatter(xy[m, 0], xy[m, 1], s=9, color=color, zorder=5, label=f"Boss: {name}")
    ax.legend(fontsize=7, loc="lower left")
    ax.set_aspect("equal")
    return ax


def _short_event(e: str) -> str:
    """A short label for a mission or world-model event of the log."""
    m = re.match(r"checkpoint (\d+) reached", e)
    if m:
        return f"checkpoint {m.group(1)}"
    m = re.match(r"world model: .* blocks lane (\S+)", e)
    if m:
        return f"lane {m.group(1)} blocked"
    return e.split(":")[0][:24]


def draw_timeline(run, axes=None):
    """Executive state (top) and speed with its cap (middle) against time, events as
    vertical lines; when error recovery ran, its level (bottom, 0 = not recovering).

    Parameters
    ----------
    run : StackRun
    axes : sequence of 2 or 3 Axes, optional
        With 2, the recovery panel is left out.

    Returns
    -------
    the axes
    """
    recovering = any(r.action.recovery is not None for r in run.log)
    if axes is None:
        n = 3 if recovering else 2
        _, axes = plt.subplots(n, 1, figsize=(9.5, 5.2 + 1.6 * (n - 2)), sharex=True,
                               gridspec_kw={"height_ratios": [1.4, 1, 0.8][:n]})
    ax0, ax1 = axes[0], axes[1]
    t = np.array([r.time for r in run.log])
    used = [s for s in STATE_ORDER if any(r.state == s for r in run.log)]
    y = np.array([used.index(r.state) for r in run.log])
    colors = [CONTEXT_COLORS[State(r.state).context] for r in run.log]
    ax0.scatter(t, y, c=colors, s=14, zorder=3)
    ax0.step(t, y, where="post", color="0.6", lw=0.8)
    ax0.set_yticks(range(len(used)))
    ax0.set_yticklabels(used, fontsize=8)
    ax0.set_title("executive state and speed over the run")
    ax1.plot(t, [r.ego[4] for r in run.log], color="#1f77b4", label="speed v")
    ax1.step(t, [r.action.speed_cap for r in run.log], where="post", color="#ff7f0e",
             lw=1, ls="--", label="executive's speed cap")
    ax1.set_xlabel("time [s]")
    ax1.set_ylabel("m/s")
    if len(axes) > 2:
        ax2 = axes[2]
        # the level of the action being tried; a gap while the executive drives on
        lv = np.array([r.action.recovery.level if r.action.recovery is not None else np.nan
                       for r in run.log])
        ax2.step(t, lv, where="post", color="#d62728", lw=1.2)
        ax2.scatter(t, lv, s=8, color="#d62728", zorder=3)
        top = int(np.nanmax(lv))
        ax2.set_ylabel("recovery\nlevel")
        ax2.set_yticks(range(1, top + 1))
        ax2.tick_params(axis="y", labelsize=7)
        ax2.set_ylim(0.5, top + 0.5)
        ax2.grid(axis="y", lw=0.4, alpha=0.5)
        ax2.set_xlabel("time [s]")
        ax1.set_xlabel("")
    labels: dict = {}                    # time -> labels of the events at that time
    for tt, e in run.events:
        if e.startswith(("checkpoint", "world model")):
            for a in axes:
                a.axvline(tt, color="#8c564b", lw=0.8, ls=":")
            labels.setdefault(tt, []).append(_short_event(e))
    mid = (t[0] + t[-1]) / 2
    for tt, names in labels.items():
        # rotated text: lines stand side by side; put them on the inner side of the line
        ax1.text(tt, ax1.get_ylim()[1] * 0.97, "\n".join(dict.fromkeys(names)),
                 rotation=90, fontsize=7, va="top", ha="left" if tt < mid else "right",
                 color="#8c564b", bbox=dict(facecolor="white", alpha=0.7, edgecolor="none",
                                            pad=0.5))
    ax1.legend(fontsize=8, loc="best")
    ax0.figure.subplots_adjust(left=0.26)
    return axes


def animate_run(run, max_frames: int = 60, figsize=(6.0, 6.0), interval: int = 200,
                view_m: float = 60.0) -> FuncAnimation:
    """An animation of the run around Boss, at most ``max_frames`` frames (cycles picked
    evenly, the first and last included)."""
    if max_frames < 1:
        raise ValueError(f"max_frames must be >= 1, got {max_frames!r}")
    n = len(run.log)
    frames = sorted(set(np.linspace(0, n - 1, min(max_frames, n)).round().astype(int)))
    fig, ax = plt.subplots(figsize=figsize)

    def update(i):
        ax.clear()
        draw_cycle(run, int(i), ax, view_m=view_m, fan=False, legend=False)
        fig.subplots_adjust(bottom=0.26)          # room for the events under the axes
        return []

    return FuncAnimation(fig, update, frames=frames, interval=interval, blit=False)
