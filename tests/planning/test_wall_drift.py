"""A replan from a landing drifted toward the wall (docs/reliability.md, class 60): the stance
of the landed foot and the locked footprint breaks the body rows, which no step can mend; the
replan must still be accepted and keep every stance it can move clear of the wall."""

from dataclasses import replace

import numpy as np
import pytest

from locoman.geometry import Footstep
from locoman.planning import FootstepPlanner, Replanner
from locoman.robots import Robot
from locoman.scenarios import run_scenario
from locoman.scenarios.settings import RunSettings
from locoman.scenarios.start import ready, turned
from locoman.scenarios.wall import WallScenario
from locoman.sim.objects import ObjectState
from locoman.tasks.obstacle_clearance import STANCE_CLEARANCE, STANCE_HALF_WIDTH

PLACEMENT, START_YAW = 479039989, 0.1334  # run 9 of the MuJoCo wall sweep, seed 98
DRIFT = 0.08  # [m] toward the wall, about two landings' drift of that run


@pytest.fixture(scope="module")
def planner():
    return FootstepPlanner(Robot())


@pytest.fixture(scope="module")
def scene(planner):
    scenario = WallScenario.randomized(PLACEMENT)
    robot = planner.robot
    q = turned(ready(robot, RunSettings().for_robot(robot).control.zc), START_YAW)
    state = ObjectState("ball", scenario.center, np.eye(3), np.zeros(3))
    target = scenario.grasp_point(state)
    plan = planner.plan(target, obstacles=scenario.obstacles(), q_start=q)
    assert plan.reached, plan.reason
    return scenario, plan


def poses(footsteps):
    return np.array([[f.x, f.y, f.yaw] for f in footsteps])


def body_clearance(footsteps, wall, first):
    """(p,) the least clearance [m] of the midpoint and side points of each stance (pair of
    consecutive footprints) from ``first`` on, beyond `STANCE_CLEARANCE`."""
    p = poses(footsteps)
    a, b = p[first:-1], p[first + 1 :]
    mid = (a[:, :2] + b[:, :2]) / 2
    yaw = np.arctan2(np.sin(a[:, 2]) + np.sin(b[:, 2]), np.cos(a[:, 2]) + np.cos(b[:, 2]))
    across = STANCE_HALF_WIDTH * np.stack([-np.sin(yaw), np.cos(yaw)], axis=1)
    d = [wall.signed_distance(points) for points in (mid, mid + across, mid - across)]
    return np.min(d, axis=0) - STANCE_CLEARANCE


def toward(wall, point):
    """(2,) unit vector from ``point`` toward the wall (finite differences of its distance)."""
    eps = 1e-5
    d0 = wall.signed_distance(point[None])[0]
    g = [(wall.signed_distance((point + e)[None])[0] - d0) / eps for e in np.eye(2) * eps]
    return -np.asarray(g) / np.linalg.norm(g)


def drifted(planner, plan, wall, landed, drift):
    """A replanner on ``plan`` walked as planned to ``landed`` landings, then a landing
    ``drift`` [m] toward the wall."""
    replanner = Replanner(planner, plan, strategy="full")
    for _ in range(landed):
        fs = replanner.plan.footsteps
        replanner.on_step_landed(fs[2].side, poses(fs[2:3])[0])
    fs = replanner.plan.footsteps
    pose = poses(fs[2:3])[0]
    pose[:2] += drift * toward(wall, poses(fs[2:4])[:, :2].mean(axis=0))
    replanner.on_step_landed(fs[2].side, pose)
    return replanner


@pytest.mark.parametrize("landed", [6, 10])
def test_a_replan_from_a_landing_drifted_toward_the_wall_is_accepted_and_clear(
    planner, scene, landed
):
    """Before the fix the replan was refused, "stuck at a fixed point (obstacle margin
    -0.055 m)", on the locked stance's row, and the walk kept the plan moved with the drift."""
    scenario, plan = scene
    (wall,) = scenario.obstacles()
    replanner = drifted(planner, plan, wall, landed, DRIFT)  # alongside the wall
    margin = planner.obstacle_margin
    # the stance of the landed foot and the locked footprint breaks the body rows: no step
    # of the replan can move it
    assert replanner.locked == 1
    held = poses(replanner.plan.footsteps[:3])
    assert body_clearance(replanner.plan.footsteps, wall, 1)[0] < margin - 0.01
    result = replanner.replan()
    assert result.status == "reached", result.reason
    new = result.plan.footsteps
    np.testing.assert_allclose(poses(new[:3]), held)  # the feet and the locked footprint
    assert np.min(body_clearance(new, wall, 2)) >= margin - 1e-4
    gaps = [wall.clearance(pose, planner.sole)[0] for pose in poses(new[3:])]
    assert min(gaps) >= margin - 1e-4


