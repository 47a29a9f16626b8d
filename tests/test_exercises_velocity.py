"""The velocity-profile grader passes right answers, spots stubs, fails plausible bugs."""

from __future__ import annotations

import numpy as np

from boss_tutorial.exercises.velocity import CASES, grade_trapezoidal_speed


def independent_solution(s, L, v0, vt, vf, a_acc, a_dec):
    """Written without the library: the lowest of the up ramp (or the brake from above
    v_cruise), the cruise and the down ramp."""
    down = np.sqrt(vf ** 2 + 2 * a_dec * (L - s))
    if v0 <= vt:
        first = np.minimum(np.sqrt(v0 ** 2 + 2 * a_acc * s), vt)
    else:
        first = np.maximum(vt, np.sqrt(np.maximum(0.0, v0 ** 2 - 2 * a_dec * s)))
    return np.minimum(first, down)


def stub(s, L, v0, vt, vf, a_acc, a_dec):
    raise NotImplementedError("exercise: write this part")


def no_triangular_case(s, L, v0, vt, vf, a_acc, a_dec):
    """Phases by distance, but ramps that overlap are not handled (cruise < 0)."""
    d_up = (vt ** 2 - v0 ** 2) / (2 * a_acc)
    d_down = (vt ** 2 - vf ** 2) / (2 * a_dec)
    return np.where(s < d_up, np.sqrt(np.maximum(0, v0 ** 2 + 2 * a_acc * s)),
                    np.where(s > L - d_down, np.sqrt(np.maximum(0, vf ** 2 + 2 * a_dec * (L - s))),
                             vt))


def accelerates_from_above_cruise(s, L, v0, vt, vf, a_acc, a_dec):
    """Forgets that the first ramp must brake when v0 > v_cruise."""
    up = np.minimum(np.sqrt(v0 ** 2 + 2 * a_acc * s), max(v0, vt))
    return np.minimum(up, np.sqrt(vf ** 2 + 2 * a_dec * (L - s)))


def one_bound_for_both_ramps(s, L, v0, vt, vf, a_acc, a_dec):
    """Uses a_acc on the way down too."""
    return independent_solution(s, L, v0, vt, vf, a_acc, a_acc)


def wrong_peak_formula(s, L, v0, vt, vf, a_acc, a_dec):
    """Triangular peak with the accelerations swapped in the numerator."""
    d_up = (vt ** 2 - v0 ** 2) / (2 * a_acc)
    d_down = (vt ** 2 - vf ** 2) / (2 * a_dec)
    if v0 > vt or d_up + d_down <= L:
        return independent_solution(s, L, v0, vt, vf, a_acc, a_dec)
    vp = np.sqrt((2 * a_acc * a_dec * L + a_acc * v0 ** 2 + a_dec * vf ** 2) / (a_acc + a_dec))
    return independent_solution(s, L, v0, vp, vf, a_acc, a_dec)


def test_independent_solution_passes():
    report = grade_trapezoidal_speed(independent_solution, verbose=False)
    assert report.passed and report.implemented
    assert len(report.results) == len(CASES)


def test_stub_is_reported_as_not_written(capsys):
    report = grade_trapezoidal_speed(stub)
    assert not report.implemented and not report.passed
    assert "not written yet" in capsys.readouterr().out


def first_failure(report):
    return next((name, msg) for name, ok, msg in report.results if not ok)


def test_missing_triangular_case_fails_on_the_short_distance():
    report = grade_trapezoidal_speed(no_triangular_case, verbose=False)
    assert not report.passed
    name, msg = first_failure(report)
    assert name.startswith("too short to reach cruise")
    assert "hint:" in msg and "v_p^2" in msg
    assert report.results[0][1]  # the long case passes: the failure is the triangle


def test_start_above_cruise_bug_fails_there():
    report = grade_trapezoidal_speed(accelerates_from_above_cruise, verbose=False)
    assert not report.passed
    assert first_failure(report)[0].startswith("start above cruise")


def test_one_bound_for_both_ramps_fails():
    report = grade_trapezoidal_speed(one_bound_for_both_ramps, verbose=False)
    assert not report.passed
    assert first_failure(report)[0].startswith("start above cruise")  # brakes at a_acc


def test_wrong_peak_formula_fails_only_when_the_bounds_differ():
    report = grade_trapezoidal_speed(wrong_peak_formula, verbose=False)
    assert not report.passed
    assert first_failure(report)[0].startswith("triangular with unequal bounds")
    assert report.results[1][1]  # equal bounds: the swap does not show


def test_wrong_shape_and_crash_are_failures_not_crashes():
    report = grade_trapezoidal_speed(lambda s, *a: np.zeros(3), verbose=False)
    assert not report.passed and "shape" in report.results[0][2]
    report = grade_trapezoidal_speed(lambda s, *a: 1 / 0, verbose=False)
    assert not report.passed and "ZeroDivisionError" in report.results[0][2]
