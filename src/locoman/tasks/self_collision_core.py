"""Compiled loops of the self-collision rows (`SelfCollisionTask`): the capsule broad phase and
the witness rows' Jacobian. Each is the numpy computation it replaces, written per pair (the
pairs are a few dozen, the bodies about thirty: numpy's per-call cost exceeded the arithmetic).
"""

from __future__ import annotations

import math

import numpy as np

from locoman.compiled import compiled

TINY = 1e-12  # segments shorter than this (squared length [m^2]) are points


@compiled
def near_pairs(
    H: np.ndarray,
    sphere_centre: np.ndarray,
    ends: np.ndarray,
    radius: np.ndarray,
    pairs: np.ndarray,
    reach: np.ndarray,
    activation: float,
    slack: float,
) -> np.ndarray:
    """Indices into ``pairs`` (p, 2) of the pairs whose bounding capsules are closer than
    ``activation`` [m], in their order (compiled).

    ``H`` (b, 3, 4): the bodies' placements ``[R | p]``; ``sphere_centre`` (b, 4) and ``ends``
    (b, 4, 2): each capsule's bounding-sphere centre and its two ends in homogeneous joint
    coordinates; ``radius`` (b,): capsule radii [m]; ``reach`` (p,): the distance of the two
    bounding spheres' centres beyond which a pair is far [m], tested with ``slack`` more.
    The capsule distance is `capsules.segment_distances` minus both radii.
    """
    b = H.shape[0]
    centres = np.empty((b, 3))
    world = np.empty((b, 3, 2))  # capsule ends in the world
    for n in range(b):
        for i in range(3):
            h0, h1, h2, h3 = H[n, i, 0], H[n, i, 1], H[n, i, 2], H[n, i, 3]
            o = sphere_centre[n]
            centres[n, i] = h0 * o[0] + h1 * o[1] + h2 * o[2] + h3 * o[3]
            for k in range(2):
                x = ends[n, :, k]
                world[n, i, k] = h0 * x[0] + h1 * x[1] + h2 * x[2] + h3 * x[3]
    keep = np.empty(pairs.shape[0], dtype=np.int64)
    m = 0
    for r in range(pairs.shape[0]):
        i, j = pairs[r, 0], pairs[r, 1]
        ax = centres[i, 0] - centres[j, 0]
        ay = centres[i, 1] - centres[j, 1]
        az = centres[i, 2] - centres[j, 2]
        limit = reach[r] + slack
        if ax * ax + ay * ay + az * az >= limit * limit:
            continue
        s1, s2 = world[i], world[j]  # capsules.segment_distances, the same operations
        a = b_ = c = e = f = 0.0
        for q in range(3):
            d1, d2, rq = s1[q, 1] - s1[q, 0], s2[q, 1] - s2[q, 0], s1[q, 0] - s2[q, 0]
            a += d1 * d1
            e += d2 * d2
            f += d2 * rq
            c += d1 * rq
            b_ += d1 * d2
        denom = a * e - b_ * b_
        s = 0.0 if denom <= TINY else min(max((b_ * f - c * e) / max(denom, TINY), 0.0), 1.0)
        t = 0.0 if e <= TINY else (b_ * s + f) / max(e, TINY)
        inv_a = 1.0 / max(a, TINY)
        if t < 0.0:
            s = min(max(-c * inv_a, 0.0), 1.0)
        elif t > 1.0:
            s = min(max((b_ - c) * inv_a, 0.0), 1.0)
        if a <= TINY:
            s = 0.0
        t = min(max(t, 0.0), 1.0)
        total = 0.0
        for q in range(3):
            g = (s1[q, 0] - s2[q, 0]) + (s1[q, 1] - s1[q, 0]) * s - (s2[q, 1] - s2[q, 0]) * t
            total += g * g
        gap = math.sqrt(total) - (radius[i] + radius[j])
        if gap < activation:
            keep[m] = r
            m += 1
    return keep[:m]


@compiled
def witness_jacobian(
    points: np.ndarray,
    normals: np.ndarray,
    pairs: np.ndarray,
    masks: np.ndarray,
    J_world: np.ndarray,
    n: int,
) -> np.ndarray:
    """(m, n) Jacobian of the pairs' distances, its first nv = ``J_world.shape[1]`` columns
    ``n^T (J_p2 - J_p1)`` and the rest zeros (compiled).

    ``points`` (m, 2, 3): witness points on body 1 and body 2 [m]; ``normals`` (m, 3): unit
    normals from body 1 to body 2; ``pairs`` (m, 2) bodies; ``masks`` (b, nv): 1 where a
    velocity moves a body; ``J_world`` (6, nv): the world-frame joint Jacobian (``data.J``).
    A witness point p moves at ``v + omega x p``: its row is ``n^T J_v + (p x n)^T J_omega``.
    """
    m, nv = pairs.shape[0], J_world.shape[1]
    J = np.zeros((m, n))
    w = np.empty(6)
    for r in range(m):
        nx, ny, nz = normals[r, 0], normals[r, 1], normals[r, 2]
        for side in range(2):
            px, py, pz = points[r, side, 0], points[r, side, 1], points[r, side, 2]
            w[0], w[1], w[2] = nx, ny, nz
            w[3] = py * nz - pz * ny
            w[4] = pz * nx - px * nz
            w[5] = px * ny - py * nx
            sign = -1.0 if side == 0 else 1.0
            mask = masks[pairs[r, side]]
            for col in range(nv):
                if mask[col] != 0.0:
                    dot = 0.0
                    for k in range(6):
                        dot += w[k] * J_world[k, col]
                    J[r, col] += sign * dot * mask[col]
    return J
