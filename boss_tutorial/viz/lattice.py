"""Drawing the (x, y, theta, v) lattice: the primitive fan, paths as footprints, expansions.

Everything here reads a :class:`~boss_tutorial.motion.lattice.Lattice`, a
:class:`~boss_tutorial.motion.lattice.LatticeGraph`, a planner's result or its ``g`` /
``CLOSED`` sets; nothing plans.
"""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Polygon as PolygonPatch

from ..motion.lattice import FORWARD, REVERSE
from .world import _new_axes, draw_costmap

FORWARD_COLOR = "#1f77b4"


def _legend_below(ax, handles):
    """A legend under the axes and their x label."""
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.16),
              ncol=len(handles), fontsize=8, frameon=False)

REVERSE_COLOR = "#d62728"


def draw_primitive_fan(lattice, headings=(0,), ax=None, *, title=None, cells=True):
    """Draw the primitives of the start ``headings`` from one lattice point: forward in
    blue, reverse in red, end headings as short ticks, the cell grid underneath.

    Parameters
    ----------
    lattice : Lattice
    headings : iterable of int
    ax : Axes, optional
    title : str, optional
    cells : bool
        Draw the cell grid.

    Returns
    -------
    matplotlib Axes
    """
    ax = _new_axes(ax, figsize=(6, 5))
    r = lattice.resolution
    xs, ys = [0.0], [0.0]
    for h in headings:
        for p in lattice.by_start[h]:
            color = FORWARD_COLOR if p.direction == FORWARD else REVERSE_COLOR
            ax.plot(p.poses[:, 0], p.poses[:, 1], color=color, lw=1.6)
            x, y, th = p.poses[-1]
            tick = 0.6 * r
            ax.plot([x, x + tick * math.cos(th)], [y, y + tick * math.sin(th)], color=color,
                    lw=1.0)
            ax.plot(x, y, "o", color=color, ms=3)
            xs += list(p.poses[:, 0])
            ys += list(p.poses[:, 1])
    if cells:
        lo_x, hi_x = math.floor(min(xs) / r) - 1, math.ceil(max(xs) / r) + 1
        lo_y, hi_y = math.floor(min(ys) / r) - 1, math.ceil(max(ys) / r) + 1
        for i in range(lo_x, hi_x + 1):
            ax.axvline((i - 0.5) * r, color="0.88", lw=0.6, zorder=0)
        for j in range(lo_y, hi_y + 1):
            ax.axhline((j - 0.5) * r, color="0.88", lw=0.6, zorder=0)
        ax.set_xlim((lo_x - 0.5) * r, (hi_x + 0.5) * r)
        ax.set_ylim((lo_y - 0.5) * r, (hi_y + 0.5) * r)
    ax.plot(0, 0, "ks", ms=5)
    handles = [Line2D([], [], color=FORWARD_COLOR, label="forward (+2 m/s)"),
               Line2D([], [], color=REVERSE_COLOR, label="reverse (-1 m/s)"),
               Line2D([], [], color="k", marker="s", ls="", label="start state")]
    _legend_below(ax, handles)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m] (from the start cell centre)")
    ax.set_ylabel("y [m]")
    ax.set_title(title or f"motion primitives of heading(s) {list(headings)}")
    return ax


def draw_mprim_fan(mset, angles=(0,), ax=None, *, title=None):
    """Draw the primitives of an SBPL :class:`~boss_tutorial.world.mprim.MprimSet` for the
    start ``angles``; colour by ``additionalactioncostmult``."""
    ax = _new_axes(ax, figsize=(6, 5))
    mults = sorted({p.cost_mult for p in mset.primitives})
    cmap = plt.get_cmap("viridis", max(len(mults), 2))
    for p in mset.primitives:
        if p.start_angle in angles:
            ax.plot(p.poses[:, 0], p.poses[:, 1], color=cmap(mults.index(p.cost_mult)), lw=1.6)
            ax.plot(p.poses[-1, 0], p.poses[-1, 1], "o", ms=3,
                    color=cmap(mults.index(p.cost_mult)))
    ax.plot(0, 0, "ks", ms=5)
    handles = [Line2D([], [], color=cmap(i), label=f"cost mult {m}") for i, m in
               enumerate(mults)]
    _legend_below(ax, handles)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title or f"SBPL primitives, start angle(s) {list(angles)}")
    return ax


