"""The door's search looks at its handle's height (`DoorScenario.search_height`, class 43): on
the default floor points, 1.8 m away, a handle at 1.1 m from a start yaw of 1.5 rad is above
the images' top edge at every gaze point (run 11 of the door's MuJoCo sweep seed 91 never saw
its handle)."""

import itertools
import math

import numpy as np
import pytest

from locoman.errors import InvalidInput
from locoman.perception.camera import CameraModel
from locoman.perception.gaze import camera_poses, gaze_posture
from locoman.robots import Robot
from locoman.scenarios.door import HANDLE_SIZE, RANDOM, RANGES, DoorScenario
from locoman.scenarios.phases.search import MARGIN_PX, SearchPattern
from locoman.scenarios.settings import RunSettings
from locoman.scenarios.start import ready

ROBOT = Robot()
Q = ready(ROBOT, RunSettings().for_robot(ROBOT).control.zc)
CAMERA = CameraModel.from_description(ROBOT.description)
SETTLED_PX = CAMERA.fx * SearchPattern().settled
"""[px] how far off its gaze point the gaze counts as on it (`SearchPattern.settled`)."""
SHOWN_PX = CAMERA.fx * HANDLE_SIZE[1] / 1.2 + MARGIN_PX
"""[px] the largest handle's apparent size at 1.2 m, and the margin a shown target keeps."""


def _edge_margin(point: np.ndarray, gaze: np.ndarray) -> float:
    """[px] the least distance of ``point``'s image from the edges of both images with the neck
    turned to ``gaze`` (both (3,) in the frame of the robot standing at the origin facing x);
    negative: outside."""
    data = ROBOT.model.createData()
    margin = math.inf
    for pose in camera_poses(ROBOT, gaze_posture(ROBOT, gaze, Q), data):
        u, v = CAMERA.project(point[None], pose)[0]
        if not np.isfinite(u + v):
            return -math.inf
        margin = min(margin, u + 0.5, CAMERA.width - 0.5 - u, v + 0.5, CAMERA.height - 0.5 - v)
    return margin


def _best_margin(pattern: SearchPattern, center: tuple[float, float, float], yaw: float) -> float:
    """[px] the handle's largest edge margin over the pattern's gaze points, from a start yaw
    ``yaw`` [rad]."""
    handle = DoorScenario(center=center).door.handle_centre(0.0)
    c, s = math.cos(yaw), math.sin(yaw)
    local = np.array([c * handle[0] + s * handle[1], -s * handle[0] + c * handle[1], handle[2]])
    gazes = [
        np.array([d * math.cos(b), d * math.sin(b), pattern.height]) for b, d in pattern.points
    ]
    return max(_edge_margin(local, g) for g in gazes)


CORNERS = list(itertools.product(RANDOM["x"], RANDOM["y"], RANGES["z"], (-1.5, 1.5)))


@pytest.mark.parametrize("x, y, z, yaw", CORNERS)
def test_the_door_search_shows_the_handle_well_inside_the_images(x, y, z, yaw):
    pattern = SearchPattern(height=DoorScenario.search_height)
    """The handle at a corner of the envelope stays in both images with the gaze anywhere
    within its settle tolerance of one of the search's points."""
    assert _best_margin(pattern, (x, y, z), yaw) > SETTLED_PX + SHOWN_PX


def test_floor_points_leave_a_high_handle_outside_the_images():
    """The negative control: the same search on the floor (before class 43)."""
    margins = [_best_margin(SearchPattern(), (x, y, z), yaw) for x, y, z, yaw in CORNERS]
    assert min(margins) < 0.0


def test_a_negative_search_height_is_refused():
    with pytest.raises(InvalidInput, match="search height"):
        SearchPattern(height=-0.5)
