"""Preconditioned conjugate-gradient solve of the PPE, in numba.

The solve is conjugate gradients, warm-started from an initial guess, to a relative
residual ||b - A p|| / ||b|| <= rtol (default settings.PPE_RTOL), preconditioned by one of

* ``amg`` (default): a V-cycle of aggregation multigrid
  (``preconditioners.amg_setup``, ``preconditioners.vcycle``), built on the near part of
  the matrix (``CSR.near``, see ``Multigrid``);
* ``mic0`` / ``ic0``: (modified) incomplete Cholesky with no fill
  (``preconditioners.mic0``; omega = settings.MIC_OMEGA);
* ``jacobi``: the diagonal.

Measured on the benchmark's dam break (``mpsfem bench fluid``) after 200 steps (15,880
particles, 12,008 unknowns, 548,280 non-zeros, 247,004 in the near part; unknowns in
cell order), a manufactured right-hand side solved to rtol 1e-8 from p = 0, 2 threads,
median of 15 on the loaded 2-core machine, two runs: amg 10 iterations 15-25 ms (24-42
ms with the hierarchy built on the matrix itself, also 10 iterations); mic0 25 it
53-58 ms; jacobi 162 it 66-115 ms; scipy spsolve (SuperLU) ~1300 ms. amg to 1e-10 agrees
with spsolve to 1.4e-9 relative.
"""

import numba
import numpy as np

from mpsfem.fluid.pressure.preconditioners import (
    amg_setup,
    cell_map,
    lu_solve,
    map_to_cells,
    mic0,
    vcycle,
)
from mpsfem.fluid.pressure.sparse import diagonal, dot, spmv, transpose
from mpsfem.fluid.settings import (
    AMG_MAX_COARSE,
    AMG_OMEGA,
    AMG_REBUILD_ITERATIONS,
    MIC_OMEGA,
    PPE_MAXITER,
    PPE_PRECONDITIONER,
    PPE_RTOL,
)


class PressureSolveError(RuntimeError):
    """The PPE solve did not converge (or the matrix is not positive definite)."""


@numba.njit(cache=True)
def _precondition(mode, ic, mg, inv_diag, r, z):
    """z = M^{-1} r for the preconditioner ``mode``: 0 Jacobi, 1 incomplete LU, 2 V-cycle."""
    if mode == 0:
        for i in range(r.size):
            z[i] = r[i] * inv_diag[i]
    elif mode == 1:
        lu_solve(ic[0], ic[1], ic[2], ic[3], r, z)
    else:
        vcycle(mg[0], mg[1], mg[2], mg[3], mg[4], mg[5], mg[6], r, z)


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


