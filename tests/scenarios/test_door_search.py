"""The door's search (`DoorScenario.search_pattern`, class 43) looks at its handle's height, 0.6
rad apart: on the default floor points, 1.8 m away, a handle at 1.1 m from a start yaw of 1.5
rad is above the images' top edge at every gaze point, and bearings 1.2 rad apart leave a
handle 0.53 rad off the start heading outside every image (runs 11 and 38 of the door's
MuJoCo sweep seed 91 never saw their handles)."""

import itertools
import math

import numpy as np
import pytest

from locoman.errors import InvalidInput
from locoman.perception.camera import CameraModel
from locoman.perception.gaze import camera_poses, gaze_posture
from locoman.robots import Robot
from locoman.scenarios.door import HANDLE_SIZE, RANDOM, RANGES, DoorScenario
from locoman.scenarios.phases.search import MARGIN_PX
from locoman.scenarios.search_pattern import SearchPattern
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


YAWS = np.linspace(-DoorScenario.max_start_yaw, DoorScenario.max_start_yaw, 31)
CORNERS = list(itertools.product(RANDOM["x"], RANDOM["y"], RANGES["z"], YAWS))


def test_the_door_search_shows_the_handle_well_inside_the_images():
    """The handle at the door envelope's corners, from start yaws 0.1 rad apart, stays in both
    images with the gaze anywhere within its settle tolerance of one of the search's points."""
    pattern = DoorScenario.search_pattern
    assert pattern is not None
    margins = [_best_margin(pattern, (x, y, z), yaw) for x, y, z, yaw in CORNERS]
    assert min(margins) > SETTLED_PX + SHOWN_PX


@pytest.mark.parametrize(
    "pattern",
    [
        pytest.param(SearchPattern(), id="floor-points-1.2-rad-apart"),
        pytest.param(SearchPattern(height=1.0), id="at-the-height-1.2-rad-apart"),
    ],
)
def test_sparser_or_floor_searches_leave_the_handle_outside_the_images(pattern):
    """The negative controls: the default search (before class 43), and at the handle's height
    with its bearings 1.2 rad apart."""
    margins = [_best_margin(pattern, (x, y, z), yaw) for x, y, z, yaw in CORNERS]
    assert min(margins) < 0.0


def test_a_negative_search_height_is_refused():
    with pytest.raises(InvalidInput, match="search height"):
        SearchPattern(height=-0.5)
