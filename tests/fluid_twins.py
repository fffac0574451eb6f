"""Slow, obviously correct numpy twins of the fluid numba kernels, and particle sets.

Each twin builds the dense matrix of pair distances (O(N^2) memory: keep N below a few
thousand) and writes the equation of its kernel's docstring in array form. They share
no code with mpsfem.fluid apart from the constants in mpsfem.fluid.settings.
"""

import numpy as np

from mpsfem.fluid.settings import DIM, DUMMY, FLUID, KERNEL_A, KERNEL_B, WALL

# -- particle sets ------------------------------------------------------------------------


def lattice(x0, y0, nx, ny, l0):
    """Points x0 + a l0, y0 + b l0 for a < nx, b < ny (row-major in a)."""
    a, b = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    return x0 + a.ravel() * l0, y0 + b.ravel() * l0


def tank(l0, width, height, fluid_width, fluid_height, layers=3, lid=True):
    """A fluid block in the lower-left corner of a rectangular box of walls.

    The box interior is [0, width] x [0, height] with fluid particles at
    ((a + 1/2) l0, (b + 1/2) l0); one wall layer at l0/2 outside the interior and
    ``layers - 1`` dummy layers behind it, all on the same lattice (corners filled).
    ``lid`` closes the top. Returns x, y, kind (int8).
    """
    nfx = int(round(fluid_width / l0))
    nfy = int(round(fluid_height / l0))
    ntx = int(round(width / l0))
    nty = int(round(height / l0))
    xf, yf = lattice(0.5 * l0, 0.5 * l0, nfx, nfy, l0)
    # full lattice of the box and its walls, keep the wall/dummy shell only
    top = nty + layers if lid else nty + 1
    xb, yb = lattice((0.5 - layers) * l0, (0.5 - layers) * l0, ntx + 2 * layers, top + layers, l0)
    a = np.rint(xb / l0 - 0.5).astype(int)  # cell column, interior is 0 .. ntx-1
    b = np.rint(yb / l0 - 0.5).astype(int)
    inside = (a >= 0) & (a < ntx) & (b >= 0) & ((b < nty) | (not lid))
    depth = np.maximum.reduce([-a, a - (ntx - 1), -b, (b - (nty - 1)) if lid else -b])
    keep = ~inside
    xb, yb, depth = xb[keep], yb[keep], depth[keep]
    kind_b = np.where(depth == 1, WALL, DUMMY).astype(np.int8)
    x = np.concatenate([xf, xb])
    y = np.concatenate([yf, yb])
    kind = np.concatenate([np.full(xf.size, FLUID, np.int8), kind_b])
    return x, y, kind


def random_particles(
    rng, nx=26, ny=22, l0=0.01, jitter=0.2, wall_fraction=0.15, dummy_fraction=0.1
):
    """A jittered lattice in random order with random kinds, plus one pair at r = 0."""
    x, y = lattice(0.0, 0.0, nx, ny, l0)
    x = x + rng.uniform(-jitter, jitter, x.size) * l0
    y = y + rng.uniform(-jitter, jitter, y.size) * l0
    x = np.append(x, x[7])  # a coincident pair: r_ij = 0
    y = np.append(y, y[7])
    perm = rng.permutation(x.size)
    x, y = x[perm], y[perm]
    u = rng.uniform(size=x.size)
    kind = np.where(
        u < dummy_fraction, DUMMY, np.where(u < dummy_fraction + wall_fraction, WALL, FLUID)
    )
    return x, y, kind.astype(np.int8)


# -- twins --------------------------------------------------------------------------------


def pairs(x, y):
    """dx[i, j] = x_j - x_i, dy[i, j] = y_j - y_i, r2 = dx^2 + dy^2 (self pairs: inf)."""
    dx = x[None, :] - x[:, None]
    dy = y[None, :] - y[:, None]
    r2 = dx * dx + dy * dy
    np.fill_diagonal(r2, np.inf)
    return dx, dy, r2


def kernel(r, re):
    """w(r) = re / (0.85 r + 0.15 re) - 1 for r < re, else 0."""
    r = np.asarray(r, dtype=np.float64)
    out = np.zeros_like(r)
    inside = r < re
    out[inside] = re / (KERNEL_A * r[inside] + KERNEL_B * re) - 1.0
    return out


def weights(r2, re):
    """w_ij from the squared distances (0 outside re and on the diagonal)."""
    out = np.zeros_like(r2)
    inside = r2 < re * re
    out[inside] = kernel(np.sqrt(r2[inside]), re)
    return out