def test_a_replan_stuck_on_the_first_free_stance_is_accepted_when_no_worse(planner, scene):
    """Class 62: two footprints locked (their steps lift off before the replan is due) and
    the landing 16 cm toward the wall: the stance of the last locked footprint and the
    first free one is 6 cm inside the body rows and no step within the limits clears it.
    The replan stops at a fixed point 1 cm inside; refused before, though nearer every
    row than the plan moved with the drift that the walk then kept."""
    scenario, plan = scene
    (wall,) = scenario.obstacles()
    replanner = drifted(planner, plan, wall, 6, 0.16)
    replanner.locked = 2
    margin = planner.obstacle_margin
    held = poses(replanner.plan.footsteps[:4])
    before = body_clearance(replanner.plan.footsteps, wall, 3)
    assert before[0] < margin - 0.05  # the first stance with a free footprint
    result = replanner.replan()
    assert result.status == "stuck" and result.accepted, result.reason
    new = result.plan.footsteps
    np.testing.assert_allclose(poses(new[:4]), held)
    after = body_clearance(new, wall, 3)
    assert after[0] > before[0] + 0.04
    assert np.all(after >= np.minimum(before, margin) - 1e-4)
    assert Replanner(planner, result.plan).plan.status == "stuck"  # a warm state, as handed


def test_a_stuck_replan_worse_on_a_row_is_not_handed_over(planner, scene):
    """`Replanner._no_worse` refuses a candidate that breaks a row the current plan met: the
    stuck replan above, handed over as it is, with its last footprint moved into the wall."""
    scenario, plan = scene
    (wall,) = scenario.obstacles()
    replanner = drifted(planner, plan, wall, 6, 0.16)
    replanner.locked = 2
    stuck = replanner.planner.resume(
        replanner.q,
        replanner.links,
        replanner.chain,
        replanner.target,
        hand=plan.hand,
        obstacles=scenario.obstacles(),
        locked=2,
        grasp_stance=plan.grasp_stance,
    )
    assert stuck.status == "stuck" and replanner._no_worse(stuck)
    last = poses(stuck.footsteps[-1:])[0]
    d = wall.signed_distance(last[None, :2])[0]
    last[:2] += (d + 0.05) * toward(wall, last[:2])  # its centre 5 cm inside the wall
    side = stuck.footsteps[-1].side
    into = replace(stuck, footsteps=[*stuck.footsteps[:-1], Footstep.at(side, last)])
    assert not replanner._no_worse(into)


SEARCH_MS, SOLVE_MS = 1700.0, 110.0
"""[ms] run 9's recorded compute times: a replan that tried fewer steps took 1390 to 1893 ms,
one re-convergence 58 to 164 ms (`runs.jsonl` of the MuJoCo wall sweep seed 98, index 9)."""


def test_run_9_kinematic_commands_no_stance_inside_the_body_clearance(monkeypatch):
    """Classes 61 and 62: run 9 of the MuJoCo wall sweep seed 98 replayed kinematically on a
    machine as slow as its own (each replan counts run 9's time for what it did: a search
    for fewer steps, or one re-convergence). Before: a late search's retry locked the whole
    plan, the replans stuck on a locked stance were refused, and the walk was commanded
    stances 15 cm inside the body clearance; now none is inside by more than the margin."""
    calls: list[int] = []
    solve, replan = Replanner._solve, Replanner.replan

    def counted(self, *args, **kwargs):
        calls.append(1)
        return solve(self, *args, **kwargs)

    def timed(self, **kwargs):
        calls.clear()
        result = replan(self, **kwargs)
        return replace(result, ms=SEARCH_MS if len(calls) > 1 else SOLVE_MS)

    monkeypatch.setattr(Replanner, "_solve", counted)
    monkeypatch.setattr(Replanner, "replan", timed)
    result = run_scenario(
        "wall",
        sim="kinematic",
        perception="noisy",
        placement=PLACEMENT,
        seed=20383413,
        drift=0.0421,
        planner_slowdown=4.7632,
        start_yaw=START_YAW,
    )
    assert result.success, result.reason
    (wall,) = WallScenario.randomized(PLACEMENT).obstacles()
    margin = FootstepPlanner(Robot()).obstacle_margin
    assert np.min(body_clearance(result.footsteps_commanded, wall, 0)) >= -margin
