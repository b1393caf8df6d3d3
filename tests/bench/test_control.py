"""The controller benchmark: its measurements and its table (no timing is asserted)."""

from locoman.bench.control import control_tick_benchmark, format_table


def test_benchmark_table(robot):
    times = {law: control_tick_benchmark(robot, law=law, steps=1) for law in ("projected", "hqp")}
    for law, t in times.items():
        assert (
            t.law == law and t.ticks > 300 and t.rows == 45
        )  # feet 12, CoM 3, waist 3, momentum 2, hand 3, gaze 2, posture 20
        assert 0 < t.median_ms <= t.p99_ms <= t.max_ms
    result = {
        "nv": robot.nv,
        "control": {law: vars(t) for law, t in times.items()},
        "walking": {"median_ms": 0.05, "p99_ms": 0.1, "max_ms": 0.2, "ticks": 10},
        "budget": {
            "control_ms": 1.0,
            "walking_ms": 0.1,
            "control_ok": {"projected": True, "hqp": False},
            "walking_ok": True,
        },
    }
    table = format_table(result).splitlines()
    assert "controller projected (45 rows, nv 38)" in table[2] and table[2].endswith("OK")
    assert table[3].endswith("MISSED") and table[4].startswith("pattern generator")
