"""What a scenario defines: the scene, the object the hand goes to, the grasp point on it."""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import TYPE_CHECKING, Protocol

import numpy as np

from locoman.perception.target import TargetModel, ball
from locoman.scenarios.verdict import Verdict
from locoman.sim.objects import ObjectState, SceneObject
from locoman.tasks import Obstacle
from locoman.tasks.grasp_stance import GraspStance
from locoman.tasks.hand import Orientation

if TYPE_CHECKING:
    from locoman.robots import Robot
    from locoman.scenarios.loop import AfterGrasp, Phase
    from locoman.scenarios.search_pattern import SearchPattern
    from locoman.scenarios.settings import RunSettings
    from locoman.sim.protocol import Simulator


class Predictor(Protocol):
    """Where the hand meets a moving target object, from its measurements (e.g. where a falling
    balloon comes down to the hands: `locoman.scenarios.landing.LandingPredictor`)."""

    def observe(self, t: float, position: np.ndarray, covariance: np.ndarray | None) -> None:
        """Take the measurement ``position`` (3,) [m] of time ``t`` [s], ``covariance`` (3, 3)
        [m^2] (None: not known)."""

    def landing(self, position: np.ndarray) -> np.ndarray:
        """(3,) where the object estimated at ``position`` (3,) will be met [m]."""
        ...

    def arrival(self) -> float | None:
        """[s] when the object is predicted where it is met (None: not known yet)."""
        ...