def neighbour_rows(x, y, kind, r, r_small, dummy_rows=False):
    """Brute force: for each i, (sorted j with r_ij < r_small, sorted j with r_small <= r_ij < r)."""
    _, _, r2 = pairs(x, y)
    rows = []
    for i in range(x.size):
        if kind[i] == DUMMY and not dummy_rows:
            rows.append((np.zeros(0, int), np.zeros(0, int)))
            continue
        small = np.flatnonzero(r2[i] < r_small * r_small)
        large = np.flatnonzero((r2[i] < r * r) & ~(r2[i] < r_small * r_small))
        rows.append((small, large))
    return rows


def number_density(x, y, kind, re):
    """n_i = sum_j w_ij over all j (rows of dummies are 0, as in the CSR list)."""
    _, _, r2 = pairs(x, y)
    n = weights(r2, re).sum(axis=1)
    return np.where(kind == DUMMY, 0.0, n)


def _field_weights(x, y, kind, re, skip_zero):
    dx, dy, r2 = pairs(x, y)
    wij = weights(r2, re)
    wij[:, kind == DUMMY] = 0.0
    wij[kind == DUMMY, :] = 0.0
    if skip_zero:
        wij[r2 == 0.0] = 0.0
    return dx, dy, r2, wij


def gradient(x, y, kind, p, re, n0):
    """<grad p>_i = d/n0 sum_j (p_i + p_j) / r_ij^2 (r_j - r_i) w_ij, non-dummy j, r_ij > 0."""
    dx, dy, r2, wij = _field_weights(x, y, kind, re, True)
    f = np.zeros_like(r2)
    nz = wij != 0.0
    f[nz] = (p[:, None] + p[None, :])[nz] / r2[nz] * wij[nz]
    return DIM / n0 * (f * dx).sum(axis=1), DIM / n0 * (f * dy).sum(axis=1)


def gradient_minimum(x, y, kind, p, re, n0):
    """<grad p>_i = d/n0 sum_j (p_j - p_hat_i) / r_ij^2 (r_j - r_i) w_ij, p_hat_i the minimum
    of p_i and of p_j over the same non-dummy j with 0 < r_ij < re."""
    dx, dy, r2, wij = _field_weights(x, y, kind, re, True)
    nz = wij != 0.0
    low = np.minimum(p, np.where(nz, p[None, :], np.inf).min(axis=1))
    f = np.zeros_like(r2)
    f[nz] = (p[None, :] - low[:, None])[nz] / r2[nz] * wij[nz]
    return DIM / n0 * (f * dx).sum(axis=1), DIM / n0 * (f * dy).sum(axis=1)


def gradient_correction(x, y, kind, re, n0, floor):
    """C_i = M_i^{-1}, M_i = d/n0 sum_j (r_ij r_ij^T) / r_ij^2 w_ij over non-dummy j with
    0 < r_ij < re; the identity where the smallest eigenvalue of M_i is below floor.
    Returns (cxx, cxy, cyy)."""
    dx, dy, r2, wij = _field_weights(x, y, kind, re, True)
    nz = wij != 0.0
    f = np.zeros_like(r2)
    f[nz] = wij[nz] / r2[nz]
    m = DIM / n0 * np.stack([np.stack([(f * dx * dx).sum(1), (f * dx * dy).sum(1)], -1),
                             np.stack([(f * dx * dy).sum(1), (f * dy * dy).sum(1)], -1)], -2)
    ok = np.linalg.eigvalsh(m)[:, 0] >= floor
    c = np.tile(np.eye(2), (x.size, 1, 1))
    c[ok] = np.linalg.inv(m[ok])
    return c[:, 0, 0], c[:, 0, 1], c[:, 1, 1]


def divergence(x, y, kind, u, v, re, n0):
    """<div u>_i = d/n0 sum_j (u_j - u_i).(r_j - r_i) / r_ij^2 w_ij, non-dummy j, r_ij > 0;
    a wall i over fluid j only."""
    dx, dy, r2, wij = _field_weights(x, y, kind, re, True)
    solid = kind != FLUID
    wij = np.where(solid[:, None] & solid[None, :], 0.0, wij)
    du = u[None, :] - u[:, None]
    dv = v[None, :] - v[:, None]
    f = np.zeros_like(r2)
    nz = wij != 0.0
    f[nz] = (du * dx + dv * dy)[nz] / r2[nz] * wij[nz]
    return DIM / n0 * f.sum(axis=1)


