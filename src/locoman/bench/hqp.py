"""Benchmark of the HQP backends: timing and the table.

Two problem families from `locoman.hqp.problems`: random hierarchies (`random_hierarchy`) and
a whole-body-sized one shaped like a humanoid's control tick (`whole_body_hierarchy`).
:func:`run_benchmark` times every backend and a naive baseline (each level one full-space QP
through ``qpsolvers``) on the same problems; :func:`format_table` prints it. ``locoman bench
hqp`` (or ``python benchmarks/bench.py hqp``) runs both.
"""

from __future__ import annotations

import functools
import importlib.util
import os
import platform
import statistics
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from locoman.bench.progress import Counter, Report
from locoman.errors import HqpError
from locoman.hqp.backends import BACKENDS, DEFAULT_BACKEND, solve
from locoman.hqp.level import FloatArray, Level
from locoman.hqp.problems import Hierarchy, random_hierarchy, whole_body_hierarchy
from locoman.threads import limit_blas_threads_once


def naive_qpsolvers(
    levels: list[Level],
    lb: FloatArray | None,
    ub: FloatArray | None,
    *,
    solvers: tuple[str, ...] = ("daqp", "proxqp"),
) -> FloatArray:
    """Baseline: each level one full-space slack QP through ``qpsolvers`` (the first of
    ``solvers`` that succeeds), the levels above held at what they achieved (equality rows and
    violated rows at their value, the others widened by ``1e-7 (1 + |value|)``). Returns x
    (n,); RuntimeError if every solver fails on a level."""
    import qpsolvers  # dev extra, imported lazily

    n = levels[0].n_cols
    held_A: list[FloatArray] = []
    held_b: list[FloatArray] = []
    kept_G: list[FloatArray] = []
    kept_h: list[FloatArray] = []
    x = np.zeros(n)
    for level in levels:
        m = level.n_rows
        if m == 0:
            continue
        nv = n + m
        P = np.zeros((nv, nv))
        P[:n, :n] = 1e-9 * np.eye(n)
        P[n:, n:] = np.eye(m)
        pad = np.zeros((0, m))
        A_s = np.hstack([level.A, np.eye(m)])
        lo, up = level.lower, level.upper
        fu, fl = np.isfinite(up), np.isfinite(lo)
        G = [np.hstack([g, np.zeros((g.shape[0], m))]) for g in kept_G] + [A_s[fu], -A_s[fl]]
        h = [*kept_h, up[fu], -lo[fl]]
        Aeq = np.vstack([np.hstack([a, np.zeros((a.shape[0], m))]) for a in held_A] or [pad.T])
        beq = np.concatenate(held_b) if held_b else None
        for solver in solvers:
            y = qpsolvers.solve_qp(
                P,
                np.zeros(nv),
                np.vstack(G),
                np.concatenate(h),
                Aeq if held_A else None,
                beq,
                lb=None if lb is None else np.concatenate([lb, np.full(m, -np.inf)]),
                ub=None if ub is None else np.concatenate([ub, np.full(m, np.inf)]),
                solver=solver,
            )
            if y is not None:
                break
        else:
            raise RuntimeError(f"qpsolvers ({', '.join(solvers)}) failed on {level.name!r}")
        x = y[:n]
        r = level.A @ x
        w = np.maximum(lo - r, 0.0) + np.maximum(r - up, 0.0)
        held = level.pinned | (w > 1e-6)
        held_A.append(level.A[held])
        held_b.append(r[held])
        margin = 1e-7 * (1.0 + np.abs(r[~held]))
        lo_k, up_k = (
            np.minimum(lo[~held], r[~held]) - margin,
            np.maximum(up[~held], r[~held]) + margin,
        )
        fu, fl = np.isfinite(up_k), np.isfinite(lo_k)
        kept_G += [level.A[~held][fu], -level.A[~held][fl]]
        kept_h += [up_k[fu], -lo_k[fl]]
    return x


