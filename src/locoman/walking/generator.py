"""The online walking pattern generator: ZMP preview control ticking at dt over a footstep plan
that may change at any tick, except for steps already started (in flight or landed)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from numbers import Integral
from typing import Any

import numpy as np
from numpy.typing import NDArray

from locoman.checks import positive
from locoman.errors import InvalidInput
from locoman.geometry import Footstep
from locoman.walking.cart_table import cart_table
from locoman.walking.foot_trajectory import FootState, stance_state, swing_arrays
from locoman.walking.gains import PreviewGains, preview_gains
from locoman.walking.preview_run import PreviewRun, step_matrix
from locoman.walking.schedule import Phase, Support, replan, standing
from locoman.walking.stretch import Stretch, compute_stretch
from locoman.walking.timing import StepTiming
from locoman.walking.zmp_reference import sample_zmp

CHUNK = 256  # ticks computed at once ahead of `tick`


@dataclass(frozen=True)
class WalkSample:
    """The pattern at one instant, in the world frame.

    Attributes:
        t: time since the generator started [s].
        com, com_velocity, com_acceleration: (3,) CoM [m], [m/s], [m/s²]; z is the constant
            ``com_height``.
        zmp_ref: (2,) ZMP reference [m].
        zmp: (2,) ZMP of the cart-table model, ``com - zc / g * com_acceleration`` [m].
        left, right: the feet.
        support: "double", or the side of the single stance foot.
        step: index in the plan of the step in flight, None in double support.
    """

    t: float
    com: NDArray[np.float64]
    com_velocity: NDArray[np.float64]
    com_acceleration: NDArray[np.float64]
    zmp_ref: NDArray[np.float64]
    zmp: NDArray[np.float64]
    left: FootState
    right: FootState
    support: Support
    step: int | None


class PatternGenerator:
    """Walks from standing on two feet through a plan of footsteps, one sample per `tick`.

    The state is the cart-table state of x and y (CoM position, velocity, acceleration), the sum
    of ZMP errors, the plan and the time. A footstep change replaces the ZMP reference ahead
    (rebuilt once per change) and the state carries over, so the CoM stays continuous up to its
    acceleration. Steps are locked from their lift-off on.

    Args:
        left, right: the feet at start (sides "left" and "right").
        zc: height of the cart-table model [m].
        steps: the initial plan (may be empty: standing).
        timing: phase durations and swing height (`StepTiming()` if None).
        com_height: height reported for the CoM [m] (zc if None).
        dt: period [s]; horizon: preview [s]; q, r, g: see `preview_gains`.
    """

    def __init__(
        self,
        left: Footstep,
        right: Footstep,
        *,
        zc: float,
        steps: Sequence[Footstep] = (),
        timing: StepTiming | None = None,
        com_height: float | None = None,
        dt: float = 0.005,
        horizon: float = 1.6,
        q: float = 1.0,
        r: float = 1e-6,
        g: float = 9.81,
    ):
        for name, foot in (("left", left), ("right", right)):
            if not isinstance(foot, Footstep) or foot.side != name:
                raise InvalidInput(f"{name} must be a Footstep with side {name!r}, got {foot!r}")
        self._gains = preview_gains(zc, dt, horizon, q=q, r=r, g=g)
        self._timing = timing if timing is not None else StepTiming()
        self._ticks = self._timing.ticks(dt)
        self._com_height = positive("com_height", zc if com_height is None else com_height, "[m]")
        model = cart_table(zc=zc, dt=dt, g=g)
        self._dt = dt
        self._model, self._step = model, step_matrix(model, self._gains)
        # preview weights with the remainder of the infinite-horizon gains on the last sample,
        # and their tail sums: the reference is held at its last value past the plan's end
        self._weights = self._gains.f.copy()
        self._weights[-1] += self._gains.terminal
        # rows c, c', c'' (the cart-table state) and the sum of ZMP errors (re-based at plan
        # changes, see _set_phases); columns x, y
        s0 = np.zeros((4, 2))
        s0[0] = (left.x + right.x) / 2.0, (left.y + right.y) / 2.0
        self._k = 0
        self._plan: list[Footstep] = []
        stand = standing(0, left, right)
        self._run = self._preview_run(0, stand.zmp_start[None, :])
        self._use_phases([stand])
        self._ahead = self._stretch(s0, 0)
        self.replace_steps(0, steps)

    # -- running ---------------------------------------------------------------------------------

    def tick(self) -> WalkSample:
        """Advance one period dt and return the new sample."""
        if self._k == self._ahead.k[-1]:  # the last sample computed: compute the next ones
            self._ahead = self._stretch(self._now(), CHUNK)
        self._k = k = self._k + 1
        phases = self._phases
        while self._p + 1 < len(phases) and phases[self._p + 1].start <= k:
            self._p += 1
        return self.sample()

    def advance(self, ticks: int) -> Stretch:
        """Advance ``ticks`` periods at once (the same as as many `tick` calls, up to round-off)
        and return the samples passed, the current one first (`preview_run`)."""
        self._ahead = stretch = self._stretch(self._now(), int(ticks))
        self._k += int(ticks)
        self._p = int(stretch.phase[-1])
        return stretch

    def sample(self) -> WalkSample:
        """The sample at the current time (what the last `tick` returned)."""
        k, ahead = self._k, self._ahead
        i = k - int(ahead.k[0])
        phase = self._phases[self._p]
        left, right = self._stance_feet(self._p)
        if phase.target is not None:
            swing = self._swing(self._p, phase.target, k - phase.start)
            left, right = (swing, right) if phase.target.side == "left" else (left, swing)
        return WalkSample(
            t=k * self._dt,
            com=ahead.com[i],
            com_velocity=ahead.com_velocity[i],
            com_acceleration=ahead.com_acceleration[i],
            zmp_ref=ahead.zmp_ref[i],
            zmp=ahead.zmp[i],
            left=left,
            right=right,
            support=phase.support,
            step=phase.step if phase.target is not None else None,
        )

    # -- the plan --------------------------------------------------------------------------------

    def replace_steps(self, first: int, steps: Sequence[Footstep]) -> None:
        """Replace the plan from index ``first`` on by ``steps`` (the plan may grow or shrink).

        Raises InvalidInput if ``first`` is a step already started (in flight or landed).
        """
        steps = tuple(steps)
        for index, step in enumerate(steps):
            if not isinstance(step, Footstep):
                raise InvalidInput(f"steps[{index}] must be a Footstep, got {step!r}")
        if not _is_index(first) or not 0 <= first <= len(self._plan):
            raise InvalidInput(
                f"first must be in [0, {len(self._plan)}] (the plan's length), got {first}"
            )
        locked = self.first_modifiable
        if first < locked:
            phase = self._phases[self._p]
            state = (
                f"in flight (lift-off at t = {phase.start * self._dt:.3f} s)"
                if first == phase.step and phase.target is not None
                else "already landed"
            )
            raise InvalidInput(
                f"step {first} is {state} and locked; only steps from index {locked} on may change"
            )
        self._plan[first:] = steps
        self._reschedule()

    def set_step(self, index: int, step: Footstep) -> None:
        """Change the step at ``index`` (not started yet) to ``step``."""
        if not _is_index(index) or not 0 <= index < len(self._plan):
            raise InvalidInput(f"step index must be in [0, {len(self._plan)}), got {index}")
        self.replace_steps(index, (step, *self._plan[index + 1 :]))

    def append_steps(self, steps: Sequence[Footstep]) -> None:
        """Add steps at the end of the plan."""
        self.replace_steps(len(self._plan), steps)

    def remove_steps(self, count: int) -> None:
        """Remove the last ``count`` steps (none of them started)."""
        if not _is_index(count) or not 0 <= count <= len(self._plan):
            raise InvalidInput(f"count must be in [0, {len(self._plan)}], got {count}")
        self.replace_steps(len(self._plan) - count, ())

    # -- queries ---------------------------------------------------------------------------------

    @property
    def time(self) -> float:
        """Current time [s]."""
        return self._k * self._dt

    @property
    def gains(self) -> PreviewGains:
        """The preview gains in use."""
        return self._gains

    @property
    def com_height(self) -> float:
        """Height reported for the CoM [m]."""
        return self._com_height

    @property
    def zmp_coefficient(self) -> float:
        """``-zc / g`` [s²]: the cart-table ZMP is ``c + zmp_coefficient * c''``."""
        return float(self._model.c[2])

    @property
    def phases(self) -> tuple[Phase, ...]:
        """The schedule in use (support phases over samples)."""
        return tuple(self._phases)

    @property
    def timing(self) -> StepTiming:
        """The phase durations and swing height in use."""
        return self._timing

    @property
    def plan(self) -> tuple[Footstep, ...]:
        """Every step of the plan, landed, in flight and pending, by index."""
        return tuple(self._plan)

    @property
    def step_in_flight(self) -> int | None:
        """Index of the step whose foot is in the air, None in double support."""
        phase = self._phases[self._p]
        return phase.step if phase.target is not None else None

    def lift_off_time(self, index: int) -> float:
        """When step ``index`` lifts off on the current schedule [s] (a step that started:
        when it did)."""
        if not _is_index(index) or not 0 <= index < len(self._plan):
            raise InvalidInput(f"step index must be in [0, {len(self._plan)}), got {index}")
        start = next(p.start for p in self._phases if p.step == index and p.target is not None)
        return start * self._dt

    @property
    def first_modifiable(self) -> int:
        """Index of the first step that may still change (the number of steps started)."""
        phase = self._phases[self._p]
        return phase.step + (phase.target is not None)

    @property
    def remaining_steps(self) -> tuple[Footstep, ...]:
        """The steps not landed yet: the one in flight (if any), then the pending ones."""
        return tuple(self._plan[self._phases[self._p].step :])

    @property
    def footprints(self) -> tuple[Footstep, ...]:
        """The two feet's last footprints (left, right), then the remaining steps."""
        phase = self._phases[self._p]
        return (phase.left, phase.right, *self.remaining_steps)

    @property
    def finished(self) -> bool:
        """True once every step has landed and the final double support is over."""
        return self._p == len(self._phases) - 1 and self._k >= self._phases[-1].end

    def __repr__(self) -> str:
        phase = self._phases[self._p]
        return (
            f"PatternGenerator(t={self.time:.3f} s, support={phase.support}, "
            f"{len(self._plan) - phase.step} of {len(self._plan)} steps remaining, "
            f"zc={self._gains.zc} m, dt={self._dt} s)"
        )

    # -- internals -------------------------------------------------------------------------------

    def _reschedule(self) -> None:
        """Rebuild the phases from now after a plan change, keeping what has begun."""
        self._set_phases(replan(self._phases[self._p], self._plan, now=self._k, ticks=self._ticks))

    def _set_phases(self, phases: list[Phase]) -> None:
        """Use ``phases`` from now on, re-basing the error sum so that the change acts through
        the increments of the reference only (Katayama's incremental law): no jerk kick."""
        k = self._k
        now = self._now().copy()
        before = self._run.preview(k - 1)
        self._use_phases(phases)
        self._run = self._preview_run(k, sample_zmp(phases, k, max(k, phases[-1].end)))
        now[3] += (self._run.preview(k - 1) - before) / self._gains.ks
        self._ahead = self._stretch(now, 0)

    def _use_phases(self, phases: list[Phase]) -> None:
        """Make ``phases`` the schedule (no stance feet or swing computed yet: `sample` computes
        them for the phases it reaches)."""
        self._phases = phases
        self._p = max(i for i, phase in enumerate(phases) if phase.start <= self._k)
        self._stance: dict[int, tuple[FootState, FootState]] = {}
        self._swings: dict[int, tuple[Any, ...]] = {}

    def _now(self) -> NDArray[np.float64]:
        """(4, 2) the closed loop's state at the current sample (read-only)."""
        return self._ahead.state[self._k - int(self._ahead.k[0])]

    def _preview_run(self, zbase: int, zref: NDArray[np.float64]) -> PreviewRun:
        """The closed loop on the reference ``zref`` from sample ``zbase`` on."""
        return PreviewRun(self._model, self._gains, self._weights, zbase, zref, self._step)

    def _stretch(self, s0: NDArray[np.float64], ticks: int) -> Stretch:
        """``ticks`` samples from the current one, at state ``s0`` (4, 2)."""
        return compute_stretch(
            self._run,
            tuple(self._phases),
            k0=self._k,
            s0=s0,
            ticks=ticks,
            first_phase=self._p,
            com_height=self._com_height,
        )

    def _stance_feet(self, p: int) -> tuple[FootState, FootState]:
        """The feet (left, right) standing on phase ``p``'s footprints (computed once)."""
        if p not in self._stance:
            phase = self._phases[p]
            self._stance[p] = stance_state(phase.left), stance_state(phase.right)
        return self._stance[p]

    def _swing(self, p: int, target: Footstep, i: int) -> FootState:
        """The swing foot to ``target`` ``i`` samples into the single support phase ``p`` (the
        arrays of the whole swing are computed at its first sample)."""
        if p not in self._swings:
            phase = self._phases[p]
            start = phase.left if target.side == "left" else phase.right
            length = phase.end - phase.start
            arrays = swing_arrays(
                np.array([[start.x, start.y, start.yaw]]),
                np.array([[target.x - start.x, target.y - start.y, target.yaw - start.yaw]]),
                tau=np.arange(length + 1) / length,
                duration=np.full(length + 1, length * self._dt),
                height=self._timing.swing_height,
            )
            for array in arrays[:3]:
                array.flags.writeable = False
            self._swings[p] = (*arrays[:3], *(values.tolist() for values in arrays[3:]))
        position, velocity, acceleration, yaw, rate, acc = self._swings[p]
        return FootState(position[i], velocity[i], acceleration[i], yaw[i], rate[i], acc[i])


def _is_index(value: object) -> bool:
    return isinstance(value, Integral) and not isinstance(value, bool)
