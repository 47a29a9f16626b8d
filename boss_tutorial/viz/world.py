"""Drawing the world model: cost maps, obstacles, the vehicle, predicted footprints.

Everything is drawn in world metres (x right, y up; cell rows grow with y, see
:mod:`boss_tutorial.world.inflation`). These functions only draw: they take maps,
obstacles, tracks and predictions computed elsewhere and return the artists they added.
"""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import BoundaryNorm, ListedColormap, LogNorm
from matplotlib.patches import Circle as CirclePatch
from matplotlib.patches import FancyArrow, Patch
from matplotlib.patches import Polygon as PolygonPatch

from ..world.costmap import CostMap
from ..world.inflation import (
    ZONE_NAMES,
    Box,
    Circle,
    Footprint,
    Polygon,
    cell_to_world,
    inflation_zones,
)

#: Colours of the three classes of Boss's map (slides: free, dangerous, lethal).
FREE_COLOR = "#ffffff"
LETHAL_COLOR = "#1a1a1a"
#: Lethal cells that are not obstacles (inscribed, or soon occupied by a moving obstacle).
INFLATED_LETHAL_COLOR = "#8c8c8c"
DANGEROUS_CMAP = "YlOrRd"
#: Colours of the inflation zones, in the order of ``ZONE_*`` (free .. obstacle).
ZONE_COLORS = ("#ffffff", "#fde9b5", "#f59b42", "#c0392b", "#1a1a1a")


def extent(costmap: CostMap) -> tuple:
    """``(left, right, bottom, top)`` of the map in metres, for ``imshow``."""
    x0, y0 = costmap.origin
    r = costmap.resolution
    return (x0, x0 + costmap.width * r, y0, y0 + costmap.height * r)


def _new_axes(ax, figsize=(7, 4)):
    if ax is None:
        _, ax = plt.subplots(figsize=figsize)
    return ax


def _legend_below(ax, handles, ncol=None):
    """A legend under the axes, so it never hides the map."""
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.13),
              ncol=ncol or len(handles), fontsize=8, frameon=False)


def costmap_legend_handles(obstacle_cells: bool = False,
                           lethal_label: str = "inscribed: lethal (inf)") -> list:
    """Legend patches for :func:`draw_costmap`: free, dangerous, lethal (and, when the map
    was drawn with ``obstacle_cells``, the obstacles apart from the other lethal cells).

    Examples
    --------
    >>> [h.get_label() for h in costmap_legend_handles()]
    ['free (1)', 'dangerous (> 1, colour bar)', 'lethal (inf)']
    >>> [h.get_label() for h in costmap_legend_handles(True)][-2:]
    ['inscribed: lethal (inf)', 'obstacle']
    """
    handles = [Patch(facecolor=FREE_COLOR, edgecolor="0.5", label="free (1)"),
               Patch(facecolor=plt.get_cmap(DANGEROUS_CMAP)(0.6), edgecolor="0.5",
                     label="dangerous (> 1, colour bar)")]
    if obstacle_cells:
        handles += [Patch(facecolor=INFLATED_LETHAL_COLOR, edgecolor="0.5", label=lethal_label),
                    Patch(facecolor=LETHAL_COLOR, edgecolor="0.5", label="obstacle")]
    else:
        handles.append(Patch(facecolor=LETHAL_COLOR, edgecolor="0.5", label="lethal (inf)"))
    return handles


