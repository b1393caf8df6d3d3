"""The controller's levels from one compiled call per tick (`rows_kernel.stack_rows`).

The tasks' Python classes (`locoman.tasks`, `StackLevel.rows`) stay the reference: these rows
are theirs to round-off (`tests/control/test_compiled_rows.py`, on the recorded rows of
`tests/control/reference_rows.py`). A hand with an orientation, both hands or a moving gaze
target (its feedforward) are not in the kernel: that level (the hand and the gaze) is then
`StackLevel.rows`.
"""

from __future__ import annotations

import itertools
import math
from typing import TypeVar

import numpy as np

from locoman.control.stack import LevelRows, StackLevel, StackTask, small_norm
from locoman.robots import Robot
from locoman.tasks.angular_momentum import AngularMomentumTask
from locoman.tasks.both_hands import BothHandsTask
from locoman.tasks.com import ComTask
from locoman.tasks.frame_pose import FramePoseTask
from locoman.tasks.gaze import GazeTask
from locoman.tasks.hand import HandTask
from locoman.tasks.posture import PostureTask
from locoman.tasks.state import AugmentedState

T = TypeVar("T")


def _of(entry: StackTask, kind: type[T] | tuple[type, ...]) -> T:
    """The entry's task, checked to be the kernel's ``kind`` at its place in the stack."""
    if not isinstance(entry.task, kind):
        raise TypeError(f"the compiled rows do not know the task {entry.task!r} at its place")
    return entry.task  # type: ignore[return-value]


def supports(robot: Robot) -> bool:
    """Whether the kernel's posture rows hold for the robot: a free flyer, then joints whose
    configuration is their angle (``pin.difference`` is ``q - q_ref`` on them)."""
    model = robot.model
    return model.joints[1].shortname() == "JointModelFreeFlyer" and model.nq - 7 == model.nv - 6


def support_mask(robot: Robot, frame_id: int) -> np.ndarray:
    """(nv,) True on the velocity columns of the joints that carry a frame."""
    model = robot.model
    mask = np.zeros(robot.nv, dtype=bool)
    for joint in model.supports[model.frames[frame_id].parentJoint]:
        if joint > 0:
            start = model.joints[joint].idx_v
            mask[start : start + model.joints[joint].nv] = True
    return mask


