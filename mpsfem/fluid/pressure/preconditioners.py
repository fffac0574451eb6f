r"""Preconditioners of the PPE conjugate gradients, numba kernels:

* aggregation multigrid (``amg_setup``, ``vcycle``): a V-cycle of unsmoothed
  aggregation multigrid on square cells (aggregates of ~2 x 2 particles, then 2 x 2
  aggregates per level), block Gauss-Seidel smoothing, over-corrected coarse correction
  (Notay 2010) and a dense Cholesky factor on the coarsest level (<= 200 unknowns);
* ``mic0``: (modified) incomplete Cholesky with no fill (Gustafsson 1978, BIT 18, 142;
  omega = settings.MIC_OMEGA; omega = 0 gives IC(0)), applied by ``lu_solve``.
"""

import numba
import numpy as np

from mpsfem.fluid.pressure.sparse import diagonal, spmv, spmv_serial
from mpsfem.fluid.settings import AMG_BLOCK_MIN, AMG_BLOCKS


# -- incomplete Cholesky ------------------------------------------------------------------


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
def lu_solve(indptr, indices, lu, diag, r, z):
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


# -- aggregation multigrid ---------------------------------------------------------------

_GALERKIN_CHUNKS = 8
"""Fixed ranges of coarse rows that ``galerkin`` builds in parallel (each allocates a
marker array of the coarse size)."""


@numba.njit(cache=True)
def _group(cx, cy):
    """Aggregates = nodes with equal integer cell coordinates (cx, cy) >= 0, numbered in
    ascending cy * width + cx (row-major cells), by one counting pass over the cells.
    Returns (agg, nc, acx, acy)."""
    n = cx.size
    width = cx.max() + 1
    cells = width * (cy.max() + 1)
    number = np.zeros(cells, np.int64)
    for i in range(n):
        number[cy[i] * width + cx[i]] = 1
    nc = 0
    for c in range(cells):
        if number[c]:
            number[c] = nc
            nc += 1
    agg = np.empty(n, np.int64)
    acx = np.empty(nc, np.int64)
    acy = np.empty(nc, np.int64)
    for i in range(n):
        a = number[cy[i] * width + cx[i]]
        agg[i] = a
        acx[a] = cx[i]
        acy[a] = cy[i]
    return agg, nc, acx, acy


@numba.njit(parallel=True, cache=True)
def galerkin(indptr, indices, data, agg, nc):
    r"""Coarse matrix A_c = P^T A P of piecewise-constant aggregation, P_iI = [agg_i = I]:
    (A_c)_{IJ} = \sum_{i \in I} \sum_{j \in J} a_{ij}. Symmetric when A is. One pass over
    A: coarse row I is summed into a slot as long as its members' rows (columns in order
    of first appearance), in parallel over ``_GALERKIN_CHUNKS`` fixed ranges of coarse
    rows (each row the same whatever the threads), then the slots are compacted."""
    n = agg.size
    start = np.zeros(nc + 1, np.int64)
    slot = np.zeros(nc + 1, np.int64)
    for i in range(n):
        start[agg[i] + 1] += 1
        slot[agg[i] + 1] += indptr[i + 1] - indptr[i]
    for c in range(nc):
        start[c + 1] += start[c]
        slot[c + 1] += slot[c]
    member = np.empty(n, np.int64)
    fill = start[:-1].copy()
    for i in range(n):
        member[fill[agg[i]]] = i
        fill[agg[i]] += 1
    size = (nc + _GALERKIN_CHUNKS - 1) // _GALERKIN_CHUNKS
    sind = np.empty(slot[nc], np.int32)
    sdat = np.zeros(slot[nc])
    count = np.zeros(nc + 1, np.int64)
    for chunk in numba.prange(_GALERKIN_CHUNKS):
        pos = np.full(nc, -1, np.int64)  # rows of a chunk ascend: older marks are < slot[c]
        for c in range(chunk * size, min(nc, (chunk + 1) * size)):
            k = slot[c]
            for t in range(start[c], start[c + 1]):
                i = member[t]
                for q in range(indptr[i], indptr[i + 1]):
                    cj = agg[indices[q]]
                    if pos[cj] < slot[c]:
                        pos[cj] = k
                        sind[k] = cj
                        k += 1
                    sdat[pos[cj]] += data[q]
            count[c + 1] = k - slot[c]
    cptr = np.cumsum(count)
    cind = np.empty(cptr[nc], np.int32)
    cdat = np.empty(cptr[nc])
    for c in numba.prange(nc):
        o = cptr[c]
        a = slot[c]
        for t in range(cptr[c + 1] - o):
            cind[o + t] = sind[a + t]
            cdat[o + t] = sdat[a + t]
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
        invd.append(1.0 / diagonal(ptrs[k], inds[k], dats[k]))
    dense = np.zeros((n, n))
    ip = ptrs[-1]
    ind = inds[-1]
    dat = dats[-1]
    for i in range(n):
        for q in range(ip[i], ip[i + 1]):
            dense[i, ind[q]] += dat[q]
    return ptrs, inds, dats, invd, aggs, _cholesky(dense)


@numba.njit(cache=True)
def cell_map(x, y, h, agg):
    """The first-level aggregate of every cell of side h: cells indexed as in
    ``amg_setup`` (origin at the smallest x and y of the nodes), -1 for a cell with no
    node. Returns (xmin, ymin, width, height, table) with table[cy * width + cx]."""
    xmin = x.min()
    ymin = y.min()
    width = int((x.max() - xmin) / h) + 1
    height = int((y.max() - ymin) / h) + 1
    table = np.full(width * height, -1, np.int64)
    for i in range(x.size):
        table[int((y[i] - ymin) / h) * width + int((x[i] - xmin) / h)] = agg[i]
    return xmin, ymin, width, height, table


@numba.njit(parallel=True, cache=True)
def map_to_cells(x, y, xmin, ymin, h, width, height, table):
    """Aggregate of each node at (x, y) in the cells of ``cell_map``: that of its cell,
    -1 outside the map or in a cell that had no node."""
    agg = np.empty(x.size, np.int64)
    for i in numba.prange(x.size):
        fx = (x[i] - xmin) / h
        fy = (y[i] - ymin) / h
        agg[i] = -1
        if fx >= 0.0 and fy >= 0.0 and fx < width and fy < height:
            agg[i] = table[int(fy) * width + int(fx)]
    return agg


@numba.njit(cache=True)
def vcycle(ptrs, inds, dats, invd, aggs, low, omega, r, z):
    r"""One V-cycle z = B r: forward Gauss-Seidel from z = 0 on the way down, coarse
    correction z += omega P z_c, backward Gauss-Seidel on the way up, dense Cholesky on
    the coarsest level. Backward GS is the adjoint of forward GS, so B is symmetric;
    omega > 1 over-corrects the too-flat piecewise-constant coarse space (Notay 2010).
    A node with aggregate -1 is in no aggregate: it is smoothed, not coarse-corrected.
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
            if agg[i] >= 0:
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
            if agg[i] >= 0:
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
