r"""Pressure Poisson equation (PPE) of the semi-implicit MPS step: mixed source term,
CSR assembly in numba, and a preconditioned conjugate-gradient solve in numba.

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

The solve is conjugate gradients (numba), warm-started from an initial guess, to a
relative residual ||b - A p|| / ||b|| <= rtol (default 1e-8), preconditioned by one of

* ``amg`` (default): a V-cycle of unsmoothed aggregation multigrid on square cells
  (aggregates of ~2 x 2 particles, then 2 x 2 aggregates per level), block Gauss-Seidel
  smoothing, over-corrected coarse correction (Notay 2010) and a dense Cholesky
  factor on the coarsest level (<= 200 unknowns);
* ``mic0`` / ``ic0``: (modified) incomplete Cholesky with no fill (Gustafsson 1978,
  BIT 18, 142; omega = settings.MIC_OMEGA);
* ``jacobi``: the diagonal.

Measured on the dam-break tank at l0 = 2 mm (14,892 particles, 12,005 unknowns,
536,567 non-zeros; unknowns in cell order; rtol 1e-8 from p = 0; 2 threads, best of 20
on the shared 2-core machine): amg 12 iterations ~30 ms; mic0 29 it ~52 ms; ic0 50 it
~97 ms; jacobi 192 it ~88 ms; scipy spsolve (SuperLU) ~1070 ms; scipy cg + Jacobi
~90-160 ms. All agree with spsolve to 1e-10 relative.
"""

from dataclasses import dataclass

import numba
import numpy as np

from mpsfem.fluid.operators import w
from mpsfem.fluid.settings import (
    AMG_BLOCK_MIN,
    AMG_BLOCKS,
    AMG_CELL,
    AMG_MAX_COARSE,
    AMG_OMEGA,
    COMPRESSIBILITY,
    DIM,
    DUMMY,
    GAMMA_MIXED_SOURCE,
    MIC_OMEGA,
    PPE_MAXITER,
    PPE_PRECONDITIONER,
    PPE_RTOL,
)


class PressureSolveError(RuntimeError):
    """The PPE solve did not converge (or the matrix is not positive definite)."""


@dataclass(frozen=True)
class CSR:
    """A square sparse matrix in compressed sparse rows (row r is
    indices/data[indptr[r]:indptr[r + 1]]); for the PPE also the positions (x, y) of the
    unknowns and the aggregation cell side h of the multigrid preconditioner."""

    indptr: np.ndarray
    indices: np.ndarray
    data: np.ndarray
    x: np.ndarray = None
    y: np.ndarray = None
    h: float = None

    @property
    def shape(self):
        m = self.indptr.size - 1
        return (m, m)

    def to_scipy(self):
        """The same matrix as scipy.sparse.csr_matrix (for checks and direct solves)."""
        import scipy.sparse as sp

        return sp.csr_matrix((self.data, self.indices, self.indptr), shape=self.shape)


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
    r"""Assemble A = -(Laplacian) + diagonal I over the unknowns (see the module).

    (start, end, j) is the large-radius neighbour triple, re the Laplacian radius with
    its n0 and lambda, ``row``/``particle`` from ``unknowns``, ``diagonal`` the
    compressibility term (``compressibility_diagonal``) or 0. Each row holds its diagonal
    first, then the neighbours in neighbour-list order. Returns a CSR that also carries
    the positions of the unknowns and the aggregation cell side AMG_CELL re.
    """
    indptr, indices, data = _assemble(
        x, y, kind, row, particle, start, end, j, float(re), float(n0), float(lam), float(diagonal)
    )
    return CSR(
        indptr, indices, data, x=np.asarray(x)[particle], y=np.asarray(y)[particle], h=AMG_CELL * re
    )