class Multigrid:
    r"""Aggregation multigrid hierarchy of the PCG preconditioner, kept across the PPEs of
    successive steps.

    The hierarchy (aggregates on square cells, Galerkin coarse matrices, dense factor of
    the coarsest, ``amg_setup``) is built on one matrix: the PPE matrix's near part A_s
    where it carries one (``CSR.near``, ``assemble``), a symmetric M-matrix with the row
    sums of A and under half its couplings, positive definite where every group of
    unknowns its couplings join touches the free surface (as A is for its own, wider
    couplings: a group that touches the surface only through couplings longer than
    2.5 l0 would leave A_s singular). The V-cycle then approximates A_s^{-1}, and since
    A_s <= A with equal row sums, A_s^{-1} is a good preconditioner of A (the conjugate
    gradients iterate with A; measured on the benchmark's PPE, 12,008 unknowns: 7
    iterations to 1e-6 from the warm start either way, the V-cycle 1.3 ms on A_s against
    2.9-3.9 ms on A, one thread). A later matrix, over other unknowns at other positions,
    reuses its coarse levels: it is smoothed with its own
    matrix, and each of its unknowns joins the first-level aggregate of the cell its
    position lies in (``map_to_cells``; none in a cell that held no unknown). With
    symmetric Gauss-Seidel smoothing around any symmetric positive definite coarse
    correction, the V-cycle B of the matrix it smooths (A below; A_s where there is one)
    is symmetric positive definite,

    .. math:: B = M^{-T} + M^{-1} - M^{-T} A M^{-1}
              + (I - M^{-T} A)\, \omega P A_c^{-1} P^T (I - A M^{-1}),

    (M + M^T - A is positive semi-definite for (block) Gauss-Seidel on a diagonally
    dominant A), so PCG converges to the same tolerance on a kept hierarchy, in more
    iterations the older it is. It is rebuilt before a solve once the solves on it have
    taken ``rebuild_iterations`` iterations more, in all, than as many solves at the
    fewest iterations any of them took (the set-up costs about two V-cycles); a solve
    that fails on a kept hierarchy is repeated on a fresh one.
    """

    def __init__(self, omega=None, rebuild_iterations=AMG_REBUILD_ITERATIONS):
        self.omega = AMG_OMEGA if omega is None else float(omega)
        self.rebuild_iterations = rebuild_iterations
        self.levels = None
        self.builds = 0
        self.fresh = False

    def preconditioner(self, A):
        """The hierarchy for the matrix A (a CSR with the positions of its unknowns)."""
        if A.x is None or A.h is None:
            raise ValueError(
                "the 'amg' preconditioner needs the positions of the unknowns (CSR.x, .y, .h)"
            )
        if self.levels is None or not len(self.levels[4]) or self.extra > self.rebuild_iterations:
            return self.build(A)  # (a hierarchy of one level is the dense factor of its A)
        M = _base(A)
        ptrs, inds, dats, invd, aggs, low = self.levels
        ptrs[0], inds[0], dats[0] = M.indptr, M.indices, M.data
        invd[0] = 1.0 / diagonal(M.indptr, M.indices, M.data)
        aggs[0] = map_to_cells(A.x, A.y, *self.cells)
        self.fresh = False
        return self.levels + (self.omega,)

    def build(self, A):
        """A new hierarchy on A."""
        m = A.shape[0]
        M = _base(A)
        levels = amg_setup(M.indptr, M.indices, M.data, A.x, A.y, float(A.h), AMG_MAX_COARSE)
        if levels[5].shape[0] and levels[5][0, 0] < 0:
            self.levels = None
            raise PressureSolveError(
                f"PPE solve: the coarsest aggregation matrix is not positive definite ({m} unknowns): "
                "a fluid region with no free-surface particle and no compressibility term?"
            )
        if len(levels[4]):
            xmin, ymin, width, height, table = cell_map(A.x, A.y, float(A.h), levels[4][0])
            self.cells = (xmin, ymin, float(A.h), width, height, table)
        self.levels, self.fresh, self.least, self.extra = levels, True, PPE_MAXITER, 0
        self.builds += 1
        return levels + (self.omega,)

    def record(self, iterations):
        """Count a solve's iterations against the fewest of any solve on the hierarchy."""
        self.least = min(self.least, iterations)
        self.extra += iterations - self.least


def _base(A):
    """The matrix the hierarchy is built on: A's near part where it has one."""
    return A if A.near is None else A.near


PRECONDITIONERS = ("amg", "mic0", "ic0", "jacobi")


def solve(
    A,
    b,
    p0=None,
    rtol=PPE_RTOL,
    maxiter=PPE_MAXITER,
    preconditioner=PPE_PRECONDITIONER,
    omega=None,
    multigrid=None,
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
        Aggregation multigrid V-cycle (``amg_setup``, ``vcycle``), modified incomplete
        Cholesky MIC(0), incomplete Cholesky IC(0), or diagonal (Jacobi).
    omega : float, optional
        Coarse over-correction of "amg" (settings.AMG_OMEGA) or modification weight of
        "mic0" (settings.MIC_OMEGA).
    multigrid : Multigrid, optional
        For "amg": the hierarchy kept from earlier solves (see ``Multigrid``); by
        default one is built for this solve alone.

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
        inv_diag = 1.0 / diagonal(A.indptr, A.indices, A.data)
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
        if multigrid is None:
            multigrid = Multigrid(omega)
        mg = multigrid.preconditioner(A)
    if m == 0:
        return p, 0, 0.0
    p_start = p.copy() if mode == 2 and not multigrid.fresh else None
    it, res, status = _pcg(
        A.indptr, A.indices, A.data, b, p, float(rtol), int(maxiter), mode, ic, mg, inv_diag
    )
    if status != 0 and p_start is not None:  # a kept hierarchy: once more on a fresh one
        p = p_start
        mg = multigrid.build(A)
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
    if mode == 2:
        multigrid.record(it)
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
