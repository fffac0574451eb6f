"""Sparse matrices of the PPE: the CSR type and the numba kernels that every part of the
solve uses (matrix-vector product, dot product, transpose, diagonal).

Every kernel sums in a fixed order (rows in storage order, dot products in fixed chunks),
so its result does not depend on the number of threads.
"""

from dataclasses import dataclass

import numba
import numpy as np


@dataclass(frozen=True)
class CSR:
    """A square sparse matrix in compressed sparse rows (row r is
    indices/data[indptr[r]:indptr[r + 1]]); for the PPE also the positions (x, y) of the
    unknowns, the aggregation cell side h of the multigrid preconditioner and the
    sparser matrix ``near`` it is built on (``assemble``; None: this matrix itself)."""

    indptr: np.ndarray
    indices: np.ndarray
    data: np.ndarray
    x: np.ndarray = None
    y: np.ndarray = None
    h: float = None
    near: "CSR" = None

    @property
    def shape(self):
        m = self.indptr.size - 1
        return (m, m)

    def to_scipy(self):
        """The same matrix as scipy.sparse.csr_matrix (for checks and direct solves)."""
        import scipy.sparse as sp

        return sp.csr_matrix((self.data, self.indices, self.indptr), shape=self.shape)


_CHUNKS = 64
"""Fixed chunks of ``dot``."""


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


@numba.njit(parallel=True, cache=True)
def diagonal(indptr, indices, data):
    """The diagonal of A (CSR): the stored entries (r, r) of every row r, summed (rows in
    parallel)."""
    m = indptr.size - 1
    d = np.zeros(m)
    for r in numba.prange(m):
        for q in range(indptr[r], indptr[r + 1]):
            if indices[q] == r:
                d[r] += data[q]
    return d
