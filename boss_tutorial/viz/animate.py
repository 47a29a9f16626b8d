"""Animations of planner traces with ``matplotlib.animation.FuncAnimation``.

An animation replays a :class:`~boss_tutorial.search.trace.Trace` with
:class:`~boss_tutorial.search.trace.TraceReplay`: frame ``k`` draws the snapshot after
the ``k``-th chosen event (by default evenly spaced expansions, at most ``max_frames``).
Render it in a notebook with ``to_html(anim)``, which uses ``to_jshtml`` so the
animation plays in a live notebook and in a static HTML export alike.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation

from ..search.trace import TraceReplay
from .grid import draw_snapshot


def frame_events(replay: TraceReplay, max_frames: int = 60, kinds=("expand",)) -> list:
    """Indices of events to show: evenly spaced among ``kinds``, always with the last event."""
    idx = [i for i, e in enumerate(replay.events) if e.kind in kinds]
    if not idx:
        return [len(replay.events) - 1]
    if len(idx) > max_frames - 1:
        pick = np.linspace(0, len(idx) - 1, max_frames - 1).round().astype(int)
        idx = [idx[i] for i in sorted(set(pick))]
    last = len(replay.events) - 1
    if idx[-1] != last:
        idx.append(last)
    return idx


def animate_trace(grid, trace, *, start=None, goal=None, max_frames: int = 60,
                  kinds=("expand",), values=None, figsize=(6.4, 4.8), interval: int = 200,
                  title: str = "", draw=None, layers=None) -> FuncAnimation:
    """Animate ``trace`` on ``grid``: OPEN, CLOSED, INCONS and the published path per frame.

    Parameters
    ----------
    grid : GridGraph
    trace : Trace
    start, goal : state, optional
    max_frames : int
        At most this many frames (the last event is always shown).
    kinds : tuple of str
        Event kinds that make frames (``("expand",)``: one frame per expansion).
    values : tuple of str, optional
        Per-cell numbers to print, e.g. ``("g", "rhs", "key")`` (small grids).
    title : str
        Prefix of each frame's title; the frame adds the step, epsilon and the event.
    layers : tuple of str, optional
        Sets to draw; by default OPEN and CLOSED, and INCONS when the trace uses it.
    draw : callable, optional
        ``draw(ax, grid, snapshot)`` to replace the default drawing (topic modules use
        this to add their own layers).

    Returns
    -------
    FuncAnimation
        Show it with ``to_html(anim)``; call ``plt.close(anim._fig)`` is done for you.
    """
    replay = TraceReplay(trace)
    if layers is None:
        layers = ("OPEN", "CLOSED") + (
            ("INCONS",) if any(e.kind == "incons_insert" for e in replay.events) else ())
    frames = frame_events(replay, max_frames, kinds)
    fig, ax = plt.subplots(figsize=figsize)
    n_expand = np.cumsum([e.kind == "expand" for e in replay.events])

    def update(k):
        ax.clear()
        i = frames[k]
        snap = replay.at(i)
        if draw is not None:
            draw(ax, grid, snap)
        else:
            e = snap.last
            what = f"{e.kind} {grid.xy(e.state)}" if e.state is not None else e.kind
            t = (f"{title}  expansion {int(n_expand[i])}, ε = {snap.epsilon:g}\n{what}"
                 if title else f"expansion {int(n_expand[i])}, ε = {snap.epsilon:g}: {what}")
            draw_snapshot(ax, grid, snap, start=start, goal=goal, values=values, title=t,
                          layers=layers)
        return []

    return make_animation(fig, update, len(frames), interval)


def make_animation(fig, update, n_frames: int, interval: int = 200, layout_frame: int = 0):
    """``FuncAnimation`` calling ``update(k)`` for ``k < n_frames``, laid out once on
    ``layout_frame`` and closed, so a notebook shows the animation and no stray static copy.
    Every animation of the package ends with this.
    """
    update(layout_frame)
    fig.tight_layout()
    anim = FuncAnimation(fig, update, frames=n_frames, interval=interval, blit=False)
    plt.close(fig)
    return anim


def to_html(anim):
    """Render an animation for a notebook (``to_jshtml``), as an ``IPython`` HTML object."""
    from IPython.display import HTML

    return HTML(anim.to_jshtml())


def save_frames(anim, path_pattern: str, frames) -> list:
    """Save chosen frames of ``anim`` as PNG files (for looking at them); returns paths."""
    out = []
    for k in frames:
        anim._func(k)
        p = path_pattern.format(k)
        anim._fig.savefig(p, dpi=80)
        out.append(p)
    return out
