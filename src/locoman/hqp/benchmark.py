"""Benchmark of the HQP backends: problem generators, timing and the table.

Two problem families: random hierarchies (:func:`random_hierarchy`) and a whole-body-sized
one shaped like a humanoid's control tick (:func:`whole_body_hierarchy`). :func:`run_benchmark`
times every backend and a naive baseline (each level one full-space QP through ``qpsolvers``)
on the same problems; :func:`format_table` prints it. ``locoman bench hqp`` (or
``python benchmarks/bench.py hqp``) runs both.
"""

from __future__ import annotations

import functools
import importlib.util
import platform
import statistics
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from locoman.errors import HqpError
from locoman.hqp.backends import BACKENDS, DEFAULT_BACKEND, solve
from locoman.hqp.level import FloatArray, Level

Hierarchy = tuple[list[Level], FloatArray | None, FloatArray | None]
"""levels, lb, ub"""


def _inequality_sides(rng: np.random.Generator, m: int) -> tuple[FloatArray, FloatArray]:
    """Random boxes around a random centre, some one-sided, some degenerate (equality)."""
    c = rng.standard_normal(m)
    lower = c - rng.uniform(0.0, 1.0, m)
    upper = c + rng.uniform(0.0, 1.0, m)
    side = rng.random(m)
    lower[side < 0.2] = -np.inf
    upper[(side >= 0.2) & (side < 0.4)] = np.inf
    pinned = (side >= 0.4) & (side < 0.5)
    lower[pinned] = upper[pinned] = c[pinned]
    return lower, upper


