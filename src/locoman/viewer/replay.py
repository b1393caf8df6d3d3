"""Replay: a ``locoman run --json`` result played back with a time slider.

The run's JSON holds the robot's configuration decimated (``configurations``, see
docs/design.md); the slider poses the robot at the nearest kept sample, the executed footsteps
and the CoM and ZMP trails are drawn whole, the replans are marks on the slider's timeline.
"""

from __future__ import annotations

import json
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import viser

from locoman.errors import InvalidInput
from locoman.geometry import Footstep
from locoman.robots import Robot
from locoman.sim.meshes import visual_meshes
from locoman.viewer.plan_view import PlanView
from locoman.viewer.robot_view import RobotView
from locoman.viewer.trails import Trail

COM_TRAIL = (30, 200, 90)
ZMP_TRAIL = (200, 40, 200)


@dataclass(frozen=True)
class RunReplay:
    """What a replay shows of a run.

    Attributes:
        name: the run's scenario, simulator and outcome, one line.
        t: (m,) times of the kept configurations [s]. q: (m, nq) the configurations.
        com: (n, 3) CoM trace [m]. zmp: (n, 2) measured ZMP trace [m] (NaN where none).
        footsteps: the footsteps executed (the two feet at start first).
        replans: (time [s], one-line description) of each replan.
    """

    name: str
    t: np.ndarray
    q: np.ndarray
    com: np.ndarray
    zmp: np.ndarray
    footsteps: list[Footstep]
    replans: list[tuple[float, str]]


def load_run(path: str | Path, robot: Robot) -> RunReplay:
    """Read a run's JSON for ``robot``.

    Raises:
        InvalidInput: no such file, not JSON, no ``configurations`` (a run written before
            they were recorded), or configurations of another robot.
    """
    try:
        raw = json.loads(Path(path).read_text())
    except FileNotFoundError:
        raise InvalidInput(f"--replay {path}: no such file") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise InvalidInput(f"--replay {path}: not a run's JSON ({e})") from None
    if not isinstance(raw, dict) or "configurations" not in raw or "trace" not in raw:
        raise InvalidInput(
            f"--replay {path}: needs a `locoman run --json` result with `trace` and "
            "`configurations`"
        )
    conf = raw["configurations"]
    if conf.get("joint_names") != robot.joint_names:
        raise InvalidInput(
            f"--replay {path}: its configurations are not of the robot "
            f"{robot.description.name!r} (give its --robot)"
        )
    q = np.asarray(conf["q"], dtype=float).reshape(-1, robot.nq)
    trace = raw["trace"]
    outcome = "success" if raw.get("success") else f"failure: {raw.get('reason', '')}"
    return RunReplay(
        name=f"{raw.get('scenario')} ({raw.get('sim')}, replan {raw.get('replan')}): {outcome}",
        t=np.asarray(conf["t"], dtype=float),
        q=q,
        com=_array(trace["com"], 3),
        zmp=_array(trace["zmp"], 2),
        footsteps=[
            Footstep(f["side"], f["x"], f["y"], f["yaw"]) for f in raw["footsteps_executed"]
        ],
        replans=[
            (float(r["t"]), f"{r['reason']}" + ("" if r["accepted"] else " (refused)"))
            for r in raw.get("replans", [])
        ],
    )


class ReplayViewer:
    """The replay's scene and its controls: a ``time`` slider and a ``Play`` button."""

    def __init__(self, server: viser.ViserServer, robot: Robot, replay: RunReplay):
        self.server = server
        self.replay = replay
        scene, gui = server.scene, server.gui
        meshes = visual_meshes(robot)
        self.robot = RobotView(scene, robot, "/robot", meshes=meshes)
        self.footsteps = PlanView(scene, robot, meshes)
        self.footsteps.draw_footsteps(replay.footsteps)
        Trail(scene, "/trails/com", COM_TRAIL).set(replay.com)
        Trail(scene, "/trails/zmp", ZMP_TRAIL).set(
            np.column_stack([replay.zmp, np.full(len(replay.zmp), 0.004)])
        )
        end = float(replay.t[-1]) if len(replay.t) else 0.0
        step = float(np.min(np.diff(replay.t))) if len(replay.t) > 1 else 0.01
        gui.add_markdown(f"**replay**: {replay.name}")
        self.slider = gui.add_slider(
            "time",
            0.0,
            max(end, step),
            step=round(step, 4),
            initial_value=0.0,
            marks=tuple((round(t, 3), "") for t, _ in replay.replans) or None,
        )
        self.play = gui.add_button("Play")
        self.info = gui.add_markdown("")
        self.slider.on_update(lambda _: self.show(float(self.slider.value)))
        self.play.on_click(lambda _: self._toggle())
        self._playing = threading.Event()
        self._thread: threading.Thread | None = None
        self.index = -1
        self.show(0.0)

    def show(self, t: float) -> None:
        """Pose the robot at the kept sample nearest ``t`` [s]."""
        times = self.replay.t
        i = int(np.clip(np.searchsorted(times, t), 0, len(times) - 1))
        if i > 0 and abs(times[i - 1] - t) <= abs(times[i] - t):
            i -= 1
        self.index = i
        self.robot.show(self.replay.q[i])
        done = [text for when, text in self.replay.replans if when <= t]
        last = f"; last replan: {done[-1]}" if done else ""
        self.info.content = f"t = {times[i]:.2f} s, {len(done)} plans so far{last}"

    def _toggle(self) -> None:
        if self._playing.is_set():
            self._playing.clear()
            self.play.label = "Play"
            return
        self._playing.set()
        self.play.label = "Pause"
        self._thread = threading.Thread(target=self._play, name="locoman-replay", daemon=True)
        self._thread.start()

    def _play(self) -> None:
        """Move the slider at real time until the end or a pause."""
        start_wall, start_t = time.perf_counter(), float(self.slider.value)
        end = float(self.replay.t[-1])
        while self._playing.is_set():
            t = start_t + time.perf_counter() - start_wall
            self.slider.value = min(t, end)  # type: ignore[misc]  # viser's setter
            if t >= end:
                break
            time.sleep(1 / 30)
        self._playing.clear()
        self.play.label = "Play"

    def close(self) -> None:
        """Stop playing."""
        self._playing.clear()
        if self._thread is not None:
            self._thread.join()


def _array(rows: list, width: int) -> np.ndarray:
    """(n, width) floats from JSON rows (None: NaN)."""
    return np.array(
        [[np.nan if v is None else v for v in row] for row in rows], dtype=float
    ).reshape(-1, width)
