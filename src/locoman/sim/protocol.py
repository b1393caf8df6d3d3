"""What a simulator offers the scenario runner: `MujocoSim` (physics) and `KinematicSim`."""

from __future__ import annotations

from typing import Protocol

import numpy as np

from locoman.robots import Robot
from locoman.sim.monitor import SimStatus
from locoman.sim.objects import ObjectState
from locoman.sim.params import SimParams


class Simulator(Protocol):
    """A robot among objects, stepped one control period (``params.control_period``) at a time.

    Configurations and velocities follow Pinocchio's conventions (`locoman.robots.Robot`).
    """

    robot: Robot
    params: SimParams

    def reset(self, q: np.ndarray | None = None, *, v: np.ndarray | None = None) -> None:
        """Back to time 0 with the robot at ``q`` (half-sitting) moving at ``v`` (still)."""
        ...

    def step(self, q_des: np.ndarray, *, qd_des: np.ndarray | None = None) -> SimStatus:
        """Advance one control period toward ``q_des`` (nq,) at the joint rates ``qd_des``."""
        ...

    def q_measured(self) -> np.ndarray:
        """(nq,) the robot's configuration."""
        ...

    def v_measured(self) -> np.ndarray:
        """(nv,) the robot's velocity."""
        ...

    @property
    def time(self) -> float:
        """Simulated time since the last reset [s]."""
        ...

    @property
    def base_height(self) -> float:
        """Height of the base above z = 0 [m]."""
        ...

    @property
    def status(self) -> SimStatus:
        """Status after the last step (a fall stays latched until `reset`)."""
        ...

    @property
    def real_time_factor(self) -> float:
        """Simulated time over the wall time spent stepping."""
        ...

    def zmp(self) -> np.ndarray | None:
        """(3,) zero-moment point on the ground [m], or None when the feet carry nothing."""
        ...

    def support_polygon(self) -> np.ndarray:
        """(k, 2) convex hull of the sole contacts, counter-clockwise [m]."""
        ...

    def object_state(self, name: str) -> ObjectState:
        """Pose and velocity of a scene object."""
        ...

    def grasp(self, side: str, obj: str) -> bool:
        """Hold ``obj`` in the ``side`` hand if the palm is close enough; whether it is held."""
        ...

    def grasp_distance(self, side: str, obj: str) -> float:
        """Distance from the ``side`` palm point to the surface of ``obj`` [m]."""
        ...