def draw_costmap(costmap: CostMap, ax=None, *, legend: bool = True, colorbar: bool = True,
                 title: str | None = None, max_cost: float | None = None,
                 obstacle_cells=None, lethal_label: str = "inscribed: lethal (inf)"):
    """Draw a cost map: free white, dangerous shaded by its multiplier, lethal black.

    Parameters
    ----------
    costmap : CostMap
    ax : matplotlib Axes, optional
    legend : bool
        Add a free / dangerous / lethal legend (the handles are
        :func:`costmap_legend_handles`, to merge with your own).
    colorbar : bool
        Add a colour bar of the dangerous multipliers (log scale).
    max_cost : float, optional
        Top of the colour scale (default: the largest finite cost).
    obstacle_cells : array of bool, optional
        The cells of the obstacles themselves, before inflation (same shape as the map).
        When given, they are drawn black and the other lethal cells (inscribed, or about to
        be occupied by a moving obstacle) grey, so the two are told apart.
    lethal_label : str
        Legend label of those other lethal cells.

    Returns
    -------
    matplotlib Axes

    Raises
    ------
    ValueError
        ``obstacle_cells`` does not have the map's shape.
    """
    cost = costmap.cost
    if obstacle_cells is not None:
        obstacle_cells = np.asarray(obstacle_cells, dtype=bool)
        if obstacle_cells.shape != cost.shape:
            raise ValueError(f"obstacle_cells has shape {obstacle_cells.shape}, "
                             f"the map {cost.shape}")
    ax = _new_axes(ax)
    finite = cost[np.isfinite(cost)]
    top = max_cost if max_cost is not None else (finite.max() if finite.size else 2.0)
    top = max(top, 1.0001)
    ext = extent(costmap)
    # free cells and lethal cells first, then the dangerous ones on top in colour
    base = np.where(np.isinf(cost), 1, 0)
    if obstacle_cells is not None:
        base = np.where(np.isinf(cost) & ~obstacle_cells, 1, np.where(obstacle_cells, 2, 0))
        colours = ListedColormap([FREE_COLOR, INFLATED_LETHAL_COLOR, LETHAL_COLOR])
    else:
        colours = ListedColormap([FREE_COLOR, LETHAL_COLOR])
    ax.imshow(base, origin="lower", extent=ext, interpolation="nearest", cmap=colours,
              vmin=0, vmax=colours.N - 1)
    danger = np.ma.masked_where(~(np.isfinite(cost) & (cost > 1)), cost)
    im = ax.imshow(danger, origin="lower", extent=ext, interpolation="nearest",
                   cmap=DANGEROUS_CMAP, norm=LogNorm(vmin=1.0, vmax=top))
    if colorbar and danger.count():
        cb = ax.figure.colorbar(im, ax=ax, fraction=0.035, pad=0.02)
        ticks = [t for t in (1, 2, 5, 10, 20, 50, 100, 200, 500) if t <= top] + [top]
        cb.set_ticks(sorted(set(ticks)), labels=[f"{t:g}" for t in sorted(set(ticks))])
        cb.minorticks_off()
        cb.set_label("cost multiplier (log scale)")
    if legend:
        _legend_below(ax, costmap_legend_handles(obstacle_cells is not None, lethal_label))
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal")
    if title:
        ax.set_title(title)
    return ax


def draw_zones(distance, r_in: float, r_circ: float, costmap: CostMap, ax=None, *,
               legend: bool = True, title: str | None = None):
    """Draw the inflation zones (obstacle, inscribed, possibly in collision, decaying, free)
    of a distance map on the grid of ``costmap`` (whose costs split decaying from free)."""
    ax = _new_axes(ax)
    zones = inflation_zones(distance, r_in, r_circ, costmap.cost)
    ax.imshow(zones, origin="lower", extent=extent(costmap), interpolation="nearest",
              cmap=ListedColormap(ZONE_COLORS), norm=BoundaryNorm(np.arange(-0.5, 5), 5))
    if legend:
        handles = [Patch(facecolor=c, edgecolor="0.5", label=n)
                   for c, n in zip(ZONE_COLORS[::-1], ZONE_NAMES[::-1])]
        _legend_below(ax, handles, ncol=2)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal")
    if title:
        ax.set_title(title)
    return ax


