"""Pinhole model: intrinsics from the field of view, projection round trip, sphere centres."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from locoman.errors import ImageShapeError, InvalidInput
from locoman.perception import CameraModel, world_to_camera
from locoman.robots import load_description


def test_intrinsics_from_the_horizontal_field_of_view():
    cam = CameraModel()
    assert (cam.width, cam.height, cam.hfov) == (320, 240, 1.0)
    assert cam.fx == pytest.approx(160 / math.tan(0.5))
    assert cam.fy == cam.fx
    assert (cam.cx, cam.cy) == (159.5, 119.5)
    # the left and right image edges are hfov apart; the vertical fov follows from the aspect
    edges = cam.ray_camera(np.array([[-0.5, cam.cy], [cam.width - 0.5, cam.cy]]))
    assert math.acos(edges[0] @ edges[1]) == pytest.approx(1.0)
    assert cam.vfov == pytest.approx(2 * math.atan(0.75 * math.tan(0.5)))
    np.testing.assert_allclose(cam.K, [[cam.fx, 0, 159.5], [0, cam.fx, 119.5], [0, 0, 1]])
    double = CameraModel(width=640, height=480)
    assert double.fx == pytest.approx(2 * cam.fx)
    assert CameraModel.from_description(load_description("jvrc1"), width=640).hfov == 1.0


def test_projection_and_backprojection_round_trip():
    rng = np.random.default_rng(0)
    cam = CameraModel()
    T = pin.SE3(pin.rpy.rpyToMatrix(*rng.uniform(-1, 1, 3)), rng.uniform(-1, 1, 3))
    p_camera = np.column_stack([rng.uniform(-1, 1, (50, 2)), rng.uniform(0.3, 5, 50)])
    p_world = p_camera @ T.rotation.T + T.translation
    np.testing.assert_allclose(world_to_camera(p_world, T.homogeneous), p_camera, atol=1e-12)
    uv = cam.project(p_world, T)
    rays = cam.backproject(uv, T)
    along = p_world - T.translation
    np.testing.assert_allclose(
        rays, along / np.linalg.norm(along, axis=1, keepdims=True), atol=1e-12
    )
    depth = rng.uniform(0.1, 10, 50)
    np.testing.assert_allclose(cam.project(T.translation + depth[:, None] * rays, T), uv, atol=1e-9)


def test_points_behind_the_camera_do_not_project():
    cam = CameraModel()
    uv = cam.project_camera(np.array([[0.1, 0.0, -1.0], [0.0, 0.0, 0.0], [0.0, 0.0, 1.0]]))
    assert np.isnan(uv[:2]).all()
    assert cam.in_image(uv).tolist() == [False, False, True]
    assert not cam.in_image([320.0, 10.0])
    assert cam.in_image([319.4, 10.0])


def _silhouette(cam: CameraModel, centre: np.ndarray, radius: float, step: float):
    """Centroid and area [px] of the exact image of a sphere (camera frame), by fine sampling."""
    uv0 = cam.project_camera(centre)
    half = 1.3 * cam.fx * radius / (centre[2] - radius) + 2
    grid = np.arange(-half, half, step) + step / 2
    uu, vv = np.meshgrid(uv0[0] + grid, uv0[1] + grid)
    uv = np.column_stack([uu.ravel(), vv.ravel()])
    d = cam.ray_camera(uv)
    b = d @ centre
    hit = b * b - (centre @ centre - radius**2) >= 0
    return uv[hit].mean(axis=0), math.sqrt(hit.sum() * step * step / math.pi)


@pytest.mark.parametrize(("depth", "angle"), [(0.5, 0.3), (0.6, -0.35), (1.0, 0.4), (3.0, 0.3)])
def test_sphere_centre_undoes_the_perspective_stretch(depth, angle):
    cam = CameraModel()
    direction = np.array([math.sin(angle), 0.3 * math.sin(angle), math.cos(angle)])
    centre = depth * direction / np.linalg.norm(direction)
    centroid, radius = _silhouette(cam, centre, 0.10, step=0.1)
    truth = cam.project_camera(centre)
    corrected = cam.sphere_centre(centroid, radius)
    assert np.linalg.norm(corrected - truth) < 0.03
    if depth < 1:  # close and off-axis: the raw centroid is visibly off
        assert np.linalg.norm(centroid - truth) > 0.5


def test_bad_camera_input_messages():
    with pytest.raises(InvalidInput) as info:
        CameraModel(hfov=-1.0)
    assert str(info.value) == "camera hfov must be in (0, pi) rad, got -1.0"
    with pytest.raises(InvalidInput, match=r"^camera width must be a positive integer, got 0$"):
        CameraModel(width=0)
    with pytest.raises(ImageShapeError) as shape:
        CameraModel().check_image(np.zeros((240, 321, 3), np.uint8), name="left image")
    assert str(shape.value) == (
        "left image has shape (240, 321, 3); the camera model expects (240, 320, 3)"
    )
    with pytest.raises(InvalidInput) as dtype:
        CameraModel().check_image(np.zeros((240, 320, 3)), name="left image")
    assert str(dtype.value) == "left image must hold uint8 RGB values, got float64"
    with pytest.raises(InvalidInput, match=r"^a pose must be a pin.SE3 or a finite 4x4 matrix"):
        CameraModel().project([0, 0, 1], np.eye(3))