def draw_lattice_path(graph, path, ax=None, *, every: float = 2.0, title=None,
                      costmap=None, expanded=None, legend=True, colorbar=False):
    """Draw a lattice path over the cost map: the reference point's track (blue forward,
    red reverse) and the car's footprint about every ``every`` metres and at both ends.

    Parameters
    ----------
    graph : LatticeGraph
    path : list of state ids
    every : float
        Spacing of the drawn footprints along the path (m).
    costmap : CostMap, optional
        Map underneath (default the graph's obstacles if any, else its cost map).
    expanded : iterable of state ids, optional
        States to mark (e.g. a planner's CLOSED set or the keys of its g).

    Returns
    -------
    matplotlib Axes
    """
    ax = _new_axes(ax, figsize=(8, 5))
    if costmap is None:
        costmap = graph.obstacles if graph.obstacles is not None else graph.costmap
    base = costmap
    draw_costmap(base, ax, legend=False, colorbar=colorbar)
    if expanded is not None:
        pts = np.array([graph.pose(s)[:2] for s in expanded]) if len(expanded) else None
        if pts is not None:
            ax.plot(pts[:, 0], pts[:, 1], ".", color="#f39c12", ms=2, alpha=0.5)
    poses = graph.path_poses(path)
    fp = graph.lattice.footprint
    if len(poses):
        seg_dir = poses[1:, 3] if len(poses) > 1 else poses[:, 3]
        for i in range(len(poses) - 1):
            color = FORWARD_COLOR if seg_dir[i] > 0 else REVERSE_COLOR
            ax.plot(poses[i:i + 2, 0], poses[i:i + 2, 1], color=color, lw=2)
        step = np.hypot(np.diff(poses[:, 0]), np.diff(poses[:, 1]))
        s = np.concatenate([[0.0], np.cumsum(step)])
        marks, next_s = [0], every
        for i in range(1, len(poses)):
            if s[i] >= next_s:
                marks.append(i)
                next_s = s[i] + every
        marks.append(len(poses) - 1)
        for i in sorted(set(marks)):
            x, y, th, d = poses[i]
            end = i in (0, len(poses) - 1)
            color = "#27ae60" if i == 0 else ("#8e44ad" if i == len(poses) - 1 else
                                              (FORWARD_COLOR if d > 0 else REVERSE_COLOR))
            ax.add_patch(PolygonPatch(fp.polygon((x, y, th)), closed=True,
                                      facecolor=color if end else "none", edgecolor=color,
                                      alpha=0.45 if end else 0.6, lw=1.0))
    if legend:
        handles = [Line2D([], [], color=FORWARD_COLOR, lw=2, label="forward"),
                   Line2D([], [], color=REVERSE_COLOR, lw=2, label="reverse"),
                   PolygonPatch([[0, 0]], facecolor="#27ae60", alpha=0.45, label="start"),
                   PolygonPatch([[0, 0]], facecolor="#8e44ad", alpha=0.45, label="goal")]
        if expanded is not None:
            handles.append(Line2D([], [], color="#f39c12", marker=".", ls="",
                                  label="expanded states"))
        _legend_below(ax, handles)
    if title:
        ax.set_title(title)
    return ax


def path_summary(graph, path) -> dict:
    """Metres driven forward and in reverse, direction switches and primitives of a path."""
    prims = graph.path_primitives(path)
    forward = sum(p.length_m for p in prims if p.direction == FORWARD)
    reverse = sum(p.length_m for p in prims if p.direction == REVERSE)
    dirs = [p.direction for p in prims]
    switches = sum(1 for a, b in zip(dirs, dirs[1:]) if a != b)
    return {"primitives": len(prims), "forward_m": round(forward, 2),
            "reverse_m": round(reverse, 2), "switches": switches}


def path_legs(graph, path) -> list:
    """Split a lattice path at its direction switches.

    Parameters
    ----------
    graph : LatticeGraph
    path : list of state ids

    Returns
    -------
    list of dict
        One per leg, in order: ``direction`` (``"forward"``/``"reverse"``), ``length_m``,
        ``primitives`` and ``first``/``last``, the indices in ``path`` of the states where
        the leg begins and ends.

    Examples
    --------
    >>> import numpy as np
    >>> from boss_tutorial.motion.lattice import FORWARD, REVERSE, LatticeGraph, car_lattice
    >>> from boss_tutorial.world.costmap import CostMap
    >>> g = LatticeGraph(car_lattice(0.5), CostMap(np.ones((20, 30)), resolution=0.5))
    >>> path = [g.state(8, 10, 0, FORWARD), g.state(12, 10, 0, FORWARD),
    ...         g.state(8, 10, 0, REVERSE)]
    >>> [(leg["direction"], leg["length_m"], leg["first"], leg["last"])
    ...  for leg in path_legs(g, path)]
    [('forward', 2.0, 0, 1), ('reverse', 2.0, 1, 2)]
    """
    prims = graph.path_primitives(path)
    legs = []
    for i, p in enumerate(prims):
        name = "forward" if p.direction == FORWARD else "reverse"
        if legs and legs[-1]["direction"] == name:
            leg = legs[-1]
            leg["length_m"] += p.length_m
            leg["primitives"] += 1
            leg["last"] = i + 1
        else:
            legs.append({"direction": name, "length_m": p.length_m, "primitives": 1,
                         "first": i, "last": i + 1})
    for leg in legs:
        leg["length_m"] = round(leg["length_m"], 2)
    return legs


