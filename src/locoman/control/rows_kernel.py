"""The controller's stack rows in one compiled call (numba; imported on first use, it imports
numba): the same rows as the tasks' Python classes (`locoman.tasks`), to round-off.

`stack_rows` computes, for the controller's fixed stack (both soles 6D, the CoM, the waist's
orientation, the palm point, the gaze, the upper-body posture, the horizontal centroidal angular
momentum), every task's error, Jacobian and rate (`StackTask.rate`: ``-gain e`` capped at
``max_rate``, minus the target's feedforward, blended with ``J v_prev`` by the activation, times
the task's weight) into preallocated rows, from Pinocchio's world joint Jacobians ``data.J``
(6, nv) and the frames' placements. `log3` and `jlog3` follow Pinocchio 3.8's formulas
(renormalized rotation, the same Taylor thresholds), so a rotation error matches
``pin.log3`` / ``pin.Jlog3`` to round-off.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

EPS = float(np.finfo(float).eps)
PREC2 = EPS ** (1.0 / 3.0)  # Pinocchio's TaylorSeriesExpansion precision<2>
PREC3 = EPS ** (1.0 / 4.0)  # precision<3>

# the tasks in `stack_rows`' order (rows of `offsets`, `scalars`)
FOOT_LEFT, FOOT_RIGHT, COM, WAIST, HAND, GAZE, POSTURE, MOMENTUM = range(8)
TASKS = 8
# frames of `placements` (and of the support masks)
F_LEFT, F_RIGHT, F_WAIST, F_PALM, F_GAZE = range(5)
SHAPES = {"placements": (5, 4, 4), "poses": (3, 18), "points": (5, 3)}
"""The first entries of `stack_rows`' float inputs (`layout`), then ``posture`` (2, nv - 6),
``constants`` (2,) and ``scalars`` (TASKS, 4)."""
N_PLACEMENTS, N_POSES, N_POINTS = 80, 54, 15  # their sizes


@njit(cache=True)
def _axis_near_pi(R: np.ndarray, i0: int, val: float, axis: np.ndarray) -> float:
    """Pinocchio's ``compute_theta_axis<i0>``: the angle, and the unit axis in ``axis``."""
    i1, i2 = (i0 + 1) % 3, (i0 + 2) % 3
    s = math.sqrt(val + EPS + EPS * EPS) * (1.0 if R[i2, i1] >= R[i1, i2] else -1.0)
    axis[i0] = s / 2.0
    axis[i1] = 1.0 / (2.0 * s) * (R[i1, i0] + R[i0, i1])
    axis[i2] = 1.0 / (2.0 * s) * (R[i2, i0] + R[i0, i2])
    w = 1.0 / (2.0 * s) * (R[i2, i1] - R[i1, i2])
    norm = math.sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2])
    for k in range(3):
        axis[k] /= norm
    return 2.0 * math.atan2(norm, w)


@njit(cache=True)
def log3(R_in: np.ndarray, out: np.ndarray) -> float:
    """``log3(R)`` (3,) [rad] into ``out`` and the angle [rad], as Pinocchio 3.8 computes it."""
    R = np.empty((3, 3))
    c0 = R_in[:, 0] / math.sqrt(R_in[0, 0] ** 2 + R_in[1, 0] ** 2 + R_in[2, 0] ** 2)
    c1 = R_in[:, 1] / math.sqrt(R_in[0, 1] ** 2 + R_in[1, 1] ** 2 + R_in[2, 1] ** 2)
    c2 = np.cross(c0, c1)
    R[:, 0], R[:, 1], R[:, 2] = np.cross(c1, c2), c1, c2
    tr = R[0, 0] + R[1, 1] + R[2, 2]
    cos_value = (tr - 1.0) / 2.0
    if cos_value < -1.0 + PREC2:  # near pi: from the largest diagonal entry
        vals = np.empty(3)
        for k in range(3):
            vals[k] = 2.0 * R[k, k] - tr + 1.0
        i0 = 0
        if vals[0] >= vals[1]:
            i0 = 0 if vals[0] >= vals[2] else 2
        else:
            i0 = 1 if vals[1] >= vals[2] else 2
        theta = _axis_near_pi(R, i0, vals[i0], out)
        for k in range(3):
            out[k] *= theta
        return theta
    expansion = math.sqrt(2.0 * (1.0 - cos_value) + EPS * EPS)
    theta = math.acos(cos_value) if tr <= 3.0 - PREC2 else expansion
    a0 = 0.5 * (R[2, 1] - R[1, 2])
    a1 = 0.5 * (R[0, 2] - R[2, 0])
    a2 = 0.5 * (R[1, 0] - R[0, 1])
    if theta >= PREC2:
        t = theta / math.sin(theta)
    else:
        n2 = a0 * a0 + a1 * a1 + a2 * a2
        t = 1.0 + n2 / 6.0 + n2 * n2 * 3.0 / 40.0
    out[0], out[1], out[2] = t * a0, t * a1, t * a2
    return theta


