"""Headless rendering: backend choice, stereo images that agree with the camera model, videos
with footprints."""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import cv2
import numpy as np
import pytest

from locoman.errors import RendererUnavailable
from locoman.perception import CameraModel
from locoman.sim import Ball, Renderer, StereoCameras, gl_backend
from locoman.sim import render as render_module


@pytest.fixture(scope="module")
def backend(without_renderer) -> str:
    try:
        return gl_backend()
    except RendererUnavailable as e:
        without_renderer(e)


@pytest.fixture(scope="module")
def ball_sim(make_sim):
    return make_sim([Ball(position=(1.5, 0.0, 0.10))])


def test_no_backend_gives_the_fix_in_one_line(monkeypatch):
    monkeypatch.setattr(render_module, "_probe", lambda backend: f"{backend} is broken")
    monkeypatch.delitem(sys.modules, "OpenGL", raising=False)  # as if PyOpenGL were unused
    monkeypatch.setenv("MUJOCO_GL", "egl")
    with pytest.raises(RendererUnavailable) as caught:
        gl_backend.__wrapped__()  # past the per-process cache
    message = str(caught.value)
    assert "\n" not in message
    assert "egl: egl is broken; osmesa: osmesa is broken" in message
    assert message.endswith(render_module.FIX)
    assert "apt-get" in message and "MUJOCO_GL=osmesa" in message


def _red_centroid(image: np.ndarray) -> np.ndarray:
    hsv = cv2.cvtColor(image, cv2.COLOR_RGB2HSV)
    mask = (hsv[..., 0] < 15) & (hsv[..., 1] > 150) & (hsv[..., 2] > 60)
    assert mask.sum() > 50, "the ball is not in the image"
    ys, xs = np.nonzero(mask)
    return np.array([xs.mean(), ys.mean()])


def test_stereo_images_see_the_ball_where_the_camera_model_projects_it(backend, robot, ball_sim):
    sim = ball_sim
    sim.reset()
    with StereoCameras(sim) as cameras:
        images = cameras.capture()
        K = cameras.intrinsics()
    assert images.left.shape == images.right.shape == (240, 320, 3)
    assert images.left.dtype == np.uint8
    assert K[0, 0] == pytest.approx(160 / math.tan(0.5))  # hfov = 1 rad over 320 px
    np.testing.assert_allclose(K, CameraModel().K)
    q = robot.half_sitting()
    centre = np.array([1.5, 0.0, 0.10])
    for side, image in (("left", images.left), ("right", images.right)):
        M = robot.frame_placement(f"{side}_camera", q)  # OpenCV: z forward, y down
        p = M.rotation.T @ (centre - M.translation)
        expected = (K @ p)[:2] / p[2]
        np.testing.assert_allclose(_red_centroid(image), expected, atol=2.0)
    disparity = _red_centroid(images.left)[0] - _red_centroid(images.right)[0]
    assert disparity > 5.0  # the left camera sees the ball further right


def test_small_balls_image_where_the_camera_model_projects_them_to_a_fraction_of_a_pixel(
    backend, robot, make_sim
):
    """Balls of radius 15 mm at 0.8 m on the optical axis and near the corners of the left view:
    the principal point and the focal length of `CameraModel` are MuJoCo's (a half-pixel shift
    or a 0.5 % focal error would show)."""
    camera, q = CameraModel(), robot.half_sitting()
    T = robot.frame_placement("left_camera", q)
    pixels = [(159.5, 119.5), (30.0, 25.0), (290.0, 25.0), (30.0, 215.0), (290.0, 215.0)]
    centres = [
        T.act(0.8 * camera.ray_camera(np.array(uv)) / camera.ray_camera(np.array(uv))[2])
        for uv in pixels
    ]
    sim = make_sim(
        [Ball(name=f"dot{k}", position=tuple(p), radius=0.015) for k, p in enumerate(centres)]
    )
    with StereoCameras(sim) as cameras:
        image = cameras.capture().left
    hsv = cv2.cvtColor(image, cv2.COLOR_RGB2HSV)
    weight = (hsv[..., 1] / 255.0) * ((hsv[..., 0] < 25) | (hsv[..., 0] > 165))
    count, labels = cv2.connectedComponents((weight > 0.3).astype(np.uint8))
    assert count == len(pixels) + 1
    for uv in pixels:
        label = labels[round(uv[1]), round(uv[0])]
        ys, xs = np.nonzero(labels == label)
        w = weight[ys, xs]
        np.testing.assert_allclose([w @ xs / w.sum(), w @ ys / w.sum()], uv, atol=0.25)


def test_the_tracking_camera_follows_the_robot_and_draws_markers(backend, robot, ball_sim):
    @dataclass
    class Step:
        side: str
        x: float
        y: float
        yaw: float

    from locoman.viz.video import footprint_markers

    sim = ball_sim
    sim.reset()
    sole = robot.description.sole
    markers = footprint_markers(
        [Step("left", 0.4, 0.1, 0.3), Step("right", 0.6, -0.1, 0.0)],
        length=sole.length,
        width=sole.width,
    )
    with Renderer(sim.model, width=320, height=180) as renderer:
        plain = renderer.render(sim.data, "track")
        marked = renderer.render(sim.data, "track", markers=markers)
        sim.reset(q=_moved(robot, dx=1.0))
        moved = renderer.render(sim.data, "track", markers=markers)
    assert plain.std() > 20  # not a blank frame
    changed = np.abs(marked.astype(int) - plain.astype(int)).sum(axis=2) > 30
    assert 50 < changed.sum() < 0.1 * changed.size  # the footprints, nothing else
    # the camera moved with the robot: the robot looks the same, the ground slid
    assert np.abs(moved.astype(int) - marked.astype(int)).mean() > 5
    sim.reset()


def _moved(robot, *, dx):
    q = robot.half_sitting()
    q[0] += dx
    return q


def test_a_video_has_one_frame_per_thirtieth_of_a_second(backend, robot, ball_sim, tmp_path):
    from locoman.viz.video import VideoRecorder

    sim = ball_sim
    sim.reset()
    q = robot.half_sitting()
    path = tmp_path / "standing.mp4"
    with VideoRecorder(sim, path, width=320, height=180) as video:
        video.maybe_capture()
        while sim.time < 1.0 - 1e-9:
            sim.step(q)
            video.maybe_capture()
    assert video.frames == 31
    capture = cv2.VideoCapture(str(path))
    assert int(capture.get(cv2.CAP_PROP_FRAME_COUNT)) == 31
    ok, frame = capture.read()
    assert ok and frame.shape == (180, 320, 3)
    capture.release()
