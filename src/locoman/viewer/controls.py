"""The live viewer's GUI panel: the target's coordinates, hand and replanning strategy, the
status line, the walk's buttons and speed, and the footprints as a table.

Fields call back into the viewer only for a value that differs from the target it shows, so
that the viewer setting them (after a gizmo drag) does not replan again.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Protocol

import numpy as np
import viser

from locoman.geometry import Footstep
from locoman.scenarios import ReplanEvent
from locoman.viewer import STRATEGIES
from locoman.viewer.session import PlanSession
from locoman.viewer.walk import WalkFrame, WalkPlayer

AXES = ("x", "y", "z")
SPEEDS = (0.25, 8.0)  # slowest and fastest playback [x real time]


class Actions(Protocol):
    """What the panel asks of the viewer (`LiveViewer`)."""

    walk: WalkPlayer

    @property
    def position(self) -> np.ndarray: ...
    def set_target(self, position: np.ndarray) -> object: ...
    def set_hand(self, hand: str) -> None: ...
    def set_strategy(self, strategy: str) -> None: ...
    def start_walk(self) -> None: ...
    def reset_walk(self) -> None: ...


class LiveControls:
    """The GUI of ``viewer`` for ``session``."""

    def __init__(self, gui: viser.GuiApi, viewer: Actions, session: PlanSession):
        self.viewer = viewer
        with gui.add_folder("Target"):
            self.fields = [
                gui.add_number(f"target {axis}", float(session.position[i]), step=0.01)
                for i, axis in enumerate(AXES)
            ]
            self.hand = gui.add_dropdown("hand", session.hands, initial_value=session.hand)
            self.strategy = gui.add_dropdown(
                "replanning", STRATEGIES, initial_value=session.strategy
            )
        self.status = gui.add_markdown("status: starting")
        with gui.add_folder("Walk"):
            self.walk = gui.add_button("Walk")
            self.pause = gui.add_button("Pause")
            self.step = gui.add_button("Step")
            self.reset = gui.add_button("Reset")
            self.speed = gui.add_number(
                "speed", 1.0, min=SPEEDS[0], max=SPEEDS[1], step=0.25, hint="x real time"
            )
            self.clock = gui.add_markdown("t = 0.00 s")
            self.replans = gui.add_markdown("")
        with gui.add_folder("Footprints", expand_by_default=False):
            self.table = gui.add_markdown("")
        for i, field in enumerate(self.fields):
            field.on_update(self._edit_of(i))
        self.hand.on_update(lambda _: viewer.set_hand(self.hand.value))
        self.strategy.on_update(lambda _: viewer.set_strategy(self.strategy.value))
        self.walk.on_click(lambda _: viewer.start_walk())
        self.pause.on_click(lambda _: self._toggle_pause())
        self.step.on_click(lambda _: viewer.walk.step())
        self.reset.on_click(lambda _: viewer.reset_walk())
        self.speed.on_update(lambda _: viewer.walk.set_speed(self.speed.value))

    def _edit_of(self, axis: int) -> Callable[[object], None]:
        """The callback of the ``axis`` field."""
        return lambda _: self._edited(axis)

    def _edited(self, axis: int) -> None:
        position = self.viewer.position.copy()
        value = float(self.fields[axis].value)
        if position[axis] == value:
            return  # the viewer's own update
        position[axis] = value
        self.viewer.set_target(position)

    def _toggle_pause(self) -> None:
        walk = self.viewer.walk
        if walk.paused:
            walk.resume()
            self.pause.label = "Pause"
        else:
            walk.pause()
            self.pause.label = "Resume"

    def show_target(self, position: np.ndarray) -> None:
        """Show ``position`` (3,) [m] in the fields."""
        for field, value in zip(self.fields, position, strict=True):
            field.value = float(value)  # type: ignore[misc]  # viser's setter

    def show_status(self, text: str) -> None:
        """The status line."""
        self.status.content = f"**status**: {text}"

    def show_walk(self, frame: WalkFrame) -> None:
        """The walk's clock and real-time factor."""
        self.clock.content = (
            f"t = {frame.t:.2f} s, {frame.real_time_factor:.2f}x real time, "
            f"{len(frame.footprints) - 2} steps to go"
        )

    def show_replans(self, events: Sequence[ReplanEvent], *, last: int = 6) -> None:
        """The walk's (re)plannings so far: their count, then the ``last`` ones (time, why,
        outcome)."""
        rows = [
            f"- t = {e.replan.t:.2f} s, {e.replan.reason}: "
            + (f"{e.replan.steps} steps" if e.replan.accepted else f"refused ({e.replan.detail})")
            + f", {e.replan.ms:.1f} ms"
            for e in events[-last:]
        ]
        self.replans.content = "\n".join([f"**replans**: {len(events)}", *rows]) if events else ""

    def show_footprints(self, footprints: Sequence[Footstep]) -> None:
        """The footprints as a table (side, x, y, yaw), the two current feet first."""
        rows = [
            f"| {j - 1 if j >= 2 else '-'} | {f.side} | {f.x:.3f} | {f.y:.3f} | {f.yaw:.3f} |"
            for j, f in enumerate(footprints)
        ]
        self.table.content = "\n".join(
            ["| step | side | x [m] | y [m] | yaw [rad] |", "|---|---|---|---|---|", *rows]
        )
