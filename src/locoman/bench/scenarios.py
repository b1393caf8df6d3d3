"""Scenario benchmark: every scenario end to end on its acceptance options, on its defaults and
on seeded random placements, one table (issue "scenarios": success, steps, replans, task error,
wall time).

Each run is a fresh process (`run_scenario` in a spawned worker): MuJoCo's rendering contexts
and the BLAS thread limit start clean, and ``jobs`` runs go side by side. The acceptance
options of each scenario are `ACCEPTANCE`: the camera pipeline everywhere but for the wall,
whose target is hidden behind the wall at first (``noisy``) and whose grid-path footsteps the
``frozen`` replanner corrects online (the issue's workflow); the ball rolls 0.3 m sideways from
3 s, as the paper's ball moves during the walk.
"""

from __future__ import annotations

import math
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from typing import Any

from locoman.errors import InvalidInput, UnknownChoice

ACCEPTANCE: dict[str, dict[str, Any]] = {
    "ball": {"perception": "camera", "move": (0.0, 0.3), "move_at": 3.0},
    "door": {"perception": "camera"},
    "wall": {"perception": "noisy", "replan": "frozen"},
    "balloon": {"perception": "camera"},
}
"""Scenario name -> the `run_scenario` options of its acceptance runs."""

MEASURED_KEYS = ("door_angle_deg", "catch_error")
"""`RunResult.measured` entries the table shows, when a run has them."""


def run_benchmark(
    *,
    scenarios: tuple[str, ...] | None = None,
    seeds: int = 5,
    sim: str = "mujoco",
    jobs: int = 1,
) -> dict[str, Any]:
    """``{"sim", "rows"}``: one row per run (`_one_run`), each scenario of ``scenarios`` (all
    of `ACCEPTANCE` when None) on its defaults then on placements ``0 .. seeds - 1``."""
    names = tuple(ACCEPTANCE) if scenarios is None else scenarios
    for name in names:
        if name not in ACCEPTANCE:
            raise UnknownChoice("scenario", name, sorted(ACCEPTANCE))
    if not (isinstance(seeds, int) and seeds >= 0):
        raise InvalidInput(f"seeds must be a non-negative integer, got {seeds!r}")
    if not (isinstance(jobs, int) and jobs >= 1):
        raise InvalidInput(f"jobs must be a positive integer, got {jobs!r}")
    cases = [(name, placement) for name in names for placement in (None, *range(seeds))]
    with ProcessPoolExecutor(
        max_workers=jobs, mp_context=get_context("spawn"), max_tasks_per_child=1
    ) as pool:
        rows = list(pool.map(_one_run, cases, [sim] * len(cases)))
    return {"sim": sim, "rows": rows}


def _one_run(case: tuple[str, int | None], sim: str) -> dict[str, Any]:
    """One run's row: ``scenario``, ``placement`` (None: the defaults), ``options``,
    ``success``, ``fell``, ``reason``, ``steps``, ``replans`` (accepted), ``replans_asked``,
    ``task_error`` [m], ``measured``, ``sim_time`` and ``wall_time`` [s]."""
    from locoman.scenarios import run_scenario

    name, placement = case
    options = ACCEPTANCE[name]
    result = run_scenario(name, sim=sim, placement=placement, **options)
    return {
        "scenario": name,
        "placement": placement,
        "options": {k: list(v) if isinstance(v, tuple) else v for k, v in options.items()},
        "success": result.success,
        "fell": result.fell,
        "reason": result.reason,
        "steps": len(result.footsteps_executed) - 2,
        "replans": sum(r.accepted for r in result.replans[1:]),
        "replans_asked": len(result.replans) - 1,
        "task_error": result.task_error if math.isfinite(result.task_error) else None,
        "measured": {k: v for k, v in result.measured.items() if k in MEASURED_KEYS},
        "sim_time": result.sim_time,
        "wall_time": result.wall_time,
    }


def format_table(result: dict[str, Any]) -> str:
    """The runs as a Markdown table, then each scenario's success count."""
    lines = [
        f"Scenarios in {result['sim']} (acceptance options; placement '-' = the defaults)",
        "",
        "| scenario | placement | success | steps | replans | task error [mm] | measured "
        "| sim [s] | wall [s] | reason |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    counts: dict[str, list[int]] = {}
    for row in result["rows"]:
        error = "-" if row["task_error"] is None else f"{row['task_error'] * 1000:.1f}"
        measured = ", ".join(_measured(k, v) for k, v in row["measured"].items()) or "-"
        placement = "-" if row["placement"] is None else str(row["placement"])
        lines.append(
            f"| {row['scenario']} | {placement} | {'yes' if row['success'] else 'no'} "
            f"| {row['steps']} | {row['replans']}/{row['replans_asked']} | {error} "
            f"| {measured} | {row['sim_time']:.1f} | {row['wall_time']:.1f} "
            f"| {row['reason'] or ''} |"
        )
        count = counts.setdefault(row["scenario"], [0, 0])
        count[0] += bool(row["success"])
        count[1] += 1
    lines.append("")
    lines += [f"{name}: {ok}/{total} succeeded" for name, (ok, total) in counts.items()]
    return "\n".join(lines)


def _measured(key: str, value: float | None) -> str:
    """One `MEASURED_KEYS` entry for the table: the door's angle [deg], the catch error [mm]."""
    if value is None:
        return f"{key} -"
    if key == "catch_error":
        return f"catch {value * 1000:.1f} mm"
    return f"door {value:.1f} deg"
