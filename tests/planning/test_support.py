"""The default support foot of a plan from a stance (`default_support`).

docs/reliability.md, class 18: from a stance with the right foot 0.29 m ahead, the plan's first
step swung the front foot; the CoM went over the rear foot and, the upper body's CoM lying ahead
of the pelvis, the front knee straightened to 0.1 rad before lift-off: the robot fell.
"""

from __future__ import annotations

import numpy as np
import pytest

from locoman.geometry import stance_midpoint
from locoman.planning.entry import default_support

STAGGER = 0.15  # [m]


def _feet(lead: float, yaw: float) -> dict[str, np.ndarray]:
    """Feet 0.19 m apart at heading ``yaw`` [rad], the right one ``lead`` [m] ahead."""
    c, s = np.cos(yaw), np.sin(yaw)
    forward, left = np.array([c, s]), np.array([-s, c])
    right = np.array([0.4, 0.2]) - 0.095 * left + lead * forward
    return {
        "left": np.array([*(np.array([0.4, 0.2]) + 0.095 * left), yaw]),
        "right": np.array([*right, yaw]),
    }


@pytest.mark.parametrize("yaw", [0.0, 0.87, -2.5])
@pytest.mark.parametrize("bearing", [0.0, 1.2, -1.2])
@pytest.mark.parametrize("hand", ["left", "right", "both"])
@pytest.mark.parametrize("lead", [0.29, -0.29, 0.16])
def test_the_front_foot_of_a_staggered_stance_supports(yaw, bearing, hand, lead):
    feet = _feet(lead, yaw)
    stance = stance_midpoint(feet["left"], feet["right"])
    target = stance[:2] + 0.5 * np.array([np.cos(yaw + bearing), np.sin(yaw + bearing)])
    front = "right" if lead > 0 else "left"
    assert default_support(stance, np.array([*target, 0.1]), hand, feet, STAGGER) == front


@pytest.mark.parametrize(
    ("bearing", "hand", "support"),
    [
        (1.2, "right", "right"),
        (-1.2, "left", "left"),
        (0.2, "right", "left"),
        (0.2, "both", "left"),
    ],
)
def test_a_stance_side_by_side_keeps_the_turn_and_hand_rules(bearing, hand, support):
    feet = _feet(0.05, 0.6)
    stance = stance_midpoint(feet["left"], feet["right"])
    target = stance[:2] + 0.5 * np.array([np.cos(0.6 + bearing), np.sin(0.6 + bearing)])
    assert default_support(stance, np.array([*target, 0.1]), hand, feet, STAGGER) == support
