"""Thin structures in the fluid: sides, pair visibility, crossings and the solid band,
against brute-force numpy twins."""

import numpy as np
import pytest

from mpsfem.fluid import neighbours
from mpsfem.fluid.barrier import (beyond_tip_density, centre_line_sides, count_crossings,
                                  cut_pairs, inside_band, near_segments, without_tip)
from mpsfem.fluid.settings import FLUID, WALL

from fluid_twins import kernel


def crosses_twin(p, q, a, b):
    """Proper crossing of segments PQ and AB by orientations (the slow twin)."""
    def orient(u, v, w):
        return np.sign((v[0] - u[0]) * (w[1] - u[1]) - (v[1] - u[1]) * (w[0] - u[0]))
    return (orient(a, b, p) * orient(a, b, q) < 0) and (orient(p, q, a) * orient(p, q, b) < 0)


def nearest_twin(p, bx, by):
    """Distance to the polyline, side of its nearest segment (+1 left, -1 right) and
    whether the nearest point is an end vertex outside the polyline (slow twin)."""
    best = (np.inf, 0, False)
    for s in range(bx.size - 1):
        a, b = np.array([bx[s], by[s]]), np.array([bx[s + 1], by[s + 1]])
        u = np.dot(p - a, b - a) / np.dot(b - a, b - a)
        foot = a + min(1.0, max(0.0, u)) * (b - a)
        dist = np.hypot(*(p - foot))
        if dist < best[0]:
            cross = (b - a)[0] * (p - a)[1] - (b - a)[1] * (p - a)[0]
            end = (s == bx.size - 2 and u > 1.0) or (s == 0 and u < 0.0)
            best = (dist, 1 if cross >= 0 else -1, end)
    return best


def scene(seed, n=400):
    """Particles on a jittered lattice with a wavy barrier through the middle: fluid, a
    tenth of them tank wall particles and a tenth particles of one side (+1 or -1)."""
    rng = np.random.default_rng(seed)
    l0 = 1.0
    gx, gy = np.meshgrid(np.arange(20) + 0.5, np.arange(20) + 0.5)
    x = gx.ravel() + rng.uniform(-0.2, 0.2, gx.size)
    y = gy.ravel() + rng.uniform(-0.2, 0.2, gy.size)
    by = np.linspace(2.0, 17.0, 16)
    bx = 10.0 + 1.5 * np.sin(by / 3.0)
    kind = np.where(rng.random(x.size) < 0.1, WALL, FLUID).astype(np.int8)
    side = np.where(rng.random(x.size) < 0.1, rng.choice([-1, 1], x.size), 0).astype(np.int8)
    return x, y, kind, bx, by, side, l0


def cut(x, y, kind, nb, bx, by, given, radius):
    """The list cut in place (a copy of nb's arrays): (offsets, split, end, j, side)."""
    seg_off, seg = near_segments(x, y, bx, by, radius)
    side, d, _ = centre_line_sides(x, y, bx, by, seg_off, seg)
    sided = given != 0
    side[sided] = given[sided]
    split, j = nb.split.copy(), nb.j.copy()
    end = cut_pairs(x, y, kind, nb.offsets, split, j, bx, by, seg_off, seg, side, d, sided)
    return nb.offsets, split, end, j, side


def test_sides_and_distances_match_the_twin():
    x, y, _, bx, by, _, _ = scene(4)
    x = np.concatenate([x, [10.0, 10.5, 9.0]])  # beyond the ends: below, above, beside
    y = np.concatenate([y, [0.5, 19.0, 19.5]])
    seg_off, seg = near_segments(x, y, bx, by, 3.0)
    side, d, beyond = centre_line_sides(x, y, bx, by, seg_off, seg)
    for i in range(x.size):
        dist, sign, end = nearest_twin(np.array([x[i], y[i]]), bx, by)
        if dist < 3.0:
            assert (d[i], side[i], beyond[i]) == (pytest.approx(dist, abs=1e-12), sign, end)
        else:
            assert d[i] == np.inf and side[i] == 0
    assert beyond[-3:].tolist() == [True, True, True]
    assert set(side[(d < 3.0) & (x < bx.min() - 0.1)]) == {1}  # left of an upward line


@pytest.mark.parametrize("seed", [0, 1])
def test_cut_pairs_matches_brute_force(seed):
    """Each kept pair obeys the rule of mpsfem.fluid.barrier: same side with a sided
    particle, no crossing for a fluid pair, kept otherwise; in the search's order."""
    x, y, kind, bx, by, given, l0 = scene(seed)
    nb = neighbours.build(x, y, kind, 4.0 * l0, 2.1 * l0)
    off, split, end, j, side = cut(x, y, kind, nb, bx, by, given, 4.0 * l0)
    segments = [((bx[s], by[s]), (bx[s + 1], by[s + 1])) for s in range(bx.size - 1)]
    near = [nearest_twin(np.array([x[i], y[i]]), bx, by)[0] < 4.0 * l0 for i in range(x.size)]

    def twin_side(k):
        if given[k]:
            return given[k]
        dist, sign, _ = nearest_twin(np.array([x[k], y[k]]), bx, by)
        return sign if dist < 4.0 * l0 else 0

    def seen(i, k):
        if given[i] or given[k]:
            return twin_side(i) != 0 and twin_side(i) == twin_side(k)
        if kind[i] == FLUID and kind[k] == FLUID:
            return not any(crosses_twin((x[i], y[i]), (x[k], y[k]), a, b) for a, b in segments)
        return True

    removed = 0
    for i in range(x.size):
        row = nb.j[nb.offsets[i]:nb.offsets[i + 1]]
        small = list(nb.j[nb.offsets[i]:nb.split[i]])
        visible = [k for k in row if seen(i, k)] if near[i] else list(row)
        removed += len(row) - len(visible)
        assert list(j[off[i]:end[i]]) == visible  # in the search's order
        assert list(j[off[i]:split[i]]) == [k for k in small if k in visible]
    assert removed > 100  # the barrier really cuts pairs


