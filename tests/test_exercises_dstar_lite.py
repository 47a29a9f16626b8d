"""The D* Lite graders pass the reference, report stubs and fail plausible wrong answers."""

from __future__ import annotations

import math

from boss_tutorial.exercises.dstar_lite import (
    grade_calculate_key,
    grade_update_vertex,
    student_planner_class,
)
from boss_tutorial.search.dstar_lite import DStarLite

INF = math.inf


def reference_key(planner, s):
    m = min(planner.g.get(s, INF), planner.rhs.get(s, INF))
    return (m + planner.graph.heuristic(planner.start, s) + planner.k_m, m)


def key_without_k_m(planner, s):
    m = min(planner.g.get(s, INF), planner.rhs.get(s, INF))
    return (m + planner.graph.heuristic(planner.start, s), m)


def key_with_g(planner, s):
    g = planner.g.get(s, INF)
    return (g + planner.graph.heuristic(planner.start, s) + planner.k_m, g)


def key_towards_goal(planner, s):  # the heuristic of a forward search: wrong direction
    m = min(planner.g.get(s, INF), planner.rhs.get(s, INF))
    return (m + planner.graph.heuristic(s, planner.goal) + planner.k_m, m)


def key_as_list(planner, s):
    return list(reference_key(planner, s))


def reference_update_vertex(planner, u):
    if planner.g.get(u, INF) != planner.rhs.get(u, INF):
        planner.OPEN.push(u, planner.calculate_key(u))
    elif u in planner.OPEN:
        planner.OPEN.remove(u)


def basic_version_update_vertex(planner, u):
    """The slide's UpdateState: recomputes rhs first. Slower, but not wrong."""
    if u != planner.goal:
        planner.rhs[u] = min((c + planner.g.get(s, INF) for s, c in
                              planner.graph.successors(u)), default=INF)
    reference_update_vertex(planner, u)


def update_vertex_never_removes(planner, u):
    if planner.g.get(u, INF) != planner.rhs.get(u, INF):
        planner.OPEN.push(u, planner.calculate_key(u))


def update_vertex_changes_g(planner, u):
    planner.g[u] = planner.rhs.get(u, INF)  # makes u consistent: that is the search's job
    reference_update_vertex(planner, u)


def update_vertex_never_rekeys(planner, u):
    if planner.g.get(u, INF) != planner.rhs.get(u, INF):
        if u not in planner.OPEN:
            planner.OPEN.push(u, planner.calculate_key(u))
    elif u in planner.OPEN:
        planner.OPEN.remove(u)


def stub(*args):
    raise NotImplementedError("exercise: write this part")


def first_failure(report):
    return next(name for name, ok, _ in report.results if not ok)


def test_reference_solutions_pass():
    assert grade_calculate_key(reference_key, verbose=False).passed
    assert grade_update_vertex(reference_update_vertex, verbose=False).passed


def test_the_library_methods_pass_their_own_graders():
    assert grade_calculate_key(DStarLite.calculate_key, verbose=False).passed
    assert grade_update_vertex(DStarLite.update_vertex, verbose=False).passed


def test_stubs_are_reported_as_not_written(capsys):
    for grader in (grade_calculate_key, grade_update_vertex):
        r = grader(stub)
        assert not r.implemented and not r.passed
    assert "not written yet" in capsys.readouterr().out


def test_forgetting_k_m_fails_first_after_a_move_and_a_change():
    r = grade_calculate_key(key_without_k_m, verbose=False)
    assert not r.passed and r.implemented
    assert first_failure(r) == "k_m > 0: after a move and an edge change"
    messages = {n: m for n, _, m in r.results}
    assert "k_m = 2.0" in messages[first_failure(r)]
    # inside the planner it gives wrong costs on two of the random worlds
    assert "too high" in messages["your key inside D* Lite, random grid 24"]
    assert "too high" in messages["your key inside D* Lite, random grid 414"]


def test_other_wrong_keys_fail():
    r = grade_calculate_key(key_with_g, verbose=False)   # the goal has g = inf, rhs = 0
    assert not r.passed and first_failure(r) == "goal and start right after Initialize"
    r = grade_calculate_key(key_towards_goal, verbose=False)
    assert not r.passed and first_failure(r) == "goal and start right after Initialize"
    r = grade_calculate_key(key_as_list, verbose=False)
    assert not r.passed and "tuple" in r.results[0][2]


def test_wrong_update_vertex_fails():
    r = grade_update_vertex(update_vertex_never_removes, verbose=False)
    assert not r.passed and first_failure(r) == "consistent state in U is removed"
    r = grade_update_vertex(update_vertex_never_rekeys, verbose=False)
    assert not r.passed
    assert first_failure(r) == "inconsistent state with a stale key is re-keyed"
    r = grade_update_vertex(update_vertex_changes_g, verbose=False)
    assert not r.passed


def test_the_slides_basic_update_state_is_slower_but_not_wrong():
    assert grade_update_vertex(basic_version_update_vertex, verbose=False).passed


def test_student_class_runs_the_students_functions():
    calls = []

    def spy_key(planner, s):
        calls.append(s)
        return reference_key(planner, s)

    cls = student_planner_class(calculate_key=spy_key)
    from boss_tutorial.world import GridGraph
    grid = GridGraph.from_strings(["...", "..."])
    assert cls(grid, 0, 5).plan().cost == DStarLite(grid, 0, 5).plan().cost
    assert calls
