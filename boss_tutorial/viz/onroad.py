"""Drawing the on-road planner: the road, the candidate fan, the chosen trajectory and its
velocity profile, obstacles and predicted footprints, U-turn legs.

Reads :class:`boss_tutorial.motion.onroad.OnRoadResult` and
:class:`~boss_tutorial.motion.onroad.UTurnResult`; it never plans.
"""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import ListedColormap, Normalize
from matplotlib.lines import Line2D
from matplotlib.patches import Polygon as PolygonPatch
from matplotlib.transforms import offset_copy

from ..motion.onroad import (
    REJ_DYNAMIC,
    REJ_GAP,
    REJ_GOAL,
    REJ_PROFILE,
    REJ_STATIC,
    REJ_TRAJGEN,
    collision_window_s,
)
from ..motion.vehicle import VehicleParams
from ..world.inflation import box_polygon
from .velocity import draw_envelope, draw_profile
from .world import draw_predictions, extent

#: One colour per rejection reason.
REJECTION_COLORS = {REJ_GOAL: "#7f8c8d", REJ_TRAJGEN: "#95a5a6", REJ_STATIC: "#c0392b",
                    REJ_PROFILE: "#e67e22", REJ_DYNAMIC: "#8e44ad", REJ_GAP: "#d35400"}
#: Colour map of the feasible candidates' costs (cheap = dark green).
SCORE_CMAP = "viridis_r"
CHOSEN_COLOR = "#1f4e9c"


def _axes(ax, figsize=(9, 3.6)):
    if ax is None:
        _, ax = plt.subplots(figsize=figsize)
    return ax


def _offset(points: np.ndarray, d: float) -> np.ndarray:
    """The polyline shifted ``d`` metres to its left (vertex normals from neighbours)."""
    tangent = np.gradient(points, axis=0)
    tangent /= np.hypot(tangent[:, 0], tangent[:, 1])[:, None]
    return points + d * np.column_stack([-tangent[:, 1], tangent[:, 0]])


def draw_road(ax, lanes, lane_width_m: float = 4.0, *, shade: bool = True):
    """Lane edges (solid grey), centre-lines (dashed) and the road surface (light grey)."""
    ax = _axes(ax)
    for i, lane in enumerate(lanes):
        pts = lane.points
        left, right = _offset(pts, lane_width_m / 2), _offset(pts, -lane_width_m / 2)
        if shade:
            ax.add_patch(PolygonPatch(np.vstack([left, right[::-1]]), closed=True,
                                      facecolor="0.93", edgecolor="none", zorder=0))
        for edge in (left, right):
            ax.plot(edge[:, 0], edge[:, 1], color="0.35", lw=1.2, zorder=1)
        ax.plot(pts[:, 0], pts[:, 1], ls="--", color="0.55", lw=0.9, zorder=1,
                label="lane centre-line" if i == 0 else None)
    ax.set_aspect("equal")
    return ax


def draw_lethal(ax, costmap, *, color="#1a1a1a"):
    """Lethal cells of a cost map (obstacles, curbs) in ``color``; the rest transparent."""
    lethal = np.isinf(costmap.cost).astype(float)
    ax.imshow(np.ma.masked_where(lethal == 0, lethal), origin="lower", extent=extent(costmap),
              interpolation="nearest", cmap=ListedColormap([color]), vmin=0, vmax=1,
              alpha=0.85, zorder=2)
    return ax


def draw_footprint(ax, pose, vehicle: VehicleParams | None = None, **style):
    """Boss's body at a rear-axle pose."""
    vp = VehicleParams() if vehicle is None else vehicle
    x, y, th = pose
    shift = vp.length_m / 2 - vp.rear_overhang_m
    poly = box_polygon(x + shift * math.cos(th), y + shift * math.sin(th), th, vp.length_m,
                       vp.width_m)
    style.setdefault("facecolor", "#27ae60")
    style.setdefault("edgecolor", "k")
    style.setdefault("alpha", 0.6)
    style.setdefault("zorder", 5)
    ax.add_patch(PolygonPatch(poly, closed=True, **style))


