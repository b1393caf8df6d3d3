"""The live viewer: drag the target (or type its coordinates) and the plan follows; Walk plays
the run at real time, replanning as the target moves.

Every change of the target goes through `LiveViewer.set_target`: standing, the `PlanSession`
replans (Algorithm 1 first, then Algorithm 2 with the chosen strategy) and the plan is drawn,
its line printed; walking, the object moves in the run's world and the run's own replanner
takes it from there (`WalkPlayer`), and each of its replans is drawn (footprints and ghost)
and printed as it comes.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Sequence

import numpy as np
import viser

from locoman.errors import InvalidInput
from locoman.scenarios import ReplanEvent, RunResult
from locoman.sim.meshes import visual_meshes
from locoman.viewer.controls import LiveControls
from locoman.viewer.plan_view import PlanView
from locoman.viewer.robot_view import RobotView
from locoman.viewer.session import PlanEvent, PlanSession
from locoman.viewer.trails import Trail
from locoman.viewer.walk import WalkFrame, WalkPlayer
from locoman.viewer.world_view import WorldView

COM_TRAIL = (30, 200, 90)
ZMP_TRAIL = (200, 40, 200)


class LiveViewer:
    """The scene, the controls and the planning state of ``locoman view``.

    Args:
        server: the viser server to draw into.
        session: the planning state (robot, scenario, strategy); its first plan is made here.
        out: where the ``plan:`` lines go (one call per line).
    """

    def __init__(
        self,
        server: viser.ViserServer,
        session: PlanSession,
        *,
        out: Callable[[str], None] = print,
    ):
        self.server = server
        self.out = out
        self.session = session
        robot = session.planner.robot
        self._lock = threading.RLock()
        scene = server.scene
        meshes = visual_meshes(robot)
        self.robot = RobotView(scene, robot, "/robot", meshes=meshes)
        self.plan_view = PlanView(scene, robot, meshes)
        self.world = WorldView(scene, radius=self.session.radius)
        self.com_trail = Trail(scene, "/trails/com", COM_TRAIL)
        self.zmp_trail = Trail(scene, "/trails/zmp", ZMP_TRAIL)
        self.walk = WalkPlayer(
            robot, on_frame=self._on_frame, on_replan=self._on_replan, on_end=self._on_end
        )
        self.gizmo = scene.add_transform_controls(
            "/target_gizmo",
            scale=0.35,
            disable_rotations=True,
            depth_test=False,
            position=self.session.position,
        )
        self.controls = LiveControls(server.gui, self, self.session)
        self.gizmo.on_update(self._dragged)
        self.last_event: PlanEvent | None = None
        self.last_result: RunResult | None = None
        self.walk_replans: list[ReplanEvent] = []  # the current walk's, as drawn
        self._walk_start = self.session.position.copy()
        self.status = ""
        self.set_target(self.session.position)

    @property
    def position(self) -> np.ndarray:
        """(3,) the target object's position [m]."""
        return self.session.position

    def set_target(self, position: Sequence[float] | np.ndarray) -> PlanEvent | None:
        """Move the target object to ``position`` (3,) [m]: replan standing (the event), or
        move it in the world of the run being walked (None)."""
        p = np.array(position, dtype=float)
        with self._lock:
            if self.walk.running:
                self.session.position = p
                self._show_target(p)
                self.walk.move_target(p)
                self._set_status(f"walking: the target moved to {_xyz(p)}, the run replans")
                return None
            event = self.session.set_target(p)
            self._show_target(event.target)
            self._show(event)
            return event

    def _dragged(self, event: viser.TransformControlsEvent) -> None:
        self.set_target(event.target.position)

    def set_strategy(self, strategy: str) -> None:
        """Replan with ``strategy`` from now on (the next walk too)."""
        with self._lock:
            self.session.set_strategy(strategy)

    def set_hand(self, hand: str) -> None:
        """Plan for ``hand`` from scratch."""
        with self._lock:
            if not self.walk.running:
                self._show(self.session.set_hand(hand))

    def start_walk(self) -> None:
        """Play the run of the scenario with its object where the target is."""
        with self._lock:
            if self.walk.running:
                return
            try:
                scenario = self.session.scenario_at(self.position)
            except InvalidInput as e:
                self._set_status(f"cannot walk there: {e}")
                return
            self.com_trail.clear()
            self.zmp_trail.clear()
            self.walk_replans = []
            self.controls.show_replans([])
            self._walk_start = self.position.copy()
            self.walk.start(scenario, replan=self.session.strategy)
            self._set_status("walking")

    def reset_walk(self) -> None:
        """End the walk; the robot back at the start, the plan redrawn."""
        self.walk.reset()
        with self._lock:
            self.robot.show(self.robot.robot.half_sitting())
            event = self.session.set_target(self.position)
            self._show(event)

    def close(self) -> None:
        """End any walk."""
        self.walk.reset()

    # -- drawing -----------------------------------------------------------------------------
    def _show_target(self, position: np.ndarray) -> None:
        self.controls.show_target(position)
        if not np.allclose(self.gizmo.position, position):
            self.gizmo.position = position
        self.world.show_target(position, self.session.grasp_point(position))
        self.world.show_obstacles(self.session.obstacles(position))

    def _show(self, event: PlanEvent) -> None:
        self.last_event = event
        plan = event.plan
        if plan is not None:
            self.plan_view.draw(plan, safe=event.accepted)
            self.controls.show_footprints(self.plan_view.footprints)
        self.out(event.line())
        if event.accepted:
            status = f"{event.status}: {event.steps} steps in {event.ms:.1f} ms"
        else:
            kept = "" if plan is None else f"; the last safe plan ({plan.steps} steps) stays"
            status = f"refused ({event.status}): {event.reason}{kept}"
        self._set_status(status)

    def _set_status(self, text: str) -> None:
        self.status = text
        self.controls.show_status(text)

    def _on_frame(self, frame: WalkFrame) -> None:
        with self.server.atomic():
            self.robot.show(frame.q)
            self.plan_view.draw_footsteps(frame.footprints, locked=1)
            self.com_trail.set(frame.com)
            self.zmp_trail.set(np.column_stack([frame.zmp, np.full(len(frame.zmp), 0.004)]))
        self.controls.show_walk(frame)

    def _on_end(self, result: RunResult | None, reason: str) -> None:
        self.last_result = result
        if result is None:
            self._set_status(f"walk ended: {reason}")
            return
        outcome = "success" if result.success else f"failure: {reason}"
        self._set_status(
            f"walk {outcome}; hand {result.task_error * 1000:.1f} mm from the grasp point, "
            f"{len(result.replans)} plans, {result.sim_time:.2f} s"
        )

    def _on_replan(self, event: ReplanEvent) -> None:
        """A (re)planning of the walk: its ``plan:`` line, its footprints and ghost at once
        (the plan the pattern generator got; a refused one leaves the walked plan drawn)."""
        replan = event.replan
        target = self._walk_start  # where the user had put the object when it was asked for
        for t, position in self.walk.moves:
            if t <= replan.t:
                target = position
        status = "reached" if replan.accepted else "unreachable"
        line = PlanEvent(status, replan.steps or 0, replan.ms, target, replan.detail, None)
        self.out(line.line())
        with self._lock:
            self.walk_replans.append(event)
            if event.plan is not None:
                self.plan_view.draw(event.plan, locked=1)
                self.controls.show_footprints(self.plan_view.footprints)
            self.controls.show_replans(self.walk_replans)


def _xyz(p: np.ndarray) -> str:
    return " ".join(f"{v:.3f}" for v in p)
