"""Tasks at known points: zero error at their target, limits and bounds, messages, reprs."""

import numpy as np
import pytest

from locoman.errors import InvalidInput, UnknownChoice
from locoman.planning.augmented import AugmentedRobot
from locoman.planning.chain import FootstepChain
from locoman.tasks import (
    ComPolygonTask,
    DiscObstacle,
    FootprintSeparationTask,
    GazeTask,
    HandTask,
    JointLimitsTask,
    NominalStepTask,
    ObstacleClearanceTask,
    PolygonObstacle,
    PostureTask,
    SelfCollisionTask,
    SoleTask,
    StepLimitsTask,
)


@pytest.fixture(scope="module")
def standing(robot):
    """Half-sitting on its own feet, 0 links."""
    chain = FootstepChain(
        support=np.array([0.0, 0.096, 0.0]), other=np.array([0.0, -0.096, 0.0]), support_side="left"
    )
    aug = AugmentedRobot(robot, chain)
    return aug, aug.state(robot.half_sitting(), np.zeros(0))


@pytest.fixture(scope="module")
def collision(robot):
    return SelfCollisionTask(robot)


def test_zero_error_at_the_target(robot, standing):
    _, state = standing
    for side in ("left", "right"):
        np.testing.assert_allclose(SoleTask(robot, side).error(state), 0.0, atol=1e-9)
        palm = state.placement(robot.frame_id(robot.palm_frame(side))).translation
        np.testing.assert_allclose(HandTask(robot, side, target=palm).error(state), 0.0, atol=1e-12)
    np.testing.assert_allclose(PostureTask(robot).error(state), 0.0, atol=1e-12)
    gaze = state.placement(robot.frame_id("gaze"))
    ahead = gaze.translation + gaze.rotation[:, 2]  # on the optical axis
    np.testing.assert_allclose(GazeTask(robot, target=ahead).error(state), 0.0, atol=1e-12)


def test_com_margin_of_half_sitting(robot, standing):
    _, state = standing
    task = ComPolygonTask(robot.description.sole, margin=0.02)
    # the CoM projects 2 cm behind the sole centres, between the feet: the back edge is nearest
    assert task.com_margin(state) == pytest.approx(0.126 - 0.0205, abs=2e-3)
    rows = task.linearize(state)
    assert np.all(rows.lower <= 0) and np.all(rows.upper == np.inf)  # satisfied: dx = 0 is feasible


def test_bound_tasks_give_the_step_bounds(robot, standing):
    aug, _ = standing
    links = np.array([0.25, -0.2, -0.3, 0.1, 0.2, 0.4])  # right then left footprint
    state = aug.state(robot.half_sitting(), links)
    idx, lb, ub = StepLimitsTask(robot.description.step_limits).step_bounds(state)
    np.testing.assert_array_equal(idx, np.arange(robot.nv, robot.nv + 6))
    np.testing.assert_allclose(lb + links, [-0.2, -0.32, -0.45, -0.2, 0.17, -0.1])
    np.testing.assert_allclose(ub + links, [0.3, -0.17, 0.1, 0.3, 0.32, 0.45])
    idx, lb, ub = JointLimitsTask(robot).step_bounds(state)
    assert idx[0] == 6 and np.all(lb <= 0) and np.all(ub >= 0)


def test_separation_detects_crossing_feet(robot, standing):
    aug, _ = standing
    task = FootprintSeparationTask(robot.description.sole, gap=0.01)
    apart = task.error(aug.state(robot.half_sitting(), np.array([0.0, -0.192, 0.0])))
    np.testing.assert_allclose(apart, 0.192 - 0.10)
    turned = task.error(aug.state(robot.half_sitting(), np.array([0.1, -0.17, -0.45])))
    assert turned.min() < 0.01  # the heel swings into the other foot: not only a lateral bound


