"""The run's recorder: one trace sample per control period, measured on the simulated robot."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from locoman.geometry import polygon_margin
from locoman.planning import Footstep
from locoman.robots import SIDES, Robot
from locoman.scenarios.result import Trace
from locoman.sim.protocol import Simulator
from locoman.tasks.both_hands import palm_point
from locoman.walking import WalkSample


class Recorder:
    """Collects a run's trace, one sample per control period, and measures the simulated
    robot (palm point, sole poses) on its own Pinocchio data (the controller owns
    ``robot.data``)."""

    def __init__(self, robot: Robot):
        self.robot = robot
        self.data = robot.model.createData()  # the controller owns robot.data
        self.soles = {side: robot.frame_id(robot.sole_frame(side)) for side in SIDES}
        self.rows: dict[str, list] = {
            name: [] for name in Trace.__dataclass_fields__ if name != "joint_names"
        }

    def palm(self, q: np.ndarray, hand: str) -> np.ndarray:
        """(3,) world position of the ``hand``'s palm point at ``q`` (`palm_point`) [m]."""
        pin.framesForwardKinematics(self.robot.model, self.data, q)
        return palm_point(self.robot, self.data, hand)

    def sole_pose(self, q: np.ndarray, side: str) -> Footstep:
        """Where the ``side`` sole is at ``q``: centre on the ground and heading."""
        pin.framesForwardKinematics(self.robot.model, self.data, q)
        M = self.data.oMf[self.soles[side]]
        yaw = math.atan2(M.rotation[1, 0], M.rotation[0, 0])
        return Footstep.at(side, np.array([M.translation[0], M.translation[1], yaw]))

    def add(
        self,
        q: np.ndarray,
        sample: WalkSample,
        sim: Simulator,
        *,
        hand_error: float,
        posture_error: float,
        hand_active: bool,
    ) -> None:
        """Append the sample of one control period: the measured configuration ``q`` (nq,)
        taken before the period, the reference ``sample`` tracked, the simulator's ZMP and
        support polygon after it, and the controller's errors [m, rad]."""
        robot, data = self.robot, self.data
        com = pin.centerOfMass(robot.model, data, q, False)
        pin.updateFramePlacements(robot.model, data)
        zmp, polygon = sim.zmp(), sim.support_polygon()
        margin = math.nan
        if zmp is not None and len(polygon) >= 3:
            margin = polygon_margin(polygon, zmp[:2])  # a simulator's polygon is a hull
        joints = q[7:]
        r = self.rows
        r["t"].append(sample.t)
        r["com"].append(np.array(com))
        r["com_ref"].append(sample.com)
        r["zmp_ref"].append(sample.zmp_ref)
        r["zmp"].append(zmp[:2] if zmp is not None else np.full(2, math.nan))
        r["zmp_margin"].append(margin)
        r["base_z"].append(float(q[2]))
        r["support"].append(sample.support)
        r["left_sole"].append(np.array(data.oMf[self.soles["left"]].translation))
        r["right_sole"].append(np.array(data.oMf[self.soles["right"]].translation))
        r["hand_error"].append(hand_error)
        r["posture_error"].append(posture_error)
        r["hand_active"].append(hand_active)
        r["joint_margin"].append(
            float(min(np.min(joints - robot.lower_limits), np.min(robot.upper_limits - joints)))
        )
        r["q"].append(np.array(q, dtype=float))

    def trace(self) -> Trace:
        """The samples so far as a `Trace`."""
        r = self.rows
        arrays = {
            name: np.array(values, dtype=bool if name == "hand_active" else float)
            for name, values in r.items()
            if name != "support"
        }
        for name, width in (("com", 3), ("com_ref", 3), ("zmp_ref", 2), ("zmp", 2)):
            arrays[name] = arrays[name].reshape(-1, width)
        for name in ("left_sole", "right_sole"):
            arrays[name] = arrays[name].reshape(-1, 3)
        arrays["q"] = arrays["q"].reshape(-1, self.robot.nq)
        return Trace(support=list(r["support"]), joint_names=self.robot.joint_names, **arrays)
