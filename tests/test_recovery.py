"""Error recovery (design choices §7.5, 7.6): escalates, wraps, resets on progress, never ends."""

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from boss_tutorial.behavior.recovery import (
    INTERSECTION_LEVELS,
    LEVEL_TABLES,
    ROAD_LEVELS,
    UTURN_LEVELS,
    ZONE_LEVELS,
    ErrorRecovery,
    ProgressMonitor,
    RecoveryAction,
)


def test_spec_test_6_levels_1_to_8_then_wrap_and_one_blockage_report():
    reports = []
    rec = ErrorRecovery(report_blockage=lambda edge, t: reports.append((edge, t)))
    levels = [rec.failed(float(t), 50.0, "ROAD", edge="e7").level for t in range(8)]
    assert levels == [1, 2, 3, 4, 5, 6, 7, 8]
    assert reports == [("e7", 5.0)]                 # exactly one, at level 6
    nxt = rec.failed(8.0, 50.0, "ROAD", edge="e7")
    assert (nxt.level, nxt.cycle, nxt.attempt) == (1, 1, 9)
    assert rec.progress(60.0) and rec.level == 0 and not rec.active


def test_levels_match_the_spec_table():
    assert [lv.level for lv in ROAD_LEVELS] == list(range(1, 9))
    assert [lv.offset for lv in ROAD_LEVELS[:3]] == [10.0, 20.0, 30.0]
    assert ROAD_LEVELS[3].lane_offset == 1 and ROAD_LEVELS[4].offset < 0       # reverse
    assert [lv.level for lv in ROAD_LEVELS if lv.report_blockage] == [6]      # U-turn
    assert ROAD_LEVELS[6].allow_dangerous and ROAD_LEVELS[4].planner == "lattice"
    assert INTERSECTION_LEVELS[2].planner == "lattice"                         # as a zone
    assert set(LEVEL_TABLES) == {"ROAD", "INTERSECTION", "ZONE", "U_TURN"}
    # a U-turn the K-turn cannot do: lattice goals only, DANGEROUS cells at the last level
    assert [lv.planner for lv in UTURN_LEVELS] == ["lattice"] * 3
    assert [lv.allow_dangerous for lv in UTURN_LEVELS] == [False, False, True]
    assert not any(lv.report_blockage for lv in UTURN_LEVELS)


def test_goal_stations_are_relative_to_the_stuck_point():
    rec = ErrorRecovery()
    a1 = rec.failed(0.0, 100.0)
    a2 = rec.failed(1.0, 101.0)       # Boss moved 1 m: goals stay anchored at 100 m
    assert (a1.goal_station, a2.goal_station) == (110.0, 120.0)


@settings(max_examples=30, deadline=None, derandomize=True)
@given(st.sampled_from(sorted(LEVEL_TABLES)), st.integers(1, 60))
def test_never_gives_up(context, n):
    """Any number of failures: every answer is a real action on a modulo counter."""
    rec = ErrorRecovery()
    size = len(LEVEL_TABLES[context])
    for k in range(n):
        a = rec.failed(float(k), 0.0, context)
        assert isinstance(a, RecoveryAction)
        assert a.level == k % size + 1 and a.cycle == k // size and a.attempt == k + 1
        assert a.spec is LEVEL_TABLES[context][a.level - 1]
        assert a.spec.planner in ("on_road", "lattice")


@settings(max_examples=30, deadline=None, derandomize=True)
@given(st.lists(st.one_of(st.just("fail"), st.floats(0.0, 15.0)), max_size=40))
def test_escalates_on_failure_resets_on_progress(events):
    """A model of the counter: +1 per failure (wrapping), 0 after >= 10 m past the stuck point."""
    rec, level, stuck, s = ErrorRecovery(), 0, None, 0.0
    reports = []
    rec.report_blockage = lambda e, t: reports.append(t)
    expected_reports = 0
    for t, ev in enumerate(events):
        if ev == "fail":
            if level == 0:
                stuck = s
            level = level % 8 + 1
            expected_reports += level == 6
            assert rec.failed(float(t), s, "ROAD").level == level
        else:
            s += ev
            reset = rec.progress(s)
            if level and s - stuck >= 10.0:
                level = 0
                assert reset
            else:
                assert not reset
        assert rec.level == level
    assert len(reports) == expected_reports


def test_backing_up_and_returning_is_not_progress():
    """Oscillating reverse/forward moves must not reset: progress is along the route."""
    rec = ErrorRecovery()
    rec.failed(0.0, 100.0)
    for k, s in enumerate([95.0, 104.0, 92.0, 109.9]):
        assert not rec.progress(s), k
    assert rec.level == 1
    assert rec.progress(110.0)


