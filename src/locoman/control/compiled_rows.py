"""The controller's levels from one compiled call per tick (`rows_kernel.stack_rows`).

The tasks' Python classes (`locoman.tasks`, `StackLevel.rows`) stay the reference: these rows
are theirs to round-off (`tests/control/test_compiled_rows.py`, on the recorded rows of
`tests/control/reference_rows.py`). A hand with an orientation or both hands are not in the
kernel: that level (the hand and the gaze) is then `StackLevel.rows`.
"""

from __future__ import annotations

import math

import numpy as np

from locoman.control.stack import LevelRows, StackLevel, StackTask
from locoman.robots import Robot
from locoman.tasks.frame_pose import FramePoseTask
from locoman.tasks.hand import HandTask
from locoman.tasks.state import AugmentedState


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
        self.tasks: list[StackTask] = [entry for level in levels for entry in level.tasks]
        left, right, com, waist, hand, gaze, posture, momentum = (e.task for e in self.tasks)
        assert isinstance(left, FramePoseTask) and isinstance(right, FramePoseTask)
        assert isinstance(waist, FramePoseTask)
        self._poses_of = (left, right, waist)
        self._com, self._hand, self._gaze = com, hand, gaze
        self._posture, self._momentum = posture, momentum
        palm = hand.frame_id if isinstance(hand, HandTask) else gaze.frame_id  # not used then
        self._frames = (left.frame_id, right.frame_id, waist.frame_id, palm, gaze.frame_id)
        self._masks = np.array([support_mask(robot, f) for f in self._frames])
        self._placements = np.zeros((5, 4, 4))
        self._poses = np.zeros((3, 18))
        self._rotations = [self._poses[k, 3:12].reshape(3, 3) for k in range(3)]
        self._points = np.zeros((5, 3))
        nj = robot.nv - 6
        self._posture_rows = np.zeros((2, nj + 1))
        self._posture_rows[1, nj] = robot.mass
        self._scalars = np.zeros((len(self.tasks), 4))
        sizes = [6, 6, 3, 6, 3, 2, nj, 3]  # each task's full rows
        sels = [np.arange(m) if e.rows is None else e.rows for e, m in zip(self.tasks, sizes)]
        self._sels = np.concatenate(sels).astype(np.int64)
        self._offsets = np.cumsum([0, *(s.size for s in sels)]).astype(np.int64)
        self._task_rows = [
            (int(a), int(b)) for a, b in zip(self._offsets[:-1], self._offsets[1:])
        ]
        self._level_rows = []
        start = 0
        for level in levels:
            end = start + len(level.tasks)
            self._level_rows.append((start, end))
            start = end

    def rows(self, state: AugmentedState, v_prev: np.ndarray) -> list[LevelRows]:
        """Every level's rows at the state (its ``robot.data`` as `robot_state` left it),
        ``v_prev`` the previous step; the tasks' errors set as `StackLevel.rows` sets them."""
        data = self.robot.data
        oMf = data.oMf
        H = self._placements
        for k, frame in enumerate(self._frames):
            H[k] = oMf[frame].homogeneous
        poses = self._poses
        for k, task in enumerate(self._poses_of):
            poses[k, :3] = task.position
            self._rotations[k][...] = task.rotation
            poses[k, 12:] = task.velocity
        points = self._points
        points[0], points[1] = self._com.target, self._com.velocity
        points[2], points[3] = self._hand.target, self._gaze.target
        points[4] = self._momentum.reference
        posture, nj = self._posture_rows, self.robot.nv - 6
        posture[0, :nj] = self._posture.reference[7:]
        posture[1, :nj] = self._posture.rate
        posture[0, nj] = self._posture.weight
        self._scalars[:] = [
            (e.gain, math.inf if e.max_rate is None else e.max_rate, e.activation, e.weight)
            for e in self.tasks
        ]
        n = int(self._offsets[-1])
        e_out, J_out, rate_out = np.empty(n), np.empty((n, self.robot.nv)), np.empty(n)
        self._kernel(
            data.J,
            H,
            self._masks,
            state.J_com,
            state.p_world_com,
            state.centroidal_map,
            state.q,
            v_prev,
            poses,
            points,
            posture,
            self._scalars,
            self._sels,
            self._offsets,
            e_out,
            J_out,
            rate_out,
        )
        compiled_hand = isinstance(self._hand, HandTask) and self._hand.orientation is None
        out = []
        for level, (first, last) in zip(self.levels, self._level_rows):
            if not compiled_hand and self.tasks[first].task is self._hand:
                out.append(level.rows(state, v_prev))
                continue
            on = []
            for i in range(first, last):
                entry = self.tasks[i]
                a, b = self._task_rows[i]
                if entry.enabled:
                    on.append((a, b))
                if entry.enabled or entry.watched:
                    entry.error = e_out[a:b]
            out.append(_level(level.name, on, J_out, rate_out))
        return out


def _level(name: str, on: list[tuple[int, int]], J: np.ndarray, rate: np.ndarray) -> LevelRows:
    """The level of the enabled tasks' row ranges ``on`` of ``J`` and ``rate``."""
    if not on:
        return LevelRows(name, np.zeros((0, J.shape[1])), np.zeros(0))
    if all(b == a for (_, b), (a, _) in zip(on[:-1], on[1:])):  # consecutive: a view
        return LevelRows(name, J[on[0][0] : on[-1][1]], rate[on[0][0] : on[-1][1]])
    return LevelRows(
        name, np.concatenate([J[a:b] for a, b in on]), np.concatenate([rate[a:b] for a, b in on])
    )
