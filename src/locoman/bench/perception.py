"""Benchmark of the camera pipeline on MuJoCo renders: 3D error against distance, and the times of
rendering, tracking and triangulation (``locoman bench perception``).

Each trial places a static ball (radius 0.10 m) at a depth of 0.5 to 4 m before JVRC-1 standing in
the MuJoCo scene (`BallStage`): straight ahead, as low as the half-sitting gaze (37 degrees down)
looks but never below the floor (near balls float at chest height, far ones lie on the floor); the
neck turns the stereo rig towards it (`gaze_posture`), then the ball is scattered over the central
half of the view at the same depth. Both cameras render it, fresh trackers find it and the pair is
triangulated through the camera poses computed from the measured joint state: the raw measurement
of the ``camera`` estimator, before filtering.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from locoman.bench.progress import Counter, Report
from locoman.bench.stage import BallStage
from locoman.perception.camera import CameraModel, pose_rt
from locoman.perception.gaze import camera_poses, gaze_posture
from locoman.perception.noise import error_components, fit_noise_model, target_depth
from locoman.perception.pipeline import CameraEstimator
from locoman.perception.stereo import rig_pose, triangulate

DISTANCES = (0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0)
"""Default ball depths along the rig's optical axis [m]."""


@dataclass(frozen=True)
class DistanceStats:
    """Errors of the raw stereo measurement at one distance (over the trials where it was found).

    Attributes:
        distance: nominal ball depth along the rig's optical axis [m].
        trials: image pairs tried.
        found: pairs giving a valid triangulation.
        mean_error: mean 3D error [m].
        rms_error: root mean square of the 3D error [m].
        max_error: largest 3D error [m].
        depth_bias: mean depth error [m] (negative: measured too close).
        depth_std: standard deviation of the depth error [m].
        lateral_rms: root mean square of the lateral error, per image axis [m].
    """

    distance: float
    trials: int
    found: int
    mean_error: float
    rms_error: float
    max_error: float
    depth_bias: float
    depth_std: float
    lateral_rms: float


@dataclass(frozen=True)
class Sample:
    """One triangulated trial: the ball's true depth [m], 3D error [m] and `error_components`
    (lateral x, lateral y, depth) [m]."""

    distance: float
    depth: float
    error: float
    components: tuple[float, float, float]


