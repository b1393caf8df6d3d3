"""Target filter and replan trigger."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from locoman.errors import InvalidInput
from locoman.perception import (
    FilterParams,
    NoiseParams,
    ReplanTrigger,
    StereoNoiseModel,
    TargetFilter,
    rig_pose,
)

DT = 0.1  # 10 Hz perception


@pytest.fixture(scope="module")
def rig(head_poses):
    return rig_pose(*head_poses)


@pytest.fixture(scope="module")
def model(camera):
    return StereoNoiseModel.for_camera(
        camera, baseline=0.06, params=NoiseParams(0.1, 0.2, 0.0)
    )  # unbiased


def test_filter_converges_on_a_static_target(rig, model):
    p = rig.act(np.array([0.1, 0.05, 2.5]))
    R = model.covariance(p, rig)
    rng = np.random.default_rng(0)
    kf = TargetFilter()
    raw, filtered, nees = [], [], []
    for k in range(100):
        z = model.sample(p, rig, rng)
        assert kf.update(k * DT, z, R)
        e = kf.position - p
        raw.append(np.linalg.norm(z - p))
        filtered.append(np.linalg.norm(e))
        nees.append(e @ np.linalg.solve(kf.position_covariance, e))
    assert np.mean(filtered[-50:]) < 0.6 * np.mean(raw[-50:])
    assert np.trace(kf.position_covariance) < 0.5 * np.trace(R)
    assert 1.0 < np.mean(nees[-50:]) < 6.0  # consistent: errors match the claimed covariance
    assert np.linalg.norm(kf.velocity) < 0.1  # [m/s], at rest within its uncertainty


def test_filter_tracks_a_rolling_target(rig, model):
    rng = np.random.default_rng(1)
    kf = TargetFilter()
    start, velocity = np.array([2.0, 0.5, 0.1]), np.array([0.0, -0.4, 0.0])
    for k in range(40):
        p = start + velocity * k * DT
        kf.update(k * DT, model.sample(p, rig, rng), model.covariance(p, rig))
    np.testing.assert_allclose(kf.velocity, velocity, atol=0.1)
    assert np.linalg.norm(kf.position - p) < 0.03
    predicted = kf.predict(40 * DT)
    np.testing.assert_allclose(predicted, p + velocity * DT, atol=0.04)


def test_gate_rejects_an_outlier_and_restarts_on_a_real_jump():
    kf = TargetFilter(params=FilterParams(max_rejections=3))
    R = 1e-4 * np.eye(3)
    p = np.array([2.0, 0.0, 0.1])
    for k in range(10):
        kf.update(k * DT, p, R)
    jump = p + np.array([0.5, 0.0, 0.0])
    assert not kf.update(1.0, jump, R)  # a single far measurement: outlier
    np.testing.assert_allclose(kf.position, p, atol=1e-3)
    assert not kf.update(1.1, jump, R)
    assert kf.update(1.2, jump, R)  # third in a row: the target really moved
    np.testing.assert_allclose(kf.position, jump)


def test_scattered_outliers_do_not_restart_the_filter():
    """Outliers that disagree with each other (a blob cut differently at each frame) are all
    rejected, however many: only a run that agrees with itself is a jump."""
    kf = TargetFilter(params=FilterParams(max_rejections=3))
    R = 1e-4 * np.eye(3)
    p = np.array([2.0, 0.0, 0.1])
    for k in range(10):
        kf.update(k * DT, p, R)
    offsets = [[0, 0, 0.29], [0, 0.1, -0.05], [0, 0, 0.18], [-0.1, 0, 0.02], [0, 0, 0.29]]
    for k, offset in enumerate(offsets):
        assert not kf.update(1.0 + k * DT, p + np.array(offset), R)
    np.testing.assert_allclose(kf.position, p, atol=1e-3)


def test_a_kicked_target_restarts_the_filter_at_its_speed():
    """At rest, then rolling at 0.5 m/s (5 cm per update, far outside the gate): the filter
    restarts after the third rejection, at the run's velocity, and then follows the roll."""
    kf = TargetFilter(params=FilterParams(max_rejections=3))
    R = 1e-5 * np.eye(3)
    p = np.array([2.0, 0.0, 0.1])
    v = np.array([0.0, 0.5, 0.0])
    for k in range(10):
        kf.update(k * DT, p, R)
    accepted = [kf.update(1.0 + k * DT, p + v * (k + 1) * DT, R) for k in range(6)]
    assert accepted == [False, False, True, True, True, True]
    np.testing.assert_allclose(kf.velocity, v, atol=0.02)
    np.testing.assert_allclose(kf.position, p + 6 * DT * v, atol=2e-3)


