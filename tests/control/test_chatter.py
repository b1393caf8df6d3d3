"""A target out of reach, held: the HQP law's joint speeds settle instead of a period-2 cycle.

Before the reachable rates (docs/control.md), the standing JVRC-1 with its palm target 1.5 m
beyond reach flipped its wrist and shoulder speeds between their velocity limits every tick
(199 sign changes per second, up to 9.4 rad/s), under the exact law and DAQP's alike. With a
constant damping of 0.2 (session 8) a period-2 mode of the wrist remained (tick map eigenvalue
-1.06, speeds 0.4 to 0.9 rad/s decided by round-off); the loop-gain bound (`hqp_law.LOOP_GAIN`)
removes it: the tick map has no eigenvalue below ``1 - LOOP_GAIN`` along any direction.
"""

from __future__ import annotations

import numpy as np
import pytest

from locoman.control.controller import WholeBodyController
from locoman.control.stack import LevelRows
from locoman.control.standing import standing_configuration
from locoman.walking import PatternGenerator, walk_footsteps

FAR = np.array([0.4 + 1.5, -0.2, 0.6])  # 1.5 m beyond the last step, 0.6 m high
STOP_SPEED = 0.01  # the scenario runner's "still" [rad/s] (`ControlSettings.stop_speed`)


class Held:
    """The kinematic loop ``q <- q + dt v(q)`` of the standing robot after a 2-step walk, its
    palm and gaze on ``target`` [m] (world); ``perturb``: every level's rows and rates
    multiplied by ``1 + 1e-15 N(0, 1)`` (that seed) on every tick."""

    def __init__(self, robot, target: np.ndarray, perturb: int | None = None):
        zc = robot.description.walking.com_height
        left, right = robot.half_sitting_feet()
        self.robot, self.target = robot, target
        self.q = standing_configuration(robot, robot.half_sitting(), com=np.array([0, 0, zc]))
        self.generator = PatternGenerator(
            left, right, zc=zc, steps=walk_footsteps(left, right, 2, dx=0.2)
        )
        self.controller = WholeBodyController(robot, law="hqp", posture_threshold=1e3)
        self.controller.set_posture(self.q)
        self.sample = self.generator.sample()
        if perturb is not None:
            rng, solve = np.random.default_rng(perturb), self.controller.law.solve

            def perturbed(levels, q):
                return solve([_perturb(level, rng) for level in levels], q)

            self.controller.law.solve = perturbed  # type: ignore[method-assign]

    def tick(self, q: np.ndarray):
        """One controller tick at ``q``: its `ControlStep`."""
        if not self.generator.finished:
            self.sample = self.generator.sample()
            self.generator.tick()
        self.controller.set_gaze_target(self.target)
        self.controller.set_hand_target(self.target)
        self.controller.track(self.sample)
        return self.controller.step(q)

    def run(self, ticks: int) -> np.ndarray:
        """Joint speeds (ticks, nv - 6) [rad/s] of ``ticks`` more ticks."""
        speeds = []
        for _ in range(ticks):
            step = self.tick(self.q)
            self.q = step.q_des
            speeds.append(step.v[6:])
        return np.array(speeds)

    def tick_map_jacobian(self, eps: float = 1e-8) -> np.ndarray:
        """(nv, nv) Jacobian of the whole tick ``q -> q_des`` (rows, law, bounds and
        integration) at the current ``q``, by central differences in the tangent space."""
        robot, q, n = self.robot, self.q, self.robot.nv
        D = np.zeros((n, n))
        for i in range(n):
            e = np.zeros(n)
            e[i] = eps
            plus = self.tick(robot.integrate(q, e)).q_des
            minus = self.tick(robot.integrate(q, -e)).q_des
            D[:, i] = robot.difference(minus, plus) / (2 * eps)
        return D


def _perturb(level: LevelRows, rng: np.random.Generator) -> LevelRows:
    scale = 1.0 + 1e-15 * rng.standard_normal(level.J.shape[0])
    return LevelRows(level.name, level.J * scale[:, None], level.rate * scale)


def _targets(count: int) -> list[np.ndarray]:
    """Targets out of reach drawn around the standing robot (seeded): 1.2 to 2.5 m from the
    stance's centre, bearing within 70 deg of its heading, 0 to 1.5 m high [m]."""
    rng = np.random.default_rng(14)
    out = []
    for _ in range(count):
        distance, bearing = rng.uniform(1.2, 2.5), rng.uniform(-1.22, 1.22)
        out.append(np.array([0.4 + distance * np.cos(bearing), distance * np.sin(bearing), 0]))
        out[-1][2] = rng.uniform(0.0, 1.5)
    return out


@pytest.mark.parametrize(
    "perturb",
    [None, 0, pytest.param(1, marks=pytest.mark.slow), pytest.param(2, marks=pytest.mark.slow)],
)
def test_joint_speeds_settle_while_a_target_out_of_reach_is_held(robot, perturb):
    v = Held(robot, FAR, perturb).run(1740)[-100:]  # the last 0.5 s, standing
    assert np.abs(v).max() < STOP_SPEED, f"joints still move at {np.abs(v).max():.3f} rad/s"


@pytest.mark.parametrize(
    "index", [0, pytest.param(1, marks=pytest.mark.slow), pytest.param(2, marks=pytest.mark.slow)]
)
def test_joint_speeds_settle_on_targets_out_of_reach_in_every_direction(robot, index):
    target = _targets(3)[index]
    v = Held(robot, target).run(1740)[-100:]
    assert np.abs(v).max() < STOP_SPEED, (
        f"target {np.round(target, 2)}: joints still move at {np.abs(v).max():.3f} rad/s"
    )


REACHABLE = np.array([0.65, -0.35, 0.75])


@pytest.mark.parametrize("target", [FAR, REACHABLE], ids=["out", "reachable"])
def test_the_tick_map_has_no_period_2_mode_at_a_held_target(robot, target):
    """No eigenvalue of the tick map near -1 (the loop-gain bound keeps them above ``1 -
    LOOP_GAIN``); out of reach the slowest modes sit at 1 (docs/control.md 6g)."""
    held = Held(robot, target)
    held.run(1740)
    eigenvalues = np.linalg.eigvals(held.tick_map_jacobian())
    lowest = float(eigenvalues.real.min())
    assert lowest > 0.25, f"an eigenvalue at {lowest:.3f}: the loop alternates along it"
    if target is REACHABLE:
        radius = float(np.abs(eigenvalues).max())
        assert radius < 1.0, f"spectral radius {radius:.6f} at a reached target"