@numba.njit(parallel=True, cache=True)
def _assemble(x, y, kind, row, particle, start, end, j, re, n0, lam, diagonal):
    """One distance pass: row r is written into a slot of the length of its neighbour
    row (+1 for the diagonal), then a parallel copy compacts the slots."""
    m = particle.size
    re2 = re * re
    c = 2.0 * DIM / (n0 * lam)
    slot = np.zeros(m + 1, np.int64)
    for r in range(m):
        i = particle[r]
        slot[r + 1] = slot[r] + end[i] - start[i] + 1
    bind = np.empty(slot[m], np.int32)
    bdat = np.empty(slot[m], np.float64)
    count = np.zeros(m, np.int64)
    for r in numba.prange(m):
        i = particle[r]
        a = slot[r]
        q0 = a + 1
        diag = 0.0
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
                    q0 += 1
        bind[a] = r
        bdat[a] = diag + diagonal
        count[r] = q0 - a
    indptr = np.zeros(m + 1, np.int64)
    for r in range(m):
        indptr[r + 1] = indptr[r] + count[r]
    indices = np.empty(indptr[m], np.int32)
    data = np.empty(indptr[m], np.float64)
    for r in numba.prange(m):
        a = slot[r]
        o = indptr[r]
        for t in range(count[r]):
            indices[o + t] = bind[a + t]
            data[o + t] = bdat[a + t]
    return indptr, indices, data


def rhs(source, particle):
    """Right-hand side b = -source over the unknowns (A is minus the Laplacian)."""
    return -np.asarray(source, dtype=np.float64)[particle]


def scatter(p_unknowns, particle, size):
    """Pressure of every particle: the unknowns' values, 0 on the surface and dummies."""
    p = np.zeros(size)
    p[particle] = p_unknowns
    return p


# -- linear algebra kernels ------------------------------------------------------------

_CHUNKS = 64
_GALERKIN_CHUNKS = 8
"""Fixed ranges of coarse rows that ``galerkin`` builds in parallel (each allocates a
marker array of the coarse size)."""


@numba.njit(cache=True, inline="always")
def _row_product(indptr, indices, data, v, r):
    """Row r of A v (CSR), summed in storage order."""
    s = 0.0
    for q in range(indptr[r], indptr[r + 1]):
        s += data[q] * v[indices[q]]
    return s


@numba.njit(parallel=True, cache=True)
def spmv(indptr, indices, data, v, out):
    """out = A v for A in CSR (rows in parallel, each row summed in storage order)."""
    for r in numba.prange(indptr.size - 1):
        out[r] = _row_product(indptr, indices, data, v, r)


@numba.njit(cache=True)
def spmv_serial(indptr, indices, data, v, out):
    """``spmv`` on one thread (the same sums): for the small coarse levels, where waking
    the threads costs more than the product."""
    for r in range(indptr.size - 1):
        out[r] = _row_product(indptr, indices, data, v, r)


@numba.njit(cache=True)
def dot(a, b):
    """a . b summed in fixed chunks (the result does not depend on how it is run). Serial:
    at the PPE's sizes (~10^4) one pass takes ~10 us, less than starting a parallel
    region on a loaded machine."""
    n = a.size
    size = (n + _CHUNKS - 1) // _CHUNKS
    total = 0.0
    for c in range(_CHUNKS):
        s = 0.0
        for i in range(c * size, min(n, (c + 1) * size)):
            s += a[i] * b[i]
        total += s
    return total


@numba.njit(cache=True)
def transpose(indptr, indices, data, ncols):
    """CSR of the transpose, with the columns of every row in ascending order.

    For the symmetric PPE matrix this is the matrix itself with sorted rows, as the
    incomplete factorisation needs.
    """
    m = indptr.size - 1
    tptr = np.zeros(ncols + 1, np.int64)
    for q in range(indptr[m]):
        tptr[indices[q] + 1] += 1
    for c in range(ncols):
        tptr[c + 1] += tptr[c]
    fill = tptr[:-1].copy()
    tind = np.empty(indptr[m], np.int32)
    tdat = np.empty(indptr[m], np.float64)
    for r in range(m):
        for q in range(indptr[r], indptr[r + 1]):
            c = indices[q]
            t = fill[c]
            tind[t] = r
            tdat[t] = data[q]
            fill[c] = t + 1
    return tptr, tind, tdat


