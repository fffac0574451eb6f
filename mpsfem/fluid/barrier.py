r"""Thin structures in the fluid: the two faces of a baffle, each seen from its own side.

A baffle of thickness :math:`t` (any :math:`t > 0`, also :math:`t < l_0`) gives the
fluid two walls, one per face, each drawn as the walls of :mod:`mpsfem.geometry` are: a
wall layer :math:`l_0/2` inside the face and dummy layers :math:`l_0` apart behind it,
enough to fill the Laplacian's support (:mod:`mpsfem.coupling`, ``baffle_particles``:
offsets :math:`d = \pm(t/2 - l_0/2 - k l_0)` from the centre line). This is the wall and
dummy particle boundary of Koshizuka & Oka (1996, Nucl. Sci. Eng. 123, 421), applied per
face: the particles of face + are seen by the fluid on the + side of the centre line
only, those of face - by the fluid on the - side only. The two sets overlap in space
when :math:`t` is less than the depth of a face's layers, and they never see each other.
Each face then gives the fluid on its side the full number density of a plane wall at
the face's true position, whatever :math:`t/l_0`, and its wall layer carries the pressure
of that side (the face pressure). The explicitly represented polygon wall of Mitsume,
Yoshimura, Murotani & Yamada (2015, Comput. Part. Mech. 2, 73) would serve the explicit
MPS; the semi-implicit solver here takes the wall's pressure from the PPE rows of its
wall particles, so the per-face particle wall keeps one boundary model for tank walls
and baffle faces alike.

Visibility of a neighbour pair (i, j), rebuilt at every neighbour search
(:func:`cut_pairs`):

* a pair with a particle of one side (``side`` = +1 / -1: a face's particle, or a tank
  wall particle laid once per side near the faces, :mod:`mpsfem.fluid.particles`): kept
  when both are on the same side; any other particle's side is the sign of its signed
  distance to the deformed centre line (:func:`centre_line_sides`; + on the left of the
  polyline, the side of the beam's normal);
* a fluid-fluid pair: cut when its segment crosses the centre line (orientation test
  with cross products, :func:`crosses`), so the two sides exchange no pressure through
  the baffle;
* any other pair (fluid or wall particles with the tank's walls away from the baffle):
  kept, a wall for both sides.

At a clamp, where the baffle runs into a wall, each side thus sees its face and its own
copy of the wall, whole: the corner has the number density of a filled corner, and the
two faces' layers, which overlap where t is below their depth, never meet in one
particle's support.

The side of a particle is the sign of the cross product with the segment nearest to it;
beyond an end of the polyline (past a free tip) it is the side of the extended end
segment. The centre line is the polyline through the beam's nodes (the chord of each
element; the Hermite curve departs from it by :math:`\kappa l_e^2/8`), where the baffle's
particles are at each fluid step: between two structure steps the particles move on at
their velocities, and the nodes of the line with them (``mpsfem.coupled.Baffle.polyline``).

The guard (:func:`count_crossings`, :func:`inside_band`): no fluid particle may cross a
face. A step :math:`r^n \to r^{n+1}` that crosses the centre line, or a fluid particle
whose centre lies in the baffle's band :math:`|d| < t/2`, stops the run. The last
:math:`l_0/2` before a free end do not count (:func:`without_tip`).
"""

import math

import numba
import numpy as np

from .operators import w
from .settings import FLUID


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
def _parameter(px, py, ax, ay, bx, by):
    """Parameter of the projection of P on the line AB (0 at A, 1 at B), unclamped."""
    dx, dy = bx - ax, by - ay
    length2 = dx * dx + dy * dy
    return 0.0 if length2 == 0.0 else ((px - ax) * dx + (py - ay) * dy) / length2


@numba.njit(cache=True, inline="always")
def _distance_to_segment(px, py, ax, ay, bx, by):
    s = min(1.0, max(0.0, _parameter(px, py, ax, ay, bx, by)))
    ex, ey = px - ax - s * (bx - ax), py - ay - s * (by - ay)
    return math.sqrt(ex * ex + ey * ey)


@numba.njit(cache=True, inline="always")
def _near(px, py, ax, ay, bx, by, lo_x, hi_x, lo_y, hi_y, radius):
    """P lies in the segment's box grown by ``radius`` and within ``radius`` of AB."""
    return (lo_x <= px <= hi_x and lo_y <= py <= hi_y
            and _distance_to_segment(px, py, ax, ay, bx, by) < radius)


