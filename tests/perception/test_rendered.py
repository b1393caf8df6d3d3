"""The camera pipeline on MuJoCo renders of JVRC-1's head cameras: the tracker keeps the ball
while the head moves and while the ball rolls, reports it lost out of view and re-acquires it, and
the triangulated error meets its bounds and grows with distance."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from locoman.bench.stage import BallStage
from locoman.errors import InvalidInput
from locoman.perception import (
    BALL_HUE,
    CamShiftTracker,
    ColorModel,
    TrackStatus,
    make_estimator,
)
from locoman.perception.gaze import gaze_posture
from locoman.sim import Table, Wall

CENTRE_TOLERANCE = 0.6
"""Largest distance between the tracked sphere centre and the projection of the ball's [px]
(measured on MuJoCo renders at 1 to 2.6 m all over the image: at most 0.29 px, 0.15 px high on
average)."""


def _visibility(stage, T) -> str:
    """'full' if the whole ball is in the image, 'out' if none of it is, else 'partial'."""
    camera, radius = stage.camera, stage.ball.radius
    p = T.actInv(stage.ball_position())
    uv = camera.project_camera(p)
    r = camera.fx * radius / math.sqrt(p @ p - radius**2) * 1.3 + 1  # generous silhouette bound
    inside = [uv[0] - r, camera.width - 1 - uv[0] - r, uv[1] - r, camera.height - 1 - uv[1] - r]
    if min(inside) > 0:
        return "full"
    outside = [-(uv[0] + r), uv[0] - r - camera.width, -(uv[1] + r), uv[1] - r - camera.height]
    return "out" if max(outside) > 0 else "partial"


def _centre_error(stage, result, T) -> float:
    """Distance [px] between the tracked sphere centre and the projected ball centre."""
    camera = stage.camera
    centre = camera.sphere_centre(result.uv, result.radius)
    return float(np.linalg.norm(centre - camera.project(stage.ball_position(), T)))


class _Track:
    """Both trackers over a sequence of stage states; per frame, per side: result, pose."""

    def __init__(self, stage):
        color = ColorModel.from_hsv_range(BALL_HUE)
        self.stage = stage
        self.trackers = (CamShiftTracker(color), CamShiftTracker(color))
        self.frames: list[list[tuple]] = []

    def capture(self) -> None:
        images, poses = self.stage.capture()
        self.frames.append(
            [(t.update(im), T) for t, im, T in zip(self.trackers, images, poses, strict=True)]
        )
        self.frames[-1] = [(*f, _visibility(self.stage, f[1])) for f in self.frames[-1]]
        for result, T, seen in self.frames[-1]:
            if seen == "full":
                assert result.found, "a fully visible ball must be tracked"
                assert _centre_error(self.stage, result, T) < CENTRE_TOLERANCE


def _image_motion(stage, frames) -> float:
    """Largest extent [px] of the ball's projected path in the left image."""
    return float(np.ptp([stage.camera.project(p, T) for p, T in frames], axis=0).max())


def test_gaze_posture_puts_the_target_between_the_cameras_axes(stage):
    target = np.array([2.5, 0.6, 0.4])
    q = gaze_posture(stage.robot, target)
    left, right = (stage.robot.frame_placement(f"{s}_camera", q) for s in ("left", "right"))
    uv = [stage.camera.project(target, T) for T in (left, right)]
    np.testing.assert_allclose(np.mean(uv, axis=0), [stage.camera.cx, stage.camera.cy], atol=1e-6)
    assert uv[0][0] > uv[1][0]  # positive disparity: in front
    with pytest.raises(
        InvalidInput, match=r"^gaze target \[-3.0, 0.0, 1.0\] is behind the cameras$"
    ):
        gaze_posture(stage.robot, [-3.0, 0.0, 1.0])
    with pytest.raises(InvalidInput, match=r"^ball position must be 3 finite numbers, got \(2,\)$"):
        stage.set_state(None, [1.0, 2.0])


def test_tracker_keeps_the_ball_while_the_head_moves(stage):
    """The base sways, bobs and advances as in walking while the neck nods and turns."""
    ball = np.array([2.2, 0.1, stage.ball.radius])
    track, path = _Track(stage), []
    for k in range(30):
        t = 0.1 * k
        sway, bob = math.sin(2 * math.pi * t / 1.6), math.sin(2 * math.pi * t / 0.8)
        q = gaze_posture(stage.robot, ball)
        q[:3] += [0.25 * t, 0.04 * sway, 0.012 * bob]
        q[stage.robot.q_index("NECK_Y")] += 0.10 * sway
        q[stage.robot.q_index("NECK_P")] += 0.05 * bob
        stage.set_state(q, ball)
        track.capture()
        path.append((ball, track.frames[-1][0][1]))
    assert _image_motion(stage, path) > 40  # the ball really moves in the image
    assert all(seen == "full" for frame in track.frames for _, _, seen in frame)


def test_tracker_follows_a_ball_rolling_across_the_view(stage):
    """MuJoCo rolls the ball past the standing robot; 10 Hz images for 2 s."""
    q = stage.robot.half_sitting()
    stage.set_state(q, (1.6, 0.7, stage.ball.radius), ball_velocity=(0.2, -0.85, 0.0))
    start = stage.ball_position()
    track, path = _Track(stage), []
    for _ in range(20):
        track.capture()
        path.append((stage.ball_position(), track.frames[-1][0][1]))
        for _ in range(20):
            stage.sim.step(q)
    assert np.linalg.norm(stage.ball_position() - start) > 1.0
    assert _image_motion(stage, path) > 120
    assert all(seen == "full" for frame in track.frames for _, _, seen in frame)


