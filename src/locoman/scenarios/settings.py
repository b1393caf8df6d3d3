"""How a scenario is run: its settings, grouped by the concern they tune.

`RunSettings` holds one group per stage of the run: the planner (`PlannerSettings`), the
control loop (`ControlSettings`), perception (`PerceptionSettings`) and replanning
(`ReplanSettings`); each has one default, documented here and nowhere else.

The planner's margin of the final CoM inside the support polygon is 0.04 m in a run where
``locoman plan`` (`FootstepPlanner`) uses 0.02 m: in a run the reach's CoM transfer moves the
ZMP past the final CoM by about ``z_c / g * c''``, which the larger margin keeps inside the
soles. Both are the values the acceptance runs and the plan tests were measured with.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from locoman.control.gains import Gains
from locoman.errors import InvalidInput
from locoman.robots import Robot
from locoman.walking import StepTiming


@dataclass(frozen=True)
class PlannerSettings:
    """The footstep planner of the run (`FootstepPlanner`).

    Attributes:
        com_margin: margin of the final CoM inside the support polygon [m] (see the module).
        step_margin: the step limits shrink by this much (m, rad): a sole slips by a
            millimetre or so when it lands in MuJoCo, and the executed steps must stay within
            the limits.
        knee_bend: the final posture's knees stay at least this bent [rad] (`bent_knee_limits`;
            the robot's start keeps its bend if less): the legs are singular at a straight
            knee, where the controller's law jumped a knee from -0.8 to 2.5 rad/s in one
            period (docs/reliability.md, class 24). Plans from a standing start bend the
            knees 0.46 rad or more; a replan at the edge of the reach (fewer steps) had 0.14.
            In the reach the controller's ``hqp`` law keeps them too (`keep_knees_bent`, class
            56: the reach's path to a knee on its bend straightened it past the bend).
    """

    com_margin: float = 0.04
    step_margin: tuple[float, float] = (0.005, 0.01)
    knee_bend: float = 0.3


@dataclass(frozen=True)
class ControlSettings:
    """The control loop: controller, walk, reach and when the run stops.

    Attributes:
        law: the controller's resolution law, ``hqp`` (joint limits hold: the planner's final
            postures sit on some of them) or ``projected`` (the paper's, no limits).
        gains: task gains (`Gains()` when None).
        walk_height: CoM height while walking [m] (None: the robot profile's
            ``walking.com_height``, low enough that the knees stay bent on the longest steps;
            `RunSettings.for_robot` fills it, `zc` reads it).
        timing: step timing (None: the profile's single and double support times).
        reach_duration: time of the CoM transfer to the final posture's CoM [s].
        reach_bound: in the reach, the hand target is the goal moved at most this far (x, y)
            from the plan's palm target [m]: the stance was planned for that target, and a
            goal drifting farther (a balloon in the wind, in a scenario that does not plan
            again from the stance) is missed standing, not chased by the arms until the robot
            falls.
        posture_threshold: posture error below which the hand task enters [rad].
        reachable_damping: the least damping of the ``hqp`` law's reachable rates (`HqpLaw`
            ``damping``, docs/control.md "period-2 cycle") [row units per rad]; 0 by default.
        loop_gain: the bound of the ``hqp`` law's discrete loop gain (`HqpLaw` ``loop_gain``,
            docs/control.md "the loop-gain bound"): a held target out of reach settles
            instead of flipping the arm between its speed limits (0: off).
        reach_follow: the hand follows a goal up to this far from the grasp point the
            reach's final posture was planned for [m]; once the goal is farther (on two
            updates in a row), the robot stands up and plans again from its stance.
        stance_tolerance: a walk that ends with the soles of its plan's final posture farther
            than this from the feet [m, and rad in heading] is planned again from the stance
            before the reach (`Approach`).
        limit_margin: the planner's final postures, the posture reference, keep this far
            inside the joint limits [rad] (`FootstepPlanner` ``joint_margin``).
        stabilize: the `WalkingStabilizer` on the references whenever the simulator measures
            foot forces and the robot's state (MuJoCo), released for the reach (its
            corrections fade out over the transfer); False turns it off.
        stop_error: the run stops once the hand task's error is below this [m] ...
        stop_speed: ... and every joint and base speed below this [rad/s, m/s].
        confirm_lifts: the most times a settled hand lifts to confirm a target that may
            have moved unseen (`Confirmation`, docs/reliability.md class 46).
        confirm_wait: the longest a lifted hand waits for a sighting [s]; none: lost.
        confirm_move: the time of the hand's move up, and of its move back [s] (a
            minimum-jerk path: the hand target set at once threw the ZMP out).
        max_time: the walk and the reach stop at this simulated time at the latest [s]
            (later by each confirmation's bound, `Confirmation.bound`).
    """

    law: str = "hqp"
    gains: Gains | None = None
    walk_height: float | None = None
    timing: StepTiming | None = None
    reach_duration: float = 3.0
    reach_bound: float = 0.1
    posture_threshold: float = 0.05
    reachable_damping: float = 0.0
    loop_gain: float = 0.5
    reach_follow: float = 0.05
    stance_tolerance: float = 0.01
    limit_margin: float = 0.05
    stabilize: bool = True
    stop_error: float = 0.001
    stop_speed: float = 0.01
    confirm_lifts: int = 2
    confirm_wait: float = 1.5
    confirm_move: float = 2.0
    max_time: float = 60.0

    @property
    def zc(self) -> float:
        """The walking CoM height [m], once `RunSettings.for_robot` has filled it."""
        if self.walk_height is None:
            raise InvalidInput("walk_height is unset: pass the settings through for_robot")
        return self.walk_height


@dataclass(frozen=True)
class PerceptionSettings:
    """Perception in the loop (`Perception`).

    Attributes:
        rate: perception updates per second of simulated time [Hz].
        occluded: with the palm this close to an estimate's grasp point [m], the hand hides
            the object from the cameras (seen in MuJoCo: the estimate sinks by 2 to 4 cm as the
            palm covers the top of the ball): that estimate does not move the goal (not for
            ``ideal`` perception, the ground truth).
        lost_after: updates in a row whose images show the estimate's place without finding
            the target, after which it is lost and searched for again (`Sensing`).
    """

    rate: float = 10.0
    occluded: float = 0.3
    lost_after: int = 5


MAX_PLANNER_SLOWDOWN = 10.0
"""The largest planner slowdown factor of `ReplanSettings` (and of the sweeps' envelope)."""


@dataclass(frozen=True)
class ReplanSettings:
    """Replanning in the loop (`OnlinePlan`).

    Attributes:
        budget_ms: wall-time budget of each replan [ms] (None: the strategy's default, a
            stepping period for ``timeout``, none for the others).
        slowdown: the planner slowdown factor, in [1, `MAX_PLANNER_SLOWDOWN`]: a replan's
            result reaches the pattern generator after this times its measured compute time
            (simulated time), as on a machine that many times slower (or loaded).
        compute_ms: compute times [ms] that the replans after the initial plan count in
            turn instead of their measured ones (each >= 0; measured beyond the last): a
            run's recorded ``replans[1:].ms`` replay its timing, so a run that failed under
            load runs again the same (`ComputeTimes`, ``locoman run --replan-times``).
    """

    budget_ms: float | None = None
    slowdown: float = 1.0
    compute_ms: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        s = self.slowdown
        number = isinstance(s, int | float) and not isinstance(s, bool)
        if not (number and 1 <= s <= MAX_PLANNER_SLOWDOWN):
            raise InvalidInput(
                f"--planner-slowdown must be in [1, {MAX_PLANNER_SLOWDOWN:g}], got {s!r}"
            )
        times = tuple(float(ms) for ms in self.compute_ms)
        if not all(math.isfinite(ms) and ms >= 0 for ms in times):
            raise InvalidInput(f"replan compute times must be finite and >= 0 ms, got {times}")
        object.__setattr__(self, "compute_ms", times)


@dataclass(frozen=True)
class RunSettings:
    """How a scenario is run, by concern (see the module).

    ``RunSettings(control=ControlSettings(law="projected"))`` changes one setting.
    """

    planner: PlannerSettings = field(default_factory=PlannerSettings)
    control: ControlSettings = field(default_factory=ControlSettings)
    perception: PerceptionSettings = field(default_factory=PerceptionSettings)
    replanning: ReplanSettings = field(default_factory=ReplanSettings)

    def for_robot(self, robot: Robot) -> RunSettings:
        """These settings with the walking height and step timing left to the robot filled
        from its profile."""
        walking = robot.description.walking
        c = self.control
        control = replace(
            c,
            walk_height=walking.com_height if c.walk_height is None else c.walk_height,
            timing=c.timing
            or StepTiming(
                single_support=walking.single_support,
                double_support=walking.double_support,
                swing_height=walking.swing_height,
            ),
        )
        return replace(self, control=control)
