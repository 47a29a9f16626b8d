"""Replaying a whole mission of the stack (:mod:`boss_tutorial.sim.stack`): it reads the
log of a :class:`~boss_tutorial.sim.record.StackRun`, it never plans.

* :func:`key_events` / :func:`events_table` - the run's events that tell the story
  (checkpoints, blockages, U-turns, stops, lane changes, recovery, collisions);
* :func:`lead_gaps` - the true bumper-to-bumper gap to the car ahead, per cycle;
* :func:`draw_mission_map` - the road network with the mission's checkpoints numbered in
  order, the driven trace coloured by behavior context or speed, blockages and U-turns;
* :func:`draw_state_timeline` - the executive's state against time, checkpoints marked;
* :func:`hardest_minute` - the 60 s window with the most happening, and
  :func:`animate_minute` - that window as an animation (:func:`draw_replay_frame` per frame).

Drawing one cycle is :func:`boss_tutorial.viz.stack.draw_cycle`'s job; this module adds what
a whole mission needs around it. When each checkpoint was reached is the run's own record:
``StackRun.checkpoint_times()`` and ``StackRun.checkpoint_table()``.

Examples
--------
>>> import matplotlib; matplotlib.use("Agg")
>>> from boss_tutorial.sim.stack import blocked_road_scenario, run_stack
>>> run = run_stack(blocked_road_scenario(), t_max=2.0)
>>> ax = draw_state_timeline(run)
>>> print(events_table(run))
   0.0 s  start on lane 1.1, route through 3 checkpoint(s)
   1.0 s  world model: an obstacle seen for 1 s blocks lane 1.1 (free 0.9 m < 2.5 m); blockage...
   1.0 s  world model: an obstacle seen for 1 s blocks lane 1.2 (free 0.5 m < 2.5 m); blockage...
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.patches import Polygon as PolygonPatch
from matplotlib.patches import Rectangle

from ..behavior.executive import State
from ..motion.vehicle import VehicleParams
from ..sim.stack import StackParams
from .animate import make_animation
from .roads import COLORS, draw_blocked, draw_exits, draw_network, draw_zones
from .stack import CONTEXT_COLORS, STATE_ORDER, draw_cycle

#: Events of the log that tell a mission's story (substrings; the rest is detail).
KEY_EVENTS = ("start on lane", "checkpoint", "mission complete", "world model", "blockage",
              "entered lane", "now in lane", "zone ", "script:",
              "-> U_TURN", "U_TURN ->", "-> INTERSECTION.STOP",
              "-> INTERSECTION.PROCEED", "-> ERROR_RECOVERY", "ERROR_RECOVERY ->",
              "-> ROAD.LANE_CHANGE", "-> ROAD.PASS", "-> ROAD.DISTANCE_KEEP", "-> ZONE",
              "COLLISION", "stopped:")

_TRANSITION = re.compile(r"behavior: \S+ -> \S+ \(")
_REPORTED = re.compile(r"blockage reported on (.+)$")
_RECOVERY_REPORT = re.compile(r"error recovery reported a blockage on (\S+)->(\S+)"
                              r"(?: \(.*\))?$")


# --------------------------------------------------------------------------- tables
def key_events(run, keep=KEY_EVENTS) -> list:
    """The ``(time, event)`` pairs of the run whose text contains one of ``keep``.

    The default keeps the story of a mission (:data:`KEY_EVENTS`) and leaves out the
    routine transitions (an intersection's approach, a wait that ends at once).
    """
    if isinstance(keep, str):
        raise TypeError(f"keep must be a sequence of strings, not the string {keep!r}")
    return [(t, e) for t, e in run.events if any(k in e for k in keep)]


def events_table(run, keep=KEY_EVENTS, width: int = 100) -> str:
    """:func:`key_events` as a fixed-width table, each event cut to ``width`` characters.

    ``keep=()`` keeps every event (as ``StackRun.events_table`` does, uncut there).
    """
    if not (isinstance(width, int) and width >= 20):
        raise ValueError(f"width must be an integer >= 20, got {width!r}")
    rows = run.events if len(keep) == 0 else key_events(run, keep)
    return "\n".join(f"{t:6.1f} s  {e if len(e) <= width else e[:width - 3] + '...'}"
                     for t, e in rows)


def reported_blockages(run) -> list:
    """The road edges ``(u, v)`` reported blocked during the run, in order, once each."""
    out = []
    for _, e in run.events:
        m, r = _REPORTED.search(e), _RECOVERY_REPORT.search(e)
        pairs = [p.split("->") for p in m.group(1).split(", ")] if m else []
        pairs += [[r.group(1), r.group(2)]] if r else []
        out += [tuple(p) for p in pairs if len(p) == 2 and tuple(p) not in out]
    return out


def lead_gaps(run, vehicle: VehicleParams | None = None) -> np.ndarray:
    """The true bumper-to-bumper gap (m) from Boss to the nearest car ahead, per cycle.

    Measured on the scripted cars' true poses (``true_tracks``, which no layer reads with
    the tracker). For a car that drives along lanes (``scenario.lane_cars``) the gap is
    along its own path (so curves count right): the car is ahead when Boss's front bumper
    lies within half a lane width of that path, heading along it (within 45 deg), behind
    the car's centre; the gap is the difference of stations less half the car's length.
    Any other car counts when it lies ahead within half a lane width of Boss's heading
    line, heading the same way. NaN where no car is ahead.

    Examples
    --------
    >>> from boss_tutorial.sim.stack import lead_car_scenario, run_stack
    >>> gaps = lead_gaps(run_stack(lead_car_scenario(), t_max=1.0))
    >>> gaps.shape, round(float(gaps[0]), 1)   # 25 m centre to rear axle - 4.1 - 2.4
    ((2,), 18.5)
    """
    vp = vehicle or VehicleParams()
    front = vp.length_m - vp.rear_overhang_m
    half = run.scenario.lane_width_m / 2
    net = run.scenario.network
    paths = {car.track_id: car.path(net) for car in run.scenario.lane_cars}
    out = np.full(len(run.log), np.nan)

    def wrap(a):
        return (a + math.pi) % (2 * math.pi) - math.pi

    for i, r in enumerate(run.log):
        x, y, th = r.ego[:3]
        c, s = math.cos(th), math.sin(th)
        fx, fy = x + front * c, y + front * s
        for tr in r.true_tracks:
            path = paths.get(tr.id)
            if path is not None:
                s_f, d_f = path.project(fx, fy)
                s_c, _ = path.project(tr.pose[0], tr.pose[1])
                ahead = abs(d_f) < half and abs(wrap(th - float(path.heading_at(s_f)))) \
                    < math.pi / 4 and s_c > s_f
                gap = s_c - s_f - tr.length / 2
            else:
                dx, dy = tr.pose[0] - fx, tr.pose[1] - fy
                along, across = dx * c + dy * s, -dx * s + dy * c
                ahead = along > 0 and abs(across) < half and \
                    abs(wrap(tr.pose[2] - th)) < math.pi / 4
                gap = along - tr.length / 2
            if ahead and not gap >= out[i]:
                out[i] = gap
    return out


# --------------------------------------------------------------------------- the map
def _trace(run):
    return np.array([r.ego[:2] for r in run.log]).reshape(-1, 2)


def uturn_starts(run) -> list:
    """Indices of the cycles in which the executive entered ``U_TURN``."""
    s = [r.state for r in run.log]
    return [i for i in range(len(s)) if s[i] == State.U_TURN.value
            and (i == 0 or s[i - 1] != State.U_TURN.value)]


def draw_mission_map(run, ax=None, *, color_by: str = "state", title: str | None = None,
                     legend: bool = True, margin_m: float | None = None):
    """The road network and the run on it.

    All lanes of the RNDF (arrows: direction), the zones' perimeters and parking spots,
    the stop lines, the mission's checkpoints numbered in mission order (gold: reached;
    white: not), the static obstacles, the driven trace coloured by the executive's
    context or by speed, the edges reported blocked and where each U-turn began.

    Parameters
    ----------
    run : StackRun
    ax : Axes, optional
    color_by : {"state", "speed"}
    title : str, optional
    legend : bool
    margin_m : float, optional
        Zoom to the mission (the trace and the checkpoints) plus this margin (m); by
        default the whole network is shown.

    Returns
    -------
    matplotlib Axes

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from boss_tutorial.sim.stack import blocked_road_scenario, run_stack
    >>> ax = draw_mission_map(run_stack(blocked_road_scenario(), t_max=2.0), color_by="speed")
    >>> [t.get_text() for t in ax.texts]
    ['1', '2', '3']
    """
    if color_by not in ("state", "speed"):
        raise ValueError(f"color_by must be 'state' or 'speed', got {color_by!r}")
    if margin_m is not None and not (isinstance(margin_m, (int, float)) and margin_m >= 0):
        raise ValueError(f"margin_m must be a distance >= 0 m, got {margin_m!r}")
    if ax is None:
        _, ax = plt.subplots(figsize=(8.0, 8.0))
    sc = run.scenario
    net = sc.network
    draw_network(net, ax, checkpoints=False, legend=False,
                 title=title if title is not None else f"{sc.name}: the mission driven")
    for ob in sc.obstacles:
        ax.add_patch(PolygonPatch(ob.polygon().vertices, closed=True, facecolor="#1a1a1a",
                                  edgecolor="k", zorder=6))
    xy = _trace(run)
    handles = []
    if len(xy) > 1:
        segs = np.stack([xy[:-1], xy[1:]], axis=1)
        if color_by == "speed":
            v = np.array([r.ego[4] for r in run.log[:-1]])
            lc = LineCollection(segs, cmap="viridis", lw=3.0, zorder=8, capstyle="round")
            lc.set_array(v)
            ax.add_collection(lc)
            plt.colorbar(lc, ax=ax, shrink=0.6, label="Boss's speed (m/s)")
        else:
            ctx = [State(r.state).context for r in run.log[:-1]]
            lc = LineCollection(segs, colors=[CONTEXT_COLORS[c] for c in ctx], lw=3.0,
                                zorder=8, capstyle="round")
            ax.add_collection(lc)
            handles += [Line2D([], [], color=CONTEXT_COLORS[c], lw=3, label=f"Boss: {c}")
                        for c in CONTEXT_COLORS if c in ctx]
    if len(xy):
        ax.scatter(*xy[0], s=70, c=COLORS["start"], zorder=9)
        handles.append(Line2D([], [], marker="o", color="w", markerfacecolor=COLORS["start"],
                              markersize=8, label="start"))
    # checkpoints in mission order; one waypoint listed twice gets both numbers
    G = net.graph
    labels: dict = {}
    reached = {}
    for order, (_, wp, t) in enumerate(run.checkpoint_times(), start=1):
        labels.setdefault(wp, []).append(str(order))
        reached[wp] = reached.get(wp, True) and t is not None
    for wp, orders in labels.items():
        x, y = G.nodes[wp]["xy"]
        ax.scatter([x], [y], marker="*", s=150, zorder=10, edgecolors="k", linewidths=0.6,
                   c=COLORS["checkpoint"] if reached[wp] else "white")
        ax.annotate(",".join(orders), (x, y), xytext=(5, 5), textcoords="offset points",
                    fontsize=8, zorder=11, fontweight="bold",
                    bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.85))
    handles += [Line2D([], [], marker="*", color="w", markerfacecolor=COLORS["checkpoint"],
                       markeredgecolor="k", markersize=12,
                       label="checkpoint (mission order; white: not reached)")]
    blocked = [e for e in reported_blockages(run) if run.planner.graph.has_edge(*e)]
    if blocked:
        draw_blocked(run.planner.graph, blocked, ax)
        handles.append(Line2D([], [], marker="X", color="w", markerfacecolor=COLORS["blocked"],
                              markeredgecolor="k", markersize=10, label="reported blocked"))
    starts = uturn_starts(run)
    if starts:
        pts = xy[starts]
        ax.scatter(pts[:, 0], pts[:, 1], s=260, facecolors="none", linewidths=2.5, zorder=12,
                   edgecolors=COLORS["uturn"])
        handles.append(Line2D([], [], marker="o", color="w", markerfacecolor="none",
                              markeredgecolor=COLORS["uturn"], markeredgewidth=2.5,
                              markersize=13, label="U-turn begins"))
    handles += [Line2D([], [], color=COLORS["stop"], lw=2.5, label="stop line")]
    if net.zones:
        handles.append(Patch(facecolor=COLORS["zone"], edgecolor=COLORS["zone_edge"],
                             label="zone (bars: parking spots)"))
    if legend:
        ax.legend(handles=handles, fontsize=7, loc="best", framealpha=0.9)
    if margin_m is not None:
        pts = np.vstack([xy] + [np.reshape(G.nodes[wp]["xy"], (1, 2)) for wp in labels])
        (x0, y0), (x1, y1) = pts.min(axis=0) - margin_m, pts.max(axis=0) + margin_m
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
    return ax


# --------------------------------------------------------------------------- the timeline
def _runs(values) -> list:
    """``(value, i0, i1)`` for every maximal run of equal values ``values[i0:i1]``."""
    out, i0 = [], 0
    for i in range(1, len(values) + 1):
        if i == len(values) or values[i] != values[i0]:
            out.append((values[i0], i0, i))
            i0 = i
    return out


def draw_state_timeline(run, ax=None, *, highlight=None):
    """The executive's state in every cycle against time, one row per state visited.

    Each stretch of cycles in one state is a bar in its context's colour; the time of each
    checkpoint is a dotted line labelled with its place in the mission; ``highlight`` (a
    :class:`Minute` or ``(t0, t1)``) is shaded.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from boss_tutorial.sim.stack import blocked_road_scenario, run_stack
    >>> ax = draw_state_timeline(run_stack(blocked_road_scenario(), t_max=2.0))
    >>> [t.get_text() for t in ax.get_yticklabels()]
    ['ROAD.LANE_KEEP']
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(10.0, 3.8))
    if not run.log:
        raise ValueError("the run has no cycles to draw")
    dt = run.dt
    states = [r.state for r in run.log]
    used = [s for s in STATE_ORDER if s in states]
    for state, i0, i1 in _runs(states):
        t0 = run.log[i0].time
        ax.broken_barh([(t0, run.log[i1 - 1].time + dt - t0)], (used.index(state) - 0.35, 0.7),
                       facecolors=CONTEXT_COLORS[State(state).context], edgecolor="none")
    ax.set_yticks(range(len(used)))
    ax.set_yticklabels(used, fontsize=8)
    ax.set_ylim(-0.7, len(used) - 0.3)
    ax.invert_yaxis()
    ax.set_xlim(run.log[0].time, run.log[-1].time + dt)
    ax.set_xlabel("time [s]")
    ax.grid(axis="x", lw=0.4, alpha=0.5)
    if highlight is not None:
        t0, t1 = (highlight.t0, highlight.t1) if isinstance(highlight, Minute) else highlight
        ax.axvspan(t0, t1, color="#fdd0a2", alpha=0.5, zorder=0, label="hardest minute")
    for order, (_, _, t) in enumerate(run.checkpoint_times(), start=1):
        if t is not None:
            ax.axvline(t, color="#8c564b", lw=0.9, ls=":")
            ax.text(t, -0.7, str(order), ha="center", va="bottom", fontsize=7,
                    color="#8c564b", clip_on=False)
    ax.set_title("the executive's state over the mission (numbers: checkpoints reached)",
                 fontsize=10, pad=14)
    handles = [Patch(color=c, label=n) for n, c in CONTEXT_COLORS.items()
               if any(State(s).context == n for s in used)]
    if highlight is not None:
        handles.append(Patch(color="#fdd0a2", label="hardest minute"))
    ax.legend(handles=handles, fontsize=7, loc="lower right", framealpha=0.9)
    return ax


