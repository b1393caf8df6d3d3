"""The convex hull of a few 2-D points, its vertices in qhull's order (compiled).

The CoM polygon's rows come in the order of ``scipy.spatial.ConvexHull(points).vertices``:
counter-clockwise from a start that qhull's construction leaves, and the plans depend on that
order (docs/planning.md). `qhull_cycle` builds the hull the way qhull does in 2-D (Barber,
Dobkin and Huhdanpaa's Quickhull with qhull's bookkeeping), so that the same start comes out:

* the initial triangle: the points of least and largest x among the extreme points of each
  coordinate (first found on ties), then the one of these farthest from their line; its
  edges in the order of the vertex left out, latest vertex first;
* every other point goes to the outside set of the first edge it is outside of, the
  farthest kept last; the edge with the farthest point of all is moved to the front;
* the first edge (in list order) with an outside set gives its farthest point; the edges it
  sees go, two new edges are appended (the one at the horizon vertex added earlier first),
  and the seen edges' points go to the new edge they are farthest outside of; a new edge
  that gets its first point moves to the end of the list;
* the hull starts at the tail of the first edge of the list.

Any decision that rests on a near tie (a point within `TIE` of an edge's line, two distances
or areas within `TIE` of each other) is left to qhull itself: `qhull_cycle` then returns
``ok = False`` (aligned soles, whose corners are collinear, take that path).
"""

from __future__ import annotations

import math

import numpy as np

from locoman.compiled import compiled

TIE = 1e-9  # [m] (distances) and [m^2] (twice the triangle areas): closer is a near tie


