"""Planning for every built-in robot: its six robot-scaled problems are reached, and each plan
passes the independent checker, which rebuilds the model from the URDF the plan names."""

import json
from functools import cache
from pathlib import Path

import pytest
from independent_check import check_plan

from locoman.planning import FootstepPlanner
from locoman.planning.reference_targets import as_arrays, reference_targets
from locoman.robots import BUILTIN, Robot


@cache
def _planner(name: str) -> FootstepPlanner:
    return FootstepPlanner(Robot.load(name))


CASES = [(name, i) for name in BUILTIN for i in range(6)]


@pytest.mark.parametrize(("name", "index"), CASES)
def test_reference_problem_passes_the_independent_checker(name, index):
    planner = _planner(name)
    problem = reference_targets(planner.robot)[index]
    target, obstacles = as_arrays(problem)
    plan = planner.plan(target, obstacles=obstacles)
    payload = json.loads(json.dumps(plan.to_dict()))
    discs = [(o.x, o.y, o.radius) for o in problem.obstacles]
    # every constraint; the checker's "steps above the fewest" line grades the planner's
    # economy, not the plan's validity, and is left to the acceptance cases
    fails = [f for f in check_plan(payload, problem.target, discs) if "fewest" not in f]
    assert fails == [], problem.name
    if problem.no_step:
        assert plan.steps == 0
    assert payload["robot"]["name"] == name
    assert Path(payload["robot"]["urdf"]).is_absolute()
    assert set(payload["robot"]["locked"]) == set(planner.robot.description.locked_joints)