def draw_fan(ax, result, *, color_by: str = "score", rejected: bool = True, colorbar=True):
    """The candidate trajectories: feasible ones coloured by total cost (or all by reason
    with ``color_by="reason"``), rejected ones thin and dashed in their reason's colour.

    Returns
    -------
    list of legend handles
    """
    if color_by not in ("score", "reason"):
        raise ValueError(f"color_by must be 'score' or 'reason', got {color_by!r}")
    feasible = [c for c in result.candidates if c.feasible and c.trajectory is not None]
    costs = [c.total_cost for c in feasible]
    # a span of at least 0.1 keeps equal costs one colour (and the colour bar readable)
    norm = Normalize(min(costs), max(max(costs), min(costs) + 0.1)) if costs else None
    cmap = plt.get_cmap(SCORE_CMAP)
    handles = []
    seen = set()
    for c in result.candidates:
        tr = c.trajectory
        if tr is None:
            continue
        if c.feasible:
            color = cmap(norm(c.total_cost)) if color_by == "score" else "#27ae60"
            ax.plot(tr.x_m, tr.y_m, color=color, lw=1.4, alpha=0.9, zorder=3,
                    ls="-" if c.family == "smooth" else (0, (4, 1.5)))
            if "feasible" not in seen:
                seen.add("feasible")
                handles.append(Line2D([], [], color=cmap(0.2) if color_by == "score"
                                      else "#27ae60", lw=1.4, label="feasible"))
        elif rejected:
            color = REJECTION_COLORS.get(c.rejected, "0.5")
            ax.plot(tr.x_m, tr.y_m, color=color, lw=0.8, ls=":", alpha=0.9, zorder=3)
            if c.rejected not in seen:
                seen.add(c.rejected)
                handles.append(Line2D([], [], color=color, lw=1.0, ls=":",
                                      label=f"rejected: {c.rejected}"))
    if colorbar and color_by == "score" and costs:
        sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
        cax = ax.inset_axes([1.01, 0.0, 0.015, 1.0])  # follows the (equal-aspect) axes box
        cb = ax.figure.colorbar(sm, cax=cax)
        cb.set_label("total cost", fontsize=8)
        cb.ax.tick_params(labelsize=7)
    return handles


def draw_chosen(ax, result, *, every_s: float = 1.0, vehicle: VehicleParams | None = None):
    """The chosen trajectory (bold) and Boss's predicted footprints every ``every_s`` s, up to
    the longest collision window of the result's tracks (``T_safe``, or the horizon for an
    oncoming car)."""
    c = result.chosen
    t_end = max([collision_window_s(tr, result.lane, result.params)
                 for tr, _ in result.predictions], default=result.params.T_safe_s)
    tr = c.trajectory
    ax.plot(tr.x_m, tr.y_m, color=CHOSEN_COLOR, lw=2.8, zorder=6, label=f"chosen: {c.label}")
    if c.poses is not None and c.t_s is not None:
        step = max(1, int(round(every_s / max(c.t_s[1] - c.t_s[0], 1e-9))))
        for k in range(step, len(c.t_s), step):
            if c.t_s[k] > t_end + 1e-9:
                break
            draw_footprint(ax, c.poses[k], vehicle, facecolor=CHOSEN_COLOR, alpha=0.12,
                           edgecolor=CHOSEN_COLOR, zorder=4)
    ax.plot(*c.goal[:2], marker="*", ms=11, color=CHOSEN_COLOR, zorder=7, ls="none")


def draw_onroad(result, costmap=None, ax=None, *, color_by: str = "score", lanes=None,
                title: str | None = None, xlim=None, ylim=None, every_s: float = 1.0):
    """The whole picture of one planning cycle: road, lethal cells, predicted cars, the
    candidate fan, the chosen trajectory with its predicted footprints, the ego car.

    Returns
    -------
    matplotlib Axes
    """
    ax = _axes(ax)
    lanes = [result.lane, *result.adjacent] if lanes is None else lanes
    draw_road(ax, lanes, result.params.lane_width_m)
    if costmap is not None:
        draw_lethal(ax, costmap)
    windows = [collision_window_s(track, result.lane, result.params)
               for track, _ in result.predictions]
    for (track, pred), t_win in zip(result.predictions, windows):
        keep = pred.t <= t_win + 1e-9
        sub = type(pred)(pred.track_id, pred.t[keep], pred.x[keep], pred.y[keep],
                         pred.theta[keep], pred.mode)
        draw_predictions(track, sub, ax, every=max(1, int(round(every_s / result.params.dt_s))),
                         label=f"track {track.id!r} (predicted)")
    handles = draw_fan(ax, result, color_by=color_by)
    draw_chosen(ax, result, every_s=every_s)
    c0 = result.chosen.trajectory
    draw_footprint(ax, (float(c0.x_m[0]), float(c0.y_m[0]), float(c0.theta_rad[0])))
    handles += [Line2D([], [], color=CHOSEN_COLOR, lw=2.8, label="chosen"),
                PolygonPatch([[0, 0]], facecolor="#27ae60", alpha=0.6, label="Boss now")]
    if costmap is not None:
        handles.append(PolygonPatch([[0, 0]], facecolor="#1a1a1a", label="lethal cells"))
    for (track, _), t_win in zip(result.predictions, windows):
        handles.append(PolygonPatch([[0, 0]], facecolor="#8e44ad", alpha=0.5,
                                    label=f"track {track.id!r}, predicted to {t_win:.0f} s"))
    below = offset_copy(ax.transAxes, ax.figure, y=-30, units="points")  # under the x label
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.0),
              bbox_transform=below, ncol=4, fontsize=7, frameon=False)
    if title is None:
        title = (f"{result.status}: chosen {result.chosen.label}; "
                 f"{sum(c.feasible for c in result.candidates)}/{len(result.candidates)} "
                 f"feasible, look-ahead {result.lookahead_m:.1f} m")
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    if xlim is not None:
        ax.set_xlim(*xlim)
    if ylim is not None:
        ax.set_ylim(*ylim)
    return ax


