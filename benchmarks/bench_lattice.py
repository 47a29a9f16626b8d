"""Lattice planning speed: A* and AD* on notebook 11's problems beside a flat-array peer.

The problems are notebook 11's parking lot (two rows of parked cars, one free spot): the
car parks nose in and backs in, and AD* repairs its nose-in plan after a blocker appears
(``repair``); then SBPL's ``nav3d_env1`` with the PR2's primitives. On each, in the same
process:

* ``A*``: :func:`boss_tutorial.search.astar`;
* ``AD* eps=1`` and ``AD* eps=3``: :class:`boss_tutorial.search.AnytimeDStar`, backwards
  from the goal, the way :func:`plan_parking` runs it;
* the peer: a plain A* written below over flat arrays (state ids from the coordinates, g
  in a list, CLOSED in a bytearray, every primitive's cost over the whole map computed
  with numpy and every heuristic value filled in before its timed search), over the same
  primitives.

Each planner runs twice: on a **new graph** (``first``: the edge costs, the successor
lists and the heuristic values are built during the search; the heuristic's one-time
table for the fixed end, the h_FS grid, is built before it, as ``AnytimeDStar`` and
``LatticeGraph.heuristic_to`` do) and again on the **same graph** (``kept``: costs,
lists and values are there, which is what the peer's timed run has too). One table gives
both rates beside the peer's, with the ratios; a second says where the first search's
time goes:

* edge costs: the numpy tables of primitive costs, per block of rows and heading (the
  footprint's collision check is the given share of it, measured by pricing the same
  blocks without it);
* successor lists: the per-state lists built from those tables;
* heuristic: h_2D's lazy grid Dijkstra and the h_FS reads, once per state;
* heap: the run's pushes and pops replayed alone on a fresh heap;
* planner: the rest (the search loop, g / rhs / key bookkeeping).

The rates are CPU time of this process (``time.process_time``), the best of ``--rounds``
rounds: the machine is shared, so read the ratios rather than the absolute rates. The
parts are timed with thin wrappers in separate first runs (a wrapper costs a fraction of
a microsecond a call, so the parts are slight over-estimates); each share is a part's
best time over the rounds against the best total of those runs.

Run: ``PYTHONPATH=. python benchmarks/bench_lattice.py [--rounds N] [--profile]``.
"""

from __future__ import annotations

import argparse
import cProfile
import heapq
import importlib
import math
import pstats
import time

import numpy as np

from boss_tutorial.motion.lattice import (
    REVERSE,
    STOPPED,
    LatticeGraph,
    car_lattice,
    mprim_lattice,
    read_sbpl_env,
)
from boss_tutorial.motion.lattice import graph as graph_module
from boss_tutorial.paths import data_path
from boss_tutorial.search import AnytimeDStar, astar
from boss_tutorial.search.costs import COST_SCALE
from boss_tutorial.world.inflation import Box, Circle, Footprint, inflate, obstacle_map
from boss_tutorial.world.mprim import read_mprim

# the modules whose heap calls Parts records (the package exports a function named astar)
astar_module = importlib.import_module("boss_tutorial.search.astar")
queue_module = importlib.import_module("boss_tutorial.search.queue")

INF = math.inf
GOAL = 40_000  # expansions per second (issue 15)
#: the planners' and the peer's timings: CPU time of this process (the machine is shared)
clock = time.process_time


# -- the problems ------------------------------------------------------------------------------
def parking_lot(lattice, extra=()):
    """Notebook 11's lot: two rows of parked cars, one free spot (and ``extra`` obstacles)."""
    cars = [Box(x, 19.6, math.pi / 2, 4.8, 1.9) for x in (4.0, 7.0, 10.0, 16.0, 19.0, 22.0, 25.0)]
    cars += [Box(x, 2.4, math.pi / 2, 4.8, 1.9) for x in (4.0, 7.0, 10.0, 13.0, 16.0, 19.0)]
    om = obstacle_map(cars + list(extra), 30.0, 22.0, 0.5)
    return inflate(om, lattice.footprint, dangerous_cost=2.0, k_decay=2.0), om


START = (3.25, 11.25, 0.0)
NOSE_IN = (13.25, 16.25, math.pi / 2)
BACK_IN = (13.25, 18.25, -math.pi / 2)
BLOCKER = Circle((9.0, 11.2), 0.5)   # notebook 11's blocker on the nose-in path


