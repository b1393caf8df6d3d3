"""The links collide in MuJoCo by the convex hulls of their meshes, the shapes the planner keeps
apart: a final posture the planner made free of self-collision has no self-contact in MuJoCo."""

from __future__ import annotations

from collections.abc import Callable

import mujoco
import numpy as np
import pytest

from locoman.planning import FootstepPlanner
from locoman.robots import Robot
from locoman.scenarios import make_scenario
from locoman.scenarios.ball import BallScenario
from locoman.scenarios.settings import RunSettings
from locoman.sim import MujocoSim
from locoman.sim.objects import ObjectState


def _robot_contacts(sim: MujocoSim) -> list[tuple[str, str]]:
    """Pairs of robot geoms in contact (the ground and the objects left out)."""
    m, d = sim.model, sim.data
    robot_bodies = {m.body(name).id for name in sim.names.bodies}
    pairs = []
    for c in d.contact[: d.ncon]:
        if {m.geom_bodyid[c.geom1], m.geom_bodyid[c.geom2]} <= robot_bodies:
            names = (m.geom(c.geom1).name, m.geom(c.geom2).name)
            pairs.append((names[0], names[1]))
    return pairs


@pytest.fixture(scope="module")
def reach_posture(robot: Robot) -> np.ndarray:
    """The final posture planned for the ball of ``--placement 3``: 0.2 m beside the stance
    foot, the waist rolled 0.74 rad toward it (its chest box used to hit the thigh)."""
    scenario = make_scenario("ball", placement=3)
    settings = RunSettings()
    planner = FootstepPlanner(
        robot, com_margin=settings.planner.com_margin, step_margin=settings.planner.step_margin
    )
    assert isinstance(scenario, BallScenario)
    ball = ObjectState(scenario.target_object, scenario.center, np.eye(3), np.zeros(3))
    plan = planner.plan(
        scenario.grasp_point(ball), hand=scenario.hand, orientation=scenario.orientation
    )
    assert plan.reached
    return np.asarray(plan.final_q)


def test_every_link_but_the_feet_collides_by_a_mesh_hull(
    robot: Robot, standing_sim: MujocoSim
) -> None:
    m = standing_sim.model
    links = [m.geom(i) for i in range(m.ngeom) if m.geom(i).name.endswith("_collision")]
    assert len(links) > 10
    assert all(int(g.type[0]) == mujoco.mjtGeom.mjGEOM_MESH for g in links)


def test_the_planned_reach_posture_has_no_self_contact(
    robot: Robot, make_sim: Callable[..., MujocoSim], reach_posture: np.ndarray
) -> None:
    sim = make_sim()
    sim.reset(reach_posture)
    waist_roll = reach_posture[robot.q_index("WAIST_R")]
    assert waist_roll > 0.5  # a reach that rolls the waist far toward the stance foot
    assert _robot_contacts(sim) == []