def test_self_collision_is_clear_at_half_sitting_and_sees_a_hand_in_the_chest(
    robot, collision, numeric_jacobian
):
    q = robot.half_sitting()
    chain = FootstepChain(
        support=np.array([0.0, 0.096, 0.0]), other=np.array([0.0, -0.096, 0.0]), support_side="left"
    )
    aug = AugmentedRobot(robot, chain)
    d = collision.distances(aug.state(q, np.zeros(0)))
    assert min(d.values()) > collision.minimum
    names = {n for pair in d for n in pair}
    assert {"R_KNEE", "L_KNEE", "WAIST_R", "R_ELBOW_P"} <= names
    for joint, angle in (("R_SHOULDER_P", -0.5), ("R_SHOULDER_Y", 1.5), ("R_ELBOW_P", -2.2)):
        q[robot.q_index(joint)] = angle  # the right hand folded into the chest
    inside = collision.distances(aug.state(q, np.zeros(0)))
    assert inside[("WAIST_R", "R_WRIST_Y")] < -0.05
    # interpenetration (EPA): the row still matches finite differences (the other rows of this
    # symmetric posture have parallel faces, where the distance has a kink)
    wide = SelfCollisionTask(robot, activation=10.0)
    names = wide.body_names
    row = [(names[a], names[b]) for a, b in wide.active_pairs()].index(("WAIST_R", "R_WRIST_Y"))
    J = wide.jacobian(aug.state(q, np.zeros(0)))[row]
    J_fd = numeric_jacobian(wide, aug, q, np.zeros(0))[row]
    np.testing.assert_allclose(J, J_fd, atol=2e-5, rtol=1e-4)


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (
            lambda r: ComPolygonTask(r.description.sole, margin=-0.01),
            "CoM margin must be a non-negative",
        ),
        (
            lambda r: FootprintSeparationTask(r.description.sole, gap=float("nan")),
            "footprint gap must be",
        ),
        (lambda r: NominalStepTask(width=0.0), "nominal step width must be a positive number"),
        (
            lambda r: HandTask(r, "right", target=np.array([0.0, np.nan, 1.0])),
            "hand target must be 3 finite",
        ),
        (
            lambda r: HandTask(r, "right", target=np.zeros(3), orientation=np.eye(3) * 2),
            "3x3 rotation",
        ),
        (lambda r: GazeTask(r, target=np.zeros(2)), "gaze target must be 3 finite numbers"),
        (
            lambda r: PostureTask(r, reference=np.zeros(3)),
            "posture reference must be 39 finite numbers",
        ),
        (lambda r: SoleTask(r, "left", ground_height=np.inf), "ground height must be a finite"),
        (lambda r: StepLimitsTask(r.description.step_limits).set_target((1, 2)), "StepLimits"),
    ],
)
def test_set_target_validates_with_one_line(robot, make, message):
    with pytest.raises(InvalidInput, match=message) as info:
        make(robot)
    assert "\n" not in str(info.value)


def test_unknown_side_lists_the_valid_ones(robot):
    with pytest.raises(UnknownChoice, match="unknown side 'up'; valid: left, right"):
        SoleTask(robot, "up")


def test_reprs_say_what_the_task_aims_at(robot, collision):
    assert repr(
        HandTask(robot, "right", target=np.array([1.0, 0.0, 0.5]), orientation="palm_down")
    ) == ("HandTask('hand', equality, right palm -> [1.0, 0.0, 0.5], palm down)")
    assert repr(ComPolygonTask(robot.description.sole)) == (
        "ComPolygonTask('com_polygon', inequality, CoM margin=0.020 m)"
    )
    assert repr(collision).startswith("SelfCollisionTask('self_collision', inequality, ")
    assert "pairs of 23 bodies" in repr(collision)
    assert repr(StepLimitsTask(robot.description.step_limits)).startswith(
        "StepLimitsTask('step_limits', inequality, left step"
    )


def test_tall_obstacles_add_the_stance_midpoints_and_keep_the_footprint_rows(robot):
    """The rows of a tall obstacle: those of the same low obstacle, then the clearance of each
    pair's midpoint and of its two side points (0.15 m across the pair's yaw), from footprints
    the chain puts where the links say."""
    chain = FootstepChain(
        support=np.array([0.0, 0.096, 0.0]), other=np.array([0.0, -0.096, 0.0]), support_side="left"
    )
    aug = AugmentedRobot(robot, chain)
    links = np.array([0.2, -0.19, 0.0, 0.2, 0.19, 0.0])  # right 0.2 m ahead, then left 0.4 m
    state = aug.state(robot.half_sitting(), links)
    box = np.array([[0.5, -1.0], [0.7, -1.0], [0.7, 1.0], [0.5, 1.0]])
    sole = robot.description.sole
    low = ObstacleClearanceTask(sole, obstacles=[PolygonObstacle(box)]).error(state)
    tall = ObstacleClearanceTask(sole, obstacles=[PolygonObstacle(box, tall=True)], stance=0.2)
    f = tall.error(state)
    np.testing.assert_allclose(f[:2], low)
    # pairs (right at start, right at x=0.2) and (right at 0.2, left at 0.4): x = 0.1 and 0.3
    # (the side points are as far from the long box as the midpoints)
    np.testing.assert_allclose(f[2:], np.repeat([0.5 - 0.1 - 0.2, 0.5 - 0.3 - 0.2], 3), atol=1e-9)
    assert "1 tall" in repr(tall)
    # a post to the left: the left side point (y + 0.15) is nearer, the right one farther
    post = DiscObstacle(0.1, 0.5, 0.05, tall=True)
    f = ObstacleClearanceTask(sole, obstacles=[post], stance=0.2).error(state)
    mids, left = np.array([[0.1, 0.001], [0.3, 0.001]]), np.array([0.0, 0.15])
    points = np.stack([mids, mids + left, mids - left], axis=1).reshape(-1, 2)
    expected = np.hypot(points[:, 0] - 0.1, points[:, 1] - 0.5) - 0.05 - 0.2
    np.testing.assert_allclose(f[2:], expected, atol=1e-9)
    with pytest.raises(InvalidInput, match="stance half width must be a number >= 0 m"):
        ObstacleClearanceTask(sole, width=-0.1)
    with pytest.raises(InvalidInput, match="stance clearance must be a number >= 0 m"):
        ObstacleClearanceTask(sole, stance=-0.1)
