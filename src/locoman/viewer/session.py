"""The viewer's planning state: the target object's position in, a plan (or a refusal) out.

The first plan is Algorithm 1 from half-sitting at the origin (`FootstepPlanner.plan`, as
``locoman run`` plans); every later target goes through the `Replanner` (Algorithm 2) with the
chosen strategy, warm from the last safe plan. A refused target leaves that plan in place.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from locoman.checks import validate_point
from locoman.errors import UnknownChoice
from locoman.planning import FootstepPlanner, Plan, Replanner
from locoman.robots import SIDES, Robot
from locoman.scenarios import RunSettings, Scenario, make_scenario, make_simulator
from locoman.scenarios.goal import Goal
from locoman.sim.objects import SceneObject
from locoman.tasks import Obstacle
from locoman.viewer import STRATEGIES

EYE_HEIGHT = 1.5  # [m] where the viewer's goals take the cameras to be (the gaze is not drawn)


@dataclass(frozen=True)
class PlanEvent:
    """The outcome of one target change.

    Attributes:
        status: ``reached``, ``unreachable`` (refused: the last safe plan stays) or another
            status of `Plan`.
        steps: planned steps of the new plan (0 when refused).
        ms: the planner's time [ms].
        target: (3,) the target object's position asked for [m].
        reason: why it was refused ("" when accepted).
        plan: the current (last safe) plan, None before any reached plan.
    """

    status: str
    steps: int
    ms: float
    target: np.ndarray
    reason: str
    plan: Plan | None

    @property
    def accepted(self) -> bool:
        """Whether the target's plan replaced the previous one."""
        return self.status == "reached"

    def line(self) -> str:
        """``plan: STATUS N steps T ms target X Y Z`` (the stdout line of ``locoman view``)."""
        x, y, z = (float(v) for v in self.target)
        where = f"target {x:.3f} {y:.3f} {z:.3f}"
        return f"plan: {self.status} {self.steps} steps {self.ms:.1f} ms {where}"


class PlanSession:
    """Plans for the target object of scenario ``name`` wherever the user puts it.

    The target is the object's position as the simulator reports it (the run's goal: the
    ball's centre; the door leaf's origin on its hinge axis). `scenario_at` makes the scenario
    with its object there, for a run.

    Args:
        robot: the robot.
        name: a scenario of `SCENARIOS`.
        target: the scenario's ``--target`` (its default when None).
        strategy: replanning strategy, one of `STRATEGIES`.
        settings: run settings whose planner options are used (`RunSettings()` when None).
    """

    def __init__(
        self,
        robot: Robot,
        name: str,
        *,
        target: Sequence[float] | None = None,
        strategy: str = "frozen",
        settings: RunSettings | None = None,
    ):
        settings = RunSettings() if settings is None else settings
        self.name = name
        scenario = make_scenario(name, target=target)
        state = make_simulator("kinematic", robot, scenario).object_state(scenario.target_object)
        self.start = np.asarray(state.position, dtype=float)
        self.center = np.asarray(getattr(scenario, "center", self.start), dtype=float)
        self.scenario = scenario
        self.radius = float(getattr(_target_object(scenario), "radius", 0.05))
        self.planner = FootstepPlanner(
            robot,
            com_margin=settings.planner.com_margin,
            step_margin=settings.planner.step_margin,
        )
        self.strategy = _strategy(strategy)
        self.hand = scenario.hand
        self.replanner: Replanner | None = None
        self.position = self.start.copy()

    @property
    def plan(self) -> Plan | None:
        """The last safe plan (None before the first reached one)."""
        return None if self.replanner is None else self.replanner.plan

    @property
    def hands(self) -> tuple[str, ...]:
        """The hands the scenario may use: either for a one-hand task, else its own."""
        return SIDES if self.scenario.hand in SIDES else (self.scenario.hand,)

    def scenario_at(self, position: np.ndarray) -> Scenario:
        """The scenario with its target object at ``position`` (3,) [m] and the chosen hand
        (`make_scenario`; its ``--target`` moves with the object)."""
        scenario = make_scenario(self.name, target=self.center + (position - self.start))
        scenario.hand = self.hand
        return scenario

    def goal(self, position: np.ndarray) -> Goal:
        """The run's `Goal` for the target object at ``position`` (3,) [m] (its grasp point,
        the ground obstacles; the gaze as seen from the start's eye height)."""
        eye = np.array([0.0, 0.0, EYE_HEIGHT])
        return Goal.of(self.scenario, position, eye=eye, target=self.scenario.camera_target())

    def grasp_point(self, position: np.ndarray) -> np.ndarray:
        """(3,) the palm's target for the target object at ``position`` [m]."""
        return self.goal(position).grasp_point

    def obstacles(self, position: np.ndarray) -> list[Obstacle]:
        """The scene's ground obstacles and the ground the object covers at ``position``."""
        return self.goal(position).ground

    def set_target(self, position: Sequence[float] | np.ndarray) -> PlanEvent:
        """Move the target object to ``position`` (3,) [m] and replan."""
        self.position = validate_point(position, "target")
        goal = self.goal(self.position)
        grasp, obstacles = goal.grasp_point, goal.ground
        if self.replanner is None:
            return self._from_scratch(grasp, obstacles)
        self.replanner.set_target(grasp, obstacles=obstacles)
        result = self.replanner.replan()
        if not result.accepted:
            return self._event("unreachable", 0, result.ms, result.reason)
        return self._event(result.plan.status, result.plan.steps, result.ms, "")

    def set_strategy(self, strategy: str) -> None:
        """Replan with ``strategy`` (one of `STRATEGIES`) from now on."""
        self.strategy = _strategy(strategy)
        if self.replanner is not None:
            self.replanner = Replanner(self.planner, self.replanner.plan, strategy=self.strategy)

    def set_hand(self, hand: str) -> PlanEvent:
        """Plan for ``hand`` (``left``, ``right``, ``both``) from scratch: a frozen posture
        belongs to one hand."""
        if hand not in self.hands:
            raise UnknownChoice("hand", hand, self.hands)
        self.hand = hand
        self.replanner = None
        return self.set_target(self.position)

    def _from_scratch(self, grasp: np.ndarray, obstacles: list[Obstacle]) -> PlanEvent:
        plan = self.planner.plan(
            grasp, hand=self.hand, orientation=self.scenario.orientation, obstacles=obstacles
        )
        if not plan.reached:
            return self._event(plan.status, 0, plan.timing_ms, plan.reason)
        self.replanner = Replanner(self.planner, plan, strategy=self.strategy)
        return self._event(plan.status, plan.steps, plan.timing_ms, "")

    def _event(self, status: str, steps: int, ms: float, reason: str) -> PlanEvent:
        return PlanEvent(status, steps, ms, self.position.copy(), reason, self.plan)


def _target_object(scenario: Scenario) -> SceneObject:
    return next(o for o in scenario.objects() if o.name == scenario.target_object)


def _strategy(strategy: str) -> str:
    if strategy not in STRATEGIES:
        raise UnknownChoice("replanning strategy", strategy, STRATEGIES)
    return strategy
