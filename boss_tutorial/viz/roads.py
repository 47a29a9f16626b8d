"""Draw a road network (RNDF), a value function over it, a route and blocked edges.

Everything here reads what the reader and the mission planner produced (a
:class:`~boss_tutorial.world.rndf.RoadNetwork`, a value-function dictionary, a node path,
a list of edges); nothing here plans.

Style: lanes dark grey lines with small arrows in the driving direction, exits thin dotted
grey, stop lines short red bars across the lane, checkpoints gold stars (labelled with
their ids), zones light green polygons with their parking spots as short dark bars, the
route a thick red line (U-turns dashed purple, lane changes dashed orange), blocked edges a
black cross on a red disc. Coordinates are local metres (x east, y north).
"""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Polygon

from ..search.costs import COST_SCALE

COLORS = {
    "lane": "#555555",
    "exit": "#9a9a9a",
    "stop": "#d62728",
    "checkpoint": "#f2b705",
    "zone": "#c7e9c0",
    "zone_edge": "#41ab5d",
    "spot": "#238b45",
    "route": "#d62728",
    "uturn": "#7b3294",
    "lane_change": "#e66101",
    "blocked": "#d62728",
    "start": "#1f4e9c",
}


def _xy(graph, node):
    return np.asarray(graph.nodes[node]["xy"], dtype=float)


