"""The reach settles: the planner's final posture keeps the controller's margin inside the
joint limits, so the posture reference is the plan itself, and in MuJoCo the wall's default
(full replanning, noisy) holds the hand still. Before, the final posture sat on joint limits
(here L_HIP_R and WAIST_R for the default ball), its reference was clipped 0.05 rad off them,
the hand task pressed the joints back onto the limits, where it is singular in the freedom left
(0.6 mm/rad), and the posture's residual through that freedom made a period-2 cycle of the
integrated loop: the right arm alternated at up to 9 rad/s every tick and never settled."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.control.controller import WholeBodyController
from locoman.planning import FootstepPlanner
from locoman.robots import Robot
from locoman.scenarios import RunSettings, make_simulator, run
from locoman.scenarios.wall import WallScenario

GROUND_BALL_TOP = np.array([2.0, 0.0, 0.2])


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot()


def _margin(robot: Robot, q: np.ndarray) -> float:
    return float(np.min(np.minimum(q[7:] - robot.lower_limits, robot.upper_limits - q[7:])))


def test_the_final_posture_keeps_the_runs_margin_inside_the_joint_limits(robot):
    margin = RunSettings().control.limit_margin
    on_limits = FootstepPlanner(robot).plan(GROUND_BALL_TOP)
    assert _margin(robot, on_limits.final_q) < 1e-9  # the bare limits: some joint on one
    plan = FootstepPlanner(robot, joint_margin=margin).plan(GROUND_BALL_TOP)
    assert plan.status == "reached" and plan.hand_error < 1e-3
    assert _margin(robot, plan.final_q) >= margin - 1e-9
    with pytest.raises(ValueError, match="joint_margin must be >= 0 rad"):
        FootstepPlanner(robot, joint_margin=-0.1)


@pytest.mark.slow
def test_the_wall_default_settles_in_mujoco_without_a_period_two_cycle(robot, monkeypatch):
    speeds: list[np.ndarray] = []
    step = WholeBodyController.step

    def recorded(self, q):
        out = step(self, q)
        if out.hand_active:
            speeds.append(out.v[6:])
        return out

    monkeypatch.setattr(WholeBodyController, "step", recorded)
    scenario = WallScenario()
    sim = make_simulator("mujoco", robot, scenario)
    result = run(scenario, sim, sim_name="mujoco", perception="noisy", replan="full")
    assert result.success, result.reason
    v = np.array(speeds)
    alternating = (v[1:] * v[:-1] < 0) & (np.abs(v[1:]) > 0.05)  # sign flips tick to tick
    assert not alternating.any(), f"{alternating.any(axis=1).sum()} ticks alternate"
    assert np.abs(v[-1]).max() < RunSettings().control.stop_speed  # it stopped because it is still
