"""The whole-body controller: the stack of tasks at the control rate (docs/control.md).

Levels, highest priority first (self-collision is not in the stack: the planner's final
posture is collision-free and the walking stack keeps the arms near it):

1. ``feet_com``: both soles (6D each) tracking the pattern generator's foot trajectories, and
   the CoM (x, y and height) tracking the preview CoM, with their velocities as feedforward;
2. ``waist``: the orientation of the waist (the free flyer's body), 3 rows: upright and
   heading along the mean of the feet's headings while walking (verticality, and no twist of
   the hips), turned smoothly to the final posture's for the reach;
3. ``hand_gaze``: the palm point on its target (only once activated, see `HandActivation`),
   and the target near the image centre;
4. ``posture``: the upper body (torso, arms, head) toward a reference, the planner's final
   posture (the legs are left free); and in the same least squares, weighted, the horizontal
   components (about x and y) of the centroidal angular momentum toward zero while walking
   (the arms balance the swing leg, so the multibody ZMP stays near the cart-table ZMP).
   The momentum is not a level of its own: held at zero above the gaze (or as its own level
   anywhere above the posture) it conserved the upper body's momentum, so every sustained
   lean of the torso that the gaze asked for (the balloon, looking up) had to be mirrored by
   the arms, 6 times lighter: they spun into their limits and the robot fell (docs/reliability.md,
   class 3). What moves the ZMP is the momentum's rate, ``dL/dt / (m g)``; a smooth lean
   (the gaze closes at `gaze_speed`) makes little of it, the swing leg much, and in the posture
   level the arms balance the leg as far as they stay near their posture. The vertical
   component is left free: it does not move the ZMP, and the waist task turns the body with
   the feet, so holding it at zero made the arms counter-rotate on every turning step (seen in
   MuJoCo: wrists hitting the hips, and a wall).

Each tick: one kinematics pass (`robot_state`), the tasks' rows, one resolution law
(`ProjectedLaw`, the paper's eq. 11-13, or `HqpLaw` with joint limits), then
``q_des = integrate(q, v dt)``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from locoman.control.activation import Activation, HandActivation, Ramp
from locoman.control.compiled_rows import CompiledRows, supports
from locoman.control.gains import Gains
from locoman.control.hqp_law import HqpLaw
from locoman.control.limit_holders import LimitHolders
from locoman.control.projected import ProjectedLaw
from locoman.control.stack import ResolutionLaw, StackLevel, StackTask, small_norm
from locoman.control.state import robot_state
from locoman.errors import InvalidInput, UnknownChoice
from locoman.geometry import yaw_rotation
from locoman.robots import SIDES, Robot
from locoman.robots.joint_margin import limits_with_margin
from locoman.robots.knees import bent_knee_limits
from locoman.tasks.angular_momentum import AngularMomentumTask
from locoman.tasks.both_hands import HANDS, hand_task
from locoman.tasks.com import ComTask
from locoman.tasks.frame_pose import FramePoseTask
from locoman.tasks.gaze import GazeTask
from locoman.tasks.hand import Orientation
from locoman.tasks.posture import PostureTask
from locoman.threads import limit_blas_threads_once
from locoman.walking import WalkSample

LAWS = ("projected", "hqp")
KNEES_BENT = "knees bent"
"""The holder of `WholeBodyController.keep_knees_bent`'s joint limits."""
OFF_LIMITS = "off limits"
"""The holder of `WholeBodyController.keep_off_limits`'s joint limits."""
UPPER_BODY = ("torso", "arms", "head")
_ORIGIN = np.zeros(3)


