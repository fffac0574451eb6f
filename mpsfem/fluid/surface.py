"""Free-surface detection of the improved MPS: number density together with the
asymmetry of the neighbour arrangement.

A fluid or wall particle i is on the free surface when

* n_i < beta_low n0 (clearly depleted neighbourhood), or
* beta_low n0 <= n_i < beta_high n0 and |<F>_i| > alpha |F|^0 (depleted and one-sided), or
* i is a fluid particle with no wall or dummy particle within re, n_i >= beta_high n0,
  |<F>_i| > |F|^0 (dense but more one-sided than a particle on a flat free surface) and no
  neighbour within re lies within 45 degrees of the direction of <F>_i (open on that side),

with the asymmetry vector <F>_i (``asymmetry``) and |F|^0 its value for a particle on the
flat free surface of the initial lattice (``asymmetry_reference``). Other particles are
interior. Dummy particles are never surface particles.

The third test catches a surface particle pressed against the row below it (a compressed
free surface: n reaches beta_high n0 while all its neighbours lie on one side), which the
number density alone would take for interior and load with the pressure of the fluid
under it. The open side keeps it off a particle inside the fluid whose neighbours are
merely crowded on one side: flagged there, its p = 0 would draw the fluid in and hold
the flag (measured: a surface particle carried down into still water kept it and sank
to mid-depth). It is kept off particles with a wall in reach: there the wall's particles fill
the neighbourhood and the asymmetry measures the wall's geometry (a corner, a face's
end), not a free surface.
Surface particles take the Dirichlet condition p = 0 in the pressure Poisson equation.

Thresholds (``mpsfem.fluid.settings``): alpha = SURFACE_F_RATIO = 0.9 (Zhang & Wan, the
MLParticle-SJTU criterion |<F>_i| > 0.9 |F|^0); beta_high = SURFACE_N_HIGH = 0.97
(Koshizuka & Oka 1996); beta_low = SURFACE_N_LOW = 0.80 (the two-threshold band of
Khayyer, Gotoh & Shao 2009 and Lee et al. 2011, in which the neighbour arrangement
decides).

On the square lattice at re = 2.1 l0 (n0 = 4.916): the top row of a block has
n = 0.672 n0 (surface by number density), the row below 0.991 n0 (interior), and
|F|^0 = 0.5648; the band test decides for disordered particles near the surface.
"""

import math

import numba
import numpy as np

from mpsfem.fluid.operators import w
from mpsfem.fluid.settings import (
    DIM,
    DUMMY,
    FLUID,
    KERNEL_A,
    KERNEL_B,
    SURFACE_F_RATIO,
    SURFACE_N_HIGH,
    SURFACE_N_LOW,
)


@numba.njit(parallel=True, cache=True)
def asymmetry(x, y, start, end, j, re, n0):
    r"""Asymmetry vector of the neighbour arrangement (MLParticle-SJTU, Zhang & Wan)

    .. math:: \langle \mathbf F \rangle_i = \frac{d}{n^0} \sum_{j \ne i}
              \frac{\mathbf r_i - \mathbf r_j}{|\mathbf r_i - \mathbf r_j|}
              w(|\mathbf r_i - \mathbf r_j|)

    over all neighbours (dummies included: they are geometry) with 0 < r_ij < re.
    Near zero inside the fluid; points out of the fluid at its surface. Returns (Fx, Fy).
    """
    n = x.size
    fx = np.zeros(n)
    fy = np.zeros(n)
    c = DIM / n0
    for i in numba.prange(n):
        sx, sy = _asymmetry_sum(x, y, i, start, end, j, re)
        fx[i] = c * sx
        fy[i] = c * sy
    return fx, fy


@numba.njit(cache=True, inline="always")
def _asymmetry_sum(x, y, i, start, end, j, re):
    """sum_j (r_i - r_j) / |r_ij| w(|r_ij|) over the row of i (0 < r_ij < re)."""
    sx = 0.0
    sy = 0.0
    re2 = re * re
    for q in range(start[i], end[i]):
        k = j[q]
        dx = x[i] - x[k]
        dy = y[i] - y[k]
        r2 = dx * dx + dy * dy
        if r2 < re2 and r2 > 0.0:
            r = math.sqrt(r2)
            f = w(r, re) / r
            sx += f * dx
            sy += f * dy
    return sx, sy