@numba.njit(cache=True)
def mic0(indptr, indices, data, omega):
    r"""Modified incomplete Cholesky / LU factorisation with no fill, MIC(0).

    IKJ incomplete LU on the pattern of A (rows sorted by column): for each row i and
    each k < i in it, l_ik = a_ik / u_kk, then a_ij -= l_ik u_kj for j in the pattern;
    fill outside the pattern is dropped and, weighted by omega, subtracted from the
    diagonal (Gustafsson 1978): the row sums of LU match those of A when omega = 1,
    omega = 0 gives plain IC(0). For symmetric A, U = D L^T: the incomplete Cholesky
    factor. Returns (lu, diag) with L (unit) below and U on and above the diagonal of
    the pattern, diag[i] the position of u_ii; diag[0] = -1 - i flags a pivot <= 0 at row i.
    """
    m = indptr.size - 1
    lu = data.copy()
    diag = np.empty(m, np.int64)
    for i in range(m):
        diag[i] = -1
        for q in range(indptr[i], indptr[i + 1]):
            if indices[q] == i:
                diag[i] = q
                break
    pos = np.full(m, -1, np.int64)
    for i in range(m):
        if diag[i] < 0:
            diag[0] = -1 - i
            return lu, diag
        for q in range(indptr[i], indptr[i + 1]):
            pos[indices[q]] = q
        di = diag[i]
        for q in range(indptr[i], di):
            k = indices[q]
            lik = lu[q] / lu[diag[k]]
            lu[q] = lik
            for t in range(diag[k] + 1, indptr[k + 1]):
                col = indices[t]
                p = pos[col]
                if p >= 0:
                    lu[p] -= lik * lu[t]
                else:
                    lu[di] -= omega * lik * lu[t]
        for q in range(indptr[i], indptr[i + 1]):
            pos[indices[q]] = -1
        if not lu[di] > 0.0:
            diag[0] = -1 - i
            return lu, diag
    return lu, diag


@numba.njit(cache=True)
def _lu_solve(indptr, indices, lu, diag, r, z):
    """z = (LU)^{-1} r: forward with unit L, backward with U."""
    m = indptr.size - 1
    for i in range(m):
        s = r[i]
        for q in range(indptr[i], diag[i]):
            s -= lu[q] * z[indices[q]]
        z[i] = s
    for i in range(m - 1, -1, -1):
        s = z[i]
        for q in range(diag[i] + 1, indptr[i + 1]):
            s -= lu[q] * z[indices[q]]
        z[i] = s / lu[diag[i]]


# -- aggregation multigrid preconditioner ------------------------------------------------


@numba.njit(cache=True)
def _group(cx, cy):
    """Aggregates = nodes with equal integer cell coordinates (cx, cy), numbered in
    ascending cy * width + cx (row-major cells). Returns (agg, nc, acx, acy)."""
    n = cx.size
    width = cx.max() + 1
    key = cy * width + cx
    order = np.argsort(key, kind="mergesort")
    agg = np.empty(n, np.int64)
    nc = 0
    last = -1
    for t in range(n):
        i = order[t]
        if key[i] != last:
            nc += 1
            last = key[i]
        agg[i] = nc - 1
    acx = np.empty(nc, np.int64)
    acy = np.empty(nc, np.int64)
    for i in range(n):
        acx[agg[i]] = cx[i]
        acy[agg[i]] = cy[i]
    return agg, nc, acx, acy


@numba.njit(parallel=True, cache=True)
def galerkin(indptr, indices, data, agg, nc):
    r"""Coarse matrix A_c = P^T A P of piecewise-constant aggregation, P_iI = [agg_i = I]:
    (A_c)_{IJ} = \sum_{i \in I} \sum_{j \in J} a_{ij}. Symmetric when A is. Coarse rows
    are built in parallel over ``_GALERKIN_CHUNKS`` fixed ranges (each row the same whatever the
    threads; measured 4.1 ms serial on the benchmark's first level)."""
    n = agg.size
    start = np.zeros(nc + 1, np.int64)
    for i in range(n):
        start[agg[i] + 1] += 1
    for c in range(nc):
        start[c + 1] += start[c]
    member = np.empty(n, np.int64)
    fill = start[:-1].copy()
    for i in range(n):
        member[fill[agg[i]]] = i
        fill[agg[i]] += 1
    size = (nc + _GALERKIN_CHUNKS - 1) // _GALERKIN_CHUNKS
    count = np.zeros(nc + 1, np.int64)
    for chunk in numba.prange(_GALERKIN_CHUNKS):
        pos = np.full(nc, -1, np.int64)
        for c in range(chunk * size, min(nc, (chunk + 1) * size)):
            k = 0
            for t in range(start[c], start[c + 1]):
                i = member[t]
                for q in range(indptr[i], indptr[i + 1]):
                    cj = agg[indices[q]]
                    if pos[cj] != c:
                        pos[cj] = c
                        k += 1
            count[c + 1] = k
    cptr = np.cumsum(count)
    cind = np.empty(cptr[nc], np.int32)
    cdat = np.zeros(cptr[nc])
    for chunk in numba.prange(_GALERKIN_CHUNKS):
        pos = np.full(nc, -1, np.int64)  # rows of a chunk ascend: older marks are < cptr[c]
        for c in range(chunk * size, min(nc, (chunk + 1) * size)):
            k = cptr[c]
            for t in range(start[c], start[c + 1]):
                i = member[t]
                for q in range(indptr[i], indptr[i + 1]):
                    cj = agg[indices[q]]
                    if pos[cj] < cptr[c]:
                        pos[cj] = k
                        cind[k] = cj
                        k += 1
                    cdat[pos[cj]] += data[q]
    return cptr, cind, cdat