@njit(cache=True)
def jlog3(theta: float, w: np.ndarray, J: np.ndarray) -> None:
    """Pinocchio's ``Jlog3(theta, log)`` (3, 3) into ``J``."""
    st, ct = math.sin(theta), math.cos(theta)
    if theta < PREC3:
        alpha = 1.0 / 12.0 + theta * theta / 720.0
        diag = 0.5 * (2.0 - theta * theta / 6.0)
    else:
        st_1mct = st / (1.0 - ct)
        alpha = 1.0 / (theta * theta) - st_1mct / (2.0 * theta)
        diag = 0.5 * (theta * st_1mct)
    for i in range(3):
        for j in range(3):
            J[i, j] = alpha * w[i] * w[j]
        J[i, i] += diag
    h0, h1, h2 = 0.5 * w[0], 0.5 * w[1], 0.5 * w[2]
    J[0, 1] -= h2
    J[0, 2] += h1
    J[1, 0] += h2
    J[1, 2] -= h0
    J[2, 0] -= h1
    J[2, 1] += h0


@njit(cache=True)
def frame_jacobian(Jw: np.ndarray, mask: np.ndarray, p: np.ndarray, out: np.ndarray) -> None:
    """(6, nv) Jacobian world-aligned at the point ``p`` (3,) [m] of a body, linear rows first,
    into ``out``, from the world joint Jacobians ``Jw`` (6, nv) (`pin.computeJointJacobians`)
    on the columns where ``mask`` (nv,) is true (the body's supporting joints), else 0."""
    for j in range(Jw.shape[1]):
        if mask[j]:
            wx, wy, wz = Jw[3, j], Jw[4, j], Jw[5, j]
            out[0, j] = Jw[0, j] - (p[1] * wz - p[2] * wy)
            out[1, j] = Jw[1, j] - (p[2] * wx - p[0] * wz)
            out[2, j] = Jw[2, j] - (p[0] * wy - p[1] * wx)
            out[3, j], out[4, j], out[5, j] = wx, wy, wz
        else:
            for i in range(6):
                out[i, j] = 0.0


@njit(cache=True)
def _mat3(A: np.ndarray, B: np.ndarray, out: np.ndarray) -> None:
    """``out = A B`` for (3, k) ``B``."""
    for i in range(3):
        for j in range(B.shape[1]):
            out[i, j] = A[i, 0] * B[0, j] + A[i, 1] * B[1, j] + A[i, 2] * B[2, j]


@njit(cache=True)
def frame_pose(
    H: np.ndarray,
    J6: np.ndarray,
    position: np.ndarray,
    rotation: np.ndarray,
    twist: np.ndarray,
    e: np.ndarray,
    J: np.ndarray,
    ff: np.ndarray,
) -> None:
    """`FramePoseTask.evaluate` and `target_rate` for the frame at ``H`` (4, 4) with its
    Jacobian ``J6`` (6, nv): error (6,), Jacobian (6, nv) and feedforward (6,)."""
    R = H[:3, :3]
    R_e = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            R_e[i, j] = (
                R[i, 0] * rotation[j, 0] + R[i, 1] * rotation[j, 1] + R[i, 2] * rotation[j, 2]
            )
    w = np.empty(3)
    theta = log3(R_e, w)
    J_log = np.empty((3, 3))
    jlog3(theta, w, J_log)
    J_frame = np.empty((3, 3))
    _mat3(J_log, R_e.T.copy(), J_frame)
    J[:3] = J6[:3]
    _mat3(J_frame, J6[3:], J[3:])
    for i in range(3):
        e[i] = H[i, 3] - position[i]
        e[3 + i] = w[i]
        ff[i] = -twist[i]
        ff[3 + i] = -J_log[i, 0] * twist[3] - J_log[i, 1] * twist[4] - J_log[i, 2] * twist[5]


