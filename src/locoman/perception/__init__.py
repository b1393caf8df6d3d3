"""Perception: camera model, target models (colour and shape), CAMShift tracker, stereo
triangulation, noise model, target filter.

`make_estimator` builds the estimator that the scenarios run (``ideal``, ``noisy`` or
``camera``); docs/perception.md describes the pipeline and its measured accuracy.
"""

from locoman.perception.camera import CameraModel, Pose, pose_rt, world_to_camera
from locoman.perception.color import BALL_HUE, HANDLE_HUE, ColorModel
from locoman.perception.filter import FilterParams, ReplanTrigger, TargetFilter
from locoman.perception.noise import (
    NoiseParams,
    StereoNoiseModel,
    error_components,
    fit_noise_model,
    target_depth,
)
from locoman.perception.pipeline import (
    ESTIMATORS,
    CameraEstimator,
    Estimate,
    Estimator,
    IdealEstimator,
    NoisyEstimator,
    make_estimator,
)
from locoman.perception.shape import BarShape, RoundShape, TargetShape
from locoman.perception.stereo import StereoStatus, Triangulation, rig_pose, triangulate
from locoman.perception.target import BALL, TargetModel
from locoman.perception.tracker import CamShiftTracker, TrackerParams, TrackResult, TrackStatus

__all__ = [
    "BALL",
    "BALL_HUE",
    "ESTIMATORS",
    "HANDLE_HUE",
    "BarShape",
    "CamShiftTracker",
    "CameraEstimator",
    "CameraModel",
    "ColorModel",
    "Estimate",
    "Estimator",
    "FilterParams",
    "IdealEstimator",
    "NoiseParams",
    "NoisyEstimator",
    "Pose",
    "ReplanTrigger",
    "RoundShape",
    "StereoNoiseModel",
    "StereoStatus",
    "TargetFilter",
    "TargetModel",
    "TargetShape",
    "TrackResult",
    "TrackStatus",
    "TrackerParams",
    "Triangulation",
    "error_components",
    "fit_noise_model",
    "make_estimator",
    "pose_rt",
    "rig_pose",
    "target_depth",
    "triangulate",
    "world_to_camera",
]
