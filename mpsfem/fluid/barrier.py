r"""Thin barriers: neighbour pairs that a structure's centre line separates.

A baffle of thickness 2 l0 is thinner than the kernel supports (2.1 l0 and 4.0 l0), so a
particle on one face would otherwise see, through the baffle, the particles and the
pressure of the other side. Each step the neighbour pairs (i, j) whose connecting segment
crosses a barrier polyline (the baffle's deformed centre line, extended into its clamp)
are taken out of the list every operator uses. Those of them whose far particle ``j``
belongs to the structure are kept apart, in a second list that counts in the number
density only: the baffle's far layer then stands to a fluid particle as the dummy layer
behind a wall does (it fills the kernel support, it carries no pressure for it).

A segment AB crosses PQ when the end points of each lie strictly on opposite sides of the
other (orientation test with cross products); a crossing must lie within |PQ| of P, so
only the barrier segments passing within the list radius of particle i are tested.
The same test on each fluid particle's step r^n -> r^{n+1} counts particles that went
through the barrier (a stability guard).
"""

import math

import numba
import numpy as np


@numba.njit(cache=True, inline="always")
def _cross(ax, ay, bx, by, cx, cy):
    """z-component of (B - A) x (C - A)."""
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


@numba.njit(cache=True, inline="always")
def crosses(px, py, qx, qy, ax, ay, bx, by):
    """Segments PQ and AB cross at a point interior to both."""
    d1 = _cross(ax, ay, bx, by, px, py)
    d2 = _cross(ax, ay, bx, by, qx, qy)
    d3 = _cross(px, py, qx, qy, ax, ay)
    d4 = _cross(px, py, qx, qy, bx, by)
    return d1 * d2 < 0.0 and d3 * d4 < 0.0


@numba.njit(cache=True, inline="always")
def _distance_to_segment(px, py, ax, ay, bx, by):
    dx, dy = bx - ax, by - ay
    length2 = dx * dx + dy * dy
    s = 0.0 if length2 == 0.0 else ((px - ax) * dx + (py - ay) * dy) / length2
    s = min(1.0, max(0.0, s))
    ex, ey = px - ax - s * dx, py - ay - s * dy
    return math.sqrt(ex * ex + ey * ey)


@numba.njit(cache=True)
def near_segments(x, y, bx, by, radius):
    """CSR (offsets, segments) of the barrier segments within ``radius`` of each particle.

    The barrier is the polyline (bx[s], by[s]) -> (bx[s+1], by[s+1]).
    """
    n = x.size
    m = bx.size - 1
    lo_x, hi_x = bx.min() - radius, bx.max() + radius
    lo_y, hi_y = by.min() - radius, by.max() + radius
    count = np.zeros(n + 1, np.int64)
    for i in range(n):
        if lo_x <= x[i] <= hi_x and lo_y <= y[i] <= hi_y:
            for s in range(m):
                if _distance_to_segment(x[i], y[i], bx[s], by[s], bx[s + 1], by[s + 1]) < radius:
                    count[i + 1] += 1
    offsets = np.cumsum(count)
    segments = np.empty(offsets[-1], np.int64)
    fill = offsets[:-1].copy()
    for i in range(n):
        if offsets[i + 1] > offsets[i]:
            for s in range(m):
                if _distance_to_segment(x[i], y[i], bx[s], by[s], bx[s + 1], by[s + 1]) < radius:
                    segments[fill[i]] = s
                    fill[i] += 1
    return offsets, segments


@numba.njit(cache=True)
def _pair_crosses(x, y, i, k, bx, by, seg_off, seg):
    for t in range(seg_off[i], seg_off[i + 1]):
        s = seg[t]
        if crosses(x[i], y[i], x[k], y[k], bx[s], by[s], bx[s + 1], by[s + 1]):
            return True
    return False


