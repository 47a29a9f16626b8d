"""Build the course site: every executed notebook as a static page that works offline.

Usage::

    python tools/build_site.py [--out build/site]

Stages a Sphinx source tree in ``build/site-src`` (the configuration in ``docs/site_conf.py``,
the notebooks, exercises and solutions as they are committed, an index that follows the
README's table of notebooks, MathJax copied from the ``jupyter-server-mathjax`` package)
and runs ``sphinx-build`` with ``myst-nb``. Nothing is executed: the pages show the stored
outputs (``tools/run_notebook.py`` makes them). Needs the ``site`` extra
(``pip install -e '.[site]'``).
"""

from __future__ import annotations

import argparse
import base64
import re
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SECTIONS = [("notebooks", "The notebooks"), ("exercises", "Exercises"),
            ("solutions", "Solutions")]


def readme_table(readme: Path) -> list:
    """(notebook name, what it teaches) for each row of the README's table of notebooks."""
    rows = []
    for line in readme.read_text(encoding="utf-8").splitlines():
        m = re.match(r"\|\s*`(\d\d_\w+)`\s*\|\s*(.+?)\s*\|\s*$", line)
        if m:
            rows.append((m.group(1), m.group(2)))
    if not rows:
        raise ValueError(f"{readme}: no table of notebooks (rows like | `01_astar` | ... |)")
    return rows


def title_of(nb_path: Path) -> str:
    """The notebook's first Markdown heading (its page title)."""
    import json

    nb = json.loads(nb_path.read_text(encoding="utf-8"))
    for cell in nb["cells"]:
        if cell["cell_type"] == "markdown":
            for line in "".join(cell["source"]).splitlines():
                if line.startswith("# "):
                    return line[2:].strip()
    return nb_path.stem


def index_page(src: Path) -> str:
    """The site's front page: the README's table, then the exercises and the solutions."""
    lines = ["# Boss tutorial: the planning stack of CMU's Urban Challenge winner", "",
             "An open course on the planners of Boss, the car that won the 2007 DARPA Urban",
             "Challenge: A\\*, ARA\\*, D\\* Lite, Anytime D\\*, trajectory generation, velocity",
             "profiles, the world model, mission planning, the behavioral executive, on-road",
             "and lattice planning, and the whole stack together, driving a mission on the",
             "road network of the 2007 Final Event. These pages are the",
             "notebooks as they were last run: the animations play here; the widgets show",
             "the figure of their default settings (run the notebook to move them).", "",
             "## The notebooks", "", "| notebook | what it teaches |", "|---|---|"]
    for name, what in readme_table(ROOT / "README.md"):
        page = src / "notebooks" / f"{name}.ipynb"
        if not page.exists():
            raise FileNotFoundError(f"README lists {name}, but {page} is missing")
        lines.append(f"| [{title_of(page)}](notebooks/{name}.ipynb) | {what} |")
    for folder, heading in SECTIONS[1:]:
        lines += ["", f"## {heading}", ""]
        if folder == "solutions":
            lines += ["The exercise notebooks with their answers filled in.", ""]
        for page in sorted((src / folder).glob("*.ipynb")):
            lines.append(f"* [{title_of(page)}]({folder}/{page.name})")
    for folder, heading in SECTIONS:
        lines += ["", "```{toctree}", f":caption: {heading}", ":hidden:", ":maxdepth: 1", ""]
        lines += [f"{folder}/{p.stem}" for p in sorted((src / folder).glob("*.ipynb"))]
        lines += ["```"]
    return "\n".join(lines) + "\n"


def stage(src: Path) -> None:
    """Lay out the Sphinx source tree in ``src`` (replacing what was there)."""
    import jupyter_server_mathjax

    if src.exists():
        shutil.rmtree(src)
    src.mkdir(parents=True)
    shutil.copy(ROOT / "docs" / "site_conf.py", src / "conf.py")
    for folder, _ in SECTIONS:
        (src / folder).mkdir()
        for nb in sorted((ROOT / folder).glob("*.ipynb")):
            shutil.copy(nb, src / folder / nb.name)
    mathjax = Path(jupyter_server_mathjax.__file__).parent / "static"
    shutil.copytree(mathjax, src / "_static" / "mathjax",
                    ignore=shutil.ignore_patterns("SVG", "*.md"))
    # a 1 x 1 icon, so the browser does not ask for a missing /favicon.ico
    (src / "_static" / "favicon.png").write_bytes(base64.b64decode(
        "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNk+M9QDwADhgGAWjR9awAAAABJRU5ErkJggg=="))
    (src / "index.md").write_text(index_page(src), encoding="utf-8")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="build the course site")
    ap.add_argument("--out", default=str(ROOT / "build" / "site"))
    ap.add_argument("--src", default=str(ROOT / "build" / "site-src"))
    args = ap.parse_args(argv)
    src, out = Path(args.src), Path(args.out)
    stage(src)
    if out.exists():
        shutil.rmtree(out)
    # Sphinx's pickled doctrees stay beside the sources, not in the site
    cmd = [sys.executable, "-m", "sphinx", "-b", "html", "-q", "-j", "2",
           "-d", str(src / ".doctrees"), str(src), str(out)]
    done = subprocess.run(cmd)
    if done.returncode == 0:
        pages = sorted(out.rglob("*.html"))
        size = sum(p.stat().st_size for p in out.rglob("*") if p.is_file())
        print(f"site: {len(pages)} pages, {size / 2**20:.1f} MB in {out}")
    return done.returncode


if __name__ == "__main__":
    sys.exit(main())
