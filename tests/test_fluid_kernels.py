"""Fluid kernels: every numba kernel against its numpy twin (tests/fluid_twins.py), thread
independence, and the physics of the operators on a lattice.

Run ``python tests/test_fluid_kernels.py`` for the timing benchmark of the ~15,000
particle dam-break tank (not a test).
"""

import os
import sys

import numba
import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(__file__))

import fluid_twins as twin  # noqa: E402
from mpsfem.fluid import neighbours, operators, pressure, surface  # noqa: E402
from mpsfem.fluid import settings as S  # noqa: E402
from mpsfem.fluid.pressure import preconditioners, sparse  # noqa: E402

RTOL = 1e-12
L0 = 0.01
RE_S = S.RE_NUMBER_DENSITY * L0
RE_L = S.RE_LAPLACIAN * L0


def close(a, b, rtol=RTOL):
    """Agreement to rtol relative to the largest magnitude of the reference."""
    a = np.asarray(a)
    b = np.asarray(b)
    scale = max(np.abs(b).max(), 1e-300)
    np.testing.assert_allclose(a, b, rtol=0, atol=rtol * scale)


@pytest.fixture(scope="module")
def cloud():
    """Jittered lattice in random order with random kinds and one coincident pair."""
    rng = np.random.default_rng(12)
    x, y, kind = twin.random_particles(rng)
    nb = neighbours.build(x, y, kind, RE_L, RE_S)
    return dict(x=x, y=y, kind=kind, nb=nb)


@pytest.fixture(scope="module")
def ref():
    n0s, lams = operators.reference_lattice(L0, RE_S)
    n0l, laml = operators.reference_lattice(L0, RE_L)
    return dict(
        n0s=n0s, lams=lams, n0l=n0l, laml=laml, f0=surface.asymmetry_reference(L0, RE_S, n0s)
    )


@pytest.fixture(scope="module")
def box():
    """A tank of l0 = 0.01: 30 x 20 fluid block in a 40 x 30 box with walls and lid."""
    x, y, kind = twin.tank(L0, 0.40, 0.30, 0.30, 0.20)
    nb = neighbours.build(x, y, kind, RE_L, RE_S)
    return dict(x=x, y=y, kind=kind, nb=nb)


# -- neighbour list ---------------------------------------------------------------------


def test_neighbours_match_brute_force(cloud):
    x, y, kind, nb = cloud["x"], cloud["y"], cloud["kind"], cloud["nb"]
    rows = twin.neighbour_rows(x, y, kind, RE_L, RE_S)
    for i, (small, large) in enumerate(rows):
        a, s, b = nb.offsets[i], nb.split[i], nb.offsets[i + 1]
        assert np.array_equal(np.sort(nb.j[a:s]), small), i
        assert np.array_equal(np.sort(nb.j[s:b]), large), i
    assert nb.size == sum(len(s) + len(lg) for s, lg in rows)


def test_neighbours_dummy_rows_and_symmetry(cloud):
    x, y, kind = cloud["x"], cloud["y"], cloud["kind"]
    nb = neighbours.build(x, y, kind, RE_L, RE_S, dummy_rows=True)
    rows = twin.neighbour_rows(x, y, kind, RE_L, RE_S, dummy_rows=True)
    pairs = set()
    for i, (small, large) in enumerate(rows):
        row = nb.j[nb.offsets[i] : nb.offsets[i + 1]]
        assert np.array_equal(np.sort(row), np.sort(np.concatenate([small, large])))
        pairs.update((i, int(k)) for k in row)
    assert all((k, i) in pairs for i, k in pairs)  # the list is symmetric


def test_neighbours_reject_runaway_particle():
    x = np.array([0.0, 0.01, 1e6])
    y = np.zeros(3)
    with pytest.raises(ValueError, match="left the domain"):
        neighbours.build(x, y, np.zeros(3, np.int8), RE_L, RE_S)


# -- operators against their twins --------------------------------------------------------


def test_kernel_values():
    r = np.array([0.0, 0.5, 1.0, 2.0, 2.1, 3.0]) * L0
    got = np.array([operators.w(ri, RE_S) for ri in r])
    close(got, twin.kernel(r, RE_S))
    assert got[0] == pytest.approx(1 / 0.15 - 1) and got[-2] == 0.0 and got[-1] == 0.0


def test_number_density_twin(cloud, ref):
    x, y, kind, nb = cloud["x"], cloud["y"], cloud["kind"], cloud["nb"]
    close(operators.number_density(x, y, *nb.small, RE_S), twin.number_density(x, y, kind, RE_S))
    close(operators.number_density(x, y, *nb.large, RE_L), twin.number_density(x, y, kind, RE_L))


