"""Preview gains: the published jrl-walkgen reference, the control law's closed loop, inputs."""

from __future__ import annotations

import math

import numpy as np
import pytest

from locoman.errors import InvalidInput
from locoman.walking import preview_gains


def test_reproduces_jrl_walkgen_reference_within_0_1_percent():
    gains = preview_gains(0.814, 0.005, 1.6)
    expected = {
        "ks": (gains.ks, 618.7),
        "kx0": (gains.kx[0], 72719.0),
        "kx1": (gains.kx[1], 21550.0),
        "kx2": (gains.kx[2], 177.01),
        "f0": (gains.f[0], 618.7),
        "f1": (gains.f[1], 777.51),
        "f2": (gains.f[2], 952.26),
        "f_last": (gains.f[-1], 5.0282),
    }
    for name, (got, reference) in expected.items():
        assert got == pytest.approx(reference, rel=1e-3), name
    assert gains.f.shape == (320,)
    assert gains.kx.shape == (3,)
    assert gains.f[0] == gains.ks


def test_infinite_horizon_gains_sum_to_the_position_feedback():
    # the remainder `terminal` is what the 1.6 s window leaves out; a long window leaves ~nothing
    short, long = preview_gains(0.814, 0.005, 1.6), preview_gains(0.814, 0.005, 6.0)
    assert short.terminal == pytest.approx(287.17, rel=1e-3)
    assert abs(long.terminal) < 1e-3 * short.terminal
    assert long.f[:320] == pytest.approx(short.f)


def test_gains_are_cached_and_read_only():
    gains = preview_gains(0.814, 0.005, 1.6)
    assert preview_gains(0.814, 0.005, 1.6, q=1.0, r=1e-6, g=9.81) is gains
    assert preview_gains(0.814, 0.005, 1.6, r=1e-5) is not gains
    with pytest.raises(ValueError):
        gains.f[0] = 0.0


def _zmp_step_response(zc: float, dt: float, step_time: float, duration: float):
    """The documented law, u = -ks sum(e) - kx x + sum_j f[j-1] p_ref(k+j), on a model written
    here, from rest, for a ZMP reference stepping from 0 to 0.1 m at step_time."""
    gains = preview_gains(zc, dt, 1.6)
    a = np.array([[1.0, dt, dt * dt / 2], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
    b = np.array([dt**3 / 6, dt * dt / 2, dt])
    c = np.array([1.0, 0.0, -zc / 9.81])
    n, horizon = round(duration / dt), len(gains.f)
    reference = np.where(np.arange(n + horizon + 1) * dt >= step_time - 1e-9, 0.1, 0.0)
    x, error_sum = np.zeros(3), 0.0
    t, zmp, com = np.arange(1, n + 1) * dt, np.empty(n), np.empty((n, 3))
    for k in range(n):
        error_sum += c @ x - reference[k]
        u = -gains.ks * error_sum - gains.kx @ x + gains.f @ reference[k + 1 : k + 1 + horizon]
        x = a @ x + b * u
        zmp[k], com[k] = c @ x, x
    return t, zmp, com


def test_closed_loop_tracks_a_zmp_step_with_preview():
    t, zmp, com = _zmp_step_response(zc=0.7, dt=0.01, step_time=3.0, duration=9.0)
    before, after = t < 2.95, t >= 3.1
    # anticipation: the CoM is halfway when the ZMP steps, the ZMP only dips a little before
    assert com[np.argmin(abs(t - 3.0)), 0] == pytest.approx(0.05, abs=0.01)
    assert np.abs(zmp[before]).max() < 0.005
    assert np.max(abs(zmp[after] - 0.1)) < 0.01
    settled = t >= 3.0 + 1.6
    assert np.max(abs(zmp[settled] - 0.1)) < 1e-5
    assert abs(com[settled][0, 0] - 0.1) < 1e-3
    assert abs(com[-1, 0] - 0.1) < 1e-5 and abs(com[-1, 1]) < 1e-5 and abs(zmp[-1] - 0.1) < 1e-7


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ({"dt": 0.0}, "dt must be positive [s], got 0.0"),
        ({"dt": -0.005}, "dt must be positive [s], got -0.005"),
        ({"horizon": 0.004}, "horizon (0.004 s) must be at least dt (0.005 s)"),
        ({"zc": math.nan}, "zc must be a finite number [m], got nan"),
        ({"zc": "0.8"}, "zc must be a finite number [m], got '0.8'"),
        ({"q": 0.0}, "q must be positive (weight), got 0.0"),
        ({"r": -1.0}, "r must be positive (weight), got -1.0"),
        ({"g": math.inf}, "g must be a finite number [m/s²], got inf"),
    ],
)
def test_bad_parameters_are_rejected_with_a_clear_message(arguments, message):
    parameters = {"zc": 0.814, "dt": 0.005, "horizon": 1.6} | arguments
    with pytest.raises(InvalidInput) as error:
        preview_gains(
            parameters.pop("zc"), parameters.pop("dt"), parameters.pop("horizon"), **parameters
        )
    assert str(error.value) == message