def _time(fns: Sequence[Callable[[], object]], repeats: int) -> dict[str, float]:
    """Median, min and max wall time [ms] of ``repeats`` calls of each function, and the
    median of their CPU time (the thread's: what the load does not inflate as much)."""
    times, cpu = [], []
    for fn in fns:
        fn()  # warm-up
        for _ in range(repeats):
            t0, c0 = time.perf_counter(), time.thread_time()
            fn()
            times.append((time.perf_counter() - t0) * 1e3)
            cpu.append((time.thread_time() - c0) * 1e3)
    return {
        "median_ms": statistics.median(times),
        "min_ms": min(times),
        "max_ms": max(times),
        "cpu_median_ms": statistics.median(cpu),
    }


def _worst_gap(violations: list[float], reference: list[float]) -> float:
    """Largest ``|v - v_ref| / max(1, v_ref)`` over the levels."""
    return max(
        (abs(v - r) / max(1.0, r) for v, r in zip(violations, reference, strict=True)),
        default=0.0,
    )


def _case(problems: list[Hierarchy], repeats: int) -> dict[str, Any]:
    """Time every backend and the baseline on the same problems; status and agreement with
    the default backend (worst relative gap of a level's violation)."""
    refs = [solve(lv, lb, ub, backend=DEFAULT_BACKEND).level_violations for lv, lb, ub in problems]
    row: dict[str, Any] = {
        "problems": len(problems),
        "rows": sum(lv.n_rows for lv in problems[0][0]),
        "backends": {},
    }
    for name in BACKENDS:
        entry: dict[str, Any] = {"status": "optimal", "max_rel_diff": 0.0}
        try:
            for (lv, lb, ub), ref in zip(problems, refs, strict=True):
                sol = solve(lv, lb, ub, backend=name)
                if sol.status != "optimal":
                    entry["status"] = str(sol.status)
                entry["max_rel_diff"] = max(
                    entry["max_rel_diff"], _worst_gap(sol.level_violations, ref)
                )
        except HqpError as e:  # a backend failing is a result of the benchmark
            row["backends"][name] = {"status": f"error: {e}"}
            continue
        solves = [functools.partial(solve, lv, lb, ub, backend=name) for lv, lb, ub in problems]
        row["backends"][name] = entry | _time(solves, repeats)
    if importlib.util.find_spec("qpsolvers") is None:
        row["backends"]["qpsolvers"] = {"status": "unavailable (pip install qpsolvers)"}
        return row
    try:
        gap = max(
            _worst_gap([level.violation(naive_qpsolvers(lv, lb, ub)) for level in lv], ref)
            for (lv, lb, ub), ref in zip(problems, refs, strict=True)
        )
    except RuntimeError as e:  # the naive cascade failing is a result too
        row["backends"]["qpsolvers"] = {"status": f"error: {e}"}
        return row
    naive = [functools.partial(naive_qpsolvers, lv, lb, ub) for lv, lb, ub in problems]
    entry = {"status": "baseline", "max_rel_diff": gap}
    row["backends"]["qpsolvers"] = entry | _time(naive, max(2, repeats // 20))
    return row


def run_benchmark(
    *, repeats: int = 200, seed: int = 0, instances: int = 5, progress: Report | None = None
) -> dict[str, Any]:
    """Time the backends on random hierarchies (n = 20, 40, 60, 100; 5 levels, half of them
    inequality levels, some infeasible) and on ``instances`` whole-body hierarchies (a typical
    tick, and one at the joint limits); ``repeats`` solves per problem and backend (a quarter
    on each random one, split over the instances, at least 5); ``progress`` hears of every
    case."""
    limit_blas_threads_once()
    load = os.getloadavg()[0]  # 1-minute load average at the start
    rng = np.random.default_rng(seed)
    cases: dict[str, dict[str, Any]] = {}
    sizes, whole_body = (
        (20, 40, 60, 100),
        (("whole-body n=60", 1.0), ("whole-body at limits", 20.0)),
    )
    count = Counter(len(sizes) + len(whole_body), progress)
    for n in sizes:
        problem = random_hierarchy(rng, n, 5, p_empty=0.0)
        cases[f"random n={n}"] = _case([problem], max(5, repeats // 4))
        count()
    for label, reach in whole_body:
        problems = [whole_body_hierarchy(rng, reach=reach) for _ in range(instances)]
        cases[label] = _case(problems, max(5, repeats // instances))
        count()
    wb = cases["whole-body n=60"]["backends"]
    default_ms = wb[DEFAULT_BACKEND]["median_ms"]
    naive_ms = wb["qpsolvers"].get("median_ms")
    speedup = None if naive_ms is None else naive_ms / default_ms
    return {
        "default_backend": DEFAULT_BACKEND,
        "repeats": repeats,
        "seed": seed,
        "machine": f"{platform.machine()} {platform.processor() or platform.system()}",
        "load": load,
        "cases": cases,
        "budget": {
            "whole_body_median_ms": default_ms,
            "limit_ms": 0.5,
            "speedup_vs_qpsolvers": speedup,
            "ok": default_ms <= 0.5 and (speedup is None or speedup >= 3.0),
        },
    }


def format_table(result: dict[str, Any]) -> str:
    """The benchmark as a text table: one line per problem, median/min/max [ms] per backend."""
    names = list(next(iter(result["cases"].values()))["backends"])
    width = 24
    lines = [
        f"{'problem':<21} {'rows':>4} " + " ".join(f"{nm:>{width}}" for nm in names),
        f"{'':<21} {'':>4} " + " ".join(f"{'med / min / max [ms]':>{width}}" for _ in names),
    ]
    for case, row in result["cases"].items():
        cells = []
        for nm in names:
            e = row["backends"][nm]
            if "median_ms" in e:
                mark = "" if e["status"] in ("optimal", "baseline") else "*"
                cells.append(f"{e['median_ms']:7.3f} /{e['min_ms']:7.3f} /{e['max_ms']:7.3f}{mark}")
            else:
                cells.append(e["status"][:width])
        lines.append(f"{case:<21} {row['rows']:>4} " + " ".join(f"{c:>{width}}" for c in cells))
    lines += _cpu_lines(result, names)
    b = result["budget"]
    speed = "n/a" if b["speedup_vs_qpsolvers"] is None else f"{b['speedup_vs_qpsolvers']:.0f}x"
    lines += [
        f"* status not 'optimal' ({', '.join(sorted(_statuses(result)))})",
        f"budget: whole-body {result['default_backend']} median {b['whole_body_median_ms']:.3f} ms"
        f" (limit {b['limit_ms']} ms), {speed} faster than the qpsolvers cascade (need 3x): "
        + ("OK" if b["ok"] else "MISSED"),
    ]
    return "\n".join(lines)


def _statuses(result: dict[str, Any]) -> set[str]:
    """The statuses other than optimal/baseline that appear in the table."""
    return {
        e["status"]
        for row in result["cases"].values()
        for e in row["backends"].values()
        if "median_ms" in e and e["status"] not in ("optimal", "baseline")
    } or {"none"}


def _cpu_lines(result: dict[str, Any], names: list[str]) -> list[str]:
    """CPU medians [ms] per problem and backend, and the cascade's speed-up over the naive
    qpsolvers cascade in CPU time; the load at the start."""
    lines = [
        f"CPU median [ms], load {result.get('load', float('nan')):.1f}: "
        + ", ".join(names)
        + ", cascade speed-up over qpsolvers"
    ]
    for case, row in result["cases"].items():
        cpu = [row["backends"][nm].get("cpu_median_ms") for nm in names]
        cells = ["-" if c is None else f"{c:.3f}" for c in cpu]
        naive, cascade = row["backends"].get("qpsolvers", {}), row["backends"]["cascade"]
        up = (
            f"{naive['cpu_median_ms'] / cascade['cpu_median_ms']:.1f}x"
            if "cpu_median_ms" in naive and "cpu_median_ms" in cascade
            else "-"
        )
        lines.append(f"  {case:<21} " + " / ".join(cells) + f"  {up}")
    return lines