def asymmetry_reference(l0, re, n0, dim=DIM):
    r"""|F|^0: the asymmetry |<F>| of a particle on the flat free surface of a lattice.

    The particle sits in the top row of a half-plane of the square lattice of spacing
    l0 (neighbours at l0 (k_1, k_2) with k_2 < 0, or k_2 = 0 and k_1 != 0), so

    .. math:: |F|^0 = \frac{d}{n^0} \sum_{k_2 \le 0,\, k \ne 0,\, |k| l_0 < r_e}
              \frac{-k_2}{|k|} w(|k| l_0).

    2D only (dim = 2).
    """
    if dim != 2:
        raise NotImplementedError("asymmetry_reference is written for 2D")
    kmax = int(math.ceil(re / l0)) + 1
    k1, k2 = np.meshgrid(np.arange(-kmax, kmax + 1), np.arange(-kmax, 1), indexing="ij")
    k1 = k1.ravel().astype(np.float64)
    k2 = k2.ravel().astype(np.float64)
    keep = (k1 != 0) | (k2 != 0)
    k1, k2 = k1[keep], k2[keep]
    kk = np.sqrt(k1 * k1 + k2 * k2)
    r = l0 * kk
    inside = r < re
    wr = re / (KERNEL_A * r[inside] + KERNEL_B * re) - 1.0
    fy = dim / n0 * np.sum(-k2[inside] / kk[inside] * wr)
    fx = dim / n0 * np.sum(-k1[inside] / kk[inside] * wr)
    return float(math.hypot(fx, fy))


def free_surface(
    x,
    y,
    kind,
    n,
    start,
    end,
    j,
    re,
    n0,
    f0,
    beta_low=SURFACE_N_LOW,
    beta_high=SURFACE_N_HIGH,
    alpha=SURFACE_F_RATIO,
):
    """Free-surface flags (int8: 1 surface, 0 not) of all particles; see the module.

    ``n`` is the number density at radius ``re`` (the small radius), ``f0`` is
    ``asymmetry_reference(l0, re, n0)``; (start, end, j) is the small-radius neighbour
    triple. The asymmetry vector is evaluated only for particles with n_i >= beta_low n0.
    """
    if not (0.0 < beta_low <= beta_high):
        raise ValueError(
            f"surface thresholds need 0 < beta_low <= beta_high, got {beta_low}, {beta_high}"
        )
    return _free_surface(
        x,
        y,
        kind,
        n,
        start,
        end,
        j,
        float(re),
        float(n0),
        float(f0),
        float(beta_low),
        float(beta_high),
        float(alpha),
    )


@numba.njit(parallel=True, cache=True)
def _free_surface(x, y, kind, n, start, end, j, re, n0, f0, beta_low, beta_high, alpha):
    r"""Flag i when n_i < beta_low n0, when beta_low n0 <= n_i < beta_high n0 and
    |<F>_i| > alpha |F|^0, or when i is fluid with no wall or dummy within re,
    n_i >= beta_high n0, |<F>_i| > |F|^0 and open along <F>_i (see the module)."""
    m = x.size
    flag = np.zeros(m, np.int8)
    c = DIM / n0
    limit2 = (alpha * f0) ** 2
    dense2 = f0 * f0
    for i in numba.prange(m):
        if kind[i] == DUMMY:
            continue
        ni = n[i]
        if ni < beta_low * n0:
            flag[i] = 1
        elif ni < beta_high * n0:
            sx, sy = _asymmetry_sum(x, y, i, start, end, j, re)
            if (c * sx) ** 2 + (c * sy) ** 2 > limit2:
                flag[i] = 1
        elif kind[i] == FLUID:  # |F| > |F|^0 is rare among dense particles: tested first
            sx, sy = _asymmetry_sum(x, y, i, start, end, j, re)
            if ((c * sx) ** 2 + (c * sy) ** 2 > dense2
                    and _fluid_only(x, y, kind, i, start, end, j, re)
                    and _open(x, y, i, start, end, j, re, sx, sy)):
                flag[i] = 1
    return flag


@numba.njit(cache=True, inline="always")
def _open(x, y, i, start, end, j, re, fx, fy):
    """True when no neighbour j (0 < r_ij < re) lies within 45 degrees of the direction
    (fx, fy) from i: (r_j - r_i) . f <= |r_j - r_i| |f| cos 45."""
    re2 = re * re
    limit = math.sqrt(0.5 * (fx * fx + fy * fy))
    for q in range(start[i], end[i]):
        k = j[q]
        dx = x[k] - x[i]
        dy = y[k] - y[i]
        r2 = dx * dx + dy * dy
        if r2 < re2 and r2 > 0.0 and dx * fx + dy * fy > math.sqrt(r2) * limit:
            return False
    return True


@numba.njit(cache=True, inline="always")
def _fluid_only(x, y, kind, i, start, end, j, re):
    """True when no wall or dummy particle lies within re of i (0 <= r_ij < re)."""
    re2 = re * re
    for q in range(start[i], end[i]):
        k = j[q]
        if kind[k] != FLUID:
            dx = x[i] - x[k]
            dy = y[i] - y[k]
            if dx * dx + dy * dy < re2:
                return False
    return True