# --------------------------------------------------------------------------- the hardest minute
@dataclass(frozen=True)
class Minute:
    """A window of the run and what happened in it (see :func:`hardest_minute`).

    Attributes
    ----------
    t0, t1 : float
        The window ``[t0, t1)`` (s).
    k0, k1 : int
        Its cycles are ``run.log[k0:k1]``.
    transitions : int
        The executive's state transitions in it.
    events : int
        The other events in it (checkpoints, blockages, lane entries, recovery reports...).
    track_seconds : float
        Seconds of tracks within ``near_m`` of Boss, summed over the tracks.
    score : float
        ``transitions + events + track_seconds / 10``.
    """

    t0: float
    t1: float
    k0: int
    k1: int
    transitions: int
    events: int
    track_seconds: float
    score: float


#: A track near Boss for this many seconds counts as much as one event.
TRACK_SECONDS_PER_EVENT = 10.0


def hardest_minute(run, window_s: float = 60.0, near_m: float = 30.0) -> Minute:
    """The ``window_s`` window of the run with the most happening.

    Every window starts at a cycle and holds ``window_s / dt`` cycles. Its score counts the
    executive's transitions in it, the other events of its cycles (a transition is also
    logged as a ``"behavior: A -> B (...)"`` event: counted once), and the world model's
    tracks within ``near_m`` of Boss, one event per :data:`TRACK_SECONDS_PER_EVENT`
    seconds of track (so a car beside Boss for 10 s weighs as much as one event). The
    highest score wins; a tie goes to the earliest window. A run shorter than the window
    is one window.

    Parameters
    ----------
    run : StackRun
        Read: ``run.dt``, ``run.transitions()`` and each record's ``time``, ``events``,
        ``tracks`` and ``ego``.
    window_s : float
    near_m : float

    Returns
    -------
    Minute

    Raises
    ------
    ValueError
        For a run with no cycles, a window shorter than a cycle, or a negative ``near_m``.

    Examples
    --------
    >>> from boss_tutorial.sim.stack import blocked_road_scenario, run_stack
    >>> m = hardest_minute(run_stack(blocked_road_scenario(), t_max=3.0), window_s=1.0)
    >>> m.t0, m.t1, m.events      # the two blockage reports at 1.0 s; ties: the earliest
    (0.5, 1.5, 2)
    """
    n = len(run.log)
    if n == 0:
        raise ValueError("the run has no cycles")
    dt = run.dt
    if not (isinstance(window_s, (int, float)) and math.isfinite(window_s) and window_s >= dt):
        raise ValueError(f"window_s must be a number of seconds >= dt = {dt:g}, got "
                         f"{window_s!r}")
    if not (isinstance(near_m, (int, float)) and near_m >= 0):
        raise ValueError(f"near_m must be a distance >= 0 m, got {near_m!r}")
    times = np.array([r.time for r in run.log])
    per_transition = np.zeros(n)
    for t, *_ in run.transitions():
        k = int(np.searchsorted(times, t + 1e-9)) - 1      # the cycle it happened in
        per_transition[max(k, 0)] += 1
    per_event = np.array([sum(not _TRANSITION.match(e) for e in r.events) for r in run.log],
                         dtype=float)
    near = np.array([sum(math.hypot(tr.pose[0] - r.ego[0], tr.pose[1] - r.ego[1]) <= near_m
                         for tr in r.tracks) for r in run.log], dtype=float) * dt
    w = min(max(int(round(window_s / dt)), 1), n)

    def window_sums(a):
        c = np.concatenate([[0.0], np.cumsum(a)])
        return c[w:] - c[:-w]

    tr_w, ev_w, near_w = window_sums(per_transition), window_sums(per_event), window_sums(near)
    score = tr_w + ev_w + near_w / TRACK_SECONDS_PER_EVENT
    k0 = int(np.argmax(score))                 # the first of the best: ties go to the earliest
    return Minute(float(times[k0]), float(times[k0] + w * dt), k0, k0 + w, int(tr_w[k0]),
                  int(ev_w[k0]), round(float(near_w[k0]), 6), round(float(score[k0]), 6))


