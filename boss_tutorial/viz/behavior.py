"""Drawing the behavioral executive: its state machine, a four-way stop, precedence, recovery.

Everything here reads results (the transition table, :class:`FourWayRun` frames, recovery
actions, merge checks) and draws them; nothing here plans or decides.
"""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
from matplotlib.animation import FuncAnimation
from matplotlib.patches import FancyBboxPatch, Polygon, Rectangle

from ..behavior.executive import TRANSITIONS, State
from ..behavior.four_way import APPROACHES, FourWayStop
from ..behavior.lane_change import gap_margins, required_gap

#: Box centres of the state diagram (hand placed so that arrows stay readable).
STATE_POS = {
    State.LANE_KEEP: (0.0, 0.0),
    State.DISTANCE_KEEP: (-3.4, 1.3),
    State.LANE_CHANGE: (-3.4, -1.3),
    State.PASS: (-6.8, 1.3),
    State.U_TURN: (-6.8, -1.3),
    State.APPROACH: (3.8, 1.8),
    State.STOP: (7.2, 1.8),
    State.WAIT_PRECEDENCE: (10.6, 1.8),
    State.WAIT_CLEAR: (10.6, 0.2),
    State.PROCEED: (7.2, 0.2),
    State.ZONE_NAVIGATE: (3.8, -1.8),
    State.PARK: (7.2, -1.8),
    State.UNPARK: (10.6, -1.8),
    State.ZONE_EXIT: (7.2, -3.3),
    State.ERROR_RECOVERY: (-3.4, -3.4),
}
CONTEXT_COLOR = {"ROAD": "#dbe9f6", "INTERSECTION": "#fde6c8", "ZONE": "#dcefd9",
                 "U_TURN": "#dbe9f6", "ERROR_RECOVERY": "#f6d5d5"}
#: the coloured panels of the diagram: (x0, y0, x1, y1)
PANELS = {"ROAD": (-8.5, -2.2, 1.6, 2.3), "INTERSECTION": (2.1, -0.5, 12.3, 2.7),
          "ZONE": (2.1, -4.1, 12.3, -1.1)}
_BOX_W, _BOX_H = 3.0, 0.75
_ROAD = {State.LANE_KEEP, State.DISTANCE_KEEP, State.LANE_CHANGE, State.PASS}


def _label(state: State) -> str:
    return state.value.split(".")[-1].replace("_", " ")


def _arrow(ax, p0, p1, lit=False, rad=0.12, shrink=16, style="-|>", ls="-"):
    ax.annotate("", xy=p1, xytext=p0,
                arrowprops=dict(arrowstyle=style, lw=1.8 if lit else 0.8, ls=ls,
                                color="firebrick" if lit else "0.55", shrinkA=shrink,
                                shrinkB=shrink, connectionstyle=f"arc3,rad={rad}"),
                zorder=3 if lit else 1)


