"""The look at the start of a run: the robot stands, balanced, and perceives until it sees the
target, searching for it by its gaze and then by turning in place (`SearchPattern`).

1. **Look**: the first ``updates`` perception updates with the head as it stands (one update
   that sees the target ends the phase; a target in view at the start is found by the update
   at t = 0, before any control period).
2. **Gaze search**: the gaze (neck and waist, within their limits: the controller's gaze task)
   turns to the pattern's ``points`` (bearing from the feet's heading, distance from the
   stance midpoint, on the floor or at the pattern's ``height``) in turn; each is held until
   the gaze is on it (error below ``settled``) and ``dwell`` more, at most ``hold`` (the gaze
   turns at the controller's ``gaze_speed``, 0.3 rad/s by default). Consecutive bearings
   (from 0) are less than pi/2 apart: the gaze task's error (the sines of the angles off the
   optical axis) also vanishes for a point behind the cameras, and a jump of 2.4 rad turned
   the head up and back to look away from its point.
3. **Turn in place**: steps turning the stance by ``turn`` [rad] (left), ``turn_step`` per pair
   of steps (`SearchPattern.turning_steps`: inside the step limits, the run's step margin
   in, from whatever stance the robot stands in), walked by the pattern generator, the gaze
   held on the last point (ahead of the turn). A sighting during the turn ends it at the end
   of the pair after the next two steps (`TURN_AHEAD`; the feet side by side). Then the gaze
   on the pattern's ``after`` points from the turned stance, as in 2.
4. Then "not found": the phase's verdict names the search.

Once seen, a target farther than ``face`` (pi/2) from the stance's heading is faced first:
steps turning the stance toward it, the gaze ahead of the turn as in 3 (docs/reliability.md,
class 16: planned from a stance facing away, the walk stepped backward while turning and fell).

With the default pattern (the wall, the balloon; the door's is its own, at the handle) the gaze
sees bearings within about 1.6 rad of the start heading (the cameras' half field of view, 0.5
rad, beyond the 1.2 rad bearings), and the turn, led by the gaze, the rest: the whole circle
at the distances the floor points show (about 1 to 3.5 m). Worst case (not found): 0.5 s of
looking, about 11 s of gaze search and 16 steps of turning (about 13 s): 24 s. A target on
the floor (the ball) is searched for by the pattern derived from the cameras for the floor it
may lie on (`floor_search`: docs/scenarios/ball.md, "The search").

The phase ticks the run's `ControlLoop` with one `PatternGenerator` (standing, then turning),
which the walk goes on with (`WalkPhase`): its clock is the loop's. A look later in the run
(a target lost, searched for again from the stance: `Approach`) has a generator whose clock
starts at 0: its samples are shifted to the loop's time.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from locoman.geometry import stance_midpoint, wrap_angle
from locoman.scenarios.goal import Goal
from locoman.scenarios.loop import ControlLoop, Reference
from locoman.scenarios.search_pattern import Point, SearchPattern
from locoman.scenarios.sensing import Sensing
from locoman.scenarios.verdict import Verdict
from locoman.walking import PatternGenerator

TURN_AHEAD = 2
"""Steps of the turn still walked after a sighting, before the end of their pair: the steps
within the pattern generator's preview (1.6 s, two steps of 0.8 s) stay as they were. Ending
the turn at the end of the pair under way changed the ZMP reference inside the preview and
the ZMP left the support polygon by 1.3 cm, 0.03 s after the sighting (ball sweep seed 3,
run 12, noisy perception)."""


class LookPhase:
    """Stand, perceive and search until the target is seen (see the module).

    Args:
        loop: the run's control loop (the robot standing, balanced).
        sensing: the target's perception (no goal yet).
        generator: the pattern generator standing at the loop's feet, its clock the loop's.
        pattern: the search (`SearchPattern()` when None).
        step_margin: (distance [m], angle [rad]) the turning steps keep inside the robot's
            step limits (the run's planner's, `PlannerSettings.step_margin`).

    Its verdict: "" with ``goal`` set once seen (at the end of a pair of turning steps), else
    why not (not found after the search, a fall).
    """

    def __init__(
        self,
        loop: ControlLoop,
        sensing: Sensing,
        generator: PatternGenerator,
        pattern: SearchPattern | None = None,
        step_margin: tuple[float, float] = (0.0, 0.0),
    ):
        self.loop = loop
        self.step_limits = loop.simulator.robot.description.step_limits.shrunk(*step_margin)
        self.sensing = sensing
        self.generator = generator
        self.pattern = SearchPattern() if pattern is None else pattern
        self.goal: Goal | None = None
        self.stage = "look"  # look, gaze, turn, after, done; face once seen behind
        self.looks = 0  # perception updates made
        self._point = -1  # index into the pattern's points (or its after points)
        self._since = 0.0  # when the current gaze point was set [s]
        self._on = math.inf  # when the gaze got on it [s]
        self._turn_start = 0  # the generator's index of the first turning step
        self._gaze_error = math.inf  # the gaze task's error at the last period
        self._facing: Point = (0.0, 0.0)  # the gaze's point while facing a target seen behind
        self.t0 = loop.t - generator.time  # the loop's time at the generator's 0 [s]
        loop.controller.set_posture(loop.q_ref)  # stand as it stands

    def tick(self, t: float) -> Verdict | None:
        """Perceive at ``t`` [s]; found and standing: done; else search one period on."""
        if self.goal is None:
            before = len(self.sensing.perception.updates)
            self.goal = self.sensing.start() if t == 0.0 else self.sensing.look(t)
            self.looks += len(self.sensing.perception.updates) - before
            if self.goal is not None and self.stage == "turn":
                self._stop_turning()
        if self.goal is not None and self.generator.finished and not self._start_facing(self.goal):
            return Verdict("")
        if self.goal is None and not self._search(t):
            return Verdict(self._not_found())
        if self.stage == "face":  # the gaze ahead of the turn, as in the search's turn
            self.loop.controller.set_gaze_target(self._gaze_point(self._facing))
        tick = self.loop.tick(self.reference())
        self._gaze_error = tick.output.errors.get("gaze", math.inf)
        return tick.verdict

    def reference(self) -> Reference:
        """The generator's current reference, at the loop's time."""
        g = self.generator
        sample = g.sample()
        shifted = replace(sample, t=sample.t + self.t0)
        return Reference(shifted, footprints=g.footprints, generator=g)

    @property
    def turned(self) -> bool:
        """Whether the robot stepped (its feet are not where they started)."""
        return self.generator.first_modifiable > 0

    def _search(self, t: float) -> bool:
        """Move the search on at ``t`` [s]; False once it is over."""
        p, ctl = self.pattern, self.loop.controller
        if self.stage == "look" and self.looks >= p.updates:
            self.stage = "gaze"
        if self.stage in ("gaze", "after") and self._next_gaze(t):
            points = p.points if self.stage == "gaze" else p.after
            self._point += 1
            if self._point < len(points):
                ctl.set_gaze_target(self._gaze_point(points[self._point]))
                self._since, self._on = t, math.inf
            elif self.stage == "gaze" and p.turn != 0.0:
                self.stage = "turn"
                self._turn_start = len(self.generator.plan)
                self.generator.append_steps(p.turning_steps(self.generator, self.step_limits))
            else:
                self.stage = "done"
        if self.stage == "turn":
            if self.generator.finished:
                self.stage, self._point = ("after", -1) if p.after else ("done", self._point)
            else:  # the gaze ahead of the turn, on the last point from the feet's heading
                ctl.set_gaze_target(self._gaze_point(p.points[-1]))
        return self.stage != "done"

    def _start_facing(self, goal: Goal) -> bool:
        """Whether turning in place toward ``goal`` starts now (it is seen beyond the
        pattern's ``face`` bearing, and was not faced yet)."""
        if self.stage == "face":
            return False
        left, right = self.generator.footprints[:2]
        x, y, heading = stance_midpoint(left.pose, right.pose)
        target = goal.grasp_point
        bearing = wrap_angle(math.atan2(target[1] - y, target[0] - x) - heading)
        if abs(bearing) <= self.pattern.face:
            return False
        self.stage = "face"
        distances = [d for _, d in self.pattern.points]
        near = min(max(math.hypot(target[0] - x, target[1] - y), min(distances)), max(distances))
        self._facing = (math.copysign(max(abs(b) for b in self.pattern.bearings), bearing), near)
        steps = self.pattern.turning_steps(self.generator, self.step_limits, bearing)
        self.generator.append_steps(steps)
        return True

    def _next_gaze(self, t: float) -> bool:
        """Whether the gaze is done with its point at ``t`` [s] (or has none yet)."""
        if self._point < 0:
            return True
        p = self.pattern
        if self._on == math.inf and self._gaze_error < p.settled:
            self._on = t
        return t >= self._on + p.dwell or t >= self._since + p.hold

    def _gaze_point(self, point: Point) -> np.ndarray:
        """(3,) the gaze point ``point`` (bearing [rad], distance [m]) from the current
        stance, at the pattern's ``height`` [m]."""
        left, right = self.generator.footprints[:2]
        x, y, heading = stance_midpoint(left.pose, right.pose)
        bearing, d = point
        a = heading + bearing
        return np.array([x + d * math.cos(a), y + d * math.sin(a), self.pattern.height])

    def _stop_turning(self) -> None:
        """End the turn at the end of the pair of steps after the next ``TURN_AHEAD`` steps."""
        g = self.generator
        ahead = g.first_modifiable - self._turn_start + TURN_AHEAD
        keep = min(self._turn_start + ahead + ahead % 2, len(g.plan))
        g.remove_steps(len(g.plan) - keep)

    def _not_found(self) -> str:
        return (
            f"{self.sensing.perception.estimator.name} perception did not find the target: "
            f"{self.looks} updates over {self.loop.t:.1f} s, looking ahead, then "
            f"{self.pattern.describe()}"
        )