def test_out_of_view_the_ball_is_lost_not_misplaced_and_is_reacquired(stage):
    """The ball starts out of the view, rolls in, out to the other side, stays out, comes back."""
    ys = np.concatenate(
        [np.linspace(1.8, 0.0, 9), np.linspace(0.0, -2.0, 9), np.full(3, -2.0), [-1.0, 0.0]]
    )
    estimator = make_estimator("camera", camera=stage.camera)
    track = _Track(stage)
    for k, y in enumerate(ys):
        stage.set_state(None, (2.0, y, stage.ball.radius))
        images, poses = stage.capture()
        estimate = estimator.update(0.1 * k, stage.ball_position(), images, poses)
        track.capture()
        sides = [seen for _, _, seen in track.frames[-1]]
        if "out" in sides:
            assert not estimate.found and estimate.measurement is None
            for (result, _, seen), tracked in zip(
                track.frames[-1], estimator.last_tracks, strict=True
            ):
                if seen == "out":
                    assert result.status is TrackStatus.LOST and result.uv is None
                    assert tracked.status is TrackStatus.LOST
        if sides == ["full", "full"]:
            error = np.linalg.norm(estimate.measurement - estimate.truth)
            assert estimate.found and error < stage.ball.radius  # on the ball, not elsewhere
        if k == 0:  # never seen yet: nothing to report
            assert estimate.position is None and estimate.covariance is None
            assert json.dumps(estimate.to_dict())
    seen_left = [frame[0][2] for frame in track.frames]
    assert seen_left[0] == "out" and seen_left.count("out") >= 6 and seen_left[-1] == "full"


def test_camera_estimator_converges_on_a_static_ball(stage):
    ball = np.array([1.8, -0.2, stage.ball.radius])
    stage.set_state(None, ball)
    estimator = make_estimator("camera", camera=stage.camera)
    images, poses = stage.capture()
    estimates = [estimator.update(0.1 * k, ball, images, poses) for k in range(10)]
    assert all(e.found for e in estimates)
    assert estimates[-1].error < 0.02
    assert estimator.last_triangulation is not None and estimator.last_triangulation.valid
    payload = json.loads(json.dumps(estimates[-1].to_dict()))
    assert payload["truth"] == ball.tolist() and payload["found"] is True


def test_the_ball_on_a_brown_table_is_tracked_apart_from_it(tmp_path_factory):
    """The table top (hue 14-15 in MuJoCo's renders) touches the ball (hue 7-12) in the image."""
    table = Table(position=(1.2, 0.0))
    ball = np.array([1.0, 0.1, table.height + 0.10])
    with BallStage(objects=[table], cache_dir=tmp_path_factory.mktemp("table_cache")) as stage:
        stage.set_state(None, ball)
        track = _Track(stage)
        track.capture()  # asserts: fully visible, tracked, centre within CENTRE_TOLERANCE
        assert [seen for _, _, seen in track.frames[0]] == ["full", "full"]
        images, poses = stage.capture()
        estimate = make_estimator("camera", camera=stage.camera).update(0.0, ball, images, poses)
    assert estimate.found and estimate.error < 0.02


@pytest.mark.parametrize("edge", [-0.10, -0.06, -0.05, -0.04])
def test_a_ball_partly_hidden_by_a_closer_panel_is_not_misplaced(edge, tmp_path_factory):
    """A panel 0.8 m ahead hides the ball's right side, differently in each image (parallax):
    a round but cut blob in both images must not give a position (stereo size check)."""
    ball = np.array([1.8, 0.0, 0.10])
    panel = Wall(name="panel", position=(0.8, edge - 0.01), length=0.4, thickness=0.02)
    cache = tmp_path_factory.mktemp("panel_cache")
    with BallStage(objects=[panel], cache_dir=cache) as stage:
        stage.set_state(None, ball)
        images, poses = stage.capture()
        estimator = make_estimator("camera", camera=stage.camera)
        estimate = estimator.update(0.0, ball, images, poses)
    if edge <= -0.10:  # clear of the ball in both images
        assert estimate.found and estimate.error < 0.02
    elif edge >= -0.04:  # the right image's blob is too cut to be round
        assert not estimate.found and estimator.last_tracks[1].status is TrackStatus.LOST
    else:  # both blobs round enough: the size check must refuse the pair
        assert all(track.found for track in estimator.last_tracks)
        assert not estimate.found and estimate.measurement is None


def test_colour_model_from_a_sample_patch(stage):
    ball = np.array([2.0, 0.0, stage.ball.radius])
    stage.set_state(None, ball)
    (left, _), (T, _) = stage.capture()
    u, v = np.rint(stage.camera.project(ball, T)).astype(int)
    patch_model = ColorModel.from_patch(left[v - 4 : v + 5, u - 4 : u + 5])
    assert patch_model.histogram.max() == 255
    result = CamShiftTracker(patch_model).update(left)
    assert result.found
    assert _centre_error(stage, result, T) < CENTRE_TOLERANCE
