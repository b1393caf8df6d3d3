"""pink (`pin-pink`, weighted tasks, one QP per tick through qpsolvers and DAQP) on locoman's
Pinocchio model: soles 6D, CoM, waist orientation, palm position, posture (every joint: pink's
posture task has one weight), joint position and velocity limits (pink's defaults, from the
model). pink has no gaze or angular-momentum task. locoman's gains [1/s] are pink's per-tick
gains (``gain * dt``).
"""

from __future__ import annotations

import numpy as np

from locoman.bench.contender import WEIGHTS
from locoman.control import Gains
from locoman.geometry import yaw_rotation
from locoman.robots import Robot
from locoman.walking import WalkSample


class PinkContender:
    """pink + DAQP (`contender.Contender`)."""

    law = "pink+daqp"
    package = "pink"
    rows = 12 + 3 + 3 + 3 + 32  # feet, CoM, waist, palm, every joint's posture

    def __init__(self, robot: Robot, q: np.ndarray, *, dt: float, gains: Gains):
        import pink
        import pinocchio as pin
        from pink.tasks import ComTask, FrameTask, PostureTask

        self._pink, self._se3, self.dt = pink, pin.SE3, dt
        w = WEIGHTS
        self._feet = {
            side: FrameTask(robot.sole_frame(side), w["feet"], w["feet"], gain=gains.feet * dt)
            for side in ("left", "right")
        }
        self._com = ComTask(w["com"], gain=gains.com * dt)
        self._waist = FrameTask(robot.joint_names[0], 0.0, w["waist"], gain=gains.waist * dt)
        self._hand = FrameTask(robot.palm_frame("right"), w["hand"], 0.0, gain=gains.hand * dt)
        posture = PostureTask(w["posture"], gain=gains.posture * dt)
        posture.set_target(q)
        self._tasks = [*self._feet.values(), self._com, self._waist, self._hand, posture]
        self._configuration = pink.Configuration(robot.model, robot.model.createData(), q)
        self._v = np.zeros(robot.nv)

    def tick(self, sample: WalkSample, target: np.ndarray) -> None:
        se3 = self._se3
        for side, foot in (("left", sample.left), ("right", sample.right)):
            self._feet[side].set_target(se3(yaw_rotation(foot.yaw), np.asarray(foot.position)))
        self._com.set_target(np.asarray(sample.com))
        heading = 0.5 * (sample.left.yaw + sample.right.yaw)
        self._waist.set_target(se3(yaw_rotation(heading), np.zeros(3)))
        self._hand.set_target(se3(np.eye(3), target))
        self._v = self._pink.solve_ik(self._configuration, self._tasks, self.dt, solver="daqp")
        self._configuration.integrate_inplace(self._v, self.dt)

    def configuration(self) -> np.ndarray:
        return np.array(self._configuration.q)

    def velocity(self, q: np.ndarray) -> np.ndarray:
        return np.array(self._v)
