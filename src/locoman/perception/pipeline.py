"""Target estimators: what the replanner knows of the target, by name.

- ``ideal``: the ground truth.
- ``noisy``: the ground truth plus stereo noise (`StereoNoiseModel`) when the target is in the
  view of both cameras, then the `TargetFilter`.
- ``camera``: CAMShift in the left and right images for the target's colour and shape (a ball
  or a bar, `TargetModel`), the ball's sphere-centre correction, triangulation, a stereo size
  check against occlusions, the offset to the object's position, then the `TargetFilter`.

Perception runs at `Estimator.rate` [Hz] of simulated time (10 Hz by default); the caller asks
`Estimator.due` before rendering images (``cameras = locoman.sim.StereoCameras(sim)``)::

    if estimator.due(t):
        images = cameras.capture() if estimator.needs_images else None
        q = sim.q_measured()
        poses = (robot.frame_placement("left_camera", q), robot.frame_placement("right_camera", q))
        pair = None if images is None else (images.left, images.right)
        estimate = estimator.update(t, p_world_ball, pair, poses)
"""

from __future__ import annotations

import itertools
import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from locoman.errors import InvalidInput, UnknownChoice
from locoman.perception.camera import CameraModel, Pose, pose_rt
from locoman.perception.filter import FilterParams, TargetFilter
from locoman.perception.noise import NoiseParams, StereoNoiseModel
from locoman.perception.stereo import Triangulation, rig_pose, triangulate
from locoman.perception.target import BALL, TargetModel
from locoman.perception.tracker import CamShiftTracker, TrackerParams, TrackResult

ESTIMATORS = ("ideal", "noisy", "camera")
"""Names accepted by `make_estimator` (and ``locoman run --perception``)."""

Measurement = tuple[np.ndarray, np.ndarray] | None
"""A measured target position (3,) [m] (world) with its covariance (3, 3) [m^2], or None."""


@dataclass(frozen=True, eq=False)
class Estimate:
    """What perception knows of the target after one update.

    Attributes:
        t: simulated time of the update [s].
        position: best estimate of the target, world [m]; the prediction of the filter when this
            update saw nothing; None before the first detection.
        truth: true target position, world [m], when the caller knows it.
        error: distance between ``position`` and ``truth`` [m], when both exist.
        found: whether this update measured the target.
        accepted: ... and the estimate took that measurement in (False: the filter's
            innovation gate rejected it, the position is the filter's prediction).
        measurement: the raw (unfiltered) measurement of this update, world [m], if any.
        covariance: covariance (3, 3) of ``position`` [m^2] (zero for ``ideal``), if any; give
            it to `ReplanTrigger.update`.
        measurement_covariance: covariance (3, 3) of ``measurement`` [m^2], if any.
    """

    t: float
    position: np.ndarray | None
    truth: np.ndarray | None
    error: float | None
    found: bool
    measurement: np.ndarray | None = None
    covariance: np.ndarray | None = None
    measurement_covariance: np.ndarray | None = None
    accepted: bool = False

    def to_dict(self) -> dict[str, Any]:
        """JSON form: vectors as lists, missing values as None."""

        def listed(a: np.ndarray | None) -> list[float] | None:
            return None if a is None else [float(x) for x in a]

        def matrix(a: np.ndarray | None) -> list[list[float] | None] | None:
            return None if a is None else [listed(row) for row in a]

        return {
            "t": self.t,
            "position": listed(self.position),
            "truth": listed(self.truth),
            "error": self.error,
            "found": self.found,
            "measurement": listed(self.measurement),
            "covariance": matrix(self.covariance),
            "measurement_covariance": matrix(self.measurement_covariance),
        }