@numba.njit(cache=True)
def near_segments(x, y, bx, by, radius):
    """CSR (offsets, segments) of the barrier segments within ``radius`` of each particle.

    The barrier is the polyline (bx[s], by[s]) -> (bx[s+1], by[s+1]). A particle outside
    a segment's bounding box grown by ``radius`` is not near it: that test comes before
    the distance.
    """
    n = x.size
    m = bx.size - 1
    lo_x, hi_x = np.empty(m), np.empty(m)
    lo_y, hi_y = np.empty(m), np.empty(m)
    for s in range(m):
        lo_x[s], hi_x[s] = min(bx[s], bx[s + 1]) - radius, max(bx[s], bx[s + 1]) + radius
        lo_y[s], hi_y[s] = min(by[s], by[s + 1]) - radius, max(by[s], by[s + 1]) + radius
    box_x0, box_x1, box_y0, box_y1 = lo_x.min(), hi_x.max(), lo_y.min(), hi_y.max()
    count = np.zeros(n + 1, np.int64)
    for i in range(n):
        if box_x0 <= x[i] <= box_x1 and box_y0 <= y[i] <= box_y1:
            for s in range(m):
                if _near(x[i], y[i], bx[s], by[s], bx[s + 1], by[s + 1], lo_x[s], hi_x[s],
                         lo_y[s], hi_y[s], radius):
                    count[i + 1] += 1
    offsets = np.cumsum(count)
    segments = np.empty(offsets[-1], np.int64)
    fill = offsets[:-1].copy()
    for i in range(n):
        if offsets[i + 1] > offsets[i]:
            for s in range(m):
                if _near(x[i], y[i], bx[s], by[s], bx[s + 1], by[s + 1], lo_x[s], hi_x[s],
                         lo_y[s], hi_y[s], radius):
                    segments[fill[i]] = s
                    fill[i] += 1
    return offsets, segments


@numba.njit(cache=True)
def centre_line_sides(x, y, bx, by, seg_off, seg):
    r"""Signed distance to the polyline, its side and whether the nearest point is an end.

    For each particle with segments near it (``seg_off``, ``seg`` of
    :func:`near_segments`): the nearest of those segments, the distance :math:`|d|` to it,
    the sign of :math:`(B - A)\times(P - A)` (+1 on the left of the polyline, -1 on the
    right), and ``beyond``: the nearest point is the polyline's first or last vertex,
    outside its ends (there the sign is that of the extended end segment). Particles
    without a near segment get side 0, distance ``inf``.
    """
    n = x.size
    last = bx.size - 2
    side = np.zeros(n, np.int8)
    d = np.full(n, np.inf)
    beyond = np.zeros(n, np.bool_)
    for i in range(n):
        best = np.inf
        for t in range(seg_off[i], seg_off[i + 1]):
            s = seg[t]
            dist = _distance_to_segment(x[i], y[i], bx[s], by[s], bx[s + 1], by[s + 1])
            if dist < best:
                best = dist
                c = _cross(bx[s], by[s], bx[s + 1], by[s + 1], x[i], y[i])
                side[i] = 1 if c >= 0.0 else -1
                u = _parameter(x[i], y[i], bx[s], by[s], bx[s + 1], by[s + 1])
                beyond[i] = (s == last and u > 1.0) or (s == 0 and u < 0.0)
        d[i] = best
    return side, d, beyond


@numba.njit(cache=True)
def _pair_crosses(x, y, i, k, bx, by, seg_off, seg):
    """The pair (i, k) crosses one of the segments near i: its ends lie strictly on either
    side of the segment's line and the segment's ends not strictly on one side of the
    pair's (a pair through a vertex of the centre line crosses it; the proper crossing of
    :func:`crosses` would let it through both segments that meet there). The ends are
    taken lower index first, so that rows i and k decide the pair with the same floating
    point operations and the list stays symmetric. A segment whose bounding box misses
    the pair's cannot cross it: that test (four comparisons) rejects most segments
    before the orientations."""
    lo, hi = min(i, k), max(i, k)
    px, py, qx, qy = x[lo], y[lo], x[hi], y[hi]
    lo_x, hi_x = min(px, qx), max(px, qx)
    lo_y, hi_y = min(py, qy), max(py, qy)
    for t in range(seg_off[i], seg_off[i + 1]):
        s = seg[t]
        ax, ay, ex, ey = bx[s], by[s], bx[s + 1], by[s + 1]
        if (max(ax, ex) < lo_x or min(ax, ex) > hi_x or max(ay, ey) < lo_y
                or min(ay, ey) > hi_y):
            continue
        if (_cross(ax, ay, ex, ey, px, py) * _cross(ax, ay, ex, ey, qx, qy) < 0.0
                and _cross(px, py, qx, qy, ax, ay) * _cross(px, py, qx, qy, ex, ey) <= 0.0):
            return True
    return False


