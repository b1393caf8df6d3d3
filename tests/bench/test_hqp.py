"""`locoman bench hqp`'s table: the CPU medians and the cascade's speed-up in CPU time."""

from locoman.bench.hqp import _time, format_table


def _entry(wall, cpu, status="optimal"):
    return {
        "status": status,
        "median_ms": wall,
        "min_ms": wall,
        "max_ms": wall,
        "cpu_median_ms": cpu,
    }


def test_the_table_gives_the_cpu_speed_up_over_the_naive_cascade():
    backends = {
        "cascade": _entry(3.0, 0.5),
        "daqp": _entry(1.0, 0.25),
        "qpsolvers": _entry(9.0, 2.0, "baseline"),
    }
    result = {
        "default_backend": "cascade",
        "load": 2.5,
        "cases": {"random n=20": {"rows": 23, "backends": backends}},
        "budget": {
            "whole_body_median_ms": 0.3,
            "limit_ms": 0.5,
            "speedup_vs_qpsolvers": 30.0,
            "ok": True,
        },
    }
    table = format_table(result)
    assert "CPU median [ms], load 2.5" in table
    assert "random n=20           0.500 / 0.250 / 2.000  4.0x" in table


def test_a_failed_baseline_has_no_speed_up():
    backends = {"cascade": _entry(3.0, 0.5), "qpsolvers": {"status": "error: qpsolvers failed"}}
    result = {
        "default_backend": "cascade",
        "cases": {"random n=40": {"rows": 63, "backends": backends}},
        "budget": {
            "whole_body_median_ms": 0.3,
            "limit_ms": 0.5,
            "speedup_vs_qpsolvers": None,
            "ok": True,
        },
    }
    assert "random n=40           0.500 / -  -" in format_table(result)


def test_timing_reports_the_cpu_time_of_busy_work_and_not_of_sleep():
    import time

    slept = _time([lambda: time.sleep(0.01)], 3)
    assert slept["median_ms"] >= 10.0 and slept["cpu_median_ms"] < 5.0