def test_context_change_starts_a_new_episode():
    rec = ErrorRecovery()
    rec.failed(0.0, 0.0, "ROAD")
    rec.failed(1.0, 0.0, "ROAD")
    a = rec.failed(2.0, 0.0, "ZONE")
    assert (a.context, a.level, a.attempt) == ("ZONE", 1, 1)
    assert [rec.failed(3.0 + k, 0.0, "ZONE").level for k in range(4)] == [2, 3, 1, 2]
    assert len(ZONE_LEVELS) == 3


def test_no_callback_is_fine_and_blockage_repeats_each_cycle():
    ErrorRecovery().failed(0.0, 0.0)   # no callback: nothing to call
    seen = []
    rec = ErrorRecovery(report_blockage=lambda e, t: seen.append(t))
    for k in range(30):
        rec.failed(float(k), 0.0, edge=("a", "b"))
    assert seen == [5.0, 13.0, 21.0, 29.0]          # level 6 of every pass
    assert rec.blockages[0] == (("a", "b"), 5.0)


def test_progress_monitor():
    m = ProgressMonitor(t_stuck=10.0, min_progress=1.0)
    assert not any(m.update(0.1 * k, 0.015 * k) for k in range(300))  # 0.15 m/s: moving
    m.reset(0.0, 0.0)
    stuck = [m.update(0.1 * k, 0.0) for k in range(101)]
    assert not any(stuck[:100]) and stuck[100]
    with pytest.raises(ValueError, match="backwards"):
        m.update(5.0, 0.0)


def test_bad_input():
    rec = ErrorRecovery()
    with pytest.raises(ValueError, match="time"):
        rec.failed(-1.0, 0.0)
    with pytest.raises(ValueError, match="route_s"):
        rec.failed(0.0, math.nan)
    with pytest.raises(ValueError, match="context"):
        rec.failed(0.0, 0.0, "PARKING")
    assert rec.level == 0 and rec.attempt == 0      # rejected calls changed nothing
    with pytest.raises(TypeError, match="callable"):
        ErrorRecovery(report_blockage="mission")
    with pytest.raises(ValueError, match="d_reset"):
        ErrorRecovery(d_reset=-1.0)
    with pytest.raises(ValueError, match="empty"):
        ErrorRecovery(tables={"ROAD": ()})
    with pytest.raises(ValueError, match="route_s"):
        rec.progress(math.inf)
    with pytest.raises(ValueError, match="t_stuck"):
        ProgressMonitor(t_stuck=math.nan)


# --------------------------------------------------------------------------- atomic failures
def test_a_raising_blockage_report_leaves_the_ladder_unchanged():
    """The reproducer: the level moved to 6 but current() still gave the level-5 action."""
    calls = []

    def report(edge, time):
        calls.append((edge, time))
        if len(calls) == 1:
            raise ValueError("the mission planner has no edge None")

    rec = ErrorRecovery(report_blockage=report)
    for t in range(5):
        rec.failed(float(t), 100.0, "ROAD", edge=None)
    before = (rec.level, rec.cycle, rec.attempt, rec.context, rec.stuck_station,
              list(rec.history), list(rec.blockages))
    with pytest.raises(ValueError, match="no edge None"):
        rec.failed(5.0, 100.0, "ROAD", edge=None)
    assert (rec.level, rec.cycle, rec.attempt, rec.context, rec.stuck_station,
            list(rec.history), list(rec.blockages)) == before
    assert rec.current().level == rec.level == 5
    action = rec.failed(6.0, 100.0, "ROAD", edge=("a", "b"))   # the retry goes through
    assert action.level == rec.level == rec.current().level == 6
    assert rec.blockages == [(("a", "b"), 6.0)]


@settings(max_examples=100, deadline=None, derandomize=True)
@given(st.lists(st.tuples(st.sampled_from(["ROAD"] * 8 + ["INTERSECTION", "ZONE"]),
                          st.booleans()), min_size=1, max_size=40))
def test_failed_is_all_or_nothing_in_any_sequence(calls):
    """Whatever the contexts and whichever reports fail, level, history and current()
    agree, and a failed call changes nothing."""
    flaky = {"fail": False}

    def report(edge, time):
        if flaky["fail"]:
            raise RuntimeError("report failed")

    rec = ErrorRecovery(report_blockage=report)
    for k, (context, fail) in enumerate(calls):
        flaky["fail"] = fail
        before = (rec.level, rec.cycle, rec.attempt, rec.context, list(rec.history))
        try:
            action = rec.failed(float(k), 0.0, context, edge=k)
        except RuntimeError:
            assert (rec.level, rec.cycle, rec.attempt, rec.context,
                    list(rec.history)) == before
        else:
            assert action is rec.current() and action.level == rec.level
            assert rec.context == context and len(rec.history) == rec.attempt
