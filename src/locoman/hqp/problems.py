"""Sample hierarchies for tests and benchmarks (the qpsolvers pattern: problems beside the
library): random hierarchies with the pathologies a cascade must survive
(`random_hierarchy`), and one shaped like a humanoid's control tick (`whole_body_hierarchy`).
"""

from __future__ import annotations

import numpy as np

from locoman.hqp.level import FloatArray, Level

Hierarchy = tuple[list[Level], FloatArray | None, FloatArray | None]
"""levels, lb, ub"""


def _inequality_sides(rng: np.random.Generator, m: int) -> tuple[FloatArray, FloatArray]:
    """Random boxes around a random centre, some one-sided, some degenerate (equality)."""
    c = rng.standard_normal(m)
    lower = c - rng.uniform(0.0, 1.0, m)
    upper = c + rng.uniform(0.0, 1.0, m)
    side = rng.random(m)
    lower[side < 0.2] = -np.inf
    upper[(side >= 0.2) & (side < 0.4)] = np.inf
    pinned = (side >= 0.4) & (side < 0.5)
    lower[pinned] = upper[pinned] = c[pinned]
    return lower, upper


def random_hierarchy(
    rng: np.random.Generator,
    n: int,
    n_levels: int,
    *,
    p_inequality: float = 0.5,
    p_infeasible: float = 0.3,
    p_dependent: float = 0.3,
    p_empty: float = 0.1,
    bounds: bool = True,
) -> Hierarchy:
    """A random hierarchy on n variables with the usual pathologies.

    Each level is empty (probability ``p_empty``), or has 1 to max(2, n/2) Gaussian rows,
    equality or (``p_inequality``) inequality (boxes, one-sided and pinned rows mixed). With
    probability ``p_dependent`` a level gets rank-deficient rows (a combination of its own
    rows, or a row of a level above); with ``p_infeasible`` it gets two contradicting copies of
    a row. With ``bounds``, hard bounds (some infinite, some excluding 0) are drawn too.
    """
    levels: list[Level] = []
    rows_above: list[FloatArray] = []
    for i in range(n_levels):
        if rng.random() < p_empty:
            levels.append(Level.equality(np.zeros((0, n)), np.zeros(0), name=f"empty{i}"))
            continue
        m = int(rng.integers(1, max(2, n // 2) + 1))
        A = rng.standard_normal((m, n))
        if m >= 2 and rng.random() < p_dependent:
            w = rng.standard_normal(m - 1)
            A[-1] = w @ A[:-1]
        if rows_above and rng.random() < p_dependent:
            A[0] = rows_above[int(rng.integers(len(rows_above)))] * rng.uniform(0.5, 2.0)
        inequality = rng.random() < p_inequality
        if inequality:
            lower, upper = _inequality_sides(rng, m)
        else:
            lower = rng.standard_normal(m)
            upper = lower.copy()
        if m >= 2 and rng.random() < p_infeasible:
            A[1] = A[0]
            if inequality:  # two one-sided rows that cannot both hold
                lower[0], upper[0] = 0.5 + rng.random(), np.inf
                lower[1], upper[1] = -np.inf, -0.5 - rng.random()
            else:
                lower[1] = upper[1] = lower[0] + 1.0
        kind = "ineq" if inequality else "eq"
        levels.append(Level(A, lower, upper, name=f"{kind}{i}"))
        rows_above.extend(A)
    if not bounds:
        return levels, None, None
    lb = -rng.uniform(0.1, 2.0, n)
    ub = rng.uniform(0.1, 2.0, n)
    lb[rng.random(n) < 0.2] = -np.inf
    ub[rng.random(n) < 0.2] = np.inf
    shifted = rng.random(n) < 0.1  # 0 outside the box
    lb[shifted] = 0.05
    ub[shifted] = np.maximum(ub[shifted], 0.5)
    return levels, lb, ub


def _skew(p: FloatArray) -> FloatArray:
    return np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])


def _frame_jacobian(rng: np.random.Generator, n: int, chain: list[int]) -> FloatArray:
    """6D Jacobian (6, n) of a frame carried by the free flyer (columns 0-5) and ``chain``."""
    J = np.zeros((6, n))
    p = rng.uniform(-0.6, 0.6, 3)
    J[:3, :3] = np.eye(3)
    J[:3, 3:6] = -_skew(p)
    J[3:, 3:6] = np.eye(3)
    for j in chain:
        axis = rng.standard_normal(3)
        axis /= np.linalg.norm(axis)
        lever = rng.uniform(-0.4, 0.4, 3)
        J[:3, j] = np.cross(axis, lever)
        J[3:, j] = axis
    return J


def whole_body_hierarchy(rng: np.random.Generator, n: int = 60, *, reach: float = 1.0) -> Hierarchy:
    """A humanoid's control tick: n = 6 free-flyer + (n - 6) joint velocity steps [rad, m].

    Levels, highest first: CoM inside the support polygon (8 inequality rows), collision
    distances (16 one-sided rows), both feet fixed (12), CoM and waist orientation (6), right
    hand (6), left hand (6), gaze (2), posture of every joint (n - 6 rows, which takes the
    freedom left): 110 rows for n = 60. The joint steps are bounded (velocity limits times the
    period, 0.01 to 0.03 rad), two joints sit 0.0005 rad from a position limit; the free flyer
    is unbounded. The task errors are those of a hand moving at about 5 cm/s; ``reach`` scales
    them (20: the hands pull joints onto their limits and collision rows become active).
    """
    joints = list(range(6, n))
    legs, rest = joints[:12], joints[12:]
    torso, arms = rest[:3], rest[3:]
    half = len(arms) // 2
    r_arm, l_arm = arms[: min(7, half)], arms[half : half + min(7, half)]
    neck = arms[-2:]
    J_com = rng.standard_normal((3, n)) * 0.05
    J_com[:, :3] = np.eye(3)
    edges = np.linspace(0.0, 2.0 * np.pi, 9)[:-1]
    normals = np.column_stack([np.cos(edges), np.sin(edges)])
    com = Level.inequality(normals @ J_com[:2], upper=rng.uniform(0.002, 0.01, 8), name="com")
    J_col = np.zeros((16, n))
    for row in J_col:
        row[rng.choice(torso + arms, size=6, replace=False)] = rng.standard_normal(6) * 0.3
    collisions = Level.inequality(J_col, lower=-rng.uniform(0.0005, 0.01, 16), name="collisions")
    J_feet = np.vstack([_frame_jacobian(rng, n, legs[:6]), _frame_jacobian(rng, n, legs[6:])])
    feet = Level.equality(J_feet, np.zeros(12), name="feet")
    J_waist = np.vstack([J_com, _frame_jacobian(rng, n, torso)[3:]])
    e = 5e-5 * reach  # [m] per tick
    waist = Level.equality(J_waist, rng.standard_normal(6) * e, name="com+waist")
    r_hand = Level.equality(
        _frame_jacobian(rng, n, torso + r_arm), rng.standard_normal(6) * 5 * e, name="right_hand"
    )
    l_hand = Level.equality(
        _frame_jacobian(rng, n, torso + l_arm), rng.standard_normal(6) * 2 * e, name="left_hand"
    )
    gaze = Level.equality(
        _frame_jacobian(rng, n, torso + neck)[3:5], rng.standard_normal(2) * 2 * e, name="gaze"
    )
    J_posture = np.eye(n)[6:]
    posture = Level.equality(J_posture, rng.standard_normal(n - 6) * 2 * e, name="posture")
    lb = np.full(n, -np.inf)
    ub = np.full(n, np.inf)
    lb[6:] = -rng.uniform(0.01, 0.03, n - 6)
    ub[6:] = rng.uniform(0.01, 0.03, n - 6)
    near = rng.choice(torso + arms, size=2, replace=False)
    ub[near[0]] = 0.0005
    lb[near[1]] = -0.0005
    return [com, collisions, feet, waist, r_hand, l_hand, gaze, posture], lb, ub
