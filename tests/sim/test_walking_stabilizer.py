"""The walking stabilizer's DCM feedback: its shift of the commanded CoM against the measured
DCM error, and its bad inputs."""

from __future__ import annotations

import math

import numpy as np
import pytest

from locoman.control import WalkingStabilizer
from locoman.errors import InvalidInput
from locoman.walking import Footstep, PatternGenerator

ZC = 0.78


class _Measured:
    """A robot standing at ``q`` and moving at ``v``, both feet loaded equally."""

    def __init__(self, q: np.ndarray, v: np.ndarray):
        self.q, self.v = q, v

    def q_measured(self) -> np.ndarray:
        return self.q

    def v_measured(self) -> np.ndarray:
        return self.v

    def foot_forces(self) -> dict[str, np.ndarray]:
        return {side: np.array([0.0, 0.0, 306.0]) for side in ("left", "right")}


def _standing(robot, base_velocity: tuple[int, float]):
    """Half-sitting, the base moving along axis ``base_velocity[0]`` at ``[1]`` [m/s]: the
    configuration, the velocity, the CoM and a standing pattern generator under it."""
    q = robot.half_sitting()
    v = np.zeros(robot.nv)
    v[base_velocity[0]] = base_velocity[1]
    com = robot.com(q)
    generator = PatternGenerator(
        Footstep("left", com[0], 0.1, 0.0), Footstep("right", com[0], -0.1, 0.0), zc=ZC
    )
    return q, v, com, generator


def test_the_commanded_com_moves_against_the_measured_dcm_error(robot) -> None:
    # the base (and so the CoM, the joints still) moves forward at 0.1 m/s
    q, v, com, generator = _standing(robot, (0, 0.1))
    stabilizer = WalkingStabilizer(robot, zc=ZC, dcm_gain=0.2, time_constant=0.02)
    measured = _Measured(q, v)
    for _ in range(200):  # 1 s: the error's low-pass filter has settled
        reference = generator.sample()
        sample = stabilizer.correct(reference, measured)
        generator.tick()
    xi_error = (reference.com[:2] - com[:2]) - np.array([0.1, 0.0]) / math.sqrt(9.81 / ZC)
    np.testing.assert_allclose(sample.com[:2] - reference.com[:2], 0.2 * xi_error, atol=1e-9)
    assert sample.com[0] < reference.com[0]  # too fast forward: the command pulls back
    np.testing.assert_allclose(sample.com_velocity, reference.com_velocity)


def test_the_shift_is_bounded(robot) -> None:
    q, v, _, generator = _standing(robot, (1, 2.0))
    stabilizer = WalkingStabilizer(robot, zc=ZC, dcm_gain=1.0, max_shift=0.01)
    for _ in range(100):
        reference = generator.sample()
        sample = stabilizer.correct(reference, _Measured(q, v))
    assert np.linalg.norm(sample.com[:2] - reference.com[:2]) == pytest.approx(0.01)


def test_once_released_the_corrections_fade_to_zero_without_feedback(robot) -> None:
    q, v, _, generator = _standing(robot, (1, 0.3))
    stabilizer = WalkingStabilizer(robot, zc=ZC)
    for _ in range(100):
        reference = generator.sample()
        last = stabilizer.correct(reference, _Measured(q, v))
        generator.tick()
    shift = last.com[:2] - reference.com[:2]
    assert np.linalg.norm(shift) > 1e-3
    stabilizer.release(reference.t, 1.0)
    still = _Measured(q, -3.0 * v)  # the feedback would now push the other way
    shifts = []
    for _ in range(300):  # 1.5 s
        reference = generator.sample()
        sample = stabilizer.correct(reference, still)
        shifts.append(sample.com[:2] - reference.com[:2])
        generator.tick()
    shifts_arr = np.array(shifts)
    np.testing.assert_allclose(shifts_arr[0], shift, rtol=1e-5)  # one tick in: no jump
    along = shifts_arr @ shift / (shift @ shift)  # the fraction of the shift still applied
    assert np.all(np.diff(along) <= 1e-12) and np.all(along >= -1e-12)
    assert np.max(np.abs(np.diff(along))) < 0.01  # smooth: at most 1 % per tick
    np.testing.assert_allclose(shifts_arr[-100:], 0.0, atol=1e-12)  # gone after 1 s


def test_a_release_needs_a_positive_duration(robot) -> None:
    with pytest.raises(InvalidInput, match="release duration"):
        WalkingStabilizer(robot, zc=ZC).release(0.0, 0.0)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"zc": 0.0},
        {"zc": 0.78, "dcm_gain": -1.0},
        {"zc": 0.78, "time_constant": math.nan},
        {"zc": 0.78, "max_shift": -0.1},
        {"zc": 0.78, "dt": 0.0},
    ],
)
def test_bad_parameters_are_invalid_input(robot, kwargs) -> None:
    with pytest.raises(InvalidInput):
        WalkingStabilizer(robot, **kwargs)
