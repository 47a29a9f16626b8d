"""The mission planner against networkx Dijkstra, blockages, U-turns, blockage memory."""

from __future__ import annotations

import math

import networkx as nx
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from boss_tutorial.mission import (
    MissionParams,
    MissionPlanner,
    UnreachableCheckpointError,
    adjacent_lanes,
    blockage_penalty,
    build_planning_graph,
    descend,
    forget_time,
    value_function,
)
from boss_tutorial.search.costs import COST_SCALE, INF, edge_cost
from boss_tutorial.search.trace import Trace
from boss_tutorial.world.mdf import load_mission
from boss_tutorial.world.rndf import load_course, read_rndf

START = {"sample": "1.1.1", "final_event": "68.1.2"}


def nx_weight(u, v, d):
    """networkx weight: the current cost, an INF edge hidden."""
    return None if d["cost"] == INF else d["cost"]


@pytest.fixture(scope="module", params=["sample", "final_event"])
def planner(request):
    net = load_course(request.param)
    return request.param, MissionPlanner(net, load_mission(request.param, net))


def path_cost(G, path, weight="cost"):
    return sum(G.edges[a, b][weight] for a, b in zip(path, path[1:]))


# --------------------------------------------------------------------------- value function
def test_value_function_equals_networkx_on_the_reversed_graph(planner):
    name, p = planner
    R = p.graph.reverse(copy=False)
    for index in range(len(p.checkpoints)):
        goal = p.checkpoint_node(index)
        V = p.value_function(0.0, index)
        assert V == nx.single_source_dijkstra_path_length(R, goal, weight="cost")
        assert V[goal] == 0 and all(isinstance(v, int) for v in V.values())
        # nodes missing from V are exactly those that cannot reach the goal
        assert set(V) == nx.ancestors(p.graph, goal) | {goal}


@settings(max_examples=40, deadline=None, derandomize=True)
@given(st.integers(2, 12).flatmap(lambda n: st.tuples(
    st.just(n),
    st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, n - 1), st.integers(0, 50)),
             max_size=4 * n))))
def test_value_function_on_random_graphs(data):
    n, edges = data
    G = nx.DiGraph()
    G.add_nodes_from(range(n))
    for u, v, c in edges:
        if u != v:
            G.add_edge(u, v, cost=c)
    V = value_function(G, 0)
    assert V == nx.single_source_dijkstra_path_length(G.reverse(), 0, weight="cost")
    for s in V:  # the gradient descent is a shortest path
        path = descend(G, V, s, 0)
        assert path[0] == s and path[-1] == 0 and path_cost(G, path) == V[s]


def test_value_function_trace_and_bad_goal():
    G = nx.DiGraph()
    G.add_edge("a", "b", cost=2)
    G.add_edge("b", "c", cost=3)
    t = Trace()
    assert value_function(G, "c", trace=t) == {"c": 0, "b": 3, "a": 5}
    assert t.expansions() == ["c", "b", "a"]
    with pytest.raises(ValueError, match="goal 'z' is not a node"):
        value_function(G, "z")


# --------------------------------------------------------------------------- routes
def test_routes_are_networkx_shortest_paths_through_the_checkpoints(planner):
    name, p = planner
    r = p.route(START[name], 0.0)
    assert r.status == "solved" and r.epsilon == 1.0
    # the checkpoints appear in the route in the mission's order
    node = iter(r.path)
    assert all(any(n == p.checkpoint_node(i) for n in node) for i in range(len(p.checkpoints)))
    # each leg is a networkx shortest path on the same graph's costs (base_cost: no blockage)
    leg_start = START[name]
    total = 0
    for i, it in enumerate(r.iterations):
        goal = p.checkpoint_node(i)
        assert it.path[0] == leg_start and it.path[-1] == goal
        assert it.path == nx.dijkstra_path(p.graph, leg_start, goal, weight="base_cost")
        assert it.cost == nx.dijkstra_path_length(p.graph, leg_start, goal, weight="base_cost")
        total += it.cost
        leg_start = goal
    assert r.cost == total == path_cost(p.graph, r.path)
    # along the route V(n) = c(n, next) + V(next) exactly
    V = p.value_function(0.0, 0)
    leg = r.iterations[0].path
    for a, b in zip(leg, leg[1:]):
        assert V[a] == p.graph.edges[a, b]["cost"] + V[b]


