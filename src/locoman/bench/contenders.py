"""``locoman bench control`` with contenders: other whole-body IK libraries on the same walk.

`locoman.bench.control` times locoman's laws; this adds, in the same process and run, PlaCo
(C++, hard soles, the rest soft: `contender_placo`), mink + DAQP (`contender_mink`) and pink +
DAQP (`contender_pink`) on the same closed kinematic loop, robot, pattern, motions and task set
as far as each library has the tasks (soles 6D, CoM, waist orientation, palm position, gaze,
upper-body posture, joint position and velocity limits; none has the angular momentum, pink no
gaze), priorities turned into weights (`contender.WEIGHTS`). Each tick is timed (wall and CPU)
around the contender's own work: targets, solve, integration. Untimed, each tick's velocity is
measured in locoman's stack at the contender's configuration (`level_gaps.LevelGaps`): the
largest gap of each priority level over the run, and the largest excess beyond the bounds. A
contender whose package is not installed is skipped with a note.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from locoman.bench import control
from locoman.bench.contender import Contender
from locoman.bench.contender_mink import MinkContender
from locoman.bench.contender_pink import PinkContender
from locoman.bench.contender_placo import PlacoContender
from locoman.bench.level_gaps import LevelGaps
from locoman.control import Gains, standing_configuration
from locoman.robots import Robot
from locoman.walking import PatternGenerator, walk_footsteps

CONTENDERS: tuple[type[Contender], ...] = (PlacoContender, MinkContender, PinkContender)


def contender_ticks(
    robot: Robot,
    kind: type[Contender],
    *,
    motion: str,
    steps: int = 8,
    stride: float = 0.2,
    zc: float | None = None,
    check: bool = True,
) -> dict[str, Any] | None:
    """Tick times of the contender ``kind`` on the walk of `control.control_tick_benchmark`
    (``steps`` of ``stride`` [m] at CoM height ``zc`` [m], ``motion``), and with ``check`` its
    level gaps; None when its package is not installed."""
    dt = 0.005
    zc = robot.description.walking.com_height if zc is None else zc
    left, right = robot.half_sitting_feet()
    q = standing_configuration(robot, robot.half_sitting(), com=np.array([0.0, 0.0, zc]))
    generator = PatternGenerator(
        left, right, zc=zc, steps=walk_footsteps(left, right, steps, dx=stride)
    )
    try:
        contender = kind(robot, q, dt=dt, gains=Gains())
    except ImportError:
        return None
    gaps = LevelGaps(robot, q) if check else None
    far = np.array([steps * stride + 0.5, -0.2, 0.6])
    ticks: list[float] = []
    cpu: list[float] = []
    levels: dict[str, list[float]] = {}
    worst: list[float] = []  # each tick's largest level gap
    excess: list[float] = []
    while not generator.finished:
        sample = generator.sample()
        target = far if motion == "conflicting" else control._circle(sample.com, sample.t)
        before = contender.configuration()
        start, start_cpu = time.perf_counter(), time.thread_time()
        contender.tick(sample, target)
        ticks.append(time.perf_counter() - start)
        cpu.append(time.thread_time() - start_cpu)
        if gaps is not None:
            tick = gaps(sample, target, before, contender.velocity(before))
            for name, gap in tick.levels.items():
                levels.setdefault(name, []).append(gap)
            worst.append(_nan_or(np.max, list(tick.levels.values())))
            excess.append(tick.bound_excess)
        generator.tick()
    ms = np.array(ticks) * 1e3
    return {
        "law": kind.law,
        "motion": motion,
        "median_ms": float(np.median(ms)),
        "p99_ms": float(np.percentile(ms, 99)),
        "max_ms": float(np.max(ms)),
        "cpu_median_ms": float(np.median(cpu)) * 1e3,
        "ticks": int(ms.size),
        "rows": kind.rows,
        "certified": float("nan"),
        "max_gap": _nan_or(np.max, worst),
        "median_gap": _nan_or(np.median, worst),
        "level_gaps": {name: _nan_or(np.max, gaps) for name, gaps in levels.items()},
        "bound_excess": float(np.max(excess)) if excess else float("nan"),
    }


def _nan_or(statistic: Any, values: list[float]) -> float:
    """``statistic`` of the values that are not nan; nan when none is."""
    known = [v for v in values if not np.isnan(v)]
    return float(statistic(known)) if known else float("nan")


def run_benchmark() -> dict[str, Any]:
    """`control.run_benchmark` and the installed contenders on both motions, each tick timed
    between the untimed reference solves as the laws are; then every law and contender timed
    alone (``alone``: the same walks without the reference solves between the ticks, which
    made the ticks 1.6 to 7 times slower: docs/control.md, 6k)."""
    result = control.run_benchmark()
    robot = Robot()
    notes = []
    for kind in CONTENDERS:
        for motion in control.MOTIONS:
            row = contender_ticks(robot, kind, motion=motion)
            if row is None:
                notes.append(f"{kind.package} not installed: {kind.law} skipped")
                break
            result["control"].append(row)
    result["alone"] = _alone(robot)
    result["notes"] = notes
    return result


def _alone(robot: Robot) -> list[dict[str, Any]]:
    """The median wall and CPU tick [ms] of every law and installed contender on both motions,
    timed without the reference solves."""
    rows = []
    for motion in control.MOTIONS:
        for law in control.LAWS:
            t = control.control_tick_benchmark(robot, law=law, motion=motion, check=False)
            rows.append(_times(law, motion, t.median_ms, t.cpu_median_ms))
        for kind in CONTENDERS:
            row = contender_ticks(robot, kind, motion=motion, check=False)
            if row is not None:
                rows.append(_times(kind.law, motion, row["median_ms"], row["cpu_median_ms"]))
    return rows


def _times(law: str, motion: str, median: float, cpu: float) -> dict[str, Any]:
    return {"law": law, "motion": motion, "median_ms": median, "cpu_median_ms": cpu}


def format_table(result: dict[str, Any]) -> str:
    """`control.format_table`, then each contender's largest gap per level and its largest
    excess beyond the bounds, the ticks timed alone, then the notes."""
    lines = [control.format_table(result)]
    for t in result["control"]:
        if "level_gaps" in t:
            levels = ", ".join(f"{name} {gap:.2g}" for name, gap in t["level_gaps"].items())
            lines.append(
                f"{t['motion']} {t['law']}: largest gap per level: {levels}; "
                f"beyond the bounds by {t['bound_excess']:.2g} at most"
            )
    alone = result.get("alone", [])
    if alone:
        lines.append("timed alone (no reference solve between the ticks): median, CPU median [ms]")
        lines += [
            f"{t['motion']:<12} {t['law']:<10} {t['median_ms']:8.3f} {t['cpu_median_ms']:8.3f}"
            for t in alone
        ]
    return "\n".join([*lines, *result.get("notes", [])])
