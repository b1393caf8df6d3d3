"""The reach's confirmation: a settled hand ends the reach only on a target the cameras saw.

A ball that rolls while the reaching hand and arm hide it from the cameras is not measured;
its estimate stays where it was last seen, and the hand settled there (docs/reliability.md
classes 26, 27, 32 and 46: the palm 6.8 to 103 cm off in MuJoCo). So, for a target that may
move unseen (`Scenario.searched_when_lost`) seen through a perception the hand hides it from
(not ``ideal``), a settle does not end the reach while the target has been unseen for longer
than the tracker's expected gap (``gap``: the updates after which a target whose place the
images show is lost, `Sensing.lost_after`), unless its latest measurement was made with the
palm over it, within ``tolerance`` of where the hand settled (`Sensing.covered_off`: the ball
was under the palm, class 86). The hand then lifts clear of the object, up and away from the
body (`clear_of_sight`), on a minimum-jerk path of ``move`` s, the gaze on the goal, and the
cameras look:

- a sighting (once the move up has ended) sends the hand back to the goal as it then is (a
  goal moved beyond ``reach_follow`` is the reach's "goal left the reach": the robot stands up
  and plans again from the stance); the next settle ends the reach if that sighting found the
  target within ``tolerance`` of where the hand had settled, else the hand lifts again, at most
  ``lifts`` times;
- the estimate's place shown empty (its pixels clear of the robot's own, `Perception.shows`)
  is the target lost (`Sensing.lost`): the robot stands up and searches for it from the
  stance (`Approach`);
- no sighting within ``wait`` of the move up's end with the place never shown (in MuJoCo the
  lifted arm may still cover it in the images) leaves the cameras blind to it: with a lift
  left, the hand moves from there to another point clear of it, off the cameras' line of sight
  (`off_line_of_sight`), and looks again; blind there too, the target is lost (`Sensing.lost`)
  and searched for from the stance. Before, a blind lift went back to the goal it had and the
  reach ended there: a robot leaning sideways over the ball, its cameras beyond the ball on
  the hand's side, lifted the hand into their line of sight, the wrist 5 cm from it, and the
  ball rolled away unseen meanwhile (MuJoCo ball seed 143 run 0, docs/reliability.md class 88).
  Once in a run only (``searches``, `Sensing.lost_unseen`): after that search, a lift that
  sees nothing goes back to the goal it has and the reach ends there. The same for a lift
  whose images never framed the target's place (`Perception.frames`, the robot's body aside):
  its cameras could not look there, so it says nothing of the target (G1's cameras do not
  see the ball at its feet; lost after two such lifts, its search from the stance looked 1.8 m
  away and never found it again). A ball that stayed
  where the hand had settled, hidden from both lifts, was found there again by the stand-up,
  reached from the same stance, and lifted blind again: a cycle of 14.25 s that each reach's
  two lifts extended the time limit by 19 s, a run without end (MuJoCo ball seed 143 run 3).

Time bound of one lift (`Confirmation.bound`): ``4 * move + wait`` (up, the longest look, back
across and down, and as long again to settle, the reach's settings restored once the hand is
back, `home`); each lift extends the run's time limit by it (`ControlLoop.extra_time`), at
most ``lifts`` times in one reach (docs/scenarios/ball.md); a walk after a lift whose sighting
took the goal out of the reach, or after a target lost, is a new approach, not in the bound.
"""

from __future__ import annotations

from collections.abc import Sequence
from enum import Enum

import numpy as np

from locoman.geometry import Footstep


class Step(Enum):
    """Where a confirmation is."""

    IDLE = "idle"  # no lift under way
    UP = "up"  # the hand moving up
    LOOK = "look"  # lifted, waiting for a sighting
    BACK = "back"  # the hand moving back to the goal