class Problem:
    """A lattice, its maps, a start pose (with direction) and a goal pose."""

    def __init__(self, name, lattice, cm, om, start, goal):
        self.name, self.lattice, self.cm, self.om = name, lattice, cm, om
        self.start_pose, self.goal_pose = start, goal

    def fresh(self):
        graph = LatticeGraph(self.lattice, self.cm, obstacles=self.om)
        x, y, th, iv = self.start_pose
        return graph, graph.snap(x, y, th, REVERSE if iv else 0), graph.snap(*self.goal_pose,
                                                                             STOPPED)


def problems():
    lat = car_lattice(0.5)
    cm, om = parking_lot(lat)
    yield Problem("lot: nose in", lat, cm, om, START + (0,), NOSE_IN)
    yield Problem("lot: back in", lat, cm, om, START + (0,), BACK_IN)
    env = read_sbpl_env(data_path("sbpl/nav3d_env1.cfg"))
    pr2 = mprim_lattice(read_mprim(data_path("sbpl/pr2.mprim")),
                        Footprint(0.05, 0.05, 0.025, "center"),
                        nominal_vel=env.nominal_vel, time_to_turn_45_s=env.time_to_turn_45_s)
    cm, om = env.maps()
    yield Problem("nav3d_env1 pr2", pr2, cm, om, env.start + (0,), env.goal)


# -- the peer: a plain A* over flat arrays ----------------------------------------------------
def peer_tables(graph):
    """Every primitive's map cost over the whole map (numpy), -1 where it has none."""
    lat = graph.lattice
    h, w = graph.height, graph.width
    pad = graph.pad
    mult = np.pad(graph.costmap.cost.astype(float), pad, constant_values=INF)
    lethal_src = graph.obstacles if graph.obstacles is not None else graph.costmap
    lethal = np.pad(np.isinf(lethal_src.cost), pad, constant_values=True)
    tables = []
    for p in lat.primitives:
        m = np.ones((h, w))
        for dx, dy in p.center_cells.tolist():
            m = np.maximum(m, mult[pad + dy:pad + dy + h, pad + dx:pad + dx + w])
        hit = np.isinf(m)
        for dx, dy in p.footprint_cells.tolist():
            hit |= lethal[pad + dy:pad + dy + h, pad + dx:pad + dx + w]
        with np.errstate(invalid="ignore"):
            c = np.where(m == 1.0, float(p.base_cost), np.ceil(p.base_cost * m - 1e-9))
        c[hit] = -1
        tables.append(c.astype(np.int64).ravel().tolist())
    return tables


def peer_astar(graph, tables, hvals, start, goal):
    """A* over ids ``((iy * W + ix) * N + itheta) * 3 + iv``; returns (cost, expansions)."""
    lat = graph.lattice
    w, n = graph.width, lat.num_headings
    penalty = lat.switch_penalty
    moves = [[(p.index, p.dx, p.dy, p.end_heading, p.direction) for p in ps]
             for ps in lat.by_start]
    size = graph.width * graph.height * n * 3
    g = [INF] * size
    closed = bytearray(size)
    g[start] = 0
    OPEN = [(hvals(start), 0, start)]
    expansions = 0
    while OPEN:
        _, _, s = heapq.heappop(OPEN)
        if closed[s]:
            continue
        closed[s] = 1
        expansions += 1
        if s == goal:
            return g[s], expansions
        iv = s % 3
        if iv == STOPPED:
            continue
        cell_heading = s // 3
        ith = cell_heading % n
        cell = cell_heading // n
        iy, ix = divmod(cell, w)
        gs = g[s]
        for index, dx, dy, j, d in moves[ith]:
            c = tables[index][cell]
            if c < 0:
                continue
            g2 = gs + c + (penalty if d != iv else 0)
            base = (((iy + dy) * w + ix + dx) * n + j) * 3
            for s2 in (base + d, base + STOPPED):
                if g2 < g[s2] and not closed[s2]:
                    g[s2] = g2
                    heapq.heappush(OPEN, (g2 + hvals(s2), -g2, s2))
    return INF, expansions


def run_peer(graph, s, goal):
    """The peer on ``graph``'s map: (seconds of its timed search, expansions, cost,
    seconds of its numpy tables). Its heuristic values are the library's (the same h),
    read from a table filled by an untimed first run."""
    t0 = clock()
    tables = peer_tables(graph)
    t_tables = clock() - t0
    h_to = graph.heuristic_to(goal)
    hcache = {}

    def hvals(sid):
        v = hcache.get(sid)
        if v is None:
            v = hcache[sid] = h_to(sid)
        return v

    peer_astar(graph, tables, hvals, s, goal)                  # fills the h table
    t0 = clock()
    cost, exp = peer_astar(graph, tables, hcache.__getitem__, s, goal)
    return clock() - t0, exp, cost, t_tables


