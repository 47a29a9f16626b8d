"""Graders for notebook 09: the precedence decision at a four-way stop.

The student writes two functions over occupancy snapshots
(:class:`boss_tutorial.behavior.precedence.OccupancySnapshot`: the time, the arrival time of
every occupied stop line other than Boss's, whether a track moves inside the intersection,
whether the intersection is clear):

* ``lines_ahead(snapshot, ego_arrival, t_tie)`` - the stop lines ahead of Boss;
* ``may_boss_go(history, ego_arrival, t_tie, timeout)`` - may Boss enter at the time of the
  last snapshot?

The reference is :func:`boss_tutorial.behavior.precedence.may_proceed` (no debounce: the
snapshots are already debounced). Cases are scripted four-way stops, smallest first; a
failure names the first time at which the answer differs and a hint for that case.
"""

from __future__ import annotations

import math

from ..behavior.precedence import OccupancySnapshot, PrecedenceParams, may_proceed
from .grading import CaseFailed, run_cases

NEVER = math.inf
DT = 0.5


def scenario_history(cars, t_end: float, dt: float = DT) -> list:
    """Occupancy snapshots of a scripted four-way stop, every ``dt`` seconds.

    Parameters
    ----------
    cars : list of (stop line or None, arrive, depart, cross)
        A car occupies its stop line from ``arrive`` until ``depart``, then moves inside
        the intersection for ``cross`` seconds. With stop line None it runs through
        without stopping: inside the intersection from ``arrive`` for ``cross`` seconds.
    t_end : float

    Returns
    -------
    list of OccupancySnapshot

    Examples
    --------
    >>> h = scenario_history([("N", 0.0, 1.0, 0.5)], t_end=2.0)
    >>> for s in h:
    ...     print(s.time, s.arrivals, s.moving_in_intersection)
    0.0 {'N': 0.0} False
    0.5 {'N': 0.0} False
    1.0 {} True
    1.5 {} False
    2.0 {} False
    """
    hist = []
    onset: dict = {}
    for k in range(int(round(t_end / dt)) + 1):
        t = k * dt
        occupied, inside = set(), False
        for line, arrive, depart, cross in cars:
            if line is None:
                inside |= arrive <= t < arrive + cross
            elif arrive <= t < depart:
                occupied.add(line)
            elif depart <= t < depart + cross:
                inside = True
        onset = {j: onset.get(j, t) for j in occupied}
        hist.append(OccupancySnapshot(t, dict(sorted(onset.items())), inside, not inside))
    return hist


def _reference(history, ego_arrival, t_tie=0.3, timeout=10.0) -> bool:
    params = PrecedenceParams(timeout=timeout, t_tie=t_tie, t_debounce=0.0)
    return may_proceed(history, ego_arrival, params).go


def reference_lines_ahead(snapshot, ego_arrival, t_tie=0.3) -> set:
    """The library's answer to ``lines_ahead`` (for the tests)."""
    return {j for j, a in snapshot.arrivals.items() if a <= ego_arrival + t_tie + 1e-9}


def reference_may_boss_go(history, ego_arrival, t_tie=0.3, timeout=10.0) -> bool:
    """The library's answer to ``may_boss_go`` (for the tests)."""
    return _reference(history, ego_arrival, t_tie, timeout)


#: name, cars, Boss's stop time, end time, first check time, hint for this case
CASES = [
    ("empty intersection", [], 1.0, 3.0, 1.5,
     "nothing is ahead and the intersection is clear: Boss may go"),
    ("one car ahead leaves", [("N", 0.0, 3.0, 1.0)], 1.0, 6.0, 1.5,
     "wait while a line that was occupied before Boss is still occupied, and while "
     "a car is inside the intersection"),
    ("a car arriving after Boss is not ahead", [("N", 2.0, NEVER, 0.0)], 1.0, 4.0, 1.5,
     "only lines occupied with arrival <= ego_arrival + t_tie are ahead"),
    ("a car running its stop sign", [(None, 1.5, 0.0, 2.0)], 1.0, 5.0, 1.5,
     "even with nothing ahead, Boss waits until the intersection is clear"),
    ("simultaneous arrival counts as ahead", [("W", 1.0, 3.0, 1.0)], 1.0, 5.0, 1.0,
     "an arrival at the same time as Boss (within t_tie) is ahead"),
    ("no decision before ego_arrival + t_tie", [], 1.0, 2.0, 1.0,
     "at now < ego_arrival + t_tie a simultaneous arrival may not be visible yet: "
     "Boss waits"),
    ("two lines ahead, one behind", [("N", 0.0, 3.0, 1.0), ("E", 0.5, 5.0, 1.0),
                                     ("W", 2.0, NEVER, 0.0)], 1.0, 8.0, 1.5,
     "Boss waits for every line that was ahead, not for later arrivals"),
    ("10 s rule: the car ahead never moves", [("N", 0.0, NEVER, 0.0)], 1.0, 13.0, 1.5,
     "if nothing moved for `timeout` seconds since Boss stopped (or since the last "
     "motion), Boss goes even though a line is still ahead"),
    ("a later arrival does not reset the 10 s timer",
     [("N", 0.0, NEVER, 0.0), ("E", 4.0, NEVER, 0.0), ("W", 8.0, NEVER, 0.0)],
     1.0, 13.0, 1.5,
     "a car arriving at another stop line is not motion: only a track moving inside the "
     "intersection, or a line ahead being vacated, restarts the clock"),
    ("motion inside the intersection restarts the timer",
     [("N", 0.0, NEVER, 0.0), ("W", 2.0, 5.0, 2.0)], 1.0, 19.0, 1.5,
     "last_motion is the latest snapshot after Boss's arrival with "
     "moving_in_intersection, or with a line leaving the ahead set"),
    ("a line vacated and re-occupied by a later car", [("N", 0.0, 3.0, 1.0),
                                                       ("N", 3.5, NEVER, 0.0)],
     1.0, 7.0, 1.5,
     "the new car at N has a new, later arrival time: it is not ahead"),
    ("a line ahead being vacated restarts the timer",
     [("N", 0.0, 4.0, 0.0), ("E", 0.5, NEVER, 0.0)], 1.0, 16.0, 1.5,
     "N turned away without entering the intersection: its line leaving the ahead set "
     "is motion too, so the 10 s count starts again from then"),
]


