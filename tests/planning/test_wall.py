"""The wall scenario in the planning layer: the plain optimizer stalls in front of the wall,
the grid-path initial guess walks around it, and the frozen replanner corrects the footsteps
once the target is seen."""

from itertools import pairwise

import numpy as np
import pytest
from independent_check import check_plan

from locoman.errors import InvalidInput
from locoman.planning import FootstepPlanner, Replanner
from locoman.planning.grid_path import grid_path
from locoman.robots import Robot
from locoman.scenarios.settings import RunSettings
from locoman.scenarios.start import ready, turned
from locoman.scenarios.wall import BODY_CLEARANCE, RANDOM, WallScenario
from locoman.sim.objects import ObjectState
from locoman.tasks import PolygonObstacle
from locoman.tasks.obstacle_clearance import STANCE_CLEARANCE, STANCE_HALF_WIDTH

EYE_HEIGHT = 1.5  # [m], about JVRC-1's head camera
TOO_MANY_STEPS = "more than 2 above the fewest"  # that bound ignores obstacles: a detour


def grasp(scenario):
    state = ObjectState("ball", scenario.center, np.eye(3), np.zeros(3))
    return scenario.grasp_point(state)


def poses(footsteps):
    return np.array([[f.x, f.y, f.yaw] for f in footsteps])


def wall_base(scenario):
    (base,) = scenario.obstacles(grow=0.0)
    return base


def crossings(footsteps, base):
    """Pairs (i, j) of footprints whose centre segment passes through the wall's base: a swing
    (footprint j - 2 to j) or a stance (j - 1, j) straddling the wall."""
    p = poses(footsteps)[:, :2]
    t = np.linspace(0.0, 1.0, 200)[:, None]
    return [
        (i, j)
        for j in range(2, len(p))
        for i in (j - 2, j - 1)
        if np.any(base.signed_distance(p[i] + t * (p[j] - p[i])) < 0)
    ]


def sound_detour(plan, scenario, target, planner):
    """Failures of a plan around the wall (empty when sound): the independent check (the step
    count aside), footprints off the grown wall, the midpoint of each pair of consecutive
    footprints with a planned one (the pelvis's path) and the points `STANCE_HALF_WIDTH` to
    either side of it across the pair's mean yaw (the shoulders) a stance clearance further
    off, no swing or stance across the wall."""
    fails = [f for f in check_plan(plan.to_dict(), target) if TOO_MANY_STEPS not in f]
    base = wall_base(scenario)
    p = poses(plan.footsteps)
    for j, pose in enumerate(p):
        gap = base.clearance(pose, planner.sole)[0]
        if gap < BODY_CLEARANCE + planner.obstacle_margin - 1e-4:
            fails.append(f"footprint {j} is {gap:.3f} m from the wall")
    body = BODY_CLEARANCE + STANCE_CLEARANCE + planner.obstacle_margin
    mid = (p[1:-1] + p[2:]) / 2
    across = STANCE_HALF_WIDTH * np.stack([-np.sin(mid[:, 2]), np.cos(mid[:, 2])], axis=1)
    sides = {"midpoint": mid[:, :2], "left": mid[:, :2] + across, "right": mid[:, :2] - across}
    for name, points in sides.items():
        for j, d in enumerate(base.signed_distance(points), start=1):
            if d < body - 1e-4:
                fails.append(f"the {name} of footprints {j}, {j + 1} is {d:.3f} m from the wall")
    return fails + [
        f"footprints {i}, {j} straddle the wall" for i, j in crossings(plan.footsteps, base)
    ]


@pytest.fixture(scope="module")
def robot():
    return Robot()


@pytest.fixture(scope="module")
def planner(robot):
    return FootstepPlanner(robot)


@pytest.fixture(scope="module")
def scenario():
    return WallScenario()


def test_geometry_of_the_default_scene(scenario):
    wall, ball = scenario.wall, scenario.center
    assert scenario.name == "wall" and [o.name for o in scenario.objects()] == ["ball", "wall"]
    np.testing.assert_allclose(ball, [2.0, 0.0, 0.10])
    np.testing.assert_allclose(grasp(scenario), [2.0, 0.0, 0.20])
    base = wall_base(scenario)
    xs, ys = base.vertices[:, 0], base.vertices[:, 1]
    np.testing.assert_allclose([xs.min(), xs.max()], [1.0 - 0.075, 1.0 + 0.075])
    np.testing.assert_allclose([ys.min(), ys.max()], [-1.0, 1.0])
    (grown,) = scenario.obstacles()
    np.testing.assert_allclose(
        np.ptp(grown.vertices, axis=0), np.array([0.15, 2.0]) + 2 * BODY_CLEARANCE
    )
    assert wall.height == 1.2
    # the ball is 1 m behind the wall: hidden from the start, seen from beside the wall's end
    assert scenario.hides([0.0, 0.0, EYE_HEIGHT], grasp(scenario))
    assert not scenario.hides([1.0, -1.3, EYE_HEIGHT], grasp(scenario))
    assert not scenario.hides([0.0, 0.0, EYE_HEIGHT], [0.5, 0.0, 0.0])  # in front of it


