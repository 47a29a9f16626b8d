"""AD* against independent oracles: networkx Dijkstra on the current graph, the epsilon
bound of every published solution, trace invariants of OPEN / CLOSED / INCONS, and
Moving AI optimal lengths."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from oracles import SuccessorCounter, nx_cost, nx_grid, path_cost, random_costs

from boss_tutorial.paths import data_path
from boss_tutorial.search import BUDGET_EXHAUSTED, NO_PATH, SOLVED, ExplicitGraph, Trace
from boss_tutorial.search.anytime_dstar import AnytimeDStar, SignificantChange
from boss_tutorial.world import GridGraph, read_map, read_scen

INF = math.inf
EPSILONS = [1.0, 1.5, 2.5, 3.0]


def random_problem(seed, h, w, **kw):
    """A random grid with dangerous and lethal cells and free start / goal cells."""
    rng = np.random.default_rng(seed)
    cost = random_costs(rng, h, w, **kw)
    free = np.argwhere(np.isfinite(cost))
    if len(free) == 0:
        cost[0, 0] = 1.0
        free = np.argwhere(np.isfinite(cost))
    (sy, sx), (gy, gx) = free[rng.integers(len(free))], free[rng.integers(len(free))]
    grid = GridGraph(cost)
    return rng, grid, grid.state(int(sx), int(sy)), grid.state(int(gx), int(gy))


def optimal(grid, s, t):
    """Fresh Dijkstra (networkx) on a graph built from the cost array alone."""
    return nx_cost(nx_grid(grid.costmap.cost), s, t)


def check_result(planner, r, opt):
    """The final answer equals the optimum and every published solution is within its
    bound: cost <= eps * optimal and cost <= eps' * optimal."""
    assert r.cost == opt, (r.cost, opt, r.reason)
    assert r.success == (opt < INF)
    for it in r.iterations:
        if it.cost < INF:
            assert it.cost >= opt  # never too low
            assert it.cost <= it.epsilon * opt * (1 + 1e-12)
            assert 1 <= it.bound <= it.epsilon
            assert it.cost <= it.bound * opt * (1 + 1e-12)
            assert path_cost(planner.graph, it.path) == it.cost
    if r.success:
        assert r.path[0] == planner.start and r.path[-1] == planner.goal
        assert path_cost(planner.graph, r.path) == r.cost
        assert r.epsilon == 1.0
        # the planner's own estimate is never below the optimum either
        assert planner.g.get(planner.start, INF) >= opt
    else:
        assert r.status == NO_PATH and r.path == [] and "no path" in r.reason


@settings(max_examples=80, deadline=None, derandomize=True)
@given(seed=st.integers(0, 10**6), h=st.integers(1, 14), w=st.integers(1, 14))
def test_epsilon_one_equals_networkx_dijkstra(seed, h, w):
    _, grid, s, g = random_problem(seed, h, w)
    planner = AnytimeDStar(grid, s, g, epsilon=1.0)
    r = planner.plan()
    check_result(planner, r, optimal(grid, s, g))
    assert len(r.iterations) == 1 and r.iterations[0].epsilon == 1.0


@settings(max_examples=60, deadline=None, derandomize=True)
@given(seed=st.integers(0, 10**6), h=st.integers(2, 16), w=st.integers(2, 16),
       eps=st.sampled_from(EPSILONS[1:] + [5.0]), step=st.sampled_from([0.5, 1.0, 0.3]))
def test_every_published_solution_within_epsilon_bound(seed, h, w, eps, step):
    _, grid, s, g = random_problem(seed, h, w)
    planner = AnytimeDStar(grid, s, g, epsilon=eps, epsilon_step=step)
    r = planner.plan()
    opt = optimal(grid, s, g)
    check_result(planner, r, opt)
    if r.success:
        epsilons = [it.epsilon for it in r.iterations]
        expected = [eps]
        while expected[-1] > 1:  # eps, eps - step, ..., exactly 1, never below
            expected.append(max(1.0, round(expected[-1] - step, 10)))
        assert epsilons == pytest.approx(expected)
        assert epsilons[-1] == 1.0 and planner.epsilon == 1.0
        assert sum(it.expansions for it in r.iterations) == r.expansions