def _describe(history, upto):
    rows = [f"t={s.time:g}: arrivals={s.arrivals}"
            + (" moving" if s.moving_in_intersection else "")
            + ("" if s.intersection_clear else " not-clear") for s in history[:upto + 1]]
    if len(rows) > 8:
        rows = rows[:3] + ["..."] + rows[-4:]
    return "; ".join(rows)


def grade_lines_ahead(lines_ahead, verbose: bool = True):
    """Check ``lines_ahead(snapshot, ego_arrival, t_tie)`` on small snapshots.

    Examples
    --------
    >>> r = grade_lines_ahead(reference_lines_ahead, verbose=False)
    >>> r.passed
    True
    """
    snaps = [
        ("nobody there", OccupancySnapshot(5.0, {}), 2.0, set()),
        ("one car before Boss", OccupancySnapshot(5.0, {"N": 1.0}), 2.0, {"N"}),
        ("one car after Boss", OccupancySnapshot(5.0, {"N": 3.0}), 2.0, set()),
        ("arrived 0.2 s after Boss (a tie)", OccupancySnapshot(5.0, {"E": 2.2}), 2.0, {"E"}),
        ("arrived exactly with Boss", OccupancySnapshot(5.0, {"E": 2.0}), 2.0, {"E"}),
        ("three lines, mixed", OccupancySnapshot(9.0, {"N": 0.0, "E": 2.5, "W": 1.9}), 2.0,
         {"N", "W"}),
    ]

    def make(snap, t_e, expected):
        def case():
            got = lines_ahead(snap, t_e, 0.3)
            if got is None:
                raise CaseFailed("lines_ahead returned None: return a set of stop lines")
            if set(got) != expected:
                raise CaseFailed(f"arrivals {snap.arrivals}, Boss stopped at {t_e}: "
                                 f"expected {sorted(expected)}, got {sorted(set(got))}")
        return case

    return run_cases("lines_ahead", [(n, make(s, t, e)) for n, s, t, e in snaps],
                     hint="a line is ahead when its arrival <= ego_arrival + t_tie",
                     verbose=verbose)


def grade_may_boss_go(may_boss_go, verbose: bool = True):
    """Check ``may_boss_go(history, ego_arrival, t_tie, timeout)`` on scripted stops.

    Every case is a four-way stop sampled every 0.5 s; the student's answer is asked for
    each prefix of the history (each "now") and compared with the library's.

    Examples
    --------
    >>> r = grade_may_boss_go(reference_may_boss_go, verbose=False)
    >>> r.passed, len(r.results)
    (True, 12)
    """

    def make(name, cars, t_e, t_end, t_first, hint):
        history = scenario_history(cars, t_end)

        def case():
            for k, snap in enumerate(history):
                if snap.time < t_first - 1e-9:
                    continue
                prefix = history[:k + 1]
                expected = _reference(prefix, t_e)
                got = may_boss_go(list(prefix), t_e, 0.3, 10.0)
                if not isinstance(got, bool):
                    raise CaseFailed(f"may_boss_go must return True or False, got {got!r}")
                if got != expected:
                    raise CaseFailed(
                        f"Boss stopped at {t_e} s; at now = {snap.time:g} s expected "
                        f"{'go' if expected else 'wait'}, got {'go' if got else 'wait'}. "
                        f"History: {_describe(history, k)}\n      hint: {hint}")
        return case

    cases = [(c[0], make(*c)) for c in CASES]
    return run_cases("may_boss_go", cases, verbose=verbose)