def draw_obstacles(obstacles, ax=None, *, color="#2e86c1", fill: bool = False, alpha=0.9,
                   label="obstacle"):
    """Outline obstacles (Polygon, Box, Circle) at their true size, over a map (filled
    with ``fill``)."""
    ax = _new_axes(ax)
    first = True
    for ob in obstacles:
        kw = dict(facecolor=color if fill else "none", edgecolor=color, alpha=alpha,
                  lw=1.2, label=label if first else None)
        if isinstance(ob, Box):
            ob = ob.polygon()
        if isinstance(ob, Polygon):
            ax.add_patch(PolygonPatch(ob.vertices, closed=True, **kw))
        elif isinstance(ob, Circle):
            ax.add_patch(CirclePatch(ob.center, ob.radius, **kw))
        else:
            raise TypeError(f"cannot draw {type(ob).__name__}; use Polygon, Box or Circle")
        first = False
    return ax


def draw_footprint(pose, footprint: Footprint | None = None, ax=None, *, color="#27ae60",
                   label="vehicle", circles: bool = False, alpha: float = 0.5):
    """Draw the vehicle footprint at ``pose = (x, y, theta)`` with a heading arrow; with
    ``circles`` also its inscribed and circumscribed circles about the reference point."""
    ax = _new_axes(ax)
    fp = Footprint() if footprint is None else footprint
    x, y, th = pose
    ax.add_patch(PolygonPatch(fp.polygon(pose), closed=True, facecolor=color, edgecolor="k",
                              alpha=alpha, lw=1.2, label=label))
    arrow = 0.4 * fp.length
    ax.add_patch(FancyArrow(x, y, arrow * math.cos(th), arrow * math.sin(th),
                            width=0.08, head_width=0.5, length_includes_head=True, color="k"))
    if circles:
        ax.add_patch(CirclePatch((x, y), fp.r_in, fill=False, ls="--", color="#c0392b",
                                 lw=1.2, label=f"r_in = {fp.r_in:.2f} m"))
        ax.add_patch(CirclePatch((x, y), fp.r_circ, fill=False, ls=":", color="#d35400",
                                 lw=1.5, label=f"r_circ = {fp.r_circ:.2f} m"))
    return ax


def draw_lane(lane, ax=None, *, color="0.45", label="lane centre-line"):
    """Draw a lane centre-line as a dashed line."""
    ax = _new_axes(ax)
    (line,) = ax.plot(lane.points[:, 0], lane.points[:, 1], ls="--", color=color, lw=1.2,
                      label=label)
    return line


def draw_predictions(track, prediction, ax=None, *, color="#8e44ad", every: int = 1,
                     alpha_max: float = 0.7, alpha_min: float = 0.05, label=None):
    """Draw a track's predicted footprints as polygons fading with time (solid now, faint
    at the horizon), plus the path of its centre."""
    ax = _new_axes(ax)
    if every < 1:
        raise ValueError(f"every must be >= 1, got {every!r}")
    poses = prediction.poses()
    n = len(poses)
    ax.plot(poses[:, 0], poses[:, 1], color=color, lw=1, alpha=0.8)
    for k in range(n - 1, -1, -every):  # the latest first, so the current one is on top
        a = alpha_max - (alpha_max - alpha_min) * (k / max(n - 1, 1))
        ax.add_patch(PolygonPatch(track.footprint(poses[k]), closed=True, facecolor=color,
                                  edgecolor=color, alpha=a, lw=0.8,
                                  label=label if k == 0 else None))
    x, y, th = poses[0]
    ax.add_patch(FancyArrow(x, y, 0.4 * track.length * math.cos(th),
                            0.4 * track.length * math.sin(th), width=0.06, head_width=0.4,
                            length_includes_head=True, color="k"))
    return ax


def draw_path(costmap: CostMap, cells, ax=None, *, color="#2471a3", label="path", **kw):
    """Draw a grid path given as ``(x, y)`` cells, through the cell centres (metres)."""
    ax = _new_axes(ax)
    cells = np.asarray(list(cells))
    if cells.size == 0:
        return None
    xs, ys = cell_to_world(costmap, cells[:, 0], cells[:, 1])
    (line,) = ax.plot(xs, ys, color=color, lw=2, label=label, **kw)
    return line
