"""Grader for the velocity-profile exercise: the trapezoidal profile with its triangular case.

The student writes ``trapezoidal_speed(s_m, length_m, v0_mps, v_cruise_mps, v_final_mps,
a_acc_mps2, a_dec_mps2)`` returning ``v(s)`` at the sample points ``s_m``. The grader
compares it with :func:`boss_tutorial.motion.velocity.trapezoidal_profile` on cases from
the smallest to the trickiest and explains the first failure with a hint.
"""

from __future__ import annotations

import numpy as np

from ..motion.velocity import trapezoidal_profile
from .grading import CaseFailed, run_cases

HINT = ("speed up at a_acc, cruise at v_cruise, slow down at a_dec so that v(L) = v_final. "
        "If d_up + d_down > L, there is no room to cruise: the peak is "
        "v_p^2 = (2 a_acc a_dec L + a_dec v0^2 + a_acc v_final^2) / (a_acc + a_dec). "
        "If v0 > v_cruise the first ramp brakes (at a_dec).")

#: (name, (length, v0, v_cruise, v_final, a_acc, a_dec), what this case is about)
CASES = [
    ("long distance: 0 -> 10 -> 0 m/s over 100 m", (100.0, 0.0, 10.0, 0.0, 2.0, 2.0),
     "ramp up 25 m, cruise 50 m, ramp down 25 m"),
    ("too short to reach cruise: 0 -> 20 -> 0 m/s over 20 m", (20.0, 0.0, 20.0, 0.0, 2.0, 2.0),
     "triangular: the ramps meet at sqrt(40) = 6.32 m/s, below v_cruise"),
    ("start above cruise: 12 -> 8 -> 0 m/s over 60 m", (60.0, 12.0, 8.0, 0.0, 1.0, 2.0),
     "brake at a_dec from 12 to 8 m/s first (20 m), cruise, then brake to 0"),
    ("triangular with unequal bounds and end speed: 2 -> 15 -> 1 m/s over 15 m",
     (15.0, 2.0, 15.0, 1.0, 1.0, 3.0),
     "use a_acc on the way up and a_dec on the way down in the peak formula"),
    ("exactly enough room: 0 -> 10 -> 0 m/s over 50 m", (50.0, 0.0, 10.0, 0.0, 2.0, 2.0),
     "the ramps just meet at v_cruise: no cruise, peak 10 m/s"),
    ("already cruising, end at cruise: 10 -> 10 -> 10 m/s over 30 m",
     (30.0, 10.0, 10.0, 10.0, 1.5, 2.5), "both ramps have length 0: constant speed"),
    ("rolling start and finish: 5 -> 12 -> 3 m/s over 40 m", (40.0, 5.0, 12.0, 3.0, 1.5, 2.5),
     "triangular with non-zero v0 and v_final"),
]


def _check_case(student, args, about, n_samples=201):
    L, v0, vt, vf, a1, a2 = args
    s = np.linspace(0.0, L, n_samples)
    expect = trapezoidal_profile(v0, vt, vf, L, a1, a2).speed(s)
    got = student(s.copy(), L, v0, vt, vf, a1, a2)
    got = np.asarray(got, dtype=float)
    if got.shape != s.shape:
        raise CaseFailed(f"returned shape {got.shape}, expected {s.shape} (one speed per "
                         f"sample point)")
    if np.isnan(got).any():
        k = int(np.flatnonzero(np.isnan(got))[0])
        raise CaseFailed(f"NaN at s = {s[k]:.2f} m (a negative number under a square root?)"
                         f"; this case: {about}")
    err = np.abs(got - expect)
    if err.max() > 1e-6 * max(1.0, expect.max()):
        k = int(np.argmax(err > 1e-6 * max(1.0, expect.max())))
        raise CaseFailed(f"at s = {s[k]:.2f} m expected {expect[k]:.4f} m/s, got {got[k]:.4f}"
                         f" m/s (peak expected {expect.max():.4f}, yours {got.max():.4f});"
                         f" this case: {about}")


def grade_trapezoidal_speed(trapezoidal_speed, verbose: bool = True):
    """Check ``trapezoidal_speed(s_m, length_m, v0, v_cruise, v_final, a_acc, a_dec)``.

    Parameters
    ----------
    trapezoidal_speed : callable
        The student's function; returns the speed (m/s) at each sample point of ``s_m``.
    verbose : bool
        Print the report.

    Returns
    -------
    Report

    Examples
    --------
    >>> from boss_tutorial.motion.velocity import trapezoidal_profile
    >>> ref = lambda s, L, v0, vt, vf, a1, a2: trapezoidal_profile(v0, vt, vf, L, a1, a2).speed(s)
    >>> grade_trapezoidal_speed(ref, verbose=False).passed
    True
    """
    cases = [(name, (lambda args=args, about=about: _check_case(trapezoidal_speed, args, about)))
             for name, args, about in CASES]
    return run_cases("trapezoidal profile", cases, hint=HINT, verbose=verbose)
