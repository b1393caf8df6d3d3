"""mink (weighted tasks on MuJoCo's kinematics, one QP per tick through qpsolvers and DAQP) on
locoman's MuJoCo model of the robot (`locoman.sim.build.build_model`, the one the simulator
steps: its joints named and ordered as the Pinocchio model's, the operational frames as
sites): soles 6D, CoM, waist (the free flyer's body) orientation, palm position, gaze (the gaze
site's optical axis z on the target, mink's `LookAtTask`), the upper body's joints toward the
posture (20 rows), joint position (`ConfigurationLimit`) and velocity (`VelocityLimit`, the
URDF's) limits. mink has no angular-momentum task. locoman's gains [1/s] are mink's per-tick
gains (``gain * dt``). MuJoCo's free joint differs from Pinocchio's: quaternion w, x, y, z,
and its linear velocity in the world frame.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from locoman.bench.contender import WEIGHTS
from locoman.control import Gains
from locoman.control.controller import upper_body_rows
from locoman.geometry import yaw_rotation
from locoman.robots import SIDES, Robot
from locoman.sim.build import build_model
from locoman.sim.robot_model import robot_names
from locoman.walking import WalkSample

_XYZW_FROM_WXYZ = [0, 1, 2, 4, 5, 6, 3]  # the base part of q between the two conventions
_WXYZ_FROM_XYZW = [0, 1, 2, 6, 3, 4, 5]


class MinkContender:
    """mink + DAQP (`contender.Contender`)."""

    law = "mink+daqp"
    package = "mink"
    rows = 12 + 3 + 3 + 3 + 3 + 20  # feet, CoM, waist, palm, gaze (3 rows, rank 2), posture

    def __init__(self, robot: Robot, q: np.ndarray, *, dt: float, gains: Gains):
        import mink

        model = build_model(robot).model
        self._mink, self._robot, self.dt = mink, robot, dt
        self._configuration = mink.Configuration(model)
        q_mujoco = np.array(q)
        q_mujoco[:7] = q[_WXYZ_FROM_XYZW]
        self._configuration.update(q_mujoco)
        w = WEIGHTS
        self._feet = {
            side: mink.FrameTask(
                robot.sole_frame(side), "site", w["feet"], w["feet"], gain=gains.feet * dt
            )
            for side in SIDES
        }
        self._com = mink.ComTask(w["com"], gain=gains.com * dt)
        root = robot_names(robot).root
        self._waist = mink.FrameTask(root, "body", 0.0, w["waist"], gain=gains.waist * dt)
        self._hand = mink.FrameTask(
            robot.palm_frame("right"), "site", w["hand"], 0.0, gain=gains.hand * dt
        )
        self._gaze = mink.LookAtTask("gaze", "site", cost=w["gaze"], gain=gains.gaze * dt)
        cost = np.zeros(robot.nv)
        cost[6 + upper_body_rows(robot)] = w["posture"]
        posture = mink.PostureTask(model, cost, gain=gains.posture * dt)
        posture.set_target(q_mujoco)
        self._tasks = [
            *self._feet.values(),
            self._com,
            self._waist,
            self._hand,
            self._gaze,
            posture,
        ]
        speed = dict(zip(robot.actuated_joint_names, robot.model.velocityLimit[6:], strict=True))
        self._limits = [mink.ConfigurationLimit(model), mink.VelocityLimit(model, speed)]
        self._v = np.zeros(robot.nv)

    def tick(self, sample: WalkSample, target: np.ndarray) -> None:
        mink = self._mink
        pose, rotation = mink.SE3.from_rotation_and_translation, mink.SO3.from_matrix
        for side, foot in (("left", sample.left), ("right", sample.right)):
            frame = pose(rotation(yaw_rotation(foot.yaw)), np.asarray(foot.position))
            self._feet[side].set_target(frame)
        self._com.set_target(np.asarray(sample.com))
        heading = yaw_rotation(0.5 * (sample.left.yaw + sample.right.yaw))
        self._waist.set_target(pose(rotation(heading), np.zeros(3)))
        self._hand.set_target(mink.SE3.from_translation(target))
        self._gaze.set_target(target)
        configuration = self._configuration
        self._v = mink.solve_ik(configuration, self._tasks, self.dt, "daqp", limits=self._limits)
        configuration.integrate_inplace(self._v, self.dt)

    def configuration(self) -> np.ndarray:
        q = np.array(self._configuration.q)
        q[:7] = q[_XYZW_FROM_WXYZ]
        return q

    def velocity(self, q: np.ndarray) -> np.ndarray:
        v = np.array(self._v)
        v[:3] = pin.Quaternion(q[3:7]).toRotationMatrix().T @ v[:3]
        return v