@njit(cache=True)
def gaze(H: np.ndarray, J6: np.ndarray, target: np.ndarray, e: np.ndarray, J: np.ndarray) -> None:
    """`GazeTask.evaluate` for the gaze frame at ``H`` (4, 4), its Jacobian ``J6`` (6, nv):
    error (2,) and Jacobian (2, nv)."""
    R = H[:3, :3]
    r = target - H[:3, 3]
    d = np.empty(3)
    for k in range(3):
        d[k] = R[0, k] * r[0] + R[1, k] * r[1] + R[2, k] * r[2]
    dist = max(math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), 1e-9)
    u = d / dist
    G = np.empty((2, 3))
    for i in range(2):
        for j in range(3):
            P0 = (1.0 if i == 0 else 0.0) - u[i] * u[0]
            P1 = (1.0 if i == 1 else 0.0) - u[i] * u[1]
            P2 = -u[i] * u[2]
            G[i, j] = (P0 * R[j, 0] + P1 * R[j, 1] + P2 * R[j, 2]) / dist
    S = np.empty((3, J6.shape[1]))
    for j in range(J6.shape[1]):  # r x omega - v
        wx, wy, wz = J6[3, j], J6[4, j], J6[5, j]
        S[0, j] = (-r[2] * wy + r[1] * wz) - J6[0, j]
        S[1, j] = (r[2] * wx - r[0] * wz) - J6[1, j]
        S[2, j] = (-r[1] * wx + r[0] * wy) - J6[2, j]
    for i in range(2):
        e[i] = u[i]
        for j in range(J6.shape[1]):
            J[i, j] = G[i, 0] * S[0, j] + G[i, 1] * S[1, j] + G[i, 2] * S[2, j]


@njit(cache=True)
def _put(
    e: np.ndarray,
    J: np.ndarray,
    ff: np.ndarray,
    sel: np.ndarray,
    p: np.ndarray,
    v_prev: np.ndarray,
    e_out: np.ndarray,
    J_out: np.ndarray,
    rate_out: np.ndarray,
) -> None:
    """`StackTask.evaluate` and `rate` then the level's weight: the rows ``sel`` of a task's
    error ``e``, Jacobian ``J`` and feedforward ``ff`` into the outputs, with
    ``p = (gain, max_rate, activation, weight)`` (``max_rate`` inf: no cap)."""
    gain, max_rate, a, weight = p[0], p[1], p[2], p[3]
    m = sel.size
    rate = np.empty(m)
    for i in range(m):
        rate[i] = -gain * e[sel[i]]
    if max_rate < np.inf:
        norm = math.sqrt(np.sum(rate * rate))
        if norm > max_rate:
            for i in range(m):
                rate[i] *= max_rate / norm
    for i in range(m):
        k = sel[i]
        rate[i] -= ff[k]
        e_out[i] = e[k]
        if a < 1.0:
            Jv = 0.0
            for j in range(J.shape[1]):
                Jv += J[k, j] * v_prev[j]
            rate[i] = a * rate[i] + (1.0 - a) * Jv
        rate_out[i] = rate[i] * weight
        for j in range(J.shape[1]):
            J_out[i, j] = J[k, j] * weight


def layout(nv: int) -> dict[str, tuple[int, tuple[int, ...]]]:
    """Where `stack_rows`' inputs sit in its one float buffer: name -> (start, shape).

    ``placements`` (5, 4, 4) of the frames ``F_*``; ``poses`` (3, 18): per frame-pose task
    (left, right sole, waist) its target position (3), rotation (9, row-major) and twist (6);
    ``points`` (5, 3): the CoM target and velocity, the palm target, the gaze target [m, m/s],
    the momentum's reference [kg m^2/s]; ``posture`` (2, nv - 6): the reference's joints and
    their rate [rad, rad/s]; ``constants`` (2,): the posture weight and the mass [kg];
    ``scalars`` (TASKS, 4): per task gain, max_rate (inf: none), activation and weight.
    """
    shapes = {**SHAPES, "posture": (2, nv - 6), "constants": (2,), "scalars": (TASKS, 4)}
    out, start = {}, 0
    for name, shape in shapes.items():
        out[name] = (start, shape)
        start += int(np.prod(shape))
    out["size"] = (start, ())
    return out


