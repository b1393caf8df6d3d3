"""The contenders of ``locoman bench control`` (PlaCo, mink, pink): a few ticks each on the
walk, and the measure of their velocities in locoman's stack (no timing is asserted)."""

import math
import sys

import numpy as np
import pinocchio as pin
import pytest

from locoman.bench.contenders import CONTENDERS, contender_ticks, format_table
from locoman.bench.level_gaps import LevelGaps
from locoman.control import Gains, WholeBodyController, standing_configuration
from locoman.geometry import yaw_rotation
from locoman.walking import PatternGenerator, walk_footsteps

SOLE_POSITION, SOLE_ANGLE = 1e-3, 1e-2  # [m], [rad]: the soles' tasks met within these
TICKS = 40  # 0.2 s: the first step's double support
DT = 0.005


def _walk(robot):
    zc = robot.description.walking.com_height
    left, right = robot.half_sitting_feet()
    q = standing_configuration(robot, robot.half_sitting(), com=np.array([0.0, 0.0, zc]))
    steps = walk_footsteps(left, right, 2, dx=0.2)
    return q, PatternGenerator(left, right, zc=zc, steps=steps)


@pytest.mark.parametrize("kind", CONTENDERS, ids=lambda kind: kind.law)
def test_a_contender_ticks_finite_velocities_with_its_soles_on_their_targets(robot, kind):
    """Each tick's velocity is finite, integrates (Pinocchio's convention) from the
    configuration before the tick to the one after (to order dt^2), and leaves both soles on
    the pattern's poses; the palm target is far out of reach (the conflicting motion)."""
    pytest.importorskip(kind.package)
    q, generator = _walk(robot)
    contender = kind(robot, q, dt=DT, gains=Gains())
    data = robot.model.createData()
    far = np.array([2.0, -0.2, 0.6])
    for _ in range(TICKS):
        sample = generator.sample()
        before = contender.configuration()
        contender.tick(sample, far)
        v, after = contender.velocity(before), contender.configuration()
        assert np.isfinite(v).all() and v.shape == (robot.nv,)
        integrated = pin.integrate(robot.model, before, v * DT)
        # MuJoCo moves the base's position and orientation apart: they differ by the second
        # order term of the base's screw motion, |v| |w| dt^2
        second_order = np.linalg.norm(v[:3]) * np.linalg.norm(v[3:6]) * DT**2
        assert np.abs(pin.difference(robot.model, integrated, after)).max() < second_order + 1e-12
        pin.framesForwardKinematics(robot.model, data, after)
        for foot, side in ((sample.left, "left"), (sample.right, "right")):
            pose = data.oMf[robot.frame_id(robot.sole_frame(side))]
            assert np.linalg.norm(pose.translation - foot.position) < SOLE_POSITION
            turn = pin.log3(yaw_rotation(foot.yaw).T @ pose.rotation)
            assert np.linalg.norm(turn) < SOLE_ANGLE
        generator.tick()


def test_the_exact_law_has_no_gap_and_a_perturbed_velocity_has_one(robot):
    """`LevelGaps` measures velocities in locoman's stack: the exact law's own answers are at
    the optimum (gaps at round-off), a velocity pushed off it in a random direction is not."""
    q, generator = _walk(robot)
    law = WholeBodyController(robot, law="hqp", posture_threshold=1e3)
    law.set_posture(q)
    gaps, pushed_gaps = LevelGaps(robot, q), LevelGaps(robot, q)  # each call is a tick
    rng = np.random.default_rng(0)
    target = np.array([0.35, -0.2, 0.75])
    for _ in range(5):
        sample = generator.sample()
        law.set_gaze_target(target)
        law.set_hand_target(target)
        law.track(sample)
        v = law.step(q).v
        exact = gaps(sample, target, q, v)
        assert max(exact.levels.values()) < 1e-6 and exact.bound_excess < 1e-9
        pushed = pushed_gaps(sample, target, q, v + 0.05 * rng.standard_normal(robot.nv))
        assert pushed.levels["feet_com"] > 1.0
        q = robot.integrate(q, v * DT)
        generator.tick()


def test_contender_ticks_reports_times_and_each_levels_gap(robot):
    pytest.importorskip("pink")
    from locoman.bench.contender_pink import PinkContender

    row = contender_ticks(robot, PinkContender, motion="normal", steps=1)
    assert row is not None and row["ticks"] > 300 and row["rows"] == PinkContender.rows
    assert 0 < row["median_ms"] <= row["p99_ms"] <= row["max_ms"]
    assert list(row["level_gaps"]) == ["feet_com", "waist", "hand_gaze", "posture"]
    assert row["max_gap"] == max(row["level_gaps"].values()) >= row["median_gap"]
    assert math.isnan(row["certified"]) and row["bound_excess"] >= 0.0
    table = format_table(
        {
            "robot": "jvrc1",
            "nv": robot.nv,
            "load": 1.0,
            "control": [row],
            "walking": {"median_ms": 0.01, "p99_ms": 0.1, "max_ms": 0.2, "ticks": 10},
            "budget": {"control_ms": 0.2, "walking_ms": 0.02, "walking_ok": True},
            "alone": [{"law": "hqp", "motion": "normal", "median_ms": 0.1, "cpu_median_ms": 0.1}],
            "notes": ["mink not installed: mink+daqp skipped"],
        }
    )
    assert "normal pink+daqp: largest gap per level: feet_com" in table
    assert table.splitlines()[-2].split() == ["normal", "hqp", "0.100", "0.100"]
    assert table.endswith("mink not installed: mink+daqp skipped")


@pytest.mark.parametrize("kind", CONTENDERS, ids=lambda kind: kind.law)
def test_a_missing_package_skips_its_contender(robot, monkeypatch, kind):
    monkeypatch.setitem(sys.modules, kind.package, None)  # its import raises ImportError
    assert contender_ticks(robot, kind, motion="normal", steps=1) is None