def random_change(rng, grid, protect):
    """Block, free, raise or lower a few random cells (never the protected ones)."""
    n = int(rng.integers(1, 4))
    cells = [(int(rng.integers(grid.width)), int(rng.integers(grid.height)))
             for _ in range(n)]
    cells = [c for c in cells if grid.state(*c) not in protect]
    multiplier = float(rng.choice([1.0, 1.5, 2.0, 5.0, INF]))
    return grid.set_cells(cells, multiplier)


@settings(max_examples=50, deadline=None, derandomize=True)
@given(seed=st.integers(0, 10**6), h=st.integers(2, 14), w=st.integers(2, 14),
       eps=st.sampled_from(EPSILONS), mode=st.sampled_from(["raise_epsilon", "replan"]),
       steps=st.integers(1, 7))
def test_random_changes_and_moves_match_fresh_dijkstra(seed, h, w, eps, mode, steps):
    rng, grid, s, g = random_problem(seed, h, w)
    planner = AnytimeDStar(grid, s, g, epsilon=eps, on_significant=mode)
    check_result(planner, planner.plan(), optimal(grid, s, g))
    for _ in range(steps):
        planner.update_edges(random_change(rng, grid, {planner.start, g}))
        if planner.path and len(planner.path) > 2 and rng.random() < 0.5:
            nxt = planner.path[1]
            if not grid.is_lethal(nxt):
                planner.move_start(nxt)
        r = planner.plan()
        check_result(planner, r, optimal(grid, planner.start, g))