def draw_lattice_legs(graph, path, ax=None, *, title=None, costmap=None):
    """Draw a lattice path leg by leg: one colour per leg between direction switches
    (solid forward, dashed reverse) and the car's footprint only where a leg ends, with
    the leg's number inside it, towards the end the car moved to (start filled green,
    goal filled purple).

    Parameters
    ----------
    graph : LatticeGraph
    path : list of state ids
    title : str, optional
    costmap : CostMap, optional
        Map underneath (default the graph's obstacles if any, else its cost map).

    Returns
    -------
    matplotlib Axes
    """
    ax = _new_axes(ax, figsize=(9, 4.5))
    if costmap is None:
        costmap = graph.obstacles if graph.obstacles is not None else graph.costmap
    draw_costmap(costmap, ax, legend=False, colorbar=False)
    fp = graph.lattice.footprint
    colors = plt.get_cmap("tab10")
    handles = []
    legs = path_legs(graph, path)
    for k, leg in enumerate(legs):
        color = colors(k % 10)
        poses = graph.path_poses(path[leg["first"]:leg["last"] + 1])
        ls = "-" if leg["direction"] == "forward" else "--"
        ax.plot(poses[:, 0], poses[:, 1], ls, color=color, lw=2.2)
        x, y, th = graph.pose(path[leg["last"]])
        corners = np.asarray(fp.polygon((x, y, th)))
        ax.add_patch(PolygonPatch(corners, closed=True, facecolor="none", edgecolor=color,
                                  lw=1.2))
        # the number sits in the end footprint, towards the end the car was moving to
        # (the ends of successive legs overlap at the middle, their noses and tails don't)
        toward = 0.3 * fp.length * (1 if leg["direction"] == "forward" else -1)
        mx, my = corners.mean(axis=0) + toward * np.array([math.cos(th), math.sin(th)])
        ax.text(mx, my, str(k + 1), color=color, fontsize=9, fontweight="bold",
                ha="center", va="center", zorder=5,
                bbox=dict(boxstyle="circle,pad=0.15", fc="white", ec=color, lw=0.8))
        handles.append(Line2D([], [], color=color, ls=ls, lw=2,
                              label=f"{k + 1} {leg['direction']} {leg['length_m']:.1f} m"))
    if path:
        for s, color in ((path[0], "#27ae60"), (path[-1], "#8e44ad")):
            ax.add_patch(PolygonPatch(fp.polygon(graph.pose(s)), closed=True,
                                      facecolor=color, alpha=0.35, edgecolor=color))
    handles += [PolygonPatch([[0, 0]], facecolor="#27ae60", alpha=0.35, label="start"),
                PolygonPatch([[0, 0]], facecolor="#8e44ad", alpha=0.35, label="goal")]
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.16),
              ncol=min(len(handles), 6), fontsize=8, frameon=False)
    ax.set_aspect("equal")
    if title:
        ax.set_title(title)
    return ax


def draw_expansions(graph, states, ax=None, *, path=None, vmax=None, title=None,
                    costmap=None):
    """Where a search spent its expansions: per cell, how many lattice states (headings
    x velocity classes) it expanded there, over the map, with the path on top.

    Parameters
    ----------
    graph : LatticeGraph
    states : iterable of state ids
        E.g. ``trace.expansions()`` of an A* run.
    path : list of state ids, optional
    vmax : float, optional
        Top of the colour scale (give the same to panels that are compared).
    title : str, optional
    costmap : CostMap, optional
        Map underneath (default the graph's obstacles if any, else its cost map).

    Returns
    -------
    matplotlib AxesImage
        The count image (for a colour bar).
    """
    ax = _new_axes(ax, figsize=(6, 5))
    if costmap is None:
        costmap = graph.obstacles if graph.obstacles is not None else graph.costmap
    draw_costmap(costmap, ax, legend=False, colorbar=False)
    counts = np.zeros((graph.height, graph.width))
    for s in states:
        ix, iy = graph.coords[s][:2]
        counts[iy, ix] += 1
    x0, y0 = graph.origin
    r = graph.resolution
    im = ax.imshow(np.ma.masked_equal(counts, 0), origin="lower", cmap="viridis", vmin=1,
                   vmax=vmax or max(counts.max(), 1),
                   extent=(x0, x0 + graph.width * r, y0, y0 + graph.height * r),
                   interpolation="nearest", alpha=0.85)
    if path:
        poses = graph.path_poses(path)
        ax.plot(poses[:, 0], poses[:, 1], color="#d62728", lw=1.5)
        ax.plot(*graph.pose(path[0])[:2], "o", color="#27ae60", ms=6)
        ax.plot(*graph.pose(path[-1])[:2], "*", color="#8e44ad", ms=10)
    ax.set_aspect("equal")
    if title:
        ax.set_title(title)
    return im
