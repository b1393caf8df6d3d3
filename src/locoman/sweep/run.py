"""A sweep end to end: draw the runs, skip those already in the directory, run the rest on
Ray with a progress bar on stderr, write the summaries (also after Ctrl-C)."""

from __future__ import annotations

import json
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from locoman.errors import InvalidInput, UnknownChoice
from locoman.robots.registry import DEFAULT as DEFAULT_ROBOT
from locoman.sweep import engine
from locoman.sweep.envelope import ENVELOPES, draw
from locoman.sweep.plot import plot_summary
from locoman.sweep.store import Store, write_atomic
from locoman.sweep.summary import markdown, summarize


@dataclass(frozen=True)
class Sweep:
    """What a sweep runs: ``runs`` draws of ``scenario``'s envelope from ``seed``, each with
    the simulator ``sim``, the perception and the replanning strategy given, on ``robot`` (a
    built-in name or a profile file, which must exist where the workers run)."""

    scenario: str
    runs: int
    sim: str = "kinematic"
    perception: str = "ideal"
    replan: str = "full"
    seed: int = 0
    robot: str = DEFAULT_ROBOT

    def __post_init__(self) -> None:
        from locoman.scenarios import PERCEPTIONS, REPLANS, SIMS

        if self.scenario not in ENVELOPES:
            raise UnknownChoice("scenario", self.scenario, sorted(ENVELOPES))
        for what, value, allowed in (
            ("simulator", self.sim, SIMS),
            ("perception", self.perception, PERCEPTIONS),
            ("replan strategy", self.replan, REPLANS),
        ):
            if value not in allowed:
                raise UnknownChoice(what, value, allowed)
        if not (isinstance(self.runs, int) and self.runs >= 1):
            raise InvalidInput(f"--runs must be an integer >= 1, got {self.runs!r}")
        if not (isinstance(self.seed, int) and self.seed >= 0):
            raise InvalidInput(f"--seed must be an integer >= 0, got {self.seed!r}")

    def manifest(self) -> dict[str, Any]:
        """What identifies the sweep in its directory (the number of runs may grow)."""
        out = asdict(self)
        del out["runs"]
        return out

    def options(self) -> dict[str, Any]:
        """`run_one` options of every run (`run_scenario`'s, and the robot)."""
        return {
            "sim": self.sim,
            "perception": self.perception,
            "replan": self.replan,
            "robot": self.robot,
        }


def sweep(
    spec: Sweep,
    *,
    out: str | Path,
    address: str | None = None,
    timeout: float | None = None,
    cpus: int | None = None,
    progress: bool = True,
) -> dict[str, Any]:
    """Run the sweep ``spec`` into the directory ``out`` and return its summary.

    Args:
        out: the sweep's directory (`Store`): resumed when it holds the same sweep.
        address: HOST:PORT of a Ray head to join (None: a local instance, ``cpus`` CPUs).
        timeout: a run taking longer [s] is cancelled and recorded as ``timeout``.
        progress: a progress bar on stderr (runs done, success so far, ETA).

    Raises:
        KeyboardInterrupt: after the summaries of the runs finished so far are written.
    """
    if timeout is not None and not timeout > 0:
        raise InvalidInput(f"--timeout-per-run must be > 0 s, got {timeout:g}")
    from locoman.robots import load_robot

    load_robot(spec.robot)  # a bad name or profile is refused before any work
    store = Store(out, spec.manifest())
    configs = [draw(spec.scenario, spec.seed, i, spec.perception) for i in range(spec.runs)]
    kept = [r for r in store.finished() if _same(r, configs)]
    store.rewrite(kept)  # rows of other draws (never the same sweep) or beyond --runs go
    done = {r["index"] for r in kept}
    todo = [(i, c) for i, c in enumerate(configs) if i not in done]
    rows = list(kept)
    start = time.perf_counter()
    cluster = engine.connect(address, cpus=cpus)
    bar = _bar(spec, len(configs), len(kept), progress)

    def finished(row: dict[str, Any]) -> None:
        store.append(row)
        rows.append(row)
        bar.update(1)
        ok = sum(r["status"] == "success" for r in rows)
        bar.set_postfix_str(f"success {ok}/{len(rows)}")

    try:
        engine.execute(
            spec.scenario,
            todo,
            spec.options(),
            slots=max(cluster.cpus, 1),
            timeout=timeout,
            done=finished,
        )
    finally:
        bar.close()
        engine.disconnect()
        rows.sort(key=lambda r: r["index"])
        write_summaries(store.out, rows, spec, cluster.to_dict(), time.perf_counter() - start)
    return json.loads((store.out / "summary.json").read_text())


def write_summaries(
    out: Path, rows: list[dict[str, Any]], spec: Sweep, cluster: dict[str, Any], wall: float
) -> None:
    """``summary.json``, ``summary.md`` and ``summary.png`` of ``rows``."""
    summary = summarize(rows, spec.manifest(), cluster=cluster, wall_time=wall)
    write_atomic(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    write_atomic(out / "summary.md", markdown(summary))
    tmp = out / ".summary.png.tmp.png"
    plot_summary(rows, summary, tmp)
    tmp.replace(out / "summary.png")


def _same(row: dict[str, Any], configs: list[dict[str, Any]]) -> bool:
    """Whether ``row`` is the run drawn for its index."""
    index = row.get("index")
    return isinstance(index, int) and 0 <= index < len(configs) and row["config"] == configs[index]


def _bar(spec: Sweep, total: int, initial: int, enabled: bool) -> Any:
    from tqdm import tqdm

    return tqdm(
        total=total,
        initial=initial,
        desc=f"sweep {spec.scenario}",
        unit="run",
        file=sys.stderr,
        disable=not enabled,
        dynamic_ncols=True,
    )
