"""Timing of a walk: support phase durations and the swing clearance."""

from __future__ import annotations

from dataclasses import dataclass

from locoman.checks import nonnegative, positive, ticks
from locoman.errors import InvalidInput


@dataclass(frozen=True)
class PhaseTicks:
    """The durations of `StepTiming` as numbers of samples."""

    single: int
    double: int
    initial: int
    final: int
    delay: int


@dataclass(frozen=True)
class StepTiming:
    """Durations [s] of the support phases and the swing clearance [m].

    Attributes:
        single_support: one foot in the air, per step (HRP-2: 0.7 s).
        double_support: both feet down between two steps, while the ZMP moves to the next
            support foot.
        initial_double_support: from standing, the ZMP shifts onto the first support foot.
        final_double_support: after the last step: the ZMP returns between the feet (in
            ``double_support``), then stays there while the CoM settles above it.
        start_delay: when steps are given to a standing robot, the ZMP stays still this long
            before it shifts, so the preview sees the shift coming (without it the ZMP swings
            several centimetres the wrong way at start).
        swing_height: highest point of the sole above the ground during a swing [m].
    """

    single_support: float = 0.7
    double_support: float = 0.1
    initial_double_support: float = 0.8
    final_double_support: float = 1.0
    start_delay: float = 0.6
    swing_height: float = 0.07

    def __post_init__(self) -> None:
        for name in (
            "single_support",
            "double_support",
            "initial_double_support",
            "final_double_support",
        ):
            object.__setattr__(self, name, positive(name, getattr(self, name), "[s]"))
        object.__setattr__(self, "start_delay", nonnegative("start_delay", self.start_delay, "[s]"))
        height = nonnegative("swing_height", self.swing_height, "[m]")
        object.__setattr__(self, "swing_height", height)
        if self.final_double_support < self.double_support:
            raise InvalidInput(
                f"final_double_support ({self.final_double_support!r} s) must be at least "
                f"double_support ({self.double_support!r} s)"
            )

    def ticks(self, dt: float) -> PhaseTicks:
        """The durations in samples of period dt [s]; each must be a multiple of dt."""
        dt = positive("dt", dt, "[s]")
        return PhaseTicks(
            single=ticks("single_support", self.single_support, dt),
            double=ticks("double_support", self.double_support, dt),
            initial=ticks("initial_double_support", self.initial_double_support, dt),
            final=ticks("final_double_support", self.final_double_support, dt),
            delay=ticks("start_delay", self.start_delay, dt),
        )
