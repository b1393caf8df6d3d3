"""The door scenario: the kinematic door model, the scene's ranges, and the pull judged from the
simulated world's hinge angle."""

import math
import re
from types import SimpleNamespace
from typing import cast

import mujoco
import numpy as np
import pytest

from locoman import cli
from locoman.errors import InvalidInput
from locoman.robots import Robot
from locoman.scenarios import DoorScenario, make_simulator, run, run_scenario
from locoman.scenarios.door import RANDOM, SUCCESS_ANGLE
from locoman.scenarios.phases import AfterGrasp
from locoman.sim.kinematic_door import HINGE_RANGE, KinematicDoor
from locoman.sim.objects import Door


def _mujoco_handle_end(door: Door, angle: float) -> np.ndarray:
    """The end of the handle's bar on the leaf's -x face, from MuJoCo's compiled ``door`` with
    its hinge at ``angle`` [rad]."""
    spec = mujoco.MjSpec()
    door.add_to(spec)
    model = spec.compile()
    data = mujoco.MjData(model)
    data.qpos[model.joint(door.hinge).qposadr[0]] = angle
    mujoco.mj_forward(model, data)
    g, leaf = model.geom(f"{door.name}_handle").id, model.body(door.body).id
    axis = data.geom_xmat[g].reshape(3, 3)[:, 2]  # a capsule lies along its local z
    ends = data.geom_xpos[g] + np.outer([1.0, -1.0], axis) * model.geom_size[g, 1]
    R_leaf = data.xmat[leaf].reshape(3, 3)
    local_x = [(R_leaf.T @ (e - data.xpos[leaf]))[0] for e in ends]
    return ends[int(np.argmin(local_x))]


@pytest.mark.parametrize("angle", [0.0, 0.4, 1.0])
@pytest.mark.parametrize("yaw", [0.0, 0.3])
def test_the_handle_end_is_where_mujoco_puts_it(angle, yaw):
    door = Door(hinge_position=(1.4, -0.7), yaw=yaw, handle_height=0.95)
    np.testing.assert_allclose(door.handle(angle), _mujoco_handle_end(door, angle), atol=1e-9)


def test_a_positive_angle_opens_the_leaf_toward_the_robot():
    door = Door(hinge_position=(1.5, -0.8))
    assert door.handle(0.5)[0] < door.handle(0.0)[0] - 0.3  # toward -x, where the robot is


def test_the_kinematic_leaf_turns_with_the_palm_on_the_arc():
    door = Door(hinge_position=(1.5, -0.8))
    model = KinematicDoor(door)
    grip = np.array([0.0, 0.0, 0.02])  # the palm 2 cm above the bar's end
    palm = door.handle(0.0) + grip
    model.grasp(palm)
    for angle in (0.3, 0.8, 1.2):
        model.follow(door.handle(angle) + grip)
        assert model.angle == pytest.approx(angle, abs=1e-9)
        assert model.off_arc(door.handle(angle) + grip) == pytest.approx(0.02, abs=1e-9)
    # moving radially (toward the hinge) does not turn the leaf
    hinge = np.array([*door.hinge_position, door.handle_height])
    model.follow(hinge + 0.5 * (door.handle(1.2) - hinge))
    assert model.angle == pytest.approx(1.2, abs=1e-9)
    model.follow(door.handle(3.0))  # beyond the hinge's range
    assert model.angle == HINGE_RANGE[1]
    model.release()
    model.follow(door.handle(0.2))
    assert model.angle == HINGE_RANGE[1]


