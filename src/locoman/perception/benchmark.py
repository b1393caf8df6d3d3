"""Benchmark of the camera pipeline: 3D error against distance, tracker and triangulation times.

The ball is placed along the optical axis of JVRC-1's head cameras at half-sitting (scattered
across the central half of the view), imaged in both cameras, tracked from scratch and
triangulated (the raw measurement of the ``camera`` estimator, before filtering). The images come
from the synthetic renderer unless a ``render`` function is given (e.g. MuJoCo's cameras).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from locoman.perception.camera import CameraModel, Pose, pose_rt
from locoman.perception.color import BALL_HUE, ColorModel
from locoman.perception.noise import (
    StereoNoiseModel,
    error_components,
    fit_noise_model,
    target_depth,
)
from locoman.perception.pipeline import CameraEstimator
from locoman.perception.stereo import rig_pose, triangulate
from locoman.perception.synthetic import ball_before_wall
from locoman.perception.tracker import CamShiftTracker
from locoman.robots import Robot

StereoRenderer = Callable[[np.ndarray, Pose, Pose, int], tuple[np.ndarray, np.ndarray]]
"""``render(p_world_ball, T_world_left, T_world_right, seed) -> (left_rgb, right_rgb)``."""

DISTANCES = (0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0)
"""Default ball distances along the optical axis [m]."""


@dataclass(frozen=True)
class DistanceStats:
    """Errors of the raw stereo measurement at one distance (over the trials where it was found).

    Attributes:
        distance: ball distance along the rig's optical axis [m].
        trials: images pairs tried.
        found: pairs giving a valid triangulation.
        rms_error: root mean square of the 3D error [m].
        max_error: largest 3D error [m].
        depth_bias: mean depth error [m].
        depth_std: standard deviation of the depth error [m].
        lateral_rms: root mean square of the lateral error, per image axis [m].
        model_depth_std: depth std predicted by the noise model fitted on all distances [m].
    """

    distance: float
    trials: int
    found: int
    rms_error: float
    max_error: float
    depth_bias: float
    depth_std: float
    lateral_rms: float
    model_depth_std: float


@dataclass(frozen=True, eq=False)
class _Sample:
    row: int  # index of the distance
    depth: float  # true depth along the rig's optical axis [m]
    error: float  # 3D error [m]
    components: np.ndarray  # lateral x, lateral y, depth errors [m] (`error_components`)


@dataclass(frozen=True)
class BenchmarkReport:
    """The benchmark's numbers (``data``, JSON-ready) and their formatted ``table``."""

    data: dict[str, Any]
    table: str


def synthetic_stereo(camera: CameraModel, *, pixel_noise: float = 2.0) -> StereoRenderer:
    """Renderer of a ball before a cluttered wall (`ball_before_wall`) in both cameras."""

    def render(p: np.ndarray, left: Pose, right: Pose, seed: int) -> tuple[np.ndarray, np.ndarray]:
        scene = ball_before_wall(p, left, seed=seed)
        rng = np.random.default_rng(seed)
        return (
            scene.render(camera, left, rng=rng, pixel_noise=pixel_noise),
            scene.render(camera, right, rng=rng, pixel_noise=pixel_noise),
        )

    return render


def perception_benchmark(
    *,
    distances: Sequence[float] = DISTANCES,
    trials: int = 10,
    seed: int = 0,
    camera: CameraModel | None = None,
    camera_poses: tuple[Pose, Pose] | None = None,
    render: StereoRenderer | None = None,
    tracker_frames: int = 30,
) -> BenchmarkReport:
    """Measure the camera pipeline's 3D error against distance and its computing times.

    Args:
        distances: ball distances along the optical axis [m].
        trials: image pairs per distance (ball scattered across the central half of the view).
        seed: seed of the ball placements and of the renderer.
        camera: intrinsics (JVRC-1's at 320x240 when None).
        camera_poses: (T_world_left, T_world_right); JVRC-1 at half-sitting when None.
        render: image source (`synthetic_stereo` when None).
        tracker_frames: frames of the timed tracking sequence (ball rolling across the view).

    Returns:
        ``data`` with ``rows`` (`DistanceStats` per distance), ``fitted_noise`` (the noise
        parameters fitted on these errors, `fit_noise_model`), ``tracker_ms`` (mean and max per
        frame while tracking), ``acquire_ms`` (a frame with a global search), ``triangulation_ms``,
        and the ``table``.
    """
    camera = camera if camera is not None else CameraModel()
    left, right = camera_poses if camera_poses is not None else _jvrc1_head_poses()
    render = render if render is not None else synthetic_stereo(camera)
    rig = rig_pose(left, right)
    R_rig, c_rig = pose_rt(rig)
    baseline = float(np.linalg.norm(pose_rt(left)[1] - pose_rt(right)[1]))
    rng = np.random.default_rng(seed)
    spread = 0.25 * np.array([math.tan(camera.hfov / 2), math.tan(camera.vfov / 2)])

    samples: list[_Sample] = []
    for row, distance in enumerate(distances):
        for _ in range(trials):
            offset = rng.uniform(-spread, spread) * distance
            p = c_rig + distance * R_rig[:, 2] + R_rig[:, :2] @ offset
            images = render(p, left, right, int(rng.integers(2**31)))
            measured = CameraEstimator(camera=camera).update(0.0, p, images, (left, right))
            if measured.measurement is not None:
                samples.append(
                    _Sample(
                        row=row,
                        depth=target_depth(p, rig),
                        error=float(np.linalg.norm(measured.measurement - p)),
                        components=error_components(measured.measurement, p, rig),
                    )
                )

    fitted = fit_noise_model(
        [s.depth for s in samples],
        [s.components for s in samples],
        focal=camera.fx,
        baseline=baseline,
    )
    model = StereoNoiseModel.for_camera(camera, baseline=baseline, params=fitted)
    rows = [
        _distance_stats(d, trials, [s for s in samples if s.row == i], model)
        for i, d in enumerate(distances)
    ]
    timing = _timings(camera, left, right, render, tracker_frames, seed)
    data: dict[str, Any] = {
        "camera": {"width": camera.width, "height": camera.height, "hfov": camera.hfov},
        "baseline": baseline,
        "rows": [asdict(r) for r in rows],
        "fitted_noise": asdict(fitted),
        **timing,
    }
    table = _table(rows, data)
    data["table"] = table
    return BenchmarkReport(data=data, table=table)


