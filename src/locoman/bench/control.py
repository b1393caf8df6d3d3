"""Timing of the controller: one tick (targets + kinematics + tasks + law) of the full stack.

A closed kinematic loop (the commanded configuration becomes the next one) walks 8 steps of
0.2 m on JVRC-1 with every task of the stack in: feet, CoM, waist, angular momentum, hand (its
threshold set so that it enters at once), gaze and posture, on two motions:

* ``normal``: the palm target circles 10 cm around a point in reach ahead of the CoM at
  5 cm/s (relative to the body), and the gaze follows it;
* ``conflicting``: the target is out of reach (0.5 m beyond the last step, 0.6 m high): the
  hand level cannot be met, the levels fight and joint velocity limits saturate.

Each law is timed over the same walk: ``projected`` (eq. 11-13), ``hqp`` (the exact cascade,
the default) and ``hqp-daqp`` (DAQP's hierarchical mode). For the HQP laws every tick's
problem is solved again by the general cascade (`locoman.hqp.solve_equalities`, untimed), and
the largest level gap ``(v - v_ref) / max(v_ref, 1e-6)`` over the run is reported with the
share of ticks the law certified optimal. The tick's time outside the law (its ``solve`` timed
apart: targets, kinematics, the stack's rows, integration) is its own column. ``locoman bench
control`` prints `format_table`, with
the pattern generator's tick beside it (`locoman.bench.walking_tick.tick_time_benchmark`).
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from locoman.bench.walking_tick import tick_time_benchmark
from locoman.control.controller import ControlStep, WholeBodyController
from locoman.control.hqp_law import HqpLaw
from locoman.control.stack import LevelRows, ResolutionLaw
from locoman.control.standing import standing_configuration
from locoman.errors import HqpError
from locoman.hqp import solve_equalities
from locoman.robots import Robot
from locoman.walking import PatternGenerator, walk_footsteps

BUDGET_CONTROL_MS = 0.20  # median controller tick, full stack (issue 18)
BUDGET_WALK_MS = 0.02  # median pattern-generator tick
MOTIONS = ("normal", "conflicting")
LAWS = {
    "projected": ("projected", "cascade"),
    "hqp": ("hqp", "cascade"),
    "hqp-daqp": ("hqp", "daqp"),
}
"""Benchmark name -> (controller law, HQP backend)."""
CIRCLE = np.array([0.30, -0.22, -0.05])  # centre of the normal motion's target from the CoM [m]
RADIUS, SPEED = 0.10, 0.05  # [m], [m/s]


@dataclass(frozen=True)
class ControlTimes:
    """Wall-clock cost of one controller tick [ms] over a walk, and the law's priorities.

    Attributes:
        law: the benchmark's law name (`LAWS`). motion: ``normal`` or ``conflicting``.
        median_ms, p99_ms, max_ms: wall time of one tick (`track` + `step`).
        cpu_median_ms: median CPU time of the thread in one tick.
        outside_median_ms, outside_cpu_median_ms: median wall and CPU times of the tick
            outside the law's ``solve`` (targets, kinematics, the stack's rows, integration,
            errors).
        ticks: number of ticks timed. rows: rows of the stack (all levels) in a tick.
        certified: share of ticks the law returned as the proven lexicographic optimum
            (nan for the projected law).
        max_gap, median_gap: largest and median over the ticks of the largest level gap
            against the general cascade (nan for the projected law).
        reference_failures: ticks on which the general cascade, the reference, raised
            `HqpError` (their gaps are left out).
    """

    law: str
    motion: str
    median_ms: float
    p99_ms: float
    max_ms: float
    cpu_median_ms: float
    outside_median_ms: float
    outside_cpu_median_ms: float
    ticks: int
    rows: int
    certified: float
    max_gap: float
    median_gap: float
    reference_failures: int = 0


def control_tick_benchmark(
    robot: Robot,
    *,
    law: str,
    motion: str = "conflicting",
    steps: int = 8,
    stride: float = 0.2,
    zc: float | None = None,
    check: bool = True,
    on_tick: Callable[[WholeBodyController, ControlStep], None] | None = None,
) -> ControlTimes:
    """Time every tick of the full stack with ``law`` (a `LAWS` name) on ``motion`` during a
    walk of ``steps`` of ``stride`` [m] at CoM height ``zc`` [m]; ``check``: compare each HQP
    tick with the general cascade (untimed); ``on_tick``: called (untimed) with the controller
    and each tick's step (the reference test of the walks' ticks records them)."""
    zc = robot.description.walking.com_height if zc is None else zc
    left, right = robot.half_sitting_feet()
    q = standing_configuration(robot, robot.half_sitting(), com=np.array([0.0, 0.0, zc]))
    generator = PatternGenerator(
        left, right, zc=zc, steps=walk_footsteps(left, right, steps, dx=stride)
    )
    kind, backend = LAWS[law]
    controller = WholeBodyController(robot, law=kind, backend=backend, posture_threshold=1e3)
    controller.set_posture(q)
    law_time = _LawTimer(controller.law)
    controller.law = law_time
    far = np.array([steps * stride + 0.5, -0.2, 0.6])
    ticks: list[float] = []
    cpu: list[float] = []
    outside: list[float] = []
    outside_cpu: list[float] = []
    gaps: list[float] = []
    certified = 0
    while not generator.finished:
        sample = generator.sample()
        target = far if motion == "conflicting" else _circle(sample.com, sample.t)
        start, start_cpu = time.perf_counter(), time.thread_time()
        controller.set_gaze_target(target)
        controller.set_hand_target(target)
        controller.track(sample)
        step = controller.step(q)
        ticks.append(time.perf_counter() - start)
        cpu.append(time.thread_time() - start_cpu)
        q = step.q_des
        outside.append(ticks[-1] - law_time.seconds)
        outside_cpu.append(cpu[-1] - law_time.cpu_seconds)
        if isinstance(law_time.law, HqpLaw) and law_time.law.solution is not None:
            certified += law_time.law.solution.optimal
            if check:
                gaps.append(_gap(law_time.law))
        if on_tick is not None:
            on_tick(controller, step)
        generator.tick()
    ms = np.array(ticks) * 1e3
    hqp = isinstance(law_time.law, HqpLaw)
    compared = [gap for gap in gaps if not np.isnan(gap)]
    return ControlTimes(
        law=law,
        motion=motion,
        median_ms=float(np.median(ms)),
        p99_ms=float(np.percentile(ms, 99)),
        max_ms=float(np.max(ms)),
        cpu_median_ms=float(np.median(cpu)) * 1e3,
        outside_median_ms=float(np.median(outside)) * 1e3,
        outside_cpu_median_ms=float(np.median(outside_cpu)) * 1e3,
        ticks=int(ms.size),
        rows=sum(e.error.size for level in controller.levels for e in level.tasks),
        certified=certified / ms.size if hqp else float("nan"),
        max_gap=float(np.max(compared)) if compared else float("nan"),
        median_gap=float(np.median(compared)) if compared else float("nan"),
        reference_failures=len(gaps) - len(compared),
    )


class _LawTimer:
    """The controller's law, its last `solve` timed (``seconds`` of wall time, ``cpu_seconds``
    of the thread's CPU time)."""

    def __init__(self, law: ResolutionLaw):
        self.law, self.name = law, law.name
        self.seconds = self.cpu_seconds = 0.0

    def solve(self, levels: Sequence[LevelRows], q: np.ndarray) -> np.ndarray:
        start, start_cpu = time.perf_counter(), time.thread_time()
        v = self.law.solve(levels, q)
        self.seconds = time.perf_counter() - start
        self.cpu_seconds = time.thread_time() - start_cpu
        return v


