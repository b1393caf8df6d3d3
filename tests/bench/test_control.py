"""The controller benchmark: its measurements and its table (no timing is asserted)."""

import math

from locoman.bench.control import LAWS, MOTIONS, control_tick_benchmark, format_table


def test_benchmark_times_every_law_on_both_motions_and_checks_the_hqp_ticks(robot):
    runs = [
        control_tick_benchmark(robot, law=law, motion=motion, steps=1)
        for motion in MOTIONS
        for law in LAWS
    ]
    for t in runs:
        # feet 12, CoM 3, waist 3, momentum 2, hand 3, gaze 2, posture 20
        assert t.ticks > 300 and t.rows == 45
        assert 0 < t.median_ms <= t.p99_ms <= t.max_ms
        # each tick less its law's solve is shorter than the tick: so are the medians
        assert 0 < t.outside_median_ms < t.median_ms
        assert 0 < t.outside_cpu_median_ms <= t.cpu_median_ms
        if t.law == "projected":
            assert math.isnan(t.certified) and math.isnan(t.max_gap)
        else:
            assert 0.0 <= t.certified <= 1.0 and t.max_gap > -1e-6
    exact = [t for t in runs if t.law == "hqp"]
    assert all(t.certified == 1.0 and t.max_gap < 1e-4 for t in exact)
    result = {
        "robot": "jvrc1",
        "nv": robot.nv,
        "load": 1.0,
        "control": [vars(t) for t in runs],
        "walking": {"median_ms": 0.01, "p99_ms": 0.1, "max_ms": 0.2, "ticks": 10},
        "budget": {"control_ms": 0.2, "walking_ms": 0.02, "walking_ok": True},
    }
    table = format_table(result).splitlines()
    assert table[0].startswith("controller tick, jvrc1 (nv 38)")
    assert len(table) == 3 + len(runs) + 1 and table[-1].startswith("pattern generator")
    assert table[3].split()[:2] == ["normal", "projected"]


def test_pink_contender_walks_the_same_ticks(robot):
    from locoman.bench.contender_pink import PinkContender
    from locoman.bench.contenders import contender_ticks

    ours = control_tick_benchmark(robot, law="projected", steps=1, check=False)
    theirs = contender_ticks(robot, PinkContender, motion="normal", steps=1, check=False)
    assert theirs is not None, "pin-pink is a dev dependency"
    assert theirs["ticks"] == ours.ticks
    assert 0 < theirs["median_ms"] <= theirs["p99_ms"] <= theirs["max_ms"]


def test_a_tick_the_reference_cascade_fails_on_is_counted_not_fatal(robot, monkeypatch):
    """The general cascade that the gaps are measured against can raise `HqpError` on a
    controller problem (seen on the conflicting walk with DAQP's mode): that tick is counted
    and left out of the gaps; the benchmark goes on."""
    from locoman.bench import control
    from locoman.errors import HqpError

    calls = []
    real = control.solve_equalities

    def fail_every_other(*args, **kwargs):
        calls.append(1)
        if len(calls) % 2:
            raise HqpError("DAQP failed on level 3 ('posture')", backend="cascade")
        return real(*args, **kwargs)

    monkeypatch.setattr(control, "solve_equalities", fail_every_other)
    t = control_tick_benchmark(robot, law="hqp", motion="normal", steps=1)
    assert t.reference_failures == (len(calls) + 1) // 2 > 0
    assert 0 <= t.max_gap < 1e-4  # the others compared
    result = {
        "robot": "jvrc1",
        "nv": robot.nv,
        "load": 1.0,
        "control": [vars(t)],
        "walking": {"median_ms": 0.01, "p99_ms": 0.1, "max_ms": 0.2, "ticks": 10},
        "budget": {"control_ms": 0.2, "walking_ms": 0.02, "walking_ok": True},
    }
    assert "failed on" in format_table(result)
