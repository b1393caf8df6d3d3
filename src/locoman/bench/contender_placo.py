"""PlaCo (Rhoban, C++; `KinematicsSolver`) on its own model of the robot
(`placo_model.placo_humanoid`): soles 6D as hard tasks (equality constraints), the rest soft
with the weights of `contender.WEIGHTS`: CoM, waist (the free flyer's body) orientation, palm
position, gaze (the gaze frame's optical axis z aligned with the direction to the target, an
`AxisAlignTask`, 2 rows), the upper body's joints toward the posture (20 rows), joint position
and velocity limits (from the URDF). PlaCo has no angular-momentum task here. Its tasks have no
gain: each tick asks for the whole error. The feet, CoM, waist and posture keep that (their
errors stay small); the palm and the gaze get locoman's gains [1/s] through their targets,
moved ``gain * dt`` of the way from where the palm is and the gaze looks (asked the whole way
to a target out of reach, every joint of the upper body swung at its velocity limit, the waist
pitched 1 rad in 0.1 s). The joints locoman locks (the fingers) are masked out.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from locoman.bench.contender import WEIGHTS
from locoman.bench.placo_model import placo_humanoid
from locoman.control import Gains
from locoman.control.controller import upper_body_rows
from locoman.geometry import yaw_rotation
from locoman.robots import SIDES, Robot
from locoman.walking import WalkSample

_OPTICAL_AXIS = np.array([0.0, 0.0, 1.0])  # of the gaze frame (OpenCV: z forward)


class PlacoContender:
    """PlaCo's `KinematicsSolver`, hard soles (`contender.Contender`)."""

    law = "placo"
    package = "placo"
    rows = 12 + 3 + 3 + 3 + 2 + 20  # feet, CoM, waist, palm, gaze, upper-body posture

    def __init__(self, robot: Robot, q: np.ndarray, *, dt: float, gains: Gains):
        import placo

        model = placo_humanoid(robot)
        joints = robot.actuated_joint_names
        self._q_index = np.array([model.get_joint_offset(name) for name in joints])
        self._v_index = np.array([model.get_joint_v_offset(name) for name in joints])
        state = np.array(model.state.q)
        state[:7] = q[:7]
        state[self._q_index] = q[7:]
        model.state.q = state
        model.update_kinematics()
        solver = placo.KinematicsSolver(model)
        solver.dt = dt
        solver.enable_joint_limits(True)
        solver.enable_velocity_limits(True)
        for name in robot.description.locked_joints:
            solver.mask_dof(name)
        w = WEIGHTS
        self._feet = {}
        for side in SIDES:
            frame = robot.sole_frame(side)
            self._feet[side] = solver.add_frame_task(frame, model.get_T_world_frame(frame))
            self._feet[side].configure(f"{side} sole", "hard", 1.0, 1.0)
        self._com = _soft(solver.add_com_task(np.array(model.com_world())), "com", w["com"])
        waist = solver.add_orientation_task("trunk", np.eye(3))
        self._waist = _soft(waist, "waist", w["waist"])
        palm = solver.add_position_task(robot.palm_frame("right"), np.zeros(3))
        self._hand = _soft(palm, "hand", w["hand"])
        gaze = solver.add_axisalign_task("gaze", _OPTICAL_AXIS, _OPTICAL_AXIS)
        self._gaze = _soft(gaze, "gaze", w["gaze"])
        posture = solver.add_joints_task()
        upper = upper_body_rows(robot)
        posture.set_joints({joints[i]: float(q[7 + i]) for i in upper})
        _soft(posture, "posture", w["posture"])
        self._model, self._solver, self.dt = model, solver, dt
        self._palm = robot.palm_frame("right")
        self._hand_step, self._gaze_step = gains.hand * dt, gains.gaze * dt
        self._dq = np.zeros(np.array(model.state.qd).size)

    def tick(self, sample: WalkSample, target: np.ndarray) -> None:
        model = self._model
        model.update_kinematics()
        for side, foot in (("left", sample.left), ("right", sample.right)):
            pose = np.eye(4)
            pose[:3, :3] = yaw_rotation(foot.yaw)
            pose[:3, 3] = foot.position
            self._feet[side].T_world_frame = pose
        self._com.target_world = sample.com
        self._waist.R_world_frame = yaw_rotation(0.5 * (sample.left.yaw + sample.right.yaw))
        palm = model.get_T_world_frame(self._palm)[:3, 3]
        self._hand.target_world = palm + self._hand_step * (target - palm)
        gaze = model.get_T_world_frame("gaze")
        axis = gaze[:3, 2]
        sight = target - gaze[:3, 3]
        aim = axis + self._gaze_step * (sight / np.linalg.norm(sight) - axis)
        self._gaze.targetAxis_world = aim / np.linalg.norm(aim)
        self._dq = self._solver.solve(True)

    def configuration(self) -> np.ndarray:
        state = np.array(self._model.state.q)
        return np.concatenate([state[:7], state[self._q_index]])

    def velocity(self, q: np.ndarray) -> np.ndarray:
        return np.concatenate([self._dq[:6], self._dq[self._v_index]]) / self.dt


def _soft(task: Any, name: str, weight: float) -> Any:
    """``task`` configured soft with ``weight``, named ``name``."""
    task.configure(name, "soft", weight)
    return task