def _circle(com: np.ndarray, t: float) -> np.ndarray:
    """The normal motion's target at time t [s]: on a circle in the y-z plane ahead of the
    CoM, at ``SPEED`` [m/s]."""
    angle = SPEED / RADIUS * t
    return com + CIRCLE + RADIUS * np.array([0.0, np.cos(angle), np.sin(angle)])


def _gap(law: HqpLaw) -> float:
    """The largest level gap of the law's last solution against the general cascade (nan when
    the cascade fails on the tick)."""
    J, rate, sizes, names, lb, ub = law.problem
    try:
        reference = solve_equalities(J, rate, sizes, names, lb, ub, backend="cascade")
    except HqpError:
        return float("nan")
    solution = law.solution
    if solution is None:
        return float("nan")
    return max(
        (v - r) / max(r, 1e-6)
        for v, r in zip(solution.level_violations, reference.level_violations, strict=True)
    )


def run_benchmark() -> dict[str, Any]:
    """Controller ticks of every law on both motions and the pattern generator's tick, with
    the budgets and the load."""
    load = os.getloadavg()[0]
    robot = Robot()
    runs = [
        asdict(control_tick_benchmark(robot, law=law, motion=motion))
        for motion in MOTIONS
        for law in LAWS
    ]
    walk = asdict(tick_time_benchmark())
    return {
        "robot": robot.description.name,
        "nv": robot.nv,
        "load": load,
        "control": runs,
        "walking": walk,
        "budget": {
            "control_ms": BUDGET_CONTROL_MS,
            "walking_ms": BUDGET_WALK_MS,
            "walking_ok": walk["median_ms"] <= BUDGET_WALK_MS,
        },
    }