@pytest.mark.parametrize(
    ("bad", "match"),
    [
        ({"wall_distance": 0.5}, "wall_distance"),
        ({"wall_thickness": 0.3}, "wall_thickness"),
        ({"wall_length": 0.2}, "wall_length"),
        ({"wall_height": 0.5}, "wall_height"),
        ({"wall_offset": float("nan")}, "wall_offset"),
        ({"center": (4.0, 0.0, 0.1)}, r"\(--target\) X, .* must be in \[1.675, 2.575\] m, got 4"),
        ({"center": (1.5, 0.0, 0.1)}, r"\(--target\) X, .* must be in \[1.675, 2.575\] m, got 1.5"),
        ({"center": (2.0, -2.0, 0.1)}, r"\(--target\) Y must be in \[-0.6, 0.6\] m, got -2"),
        ({"center": (2.0, 0.0, 0.05)}, "below its radius"),
    ],
)
def test_out_of_range_raises(bad, match):
    with pytest.raises(InvalidInput, match=match):
        WallScenario(**bad)


def test_randomized_is_seeded_and_within_its_ranges():
    a, b = WallScenario.randomized(3), WallScenario.randomized(3)
    np.testing.assert_array_equal(a.center, b.center)
    assert a.wall == b.wall
    assert not np.allclose(a.center, WallScenario.randomized(4).center)
    for seed in range(20):
        s = WallScenario.randomized(seed)
        far_face = s.wall.position[0] + s.wall.thickness / 2
        assert RANDOM["behind"][0] <= s.center[0] - far_face <= RANDOM["behind"][1]
        assert RANDOM["ball_y"][0] <= s.center[1] <= RANDOM["ball_y"][1]
        assert RANDOM["wall_offset"][0] <= s.wall.position[1] <= RANDOM["wall_offset"][1]
        # the first guess lies in the middle of the ranges, the ball within them: they differ
        # by at most half of each range
        half = [np.ptp(RANDOM["behind"]) / 2, np.ptp(RANDOM["ball_y"]) / 2, 0.0]
        assert np.all(np.abs(s.first_guess() - grasp(s)) <= np.array(half) + 1e-12)


def test_grid_path_rounds_an_end_of_the_wall(planner, scenario):
    (grown,) = scenario.obstacles()
    clearance = planner.approach.clearance
    goal = np.array([1.5, 0.0])
    path = grid_path(np.zeros(2), goal, [grown], clearance=clearance)
    assert path is not None
    np.testing.assert_allclose(path[[0, -1]], [[0.0, 0.0], goal])
    t = np.linspace(0.0, 1.0, 50)[:, None]
    samples = np.vstack([a + t * (b - a) for a, b in pairwise(path)])
    assert grown.signed_distance(samples).min() > clearance - 0.05  # within a cell
    assert np.abs(path[:, 1]).max() > scenario.wall.length / 2 + BODY_CLEARANCE  # beyond an end


def test_optimizer_alone_stalls_in_front_of_the_wall(robot, scenario):
    """Zero links (the paper's Algorithm 1 alone): the chain grows toward the target and is
    stopped by the wall's clearance; adding steps stops helping."""
    plain = FootstepPlanner(robot, initial_guess="none")
    target = grasp(scenario)
    (grown,) = scenario.obstacles()
    plan = plain.plan(target, obstacles=[grown])
    assert plan.status == "unreachable" and "adding steps stopped helping" in plan.reason
    stalled = plan.history[-1]  # the chain of the last iteration
    near_face = grown.vertices[:, 0].min()
    reach = np.hypot(plain.sole.length, plain.sole.width) / 2
    assert np.all(stalled[:, 0] + reach < near_face)  # every footprint in front of the wall
    gaps = [grown.clearance(p, plain.sole)[0] for p in stalled]
    assert min(gaps) < plain.obstacle_margin + 0.1  # the foremost presses against it
    assert np.min(np.linalg.norm(stalled[:, :2] - target[:2], axis=1)) > 1.0  # far from it