@compiled
def qhull_cycle(points: np.ndarray) -> tuple[np.ndarray, bool]:
    """``(cycle, ok)``: the hull vertices of ``points`` (n, 2) [m] counter-clockwise from
    qhull's start, as ``ConvexHull(points).vertices``; ``ok`` False (and ``cycle`` empty) when
    a near tie leaves the order to qhull (compiled)."""
    n = points.shape[0]
    fail = (np.empty(0, dtype=np.int64), False)

    def distance(p: int, q: int, i: int) -> float:
        """Distance of point i outside the edge p -> q (positive on its right) [m]."""
        ex, ey = points[q, 0] - points[p, 0], points[q, 1] - points[p, 1]
        wx, wy = points[i, 0] - points[p, 0], points[i, 1] - points[p, 1]
        return -(ex * wy - ey * wx) / math.sqrt(ex * ex + ey * ey)

    if n < 3:
        return fail
    x, y = points[:, 0], points[:, 1]
    extremes = np.empty(4, dtype=np.int64)  # least and largest x, then y, first found
    for k in range(2):
        c = points[:, k]
        low = high = 0
        for i in range(n):
            if c[high] < c[i]:
                high = i
            elif c[low] > c[i]:
                low = i
        extremes[2 * k], extremes[2 * k + 1] = low, high
    a = b = -1
    least, most = np.inf, -np.inf
    for j in range(4):
        i = int(extremes[j])
        if most < x[i]:
            most, b = x[i], i
        if least > x[i]:
            least, a = x[i], i
    if a == b:
        return fail
    third, area = -1, -1.0
    for j in range(4):
        i = int(extremes[j])
        if i != a and i != b:
            d = abs((x[b] - x[a]) * (y[i] - y[a]) - (y[b] - y[a]) * (x[i] - x[a]))
            if abs(d - area) < TIE and third != i:
                return fail
            if d > area:
                third, area = i, d
    if third < 0 or area < TIE:
        return fail
    # edges: tail, head (interior on the left), outside sets (farthest last), list order
    size = 3 + 2 * n
    tail = np.empty(size, dtype=np.int64)
    head = np.empty(size, dtype=np.int64)
    outside = np.empty((size, n), dtype=np.int64)
    count = np.zeros(size, dtype=np.int64)
    far = np.full(size, -np.inf)
    order = np.empty(4 * size, dtype=np.int64)  # list of edges, from order[first] to order[last]
    first, last = 2 * size, 2 * size
    added = np.full(n, -1, dtype=np.int64)  # when each vertex joined the hull
    added[a], added[b], added[third] = 0, 1, 2
    vertices = (third, b, a)
    for e in range(3):  # the edge without vertices[e]
        p, q, o = vertices[(e + 1) % 3], vertices[(e + 2) % 3], vertices[e]
        if (x[q] - x[p]) * (y[o] - y[p]) - (y[q] - y[p]) * (x[o] - x[p]) < 0.0:
            p, q = q, p
        tail[e], head[e] = p, q
        order[last] = e
        last += 1
    edges = 3
    pending = np.empty(n, dtype=np.int64)
    left = 0
    for i in range(n):
        if added[i] < 0:
            pending[left] = i
            left += 1
    for slot in range(first, last):  # each point to the first edge it is outside of
        e = order[slot]
        keep, best = 0, -1
        for j in range(left):
            i = pending[j]
            d = distance(tail[e], head[e], i)
            if abs(d) < TIE:
                return fail
            if d < 0.0:
                pending[keep] = i
                keep += 1
            elif best < 0:
                best, far[e] = i, d
            else:
                if abs(d - far[e]) < TIE:
                    return fail
                if d > far[e]:
                    outside[e, count[e]] = best
                    best, far[e] = i, d
                else:
                    outside[e, count[e]] = i
                count[e] += 1
        if best >= 0:
            outside[e, count[e]] = best
            count[e] += 1
        left = keep
    top = -1  # the edge of the farthest point of all goes first
    for slot in range(first, last):
        e = order[slot]
        if count[e]:
            if top >= 0 and abs(far[e] - far[order[top]]) < TIE:
                return fail
            if top < 0 or far[e] > far[order[top]]:
                top = slot
    if top >= 0:
        e = order[top]
        for slot in range(top, first, -1):
            order[slot] = order[slot - 1]
        order[first] = e
    seen = np.zeros(size, dtype=np.bool_)
    while True:
        start = -1
        for slot in range(first, last):
            if count[order[slot]]:
                start = slot
                break
        if start < 0:
            break
        f = order[start]
        count[f] -= 1
        apex = outside[f, count[f]]
        visible = np.empty(edges, dtype=np.int64)  # the seen edges: f, then in list order
        visible[0], nv = f, 1
        seen[f] = True
        for slot in range(first, last):
            e = order[slot]
            if e != f:
                d = distance(tail[e], head[e], apex)
                if abs(d) < TIE:
                    return fail
                if d > 0.0:
                    seen[e] = True
                    visible[nv] = e
                    nv += 1
        lo = hi = -1  # the horizon: where the seen chain starts and ends
        for j in range(nv):
            starts, ends = True, True
            for k in range(nv):
                if head[visible[k]] == tail[visible[j]]:
                    starts = False
                if tail[visible[k]] == head[visible[j]]:
                    ends = False
            if starts:
                lo = tail[visible[j]]
            if ends:
                hi = head[visible[j]]
        into, out_of = edges, edges + 1  # (lo, apex) and (apex, hi)
        tail[into], head[into] = lo, apex
        tail[out_of], head[out_of] = apex, hi
        new = (into, out_of) if added[lo] < added[hi] else (out_of, into)
        edges += 2
        added[apex] = edges
        kept = first
        for slot in range(first, last):
            if not seen[order[slot]]:
                order[kept] = order[slot]
                kept += 1
        last = kept
        order[last], order[last + 1] = new[0], new[1]
        last += 2
        for j in range(nv):  # the seen edges' points to the new edges
            g = visible[j]
            for m in range(count[g]):
                i = outside[g, m]
                d0 = distance(tail[new[0]], head[new[0]], i)
                d1 = distance(tail[new[1]], head[new[1]], i)
                e, d = (new[0], d0) if d0 > d1 else (new[1], d1)
                if abs(d) < TIE or (d > 0.0 and abs(d0 - d1) < TIE):
                    return fail
                if d < 0.0:
                    continue
                if count[e] == 0:  # its first point: to the end of the list
                    kept = first
                    for slot in range(first, last):
                        if order[slot] != e:
                            order[kept] = order[slot]
                            kept += 1
                    order[kept] = e
                    outside[e, 0], far[e] = i, d
                else:
                    if abs(d - far[e]) < TIE:
                        return fail
                    if d > far[e]:
                        outside[e, count[e]] = i
                        far[e] = d
                    else:  # before the farthest, kept last
                        outside[e, count[e]] = outside[e, count[e] - 1]
                        outside[e, count[e] - 1] = i
                count[e] += 1
            count[g] = 0
    m = last - first
    following = np.full(n, -1, dtype=np.int64)
    for slot in range(first, last):
        following[tail[order[slot]]] = head[order[slot]]
    cycle = np.empty(m, dtype=np.int64)
    v = tail[order[first]]
    for j in range(m):
        cycle[j] = v
        v = following[v]
    return cycle, True