def _jvrc1_head_poses() -> tuple[Pose, Pose]:
    robot = Robot()
    q = robot.half_sitting()
    return robot.frame_placement("left_camera", q), robot.frame_placement("right_camera", q)


def _distance_stats(
    distance: float,
    trials: int,
    samples: list[_Sample],
    model: StereoNoiseModel,
) -> DistanceStats:
    nan = float("nan")
    if not samples:
        return DistanceStats(distance, trials, 0, nan, nan, nan, nan, nan, nan)
    norms = np.array([s.error for s in samples])
    comps = np.array([s.components for s in samples])
    return DistanceStats(
        distance=distance,
        trials=trials,
        found=len(samples),
        rms_error=float(np.sqrt(np.mean(norms**2))),
        max_error=float(norms.max()),
        depth_bias=float(comps[:, 2].mean()),
        depth_std=float(comps[:, 2].std(ddof=1)) if len(samples) > 1 else nan,
        lateral_rms=float(np.sqrt(np.mean(comps[:, :2] ** 2))),
        model_depth_std=float(model.depth_sigma(np.mean([s.depth for s in samples]))),
    )


def _timings(
    camera: CameraModel,
    left: Pose,
    right: Pose,
    render: StereoRenderer,
    frames: int,
    seed: int,
) -> dict[str, Any]:
    """Tracker time per image on a ball rolling across the view at 2 m (both cameras);
    acquisition time (first frame, global search); triangulation time."""
    R_rig, c_rig = pose_rt(rig_pose(left, right))
    centre = c_rig + 2.0 * R_rig[:, 2]
    sweep = np.linspace(-0.3, 0.3, max(frames, 2))
    pairs = [render(centre + s * R_rig[:, 0], left, right, seed) for s in sweep]
    color = ColorModel.from_hsv_range(BALL_HUE)
    acquire_ms: list[float] = []
    per_frame: list[float] = []
    found: list[bool] = []
    for side in (0, 1):
        tracker = CamShiftTracker(color)
        for k, pair in enumerate(pairs):
            start = time.perf_counter()
            found.append(tracker.update(pair[side]).found)
            (acquire_ms if k == 0 else per_frame).append(1e3 * (time.perf_counter() - start))
    uv_left = camera.project(centre, left)
    uv_right = camera.project(centre, right)
    repeats = 200
    start = time.perf_counter()
    for _ in range(repeats):
        triangulate(camera, uv_left, uv_right, left, right)
    triangulation_ms = 1e3 * (time.perf_counter() - start) / repeats
    return {
        "tracker_ms": {"mean": float(np.mean(per_frame)), "max": float(np.max(per_frame))},
        "tracker_frames": len(per_frame),
        "tracked_fraction": float(np.mean(found)),
        "acquire_ms": float(np.mean(acquire_ms)),
        "triangulation_ms": triangulation_ms,
    }


def _table(rows: list[DistanceStats], data: dict[str, Any]) -> str:
    fitted = data["fitted_noise"]
    lines = [
        f"{'dist [m]':>8} {'found':>7} {'rms [cm]':>8} {'max [cm]':>8} {'bias [cm]':>9} "
        f"{'std z [cm]':>10} {'model [cm]':>10} {'lat [cm]':>8}"
    ]
    for r in rows:
        lines.append(
            f"{r.distance:8.2f} {r.found:>3d}/{r.trials:<3d} {100 * r.rms_error:8.2f} "
            f"{100 * r.max_error:8.2f} {100 * r.depth_bias:9.2f} {100 * r.depth_std:10.2f} "
            f"{100 * r.model_depth_std:10.2f} {100 * r.lateral_rms:8.2f}"
        )
    lines.append(
        f"fitted noise: sigma_disparity {fitted['sigma_disparity']:.3f} px, bias_disparity "
        f"{fitted['bias_disparity']:+.3f} px, sigma_pixel {fitted['sigma_pixel']:.3f} px"
    )
    tracker = data["tracker_ms"]
    lines.append(
        f"tracker {tracker['mean']:.2f} ms/frame (max {tracker['max']:.2f}, "
        f"{data['tracker_frames']} images, tracked {100 * data['tracked_fraction']:.0f} %), "
        f"acquisition {data['acquire_ms']:.2f} ms, "
        f"triangulation {1e3 * data['triangulation_ms']:.1f} us"
    )
    return "\n".join(lines)
