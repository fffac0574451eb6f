"""Thin barriers: pair splitting and crossing count against brute-force numpy twins."""

import numpy as np
import pytest

from mpsfem.fluid import neighbours
from mpsfem.fluid.barrier import count_crossings, cut_pairs, near_segments, without_tip
from mpsfem.fluid.settings import FLUID


def crosses_twin(p, q, a, b):
    """Proper crossing of segments PQ and AB by orientations (the slow twin)."""
    def orient(u, v, w):
        return np.sign((v[0] - u[0]) * (w[1] - u[1]) - (v[1] - u[1]) * (w[0] - u[0]))
    return (orient(a, b, p) * orient(a, b, q) < 0) and (orient(p, q, a) * orient(p, q, b) < 0)


def scene(seed, n=400):
    """Particles on a jittered lattice with a wavy barrier through the middle."""
    rng = np.random.default_rng(seed)
    l0 = 1.0
    gx, gy = np.meshgrid(np.arange(20) + 0.5, np.arange(20) + 0.5)
    x = gx.ravel() + rng.uniform(-0.2, 0.2, gx.size)
    y = gy.ravel() + rng.uniform(-0.2, 0.2, gy.size)
    by = np.linspace(2.0, 17.0, 16)
    bx = 10.0 + 1.5 * np.sin(by / 3.0)
    structure = rng.random(x.size) < 0.1
    kind = np.full(x.size, FLUID, np.int8)
    return x, y, kind, bx, by, structure, l0


def cut(x, y, nb, bx, by, structure, radius):
    """The list cut in place (a copy of nb's arrays): (offsets, split, end, j, h_start, h_end)."""
    seg_off, seg = near_segments(x, y, bx, by, radius)
    split, j = nb.split.copy(), nb.j.copy()
    end, h_start, h_end = cut_pairs(x, y, nb.offsets, split, j, bx, by, seg_off, seg, structure)
    return nb.offsets, split, end, j, h_start, h_end


@pytest.mark.parametrize("seed", [0, 1])
def test_cut_pairs_matches_brute_force(seed):
    x, y, kind, bx, by, structure, l0 = scene(seed)
    nb = neighbours.build(x, y, kind, 4.0 * l0, 2.1 * l0)
    off, split, end, j, h_start, h_end = cut(x, y, nb, bx, by, structure, 4.0 * l0)
    segments = [((bx[s], by[s]), (bx[s + 1], by[s + 1])) for s in range(bx.size - 1)]
    removed = 0
    for i in range(x.size):
        row = nb.j[nb.offsets[i]:nb.offsets[i + 1]]
        small = list(nb.j[nb.offsets[i]:nb.split[i]])
        visible = [k for k in row if not any(crosses_twin((x[i], y[i]), (x[k], y[k]), a, b)
                                             for a, b in segments)]
        hidden = [k for k in small if k not in visible and structure[k]]
        removed += len(row) - len(visible)
        assert list(j[off[i]:end[i]]) == visible  # in the search's order
        assert list(j[off[i]:split[i]]) == [k for k in small if k in visible]
        assert list(j[h_start[i]:h_end[i]]) == hidden
    assert removed > 100  # the barrier really cuts pairs


def test_pairs_on_one_side_are_untouched_and_symmetric():
    x, y, kind, bx, by, structure, l0 = scene(3)
    nb = neighbours.build(x, y, kind, 4.0 * l0, 2.1 * l0)
    off, split, end, j, h_start, h_end = cut(x, y, nb, bx, by, structure, 4.0 * l0)
    pairs = {(i, int(k)) for i in range(x.size) for k in j[off[i]:end[i]]}
    assert all((k, i) in pairs for i, k in pairs)  # the cut list stays symmetric
    far = x < 5.0  # far from the barrier (x >= 8.5): rows unchanged, no hidden pair
    for i in np.flatnonzero(far):
        assert list(j[off[i]:end[i]]) == list(nb.j[nb.offsets[i]:nb.offsets[i + 1]])
        assert split[i] == nb.split[i] and h_end[i] == h_start[i]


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
