"""Benchmark of the HQP backends: problem generators, timing and the table.

Two problem families: random hierarchies (:func:`random_hierarchy`) and a whole-body-sized
one shaped like a humanoid's (:func:`whole_body_hierarchy`). :func:`run_benchmark` times every
backend and a naive baseline (each level one full-space QP through ``qpsolvers``) on the same
problems; :func:`format_table` prints it. ``locoman bench hqp`` and ``benchmarks/bench_hqp.py``
call these.
"""

from __future__ import annotations

import functools
import importlib.util
import platform
import statistics
import time
from collections.abc import Callable
from typing import Any

import numpy as np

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


def whole_body_hierarchy(rng: np.random.Generator, n: int = 60) -> Hierarchy:
    """A humanoid-shaped hierarchy: n = 6 free-flyer + (n - 6) joint velocities, 8 levels.

    Levels: CoM inside the support polygon (8 inequality rows), collision distances (16
    one-sided rows), both feet fixed (12), CoM and waist orientation (6), right hand (6), left
    hand (6), gaze (2), posture of every DoF (n rows, never feasible together with the rest).
    Joint bounds are hard, a few close to 0 (joints near a limit); the free flyer is unbounded.
    """
    nj = n - 6
    joints = list(range(6, n))
    legs, rest = joints[:12], joints[12:]
    torso, arms = rest[:3], rest[3:]
    half = len(arms) // 2
    r_arm, l_arm = arms[: min(7, half)], arms[half : half + min(7, half)]
    neck = arms[-2:]
    J_com = rng.standard_normal((3, n)) * 0.05
    J_com[:, :3] = np.eye(3)
    normals = np.array([[np.cos(a), np.sin(a)] for a in np.linspace(0, 2 * np.pi, 9)[:-1]])
    com = Level.inequality(normals @ J_com[:2], upper=rng.uniform(0.005, 0.03, 8), name="com")
    J_col = np.zeros((16, n))
    for r in range(16):
        cols = rng.choice(joints, size=6, replace=False)
        J_col[r, cols] = rng.standard_normal(6) * 0.3
    collisions = Level.inequality(J_col, lower=-rng.uniform(0.0, 0.02, 16), name="collisions")
    J_feet = np.vstack([_frame_jacobian(rng, n, legs[:6]), _frame_jacobian(rng, n, legs[6:])])
    feet = Level.equality(J_feet, np.zeros(12), name="feet")
    J_waist = np.vstack([J_com, _frame_jacobian(rng, n, torso)[3:]])
    waist = Level.equality(J_waist, rng.standard_normal(6) * 0.01, name="com+waist")
    r_hand = Level.equality(
        _frame_jacobian(rng, n, torso + r_arm), rng.standard_normal(6) * 0.2, name="right_hand"
    )
    l_hand = Level.equality(
        _frame_jacobian(rng, n, torso + l_arm), rng.standard_normal(6) * 0.05, name="left_hand"
    )
    gaze = Level.equality(
        _frame_jacobian(rng, n, torso + neck)[3:5], rng.standard_normal(2) * 0.1, name="gaze"
    )
    posture = Level.equality(np.eye(n), rng.standard_normal(n) * 0.05, name="posture")
    lb = np.full(n, -np.inf)
    ub = np.full(n, np.inf)
    lb[6:] = -rng.uniform(0.05, 0.5, nj)
    ub[6:] = rng.uniform(0.05, 0.5, nj)
    near = rng.choice(joints, size=4, replace=False)
    lb[near[:2]] = -0.002
    ub[near[2:]] = 0.002
    levels = [com, collisions, feet, waist, r_hand, l_hand, gaze, posture]
    return levels, lb, ub


def naive_qpsolvers(levels: list[Level], lb: FloatArray | None, ub: FloatArray | None) -> Any:
    """Baseline: each level one full-space slack QP through ``qpsolvers`` (solver ``proxqp``),
    the levels above held at their optimal violations. Returns x (n,), or None if qpsolvers is
    missing."""
    import qpsolvers  # dev extra, imported lazily

    n = levels[0].n_cols
    G_rows: list[FloatArray] = []
    h: list[FloatArray] = []
    x = np.zeros(n)
    for level in levels:
        m = level.n_rows
        if m == 0:
            continue
        nv = n + m
        P = np.zeros((nv, nv))
        P[:n, :n] = 1e-9 * np.eye(n)
        P[n:, n:] = np.eye(m)
        A_s = np.hstack([level.A, np.eye(m)])
        lo, up = level.lower, level.upper
        Gs = [np.hstack([g, np.zeros((g.shape[0], m))]) for g in G_rows]
        hs = list(h)
        fu, fl = np.isfinite(up), np.isfinite(lo)
        Gs += [A_s[fu], -A_s[fl]]
        hs += [up[fu], -lo[fl]]
        lbs = None if lb is None else np.concatenate([lb, np.full(m, -np.inf)])
        ubs = None if ub is None else np.concatenate([ub, np.full(m, np.inf)])
        y = qpsolvers.solve_qp(
            P, np.zeros(nv), np.vstack(Gs), np.concatenate(hs), lb=lbs, ub=ubs, solver="proxqp"
        )
        if y is None:
            raise RuntimeError(f"qpsolvers baseline failed on {level.name!r}")
        x = y[:n]
        r = level.A @ x
        w = np.maximum(lo - r, 0.0) + np.maximum(r - up, 0.0)
        # held at the achieved violation, widened by 1e-7 (1 + |side|) against round-off
        lo_w = lo - w - 1e-7 * (1.0 + np.abs(lo))
        up_w = up + w + 1e-7 * (1.0 + np.abs(up))
        fu, fl = np.isfinite(up_w), np.isfinite(lo_w)
        G_rows += [level.A[fu], -level.A[fl]]
        h += [up_w[fu], -lo_w[fl]]
    return x