class CompiledRows:
    """The controller's four levels (feet and CoM, waist, hand and gaze, posture and momentum)
    by `rows_kernel.stack_rows`.

    Args:
        robot: the robot (`supports` it).
        levels: the controller's levels, in the kernel's task order: both soles and the CoM;
            the waist; the hand and the gaze; the posture and the momentum.
    """

    def __init__(self, robot: Robot, levels: list[StackLevel]):
        from locoman.control import rows_kernel  # imports numba

        self._kernel = rows_kernel.stack_rows
        self.robot, self.levels = robot, levels
        self._structure = [(level, tuple(level.tasks)) for level in levels]
        self.tasks: list[StackTask] = [entry for level in levels for entry in level.tasks]
        left, right, com, waist, hand, gaze, posture, momentum = self.tasks
        self._poses_of = [_of(entry, FramePoseTask) for entry in (left, right, waist)]
        self._com, self._gaze = _of(com, ComTask), _of(gaze, GazeTask)
        self._hand: HandTask | BothHandsTask = _of(hand, (HandTask, BothHandsTask))
        self._posture, self._momentum = (
            _of(posture, PostureTask),
            _of(momentum, AngularMomentumTask),
        )
        left_id, right_id, waist_id = (task.frame_id for task in self._poses_of)
        gaze_id = self._gaze.frame_id
        palm: int = self._hand.frame_id if isinstance(self._hand, HandTask) else gaze_id
        self._frames = (left_id, right_id, waist_id, palm, gaze_id)
        self._masks = np.array([support_mask(robot, f) for f in self._frames])
        self._inputs = np.zeros(rows_kernel.layout(robot.nv)["size"][0])
        view = {
            name: self._inputs[start : start + int(np.prod(shape))].reshape(shape)
            for name, (start, shape) in rows_kernel.layout(robot.nv).items()
            if name != "size"
        }
        self._placements, self._points = view["placements"], view["points"]
        self._posture_rows, self._scalars = view["posture"], view["scalars"]
        self._pose_rows = [(row[:3], row[3:12].reshape(3, 3), row[12:]) for row in view["poses"]]
        view["constants"][1] = robot.mass
        self._constants = view["constants"]
        self._posture_source: tuple[np.ndarray, np.ndarray] | None = None
        sizes = [6, 6, 3, 6, 3, 2, robot.nv - 6, 3]  # each task's full rows
        sels = [
            np.arange(m) if e.rows is None else e.rows
            for e, m in zip(self.tasks, sizes, strict=True)
        ]
        offsets = np.cumsum([0, *(s.size for s in sels)])
        self._sels = np.concatenate([*sels, offsets]).astype(np.int64)
        self._n = int(offsets[-1])
        self._task_rows = [(int(a), int(b)) for a, b in itertools.pairwise(offsets)]
        self._level_rows = []
        start = 0
        for level in levels:
            self._level_rows.append((start, start + len(level.tasks)))
            start += len(level.tasks)
        self.norms = np.zeros(len(self.tasks))
        self._compiled_hand = True
        self._names = [entry.name for entry in self.tasks]
        self._plans: dict[tuple[int, ...], tuple[list, list, list]] = {}
        self._python_norms: list[StackTask] = list(self.tasks)  # before the first `rows`

    def covers(self, levels: list[StackLevel]) -> bool:
        """Whether ``levels`` are still the stack this was built for (the same level objects
        with the same tasks, in order)."""
        return levels is self.levels and all(
            tuple(level.tasks) == tasks for level, tasks in self._structure
        )

    def rows(self, state: AugmentedState, v_prev: np.ndarray) -> list[LevelRows]:
        """Every level's rows at the state (its ``robot.data`` as `robot_state` left it),
        ``v_prev`` the previous step; the tasks' errors set as `StackLevel.rows` sets them,
        and their norms in `norms` (TASKS,)."""
        data = self.robot.data
        oMf = data.oMf
        H = self._placements
        for k, frame in enumerate(self._frames):
            H[k] = oMf[frame].homogeneous
        for (position, rotation, twist), task in zip(self._pose_rows, self._poses_of, strict=True):
            position[:] = task.position
            rotation[:] = task.rotation
            twist[:] = task.velocity
        points = self._points
        points[0], points[1] = self._com.target, self._com.velocity
        points[2], points[3] = self._hand.target, self._gaze.target
        points[4] = self._momentum.reference
        posture = self._posture
        source = self._posture_source  # `PostureTask.set_target` sets new arrays
        if source is None or source[0] is not posture.reference or source[1] is not posture.rate:
            self._posture_rows[0] = posture.reference[7:]
            self._posture_rows[1] = posture.rate
            self._posture_source = (posture.reference, posture.rate)
        self._constants[0] = posture.weight
        self._scalars[:] = [
            (e.gain, math.inf if e.max_rate is None else e.max_rate, e.activation, e.weight)
            for e in self.tasks
        ]
        if state.centroidal_map is None:
            raise ValueError("the compiled rows need the state's centroidal map (robot_state)")
        n = self._n
        J_out, out = np.empty((n, self.robot.nv)), np.empty(2 * n + len(self.tasks))
        self._kernel(
            data.J,
            state.J_com,
            state.p_world_com,
            state.centroidal_map,
            state.q,
            v_prev,
            self._inputs,
            self._masks,
            self._sels,
            J_out,
            out,
        )
        e_out, rate_out, self.norms = out[:n], out[n : 2 * n], out[2 * n :]
        self._compiled_hand = (  # the kernel's gaze has no feedforward: a moving one in Python
            isinstance(self._hand, HandTask)
            and self._hand.orientation is None
            and not self._gaze.velocity.any()
        )
        key = (self._compiled_hand, *(2 * e.enabled + e.watched for e in self.tasks))
        plan = self._plans.get(key)
        if plan is None:
            plan = self._plans[key] = self._plan()
        levels_plan, fresh, self._python_norms = plan
        for entry, a, b in fresh:
            entry.error = e_out[a:b]
        levels = []
        for level, rows in zip(self.levels, levels_plan, strict=True):
            if rows is None:  # the hand's level in Python
                levels.append(level.rows(state, v_prev))
            else:  # a slice: views of this tick's arrays
                levels.append(LevelRows(level.name, J_out[rows], rate_out[rows]))
        return levels

    def _plan(
        self,
    ) -> tuple[list[slice | np.ndarray | None], list[tuple[StackTask, int, int]], list[StackTask]]:
        """For the tasks' current flags: each level's rows (a slice when consecutive, indices
        otherwise, None for the hand's level in Python), the tasks whose errors are set, and
        the tasks whose error norms are not the kernel's (`errors`)."""
        levels: list[slice | np.ndarray | None] = []
        fresh = []
        for first, last in self._level_rows:
            if not self._compiled_hand and self.tasks[first].task is self._hand:
                levels.append(None)
                continue
            on: list[int] = []
            for i in range(first, last):
                entry, (a, b) = self.tasks[i], self._task_rows[i]
                if entry.enabled:
                    on.extend(range(a, b))
                if entry.enabled or entry.watched:
                    fresh.append((entry, a, b))
            consecutive = not on or on == list(range(on[0], on[-1] + 1))
            levels.append(slice(on[0], on[-1] + 1) if on and consecutive else np.array(on, int))
        python_norms = [
            entry
            for entry in self.tasks
            if not (entry.enabled or entry.watched)
            or not (self._compiled_hand or entry.task not in (self._hand, self._gaze))
        ]
        return levels, fresh, python_norms

    def errors(self) -> dict[str, float]:
        """The norm of each task's error by name, as of the last `rows` [m or rad]."""
        out = dict(zip(self._names, self.norms.tolist(), strict=True))
        for entry in self._python_norms:  # not the kernel's error
            out[entry.name] = small_norm(entry.error)
        return out