def draw_chosen_profile(result, ax=None, *, title: str | None = None):
    """The chosen trajectory's speed envelope and the profile used (the fastest safe one,
    or the SLOW-pass fallback drawn over it)."""
    ax = _axes(ax, (6, 3))
    c = result.chosen
    choice = c.profile_choice
    if choice is not None:
        top = draw_envelope(ax, choice.envelope,
                            ceiling=max(result.limits.v_max_mps * 1.2,
                                        c.profile.v_peak_mps * 1.1, 1.0))
        if c.profile is not choice.profile:
            draw_profile(ax, choice.profile, choice.envelope.s_m, color="0.6", lw=1.2,
                         ls="--", label=f"fastest ({choice.profile.kind})")
        ax.set_ylim(0, top)
    draw_profile(ax, c.profile, color=CHOSEN_COLOR, lw=2.5,
                 label=f"used: {c.profile.kind.replace('_', ' ')} ({c.profile_note})")
    ax.set_xlabel("s along the trajectory [m]")
    ax.set_ylabel("v [m/s]")
    if title is None:
        bound = choice.bound_by if choice is not None else c.profile_note
        title = f"velocity profile of the chosen trajectory; bound by {bound}"
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="lower left", framealpha=0.85)
    return ax


def plot_plan(result, costmap=None, *, figsize=(9.5, 6.4), color_by: str = "score",
              xlim=None, ylim=None, title=None):
    """Two panels, the map above the profile: :func:`draw_onroad` and
    :func:`draw_chosen_profile`. Returns the figure."""
    fig, (a, b) = plt.subplots(2, 1, figsize=figsize, gridspec_kw={"height_ratios": [1.5, 1]})
    draw_onroad(result, costmap, a, color_by=color_by, xlim=xlim, ylim=ylim, title=title)
    draw_chosen_profile(result, b)
    fig.tight_layout()
    return fig


def draw_uturn(uturn, costmap, lanes, ax=None, *, lane_width_m: float = 4.5,
               every_m: float = 2.0, title: str | None = None):
    """The legs of a U-turn (forward solid blue, reverse dashed orange) with footprints."""
    ax = _axes(ax, (7, 4))
    draw_road(ax, lanes, lane_width_m)
    draw_lethal(ax, costmap)
    for i, leg in enumerate(uturn.legs):
        tr = leg.trajectory
        fwd = leg.direction > 0
        color = "tab:blue" if fwd else "tab:orange"
        ax.plot(tr.x_m, tr.y_m, color=color, lw=2.0, ls="-" if fwd else "--", zorder=6,
                label=None)
        n = max(2, int(tr.length_m / every_m) + 1)
        for s in np.linspace(0.0, tr.length_m, n)[1:]:
            pose = (np.interp(s, tr.s_m, tr.x_m), np.interp(s, tr.s_m, tr.y_m),
                    np.interp(s, tr.s_m, tr.theta_rad))
            draw_footprint(ax, pose, facecolor=color, alpha=0.12, edgecolor=color, zorder=4)
        x, y, _ = tr.end_pose
        ax.annotate(str(i + 1), (x, y), fontsize=9, fontweight="bold", color=color, zorder=8)
    if uturn.legs:
        draw_footprint(ax, uturn.legs[0].start)
    ax.legend(handles=[Line2D([], [], color="tab:blue", lw=2, label="forward leg"),
                       Line2D([], [], color="tab:orange", lw=2, ls="--", label="reverse leg"),
                       PolygonPatch([[0, 0]], facecolor="#27ae60", alpha=0.6, label="start"),
                       PolygonPatch([[0, 0]], facecolor="#1a1a1a", label="curb / obstacle")],
              loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=4, fontsize=7,
              bbox_transform=offset_copy(ax.transAxes, ax.figure, y=-30, units="points"),
              frameon=False)
    ax.set_title(title or f"U-turn: {uturn.status}, {uturn.reason}, "
                 f"{uturn.length_m:.1f} m driven", fontsize=9)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal")
    return ax