def test_gradient_divergence_laplacian_twins(cloud, ref):
    x, y, kind, nb = cloud["x"], cloud["y"], cloud["kind"], cloud["nb"]
    rng = np.random.default_rng(21)
    p = rng.normal(size=x.size)
    u = rng.normal(size=x.size)
    v = rng.normal(size=x.size)
    kept = kind != S.DUMMY
    for kernel, slow in ((operators.gradient, twin.gradient),
                         (operators.gradient_minimum, twin.gradient_minimum)):
        gx, gy = kernel(x, y, kind, p, *nb.small, RE_S, ref["n0s"])
        tx, ty = slow(x, y, kind, p, RE_S, ref["n0s"])
        close(gx[kept], tx[kept])
        close(gy[kept], ty[kept])
    d = operators.divergence(x, y, kind, u, v, *nb.small, RE_S, ref["n0s"])
    close(d[kept], twin.divergence(x, y, kind, u, v, RE_S, ref["n0s"])[kept])
    floor = S.GRADIENT_CORRECTION_FLOOR
    got = operators.gradient_correction(x, y, kind, *nb.small, RE_S, ref["n0s"], floor)
    want = twin.gradient_correction(x, y, kind, RE_S, ref["n0s"], floor)
    for a, b in zip(got, want):
        close(a[kept], b[kept])
    assert 0 < np.sum(want[0][kept] != 1.0) < kept.sum()  # both branches are exercised
    lap = operators.laplacian(x, y, kind, p, *nb.large, RE_L, ref["n0l"], ref["laml"])
    close(lap[kept], twin.laplacian(x, y, kind, p, RE_L, ref["n0l"], ref["laml"])[kept])


def test_operators_with_skin_list_match(cloud, ref):
    """A list built with a skin, used at displaced positions, gives the exact operators."""
    x, y, kind = cloud["x"], cloud["y"], cloud["kind"]
    rng = np.random.default_rng(22)
    skin = 0.3 * L0
    nb = neighbours.build(x, y, kind, RE_L + skin, RE_S + skin)
    xm = x + rng.uniform(-0.5, 0.5, x.size) * 0.5 * skin
    ym = y + rng.uniform(-0.5, 0.5, y.size) * 0.5 * skin
    close(
        operators.number_density(xm, ym, *nb.small, RE_S), twin.number_density(xm, ym, kind, RE_S)
    )
    phi = rng.normal(size=x.size)
    kept = kind != S.DUMMY
    close(
        operators.laplacian(xm, ym, kind, phi, *nb.large, RE_L, ref["n0l"], ref["laml"])[kept],
        twin.laplacian(xm, ym, kind, phi, RE_L, ref["n0l"], ref["laml"])[kept],
    )


def test_asymmetry_and_surface_twins(cloud, ref):
    x, y, kind, nb = cloud["x"], cloud["y"], cloud["kind"], cloud["nb"]
    fx, fy = surface.asymmetry(x, y, *nb.small, RE_S, ref["n0s"])
    tx, ty = twin.asymmetry(x, y, kind, RE_S, ref["n0s"])
    close(fx, tx)
    close(fy, ty)
    n = operators.number_density(x, y, *nb.small, RE_S)
    # thresholds chosen so that all four branches occur in the jittered cloud
    for lo, hi in [(S.SURFACE_N_LOW, S.SURFACE_N_HIGH), (0.5, 1.2), (0.5, 0.9)]:
        flag = surface.free_surface(x, y, kind, n, *nb.small, RE_S, ref["n0s"], ref["f0"], lo, hi)
        want = twin.free_surface(
            x, y, kind, n, RE_S, ref["n0s"], ref["f0"], lo, hi, S.SURFACE_F_RATIO
        )
        assert np.array_equal(flag, want)
    band = (n >= 0.5 * ref["n0s"]) & (n < 1.2 * ref["n0s"]) & (kind != S.DUMMY)
    assert band.sum() > 10
    # the dense branch (n >= beta_high n0, fluid-only row, |F| > |F|^0) occurs
    flag = surface.free_surface(x, y, kind, n, *nb.small, RE_S, ref["n0s"], ref["f0"], 0.5, 0.9)
    dense = (n >= 0.9 * ref["n0s"]) & (kind == S.FLUID)
    assert 0 < (flag[dense] == 1).sum() < dense.sum()


def test_unknowns_numbering(cloud):
    x, y, kind, nb = cloud["x"], cloud["y"], cloud["kind"], cloud["nb"]
    flag = (np.arange(x.size) % 7 == 0).astype(np.int8)
    want = np.flatnonzero((kind != S.DUMMY) & (flag == 0))
    row, particle = pressure.unknowns(kind, flag)
    assert np.array_equal(particle, want) and np.array_equal(row[particle], np.arange(want.size))
    row, particle = pressure.unknowns(kind, flag, nb.order)
    assert np.array_equal(np.sort(particle), want) and np.array_equal(
        row[particle], np.arange(want.size)
    )
    assert np.array_equal(particle, nb.order[np.isin(nb.order, want)])
    assert np.all(row[(kind == S.DUMMY) | (flag == 1)] == -1)
    # the cell order is a permutation that visits cells row by row
    assert np.array_equal(np.sort(nb.order), np.arange(x.size))


def test_ppe_matrix_twin_and_symmetry(cloud, ref):
    x, y, kind, nb = cloud["x"], cloud["y"], cloud["kind"], cloud["nb"]
    n = operators.number_density(x, y, *nb.small, RE_S)
    flag = surface.free_surface(x, y, kind, n, *nb.small, RE_S, ref["n0s"], ref["f0"])
    row, particle = pressure.unknowns(kind, flag)
    for diag in (0.0, pressure.compressibility_diagonal(1000.0, 1e-4)):
        a = pressure.assemble(
            x, y, kind, row, particle, *nb.large, RE_L, ref["n0l"], ref["laml"], diag
        )
        dense = a.to_scipy().toarray()
        want, unknown = twin.ppe_matrix(x, y, kind, flag, RE_L, ref["n0l"], ref["laml"], diag)
        assert np.array_equal(unknown, particle)
        close(dense, want)
        assert np.array_equal(dense, dense.T)  # symmetric to the last bit


