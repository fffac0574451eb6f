r"""Assembly of the pressure Poisson equation (PPE) of the semi-implicit MPS step: mixed
source term, numbering of the unknowns, CSR matrix in numba, right-hand side, scatter.

The PPE of particle i (fluid or wall, not on the free surface) is

.. math:: \langle \nabla^2 p^{n+1} \rangle_i - \frac{\alpha \rho}{\Delta t^2} p^{n+1}_i
          = (1-\gamma)\frac{\rho}{\Delta t}\langle\nabla\cdot\mathbf u^*\rangle_i
            - \gamma \frac{\rho}{\Delta t^2}\frac{n^*_i - n^0}{n^0}

with the Laplacian model of Koshizuka & Oka (1996), the mixed source term of Tanaka &
Masunaga (2010) in the weighted form of the MLParticle-SJTU papers (Zhang & Wan;
gamma = settings.GAMMA_MIXED_SOURCE = 0.01), and the optional compressibility term of
Ikeda et al. (2001) (alpha = settings.COMPRESSIBILITY, off by default). Free-surface
particles take the Dirichlet condition p = 0: they have no row and no column, their
neighbours keep their weight on the diagonal. Dummy particles have no pressure and are
left out entirely (rows, columns and diagonal), as in Koshizuka & Oka (1996).

The system is assembled with the sign flipped, A p = b with A = -(Laplacian) (+ the
compressibility diagonal) and b = -source, so that

.. math:: a_{ii} = c \sum_{j \ne i,\ j\ \mathrm{not\ dummy}} w_{ij} + \frac{\alpha\rho}{\Delta t^2},
          \qquad a_{ij} = -c\, w_{ij}, \qquad c = \frac{2d}{n^0\lambda}.

**A is symmetric**: w_ij = w(|r_ij|) depends on the distance only, the distance of a pair
is computed to the same bits from either side, and c (n0, lambda) is one constant for
all particles, so a_ij = -c w_ij = a_ji. A is weakly diagonally dominant with
non-positive off-diagonals (an M-matrix), strictly dominant in rows next to a surface
particle; it is positive definite when every connected region of unknowns touches the
free surface (or the compressibility term is on).
"""

import numba
import numpy as np

from mpsfem.fluid.operators import w
from mpsfem.fluid.pressure.sparse import CSR
from mpsfem.fluid.settings import (AMG_CELL, AMG_NEAR, COMPRESSIBILITY, DIM, DUMMY,
                                   GAMMA_MIXED_SOURCE)


def mixed_source(div, n, n0, rho, dt, gamma=GAMMA_MIXED_SOURCE):
    r"""Mixed source term of the PPE (Tanaka & Masunaga 2010; MLParticle-SJTU, Zhang & Wan)

    .. math:: s_i = (1-\gamma)\frac{\rho}{\Delta t}\langle\nabla\cdot\mathbf u^*\rangle_i
              - \gamma\frac{\rho}{\Delta t^2}\frac{n^*_i - n^0}{n^0}

    ``div`` is the divergence of the intermediate velocity u*, ``n`` the number density
    n* at the intermediate positions (both at the small radius, n0 of that radius).
    gamma = 0 gives the divergence-free source, gamma = 1 the original number-density
    source of Koshizuka & Oka (1996). Tanaka & Masunaga write the divergence term with
    weight 1 instead of (1 - gamma): at gamma = 0.01 the two differ by 1 %.
    """
    if not (0.0 <= gamma <= 1.0):
        raise ValueError(f"gamma of the mixed source must lie in [0, 1], got {gamma}")
    div = np.asarray(div, dtype=np.float64)
    n = np.asarray(n, dtype=np.float64)
    return (1.0 - gamma) * rho / dt * div - gamma * rho / dt**2 * (n - n0) / n0


def compressibility_diagonal(rho, dt, alpha=COMPRESSIBILITY):
    r"""Diagonal term alpha rho / dt^2 of the compressible PPE (Ikeda et al. 2001), added to
    a_ii of A = -(Laplacian); alpha in 1/Pa (settings.COMPRESSIBILITY for water)."""
    return alpha * rho / dt**2


def unknowns(kind, surface, order=None):
    """Numbering of the PPE unknowns: fluid and wall particles off the free surface.

    Unknowns are numbered in the sequence ``order`` (default: ascending particle index);
    pass ``Neighbours.order`` for a cell-by-cell numbering, which keeps the matrix rows
    spatially coherent however the particle indices are scrambled (measured: 2 to 4
    times faster PCG iterations on a shuffled particle set, and fewer for IC(0)).
    Returns (row, particle): row[i] is the unknown of particle i (-1 for surface and
    dummy particles), particle[r] the particle of unknown r.
    """
    kind = np.ascontiguousarray(kind, dtype=np.int8)
    surface = np.ascontiguousarray(surface, dtype=np.int8)
    if order is None:
        order = np.arange(kind.size, dtype=np.int32)
    order = np.ascontiguousarray(order, dtype=np.int32)
    if order.shape != kind.shape:
        raise ValueError(f"order has shape {order.shape}, kind has {kind.shape}")
    return _unknowns(kind, surface, order)


@numba.njit(cache=True)
def _unknowns(kind, surface, order):
    n = kind.size
    row = np.full(n, -1, np.int64)
    m = 0
    for t in range(n):
        i = order[t]
        if kind[i] != DUMMY and surface[i] == 0:
            row[i] = m
            m += 1
    particle = np.empty(m, np.int64)
    for i in range(n):
        if row[i] >= 0:
            particle[row[i]] = i
    return row, particle


