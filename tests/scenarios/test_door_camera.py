"""The door with camera perception: the handle's green bar found at the start on the kinematic
simulator's synthetic images, and the whole run in MuJoCo (slow): the door pulled open, the
handle measured through the approach within its bound, and hidden by the hand at the grasp."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.robots import Robot
from locoman.scenarios import DoorScenario, RunResult, make_simulator, run_scenario
from locoman.scenarios.door import SUCCESS_ANGLE
from locoman.scenarios.perceive import Perception

APPROACH_ERROR = 0.03
"""[m] bound on every estimate of the handle's reference point in the run: the largest raw
measurement of 6 MuJoCo runs (default door, placements 0-4) was 2.8 cm off, a 0.2 px disparity
error at 1.6 m as the gaze swings onto the handle at the first steps; the median 3-4 mm."""


def test_the_kinematic_simulator_shows_the_handle_to_the_cameras():
    scenario = DoorScenario()
    sim = make_simulator("kinematic", Robot(), scenario)
    sim.reset(sim.robot.half_sitting())
    perception = Perception(
        "camera", sim, scenario.target_object, target=scenario.camera_target(), radius=0.1
    )
    estimate = perception.update(0.0)
    assert estimate is not None and estimate.found and estimate.error < 0.01
    assert perception.updates[0].in_view  # the handle (not the hinge's foot) in both images


@pytest.fixture(scope="module")
def door_run() -> RunResult:
    return run_scenario("door", sim="mujoco", perception="camera")


@pytest.mark.slow
def test_the_door_is_pulled_open_with_camera_perception(door_run):
    assert door_run.success, door_run.reason
    assert not door_run.fell and door_run.grasped
    assert door_run.measured["door_angle_deg"] >= SUCCESS_ANGLE


@pytest.mark.slow
def test_the_handle_is_measured_through_the_approach(door_run):
    updates = door_run.perception_updates
    assert all(u.in_view for u in updates)  # the gaze on the handle keeps it in both images
    measured = [u.estimate for u in updates if u.estimate.found]
    assert len(measured) >= 0.6 * len(updates)
    errors = [e.error for e in measured]
    assert max(errors) < APPROACH_ERROR and np.median(errors) < 0.01
    # at the end the hand covers the handle: occluded, not measured
    assert not updates[-1].estimate.found
