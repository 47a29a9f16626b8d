"""The reader of DARPA's Route Network Definition Files (RNDF); the MDF reader is :mod:`.mdf`.

The 2007 Urban Challenge gave every team two text files (DARPA, "Route Network Definition
File (RNDF) and Mission Data File (MDF) Formats", 14 March 2007):

RNDF, the road network
    a header (``RNDF_name``, ``num_segments``, ``num_zones``, ``format_version``,
    ``creation_date``), then **segments** (``segment N`` ... ``end_segment``) of **lanes**
    (``lane N.L`` ... ``end_lane``: ``num_waypoints``, ``lane_width`` in feet,
    ``left_boundary`` / ``right_boundary``, ``checkpoint N.L.W id``, ``stop N.L.W``,
    ``exit N.L.W M.K.V`` and one line ``N.L.W latitude longitude`` per waypoint), then
    **zones** (``zone Z`` ... ``end_zone``: ``num_spots``, ``zone_name``, a ``perimeter Z.0``
    of points ``Z.0.P`` with their exits, and parking ``spot Z.S`` blocks of two waypoints
    ``Z.S.1``, ``Z.S.2``, one of them usually a checkpoint), and ``end_file``. Comments are
    ``/* ... */`` (they may span lines). Fields are separated by tabs or spaces.
MDF, the mission
    read by :func:`boss_tutorial.world.mdf.read_mdf`, with the same tokens and errors.

Units and frame
---------------
Lane and spot widths are converted from feet to metres (``FOOT = 0.3048`` m) and speeds from
mph to m/s (``MPH = 0.44704`` m/s) as they are read. Latitude and longitude are projected
to local metres with a **local tangent-plane (equirectangular) projection** about the mean
of every point in the file, ``(lat0, lon0)``::

    x = N(lat0) * cos(lat0) * (lon - lon0)      (east, metres)
    y = M(lat0) * (lat - lat0)                  (north, metres)

with ``N`` and ``M`` the WGS84 prime-vertical and meridional radii of curvature at
``lat0`` (angles in radians). Over a course a few kilometres across the error is a few
centimetres, far below the waypoints' own accuracy.

The road graph
--------------
:func:`read_rndf` also builds ``RoadNetwork.graph``, a :class:`networkx.DiGraph`:

* nodes: every lane waypoint (``"1.1.3"``), every perimeter point (``"61.0.2"``) and every
  spot waypoint (``"61.1.2"``), with attributes ``xy`` (metres), ``kind`` (``"lane"``,
  ``"perimeter"`` or ``"spot"``), ``lane`` (the lane, perimeter or spot id: ``"1.1"``,
  ``"61.0"``, ``"61.1"``), ``checkpoint_id`` (int or None), ``is_stop`` (bool);
* edges with attributes ``kind``, ``length`` (straight-line metres) and ``base_cost``
  (``search.costs.edge_cost(length)``, integer, COST_SCALE per metre):

  ``"lane"``  W -> W+1 along each lane, in the order the waypoints are listed;
  ``"exit"``  every ``exit`` line: an exit waypoint or perimeter point to its entry;
  ``"zone"``  inside a zone, from each *entry* perimeter point (the target of an exit into
  the zone) to each spot's first waypoint and each *exit* perimeter point (the source of an
  exit out of it), and from each spot's first waypoint to every other spot and every exit
  point, straight-line through the lot (the lattice planner drives it in practice);
  ``"spot"``  ``Z.S.1 -> Z.S.2`` (pull in) and ``Z.S.2 -> Z.S.1`` (back out).

Lane changes and U-turns are not in the file; :mod:`boss_tutorial.mission.planner` adds them.

Errors
------
A malformed file raises :class:`RNDFFormatError` (a ``ValueError``) whose message starts
with ``file:line`` and whose ``path`` and ``line`` attributes say where: an unknown keyword,
a count that does not match what is listed (``num_lanes``, ``num_waypoints``,
``num_segments``, ``num_spots``, ...), a missing lane, a waypoint id out of order, an exit,
stop or checkpoint naming a waypoint that does not exist, a duplicate checkpoint id, a
second checkpoint id on one waypoint, a count larger than the file could hold, a number
that is not an ASCII decimal (:mod:`boss_tutorial.world.tokens`), a non-ASCII byte (a
UTF-8 byte-order mark is skipped).

Examples
--------
>>> net = load_course("sample")
>>> len(net.segments), len(net.zones), net.graph.nodes["1.1.1"]["kind"]
(13, 1, 'lane')
>>> net.checkpoints[7], net.graph.nodes["2.1.5"]["is_stop"]
('2.1.2', True)
>>> round(net.lanes["1.1"].width_m, 4)
3.6576
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import networkx as nx

from ..paths import data_path
from ..search.costs import edge_cost
from .tokens import TokenError, parse_float, parse_int, read_text

#: One international foot in metres.
FOOT = 0.3048
#: One mile per hour in metres per second.
MPH = 0.44704
#: WGS84 semi-major axis (m) and first eccentricity squared.
WGS84_A = 6378137.0
WGS84_E2 = 6.69437999014e-3

#: The courses shipped in ``boss_tutorial/data``: name -> (RNDF file, MDF file).
COURSES = {
    "sample": ("sample_rndf_rev1.5.rndf", "sample_mission.mdf"),
    "final_event": ("uce_final_event_2007.rndf", "final_event_mission.mdf"),
}

# ASCII digits only (``\d`` would take any Unicode digit), as many as parse_int allows
_ID3 = re.compile(r"([0-9]{1,18})\.([0-9]{1,18})\.([0-9]{1,18})")
_ID2 = re.compile(r"([0-9]{1,18})\.([0-9]{1,18})")


class RNDFFormatError(ValueError):
    """A malformed RNDF or MDF; the message starts with ``file:line``.

    Attributes
    ----------
    path : str
        The file.
    line : int
        The 1-based line of the offending entry.
    """

    def __init__(self, path, line: int, message: str):
        self.path, self.line = str(path), int(line)
        super().__init__(f"{path}:{line}: {message}")


# --------------------------------------------------------------------------- data
@dataclass(frozen=True)
class Waypoint:
    """A point of the network: ``id`` like ``"1.2.3"``, WGS84 degrees, local metres."""

    id: str
    lat: float
    lon: float
    xy: tuple = (0.0, 0.0)
    line: int = 0


@dataclass(frozen=True)
class Exit:
    """An ``exit`` line: from an exit waypoint/perimeter point to an entry."""

    src: str
    dst: str
    line: int = 0


@dataclass
class Lane:
    """A lane ``segment.number``: its waypoints in driving order and its markings."""

    id: str
    segment: int
    number: int
    waypoints: list
    width_m: float | None = None
    left_boundary: str | None = None
    right_boundary: str | None = None
    checkpoints: dict = field(default_factory=dict)  # waypoint id -> checkpoint id
    stops: list = field(default_factory=list)
    exits: list = field(default_factory=list)
    line: int = 0


@dataclass
class Segment:
    """A road: ``id``, its name and its lanes (in the order of their numbers)."""

    id: int
    name: str | None
    lanes: list
    line: int = 0


@dataclass
class Perimeter:
    """The boundary ``Z.0`` of a zone: its points in order and the exits leaving it."""

    id: str
    points: list
    exits: list = field(default_factory=list)
    line: int = 0


@dataclass
class Spot:
    """A parking spot ``Z.S``: two waypoints (``Z.S.1`` at the aisle, ``Z.S.2`` inside)."""

    id: str
    waypoints: list
    width_m: float | None = None
    checkpoints: dict = field(default_factory=dict)
    line: int = 0


@dataclass
class Zone:
    """A zone (parking lot, open area): its perimeter and its parking spots."""

    id: int
    name: str | None
    perimeter: Perimeter
    spots: list
    line: int = 0


@dataclass
class RoadNetwork:
    """A parsed RNDF: the file's contents and the road graph built from them.

    Attributes
    ----------
    name, path, format_version, creation_date : str
        From the header.
    segments, zones : dict
        ``id -> Segment`` / ``id -> Zone``, in file order.
    lanes : dict
        ``"N.L" -> Lane``.
    waypoints : dict
        Every point (lane waypoints, perimeter points, spot waypoints): ``id -> Waypoint``.
    checkpoints : dict
        ``checkpoint id -> waypoint id``.
    stops : set
        Waypoint ids that carry a stop line.
    exits : list of Exit
        Every exit line, lanes and perimeters, in file order.
    origin : tuple
        ``(lat0, lon0)`` of the projection, degrees.
    graph : networkx.DiGraph
        The road graph (see the module docstring).
    """

    name: str
    path: str
    format_version: str | None
    creation_date: str | None
    segments: dict
    zones: dict
    lanes: dict
    waypoints: dict
    checkpoints: dict
    stops: set
    exits: list
    origin: tuple
    graph: nx.DiGraph

    def xy(self, node: str) -> tuple:
        """Local coordinates (m) of a node."""
        return self.waypoints[node].xy

    def __repr__(self):
        return (f"RoadNetwork({self.name!r}, {len(self.segments)} segments, "
                f"{len(self.lanes)} lanes, {len(self.zones)} zones, "
                f"{self.graph.number_of_nodes()} nodes, {self.graph.number_of_edges()} edges)")


# --------------------------------------------------------------------------- lexing
def _read_lines(path) -> list:
    """Return ``(line number, tokens)`` for every non-empty line, comments removed."""
    path = Path(path)
    raw_lines = read_text(path, lambda line, message: RNDFFormatError(path, line, message))
    out, in_comment, comment_start = [], False, 0
    for number, raw in enumerate(raw_lines, 1):
        kept, i = [], 0
        while i < len(raw):
            if in_comment:
                j = raw.find("*/", i)
                if j < 0:
                    i = len(raw)
                else:
                    in_comment, i = False, j + 2
            else:
                j = raw.find("/*", i)
                if j < 0:
                    kept.append(raw[i:])
                    i = len(raw)
                else:
                    kept.append(raw[i:j])
                    in_comment, comment_start, i = True, number, j + 2
        tokens = " ".join(kept).split()
        if tokens:
            out.append((number, tokens))
    if in_comment:
        raise RNDFFormatError(path, comment_start, "comment '/*' is never closed by '*/'")
    return out


class _Cursor:
    """Walks the token lines of one file and raises errors that name file and line."""

    def __init__(self, path, lines):
        self.path, self.lines, self.i = path, lines, 0

    def error(self, message, line=None):
        if line is None:
            line = self.lines[min(self.i, len(self.lines) - 1)][0] if self.lines else 1
        return RNDFFormatError(self.path, line, message)

    def peek(self):
        return self.lines[self.i] if self.i < len(self.lines) else (None, None)

    def next(self, what):
        if self.i >= len(self.lines):
            last = self.lines[-1][0] if self.lines else 1
            raise RNDFFormatError(self.path, last, f"file ended, expected {what}")
        item = self.lines[self.i]
        self.i += 1
        return item

    def expect(self, keyword, nargs=1):
        """Read a ``keyword arg...`` line and return ``(line, args)``."""
        line, tokens = self.next(f"'{keyword}'")
        if tokens[0] != keyword:
            raise self.error(f"expected '{keyword}', got {' '.join(tokens)!r}", line)
        if nargs is not None and len(tokens) - 1 != nargs:
            raise self.error(f"'{keyword}' takes {nargs} value(s), got {' '.join(tokens)!r}",
                             line)
        return line, tokens[1:]


def _open(path: Path) -> _Cursor:
    """A cursor over the token lines of ``path`` (an RNDF or an MDF); an empty file is an
    error."""
    lines = _read_lines(path)
    if not lines:
        raise RNDFFormatError(path, 1, "empty file")
    return _Cursor(path, lines)


def _int(cur, text, line, what):
    try:
        return parse_int(text, what)
    except TokenError as err:
        raise cur.error(str(err), line) from None


def _count(cur, text, line, what, minimum=1):
    """A count from a header (``num_lanes``, ``num_waypoints``, ...): at least ``minimum``
    (DARPA's document: ``integer > 0``, or ``>= 0`` for zones, spots and speed limits) and
    no more than the file has lines, since every item it counts takes a line of its own.
    The bound is checked here, before anything is built from the count."""
    n = _int(cur, text, line, what)
    if n < minimum:
        raise cur.error(f"{what} must be >= {minimum}, got {n}", line)
    if n > len(cur.lines):
        raise cur.error(f"{what} is {n}, more than the {len(cur.lines)} lines of the file "
                        f"could hold", line)
    return n


def _float(cur, text, line, what, **bounds):
    try:
        return parse_float(text, what, **bounds)
    except TokenError as err:
        raise cur.error(str(err), line) from None


def _point(cur, line, tokens, expected_id, kind):
    """A ``Z.L.W lat lon`` line whose id must be ``expected_id``."""
    if len(tokens) != 3 or not _ID3.fullmatch(tokens[0]):
        raise cur.error(f"expected {kind} '{expected_id} latitude longitude', "
                        f"got {' '.join(tokens)!r}", line)
    if tokens[0] != expected_id:
        raise cur.error(f"expected {kind} {expected_id}, got {tokens[0]} "
                        f"(waypoints are numbered 1, 2, ... in order)", line)
    lat = _float(cur, tokens[1], line, "latitude", minimum=-90.0, maximum=90.0)
    lon = _float(cur, tokens[2], line, "longitude", minimum=-180.0, maximum=180.0)
    return Waypoint(tokens[0], lat, lon, line=line)


def _id3(cur, text, line, what):
    if not _ID3.fullmatch(text):
        raise cur.error(f"{what} must be an id like 1.2.3, got {text!r}", line)
    return text


def _one_checkpoint(cur, checkpoints, wid, line):
    """A waypoint is a checkpoint at most once.

    DARPA's RNDF document makes a checkpoint a waypoint *named* by one checkpoint id
    (``checkpoint waypoint_id checkpoint_id``), and an MDF lists those ids; a second id on
    the same waypoint is a contradiction, not an alias, so it is a format error rather
    than a silent overwrite of the first.
    """
    if wid in checkpoints:
        first, first_line = checkpoints[wid]
        raise cur.error(f"waypoint {wid} is already checkpoint {first} (line {first_line}); "
                        f"a waypoint carries one checkpoint id", line)


# --------------------------------------------------------------------------- RNDF
def _parse_lane(cur, segment_id, expected_number):
    line, args = cur.next("'lane'")
    if args[0] != "lane":
        raise cur.error(f"segment {segment_id}: expected 'lane {segment_id}."
                        f"{expected_number}', got {' '.join(args)!r}", line)
    if len(args) != 2 or not _ID2.fullmatch(args[1]):
        raise cur.error(f"'lane' needs an id like {segment_id}.1, got {' '.join(args)!r}", line)
    lane_id = args[1]
    if lane_id != f"{segment_id}.{expected_number}":
        raise cur.error(f"expected lane {segment_id}.{expected_number} in segment "
                        f"{segment_id}, got lane {lane_id}", line)
    lane = Lane(lane_id, segment_id, expected_number, [], line=line)
    num_waypoints, num_line = None, line
    while True:
        ln, tokens = cur.next(f"'end_lane' of lane {lane_id}")
        key = tokens[0]
        if key == "end_lane":
            break
        if _ID3.fullmatch(key):
            wp = _point(cur, ln, tokens, f"{lane_id}.{len(lane.waypoints) + 1}", "waypoint")
            lane.waypoints.append(wp)
            continue
        if lane.waypoints:
            raise cur.error(f"lane {lane_id}: {key!r} after the waypoints "
                            f"(expected a waypoint or 'end_lane')", ln)
        if key == "num_waypoints" and len(tokens) == 2:
            num_waypoints, num_line = _count(cur, tokens[1], ln, "num_waypoints", 0), ln
        elif key == "lane_width" and len(tokens) == 2:
            lane.width_m = _float(cur, tokens[1], ln, "lane_width", minimum=0.0) * FOOT
        elif key in ("left_boundary", "right_boundary") and len(tokens) == 2:
            setattr(lane, key, tokens[1])
        elif key == "checkpoint" and len(tokens) == 3:
            wid = _id3(cur, tokens[1], ln, "checkpoint waypoint")
            _one_checkpoint(cur, lane.checkpoints, wid, ln)
            lane.checkpoints[wid] = (_int(cur, tokens[2], ln, "checkpoint id"), ln)
        elif key == "stop" and len(tokens) == 2:
            lane.stops.append((_id3(cur, tokens[1], ln, "stop waypoint"), ln))
        elif key == "exit" and len(tokens) == 3:
            lane.exits.append(Exit(_id3(cur, tokens[1], ln, "exit waypoint"),
                                   _id3(cur, tokens[2], ln, "entry waypoint"), ln))
        elif key in ("num_waypoints", "lane_width", "left_boundary", "right_boundary",
                     "checkpoint", "stop", "exit"):
            raise cur.error(f"lane {lane_id}: malformed {key!r} line {' '.join(tokens)!r}", ln)
        else:
            raise cur.error(f"lane {lane_id}: unknown keyword {key!r}", ln)
    if num_waypoints is None:
        raise cur.error(f"lane {lane_id} has no 'num_waypoints'", line)
    if num_waypoints != len(lane.waypoints):
        raise cur.error(f"lane {lane_id}: num_waypoints is {num_waypoints} but "
                        f"{len(lane.waypoints)} waypoints are listed", num_line)
    if num_waypoints == 0:
        raise cur.error(f"lane {lane_id} has no waypoints", num_line)
    return lane


def _parse_segment(cur):
    line, args = cur.expect("segment")
    sid = _int(cur, args[0], line, "segment id")
    ln, (n_text,) = cur.expect("num_lanes")
    num_lanes = _count(cur, n_text, ln, "num_lanes")
    name = None
    if cur.peek()[1] is not None and cur.peek()[1][0] == "segment_name":
        _, tokens = cur.next("segment_name")
        name = " ".join(tokens[1:]) or None
    lanes = []
    while True:
        ln2, tokens = cur.peek()
        if tokens is None:
            raise cur.error(f"segment {sid} is not closed by 'end_segment'", line)
        if tokens[0] == "end_segment":
            cur.next("end_segment")
            break
        if tokens[0] != "lane":
            raise cur.error(f"segment {sid}: unknown keyword {tokens[0]!r} "
                            f"(expected 'lane' or 'end_segment')", ln2)
        if len(lanes) == num_lanes:
            raise cur.error(f"segment {sid}: num_lanes is {num_lanes} but another lane "
                            f"{tokens[1] if len(tokens) > 1 else ''} is listed", ln2)
        lanes.append(_parse_lane(cur, sid, len(lanes) + 1))
    if len(lanes) != num_lanes:
        missing = ", ".join(f"{sid}.{k}" for k in range(len(lanes) + 1,
                                                         min(num_lanes, len(lanes) + 3) + 1))
        if num_lanes > len(lanes) + 3:
            missing += ", ..."
        raise cur.error(f"segment {sid}: num_lanes is {num_lanes} but only {len(lanes)} "
                        f"lane(s) are listed; missing lane {missing}", ln)
    return Segment(sid, name, lanes, line)


def _parse_zone(cur):
    line, args = cur.expect("zone")
    zid = _int(cur, args[0], line, "zone id")
    ln_spots, (n_text,) = cur.expect("num_spots")
    num_spots = _count(cur, n_text, ln_spots, "num_spots", 0)
    name = None
    if cur.peek()[1] is not None and cur.peek()[1][0] == "zone_name":
        _, tokens = cur.next("zone_name")
        name = " ".join(tokens[1:]) or None
    pline, (pid,) = cur.expect("perimeter")
    if pid != f"{zid}.0":
        raise cur.error(f"zone {zid}: perimeter must be {zid}.0, got {pid}", pline)
    perimeter = Perimeter(pid, [], line=pline)
    num_points, num_line = None, pline
    while True:
        ln, tokens = cur.next(f"'end_perimeter' of zone {zid}")
        key = tokens[0]
        if key == "end_perimeter":
            break
        if _ID3.fullmatch(key):
            perimeter.points.append(
                _point(cur, ln, tokens, f"{pid}.{len(perimeter.points) + 1}", "perimeter point"))
        elif perimeter.points:
            raise cur.error(f"perimeter {pid}: {key!r} after the points", ln)
        elif key == "num_perimeterpoints" and len(tokens) == 2:
            num_points, num_line = _count(cur, tokens[1], ln, "num_perimeterpoints"), ln
        elif key == "exit" and len(tokens) == 3:
            perimeter.exits.append(Exit(_id3(cur, tokens[1], ln, "exit point"),
                                        _id3(cur, tokens[2], ln, "entry waypoint"), ln))
        else:
            raise cur.error(f"perimeter {pid}: unknown keyword {key!r}", ln)
    if num_points is None:
        raise cur.error(f"perimeter {pid} has no 'num_perimeterpoints'", pline)
    if num_points != len(perimeter.points):
        raise cur.error(f"perimeter {pid}: num_perimeterpoints is {num_points} but "
                        f"{len(perimeter.points)} points are listed", num_line)
    spots = []
    while True:
        ln, tokens = cur.next(f"'end_zone' of zone {zid}")
        if tokens[0] == "end_zone":
            break
        if tokens[0] != "spot":
            raise cur.error(f"zone {zid}: unknown keyword {tokens[0]!r} "
                            f"(expected 'spot' or 'end_zone')", ln)
        expected = f"{zid}.{len(spots) + 1}"
        if len(tokens) != 2 or tokens[1] != expected:
            raise cur.error(f"zone {zid}: expected 'spot {expected}', got "
                            f"{' '.join(tokens)!r}", ln)
        spot = Spot(expected, [], line=ln)
        while True:
            ln2, tk = cur.next(f"'end_spot' of spot {expected}")
            if tk[0] == "end_spot":
                break
            if _ID3.fullmatch(tk[0]):
                spot.waypoints.append(_point(cur, ln2, tk,
                                             f"{expected}.{len(spot.waypoints) + 1}",
                                             "spot waypoint"))
            elif tk[0] == "spot_width" and len(tk) == 2:
                spot.width_m = _float(cur, tk[1], ln2, "spot_width", minimum=0.0) * FOOT
            elif tk[0] == "checkpoint" and len(tk) == 3:
                wid = _id3(cur, tk[1], ln2, "checkpoint waypoint")
                _one_checkpoint(cur, spot.checkpoints, wid, ln2)
                spot.checkpoints[wid] = (_int(cur, tk[2], ln2, "checkpoint id"), ln2)
            else:
                raise cur.error(f"spot {expected}: unknown keyword {tk[0]!r}", ln2)
        if len(spot.waypoints) != 2:
            raise cur.error(f"spot {expected} must have 2 waypoints, "
                            f"got {len(spot.waypoints)}", ln)
        spots.append(spot)
    if len(spots) != num_spots:
        raise cur.error(f"zone {zid}: num_spots is {num_spots} but {len(spots)} spots "
                        f"are listed", ln_spots)
    return Zone(zid, name, perimeter, spots, line)


def local_projection(lat0: float, lon0: float):
    """The equirectangular (local tangent-plane) projection about ``(lat0, lon0)``.

    Returns
    -------
    callable
        ``project(lat, lon) -> (x_east_m, y_north_m)``.

    Examples
    --------
    >>> p = local_projection(0.0, 0.0)
    >>> x, y = p(0.0, 1.0); round(x)        # one degree of longitude on the equator
    111319
    """
    phi = math.radians(lat0)
    s2 = math.sin(phi) ** 2
    n_radius = WGS84_A / math.sqrt(1 - WGS84_E2 * s2)
    m_radius = WGS84_A * (1 - WGS84_E2) / (1 - WGS84_E2 * s2) ** 1.5
    kx = n_radius * math.cos(phi) * math.pi / 180.0
    ky = m_radius * math.pi / 180.0

    def project(lat: float, lon: float) -> tuple:
        return (kx * (lon - lon0), ky * (lat - lat0))

    return project


def read_rndf(path) -> RoadNetwork:
    """Read a DARPA RNDF and build its road graph.

    Parameters
    ----------
    path : str or Path
        The ``.rndf`` file.

    Returns
    -------
    RoadNetwork
        Segments, lanes, zones, waypoints in local metres, and ``graph``.

    Raises
    ------
    RNDFFormatError
        For any malformed entry; ``err.path`` and ``err.line`` say where.

    Examples
    --------
    >>> import tempfile, os
    >>> text = '''RNDF_name tiny
    ... num_segments 1
    ... num_zones 0
    ... segment 1
    ... num_lanes 1
    ... lane 1.1
    ... num_waypoints 2
    ... lane_width 12 /* feet */
    ... 1.1.1 40.0 -80.0
    ... 1.1.2 40.0 -79.999
    ... end_lane
    ... end_segment
    ... end_file
    ... '''
    >>> p = os.path.join(tempfile.mkdtemp(), "tiny.rndf"); _ = open(p, "w").write(text)
    >>> net = read_rndf(p)
    >>> e = net.graph.edges["1.1.1", "1.1.2"]; e["kind"], round(e["length"], 2)
    ('lane', 85.39)
    """
    path = Path(path)
    cur = _open(path)
    _, (name,) = cur.expect("RNDF_name")
    ln_seg, (t,) = cur.expect("num_segments")
    num_segments = _count(cur, t, ln_seg, "num_segments")
    ln_zone, (t,) = cur.expect("num_zones")
    num_zones = _count(cur, t, ln_zone, "num_zones", 0)
    header = {"format_version": None, "creation_date": None}
    while cur.peek()[1] is not None and cur.peek()[1][0] in header:
        ln, tokens = cur.next("header")
        header[tokens[0]] = " ".join(tokens[1:])
    segments, zones = {}, {}
    while True:
        ln, tokens = cur.peek()
        if tokens is None:
            raise cur.error("file ended without 'end_file'")
        key = tokens[0]
        if key == "end_file":
            cur.next("end_file")
            break
        if key == "segment":
            if zones:
                raise cur.error("segments must come before zones", ln)
            seg = _parse_segment(cur)
            if seg.id in segments:
                raise cur.error(f"segment {seg.id} is defined twice", seg.line)
            if seg.id != len(segments) + 1:
                raise cur.error(f"expected segment {len(segments) + 1}, got segment {seg.id}",
                                seg.line)
            segments[seg.id] = seg
        elif key == "zone":
            zone = _parse_zone(cur)
            if zone.id in zones or zone.id in segments:
                raise cur.error(f"zone id {zone.id} is already used", zone.line)
            zones[zone.id] = zone
        else:
            raise cur.error(f"unknown keyword {key!r} (expected 'segment', 'zone' or "
                            f"'end_file')", ln)
    if cur.peek()[1] is not None:
        ln, tokens = cur.peek()
        raise cur.error(f"text after 'end_file': {' '.join(tokens)!r}", ln)
    if len(segments) != num_segments:
        raise RNDFFormatError(path, ln_seg, f"num_segments is {num_segments} but "
                                            f"{len(segments)} segments are listed")
    if len(zones) != num_zones:
        raise RNDFFormatError(path, ln_zone, f"num_zones is {num_zones} but {len(zones)} "
                                             f"zones are listed")
    return _assemble(path, name, header, segments, zones)


def _assemble(path, name, header, segments, zones) -> RoadNetwork:
    """Project the points, check every cross-reference, build the graph."""
    raw = []  # (point, kind, owner id)
    for seg in segments.values():
        for lane in seg.lanes:
            raw += [(w, "lane", lane.id) for w in lane.waypoints]
    for zone in zones.values():
        raw += [(w, "perimeter", zone.perimeter.id) for w in zone.perimeter.points]
        for spot in zone.spots:
            raw += [(w, "spot", spot.id) for w in spot.waypoints]
    if not raw:
        raise RNDFFormatError(path, 1, "the network has no waypoints or perimeter points")
    lat0 = sum(w.lat for w, _, _ in raw) / len(raw)
    lon0 = sum(w.lon for w, _, _ in raw) / len(raw)
    project = local_projection(lat0, lon0)
    waypoints, kind_of, owner_of = {}, {}, {}
    for w, kind, owner in raw:
        waypoints[w.id] = Waypoint(w.id, w.lat, w.lon, project(w.lat, w.lon), w.line)
        kind_of[w.id], owner_of[w.id] = kind, owner
    lanes = {}
    for seg in segments.values():
        for lane in seg.lanes:
            lane.waypoints = [waypoints[w.id] for w in lane.waypoints]
            lanes[lane.id] = lane
    for zone in zones.values():
        zone.perimeter.points = [waypoints[w.id] for w in zone.perimeter.points]
        for spot in zone.spots:
            spot.waypoints = [waypoints[w.id] for w in spot.waypoints]

    def fail(line, message):
        raise RNDFFormatError(path, line, message)

    # Cross-references: checkpoints, stops and exits must name existing points of their owner.
    checkpoints, checkpoint_line, stops, exits = {}, {}, set(), []
    owners = [(lane.id, lane) for lane in lanes.values()]
    owners += [(spot.id, spot) for z in zones.values() for spot in z.spots]
    for owner_id, owner in owners:
        fixed = {}
        for wid, (cid, ln) in owner.checkpoints.items():
            if wid not in waypoints or owner_of[wid] != owner_id:
                fail(ln, f"checkpoint {cid} names waypoint {wid}, which is not a waypoint "
                         f"of {owner_id}")
            if cid in checkpoints:
                fail(ln, f"checkpoint id {cid} is used twice (also line "
                         f"{checkpoint_line[cid]})")
            checkpoints[cid], checkpoint_line[cid] = wid, ln
            fixed[wid] = cid
        owner.checkpoints = fixed
    for lane in lanes.values():
        fixed = []
        for wid, ln in lane.stops:
            if wid not in waypoints or owner_of[wid] != lane.id:
                fail(ln, f"stop names waypoint {wid}, which is not a waypoint of lane {lane.id}")
            stops.add(wid)
            fixed.append(wid)
        lane.stops = fixed
    for owner_id, items in [(lane.id, lane.exits) for lane in lanes.values()] + \
                           [(z.perimeter.id, z.perimeter.exits) for z in zones.values()]:
        for ex in items:
            if ex.src not in waypoints or owner_of[ex.src] != owner_id:
                fail(ex.line, f"exit from {ex.src}, which is not a point of {owner_id}")
            if ex.dst not in waypoints or kind_of[ex.dst] == "spot":
                fail(ex.line, f"exit {ex.src} -> {ex.dst}: {ex.dst} is not a lane waypoint "
                              f"or perimeter point of this network")
            exits.append(ex)

    graph = nx.DiGraph(name=name)
    for wid, w in waypoints.items():
        graph.add_node(wid, xy=w.xy, kind=kind_of[wid], lane=owner_of[wid],
                       checkpoint_id=None, is_stop=wid in stops)
    for cid, wid in checkpoints.items():
        graph.nodes[wid]["checkpoint_id"] = cid

    def add_edge(u, v, kind):
        (x0, y0), (x1, y1) = waypoints[u].xy, waypoints[v].xy
        length = math.hypot(x1 - x0, y1 - y0)
        graph.add_edge(u, v, kind=kind, length=length, base_cost=edge_cost(length))

    for lane in lanes.values():
        for a, b in zip(lane.waypoints, lane.waypoints[1:]):
            add_edge(a.id, b.id, "lane")
    for ex in exits:
        add_edge(ex.src, ex.dst, "exit")
    for zone in zones.values():
        pid = zone.perimeter.id
        entries = sorted({e.dst for e in exits if owner_of[e.dst] == pid},
                         key=_natural_key)
        leaving = sorted({e.src for e in zone.perimeter.exits}, key=_natural_key)
        spot_in = [s.waypoints[0].id for s in zone.spots]
        for u in entries:
            for v in spot_in + leaving:
                if u != v:
                    add_edge(u, v, "zone")
        for u in spot_in:
            for v in spot_in + leaving:
                if u != v:
                    add_edge(u, v, "zone")
        for s in zone.spots:
            a, b = s.waypoints[0].id, s.waypoints[1].id
            add_edge(a, b, "spot")
            add_edge(b, a, "spot")
    return RoadNetwork(name=name, path=str(path), format_version=header["format_version"],
                       creation_date=header["creation_date"], segments=segments, zones=zones,
                       lanes=lanes, waypoints=waypoints, checkpoints=checkpoints, stops=stops,
                       exits=exits, origin=(lat0, lon0), graph=graph)


def _natural_key(node_id: str) -> tuple:
    """Sort ids like ``"10.1.2"`` after ``"9.1.2"``.

    Examples
    --------
    >>> sorted(["10.1.1", "9.1.1", "9.1.10", "9.1.2"], key=_natural_key)
    ['9.1.1', '9.1.2', '9.1.10', '10.1.1']
    """
    return tuple(int(p) for p in node_id.split("."))


natural_key = _natural_key


# --------------------------------------------------------------------------- courses
def course_path(name: str, which: str = "rndf") -> Path:
    """Path of a shipped course file: ``which`` is ``"rndf"`` or ``"mdf"``."""
    if name not in COURSES:
        raise ValueError(f"unknown course {name!r}; the package ships {sorted(COURSES)}")
    if which not in ("rndf", "mdf"):
        raise ValueError(f"which must be 'rndf' or 'mdf', got {which!r}")
    filename = COURSES[name][0 if which == "rndf" else 1]
    return data_path(filename)


def load_course(name: str) -> RoadNetwork:
    """The parsed road network of a shipped course: ``"sample"`` or ``"final_event"``.

    ``"sample"`` is DARPA's sample RNDF (revision 1.5, 29 March 2007);
    ``"final_event"`` is the RNDF of the Urban Challenge Final Event, the course Boss won
    on: its header says ``creation_date 3-Nov-07``, the day of the race at the former
    George Air Force Base, Victorville, California (its opening comment reads
    "November 2, 2007").

    Examples
    --------
    >>> net = load_course("final_event")
    >>> len(net.segments), len(net.zones)
    (60, 8)
    """
    return read_rndf(course_path(name, "rndf"))
