"""Execute notebooks in place from a fresh kernel, and keep them small.

Usage::

    python tools/run_notebook.py notebooks/01_astar.ipynb [more.ipynb ...]

Runs every cell top to bottom (as CI does), stores the outputs, then drops outputs that
would bloat the repository: any single output over ``--max-kb`` (default 150 KB; a
``to_jshtml`` animation is megabytes) is replaced by a one-line note, unless its cell
is marked ``# NBVAL_CHECK_OUTPUT``. Widget state is not stored. Prints each notebook's
time and size.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient


def output_size(out) -> int:
    return len(json.dumps(out))


def shrink(nb, max_bytes: int) -> int:
    dropped = 0
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        cell.metadata.pop("execution", None)
        if "NBVAL_CHECK_OUTPUT" in cell.source:
            continue
        kept = []
        for out in cell.get("outputs", []):
            if output_size(out) > max_bytes:
                dropped += 1
                kept.append(nbformat.v4.new_output(
                    "stream", name="stdout",
                    text="[large output not stored; run the cell to see it]\n"))
            else:
                kept.append(out)
        cell.outputs = kept
    nb.metadata.pop("widgets", None)
    return dropped


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="execute notebooks in place")
    ap.add_argument("paths", nargs="+")
    ap.add_argument("--max-kb", type=int, default=150)
    ap.add_argument("--timeout", type=int, default=600)
    args = ap.parse_args(argv)
    # The kernel must use the inline backend, or figures are never stored: a
    # MPLBACKEND=Agg inherited from the shell would silently drop every plot.
    os.environ.pop("MPLBACKEND", None)
    for p in args.paths:
        path = Path(p)
        nb = nbformat.read(path, as_version=4)
        t0 = time.perf_counter()
        NotebookClient(nb, timeout=args.timeout, kernel_name="python3",
                       resources={"metadata": {"path": str(path.parent)}}).execute()
        dt = time.perf_counter() - t0
        dropped = shrink(nb, args.max_kb * 1024)
        nbformat.write(nb, path)
        size = path.stat().st_size / 1024
        print(f"{path}: ran in {dt:.1f} s, {size:.0f} KB, {dropped} large outputs dropped")
    return 0


if __name__ == "__main__":
    sys.exit(main())
