r"""Particles for walls (polylines: a wall layer plus dummy layers) and fluid blocks, 2D.

Convention: every particle is the centre of a square cell of side :math:`l_0`, and the
geometry a scene gives (a wall polyline, a block's sides) is the boundary of those cells.

- A fluid block :math:`[x_{min}, x_{max}] \times [y_{min}, y_{max}]` holds particles at
  :math:`x_{min} + (i + 1/2) l_0`, :math:`y_{min} + (j + 1/2) l_0`: the cell centres of an
  :math:`l_0` grid that covers the block exactly.
- A wall polyline is the *physical* wall surface. Its wall layer (kind ``WALL``,
  ``layer`` 0) lies at :math:`l_0/2` outside it, dummy layer :math:`k = 1 \ldots n_d`
  (kind ``DUMMY``) at :math:`(k + 1/2) l_0` outside it. A block touching a wall thus has
  its first fluid layer :math:`l_0/2` inside and the wall layer :math:`l_0/2` outside:
  spacing :math:`l_0` across the wall, which sits midway, as in the picture of the
  particles' volumes.
- Layers are mitred offsets of the polyline (each segment moved by the layer's distance
  along its outward normal, consecutive offsets joined at their intersection), so an
  axis-aligned box on the lattice yields exactly the lattice ring around it.
- Along an offset segment the particles are equally spaced at :math:`s` as close to
  :math:`l_0` as the segment allows. A joint between two segments carries a particle (the
  corner cell's centre); the free end of an open polyline is a cell *edge*, so the last
  particle sits :math:`s/2` before it (a floor from 0 to :math:`L` gets particles at
  :math:`(i + 1/2) s`, in the columns of a fluid block above it). With :math:`q = L/s`
  spacings, :math:`q` is a whole number when both ends are joints or both are free, and
  a whole number plus 1/2 when one end is free; the nearest such :math:`q` to
  :math:`L/l_0` is taken. The spacing must lie within ``1 +- SPACING_TOLERANCE`` of
  :math:`l_0`, unless the segment is too short for even the smallest :math:`q` (one
  interval, or half of one next to a free end): then :math:`s < l_0`.
- Corners are convex or concave as seen from the outside (the wall material): a tank's
  corners are convex (270 degrees of material; the mitres fill the corner of the ring),
  the top of a step is concave (90 degrees of material; the offset segments overlap and
  are cut back at their intersection). Concave corners may leave particles too close: a
  particle closer than ``MIN_DISTANCE`` :math:`l_0` to one already placed (earlier in its
  layer, or in a lower layer) is dropped, so the wall layer is kept whole.
- Limitations: a segment between two concave corners must be longer than twice the
  deepest layer's offset (a rib of wall thinner than :math:`(2 n_d + 1) l_0` is an
  error, since its mitred layers would fold over; that needs polygon clipping); sharp
  convex corners get mitre spikes of length :math:`d / \sin(\alpha/2)`, with
  :math:`\alpha` the corner's angle on the inside (no mitre limit);
  a closed polyline must not cross itself and always encloses the fluid (a tank), never
  an obstacle with fluid around it.
"""

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from .checks import positive
from .constants import DUMMY, WALL

BLOCK_RTOL = 1e-9
"""Relative tolerance for a block side to count as a whole number of spacings l0."""
SPACING_TOLERANCE = 0.05
"""Wall particles along a segment lie within (1 +- this) l0 of each other."""
MIN_DISTANCE = 0.5
"""Particles closer than this many l0 are near-duplicates; the same 0.5 l0 as the
collision distance of :mod:`mpsfem.constants`: such a pair would collide at once."""
FACE_CLEARANCE = 0.25
"""A fluid particle whose centre lies closer than this many l0 to a thin structure's face
(or inside it) is dropped when the fluid is laid (:mod:`mpsfem.fluid.particles`). At rest
beside a wall a fluid centre stands l0/2 from the face, l0 from the face's wall layer;
the lattice of a block drawn across the structure puts it anywhere from 0 to l0 from the
face. Kept at 0, it starts half a spacing from the wall layer: measured on still water at
l0 = 4 mm beside a 4 mm baffle (tests/scenes/still_floor.toml), the first step threw a
particle at 2.9 m/s and the Courant guard stopped the run. Dropped below l0/4, a centre
starts at least 3/4 l0 from the wall layer; the fluid's volume then differs from the
geometry's by at most 3/4 of a cell column at each face (1/2 where the centres kept
are those outside the face)."""


