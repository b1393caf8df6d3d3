"""The balloon's landing predictor against the simulated flight (`BalloonFlight`): measurements
of the true flight at the perception's 10 Hz, exact or with noise, and the true point where it
comes down to the catch height."""

from __future__ import annotations

import math

import numpy as np
import pytest

from locoman.scenarios.balloon import BALLOON, DEFAULT_WIND
from locoman.scenarios.landing import WINDOWS, LandingPredictor
from locoman.sim.balloon_flight import BalloonFlight, WindSchedule

RATE = 10.0  # [Hz], the runs' perception rate
HEIGHT = 1.0  # [m]


def _landing(wind: list[tuple[float, float, float]]) -> np.ndarray:
    """(3,) the true centre where the balloon comes down to `HEIGHT` [m]."""
    flight = BalloonFlight(BALLOON, WindSchedule(wind))
    while flight.position[2] > HEIGHT:
        flight.advance(flight.time + 1e-3)
    return flight.position.copy()


def _errors(wind, sigma: float, seed: int = 0, seconds: float = 9.0) -> list[float]:
    """Distance [m] in x, y of the prediction after each measurement to the true landing."""
    truth = _landing(wind)
    flight = BalloonFlight(BALLOON, WindSchedule(wind))
    predictor = LandingPredictor(BALLOON, HEIGHT)
    rng = np.random.default_rng(seed)
    covariance = np.eye(3) * sigma**2 if sigma > 0 else None
    errors = []
    for k in range(1, round(seconds * RATE) + 1):
        flight.advance(k / RATE)
        measured = flight.position + (rng.normal(0.0, sigma, 3) if sigma > 0 else 0.0)
        predictor.observe(k / RATE, measured, covariance)
        errors.append(float(np.linalg.norm(predictor.landing(measured)[:2] - truth[:2])))
    return errors


def _steady(speed: float, heading: float) -> list[tuple[float, float, float]]:
    return [(0.0, speed * math.cos(heading), speed * math.sin(heading))]


@pytest.mark.parametrize("speed", [0.1, 0.2, 0.3])
@pytest.mark.parametrize("heading", [0.0, 2.0, -2.5])
def test_in_a_steady_wind_the_prediction_converges_to_the_true_landing(speed, heading):
    errors = _errors(_steady(speed, heading), sigma=0.0)
    truth = _landing(_steady(speed, heading))
    assert (
        np.linalg.norm(truth[:2] - BALLOON.position[:2]) > 5 * speed
    )  # half a metre and more of drift
    # within the catch tolerance once the wind has been seen 5 s beyond the 1 s blind spot
    # (`confirmed`; held 1 s longer before, 5 s of measurements sufficed; at 0.3 m/s it now
    # takes 5.2 s)
    blind = WINDOWS[-1] * LandingPredictor(BALLOON, HEIGHT).window
    assert max(errors[round((5.0 + blind) * RATE) - 1 :]) < 0.05
    assert errors[-1] < 0.01


@pytest.mark.parametrize("seed", range(3))
def test_with_stereo_noise_it_converges_without_chasing_the_noise(seed):
    # 7 mm per axis: the noise model's depth error at 2 m (its lateral error is 1 mm)
    errors = _errors(_steady(0.2, 1.0), sigma=0.007, seed=seed)
    assert max(errors[79:]) < 0.06  # from 8 s on
    still = _errors([(0.0, 0.0, 0.0)], sigma=0.007, seed=seed)
    assert max(still[49:]) < 0.04  # still air: the release point, not a drift made of noise


def test_in_still_air_it_is_the_current_position():
    predictor = LandingPredictor(BALLOON, HEIGHT)
    flight = BalloonFlight(BALLOON, WindSchedule())
    for k in range(1, 60):
        flight.advance(k / RATE)
        predictor.observe(k / RATE, flight.position.copy(), None)
        landing = predictor.landing(flight.position)
        assert landing[:2] == pytest.approx(flight.position[:2], abs=1e-6)
        assert landing[2] == HEIGHT or k < 4  # at the catch height once it predicts


def test_before_enough_measurements_it_is_the_position_given():
    predictor = LandingPredictor(BALLOON, HEIGHT)
    predictor.observe(0.1, np.array([1.0, 0.2, 2.5]), None)
    point = np.array([1.3, -0.1, 2.4])
    assert predictor.landing(point) == pytest.approx(point)


def test_it_assumes_the_wind_stays_and_follows_a_change():
    # a wind change at 3 s: the prediction made before it is off by its drift, and the later
    # measurements bring the prediction to the new landing point
    wind = [(0.0, 0.2, 0.0), (3.0, 0.0, 0.2)]
    errors = _errors(wind, sigma=0.0)
    assert errors[29] > 0.5  # at 3 s it could not know
    assert max(errors[69:]) < 0.05


def test_a_wind_is_held_only_as_long_as_it_is_known_to_have_blown():
    # the default wind seen from 2.8 s on (MuJoCo's camera at placement 3: the balloon is
    # above the images before): its 0.2 m/s counter-gust from 3 s ends unseen at 4.5 s, when
    # the walk ends. Held as long as it had been fitted (1.7 s) the goal was 38 cm off there;
    # held only until the predictor's 1 s blind spot, at most that gust over 1 s (0.2 m)
    first, end = 2.8, 4.5
    truth = _landing(list(DEFAULT_WIND))
    flight = BalloonFlight(BALLOON, WindSchedule(DEFAULT_WIND))
    predictor = LandingPredictor(BALLOON, HEIGHT)
    blind = WINDOWS[-1] * predictor.window
    for k in range(round(first * RATE), round(end * RATE) + 1):
        flight.advance(k / RATE)
        predictor.observe(k / RATE, flight.position.copy(), None)
        assert predictor.confirmed() <= max(k / RATE - first - blind, 0.0) + 1e-9
    error = float(np.linalg.norm(predictor.landing(flight.position)[:2] - truth[:2]))
    assert error < 0.2


@pytest.mark.parametrize("wind", [[], [(0.0, 0.1, -0.05)]])
def test_its_arrival_is_when_the_flight_comes_down_to_the_catch_height(wind):
    # `Approach.too_late` compares a walk from the stance with it (docs/reliability.md
    # class 38): still air and a steady wind, exact measurements from 2 s on
    flight = BalloonFlight(BALLOON, WindSchedule(wind))
    predictor = LandingPredictor(BALLOON, HEIGHT)
    assert predictor.arrival() is None
    k = 0
    while flight.position[2] > HEIGHT:
        k += 1
        flight.advance(k / RATE)
        if k >= 2 * RATE:
            predictor.observe(k / RATE, flight.position, None)
        if k == 4 * RATE:
            early = predictor.arrival()
    # within a quarter of a step period early on (the walk's timing is whole steps), and at
    # the end within the predicted flight's integration step
    assert early is not None and abs(early - flight.time) < 0.2
    assert abs(predictor.arrival() - flight.time) < 0.05
