"""Readers for the Moving AI grid benchmark files (Sturtevant 2012).

Map file: ``type octile``, ``height H``, ``width W``, ``map``, then H rows of W characters;
``.`` and ``G`` are passable, ``@``, ``O``, ``T`` (and the rare ``S``, ``W``) are not.
Scenario file: ``version 1``, then one tab-separated problem a line: bucket, map, map width,
map height, start x, start y, goal x, goal y, optimal length. Malformed input raises
:class:`MapFormatError` naming the file and the line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

PASSABLE = frozenset(".G")
BLOCKED = frozenset("@OTSW")


class MapFormatError(ValueError):
    """A malformed map or scenario file; the message gives ``file:line``."""

    def __init__(self, path, line: int, message: str):
        self.path, self.line = str(path), line
        super().__init__(f"{path}:{line}: {message}")


@dataclass
class MovingAIMap:
    """A Moving AI map: its name, size and a boolean ``passable[y, x]`` array."""

    name: str
    width: int
    height: int
    passable: np.ndarray

    def __repr__(self):
        return f"MovingAIMap({self.name!r}, {self.width} x {self.height})"


@dataclass(frozen=True)
class Scenario:
    """One benchmark problem: ``start`` and ``goal`` as (x, y), and its optimal length."""

    bucket: int
    map_name: str
    width: int
    height: int
    start: tuple
    goal: tuple
    optimal_length: float
    optimal_text: str
    line: int

    @property
    def tolerance(self) -> float:
        """How far a computed length may differ: the file's printed precision.

        ``max(1e-4, half a unit of the last printed digit)``, or a relative ``1e-5``,
        whichever is larger (``shared/benchmarks/README.md``).
        """
        text = self.optimal_text
        decimals = len(text.split(".")[1]) if "." in text else 0
        half_unit = 0.5 * 10.0 ** (-decimals)
        return max(1e-4, half_unit, 1e-5 * self.optimal_length)


def _lines(path):
    with open(path, encoding="ascii", errors="strict", newline="") as f:
        text = f.read()
    return text.replace("\r\n", "\n").replace("\r", "\n").split("\n")


def read_map(path) -> MovingAIMap:
    """Read a Moving AI ``.map`` file.

    Raises
    ------
    MapFormatError
        For a missing or bad header line, a row of the wrong length, an unknown character
        or too few rows; the message names the file and line.

    Examples
    --------
    >>> import tempfile, os
    >>> p = os.path.join(tempfile.mkdtemp(), "t.map")
    >>> _ = open(p, "w").write("type octile\\nheight 2\\nwidth 3\\nmap\\n..@\\n...\\n")
    >>> m = read_map(p); m.width, m.height, int(m.passable.sum())
    (3, 2, 5)
    """
    path = Path(path)
    try:
        lines = _lines(path)
    except UnicodeDecodeError as err:
        raise MapFormatError(path, 1, f"not an ASCII text file ({err.reason})") from None
    header = {}
    expected = ["type", "height", "width", "map"]
    for i, name in enumerate(expected):
        if i >= len(lines):
            raise MapFormatError(path, i + 1, f"missing header line {name!r}")
        parts = lines[i].split()
        if not parts or parts[0] != name:
            raise MapFormatError(path, i + 1, f"expected {name!r} header, got {lines[i]!r}")
        if name in ("height", "width"):
            if len(parts) != 2 or not parts[1].isdigit() or int(parts[1]) == 0:
                raise MapFormatError(path, i + 1, f"{name} must be a positive integer, "
                                                  f"got {lines[i]!r}")
            header[name] = int(parts[1])
        if name == "type" and (len(parts) != 2 or parts[1] != "octile"):
            raise MapFormatError(path, i + 1, f"only 'type octile' maps are supported, "
                                              f"got {lines[i]!r}")
    h, w = header["height"], header["width"]
    while lines and lines[-1] == "":  # the final newline
        lines.pop()
    rows = lines[4:4 + h]
    if len(rows) < h:
        raise MapFormatError(path, 4 + len(rows), f"expected {h} map rows, found {len(rows)}")
    passable = np.zeros((h, w), dtype=bool)
    for y, row in enumerate(rows):
        if len(row) != w:
            raise MapFormatError(path, 5 + y, f"row {y} has {len(row)} characters, "
                                              f"expected width {w}")
        for x, ch in enumerate(row):
            if ch in PASSABLE:
                passable[y, x] = True
            elif ch not in BLOCKED:
                raise MapFormatError(path, 5 + y, f"unknown map character {ch!r} at x={x}")
    for extra, rest in enumerate(lines[4 + h:]):
        if rest.strip():
            raise MapFormatError(path, 5 + h + extra, "text after the last map row")
    return MovingAIMap(path.stem if path.suffix == ".map" else path.name, w, h, passable)


def read_scen(path) -> list[Scenario]:
    """Read a Moving AI ``.scen`` file (version 1) into a list of :class:`Scenario`.

    Raises
    ------
    MapFormatError
        For a missing version line or a problem line with the wrong number of fields or a
        field that is not a number.
    """
    path = Path(path)
    lines = _lines(path)
    if not lines or lines[0].split() not in (["version", "1"], ["version", "1.0"]):
        raise MapFormatError(path, 1, f"expected 'version 1', got {lines[0] if lines else ''!r}")
    out = []
    for n, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        fields = line.split("\t")
        if len(fields) != 9:
            raise MapFormatError(path, n, f"expected 9 tab-separated fields, got {len(fields)}")
        try:
            bucket, w, h, sx, sy, gx, gy = (int(fields[i]) for i in (0, 2, 3, 4, 5, 6, 7))
            opt = float(fields[8])
        except ValueError:
            raise MapFormatError(path, n, f"non-numeric field in {line!r}") from None
        if not math.isfinite(opt) or opt < 0:
            raise MapFormatError(path, n, f"optimal length must be >= 0, got {fields[8]!r}")
        out.append(Scenario(bucket, fields[1], w, h, (sx, sy), (gx, gy), opt,
                            fields[8].strip(), n))
    return out