def minute_frames(minute: Minute, max_frames: int = 60) -> list:
    """At most ``max_frames`` cycle indices of ``minute``, evenly spread, first and last
    included."""
    if isinstance(max_frames, bool) or not isinstance(max_frames, int) or max_frames < 1:
        raise ValueError(f"max_frames must be an integer >= 1, got {max_frames!r}")
    n = minute.k1 - minute.k0
    pick = np.linspace(minute.k0, minute.k1 - 1, min(max_frames, n)).round().astype(int)
    return sorted(set(int(k) for k in pick))


def costmap_window(record, params: StackParams | None = None) -> tuple:
    """The local cost-map window the planners got in a cycle, as ``(x0, y0, side)``.

    The record keeps the window's origin and shape (:attr:`~boss_tutorial.sim.record.
    CycleRecord.costmap_origin`, ``costmap_shape``); for a record without them this
    recomputes the square the stack cut out (side ``window_m``, centred
    ``window_m / 2 - window_behind_m`` ahead of Boss, axis-aligned).
    """
    origin = getattr(record, "costmap_origin", None)
    shape = getattr(record, "costmap_shape", None)
    res = getattr(record, "costmap_resolution", None)
    if origin is not None and shape is not None and res is not None:
        return float(origin[0]), float(origin[1]), float(max(shape) * res)
    p = params or StackParams()
    half = p.window_m / 2
    ahead = half - p.window_behind_m
    x, y, th = record.ego[:3]
    cx, cy = x + ahead * math.cos(th), y + ahead * math.sin(th)
    return cx - half, cy - half, p.window_m