def random_hierarchy(
    rng: np.random.Generator,
    n: int,
    n_levels: int,
    *,
    p_inequality: float = 0.5,
    p_infeasible: float = 0.3,
    p_dependent: float = 0.3,
    p_empty: float = 0.1,
    bounds: bool = True,
) -> Hierarchy:
    """A random hierarchy on n variables with the usual pathologies.

    Each level is empty (probability ``p_empty``), or has 1 to max(2, n/2) Gaussian rows,
    equality or (``p_inequality``) inequality (boxes, one-sided and pinned rows mixed). With
    probability ``p_dependent`` a level gets rank-deficient rows (a combination of its own
    rows, or a row of a level above); with ``p_infeasible`` it gets two contradicting copies of
    a row. With ``bounds``, hard bounds (some infinite, some excluding 0) are drawn too.
    """
    levels: list[Level] = []
    rows_above: list[FloatArray] = []
    for i in range(n_levels):
        if rng.random() < p_empty:
            levels.append(Level.equality(np.zeros((0, n)), np.zeros(0), name=f"empty{i}"))
            continue
        m = int(rng.integers(1, max(2, n // 2) + 1))
        A = rng.standard_normal((m, n))
        if m >= 2 and rng.random() < p_dependent:
            w = rng.standard_normal(m - 1)
            A[-1] = w @ A[:-1]
        if rows_above and rng.random() < p_dependent:
            A[0] = rows_above[int(rng.integers(len(rows_above)))] * rng.uniform(0.5, 2.0)
        inequality = rng.random() < p_inequality
        if inequality:
            lower, upper = _inequality_sides(rng, m)
        else:
            lower = rng.standard_normal(m)
            upper = lower.copy()
        if m >= 2 and rng.random() < p_infeasible:
            A[1] = A[0]
            if inequality:  # two one-sided rows that cannot both hold
                lower[0], upper[0] = 0.5 + rng.random(), np.inf
                lower[1], upper[1] = -np.inf, -0.5 - rng.random()
            else:
                lower[1] = upper[1] = lower[0] + 1.0
        kind = "ineq" if inequality else "eq"
        levels.append(Level(A, lower, upper, name=f"{kind}{i}"))
        rows_above.extend(A)
    if not bounds:
        return levels, None, None
    lb = -rng.uniform(0.1, 2.0, n)
    ub = rng.uniform(0.1, 2.0, n)
    lb[rng.random(n) < 0.2] = -np.inf
    ub[rng.random(n) < 0.2] = np.inf
    shifted = rng.random(n) < 0.1  # 0 outside the box
    lb[shifted] = 0.05
    ub[shifted] = np.maximum(ub[shifted], 0.5)
    return levels, lb, ub


def _skew(p: FloatArray) -> FloatArray:
    return np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])


def _frame_jacobian(rng: np.random.Generator, n: int, chain: list[int]) -> FloatArray:
    """6D Jacobian (6, n) of a frame carried by the free flyer (columns 0-5) and ``chain``."""
    J = np.zeros((6, n))
    p = rng.uniform(-0.6, 0.6, 3)
    J[:3, :3] = np.eye(3)
    J[:3, 3:6] = -_skew(p)
    J[3:, 3:6] = np.eye(3)
    for j in chain:
        axis = rng.standard_normal(3)
        axis /= np.linalg.norm(axis)
        lever = rng.uniform(-0.4, 0.4, 3)
        J[:3, j] = np.cross(axis, lever)
        J[3:, j] = axis
    return J


def whole_body_hierarchy(rng: np.random.Generator, n: int = 60, *, reach: float = 1.0) -> Hierarchy:
    """A humanoid's control tick: n = 6 free-flyer + (n - 6) joint velocity steps [rad, m].

    Levels, highest first: CoM inside the support polygon (8 inequality rows), collision
    distances (16 one-sided rows), both feet fixed (12), CoM and waist orientation (6), right
    hand (6), left hand (6), gaze (2), posture of every joint (n - 6 rows, which takes the
    freedom left): 110 rows for n = 60. The joint steps are bounded (velocity limits times the
    period, 0.01 to 0.03 rad), two joints sit 0.0005 rad from a position limit; the free flyer
    is unbounded. The task errors are those of a hand moving at about 5 cm/s; ``reach`` scales
    them (20: the hands pull joints onto their limits and collision rows become active).
    """
    joints = list(range(6, n))
    legs, rest = joints[:12], joints[12:]
    torso, arms = rest[:3], rest[3:]
    half = len(arms) // 2
    r_arm, l_arm = arms[: min(7, half)], arms[half : half + min(7, half)]
    neck = arms[-2:]
    J_com = rng.standard_normal((3, n)) * 0.05
    J_com[:, :3] = np.eye(3)
    edges = np.linspace(0.0, 2.0 * np.pi, 9)[:-1]
    normals = np.column_stack([np.cos(edges), np.sin(edges)])
    com = Level.inequality(normals @ J_com[:2], upper=rng.uniform(0.002, 0.01, 8), name="com")
    J_col = np.zeros((16, n))
    for row in J_col:
        row[rng.choice(torso + arms, size=6, replace=False)] = rng.standard_normal(6) * 0.3
    collisions = Level.inequality(J_col, lower=-rng.uniform(0.0005, 0.01, 16), name="collisions")
    J_feet = np.vstack([_frame_jacobian(rng, n, legs[:6]), _frame_jacobian(rng, n, legs[6:])])
    feet = Level.equality(J_feet, np.zeros(12), name="feet")
    J_waist = np.vstack([J_com, _frame_jacobian(rng, n, torso)[3:]])
    e = 5e-5 * reach  # [m] per tick
    waist = Level.equality(J_waist, rng.standard_normal(6) * e, name="com+waist")
    r_hand = Level.equality(
        _frame_jacobian(rng, n, torso + r_arm), rng.standard_normal(6) * 5 * e, name="right_hand"
    )
    l_hand = Level.equality(
        _frame_jacobian(rng, n, torso + l_arm), rng.standard_normal(6) * 2 * e, name="left_hand"
    )
    gaze = Level.equality(
        _frame_jacobian(rng, n, torso + neck)[3:5], rng.standard_normal(2) * 2 * e, name="gaze"
    )
    J_posture = np.eye(n)[6:]
    posture = Level.equality(J_posture, rng.standard_normal(n - 6) * 2 * e, name="posture")
    lb = np.full(n, -np.inf)
    ub = np.full(n, np.inf)
    lb[6:] = -rng.uniform(0.01, 0.03, n - 6)
    ub[6:] = rng.uniform(0.01, 0.03, n - 6)
    near = rng.choice(torso + arms, size=2, replace=False)
    ub[near[0]] = 0.0005
    lb[near[1]] = -0.0005
    return [com, collisions, feet, waist, r_hand, l_hand, gaze, posture], lb, ub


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
    """Median, min and max wall time [ms] of ``repeats`` calls of each function."""
    times = []
    for fn in fns:
        fn()  # warm-up
        for _ in range(repeats):
            t0 = time.perf_counter()
            fn()
            times.append((time.perf_counter() - t0) * 1e3)
    return {"median_ms": statistics.median(times), "min_ms": min(times), "max_ms": max(times)}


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


def run_benchmark(*, repeats: int = 200, seed: int = 0, instances: int = 5) -> dict[str, Any]:
    """Time the backends on random hierarchies (n = 20, 40, 60, 100; 5 levels, half of them
    inequality levels, some infeasible) and on ``instances`` whole-body hierarchies (a typical
    tick, and one at the joint limits); ``repeats`` solves per problem and backend."""
    rng = np.random.default_rng(seed)
    cases: dict[str, dict[str, Any]] = {}
    for n in (20, 40, 60, 100):
        problem = random_hierarchy(rng, n, 5, p_empty=0.0)
        cases[f"random n={n}"] = _case([problem], max(5, repeats // 4))
    for label, reach in (("whole-body n=60", 1.0), ("whole-body at limits", 20.0)):
        problems = [whole_body_hierarchy(rng, reach=reach) for _ in range(instances)]
        cases[label] = _case(problems, max(5, repeats // instances))
    wb = cases["whole-body n=60"]["backends"]
    default_ms = wb[DEFAULT_BACKEND]["median_ms"]
    naive_ms = wb["qpsolvers"].get("median_ms")
    speedup = None if naive_ms is None else naive_ms / default_ms
    return {
        "default_backend": DEFAULT_BACKEND,
        "repeats": repeats,
        "seed": seed,
        "machine": f"{platform.machine()} {platform.processor() or platform.system()}",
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