@dataclass(frozen=True, eq=False)
class WallParticles:
    """Wall and dummy particles of one polyline: positions, kind (``WALL`` or ``DUMMY`` of
    :mod:`mpsfem.constants`, int8) and layer (0 = wall, k = k-th dummy layer).
    Ordered by layer, then along the polyline."""

    x: np.ndarray
    y: np.ndarray
    kind: np.ndarray
    layer: np.ndarray


# ---------------------------------------------------------------------------- validation
def _points(points) -> np.ndarray:
    """The vertices as an (m, 2) float array of finite values."""
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2 or p.shape[0] < 2:
        raise ValueError(f"points must be a sequence of at least two (x, y) pairs, "
                         f"got shape {p.shape}")
    if not np.all(np.isfinite(p)):
        raise ValueError(f"points must be finite, got {p.tolist()!r}")
    return p


def _whole_spacings(name, length, l0) -> int:
    """The number of spacings l0 in ``length``, which must be whole to ``BLOCK_RTOL``."""
    if not (np.isfinite(length) and length > 0.0):
        raise ValueError(f"block {name} must be finite and > 0, got {length!r}")
    count = length / l0
    n = round(count)
    if n == 0 or abs(count - n) > BLOCK_RTOL * count:
        nearest = [f"{k * l0:g}" for k in (np.floor(count), np.ceil(count)) if k > 0]
        raise ValueError(f"block {name} {length:g} is {count:g} l0; not a whole number of "
                         f"spacings (nearest: {' or '.join(nearest)})")
    return n


# --------------------------------------------------------------------------------- blocks
def fluid_block(xmin, ymin, xmax, ymax, l0) -> tuple[np.ndarray, np.ndarray]:
    r"""Fluid particles filling a block: :math:`x = x_{min} + (i + 1/2) l_0`,
    :math:`y = y_{min} + (j + 1/2) l_0`, row by row from the bottom (x fastest).

    Both sides must be whole multiples of l0 (else the block's edges would not be cell
    edges and its volume would be wrong); the error gives the nearest fitting lengths.
    """
    l0 = positive("l0", l0)
    nx = _whole_spacings("width", xmax - xmin, l0)
    ny = _whole_spacings("height", ymax - ymin, l0)
    x, y = np.meshgrid(xmin + (np.arange(nx) + 0.5) * l0, ymin + (np.arange(ny) + 0.5) * l0)
    return x.ravel(), y.ravel()


# ---------------------------------------------------------------------------------- walls
def _signed_area(p) -> float:
    r"""Shoelace area :math:`A = \frac12 \sum_i (x_i y_{i+1} - x_{i+1} y_i)` of the closed
    polygon; > 0 for counter-clockwise vertices."""
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _segments(p, closed) -> tuple[np.ndarray, np.ndarray]:
    """Start and end points of the segments (the closing one included when closed);
    rejects coincident consecutive points."""
    a = p if closed else p[:-1]
    b = np.roll(p, -1, axis=0) if closed else p[1:]
    scale = max(float(np.ptp(p, axis=0).max()), 1.0)
    for j in np.flatnonzero(np.hypot(*(b - a).T) <= 1e-12 * scale):
        k = (j + 1) % len(p)
        raise ValueError(f"points[{j}] and points[{k}] coincide at {tuple(p[j].tolist())}: a segment "
                         "has zero length" + (" (a closed polyline must not repeat its first "
                                              "point at the end)" if k == 0 else ""))
    return a, b


def _outward_normals(p, a, b, closed, outside) -> np.ndarray:
    """Unit normals of the segments pointing to the outside: right of the direction of
    travel is :math:`(t_y, -t_x)`, left is :math:`(-t_y, t_x)`. A closed polyline's
    outside is away from the area it encloses (right of travel when counter-clockwise)."""
    if closed:
        if outside is not None:
            raise ValueError(f"outside must be None for a closed polyline (its outside is "
                             f"away from the enclosed area), got {outside!r}")
        area = _signed_area(p)
        if area == 0.0:
            raise ValueError("points of a closed polyline enclose no area")
        outside = "right" if area > 0.0 else "left"
    elif outside not in ("left", "right"):
        raise ValueError(f"outside must be 'left' or 'right' of the direction of travel for "
                         f"an open polyline, got {outside!r}")
    t = (b - a) / np.hypot(*(b - a).T)[:, None]
    sign = 1.0 if outside == "right" else -1.0
    return sign * np.column_stack([t[:, 1], -t[:, 0]])


