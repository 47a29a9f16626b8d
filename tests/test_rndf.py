"""The RNDF/MDF reader: DARPA's two files parse completely, checked by an independent scan."""

from __future__ import annotations

import math
import re
from collections import Counter
from pathlib import Path

import pytest

from boss_tutorial.paths import data_path
from boss_tutorial.search.costs import edge_cost
from boss_tutorial.world.mdf import load_mission, read_mdf
from boss_tutorial.world.rndf import (
    FOOT,
    MPH,
    RNDFFormatError,
    load_course,
    local_projection,
    read_rndf,
)

FILES = {"sample": "sample_rndf_rev1.5.rndf", "final_event": "uce_final_event_2007.rndf"}


def bench_file(name):
    return data_path(FILES[name])


# --------------------------------------------------------------------------- independent scan
ID3 = r"(\d+)\.(\d+)\.(\d+)"


def scan(path):
    """Count each kind of line with plain regexes, without the parser's logic."""
    text = Path(path).read_text()
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)  # drop comments
    lines = [ln.strip() for ln in text.splitlines()]
    zone_ids = {int(m.group(1)) for ln in lines if (m := re.match(r"^zone\s+(\d+)$", ln))}
    points = [m.groups() for ln in lines
              if (m := re.match(rf"^{ID3}\s+(-?\d+\.\d+)\s+(-?\d+\.\d+)$", ln))]
    out = {
        "segments": [int(m.group(1)) for ln in lines if (m := re.match(r"^segment\s+(\d+)$", ln))],
        "zones": zone_ids,
        "lanes": [m.group(1) for ln in lines if (m := re.match(r"^lane\s+(\d+\.\d+)$", ln))],
        "num_lanes": sum(int(m.group(1)) for ln in lines
                         if (m := re.match(r"^num_lanes\s+(\d+)$", ln))),
        "num_waypoints": [int(m.group(1)) for ln in lines
                          if (m := re.match(r"^num_waypoints\s+(\d+)$", ln))],
        "exits": [(m.group(1), m.group(2)) for ln in lines
                  if (m := re.match(r"^exit\s+(\S+)\s+(\S+)$", ln))],
        "stops": [m.group(1) for ln in lines if (m := re.match(r"^stop\s+(\S+)$", ln))],
        "checkpoints": [(int(m.group(2)), m.group(1)) for ln in lines
                        if (m := re.match(r"^checkpoint\s+(\S+)\s+(\d+)$", ln))],
        "spots": [m.group(1) for ln in lines if (m := re.match(r"^spot\s+(\S+)$", ln))],
        "lane_widths": [float(m.group(1)) for ln in lines
                        if (m := re.match(r"^lane_width\s+(\S+)$", ln))],
        "lane_points": [".".join(p[:3]) for p in points if int(p[0]) not in zone_ids],
        "perimeter_points": [".".join(p[:3]) for p in points
                             if int(p[0]) in zone_ids and p[1] == "0"],
        "spot_points": [".".join(p[:3]) for p in points
                        if int(p[0]) in zone_ids and p[1] != "0"],
        "latlon": {".".join(p[:3]): (float(p[3]), float(p[4])) for p in points},
    }
    return out


@pytest.fixture(scope="module", params=["sample", "final_event"])
def course(request):
    path = bench_file(request.param)
    return request.param, read_rndf(path), scan(path)


def test_headline_counts_from_the_readme():
    sample, final = read_rndf(bench_file("sample")), read_rndf(bench_file("final_event"))
    assert (len(sample.segments), len(sample.zones), len(sample.zones[14].spots)) == (13, 1, 6)
    assert (len(final.segments), len(final.zones)) == (60, 8)


def test_every_entry_of_the_file_is_parsed(course):
    name, net, s = course
    G = net.graph
    assert sorted(net.segments) == sorted(s["segments"])
    assert set(net.zones) == s["zones"]
    assert sorted(net.lanes) == sorted(s["lanes"]) and len(net.lanes) == s["num_lanes"]
    # every waypoint, perimeter point and spot waypoint is a node of the right kind
    kinds = Counter(k for _, k in G.nodes(data="kind"))
    assert kinds == Counter(lane=len(s["lane_points"]), perimeter=len(s["perimeter_points"]),
                            spot=len(s["spot_points"]))
    for kind in ("lane", "perimeter", "spot"):
        for wid in s[f"{kind}_points"]:
            assert G.nodes[wid]["kind"] == kind
    assert G.number_of_nodes() == len(s["latlon"])
    # lane edges: num_waypoints - 1 per lane, along the listed order
    lane_edges = [(u, v) for u, v, k in G.edges(data="kind") if k == "lane"]
    assert len(lane_edges) == sum(n - 1 for n in s["num_waypoints"])
    assert sum(len(lane.waypoints) for lane in net.lanes.values()) == sum(s["num_waypoints"])
    for u, v in lane_edges:
        assert G.nodes[u]["lane"] == G.nodes[v]["lane"]
        assert int(v.split(".")[2]) == int(u.split(".")[2]) + 1
    # exits: one exit edge per distinct exit line, to an existing node
    exit_edges = {(u, v) for u, v, k in G.edges(data="kind") if k == "exit"}
    assert exit_edges == set(s["exits"])
    assert len(net.exits) == len(s["exits"])
    for u, v in s["exits"]:
        assert G.nodes[v]["kind"] in ("lane", "perimeter")
        assert G.nodes[u]["kind"] in ("lane", "perimeter")
    # stops and checkpoints
    assert {n for n, st in G.nodes(data="is_stop") if st} == set(s["stops"]) == net.stops
    assert net.checkpoints == dict(s["checkpoints"])
    assert {cid: n for n, cid in G.nodes(data="checkpoint_id") if cid is not None} == \
        dict(s["checkpoints"])
    # spots: two waypoints, pull-in and back-out edges
    spots = [sp.id for z in net.zones.values() for sp in z.spots]
    assert spots == s["spots"]
    spot_edges = {(u, v) for u, v, k in G.edges(data="kind") if k == "spot"}
    assert spot_edges == {e for sp in spots for e in ((f"{sp}.1", f"{sp}.2"),
                                                      (f"{sp}.2", f"{sp}.1"))}
    # lane widths in metres
    widths = sorted(lane.width_m for lane in net.lanes.values() if lane.width_m is not None)
    assert widths == pytest.approx(sorted(w * FOOT for w in s["lane_widths"]))


