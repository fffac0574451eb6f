"""A baffle thinner than the particle spacing in still water: each face a wall on its own
side (mpsfem.fluid.barrier), at the clamp configurations a user meets.

The scenes (tests/scenes/still_*.toml) hold 96 mm of still water (the free surface right
of the lid in the ceiling scene) at l0 = 8 mm around a 4 mm baffle (t = l0/2) made very
stiff (E = 1e12 Pa): clamped at the floor, at a side wall, under a ceiling, and at both
ends (the container's floor, dry below).
"""

import functools
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

from mpsfem.coupled import CoupledRunner
from mpsfem.coupling import FACE_MINUS, FACE_PLUS
from mpsfem.fluid.part import FluidRunner
from mpsfem.fluid.settings import DUMMY, WALL
from mpsfem.guards import RunStopped
from mpsfem.scene import load_scene

SCENES = Path(__file__).resolve().parent / "scenes"


def started(name, overrides=()):
    runner = CoupledRunner(load_scene(SCENES / f"still_{name}.toml", list(overrides)))
    runner.start()
    return runner


def test_a_fluid_particle_inside_the_baffle_stops_the_run_with_a_diagnosis():
    """The guard of every step: a fluid particle whose centre lies within t/2 of the
    centre line (here put 1 mm beside it, 30 mm up the floor-clamped baffle) stops the
    run, naming the particle and where it came from (the Courant guard, which the push
    of the face's wall layer would trip first, is lifted)."""
    runner = started("floor", ["fluid.courant_max=1e9"])
    q = runner.fluid.solver.particles
    i = int(np.argmin(np.hypot(q.x[:q.n_fluid] - 0.096, q.y[:q.n_fluid] - 0.03)))
    q.x[i], q.y[i] = 0.097, 0.03
    with pytest.raises(RunStopped, match=rf"inside the baffle.*first particle {i} at "
                                         r"\(0\.09\d+, 0\.03\d*\) m"):
        runner.advance(1, runner.dt)


def test_each_face_is_seen_from_its_own_side_only():
    """At the start of the floor scene no fluid particle has a neighbour among the
    particles of the other side's face, and each fluid particle beside the baffle has the
    wall layer of its own side's face among its neighbours."""
    runner = started("floor")
    solver = runner.fluid.solver
    q, nbr = solver.particles, solver.nbr
    start, end, j = nbr.large
    beside = np.flatnonzero(np.abs(q.x[:q.n_fluid] - 0.096) < 0.008)
    assert beside.size >= 2 * 7
    for i in range(q.n_fluid):
        side = FACE_PLUS if q.x[i] < 0.096 else FACE_MINUS  # the normal is (-1, 0)
        seen = j[start[i]:end[i]]
        faces = q.side[seen][q.driven[seen]]
        assert np.all(faces == side)
        if i in beside and q.y[i] < 0.064:
            assert np.any(q.driven[seen] & (q.kind[seen] == 1))


@pytest.mark.parametrize("path", [SCENES / f"still_{name}.toml" for name in
                                  ("floor", "side", "ceiling", "both_ends")]
                         + [SCENES / "one_sided_wall.toml"], ids=lambda p: p.stem)
def test_the_pairs_kept_and_the_pressure_matrix_are_symmetric(path):
    """i sees k exactly when k sees i, in every clamp configuration and beside the tank
    walls laid once per side (they lie farther from the centre line than the faces: rows
    beyond the faces' reach that hold one must be cut by the same rule), so the PPE
    matrix is symmetric, as the conjugate-gradient solve needs."""
    runner = CoupledRunner(load_scene(path, []))
    runner.start()
    solver = runner.fluid.solver
    q, (start, end, j) = solver.particles, solver.nbr.large
    rows = np.repeat(np.arange(len(q)), end - start)
    cols = np.concatenate([j[a:b] for a, b in zip(start, end)])
    live = q.kind[cols] != DUMMY
    pairs = set(zip(rows[live].tolist(), cols[live].tolist()))
    assert np.any(q.side[q.kind != DUMMY][~q.driven[q.kind != DUMMY]] != 0)  # walls laid per side
    assert pairs == {(k, i) for i, k in pairs}
    matrix, _ = solver._matrix()
    a = sp.csr_matrix((matrix.data, matrix.indices, matrix.indptr))
    assert abs(a - a.T).max() <= 1e-12 * abs(a).max()