@numba.njit(cache=True)
def _cholesky(a):
    """Dense Cholesky factor L (lower) of the SPD matrix a; L[0, 0] = -1 if not SPD."""
    n = a.shape[0]
    low = np.zeros((n, n))
    for jc in range(n):
        s = a[jc, jc]
        for k in range(jc):
            s -= low[jc, k] * low[jc, k]
        if not s > 0.0:
            low[0, 0] = -1.0
            return low
        d = np.sqrt(s)
        low[jc, jc] = d
        for i in range(jc + 1, n):
            t = a[i, jc]
            for k in range(jc):
                t -= low[i, k] * low[jc, k]
            low[i, jc] = t / d
    return low


@numba.njit(cache=True)
def amg_setup(indptr, indices, data, x, y, h, max_coarse):
    """Hierarchy of unsmoothed (plain) aggregation, as in Notay 2010 (aggregation AMG:
    Vanek, Mandel & Brezina 1996, Computing 56, 179), with aggregates taken geometrically on
    square cells: level 1 aggregates the unknowns by cells of side h at their positions
    (x, y), every further level merges 2 x 2 cells of the level below, until at most
    ``max_coarse`` unknowns remain; coarse matrices by ``galerkin``; the coarsest is
    factorised densely. Returns typed lists (indptr, indices, data, inverse diagonal,
    aggregate map) per level and the dense Cholesky factor; factor[0, 0] = -1 flags a
    coarse matrix that is not positive definite."""
    ptrs = numba.typed.List()
    inds = numba.typed.List()
    dats = numba.typed.List()
    invd = numba.typed.List()
    aggs = numba.typed.List()
    ptrs.append(indptr)
    inds.append(indices)
    dats.append(data)
    n = indptr.size - 1
    cx = np.empty(n, np.int64)
    cy = np.empty(n, np.int64)
    if n > 0:
        xmin = x.min()
        ymin = y.min()
        for i in range(n):
            cx[i] = int((x[i] - xmin) / h)
            cy[i] = int((y[i] - ymin) / h)
    first = True
    while n > max_coarse:
        if not first:
            for i in range(n):
                cx[i] >>= 1
                cy[i] >>= 1
        first = False
        agg, nc, acx, acy = _group(cx, cy)
        if nc == n:
            continue  # nothing merged at this cell size: merge larger cells
        aggs.append(agg)
        cp, ci, cd = galerkin(ptrs[-1], inds[-1], dats[-1], agg, nc)
        ptrs.append(cp)
        inds.append(ci)
        dats.append(cd)
        cx = acx
        cy = acy
        n = nc
    for k in range(len(ptrs)):
        invd.append(1.0 / _diagonal(ptrs[k], inds[k], dats[k]))
    dense = np.zeros((n, n))
    ip = ptrs[-1]
    ind = inds[-1]
    dat = dats[-1]
    for i in range(n):
        for q in range(ip[i], ip[i + 1]):
            dense[i, ind[q]] += dat[q]
    return ptrs, inds, dats, invd, aggs, _cholesky(dense)