def test_a_lost_target_coasts_briefly_then_is_held():
    """Lost after rolling at 0.2 m/s: predicted along its velocity for `coast`, then held."""
    params = FilterParams(coast=0.3)
    kf = TargetFilter(params=params)
    R = 1e-6 * np.eye(3)
    v = np.array([0.2, 0.0, 0.0])
    for k in range(30):
        kf.update(k * DT, v * k * DT, R)
    last = kf.position.copy()
    t_last = 29 * DT
    np.testing.assert_allclose(kf.velocity, v, atol=0.01)
    coasted = kf.predict(t_last + 0.2)
    np.testing.assert_allclose(coasted, last + 0.2 * v, atol=2e-3)
    for k in range(1, 21):  # 2 s unseen
        held = kf.predict(t_last + 0.2 + k * DT)
    np.testing.assert_allclose(held, last + params.coast * v, atol=3e-3)
    np.testing.assert_allclose(kf.velocity, 0.0)
    sigma = np.sqrt(np.diag(kf.position_covariance))
    assert np.all(sigma > np.sqrt(R[0, 0]))  # less sure of it than when it was seen
    with pytest.raises(InvalidInput, match=r"^filter coast must be >= 0 s, got -1$"):
        FilterParams(coast=-1)


def test_trigger_fires_only_when_the_goal_moved_beyond_the_threshold(rig, model):
    trigger = ReplanTrigger(threshold=0.02, min_interval=0.3, confirmations=2)
    kf = TargetFilter()
    rng = np.random.default_rng(2)
    blind_trigger = ReplanTrigger(threshold=0.02, min_interval=0.3, confirmations=2)
    goal = np.array([1.0, 0.1, 0.1])
    fired, blind = [], []
    for k in range(120):
        if k == 40:
            goal = goal + np.array([0.01, 0.0, 0.0])  # below the threshold
        if k == 80:
            goal = goal + np.array([0.05, 0.03, 0.0])  # beyond it
        kf.update(k * DT, model.sample(goal, rig, rng), model.covariance(goal, rig))
        if trigger.update(k * DT, kf.position, kf.position_covariance):
            fired.append(k)
        blind.append(blind_trigger.update(k * DT, kf.position))
    assert fired[0] == 0  # first estimate: plan
    later = fired[1:]
    assert len(later) == 1 and 81 <= later[0] <= 90, fired
    assert trigger.displacement(goal) < 0.02
    # without the covariance, the 2 cm threshold alone fires on the noise at 1.7 m
    assert sum(blind[1:80]) >= 2


def test_trigger_debounce_and_minimum_interval():
    trigger = ReplanTrigger(threshold=0.02, min_interval=0.5, confirmations=2)
    trigger.reset(0.0, [0.0, 0.0, 0.0])
    assert not trigger.update(0.1, [0.05, 0, 0])  # one update beyond: not yet
    assert not trigger.update(0.2, [0.0, 0, 0])  # back: the count restarts
    assert not trigger.update(0.3, [0.05, 0, 0])
    assert not trigger.update(0.4, [0.05, 0, 0])  # confirmed, but 0.4 s < min_interval
    assert trigger.update(0.5, [0.05, 0, 0])
    np.testing.assert_allclose(trigger.reference, [0.05, 0, 0])
    assert not trigger.update(0.6, [0.05, 0, 0])


