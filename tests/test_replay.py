"""The replay of a mission (boss_tutorial.viz.replay): the hardest-minute choice against a
brute-force count on synthetic logs, the tables against the log, the true lead gap against
the scripted car's own script, and the figures and the animation on a short real run."""

import math
from types import SimpleNamespace

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from boss_tutorial.sim.stack import blocked_road_scenario, lead_car_scenario, run_stack  # noqa: E402
from boss_tutorial.viz.animate import jshtml  # noqa: E402
from boss_tutorial.viz.replay import (  # noqa: E402
    TRACK_SECONDS_PER_EVENT,
    Minute,
    animate_minute,
    draw_mission_map,
    draw_replay_frame,
    draw_state_timeline,
    events_table,
    hardest_minute,
    lead_gaps,
    minute_frames,
    reported_blockages,
)


# --------------------------------------------------------------------------- synthetic logs
def synthetic_run(n=300, dt=0.5, events=(), transitions=(), near=(), far=()):
    """A duck-typed StackRun: ``n`` cycles; ``events`` (time, text); ``transitions``
    (time, from, to): logged as the executive's transitions and as their
    ``behavior: A -> B (why)`` events, as the stack does; ``near`` / ``far``: (t0, t1)
    spans with one track 10 m / 100 m from Boss."""
    log = []
    for k in range(n):
        t = round(k * dt, 9)
        ev = [e for te, e in events if abs(te - t) < 1e-9]
        ev += [f"behavior: {a} -> {b} (because)" for te, a, b in transitions
               if abs(te - t) < 1e-9]
        tracks = [SimpleNamespace(id=1, pose=(10.0, 0.0, 0.0)) for t0, t1 in near
                  if t0 <= t < t1]
        tracks += [SimpleNamespace(id=2, pose=(100.0, 0.0, 0.0)) for t0, t1 in far
                   if t0 <= t < t1]
        log.append(SimpleNamespace(time=t, events=ev, tracks=tracks, ego=(0.0, 0.0, 0.0)))
    trans = [(t, a, b, "because") for t, a, b in transitions]
    return SimpleNamespace(log=log, dt=dt, transitions=lambda: list(trans))


def brute_force(run, window_s=60.0, near_m=30.0):
    """Every window, counted directly: ``(score, t0)`` of the best, earliest on ties."""
    w = int(round(window_s / run.dt))
    best = None
    for k0 in range(len(run.log) - w + 1):
        t0, t1 = run.log[k0].time, run.log[k0].time + w * run.dt
        cycles = run.log[k0:k0 + w]
        n_trans = sum(t0 - 1e-9 <= t < t1 - 1e-9 for t, *_ in run.transitions())
        n_events = sum(not e.startswith("behavior: ") for r in cycles for e in r.events)
        track_s = run.dt * sum(math.hypot(tr.pose[0], tr.pose[1]) <= near_m
                               for r in cycles for tr in r.tracks)
        score = n_trans + n_events + track_s / TRACK_SECONDS_PER_EVENT
        if best is None or score > best[0] + 1e-9:
            best = (score, t0)
    return best


def test_the_cluster_of_events_is_the_hardest_minute():
    # six events between 100 and 110 s, one at 10 s and one at 175 s (more than a minute
    # from the cluster's first): the first window that holds the cluster starts after 50 s
    run = synthetic_run(n=400, events=[(10.0, "a")] + [(100.0 + 2 * i, f"e{i}")
                                                       for i in range(6)] + [(175.0, "b")])
    m = hardest_minute(run)
    assert (m.t0, m.t1, m.k0, m.k1) == (50.5, 110.5, 101, 221)
    assert (m.events, m.transitions, m.track_seconds, m.score) == (6, 0, 0.0, 6.0)


def test_a_transition_counts_once_and_nearby_tracks_weigh_in():
    # at 20-30 s: three transitions (each also logged as a behavior event: counted once);
    # at 200 s: four plain events; at 120 s: two events and a car within 30 m for 25 s
    # (2.5 events); a car far away (100 m) counts for nothing
    run = synthetic_run(n=600,
                        transitions=[(20.0, "A", "B"), (25.0, "B", "C"), (30.0, "C", "A")],
                        events=[(200.0 + i, f"p{i}") for i in range(4)]
                        + [(120.0, "x"), (121.0, "y")],
                        near=[(110.0, 135.0)], far=[(0.0, 300.0)])
    m = hardest_minute(run)
    assert m.transitions == 0 and m.events == 2 and m.track_seconds == 25.0
    assert m.score == 4.5 and m.t0 <= 110.0 and m.t1 >= 135.0
    assert brute_force(run) == (m.score, m.t0)
    # without the nearby car the four plain events win over the three transitions
    m2 = hardest_minute(synthetic_run(n=600, transitions=[(20.0, "A", "B"), (25.0, "B", "C"),
                                                          (30.0, "C", "A")],
                                      events=[(200.0 + i, f"p{i}") for i in range(4)]))
    assert (m2.events, m2.transitions, m2.score) == (4, 0, 4.0) and m2.t0 == 143.5


