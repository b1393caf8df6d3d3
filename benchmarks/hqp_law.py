"""The controller's law alone: `solve_bounded` on the ticks of ``locoman bench control``'s walk.

Records every problem `HqpLaw` poses on both motions (JVRC-1, 8 steps), then replays them
through `solve_bounded` with the law's warm starts (the last two ticks' working sets, the last
x, DAQP first when the last tick needed more than one target), timing each solve in CPU time of
the thread; the best of ``--repeats`` replays (by median) is reported with the load. Every
answer is compared with the general cascade's (untimed): the largest ``|x - x_cascade|`` and
level gap ``(v - v_ref) / max(v_ref, 1e-6)``; and, on a tree whose `solve_bounded` has
``compiled``, the largest ``|x - x_python|`` against its Python loop (``compiled=False``).
The ``law`` columns replay the same ticks through the law's own path (`WarmBounded`, on a
tree that has it: its own warm-start policy, DAQP's proposal after a failed first round).

Usage: ``python benchmarks/hqp_law.py [--repeats 3] [--json FILE]`` (runs on whatever
``locoman`` is first on ``PYTHONPATH``: run it on two trees to compare them).
"""

from __future__ import annotations

import argparse
import inspect
import json
import os
import time
from typing import Any

import numpy as np

import locoman.hqp.bounded as bounded
from locoman.bench.control import MOTIONS, control_tick_benchmark
from locoman.control.hqp_law import HqpLaw
from locoman.hqp import solve_equalities
from locoman.robots import Robot


def record(motion: str) -> list[tuple]:
    """The law's problems ``(A, b, sizes, names, lb, ub)`` of every tick of ``motion``."""
    solve = HqpLaw.solve
    problems: list[tuple] = []

    def recording(law, levels, q):
        v = solve(law, levels, q)
        A, b, sizes, names, lb, ub = law.problem
        problems.append((A.copy(), b.copy(), list(sizes), list(names), lb.copy(), ub.copy()))
        return v

    HqpLaw.solve = recording
    try:
        control_tick_benchmark(Robot(), law="hqp", motion=motion, check=False)
    finally:
        HqpLaw.solve = solve
    return problems


def replay(problems: list[tuple], **options: bool) -> tuple[np.ndarray, list]:
    """CPU time [ms] of each solve with the law's warm starts, and the solutions
    (``options``: `solve_bounded`'s, e.g. ``compiled=False``)."""
    warm: tuple = ()
    x, last, times, solutions = None, None, [], []
    for A, b, sizes, names, lb, ub in problems:
        start = time.thread_time()
        solution, work = bounded.solve_bounded(
            A, b, sizes, names, lb, ub, warm=warm, x0=x,
            daqp_first=last is not None and last.iterations > 1, **options,
        )  # fmt: skip
        times.append(time.thread_time() - start)
        warm, x, last = (work, *warm[:1]), solution.x, solution
        solutions.append(solution)
    return np.array(times) * 1e3, solutions


def replay_law(problems: list[tuple]) -> np.ndarray:
    """CPU time [ms] of each tick through the law's own path (`WarmBounded`, where the tree
    has it; else empty)."""
    try:
        from locoman.hqp.warm_bounded import WarmBounded
    except ImportError:
        return np.zeros(0)
    sequence, times = WarmBounded(problems[0][0].shape[1]), []
    for A, b, sizes, names, lb, ub in problems:
        start = time.thread_time()
        sequence.solve(A, b, sizes, names, lb, ub)
        times.append(time.thread_time() - start)
    return np.array(times) * 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", default=None)
    args = parser.parse_args()
    rows: list[dict[str, Any]] = []
    for motion in MOTIONS:
        problems = record(motion)
        runs = [replay(problems) for _ in range(args.repeats)]
        ms, solutions = min(runs, key=lambda run: float(np.median(run[0])))
        law = min((replay_law(problems) for _ in range(args.repeats)), key=_median)
        dx, gap = 0.0, -np.inf
        python = np.nan  # the compiled loop against the Python one (compiled=False), if both
        if "compiled" in inspect.signature(bounded.solve_bounded).parameters:
            _, slow = replay(problems, compiled=False)
            python = max(
                float(np.abs(a.x - b.x).max()) for a, b in zip(solutions, slow, strict=True)
            )
        for (A, b, sizes, names, lb, ub), sol in zip(problems, solutions, strict=True):
            ref = solve_equalities(A, b, sizes, names, lb, ub, backend="cascade")
            dx = max(dx, float(np.abs(sol.x - ref.x).max()))
            v, r = np.array(sol.level_violations), np.array(ref.level_violations)
            gap = max(gap, float(((v - r) / np.maximum(r, 1e-6)).max()))
        rows.append(
            {
                "motion": motion,
                "ticks": len(problems),
                "cpu_median_ms": float(np.median(ms)),
                "cpu_mean_ms": float(ms.mean()),
                "cpu_p99_ms": float(np.percentile(ms, 99)),
                "certified": float(np.mean([s.optimal for s in solutions])),
                "max_dx_vs_cascade": dx,
                "max_gap_vs_cascade": gap,
                "max_dx_vs_python_loop": python,
                "law_cpu_median_ms": _median(law),
                "law_cpu_mean_ms": float(law.mean()) if law.size else np.nan,
                "law_cpu_p99_ms": float(np.percentile(law, 99)) if law.size else np.nan,
            }
        )
    load = os.getloadavg()[0]
    print(f"HqpLaw's solve_bounded on the control benchmark's ticks (CPU), load {load:.2f}")
    print(f"{'motion':<12} {'ticks':>6} {'median':>8} {'mean':>8} {'p99':>8} {'certified':>9} "
          f"{'max |dx|':>9} {'max gap':>9} {'dx python':>9} {'law med':>8} {'law mean':>8} "
          f"{'law p99':>8}")  # fmt: skip
    for row in rows:
        print(
            f"{row['motion']:<12} {row['ticks']:>6} {row['cpu_median_ms']:8.3f} "
            f"{row['cpu_mean_ms']:8.3f} {row['cpu_p99_ms']:8.3f} {100 * row['certified']:8.1f}% "
            f"{row['max_dx_vs_cascade']:9.1e} {row['max_gap_vs_cascade']:9.1e} "
            f"{row['max_dx_vs_python_loop']:9.1e} {row['law_cpu_median_ms']:8.3f} "
            f"{row['law_cpu_mean_ms']:8.3f} {row['law_cpu_p99_ms']:8.3f}"
        )
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"load": load, "repeats": args.repeats, "rows": rows}, f, indent=2)


def _median(ms: np.ndarray) -> float:
    """The median of ``ms`` (nan when empty)."""
    return float(np.median(ms)) if ms.size else float("nan")


if __name__ == "__main__":
    main()
