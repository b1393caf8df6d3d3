"""The pull's feet keep off the leaf while they stand (`walk_opening`, class 42): from the
staggered grasp stance of the door's MuJoCo sweep seed 91 run 12, the right foot 0.29 m ahead
of the left and 3 cm from the leaf, the first segment opens the door its 15 degrees."""

import math

import numpy as np
import pytest

from locoman.geometry import Footstep
from locoman.robots import Robot
from locoman.scenarios.door import OPEN_STEP, DoorScenario
from locoman.scenarios.phases.leaf_clearance import Opening, contact_feet, walk_opening
from locoman.scenarios.phases.pull import MAX_STEP, stance_steps
from locoman.scenarios.settings import PlannerSettings, RunSettings
from locoman.walking import PatternGenerator

ROBOT = Robot()
SETTINGS = RunSettings().for_robot(ROBOT).control
SOLE = ROBOT.description.sole
LIMITS = ROBOT.description.step_limits.shrunk(*PlannerSettings.step_margin)
# `locoman sweep door --runs 40 --sim mujoco --perception camera --seed 91`, run 12 (placement
# 172392528): the stance at the grasp (the executed footprints) and the leaf's angle then
DOOR = DoorScenario.randomized(172392528)
FEET = {
    "left": Footstep("left", 0.9803, 0.3180, -0.0215),
    "right": Footstep("right", 1.2677, 0.0994, 0.0417),
}
START = math.radians(1.7485)
AIM = START + math.radians(OPEN_STEP)


def _generator(steps: tuple[Footstep, ...]) -> PatternGenerator:
    return PatternGenerator(
        FEET["left"], FEET["right"], zc=SETTINGS.zc, steps=steps, timing=SETTINGS.timing
    )


def _segment() -> tuple[tuple[Footstep, ...], Opening]:
    midpoint = (FEET["left"].position + FEET["right"].position) / 2.0
    offset = midpoint - DOOR.door.handle(START)[:2]
    steps = stance_steps(FEET, DOOR.door.handle(AIM)[:2] + offset, MAX_STEP, LIMITS)
    return steps, walk_opening(_generator(steps), steps, (START, AIM), DOOR.obstacles, SOLE)


def _clearance(foot: Footstep, angle: float) -> float:
    pose = np.array([foot.pose])
    return min(float(o.clearances(pose, SOLE)[0][0]) for o in DOOR.obstacles(angle))


def _worst_overlap(steps: tuple[Footstep, ...], angles: np.ndarray) -> float:
    """[m] how far a foot on the ground gets nearer the leaf than allowed, over every sample of
    the walk with the leaf at ``angles`` (a foot standing at the start within the leaf's
    clearance: nearer than it was; any other: onto the grown leaf); 0 when none does."""
    stretch = _generator(steps).advance(_generator(steps).phases[-1].end)
    assert angles.shape == stretch.phase.shape
    initial = {f: _clearance(f, START) for f in (FEET["left"], FEET["right"])}
    worst = 0.0
    for k in range(0, angles.size, 5):
        for foot in contact_feet(stretch.phases[int(stretch.phase[k])]):
            floor = min(0.0, initial.get(foot, 0.0))
            worst = max(worst, floor - _clearance(foot, float(angles[k])))
    return worst


def test_the_first_segment_from_a_staggered_stance_opens_the_door_its_15_degrees():
    steps, opening = _segment()
    assert opening.clear
    assert opening.reached == pytest.approx(AIM)
    assert np.all(np.diff(opening.angles) >= -1e-12)  # the leaf does not close again
    assert _worst_overlap(steps, opening.angles) <= 1e-9


def test_a_leaf_that_followed_the_walk_alone_would_hit_the_front_foot():
    """The negative control: with the hand on the walk's progress alone (before class 42), the
    leaf comes at the right foot standing 3 cm from it before its step lifts off."""
    steps, opening = _segment()
    stretch = _generator(steps).advance(_generator(steps).phases[-1].end)
    c0 = stretch.com[0, :2]
    way = (steps[-1].position + steps[-2].position) / 2.0 - c0
    share = np.clip((stretch.com[:, :2] - c0) @ way / (way @ way), 0.0, 1.0)
    assert _worst_overlap(steps, START + share * (AIM - START)) > 0.005
    assert np.any(opening.angles < START + share * (AIM - START) - math.radians(1.0))


RUN_12 = dict(
    placement=172392528,
    seed=101402510,
    drift=0.0458,
    start_yaw=-1.0335,
    light=(0.9465, 50.9226, 86.3917),
)
RUN_12_MS = (26.4559, 32.5329, 34.8839, 15.3449, 19.8301, 20.0282)
"""The replans' compute times [ms] the sweep recorded (`runs.jsonl` of seed 91, index 12)."""


@pytest.mark.slow
def test_run_12_replayed_in_the_kinematic_simulator_opens_the_door():
    """The kinematic replay of run 12 (its replan times): before class 42 the steps of the
    30.5-45.5 deg segment were refused ("a foot on the leaf": the first step of a walk to the
    right, 4.5 cm into the grown leaf at 45.5 deg, which it only sees until 37 deg)."""
    from dataclasses import replace

    from locoman.scenarios import ReplanSettings, run_scenario

    replanning = ReplanSettings(slowdown=6.6278, compute_ms=RUN_12_MS)
    settings = replace(RunSettings(), replanning=replanning)
    result = run_scenario("door", sim="kinematic", perception="camera", settings=settings, **RUN_12)
    assert not result.fell, result.reason
    assert result.success, result.reason
    assert result.measured["door_angle_deg"] >= 45.0


def test_a_stance_clear_of_the_leaf_opens_it_with_the_walk_as_before():
    """Side by side, 0.5 m before the default door's plane: no foot holds the leaf back, the
    hand follows the walk's progress alone (the pull before class 42)."""
    door = DoorScenario()
    feet = {"left": Footstep("left", 1.0, 0.09, 0.0), "right": Footstep("right", 1.0, -0.09, 0.0)}
    start, aim = 0.0, math.radians(OPEN_STEP)
    offset = np.array([1.0, 0.0]) - door.door.handle(start)[:2]
    steps = stance_steps(feet, door.door.handle(aim)[:2] + offset, MAX_STEP, LIMITS)

    def generator() -> PatternGenerator:
        return PatternGenerator(
            feet["left"], feet["right"], zc=SETTINGS.zc, steps=steps, timing=SETTINGS.timing
        )

    opening = walk_opening(generator(), steps, (start, aim), door.obstacles, SOLE)
    stretch = generator().advance(generator().phases[-1].end)
    c0 = stretch.com[0, :2]
    way = (steps[-1].position + steps[-2].position) / 2.0 - c0
    share = np.clip((stretch.com[:, :2] - c0) @ way / (way @ way), 0.0, 1.0)
    assert opening.clear and opening.reached == aim
    np.testing.assert_allclose(opening.angles, start + share * (aim - start), atol=1e-12)