def draw_state_machine(current: State | None = None, ax=None, visited=(),
                       title: str | None = None):
    """Draw the executive's states and transitions (:data:`TRANSITIONS`), ``current`` lit.

    To keep the picture readable, two families of arrows are summarised: entering
    ERROR RECOVERY (possible from every state that moves) is drawn once per panel, and
    leaving ROAD for an intersection, a zone or a U-turn (possible from every ROAD state)
    is drawn from LANE KEEP. The lit state's own outgoing transitions are always drawn
    exactly, in red.

    Parameters
    ----------
    current : State, optional
        Lit in red, with its outgoing transitions drawn in red.
    ax : matplotlib Axes, optional
    visited : iterable of State
        States drawn with a bold outline (e.g. those an episode went through).
    title : str, optional

    Returns
    -------
    matplotlib Axes

    Examples
    --------
    >>> ax = draw_state_machine(State.STOP)
    >>> ax.get_title()
    'behavioral executive, current state: INTERSECTION.STOP'
    >>> plt.close(ax.figure)
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(11, 5.2))
    visited = set(visited)
    for ctx, (x0, y0, x1, y1) in PANELS.items():
        ax.add_patch(FancyBboxPatch((x0, y0), x1 - x0, y1 - y0,
                                    boxstyle="round,pad=0.05,rounding_size=0.3",
                                    fc=CONTEXT_COLOR[ctx], ec="none", alpha=0.55, zorder=0))
        # ZONE's top-left corner is where the arrows from ROAD come in: label it below
        ax.text(x0 + 0.15, y0 + 0.12 if ctx == "ZONE" else y1 - 0.12, ctx, fontsize=8,
                fontweight="bold", va="bottom" if ctx == "ZONE" else "top", color="0.35")
    er = STATE_POS[State.ERROR_RECOVERY]
    for src, dsts in TRANSITIONS.items():
        for dst in dsts:
            if src == current:
                continue                       # drawn exactly, below
            if State.ERROR_RECOVERY in (src, dst):
                continue                       # summarised
            if src in _ROAD and src != State.LANE_KEEP and dst not in _ROAD:
                continue                       # summarised: drawn from LANE_KEEP
            _arrow(ax, STATE_POS[src], STATE_POS[dst])
    # summaries: into ERROR_RECOVERY from each panel, and back ("resume") to the ROAD
    # panel; the labels sit in the empty strip under the panels, clear of every arrow
    for p0 in ((-3.4, -2.2), (2.1, -0.4), (2.1, -3.4)):
        _arrow(ax, p0, er, rad=0.0, shrink=2, ls="--")
    ax.text(-0.25, -3.55, "BLOCKED or no progress\n(from any state that moves)", fontsize=7,
            color="0.35", ha="center", va="top")
    _arrow(ax, (er[0] - _BOX_W / 2, er[1]), (-6.8, -2.2), rad=-0.3, shrink=2)
    ax.text(-6.9, -3.55, "10 m of progress: back to\nthe state it left", fontsize=7,
            color="0.35", ha="center", va="top")
    if current is not None:
        # out of ERROR RECOVERY the arrows bow upwards, clear of the labels under the panels
        rad = -0.12 if current == State.ERROR_RECOVERY else 0.12
        for dst in TRANSITIONS[current]:
            _arrow(ax, STATE_POS[current], STATE_POS[dst], lit=True, rad=rad)
    for state, (x, y) in STATE_POS.items():
        is_cur = state == current
        fc = "firebrick" if is_cur else CONTEXT_COLOR[state.context]
        ax.add_patch(FancyBboxPatch((x - _BOX_W / 2, y - _BOX_H / 2), _BOX_W, _BOX_H,
                                    boxstyle="round,pad=0.02,rounding_size=0.15", fc=fc,
                                    ec="black", lw=2.2 if state in visited or is_cur
                                    else 0.8, zorder=4))
        ax.text(x, y, _label(state), ha="center", va="center", fontsize=7.5,
                color="white" if is_cur else "black", zorder=5,
                fontweight="bold" if is_cur else "normal")
    ax.set_xlim(-8.7, 12.5)
    ax.set_ylim(-4.3, 2.9)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title(title or (f"behavioral executive, current state: {current.value}"
                           if current is not None else "behavioral executive"))
    return ax


def _car_patch(x, y, heading, length, width, **kw):
    c, s = math.cos(heading), math.sin(heading)
    pts = []
    for dx, dy in ((-length / 2, -width / 2), (length / 2, -width / 2),
                   (length / 2, width / 2), (-length / 2, width / 2)):
        pts.append((x + c * dx - s * dy, y + s * dx + c * dy))
    return Polygon(pts, closed=True, **kw)


def draw_four_way(frame, geo: FourWayStop | None = None, ax=None, extent: float = 16.0):
    """Top view of the four-way stop at one :class:`FourWayFrame`.

    Stop-line polygons are shaded red when they are ahead of Boss, orange when occupied
    by a later arrival, and left empty otherwise; Boss is blue.

    Returns
    -------
    matplotlib Axes

    Examples
    --------
    >>> from boss_tutorial.behavior.four_way import ScriptedCar, simulate_four_way
    >>> run = simulate_four_way([ScriptedCar("N", 0.0, 4.0)], boss_arrive=1.0, t_end=9.0)
    >>> ax = draw_four_way(run.frames[30])
    >>> four_way_title(run.frames[30])
    't =  3.0 s: Boss waits for N (quiet 1.1 s)'
    >>> plt.close(ax.figure)
    """
    geo = geo or FourWayStop()
    if ax is None:
        _, ax = plt.subplots(figsize=(5, 5))
    w = geo.lane_width
    ax.add_patch(Rectangle((-extent, -w), 2 * extent, 2 * w, fc="0.82", ec="none"))
    ax.add_patch(Rectangle((-w, -extent), 2 * w, 2 * extent, fc="0.82", ec="none"))
    ax.add_patch(Polygon(geo.intersection(), closed=True, fc="0.75", ec="0.4", lw=0.8))
    for a, b in (((-extent, 0), (-w, 0)), ((w, 0), (extent, 0)), ((0, -extent), (0, -w)),
                 ((0, w), (0, extent))):                      # centre lines
        ax.plot([a[0], b[0]], [a[1], b[1]], color="gold", lw=1, ls="--")
    decision = frame.decision
    ahead = set(decision.ahead) if decision is not None else set()
    for a in APPROACHES:
        if a == "S":
            fc = "none"
        elif a in ahead:
            fc = (0.85, 0.2, 0.2, 0.45)
        elif a in frame.occupied:
            fc = (1.0, 0.6, 0.1, 0.45)
        else:
            fc = "none"
        ax.add_patch(Polygon(geo.polygon(a), closed=True, fc=fc, ec="0.3", lw=0.8,
                             ls="--"))
        (x0, y0), (x1, y1) = geo.stop_line(a)
        ax.plot([x0, x1], [y0, y1], color="white", lw=3)
        x, y, _ = geo.pose(a, -geo.polygon_length - 3.0)
        ax.text(x, y, a, ha="center", va="center", fontsize=9, fontweight="bold")
    for _approach, x, y, th, tid, is_boss in frame.cars:
        if max(abs(x), abs(y)) > extent + geo.car_length:
            continue
        ax.add_patch(_car_patch(x, y, th, geo.car_length, geo.car_width,
                                fc="royalblue" if is_boss else "0.35", ec="black", lw=0.8,
                                zorder=4))
        ax.text(x, y, "Boss" if is_boss else str(tid), ha="center", va="center",
                fontsize=6.5, color="white", zorder=5, rotation=math.degrees(th) % 180,
                rotation_mode="anchor")
    ax.set_xlim(-extent, extent)
    ax.set_ylim(-extent, extent)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    return ax


def four_way_title(frame) -> str:
    """'t = 4.2 s: ...' with who has precedence, for titles."""
    d = frame.decision
    if frame.boss_state == "approach":
        who = "Boss approaching"
    elif d is None:
        who = "Boss stopping"
    elif frame.boss_state == "go":
        who = "Boss has precedence: go"
    elif d.ahead:
        who = "Boss waits for " + ", ".join(d.ahead) + f" (quiet {d.since_motion:.1f} s)"
    else:
        who = f"waiting for the intersection to clear (quiet {d.since_motion:.1f} s)"
    return f"t = {frame.time:4.1f} s: {who}"


def animate_four_way(run, geo: FourWayStop | None = None, max_frames: int = 60,
                     figsize=(4.6, 4.8)):
    """A FuncAnimation of a :class:`FourWayRun` with at most ``max_frames`` frames.

    Returns
    -------
    (Figure, FuncAnimation)
        Close the figure after building the HTML, so no static duplicate is shown.
    """
    geo = geo or FourWayStop()
    frames = run.frames
    step = max(1, math.ceil(len(frames) / max_frames))
    picked = frames[::step][:max_frames]
    fig, ax = plt.subplots(figsize=figsize)

    def update(k):
        ax.clear()
        draw_four_way(picked[k], geo, ax)
        ax.set_title(four_way_title(picked[k]), fontsize=8.5)
        return []

    anim = FuncAnimation(fig, update, frames=len(picked), interval=200, blit=False)
    return fig, anim


def draw_precedence_timeline(run, ax=None, timeout: float = 10.0):
    """Occupancy of each stop line over time, Boss's stop and go, and the 10 s window.

    Returns
    -------
    matplotlib Axes
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(8, 2.8))
    times = [f.time for f in run.frames]
    dt = times[1] - times[0] if len(times) > 1 else 0.1
    rows = [a for a in APPROACHES if a != "S"]
    for r, line in enumerate(rows):
        for f in run.frames:
            if line in f.occupied:
                before = not math.isnan(run.boss_stop) and f.occupied[line] <= run.boss_stop
                ax.add_patch(Rectangle((f.time, r - 0.3), dt, 0.6, lw=0,
                                       fc="firebrick" if before else "darkorange"))
    r_boss = len(rows)
    for f in run.frames:
        color = {"approach": "lightsteelblue", "stopped": "royalblue",
                 "go": "seagreen"}[f.boss_state]
        ax.add_patch(Rectangle((f.time, r_boss - 0.3), dt, 0.6, lw=0, fc=color))
    if not math.isnan(run.boss_stop):
        ax.axvline(run.boss_stop, color="royalblue", ls=":", lw=1)
        ax.text(run.boss_stop, r_boss + 0.45, "Boss stops", fontsize=7, color="royalblue",
                ha="center", va="bottom")
    if not math.isnan(run.boss_go):
        ax.axvline(run.boss_go, color="seagreen", ls="--", lw=1.2)
        ax.text(run.boss_go, r_boss + 0.45, "Boss goes: " + run.go_reason.split(":")[0],
                fontsize=7, color="seagreen", ha="center", va="bottom")
        d = next((f.decision for f in run.frames if f.time == run.boss_go), None)
        if d is not None and d.reason.startswith("10 s"):
            t0 = run.boss_go - d.since_motion
            ax.axvspan(t0, t0 + timeout, color="0.5", alpha=0.12, lw=0)
            ax.text(t0 + 0.1, -0.75, f"{timeout:.0f} s window from the last motion",
                    fontsize=7, color="0.3", va="center")
    ax.set_yticks(range(len(rows) + 1), [f"line {r}" for r in rows] + ["Boss (S)"])
    ax.set_ylim(-1.1, r_boss + 1.1)
    ax.set_xlim(times[0], times[-1] + dt)
    ax.set_xlabel("time [s]")
    ax.plot([], [], color="firebrick", lw=6, label="occupied before Boss stopped")
    ax.plot([], [], color="darkorange", lw=6, label="occupied later")
    ax.plot([], [], color="royalblue", lw=6, label="Boss waiting")
    ax.plot([], [], color="seagreen", lw=6, label="Boss going")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    return ax