def draw_network(net, ax=None, *, arrows: bool = True, exits: bool = True,
                 stops: bool = True, checkpoints=True, zones: bool = True,
                 label_checkpoints=None, title: str | None = None, legend: bool = True):
    """Draw the lanes, exits, stop lines, checkpoints and zones of a road network.

    Parameters
    ----------
    net : RoadNetwork
    ax : matplotlib Axes, optional
    arrows, exits, stops, zones : bool
        Which layers to draw.
    checkpoints : bool or iterable of int
        Draw every checkpoint (True), none (False) or only these checkpoint ids.
    label_checkpoints : iterable of int, optional
        Which checkpoint ids to label (default: all drawn when there are at most 30).
    title : str, optional
    legend : bool

    Returns
    -------
    matplotlib Axes

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from boss_tutorial.world.rndf import load_course
    >>> ax = draw_network(load_course("sample"))
    >>> ax.get_aspect()
    1.0
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 7))
    G = net.graph
    if zones:
        draw_zones(net, ax)
    lines = [[w.xy for w in lane.waypoints] for lane in net.lanes.values()]
    ax.add_collection(LineCollection(lines, colors=COLORS["lane"], lw=1.2, zorder=3))
    if exits:
        draw_exits(net, ax)
    all_xy = np.array([d for _, d in G.nodes(data="xy")])
    extent = max(np.ptp(all_xy[:, 0]), np.ptp(all_xy[:, 1]), 1.0)
    if arrows:
        # one arrow about every 5 % of the map along each lane, at a segment's midpoint
        spacing, mids, dirs = 0.05 * extent, [], []
        for lane in net.lanes.values():
            travelled = spacing / 2
            for a, b in zip(lane.waypoints, lane.waypoints[1:]):
                p, q = np.asarray(a.xy), np.asarray(b.xy)
                d = q - p
                length = float(np.hypot(*d))
                travelled += length
                if length > 0 and travelled >= spacing:
                    travelled = 0.0
                    mids.append((p + q) / 2)
                    dirs.append(d / length)
        if mids:
            mids, dirs = np.array(mids), np.array(dirs)
            ax.quiver(mids[:, 0], mids[:, 1], dirs[:, 0], dirs[:, 1], color=COLORS["lane"],
                      angles="xy", scale=60, width=0.003, headwidth=4, headlength=4.5,
                      headaxislength=4, pivot="middle", zorder=4)
    if stops:
        bars = []
        for wid in net.stops:
            lane = net.lanes[G.nodes[wid]["lane"]]
            i = int(wid.split(".")[2]) - 1
            pts = np.array([w.xy for w in lane.waypoints])
            d = pts[i] - pts[i - 1] if i > 0 else pts[min(1, len(pts) - 1)] - pts[0]
            n = np.array([-d[1], d[0]]) / max(np.hypot(*d), 1e-9)
            half = (lane.width_m or 3.66) / 2 * 1.5
            bars.append([pts[i] - half * n, pts[i] + half * n])
        ax.add_collection(LineCollection(bars, colors=COLORS["stop"], lw=2.5, zorder=5))
    if checkpoints:
        ids = sorted(net.checkpoints) if checkpoints is True else list(checkpoints)
        pts = np.array([G.nodes[net.checkpoints[c]]["xy"] for c in ids]).reshape(-1, 2)
        ax.scatter(pts[:, 0], pts[:, 1], marker="*", s=110, c=COLORS["checkpoint"],
                   edgecolors="k", linewidths=0.5, zorder=7)
        labels = ids if label_checkpoints is None and len(ids) <= 30 else \
            list(label_checkpoints or [])
        for c in labels:
            x, y = G.nodes[net.checkpoints[c]]["xy"]
            ax.annotate(str(c), (x, y), xytext=(4, 4), textcoords="offset points",
                        fontsize=8, zorder=8,
                        bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8))
    pad = 0.04 * extent
    ax.set_xlim(all_xy[:, 0].min() - pad, all_xy[:, 0].max() + pad)
    ax.set_ylim(all_xy[:, 1].min() - pad, all_xy[:, 1].max() + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    ax.set_title(title if title is not None else f"RNDF {net.name}")
    if legend:
        handles = [Line2D([], [], color=COLORS["lane"], lw=1.2, label="lane (arrow: direction)"),
                   Line2D([], [], color=COLORS["exit"], lw=0.8, ls=":", label="exit"),
                   Line2D([], [], color=COLORS["stop"], lw=2.5, label="stop line"),
                   Line2D([], [], marker="*", color="w", markerfacecolor=COLORS["checkpoint"],
                          markeredgecolor="k", markersize=11, label="checkpoint")]
        if net.zones:
            handles.append(Patch(facecolor=COLORS["zone"], edgecolor=COLORS["zone_edge"],
                                 label="zone (bars: parking spots)"))
        ax.legend(handles=handles, loc="best", fontsize=8, framealpha=0.9)
    return ax


def draw_exits(net, ax, *, zorder: float = 2, lw: float = 0.8):
    """The exits of a road network (a lane's or zone's exit waypoint to the entry it leads
    to) as thin dotted grey lines."""
    G = net.graph
    segs = [[G.nodes[e.src]["xy"], G.nodes[e.dst]["xy"]] for e in net.exits]
    ax.add_collection(LineCollection(segs, colors=COLORS["exit"], lw=lw, linestyles=":",
                                     zorder=zorder))
    return ax


def draw_zones(net, ax, *, zorder: float = 1):
    """The zones of a road network: perimeters (light green polygons) and parking spots
    (short dark bars), under everything drawn above ``zorder``."""
    for zone in net.zones.values():
        pts = np.array([w.xy for w in zone.perimeter.points])
        ax.add_patch(Polygon(pts, closed=True, facecolor=COLORS["zone"],
                             edgecolor=COLORS["zone_edge"], lw=1.0, zorder=zorder))
        spots = [[s.waypoints[0].xy, s.waypoints[1].xy] for s in zone.spots]
        if spots:
            ax.add_collection(LineCollection(spots, colors=COLORS["spot"], lw=2.5,
                                             zorder=zorder + 1))
    return ax


def draw_values(graph, V: dict, ax=None, *, cmap: str = "viridis_r", scale: int = COST_SCALE,
                unit: str = "s", goal=None, size: float = 14, colorbar: bool = True):
    """Colour every node by its value ``V`` (cost to go); unreachable nodes grey crosses.

    Parameters
    ----------
    graph : networkx.DiGraph
        Nodes carry ``xy``.
    V : dict
        ``node -> integer cost`` (missing = cannot reach the goal).
    scale : int
        Cost units per ``unit`` (the mission planner: ``COST_SCALE`` per second).
    goal : node, optional
        Marked with a large gold star.

    Returns
    -------
    matplotlib Axes
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 7))
    reach = [n for n in graph.nodes if n in V]
    unreach = [n for n in graph.nodes if n not in V]
    if reach:
        pts = np.array([graph.nodes[n]["xy"] for n in reach])
        vals = np.array([V[n] / scale for n in reach])
        sc = ax.scatter(pts[:, 0], pts[:, 1], c=vals, cmap=cmap, s=size, zorder=6,
                        edgecolors="none")
        if colorbar:
            plt.colorbar(sc, ax=ax, shrink=0.7, label=f"V: cost to go ({unit})")
    if unreach:
        pts = np.array([graph.nodes[n]["xy"] for n in unreach])
        ax.scatter(pts[:, 0], pts[:, 1], marker="x", c="#999999", s=size * 0.8, zorder=5,
                   label="cannot reach the goal")
    if goal is not None:
        x, y = graph.nodes[goal]["xy"]
        ax.scatter([x], [y], marker="*", s=320, c=COLORS["checkpoint"], edgecolors="k",
                   zorder=9, label=f"goal {goal}")
    ax.set_aspect("equal")
    return ax