@settings(max_examples=40, deadline=None)
@given(st.lists(st.integers(0, 239), max_size=25), st.lists(st.integers(0, 239), max_size=8),
       st.lists(st.tuples(st.integers(0, 239), st.integers(1, 60)), max_size=3),
       st.sampled_from([0.5, 1.0]), st.sampled_from([5.0, 20.0, 60.0]))
def test_hardest_minute_is_the_brute_force_best_window(ev, tr, near, dt, window_s):
    n = 240
    run = synthetic_run(n=n, dt=dt, events=[(k * dt, f"e{i}") for i, k in enumerate(ev)],
                        transitions=[(k * dt, "A", "B") for k in tr],
                        near=[(k * dt, (k + d) * dt) for k, d in near])
    m = hardest_minute(run, window_s=window_s)
    assert brute_force(run, window_s) == pytest.approx((m.score, m.t0))
    assert m.k1 - m.k0 == round(window_s / dt) and m.t1 - m.t0 == pytest.approx(window_s)


def test_a_run_shorter_than_the_window_is_one_window_and_bad_input_is_named():
    run = synthetic_run(n=10, events=[(2.0, "x")])
    m = hardest_minute(run)
    assert (m.k0, m.k1, m.t0, m.t1, m.events) == (0, 10, 0.0, 5.0, 1)
    for bad in (0.1, -1.0, math.nan, "60"):
        with pytest.raises(ValueError, match="window_s"):
            hardest_minute(run, window_s=bad)
    with pytest.raises(ValueError, match="near_m"):
        hardest_minute(run, near_m=-1.0)
    with pytest.raises(ValueError, match="no cycles"):
        hardest_minute(synthetic_run(n=0))


def test_minute_frames_spread_evenly_with_both_ends():
    m = Minute(0.0, 60.0, 10, 130, 0, 0, 0.0, 0.0)
    frames = minute_frames(m, 60)
    assert len(frames) == 60 and frames[0] == 10 and frames[-1] == 129
    assert minute_frames(Minute(0.0, 1.5, 4, 7, 0, 0, 0.0, 0.0), 60) == [4, 5, 6]
    for bad in (0, -3, 2.5, True):
        with pytest.raises(ValueError, match="max_frames"):
            minute_frames(m, bad)


# --------------------------------------------------------------------------- a real short run
@pytest.fixture(scope="module")
def run():
    # 8 s of the blocked-road mission: both lanes reported blocked at 1 s, error recovery,
    # checkpoint 1 and the U-turn ordered at 6 s
    return run_stack(blocked_road_scenario(), t_max=8.0)


def test_the_map_and_the_timeline_number_checkpoints_from_the_runs_record(run):
    # checkpoint 1 reached at 6.0 s (the run's record): gold on the map, a line on the timeline
    assert [t for _, _, t in run.checkpoint_times()] == [6.0, None, None]
    ax = draw_mission_map(run, legend=False)
    stars = [c for c in ax.collections if c.get_paths() and len(c.get_offsets()) == 1
             and tuple(c.get_offsets()[0]) in {tuple(run.scenario.network.graph.nodes[wp]["xy"])
                                               for _, wp, _ in run.checkpoint_times()}]
    colours = [tuple(c.get_facecolor()[0]) for c in stars]
    assert len(stars) == 3 and colours.count(matplotlib.colors.to_rgba("white")) == 2
    ax = draw_state_timeline(run)
    assert [line.get_xdata()[0] for line in ax.lines] == [6.0]
    plt.close("all")


def test_events_table_and_blockages_read_the_log(run):
    rows = events_table(run).splitlines()
    assert rows[0].endswith("start on lane 1.1, route through 3 checkpoint(s)")
    assert any("-> U_TURN" in r for r in rows) and all(len(r) <= 110 for r in rows)
    assert len(events_table(run, keep=()).splitlines()) == len(run.events)
    with pytest.raises(TypeError, match="keep"):
        events_table(run, keep="checkpoint")
    blocked = reported_blockages(run)
    assert ("1.1.5", "1.1.6") in blocked and ("1.2.2", "1.2.3") in blocked
    assert len(blocked) == len(set(blocked)) == 6
    assert all(run.planner.graph.has_edge(*e) for e in blocked)