def test_ppe_near_part_twin_row_sums_and_bound(cloud, ref):
    """The near part A_s the multigrid is built on: the twin's (couplings at r >= AMG_NEAR
    re dropped, their weight off the diagonal), symmetric to the last bit, with the row
    sums of A, fewer couplings, and A - A_s positive semi-definite (A_s <= A)."""
    x, y, kind, nb = cloud["x"], cloud["y"], cloud["kind"], cloud["nb"]
    n = operators.number_density(x, y, *nb.small, RE_S)
    flag = surface.free_surface(x, y, kind, n, *nb.small, RE_S, ref["n0s"], ref["f0"])
    row, particle = pressure.unknowns(kind, flag)
    a = pressure.assemble(x, y, kind, row, particle, *nb.large, RE_L, ref["n0l"], ref["laml"])
    full = a.to_scipy().toarray()
    near = a.near.to_scipy().toarray()
    want, _ = twin.ppe_matrix(x, y, kind, flag, RE_L, ref["n0l"], ref["laml"],
                              near=S.AMG_NEAR * RE_L)
    close(near, want)
    assert np.array_equal(near, near.T)
    np.testing.assert_allclose(near.sum(axis=1), full.sum(axis=1), rtol=0,
                               atol=1e-12 * np.abs(full).max())
    assert 0 < a.near.indptr[-1] < 0.7 * a.indptr[-1]
    gap = np.linalg.eigvalsh(full - near)
    assert gap.min() > -1e-12 * np.abs(full).max() and gap.max() > 0.0


# -- thread independence ----------------------------------------------------------------


def _everything(x, y, kind, ref, rng_seed=3):
    rng = np.random.default_rng(rng_seed)
    nb = neighbours.build(x, y, kind, RE_L, RE_S)
    n = operators.number_density(x, y, *nb.small, RE_S)
    p = rng.normal(size=x.size)
    g = operators.gradient(x, y, kind, p, *nb.small, RE_S, ref["n0s"])
    gm = operators.gradient_minimum(x, y, kind, p, *nb.small, RE_S, ref["n0s"])
    gc = operators.gradient_correction(x, y, kind, *nb.small, RE_S, ref["n0s"],
                                       S.GRADIENT_CORRECTION_FLOOR)
    d = operators.divergence(x, y, kind, p, -p, *nb.small, RE_S, ref["n0s"])
    lap = operators.laplacian(x, y, kind, p, *nb.large, RE_L, ref["n0l"], ref["laml"])
    flag = surface.free_surface(x, y, kind, n, *nb.small, RE_S, ref["n0s"], ref["f0"])
    row, particle = pressure.unknowns(kind, flag)
    a = pressure.assemble(x, y, kind, row, particle, *nb.large, RE_L, ref["n0l"], ref["laml"])
    b = a.to_scipy() @ rng.normal(size=particle.size)
    sol = [
        pressure.solve(a, b, rtol=1e-10, preconditioner=pc)[0] for pc in pressure.PRECONDITIONERS
    ]
    return [
        nb.offsets,
        nb.split,
        nb.j,
        n,
        g[0],
        g[1],
        gm[0],
        gm[1],
        *gc,
        d,
        lap,
        flag,
        a.indptr,
        a.indices,
        a.data,
    ] + sol


def test_results_independent_of_thread_count(box, ref):
    x, y, kind = box["x"], box["y"], box["kind"]
    before = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = _everything(x, y, kind, ref)
        numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
        two = _everything(x, y, kind, ref)
    finally:
        numba.set_num_threads(before)
    for a, b in zip(one, two):
        assert np.array_equal(a, b)  # bitwise: every sum has a fixed order


# -- physics on a lattice ---------------------------------------------------------------


@pytest.fixture(scope="module")
def block():
    """A 40 x 40 fluid lattice; 'interior' = farther than 4.0 l0 from its edge."""
    x, y = twin.lattice(0.0, 0.0, 40, 40, L0)
    kind = np.zeros(x.size, np.int8)
    nb = neighbours.build(x, y, kind, RE_L, RE_S)
    m = 4.0 * L0 + 1e-9
    interior = (x > x.min() + m) & (x < x.max() - m) & (y > y.min() + m) & (y < y.max() - m)
    return dict(x=x, y=y, kind=kind, nb=nb, interior=interior)


def test_reference_values(ref):
    # w(1), w(sqrt 2), w(2) at re = 2.1 l0, each 4 times
    wr = 2.1 / (0.85 * np.array([1.0, np.sqrt(2.0), 2.0]) + 0.15 * 2.1) - 1.0
    assert ref["n0s"] == pytest.approx(4 * wr.sum(), rel=1e-14)
    assert ref["lams"] == pytest.approx(
        4 * (wr * [1.0, 2.0, 4.0]).sum() * L0**2 / ref["n0s"], rel=1e-14
    )