@functools.lru_cache(maxsize=None)
def still_water(name):
    """Run a still-water scene for its 2 s; the time means over the last 0.5 s of each
    face's pressure and of the hydrostatic rho g (eta - y) at its particles
    (:func:`top_of_the_water`), the largest fluid speed then, all fluid and the fluid
    farther than 3 l0 from a free tip, and the particle counts at the start and the
    end."""
    runner = started(name)
    scene = runner.scene
    q, bp = runner.fluid.solver.particles, runner.baffle.particles
    n_fluid, l0, dt = q.n_fluid, scene.fluid.l0, runner.dt
    steps, late = round(scene.end_time / dt), round(0.5 / dt)
    _, y, _, _ = runner.baffle.kinematics()
    tip = scene.structure.tip
    p_sum, h_sum, speed, away = np.zeros(len(bp)), np.zeros(len(bp)), 0.0, 0.0
    for step in range(1, steps + 1):
        runner.advance(step, step * dt)
        if step > steps - late:
            eta = top_of_the_water(q, l0)
            p_sum += q.p[runner.index]
            h_sum += scene.fluid.rho * 9.81 * np.maximum(eta - y, 0.0)
            u = np.hypot(q.u[:n_fluid], q.v[:n_fluid])
            far = (np.hypot(q.x[:n_fluid] - tip[0], q.y[:n_fluid] - tip[1]) > 3 * l0
                   if bp.free_tip else np.ones(n_fluid, bool))
            speed, away = max(speed, float(u.max())), max(away, float(u[far].max()))
    return bp, p_sum / late, h_sum / late, (speed, away), n_fluid, q.n_fluid


def top_of_the_water(q, l0):
    """eta: the top of the top row of fluid particles (their centres + l0/2)."""
    y = q.y[:q.n_fluid]
    return y[y > y.max() - 0.5 * l0].mean() + 0.5 * l0


@functools.lru_cache(maxsize=None)
def tank_wall_error():
    """The largest relative error of the 0.5 s mean load on the tank's own walls (the
    left wall and the floor, wall layers under the water) against rho g (eta - y), in the
    floor scene's tank without its baffle: the accuracy of a wall in this solver at this
    l0 (measured: left wall 7.1 %, floor 3.2 %)."""
    scene = load_scene(SCENES / "still_floor.toml")
    runner = FluidRunner(scene)
    runner.start()
    q, l0, dt = runner.solver.particles, scene.fluid.l0, runner.dt
    wall = (q.kind == WALL) & (q.y < 0.09)
    walls = (wall & np.isclose(q.x, -l0 / 2) & (q.y > 0),
             wall & np.isclose(q.y, -l0 / 2) & (q.x > 0) & (q.x < 0.192))
    steps, late = round(scene.end_time / dt), round(0.5 / dt)
    load, hydrostatic = np.zeros(2), np.zeros(2)
    for step in range(1, steps + 1):
        runner.advance(step, step * dt)
        if step > steps - late:
            eta = top_of_the_water(q, l0)
            for k, on in enumerate(walls):
                load[k] += q.p[on].sum()
                hydrostatic[k] += (scene.fluid.rho * 9.81 * (eta - q.y[on])).sum()
    return float(np.abs(load / hydrostatic - 1.0).max())


@pytest.mark.slow
@pytest.mark.parametrize("name, free_tip", [
    ("floor", True), ("side", True), ("ceiling", True), ("both_ends", False)])
def test_still_water_keeps_its_particles_and_loads_both_faces_hydrostatically(name, free_tip):
    """2 s of still water: the guards stay quiet (no particle through a face, none out
    of the tank, Courant below its limit), no particle is lost, and each wet face
    carries its hydrostatic load (0.5 s means) within 2 % or within the accuracy of the
    tank's own walls in the same solver at the same l0 (:func:`tank_wall_error`),
    whichever is larger: the faces are walls as good as the tank's (measured: floor
    1.019 / 1.019, side 0.989 / 0.996, ceiling 0.944 / 1.052 against a tolerance of 0.071,
    both ends 0.999 / dry). The last station of a free tip is left out: its wall particle
    has half of the water beyond the tip in its support only and carries the pressure of
    the corner. The dry underside of the container's floor carries no pressure."""
    bp, p, h, _, before, after = still_water(name)
    assert after == before
    tolerance = max(0.02, tank_wall_error())
    for face in (FACE_PLUS, FACE_MINUS):
        on = bp.face == face
        if free_tip:
            on &= bp.s < bp.s.max() - 0.5 * bp.l_s
        if name == "both_ends" and face == FACE_MINUS:
            assert np.all(p[on] == 0.0)
            continue
        assert p[on].sum() == pytest.approx(h[on].sum(), rel=tolerance)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["floor", "side", "ceiling", "both_ends"])
def test_still_water_stays_still_away_from_a_free_tip(name):
    """The largest speed over the last 0.5 s of the 2 s of the fluid farther than 3 l0
    from a free tip stays below 10 % of sqrt(g h): no jet at a clamp or along a face
    (the still tank without a baffle holds 2.7 % of it at this l0, the free-surface
    particles' jitter; measured 1.4 / 4.0 / 7.4 / 5.9 % for floor, side, ceiling, both
    ends). Within 3 l0 of a free tip the fluid is stiller than that at the floor tip (the
    fastest particle of the whole tank 1.4 %), not at the side tip (10.6 %) nor at the
    ceiling's (25.7 %): beyond the tip each fluid particle sees the face of its side of
    the extended centre line, whose layers stand across that line for t < l0."""
    *_, (_, away), _, _ = still_water(name)
    assert away < 0.1 * np.sqrt(9.81 * 0.096)