@numba.njit(cache=True)
def _vcycle(ptrs, inds, dats, invd, aggs, low, omega, r, z):
    r"""One V-cycle z = B r: forward Gauss-Seidel from z = 0 on the way down, coarse
    correction z += omega P z_c, backward Gauss-Seidel on the way up, dense Cholesky on
    the coarsest level. Backward GS is the adjoint of forward GS, so B is symmetric;
    omega > 1 over-corrects the too-flat piecewise-constant coarse space (Notay 2010).
    Levels below AMG_BLOCK_MIN unknowns run on one thread: there, starting the threads of
    a parallel region costs more than the work (measured on the benchmark's PPE, 12,005
    unknowns, 2 threads on the loaded 2-core machine: the CG solve from 50 to 30 ms)."""
    nlev = len(ptrs)
    rs = numba.typed.List()
    zs = numba.typed.List()
    rs.append(r)
    zs.append(z)
    for k in range(nlev - 1):
        ip = ptrs[k]
        ind = inds[k]
        dat = dats[k]
        dinv = invd[k]
        rk = rs[k]
        zk = zs[k]
        m = ip.size - 1
        agg = aggs[k]
        nc = ptrs[k + 1].size - 1
        rc = np.zeros(nc)
        az = np.empty(m)
        if m >= AMG_BLOCK_MIN:  # in parallel
            _gs_forward_zero(ip, ind, dat, dinv, rk, zk, AMG_BLOCKS)
            spmv(ip, ind, dat, zk, az)
        else:  # small levels on one thread (one block)
            _gs_forward_block(ip, ind, dat, dinv, rk, zk, 0, m)
            spmv_serial(ip, ind, dat, zk, az)
        for i in range(m):
            rc[agg[i]] += rk[i] - az[i]
        rs.append(rc)
        zs.append(np.empty(nc))
    # coarsest: L L^T z = r
    rc = rs[nlev - 1]
    zc = zs[nlev - 1]
    nc = rc.size
    for i in range(nc):
        s = rc[i]
        for k in range(i):
            s -= low[i, k] * zc[k]
        zc[i] = s / low[i, i]
    for i in range(nc - 1, -1, -1):
        s = zc[i]
        for k in range(i + 1, nc):
            s -= low[k, i] * zc[k]
        zc[i] = s / low[i, i]
    for k in range(nlev - 2, -1, -1):
        ip = ptrs[k]
        ind = inds[k]
        dat = dats[k]
        dinv = invd[k]
        rk = rs[k]
        zk = zs[k]
        agg = aggs[k]
        zc = zs[k + 1]
        m = ip.size - 1
        for i in range(m):
            zk[i] += omega * zc[agg[i]]
        if m >= AMG_BLOCK_MIN:
            _gs_backward(ip, ind, dat, dinv, rk, zk, AMG_BLOCKS)
        else:  # one block: no row lies outside it, so z itself serves as "old"
            _gs_backward_block(ip, ind, dat, dinv, rk, zk, zk, 0, m)


@numba.njit(cache=True)
def _gs_forward_block(indptr, indices, data, inv_diag, r, z, lo, hi):
    """Forward Gauss-Seidel from z = 0 over rows lo..hi-1, couplings outside dropped."""
    for i in range(lo, hi):
        s = r[i]
        for q in range(indptr[i], indptr[i + 1]):
            jj = indices[q]
            if jj < i and jj >= lo:
                s -= data[q] * z[jj]
        z[i] = s * inv_diag[i]


@numba.njit(cache=True)
def _gs_backward_block(indptr, indices, data, inv_diag, r, z, old, lo, hi):
    """Backward Gauss-Seidel step over rows lo..hi-1; rows outside enter from ``old``."""
    for i in range(hi - 1, lo - 1, -1):
        s = r[i]
        for q in range(indptr[i], indptr[i + 1]):
            jj = indices[q]
            if jj >= lo and jj < hi:
                s -= data[q] * z[jj]
            else:
                s -= data[q] * old[jj]
        z[i] += s * inv_diag[i]


@numba.njit(parallel=True, cache=True)
def _gs_forward_zero(indptr, indices, data, inv_diag, r, z, blocks):
    r"""Block Gauss-Seidel from z = 0, z = M^{-1} r with M = blockdiag(D + L) over
    ``blocks`` contiguous row ranges (couplings between blocks dropped), one block per
    thread. The block count is fixed, so the result does not depend on the threads."""
    m = indptr.size - 1
    size = (m + blocks - 1) // blocks
    for blk in numba.prange(blocks):
        _gs_forward_block(indptr, indices, data, inv_diag, r, z, blk * size,
                          min(m, (blk + 1) * size))