def test_the_figures_draw_on_a_short_run(run):
    fig, axes = plt.subplots(1, 3, figsize=(12, 5))
    draw_mission_map(run, axes[0])
    draw_mission_map(run, axes[1], color_by="speed", legend=False)
    assert [t.get_text() for t in axes[0].texts] == ["1", "2", "3"]
    labels = [t.get_text() for t in axes[0].get_legend().get_texts()]
    assert "reported blocked" in labels and "U-turn begins" in labels
    draw_state_timeline(run, axes[2], highlight=(2.0, 6.0))
    ticks = [t.get_text() for t in axes[2].get_yticklabels()]
    assert ticks == [s for s in ("ROAD.LANE_KEEP", "U_TURN", "ERROR_RECOVERY")
                     if any(r.state == s for r in run.log)]
    with pytest.raises(ValueError, match="color_by"):
        draw_mission_map(run, color_by="colour")
    plt.close("all")
    ax = draw_replay_frame(run, 12)
    assert ax.get_title().startswith("t = 6.0 s   U_TURN")
    plt.close("all")


def test_the_animation_has_the_frames_asked(run):
    m = hardest_minute(run, window_s=4.0)
    anim = animate_minute(run, m, max_frames=5)
    assert jshtml(anim, dpi=30).count("data:image/jpeg;base64") == 5
    anim = animate_minute(run, hardest_minute(run, window_s=1.5), max_frames=60)
    assert jshtml(anim, dpi=30).count("data:image/jpeg;base64") == 3     # 3 cycles
    with pytest.raises(ValueError, match="outside the run"):
        animate_minute(run, Minute(0.0, 60.0, 0, 120, 0, 0, 0.0, 0.0))


def test_lead_gaps_match_the_cars_own_script():
    run = run_stack(lead_car_scenario(), t_max=2.5)
    car = run.scenario.lane_cars[0]
    gaps = lead_gaps(run)
    for r, g in zip(run.log, gaps):
        x, y, _ = car.pose(run.scenario.network, r.time)       # the script, not the log
        bx, by, _ = r.ego[:3]
        # the car is straight ahead on the South Road (both head north)
        assert g == pytest.approx(math.hypot(x - bx, y - by) - 4.1 - car.length / 2,
                                  abs=1e-6)
    assert np.isnan(lead_gaps(run_stack(blocked_road_scenario(), t_max=1.0))).all()


def test_a_frame_on_the_final_event_network_draws():
    # the Final Event's RNDF has exits from zone perimeters and from the middle of lanes:
    # draw_cycle's straight connectors once looked up a lane for each and raised KeyError
    from boss_tutorial.sim.final_event import final_event_scenario
    from boss_tutorial.viz.roads import COLORS

    fe = run_stack(final_event_scenario(short=True), t_max=1.0)
    ax = draw_replay_frame(fe, 1, view_m=200.0)
    zone = matplotlib.colors.to_rgba(COLORS["zone"])
    assert any(p.get_facecolor() == zone for p in ax.patches)        # the start zone
    assert ax.get_title().startswith("t = 0.5 s")
    plt.close("all")


@settings(max_examples=30, deadline=None)
@given(st.floats(20.0, 200.0), st.floats(0.05, 1.0), st.floats(-0.3, 0.3))
def test_lead_gap_is_measured_along_a_curved_road(R, arc, heading_error):
    # a car ahead of Boss on a circular road of radius R (counter-clockwise): the gap is
    # the arc between Boss's front bumper and the car's rear, R (phi_car - phi_front) - L/2;
    # a straight-line measure along Boss's heading loses the car once the road bends
    from boss_tutorial.world.tracks import Lane

    phi = np.linspace(0.0, 2.0, 4001)
    lane = Lane(np.column_stack([R * np.cos(phi), R * np.sin(phi)]), lane_id="arc")
    car = SimpleNamespace(track_id=5, length=4.8, path=lambda net: lane)
    phi_b = 0.1
    gap_rad = (4.1 + 4.8 / 2) / R + arc * (1.5 - 0.1 - (4.1 + 4.8 / 2) / R)
    phi_c = phi_b + gap_rad
    ego = (R * math.cos(phi_b), R * math.sin(phi_b), phi_b + math.pi / 2 + heading_error, 0, 5)
    truth = SimpleNamespace(id=5, length=4.8,
                            pose=(R * math.cos(phi_c), R * math.sin(phi_c), phi_c + math.pi / 2))
    run = SimpleNamespace(scenario=SimpleNamespace(lane_width_m=4.0, network=None,
                                                   lane_cars=[car]),
                          log=[SimpleNamespace(ego=ego, true_tracks=[truth])])
    th = ego[2]
    fx, fy = ego[0] + 4.1 * math.cos(th), ego[1] + 4.1 * math.sin(th)
    phi_f = math.atan2(fy, fx)
    if abs(math.hypot(fx, fy) - R) >= 2.0:
        return                                   # the bumper is off the road: not ahead
    expected = R * (phi_c - phi_f) - 4.8 / 2
    assert lead_gaps(run)[0] == pytest.approx(expected, abs=0.02)