def assemble(x, y, kind, row, particle, start, end, j, re, n0, lam, diagonal=0.0):
    r"""Assemble A = -(Laplacian) + diagonal I over the unknowns (see the module), and the
    near part A_s that the multigrid preconditioner is built on.

    (start, end, j) is the large-radius neighbour triple, re the Laplacian radius with
    its n0 and lambda, ``row``/``particle`` from ``unknowns``, ``diagonal`` the
    compressibility term (``compressibility_diagonal``) or 0. Each row holds its diagonal
    first, then the neighbours in neighbour-list order.

    A_s keeps the couplings of A between unknowns closer than r_s = AMG_NEAR re and moves
    every farther one onto the diagonal, so that its rows sum as those of A:

    .. math:: (A_s)_{ij} = a_{ij}\,[r_{ij} < r_s], \qquad
              (A_s)_{ii} = a_{ii} - \sum_{j \ne i,\ r_{ij} \ge r_s} |a_{ij}|.

    Then :math:`A - A_s = \sum_{\text{dropped pairs}} |a_{ij}|\,(e_i - e_j)(e_i - e_j)^T`
    is positive semi-definite: A_s is a weighted graph Laplacian on fewer edges with the
    same free-surface terms, an M-matrix no larger than A, equal to it on the constant
    (the smooth error the coarse levels remove). Building the multigrid on such a sparser
    operator with the row sums kept is the lumping of weak couplings of Falgout &
    Schroder (2014, SIAM J. Sci. Comput. 36, C309); the conjugate gradients still solve
    with A itself. Returns a CSR that carries the positions of the unknowns, the
    aggregation cell side AMG_CELL re and A_s (``CSR.near``; None when r_s >= re).
    """
    r_near = min(AMG_NEAR, 1.0) * re
    indptr, indices, data, nptr, nind, ndat = _assemble(
        x, y, kind, row, particle, start, end, j, float(re), float(n0), float(lam),
        float(diagonal), float(r_near)
    )
    near = CSR(nptr, nind, ndat) if AMG_NEAR < 1.0 else None
    return CSR(
        indptr, indices, data, x=np.asarray(x)[particle], y=np.asarray(y)[particle],
        h=AMG_CELL * re, near=near
    )


@numba.njit(parallel=True, cache=True)
def _assemble(x, y, kind, row, particle, start, end, j, re, n0, lam, diagonal, r_near):
    """One distance pass writes row r of A into a slot of the length of its neighbour row
    (+1 for the diagonal), each coupling marked near (r < r_near) or not, with the sum
    of the far ones; then parallel copies compact the slots into A and A_s."""
    m = particle.size
    re2 = re * re
    near2 = r_near * r_near
    c = 2.0 * DIM / (n0 * lam)
    slot = np.zeros(m + 1, np.int64)
    for r in range(m):
        i = particle[r]
        slot[r + 1] = slot[r] + end[i] - start[i] + 1
    bind = np.empty(slot[m], np.int32)
    bdat = np.empty(slot[m], np.float64)
    near = np.empty(slot[m], np.bool_)
    count = np.zeros(m, np.int64)
    ncount = np.zeros(m, np.int64)
    far = np.zeros(m)
    for r in numba.prange(m):
        i = particle[r]
        a = slot[r]
        q0 = a + 1
        diag = 0.0
        far_sum = 0.0
        n_near = 1
        for q in range(start[i], end[i]):
            k = j[q]
            if kind[k] == DUMMY:
                continue
            dx = x[k] - x[i]
            dy = y[k] - y[i]
            r2 = dx * dx + dy * dy
            if r2 < re2:
                wij = c * w(np.sqrt(r2), re)
                diag += wij
                if row[k] >= 0:
                    bind[q0] = row[k]
                    bdat[q0] = -wij
                    is_near = r2 < near2
                    near[q0] = is_near
                    n_near += is_near
                    far_sum += 0.0 if is_near else wij
                    q0 += 1
        bind[a] = r
        bdat[a] = diag + diagonal
        near[a] = True
        count[r] = q0 - a
        ncount[r] = n_near
        far[r] = far_sum
    indptr = _offsets(count)
    indices = np.empty(indptr[m], np.int32)
    data = np.empty(indptr[m], np.float64)
    nptr = _offsets(ncount)
    nind = np.empty(nptr[m], np.int32)
    ndat = np.empty(nptr[m], np.float64)
    for r in numba.prange(m):
        a = slot[r]
        o = indptr[r]
        no = nptr[r]
        for t in range(count[r]):
            indices[o + t] = bind[a + t]
            data[o + t] = bdat[a + t]
            if near[a + t]:
                nind[no] = bind[a + t]
                ndat[no] = bdat[a + t]
                no += 1
        ndat[nptr[r]] -= far[r]  # the diagonal, first in the row
    return indptr, indices, data, nptr, nind, ndat


@numba.njit(cache=True)
def _offsets(count):
    """Row offsets of rows of ``count`` entries."""
    indptr = np.zeros(count.size + 1, np.int64)
    for r in range(count.size):
        indptr[r + 1] = indptr[r] + count[r]
    return indptr


def rhs(source, particle):
    """Right-hand side b = -source over the unknowns (A is minus the Laplacian)."""
    return -np.asarray(source, dtype=np.float64)[particle]


def scatter(p_unknowns, particle, size):
    """Pressure of every particle: the unknowns' values, 0 on the surface and dummies."""
    p = np.zeros(size)
    p[particle] = p_unknowns
    return p