# -- the planners -------------------------------------------------------------------------------
def make_search(planner, graph, s, goal):
    """A function that runs ``planner`` once on ``graph`` (its one-time h_FS grid built
    here, outside the timed call) and returns its PlanResult."""
    if planner == "A*":
        graph.heuristic_to(goal)
        return lambda: astar(graph, s, goal)
    ad = AnytimeDStar(graph, s, goal, epsilon=float(planner.split("=")[1]))
    return ad.plan


def timed(fn):
    t0 = clock()
    r = fn()
    return clock() - t0, r


# -- where the time goes ------------------------------------------------------------------------
class Parts:
    """Thin timing wrappers around the graph's one-time work and a recorder of heap
    operations, installed for one run (``with Parts() as parts: ...``)."""

    def __init__(self):
        self.seconds = {"edge costs": 0.0, "successor lists": 0.0, "heuristic": 0.0}
        self.heap_ops: list = []
        self.tile_calls: list = []
        self.total = 0.0      # the wrapped run's own time (perf_counter, like the parts)
        self._saved = []

    def _patch(self, owner, name, new):
        self._saved.append((owner, name, getattr(owner, name)))
        setattr(owner, name, new)

    def __enter__(self):
        parts = self
        G = graph_module.LatticeGraph
        real_tile, real_h_function = G._tile, G._h_function
        real_succ, real_pred = G.successors, G.predecessors

        def tile(graph, iy, k, inward=False):
            t0 = time.perf_counter()
            out = real_tile(graph, iy, k, inward)
            dt = time.perf_counter() - t0
            parts.seconds["edge costs"] += dt
            parts._nested += dt
            parts.tile_calls.append((graph, iy, k, inward))
            return out

        def lists(real):
            def wrapper(graph, s):
                if s in (graph._succ if real is real_succ else graph._pred):
                    return real(graph, s)
                parts._nested = 0.0
                t0 = time.perf_counter()
                out = real(graph, s)
                parts.seconds["successor lists"] += time.perf_counter() - t0 - parts._nested
                return out
            return wrapper

        def h_function(graph, ref, towards):
            fn = real_h_function(graph, ref, towards)

            def timed_h(s):
                t0 = time.perf_counter()
                v = fn(s)
                parts.seconds["heuristic"] += time.perf_counter() - t0
                return v
            return timed_h

        self._nested = 0.0
        self._patch(G, "_tile", tile)
        self._patch(G, "successors", lists(real_succ))
        self._patch(G, "predecessors", lists(real_pred))
        self._patch(G, "_h_function", h_function)
        # heap operations: A* calls heappush / heappop by name, AD*'s PriorityQueue via
        # the heapq module; record them (to replay alone) without changing what they do
        ops = self.heap_ops

        def push(heap, item):
            ops.append((0, item))
            heapq.heappush(heap, item)

        def pop(heap):
            item = heapq.heappop(heap)
            ops.append((1, item))
            return item

        class RecordingHeapq:
            heappush, heappop, heapify = staticmethod(push), staticmethod(pop), \
                staticmethod(heapq.heapify)

        for name, fn in (("heappush", push), ("heappop", pop)):
            if hasattr(astar_module, name):
                self._patch(astar_module, name, fn)
        self._patch(queue_module, "heapq", RecordingHeapq)
        return self

    def __exit__(self, *exc):
        for owner, name, value in reversed(self._saved):
            setattr(owner, name, value)

    def heap_seconds(self) -> float:
        """The recorded pushes and pops replayed on a fresh heap (AD*'s re-keyings
        rebuild the heap with heapify; those are not replayed, a slight under-estimate)."""
        heap, push, pop = [], heapq.heappush, heapq.heappop
        t0 = time.perf_counter()
        for op, item in self.heap_ops:
            if op == 0:
                push(heap, item)
            elif heap:
                pop(heap)
        return time.perf_counter() - t0

    def footprint_share(self) -> float:
        """The share of the edge-cost tables that is the footprint's collision check:
        the same blocks priced again with and without it (best of five each)."""
        with_fp = without = 0.0
        for graph, iy, k, inward in self.tile_calls:
            specs = (graph._in if inward else graph._out)[k]
            t = iy // graph_module.TILE_ROWS
            y0 = t * graph_module.TILE_ROWS
            y1 = min(graph.height, y0 + graph_module.TILE_ROWS)
            lo, n = (y0 + graph.pad) * graph.pw, (y1 - y0) * graph.pw
            bare = [(c, [], b) for c, _, b in specs]
            best = [INF, INF]
            for _ in range(5):   # the best of five: the machine is shared
                for i, sp in enumerate((specs, bare)):
                    t0 = time.perf_counter()
                    graph._costs(lo, n, sp)
                    best[i] = min(best[i], time.perf_counter() - t0)
            with_fp, without = with_fp + best[0], without + best[1]
        return max(0.0, 1.0 - without / with_fp) if with_fp > 0 else 0.0