def test_number_density_interior_equals_n0(block, ref):
    b = block
    n = operators.number_density(b["x"], b["y"], *b["nb"].small, RE_S)
    close(n[b["interior"]], np.full(b["interior"].sum(), ref["n0s"]), 1e-13)
    nl = operators.number_density(b["x"], b["y"], *b["nb"].large, RE_L)
    close(nl[b["interior"]], np.full(b["interior"].sum(), ref["n0l"]), 1e-13)


def test_laplacian_of_quadratic_is_4(block, ref):
    b = block
    phi = (b["x"] - 0.13) ** 2 + (b["y"] + 0.07) ** 2
    lap = operators.laplacian(
        b["x"], b["y"], b["kind"], phi, *b["nb"].large, RE_L, ref["n0l"], ref["laml"]
    )
    err = np.abs(lap[b["interior"]] - 4.0).max() / 4.0
    print(f"\nLaplacian of x^2 + y^2 on the interior lattice: max relative error {err:.2e}")
    assert err < 1e-8  # exact on a lattice: lambda is defined for it


def test_gradient_and_divergence_of_linear_fields(block, ref):
    b = block
    x, y, kind, nb, inner = b["x"], b["y"], b["kind"], b["nb"], b["interior"]
    p = 3.0 * x - 2.0 * y + 5.0
    gx, gy = operators.gradient(x, y, kind, p, *nb.small, RE_S, ref["n0s"])
    err = max(np.abs(gx[inner] - 3.0).max() / 3.0, np.abs(gy[inner] + 2.0).max() / 2.0)
    # (p_j - min p) = (p_j - p_i) + (p_i - min p): the second term meets a symmetric lattice
    mx, my = operators.gradient_minimum(x, y, kind, p, *nb.small, RE_S, ref["n0s"])
    err_min = max(np.abs(mx[inner] - 3.0).max() / 3.0, np.abs(my[inner] + 2.0).max() / 2.0)
    d = operators.divergence(x, y, kind, 2.0 * x + y, x - 0.5 * y, *nb.small, RE_S, ref["n0s"])
    err_d = np.abs(d[inner] - 1.5).max() / 1.5
    # jittered lattice: the (p_i + p_j) form is not zeroth-order consistent, its error is
    # 2 p_i d/n0 sum (r_ij / r_ij^2) w_ij ~ p_i / l0 x jitter (a repulsion, by design)
    rng = np.random.default_rng(5)
    xj = x + rng.uniform(-0.1, 0.1, x.size) * L0
    yj = y + rng.uniform(-0.1, 0.1, y.size) * L0
    nbj = neighbours.build(xj, yj, kind, RE_L, RE_S)
    errs = []
    for offset in (0.0, 5.0):
        xc, yc = xj - xj[inner].mean(), yj - yj[inner].mean()
        pj = 3.0 * xc - 2.0 * yc + offset
        gxj, gyj = operators.gradient(xj, yj, kind, pj, *nbj.small, RE_S, ref["n0s"])
        errs.append(
            np.sqrt((gxj[inner] - 3.0) ** 2 + (gyj[inner] + 2.0) ** 2).max() / np.hypot(3.0, 2.0)
        )
    print(
        f"\ngradient of a linear field on the interior lattice: max relative error {err:.1e}; "
        f"divergence {err_d:.1e}; on a lattice jittered by +-0.1 l0: {errs[0]:.2f} (p = 0 at the "
        f"block centre), {errs[1]:.1f} (p offset by 5 = 10 x its variation over the block)"
    )
    assert err < 1e-9 and err_d < 1e-9 and err_min < 1e-9


def test_gradient_correction_removes_the_shear_force_of_a_hydrostatic_field(block, ref):
    """On a lattice sheared by eps (x -> x + eps y) the hydrostatic p = rho g (H - y) has
    no horizontal gradient, but both gradients give -M_xy rho g horizontally in the
    interior (d/n0 sum (p_j - p_i) r_ij w / r^2 = -rho g (M_xy, M_yy); the sheared lattice
    is still centrosymmetric, so the repulsion parts cancel); M_xy = 0.23 eps at
    re = 2.1 l0, eps = 0.1: the restoring force of a distorted arrangement. With the
    corrective matrix: exactly (0, -rho g)."""
    b = block
    eps, rho_g = 0.1, 998.0 * 9.81
    x = b["x"] + eps * b["y"]
    y, kind, inner = b["y"], b["kind"], b["interior"]
    nb = neighbours.build(x, y, kind, RE_L, RE_S)
    p = rho_g * (y.max() - y)
    c = operators.gradient_correction(x, y, kind, *nb.small, RE_S, ref["n0s"],
                                      S.GRADIENT_CORRECTION_FLOOR)
    for kernel in (operators.gradient, operators.gradient_minimum):
        gx, gy = kernel(x, y, kind, p, *nb.small, RE_S, ref["n0s"])
        # M_xy from C = M^-1 (2 x 2: M_xy = -C_xy / det C)
        mxy = c[1][inner] / -(c[0][inner] * c[2][inner] - c[1][inner] ** 2)
        np.testing.assert_allclose(gx[inner], -rho_g * mxy, rtol=1e-9)
        assert np.abs(gx[inner]).min() > 0.2 * eps * rho_g
        cx, cy = c[0] * gx + c[1] * gy, c[1] * gx + c[2] * gy
        assert np.abs(cx[inner]).max() < 1e-9 * rho_g
        np.testing.assert_allclose(cy[inner], -rho_g, rtol=1e-9)


