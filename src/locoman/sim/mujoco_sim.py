"""The physics simulator: a robot in a scene, driven through its joint position servos.

Configurations and velocities use Pinocchio's conventions (`locoman.robots.Robot`): the free
flyer is x y z qx qy qz qw and its velocity is the base twist (linear, angular) in the base
frame; MuJoCo's free joint is x y z qw qx qy qz with the linear velocity in the world frame.

The configuration, velocity and base pose are those at the end of the last step; quantities
that MuJoCo computes inside a physics step (contact points, site and object poses) are those of
its last physics step, one ``timestep`` earlier; the foot forces and the ZMP are their means over
the physics steps of the last control period (`ContactReader`).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from pathlib import Path

import mujoco
import numpy as np

from locoman.errors import InvalidInput, SimulationDiverged, UnknownChoice
from locoman.robots import Robot
from locoman.sim.build import build_model
from locoman.sim.contacts import ContactReader, ContactSnapshot
from locoman.sim.grasp import Grasps
from locoman.sim.monitor import DivergenceMonitor, SimStatus, fall_reason, tilt
from locoman.sim.objects import Ball, Ground, ObjectState, SceneObject
from locoman.sim.params import SimParams
from locoman.sim.robot_model import robot_names


class MujocoSim:
    """MuJoCo simulation of ``robot`` among ``objects``, stepped one control period at a time.

    Args:
        robot: the robot (its reduced model fixes the joint order of ``q``).
        objects: scene objects; a `Ground` is added unless one is given.
        params: model and loop parameters.
        cache_dir: model cache folder (default ``~/.cache/locoman/mujoco``).
    """

    def __init__(
        self,
        robot: Robot,
        objects: Sequence[SceneObject] | None = None,
        *,
        params: SimParams | None = None,
        cache_dir: Path | None = None,
    ):
        self.robot = robot
        self.params = params or SimParams.for_robot(robot)
        built = build_model(robot, objects, params=self.params, cache_dir=cache_dir)
        self.model: mujoco.MjModel = built.model
        self.objects = {o.name: o for o in built.objects}
        self._scene = built.objects
        self._wind = np.zeros(3)
        self.data = mujoco.MjData(self.model)
        self.names = robot_names(robot)
        m = self.model
        joints = [m.joint(name) for name in self.names.joints]
        self._qadr = np.array([j.qposadr[0] for j in joints])
        self._vadr = np.array([j.dofadr[0] for j in joints])
        self._act = np.array([m.actuator(name).id for name in self.names.joints])
        self._kv_over_kp = m.actuator_biasprm[self._act, 2] / m.actuator_biasprm[self._act, 1]
        self._pin_q = np.array([robot.q_index(n) for n in self.names.joints])
        self._pin_v = np.array([robot.v_index(n) for n in self.names.joints])
        root = m.body(self.names.root)
        self._free_q = int(m.jnt_qposadr[root.jntadr[0]])
        self._free_v = int(m.jnt_dofadr[root.jntadr[0]])
        self.contacts = ContactReader(
            m,
            sole_geoms=self.names.sole_geoms,
            sole_sites={side: robot.sole_frame(side) for side in self.names.sole_geoms},
            robot_root=self.names.root,
            ground_geoms=tuple(o.name for o in built.objects if isinstance(o, Ground)),
        )
        self.grasps = Grasps(
            m,
            palm_geoms=self.names.palm_geoms,
            objects=built.objects,
            tolerance=self.params.grasp_tolerance,
        )
        self._fall_height = self.params.fall_height * float(robot.half_sitting()[2])
        self._divergence = DivergenceMonitor(self.params)
        self._diverged: SimulationDiverged | None = None
        self._status = SimStatus(time=0.0)
        self._snapshot: ContactSnapshot | None = None
        self._wall = 0.0
        self._sim_time = 0.0
        self._target = np.zeros(len(self._act))  # servo targets of the last command [rad]
        self._commanded: np.ndarray | None = None  # base orientation of the last command
        self.reset()

    # -- state in Pinocchio conventions --------------------------------------------------------
    def reset(self, q: np.ndarray | None = None, *, v: np.ndarray | None = None) -> None:
        """Objects back to their initial state, the robot at ``q`` (default half-sitting) with
        velocity ``v`` (default 0), servos on and holding ``q``, hands open, applied forces
        removed, clocks and flags cleared (the wind is kept)."""
        q = self.robot.half_sitting() if q is None else self._vector(q, self.robot.nq, "q")
        v = np.zeros(self.robot.nv) if v is None else self._vector(v, self.robot.nv, "v")
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        self.set_servos(True)
        quat = q[3:7] / np.linalg.norm(q[3:7])
        d.qpos[self._free_q : self._free_q + 3] = q[:3]
        d.qpos[self._free_q + 3 : self._free_q + 7] = [quat[3], quat[0], quat[1], quat[2]]
        d.qpos[self._qadr] = q[self._pin_q]
        R = _quat_to_matrix(quat)
        d.qvel[self._free_v : self._free_v + 3] = R @ v[:3]
        d.qvel[self._free_v + 3 : self._free_v + 6] = v[3:6]
        d.qvel[self._vadr] = v[self._pin_v]
        self._target = q[self._pin_q]
        self._commanded = None
        d.ctrl[self._act] = self._target
        mujoco.mj_forward(m, d)
        self._divergence.reset(d)
        self._diverged = None
        self.contacts.begin_period()
        self._snapshot = None
        self._status = SimStatus(time=float(d.time))
        self._wall = self._sim_time = 0.0

    def q_measured(self) -> np.ndarray:
        """The robot's configuration, Pinocchio order and conventions."""
        d = self.data
        q = np.zeros(self.robot.nq)
        q[:3] = d.qpos[self._free_q : self._free_q + 3]
        w, x, y, z = d.qpos[self._free_q + 3 : self._free_q + 7]
        q[3:7] = [x, y, z, w]
        q[self._pin_q] = d.qpos[self._qadr]
        return q

    def v_measured(self) -> np.ndarray:
        """The robot's velocity: base twist in the base frame [m/s, rad/s], then joint rates."""
        d = self.data
        v = np.zeros(self.robot.nv)
        v[:3] = self.base_rotation.T @ d.qvel[self._free_v : self._free_v + 3]
        v[3:6] = d.qvel[self._free_v + 3 : self._free_v + 6]
        v[self._pin_v] = d.qvel[self._vadr]
        return v

    @property
    def time(self) -> float:
        """Simulated time since the last reset [s]."""
        return float(self.data.time)

    @property
    def base_position(self) -> np.ndarray:
        """World position of the base [m]."""
        return np.array(self.data.qpos[self._free_q : self._free_q + 3])

    @property
    def base_rotation(self) -> np.ndarray:
        """(3, 3) world orientation of the base."""
        R = np.zeros(9)
        mujoco.mju_quat2Mat(R, self.data.qpos[self._free_q + 3 : self._free_q + 7])
        return R.reshape(3, 3)

    @property
    def base_height(self) -> float:
        """Height of the base above z = 0 [m]."""
        return float(self.data.qpos[self._free_q + 2])

    @property
    def base_tilt(self) -> float:
        """Angle of the base's z axis from the vertical [rad]."""
        return tilt(self.base_rotation)

    # -- stepping -----------------------------------------------------------------------------
    def step(self, q_des: np.ndarray, *, qd_des: np.ndarray | None = None) -> SimStatus:
        """Advance one control period with the servos tracking ``q_des`` (a full Pinocchio
        configuration; its free flyer is ignored) and the joint rates ``qd_des`` (a Pinocchio
        velocity, default 0), their targets interpolated linearly over the period's physics
        steps from the last command (first-order hold, as a servo amplifier interpolates its
        set-points; a step change of the targets every period makes the contact forces ripple
        at the control rate). The free flyer's orientation is where the controller means the
        base to be: a tilt beyond ``fall_tilt`` from it is a fall (see `fall_reason`). Returns
        the status; a fall is a flag, a divergence raises `SimulationDiverged` (again on every
        call until `reset`)."""
        if self._diverged is not None:
            raise self._diverged
        q_des = self._vector(q_des, self.robot.nq, "q_des", finite=False)
        quat = q_des[3:7]
        norm = float(np.linalg.norm(quat))
        self._commanded = _quat_to_matrix(quat / norm) if np.isfinite(norm) and norm > 0 else None
        target = q_des[self._pin_q]
        if qd_des is not None:
            qd = self._vector(qd_des, self.robot.nv, "qd_des", finite=False)[self._pin_v]
            target = target + self._kv_over_kp * qd
        bad = ~np.isfinite(target)
        if bad.any():
            joints = [self.names.joints[i] for i in np.flatnonzero(bad)]
            self._diverge(f"non-finite command for {', '.join(joints)}")
        start = time.perf_counter()
        m, d = self.model, self.data
        for obj in self._scene:
            obj.air_forces(m, d, wind=self._wind)
        self.contacts.begin_period()
        previous, n = self._target, self.params.substeps
        for k in range(1, n + 1):
            # first-order hold: the servo targets ramp from the last command to this one
            d.ctrl[self._act] = previous + (k / n) * (target - previous)
            mujoco.mj_step(m, d)
            self.contacts.accumulate(d)
        self._target = target
        reason = self._divergence.check(d)
        if reason is not None:
            self._diverge(reason)
        self._snapshot = None
        status = self._update_status()
        self._wall += time.perf_counter() - start
        self._sim_time += self.params.control_period
        return status

    def _diverge(self, reason: str) -> None:
        self._diverged = SimulationDiverged(reason, time=self.time)
        raise self._diverged

    def _update_status(self) -> SimStatus:
        if not self._status.fallen:
            reason = fall_reason(
                base_height=self.base_height,
                min_height=self._fall_height,
                R_world_base=self.base_rotation,
                ground_touches=self.contacts.ground_touches(self.data),
                params=self.params,
                R_world_commanded=self._commanded,
            )
            if reason is not None:
                self._status = SimStatus(self.time, True, reason, self.time)
                return self._status
        self._status = SimStatus(
            self.time, self._status.fallen, self._status.fall_reason, self._status.fall_time
        )
        return self._status

    @property
    def status(self) -> SimStatus:
        """Status after the last step (a fall stays latched until `reset`)."""
        return self._status

    @property
    def real_time_factor(self) -> float:
        """Simulated time over wall time spent in `step` since the last reset (0 before any)."""
        return self._sim_time / self._wall if self._wall > 0 else 0.0

    def set_servos(self, enabled: bool) -> None:
        """Switch all joint servos on or off (off: the joints are limp)."""
        flag = int(mujoco.mjtDisableBit.mjDSBL_ACTUATION)
        if enabled:
            self.model.opt.disableflags &= ~flag
        else:
            self.model.opt.disableflags |= flag

    def apply_force(self, body: str, force: np.ndarray, *, point: np.ndarray | None = None) -> None:
        """Apply a world-frame force [N] at a world point of ``body`` (default its centre of
        mass) until changed; a zero force removes it."""
        b = self.model.body(body).id
        f = np.asarray(force, dtype=float)
        torque = np.zeros(3)
        if point is not None:
            torque = np.cross(np.asarray(point, dtype=float) - self.data.xipos[b], f)
        self.data.xfrc_applied[b] = np.concatenate([f, torque])

    def set_wind(self, velocity: np.ndarray) -> None:
        """Set the wind (air velocity, world frame) [m/s], felt by objects with air forces
        (the balloon) from the next step on; kept across resets."""
        self._wind = self._vector(velocity, 3, "wind")

    # -- measurements -------------------------------------------------------------------------
    def contact_snapshot(self) -> ContactSnapshot:
        """Foot forces, ZMP, support polygon and ground touches, now."""
        if self._snapshot is None:
            self._snapshot = self.contacts.read(self.data)
        return self._snapshot

    def foot_forces(self) -> dict[str, np.ndarray]:
        """Total force the world applies to each foot, world frame [N] (mean over the last
        control period)."""
        return self.contact_snapshot().foot_forces

    def foot_moments(self) -> dict[str, np.ndarray]:
        """Moment of these forces about each sole's centre, world axes [N m] (same mean)."""
        return self.contact_snapshot().foot_moments

    def zmp(self) -> np.ndarray | None:
        """Zero-moment point from the sole contact forces on the ground [m], or None (mean
        forces over the last control period)."""
        return self.contact_snapshot().zmp

    def support_polygon(self) -> np.ndarray:
        """(k, 2) convex hull of the sole contact points, counter-clockwise [m]."""
        return self.contact_snapshot().support_polygon

    def object_state(self, name: str) -> ObjectState:
        """Pose and velocity of a scene object's main body, and its hinge angle if any."""
        if name not in self.objects:
            raise UnknownChoice("object", name, list(self.objects))
        obj = self.objects[name]
        b = self.model.body(obj.body).id
        velocity = np.zeros(6)
        mujoco.mj_objectVelocity(self.model, self.data, mujoco.mjtObj.mjOBJ_BODY, b, velocity, 0)
        angle = None
        if obj.hinge is not None:
            angle = float(self.data.qpos[self.model.joint(obj.hinge).qposadr[0]])
        return ObjectState(
            name=name,
            position=np.array(self.data.xpos[b]),
            rotation=np.array(self.data.xmat[b]).reshape(3, 3),
            velocity=velocity[3:].copy(),
            angle=angle,
        )

    def set_object_state(
        self, name: str, position: np.ndarray, velocity: np.ndarray | None = None
    ) -> None:
        """Put the object ``name`` at ``position`` (3,) [m], upright, moving at ``velocity``
        (3,) [m/s] (at rest when None); a `Ball` of radius r [m] rolls without slipping:
        angular velocity e_z x v / r [rad/s]. Writes the body's free joint
        (x y z qw qx qy qz; linear velocity in the world, angular in the body frame, here the
        world's), then `mujoco.mj_forward`.

        Raises:
            UnknownChoice: no such object. InvalidInput: bad vectors, or an object without a
                free joint (a table, a door).
        """
        if name not in self.objects:
            raise UnknownChoice("object", name, list(self.objects))
        p = self._vector(position, 3, "object position")
        v = np.zeros(3) if velocity is None else self._vector(velocity, 3, "object velocity")
        obj = self.objects[name]
        body = self.model.body(obj.body)
        joint = int(body.jntadr[0])
        if body.jntnum[0] != 1 or self.model.jnt_type[joint] != mujoco.mjtJoint.mjJNT_FREE:
            raise InvalidInput(f"object {name!r} has no free joint: it cannot be moved")
        qadr, vadr = int(self.model.jnt_qposadr[joint]), int(self.model.jnt_dofadr[joint])
        spin = np.cross([0.0, 0.0, 1.0], v) / obj.radius if isinstance(obj, Ball) else np.zeros(3)
        self.data.qpos[qadr : qadr + 7] = [*p, 1.0, 0.0, 0.0, 0.0]
        self.data.qvel[vadr : vadr + 6] = [*v, *spin]
        mujoco.mj_forward(self.model, self.data)

    # -- grasping -----------------------------------------------------------------------------
    def grasp(self, side: str, obj: str) -> bool:
        """Weld ``obj`` to the ``side`` hand if the palm is within
        ``params.grasp_tolerance`` of its surface; returns whether it is held."""
        return self.grasps.grasp(self.data, side, obj)

    def release(self, side: str) -> str | None:
        """Open the ``side`` hand; returns what it held."""
        return self.grasps.release(self.data, side)

    def held(self, side: str) -> str | None:
        """What the ``side`` hand holds, or None."""
        return self.grasps.held(self.data, side)

    def grasp_distance(self, side: str, obj: str) -> float:
        """Distance from the ``side`` palm point to the surface of ``obj`` [m]."""
        return self.grasps.distance(self.data, side, obj)

    # -- helpers ------------------------------------------------------------------------------
    @staticmethod
    def _vector(x: np.ndarray, n: int, what: str, *, finite: bool = True) -> np.ndarray:
        arr = np.asarray(x, dtype=float)
        if arr.shape != (n,):
            raise InvalidInput(f"{what} must have shape ({n},), got {arr.shape}")
        if finite and not np.isfinite(arr).all():
            raise InvalidInput(f"{what} has non-finite entries")
        return arr

    def __repr__(self) -> str:
        return (
            f"MujocoSim({self.robot.description.name!r}, objects={list(self.objects)}, "
            f"dt={self.params.timestep}, control={self.params.control_period}, t={self.time:.3f})"
        )


def _quat_to_matrix(q_xyzw: np.ndarray) -> np.ndarray:
    R = np.zeros(9)
    x, y, z, w = q_xyzw
    mujoco.mju_quat2Mat(R, np.array([w, x, y, z]))
    return R.reshape(3, 3)
