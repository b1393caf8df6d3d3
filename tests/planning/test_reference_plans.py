"""The planner reproduces its recorded plans and replans (`reference_plans`): an optimization
changes no footstep, no final posture (to 1e-9) and no iteration count."""

import json

import numpy as np
import pytest

from locoman.planning import FootstepPlanner
from tests.planning.reference_plans import DATA, PROBLEMS, plan_problem, replan_sequence, summary

REFERENCE = json.loads(DATA.read_text())
TOLERANCE = 1e-9


def _same(got: dict, want: dict) -> None:
    assert got["status"] == want["status"]
    assert got["iterations"] == want["iterations"]
    assert got["sides"] == want["sides"]
    np.testing.assert_allclose(got["footsteps"], want["footsteps"], rtol=0, atol=TOLERANCE)
    np.testing.assert_allclose(got["final_q"], want["final_q"], rtol=0, atol=TOLERANCE)


@pytest.mark.parametrize("name", list(PROBLEMS))
def test_plan_reproduces_reference(planner: FootstepPlanner, name: str) -> None:
    _same(summary(plan_problem(planner, name)), REFERENCE["plans"][name])


def test_replans_reproduce_reference(planner: FootstepPlanner) -> None:
    got = replan_sequence(planner)
    assert len(got) == len(REFERENCE["replans"])
    for g, w in zip(got, REFERENCE["replans"], strict=True):
        assert g["status_replan"] == w["status_replan"]
        _same(g, w)