class Scenario(ABC):
    """A task for the robot: reach a point of an object of the scene with one hand.

    Attributes:
        name: the scenario's name (``locoman run NAME``).
        hand: ``left``, ``right`` or ``both`` (the palms' midpoint goes to the grasp point).
        target_object: name of the scene object the hand goes to.
        center: (3,) where the object is placed [m] (set by each scenario's constructor).
        orientation: palm orientation at the grasp (see `HandTask`).
        tolerance: largest final distance of the palm point to the grasp point of a success [m].
        options: names of the scenario's own keyword options (``locoman run`` options such as
            ``--wind``), taken by its constructor and `randomized`.
        ends_when_settled: the run ends once the hand has settled on its target (else only at
            a `watch` verdict, a fall or the time limit).
        hand_hides_target: the palm near the grasp point hides the object from the cameras
            (`PerceptionSettings.occluded`).
        plans_from_stance: the robot plans again from its stance when the walk ends off its
            final posture's stance (`Approach`), and, for a scenario that does not stand up in
            the reach, when the goal has moved beyond ``reach_follow`` of the plan's;
            False: the reach goes on from whatever stance.
        stands_up_in_reach: the robot stands up (`reach_duration`) and plans again from its
            stance when the goal leaves the reach (`ReachPhase.left`); False: the hands follow
            it within ``reach_bound`` (a falling balloon is down before a new stance).
        watched_in_reach: the gaze stays on the target through the reach, following it at
            every sighting (a falling balloon changes its landing point until it is down);
            False: the reach takes the gaze out, the final posture looks where the planner
            made it look.
        reach_posture_speed: the reach's posture closes its error no faster than this [rad/s]
            (the norm of its rows' feedback, `WholeBodyController.limit_posture_speed`): with
            the momentum out of the reach's stack, a posture 2.8 rad off its final one moved
            the ZMP out of the stance at ``gain * error`` (docs/reliability.md, class 83);
            None: at the posture's gain.
        target_rolls: the object may roll during the reach (a ball): the armed hand's target
            glides to each new goal over a perception period (`Glide`: stepped at each update,
            the arm's momentum put the ZMP out, docs/reliability.md class 92) and the reach is
            not done while the hand has yet to aim at the latest goal (class 91), nor left
            for the stand-up before the robot is still (class 92); False: the
            target steps to each goal (a fixed handle; the balloon's hands, which follow its
            landing point within ``reach_bound`` with the momentum balanced).
        searched_when_lost: the object may move away unseen (a ball that rolls): one not
            where it is estimated is lost and searched for again (`Sensing.lost`), and one
            that rolls after the walk's last landing is planned for from the stance at the
            walk's end (`WalkPhase.stance_kept`); False: the estimate stays.
        max_start_yaw: the largest start yaw [rad], either way, the scenario is measured to
            work from (`locoman run --start-yaw` refuses beyond, docs/reliability.md).
        grasp_stance: what the walk's final stance must allow beyond the grasp (every plan
            of the run keeps to it, `GraspStance`); None: any stance the hand reaches from.
        search_floor: (near, far) [m]: the target lies on the floor that far from the
            stance, and the look searches that floor (`floor_search`, at the start and for a
            lost target); None: ``search_pattern``.
        search_pattern: the look's search otherwise (None: the default `SearchPattern`).
    """

    name: str
    hand: str
    target_object: str
    center: np.ndarray
    orientation: Orientation = None
    tolerance: float = 0.01
    options: tuple[str, ...] = ()
    ends_when_settled: bool = True
    hand_hides_target: bool = True
    plans_from_stance: bool = True
    stands_up_in_reach: bool = True
    watched_in_reach: bool = False
    reach_posture_speed: float | None = None
    target_rolls: bool = False
    searched_when_lost: bool = False
    max_start_yaw: float = math.pi
    grasp_stance: GraspStance | None = None
    search_floor: tuple[float, float] | None = None
    search_pattern: SearchPattern | None = None

    @classmethod
    @abstractmethod
    def randomized(cls, seed: int) -> Scenario:
        """The scenario with its object placed at random (by ``seed``) within the documented
        ranges of its module."""

    @abstractmethod
    def objects(self) -> list[SceneObject]:
        """The scene objects (the ground is added by the simulators)."""

    @abstractmethod
    def grasp_point(self, state: ObjectState) -> np.ndarray:
        """(3,) where the palm point must go, for the target object in ``state`` [m]."""

    def obstacles(self) -> list[Obstacle]:
        """Ground obstacles the footprints keep off (none by default)."""
        return []

    def footprint(self, position: np.ndarray) -> list[Obstacle]:
        """Ground the target object covers when at ``position`` (3,) [m], which the feet keep
        off as it moves with the object's estimate (none by default)."""
        del position
        return []

    def assumed_position(self) -> np.ndarray | None:
        """(3,) where the target object is taken to be [m] until the cameras first see it; None
        (the default): the run needs it in sight at the start."""
        return None

    def predictor(self) -> Predictor | None:
        """A new predictor of where the hand meets the target object, fed with each
        measurement of a run (`Sensing`); None (the default): where the object is."""
        return None

    def check_for(self, robot: Robot, settings: RunSettings | None) -> None:
        """Raise `InvalidInput` when the scenario is outside its envelope for ``robot`` run with
        ``settings`` (None: the defaults); nothing by default."""
        del robot, settings

    def visible(self, eye: np.ndarray, point: np.ndarray) -> bool:
        """Whether the scene leaves ``point`` (3,) in sight of a camera at ``eye`` (3,) [m]
        (True by default: nothing in the scene hides the target)."""
        del eye, point
        return True

    def resting_height(self) -> float | None:
        """The height [m] of the target object's position when it rests where the scene puts
        it (a ball on the ground: its radius), which the estimates are conditioned on
        (`locoman.perception.support.at_height`); None (the default): not known."""
        return None

    def camera_target(self) -> TargetModel:
        """What the camera pipeline looks for to find the target object (`TargetModel`; the
        default: the orange ball `BALL` of the target object's radius, `ball`)."""
        target = next(o for o in self.objects() if o.name == self.target_object)
        return ball(float(getattr(target, "radius", 0.1)))

    def gaze_point(self, eye: np.ndarray, point: np.ndarray) -> np.ndarray:
        """Where a camera at ``eye`` (3,) looks while walking to the object estimated at
        ``point`` (3,) [m]: the object itself by default."""
        del eye
        return point

    def watch(self, simulator: Simulator) -> Verdict | None:
        """Called after every control period of the walk and reach (`Watch`): moves what the scene
        scripts (e.g. a falling balloon) and returns a `Verdict` to end the run there, judged
        from the simulated world; None (the default): the run goes on."""
        del simulator
        return None

    def after_grasp(self, start: AfterGrasp) -> Phase | None:
        """The phase to run on the loop once the hand has reached the target and closed on it
        (or failed to: ``start.grasped``), e.g. the door's pull; its verdict then judges the
        run. None (the default): the run ends at the grasp."""
        del start
        return None

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r}, {self.hand} hand -> {self.target_object!r})"