def test_planning_graph_costs_and_manoeuvres():
    net = load_course("sample")
    params = MissionParams()
    G = build_planning_graph(net, load_mission("sample", net).speed_limits, params)
    v1 = 30 * 0.44704
    for u, v, d in G.edges(data=True):
        if d["kind"] == "lane" and net.lanes[G.nodes[u]["lane"]].segment == 1:
            assert d["base_cost"] == edge_cost(d["length"] / v1)
        if d["kind"] == "exit":
            extra = params.t_stop if G.nodes[u]["is_stop"] else 0.0
            assert d["base_cost"] == edge_cost(d["length"] / params.v_turn
                                               + params.t_intersection + extra)
        if d["kind"] == "uturn":
            assert d["base_cost"] == edge_cost(params.t_uturn)
            lu, lv = G.nodes[u]["lane"], G.nodes[v]["lane"]
            assert lu.split(".")[0] == lv.split(".")[0] and lu != lv
            # to the nearest waypoint of the other lane
            others = [w for w in net.lanes[lv].waypoints]
            dist = [math.dist(G.nodes[u]["xy"], w.xy) for w in others]
            assert d["length"] == pytest.approx(min(dist))
        if d["kind"] == "lane_change":
            assert d["length"] >= params.d_lane_change
    pairs = {(a, b): k for a, b, k, _ in adjacent_lanes(net)}
    # segment 1 (a passing lane) runs both lanes one way; Indiana Rd is two-way
    assert pairs[("1.1", "1.2")] == "same" and pairs[("3.1", "3.2")] == "opposite"
    kinds = {G.edges[u, v]["kind"] for u, v in G.edges if u.startswith("1.1.")
             and v.startswith("1.2.")}
    assert kinds == {"lane_change"}
    off = build_planning_graph(net, params=MissionParams(uturns=False, lane_changes=False))
    assert {k for *_, k in off.edges(data="kind")} == {"lane", "exit", "zone", "spot"}