@numba.njit(cache=True)
def cut_pairs(x, y, offsets, split, j, bx, by, seg_off, seg, structure):
    """Remove barrier-crossing pairs from a partitioned CSR neighbour list, in place.

    Only the rows with a barrier segment near them (``seg_off``) are touched: their
    visible pairs are moved to the front of the row in their order, small-radius part
    first, and ``split[i]`` is moved to the end of that part. The removed pairs whose far
    particle is a structure particle (``structure[k]``), within the small-radius part
    only (they count in the number density), are written right after the visible ones.
    Returns ``end`` (row i's visible pairs are ``j[offsets[i]:end[i]]``) and the hidden
    list's (h_start, h_end) over the same ``j``, empty for the untouched rows. Measured on
    Case 1 at l0 = 2 mm (448,000 pairs, 268 rows touched; one thread, medians of 30):
    0.47 ms a step, against 1.77 ms for rebuilding the whole list. The rows keep their
    order, so every operator sums the same terms in the same order as with a rebuilt list.
    """
    n = offsets.size - 1
    end = offsets[1:].copy()
    h_start = np.zeros(n, np.int64)
    h_end = np.zeros(n, np.int64)
    buf = np.empty(0, j.dtype)
    for i in range(n):
        if seg_off[i + 1] == seg_off[i]:
            continue
        a, b, s_old = offsets[i], offsets[i + 1], split[i]
        if buf.size < b - a:
            buf = np.empty(b - a, j.dtype)
        w = a
        s_new = b
        nh = 0
        for q in range(a, b):
            if q == s_old:
                s_new = w
            k = j[q]
            if _pair_crosses(x, y, i, k, bx, by, seg_off, seg):
                if q < s_old and structure[k]:
                    buf[nh] = k
                    nh += 1
            else:
                j[w] = k  # w <= q: never overwrites a pair still to be read
                w += 1
        split[i] = min(s_new, w)
        end[i] = w
        h_start[i] = w
        for t in range(nh):
            j[w + t] = buf[t]
        h_end[i] = w + nh
    return end, h_start, h_end


def without_tip(bx, by, length):
    """The polyline (bx, by) shortened by ``length`` at its last point (the free end),
    for the crossing guard: a step that cuts the centre line within l0/2 of the free end
    goes round the tip, not through the baffle, since the particles resolve the tip's
    corner no better than that. Measured on Case 2 at l0 = 8 mm: a surface particle
    flowing over the bent baffle passed 0.04 mm below the tip point, 0.65 l0 from the
    nearest baffle particle, and stopped the run at t = 2.06 s. (With the cases'
    collision distance of 0.8 l0 no fluid particle can rest between the two top
    particles of the baffle, 0.5 l0 from each.) The last segment keeps at least its
    start point."""
    bx = np.array(bx, dtype=np.float64)
    by = np.array(by, dtype=np.float64)
    ex, ey = bx[-1] - bx[-2], by[-1] - by[-2]
    cut = min(length / np.hypot(ex, ey), 1.0)
    bx[-1] -= cut * ex
    by[-1] -= cut * ey
    return bx, by


@numba.njit(cache=True)
def count_crossings(x_old, y_old, x_new, y_new, moving, bx, by, radius):
    """Number of moving particles whose step crossed the barrier polyline, and the first."""
    m = bx.size - 1
    lo_x, hi_x = bx.min() - radius, bx.max() + radius
    lo_y, hi_y = by.min() - radius, by.max() + radius
    count = 0
    first = -1
    for i in range(x_old.size):
        if not (moving[i] and lo_x <= x_old[i] <= hi_x and lo_y <= y_old[i] <= hi_y):
            continue
        for s in range(m):
            if _distance_to_segment(x_old[i], y_old[i], bx[s], by[s], bx[s + 1], by[s + 1]) < radius:
                if crosses(x_old[i], y_old[i], x_new[i], y_new[i], bx[s], by[s], bx[s + 1],
                           by[s + 1]):
                    count += 1
                    if first < 0:
                        first = i
                    break
    return count, first