@njit(cache=True)
def stack_rows(
    Jw: np.ndarray,
    J_com: np.ndarray,
    com: np.ndarray,
    centroidal: np.ndarray,
    q: np.ndarray,
    v_prev: np.ndarray,
    inputs: np.ndarray,
    masks: np.ndarray,
    sels: np.ndarray,
    J_out: np.ndarray,
    out: np.ndarray,
) -> None:
    """Every task's selected error, weighted Jacobian and weighted rate: task ``t``'s rows are
    ``o[t]:o[t + 1]`` of ``J_out`` (rows, nv), ``e = out[:rows]`` and ``rate = out[rows:2 rows]``,
    where ``o = sels[-(TASKS + 1):]`` and ``sels[:rows]`` are the tasks' selected rows; the
    norm of each task's error in ``out[2 rows:]`` (TASKS,).

    ``Jw`` (6, nv): the world joint Jacobians; ``J_com`` (3, nv), ``com`` (3,) [m]: the CoM's;
    ``centroidal`` (6, nv): the centroidal map; ``masks`` (5, nv): the frames' supports;
    ``inputs``: the targets, gains and activations (`layout`).
    """
    nv = Jw.shape[1]
    nj = nv - 6
    placements = inputs[:N_PLACEMENTS].reshape(5, 4, 4)
    at = N_PLACEMENTS
    poses = inputs[at : at + N_POSES].reshape(3, 18)
    at += N_POSES
    points = inputs[at : at + N_POINTS].reshape(5, 3)
    at += N_POINTS
    posture = inputs[at : at + 2 * nj].reshape(2, nj)
    at += 2 * nj
    w, mass = inputs[at], inputs[at + 1]
    scalars = inputs[at + 2 : at + 2 + 4 * TASKS].reshape(TASKS, 4)
    offsets = sels[sels.size - TASKS - 1 :]
    rows = offsets[TASKS]
    e_out, rate_out, norms = out[:rows], out[rows : 2 * rows], out[2 * rows :]
    J6 = np.empty((6, nv))
    e = np.empty(max(6, nj))
    J = np.empty((max(6, nj), nv))
    ff = np.zeros(max(6, nj))
    for k in range(3):
        t, f, pose = (FOOT_LEFT, FOOT_RIGHT, WAIST)[k], (F_LEFT, F_RIGHT, F_WAIST)[k], poses[k]
        frame_jacobian(Jw, masks[f], placements[f, :3, 3], J6)
        frame_pose(placements[f], J6, pose[:3], pose[3:12].reshape(3, 3), pose[12:], e, J, ff)
        _rows(t, e, J, ff, sels, offsets, scalars, v_prev, e_out, J_out, rate_out)
    for i in range(3):  # the CoM
        e[i] = com[i] - points[0, i]
        ff[i] = -points[1, i]
        J[i] = J_com[i]
    _rows(COM, e, J, ff, sels, offsets, scalars, v_prev, e_out, J_out, rate_out)
    frame_jacobian(Jw, masks[F_PALM], placements[F_PALM, :3, 3], J6)
    for i in range(3):  # the palm point
        e[i] = placements[F_PALM, i, 3] - points[2, i]
        ff[i] = 0.0
        J[i] = J6[i]
    _rows(HAND, e, J, ff, sels, offsets, scalars, v_prev, e_out, J_out, rate_out)
    frame_jacobian(Jw, masks[F_GAZE], placements[F_GAZE, :3, 3], J6)
    gaze(placements[F_GAZE], J6, points[3], e, J)
    ff[:2] = 0.0
    _rows(GAZE, e, J, ff, sels, offsets, scalars, v_prev, e_out, J_out, rate_out)
    for i in range(nj):  # joints only: pin.difference is q - q_ref on them
        e[i] = w * (q[7 + i] - posture[0, i])
        ff[i] = -w * posture[1, i]
        J[i] = 0.0
        J[i, 6 + i] = w
    _rows(POSTURE, e, J, ff, sels, offsets, scalars, v_prev, e_out, J_out, rate_out)
    for i in range(3):  # the momentum: no error, its reference as the feedforward
        e[i] = 0.0
        ff[i] = -points[4, i] / mass
        for j in range(nv):
            J[i, j] = centroidal[3 + i, j] / mass
    _rows(MOMENTUM, e, J, ff, sels, offsets, scalars, v_prev, e_out, J_out, rate_out)
    for t in range(TASKS):
        norm = 0.0
        for i in range(offsets[t], offsets[t + 1]):
            norm += e_out[i] * e_out[i]
        norms[t] = math.sqrt(norm)


@njit(cache=True)
def _rows(
    t: int,
    e: np.ndarray,
    J: np.ndarray,
    ff: np.ndarray,
    sels: np.ndarray,
    offsets: np.ndarray,
    scalars: np.ndarray,
    v_prev: np.ndarray,
    e_out: np.ndarray,
    J_out: np.ndarray,
    rate_out: np.ndarray,
) -> None:
    """`_put` of task ``t`` into its rows."""
    a, b = offsets[t], offsets[t + 1]
    _put(e, J, ff, sels[a:b], scalars[t], v_prev, e_out[a:b], J_out[a:b], rate_out[a:b])
