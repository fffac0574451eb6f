"""The added-mass estimate of the coupling (mpsfem.coupled) and the pressure response it
is taken from (FluidSolver.pressure_response)."""

from pathlib import Path

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from beam_helpers import dense_from_band
from mpsfem.coupled import CoupledRunner, added_mass_band, nodal_added_mass
from mpsfem.coupling import baffle_kinematics
from mpsfem.scene import load_scene
from mpsfem.structure import banded
from mpsfem.structure.beam import Beam, Section

ONE_SIDED = Path(__file__).resolve().parent / "scenes" / "one_sided_wall.toml"


@pytest.mark.parametrize("angle", [0.0, 0.7])
def test_added_mass_band_carries_a_uniform_translation_exactly(angle):
    """The consistent transverse form of a uniform added mass mu per length answers a
    uniform translation along the beam's normal with the nodal forces of the lumped
    masses it was built from (mu l at interior nodes, mu l / 2 at the ends), nothing
    along the beam, and is symmetric positive semi-definite."""
    direction = np.array([np.cos(angle), np.sin(angle)])
    beam = Beam((0.0, 0.0), tuple(0.3 * direction), 6, Section(E=1e7, rho=1e3, A=1e-2, I=1e-7))
    l, mu = beam.element_length, 2.5
    masses = np.full(beam.n_elements + 1, mu * l)
    masses[[0, -1]] *= 0.5
    matrix = dense_from_band(added_mass_band(beam, np.zeros(beam.ndof), masses))
    normal = np.zeros(beam.ndof)
    normal[0::3], normal[1::3] = beam.normal
    f = matrix @ normal
    np.testing.assert_allclose(f[0::3] * beam.normal[0] + f[1::3] * beam.normal[1], masses,
                               rtol=1e-12)
    np.testing.assert_allclose(f[0::3] * direction[0] + f[1::3] * direction[1], 0.0,
                               atol=1e-12 * mu)
    assert np.linalg.eigvalsh(matrix).min() > -1e-12 * mu * l


def test_nodal_added_mass_is_minus_the_normal_force_and_never_negative():
    force = np.array([-2.0, 0.0, 0.3, 1.0, 0.0, 0.0])
    velocity = np.array([1.0, 0.0, 0.0, 1.0, 0.0, 0.0])
    np.testing.assert_array_equal(nodal_added_mass(force, velocity), [2.0, 0.0])


@pytest.fixture(scope="module")
def wall_runner():
    """The one-sided wall after 50 fluid steps (the pressure field settled enough to have
    its free surface and matrix)."""
    runner = CoupledRunner(load_scene(ONE_SIDED))
    runner.warm_up()
    runner.start()
    for step in range(1, 51):
        runner.advance(step, step * runner.dt)
    return runner


def test_pressure_response_is_the_dense_solve_of_the_last_step_matrix(wall_runner):
    """FluidSolver.pressure_response against SuperLU on the same matrix: the pressure of
    A p = -(1 - gamma) rho div(u) for a unit normal velocity of the baffle."""
    from mpsfem.fluid import operators
    from mpsfem.fluid.settings import GAMMA_MIXED_SOURCE

    solver, baffle = wall_runner.fluid.solver, wall_runner.baffle
    q, r = solver.particles, solver.radii
    _, _, up, vp = baffle_kinematics(baffle.beam, baffle.part.integrator.y,
                                     baffle.unit_normal_velocity(), baffle.particles)
    u, v = np.zeros(len(q)), np.zeros(len(q))
    u[wall_runner.index], v[wall_runner.index] = up, vp
    got = solver.pressure_response(u, v)
    div = operators.divergence(q.x, q.y, q.kind, u, v, *solver.nbr.small, r.small, r.n0_small)
    particle = solver.unknown_particles
    b = (1.0 - GAMMA_MIXED_SOURCE) * solver.spec.rho * div[particle]
    p = np.zeros(len(q))
    p[particle] = spla.spsolve(solver.matrix.to_scipy().tocsc(), -b)
    np.testing.assert_allclose(got, p, rtol=0.0, atol=1e-6 * abs(p).max())
    assert abs(p[wall_runner.index]).max() > 10.0


def test_estimate_holds_the_potential_flow_added_mass_of_the_first_mode(wall_runner):
    """Against linear potential flow in the same compartment (mpsfem.wet_modes, the wall
    wet to the still depth, free surface p = 0): the row sums of the fluid's answer to a
    uniform normal velocity hold the added mass of a uniform translation within 15 %
    (measured: 0.93 of it; the pressure one step gives, without the particles' later
    answer), and over-estimate that of the first dry mode by more than a fifth (measured:
    1.44 times; module docstring of mpsfem.coupled); scaled to the fluid's answer to the
    mode's shape, the estimate holds the first mode's within 15 % (measured: 1.05)."""
    from mpsfem.wet_modes import added_mass_matrix

    baffle = wall_runner.baffle
    baffle.estimate_added_mass(wall_runner.pressure_response)
    scene = wall_runner.scene
    depth, wall = scene.fluid.blocks[0].max[1], scene.structure
    face = wall.root[0] - 0.5 * wall.thickness
    length = wall.tip[1] - wall.root[1]
    beam, y = baffle.beam, baffle.part.integrator.y
    along = baffle.mode[0::3] * beam.normal[0] + baffle.mode[1::3] * beam.normal[1]
    heights = beam.nodes[:, 1] - wall.root[1]

    def potential(shape):
        return added_mass_matrix(2 * face, depth, face, length, scene.fluid.rho, sides="left",
                                 shapes=lambda s: shape(s)[None, :])[0, 0]

    uniform = potential(np.ones_like)
    first = potential(lambda s: np.interp(s, heights, along))
    normal = baffle.unit_normal_velocity()
    rows = nodal_added_mass(baffle.answer(wall_runner.pressure_response, y, normal), normal)
    shape = baffle.mode_velocity(normal)
    assert rows.sum() == pytest.approx(uniform, rel=0.15)
    assert banded.quadratic_form(added_mass_band(beam, y, rows), shape) > 1.2 * first
    assert banded.quadratic_form(baffle.added, shape) == pytest.approx(first, rel=0.15)