def _mitre(v, n_in, n_out, d, where) -> np.ndarray:
    r"""Intersection of the two offset lines at vertex v:
    :math:`v + d (n_1 + n_2) / (1 + n_1 \cdot n_2)` (both lines at distance d from v)."""
    c = 1.0 + float(n_in @ n_out)
    if c <= 1e-12:
        raise ValueError(f"the polyline turns back on itself at {where}: the offset "
                         "layers have no corner there")
    return v + d * (n_in + n_out) / c


def _offset(p, normals, closed, d) -> np.ndarray:
    """Vertices of the polyline offset by d to the outside with mitred joins; the free
    ends of an open polyline move straight along their segment's normal."""
    m = len(p)
    if closed:
        return np.array([_mitre(p[i], normals[i - 1], normals[i], d, f"points[{i}]")
                         for i in range(m)])
    inner = [_mitre(p[i], normals[i - 1], normals[i], d, f"points[{i}]")
             for i in range(1, m - 1)]
    return np.array([p[0] + d * normals[0], *inner, p[-1] + d * normals[-1]])


def _sample(a, b, free_start, free_end, l0, where) -> np.ndarray:
    r"""Particles on the offset segment a -> b: q = L/s spacings, q whole for two joints or
    two free ends, whole + 1/2 for one free end, nearest to L/l0; a joint carries a
    particle, a free end is a cell edge (first particle at s/2). The end joint is left to
    the next segment. Count: :math:`q + (\mathrm{free\_end} - \mathrm{free\_start})/2`."""
    length = float(np.hypot(*(b - a)))
    half = 0.5 * (free_start != free_end)
    q_min = 1.0 - half
    q = max(q_min, round(length / l0 - half) + half)
    s = length / q
    if length >= q_min * l0 and abs(s / l0 - 1.0) > SPACING_TOLERANCE:
        raise ValueError(f"{where} has length {length / l0:g} l0 and cannot be sampled at a "
                         f"spacing within [{1 - SPACING_TOLERANCE:g}, {1 + SPACING_TOLERANCE:g}] l0 "
                         f"(nearest: {q:g} "
                         f"spacings of {s / l0:.4g} l0)")
    count = round(q + 0.5 * (free_end - free_start))
    fractions = (np.arange(count) + 0.5 * free_start) / q
    return a + fractions[:, None] * (b - a)


def _layer(p, a, b, normals, closed, d, l0, k) -> np.ndarray:
    """Particles of one layer at distance d outside: the offset polyline, sampled segment
    by segment. A segment whose offset turns back (concave corners at both ends, closer
    than the offset) is an error: the layer would fold over itself."""
    v = _offset(p, normals, closed, d)
    ends = np.roll(v, -1, axis=0) if closed else v[1:]
    starts = v if closed else v[:-1]
    n = len(starts)
    parts = []
    for j in range(n):
        where = (f"layer {k} ({d / l0:g} l0 outside) of the segment points[{j}] -> "
                 f"points[{(j + 1) % len(p)}]")
        if float((ends[j] - starts[j]) @ (b[j] - a[j])) <= 0.0:
            raise ValueError(f"{where} turns back: the segment is too short for its concave "
                             "corners at this distance; lengthen it or use fewer dummy layers")
        free_start = not closed and j == 0
        free_end = not closed and j == n - 1
        parts.append(_sample(starts[j], ends[j], free_start, free_end, l0, where))
    return np.concatenate(parts)


def _first_of_close_pairs(xy, min_distance) -> np.ndarray:
    """Mask keeping each particle unless it lies closer than min_distance to a kept one
    earlier in the order (greedy, in order: earlier particles win)."""
    pairs = cKDTree(xy).query_pairs(min_distance, output_type="ndarray")
    distance = np.hypot(*(xy[pairs[:, 0]] - xy[pairs[:, 1]]).T)
    pairs = pairs[distance < min_distance]
    keep = np.ones(len(xy), dtype=bool)
    for i, j in pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]:
        if keep[i]:
            keep[j] = False
    return keep