def test_the_kinematic_sim_reports_the_hinge_angle_of_a_held_door():
    scenario = DoorScenario()
    sim = make_simulator("kinematic", Robot(), scenario)
    state = sim.object_state("door")
    assert state.angle == 0.0
    np.testing.assert_allclose(scenario.grasp_point(state), scenario.door.handle(0.0))
    assert not sim.grasp("right", "door")  # the palm is far from the handle at the start


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (
            {"center": (20.0, -0.35, 1.0)},
            "door scenario: --target X must be in [1.2, 2.0] m, got 20",
        ),
        (
            {"center": (1.5, 0.9, 1.0)},
            "door scenario: --target Y must be in [-0.6, -0.1] m, got 0.9",
        ),
        (
            {"center": (1.5, -0.35, 1.5)},
            "door scenario: --target Z must be in [0.9, 1.1] m, got 1.5",
        ),
        ({"open_to": 90.0}, "door scenario: open_to must be in [45.0, 75.0] deg, got 90"),
    ],
)
def test_a_door_out_of_range_is_refused(kwargs, message):
    with pytest.raises(InvalidInput, match=re.escape(message)):
        DoorScenario(**kwargs)


def test_the_cli_refuses_a_door_at_20_m(capsys):
    argv = ["run", "door", "--sim", "kinematic", "--target", "20", "-0.35", "1"]
    assert cli.main(argv) == cli.EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "--target X must be in [1.2, 2.0] m, got 20" in err and err.count("\n") == 1


def test_randomized_doors_are_seeded_and_in_range():
    doors = [DoorScenario.randomized(seed) for seed in range(5)]
    assert [d.center.tolist() for d in doors] == [
        DoorScenario.randomized(seed).center.tolist() for seed in range(5)
    ]
    for d in doors:
        assert RANDOM["x"][0] <= d.center[0] <= RANDOM["x"][1]
        assert RANDOM["y"][0] <= d.center[1] <= RANDOM["y"][1]
    assert len({tuple(d.center) for d in doors}) == 5


def test_a_run_whose_hand_did_not_close_on_the_handle_fails():
    phase = cast(AfterGrasp, SimpleNamespace(grasped=False))
    outcome = DoorScenario().after_grasp(phase).tick(0.0)
    assert outcome is not None
    assert outcome.reason == "the hand did not close on the door's handle"


@pytest.fixture(scope="module")
def kinematic_pull():
    scenario = DoorScenario()
    sim = make_simulator("kinematic", Robot(), scenario)
    return scenario, sim, run(scenario, sim, sim_name="kinematic")


def test_the_kinematic_robot_pulls_the_door_open_walking_backwards(kinematic_pull):
    _, sim, result = kinematic_pull
    angle = math.degrees(sim.object_state("door").angle)  # the world's hinge, not the plan
    assert angle >= SUCCESS_ANGLE
    assert result.to_dict()["measured"]["door_angle_deg"] == pytest.approx(angle)  # in the JSON
    assert result.success and not result.fell and result.grasped
    assert sim.held("right") == "door"
    # the hand is on the handle where the world has it at the end
    assert result.task_error < 0.01
    # the pull walked backwards: from where the grasp stood to 30 cm behind it at least
    pulls = [r for r in result.replans if r.reason == "door turned"]
    assert len(pulls) >= 3 and all(r.accepted for r in pulls)
    footsteps = result.footsteps_executed
    at_grasp = footsteps[len(footsteps) - sum(r.steps for r in pulls) - 1]
    assert max(f.x for f in footsteps[-2:]) < at_grasp.x - 0.3


def test_the_pull_records_each_sole_where_the_controller_held_it(kinematic_pull):
    """`footsteps_held` (class 50): one per executed step, the pull's included; the kinematic
    world is the controller's configuration, so nothing slid and the steps are judged in it."""
    from locoman.sweep.footsteps import check_footsteps

    scenario, _, result = kinematic_pull
    out = result.to_dict()
    held, landed = out["footsteps_held"], out["footsteps_executed"]
    assert len(held) == len(landed) == len(out["footsteps_commanded"])
    for h, f in zip(held, landed, strict=True):
        assert h["side"] == f["side"]
        assert np.allclose([h["x"], h["y"], h["yaw"]], [f["x"], f["y"], f["yaw"]], atol=1e-9)
    checks = check_footsteps(
        landed, Robot().description, scenario, commanded=out["footsteps_commanded"], held=held
    )
    assert checks == {"step_violations": [], "obstacle_overlaps": [], "foot_slips": []}


