"""Foot force difference control: the stabilizer between the controller and the joint servos.

A stiff position-controlled humanoid cannot share its weight between two feet by position alone:
a swing foot that lands a few millimetres early or late (the servos lag, the robot leans on its
stiff contacts) bounces, carries nothing through the 0.1 s double support, and the ZMP cannot
move to it. Kajita's foot force difference control (Kajita et al., IROS 2010; HRP-2's firmware
stabilizer) moves the soles' reference heights apart until the measured difference of their
normal forces follows the pattern's (`FootForceDifference`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np

from locoman.walking import WalkSample


class FootForceDifference:
    """Soles' reference heights from the measured difference of the feet's normal forces.

    The pattern puts the fraction ``a`` of the load on the left foot: in double support ``a``
    is the position of the ZMP reference between the sole centres (0 at the right one, 1 at the
    left one); in single support it is 1 or 0. With ``F_l``, ``F_r`` the measured normal forces,

        d(dz)/dt = gain * ((F_l - F_r) - (2 a - 1) (F_l + F_r)) - dz / time_constant

    and the left sole's reference rises by ``dz / 2`` while the right one's sinks by as much: a
    foot that carries too little is pushed down, a swing foot that touches early is lifted.

    Args:
        gain: [m/(N s)].
        time_constant: return of ``dz`` to zero [s].
        dt: control period [s].
        max_offset: bound of ``|dz|`` [m].
    """

    def __init__(
        self,
        *,
        gain: float = 2e-4,
        time_constant: float = 0.2,
        dt: float = 0.005,
        max_offset: float = 0.02,
    ):
        self.gain = float(gain)
        self.time_constant = float(time_constant)
        self.dt = float(dt)
        self.max_offset = float(max_offset)
        self.offset = 0.0  # dz [m]

    def correct(self, sample: WalkSample, foot_forces: Mapping[str, np.ndarray]) -> WalkSample:
        """Update ``dz`` from the measured ``foot_forces`` (world forces on each foot [N], by
        side) and return ``sample`` with its soles' heights moved by it."""
        fl, fr = float(foot_forces["left"][2]), float(foot_forces["right"][2])
        if sample.support == "double":
            pl, pr = sample.left.position[:2], sample.right.position[:2]
            d = pl - pr
            a = float(np.clip((sample.zmp_ref - pr) @ d / (d @ d), 0.0, 1.0))
        else:
            a = 1.0 if sample.support == "left" else 0.0
        error = (fl - fr) - (2.0 * a - 1.0) * (fl + fr)
        rate = self.gain * error - self.offset / self.time_constant
        offset = self.offset + rate * self.dt
        self.offset = float(np.clip(offset, -self.max_offset, self.max_offset))
        half = np.array([0.0, 0.0, 0.5 * self.offset])
        left = dataclasses.replace(sample.left, position=sample.left.position + half)
        right = dataclasses.replace(sample.right, position=sample.right.position - half)
        return dataclasses.replace(sample, left=left, right=right)
