"""Walk: a scenario run (`locoman.scenarios.run`, the loop of ``locoman run``) played in the
kinematic simulator at real time, in a thread of its own.

The viewer acts as the world: the run is `run` itself, observed after every control period
(the player is one of its `Observer`s, seeing each `Tick`). There the player moves the target
object where the user put it (the run's perception sees it move and its replanner replans,
the step in flight locked: Algorithm 2), paces simulated time to the wall clock times
``speed``, holds while paused (or lets ``step`` seconds through), and makes a `WalkFrame` at
``frame_rate``; a thread of the player hands the latest to ``on_frame`` (drawing never holds
up the run's loop). The run's replans (`Tick.replans`) go to ``on_replan`` as they come, each
before the frame of its period (a frame is made at every period that brings one).
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from locoman.errors import LocomanError
from locoman.geometry import Footstep
from locoman.robots import Robot
from locoman.scenarios import (
    ReplanEvent,
    RunResult,
    RunSettings,
    Scenario,
    Tick,
    make_simulator,
    run,
)
from locoman.sim.object_motion import set_object_state
from locoman.sim.protocol import Simulator


@dataclass(frozen=True)
class WalkFrame:
    """What the viewer draws of the walk at one instant.

    Attributes:
        t: simulated time [s].
        q: (nq,) the simulated robot's configuration.
        footprints: the feet's last footprints (left, right), then the steps not landed, the
            first of them locked (the swing foot's).
        com: (k, 3) the CoM so far, one point per frame made [m].
        zmp: (k, 2) the measured ZMP so far [m] (NaN where none).
        real_time_factor: simulated over wall time since the last (re)start of the clock.
        wall: `time.perf_counter` in the run's thread when the frame was made [s].
    """

    t: float
    q: np.ndarray
    footprints: tuple[Footstep, ...]
    com: np.ndarray
    zmp: np.ndarray
    real_time_factor: float
    wall: float


class _Stop(Exception):
    """Raised inside the run's observer to end a run the user reset."""


class WalkPlayer:
    """Plays runs of a scenario, one at a time.

    Args:
        robot: the robot.
        on_frame: called from the player's drawing thread with each `WalkFrame`.
        on_replan: called from that thread with each (re)planning of the run, in order.
        on_end: called from the run's thread with the `RunResult` (None after a reset) and a
            one-line reason ("" on success).
        settings: how to run (`RunSettings()` when None).
        frame_rate: frames handed to ``on_frame`` per second of wall time [Hz].
    """

    def __init__(
        self,
        robot: Robot,
        *,
        on_frame: Callable[[WalkFrame], None],
        on_replan: Callable[[ReplanEvent], None],
        on_end: Callable[[RunResult | None, str], None],
        settings: RunSettings | None = None,
        frame_rate: float = 20.0,
    ):
        self.robot = robot
        self.data = robot.model.createData()
        self.on_frame = on_frame
        self.on_replan = on_replan
        self.on_end = on_end
        self.settings = RunSettings() if settings is None else settings
        self.frame_period = 1.0 / frame_rate
        self.speed = 1.0
        self.paused = False
        self._cv = threading.Condition()
        self._thread: threading.Thread | None = None
        self._drawer: threading.Thread | None = None
        self._stop = False
        self._until = 0.0  # while paused, simulated time may run up to here [s]
        self._move: np.ndarray | None = None
        self.moves: list[tuple[float, np.ndarray]] = []
        """(simulated time [s], position (3,) [m]) of each target move of the current run."""
        self._sim: Simulator | None = None
        self._scenario: Scenario | None = None
        self._clock = (0.0, 0.0)  # (simulated, wall) time the pacing counts from [s]
        self._last_frame = -np.inf
        self._latest: WalkFrame | None = None
        self._fresh = threading.Event()
        self._replans: list[ReplanEvent] = []  # not yet handed to on_replan
        self._com: list[np.ndarray] = []
        self._zmp: list[np.ndarray] = []

    @property
    def sim_time(self) -> float:
        """The run's simulated time [s] (0 before a run)."""
        return 0.0 if self._sim is None else float(self._sim.time)

    @property
    def running(self) -> bool:
        """Whether a run is playing (or paused)."""
        return self._thread is not None and self._thread.is_alive()

    def start(self, scenario: Scenario, *, replan: str) -> None:
        """Play a run of ``scenario`` with the replanning strategy ``replan``."""
        self.reset()
        simulator = make_simulator("kinematic", self.robot, scenario)
        self._sim, self._scenario = simulator, scenario
        self._stop, self.paused, self._move = False, False, None
        self.moves = []
        self._clock = (0.0, time.perf_counter())
        self._last_frame = -np.inf
        self._com, self._zmp, self._latest = [], [], None
        self._replans = []

        def play() -> None:
            try:
                result = run(
                    scenario,
                    simulator,
                    sim_name="kinematic",
                    replan=replan,
                    settings=self.settings,
                    observers=(self,),
                )
            except _Stop:
                self._end(None, "reset")
            except LocomanError as e:
                self._end(None, str(e))
            else:
                self._end(result, result.reason)

        self._thread = threading.Thread(target=play, name="locoman-walk", daemon=True)
        self._drawer = threading.Thread(target=self._draw, name="locoman-walk-draw", daemon=True)
        self._thread.start()
        self._drawer.start()

    def move_target(self, position: Sequence[float] | np.ndarray) -> None:
        """Put the target object at ``position`` (3,) [m] at the run's next control period."""
        with self._cv:
            self._move = np.array(position, dtype=float)

    def pause(self) -> None:
        """Hold the run at its current control period."""
        with self._cv:
            self.paused = True
            self._until = self._sim.time if self._sim is not None else 0.0

    def resume(self) -> None:
        """Play on at ``speed``."""
        with self._cv:
            self.paused = False
            self._restart_clock()
            self._cv.notify_all()

    def step(self, seconds: float = 0.1) -> None:
        """While paused, let ``seconds`` [s] of simulated time through."""
        with self._cv:
            self._until += seconds
            self._cv.notify_all()

    def set_speed(self, speed: float) -> None:
        """Play at ``speed`` times real time (> 0; inf: as fast as the loop runs)."""
        if not speed > 0:
            raise ValueError(f"speed must be > 0, got {speed}")
        with self._cv:
            self.speed = float(speed)
            self._restart_clock()

    def reset(self) -> None:
        """End the current run (if any) and wait for its thread."""
        thread = self._thread
        if thread is None:
            return
        with self._cv:
            self._stop = True
            self._cv.notify_all()
        thread.join()
        if self._drawer is not None:
            self._drawer.join()
        self._thread = None

    def _draw(self) -> None:
        """Hand the latest frame to ``on_frame`` until the run ends."""
        while self._thread is not None and self._thread.is_alive():
            if self._fresh.wait(0.1):
                self._fresh.clear()
                with self._cv:
                    replans, self._replans = self._replans, []
                for event in replans:
                    self.on_replan(event)
                frame = self._latest
                if frame is not None:
                    self.on_frame(frame)

    def _end(self, result: RunResult | None, reason: str) -> None:
        self._fresh.set()
        self.on_end(result, reason)

    # -- inside the run's loop ---------------------------------------------------------------
    def _restart_clock(self) -> None:
        t = self._sim.time if self._sim is not None else 0.0
        self._clock = (t, time.perf_counter())

    def on_tick(self, tick: Tick) -> None:
        """After each control period of the run (`Observer`): move the target, pace, pause,
        make a frame (at once when the period brings replans, which it queues)."""
        sim, scenario = tick.simulator, self._scenario
        if scenario is None:  # set before the thread starts
            return
        with self._cv:
            if self._move is not None:
                set_object_state(sim, scenario.target_object, self._move)
                self.moves.append((sim.time, self._move))
                self._move = None
            while self.paused and sim.time >= self._until and not self._stop:
                self._cv.wait(0.05)
            if self._stop:
                raise _Stop
            t0, wall0 = self._clock
            speed = self.speed
            self._replans.extend(tick.replans)
        if np.isfinite(speed):
            ahead = wall0 + (sim.time - t0) / speed - time.perf_counter()
            if ahead > 0:
                time.sleep(ahead)
        now = time.perf_counter()
        if tick.replans or now - self._last_frame >= self.frame_period:
            self._last_frame = now
            footprints = tuple(tick.reference.footprints)
            self._latest = self._frame(sim, footprints, now, wall0, t0)
            self._fresh.set()

    def _frame(
        self, sim: Simulator, footprints: tuple[Footstep, ...], now: float, wall0: float, t0: float
    ) -> WalkFrame:
        q = sim.q_measured()
        self._com.append(np.array(pin.centerOfMass(self.robot.model, self.data, q, False)))
        zmp = sim.zmp()
        self._zmp.append(np.full(2, np.nan) if zmp is None else np.asarray(zmp[:2], dtype=float))
        return WalkFrame(
            t=sim.time,
            q=q,
            footprints=footprints,
            com=np.array(self._com),
            zmp=np.array(self._zmp),
            real_time_factor=(sim.time - t0) / (now - wall0) if now > wall0 else float("nan"),
            wall=now,
        )