class Confirmation:
    """Whether a settled reach may end, and the lifts that confirm its target (see the module).

    Args:
        needed: confirm at all (a target that may move, hidden from the perception by the hand).
        gap: a target unseen for longer than this is not confirmed [s].
        tolerance: a sighting this close to where the hand had settled confirms it [m].
        lifts: the most lifts of one reach.
        wait: the longest a lifted hand waits for a sighting [s].
        move: the time of the hand's move up and of its move back [s].
        searches: lifts that see nothing take the target as lost (else, as after a first
            such loss in the run, the reach ends on what it has: see the module).
    """

    def __init__(
        self,
        *,
        needed: bool,
        gap: float,
        tolerance: float,
        lifts: int,
        wait: float,
        move: float,
        searches: bool = True,
    ):
        self.needed = needed
        self.searches = searches
        self.gap = gap
        self.tolerance = tolerance
        self.lifts = lifts
        self.wait = wait
        self.move = move
        self.step = Step.IDLE
        self.count = 0  # lifts so far
        self.confirmed = False  # the latest lift's sighting found the target where it was
        self.blind = False  # the latest lift saw nothing: lift elsewhere, lost, or the end
        self.framed = False  # the latest lift's images framed the target's place (`frame`)
        self.settled_on = np.zeros(3)  # the grasp point the hand had settled on [m]
        self.seen: np.ndarray | None = None  # the grasp point of the lift's sighting [m]
        self.path: tuple[list[np.ndarray], float] | None = None  # its points, start [s]
        self._looked_at = 0.0  # when the move up under way ended [s]

    @property
    def busy(self) -> bool:
        """Whether a lift is under way (the hand is the confirmation's, not the reach's)."""
        return self.step is not Step.IDLE

    @property
    def bound(self) -> float:
        """The longest time one lift takes [s]: up, the longest look, back (across, then
        down), and as long as a move again to settle (see the module)."""
        return 4.0 * self.move + self.wait

    def may_end(self, unseen_for: float, covered_off: float = float("inf")) -> bool:
        """At a settle, the target unseen for ``unseen_for`` [s], its latest measurement with
        the palm over it ``covered_off`` [m] from where the hand settled (inf: none,
        `Sensing.covered_off`): whether the reach may end (else `lift`). A target measured
        under the palm where the hand settled is confirmed (no lift: the lift of MuJoCo seed
        138 run 4 was of a ball under the palm since its last measurement, class 86)."""
        if not self.needed or unseen_for <= self.gap or covered_off <= self.tolerance:
            return True
        telling = self.searches and self.framed  # a blind lift that says the target is gone
        return self.confirmed or (self.blind and not telling) or self.count >= self.lifts

    @property
    def again(self) -> bool:
        """Whether the lift that saw nothing (`blind`) is followed by another, elsewhere (a
        lift left; else `loses`), its images having framed the target's place."""
        return self.blind and self.searches and self.framed and self.count < self.lifts

    @property
    def loses(self) -> bool:
        """Whether the lift that saw nothing (`blind`) takes the target as lost (the last
        lift, ``searches``, its images having framed the target's place; else the hand goes
        back and the reach ends: see the module)."""
        return self.blind and self.searches and self.framed and self.count >= self.lifts

    def lift(self, t: float, aimed: np.ndarray, grasp_point: np.ndarray, up: np.ndarray) -> None:
        """From ``t`` [s], the hand target from ``aimed`` (3,) up to ``up`` (3,) [m], the hand
        having settled on ``grasp_point`` (3,) [m]."""
        self.count += 1
        self.step, self.confirmed, self.seen, self.blind = Step.UP, False, None, False
        self.framed = False
        self.settled_on = np.array(grasp_point, dtype=float)
        self.path = ([np.array(aimed, dtype=float), np.array(up, dtype=float)], t)

    def sighted(self, grasp_point: np.ndarray) -> None:
        """A sighting in the lift found the target's grasp point at ``grasp_point`` (3,) [m]."""
        if self.step in (Step.UP, Step.LOOK):
            self.seen = np.array(grasp_point, dtype=float)

    def frame(self, framed: bool) -> None:
        """An update in the lift whose images ``framed`` the target's place or not
        (`Perception.frames`: inside both images, the robot's body aside)."""
        if self.step in (Step.UP, Step.LOOK):
            self.framed = self.framed or framed

    def hand(self, t: float) -> np.ndarray | None:
        """The hand target (3,) [m] at ``t`` [s] on the move under way (None: none)."""
        if self.path is None:
            return None
        points, t0 = self.path
        k = min(max(int((t - t0) // self.move), 0), len(points) - 2)  # the segment under way
        tau = min(max((t - t0 - k * self.move) / self.move, 0.0), 1.0)
        s = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
        return points[k] + s * (points[k + 1] - points[k])

    def due_back(self, t: float) -> bool:
        """Whether the hand goes back now, at ``t`` [s] (once): lifted, with a sighting, or
        having waited ``wait`` without one (`blind`)."""
        if self.step is Step.UP and self.path is not None and t >= self.path[1] + self.move:
            self.step = Step.LOOK
            self._looked_at = t
        if self.step is not Step.LOOK:
            return False
        if self.seen is not None:
            self.confirmed = bool(np.linalg.norm(self.seen - self.settled_on) <= self.tolerance)
            return True
        self.blind = t - self._looked_at >= self.wait
        return self.blind

    def back(self, t: float, end: np.ndarray) -> None:
        """From ``t`` [s], the hand target from the lift back to ``end`` (3,) [m]: across to
        above it, then down onto it, ``move`` each (straight back, the hand's edge came down
        on the ball's side and pushed it, and the robot fell: MuJoCo, seed 123 run 2)."""
        assert self.path is not None
        up, end = self.path[0][-1], np.array(end, dtype=float)
        self.path = ([up, np.array([end[0], end[1], up[2]]), end], t)
        self.step = Step.BACK

    def home(self, t: float) -> bool:
        """At ``t`` [s]: once the move back is over, the lift ends (the reach settles again);
        whether it ended now."""
        if self.step is Step.BACK and self.path is not None and t >= self.path[1] + 2 * self.move:
            self.step, self.path = Step.IDLE, None
            return True
        return False


def clear_of_sight(
    position: np.ndarray, grasp_point: np.ndarray, occluded: float, heading: float, side: str
) -> np.ndarray:
    """The palm point (3,) [m] lifted clear of an object at ``position`` (3,) [m] grasped at
    ``grasp_point`` (3,), by the ``side`` hand of a robot whose stance faces ``heading`` [rad]
    (world yaw): ``occluded`` (the distance within which `Sensing` takes the palm as hiding
    the object) from the grasp point at 45 deg between straight up and the stance's lateral
    axis on the hand's side (away from the body), raised by the object's radius (the grasp
    point's distance from its centre).

    Straight up, the arm between the shoulder and the lifted palm still covered the ball in
    MuJoCo's images (docs/reliability.md class 46); sideways by as much stretched the arm to
    its singular posture and threw the ZMP out (kinematic, branch ``confirm10``). The side is
    the robot's, not the line of sight's: taken normal to the line of sight from the cameras,
    it assumed them behind the ball, and a robot leaning over the ball (the cameras beyond
    and to the right of the grasp point) lifted its right hand across the body onto the
    thigh and fell (class 86)."""
    left = np.array([-np.sin(heading), np.cos(heading)])
    return _lifted(position, grasp_point, occluded, left if side == "left" else -left)


def off_line_of_sight(
    position: np.ndarray,
    grasp_point: np.ndarray,
    occluded: float,
    eye: np.ndarray,
    body: np.ndarray,
) -> np.ndarray:
    """The palm point (3,) [m] lifted clear of an object at ``position`` (3,) [m] grasped at
    ``grasp_point`` (3,), off the line of sight from the cameras at ``eye`` (3,) [m]: as
    `clear_of_sight`, but its horizontal offset normal to the line of sight's, on the side away
    from the robot's ``body`` (2,) (the stance's centre) [m]; so at least ``occluded`` *
    cos(45 deg) from that line. The lift elsewhere after a lift that saw nothing: the stance's
    side of the hand, with the cameras leaned over beyond the ball on that side, lifted the
    wrist into the line of sight (docs/reliability.md class 88)."""
    grasp_point = np.asarray(grasp_point, dtype=float)
    sight = grasp_point[:2] - np.asarray(eye, dtype=float)[:2]
    away = grasp_point[:2] - np.asarray(body, dtype=float)[:2]
    norm = float(np.hypot(*sight))
    normal = away if norm < 1e-9 else np.array([-sight[1], sight[0]]) / norm
    if normal @ away < 0.0:
        normal = -normal
    return _lifted(position, grasp_point, occluded, normal / max(float(np.hypot(*normal)), 1e-12))


def _lifted(
    position: np.ndarray, grasp_point: np.ndarray, occluded: float, direction: np.ndarray
) -> np.ndarray:
    """The palm point (3,) [m] ``occluded`` [m] from ``grasp_point`` (3,) at 45 deg between
    straight up and the horizontal unit ``direction`` (2,), raised by the object's radius (the
    grasp point's distance from its centre ``position`` (3,))."""
    radius = float(np.linalg.norm(np.asarray(grasp_point) - np.asarray(position)))
    offset = np.array([*(occluded * _HALF * direction), occluded * _HALF + radius])
    return np.asarray(grasp_point, dtype=float) + offset


def stance_heading(feet: Sequence[Footstep]) -> float:
    """The heading [rad] of a stance on ``feet``: the mean direction of their yaws."""
    yaws = np.array([foot.yaw for foot in feet], dtype=float)
    return float(np.arctan2(np.sin(yaws).sum(), np.cos(yaws).sum()))


_HALF = float(np.sqrt(0.5))
"""cos(45 deg) = sin(45 deg)."""