def ball_placement(
    stage: BallStage, distance: float, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """(q, p_world_ball): the gaze posture and a ball position at depth ``distance`` [m]."""
    robot, camera, radius = stage.robot, stage.camera, stage.ball.radius
    q0 = robot.half_sitting()
    R0, c0 = pose_rt(rig_pose(*camera_poses(stage.robot, q0)))
    down = min(math.asin(-R0[2, 2]), math.asin(min((c0[2] - radius) / distance, 1.0)))
    heading = R0[:2, 2] / np.linalg.norm(R0[:2, 2])
    aim = c0 + distance * np.array([*(math.cos(down) * heading), -math.sin(down)])
    q = gaze_posture(robot, aim, q0)
    R, c = pose_rt(rig_pose(*camera_poses(stage.robot, q)))
    spread = 0.25 * np.array([math.tan(camera.hfov / 2), math.tan(camera.vfov / 2)])
    p = c + R @ np.array([*(distance * rng.uniform(-spread, spread)), distance])
    p[2] = max(p[2], radius)  # resting on the floor rather than in it
    return q, p


def measure_accuracy(
    stage: BallStage,
    distances: Sequence[float],
    *,
    trials: int,
    seed: int = 0,
    progress: Report | None = None,
) -> tuple[list[Sample], list[int]]:
    """Triangulate ``trials`` ball placements per distance: the samples of the found pairs and
    the number found per distance; ``progress`` hears of every placement."""
    rng = np.random.default_rng(seed)
    placed = Counter(len(distances) * trials, progress)
    samples: list[Sample] = []
    found = []
    for distance in distances:
        count = 0
        for _ in range(trials):
            q, p = ball_placement(stage, distance, rng)
            stage.set_state(q, p)
            images, poses = stage.capture()
            truth = stage.ball_position()
            measured = CameraEstimator(camera=stage.camera).update(0.0, truth, images, poses)
            placed()
            if measured.measurement is None:
                continue
            count += 1
            rig = rig_pose(*poses)
            components = error_components(measured.measurement, truth, rig)
            samples.append(
                Sample(
                    distance=float(distance),
                    depth=target_depth(truth, rig),
                    error=float(np.linalg.norm(measured.measurement - truth)),
                    components=(float(components[0]), float(components[1]), float(components[2])),
                )
            )
        found.append(count)
    return samples, found


def run_benchmark(
    *,
    distances: Sequence[float] = DISTANCES,
    trials: int = 40,
    seed: int = 0,
    camera_size: tuple[int, int] = (320, 240),
    tracker_frames: int = 40,
    stage: BallStage | None = None,
    progress: Report | None = None,
) -> dict[str, Any]:
    """Measure the camera pipeline's 3D error against distance and its computing times.

    Args:
        distances: ball depths along the rig's optical axis [m].
        trials: ball placements per distance.
        seed: seed of the placements.
        camera_size: (width, height) of the camera images [px].
        tracker_frames: frames of the timed sequence (ball crossing the view at 2 m).
        stage: the MuJoCo stage to use (a new one at ``camera_size`` when None).
        progress: hears of every placement.

    Returns:
        JSON-ready: ``camera``, ``baseline`` [m], ``rows`` (`DistanceStats` per distance),
        ``samples`` (every `Sample`, to re-fit), ``fitted_noise`` (`fit_noise_model` on them),
        ``depth_exponent`` (log-log slope of the RMS depth error against distance, 2 for the
        stereo law), ``render_ms`` (per stereo pair), ``tracker_ms`` (per image while tracking),
        ``acquire_ms`` (an image with a global search), ``triangulation_ms``,
        ``tracked_fraction`` of the timed sequence.
    """
    own = stage is None
    stage = stage if stage is not None else BallStage(camera_size=camera_size)
    try:
        camera = stage.camera
        samples, found = measure_accuracy(
            stage, distances, trials=trials, seed=seed, progress=progress
        )
        left, right = camera_poses(stage.robot, stage.robot.half_sitting())
        baseline = float(np.linalg.norm(pose_rt(left)[1] - pose_rt(right)[1]))
        fitted = fit_noise_model(
            [s.depth for s in samples],
            [s.components for s in samples],
            focal=camera.fx,
            baseline=baseline,
        )
        rows = [
            _distance_stats(d, trials, n, [s for s in samples if s.distance == d])
            for d, n in zip(distances, found, strict=True)
        ]
        timing = _timings(stage, tracker_frames)
    finally:
        if own:
            stage.close()
    return {
        "camera": {"width": camera.width, "height": camera.height, "hfov": camera.hfov},
        "baseline": baseline,
        "rows": [asdict(r) for r in rows],
        "samples": [asdict(s) for s in samples],
        "fitted_noise": asdict(fitted),
        "depth_exponent": _depth_exponent(samples),
        **timing,
    }


def _distance_stats(
    distance: float, trials: int, found: int, samples: list[Sample]
) -> DistanceStats:
    nan = float("nan")
    if not samples:
        return DistanceStats(distance, trials, 0, nan, nan, nan, nan, nan, nan)
    norms = np.array([s.error for s in samples])
    comps = np.array([s.components for s in samples])
    return DistanceStats(
        distance=float(distance),
        trials=trials,
        found=found,
        mean_error=float(norms.mean()),
        rms_error=float(np.sqrt(np.mean(norms**2))),
        max_error=float(norms.max()),
        depth_bias=float(comps[:, 2].mean()),
        depth_std=float(comps[:, 2].std(ddof=1)) if len(samples) > 1 else nan,
        lateral_rms=float(np.sqrt(np.mean(comps[:, :2] ** 2))),
    )


def _depth_exponent(samples: list[Sample]) -> float:
    """Slope of log(RMS depth error) against log(distance) over the distances."""
    distances = sorted({s.distance for s in samples})
    if len(distances) < 2:
        return float("nan")
    rms = [
        math.sqrt(np.mean([s.components[2] ** 2 for s in samples if s.distance == d]))
        for d in distances
    ]
    return float(np.polyfit(np.log(distances), np.log(rms), 1)[0])


def _timings(stage: BallStage, frames: int) -> dict[str, Any]:
    """Render time per stereo pair and tracker time per image, on a ball crossing the view at 2 m
    (both cameras); acquisition time (first frame, global search); triangulation time."""
    camera: CameraModel = stage.camera
    q, centre = ball_placement(stage, 2.0, np.random.default_rng(0))
    R, _ = pose_rt(rig_pose(*camera_poses(stage.robot, q)))
    render_ms: list[float] = []
    pairs = []
    for s in np.linspace(-0.3, 0.3, max(frames, 2)):
        stage.set_state(q, centre + s * R[:, 0])
        start = time.perf_counter()
        images = stage.cameras.capture()
        render_ms.append(1e3 * (time.perf_counter() - start))
        pairs.append((images.left, images.right))
    estimator = CameraEstimator(camera=camera)
    acquire_ms: list[float] = []
    per_frame: list[float] = []
    found: list[bool] = []
    for side, tracker in enumerate(estimator.trackers):
        for k, pair in enumerate(pairs):
            start = time.perf_counter()
            found.append(tracker.update(pair[side]).found)
            (acquire_ms if k == 0 else per_frame).append(1e3 * (time.perf_counter() - start))
    left, right = camera_poses(stage.robot, q)
    uv_left, uv_right = camera.project(centre, left), camera.project(centre, right)
    repeats = 200
    start = time.perf_counter()
    for _ in range(repeats):
        triangulate(camera, uv_left, uv_right, left, right)
    triangulation_ms = 1e3 * (time.perf_counter() - start) / repeats
    return {
        "render_ms": _spread(render_ms),
        "tracker_ms": _spread(per_frame),
        "tracker_frames": len(per_frame),
        "tracked_fraction": float(np.mean(found)),
        "acquire_ms": float(np.median(acquire_ms)),
        "triangulation_ms": triangulation_ms,
    }


def _spread(values: list[float]) -> dict[str, float]:
    return {
        "median": float(np.median(values)),
        "mean": float(np.mean(values)),
        "max": float(np.max(values)),
    }


def format_table(data: dict[str, Any]) -> str:
    """The benchmark as a text table: errors per distance [cm], fitted noise, times [ms]."""
    camera = data["camera"]
    lines = [
        f"camera pipeline on MuJoCo renders, {camera['width']}x{camera['height']}, "
        f"baseline {data['baseline']:.3f} m",
        f"{'dist [m]':>8} {'found':>7} {'mean [cm]':>9} {'rms [cm]':>8} {'max [cm]':>8} "
        f"{'bias z [cm]':>11} {'std z [cm]':>10} {'lat [cm]':>8}",
    ]
    for r in (DistanceStats(**row) for row in data["rows"]):
        lines.append(
            f"{r.distance:8.2f} {r.found:>3d}/{r.trials:<3d} {100 * r.mean_error:9.2f} "
            f"{100 * r.rms_error:8.2f} {100 * r.max_error:8.2f} {100 * r.depth_bias:11.2f} "
            f"{100 * r.depth_std:10.2f} {100 * r.lateral_rms:8.2f}"
        )
    fitted = data["fitted_noise"]
    lines.append(
        f"fitted noise: sigma_disparity {fitted['sigma_disparity']:.3f} px, bias_disparity "
        f"{fitted['bias_disparity']:+.3f} px, sigma_pixel {fitted['sigma_pixel']:.3f} px; "
        f"depth error ~ distance^{data['depth_exponent']:.2f}"
    )
    render, tracker = data["render_ms"], data["tracker_ms"]
    lines.append(
        f"render {render['median']:.1f} ms/stereo pair (median, max {render['max']:.1f}); "
        f"tracker {tracker['median']:.2f} ms/image (median, max {tracker['max']:.2f}, "
        f"{data['tracker_frames']} images, tracked {100 * data['tracked_fraction']:.0f} %); "
        f"acquisition {data['acquire_ms']:.2f} ms; "
        f"triangulation {1e3 * data['triangulation_ms']:.1f} us"
    )
    return "\n".join(lines)
