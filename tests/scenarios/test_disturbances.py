"""The scripted disturbances: the object's roll, the landing drift, moving objects in both
simulators."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.errors import InvalidInput, UnknownChoice
from locoman.robots import Robot
from locoman.scenarios import ObjectMove, StepDrift
from locoman.sim.kinematic import KinematicSim
from locoman.sim.object_motion import set_object_state
from locoman.sim.objects import Ball
from locoman.walking import Footstep

START = np.array([2.0, 0.0, 0.1])


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot()


def test_the_roll_goes_straight_at_its_speed_then_stops():
    move = ObjectMove(0.0, 0.3, at=3.0, speed=0.5)
    assert move.duration == pytest.approx(0.6)
    p, v = move.state(START, 2.0)
    np.testing.assert_allclose(p, START)
    np.testing.assert_allclose(v, 0.0)
    p, v = move.state(START, 3.3)
    np.testing.assert_allclose(p, START + np.array([0.0, 0.15, 0.0]))
    np.testing.assert_allclose(v, [0.0, 0.5, 0.0])
    p, v = move.state(START, 10.0)
    np.testing.assert_allclose(p, START + np.array([0.0, 0.3, 0.0]))
    np.testing.assert_allclose(v, 0.0)
    assert not move.active(2.99, 0.005) and move.active(3.0, 0.005) and move.active(3.6, 0.005)
    assert move.active(3.605, 0.005) and not move.active(3.61, 0.005)


@pytest.mark.parametrize("dt", [0.005, 0.002, 0.01])
@pytest.mark.parametrize(
    ("dx", "dy", "at"), [(0.25, -0.1, 3.0), (0.0, 0.3, 3.0), (-0.37, 0.61, 1.2345)]
)
def test_the_last_write_of_a_roll_leaves_the_object_at_rest_at_its_end(dx, dy, at, dt):
    """On the control ticks (t = i dt, accumulated as the pattern generator's clock does), the
    last state a move writes is its end at rest, whatever its duration in periods (a roll of
    0.539 s left the ball rolling in MuJoCo)."""
    move = ObjectMove(dx, dy, at=at)
    t, written = 0.0, []
    while t < at + move.duration + 1.0:
        if move.active(t, dt):
            written.append(move.state(START, t))
        t += dt
    p, v = written[-1]
    np.testing.assert_allclose(p, START + np.array([dx, dy, 0.0]), atol=1e-12)
    np.testing.assert_array_equal(v, 0.0)
    assert np.linalg.norm(written[0][1]) > 0  # it rolls from its first write


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((0.0, 0.3, -1.0), "--move-at must be >= 0 s"),
        ((0.0, np.inf, 1.0), "finite numbers"),
        ((0.9, 0.9, 1.0), "too long: at most 1 m"),
        ((0.0, 0.3, 1.0, 0.05), r"--move-speed must be in \[0.1, 1\] m/s, got 0.05"),
        ((0.0, 0.3, 1.0, 1.5), r"--move-speed must be in \[0.1, 1\] m/s, got 1.5"),
        ((0.0, 0.3, 1.0, 0.0), r"--move-speed must be in \[0.1, 1\] m/s, got 0"),
    ],
)
def test_a_bad_move_is_refused(args, message):
    with pytest.raises(InvalidInput, match=message):
        ObjectMove(*args)


def test_drift_is_seeded_and_bounded():
    step = Footstep("left", 1.0, 0.2, 0.1)
    a = [StepDrift(0.01, seed=3).displace(step) for _ in range(2)]
    assert a[0] == a[1]  # same seed, same first error
    drift = StepDrift(0.01, seed=3)
    errors = np.array(
        [[f.x - 1.0, f.y - 0.2, f.yaw - 0.1] for f in (drift.displace(step) for _ in range(200))]
    )
    assert np.abs(errors).max() <= 0.01 and np.abs(errors).max() > 0.009
    assert abs(errors.mean()) < 0.002  # centred
    assert StepDrift(0.0).displace(step) is step
    with pytest.raises(InvalidInput, match="--drift"):
        StepDrift(-0.01)


def test_the_kinematic_simulator_moves_a_ball_and_lets_go_of_it(robot):
    sim = KinematicSim(robot, [Ball(position=tuple(START))])
    set_object_state(sim, "ball", [1.0, 0.5, 0.1], [0.2, 0.0, 0.0])
    state = sim.object_state("ball")
    np.testing.assert_allclose(state.position, [1.0, 0.5, 0.1])
    np.testing.assert_allclose(state.velocity, [0.2, 0.0, 0.0])
    with pytest.raises(UnknownChoice):
        set_object_state(sim, "door", START)
    with pytest.raises(InvalidInput):
        set_object_state(sim, "ball", [1.0, np.nan, 0.1])
    sim.reset()
    np.testing.assert_allclose(sim.object_state("ball").position, START)


def test_mujoco_rolls_a_moved_ball(robot):
    from locoman.sim import MujocoSim

    sim = MujocoSim(robot, [Ball(position=(1.5, 0.5, 0.1))])
    set_object_state(sim, "ball", [1.5, 0.8, 0.1], [0.5, 0.0, 0.0])
    state = sim.object_state("ball")
    np.testing.assert_allclose(state.position, [1.5, 0.8, 0.1], atol=1e-9)
    np.testing.assert_allclose(state.velocity, [0.5, 0.0, 0.0], atol=1e-9)
    q = robot.half_sitting()
    for _ in range(40):  # 0.2 s
        sim.step(q)
    p = sim.object_state("ball").position
    # rolling (the spin matches the speed): it goes on at nearly 0.5 m/s, straight
    assert 0.09 < p[0] - 1.5 < 0.101
    assert abs(p[1] - 0.8) < 1e-3 and abs(p[2] - 0.1) < 2e-3