def draw_recovery_episode(actions, success_at: int | None = None, ax=None):
    """Level of each attempt of an error-recovery episode, named, with a final success.

    Parameters
    ----------
    actions : list of RecoveryAction
        In order (e.g. ``ErrorRecovery.history``).
    success_at : int, optional
        Attempt number after which progress ended the episode.
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(8, 3))
    xs = [a.attempt for a in actions]
    ys = [a.level for a in actions]
    ax.step(xs, ys, where="mid", color="0.6", lw=1)
    for a in actions:
        c = "firebrick" if a.spec.report_blockage else (
            "darkorange" if a.spec.planner == "lattice" else "steelblue")
        ax.scatter([a.attempt], [a.level], color=c, zorder=3, s=40)
        ax.text(a.attempt, a.level + 0.35, a.spec.name, ha="center", fontsize=7,
                rotation=30)
    if success_at is not None:
        ax.scatter([success_at + 1], [0], marker="*", s=160, color="seagreen", zorder=3)
        ax.text(success_at + 1, 0.45, "progress: reset", ha="center", fontsize=7,
                color="seagreen")
    ax.scatter([], [], color="steelblue", label="on-road planner")
    ax.scatter([], [], color="darkorange", label="lattice planner")
    ax.scatter([], [], color="firebrick", label="lattice + blockage report")
    ax.set_xlabel("attempt")
    ax.set_ylabel("recovery level")
    top = max(ys + [1])
    ax.set_ylim(-0.5, top + 1.6)
    ax.set_xlim(0.3, max(xs + [1]) + 1.7)
    ax.legend(fontsize=7, loc="upper left", frameon=False)
    return ax


def draw_lane_change(s_e, v_e, check, params=None, ax=None, extent=(-45.0, 55.0)):
    """Boss beside the target lane, the cars of its slot and the gaps they require.

    The shaded bands are the required gaps (front: Boss must stop short of it; rear: the
    rear car must stay behind it); a band is green when the actual gap is large enough.
    """
    from ..behavior.lane_change import LaneChangeParams

    p = params or LaneChangeParams()
    if ax is None:
        _, ax = plt.subplots(figsize=(10, 2.0))
    lane_w = 3.6
    ax.add_patch(Rectangle((extent[0], 0), extent[1] - extent[0], lane_w, fc="0.85"))
    ax.add_patch(Rectangle((extent[0], -lane_w), extent[1] - extent[0], lane_w, fc="0.9"))
    ax.axhline(0.0, color="white", ls="--", lw=1.5)
    front, rear = check.front, check.rear
    fm, rm = gap_margins(s_e, v_e, front, rear, p)
    if front is not None:
        need = required_gap(v_e, front.v, p.a_brake, p.d_min, p.T_h)
        x0 = s_e + p.car_length / 2
        ax.add_patch(Rectangle((x0, 0.2), need, lane_w - 0.4, lw=0, alpha=0.35,
                               fc="seagreen" if fm >= 0 else "firebrick"))
        ax.text(x0 + need / 2, lane_w + 0.3, f"front needs {need:.1f} m", ha="center",
                fontsize=7)
    if rear is not None:
        need = required_gap(rear.v, v_e, p.a_rear, p.d_min, p.T_h)
        x1 = s_e - p.car_length / 2
        ax.add_patch(Rectangle((x1 - need, 0.2), need, lane_w - 0.4, lw=0, alpha=0.35,
                               fc="seagreen" if rm >= 0 else "firebrick"))
        ax.text(x1 - need / 2, lane_w + 0.3, f"rear needs {need:.1f} m", ha="center",
                fontsize=7)
    for tr in [t for t in (front, rear) if t is not None]:
        ax.add_patch(_car_patch(tr.s, lane_w / 2, 0.0, tr.length, 2.0, fc="0.35",
                                ec="black", zorder=3))
        ax.text(tr.s, -0.3, f"{tr.v:.0f} m/s", fontsize=7, ha="center", va="top",
                zorder=4)
    ax.add_patch(_car_patch(s_e, -lane_w / 2, 0.0, p.car_length, 2.0, fc="royalblue",
                            ec="black", zorder=3))
    ax.text(s_e, -lane_w - 0.2, f"Boss {v_e:.0f} m/s", fontsize=7, ha="center", va="top",
            zorder=4)
    ax.set_xlim(*extent)
    ax.set_ylim(-lane_w - 2.2, lane_w + 1.5)
    ax.set_aspect("equal")
    ax.set_yticks([])
    ax.set_xlabel("station along the lane [m]")
    ax.set_title(f"merge check: {check.reason} (front margin {check.front_margin:.1f} m, "
                 f"rear margin {check.rear_margin:.1f} m)", fontsize=9)
    return ax
