"""The run's control loop driven from outside, one period per tick, and the goal computed once
per perception update."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from locoman.control.controller import WholeBodyController
from locoman.robots import SIDES, Robot
from locoman.scenarios import BallScenario, RunSettings
from locoman.scenarios.loop import ControlLoop, Reference, Tick
from locoman.scenarios.perceive import Perception
from locoman.scenarios.phases import Done
from locoman.scenarios.recorder import Recorder
from locoman.scenarios.sensing import Sensing
from locoman.scenarios.start import ready
from locoman.scenarios.verdict import Verdict
from locoman.sim.kinematic import KinematicSim
from locoman.walking import PatternGenerator, walk_footsteps

STEP = 0.15  # [m] stride of the walk the loop is driven through


class Seen:
    """An observer that keeps every tick."""

    def __init__(self) -> None:
        self.ticks: list[Tick] = []

    def on_tick(self, tick: Tick) -> None:
        self.ticks.append(tick)


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot()


def _loop(robot: Robot, observers=()) -> ControlLoop:
    sim = KinematicSim(robot, [])
    control = RunSettings().for_robot(robot).control  # the profile's walking height
    sim.reset(ready(robot, control.zc))
    controller = WholeBodyController(robot, dt=sim.params.control_period)
    loop = ControlLoop(
        sim, controller, settings=control, recorder=Recorder(robot), observers=observers
    )
    controller.set_posture(loop.q_ref)
    return loop


def test_a_loop_ticked_from_outside_walks_and_records_each_landing(robot):
    seen = Seen()
    loop = _loop(robot, [seen])
    feet = {side: loop.recorder.sole_pose(loop.q_ref, side) for side in SIDES}
    steps = walk_footsteps(feet["left"], feet["right"], 2, dx=STEP, dy=0.0)
    generator = PatternGenerator(
        feet["left"], feet["right"], zc=loop.settings.zc, steps=steps, dt=loop.dt
    )
    while not generator.finished:
        t = loop.t
        sample = generator.sample()
        tick = loop.tick(Reference(sample, footprints=generator.footprints, generator=generator))
        assert tick.t == t == tick.reference.sample.t
        assert loop.t == pytest.approx(t + loop.dt, abs=1e-12)  # one period per tick
        assert tick.verdict is None
    trace = loop.recorder.trace()
    assert len(seen.ticks) == loop.periods == len(trace)
    np.testing.assert_allclose(trace.t, [tick.t for tick in seen.ticks])
    landings = [tick.landing for tick in seen.ticks if tick.landing is not None]
    assert [(x.index, x.side) for x in landings] == [(i, s.side) for i, s in enumerate(steps)]
    assert loop.footsteps == [x.measured for x in landings]
    for landing, step in zip(landings, steps, strict=True):
        for pose in (landing.held, landing.measured):  # the kinematic world is the controller's
            np.testing.assert_allclose(
                [pose.x, pose.y, pose.yaw], [step.x, step.y, step.yaw], atol=1e-3
            )
    assert landings[-1].measured.x == pytest.approx(feet["left"].x + 2 * STEP, abs=1e-3)


def test_a_phase_done_at_once_runs_no_period(robot):
    loop = _loop(robot)
    verdict = loop.run(Done(Verdict("nothing to do")))
    assert verdict.reason == "nothing to do"
    assert loop.periods == 0 and len(loop.recorder.trace()) == 0


class CountingBall(BallScenario):
    """The ball, counting the calls of the hooks the goal comes from."""

    def __init__(self) -> None:
        super().__init__()
        self.calls = {"grasp_point": 0, "gaze_point": 0, "obstacles": 0, "footprint": 0}

    def grasp_point(self, state):
        self.calls["grasp_point"] += 1
        return super().grasp_point(state)

    def gaze_point(self, eye, point):
        self.calls["gaze_point"] += 1
        return super().gaze_point(eye, point)

    def obstacles(self):
        self.calls["obstacles"] += 1
        return super().obstacles()

    def footprint(self, position):
        self.calls["footprint"] += 1
        return super().footprint(position)


def test_the_goal_asks_the_scenario_once_per_perception_update(robot):
    scenario = CountingBall()
    sim = KinematicSim(robot, scenario.objects())
    sim.reset(ready(robot, RunSettings().for_robot(robot).control.zc))
    perception = Perception("ideal", sim, scenario.target_object, radius=0.1, rate=10.0)
    sensing = Sensing(scenario, perception, Recorder(robot), occluded=0.3)
    first = sensing.start()
    assert first is not None
    np.testing.assert_allclose(first.grasp_point, scenario.grasp_point(sim.object_state("ball")))
    scenario.calls = dict.fromkeys(scenario.calls, 0)
    updates = 0
    for t in np.arange(1, 31) * 0.05:  # updates due every other period of 50 ms
        if sensing.update(float(t), sim.q_measured()) is not None:
            updates += 1
        assert sensing.update(float(t), sim.q_measured()) is None  # once per period
    assert updates == 15
    assert scenario.calls == dict.fromkeys(scenario.calls, updates)


def test_importing_the_scenarios_loads_no_plotting():
    code = (
        "import sys, locoman.scenarios; print(sorted(m for m in sys.modules if 'locoman.viz' in m))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


class Judge:
    """A watch counting its periods, with a verdict from its ``at``-th on."""

    def __init__(self, at: int | None) -> None:
        self.at, self.periods = at, 0

    def tick(self, t: float) -> Verdict | None:
        self.periods += 1
        return Verdict("judged", 0.0) if self.at is not None and self.periods >= self.at else None


def test_every_watch_sees_every_period_and_the_first_verdict_ends_it(robot):
    loop = _loop(robot)
    first, second = Judge(at=2), Judge(at=None)
    loop.watches.extend([first, second])
    feet = {side: loop.recorder.sole_pose(loop.q_ref, side) for side in SIDES}
    standing = PatternGenerator(
        feet["left"], feet["right"], zc=loop.settings.zc, steps=[], dt=loop.dt
    )
    verdicts = [
        loop.tick(Reference(standing.sample(), generator=standing)).verdict for _ in range(3)
    ]
    assert [v is None for v in verdicts] == [True, False, False]
    assert verdicts[1] is not None and verdicts[1].reason == "judged"
    assert (first.periods, second.periods) == (3, 3)