def draw_replay_frame(run, k: int, ax=None, *, minute: Minute | None = None,
                      view_m: float = 90.0, params: StackParams | None = None):
    """One cycle of the replay: :func:`~boss_tutorial.viz.stack.draw_cycle` (road,
    obstacles, route, tracks with their predictions, the chosen trajectory, Boss's
    footprint) plus the exits (dotted), the zones and their parking spots, the cost-map
    window (dashed), each track's id and the executive's state as the title.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from boss_tutorial.sim.stack import blocked_road_scenario, run_stack
    >>> ax = draw_replay_frame(run_stack(blocked_road_scenario(), t_max=1.0), 1)
    >>> ax.get_title().splitlines()[0]
    't = 0.5 s   ROAD.LANE_KEEP'
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(6.0, 6.4))
    draw_cycle(run, k, ax, view_m=view_m, fan=False, legend=False, events=True)
    # draw_cycle draws lanes and straight exits only: turns and zones too, for the Final Event
    draw_zones(run.scenario.network, ax, zorder=0.5)
    draw_exits(run.scenario.network, ax, zorder=1.5, lw=1.2)
    r = run.log[k]
    x0, y0, side = costmap_window(r, params)
    ax.add_patch(Rectangle((x0, y0), side, side, fill=False, ls="--", lw=1.0,
                           edgecolor="#7f7f7f", zorder=2))
    for tr in r.tracks:
        ax.annotate(f"#{tr.id}", tr.pose[:2], xytext=(6, 6), textcoords="offset points",
                    fontsize=8, color="#6c3483", zorder=12, clip_on=True,
                    bbox=dict(boxstyle="round,pad=0.1", fc="white", ec="none", alpha=0.8))
    when = f"   (minute {minute.t0:.0f}-{minute.t1:.0f} s)" if minute is not None else ""
    near = ", ".join(f"#{tr.id}" for tr in r.tracks) or "none"
    ax.set_title(f"t = {r.time:.1f} s   {r.state}{when}\nv = {r.ego[4]:.1f} m/s, "
                 f"motion {r.motion} {r.status}, tracks: {near}", fontsize=9)
    handles = [Line2D([], [], color="#7f7f7f", ls="--", label=f"cost-map window "
                      f"({side:g} m)"),
               Line2D([], [], color="#1f77b4", lw=2.4, label="chosen trajectory"),
               Patch(color="#8e44ad", alpha=0.5, label="track + 6 s prediction")]
    ax.legend(handles=handles, fontsize=7, loc="upper right", framealpha=0.85)
    return ax


def animate_minute(run, minute: Minute | None = None, *, max_frames: int = 60,
                   figsize=(5.6, 6.0), interval: int = 250, view_m: float = 90.0,
                   params: StackParams | None = None):
    """An animation of ``minute`` (default: :func:`hardest_minute`), at most
    ``max_frames`` frames, one cycle each (:func:`draw_replay_frame`).

    Render it with :func:`boss_tutorial.viz.to_html` (JPEG frames; ``dpi=60`` keeps 60
    frames of this size near 1 MB).

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from boss_tutorial.sim.stack import blocked_road_scenario, run_stack
    >>> run = run_stack(blocked_road_scenario(), t_max=2.0)
    >>> anim = animate_minute(run, hardest_minute(run, window_s=1.5), max_frames=2)
    >>> from boss_tutorial.viz.animate import jshtml
    >>> jshtml(anim, dpi=20).count("data:image/jpeg;base64")
    2
    """
    minute = minute if minute is not None else hardest_minute(run)
    frames = minute_frames(minute, max_frames)
    if not (0 <= minute.k0 and minute.k1 <= len(run.log)):
        raise ValueError(f"the minute's cycles {minute.k0}..{minute.k1 - 1} are outside the "
                         f"run (0..{len(run.log) - 1})")
    fig, ax = plt.subplots(figsize=figsize)

    def update(i):
        ax.clear()
        draw_replay_frame(run, frames[i], ax, minute=minute, view_m=view_m, params=params)
        fig.subplots_adjust(left=0.13, right=0.97, top=0.9, bottom=0.2)   # room for events
        return []

    return make_animation(fig, update, len(frames), interval)


__all__ = [
    "KEY_EVENTS", "Minute", "animate_minute", "costmap_window", "draw_mission_map",
    "draw_replay_frame", "draw_state_timeline", "events_table", "hardest_minute", "key_events",
    "lead_gaps", "minute_frames", "reported_blockages", "uturn_starts"]