# -- running ---------------------------------------------------------------------------------
def parts_of(run, rounds):
    """``rounds`` runs of ``run(parts)`` inside :class:`Parts`; ``run`` sets
    ``parts.total`` around the part of it that is the search."""
    out = []
    for _ in range(rounds):
        with Parts() as parts:
            run(parts)
        out.append(parts)
    return out


def search_in(parts, search):
    t0 = time.perf_counter()
    search()
    parts.total = time.perf_counter() - t0


def measure(problem, rounds):
    """Rows of the two tables for one problem (and its repair, for the lot's nose in)."""
    rows, shares = [], []
    t0 = clock()
    problem.lattice.prepare_hfs()
    t_hfs = clock() - t0
    t0 = clock()
    graph, s, goal = problem.fresh()
    t_graph = clock() - t0
    peer = [run_peer(*problem.fresh()) for _ in range(rounds)]
    peer_exp, peer_cost = peer[0][1], peer[0][2]
    peer_rate = peer_exp / min(p[0] for p in peer)
    t0 = clock()
    graph.heuristic_to(goal)
    t_hfs_goal = clock() - t0
    t0 = clock()
    graph.heuristic_from(s)
    t_hfs_start = clock() - t0
    print(f"{problem.name}: {graph.width} x {graph.height} cells x "
          f"{problem.lattice.num_headings} headings x 3, "
          f"{len(problem.lattice.primitives)} primitives. Once per lattice: h_FS tables "
          f"{t_hfs:.2f} s; per graph: {1e3 * t_graph:.1f} ms; per fixed end: h_FS grid "
          f"{1e3 * t_hfs_goal:.1f} ms (goal, A*), {1e3 * t_hfs_start:.1f} ms (start, AD*); "
          f"the peer's cost tables: {1e3 * min(p[3] for p in peer):.0f} ms (whole map). "
          f"Optimal cost {peer_cost / COST_SCALE:.2f} s")
    for planner in ("A*", "AD* eps=1", "AD* eps=3"):
        first, kept = [], []
        for _ in range(rounds):
            graph, s, goal = problem.fresh()
            dt, r = timed(make_search(planner, graph, s, goal))
            first.append(dt)
            kept.append(timed(make_search(planner, graph, s, goal))[0])
        ok = "ok" if r.cost == peer_cost else f"COST {r.cost} != {peer_cost}"
        rows.append((problem.name, planner, r.expansions, min(first), min(kept), peer_rate,
                     ok))

        def first_run(parts, planner=planner):
            graph, s, goal = problem.fresh()
            search_in(parts, make_search(planner, graph, s, goal))
        shares.append((problem.name, planner, parts_of(first_run, rounds)))
    if problem.name == "lot: nose in":
        rows.append(repair_row(problem, rounds, shares))
    return rows, shares


def planned_then_blocked(problem, cm2, om2):
    """AD* (eps = 3, as in notebook 11) has planned the nose-in lot, then the blocker
    appears: (planner, seconds of update_map, of update_edges, changed edges)."""
    graph, s, goal = problem.fresh()
    planner = AnytimeDStar(graph, s, goal, epsilon=3.0)
    planner.plan()
    t0 = clock()
    changes = graph.update_map(costmap=cm2, obstacles=om2)
    t1 = clock()
    planner.update_edges(changes)
    return planner, t1 - t0, clock() - t1, len(changes)