@numba.njit(parallel=True, cache=True)
def _gs_backward(indptr, indices, data, inv_diag, r, z, blocks):
    r"""Backward block Gauss-Seidel step z += M^{-T} (r - A z), M^T = blockdiag(D + U):
    the adjoint of ``_gs_forward_zero``; rows of other blocks enter with their values
    from before the sweep."""
    m = indptr.size - 1
    size = (m + blocks - 1) // blocks
    old = z.copy()
    for blk in numba.prange(blocks):
        _gs_backward_block(indptr, indices, data, inv_diag, r, z, old, blk * size,
                           min(m, (blk + 1) * size))


# -- preconditioned conjugate gradients ---------------------------------------------------


@numba.njit(cache=True)
def _precondition(mode, ic, mg, inv_diag, r, z):
    if mode == 0:
        for i in range(r.size):
            z[i] = r[i] * inv_diag[i]
    elif mode == 1:
        _lu_solve(ic[0], ic[1], ic[2], ic[3], r, z)
    else:
        _vcycle(mg[0], mg[1], mg[2], mg[3], mg[4], mg[5], mg[6], r, z)


@numba.njit(cache=True)
def _pcg(indptr, indices, data, b, p, rtol, maxiter, mode, ic, mg, inv_diag):
    r"""Preconditioned conjugate gradients (Hestenes & Stiefel 1952; Saad 2003, Alg. 9.1),
    from the initial guess p (updated in place), until ||b - A p|| <= rtol ||b||.

    Returns (iterations, relative residual, status): status 0 converged, 1 iteration
    cap, 2 p^T A p <= 0 (A not positive definite). The residual is recomputed from
    b - A p at convergence; if round-off made the recursive one optimistic, CG restarts.
    """
    m = b.size
    bnorm = np.sqrt(dot(b, b))
    if bnorm == 0.0:
        p[:] = 0.0
        return 0, 0.0, 0
    r = np.empty(m)
    z = np.empty(m)
    d = np.empty(m)
    ad = np.empty(m)
    spmv(indptr, indices, data, p, ad)
    for i in range(m):
        r[i] = b[i] - ad[i]
    res = np.sqrt(dot(r, r)) / bnorm
    it = 0
    while it < maxiter:
        if res <= rtol:
            return it, res, 0
        _precondition(mode, ic, mg, inv_diag, r, z)
        rz = dot(r, z)
        d[:] = z
        while it < maxiter:
            spmv(indptr, indices, data, d, ad)
            dad = dot(d, ad)
            if not dad > 0.0:
                return it, res, 2
            alpha = rz / dad
            for i in range(m):
                p[i] += alpha * d[i]
                r[i] -= alpha * ad[i]
            it += 1
            res = np.sqrt(dot(r, r)) / bnorm
            if res <= rtol:
                break
            _precondition(mode, ic, mg, inv_diag, r, z)
            rz_new = dot(r, z)
            beta = rz_new / rz
            rz = rz_new
            for i in range(m):
                d[i] = z[i] + beta * d[i]
        # true residual check (restart if the recursion drifted)
        spmv(indptr, indices, data, p, ad)
        for i in range(m):
            r[i] = b[i] - ad[i]
        res = np.sqrt(dot(r, r)) / bnorm
    if res <= rtol:
        return it, res, 0
    return it, res, 1


PRECONDITIONERS = ("amg", "mic0", "ic0", "jacobi")


