"""The walking stabilizer of a simulated robot: foot force difference control plus divergent
component of motion (DCM) feedback on the pattern's CoM, from the simulator's measurements.

On stiff position servos the robot sways on the compliance of its legs and contacts (a mode
near 3 Hz on JVRC-1): the CoM then follows its reference within 2 mm, yet at that frequency
2 mm of CoM motion is 5 cm of ZMP (``p = c - c'' / omega^2``). Feeding back the measured DCM
``xi = c + c' / omega`` into the commanded CoM damps that sway (`WalkingStabilizer`).

It stabilizes the walk, not the reach that follows (`WalkingStabilizer.release`): with the feet
still and the final CoM over one foot, the force difference control lifts the other foot until
it carries nothing, and the DCM feedback keeps moving the CoM; the free foot tapped between 0
and 150 N, the robot crept about its stance foot by 20 deg in 10 s (wall scenario in MuJoCo),
the palm correction chased the drift and the hand never settled.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Protocol, runtime_checkable

import numpy as np

from locoman.constants import GRAVITY
from locoman.control.profile import smooth_step
from locoman.control.stabilizer import FootForceDifference
from locoman.errors import InvalidInput
from locoman.robots import Robot
from locoman.walking import WalkSample


@runtime_checkable
class MeasuredRobot(Protocol):
    """What the stabilizer reads from a simulator: `locoman.sim.MujocoSim` has it, the
    kinematic simulator (no forces) has not."""

    def q_measured(self) -> np.ndarray: ...

    def v_measured(self) -> np.ndarray: ...

    def foot_forces(self) -> Mapping[str, np.ndarray]: ...


class WalkingStabilizer:
    """Corrects each pattern sample from the measured state before the controller tracks it.

    1. `FootForceDifference` moves the soles' reference heights apart from the measured normal
       forces of the feet.
    2. DCM feedback moves the commanded CoM (x, y) by

           delta = gain e_f,   T de_f/dt = (xi_ref - xi) - e_f,
           xi = c + c' / omega,   omega = sqrt(g / z_c),

       ``c``, ``c'`` the measured CoM and its velocity (from the measured configuration and
       velocity), ``xi_ref`` the same of the sample, ``e_f`` their difference low-passed with
       the time constant ``T`` (the contact impacts make the measured velocity jump);
       ``|delta|`` is bounded by ``max_shift``.

    Args:
        robot: the robot model (its CoM from the measured configuration).
        zc: height of the pattern's cart-table model [m].
        dt: control period [s].
        dcm_gain: ``gain`` [-].
        time_constant: ``T`` [s].
        max_shift: bound of ``|delta|`` [m].
        force_difference: the foot force difference control (default gains if None).
    """

    def __init__(
        self,
        robot: Robot,
        *,
        zc: float,
        dt: float = 0.005,
        dcm_gain: float = 0.15,
        time_constant: float = 0.02,
        max_shift: float = 0.02,
        force_difference: FootForceDifference | None = None,
    ):
        if not (math.isfinite(dt) and dt > 0.0):
            raise InvalidInput(f"dt must be finite and > 0, got {dt}")
        if not (math.isfinite(zc) and zc > 0.0):
            raise InvalidInput(f"zc must be finite and > 0, got {zc}")
        if not (math.isfinite(dcm_gain) and dcm_gain >= 0.0):
            raise InvalidInput(f"dcm_gain must be finite and >= 0, got {dcm_gain}")
        if not (math.isfinite(time_constant) and time_constant >= 0.0):
            raise InvalidInput(f"time_constant must be finite and >= 0, got {time_constant}")
        if not (math.isfinite(max_shift) and max_shift >= 0.0):
            raise InvalidInput(f"max_shift must be finite and >= 0, got {max_shift}")
        self.robot = robot
        self.omega = math.sqrt(GRAVITY / zc)  # [1/s]
        self.dcm_gain = float(dcm_gain)
        self.smoothing = dt / (time_constant + dt)  # of the low-pass filter, per tick
        self.max_shift = float(max_shift)
        self.force_difference = force_difference or FootForceDifference(dt=dt)
        self.error = np.zeros(2)  # e_f [m]
        self.shift = np.zeros(2)  # delta of the last sample [m]
        self._release: tuple[float, float, float, np.ndarray] | None = None

    def release(self, t: float, duration: float) -> None:
        """Stop the feedback at time ``t`` [s]: from then on `correct` takes the corrections of
        the last sample (the soles' offset, the CoM shift) back to zero along a quintic smooth
        step of ``duration`` [s] (no jump of the commanded CoM or soles) and then leaves the
        samples as they are. For the reach after the walk (module docstring)."""
        if not (math.isfinite(duration) and duration > 0.0):
            raise InvalidInput(f"release duration must be finite and > 0 s, got {duration}")
        self._release = (float(t), float(duration), self.force_difference.offset, self.shift.copy())

    def correct(self, sample: WalkSample, sim: MeasuredRobot) -> WalkSample:
        """``sample`` with its soles' heights and its CoM corrected from ``sim``'s
        measurements (taken after its last step); once released, with the fading
        corrections."""
        if self._release is not None:
            return self._fading(sample, *self._release)
        out = self.force_difference.correct(sample, sim.foot_forces())
        q, v = sim.q_measured(), sim.v_measured()
        com_velocity = self.robot.com_jacobian(q) @ v
        com = self.robot.com(q)
        xi = com[:2] + com_velocity[:2] / self.omega
        xi_ref = sample.com[:2] + sample.com_velocity[:2] / self.omega
        self.error = self.error + self.smoothing * ((xi_ref - xi) - self.error)
        shift = self.dcm_gain * self.error
        norm = float(np.linalg.norm(shift))
        if norm > self.max_shift:
            shift *= self.max_shift / norm
        self.shift = shift
        return dataclasses.replace(out, com=out.com + np.array([shift[0], shift[1], 0.0]))

    def _fading(
        self, sample: WalkSample, t0: float, duration: float, offset: float, shift: np.ndarray
    ) -> WalkSample:
        """``sample`` with the fraction still left at its time of the released corrections."""
        left = 1.0 - smooth_step((sample.t - t0) / duration)[0]
        self.shift = left * shift
        half = np.array([0.0, 0.0, 0.5 * left * offset])
        return dataclasses.replace(
            sample,
            com=sample.com + np.array([self.shift[0], self.shift[1], 0.0]),
            left=dataclasses.replace(sample.left, position=sample.left.position + half),
            right=dataclasses.replace(sample.right, position=sample.right.position - half),
        )