def test_edge_attributes_and_projection(course):
    name, net, s = course
    G = net.graph
    lat0 = sum(p[0] for p in s["latlon"].values()) / len(s["latlon"])
    lon0 = sum(p[1] for p in s["latlon"].values()) / len(s["latlon"])
    assert net.origin == pytest.approx((lat0, lon0))

    def haversine(a, b, radius=6371008.8):
        (la1, lo1), (la2, lo2) = [(math.radians(x), math.radians(y)) for x, y in (a, b)]
        h = math.sin((la2 - la1) / 2) ** 2 + \
            math.cos(la1) * math.cos(la2) * math.sin((lo2 - lo1) / 2) ** 2
        return 2 * radius * math.asin(math.sqrt(h))

    for u, v, d in G.edges(data=True):
        assert d["kind"] in ("lane", "exit", "zone", "spot")
        assert d["base_cost"] == edge_cost(d["length"]) and isinstance(d["base_cost"], int)
        # the local projection agrees with great-circle distance to 0.5 % (+ 1 cm)
        assert d["length"] == pytest.approx(haversine(s["latlon"][u], s["latlon"][v]),
                                            rel=5e-3, abs=0.01)
    # the origin projects to (0, 0), north is +y, east is +x
    project = local_projection(*net.origin)
    assert project(*net.origin) == (0.0, 0.0)
    x, y = project(net.origin[0] + 1e-3, net.origin[1] + 1e-3)
    assert x > 0 and y > 0 and 80 < x < 112 and 110 < y < 112


def test_zones_connect_entries_spots_and_exits(course):
    name, net, s = course
    G = net.graph
    for zone in net.zones.values():
        pid = zone.perimeter.id
        entries = {v for u, v in s["exits"] if v.startswith(pid + ".")}
        leaving = {u for u, v in s["exits"] if u.startswith(pid + ".")}
        for e in entries:
            for sp in zone.spots:
                assert G.edges[e, sp.waypoints[0].id]["kind"] == "zone"
            for x in leaving - {e}:
                assert G.has_edge(e, x)
        for sp in zone.spots:  # a parked car can leave
            for x in leaving:
                assert G.has_edge(sp.waypoints[0].id, x)


def test_load_course_and_missions():
    for name in ("sample", "final_event"):
        net = load_course(name)
        mission = load_mission(name, net)
        assert mission.rndf_name == net.name
        assert all(c in net.checkpoints for c in mission.checkpoints)
        assert len(mission.checkpoint_lines) == len(mission.checkpoints)
    m = load_mission("sample")
    assert m.checkpoints == [1, 8, 12, 4, 7, 11]
    assert m.speed_limits[14].max_mps == pytest.approx(10 * MPH)
    assert m.speed_limits[1].min_mps == 0.0
    with pytest.raises(ValueError, match="unknown course 'nope'"):
        load_course("nope")


# --------------------------------------------------------------------------- bad input
GOOD = """RNDF_name tiny
num_segments 2
num_zones 0
segment 1
num_lanes 2
lane 1.1
num_waypoints 3
lane_width 12
checkpoint 1.1.3 1
exit 1.1.3 2.1.1
1.1.1 40.0000 -80.0000
1.1.2 40.0000 -79.9995
1.1.3 40.0000 -79.9990
end_lane
lane 1.2
num_waypoints 2
1.2.1 40.00004 -79.9990
1.2.2 40.00004 -80.0000
end_lane
end_segment
segment 2
num_lanes 1
lane 2.1
num_waypoints 2
stop 2.1.2
2.1.1 40.0002 -79.9990
2.1.2 40.0004 -79.9990
end_lane
end_segment
end_file
"""


def write(tmp_path, text, name="bad.rndf"):
    p = tmp_path / name
    p.write_text(text)
    return p