def solve(
    A, b, p0=None, rtol=PPE_RTOL, maxiter=PPE_MAXITER, preconditioner=PPE_PRECONDITIONER, omega=None
):
    r"""Solve A p = b by preconditioned conjugate gradients.

    Parameters
    ----------
    A : CSR
        Symmetric positive definite matrix (``assemble``; "amg" needs its positions).
    b : float64 array
        Right-hand side (``rhs``).
    p0 : float64 array, optional
        Initial guess (warm start: the pressure of the last step); zero by default.
    rtol : float
        Relative residual ||b - A p||_2 / ||b||_2 to reach.
    maxiter : int
        Iteration cap; reaching it raises PressureSolveError.
    preconditioner : "amg", "mic0", "ic0" or "jacobi"
        Aggregation multigrid V-cycle (``amg_setup``, ``_vcycle``), modified incomplete
        Cholesky MIC(0), incomplete Cholesky IC(0), or diagonal (Jacobi).
    omega : float, optional
        Coarse over-correction of "amg" (settings.AMG_OMEGA) or modification weight of
        "mic0" (settings.MIC_OMEGA).

    Returns
    -------
    (p, iterations, residual)
    """
    m = A.shape[0]
    b = np.ascontiguousarray(b, dtype=np.float64)
    if b.shape != (m,):
        raise ValueError(f"right-hand side has shape {b.shape}, matrix is {m} x {m}")
    p = np.zeros(m) if p0 is None else np.array(p0, dtype=np.float64, copy=True)
    if p.shape != (m,):
        raise ValueError(f"initial guess has shape {p.shape}, matrix is {m} x {m}")
    if preconditioner not in PRECONDITIONERS:
        raise ValueError(f"unknown preconditioner {preconditioner!r}: use one of {PRECONDITIONERS}")
    ic, mg, inv_diag = _empty_ic(), _empty_mg(), np.zeros(0)
    if preconditioner == "jacobi":
        mode = 0
        inv_diag = 1.0 / _diagonal(A.indptr, A.indices, A.data)
    elif preconditioner in ("mic0", "ic0"):
        mode = 1
        pptr, pind, pdat = transpose(A.indptr, A.indices, A.data, m)
        w_mic = (MIC_OMEGA if omega is None else float(omega)) if preconditioner == "mic0" else 0.0
        lu, diag = mic0(pptr, pind, pdat, w_mic)
        if m and diag[0] < 0:
            raise PressureSolveError(
                f"PPE preconditioner {preconditioner}: pivot <= 0 at unknown {-1 - diag[0]} "
                f"of {m}: the matrix is not an M-matrix / positive definite"
            )
        ic = (pptr, pind, lu, diag)
    else:
        mode = 2
        if A.x is None or A.h is None:
            raise ValueError(
                "the 'amg' preconditioner needs the positions of the unknowns (CSR.x, .y, .h)"
            )
        levels = amg_setup(A.indptr, A.indices, A.data, A.x, A.y, float(A.h), AMG_MAX_COARSE)
        if levels[5].shape[0] and levels[5][0, 0] < 0:
            raise PressureSolveError(
                f"PPE solve: the coarsest aggregation matrix is not positive definite ({m} unknowns): "
                "a fluid region with no free-surface particle and no compressibility term?"
            )
        mg = levels + (AMG_OMEGA if omega is None else float(omega),)
    if m == 0:
        return p, 0, 0.0
    it, res, status = _pcg(
        A.indptr, A.indices, A.data, b, p, float(rtol), int(maxiter), mode, ic, mg, inv_diag
    )
    if status == 2:
        raise PressureSolveError(
            f"PPE solve: p^T A p <= 0 at iteration {it} ({m} unknowns): the matrix is not positive "
            "definite (a fluid region with no free-surface particle and no compressibility term?)"
        )
    if status == 1:
        raise PressureSolveError(
            f"PPE solve did not converge: relative residual {res:.3e} > rtol {rtol:.1e} after "
            f"{it} iterations ({m} unknowns, preconditioner {preconditioner})"
        )
    return p, it, res


def _empty_ic():
    return (np.zeros(1, np.int64), np.zeros(0, np.int32), np.zeros(0), np.zeros(0, np.int64))


_EMPTY_MG = []


def _empty_mg():
    """An empty hierarchy of the types amg_setup returns (one compiled _pcg for all modes)."""
    if not _EMPTY_MG:
        one = np.zeros(1, np.int64)
        levels = amg_setup(
            one, np.zeros(0, np.int32), np.zeros(0), np.zeros(0), np.zeros(0), 1.0, 10
        )
        _EMPTY_MG.append(levels + (1.0,))
    return _EMPTY_MG[0]


@numba.njit(cache=True)
def _diagonal(indptr, indices, data):
    m = indptr.size - 1
    d = np.zeros(m)
    for r in range(m):
        for q in range(indptr[r], indptr[r + 1]):
            if indices[q] == r:
                d[r] += data[q]
    return d