def laplacian(x, y, kind, phi, re, n0, lam):
    """<lap phi>_i = 2d/(n0 lambda) sum_j (phi_j - phi_i) w_ij, non-dummy j."""
    _, _, _, wij = _field_weights(x, y, kind, re, False)
    return 2 * DIM / (n0 * lam) * ((phi[None, :] - phi[:, None]) * wij).sum(axis=1)


def asymmetry(x, y, kind, re, n0):
    """<F>_i = d/n0 sum_j (r_i - r_j)/|r_ij| w_ij over all j, r_ij > 0 (dummy rows 0)."""
    dx, dy, r2 = pairs(x, y)
    wij = weights(r2, re)
    wij[r2 == 0.0] = 0.0
    f = np.zeros_like(r2)
    nz = wij != 0.0
    f[nz] = wij[nz] / np.sqrt(r2[nz])
    fx = DIM / n0 * (-f * dx).sum(axis=1)
    fy = DIM / n0 * (-f * dy).sum(axis=1)
    fx[kind == DUMMY] = 0.0
    fy[kind == DUMMY] = 0.0
    return fx, fy


def free_surface(x, y, kind, n, re, n0, f0, beta_low, beta_high, alpha):
    """1 where n < beta_low n0, or beta_low n0 <= n < beta_high n0 and |F| > alpha f0,
    or i is fluid with no wall/dummy j at r_ij < re, n >= beta_high n0, |F| > f0 and no
    j at r_ij < re within 45 degrees of F."""
    fx, fy = asymmetry(x, y, kind, re, n0)
    f2 = fx**2 + fy**2
    dx, dy, r2 = pairs(x, y)
    near = r2 < re * re
    r = np.sqrt(np.where(near, r2, 0.0))
    walled = (near & (kind != FLUID)[None, :]).any(axis=1)
    ahead = near & (dx * fx[:, None] + dy * fy[:, None] > r * np.sqrt(0.5 * f2)[:, None])
    band = (n >= beta_low * n0) & (n < beta_high * n0)
    dense = (n >= beta_high * n0) & (kind == FLUID) & ~walled & ~ahead.any(axis=1)
    flag = (n < beta_low * n0) | (band & (f2 > (alpha * f0) ** 2)) | (dense & (f2 > f0**2))
    return np.where(kind == DUMMY, 0, flag).astype(np.int8)


def ppe_matrix(x, y, kind, surface, re, n0, lam, diagonal=0.0, near=None):
    """Dense A over the unknowns (non-dummy, non-surface, ascending index):
    a_ii = c sum_{non-dummy j} w_ij + diagonal, a_ij = -c w_ij, c = 2d/(n0 lambda).
    With ``near`` (a radius): its near part instead, the couplings between unknowns at
    r_ij >= near set to 0 and their weight taken off the diagonal."""
    _, _, r2, wij = _field_weights(x, y, kind, re, False)
    c = 2 * DIM / (n0 * lam)
    unknown = np.flatnonzero((kind != DUMMY) & (surface == 0))
    a = -c * wij[np.ix_(unknown, unknown)]
    diag = c * wij[unknown].sum(axis=1) + diagonal
    if near is not None:
        far = r2[np.ix_(unknown, unknown)] >= near * near
        diag -= np.where(far, -a, 0.0).sum(axis=1)
        a[far] = 0.0
    a[np.diag_indices_from(a)] = diag
    return a, unknown


def incomplete_lu(a, pattern, omega):
    """Dense IKJ incomplete LU restricted to ``pattern`` (Saad 2003, Alg. 10.4); fill
    outside the pattern is dropped and omega times it subtracted from the diagonal
    (MILU, Gustafsson 1978). Returns L (unit, strictly below) + U (on and above) in one."""
    a = np.array(a, dtype=np.float64)
    n = a.shape[0]
    for i in range(1, n):
        for k in range(i):
            if not pattern[i, k]:
                continue
            a[i, k] /= a[k, k]
            for jj in range(k + 1, n):
                if a[k, jj] == 0.0 and not pattern[k, jj]:
                    continue
                if pattern[i, jj]:
                    a[i, jj] -= a[i, k] * a[k, jj]
                else:
                    a[i, i] -= omega * a[i, k] * a[k, jj]
    return np.where(pattern, a, 0.0)