def test_pairs_on_one_side_are_untouched_and_symmetric():
    x, y, kind, bx, by, given, l0 = scene(3)
    given[:] = 0
    given[x > 12.5] = -1  # a face's particles on the right, seen by the right only
    nb = neighbours.build(x, y, kind, 4.0 * l0, 2.1 * l0)
    # the rows touched must reach every sided particle and its neighbours (the solver's
    # reach): here all rows
    off, split, end, j, side = cut(x, y, kind, nb, bx, by, given, 12.0 * l0)
    pairs = {(i, int(k)) for i in range(x.size) for k in j[off[i]:end[i]]}
    assert all((k, i) in pairs for i, k in pairs)  # the cut list stays symmetric
    far = x < 5.0  # far from the barrier (x >= 8.5): rows unchanged
    for i in np.flatnonzero(far):
        assert list(j[off[i]:end[i]]) == list(nb.j[nb.offsets[i]:nb.offsets[i + 1]])
        assert split[i] == nb.split[i]
    left = (x < bx.min() - 1.0) & (x > 5.0)
    for i in np.flatnonzero(left):
        assert not any(given[k] for k in j[off[i]:end[i]])  # the right face is unseen


def test_inside_band_is_the_solid_section():
    """A vertical centre line from (0, 0) to (0, 1), t = 0.2: points with |x| < 0.1 and
    0 <= y <= 1 are inside; beyond the tip or the root, or 0.1 away, they are not."""
    bx, by = np.array([0.0, 0.0]), np.array([0.0, 1.0])
    x = np.array([0.05, -0.099, 0.101, 0.0, 0.0, -0.05])
    y = np.array([0.5, 0.01, 0.5, 1.05, -0.01, 0.999])
    assert inside_band(x, y, bx, by, 0.1).tolist() == [True, True, False, False, False, True]


def test_count_crossings():
    bx, by = np.array([0.0, 0.0]), np.array([-1.0, 1.0])
    x_old = np.array([-0.1, -0.1, 0.5, -0.1])
    y_old = np.array([0.0, 2.0, 0.0, 0.5])
    x_new = np.array([0.1, 0.1, 0.7, -0.05])
    y_new = np.array([0.0, 2.0, 0.0, 0.5])
    moving = np.array([True, True, True, True])
    count, first = count_crossings(x_old, y_old, x_new, y_new, moving, bx, by, 1.0)
    assert (count, first) == (1, 0)  # only particle 0 went through; 1 passed beyond the end
    moving[0] = False
    assert count_crossings(x_old, y_old, x_new, y_new, moving, bx, by, 1.0) == (0, -1)


def test_crossing_within_half_a_spacing_of_the_free_end_goes_round_the_tip():
    """A vertical baffle from (0, 0) to its tip (0, 1), l0 = 0.1: a step across x = 0 at
    y = 0.97 goes round the tip (not counted); one at y = 0.9 goes through it."""
    bx, by = np.array([0.0, 0.0, 0.0]), np.array([-0.2, 0.5, 1.0])
    gx, gy = without_tip(bx, by, 0.05)
    np.testing.assert_allclose(gy, [-0.2, 0.5, 0.95])
    assert by[-1] == 1.0  # the barrier itself is left as it was
    x_old, x_new = np.array([-0.01, -0.01]), np.array([0.01, 0.01])
    y = np.array([0.97, 0.9])
    count, first = count_crossings(x_old, y, x_new, y, np.ones(2, np.bool_), gx, gy, 0.4)
    assert (count, first) == (1, 1)


def test_beyond_tip_density_matches_the_twin():
    """The number density the fluid of the other side adds to face particles, against a
    dense numpy sum; fluid of the face's own side adds nothing."""
    rng = np.random.default_rng(3)
    re = 0.021
    x, y = rng.uniform(0, 0.03, 6), rng.uniform(0, 0.03, 6)
    side = rng.choice(np.array([-1, 1], np.int8), 6)
    fx, fy = rng.uniform(0, 0.03, 9), rng.uniform(0, 0.03, 9)
    fside = rng.choice(np.array([-1, 1], np.int8), 9)
    r = np.hypot(x[:, None] - fx[None, :], y[:, None] - fy[None, :])
    twin = (kernel(r, re) * (side[:, None] != fside[None, :])).sum(axis=1)
    assert np.allclose(beyond_tip_density(x, y, side, fx, fy, fside, re), twin,
                       rtol=1e-12, atol=0.0)
    one_side = np.full(9, side[0], np.int8)
    assert np.all(beyond_tip_density(x, y, side, fx, fy, one_side, re)[side == side[0]] == 0.0)