def test_surface_flags_top_row_only(box, ref):
    x, y, kind, nb = box["x"], box["y"], box["kind"], box["nb"]
    n = operators.number_density(x, y, *nb.small, RE_S)
    flag = surface.free_surface(x, y, kind, n, *nb.small, RE_S, ref["n0s"], ref["f0"])
    fluid = kind == S.FLUID
    # the block's free faces: its top row and its right column (the box is wider)
    top = fluid & (y > y[fluid].max() - 0.5 * L0)
    side = fluid & (x > x[fluid].max() - 0.5 * L0)
    assert np.array_equal(flag[fluid].astype(bool), (top | side)[fluid])
    # wall particles under the fluid are not surface; those above it in the empty box are
    wet = (kind == S.WALL) & (y < y[fluid].max() - 2.5 * L0) & (x < x[fluid].max() - 2.5 * L0)
    assert not flag[wet].any()
    assert flag[kind == S.WALL].any() and not flag[kind == S.DUMMY].any()


@pytest.mark.parametrize("shift, flagged", [((0.0, -0.5), True), ((0.5, 0.0), False)],
                         ids=["surface particle pressed down", "interior particle pushed aside"])
def test_dense_particles_are_surface_only_where_open(block, ref, shift, flagged):
    """Dense (n >= beta_high n0) and one-sided (|F| > |F|^0) in a fluid-only block: a
    particle of the top row pressed half a spacing into the row below is a surface
    particle (measured: n = 1.044 n0, |F| = 1.72 |F|^0, nothing above it); a particle in
    the middle pushed half a spacing aside is not (n = 1.165 n0, |F| = 1.32 |F|^0, with
    the fluid it was pushed towards within 45 degrees of F)."""
    b = block
    x, y, kind = b["x"].copy(), b["y"].copy(), b["kind"]
    row = y.max() if flagged else y.min() + 20 * L0
    i = int(np.flatnonzero(np.isclose(y, row) & np.isclose(x, x.min() + 20 * L0))[0])
    x[i] += shift[0] * L0
    y[i] += shift[1] * L0
    nb = neighbours.build(x, y, kind, RE_L, RE_S)
    n = operators.number_density(x, y, *nb.small, RE_S)
    fx, fy = surface.asymmetry(x, y, *nb.small, RE_S, ref["n0s"])
    assert n[i] >= S.SURFACE_N_HIGH * ref["n0s"] and np.hypot(fx[i], fy[i]) > ref["f0"]
    flag = surface.free_surface(x, y, kind, n, *nb.small, RE_S, ref["n0s"], ref["f0"])
    assert flag[i] == flagged


def test_asymmetry_of_flat_surface_equals_reference(block, ref):
    b = block
    fx, fy = surface.asymmetry(b["x"], b["y"], *b["nb"].small, RE_S, ref["n0s"])
    top = (b["y"] > b["y"].max() - 0.5 * L0) & (b["x"] > 3 * L0) & (b["x"] < b["x"].max() - 3 * L0)
    close(np.hypot(fx, fy)[top], np.full(top.sum(), ref["f0"]), 1e-12)
    assert np.abs(np.hypot(fx, fy)[b["interior"]]).max() < 1e-12


# -- the PPE ------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def ppe(box, ref):
    x, y, kind, nb = box["x"], box["y"], box["kind"], box["nb"]
    n = operators.number_density(x, y, *nb.small, RE_S)
    flag = surface.free_surface(x, y, kind, n, *nb.small, RE_S, ref["n0s"], ref["f0"])
    row, particle = pressure.unknowns(kind, flag)
    a = pressure.assemble(x, y, kind, row, particle, *nb.large, RE_L, ref["n0l"], ref["laml"])
    return dict(a=a, row=row, particle=particle, flag=flag, n=n)


def test_ppe_symmetric_and_diagonally_dominant(ppe, box):
    a = ppe["a"].to_scipy()
    assert (a != a.T).nnz == 0
    diag = a.diagonal()
    off = np.asarray(abs(a).sum(axis=1)).ravel() - diag
    assert np.all(diag >= off * (1 - 1e-14))
    assert np.all(a.data[a.indices != np.repeat(np.arange(a.shape[0]), np.diff(a.indptr))] <= 0)
    # strictly dominant exactly in rows with a surface neighbour
    x, y, kind, nb = box["x"], box["y"], box["kind"], box["nb"]
    part = ppe["particle"]

    def touches_surface(i):
        k = nb.j[nb.offsets[i] : nb.offsets[i + 1]]
        r = np.hypot(x[k] - x[i], y[k] - y[i])
        return bool((ppe["flag"][k] == 1)[r < RE_L * (1 - 1e-9)].any())  # w(r) not ~0

    has_surface = np.array([touches_surface(i) for i in part])
    strict = diag > off * (1 + 1e-12)
    assert np.array_equal(strict, has_surface)
    assert has_surface.any() and not has_surface.all()


