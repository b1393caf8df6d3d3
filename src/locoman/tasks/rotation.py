"""Rotation errors and their Jacobians w.r.t. world-frame angular velocities."""

from __future__ import annotations

import numpy as np
import pinocchio as pin


def rotation_error(
    R_world_frame: np.ndarray, R_world_target: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``e = log3(R_world_frame R_world_target^T)`` (3,) [rad] and the (3, 3) matrices
    ``(J_frame, J_target)`` with ``de = J_frame omega_frame + J_target omega_target`` for
    world-frame angular velocities of the frame and of the target. (``.dot``: on 3x3 arrays
    it costs less than ``@``, and this runs several times per control tick.)"""
    R_e = R_world_frame.dot(R_world_target.T)
    J_log = pin.Jlog3(R_e)
    return pin.log3(R_e), J_log.dot(R_e.T), -J_log


def axis_error(
    R_world_frame: np.ndarray, axis_frame: np.ndarray, axis_world_target: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """``e = R_world_frame axis_frame - axis_world_target`` (3,) (unit vectors; rank 2) and the
    (3, 3) matrix ``M`` with ``de = M omega``: ``d(R a) = omega x (R a)``."""
    a = R_world_frame @ axis_frame
    return a - axis_world_target, -pin.skew(a)