class Estimator(ABC):
    """Estimates the target's world position from what the robot perceives.

    Args:
        rate: perception updates per second of simulated time [Hz].
        camera: intrinsics of both cameras (JVRC-1's at 320x240 when None).
    """

    name: ClassVar[str]
    needs_images: ClassVar[bool] = False
    """Whether `update` needs the stereo images (render them only then)."""

    def __init__(self, *, rate: float = 10.0, camera: CameraModel | None = None):
        if not rate > 0:
            raise InvalidInput(f"perception rate must be > 0 Hz, got {rate}")
        self.rate = float(rate)
        self.camera = camera if camera is not None else CameraModel()
        self.filter: TargetFilter | None = None
        self._t_last: float | None = None

    @property
    def period(self) -> float:
        """Time between two perception updates [s]."""
        return 1.0 / self.rate

    def due(self, t: float) -> bool:
        """Whether a perception update is due at simulated time ``t`` [s]."""
        return self._t_last is None or t >= self._t_last + self.period - 1e-9

    def reset(self) -> None:
        """Forget the target and the update times."""
        self._t_last = None
        if self.filter is not None:
            self.filter.reset()

    def update(
        self,
        t: float,
        truth_world: ArrayLike | None,
        images: Sequence[np.ndarray] | None = None,
        camera_poses: Sequence[Pose] | None = None,
        occluders: Sequence[np.ndarray] | None = None,
    ) -> Estimate:
        """One perception update at ``t`` [s].

        Args:
            t: simulated time [s].
            truth_world: true target position, world [m] (None when unknown, ``camera`` only).
            images: (left, right) RGB images (height, width, 3) uint8, for ``camera``.
            camera_poses: (T_world_left, T_world_right) camera poses from the robot's estimated
                state (`pin.SE3` or 4x4), for ``noisy`` and ``camera``.
            occluders: (left, right) (height, width) bool masks of the pixels of known
                occluders in the images, the robot's own body (``camera``; None: none).
        """
        truth = None if truth_world is None else _point(truth_world, "true target position")
        poses = None if camera_poses is None else _pair(camera_poses, "camera_poses")
        masks = None if occluders is None else _pair(occluders, "occluders")
        measurement = self._measure(truth, images, poses, masks)
        accepted = measurement is not None
        if self.filter is None:
            position, covariance = measurement if measurement is not None else (None, None)
        else:
            if measurement is not None:
                accepted = self.filter.update(t, *measurement)
            position = self.filter.predict(t)
            covariance = self.filter.position_covariance
        self._t_last = t
        error = None
        if position is not None and truth is not None:
            error = float(np.linalg.norm(position - truth))
        return Estimate(
            t=float(t),
            position=position,
            truth=truth,
            error=error,
            found=measurement is not None,
            measurement=None if measurement is None else measurement[0],
            covariance=covariance,
            measurement_covariance=None if measurement is None else measurement[1],
            accepted=accepted,
        )

    @abstractmethod
    def _measure(
        self,
        truth: np.ndarray | None,
        images: Sequence[np.ndarray] | None,
        poses: tuple[Pose, Pose] | None,
        occluders: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> Measurement:
        """This update's measurement of the target, or None when it is not seen."""

    def __repr__(self) -> str:
        return f"{type(self).__name__}(rate={self.rate} Hz, camera={self.camera})"


class IdealEstimator(Estimator):
    """Perfect perception: the estimate is the ground truth, always found."""

    name = "ideal"

    def _measure(
        self,
        truth: np.ndarray | None,
        images: Sequence[np.ndarray] | None,
        poses: tuple[Pose, Pose] | None,
        occluders: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> Measurement:
        return _require(truth, "ideal", "truth_world"), np.zeros((3, 3))


class NoisyEstimator(Estimator):
    """Ground truth plus stereo noise, when both cameras see the target, then filtered. The
    noise and the view are those of the point the cameras would measure (the truth plus the
    target's offset, `TargetModel.seen_point`: a door's handle, not its hinge).

    Args:
        noise: calibration of the noise model (defaults when None).
        seed: seed of the noise generator (numpy ``default_rng``).
        filter_params: tuning of the target filter.
        target: the target the cameras would see (the ball `BALL`, no offset, when None).
        rate, camera: as for `Estimator`.
    """

    name = "noisy"

    def __init__(
        self,
        *,
        noise: NoiseParams | None = None,
        seed: int | None = None,
        filter_params: FilterParams | None = None,
        target: TargetModel | None = None,
        rate: float = 10.0,
        camera: CameraModel | None = None,
    ):
        super().__init__(rate=rate, camera=camera)
        self.target = target if target is not None else BALL
        self.noise = noise if noise is not None else NoiseParams()
        self.rng = np.random.default_rng(seed)
        self.filter = TargetFilter(params=filter_params)

    def _measure(
        self,
        truth: np.ndarray | None,
        images: Sequence[np.ndarray] | None,
        poses: tuple[Pose, Pose] | None,
        occluders: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> Measurement:
        p = self.target.seen_point(_require(truth, "noisy", "truth_world"))
        left, right = _require(poses, "noisy", "camera_poses")
        if not all(self.camera.in_image(self.camera.project(p, T)) for T in (left, right)):
            return None
        model = _noise_model(self.camera, self.noise, left, right)
        rig = rig_pose(left, right)
        return model.sample(p, rig, self.rng) - self.target.offset, model.covariance(p, rig)


class CameraEstimator(Estimator):
    """The vision pipeline: CAMShift in both images, the target shape's image point (the
    sphere-centre correction of a ball), triangulation, stereo size check, the target model's
    offset to the object's position, filter.

    Args:
        target: what to look for (`TargetModel`; the orange ball `BALL` when None).
        tracker_params: thresholds of both trackers.
        noise: noise model giving each measurement's covariance (defaults when None).
        filter_params: tuning of the target filter.
        max_reprojection: largest reprojection error of a valid triangulation [px].
        rate, camera: as for `Estimator`.

    The size check: the two images must imply the same target size at the triangulated point
    within the target's ``max_size_mismatch`` (`size_mismatch`); an occluder closer than the
    target cuts it differently in each image (parallax), which biases the disparity. Whole balls
    on MuJoCo renders differ by at most 0.07 px. Below it, the mismatch m counts as a disparity
    error of the same size: the measurement's covariance is the noise model's with
    sigma_disparity^2 + m^2.

    Other things of the target's colour (a distractor): on the first detection and whenever
    the trackers' pair fails a check, every stereo match of the largest blobs is formed and
    those not of the target's size (`TargetModel.fits`) refused; of several, the nearest to
    the filter's estimate is taken, none while there is no estimate (`_search`).
    """

    name = "camera"
    needs_images = True

    def __init__(
        self,
        *,
        target: TargetModel | None = None,
        tracker_params: TrackerParams | None = None,
        noise: NoiseParams | None = None,
        filter_params: FilterParams | None = None,
        max_reprojection: float = 2.0,
        rate: float = 10.0,
        camera: CameraModel | None = None,
    ):
        super().__init__(rate=rate, camera=camera)
        self.target = target if target is not None else BALL
        self.trackers = tuple(
            CamShiftTracker(self.target.color, shape=self.target.shape, params=tracker_params)
            for _ in range(2)
        )
        self.noise = noise if noise is not None else NoiseParams()
        self.filter = TargetFilter(params=filter_params)
        self.max_reprojection = max_reprojection
        self.last_tracks: tuple[TrackResult, TrackResult] | None = None
        self.last_triangulation: Triangulation | None = None
        self.last_rejected: list[_Match] = []

    def reset(self) -> None:
        """Forget the target, in the trackers too."""
        super().reset()
        for tracker in self.trackers:
            tracker.reset()

    def _measure(
        self,
        truth: np.ndarray | None,
        images: Sequence[np.ndarray] | None,
        poses: tuple[Pose, Pose] | None,
        occluders: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> Measurement:
        pair = _pair(_require(images, "camera", "images"), "images")
        frames = tuple(
            self.camera.check_image(image, name=f"{side} image")
            for image, side in zip(pair, ("left", "right"), strict=True)
        )
        left, right = _require(poses, "camera", "camera_poses")
        masks = (None, None) if occluders is None else occluders
        tracks = (
            self.trackers[0].update(frames[0], masks[0]),
            self.trackers[1].update(frames[1], masks[1]),
        )
        self.last_tracks, self.last_triangulation, self.last_rejected = tracks, None, []
        match = self._match(tracks, left, right)
        first = self.filter is None or self.filter.position is None
        if first or match is None or not self.target.fits(match.size):
            match = self._search(frames, masks, left, right)
        if match is None:
            return None
        self.last_tracks, self.last_triangulation = match.tracks, match.triangulation
        sigma = math.hypot(self.noise.sigma_disparity, match.mismatch)
        noise = replace(self.noise, sigma_disparity=sigma)
        model = _noise_model(self.camera, noise, left, right)
        p_world = match.triangulation.p_world
        return p_world - self.target.offset, model.covariance(p_world, rig_pose(left, right))

    def _match(
        self, tracks: tuple[TrackResult, TrackResult], left: Pose, right: Pose
    ) -> _Match | None:
        """The stereo match of a blob in each image, if both are whole, triangulate and agree
        on the target's size (`size_mismatch`); None otherwise."""
        if not all(track.found for track in tracks):
            return None
        uv_left, uv_right = (self._image_point(track) for track in tracks)
        result = triangulate(
            self.camera, uv_left, uv_right, left, right, max_reprojection=self.max_reprojection
        )
        self.last_triangulation = result
        if not result.valid:
            return None
        mismatch = self.size_mismatch(tracks, result.p_world, left, right)
        if mismatch > self.target.max_size_mismatch:
            return None
        distance = float(np.linalg.norm(result.p_world - pose_rt(left)[1]))
        uv = np.asarray(tracks[0].uv, dtype=float)
        size = self.target.shape.size(self.camera, uv, tracks[0].radius, distance)
        return _Match(tracks, result, mismatch, size)

    def _search(
        self,
        frames: Sequence[np.ndarray],
        masks: Sequence[np.ndarray | None],
        left: Pose,
        right: Pose,
    ) -> _Match | None:
        """The target among every stereo match of the blobs of its colour and shape: those of
        its size (`TargetModel.fits`); of several, the nearest to the filter's estimate, or none
        while there is no estimate (ambiguous). The trackers lock on the match taken; the
        matches refused are kept in ``last_rejected``."""
        found = [
            [c for c in tracker.candidates(frame, mask)[:_CANDIDATES] if c.found]
            for tracker, frame, mask in zip(self.trackers, frames, masks, strict=True)
        ]
        matches = [
            match
            for pair in itertools.product(found[0], found[1])
            if (match := self._match(pair, left, right)) is not None
        ]
        fitting = [m for m in matches if self.target.fits(m.size)]
        self.last_rejected = [m for m in matches if not self.target.fits(m.size)]
        estimate = None if self.filter is None else self.filter.position
        if not fitting or (estimate is None and len(fitting) > 1):
            self.last_rejected += fitting
            return None
        if estimate is not None:
            fitting.sort(
                key=lambda m: float(np.linalg.norm(m.object_position(self.target) - estimate))
            )
        match, self.last_rejected = fitting[0], self.last_rejected + fitting[1:]
        for tracker, track in zip(self.trackers, match.tracks, strict=True):
            tracker.lock(track)
        return match

    def size_mismatch(
        self, tracks: tuple[TrackResult, TrackResult], p_world: np.ndarray, left: Pose, right: Pose
    ) -> float:
        """How differently large the two images see the target at the triangulated point [px]:
        each camera's distance and blob give a target size [m] (`TargetShape.size`: for a
        sphere, d sin(alpha) with its angular radius alpha from `CameraModel.sphere_fit`);
        their difference, seen from the left camera's distance."""
        sizes, distances = [], []
        for track, T in zip(tracks, (left, right), strict=True):
            distance = float(np.linalg.norm(p_world - pose_rt(T)[1]))
            uv = np.asarray(track.uv, dtype=float)
            sizes.append(self.target.shape.size(self.camera, uv, track.radius, distance))
            distances.append(distance)
        return self.camera.fx * abs(sizes[0] - sizes[1]) / distances[0]

    def _image_point(self, track: TrackResult) -> np.ndarray:
        uv = np.asarray(track.uv, dtype=float)
        return self.target.shape.image_point(self.camera, uv, track.radius)


@dataclass(frozen=True, eq=False)
class _Match:
    """A stereo match of one blob in each image: the tracks, their triangulation, how
    differently large they see it [px] and the target size it implies [m]."""

    tracks: tuple[TrackResult, TrackResult]
    triangulation: Triangulation
    mismatch: float
    size: float

    def object_position(self, target: TargetModel) -> np.ndarray:
        """(3,) the object's position [m] if this match is ``target``."""
        return self.triangulation.p_world - target.offset


_CANDIDATES = 4
"""Blobs per image, largest first, that a search pairs (16 triangulations at most)."""


def make_estimator(
    name: str,
    *,
    rate: float = 10.0,
    camera: CameraModel | None = None,
    seed: int | None = None,
    noise: NoiseParams | None = None,
    filter_params: FilterParams | None = None,
    target: TargetModel | None = None,
) -> Estimator:
    """The estimator called ``name`` (one of `ESTIMATORS`); options that do not apply to it
    (``seed``, ``noise`` and ``target`` for ``ideal``) are ignored."""
    if name == "ideal":
        return IdealEstimator(rate=rate, camera=camera)
    if name == "noisy":
        return NoisyEstimator(
            noise=noise,
            seed=seed,
            filter_params=filter_params,
            target=target,
            rate=rate,
            camera=camera,
        )
    if name == "camera":
        return CameraEstimator(
            target=target, noise=noise, filter_params=filter_params, rate=rate, camera=camera
        )
    raise UnknownChoice("perception", name, ESTIMATORS)


def _noise_model(
    camera: CameraModel, noise: NoiseParams, T_world_left: Pose, T_world_right: Pose
) -> StereoNoiseModel:
    """The noise model of the rig at its current baseline (distance between the centres)."""
    baseline = float(np.linalg.norm(pose_rt(T_world_left)[1] - pose_rt(T_world_right)[1]))
    return StereoNoiseModel.for_camera(camera, baseline=baseline, params=noise)


def _require(value: Any, estimator: str, what: str) -> Any:
    if value is None:
        raise InvalidInput(f"{estimator} perception needs {what}")
    return value


def _pair(values: Sequence[Any], what: str) -> tuple[Any, Any]:
    if len(values) != 2:
        raise InvalidInput(f"{what} must be a (left, right) pair, got {len(values)} items")
    return values[0], values[1]


def _point(value: ArrayLike, what: str) -> np.ndarray:
    p = np.asarray(value, dtype=float)
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise InvalidInput(f"{what} must be 3 finite numbers [m], got {np.shape(value)}")
    return p.copy()