def test_bad_filter_input():
    with pytest.raises(InvalidInput, match=r"^replan trigger needs threshold > 0 m"):
        ReplanTrigger(threshold=0.0)
    with pytest.raises(InvalidInput, match=r"^filter max_rejections must be >= 1, got 0$"):
        FilterParams(max_rejections=0)


def test_a_target_at_rest_is_not_carried_off_by_the_drift_of_its_last_measurements():
    """At rest, measured with 3 mm of noise, then unseen for 2 s, then three measurements
    rising 3 mm apart (within their noise: the MuJoCo ball of placement 4, seen by the reaching
    robot) and unseen again: the velocity those three give is not significant, so the target
    is held where they put it, not extrapolated for `coast` (which put it 7 mm further)."""
    R = 0.003**2 * np.eye(3)
    p = np.array([2.0, 0.0, 0.1])
    rng = np.random.default_rng(4)
    kf = TargetFilter()
    for k in range(30):
        kf.update(k * DT, p + rng.normal(0.0, 0.003, 3), R)
    for k in range(1, 21):
        kf.predict(2.9 + k * DT)
    for k, rise in enumerate((0.0, 0.003, 0.006)):
        assert kf.update(5.0 + k * DT, p + np.array([0.0, 0.0, rise]), R)
    last = kf.position.copy()
    assert not kf.moving
    for k in range(1, 6):
        held = kf.predict(5.2 + k * DT)
    np.testing.assert_allclose(held, last, atol=1e-12)
    assert held[2] - p[2] <= 0.006 + 0.003  # not beyond the last one by more than its noise


def test_a_kicked_target_lost_at_once_coasts_at_the_speed_of_its_run():
    """Restarted by a run of three rejections at 0.5 m/s (`FilterParams.max_rejections`) and
    unseen at once: the run's velocity is known to its measurements' precision, significant,
    so the target coasts along it."""
    params = FilterParams(max_rejections=3, coast=0.3)
    kf = TargetFilter(params=params)
    R = 0.002**2 * np.eye(3)
    p = np.array([2.0, 0.0, 0.1])
    v = np.array([0.0, 0.5, 0.0])
    for k in range(10):
        kf.update(k * DT, p, R)
    for k in range(3):
        kf.update(1.0 + k * DT, p + v * (k + 1) * DT, R)
    assert kf.moving
    coasted = kf.predict(1.2 + 0.2)
    np.testing.assert_allclose(coasted, p + v * (3 * DT + 0.2), atol=1e-3)


def test_extrapolate_is_the_prediction_without_advancing_the_filter():
    """`TargetFilter.extrapolate` gives `predict`'s position (and the velocity it still moves
    with) at any later time, coasting or held, and leaves the filter as it was."""
    params = FilterParams(coast=0.3)
    R = 1e-6 * np.eye(3)
    v = np.array([0.2, -0.1, 0.05])
    for moving in (v, np.zeros(3)):
        kf = TargetFilter(params=params)
        for k in range(30):
            kf.update(k * DT, moving * k * DT, R)
        t_last = 29 * DT
        for dt in (0.0, 0.05, 0.2, 0.29, 0.31, 1.0):
            before = repr(kf), kf.velocity
            position, velocity = kf.extrapolate(t_last + dt)
            assert repr(kf) == before[0]
            np.testing.assert_array_equal(kf.velocity, before[1])
            twin = copy.deepcopy(kf)
            np.testing.assert_allclose(position, twin.predict(t_last + dt), atol=1e-12)
            still = not kf.moving or dt >= params.coast
            np.testing.assert_allclose(velocity, 0.0 if still else kf.velocity, atol=1e-12)
    assert TargetFilter().extrapolate(1.0) is None
