"""The reach's palm correction (the measured palm's offset from the controller's, taken at every
perception update) is cut to ``reach_bound``: a real palm that does not follow the controller's
winds it up no farther (docs/reliability.md class 99)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from locoman.scenarios.phases.reach import ReachPhase
from locoman.scenarios.settings import ControlSettings


class _Hand:
    """The controller's hand: where the reach last aimed it (a controller that arrives)."""

    def __init__(self, palm: np.ndarray):
        self.palm = palm

    def set_hand_target(self, target: np.ndarray, orientation: object = None) -> None:
        self.palm = np.array(target, dtype=float)


def _reach(planned: np.ndarray, hand: _Hand) -> SimpleNamespace:
    """The part of a `ReachPhase` that `ReachPhase._aim` reads (a target that stays put)."""
    loop = SimpleNamespace(settings=ControlSettings(), controller=hand)
    sensing = SimpleNamespace(scenario=SimpleNamespace(orientation=None))
    return SimpleNamespace(loop=loop, planned=planned, rolls=False, armed=True, sensing=sensing)


def _draw(rng: np.random.Generator, low: float, high: float) -> np.ndarray:
    """(3,) [m] a random direction times a length drawn in [low, high]."""
    direction = rng.normal(size=3)
    return direction / np.linalg.norm(direction) * rng.uniform(low, high)


def test_a_real_palm_that_does_not_follow_winds_the_correction_up_no_farther_than_the_bound():
    rng = np.random.default_rng(99)
    bound = ControlSettings().reach_bound
    for _ in range(20):
        planned = np.array([rng.uniform(0.3, 2.0), rng.uniform(-0.5, 0.5), rng.uniform(0.1, 1.2)])
        goal = planned + _draw(rng, 0.0, bound)
        real = goal + _draw(rng, 0.002, 0.01)  # held off the goal: contact, a joint on its limit
        hand = _Hand(goal.copy())
        reach = _reach(planned, hand)
        for update in range(300):  # 30 s of 10 Hz updates
            ReachPhase._aim(reach, 0.1 * update, goal, real - hand.palm)  # type: ignore[arg-type]
            assert np.linalg.norm(hand.palm - goal) <= bound * (1 + 1e-12)


def test_a_correction_within_the_bound_is_taken_whole():
    rng = np.random.default_rng(990)
    bound = ControlSettings().reach_bound
    for _ in range(50):
        planned = np.array([rng.uniform(0.3, 2.0), rng.uniform(-0.5, 0.5), rng.uniform(0.1, 1.2)])
        goal = planned + _draw(rng, 0.0, 0.9 * bound)
        correction = _draw(rng, 0.0, bound)
        hand = _Hand(goal.copy())
        ReachPhase._aim(_reach(planned, hand), 0.0, goal, correction)  # type: ignore[arg-type]
        assert np.array_equal(hand.palm, goal - correction)  # to the bit, as before