@numba.njit(cache=True)
def cut_pairs(x, y, kind, offsets, split, j, bx, by, seg_off, seg, side, d, sided):
    """Remove the invisible pairs from a partitioned CSR list, in place.

    The pair rule of the module docstring: a pair with a particle of one side
    (``sided``) is kept when both are on the same side, a fluid pair when it does not
    cross the centre line, any other pair always. A segment that crosses the centre line
    has a point on it, so both its ends lie within its length of the line: a fluid pair
    with an end farther (``d``, the distance to the line) is kept without the crossing
    test (:func:`_pair_crosses`, the only call in the loop: a helper taking the arrays
    for every pair costs more than the rule itself).

    ``side`` is every particle's side (that of ``sided`` particles their own, that of the
    others from :func:`centre_line_sides`), ``d`` its distance to the centre line
    (``inf`` where none was near). Only the rows with a barrier segment near
    them (``seg_off``, taken at a radius that reaches every sided particle's neighbours)
    are touched: their visible pairs are
    moved to the front of the row in their order, small-radius part first, and
    ``split[i]`` is moved to the end of that part. Returns ``end``: row i's visible pairs
    are ``j[offsets[i]:end[i]]``. The rows keep their order, so every operator sums the
    same terms in the same order as it would over a list built without those pairs.
    """
    n = offsets.size - 1
    end = offsets[1:].copy()
    for i in range(n):
        if seg_off[i + 1] == seg_off[i]:
            continue
        a, b, s_old = offsets[i], offsets[i + 1], split[i]
        w = a
        s_new = b
        for q in range(a, b):
            if q == s_old:
                s_new = w
            k = j[q]
            if sided[i] or sided[k]:
                keep = side[i] != 0 and side[i] == side[k]
            elif kind[i] == FLUID and kind[k] == FLUID:
                dx, dy = x[k] - x[i], y[k] - y[i]
                r2 = dx * dx + dy * dy
                keep = (d[i] * d[i] > r2 or d[k] * d[k] > r2
                        or not _pair_crosses(x, y, i, k, bx, by, seg_off, seg))
            else:
                keep = True
            if keep:
                j[w] = k  # w <= q: never overwrites a pair still to be read
                w += 1
        split[i] = min(s_new, w)
        end[i] = w
    return end


@numba.njit(cache=True)
def beyond_tip_density(x, y, side, fx, fy, fside, re):
    r"""Number density that fluid beyond a free tip adds to face particles of the other
    side: for each face particle i (``x``, ``y``, ``side``),
    :math:`\sum_k w(|\mathbf r_i - \mathbf r_k|)` over the fluid particles k beyond the
    tip (``fx``, ``fy``, their side ``fside`` of the extended centre line) with
    :math:`s_k \ne s_i`, kernel :func:`mpsfem.fluid.operators.w` at radius ``re``.

    A face particle at the tip station sees only its own side's fluid (the pair rule of the
    module docstring), but its support reaches past the tip, where the fluid on the other
    side of the extended centre line lies against the same end of the baffle. Left out,
    that fluid makes the station's number density fall by about a quarter, the particle
    counts as free surface (p = 0), and the fluid of its side creeps round the tip into
    the corner it leaves unguarded. The free-surface test of those particles counts it
    (FluidSolver._surface); every other use of the number density keeps the pair rule.
    """
    out = np.zeros(x.size)
    for a in range(x.size):
        for b in range(fx.size):
            if fside[b] != side[a]:
                out[a] += w(math.hypot(x[a] - fx[b], y[a] - fy[b]), re)
    return out


def without_tip(bx, by, length):
    """The polyline (bx, by) shortened by ``length`` at its last point (the free end),
    for the crossing guard: a step that cuts the centre line within l0/2 of the free end
    goes round the tip, not through the baffle, since the particles resolve the tip's
    corner no better than that (the last station of a face lies l0/2 before the tip).
    The last segment keeps at least its start point."""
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


def inside_band(x, y, bx, by, half_thickness):
    r"""Mask of the points whose centre lies in the band :math:`|d| < t/2` along the
    polyline (not beyond its ends): inside the baffle's solid section."""
    x = np.ascontiguousarray(x, dtype=np.float64)
    y = np.ascontiguousarray(y, dtype=np.float64)
    seg_off, seg = near_segments(x, y, bx, by, half_thickness)
    _, d, beyond = centre_line_sides(x, y, bx, by, seg_off, seg)
    return (d < half_thickness) & ~beyond
