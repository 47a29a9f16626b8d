"""Benchmark: trajectory generation seeded from the lookup table versus the heuristic seed.

For a fixed batch of goals (the reference's batch: x 8-28 m, |y| <= 10 m, |theta| <= 57
deg, |kappa0| <= 0.09 1/m), solve each goal from Nagy and Kelly's heuristic seed, from the
nearest table entry and from the interpolated table seed, with the ideal model (the
shipped table) and with the boss_like response model (a table built here, at 5 m/s).
Prints time per solve, mean iterations and success rate of each, and the table build
times. Targets (ideal model): the interpolated seed needs >= 30 % fewer iterations on
average than the heuristic seed, and a trajectory solves in < 2 ms.

Usage::

    python benchmarks/bench_trajgen.py [--goals 300]
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from boss_tutorial.motion.lut import build_table, load_default_table
from boss_tutorial.motion.vehicle import VehicleModel


def batch(n: int, seed: int = 2007):
    rng = np.random.default_rng(seed)
    return [((rng.uniform(8, 28), rng.uniform(-10, 10), rng.uniform(-1, 1)),
             rng.uniform(-0.09, 0.09)) for _ in range(n)]


def run(table, goals, speed):
    gen = table.generator()
    rows = {}
    for name in ("heuristic", "nearest", "interpolate"):
        results, t0 = [], time.perf_counter()
        for goal, k0 in goals:
            if name == "heuristic":
                results.append(gen.solve(goal, k0, speed_m_s=speed))
            else:
                results.append(table.solve(goal, k0, speed_m_s=speed, method=name,
                                           generator=gen)[0])
        rows[name] = (results, time.perf_counter() - t0)
    common = np.all([[r.converged for r in res] for res, _ in rows.values()], axis=0)
    out = {}
    for name, (res, dt) in rows.items():
        ok = np.array([r.converged for r in res])
        out[name] = dict(
            ms=1e3 * dt / len(res),
            it=np.mean([r.iterations for r, c in zip(res, common) if c]),
            rollouts=np.mean([r.rollouts for r, c in zip(res, common) if c]),
            ok=ok.mean())
    return out, int(common.sum())


def time_solved(table, goals, speed, method, repeat=3):
    """Best-of-repeat mean time (ms) per solve over the goals that converge."""
    gen = table.generator()
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        for goal, k0 in goals:
            if method == "heuristic":
                gen.solve(goal, k0, speed_m_s=speed)
            else:
                table.solve(goal, k0, speed_m_s=speed, method=method, generator=gen)
        best = min(best, time.perf_counter() - t0)
    return 1e3 * best / len(goals)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--goals", type=int, default=300)
    args = ap.parse_args(argv)
    goals = batch(args.goals)

    ideal = load_default_table()
    print(f"shipped ideal table: {ideal.n_valid}/{ideal.n_entries} valid, built in "
          f"{ideal.build_seconds:.1f} s (tools/build_lut.py)")
    t0 = time.perf_counter()
    boss = build_table(np.arange(5.0, 35.1, 5.0), np.arange(0.0, 12.1, 2.0),
                       np.radians(np.arange(-60.0, 60.1, 15.0)), np.linspace(-0.1, 0.1, 5),
                       speed_m_s=(5.0,), model=VehicleModel("boss_like"))
    print(f"boss_like table at 5 m/s: {boss.n_valid}/{boss.n_entries} valid, built in "
          f"{time.perf_counter() - t0:.1f} s")
    print()
    header = (f"{'model':10s} {'seed':12s} {'success':>8s} {'mean it':>8s} {'rollouts':>9s} "
              f"{'ms/solve':>9s} {'ms/solved':>10s}")
    print("ms/solve: over the whole batch; ms/solved: best of 3 over the goals the "
          "heuristic seed solves")
    print(header)
    print("-" * len(header))
    verdict = []
    for label, table, speed, sub in (("ideal", ideal, 5.0, goals),
                                     ("boss_like", boss, 5.0, goals[: max(args.goals // 3, 1)])):
        stats, n_common = run(table, sub, speed)
        gen = table.generator()
        conv = [(g, k) for (g, k) in sub if gen.solve(g, k, speed_m_s=speed).converged]
        for name, s in stats.items():
            ms_solved = time_solved(table, conv, speed, name)
            print(f"{label:10s} {name:12s} {100 * s['ok']:7.1f}% {s['it']:8.2f} "
                  f"{s['rollouts']:9.1f} {s['ms']:9.3f} {ms_solved:10.3f}")
            if label == "ideal" and name == "interpolate":
                verdict.append(("ideal: time per solved trajectory (interpolated seed) < 2 ms",
                                ms_solved < 2.0, f"{ms_solved:.3f} ms"))
        h, i = stats["heuristic"]["it"], stats["interpolate"]["it"]
        print(f"{'':10s} {n_common} goals solved by all seeds; interpolated seed: "
              f"{100 * (1 - i / h):.0f} % fewer iterations than the heuristic")
        if label == "ideal":
            verdict.append(("ideal: interpolated seed >= 30 % fewer iterations",
                            i <= 0.7 * h, f"{100 * (1 - i / h):.0f} %"))
            verdict.append(("ideal: table seeds succeed at least as often",
                            min(stats["nearest"]["ok"], stats["interpolate"]["ok"])
                            >= stats["heuristic"]["ok"], ""))
        print()
    for what, ok, value in verdict:
        print(f"{'PASS' if ok else 'MISS'}  {what}  {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
