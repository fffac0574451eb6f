"""Cell-linked neighbour search: one CSR neighbour list per step, reused by every operator.

Particles are binned into square cells of side h = r / CELLS_PER_RADIUS (r the largest
radius), so that all neighbours of a particle within r lie in the (2 CELLS_PER_RADIUS + 1)^2
cells around its own. The result is one CSR list at the large radius r (the Laplacian
radius) whose rows are *partitioned*: the neighbours within the small radius r_small
(number density, gradient, divergence, surface detection, collision) come first, the
others after. A small-radius operator walks ``j[offsets[i]:split[i]]``, a large-radius
one ``j[offsets[i]:offsets[i + 1]]``: one search serves both radii, and no small-radius
operator pays for the ~4x more neighbours of the large radius. Measured on the
15,000-particle tank (l0 = 2 mm, 2.1 l0 / 4.0 l0): 42.9 neighbours per fluid or wall row,
11.7 of them in the small part; number density over the small part 0.37 ms, over the
whole rows with the radius test 0.81 ms (2 threads). A second, separate list would cost
a second search (or a copy) for the same access pattern as the partition.

Only indices are stored. Every operator recomputes r_ij from the positions it is given
and tests r_ij < re itself, so the list stays correct for positions that moved after the
search as long as it was built with a skin (radii enlarged by twice the largest
displacement); with no skin it is exact at the positions of the search.

Ordering is deterministic: cells are filled by a stable counting sort (ascending
particle index within a cell), each row scans its cells in a fixed order, and rows are
written independently in parallel; the list does not depend on the thread count.

Cell size, measured (15,000-particle dam-break tank, l0 = 2 mm, r = 4 l0, best of 40):
h = r (3 x 3 cells) 5.0 ms on 1 thread / 3.3 ms on 2; h = r/2 (5 x 5 cells) 4.0 / 2.6 ms;
h = r/3 3.9 / 2.6 ms. CELLS_PER_RADIUS = 2.

References: Koshizuka S., Oka Y. (1996) Nucl. Sci. Eng. 123 (buckets for the neighbour
search); Allen M.P., Tildesley D.J. (2017) Computer Simulation of Liquids, 2nd ed.,
sec. 5.3 (cell lists, skin).
"""

from dataclasses import dataclass

import numba
import numpy as np

from mpsfem.fluid.settings import CELLS_PER_RADIUS, DUMMY, MAX_CELLS_PER_PARTICLE


@dataclass(frozen=True)
class Neighbours:
    """CSR neighbour list at radius ``r``, each row partitioned at ``r_small``.

    Row i is ``j[offsets[i]:offsets[i + 1]]`` (all neighbours with r_ij < r at the
    positions of the search); its first part ``j[offsets[i]:split[i]]`` holds those with
    r_ij < r_small. Rows of dummy particles are empty unless built with
    ``dummy_rows=True``. The particle itself is never in its row. ``order`` lists the
    particles cell by cell (row-major cells of side r / CELLS_PER_RADIUS, ascending index
    within a cell): a spatially coherent numbering, whatever the particle indices, for
    the PPE unknowns (``pressure.unknowns``) or for re-sorting the particle arrays.
    ``end``, when given, ends each row before ``offsets[i + 1]`` (a list cut in place by
    ``barrier.cut_pairs``: row i is then ``j[offsets[i]:end[i]]``).
    """

    offsets: np.ndarray
    split: np.ndarray
    j: np.ndarray
    r: float
    r_small: float
    order: np.ndarray = None
    end: np.ndarray = None

    @property
    def small(self):
        """(start, end, j) of the rows within ``r_small``: the argument triple of the
        small-radius operators."""
        return self.offsets[:-1], self.split, self.j

    @property
    def large(self):
        """(start, end, j) of the full rows within ``r``."""
        return self.offsets[:-1], self.row_end, self.j

    @property
    def row_end(self):
        """End of each full row: ``end``, or ``offsets[1:]`` for an uncut list."""
        return self.offsets[1:] if self.end is None else self.end

    @property
    def size(self):
        """Number of (i, j) pairs in the rows."""
        return int(np.sum(self.row_end - self.offsets[:-1]))


