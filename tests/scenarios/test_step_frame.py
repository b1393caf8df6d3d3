"""Class 85 (docs/reliability.md): a walk's step is commanded within the step limits from its
stance sole as the controller holds it, the frame the legs step in. The MuJoCo wall sweep seed
132 run 7 (replayed with its recorded replan compute times): the right sole spun 0.35 rad on
the ground in step 16, and step 17, commanded within the limits from the *measured* sole, was
0.1655 m from the held one (dy's limit 0.17): the left foot landed 0.1445 m beside the right."""

from __future__ import annotations

import pytest
from sweep_replay import replay_sweep_run

from locoman.robots import Robot
from locoman.scenarios import make_scenario
from locoman.sweep.footsteps import check_footsteps

PLACEMENT = 816525031
RUN_7 = dict(seed=2009021646, drift=0.0397, start_yaw=-0.2116, placement=PLACEMENT)
SLOWDOWN = 3.5614
TIMES = (  # [ms] the sweep's replans after the initial plan
    299.945, 486.458, 202.175, 14.006, 13.871, 9.955, 4.819, 12.341,
    20.062, 10.134, 6.826, 10.397, 19.154, 6.850, 8.115, 12.682,
)  # fmt: skip


@pytest.mark.slow  # a 20 s MuJoCo run
def test_a_step_after_a_spun_stance_sole_is_commanded_within_the_limits_of_the_held_sole():
    result = replay_sweep_run("wall", "mujoco", "noisy", TIMES, planner_slowdown=SLOWDOWN, **RUN_7)
    assert result.success, result.reason
    out = result.to_dict()
    checks = check_footsteps(
        out["footsteps_executed"],
        Robot().description,
        make_scenario("wall", placement=PLACEMENT),
        out["footsteps_commanded"],
        out["footsteps_held"],
    )
    assert checks["step_violations"] == []
