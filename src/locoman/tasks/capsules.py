"""Bounding capsules: fitted around point clouds, and their distances, vectorized over pairs.

A capsule is a segment ``[a, b]`` and a radius [m]; its surface bounds every point it was
fitted to, so the capsule distance is a lower bound of the distance between the shapes.
"""

from __future__ import annotations

import numpy as np


def fit_capsule(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Capsule ``(a, b, radius)`` around ``points`` (m, 3): segment along the principal axis
    through the centroid, radius the largest distance of a point to the segment [m]."""
    centre = points.mean(axis=0)
    _, _, vt = np.linalg.svd(points - centre, full_matrices=False)
    axis = vt[0]
    s = (points - centre) @ axis
    a, b = centre + s.min() * axis, centre + s.max() * axis
    t = np.clip(s - s.min(), 0.0, s.max() - s.min())
    radius = float(np.max(np.linalg.norm(points - (a + np.outer(t, axis)), axis=1)))
    return a, b, radius


def segment_distances(p1: np.ndarray, q1: np.ndarray, p2: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """(m,) distances between segments ``[p1, q1]`` and ``[p2, q2]`` (each (m, 3)) [m].

    The clamped closest-point computation of Ericson, Real-Time Collision Detection, 5.1.9.
    """
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a = np.einsum("ij,ij->i", d1, d1)
    e = np.einsum("ij,ij->i", d2, d2)
    f = np.einsum("ij,ij->i", d2, r)
    c = np.einsum("ij,ij->i", d1, r)
    b = np.einsum("ij,ij->i", d1, d2)
    tiny = 1e-12
    denom = a * e - b * b
    s = _unit((b * f - c * e) / np.maximum(denom, tiny))
    s[denom <= tiny] = 0.0
    t = (b * s + f) / np.maximum(e, tiny)
    t[e <= tiny] = 0.0
    # t outside [0, 1]: clamp it and recompute s for the clamped t
    inv_a = 1.0 / np.maximum(a, tiny)
    low, high = t < 0.0, t > 1.0
    s[low] = _unit(-c[low] * inv_a[low])
    s[high] = _unit((b[high] - c[high]) * inv_a[high])
    s[a <= tiny] = 0.0
    gap = r + d1 * s[:, None] - d2 * _unit(t)[:, None]
    return np.sqrt(np.einsum("ij,ij->i", gap, gap))


def _unit(x: np.ndarray) -> np.ndarray:
    """``x`` clamped to [0, 1] (`np.clip` without its overhead)."""
    return np.minimum(np.maximum(x, 0.0), 1.0)