# --------------------------------------------------------------------------- blockages
def test_blockage_reroutes_on_the_final_event():
    net = load_course("final_event")
    p = MissionPlanner(net, load_mission("final_event", net))
    before = p.route(START["final_event"], 0.0)

    def has_detour(leg, e):
        H = p.graph.copy()
        H.remove_edge(*e)
        return nx.has_path(H, leg[0], leg[-1])

    # the first leg with a lane edge that has a detour (the start lane Challenge Ln has none),
    # and its middle-most such edge
    index, u, v = None, None, None
    for i, it in enumerate(before.iterations):
        leg = it.path
        lane_edges = [(a, b) for a, b in zip(leg, leg[1:])
                      if p.graph.edges[a, b]["kind"] == "lane" and has_detour(leg, (a, b))]
        if lane_edges:
            index, (u, v) = i, lane_edges[len(lane_edges) // 2]
            break
    assert index is not None
    assert not has_detour(before.iterations[0].path, ("2.1.2", "2.1.3"))
    V0 = dict(p.value_function(0.0, index))
    p.report_blockage(u, v, time=10.0)
    after = p.route(START["final_event"], 20.0)
    assert after.success and (u, v) not in set(zip(after.path, after.path[1:]))
    assert (u, v) in set(zip(before.path, before.path[1:]))
    assert p.graph.edges[u, v]["cost"] == p.graph.edges[u, v]["base_cost"] + edge_cost(3600.0)
    assert p.graph.edges[u, v]["blocked_since"] == 10.0
    for i, it in enumerate(after.iterations):
        start = START["final_event"] if i == 0 else p.checkpoint_node(i - 1)
        assert it.cost == nx.dijkstra_path_length(p.graph, start, p.checkpoint_node(i),
                                                  weight="cost")
        assert it.path == nx.dijkstra_path(p.graph, start, p.checkpoint_node(i), weight="cost")
    # V rises only upstream of the blocked edge: nodes that cannot reach u keep their value
    V1 = p.value_function(20.0, index)
    upstream = nx.ancestors(p.graph, u) | {u}
    assert all(V1[n] >= V0[n] for n in V0)
    assert all(V1[n] == V0[n] for n in V0 if n not in upstream)
    assert V1[u] > V0[u]
    # a removed edge: infinite while held; networkx with the edge hidden agrees
    p.report_blockage(u, v, time=30.0, remove=True)
    assert p.edge_cost(u, v, 40.0) == INF
    V2 = p.value_function(40.0, index)
    R = p.graph.reverse(copy=True)
    assert V2 == nx.single_source_dijkstra_path_length(R, p.checkpoint_node(index),
                                                       weight=nx_weight)
    removed = p.route(START["final_event"], 40.0).path
    assert removed and (u, v) not in set(zip(removed, removed[1:]))


def test_bad_blockage_report_changes_nothing():
    net = load_course("sample")
    p = MissionPlanner(net, [1])
    with pytest.raises(ValueError, match="no such edge"):
        p.report_blockage("1.1.1", "9.9.9", 0.0)
    with pytest.raises(ValueError, match="finite number"):
        p.report_blockage("1.1.1", "1.1.2", math.nan)
    assert p.blockages == {}
    with pytest.raises(ValueError, match="from_node 'x' is not a node"):
        p.route("x")
    with pytest.raises(ValueError, match="checkpoint 99 is not a checkpoint"):
        MissionPlanner(net, [1, 99])


# --------------------------------------------------------------------------- U-turns
def rndf_text(segments, exits=(), checkpoints=()):
    """A small RNDF: ``segments = {sid: {lane number: [(lat, lon), ...]}}``."""
    out = ["RNDF_name scenario", f"num_segments {len(segments)}", "num_zones 0"]
    for sid, lanes in segments.items():
        out += [f"segment {sid}", f"num_lanes {len(lanes)}"]
        for number, pts in lanes.items():
            lid = f"{sid}.{number}"
            out += [f"lane {lid}", f"num_waypoints {len(pts)}", "lane_width 12"]
            out += [f"checkpoint {w} {c}" for w, c in checkpoints if w.startswith(lid + ".")]
            out += [f"exit {a} {b}" for a, b in exits if a.startswith(lid + ".")]
            out += [f"{lid}.{i} {la:.6f} {lo:.6f}" for i, (la, lo) in enumerate(pts, 1)]
            out.append("end_lane")
        out.append("end_segment")
    return "\n".join(out + ["end_file"]) + "\n"


def uturn_road(tmp_path, bypass=False):
    """A two-way road 170 m long (1.1 east, 1.2 west) with a short loop at its east end.

    The checkpoint 1.2.3 is beside 1.1.3. Unblocked, driving round the loop (48.6 s) beats
    a U-turn at 1.1.3 (8.5 s + 45 s). ``bypass`` adds a side road 1.1.2 -> 1.1.4.
    """
    east = [(40.0, -80.0 + k * 5e-4) for k in range(5)]
    west = [(40.00004, -80.0 + k * 5e-4) for k in reversed(range(5))]
    loop = [(40.0, -79.9978), (40.0003, -79.9978), (40.0003, -79.9982), (40.00007, -79.9982)]
    segments = {1: {1: east, 2: west}, 2: {1: loop}}
    exits = [("1.1.5", "2.1.1"), ("2.1.4", "1.2.1")]
    if bypass:
        segments[3] = {1: [(39.99995, -79.99945), (39.99995, -79.99855)]}
        exits += [("1.1.2", "3.1.1"), ("3.1.2", "1.1.4")]
    path = tmp_path / ("bypass.rndf" if bypass else "road.rndf")
    path.write_text(rndf_text(segments, exits, [("1.2.3", 1)]))
    return read_rndf(path)


LOOP = ["1.1.1", "1.1.2", "1.1.3", "1.1.4", "1.1.5", "2.1.1", "2.1.2", "2.1.3", "2.1.4",
        "1.2.1", "1.2.2", "1.2.3"]


def test_uturn_when_it_is_cheapest(tmp_path):
    p = MissionPlanner(uturn_road(tmp_path), [1])
    assert p.route("1.1.1", 0.0).path == LOOP
    p.report_blockage("1.1.3", "1.1.4", time=0.0)
    r = p.route("1.1.1", 1.0)
    assert r.path == ["1.1.1", "1.1.2", "1.1.3", "1.2.3"]
    assert p.graph.edges["1.1.3", "1.2.3"]["kind"] == "uturn"
    assert p.next_action("1.1.3", 1.0) == ("1.2.3", "uturn")
    assert r.cost == nx.dijkstra_path_length(p.graph, "1.1.1", "1.2.3", weight="cost")
    # without U-turn edges the only way left is through the blockage
    q = MissionPlanner(uturn_road(tmp_path), [1], MissionParams(uturns=False))
    q.report_blockage("1.1.3", "1.1.4", time=0.0)
    assert q.route("1.1.1", 1.0).path == LOOP


def test_cheaper_detour_beats_the_uturn(tmp_path):
    net = uturn_road(tmp_path, bypass=True)
    # with the default 45 s U-turn, the U-turn is still cheaper than the side road ...
    p = MissionPlanner(net, [1])
    p.report_blockage("1.1.3", "1.1.4", time=0.0)
    assert p.route("1.1.1", 1.0).path == ["1.1.1", "1.1.2", "1.1.3", "1.2.3"]
    # ... a 60 s U-turn penalty makes the side road the best way
    q = MissionPlanner(net, [1], MissionParams(t_uturn=60.0))
    q.report_blockage("1.1.3", "1.1.4", time=0.0)
    r = q.route("1.1.1", 1.0)
    assert r.path[:5] == ["1.1.1", "1.1.2", "3.1.1", "3.1.2", "1.1.4"]
    assert "uturn" not in {q.graph.edges[a, b]["kind"] for a, b in zip(r.path, r.path[1:])}
    assert r.cost == nx.dijkstra_path_length(q.graph, "1.1.1", "1.2.3", weight="cost")


def test_one_lane_change_to_reach_an_exit(tmp_path):
    """design choices §8 test 6: two lanes one way, the exit only from lane 1.2: one lane change."""
    right = [(40.0, -80.0 + k * 5e-4) for k in range(6)]
    left = [(40.00004, -80.0 + k * 5e-4) for k in range(6)]
    side = [(40.0004, -79.9975), (40.0008, -79.9975)]
    path = tmp_path / "two_lanes.rndf"
    path.write_text(rndf_text({1: {1: right, 2: left}, 2: {1: side}}, [("1.2.6", "2.1.1")],
                              [("2.1.2", 1)]))
    net = read_rndf(path)
    assert adjacent_lanes(net)[0][:3] == ("1.1", "1.2", "same")
    p = MissionPlanner(net, [1])
    r = p.route("1.1.1")
    kinds = [p.graph.edges[a, b]["kind"] for a, b in zip(r.path, r.path[1:])]
    assert kinds.count("lane_change") == 1 and "uturn" not in kinds
    assert r.path[-3:] == ["1.2.6", "2.1.1", "2.1.2"]
    assert r.cost == nx.dijkstra_path_length(p.graph, "1.1.1", "2.1.2", weight="cost")
    # a lane change lands at least d_lc = 20 m ahead, on the nearest such waypoint
    for u, v, d in p.graph.edges(data=True):
        if d["kind"] == "lane_change":
            assert int(v.split(".")[2]) == int(u.split(".")[2]) + 1 and d["length"] >= 20


# --------------------------------------------------------------------------- memory
def test_blockage_penalty_follows_the_documented_model():
    p = MissionParams()
    assert blockage_penalty(-1.0, p) == 0.0
    assert blockage_penalty(0.0, p) == blockage_penalty(299.9, p) == 3600.0
    for dt in (300.0, 450.0, 900.0, 2000.0):
        assert blockage_penalty(dt, p) == pytest.approx(3600 * math.exp(-(dt - 300) / 600))
    assert blockage_penalty(100.0, p, remove=True) == INF
    assert blockage_penalty(400.0, p, remove=True) == pytest.approx(3600 * math.exp(-1 / 6))
    t_forget = forget_time(p)
    assert t_forget == pytest.approx(300 + 600 * math.log(3600))
    assert blockage_penalty(t_forget - 1, p) > 1.0 and blockage_penalty(t_forget + 1, p) == 0.0


def test_original_route_returns_when_the_blockage_decays(tmp_path):
    """design choices §8 test 4: after T_hold + tau ln(P_block / delta) the old route wins again."""
    p = MissionPlanner(uturn_road(tmp_path), [1])
    cost_loop = p.route("1.1.1", 0.0).cost
    t_block = 100.0
    p.report_blockage("1.1.3", "1.1.4", time=t_block)
    cost_uturn = p.route("1.1.1", t_block).cost
    delta = (cost_uturn - cost_loop) / COST_SCALE  # seconds
    assert 4.0 < delta < 6.0
    prm = p.params
    crossover = t_block + prm.T_hold + prm.tau * math.log(prm.P_block / delta)
    assert p.route("1.1.1", crossover - 2.0).path[3] == "1.2.3"  # still U-turns
    assert p.route("1.1.1", crossover + 2.0).path == LOOP  # the loop again
    assert ("1.1.3", "1.1.4") in p.blockages  # believed a little still ...
    p.route("1.1.1", t_block + forget_time(prm) + 1.0)
    assert p.blockages == {}  # ... and forgotten: the base cost is back
    assert p.graph.edges["1.1.3", "1.1.4"]["cost"] == p.graph.edges["1.1.3", "1.1.4"]["base_cost"]
    assert p.graph.edges["1.1.3", "1.1.4"]["blocked_since"] is None


def test_clear_blockage_and_mission_progress(tmp_path):
    p = MissionPlanner(uturn_road(tmp_path), [1])
    p.report_blockage("1.1.3", "1.1.4", time=0.0)
    p.clear_blockage("1.1.3", "1.1.4")
    assert p.route("1.1.1", 1.0).path == LOOP
    assert not p.arrive("1.1.3") and p.k == 0
    assert p.arrive("1.2.3") and p.done
    r = p.route("1.2.3", 2.0)
    assert r.success and r.path == ["1.2.3"] and r.cost == 0


# --------------------------------------------------------------------------- unreachable
def test_unreachable_checkpoint_is_named():
    net = load_course("final_event")
    p = MissionPlanner(net, load_mission("final_event", net))
    # the pit lane 4.1 is a dead end (the finish): nothing leaves it
    r = p.route("4.1.2", 0.0)
    assert r.status == "no_path" and r.path == []
    assert "checkpoint 1 (waypoint 3.1.10, mission entry 1" in r.reason
    assert "final_event_mission.mdf:" in r.reason and "from 4.1.2" in r.reason
    with pytest.raises(UnreachableCheckpointError, match="checkpoint 1 ") as info:
        p.route("4.1.2", 0.0, strict=True)
    assert info.value.checkpoint_id == 1 and info.value.node == "3.1.10"
    assert isinstance(info.value, ValueError)


def test_unreachable_later_checkpoint(tmp_path):
    # 1.1 and 9 isolated: checkpoint 2 on a lane nothing leads to
    path = tmp_path / "two.rndf"
    path.write_text(rndf_text({1: {1: [(40.0, -80.0), (40.0, -79.999)]},
                               2: {1: [(40.001, -80.0), (40.001, -79.999)]}},
                              checkpoints=[("1.1.2", 1), ("2.1.2", 2)]))
    p = MissionPlanner(read_rndf(path), [1, 2])
    r = p.route("1.1.1")
    assert r.status == "no_path" and r.reason.startswith("checkpoint 2 (waypoint 2.1.2")
    assert len(r.iterations) == 1  # the first leg was planned


# --------------------------------------------------------------------------- time, units, routes
@pytest.mark.parametrize("bad, error", [(math.nan, ValueError), (math.inf, ValueError),
                                        (-math.inf, ValueError), ("10", TypeError),
                                        (None, TypeError), (True, TypeError)])
def test_every_time_entering_the_planner_is_checked(bad, error):
    net = load_course("sample")
    p = MissionPlanner(net, load_mission("sample", net))
    u, v = next(iter(p.graph.edges))
    p.report_blockage(u, v, 0.0, remove=True)
    costs = {e: d["cost"] for e, d in p.graph.edges.items()}
    calls = [lambda: p.route("1.1.1", bad), lambda: p.update_costs(bad),
             lambda: p.value_function(bad), lambda: p.edge_cost(u, v, bad),
             lambda: p.next_action("1.1.1", bad), lambda: p.report_blockage(u, v, bad),
             lambda: p.route_between("1.1.1", "2.1.5", bad),
             lambda: blockage_penalty(bad)]
    for call in calls:
        with pytest.raises(error, match="time|dt"):
            call()
    # nothing was changed by the rejected calls
    assert p.blockages[(u, v)].time == 0.0
    assert {e: d["cost"] for e, d in p.graph.edges.items()} == costs


def test_a_route_at_nan_never_goes_through_a_removed_edge():
    """The reproducer: blockage_penalty(nan) was 0.0, so the removed edge came back."""
    net = load_course("final_event")
    p = MissionPlanner(net, load_mission("final_event", net))
    before = p.route(START["final_event"], 0.0)
    u, v = next((a, b) for a, b in zip(before.path, before.path[1:])
                if p.graph.edges[a, b]["kind"] == "lane")
    p.report_blockage(u, v, 10.0, remove=True)
    with pytest.raises(ValueError, match="finite"):
        p.route(START["final_event"], math.nan)
    after = p.route(START["final_event"], 20.0)
    assert (u, v) not in set(zip(after.path, after.path[1:]))


def test_mission_routes_say_their_unit_is_seconds():
    net = load_course("sample")
    p = MissionPlanner(net, load_mission("sample", net))
    r = p.route("1.1.1", 0.0)
    assert r.unit == "s" and r.cost_s == r.cost / COST_SCALE == r.cost_m
    assert f"cost={r.cost_s:.4f} s" in repr(r)
    seconds = sum(p.graph.edges[a, b]["base_cost"] for a, b in zip(r.path, r.path[1:]))
    assert r.cost == seconds


@pytest.mark.parametrize("name", ["sample", "final_event"])
def test_route_between_equals_networkx_on_one_planner(name):
    import random
    net = load_course(name)
    p = MissionPlanner(net, load_mission(name, net))
    rng = random.Random(7)
    nodes = sorted(p.graph.nodes)
    for t in (0.0, 50.0):
        if t:
            a, b = rng.choice(list(p.graph.edges))
            p.report_blockage(a, b, t - 1.0, remove=True)
        for _ in range(25):
            a, b = rng.choice(nodes), rng.choice(nodes)
            r = p.route_between(a, b, t)
            try:
                expected = nx.dijkstra_path_length(p.graph, a, b, weight=nx_weight)
            except nx.NetworkXNoPath:
                assert r.status == "no_path" and not r.path
                continue
            assert r.status == "solved" and r.cost == expected
            assert r.path[0] == a and r.path[-1] == b
            assert path_cost(p.graph, r.path) == expected
            assert all(p.graph.edges[x, y]["cost"] != INF for x, y in zip(r.path, r.path[1:]))
    # the value function of a goal is computed once and reused
    goal = nodes[3]
    p.route_between(nodes[0], goal, 50.0)
    p.route_between(nodes[1], goal, 50.0)
    assert p.last_expansions == 0


def test_route_between_rejects_unknown_nodes():
    net = load_course("sample")
    p = MissionPlanner(net, [1])
    with pytest.raises(ValueError, match="to_node 'nowhere'"):
        p.route_between("1.1.1", "nowhere")
    with pytest.raises(ValueError, match="from_node 'x'"):
        p.route_between("x", "1.1.1")


_SAMPLE = {}


def _sample_planner():
    if "p" not in _SAMPLE:
        net = load_course("sample")
        _SAMPLE["p"] = MissionPlanner(net, load_mission("sample", net))
    return _SAMPLE["p"]


@settings(max_examples=120, deadline=None, derandomize=True)
@given(st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**6, 10**6),
                 st.text(max_size=4), st.none(), st.booleans()))
def test_any_time_gives_a_route_that_respects_a_removed_edge_or_a_clear_error(time):
    """The class of the NaN defect: whatever time comes in, either it is a finite number of
    seconds and the removed edge is avoided, or the call fails before anything changes."""
    p = _sample_planner()
    u, v = "1.1.1", "1.1.2"
    p.report_blockage(u, v, 0.0, remove=True)
    finite = (isinstance(time, (int, float)) and not isinstance(time, bool)
              and math.isfinite(time))
    try:
        r = p.route("1.1.1", time)
    except (TypeError, ValueError):
        assert not finite
        assert p.blockages[(u, v)].time == 0.0
        return
    assert finite
    hold = 0 <= time < p.params.T_hold
    if hold and r.success:
        assert (u, v) not in set(zip(r.path, r.path[1:]))
