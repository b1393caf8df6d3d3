"""Standing up before a plan from the stance: from a reach whose goal left the stance's reach
(`ReachPhase.left`), or from a walk that ended on a stance its final posture was not planned
for (`Approach`).

The feet stay; the CoM moves back over the midpoint of the feet at the walking height and the
waist upright with the feet's mean heading (`ReachTransfer`, from the reach's CoM at rest),
where a pattern generator starts a walk. The hand leaves the stack at once, the robot being
still (`WholeBodyController.release_hand`); the posture task, as active as it was,
follows a path from the configuration where the stand-up starts to the standing posture in step
with the transfer (the smooth step, with its rate as feedforward; after a walk, whose upper body
stays, it holds it); the gaze comes back on the latest goal; the angular momentum is left free,
as in the reach (the walk regulates it again). Before (sweep ball seed 5, runs 14 and 20), the
posture task restarted from activation 0 toward a standing posture 1.4 rad off (its rows then
only kept the previous velocities), the hand ramped out toward a goal 6 cm on and the momentum
task moved the arms and torso with nothing to hold them: the back knee ran to its limit in
1.2 s and the robot fell. After a reach the stabilizer starts afresh (the reach released it;
after a walk it goes on). Perception goes on (the object's scripted move too). Done when the
CoM has arrived and ``hold_until`` has passed (the standing reference is held meanwhile: while
a plan is computed); or at a fall, a watch's verdict or the time limit.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from locoman.control.profile import smooth_step
from locoman.control.reach_transfer import ReachTransfer
from locoman.geometry import yaw_rotation
from locoman.scenarios.loop import ControlLoop, Reference
from locoman.scenarios.phases.base import out_of_time
from locoman.scenarios.sensing import Sensing
from locoman.scenarios.verdict import Verdict


class StandPhase:
    """Stand up from the reach holding ``held`` (see the module).

    Args:
        loop: the run's control loop.
        sensing: the target's estimate and the latest goal.
        held: the reach's reference where it stopped (its CoM at rest, its waist).
        posture: (nq,) the standing configuration whose upper body the posture task goes to
            (None: the upper body stays as it is).
        reason: why the robot stands up (the replan's reason).
        restart: start the stabilizer afresh (it was released for a reach).
        duration: time of the transfer [s].
    """

    def __init__(
        self,
        loop: ControlLoop,
        sensing: Sensing,
        held: Reference,
        posture: np.ndarray | None,
        *,
        reason: str,
        restart: bool,
        duration: float,
    ):
        self.loop = loop
        self.reason = reason
        self.sensing = sensing
        self.footprints = held.footprints
        settings, ctl = loop.settings, loop.controller
        end = held.sample
        feet = (end.left, end.right)
        middle = np.mean([f.position for f in feet], axis=0)
        heading = float(np.mean([f.yaw for f in feet]))
        waist = held.waist[0] if held.waist is not None else yaw_rotation(heading)
        self.transfer = ReachTransfer(
            replace(end, t=loop.t),
            waist_start=waist,
            com=np.array([middle[0], middle[1], settings.zc]),
            waist=yaw_rotation(heading),
            duration=duration,
        )
        ctl.release_hand()
        robot = loop.simulator.robot
        self._posture_from = np.array(loop.q_ref, dtype=float)
        goal = self._posture_from if posture is None else posture
        self._posture_path = robot.difference(self._posture_from, goal)  # (nv,)
        self._set_posture(loop.t)
        ctl.set_gaze_target(sensing.goal.gaze_point)
        ctl.regulate_momentum(False)
        if restart:
            loop.restart_stabilizer()
        self.hold_until = 0.0  # [s] hold the standing reference until then

    def tick(self, t: float) -> Verdict | None:
        """Perceive and track the transfer one period at ``t`` [s]."""
        loop = self.loop
        sighting = self.sensing.update(t, loop.q_ref)
        if sighting is not None and sighting.new_goal:
            loop.controller.set_gaze_target(self.sensing.goal.gaze_point)
        if t >= max(self.transfer.end_time, self.hold_until) - 1e-9:
            return Verdict("")
        self._set_posture(t)
        reference = Reference(self.transfer.sample(t), self.transfer.waist(t), self.footprints)
        tick = loop.tick(reference)
        return tick.verdict or out_of_time(loop)

    def _set_posture(self, t: float) -> None:
        """Aim the posture task at ``t`` [s] along its path, in step with the transfer."""
        transfer = self.transfer
        s, ds, _ = smooth_step((t - transfer.t0) / transfer.duration)
        robot = self.loop.simulator.robot
        q = robot.integrate(self._posture_from, s * self._posture_path)
        self.loop.controller.move_posture(q, (ds / transfer.duration) * self._posture_path[6:])