def test_straight_walking_guess_stays_stuck_in_the_wall(robot, scenario):
    """Footsteps walked straight at the target, through the wall: the clearance rows push the
    footprints out of the wall but no iterate gets every one of them free."""
    straight = FootstepPlanner(robot, initial_guess="straight")
    plan = straight.plan(grasp(scenario), obstacles=scenario.obstacles())
    assert plan.status == "unreachable" and "obstacle margin" in plan.reason
    (grown,) = scenario.obstacles()
    stuck = plan.history[-1]
    assert min(grown.clearance(p, straight.sole)[0] for p in stuck) < 0  # one still inside


def test_the_bare_base_lets_the_plan_step_over_the_wall(planner, scenario):
    """Why the planner's obstacle is grown: the footprint clearance alone (the base as a low
    obstacle) keeps the soles off the base, but a step is longer than the wall is thick."""
    low = [PolygonObstacle(wall_base(scenario).vertices)]
    plan = planner.plan(grasp(scenario), obstacles=low)
    assert plan.reached, plan.reason
    assert all(low[0].clearance(p, planner.sole)[0] >= 0.02 - 1e-4 for p in poses(plan.footsteps))
    assert crossings(plan.footsteps, low[0])


def test_path_guess_walks_around_the_wall(planner, scenario):
    target = grasp(scenario)
    plan = planner.plan(target, obstacles=scenario.obstacles())
    assert plan.reached, plan.reason
    assert sound_detour(plan, scenario, target, planner) == []
    # it went around an end of the wall: some footprint lies beyond it sideways
    wall = scenario.wall
    assert np.max(np.abs(poses(plan.footsteps)[:, 1] - wall.position[1])) > wall.length / 2


@pytest.mark.parametrize("seed", range(5))
def test_randomized_placements_are_planned_around_the_wall(planner, seed):
    scenario = WallScenario.randomized(seed)
    target = grasp(scenario)
    plan = planner.plan(target, obstacles=scenario.obstacles())
    assert plan.reached, plan.reason
    assert sound_detour(plan, scenario, target, planner) == []


@pytest.mark.parametrize(
    ("placement", "start_yaw"), [(1849537740, -0.3735), (571422058, -0.348), (812781051, 0.368)]
)
def test_a_turned_start_keeps_the_shoulders_off_the_wall(robot, planner, placement, start_yaw):
    """Class 28 (docs/reliability.md): from a turned start the path passes the wall's end
    side-on; the stance midpoints alone kept 0.47 m off the wall and a wrist, swinging 0.40 m
    sideways of the pelvis, struck it in MuJoCo (runs 3, 6 and 10 of the MuJoCo wall sweep,
    seed 81). Every stance's side points now keep that clearance too."""
    scenario = WallScenario.randomized(placement)
    q = turned(ready(robot, RunSettings().for_robot(robot).control.zc), start_yaw)
    target = scenario.first_guess()
    plan = planner.plan(target, obstacles=scenario.obstacles(), q_start=q)
    assert plan.reached, plan.reason
    assert sound_detour(plan, scenario, target, planner) == []


@pytest.mark.parametrize("seed", range(5))
def test_frozen_replanner_corrects_the_path_plan_once_the_ball_is_seen(planner, seed):
    """The paper's workflow: footsteps around the wall toward the first guess of the hidden
    ball; the robot walks them as planned until its eye sees past the wall's end; a frozen
    replan then reaches the ball where it is."""
    scenario = WallScenario.randomized(seed)
    true = grasp(scenario)
    first = planner.plan(scenario.first_guess(), obstacles=scenario.obstacles())
    assert first.reached, first.reason
    replanner = Replanner(planner, first, strategy="frozen")
    landed = 0
    while True:
        fs = replanner.plan.footsteps
        eye = np.append(np.mean(poses(fs[:2])[:, :2], axis=0), EYE_HEIGHT)
        if not scenario.hides(eye, true):
            break
        assert len(fs) > 2, "the walk ended with the ball still hidden"
        replanner.on_step_landed(fs[2].side, poses(fs[2:3])[0])
        landed += 1
    assert landed > 0
    replanner.set_target(true)
    result = replanner.replan()
    assert result.status == "reached", result.reason
    np.testing.assert_array_equal(result.plan.target, true)
    assert sound_detour(result.plan, scenario, true, planner) == []
    print(f"seed {seed}: frozen replan after {landed} steps, {result.ms:.1f} ms")