def test_hydrostatic_source_solve_positive(ppe, box, ref):
    """A column compressed more with depth (n* > n0): since A is an M-matrix (A^-1 >= 0)
    the pressure comes out positive, growing with depth."""
    x, y, kind, nb = box["x"], box["y"], box["kind"], box["nb"]
    part = ppe["particle"]
    n_star = ref["n0s"] * (1.0 + 1e-3 * (y.max() - y) / (y.max() - y.min()))
    src = pressure.mixed_source(np.zeros(x.size), n_star, ref["n0s"], 1000.0, 1e-3)
    p, it, res = pressure.solve(ppe["a"], pressure.rhs(src, part))
    pf = pressure.scatter(p, part, x.size)
    fluid = (kind == S.FLUID) & (ppe["flag"] == 0)
    assert res <= S.PPE_RTOL and np.all(pf[fluid] > 0)
    col = fluid & (np.abs(x - x[fluid].min() - 10 * L0) < 0.5 * L0)
    order = np.argsort(y[col])
    assert np.all(np.diff(pf[col][order]) < 0)  # deeper is higher pressure


@pytest.mark.parametrize("pc", pressure.PRECONDITIONERS)
def test_ppe_manufactured_solution(ppe, pc):
    a = ppe["a"]
    m = a.shape[0]
    rng = np.random.default_rng(9)
    p_true = rng.normal(size=m) + 10.0
    b = a.to_scipy() @ p_true
    p, it, res = pressure.solve(a, b, rtol=1e-13, preconditioner=pc)
    assert res <= 1e-13
    close(p, p_true, 1e-7)
    # scipy's direct solve agrees
    import scipy.sparse.linalg as spla

    close(p, spla.spsolve(a.to_scipy().tocsc(), b), 1e-7)
    # warm start from the answer: no iteration; from near it: fewer
    _, it0, _ = pressure.solve(a, b, p0=p_true, rtol=1e-8, preconditioner=pc)
    _, itc, _ = pressure.solve(a, b, rtol=1e-8, preconditioner=pc)
    _, itw, _ = pressure.solve(
        a, b, p0=p_true * (1 + 1e-4 * rng.normal(size=m)), rtol=1e-8, preconditioner=pc
    )
    assert it0 == 0 and itw < itc


def test_ppe_solve_errors(ppe, box, ref):
    a = ppe["a"]
    b = np.ones(a.shape[0])
    with pytest.raises(pressure.PressureSolveError, match="did not converge"):
        pressure.solve(a, b, maxiter=3, preconditioner="jacobi")
    with pytest.raises(ValueError, match="unknown preconditioner"):
        pressure.solve(a, b, preconditioner="ilu")
    # no surface at all: singular (every row has zero row sum): not positive definite
    x, y, kind, nb = box["x"], box["y"], box["kind"], box["nb"]
    row, particle = pressure.unknowns(kind, np.zeros(x.size, np.int8))
    a0 = pressure.assemble(x, y, kind, row, particle, *nb.large, RE_L, ref["n0l"], ref["laml"])
    for pc in pressure.PRECONDITIONERS:
        with pytest.raises(pressure.PressureSolveError):
            pressure.solve(a0, np.ones(a0.shape[0]), preconditioner=pc, maxiter=300)
    # ...but the compressibility term makes it solvable
    diag = pressure.compressibility_diagonal(1000.0, 1e-4)
    a1 = pressure.assemble(
        x, y, kind, row, particle, *nb.large, RE_L, ref["n0l"], ref["laml"], diag
    )
    _, it, res = pressure.solve(a1, np.ones(a1.shape[0]))
    assert res <= S.PPE_RTOL


def test_linear_algebra_kernels(ppe):
    """spmv, dot, transpose, IC(0)/MIC(0) and the aggregation hierarchy against numpy."""
    a = ppe["a"]
    sa = a.to_scipy()
    m = a.shape[0]
    rng = np.random.default_rng(4)
    v = rng.normal(size=m)
    out = np.empty(m)
    sparse.spmv(a.indptr, a.indices, a.data, v, out)
    close(out, sa @ v)
    close(sparse.dot(v, out), np.dot(v, out), 1e-13)
    tp, ti, td = sparse.transpose(a.indptr, a.indices, a.data, m)
    st = sa.T.tocsr()
    st.sort_indices()
    assert (
        np.array_equal(tp, st.indptr)
        and np.array_equal(ti, st.indices)
        and np.array_equal(td, st.data)
    )
    # incomplete factorisations on a small principal block, against the dense twin
    k = 300
    sub = sa[:k, :k].tocsr()
    sub.sort_indices()
    dense = sub.toarray()
    for omega in (0.0, S.MIC_OMEGA):
        lu, diag = preconditioners.mic0(
            sub.indptr.astype(np.int64), sub.indices.astype(np.int32), sub.data, omega
        )
        want = twin.incomplete_lu(dense, dense != 0.0, omega)
        got = sub.copy()
        got.data = lu
        close(got.toarray(), want, 1e-12)
        assert np.array_equal(sub.indices[diag], np.arange(k))
    # aggregation: Galerkin coarse matrices P^T A P
    ptrs, inds, dats, invd, aggs, low = preconditioners.amg_setup(
        a.indptr, a.indices, a.data, a.x, a.y, a.h, 20
    )
    fine = sa.toarray()
    for lev in range(len(aggs)):
        agg = np.asarray(aggs[lev])
        p = np.zeros((agg.size, agg.max() + 1))
        p[np.arange(agg.size), agg] = 1.0
        coarse = twin_csr(ptrs[lev + 1], inds[lev + 1], dats[lev + 1])
        close(coarse, p.T @ fine @ p)
        close(np.asarray(invd[lev]), 1.0 / np.diag(fine))
        fine = coarse
    close(low @ low.T, fine)
    assert fine.shape[0] <= 20 and len(aggs) >= 3


