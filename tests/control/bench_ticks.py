"""Every tick of `locoman bench control`'s two walks under the exact law, recorded, to check
that a faster tick gives the same answers.

``data/bench_ticks.npz`` holds, for each motion of `locoman.bench.control` (a walk of
`STEPS` steps, the exact ``hqp`` law), the velocity ``v`` (nv,) of every `EVERY`-th tick (a
closed loop: a tick that differs moves the ticks after it), as computed by session 12's tree
with the block reflector by BLAS (`linalg_core.apply_right`), re-recorded after every tick of
both walks was shown certified, within 4.6e-7 of the general cascade level by level and
within 4.6e-12 of the Python active set (docs/control.md 6k); before, session 10's 3ffe2b1.
``python -m tests.control.bench_ticks`` rewrites it (only to record a deliberate change of
the law's answers). Recorded on the project's 2-core machine: numba's kernels (fastmath) may
round differently on another CPU, and the conflicting walk amplifies one ulp to 1e-7
(docs/control.md 6i); re-record it there from the reference tree before comparing a change.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from locoman.bench.control import MOTIONS, control_tick_benchmark
from locoman.control.controller import ControlStep, WholeBodyController
from locoman.robots import Robot

DATA = Path(__file__).parent / "data" / "bench_ticks.npz"
CPU = DATA.with_suffix(".cpu")  # the recording CPU's `cpu_signature`
VECTOR_FLAGS = ("avx512f", "avx2", "fma", "neon", "asimd")  # what changes numba's rounding
STEPS = 2  # steps of each walk
EVERY = 10  # ticks recorded: one in EVERY


def walk(robot: Robot, motion: str) -> tuple[np.ndarray, int]:
    """Every tick's ``v`` (ticks, nv) of the bench walk ``motion`` with the exact law, and
    the number of ticks whose answer the law certified optimal."""
    velocities: list[np.ndarray] = []
    certified = [0]

    def record(controller: WholeBodyController, step: ControlStep) -> None:
        velocities.append(step.v.copy())
        solution = controller.law.law.solution  # type: ignore[attr-defined]  # the timer's law
        certified[0] += bool(solution is not None and solution.optimal)

    control_tick_benchmark(
        robot, law="hqp", motion=motion, steps=STEPS, check=False, on_tick=record
    )
    return np.array(velocities), certified[0]


def cpu_signature() -> str:
    """The CPU's model name and vector flags (`VECTOR_FLAGS`) from ``/proc/cpuinfo``: two
    machines with the same signature compile numba's kernels to the same arithmetic."""
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return "unknown"
    fields = dict(line.split(":", 1) for line in text.splitlines() if ":" in line and line.strip())
    fields = {key.strip(): value.strip() for key, value in fields.items()}
    flags = set(fields.get("flags", fields.get("Features", "")).split())
    return " ".join([fields.get("model name", "unknown"), *sorted(flags & set(VECTOR_FLAGS))])


if __name__ == "__main__":
    robot = Robot()
    np.savez_compressed(DATA, **{motion: walk(robot, motion)[0][::EVERY] for motion in MOTIONS})
    CPU.write_text(cpu_signature() + "\n")
    print(f"wrote {DATA} and {CPU}")
