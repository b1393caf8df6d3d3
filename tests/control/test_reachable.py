"""The reachable rates' path without SVD gives the general path's rates, and the loop-gain
bound scales a lower level only where the freedom above it is near-singular."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.bench.control import control_tick_benchmark
from locoman.control import reachable
from locoman.control.controller import WholeBodyController, upper_body_rows
from locoman.control.hqp_law import LOOP_GAIN, HqpLaw, curvature
from locoman.control.standing import standing_configuration
from locoman.errors import InvalidInput
from locoman.walking import PatternGenerator


def recorded_calls(monkeypatch) -> list[tuple]:
    """The (args, kwargs) of every `reachable_rates` call the HQP law makes from now on."""
    calls: list[tuple] = []
    general = reachable.reachable_rates

    def record(*args, **kwargs):
        calls.append((args, kwargs))
        return general(*args, **kwargs)

    monkeypatch.setattr("locoman.control.hqp_law.reachable_rates", record)
    return calls


def captured_rates(robot, seed: int, target: np.ndarray, monkeypatch) -> list[tuple]:
    """The arguments of `reachable_rates` on 20 ticks of the controller standing, its upper body
    perturbed at random (seeded), its palm and gaze on ``target`` [m]."""
    calls = recorded_calls(monkeypatch)
    zc = robot.description.walking.com_height
    q = standing_configuration(robot, robot.half_sitting(), com=np.array([0.0, 0.0, zc]))
    upper = upper_body_rows(robot)
    rng = np.random.default_rng(seed)
    q[7 + upper] = np.clip(
        q[7 + upper] + rng.uniform(-0.2, 0.2, upper.size),
        robot.lower_limits[upper],
        robot.upper_limits[upper],
    )
    sample = PatternGenerator(*robot.half_sitting_feet(), zc=zc, steps=[]).sample()
    controller = WholeBodyController(robot, law="hqp", posture_threshold=1e3)
    controller.set_posture(robot.half_sitting())
    controller.set_hand_target(target)
    controller.set_gaze_target(target)
    for _ in range(20):
        controller.track(sample)
        q = controller.step(q).q_des
    return calls


def _same_rates(args, kwargs, monkeypatch) -> bool:
    """Whether the Gram path applies to a call of `reachable_rates`, after checking that it
    gives the general path's rates there."""
    jacobians, rates, lb, ub, speed, damping = args
    fast = reachable._balance_hand_posture(
        (jacobians, rates), (lb, ub, speed), damping, kwargs["keep"], kwargs["loop"]
    )
    if fast is None:
        return False
    with monkeypatch.context() as m:
        m.setattr(reachable, "_balance_hand_posture", lambda *_: None)
        slow = reachable.reachable_rates(*args, **kwargs)
    for a, b in zip(fast, slow, strict=True):
        assert np.allclose(a, b, rtol=1e-9, atol=1e-9 * (1 + np.abs(b).max()))
    return True


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize(
    "target", [(0.3, -0.3, 0.8), (0.5, -0.2, 0.5), (2.0, -0.3, 0.7)], ids=["near", "far", "out"]
)
def test_the_path_without_svd_gives_the_general_paths_rates(robot, seed, target, monkeypatch):
    """Out of reach the step leaves the bounds: variables are held."""
    target = np.array(target)
    calls = captured_rates(robot, seed, target, monkeypatch)
    assert sum(_same_rates(args, kwargs, monkeypatch) for args, kwargs in calls) > 0


@pytest.mark.parametrize("motion", ["normal", "conflicting"])
def test_the_path_without_svd_on_the_control_benchmarks_walks(robot, motion, monkeypatch):
    """Every tick of `locoman bench control`'s walks (one step): the same rates both ways
    (a variable held at its damper was once held again by round-off on the Gram path)."""
    calls = recorded_calls(monkeypatch)
    control_tick_benchmark(robot, law="hqp", motion=motion, steps=1, check=False)
    used = sum(_same_rates(args, kwargs, monkeypatch) for args, kwargs in calls)
    assert used > 0.9 * len(calls)


@pytest.mark.parametrize("path", ["gram", "svd"])
def test_the_last_level_is_scaled_to_the_freedom_above_it(robot, path, monkeypatch):
    """A middle level of two nearly parallel rows (smallest singular value ``s``) above a last
    level asking 2 rad/s: the last level is asked ``s / gamma`` of it (the loop-gain bound)
    where that is less, all of it where the middle level is well-conditioned."""
    if path == "svd":
        monkeypatch.setattr(reachable, "_balance_hand_posture", lambda *_: None)
    n = 6
    loop = 0.005 * curvature(robot) / LOOP_GAIN
    lb, ub, speed = np.full(n, -10.0), np.full(n, 10.0), np.full(n, 10.0)
    demand = np.array([0.0, 0.0, 0.0, 0.0, 2.0, 0.0])  # the last level on variable 4
    for tilt in (1e-3, 1.0):
        middle = np.zeros((2, n))
        middle[:, 2], middle[1, 4] = 1.0, tilt
        s = float(np.linalg.svd(middle, compute_uv=False).min())
        rates = [np.zeros(2), np.zeros(2), demand.copy()]
        jacobians = [np.eye(n)[:2], middle, np.eye(n)]  # the balance on variables 0 and 1
        out = reachable.reachable_rates(jacobians, rates, lb, ub, speed, 0.0, keep=1, loop=loop)
        assert np.linalg.norm(out[-1]) == pytest.approx(min(2.0, s / loop), rel=1e-9)


@pytest.mark.parametrize("value", [-0.1, 1.0, float("nan")])
def test_a_loop_gain_outside_0_1_is_refused(robot, value):
    with pytest.raises(InvalidInput, match=r"loop_gain must be in \[0, 1\)"):
        HqpLaw(robot, dt=0.005, loop_gain=value)