def twin_csr(indptr, indices, data):
    import scipy.sparse as sp

    n = indptr.size - 1
    return sp.csr_matrix(
        (np.asarray(data), np.asarray(indices), np.asarray(indptr)), shape=(n, n)
    ).toarray()


def test_multigrid_preconditioner_symmetric_positive(ppe):
    a = ppe["a"]
    levels = preconditioners.amg_setup(a.indptr, a.indices, a.data, a.x, a.y, a.h, 20)
    rng = np.random.default_rng(8)
    r1, r2 = rng.normal(size=(2, a.shape[0]))
    z1, z2 = np.empty_like(r1), np.empty_like(r2)
    preconditioners.vcycle(*levels, S.AMG_OMEGA, r1.copy(), z1)
    preconditioners.vcycle(*levels, S.AMG_OMEGA, r2.copy(), z2)
    assert abs(r2 @ z1 - r1 @ z2) <= 1e-12 * np.sqrt((r1 @ z1) * (r2 @ z2))
    assert r1 @ z1 > 0 and r2 @ z2 > 0


def test_kept_multigrid_hierarchy_serves_a_moved_particle_set(box, ref):
    """A hierarchy built on one PPE preconditions the PPE of moved particles (other
    unknowns, other positions): the V-cycle stays symmetric positive definite, with
    the nodes of empty cells in no aggregate, and PCG reaches the same solution."""
    x, y, kind = box["x"], box["y"], box["kind"]

    def ppe_at(x, y):
        nb = neighbours.build(x, y, kind, RE_L, RE_S)
        n = operators.number_density(x, y, *nb.small, RE_S)
        flag = surface.free_surface(x, y, kind, n, *nb.small, RE_S, ref["n0s"], ref["f0"])
        row, particle = pressure.unknowns(kind, flag, nb.order)
        return pressure.assemble(x, y, kind, row, particle, *nb.large, RE_L, ref["n0l"],
                                 ref["laml"])

    a0 = ppe_at(x, y)
    rng = np.random.default_rng(3)
    fluid = kind == S.FLUID
    x1, y1 = x.copy(), y.copy()
    x1[fluid] += 0.3 * L0 * rng.standard_normal(fluid.sum())
    y1[fluid] += 0.3 * L0 * rng.standard_normal(fluid.sum())
    a1 = ppe_at(x1, y1)
    assert a1.shape != a0.shape
    mg = pressure.Multigrid()
    pressure.solve(a0, np.ones(a0.shape[0]), multigrid=mg)
    levels = mg.preconditioner(a1)
    agg = np.asarray(levels[4][0])
    assert agg.size == a1.shape[0] and mg.builds == 1
    cells = preconditioners.map_to_cells(np.array([a0.x.min() - 1e-3, a0.x.min()]),
                                         np.array([a0.y.min(), a0.y.min()]), *mg.cells)
    assert cells[0] == -1 and cells[1] >= 0
    r1, r2 = rng.normal(size=(2, a1.shape[0]))
    z1, z2 = np.empty_like(r1), np.empty_like(r2)
    preconditioners.vcycle(*levels, r1.copy(), z1)
    preconditioners.vcycle(*levels, r2.copy(), z2)
    assert abs(r2 @ z1 - r1 @ z2) <= 1e-12 * np.sqrt((r1 @ z1) * (r2 @ z2))
    assert r1 @ z1 > 0 and r2 @ z2 > 0
    b = a1.to_scipy() @ (rng.normal(size=a1.shape[0]) + 10.0)
    p_kept, _, res = pressure.solve(a1, b, rtol=1e-12, multigrid=mg)
    p_fresh, _, _ = pressure.solve(a1, b, rtol=1e-12)
    assert res <= 1e-12 and mg.builds == 1
    close(p_kept, p_fresh, 1e-9)


def test_multigrid_rebuilds_when_the_iterations_grow(ppe):
    """The hierarchy is rebuilt once the solves on it took AMG_REBUILD_ITERATIONS more
    iterations, in all, than at the fewest of them."""
    a = ppe["a"]
    b = np.ones(a.shape[0])
    mg = pressure.Multigrid(rebuild_iterations=2)
    _, cold, _ = pressure.solve(a, b, multigrid=mg)
    _, warm, _ = pressure.solve(a, b, p0=pressure.solve(a, b, rtol=1e-4)[0], multigrid=mg)
    assert warm <= cold - 3 and mg.least == warm and mg.builds == 1
    pressure.solve(a, b, multigrid=mg)  # from zero: cold - warm > 2 more than the fewest
    assert mg.extra == cold - warm and mg.builds == 1
    pressure.solve(a, b, multigrid=mg)  # so this one runs on a new hierarchy
    assert mg.builds == 2 and mg.least == cold and mg.extra == 0