def wall_particles(points, l0, n_dummy, closed, outside=None) -> WallParticles:
    """Wall layer at l0/2 and ``n_dummy`` dummy layers at (k + 1/2) l0 outside the polyline.

    ``points``: the (x, y) vertices of the physical wall surface; ``closed``: join the last
    to the first (do not repeat the first point). ``outside``: ``None`` for a closed
    polyline (outside is away from the enclosed area, whatever the orientation), ``"left"``
    or ``"right"`` of the direction of travel for an open one. See the module docstring
    for the mitred offsets, the sampling along segments and the removal of near-duplicates
    at concave corners.
    """
    p = _points(points)
    l0 = positive("l0", l0)
    if isinstance(n_dummy, bool) or not isinstance(n_dummy, (int, np.integer)) or n_dummy < 0:
        raise ValueError(f"n_dummy must be an integer >= 0, got {n_dummy!r}")
    if closed and len(p) < 3:
        raise ValueError(f"points of a closed polyline must be at least 3, got {len(p)}")
    a, b = _segments(p, closed)
    normals = _outward_normals(p, a, b, closed, outside)
    layers = [_layer(p, a, b, normals, closed, (k + 0.5) * l0, l0, k)
              for k in range(n_dummy + 1)]
    xy = np.concatenate(layers)
    layer = np.repeat(np.arange(n_dummy + 1), [len(part) for part in layers])
    keep = _first_of_close_pairs(xy, MIN_DISTANCE * l0)
    layer = layer[keep]
    kind = np.where(layer == 0, WALL, DUMMY).astype(np.int8)
    return WallParticles(x=xy[keep, 0], y=xy[keep, 1], kind=kind, layer=layer)


def n_dummy_layers(l0, re_max) -> int:
    r"""Dummy layers that give a wall particle a full kernel support behind it.

    The wall layer lies at :math:`l_0/2` outside the surface, dummy layer k at
    :math:`(k + 1/2) l_0`: layer k is :math:`k l_0` behind a wall particle. A neighbour
    contributes for :math:`r < r_e` (the kernel vanishes at :math:`r_e`), so the layers
    needed are those with :math:`k l_0 < r_e`:
    :math:`n_d = \lceil r_e / l_0 \rceil - 1` (2 for 2.1 l0, 3 for 4.0 l0). The wall
    layer is the one to cover: it carries pressure and needs the full number density;
    a fluid particle, l0 further in, needs less.
    """
    l0 = positive("l0", l0)
    re_max = positive("re_max", re_max)
    # BLOCK_RTOL: re_max / l0 = 4.0 may come out as 4.000000000000001
    return max(int(np.ceil(re_max / l0 - BLOCK_RTOL)) - 1, 0)


def remove_overlaps(fluid_xy, wall_xy, l0) -> np.ndarray:
    """Mask of the fluid particles to keep: those at least ``MIN_DISTANCE`` l0 from every
    wall and dummy particle (a block that crosses a wall or a baffle loses the particles
    inside it). ``fluid_xy`` and ``wall_xy`` are pairs (x, y) of 1-D arrays."""
    l0 = positive("l0", l0)
    fluid = np.column_stack([np.asarray(c, dtype=float) for c in fluid_xy])
    wall = np.column_stack([np.asarray(c, dtype=float) for c in wall_xy])
    if len(wall) == 0:
        return np.ones(len(fluid), dtype=bool)
    distance, _ = cKDTree(wall).query(fluid)
    return distance >= MIN_DISTANCE * l0


def inside_polygon(points, x, y) -> np.ndarray:
    r"""Even-odd test: True where (x, y) lies inside the polygon ``points`` (closed by
    joining the last vertex to the first). A horizontal ray from the point to
    :math:`+\infty` crosses the edges an odd number of times exactly when it is inside.
    Points on an edge may fall either way; fewer than three vertices enclose nothing."""
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2:
        raise ValueError(f"points must be a sequence of (x, y) pairs, got shape {p.shape}")
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    inside = np.zeros(np.broadcast(x, y).shape, dtype=bool)
    for (xi, yi), (xj, yj) in zip(p, np.roll(p, -1, axis=0)):
        crosses = (yi > y) != (yj > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            x_cross = xi + (y - yi) * (xj - xi) / (yj - yi)
        inside ^= crosses & (x < x_cross)
    return inside