@dataclass(frozen=True)
class ControlStep:
    """What one controller tick computed.

    Attributes:
        t: controller time of the tick [s].
        v: (nv,) velocity: base twist in the base frame [m/s, rad/s], then joint rates [rad/s].
        q_des: (nq,) ``integrate(q, v dt)``, the next configuration.
        hand_active: True once the hand task has entered the stack.
        errors: norm of each task's error at ``q`` by task name [m or rad]; ``hand`` is the
            palm point's distance to its target (the norm of both palms' position errors for
            both hands; inf without a target) even while inactive.
        time_ms: wall time of the tick [ms].
    """

    t: float
    v: np.ndarray
    q_des: np.ndarray
    hand_active: bool
    errors: dict[str, float]
    time_ms: float


class WholeBodyController:
    """Stack-of-tasks controller of a humanoid walking and reaching.

    Args:
        robot: the robot.
        hand: the reaching hand, ``left``, ``right`` or ``both`` (`BothHandsTask`).
        law: ``"projected"`` (eq. 11-13, damped) or ``"hqp"`` (joint limits as bounds).
        gains: task gains (`Gains()` when None).
        dt: control period [s] (200 Hz by default).
        damping: damping of the projected law's pseudo-inverses.
        posture_threshold: posture error below which the hand task enters [rad].
        gaze_speed: the gaze closes its error no faster than this [rad/s] (`StackTask`
            ``max_rate``): a gaze target that jumps (a first sighting, a target high above)
            swings the head and waist calmly, where ``gain * error`` whipped the waist yaw by
            0.8 rad/s and spun JVRC-1 0.35 rad on its soles in MuJoCo (the balloon). Measured
            on the balloon in the kinematic simulator (ideal, noisy seeds 0-2): 0.3 and 0.4
            rad/s catch 4 of 4, 0.5 and 0.6 3-4 of 4, 0.8 and more (uncapped too) fall in 2
            to 4 of 4; a ball rolling at 0.5 m/s 2 m away moves 0.25 rad/s.
        ramp: duration of the smooth insertion of a task [s] (the posture and the gaze when
            they get a target, the hand at its activation, the momentum when switched on).
        backend: HQP backend of the ``hqp`` law (see `HqpLaw`).
        reachable_damping: the least damping of the ``hqp`` law's reachable rates (`HqpLaw`
            ``damping``) [row units per rad].
        loop_gain: the bound of the ``hqp`` law's discrete loop gain (`HqpLaw` ``loop_gain``,
            `hqp_law.LOOP_GAIN`; 0 with ``reachable_damping`` 0: the rates as the tasks ask
            them).
        momentum_inertia: in the posture level, an angular momentum of this many kg m^2/s
            weighs as much as 1 rad/s of posture rate [kg m^2] (the momentum row is
            ``L / momentum_inertia``). 0.3: the momentum's rate shifts the ZMP by 1.4 mm (p95)
            on strides of 0.3 m (8 mm at 1.0: the wall's walk fell in MuJoCo), and the arms
            keep 0.11 rad off their limits while the torso leans back to look up (docs/control.md).
        compiled: compute the levels' rows by one compiled call per tick (`CompiledRows`,
            the same rows to round-off) where the robot allows it (`compiled_rows.supports`);
            False: by the tasks' Python classes (`StackLevel.rows`, the reference).
    """

    def __init__(
        self,
        robot: Robot,
        *,
        hand: str = "right",
        law: str = "projected",
        gains: Gains | None = None,
        dt: float = 0.005,
        damping: float = 1e-3,
        posture_threshold: float = 0.05,
        gaze_speed: float = 0.3,
        ramp: float = 1.0,
        backend: str = "cascade",
        reachable_damping: float = 0.0,
        loop_gain: float = 0.5,
        momentum_inertia: float = 0.3,
        compiled: bool = True,
    ):
        if hand not in HANDS:
            raise UnknownChoice("hand", hand, HANDS)
        if not (np.isfinite(dt) and dt > 0):
            raise InvalidInput(f"dt must be a positive number of seconds, got {dt}")
        if not (np.isfinite(momentum_inertia) and momentum_inertia > 0):
            raise InvalidInput(
                f"momentum_inertia must be a positive number [kg m^2], got {momentum_inertia}"
            )
        limit_blas_threads_once()
        self.robot = robot
        self.dt = float(dt)
        self.gains = Gains() if gains is None else gains
        self.gains.check(self.dt)
        self.law = self._make_law(
            law, damping=damping, backend=backend, reachable=reachable_damping, loop=loop_gain
        )
        self.activation = HandActivation(threshold=posture_threshold, ramp=ramp)
        self.limit_holders = LimitHolders(
            robot.lower_limits, robot.upper_limits, robot.actuated_joint_names
        )
        g = self.gains
        self.feet = {side: FramePoseTask(robot, robot.sole_frame(side)) for side in SIDES}
        self.com = ComTask()
        self.hand = hand_task(robot, hand)
        self.gaze = GazeTask(robot)
        self.posture = PostureTask(robot)
        self._hand = StackTask(self.hand, gain=g.hand)
        self._gaze = StackTask(self.gaze, gain=g.gaze, max_rate=gaze_speed)
        rows = upper_body_rows(robot)
        self._posture = StackTask(self.posture, gain=g.posture, rows=rows)
        neck = robot.group_v_indices("head") - 6 if robot.description.groups.get("head") else []
        self._not_neck = np.flatnonzero(~np.isin(rows, neck))  # the posture rows the gaze leaves
        self.waist = FramePoseTask(robot, robot.joint_names[0], name="waist")  # the free flyer
        self._waist = StackTask(self.waist, gain=g.waist, rows=np.arange(3, 6))
        self._momentum = StackTask(  # no error to converge; about x and y only (see above)
            AngularMomentumTask(robot),  # its rows are L / m: weighted to L / momentum_inertia
            gain=1.0,
            rows=np.arange(2),
            weight=robot.mass / momentum_inertia,
        )
        self._momentum_weight = self._momentum.weight
        self._momentum_fade = Ramp(1.0, duration=0.0)  # its weight's share (`regulate_momentum`)
        feet = [StackTask(task, gain=g.feet) for task in self.feet.values()]
        self.levels = [
            StackLevel("feet_com", [*feet, StackTask(self.com, gain=g.com)]),
            StackLevel("waist", [self._waist]),
            StackLevel("hand_gaze", [self._hand, self._gaze]),
            StackLevel("posture", [self._posture, self._momentum]),
        ]
        self._ramps = {
            self._momentum: Ramp(1.0, duration=ramp),
            self._gaze: Ramp(0.0, duration=ramp),
            self._posture: Ramp(0.0, duration=ramp),
        }
        self._hand_armed = False
        self._k = 0
        self._v = np.zeros(robot.nv)
        self._headings: dict[str, tuple[float, np.ndarray]] = {}
        self.compiled = CompiledRows(robot, self.levels) if compiled and supports(robot) else None

    def _make_law(
        self, law: str, *, damping: float, backend: str, reachable: float, loop: float
    ) -> ResolutionLaw:
        if law == "projected":
            return ProjectedLaw(damping=damping)
        if law == "hqp":
            return HqpLaw(
                self.robot, dt=self.dt, backend=backend, damping=reachable, loop_gain=loop
            )
        raise UnknownChoice("control law", law, LAWS)

    # -- targets ---------------------------------------------------------------------------------
    def track(
        self, sample: WalkSample, *, waist: tuple[np.ndarray, np.ndarray] | None = None
    ) -> None:
        """Aim the feet and the CoM at a pattern-generator sample (poses and velocities), and
        the waist at ``waist``: its world orientation (3, 3) and angular velocity (3,)
        [rad/s], or when None upright with the mean heading of the feet."""
        for side, foot in (("left", sample.left), ("right", sample.right)):
            twist = np.array([*foot.velocity.tolist(), 0.0, 0.0, foot.yaw_rate])
            self.feet[side].set_reference(foot.position, self._heading(side, foot.yaw), twist)
        self.com.set_reference(sample.com, sample.com_velocity)
        rotation, angular_velocity = walking_waist(sample) if waist is None else waist
        self.waist.set_reference(_ORIGIN, rotation, np.concatenate([_ORIGIN, angular_velocity]))

    def _heading(self, key: str, yaw: float) -> np.ndarray:
        """``yaw_rotation(yaw)``, the same array as the last tick's when ``yaw`` [rad] is (a
        reference is kept, never written)."""
        last = self._headings.get(key)
        if last is None or last[0] != yaw:
            last = self._headings[key] = (yaw, yaw_rotation(yaw))
        return last[1]

    def set_hand_target(self, point: np.ndarray, *, orientation: Orientation = None) -> None:
        """Palm point target in the world [m], optionally with an orientation (`HandTask`);
        arms the hand task, which enters once the posture error is below its threshold."""
        self.hand.set_target(point, orientation=orientation)
        self._hand_armed = True

    def release_hand(self) -> None:
        """Disarm the hand task and take it out of the stack at once (do it while the robot is
        still: the posture task takes the arm on from where it is); a new target arms it again
        (`set_hand_target`). Ramped out, it pulled toward its last target (a ball that had
        rolled on) or, held where the palm was, it kept the arm from standing up with the body,
        and the posture error it left made the arm's rates jump when it was gone."""
        self._hand_armed = False
        self.activation.release(self.time)
        self.activation.ramp.finish()

    def set_gaze_target(self, point: np.ndarray | None, velocity: np.ndarray | None = None) -> None:
        """Point to keep near the image centre, in the world [m], moving at ``velocity`` [m/s]
        (None: still; its feedforward, `GazeTask.target_rate`, is not capped by
        ``gaze_speed``): ramps the gaze task in; None takes it out at once (do it while the
        tasks below it move slowly: the freedom it leaves them makes their velocities jump). A
        robot without neck joints (no ``head`` group) keeps it out, as the planner does: only
        the trunk that carries its cameras would aim them (G1 walking to a ground ball: the
        waist pitched to its limit, the ZMP 4 cm off)."""
        ramp = self._ramps[self._gaze]
        if point is None or not self.robot.description.groups.get("head"):
            ramp.set(0.0, self.time)
            ramp.finish()
            return
        self.gaze.set_target(point, velocity)
        ramp.set(1.0, self.time)

    def regulate_momentum(self, on: bool, *, ramp: float = 0.0) -> None:
        """Draw the horizontal centroidal angular momentum toward zero in the posture level
        (walking: the arms balance the swing leg, and the ZMP stays near that of the CoM; on by
        default; switched on, it blends in over the controller's ``ramp``), or stop: its
        weight fades to zero over ``ramp`` [s] (0: out at once), then it leaves the stack.

        Out at once, the posture level's least squares loses rows in one period: the solution
        turns at once to the posture's law, its acceleration jumps and with it the momentum's
        rate ``dL/dt``, which moves the ZMP by ``dL/dt / (m g)`` (at once is for a robot whose
        other tasks move slowly). Faded, the solution moves continuously to the one without
        the rows (a lift's return in the reach's confirmation, docs/reliability.md class 46;
        its activation blend cannot do it: at activation 0 the rows still ask for the last
        step's momentum, and leave with the same jump)."""
        entry, fade, t = self._ramps[self._momentum], self._momentum_fade, self.time
        if on:
            if fade.target == 0.0:  # faded or fading out: it blends in afresh
                entry.set(0.0, t)
                entry.finish()
            self._momentum_fade = Ramp(1.0, duration=0.0)
            entry.set(1.0, t)
        elif ramp == 0.0:
            entry.set(0.0, t)
            entry.finish()
        else:
            self._momentum_fade = Ramp(fade.value(t), duration=ramp)
            self._momentum_fade.set(0.0, t)

    def keep_knees_bent(self, bend: float | None, *keep: np.ndarray) -> None:
        """Keep each knee at least ``bend`` [rad] bent in the ``hqp`` law's joint limits
        (`bent_knee_limits`; a knee bent less in one of the configurations ``keep`` (nq,)
        keeping its bend), as the run's planner keeps its final postures; None: release this
        hold (`KNEES_BENT` of `limit_holders`; the others stay; the ``projected`` law has no
        limits). A transfer to a final posture with a
        knee on its bend can straighten that knee past it on the way (the CoM and the waist
        interpolated, the upper body still closing its error), up to the singular straight
        leg where the exact law jumps the knee's rate in one period (docs/reliability.md,
        class 56); braked at the bend, the upper body moves instead."""
        robot = self.robot
        lower, upper = robot.lower_limits, robot.upper_limits
        bounds = (
            [] if bend is None else [bent_knee_limits(robot, lower, upper, bend, q) for q in keep]
        )
        self._hold_limits(KNEES_BENT, bounds)

    def keep_off_limits(
        self, joints: Sequence[str], margin: float | None, *keep: np.ndarray
    ) -> None:
        """Keep ``joints`` at least ``margin`` [rad] inside their limits in the ``hqp`` law's
        joint limits (`limits_with_margin`; a joint nearer its limit in one of the
        configurations ``keep`` (nq,) no nearer than there); None: release this hold
        (`OFF_LIMITS` of `limit_holders`; the others stay).
        The door's pull keeps its holding arm off its limits: the stand-up had put a shoulder
        on its limit with the palm welded (docs/reliability.md, class 75)."""
        robot = self.robot
        lower, upper = robot.lower_limits, robot.upper_limits
        bounds = (
            []
            if margin is None
            else [limits_with_margin(robot, lower, upper, joints, margin, q) for q in keep]
        )
        self._hold_limits(OFF_LIMITS, bounds)

    def _hold_limits(self, holder: str, bounds: list[tuple[np.ndarray, np.ndarray]]) -> None:
        """``holder``'s joint limits: the widest of ``bounds`` (lower, upper), each (nq - 7,)
        [rad], none to release it (`LimitHolders.hold`); the ``hqp`` law's limits are then
        the tightest of every holder's and the robot's (the ``projected`` law has none)."""
        self.limit_holders.hold(holder, bounds)
        if isinstance(self.law, HqpLaw):
            self.law.limits.set_target(self.limit_holders.limits())

    def limit_posture_speed(self, speed: float | None) -> None:
        """Close the posture's error no faster than ``speed`` [rad/s], the norm of its rows'
        feedback (`StackTask` ``max_rate``); None: at its gain. A posture reference far from
        the configuration (a reach whose final posture is 2.8 rad away) asks for ``gain *
        error``, 5.6 rad/s, and its insertion ramp (a blend with the previous rates) gives it
        within 0.3 s: with the momentum out of the stack the upper body's momentum rate moved
        the ZMP out of a staggered stance in MuJoCo (docs/reliability.md, class 83)."""
        if speed is not None and not (np.isfinite(speed) and speed > 0):
            raise InvalidInput(f"posture speed must be a positive number [rad/s], got {speed}")
        self._posture.max_rate = None if speed is None else float(speed)

    def set_posture(self, q_ref: np.ndarray) -> None:
        """Reference configuration (nq,) of the upper body (the planner's final posture).

        The posture task then blends in afresh from its current motion (its activation
        restarts from 0), so that the jump of its error does not make the velocities jump."""
        self.posture.set_target(q_ref)
        ramp = self._ramps[self._posture]
        ramp.set(0.0, self.time)
        ramp.finish()
        ramp.set(1.0, self.time)

    def move_posture(self, q_ref: np.ndarray, rate: np.ndarray) -> None:
        """Move the posture reference (nq,) along a path, its joints at ``rate`` (nv - 6,)
        [rad/s], the task staying as active as it is (its error stays continuous: no ramp)."""
        self.posture.set_target(q_ref, rate=rate)

    # -- running ---------------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Controller time: ticks done times dt [s]."""
        return self._k * self.dt

    @property
    def hand_activation(self) -> Activation | None:
        """When the hand task entered the stack, or None."""
        return self.activation.event

    def reset(self) -> None:
        """Time back to 0 and the hand task out of the stack; targets are kept and the other
        tasks' ramps end at once."""
        for ramp in (*self._ramps.values(), self._momentum_fade):
            ramp.finish()
        self._k = 0
        self._v = np.zeros(self.robot.nv)
        self.activation.reset()

    def step(self, q: np.ndarray) -> ControlStep:
        """One tick at the configuration ``q`` (nq,): the measured one, or the last ``q_des``
        when the controller integrates its own state."""
        start = time.perf_counter()
        t = self.time
        state = robot_state(self.robot, q)
        for entry, ramp in self._ramps.items():
            entry.activation = ramp.value(t)
            entry.enabled = ramp.target > 0.0 or entry.activation > 0.0
        share = self._momentum_fade.value(t)
        self._momentum.weight = self._momentum_weight * share
        self._momentum.enabled &= share > 0.0
        v_prev = self._v
        compiled = self.compiled
        if compiled is not None and not compiled.covers(self.levels):  # levels changed
            compiled = None
        if compiled is None:
            posture = self.levels[-1].rows(state, v_prev)  # first: its error decides the hand's
            posture_error = self._gate_error(self._posture.error)
        elif self.activation.event is None and self._hand_armed:  # the error decides
            posture_error = self._gate_error(self._posture.evaluate(state)[0])
        else:  # `HandActivation.update` does not read it
            posture_error = math.inf
        self._hand.activation = self.activation.update(
            t, posture_error=posture_error, armed=self._hand_armed
        )
        self._hand.enabled = self.activation.event is not None or self._hand.activation > 0.0
        self._hand.watched = self._hand_armed  # no target: its error is reported as inf
        if compiled is None:
            levels = [*(level.rows(state, v_prev) for level in self.levels[:-1]), posture]
        else:
            levels = compiled.rows(state, v_prev)
        v = self.law.solve(levels, q)
        self._v = v
        q_des = self.robot.integrate(q, v * self.dt)
        if compiled is None:
            errors = {e.name: small_norm(e.error) for level in self.levels for e in level.tasks}
        else:
            errors = compiled.errors()
        e_hand = self._hand.error[: self.hand.position_rows]
        errors["hand"] = small_norm(e_hand) if self._hand_armed else math.inf
        self._k += 1
        return ControlStep(
            t=t,
            v=v,
            q_des=q_des,
            hand_active=self.activation.event is not None,
            errors=errors,
            time_ms=(time.perf_counter() - start) * 1e3,
        )

    def _gate_error(self, error: np.ndarray) -> float:
        """The posture error [rad] that lets the hand enter: the norm of the posture rows
        ``error``, less the neck's while the gaze task is in (the gaze holds the neck off the
        final posture's, a reach that watches its target: `set_gaze_target`)."""
        if self._gaze.enabled:
            error = error[self._not_neck]
        return small_norm(error)

    def __repr__(self) -> str:
        return (
            f"WholeBodyController({self.robot.description.name!r}, {self.hand.side} hand, "
            f"law={self.law.name}, dt={self.dt:g} s, t={self.time:.3f} s, {self.activation!r})"
        )


def walking_waist(sample: WalkSample) -> tuple[np.ndarray, np.ndarray]:
    """The waist while walking: upright, heading along the mean of the feet's headings; its
    world orientation (3, 3) and angular velocity (3,) [rad/s]."""
    heading = 0.5 * (sample.left.yaw + sample.right.yaw)
    rate = 0.5 * (sample.left.yaw_rate + sample.right.yaw_rate)
    return yaw_rotation(heading), np.array([0.0, 0.0, rate])


def upper_body_rows(robot: Robot) -> np.ndarray:
    """Rows of a `PostureTask` (one per actuated joint) of the torso, arms and head."""
    return np.sort(np.concatenate([robot.group_v_indices(group) for group in UPPER_BODY])) - 6
