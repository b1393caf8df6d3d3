"""The grasp weld engages only within tolerance, holds the ball as the arm moves, releases."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.errors import UnknownChoice
from locoman.sim import Ball, Table


@pytest.fixture(scope="module")
def ball_at_hand(robot, make_sim):
    """A ball 2 cm beside the right palm (outward), another one far away on the ground."""
    palm = robot.frame_placement("right_palm", robot.half_sitting()).translation
    centre = palm + np.array([0.0, -0.12, 0.0])
    return make_sim(
        [Ball(position=tuple(centre)), Ball(name="far_ball", position=(1.5, 0.0, 0.1)), Table()]
    )


def test_the_grasp_distance_is_palm_to_surface(ball_at_hand):
    sim = ball_at_hand
    sim.reset()
    assert sim.grasp_distance("right", "ball") == pytest.approx(0.02, abs=1e-9)
    palm = sim.data.site("right_palm").xpos
    far = sim.object_state("far_ball").position
    expected = np.linalg.norm(far - palm) - 0.10
    assert sim.grasp_distance("right", "far_ball") == pytest.approx(expected, abs=1e-6)


def test_the_weld_engages_only_within_tolerance(ball_at_hand):
    sim = ball_at_hand
    sim.reset()
    assert not sim.grasp("right", "far_ball")
    assert not sim.grasp("left", "ball")  # 0.3 m from the left palm
    assert sim.held("right") is None and sim.held("left") is None
    assert sim.grasp("right", "ball")
    assert sim.held("right") == "ball"
    assert sim.grasp("right", "ball")  # already held
    assert not sim.grasp("right", "far_ball")  # that hand is full


def test_the_held_ball_follows_the_hand_and_falls_when_released(robot, ball_at_hand):
    sim = ball_at_hand
    sim.reset()
    assert sim.grasp("right", "ball")
    q = robot.half_sitting()
    palm_to_ball = sim.object_state("ball").position - sim.data.site("right_palm").xpos
    z0 = sim.object_state("ball").position[2]
    q[robot.q_index("R_SHOULDER_P")] = -0.9  # raise the arm forward
    for _ in range(200):  # 1 s
        assert not sim.step(q).fallen
    ball = sim.object_state("ball").position
    palm = sim.data.site("right_palm").xpos
    assert ball[2] > z0 + 0.1  # lifted with the arm
    R_palm = sim.data.site("right_palm").xmat.reshape(3, 3)
    R_palm0 = robot.frame_placement("right_palm", robot.half_sitting()).rotation
    np.testing.assert_allclose(R_palm.T @ (ball - palm), R_palm0.T @ palm_to_ball, atol=0.01)
    assert sim.release("right") == "ball"
    assert sim.held("right") is None
    for _ in range(40):
        sim.step(q)
    assert sim.object_state("ball").position[2] < ball[2] - 0.1  # falling


def test_grasp_names_are_checked(ball_at_hand):
    with pytest.raises(UnknownChoice, match="unknown graspable object 'table'; valid: ball"):
        ball_at_hand.grasp("right", "table")
    with pytest.raises(UnknownChoice, match="unknown side 'middle'; valid: left, right"):
        ball_at_hand.grasp("middle", "ball")
