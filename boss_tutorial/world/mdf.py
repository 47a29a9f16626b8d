"""The reader of DARPA's Mission Data Files (MDF): a mission over an RNDF's road network.

The 2007 Urban Challenge handed each team, shortly before each mission, a Mission Data File
(DARPA, "Route Network Definition File (RNDF) and Mission Data File (MDF) Formats", 14 March
2007): ``MDF_name``, ``RNDF``, ``format_version``, ``creation_date``, the ordered
``checkpoints`` to visit (ids the RNDF gives to some of its waypoints) and the
``speed_limits`` (``id min_mph max_mph``) of segments and zones. It is read with the RNDF
reader's tokens and errors (:mod:`.rndf`: comments, counts, ASCII numbers, a
:class:`~boss_tutorial.world.rndf.RNDFFormatError` naming file and line); speeds are
converted to m/s. A maximum of 0 mph is an error, never a silent default.

Examples
--------
>>> m = load_mission("sample")
>>> m.name, m.checkpoints[:3], round(m.speed_limits[1].max_mps, 3)
('boss_tutorial_sample_mission', [1, 8, 12], 13.411)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from .rndf import MPH, RoadNetwork, _count, _float, _int, _open, course_path, load_course


@dataclass(frozen=True)
class SpeedLimit:
    """Speed limits of a segment or zone, m/s."""

    min_mps: float
    max_mps: float

    def __post_init__(self):
        for name in ("min_mps", "max_mps"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise TypeError(f"SpeedLimit.{name} must be a number, got {value!r}")
            if not math.isfinite(value):
                raise ValueError(f"SpeedLimit.{name} must be finite, got {value!r}")
        if not 0 <= self.min_mps <= self.max_mps or self.max_mps == 0:
            raise ValueError(f"SpeedLimit needs 0 <= min_mps <= max_mps and max_mps > 0, got "
                             f"{self.min_mps!r}, {self.max_mps!r}")


@dataclass
class Mission:
    """A parsed MDF: checkpoint ids to visit in order and speed limits per segment/zone.

    ``checkpoint_lines`` gives the file line of each checkpoint entry, so a planner can say
    where an unreachable checkpoint was asked for.
    """

    name: str
    rndf_name: str
    path: str
    format_version: str | None
    creation_date: str | None
    checkpoints: list
    speed_limits: dict
    checkpoint_lines: list = field(default_factory=list)


def read_mdf(path, network: RoadNetwork | None = None) -> Mission:
    """Read a DARPA Mission Data File.

    Parameters
    ----------
    path : str or Path
        The ``.mdf`` file.
    network : RoadNetwork, optional
        When given, every checkpoint id and speed-limit id must exist in it.

    Returns
    -------
    Mission
        Checkpoint ids in order; speed limits ``id -> SpeedLimit`` in m/s.

    Raises
    ------
    RNDFFormatError
        For a malformed entry, a count mismatch, or (with ``network``) a checkpoint or
        segment/zone id the network does not have.

    Examples
    --------
    >>> m = load_mission("sample")
    >>> m.checkpoints[:3], round(m.speed_limits[1].max_mps, 3)
    ([1, 8, 12], 13.411)
    """
    path = Path(path)
    cur = _open(path)
    _, (name,) = cur.expect("MDF_name")
    _, (rndf_name,) = cur.expect("RNDF")
    header = {"format_version": None, "creation_date": None}
    while cur.peek()[1] is not None and cur.peek()[1][0] in header:
        _, tokens = cur.next("header")
        header[tokens[0]] = " ".join(tokens[1:])
    cur.expect("checkpoints", 0)
    ln_n, (t,) = cur.expect("num_checkpoints")
    n = _count(cur, t, ln_n, "num_checkpoints", 0)
    checkpoints, checkpoint_lines = [], []
    while True:
        ln, tokens = cur.next("'end_checkpoints'")
        if tokens[0] == "end_checkpoints":
            break
        if len(tokens) != 1:
            raise cur.error(f"expected one checkpoint id a line, got {' '.join(tokens)!r}", ln)
        cid = _int(cur, tokens[0], ln, "checkpoint id")
        if network is not None and cid not in network.checkpoints:
            raise cur.error(f"checkpoint {cid} is not a checkpoint of RNDF {network.name!r}", ln)
        checkpoints.append(cid)
        checkpoint_lines.append(ln)
    if len(checkpoints) != n:
        raise cur.error(f"num_checkpoints is {n} but {len(checkpoints)} checkpoints are listed",
                        ln_n)
    if n == 0:
        raise cur.error("a mission needs at least one checkpoint", ln_n)
    cur.expect("speed_limits", 0)
    ln_n, (t,) = cur.expect("num_speed_limits")
    n = _count(cur, t, ln_n, "num_speed_limits", 0)
    limits = {}
    while True:
        ln, tokens = cur.next("'end_speed_limits'")
        if tokens[0] == "end_speed_limits":
            break
        if len(tokens) != 3:
            raise cur.error(f"expected 'id min_mph max_mph', got {' '.join(tokens)!r}", ln)
        sid = _int(cur, tokens[0], ln, "segment or zone id")
        lo = _float(cur, tokens[1], ln, "min speed")
        hi = _float(cur, tokens[2], ln, "max speed")
        if lo < 0 or hi < lo or hi == 0:
            # A maximum of 0 mph would forbid driving the segment at all; DARPA's missions
            # always give a positive maximum, so 0 is an error, never a silent default.
            raise cur.error(f"speed limits need 0 <= min <= max and max > 0 mph, got "
                            f"{tokens[1]} {tokens[2]}", ln)
        if sid in limits:
            raise cur.error(f"speed limit for {sid} given twice", ln)
        if network is not None and sid not in network.segments and sid not in network.zones:
            raise cur.error(f"speed limit for {sid}, which is no segment or zone of "
                            f"{network.name!r}", ln)
        limits[sid] = SpeedLimit(lo * MPH, hi * MPH)
    if len(limits) != n:
        raise cur.error(f"num_speed_limits is {n} but {len(limits)} are listed", ln_n)
    cur.expect("end_file", 0)
    if cur.peek()[1] is not None:
        ln, tokens = cur.peek()
        raise cur.error(f"text after 'end_file': {' '.join(tokens)!r}", ln)
    return Mission(name, rndf_name, str(path), header["format_version"],
                   header["creation_date"], checkpoints, limits, checkpoint_lines)


def load_mission(name: str, network: RoadNetwork | None = None) -> Mission:
    """The project's own Mission Data File for a shipped course (checked against it)."""
    return read_mdf(course_path(name, "mdf"), network if network is not None
                    else load_course(name))