def format_table(result: dict[str, Any]) -> str:
    """The benchmark as a text table: per motion and law the median, p99 and max tick, the
    share certified and the largest level gap; then the pattern generator's tick."""
    budget = result["budget"]
    lines = [
        f"controller tick, {result['robot']} (nv {result['nv']}), load {result['load']:.2f}",
        f"{'motion':<12} {'law':<10} {'median':>8} {'p99':>8} {'max':>8} {'cpu med':>8} "
        f"{'outside':>8} {'out cpu':>8} {'ticks':>6} {'certified':>9} {'max gap':>9} "
        f"{'med gap':>9}  budget",
        f"{'':<12} {'':<10}" + f" {'[ms]':>8}" * 6,
    ]
    for t in result["control"]:
        ok = "OK" if t["median_ms"] <= budget["control_ms"] else "MISSED"
        lines.append(
            f"{t['motion']:<12} {t['law']:<10} {t['median_ms']:8.3f} {t['p99_ms']:8.3f} "
            f"{t['max_ms']:8.3f} {t['cpu_median_ms']:8.3f} {_ms(t.get('outside_median_ms'))} "
            f"{_ms(t.get('outside_cpu_median_ms'))} "
            f"{t['ticks']:6d} "
            f"{_share(t['certified']):>9} {t['max_gap']:9.2g} {t['median_gap']:9.2g}"
            f"  <= {budget['control_ms']} ms median: {ok}"
        )
    failed = [t for t in result["control"] if t.get("reference_failures")]
    lines += [
        f"{t['motion']} {t['law']}: the general cascade (the gaps' reference) failed on "
        f"{t['reference_failures']} ticks"
        for t in failed
    ]
    w = result["walking"]
    ok = "OK" if budget["walking_ok"] else "MISSED"
    lines.append(
        f"{'pattern generator tick':<23} {w['median_ms']:8.4f} {w['p99_ms']:8.3f} "
        f"{w['max_ms']:8.3f} {'':>8} {w['ticks']:6d}  <= {budget['walking_ms']} ms median: {ok}"
    )
    return "\n".join(lines)


def _ms(value: float | None) -> str:
    """A median [ms] of the table, ``-`` where the row has none (a contender)."""
    return f"{'-':>8}" if value is None else f"{value:8.3f}"


def _share(value: float) -> str:
    return "-" if np.isnan(value) else f"{100 * value:.1f} %"
