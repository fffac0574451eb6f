"""Pressure Poisson equation (PPE) of the semi-implicit MPS step, in numba.

Modules by role: ``assembly`` (mixed source term, unknowns, CSR matrix, right-hand side,
scatter back to the particles), ``preconditioners`` (aggregation multigrid, incomplete
Cholesky), ``krylov`` (preconditioned conjugate gradients: ``solve``) and ``sparse`` (the
CSR type and the kernels they share). The names a fluid step needs are imported here::

    row, particle = pressure.unknowns(kind, surface, order)
    A = pressure.assemble(x, y, kind, row, particle, start, end, j, re, n0, lam)
    multigrid = pressure.Multigrid()  # one per run: the hierarchy kept across steps
    p, iterations, residual = pressure.solve(A, pressure.rhs(source, particle), p_last,
                                             multigrid=multigrid)
"""

from mpsfem.fluid.pressure.assembly import (
    assemble,
    compressibility_diagonal,
    mixed_source,
    rhs,
    scatter,
    unknowns,
)
from mpsfem.fluid.pressure.krylov import PRECONDITIONERS, Multigrid, PressureSolveError, solve
from mpsfem.fluid.pressure.sparse import CSR

__all__ = [
    "CSR",
    "Multigrid",
    "PRECONDITIONERS",
    "PressureSolveError",
    "assemble",
    "compressibility_diagonal",
    "mixed_source",
    "rhs",
    "scatter",
    "solve",
    "unknowns",
]