def build(x, y, kind, r, r_small=None, dummy_rows=False):
    """Build the neighbour list of particles at (x, y) for radii r >= r_small.

    Parameters
    ----------
    x, y : float64 arrays (N,)
        Positions.
    kind : int8 array (N,)
        Particle kind (settings.FLUID, WALL, DUMMY). Dummy particles appear as
        neighbours of every row but get no row of their own unless ``dummy_rows``.
    r : float
        Large radius (the Laplacian radius, plus any skin).
    r_small : float, optional
        Radius of the first part of each row (number density / gradient radius, plus any
        skin). Defaults to ``r``.
    dummy_rows : bool
        Also build the rows of dummy particles.

    Returns
    -------
    Neighbours
    """
    if r_small is None:
        r_small = r
    if not (0.0 < r_small <= r):
        raise ValueError(
            f"neighbour radii must satisfy 0 < r_small <= r, got r_small={r_small}, r={r}"
        )
    x = np.ascontiguousarray(x, dtype=np.float64)
    y = np.ascontiguousarray(y, dtype=np.float64)
    kind = np.ascontiguousarray(kind, dtype=np.int8)
    if not (x.shape == y.shape == kind.shape and x.ndim == 1):
        raise ValueError("x, y and kind must be 1D arrays of one length")
    if x.size and not (np.isfinite(x).all() and np.isfinite(y).all()):
        raise ValueError("neighbour search got a non-finite particle position")
    h = float(r) / CELLS_PER_RADIUS
    if x.size:
        nx = int((x.max() - x.min()) / h) + 1
        ny = int((y.max() - y.min()) / h) + 1
        if nx * ny > MAX_CELLS_PER_PARTICLE * x.size + 4096:
            raise ValueError(
                f"neighbour search over {nx} x {ny} cells of {h:g} for {x.size} particles: "
                f"the particles span x in [{x.min():g}, {x.max():g}], y in [{y.min():g}, {y.max():g}]; "
                "has a particle left the domain?"
            )
    offsets, split, j, order = _build(
        x, y, kind, float(r), float(r_small), CELLS_PER_RADIUS, bool(dummy_rows)
    )
    return Neighbours(
        offsets=offsets, split=split, j=j, r=float(r), r_small=float(r_small), order=order
    )


@numba.njit(cache=True)
def bin_cells(x, y, h):
    """Counting sort of particles into square cells of side h.

    Cell of particle i: c_i = iy nx + ix with ix = floor((x_i - x_min) / h),
    iy = floor((y_i - y_min) / h). Returns (nx, ny, cell, start, order): the particles of
    cell c are ``order[start[c]:start[c + 1]]``, in ascending index (stable sort).
    """
    n = x.size
    if n == 0:
        return 1, 1, np.zeros(0, np.int64), np.zeros(2, np.int64), np.zeros(0, np.int32)
    xmin = x.min()
    ymin = y.min()
    nx = int((x.max() - xmin) / h) + 1
    ny = int((y.max() - ymin) / h) + 1
    cell = np.empty(n, np.int64)
    start = np.zeros(nx * ny + 1, np.int64)
    for i in range(n):
        ix = min(int((x[i] - xmin) / h), nx - 1)
        iy = min(int((y[i] - ymin) / h), ny - 1)
        c = iy * nx + ix
        cell[i] = c
        start[c + 1] += 1
    for c in range(nx * ny):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    order = np.empty(n, np.int32)
    for i in range(n):
        c = cell[i]
        order[fill[c]] = i
        fill[c] += 1
    return nx, ny, cell, start, order


@numba.njit(parallel=True, cache=True)
def _build(x, y, kind, r, r_small, reach, dummy_rows):
    """Rows of all particles in one distance pass: candidates of row i (the particles of
    the (2 reach + 1)^2 cells of side r / reach around i's cell) are counted first
    (no distances), the pass writes the small-radius hits forward and the others
    backward into i's candidate slot, and a parallel copy compacts the slots."""
    n = x.size
    nx, ny, cell, start, order = bin_cells(x, y, r / reach)
    r2 = r * r
    rs2 = r_small * r_small
    slot = np.zeros(n + 1, np.int64)
    for i in numba.prange(n):
        if kind[i] == DUMMY and not dummy_rows:
            continue
        ix = cell[i] % nx
        iy = cell[i] // nx
        s = 0
        for cy in range(max(iy - reach, 0), min(iy + reach + 1, ny)):
            s += start[cy * nx + min(ix + reach + 1, nx)] - start[cy * nx + max(ix - reach, 0)]
        slot[i + 1] = s
    for i in range(n):
        slot[i + 1] += slot[i]
    buf = np.empty(slot[n], np.int32)
    count = np.zeros(n, np.int64)
    count_small = np.zeros(n, np.int64)
    for i in numba.prange(n):
        if slot[i + 1] == slot[i]:
            continue
        ix = cell[i] % nx
        iy = cell[i] // nx
        xi = x[i]
        yi = y[i]
        a = slot[i]
        b = slot[i + 1]
        for cy in range(max(iy - reach, 0), min(iy + reach + 1, ny)):
            # the cells cy * nx + cx for the cx in reach are contiguous in ``order``
            for q in range(
                start[cy * nx + max(ix - reach, 0)], start[cy * nx + min(ix + reach + 1, nx)]
            ):
                k = order[q]
                dx = x[k] - xi
                dy = y[k] - yi
                d2 = dx * dx + dy * dy
                if d2 < r2 and k != i:
                    if d2 < rs2:
                        buf[a] = k
                        a += 1
                    else:
                        b -= 1
                        buf[b] = k
        count_small[i] = a - slot[i]
        count[i] = count_small[i] + slot[i + 1] - b
    offsets = np.zeros(n + 1, np.int64)
    for i in range(n):
        offsets[i + 1] = offsets[i] + count[i]
    split = offsets[:-1] + count_small
    j = np.empty(offsets[n], np.int32)
    for i in numba.prange(n):
        a = slot[i]
        o = offsets[i]
        for t in range(count_small[i]):
            j[o + t] = buf[a + t]
        o = split[i]
        e = slot[i + 1] - 1
        for t in range(count[i] - count_small[i]):
            j[o + t] = buf[e - t]  # back in scan order
    return offsets, split, j, order