@pytest.mark.parametrize("eps,step", [(3.0, 1.0), (2.5, 0.5)])
def test_repairs_at_raised_epsilon_on_many_seeds(eps, step):
    """Many small maps where every change on the path raises epsilon again, so repairs run
    with inflated keys and under-consistent states (where a wrong key shows)."""
    for seed in range(120):
        rng, grid, s, g = random_problem(seed, 3 + seed % 8, 3 + (seed // 8) % 8)
        planner = AnytimeDStar(grid, s, g, epsilon=eps, epsilon_step=step)
        check_result(planner, planner.plan(), optimal(grid, s, g))
        for _ in range(4):
            planner.update_edges(random_change(rng, grid, {planner.start, g}))
            check_result(planner, planner.plan(), optimal(grid, planner.start, g))


def replay_sets(trace):
    """Replay OPEN / CLOSED / INCONS from the events, checking the invariants as we go:
    a state is never in OPEN and INCONS at once, INCONS only holds CLOSED states, and at
    every episode INCONS is emptied into OPEN."""
    OPEN, CLOSED, INCONS = set(), set(), set()
    episodes = 0
    for i, e in enumerate(trace.events):
        k, s = e.kind, e.state
        if k == "open_insert":
            assert s not in INCONS and s not in CLOSED, (i, e)
            OPEN.add(s)
        elif k in ("open_remove", "expand"):
            assert s in OPEN, (i, e)
            OPEN.discard(s)
        elif k == "closed_insert":
            CLOSED.add(s)
        elif k == "closed_clear":
            CLOSED.clear()
            assert not INCONS, (i, "INCONS not emptied before CLOSED was cleared")
        elif k == "incons_insert":
            assert s not in OPEN and s in CLOSED, (i, e)
            INCONS.add(s)
        elif k == "incons_remove":
            assert s in INCONS, (i, e)
            INCONS.discard(s)
        elif k == "iteration":
            episodes += 1
            nxt = trace.events[i + 1]
            assert nxt.kind == "incons_to_open", "each episode begins with INCONS -> OPEN"
            assert set(nxt["states"]) == INCONS, (i, nxt, INCONS)
        elif k == "incons_to_open":
            OPEN |= INCONS
            INCONS.clear()
        elif k == "open_rekey":
            assert set(e["keys"]) == OPEN, (i, "re-key must cover all of OPEN")
        assert not (OPEN & INCONS), (i, e, OPEN & INCONS)
    return OPEN, CLOSED, INCONS, episodes


@settings(max_examples=30, deadline=None, derandomize=True)
@given(seed=st.integers(0, 10**6), h=st.integers(3, 12), w=st.integers(3, 12),
       eps=st.sampled_from(EPSILONS[1:]))
def test_trace_invariants_of_incons(seed, h, w, eps):
    rng, grid, s, g = random_problem(seed, h, w)
    trace = Trace()
    planner = AnytimeDStar(grid, s, g, epsilon=eps, epsilon_step=0.5, trace=trace)
    planner.plan()
    for _ in range(4):
        planner.update_edges(random_change(rng, grid, {planner.start, g}))
        planner.plan()
    OPEN, CLOSED, INCONS, episodes = replay_sets(trace)
    assert OPEN == set(planner.OPEN) and INCONS == planner.INCONS
    assert CLOSED == planner.CLOSED
    assert episodes == planner.episodes == len(trace.of_kind("incons_to_open"))


def test_incons_is_used_and_emptied():
    """On a map where inflation closes states early, INCONS fills during an episode and
    the next episode moves every one of them into OPEN."""
    trace = Trace()
    found = False
    for seed in range(40):
        _, grid, s, g = random_problem(seed, 14, 14)
        trace = Trace()
        AnytimeDStar(grid, s, g, epsilon=3.0, trace=trace).plan()
        moved = [e["states"] for e in trace.of_kind("incons_to_open")]
        if any(moved):
            found = True
            replay_sets(trace)
            break
    assert found, "no random map put a state in INCONS"


def corridor():
    """A 3 x 9 corridor map with a wall gap; start on the left, goal on the right."""
    grid = GridGraph.from_strings([".........",
                                   ".........",
                                   "........."])
    return grid, grid.state(0, 1), grid.state(8, 1)


def test_significant_change_raises_epsilon_to_its_initial_value():
    grid, s, g = corridor()
    planner = AnytimeDStar(grid, s, g, epsilon=3.0, epsilon_step=1.0)
    r = planner.plan()
    assert [it.epsilon for it in r.iterations] == [3.0, 2.0, 1.0]
    # block a cell of the current path: an infinite rise on the path is significant
    cell = grid.xy(r.path[4])
    changes = grid.block([cell])
    assert planner.significant_change(changes, planner.path)
    planner.update_edges(changes)
    assert planner.epsilon == 3.0
    r2 = planner.plan()
    assert [it.epsilon for it in r2.iterations] == [3.0, 2.0, 1.0]
    check_result(planner, r2, optimal(grid, s, g))


def test_insignificant_change_keeps_decreasing_epsilon():
    grid, s, g = corridor()
    planner = AnytimeDStar(grid, s, g, epsilon=3.0, epsilon_step=1.0)
    planner.plan(max_expansions=1)  # stop in the first episode, at epsilon = 3
    r = planner.plan(max_expansions=10**6)
    assert r.iterations[0].epsilon == 3.0
    # a dangerous cell far from the path: few edges, off the path -> not significant
    off = next(grid.xy(t) for t in range(grid.num_states) if t not in planner.path)
    changes = grid.set_cells([off], 2.0)
    assert not planner.significant_change(changes, planner.path)
    planner.update_edges(changes)
    assert planner.epsilon == 1.0
    r2 = planner.plan()
    assert [it.epsilon for it in r2.iterations] == [1.0]
    check_result(planner, r2, optimal(grid, s, g))


def test_insignificant_change_mid_anytime_lowers_epsilon_next_episode():
    grid, s, g = corridor()
    planner = AnytimeDStar(grid, s, g, epsilon=3.0, epsilon_step=1.0)
    first = planner.plan(max_expansions=10**6)
    # run only the first episode: replay with a budget that ends after it
    planner = AnytimeDStar(grid, s, g, epsilon=3.0, epsilon_step=1.0)
    r = planner.plan(max_expansions=first.iterations[0].expansions)
    assert [it.epsilon for it in r.iterations] == [3.0] and r.success
    off = next(grid.xy(t) for t in range(grid.num_states) if t not in planner.path)
    planner.update_edges(grid.set_cells([off], 2.0))
    r2 = planner.plan()
    assert [it.epsilon for it in r2.iterations] == [2.0, 1.0]  # the paper: elif eps > 1
    check_result(planner, r2, optimal(grid, s, g))


def test_many_changed_edges_are_significant():
    grid, s, g = corridor()
    rule = SignificantChange(max_edges=10, path_rise=None)
    planner = AnytimeDStar(grid, s, g, epsilon=2.0, significant_change=rule)
    planner.plan()
    far = [(x, 0) for x in range(3, 6)]  # a dangerous strip: > 10 edges change
    changes = grid.set_cells(far, 1.5)
    assert len(changes) > 10
    planner.update_edges(changes)
    assert planner.epsilon == 2.0
    check_result(planner, planner.plan(), optimal(grid, s, g))


def test_path_rise_threshold():
    rule = SignificantChange(max_edges=None, path_rise=0.5)
    path = [0, 1, 2]
    from boss_tutorial.search import EdgeChange
    assert not rule([EdgeChange(0, 1, 100, 150)], path)     # exactly +50%: not more
    assert rule([EdgeChange(0, 1, 100, 151)], path)
    assert not rule([EdgeChange(1, 0, 100, 1000)], path)    # the reverse edge is not on it
    assert rule([EdgeChange(1, 2, 100, INF)], path)
    assert not SignificantChange(max_edges=3, path_rise=None)([EdgeChange(5, 6, 1, 2)] * 3, [])
    with pytest.raises(ValueError, match="max_edges"):
        SignificantChange(max_edges=-1)
    with pytest.raises(ValueError, match="path_rise"):
        SignificantChange(path_rise=float("nan"))


def test_replan_from_scratch_on_significant_change():
    grid, s, g = corridor()
    planner = AnytimeDStar(grid, s, g, epsilon=2.5, on_significant="replan")
    r = planner.plan()
    planner.update_edges(grid.block([grid.xy(r.path[3])]))
    assert planner.replans == 1 and planner.epsilon == 2.5
    assert planner.g == {} and planner.rhs == {g: 0} and list(planner.OPEN) == [g]
    check_result(planner, planner.plan(), optimal(grid, s, g))
    # never significant: no replan, no raise
    planner = AnytimeDStar(grid, s, g, epsilon=2.5, on_significant="replan",
                           significant_change=None)
    r = planner.plan()
    planner.update_edges(grid.free([grid.xy(r.path[3])]))
    assert planner.replans == 0 and planner.epsilon == 1.0


def test_custom_rule_is_called_with_changes_and_path():
    grid, s, g = corridor()
    seen = []

    def rule(changes, path):
        seen.append((len(changes), list(path)))
        return True

    planner = AnytimeDStar(grid, s, g, epsilon=2.0, significant_change=rule)
    r = planner.plan()
    changes = grid.set_cells([(4, 0)], 3.0)
    planner.update_edges(changes)
    assert seen == [(len(changes), r.path)] and planner.epsilon == 2.0


def test_no_path_start_equals_goal_and_goal_walled_in_then_freed():
    grid = GridGraph.from_strings(["..#..",
                                   "..#..",
                                   "....."])
    s, g = grid.state(0, 0), grid.state(4, 0)
    planner = AnytimeDStar(grid, s, g, epsilon=2.0)
    check_result(planner, planner.plan(), optimal(grid, s, g))
    wall = [(2, 2)]
    planner.update_edges(grid.block(wall))
    r = planner.plan()
    assert r.status == NO_PATH and r.cost == INF and r.path == []
    assert planner.plan().status == NO_PATH  # asking again: still no path, no work
    planner.update_edges(grid.free(wall))
    check_result(planner, planner.plan(), optimal(grid, s, g))
    # start == goal
    p2 = AnytimeDStar(grid, s, s, epsilon=3.0)
    r2 = p2.plan()
    assert r2.status == SOLVED and r2.path == [s] and r2.cost == 0 and r2.epsilon == 1.0
    # walled in from the start
    walled = GridGraph.from_strings([".#.", "##.", "..."])
    r3 = AnytimeDStar(walled, walled.state(0, 0), walled.state(2, 2)).plan()
    assert r3.status == NO_PATH


@pytest.mark.parametrize("eps", [0.5, 0.999, -1, float("nan"), float("inf"), -float("inf")])
def test_bad_epsilon_raises(eps):
    grid, s, g = corridor()
    with pytest.raises(ValueError, match="epsilon"):
        AnytimeDStar(grid, s, g, epsilon=eps)


def test_bad_arguments_raise():
    grid, s, g = corridor()
    with pytest.raises(TypeError, match="epsilon"):
        AnytimeDStar(grid, s, g, epsilon="3")
    for step in (0, -0.5, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="epsilon_step"):
            AnytimeDStar(grid, s, g, epsilon_step=step)
    with pytest.raises(ValueError, match="on_significant"):
        AnytimeDStar(grid, s, g, on_significant="panic")
    with pytest.raises(TypeError, match="significant_change"):
        AnytimeDStar(grid, s, g, significant_change=3)
    blocked = GridGraph.from_strings(["#.."])
    with pytest.raises(ValueError, match="start"):
        AnytimeDStar(blocked, 0, 2)
    with pytest.raises(ValueError, match="goal"):
        AnytimeDStar(blocked, 2, 0)
    with pytest.raises(ValueError, match="max_expansions"):
        AnytimeDStar(grid, s, g).plan(max_expansions=0)


def state_of(planner):
    return (dict(planner.g), dict(planner.rhs), dict(planner.OPEN.key_of), set(planner.CLOSED),
            set(planner.INCONS), planner.epsilon, planner.start, planner._pending)


def test_bad_changes_and_moves_leave_the_planner_unchanged():
    grid, s, g = corridor()
    planner = AnytimeDStar(grid, s, g, epsilon=2.0)
    r = planner.plan(max_expansions=5)
    before = state_of(planner)
    good = grid.set_cells([(4, 0)], 2.0)
    bad_lists = [
        [good[0], (1, 2, 3)],                              # not a 4-tuple
        [good[0], (good[1].u, good[1].v, 5, -3)],          # negative cost
        [good[0], (good[1].u, good[1].v, 5, 2.5)],         # not an integer
        [good[0], (good[1].u, good[1].v, 5, float("nan"))],
        [(good[0].u, good[0].v, good[0].old, good[0].new + 1)],  # the graph disagrees
        [(10**6, 0, 1, 2)],                                 # not an edge of the graph
        "edges",
    ]
    for bad in bad_lists:
        with pytest.raises(ValueError):
            planner.update_edges(bad)
        assert state_of(planner) == before
    for bad_start in (-1, 10**6, "x"):
        with pytest.raises(ValueError):
            planner.move_start(bad_start)
        assert state_of(planner) == before
    planner.update_edges(good)  # the good ones still work afterwards
    r = planner.plan()
    check_result(planner, r, optimal(grid, s, g))


def test_budget_returns_first_solution_and_resumes():
    _, grid, s, g = random_problem(3, 20, 20, p_lethal=0.15)
    full = AnytimeDStar(grid, s, g, epsilon=3.0).plan()
    assert full.success and len(full.iterations) == 5
    planner = AnytimeDStar(grid, s, g, epsilon=3.0)
    r = planner.plan(max_expansions=1)
    assert r.status == BUDGET_EXHAUSTED and r.path == [] and r.expansions == 1
    first = full.iterations[0].expansions
    r = planner.plan(max_expansions=first - 1 + full.iterations[1].expansions // 2 or 1)
    assert r.status == SOLVED and r.iterations[0].epsilon == 3.0
    assert r.epsilon > 1 or r.cost == full.cost
    rest = planner.plan()
    assert rest.cost == full.cost and rest.epsilon == 1.0
    total = 1 + r.expansions + rest.expansions
    assert total == full.expansions  # resuming repeats no work
    again = planner.plan()
    assert again.cost == full.cost and again.expansions == 0 and "nothing changed" in again.reason


def test_time_limit_is_accepted():
    _, grid, s, g = random_problem(5, 12, 12)
    r = AnytimeDStar(grid, s, g).plan(time_limit=30.0)
    assert r.cost == optimal(grid, s, g)


def test_inflating_under_consistent_keys_gives_too_low_cost():
    """Subtle point 6 on three states: S -> A -> G, then c(A, G) rises from 8 to 22.

    A is under-consistent (g = 8 < rhs = 22). With the paper's key [g + h; g] = [11; 8]
    A comes before s_start's key [11; 11] and is repaired; inflated, [8 + 2*3; 8] =
    [14; 8] does not, the loop stops at once and g(S) = 11 < 25, the true cost."""
    h = {"S": 0, "A": 3, "G": 11}

    class Inflated(AnytimeDStar):
        def key(self, s):
            m = min(self.g.get(s, INF), self.rhs.get(s, INF))
            return (self.eps_den * m + self.eps_num * self.h(s), m)

    for cls, ok in ((AnytimeDStar, True), (Inflated, False)):
        graph = ExplicitGraph([("S", "A", 3), ("A", "G", 8)], lambda a, b: h[b])
        planner = cls(graph, "S", "G", epsilon=2.0, epsilon_step=1.0)
        assert planner.plan().cost == 11
        planner.update_edges(graph.set_cost("A", "G", 22))
        if ok:
            r = planner.plan()
            assert r.cost == 25 and r.iterations[0].epsilon == 2.0
        else:
            with pytest.raises(RuntimeError, match="too-low"):
                planner.plan()
            assert planner.g["S"] == 11


def test_trace_records_epsilon_solutions_and_changes():
    grid, s, g = corridor()
    trace = Trace()
    planner = AnytimeDStar(grid, s, g, epsilon=2.0, epsilon_step=0.5, trace=trace)
    r = planner.plan()
    sols = trace.solutions()
    assert [e["epsilon"] for e in sols] == [2.0, 1.5, 1.0]
    assert sols[-1]["path"] == r.path and sols[-1]["cost"] == r.cost
    assert [e["epsilon"] for e in trace.of_kind("iteration")] == [2.0, 1.5, 1.0]
    n = len(trace)
    changes = grid.block([grid.xy(r.path[2])])
    planner.update_edges(changes)
    planner.move_start(grid.state(0, 0))
    kinds = [e.kind for e in trace.events[n:]]
    assert kinds.count("edge_change") == len(changes) and kinds[-1] == "start_moved"
    assert "epsilon" in kinds  # the significant change raised it
    # keys in the trace are in cost units: the goal's first key is eps * h
    k = trace.of_kind("open_insert")[0]["key"]
    assert k == (2.0 * grid.heuristic(s, g), 0)


def test_moving_start_along_the_path_to_the_goal():
    _, grid, s, g = random_problem(11, 15, 15, p_lethal=0.2)
    planner = AnytimeDStar(grid, s, g, epsilon=2.5)
    r = planner.plan()
    steps = 0
    while r.success and planner.start != g:
        planner.move_start(planner.next_step())
        r = planner.plan()
        check_result(planner, r, optimal(grid, planner.start, g))
        steps += 1
    assert planner.next_step() is None and steps >= 1


def test_movingai_arena_lengths():
    m = read_map(data_path("movingai/maps/dao/arena.map"))
    problems = read_scen(data_path("movingai/scenarios/dao/arena.map.scen"))
    grid = GridGraph.from_movingai(m)
    for p in problems[::16]:
        r = AnytimeDStar(grid, grid.state(*p.start), grid.state(*p.goal), epsilon=2.5).plan()
        assert abs(grid.path_length(r.path) - p.optimal_length) <= p.tolerance, p.line


# -- the incremental rhs (issue 15): rhs(s) is the one-step look-ahead after every call --------
def check_rhs_is_the_minimum(planner, where):
    """rhs(s) == min over successors s' of c(s, s') + g(s') for every state the search
    touched (an entry in g or rhs), and rhs(s_goal) == 0: the paper's definition,
    recomputed here from the graph's current edges."""
    graph, g, rhs = planner.graph, planner.g, planner.rhs
    assert rhs.get(planner.goal) == 0, where
    for s in set(g) | set(rhs):
        if s == planner.goal:
            continue
        best = min((c + g.get(s2, INF) for s2, c in graph.successors(s)), default=INF)
        assert rhs.get(s, INF) == best, (where, s, rhs.get(s, INF), best)


RHS_OPERATION = st.one_of(
    st.tuples(st.just("plan"), st.integers(0, 8)),       # 0: no budget, else max_expansions
    st.tuples(st.just("change"), st.integers(0, 10**6)),
    st.tuples(st.just("move"), st.integers(0, 10**6)),
)


@settings(max_examples=120, deadline=None, derandomize=True)
@given(seed=st.integers(0, 10**6), h=st.integers(2, 10), w=st.integers(2, 10),
       eps=st.sampled_from(EPSILONS), mode=st.sampled_from(["raise_epsilon", "replan"]),
       ops=st.lists(RHS_OPERATION, max_size=10))
def test_incremental_rhs_is_the_minimum_over_successors(seed, h, w, eps, mode, ops):
    """rhs is lowered as min(rhs, c + g) when g falls or an edge gets cheaper, and
    recomputed over the successors only when g rises or an edge it came through gets
    dearer; after any sequence of (budgeted) searches, edge changes and start moves it
    must equal the minimum over successors everywhere the search has been."""
    rng, grid, s, g = random_problem(seed, h, w)
    planner = AnytimeDStar(grid, s, g, epsilon=eps, epsilon_step=0.5, on_significant=mode)
    check_rhs_is_the_minimum(planner, "initialize")
    for i, (op, a) in enumerate(ops):
        where = f"step {i}: {op} {a}"
        if op == "plan":
            planner.plan(max_expansions=a or None)
        elif op == "change":
            planner.update_edges(random_change(np.random.default_rng(a), grid,
                                               {planner.start, g}))
        else:
            free = [c for c in range(grid.num_states) if not grid.is_lethal(c)]
            planner.move_start(free[a % len(free)])
        check_rhs_is_the_minimum(planner, where)
    r = planner.plan()
    check_rhs_is_the_minimum(planner, "last plan")
    check_result(planner, r, optimal(grid, planner.start, g))


def test_cheaper_edges_and_dearer_unused_edges_rescan_nothing():
    """Issue 15: update_edges ran UpdateState(u) with a full rescan for every changed
    edge. A cheaper edge only offers a new minimum (rhs = min(rhs, c + g)); a dearer edge
    that rhs(u) did not come through changes nothing."""
    graph = ExplicitGraph([("S", "A", 5), ("A", "G", 5), ("S", "B", 4), ("B", "A", 1),
                           ("B", "G", 9), ("S", "C", 1), ("C", "G", 20)])
    counted = SuccessorCounter(graph)
    planner = AnytimeDStar(counted, "S", "G", epsilon=1.0)
    assert planner.plan().cost == 10
    counted.scans = 0
    planner.update_edges(graph.set_cost("C", "G", 3))   # cheaper: S -> C -> G costs 4
    planner.update_edges(graph.set_cost("B", "G", 30))  # dearer, but rhs(B) = 1 + g(A)
    assert counted.scans == 0
    assert planner.rhs["C"] == 3 and planner.rhs["B"] == 6
    r = planner.plan()
    assert r.path == ["S", "C", "G"] and r.cost == 4
    counted.scans = 0
    planner.update_edges(graph.set_cost("C", "G", 50))  # dearer, and rhs(C) came through it
    assert counted.scans == 1 and planner.rhs["C"] == 50
    assert planner.plan().cost == 10
    check_rhs_is_the_minimum(planner, "after the repairs")