def _time(fn: Callable[[], Any], repeats: int) -> dict[str, float]:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1e3)
    return {"median_ms": statistics.median(times), "min_ms": min(times), "max_ms": max(times)}


def _case(levels: list[Level], lb: FloatArray | None, ub: FloatArray | None, repeats: int) -> dict:
    """Time every backend and the baseline on one problem; record status and agreement."""
    ref = solve(levels, lb, ub, backend=DEFAULT_BACKEND)
    row: dict[str, Any] = {"rows": sum(lv.n_rows for lv in levels), "backends": {}}
    for name in BACKENDS:
        entry: dict[str, Any]
        try:
            sol = solve(levels, lb, ub, backend=name)
            err = max(
                abs(v - r) / max(1.0, r)
                for v, r in zip(sol.level_violations, ref.level_violations, strict=False)
            )
            entry = {"status": str(sol.status), "max_rel_diff": err}
            entry |= _time(functools.partial(solve, levels, lb, ub, backend=name), repeats)
        except Exception as e:  # a backend failing is a result of the benchmark
            entry = {"status": f"error: {type(e).__name__}"}
        row["backends"][name] = entry
    if importlib.util.find_spec("qpsolvers") is None:
        row["backends"]["qpsolvers"] = {"status": "unavailable"}
    else:
        try:
            x = naive_qpsolvers(levels, lb, ub)
        except RuntimeError as e:  # the naive cascade failing is a result too
            row["backends"]["qpsolvers"] = {"status": f"error: {e}"}
            return row
        err = max(
            abs(lv.violation(x) - r) / max(1.0, r)
            for lv, r in zip(levels, ref.level_violations, strict=False)
        )
        entry = {"status": "baseline", "max_rel_diff": err}
        entry |= _time(lambda: naive_qpsolvers(levels, lb, ub), max(3, repeats // 10))
        row["backends"]["qpsolvers"] = entry
    return row


def run_benchmark(*, repeats: int = 200, seed: int = 0) -> dict[str, Any]:
    """Time the backends on random hierarchies (n = 20, 40, 60, 100; 5 levels) and on the
    whole-body hierarchy; ``repeats`` solves per problem and backend."""
    rng = np.random.default_rng(seed)
    cases: dict[str, dict] = {}
    for n in (20, 40, 60, 100):
        levels, lb, ub = random_hierarchy(rng, n, 5, p_empty=0.0)
        cases[f"random n={n}"] = _case(levels, lb, ub, max(5, repeats // 4))
    levels, lb, ub = whole_body_hierarchy(rng)
    cases["whole-body n=60"] = _case(levels, lb, ub, repeats)
    wb = cases["whole-body n=60"]["backends"]
    default_ms = wb[DEFAULT_BACKEND]["median_ms"]
    naive = wb.get("qpsolvers", {}).get("median_ms")
    return {
        "default_backend": DEFAULT_BACKEND,
        "repeats": repeats,
        "seed": seed,
        "machine": f"{platform.machine()} {platform.processor() or platform.system()}",
        "cases": cases,
        "budget": {
            "whole_body_median_ms": default_ms,
            "limit_ms": 0.5,
            "speedup_vs_qpsolvers": None if naive is None else naive / default_ms,
            "ok": default_ms <= 0.5 and (naive is None or naive / default_ms >= 3.0),
        },
    }


def format_table(result: dict[str, Any]) -> str:
    """The benchmark as a text table: one line per problem, median/min/max ms per backend."""
    names = list(next(iter(result["cases"].values()))["backends"])
    head = f"{'problem':<18} {'rows':>5} " + " ".join(f"{nm:>26}" for nm in names)
    lines = [head, f"{'':<18} {'':>5} " + " ".join(f"{'med / min / max [ms]':>26}" for _ in names)]
    for case, row in result["cases"].items():
        cells = []
        for nm in names:
            e = row["backends"][nm]
            if "median_ms" in e:
                mark = "" if e["status"] in ("optimal", "baseline") else "*"
                cells.append(
                    f"{e['median_ms']:8.3f} /{e['min_ms']:7.3f} /{e['max_ms']:7.3f}{mark:1}"
                )
            else:
                cells.append(e["status"][:26])
        lines.append(f"{case:<18} {row['rows']:>5} " + " ".join(f"{c:>26}" for c in cells))
    b = result["budget"]
    speed = "n/a" if b["speedup_vs_qpsolvers"] is None else f"{b['speedup_vs_qpsolvers']:.1f}x"
    lines.append(
        f"budget: whole-body {result['default_backend']} median {b['whole_body_median_ms']:.3f} ms"
        f" (limit {b['limit_ms']} ms), {speed} faster than the qpsolvers cascade (need 3x): "
        + ("OK" if b["ok"] else "MISSED")
    )
    lines.append("* status not 'optimal' (uncertified answer or error)")
    return "\n".join(lines)