def line_of(text, needle):
    return next(i for i, ln in enumerate(text.splitlines(), 1) if needle in ln)


def test_good_tiny_file(tmp_path):
    net = read_rndf(write(tmp_path, GOOD, "good.rndf"))
    assert sorted(net.graph.edges) == [("1.1.1", "1.1.2"), ("1.1.2", "1.1.3"),
                                       ("1.1.3", "2.1.1"), ("1.2.1", "1.2.2"),
                                       ("2.1.1", "2.1.2")]
    assert net.graph.nodes["2.1.2"]["is_stop"] and net.checkpoints == {1: "1.1.3"}


@pytest.mark.parametrize("old, new, needle, message", [
    # a missing lane: num_lanes 2 but lane 1.2 is gone
    ("lane 1.2\nnum_waypoints 2\n1.2.1 40.00004 -79.9990\n1.2.2 40.00004 -80.0000\nend_lane\n",
     "", "num_lanes 2", "missing lane 1.2"),
    ("exit 1.1.3 2.1.1", "exit 1.1.3 7.1.1", "exit 1.1.3 7.1.1", "7.1.1 is not a lane waypoint"),
    ("num_waypoints 3", "num_waypoints 4", "num_waypoints 4",
     "num_waypoints is 4 but 3 waypoints are listed"),
    ("lane_width 12", "lane_colour 12", "lane_colour", "unknown keyword 'lane_colour'"),
    ("1.1.2 40.0000 -79.9995", "1.1.5 40.0000 -79.9995", "1.1.5", "expected waypoint 1.1.2"),
    ("stop 2.1.2", "stop 2.1.9", "stop 2.1.9", "stop names waypoint 2.1.9"),
    ("num_segments 2", "num_segments 3", "num_segments 3", "num_segments is 3 but 2"),
    ("checkpoint 1.1.3 1", "checkpoint 1.1.3 1\ncheckpoint 1.1.2 1", "checkpoint 1.1.2 1",
     "checkpoint id 1 is used twice"),
    ("1.1.2 40.0000 -79.9995", "1.1.2 40.0000 west", "west", "longitude must be a decimal number"),
    ("lane 1.1\n", "lane 1.1 /* never closed\n", "never closed", "never closed"),
])
def test_malformed_rndf_names_file_and_line(tmp_path, old, new, needle, message):
    assert old in GOOD
    text = GOOD.replace(old, new, 1)
    path = write(tmp_path, text)
    with pytest.raises(RNDFFormatError, match=re.escape(message)) as info:
        read_rndf(path)
    err = info.value
    assert isinstance(err, ValueError)
    assert err.path == str(path) and err.line == line_of(text, needle)
    assert str(err).startswith(f"{path}:{err.line}: ")


def test_file_ending_early(tmp_path):
    text = GOOD.split("end_segment\nsegment 2")[0]
    with pytest.raises(RNDFFormatError, match="segment 1 is not closed") as info:
        read_rndf(write(tmp_path, text))
    assert info.value.line == line_of(text, "segment 1")


MDF = """MDF_name m
RNDF tiny
checkpoints
num_checkpoints 1
1
end_checkpoints
speed_limits
num_speed_limits 1
1 5 25
end_speed_limits
end_file
"""


def test_mdf_reader_and_errors(tmp_path):
    net = read_rndf(write(tmp_path, GOOD, "good.rndf"))
    m = read_mdf(write(tmp_path, MDF, "m.mdf"), net)
    assert m.checkpoints == [1] and m.speed_limits[1].max_mps == pytest.approx(25 * 0.44704)
    assert m.speed_limits[1].min_mps == pytest.approx(5 * 0.44704)
    cases = [
        (MDF.replace("\n1\nend_checkpoints", "\n9\nend_checkpoints"), "9",
         "checkpoint 9 is not a checkpoint of RNDF 'tiny'"),
        (MDF.replace("num_checkpoints 1", "num_checkpoints 2"), "num_checkpoints 2",
         "num_checkpoints is 2 but 1"),
        (MDF.replace("1 5 25", "1 25 5"), "1 25 5", "0 <= min <= max"),
        (MDF.replace("1 5 25", "4 5 25"), "4 5 25", "speed limit for 4"),
        (MDF.replace("speed_limits\n", "speed_limit\n", 1), "speed_limit",
         "expected 'speed_limits'"),
    ]
    for text, needle, message in cases:
        path = write(tmp_path, text, "bad.mdf")
        with pytest.raises(RNDFFormatError, match=re.escape(message)) as info:
            read_mdf(path, net)
        lines = text.splitlines()
        expected = next(i for i, ln in enumerate(lines, 1) if ln.strip() == needle)
        assert info.value.line == expected, message


def test_empty_lanes_and_missions_say_so(tmp_path):
    lane = GOOD.index("num_waypoints")
    assert lane > 0
    path = write(tmp_path, re.sub(r"num_waypoints\s+\d+", "num_waypoints 0", GOOD, count=1))
    with pytest.raises(RNDFFormatError, match="num_waypoints is 0 but|has no waypoints"):
        read_rndf(path)
