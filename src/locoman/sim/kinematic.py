"""The kinematic simulator: the commanded configuration becomes the state (fast, for tests).

Nothing resists the motion, so the simulator measures what a physical robot would need: the
multibody ZMP of the motion, from the centroidal dynamics. With ``h = (m c', L)`` the centroidal
momentum (linear momentum and angular momentum about the CoM ``c``), the ground pushes with
``f = dh_lin/dt + m g e_z`` and, on flat ground z = 0, the ZMP is

    p_x = c_x - (c_z f_x + dL_y/dt) / f_z,    p_y = c_y - (c_z f_y - dL_x/dt) / f_z.

``h`` is Pinocchio's centroidal momentum over each period, evaluated at the period's midpoint
configuration with the period's velocity; its central difference gives ``dh/dt`` at the sample
between two periods. So the ZMP (and the support polygon that goes with it) is that of the
previous sample, one control period behind the configuration. A sole touches the ground when its
four corners are within ``contact_height`` of z = 0; the support polygon is the convex hull of
the touching soles. Nothing can fall in a kinematic world: the robot counts as fallen when its
motion would tip a real one over, the ZMP leaving the support polygon by more than
``zmp_tolerance`` (or no sole on the ground). A bent-over posture is no fall here.
Spherical objects (balls, balloons) can be grasped: a held object moves rigidly with the palm;
a door's handle can be grasped: the held leaf turns with the palm (`KinematicDoor`); others stay
where they are.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from locoman.constants import GRAVITY
from locoman.errors import InvalidInput, UnknownChoice
from locoman.geometry import convex_hull, polygon_margin
from locoman.robots import SIDES, Robot
from locoman.sim.kinematic_door import KinematicDoor
from locoman.sim.monitor import SimStatus, tilt
from locoman.sim.objects import Door, ObjectState, SceneObject
from locoman.sim.params import SimParams
from locoman.tasks.footprint import sole_corners


class KinematicSim:
    """Kinematic simulation of ``robot`` among ``objects``.

    Args:
        robot: the robot.
        objects: scene objects (static unless held).
        params: loop parameters (``control_period``, ``grasp_tolerance``).
        contact_height: a sole corner this close to the ground touches it [m].
        zmp_tolerance: the robot falls when the ZMP is farther than this outside the support
            polygon [m].
    """

    def __init__(
        self,
        robot: Robot,
        objects: Sequence[SceneObject] | None = None,
        *,
        params: SimParams | None = None,
        contact_height: float = 1e-3,
        zmp_tolerance: float = 0.01,
    ):
        self.robot = robot
        self.params = SimParams.for_robot(robot) if params is None else params
        self.dt = self.params.control_period
        self.contact_height = float(contact_height)
        self.zmp_tolerance = float(zmp_tolerance)
        self.objects = {o.name: o for o in objects or ()}
        self._data = robot.model.createData()  # the controller owns robot.data
        self._soles = {side: robot.frame_id(robot.sole_frame(side)) for side in SIDES}
        self._palms = {side: robot.frame_id(robot.palm_frame(side)) for side in SIDES}
        corners = sole_corners(robot.description.sole)
        self._corners = np.column_stack([corners, np.zeros(len(corners))])  # in the sole frame
        self.reset()

    # -- state ---------------------------------------------------------------------------------
    def reset(self, q: np.ndarray | None = None, *, v: np.ndarray | None = None) -> None:
        """The robot at ``q`` (half-sitting) moving at ``v`` (still), objects back in place,
        hands empty, clocks and flags cleared."""
        robot = self.robot
        self._q = robot.half_sitting() if q is None else self._vector(q, robot.nq, "q")
        self._q[3:7] /= np.linalg.norm(self._q[3:7])
        self._v = np.zeros(robot.nv) if v is None else self._vector(v, robot.nv, "v")
        self._momentum = self._centroidal_momentum(self._q, self._v)
        self._positions = {  # objects with a 3D position (a table's is on the ground: 2D)
            name: np.array(position, dtype=float)
            for name, o in self.objects.items()
            if len(position := getattr(o, "position", ())) == 3
        }
        self._velocities = {name: np.zeros(3) for name in self._positions}
        self._doors = {n: KinematicDoor(o) for n, o in self.objects.items() if isinstance(o, Door)}
        self._held: dict[str, tuple[str, np.ndarray]] = {}  # side -> (object, offset from palm)
        self._time = 0.0
        self._wall = 0.0
        self._zmp: np.ndarray | None = None
        self._polygon = self._support(self._q)
        self._status = SimStatus(time=0.0)

    def q_measured(self) -> np.ndarray:
        """The robot's configuration (the last ``q_des``)."""
        return self._q.copy()

    def v_measured(self) -> np.ndarray:
        """The velocity of the last period, ``difference(q_before, q_after) / dt``."""
        return self._v.copy()

    @property
    def time(self) -> float:
        """Simulated time since the last reset [s]."""
        return self._time

    @property
    def base_position(self) -> np.ndarray:
        """World position of the base [m]."""
        return self._q[:3].copy()

    @property
    def base_rotation(self) -> np.ndarray:
        """(3, 3) world orientation of the base."""
        return np.asarray(pin.Quaternion(self._q[3:7]).toRotationMatrix())

    @property
    def base_height(self) -> float:
        """Height of the base above z = 0 [m]."""
        return float(self._q[2])

    @property
    def base_tilt(self) -> float:
        """Angle of the base's z axis from the vertical [rad]."""
        return tilt(self.base_rotation)

    @property
    def status(self) -> SimStatus:
        """Status after the last step (a fall stays latched until `reset`)."""
        return self._status

    @property
    def real_time_factor(self) -> float:
        """Simulated time over wall time spent in `step` since the last reset (0 before any)."""
        return self._time / self._wall if self._wall > 0 else 0.0

    # -- stepping --------------------------------------------------------------------------------
    def step(self, q_des: np.ndarray, *, qd_des: np.ndarray | None = None) -> SimStatus:
        """Move to ``q_des`` (nq,) in one control period; ``qd_des`` is not used (the velocity
        is the one that reaches ``q_des``)."""
        del qd_des
        start = time.perf_counter()
        robot = self.robot
        q_new = self._vector(q_des, robot.nq, "q_des")
        q_new[3:7] /= np.linalg.norm(q_new[3:7])
        q_old = self._q
        v = robot.difference(q_old, q_new) / self.dt
        momentum = self._centroidal_momentum(robot.integrate(q_old, 0.5 * self.dt * v), v)
        self._zmp = self._zmp_at(q_old, (momentum - self._momentum) / self.dt)
        self._polygon = self._support(q_old)
        self._q, self._v, self._momentum = q_new, v, momentum
        self._time += self.dt
        self._move_held()
        self._update_status()
        self._wall += time.perf_counter() - start
        return self._status

    def _centroidal_momentum(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """(6,) linear [kg m/s] then angular momentum about the CoM [kg m^2/s]."""
        h = pin.computeCentroidalMomentum(self.robot.model, self._data, q, v)
        return np.concatenate([h.linear, h.angular])

    def _zmp_at(self, q: np.ndarray, h_dot: np.ndarray) -> np.ndarray | None:
        c = pin.centerOfMass(self.robot.model, self._data, q, False)
        f = h_dot[:3] + np.array([0.0, 0.0, self.robot.mass * GRAVITY])
        if f[2] <= 0.0:  # the robot accelerates down faster than gravity: no contact force
            return None
        x = c[0] - (c[2] * f[0] + h_dot[4]) / f[2]
        y = c[1] - (c[2] * f[1] - h_dot[3]) / f[2]
        return np.array([x, y, 0.0])

    def _support(self, q: np.ndarray) -> np.ndarray:
        """(k, 2) convex hull of the corners of the soles touching the ground at ``q``."""
        pin.framesForwardKinematics(self.robot.model, self._data, q)
        touching = []
        for fid in self._soles.values():
            M = self._data.oMf[fid]
            corners = self._corners @ M.rotation.T + M.translation
            if np.all(np.abs(corners[:, 2]) <= self.contact_height):
                touching.append(corners[:, :2])
        if not touching:
            return np.zeros((0, 2))
        return convex_hull(np.vstack(touching))  # counter-clockwise (Qhull costs 5x more)

    def _update_status(self) -> None:
        if self._status.fallen:
            self._status = SimStatus(
                self._time, True, self._status.fall_reason, self._status.fall_time
            )
            return
        reason = self._tipping()
        fallen = reason is not None
        self._status = SimStatus(self._time, fallen, reason, self._time if fallen else None)

    def _tipping(self) -> str | None:
        """Why the motion would tip the robot over (ZMP out of the support polygon), or None."""
        if len(self._polygon) < 3:
            return "no sole on the ground"
        if self._zmp is None:
            return "the feet carry no weight"
        margin = polygon_margin(self._polygon, self._zmp[:2])
        if margin < -self.zmp_tolerance:
            return f"ZMP {-margin * 100:.1f} cm outside the support polygon"
        return None

    # -- measurements --------------------------------------------------------------------------
    def zmp(self) -> np.ndarray | None:
        """(3,) multibody ZMP of the previous sample on z = 0 [m] (None before the first step
        or when the feet carry nothing)."""
        return None if self._zmp is None else self._zmp.copy()

    def support_polygon(self) -> np.ndarray:
        """(k, 2) support polygon of the previous sample (that of `zmp`), counter-clockwise."""
        return self._polygon.copy()

    def object_state(self, name: str) -> ObjectState:
        """Position and velocity of a scene object (held ones move with the palm); a door's
        leaf, with its hinge angle."""
        if name in self._doors:
            return self._doors[name].state()
        if name not in self._positions:
            raise UnknownChoice("object", name, list(self._positions))
        return ObjectState(
            name=name,
            position=self._positions[name].copy(),
            rotation=np.eye(3),
            velocity=self._velocities[name].copy(),
        )

    def set_object_state(
        self, name: str, position: np.ndarray, velocity: np.ndarray | None = None
    ) -> None:
        """Put the object ``name`` at ``position`` (3,) [m] with ``velocity`` (3,) [m/s] (it
        moves only when moved again: nothing integrates it); a held object is let go."""
        if name not in self._positions:
            raise UnknownChoice("movable object", name, list(self._positions))
        self._positions[name] = self._vector(position, 3, "object position")
        self._velocities[name] = (
            np.zeros(3) if velocity is None else self._vector(velocity, 3, "object velocity")
        )
        for side in [s for s, (held, _) in self._held.items() if held == name]:
            del self._held[side]

    # -- grasping ------------------------------------------------------------------------------
    def _sphere(self, obj: str) -> float:
        """Radius of a graspable (spherical) object [m]."""
        radius = getattr(self.objects.get(obj), "radius", None)
        if radius is None or obj not in self._positions:
            graspable = [n for n, o in self.objects.items() if hasattr(o, "radius")]
            raise UnknownChoice("graspable object", obj, graspable)
        return float(radius)

    def _palm(self, side: str) -> np.ndarray:
        if side not in SIDES:
            raise UnknownChoice("side", side, SIDES)
        pin.framesForwardKinematics(self.robot.model, self._data, self._q)
        return np.array(self._data.oMf[self._palms[side]].translation)

    def grasp_distance(self, side: str, obj: str) -> float:
        """Distance from the ``side`` palm point to the surface of ``obj`` [m] (negative
        inside)."""
        if obj in self._doors:
            return self._doors[obj].distance(self._palm(side))
        radius = self._sphere(obj)
        return float(np.linalg.norm(self._palm(side) - self._positions[obj])) - radius

    def grasp(self, side: str, obj: str) -> bool:
        """Hold ``obj`` in the ``side`` hand if the palm is within ``params.grasp_tolerance``
        of its surface and that hand is empty; returns whether ``obj`` is now held by it."""
        if side in self._held:
            return self._held[side][0] == obj
        if self.grasp_distance(side, obj) > self.params.grasp_tolerance:
            return False
        if obj in self._doors:
            self._doors[obj].grasp(self._palm(side))
            self._held[side] = (obj, np.zeros(3))
            return True
        self._held[side] = (obj, self._positions[obj] - self._palm(side))
        return True

    def release(self, side: str) -> str | None:
        """Open the ``side`` hand; returns what it held."""
        if side not in SIDES:
            raise UnknownChoice("side", side, SIDES)
        held = self._held.pop(side, None)
        if held is not None and held[0] in self._doors:
            self._doors[held[0]].release()
        return None if held is None else held[0]

    def held(self, side: str) -> str | None:
        """What the ``side`` hand holds, or None."""
        if side not in SIDES:
            raise UnknownChoice("side", side, SIDES)
        held = self._held.get(side)
        return None if held is None else held[0]

    def _move_held(self) -> None:
        for name in self._velocities:
            self._velocities[name] = np.zeros(3)
        for side, (name, offset) in self._held.items():
            if name in self._doors:
                self._doors[name].follow(self._palm(side))
                continue
            position = self._palm(side) + offset
            self._velocities[name] = (position - self._positions[name]) / self.dt
            self._positions[name] = position

    # -- helpers -------------------------------------------------------------------------------
    @staticmethod
    def _vector(x: np.ndarray, n: int, what: str) -> np.ndarray:
        arr = np.array(x, dtype=float)
        if arr.shape != (n,):
            raise InvalidInput(f"{what} must have shape ({n},), got {arr.shape}")
        if not np.isfinite(arr).all():
            raise InvalidInput(f"{what} has non-finite entries")
        return arr

    def __repr__(self) -> str:
        return (
            f"KinematicSim({self.robot.description.name!r}, objects={list(self.objects)}, "
            f"dt={self.dt}, t={self._time:.3f})"
        )