def test_mixed_source_formula():
    div = np.array([0.0, 1.0, -2.0])
    n = np.array([10.0, 10.0, 10.5])
    s = pressure.mixed_source(div, n, 10.0, 1000.0, 1e-3, gamma=0.01)
    want = 0.99 * 1000.0 / 1e-3 * div - 0.01 * 1000.0 / 1e-6 * (n - 10.0) / 10.0
    close(s, want, 1e-15)
    with pytest.raises(ValueError):
        pressure.mixed_source(div, n, 10.0, 1000.0, 1e-3, gamma=1.5)


# -- benchmark (not a test) -------------------------------------------------------------


def bench(repeat=20, threads=(1, 2)):
    """Time the kernels on the dam-break tank at l0 = 2 mm (~15,000 particles).

    Prints best / median of ``repeat`` calls (after one warm-up call) per thread count.
    scipy's solvers run last: OpenBLAS threads spinning after them slow numba's.
    """
    import time

    import scipy.sparse.linalg as spla

    l0 = 0.002
    x, y, kind = twin.tank(l0, 0.609, 0.3445, 0.24, 0.20)
    res, rel = S.RE_NUMBER_DENSITY * l0, S.RE_LAPLACIAN * l0
    n0s, _ = operators.reference_lattice(l0, res)
    n0l, laml = operators.reference_lattice(l0, rel)
    f0 = surface.asymmetry_reference(l0, res, n0s)

    def timed(f, *args):
        out = f(*args)
        t = []
        for _ in range(repeat):
            t0 = time.perf_counter()
            out = f(*args)
            t.append(time.perf_counter() - t0)
        return out, f"{1e3 * min(t):6.2f} / {1e3 * float(np.median(t)):6.2f} ms"

    before = numba.get_num_threads()
    for nt in threads:
        numba.set_num_threads(nt)
        print(f"--- {nt} thread(s), best / median of {repeat}")
        nb, t = timed(neighbours.build, x, y, kind, rel, res)
        print(f"neighbour list            {t}")
        n, t = timed(operators.number_density, x, y, *nb.small, res)
        _, t2 = timed(operators.number_density, x, y, *nb.large, res)
        print(f"number density            {t}  (walking the full large-radius rows instead: {t2})")
        flag, t = timed(surface.free_surface, x, y, kind, n, *nb.small, res, n0s, f0)
        print(f"surface detection         {t}")
        _, t = timed(operators.laplacian, x, y, kind, n, *nb.large, rel, n0l, laml)
        print(f"one Laplacian (4.0 l0)    {t}")
        _, t = timed(operators.gradient, x, y, kind, n, *nb.small, res, n0s)
        print(f"one gradient (2.1 l0)     {t}")
        row, particle = pressure.unknowns(kind, flag, nb.order)
        a, t = timed(pressure.assemble, x, y, kind, row, particle, *nb.large, rel, n0l, laml)
        print(f"PPE assembly              {t}")
        # a hydrostatic-like source: number density raised with depth, rho 1000, dt 1e-4
        n_star = n0s * (1.0 + 1e-3 * (y.max() - y) / 0.2)
        b = pressure.rhs(
            pressure.mixed_source(np.zeros(x.size), n_star, n0s, 1000.0, 1e-4), particle
        )
        if nt == threads[0]:
            print(
                f"particles {x.size} (fluid {np.sum(kind == S.FLUID)}), pairs {nb.size} "
                f"({np.mean(np.diff(nb.offsets)[kind != S.DUMMY]):.1f} per non-dummy row, "
                f"{np.mean((nb.split - nb.offsets[:-1])[kind != S.DUMMY]):.1f} within 2.1 l0), "
                f"PPE unknowns {particle.size}, nnz {a.indices.size}"
            )
        sols = {}
        for pc in pressure.PRECONDITIONERS:
            (p, it, r), t = timed(pressure.solve, a, b, None, 1e-8, 5000, pc)
            sols[pc] = p
            p_near = p * (1 + 1e-3 * np.sin(37 * np.arange(b.size)))
            (_, itw, _), tw = timed(pressure.solve, a, b, p_near, 1e-8, 5000, pc)
            print(
                f"PCG {pc:6s} rtol 1e-8: cold {t} ({it:3d} it) | warm from p(1 + 1e-3 noise) {tw} ({itw:3d} it)"
            )
    numba.set_num_threads(before)
    A = a.to_scipy().tocsc()
    p_ref, t = timed(spla.spsolve, A, b)
    print(f"scipy spsolve (SuperLU, COLAMD)    {t}")
    for pc, p in sols.items():
        print(
            f"  PCG {pc} vs spsolve: max |dp| / max |p| = {np.abs(p - p_ref).max() / np.abs(p_ref).max():.1e}"
        )
    dinv = 1.0 / A.diagonal()
    jac = spla.LinearOperator(A.shape, matvec=lambda v: dinv * v)
    (_, info), t = timed(lambda: spla.cg(A, b, rtol=1e-8, maxiter=5000, M=jac))
    print(f"scipy cg + Jacobi, rtol 1e-8       {t} (info {info})")


if __name__ == "__main__":
    bench()