def test_each_pull_walk_starts_from_the_posture_it_stands_in(kinematic_pull):
    """Class 82: each segment's walk aims the posture at the upper body as it stands (the
    reach's final posture stood 1.3 rad away and kept the posture level at the loop-gain
    bound), so the posture error one period into each walk is that period's motion."""
    _, _, result = kinematic_pull
    trace = result.trace
    pulls = [r for r in result.replans if r.reason == "door turned"]
    assert pulls
    for pull in pulls:
        k = int(np.searchsorted(trace.t, pull.t + 1e-6))  # the walk's first period
        assert trace.posture_error[k] < 0.01, (pull.t, trace.posture_error[k])


@pytest.mark.slow
def test_the_mujoco_robot_pulls_the_door_open():
    scenario = DoorScenario()
    sim = make_simulator("mujoco", Robot(), scenario)
    result = run(scenario, sim, sim_name="mujoco")
    angle = math.degrees(sim.object_state("door").angle or 0.0)  # MuJoCo's hinge joint
    assert angle >= SUCCESS_ANGLE
    assert result.success and not result.fell and result.grasped


def test_the_trace_time_goes_on_through_the_pull(kinematic_pull):
    """The pull runs on the run's clock (its samples once restarted at the transfer's end)."""
    _, _, result = kinematic_pull
    assert np.all(np.diff(result.trace.t) > 0)
    assert result.trace.t[-1] == pytest.approx(result.sim_time, abs=0.01)
    pulls = [r for r in result.replans if r.reason == "door turned"]
    assert pulls and all(r.t > result.hand_activation.time for r in pulls)


@pytest.mark.slow
@pytest.mark.parametrize(
    "placement, seed, drift",
    [
        pytest.param(1140075503, 1465077570, 0.03, id="fell-in-the-pull"),
        pytest.param(51439671, 293503925, 0.0442, id="foot-on-the-leaf"),
    ],
)
def test_the_pull_after_a_drifted_walk_stands_and_opens_the_door(placement, seed, drift):
    """Two sweep runs. The first: the drifted walk's stance left the pull's stand-up with the
    right arm on a joint limit, the first pull step took the handle out of reach, the hand and
    gaze level chattered at period 2 and the ZMP with it (a fall at 15.51 s).
    The second: the steps of the 30-45 deg segment put a foot 7 mm into
    the leaf (before the stance's back-off)."""
    scenario = DoorScenario.randomized(placement)
    sim = make_simulator("kinematic", Robot(), scenario)
    result = run(scenario, sim, sim_name="kinematic", seed=seed, drift=drift)
    assert not result.fell, result.reason
    assert result.success and math.degrees(sim.object_state("door").angle) >= SUCCESS_ANGLE


@pytest.mark.slow
@pytest.mark.parametrize(
    "placement, seed, drift, slowdown, start_yaw",
    [
        pytest.param(1945951836, 948599526, 0.0274, 6.8772, 1.3038, id="fell-at-15.46-s"),
        pytest.param(631794437, 1782137861, 0.0032, 1.7477, -1.0602, id="fell-at-16.90-s"),
        pytest.param(1240225134, 1928222708, 0.0275, 6.468, 1.1051, id="fell-at-36.45-s"),
    ],
)
def test_the_pull_from_a_turned_start_opens_the_door(placement, seed, drift, slowdown, start_yaw):
    """Three sweep runs beyond 1 rad of start yaw (class 21): the walk's replans dropped steps
    and reached with a lean from a stance 0.2 to 0.46 m off its nominal one, turned 0.16 to
    0.66 rad off the door; the pull's stand-up straightened the arm and a pull step fell. With
    the door's grasp stance each opens the door."""
    result = run_scenario(
        "door",
        sim="kinematic",
        placement=placement,
        seed=seed,
        drift=drift,
        planner_slowdown=slowdown,
        start_yaw=start_yaw,
    )
    assert not result.fell, result.reason
    assert result.success, result.reason
    assert result.measured["door_angle_deg"] >= SUCCESS_ANGLE
