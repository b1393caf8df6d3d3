"""The search's turning steps (`SearchPattern.turning_steps`): inside the robot's step limits
from the foot each is taken from, whatever stance a drifted walk left, for every robot and
every turn (docs/reliability.md class 87)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from locoman.geometry import Footstep, stance_midpoint
from locoman.robots import load_description
from locoman.robots.robot import load_robot
from locoman.scenarios.ball import BallScenario
from locoman.scenarios.disturbances import MAX_DRIFT
from locoman.scenarios.recorder import Recorder
from locoman.scenarios.search_pattern import SearchPattern
from locoman.scenarios.settings import PlannerSettings
from locoman.scenarios.start import ready
from locoman.sweep.footsteps import check_footsteps
from locoman.walking import walk_footsteps

MARGIN = PlannerSettings().step_margin
ROBOTS = ("jvrc1", "talos", "g1")


class Standing:
    """The one part of a `PatternGenerator` the turn reads: its current two footprints."""

    def __init__(self, left: Footstep, right: Footstep):
        self.footprints = (left, right)


def _off_limits(feet, steps, description, limits) -> list:
    """The steps (dx, dy, dyaw) [m, m, rad] of ``steps``, walked from the stance ``feet`` (two
    footprints, the one landed last second), outside ``limits`` from the other foot's latest
    footprint (the sweep's check)."""
    record = [{"side": f.side, "x": f.x, "y": f.y, "yaw": f.yaw} for f in (*feet, *steps)]
    shrunk = replace(description, step_limits=limits)
    return [v["step"] for v in check_footsteps(record, shrunk, BallScenario())["step_violations"]]


def test_the_search_turn_from_the_runs_drifted_stance_is_inside_the_limits():
    # the MuJoCo ball sweep seed 138, run 7: the search again after the reach, from the grasp
    # stance whose last step had landed 2 cm wider than commanded (drift 0.047): the feet as
    # the controller held them, 0.335 m apart across their heading, dy's limit 0.32; the turn
    # kept that spacing and its steps 9 to 23 alternated (0, -0.3351, 0) and (-0.064, 0.3223,
    # 0.393)
    right = Footstep("right", -0.02580085754014455, 0.7532606131626445, 2.547492884744163)
    left = Footstep("left", -0.16669675162163386, 0.44472698919705234, 2.5682608703597105)
    description = load_description("jvrc1")
    limits = description.step_limits.shrunk(*MARGIN)
    pattern = SearchPattern()
    steps = pattern.turning_steps(Standing(left, right), limits)
    # the left foot had landed last: the turn's first step, the left foot's, is from the right
    assert _off_limits((right, left), steps, description, limits) == []
    end = {s.side: s for s in steps}
    heading = stance_midpoint(end["left"].pose, end["right"].pose)[2]
    start = stance_midpoint(left.pose, right.pose)[2]
    assert math.remainder(heading - start - pattern.turn, math.tau) == pytest.approx(0, abs=1e-9)


@pytest.mark.parametrize("robot", ROBOTS)
def test_turning_steps_from_drifted_stances_are_inside_each_robots_limits(robot):
    """Stances all around (the start yaw), their feet apart anywhere in dy's limits and a
    landing drift up to the envelope's on each foot, staggered; turns either way up to pi
    (the pattern's, and the facing turn toward a target seen behind), in pairs of any
    ``turn_step`` within dyaw's limit."""
    description = load_description(robot)
    raw = description.step_limits
    limits = raw.shrunk(*MARGIN)
    rng = np.random.default_rng(87)
    for _ in range(300):
        yaw = rng.uniform(-math.pi, math.pi)
        spacing = rng.uniform(*raw.dy)
        c, s = math.cos(yaw), math.sin(yaw)
        centre = rng.uniform(-2.0, 2.0, 2)
        stagger = rng.uniform(raw.dx[0], raw.dx[1]) / 2.0
        feet = {}
        for side, sign in (("left", 1.0), ("right", -1.0)):
            along, across = sign * stagger, sign * spacing / 2.0
            error = rng.uniform(-MAX_DRIFT, MAX_DRIFT, 3)
            x = centre[0] + c * along - s * across + error[0]
            y = centre[1] + s * along + c * across + error[1]
            feet[side] = Footstep(side, x, y, yaw + error[2])
        pattern = SearchPattern(turn_step=rng.uniform(0.1, raw.dyaw[1] - MARGIN[1]))
        turn = rng.uniform(-math.pi, math.pi)
        steps = pattern.turning_steps(Standing(feet["left"], feet["right"]), limits, turn)
        stance = (feet["left"], feet["right"])
        assert _off_limits(stance, steps, description, limits) == [], (yaw, spacing, turn)
        end = {**feet, **{step.side: step for step in steps}}
        heading = stance_midpoint(end["left"].pose, end["right"].pose)[2]
        start = stance_midpoint(feet["left"].pose, feet["right"].pose)[2]
        assert abs(math.remainder(heading - start - turn, math.tau)) < 1e-9  # turned by turn


@pytest.mark.parametrize("robot", ROBOTS)
@pytest.mark.parametrize("turn", [math.pi, -math.pi, 1.7, -2.2])
def test_a_turn_from_the_standing_stance_is_the_regular_turn(robot, turn):
    """A stance inside the range (each robot's standing one) is turned as it stands: the
    regular turn of `walk_footsteps`, to the bit."""
    r = load_robot(robot)
    q = ready(r, r.description.walking.com_height)
    left, right = (Recorder(r).sole_pose(q, side) for side in ("left", "right"))
    limits = r.description.step_limits.shrunk(*MARGIN)
    pattern = SearchPattern()
    pairs = math.ceil(abs(turn) / pattern.turn_step)
    regular = walk_footsteps(left, right, 2 * pairs, dyaw=turn / pairs / 2.0)
    assert pattern.turning_steps(Standing(left, right), limits, turn) == regular
