"""The trajectory-generation grader passes the reference, spots stubs and wrong answers."""

import numpy as np

from boss_tutorial.exercises.trajgen import grade_newton_step
from boss_tutorial.motion.trajgen import newton_step


def test_reference_passes():
    report = grade_newton_step(newton_step, verbose=False)
    assert report.passed and report.implemented and len(report.results) == 7


def test_stub_is_reported_as_not_implemented():
    def stub(p, r, residual, h, damping=0.0):
        raise NotImplementedError("exercise: write this part")

    report = grade_newton_step(stub, verbose=False)
    assert not report.implemented and not report.passed
    assert "not written yet" in str(report)


def forward_differences(p, r, residual, h, damping=0.0):
    J = np.empty((len(r), len(p)))
    for j in range(len(p)):
        e = np.zeros(len(p))
        e[j] = h[j]
        J[:, j] = (residual(p + e) - r) / h[j]
    A = J.T @ J
    A = A + damping * np.diag(np.diag(A))
    return np.linalg.solve(A, -J.T @ r), J


def wrong_sign(p, r, residual, h, damping=0.0):
    dp, J = newton_step(p, r, residual, h, damping)
    return -dp, J


def no_damping(p, r, residual, h, damping=0.0):
    return newton_step(p, r, residual, h, 0.0)


def test_forward_differences_fail_on_the_smallest_case():
    report = grade_newton_step(forward_differences, verbose=False)
    assert report.implemented and not report.passed
    name, ok, message = report.results[0]
    assert not ok and "1 parameter" in name and "Jacobian differs" in message
    assert "hint" in message


def test_wrong_sign_and_missing_damping_fail():
    report = grade_newton_step(wrong_sign, verbose=False)
    assert not report.passed and not report.results[0][1]
    report = grade_newton_step(no_damping, verbose=False)
    assert not report.passed
    failed = [name for name, ok, _ in report.results if not ok]
    assert failed == ["3 parameters: linear residual, damping 0.5"]


def test_a_crash_in_student_code_is_a_failed_case():
    def crashes(p, r, residual, h, damping=0.0):
        return np.linalg.solve(np.zeros((3, 3)), r), None

    report = grade_newton_step(crashes, verbose=False)
    assert report.implemented and not report.passed
    assert "raised" in report.results[0][2]
