"""Where the public benchmark data is: ``../shared/benchmarks`` beside the project.

The Moving AI maps, SBPL files and DARPA's RNDFs are not part of the package (DARPA's two
RNDFs are also shipped in ``boss_tutorial/data``). Tests, benchmarks and notebooks find them
with :func:`benchmark_dir`, which does not depend on the current directory.
"""

from __future__ import annotations

import os
from pathlib import Path

#: Environment variable that overrides the location of the benchmark folder.
ENV_VAR = "BOSS_TUTORIAL_BENCHMARKS"
#: The default: ``<project root>/../shared/benchmarks``.
DEFAULT = Path(__file__).resolve().parents[1].parent / "shared" / "benchmarks"


def benchmark_dir(*parts: str, warn: bool = False) -> Path | None:
    """The benchmark folder (or a subfolder of it), or ``None`` when it is absent.

    Parameters
    ----------
    *parts : str
        Subfolders, e.g. ``benchmark_dir("movingai")``.
    warn : bool
        Print a clear message when the folder is missing (notebooks pass True, so a reader
        knows that stand-in data is used and the numbers differ from the text).

    Examples
    --------
    >>> p = benchmark_dir("movingai")
    >>> p is None or (p / "maps").is_dir()
    True
    """
    root = Path(os.environ[ENV_VAR]) if os.environ.get(ENV_VAR) else DEFAULT
    path = root.joinpath(*parts)
    if path.is_dir():
        return path
    if warn:
        print(f"NOTE: benchmark data not found at {path} (set {ENV_VAR} to its location). "
              f"The cells below use stand-in data: their numbers differ from the text.")
    return None
