"""exercises/ is generated from solutions/ and is current; stubs replace every solution."""

import importlib.util
import subprocess
import sys
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parents[1]


def load_tool(name):
    """Import a script of tools/ (scripts, not a package) by its path."""
    spec = importlib.util.spec_from_file_location(name, ROOT / "tools" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


strip_solutions = load_tool("make_exercises").strip_solutions


def test_exercises_are_current():
    run = subprocess.run([sys.executable, str(ROOT / "tools" / "make_exercises.py"), "--check"],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr


def test_every_solution_has_an_exercise_without_the_solution():
    solutions = sorted((ROOT / "solutions").glob("*.ipynb"))
    assert solutions
    for path in solutions:
        ex = nbformat.read(ROOT / "exercises" / path.name, as_version=4)
        code = "\n".join(c.source for c in ex.cells if c.cell_type == "code")
        assert "### BEGIN SOLUTION" not in code and "NotImplementedError" in code, path.name
        assert all(not c.get("outputs") for c in ex.cells if c.cell_type == "code")


def test_strip_solutions_keeps_signature_and_indentation():
    src = "def f(x):\n    '''doc'''\n    ### BEGIN SOLUTION\n    return x\n    ### END SOLUTION\n"
    out = strip_solutions(src, "t")
    assert out.startswith("def f(x):\n    '''doc'''\n    # YOUR CODE HERE\n    raise Not")
    assert "return x" not in out