def repair_row(problem, rounds, shares):
    """AD* repairs its nose-in plan after the blocker appears; the peer plans from scratch
    on the new map."""
    cm2, om2 = parking_lot(problem.lattice, [BLOCKER])
    runs = []
    for _ in range(rounds):
        planner, t_map, t_edges, n_changes = planned_then_blocked(problem, cm2, om2)
        dt, r = timed(planner.plan)
        runs.append((dt, t_map, t_edges))

    def repair(parts):
        planner = planned_then_blocked(problem, cm2, om2)[0]
        search_in(parts, planner.plan)
    shares.append(("lot: repair", "AD* eps=3", parts_of(repair, rounds)))
    fresh = LatticeGraph(problem.lattice, cm2, obstacles=om2)
    s = fresh.snap(*problem.start_pose[:3])
    goal = fresh.snap(*problem.goal_pose, STOPPED)
    peer = [run_peer(fresh, s, goal) for _ in range(rounds)]
    peer_rate = peer[0][1] / min(p[0] for p in peer)
    ok = "ok" if r.cost == peer[0][2] else f"COST {r.cost} != {peer[0][2]}"
    print(f"lot: repair: the blocker appears on the nose-in path: update_map "
          f"{1e3 * min(t[1] for t in runs):.0f} ms ({n_changes} changed edges), "
          f"update_edges {1e3 * min(t[2] for t in runs):.0f} ms, then AD*'s repair "
          f"(the peer plans from scratch on the new map)")
    return ("lot: repair", "AD* eps=3", r.expansions, min(t[0] for t in runs), None,
            peer_rate, ok)


def report(rows, shares):
    print()
    print(f"{'problem':15s} {'planner':10s} {'expansions':>10s} | {'first':>7s} "
          f"{'exp/s':>8s} | {'kept':>7s} {'exp/s':>8s} | {'peer':>8s} | "
          f"{'first/peer':>10s} {'kept/peer':>9s} | cost")
    print(f"{'':15s} {'':10s} {'':10s} | {'[ms]':>7s} {'':8s} | {'[ms]':>7s} {'':8s} | "
          f"{'exp/s':>8s} | {'':10s} {'':9s} |")
    for name, planner, exp, first, kept, peer_rate, ok in rows:
        r1 = exp / first
        k = (f"{1e3 * kept:7.1f} {exp / kept:8.0f}" if kept else f"{'-':>7s} {'-':>8s}")
        k_ratio = f"{exp / kept / peer_rate:9.2f}" if kept else f"{'-':>9s}"
        mark = "" if r1 >= GOAL else "  < goal"
        print(f"{name:15s} {planner:10s} {exp:10d} | {1e3 * first:7.1f} {r1:8.0f} | {k} | "
              f"{peer_rate:8.0f} | {r1 / peer_rate:10.2f} {k_ratio} | {ok}{mark}")
    print(f"\nCPU time of this process, best of the rounds. Goal: {GOAL} expansions per "
          f"second. first: a new graph (edge costs, successor lists and heuristic values are "
          f"built during the search); kept: the same search again on that graph; peer: flat "
          f"arrays, every table filled before its timed search. The repair row is AD*'s "
          f"repair against the peer from scratch on the new map.")
    print("\nWhere the first search's time goes (each part's best time over the rounds, as a "
          "share of the best total; the footprint's collision check is the given share of the "
          "edge costs)")
    print(f"{'problem':15s} {'planner':10s} {'edge costs':>10s} {'(footprint)':>11s} "
          f"{'succ. lists':>11s} {'heuristic':>9s} {'heap':>6s} {'planner':>8s}")
    for name, planner, runs in shares:
        # each part's best (smallest) time over the rounds against the best total: a
        # round that was preempted inflates one part, not the share
        best = {key: INF for key in ("edge costs", "successor lists", "heuristic", "heap")}
        total = min(parts.total for parts in runs)
        for parts in runs:
            sec = dict(parts.seconds, heap=parts.heap_seconds())
            for key, v in sec.items():
                best[key] = min(best[key], v)
        best["planner"] = max(0.0, total - sum(best.values()))
        m = {key: 100 * v / total for key, v in best.items()}
        fp = float(np.median([100 * parts.footprint_share() for parts in runs]))
        print(f"{name:15s} {planner:10s} {m['edge costs']:9.0f}% {fp:10.0f}% "
              f"{m['successor lists']:10.0f}% {m['heuristic']:8.0f}% {m['heap']:5.0f}% "
              f"{m['planner']:7.0f}%")


def profile():
    """cProfile's top entries of A* and AD* (eps = 1) on the nose-in lot (a new graph)."""
    problem = next(problems())
    for label in ("A*", "AD* eps=1"):
        graph, s, goal = problem.fresh()
        search = make_search(label, graph, s, goal)
        prof = cProfile.Profile()
        prof.runcall(search)
        print(f"\n{label} on '{problem.name}', top costs:")
        pstats.Stats(prof).sort_stats("tottime").print_stats(10)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5, help="rounds per planner")
    parser.add_argument("--profile", action="store_true", help="cProfile A* and AD*")
    args = parser.parse_args()
    rows, shares = [], []
    for problem in problems():
        r, s = measure(problem, args.rounds)
        rows += r
        shares += s
    report(rows, shares)
    if args.profile:
        profile()


if __name__ == "__main__":
    main()
