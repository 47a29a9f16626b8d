"""Shared test fixtures: where the public benchmark data lives."""

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: ../shared/benchmarks beside the project root (DESIGN.md: read by a relative path).
BENCHMARKS = ROOT.parent / "shared" / "benchmarks"


@pytest.fixture(scope="session")
def benchmarks() -> Path:
    """The benchmark folder; skips the test with a clear message when it is absent."""
    if not BENCHMARKS.is_dir():
        pytest.skip(f"benchmark data not found at {BENCHMARKS} (expected ../shared/benchmarks "
                    f"beside the project root)")
    return BENCHMARKS
