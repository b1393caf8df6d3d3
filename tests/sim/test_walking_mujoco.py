"""Walking in MuJoCo: pattern generator + whole-body controller + walking stabilizer (foot force
difference control, DCM feedback) on the position servos, no planner. Each walk is measured
once: no fall, every landed sole on its footprint, the measured ZMP (from the contacts) inside
the support polygon and close to the pattern's reference."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

from locoman.control import WalkingStabilizer, WholeBodyController, standing_configuration
from locoman.robots import Robot
from locoman.sim import MujocoSim
from locoman.tasks.com_polygon import edge_distances
from locoman.walking import Footstep, PatternGenerator, Side
from locoman.walking.footsteps import walk_footsteps

ZC = 0.78  # the scenario runner's walking height [m]
DT = 0.005


@dataclass(frozen=True)
class Walk:
    """What one walk measured."""

    fell: bool
    zmp_inside: float  # fraction of the samples with the ZMP inside the support polygon
    zmp_error: float  # mean distance of the measured ZMP to the reference [m]
    landing_position: np.ndarray  # per landed step, distance to its footprint [m]
    landing_yaw: np.ndarray  # per landed step, heading error [rad]


def _sole(robot: Robot, q: np.ndarray, side: str) -> tuple[np.ndarray, float]:
    M = robot.frame_placement(robot.sole_frame(side), q)
    return M.translation[:2].copy(), math.atan2(M.rotation[1, 0], M.rotation[0, 0])


def _walk(*, n_steps: int, dx: float = 0.0, dy: float = 0.0, dyaw: float = 0.0) -> Walk:
    """Walk ``walk_footsteps(..., n_steps, dx=dx, dy=dy, dyaw=dyaw)`` from standing."""
    robot = Robot()
    q = robot.half_sitting()
    feet: dict[str, Footstep] = {}
    side: Side
    for side in ("left", "right"):
        p, yaw = _sole(robot, q, side)
        feet[side] = Footstep(side, float(p[0]), float(p[1]), yaw)
    steps = walk_footsteps(feet["left"], feet["right"], n_steps, dx=dx, dy=dy, dyaw=dyaw)
    middle = (feet["left"].position + feet["right"].position) / 2.0
    q0 = standing_configuration(robot, q, com=np.array([middle[0], middle[1], ZC]))
    sim = MujocoSim(robot, [])
    sim.reset(q0)
    generator = PatternGenerator(feet["left"], feet["right"], zc=ZC, steps=steps, dt=DT)
    controller = WholeBodyController(robot, dt=DT)
    controller.set_posture(q0)
    stabilizer = WalkingStabilizer(robot, zc=ZC, dt=DT)
    q_ref = q0
    inside: list[bool] = []
    errors: list[float] = []
    position: list[float] = []
    yaws: list[float] = []
    while not generator.finished and not sim.status.fallen:
        reference = generator.sample()
        sample = stabilizer.correct(reference, sim)
        controller.track(sample)
        out = controller.step(q_ref)
        q_ref = out.q_des
        sim.step(q_ref, qd_des=out.v)
        zmp, polygon = sim.zmp(), sim.support_polygon()
        if zmp is not None and len(polygon) >= 3:
            inside.append(float(np.min(edge_distances(polygon, zmp[:2])[0])) >= 0.0)
            errors.append(float(np.linalg.norm(zmp[:2] - reference.zmp_ref)))
        in_flight = generator.step_in_flight
        generator.tick()
        if in_flight is not None and generator.step_in_flight != in_flight:
            footprint = generator.plan[in_flight]
            p, heading = _sole(robot, sim.q_measured(), footprint.side)
            position.append(float(np.linalg.norm(p - footprint.position)))
            yaws.append(abs(math.remainder(heading - footprint.yaw, 2.0 * math.pi)))
    return Walk(
        fell=sim.status.fallen,
        zmp_inside=float(np.mean(inside)),
        zmp_error=float(np.mean(errors)),
        landing_position=np.array(position),
        landing_yaw=np.array(yaws),
    )


# (steps, dx [m], dy [m], dyaw [rad] per step)
WALKS = {
    "forward": (10, 0.2, 0.0, 0.0),
    "sideways": (6, 0.0, 0.1, 0.0),
    "turn": (8, 0.0, 0.0, math.pi / 16),  # 90 degrees in place
    "backward": (4, -0.2, 0.0, 0.0),
}
_RUNS: dict[str, Walk] = {}


def _walk_named(name: str) -> Walk:
    """Each walk simulated once per test session."""
    if name not in _RUNS:
        n_steps, dx, dy, dyaw = WALKS[name]
        _RUNS[name] = _walk(n_steps=n_steps, dx=dx, dy=dy, dyaw=dyaw)
    return _RUNS[name]


@pytest.mark.parametrize("name", list(WALKS))
def test_walk_without_falling_and_lands_on_the_footprints(name: str) -> None:
    walk = _walk_named(name)
    assert not walk.fell
    assert len(walk.landing_position) >= WALKS[name][0]
    assert walk.landing_position.max() < 0.01
    assert walk.landing_yaw.max() < 0.03


@pytest.mark.parametrize("name", list(WALKS))
def test_measured_zmp_stays_in_the_support_polygon(name: str) -> None:
    assert _walk_named(name).zmp_inside >= 0.95


@pytest.mark.parametrize("name", list(WALKS))
def test_measured_zmp_follows_the_reference(name: str) -> None:
    assert _walk_named(name).zmp_error <= 0.02
