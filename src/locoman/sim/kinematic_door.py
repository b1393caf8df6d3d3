"""A door's hinge in the kinematic simulator: the leaf turns only when a hand holds its handle.

Nothing resists the motion in the kinematic world, so a held handle does not pull the palm onto
its arc; the leaf takes the angle that the palm's position gives it instead. At the grasp the
palm's horizontal bearing from the hinge axis, less the leaf's angle, is recorded; afterwards

    angle = atan2(p_y - h_y, p_x - h_x) - bearing offset,

clipped to the hinge's range, with ``p`` the palm point and ``h`` the hinge axis. A palm that
leaves the arc radially (or in height) does not move the leaf: the distance off the arc,
`KinematicDoor.off_arc`, is what a controller tracking the handle leaves undone.
"""

from __future__ import annotations

import math

import numpy as np

from locoman.geometry import yaw_rotation
from locoman.sim.objects import Door, ObjectState

HINGE_RANGE = (-0.1, 2.0)
"""[rad] the hinge's range, that of the MuJoCo door (`Door.add_to`)."""


class KinematicDoor:
    """The hinge angle of ``door`` [rad], closed at start."""

    def __init__(self, door: Door):
        self.door = door
        self.angle = 0.0
        self._offset: float | None = None  # palm bearing minus leaf angle while held [rad]

    def _bearing(self, palm: np.ndarray) -> float:
        hx, hy = self.door.hinge_position
        return math.atan2(float(palm[1]) - hy, float(palm[0]) - hx)

    def distance(self, palm: np.ndarray) -> float:
        """Distance from ``palm`` (3,) to the surface of the handle's bar end on the pulling
        face [m] (the bar's end cap)."""
        end = self.door.handle(self.angle)
        return float(np.linalg.norm(np.asarray(palm, dtype=float) - end)) - Door.HANDLE_RADIUS

    def grasp(self, palm: np.ndarray) -> None:
        """The hand at ``palm`` (3,) [m] takes the handle."""
        self._offset = self._bearing(palm) - self.angle

    def release(self) -> None:
        """The hand lets go: the leaf stays where it is."""
        self._offset = None

    def follow(self, palm: np.ndarray) -> None:
        """The leaf turns with the holding hand's palm at ``palm`` (3,) [m] (no-op if free)."""
        if self._offset is None:
            return
        angle = math.remainder(self._bearing(palm) - self._offset, 2.0 * math.pi)
        self.angle = float(np.clip(angle, *HINGE_RANGE))

    def off_arc(self, palm: np.ndarray) -> float:
        """Distance from ``palm`` (3,) to where the held handle is [m]."""
        return float(np.linalg.norm(np.asarray(palm, dtype=float) - self.door.handle(self.angle)))

    def state(self) -> ObjectState:
        """The leaf's state as MuJoCo reports it: its origin on the hinge axis at the ground,
        its orientation, no velocity, and the hinge angle."""
        x, y = self.door.hinge_position
        return ObjectState(
            name=self.door.name,
            position=np.array([x, y, 0.0]),
            rotation=yaw_rotation(self.door.yaw + self.angle),
            velocity=np.zeros(3),
            angle=self.angle,
        )
