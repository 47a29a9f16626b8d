"""The graders of notebook 09 pass the solution, report a stub, and fail plausible bugs."""

from pathlib import Path

import nbformat
import pytest

from boss_tutorial.exercises.behavior import (
    grade_lines_ahead,
    grade_may_boss_go,
    reference_lines_ahead,
    reference_may_boss_go,
)

SOLUTION = Path(__file__).resolve().parents[1] / "solutions" / \
    "09_behavioral_executive_exercises.ipynb"


def solution_functions():
    """The functions as written in the solution notebook."""
    nb = nbformat.read(SOLUTION, as_version=4)
    ns = {}
    for cell in nb.cells:
        if cell.cell_type == "code" and "def " in cell.source:
            exec(compile(cell.source, str(SOLUTION), "exec"), ns)
    return ns["lines_ahead"], ns["may_boss_go"]


def make_student(ten_s=True, reset_on_arrival=False, tie_strict=False, check_clear=True,
                 settle=True, vacate_is_motion=True):
    """A hand-written may_boss_go with one switchable bug at a time."""
    def may_boss_go(history, t_e, t_tie=0.3, timeout=10.0):
        now = history[-1].time
        if now < t_e or (settle and now < t_e + t_tie - 1e-9):
            return False

        def ahead(s):
            return {j for j, a in s.arrivals.items()
                    if (a < t_e if tie_strict else a <= t_e + t_tie + 1e-9)}

        last, prev, prev_lines = t_e, set(), set()
        for s in history:
            cur = ahead(s)
            if s.time > t_e:
                if s.moving_in_intersection or (vacate_is_motion and prev - cur):
                    last = s.time
                if reset_on_arrival and set(s.arrivals) - prev_lines:
                    last = s.time
            prev, prev_lines = cur, set(s.arrivals)
        if not prev and (history[-1].intersection_clear or not check_clear):
            return True
        return ten_s and now - last >= timeout - 1e-9
    return may_boss_go


def test_graders_pass_the_reference_and_the_solution_notebook():
    assert grade_lines_ahead(reference_lines_ahead, verbose=False).passed
    assert grade_may_boss_go(reference_may_boss_go, verbose=False).passed
    lines_ahead, may_boss_go = solution_functions()
    assert grade_lines_ahead(lines_ahead, verbose=False).passed
    assert grade_may_boss_go(may_boss_go, verbose=False).passed
    assert grade_may_boss_go(make_student(), verbose=False).passed


def test_stubs_are_reported_as_not_written(capsys):
    def stub(*args):
        raise NotImplementedError("exercise: write this part")

    for grade in (grade_lines_ahead, grade_may_boss_go):
        r = grade(stub)
        assert not r.implemented and not r.passed
        assert "not written yet" in capsys.readouterr().out


@pytest.mark.parametrize("bug,first_failure,words", [
    (dict(ten_s=False), "10 s rule: the car ahead never moves", "timeout"),
    (dict(reset_on_arrival=True), "a later arrival does not reset the 10 s timer",
     "not motion"),
    (dict(tie_strict=True), "simultaneous arrival counts as ahead", "t_tie"),
    (dict(check_clear=False), "one car ahead leaves", "intersection"),
    (dict(settle=False), "no decision before ego_arrival + t_tie", "t_tie"),
    (dict(vacate_is_motion=False), "a line ahead being vacated restarts the timer",
     "motion too"),
])
def test_plausible_bugs_fail_at_the_smallest_case_with_a_hint(bug, first_failure, words):
    r = grade_may_boss_go(make_student(**bug), verbose=False)
    assert r.implemented and not r.passed
    failed = [(name, msg) for name, ok, msg in r.results if not ok]
    assert failed[0][0] == first_failure
    assert "hint:" in failed[0][1] and words in failed[0][1]
    assert "expected" in failed[0][1] and "now =" in failed[0][1]


def test_lines_ahead_bugs_fail():
    strict = grade_lines_ahead(lambda s, t_e, tie: {j for j, a in s.arrivals.items()
                                                    if a < t_e}, verbose=False)
    assert not strict.passed
    assert [n for n, ok, _ in strict.results if not ok][0] == "arrived 0.2 s after Boss (a tie)"
    none = grade_lines_ahead(lambda s, t_e, tie: None, verbose=False)
    assert not none.passed and "None" in none.results[0][2]


def test_non_bool_answer_and_crash_are_failures_not_crashes():
    r = grade_may_boss_go(lambda h, t, tie, to: "yes", verbose=False)
    assert not r.passed and "True or False" in r.results[0][2]
    r = grade_may_boss_go(lambda h, t, tie, to: h[99], verbose=False)
    assert not r.passed and "IndexError" in r.results[0][2]
