"""Widgets that step through a trace. Each also draws a static default, so a notebook
that shows one still reads well (and runs) without a live kernel.
"""

from __future__ import annotations

import matplotlib.pyplot as plt

from ..search.trace import TraceReplay
from .grid import draw_snapshot, open_table


def trace_stepper(grid, trace, *, start=None, goal=None, values=None, figsize=(6.4, 4.8),
                  kinds=("expand",), show_open_table: bool = True, initial: int | None = None,
                  layers=None):
    """A slider over the ``kinds`` events of ``trace`` (default: expansions).

    Returns the ``ipywidgets`` widget. The figure for the initial position (the last event
    unless ``initial`` is given) is drawn straight away, so the cell also has a static
    output.
    """
    import ipywidgets as widgets
    from IPython.display import display

    replay = TraceReplay(trace)
    if layers is None:
        layers = ("OPEN", "CLOSED") + (
            ("INCONS",) if any(e.kind == "incons_insert" for e in replay.events) else ())
    idx = [i for i, e in enumerate(replay.events) if e.kind in kinds] or [len(replay) - 1]
    start_at = len(idx) if initial is None else initial

    def show(step):
        i = idx[step - 1] if step > 0 else -1
        snap = replay.at(i)
        fig, ax = plt.subplots(figsize=figsize)
        e = snap.last
        what = "" if e is None else (
            f"{e.kind} {grid.xy(e.state)}" if e.state is not None else e.kind)
        draw_snapshot(ax, grid, snap, start=start, goal=goal, values=values,
                      title=f"step {step}/{len(idx)}, ε = {snap.epsilon:g}: {what}",
                      layers=layers)
        fig.tight_layout()
        plt.show()
        if show_open_table:
            print("OPEN sorted by key:")
            print(open_table(snap, grid, limit=8))

    slider = widgets.IntSlider(value=start_at, min=0, max=len(idx), step=1,
                               description="step", continuous_update=False)
    out = widgets.interactive_output(show, {"step": slider})
    box = widgets.VBox([slider, out])
    display(box)
    return box
