"""Scene objects build and behave: the ball rolls, the door swings, the balloon floats down and
drifts with the wind, the wall stops the ball, the table holds it."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.errors import UnknownChoice
from locoman.sim import Ball, Balloon, Door, Table, Wall


@pytest.fixture(scope="module")
def scene_sim(make_sim):
    return make_sim(
        [
            Ball(position=(1.0, 1.0, 0.10)),
            Table(position=(-1.5, 0.0)),
            Ball(name="ball_on_table", position=(-1.5, 0.0, 0.82)),
            Door(hinge_position=(3.0, -2.0)),
            Balloon(position=(0.0, -3.0, 5.0)),
            Wall(position=(2.0, 1.0), yaw=np.pi / 2),
        ]
    )


def _set_ball_velocity(sim, name, velocity):
    dof = sim.model.jnt_dofadr[sim.model.body(name).jntadr[0]]
    sim.data.qvel[dof : dof + 3] = velocity
    return dof


def test_the_ball_rolls_and_the_wall_stops_it(robot, scene_sim):
    sim = scene_sim
    sim.reset()
    dof = _set_ball_velocity(sim, "ball", [1.5, 0.0, 0.0])
    q = robot.half_sitting()
    xs = []
    for _ in range(200):  # 1 s
        sim.step(q)
        xs.append(sim.object_state("ball").position[0])
    state = sim.object_state("ball")
    assert xs[-1] > 1.6  # rolled more than 0.6 m
    assert state.position[2] == pytest.approx(0.10, abs=2e-3)  # on the ground
    spin = sim.data.qvel[dof + 4]
    assert spin == pytest.approx(state.velocity[0] / 0.10, rel=0.05)  # rolling, not sliding
    for _ in range(200):
        sim.step(q)
        xs.append(sim.object_state("ball").position[0])
    wall_face = 2.0 - 0.05
    assert max(xs) < wall_face - 0.10 + 0.01  # never through the wall (soft contact)
    assert sim.object_state("ball").velocity[0] < 0.0  # bounced back


def test_the_table_holds_a_ball(robot, scene_sim):
    scene_sim.reset()
    for _ in range(200):
        scene_sim.step(robot.half_sitting())
    assert scene_sim.object_state("ball_on_table").position[2] == pytest.approx(0.82, abs=2e-3)


def test_the_door_swings_on_its_damped_hinge(robot, scene_sim):
    sim = scene_sim
    sim.reset()
    q = robot.half_sitting()
    for _ in range(20):
        sim.step(q)
    assert sim.object_state("door").angle == pytest.approx(0.0, abs=1e-4)  # stays shut
    handle = sim.data.geom("door_handle").xpos.copy()
    sim.apply_force("door_leaf", np.array([-30.0, 0.0, 0.0]), point=handle)
    for _ in range(60):  # 0.3 s
        sim.step(q)
    sim.apply_force("door_leaf", np.zeros(3))
    opened = sim.object_state("door").angle
    assert opened > 0.1
    hinge = sim.model.joint("door_hinge").dofadr[0]
    speed = sim.data.qvel[hinge]
    for _ in range(100):
        sim.step(q)
    assert sim.object_state("door").angle > opened  # keeps opening ...
    assert 0.0 < sim.data.qvel[hinge] < 0.8 * speed  # ... slowed by the damping


def test_the_balloon_falls_slowly_and_drifts_with_a_changing_wind(robot, scene_sim):
    sim = scene_sim
    sim.reset()
    balloon = scene_sim.objects["balloon"]
    q = robot.half_sitting()
    z0 = sim.object_state("balloon").position[2]
    for _ in range(200):  # 1 s in still air
        sim.step(q)
    state = sim.object_state("balloon")
    assert z0 - state.position[2] < 1.0  # free fall: 4.9 m
    # quadratic drag from rest: v(t) = v_t tanh(g' t / v_t), g' = rubber weight / total mass
    v_t = balloon.terminal_speed()
    g_net = 9.81 * balloon.rubber_mass / (balloon.displaced_air + balloon.rubber_mass)
    assert -state.velocity[2] == pytest.approx(v_t * np.tanh(g_net * sim.time / v_t), rel=0.03)
    assert abs(state.velocity[0]) < 1e-6
    sim.set_wind(np.array([1.0, 0.0, 0.0]))
    for _ in range(200):
        sim.step(q)
    x_before = sim.object_state("balloon").position[0]
    assert sim.object_state("balloon").velocity[0] > 0.5  # carried along
    sim.set_wind(np.array([0.0, -1.0, 0.0]))
    for _ in range(200):
        sim.step(q)
    state = sim.object_state("balloon")
    assert state.position[0] > x_before and state.velocity[1] < -0.5
    assert state.position[2] > 1.0  # still in the air after 3 s
    sim.set_wind(np.zeros(3))


def test_object_states_name_the_valid_objects(scene_sim):
    with pytest.raises(UnknownChoice, match="unknown object 'cup'; valid: ground, ball"):
        scene_sim.object_state("cup")