def draw_route(graph, path, ax=None, *, color: str | None = None, lw: float = 3.0,
               label: str = "route", start_marker: bool = True):
    """Highlight a node path; U-turn and lane-change edges are drawn dashed in their colour.

    Returns
    -------
    matplotlib Axes
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 7))
    color = color or COLORS["route"]
    plain, special = [], {"uturn": [], "lane_change": []}
    for a, b in zip(path, path[1:]):
        kind = graph.edges[a, b].get("kind") if graph.has_edge(a, b) else None
        seg = [graph.nodes[a]["xy"], graph.nodes[b]["xy"]]
        (special[kind] if kind in special else plain).append(seg)
    if plain:
        ax.add_collection(LineCollection(plain, colors=color, lw=lw, alpha=0.85, zorder=8,
                                         label=label, capstyle="round"))
    for kind, segs in special.items():
        if segs:
            ax.add_collection(LineCollection(segs, colors=COLORS[kind], lw=lw, linestyles="--",
                                             zorder=9, label=kind.replace("_", "-")))
    if special["uturn"]:  # a U-turn edge is a few metres long: ring it so it shows
        mids = np.array([(np.asarray(a) + np.asarray(b)) / 2 for a, b in special["uturn"]])
        ax.scatter(mids[:, 0], mids[:, 1], s=220, facecolors="none",
                   edgecolors=COLORS["uturn"], linewidths=2.5, zorder=10)
    if start_marker and path:
        x, y = graph.nodes[path[0]]["xy"]
        ax.scatter([x], [y], s=90, c=COLORS["start"], zorder=10, label=f"start {path[0]}")
    return ax


def draw_blocked(graph, edges, ax=None, *, label: str = "blocked edge"):
    """Mark blocked edges by a cross on a red disc at their midpoints.

    Returns
    -------
    matplotlib Axes
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 7))
    edges = list(edges)
    if not edges:
        return ax
    mids = np.array([(_xy(graph, u) + _xy(graph, v)) / 2 for u, v in edges])
    ax.scatter(mids[:, 0], mids[:, 1], s=160, c=COLORS["blocked"], edgecolors="k", zorder=11,
               label=label)
    ax.scatter(mids[:, 0], mids[:, 1], s=60, marker="x", c="k", zorder=12)
    return ax


def zoom(ax, graph, nodes, margin_m: float = 40.0):
    """Set the view to the nodes' bounding box plus ``margin_m`` (equal aspect kept)."""
    pts = np.array([graph.nodes[n]["xy"] for n in nodes])
    (x0, y0), (x1, y1) = pts.min(axis=0) - margin_m, pts.max(axis=0) + margin_m
    half = max(x1 - x0, y1 - y0) / 2
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)
    return ax


def format_seconds(cost, scale: int = COST_SCALE) -> str:
    """A mission cost as seconds for a label; ``∞`` for infinity.

    Examples
    --------
    >>> format_seconds(13860 * 12.5), format_seconds(math.inf)
    ('12.5 s', '∞')
    """
    return "∞" if cost == math.inf else f"{cost / scale:.1f} s"
