"""A sweep's run replayed in a test: its drawn options and its replans' recorded compute times
[ms] (`ReplanSettings.compute_ms`), so it replays the same whatever the machine's load."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from locoman.scenarios import ReplanSettings, RunResult, RunSettings, run_scenario


def replay_sweep_run(
    scenario: str, sim: str, perception: str, times: tuple[float, ...], **config: Any
) -> RunResult:
    """``scenario`` on ``sim`` with ``perception`` and the run's ``config`` (the keyword options
    of `run_scenario`: ``planner_slowdown``, ``seed``, ...), its replans counting ``times``."""
    settings = replace(RunSettings(), replanning=ReplanSettings(compute_ms=times))
    return run_scenario(scenario, sim=sim, perception=perception, settings=settings, **config)
