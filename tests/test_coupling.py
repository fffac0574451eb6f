"""Fluid-structure interface: baffle particles, kinematics, pressure forces, Eq. (9).

Each side is driven by a fake partner before the real solvers are joined (the preCICE
habit): a fake fluid (hydrostatic pressure on a face) loads the real beam; the real beam
(rigid motions, bent shapes) moves the particles a fake fluid would see; a round trip
checks the discrete virtual work.
"""

from pathlib import Path

import numpy as np
import pytest

from mpsfem.coupling import (FACE_MINUS, FACE_PLUS, INTERIOR, BaffleParticles,
                             PressureAverage, assemble_nodal_forces, baffle_kinematics,
                             baffle_particles, face_forces, nodal_forces, particle_map,
                             section_normals)
from mpsfem.structure.beam import Beam, Section, rotation
from mpsfem.structure.loads import Constant, DistributedLoad
from mpsfem.structure.newmark import LinearNewmark

# The seed paper's Case 1 baffle (SI, per unit depth): 57.4 mm x 4 mm, l0 = 2 mm.
L1, T1, L01 = 0.0574, 0.004, 0.002
RHO_F, G = 917.0, 9.81
PAPER = Section(E=6e6, rho=1100.0, A=T1, I=T1**3 / 12.0)
UNIT = Section(E=1.0, rho=1.0, A=1.0, I=1e-2)


def inclined(n, length=1.0, angle=0.5, root=(0.3, -0.2), section=UNIT):
    root = np.asarray(root, dtype=float)
    return Beam(root, root + length * np.array([np.cos(angle), np.sin(angle)]), n, section)


def vertical_baffle(n_elements=29):
    return Beam((0.0, 0.0), (0.0, L1), n_elements, PAPER)


def rotate(v, angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.stack([c * v[..., 0] - s * v[..., 1], s * v[..., 0] + c * v[..., 1]], axis=-1)


def arc_state(beam, kappa):
    """Nodal displacements of the beam rolled into a circular arc of curvature kappa (the
    exact large-rotation shape of a pure end moment): theta = kappa s."""
    s = np.linspace(0.0, beam.length, beam.n_elements + 1)
    local = np.stack([np.sin(kappa * s) / kappa, (1.0 - np.cos(kappa * s)) / kappa], axis=1)
    y = np.zeros(beam.ndof)
    y[0::3], y[1::3] = (beam.root + rotate(local, beam.angle) - beam.nodes).T
    y[2::3] = kappa * s
    return y


def linear_hermite(beam, y, particles):
    """Slow twin: positions and Jacobian of the linear beam's interpolation in the reference
    frame (axial linear, transverse Hermite, the offset turned by the slope)."""
    t0, n0, le = beam.direction, beam.normal, beam.element_length
    x = np.zeros((len(particles), 2))
    jac = np.zeros((len(particles), 2, 6))
    for p in range(len(particles)):
        e, xi, d = particles.e[p], particles.xi[p], particles.d[p]
        T = rotation(t0)
        axial = np.array([1 - xi, 0, 0, xi, 0, 0]) @ T
        shape = np.array([0, 1 - 3 * xi**2 + 2 * xi**3, le * xi * (1 - xi) ** 2, 0,
                          3 * xi**2 - 2 * xi**3, le * xi**2 * (xi - 1)]) @ T
        slope = np.array([0, (-6 * xi + 6 * xi**2) / le, 1 - 4 * xi + 3 * xi**2, 0,
                          (6 * xi - 6 * xi**2) / le, 3 * xi**2 - 2 * xi]) @ T
        q = y[beam.element_dofs[e]]
        theta = slope @ q
        rest = beam.nodes[e] + xi * le * t0
        x[p] = rest + (axial @ q) * t0 + (shape @ q) * n0 + d * rotate(n0, theta)
        jac[p] = np.outer(t0, axial) + np.outer(n0, shape) - d * np.outer(t0, slope)
    return x, jac


def nodal_resultants(beam, y, F, point):
    """Sum of the nodal forces and their moment (nodal moments included) about ``point``,
    nodes at their current positions."""
    nodes = beam.nodes + np.stack([y[0::3], y[1::3]], axis=1)
    forces = np.stack([F[0::3], F[1::3]], axis=1)
    arm = nodes - point
    return forces.sum(axis=0), np.sum(arm[:, 0] * forces[:, 1] - arm[:, 1] * forces[:, 0]
                                       + F[2::3])


# ----------------------------------------------------------------------------- particles
@pytest.mark.parametrize("l0", [0.008, 0.004, 0.002])
def test_paper_baffle_faces_stand_at_t_over_2_at_every_level(l0):
    """Case 1's 4 mm baffle at the levels of the convergence study: each face is a wall
    layer l0/2 inside the face plus dummy layers behind it, so the fluid meets both faces
    at +- t/2 = 2 mm whatever l0 (for l0 = 8 mm the wall layers lie beyond the centre
    line, at -+ 2 mm)."""
    beam = vertical_baffle()
    bp = baffle_particles(beam, T1, l0)
    assert isinstance(bp, BaffleParticles) and bp.thickness == T1
    n = round(L1 / l0)
    layers = 4  # the wall layer and 3 dummy layers fill the Laplacian's 4 l0
    assert (bp.n_along, bp.n_across, len(bp)) == (n, 2 * layers, 2 * layers * n)
    assert bp.l_s == pytest.approx(L1 / n, rel=1e-15) and abs(bp.l_s / l0 - 1) < 0.05
    for side in (FACE_MINUS, FACE_PLUS):
        mine = bp.side == side
        wall = mine & (bp.layer == 0)
        assert np.all(bp.face[wall] == side) and np.all(bp.face[mine & ~wall] == INTERIOR)
        np.testing.assert_allclose(bp.d[wall] + side * l0 / 2, side * T1 / 2, rtol=0,
                                   atol=1e-15)  # the face, l0/2 beyond the wall layer
        for k in range(layers):
            np.testing.assert_allclose(bp.d[mine & (bp.layer == k)],
                                       side * (T1 / 2 - l0 / 2 - k * l0), rtol=0, atol=1e-15)
    np.testing.assert_allclose(np.sort(np.unique(bp.s)), (np.arange(n) + 0.5) * L1 / n,
                               rtol=0, atol=1e-15)
    # the normal is (-1, 0): the plus face's wall layer at x = -(t/2 - l0/2)
    np.testing.assert_allclose(bp.x0[bp.face == FACE_PLUS], -(T1 / 2 - l0 / 2), atol=1e-18)
    rest = beam.root + np.outer(bp.s, beam.direction) + np.outer(bp.d, beam.normal)
    np.testing.assert_allclose(np.stack([bp.x0, bp.y0], axis=1), rest, atol=1e-15)
    # the station is (e + xi) l_e, xi in [0, 1]
    assert np.all((bp.xi >= 0) & (bp.xi <= 1)) and bp.e.max() < beam.n_elements
    np.testing.assert_allclose((bp.e + bp.xi) * beam.element_length, bp.s, rtol=1e-14)
    with pytest.raises(ValueError):
        bp.x0[0] = 1.0  # read-only


CASE1 = Path(__file__).resolve().parent.parent / "workflow" / "scenes" / "case1.toml"


@pytest.mark.parametrize("l0", [0.0082, 0.0041, 0.00205])
def test_case1_fluid_fills_the_tank_up_to_the_faces_at_every_level(l0):
    """Case 1 at the workflow's levels (57.4 mm of oil, 7, 14 and 28 rows; the same 606.8 mm
    wide block at each) with its baffle laid into the fluid: no fluid particle's centre
    lies in the baffle's 4 mm section or within l0/4 of a face (geometry.FACE_CLEARANCE),
    and the fluid the baffle displaces is its t h to within the rule's bound, 3/4 of a
    cell column at each face (1.5 l0 h in all). Measured: 0.49 l0 h (8.2 mm: the columns
    beside the baffle kept, 2.1 mm from the faces), 1.02 l0 h (4.1 mm: the columns
    0.05 mm outside the faces dropped), 0.05 l0 h (2.05 mm)."""
    from mpsfem.fluid.barrier import inside_band
    from mpsfem.fluid.particles import StructureParticles, particles_from_scene
    from mpsfem.scene import load_scene
    from mpsfem.structure.part import build_structure

    depth = 0.0574
    scene = load_scene(CASE1, [f"fluid.l0={l0}",
                               f"fluid.blocks=[{{min=[0.0011,0.0],max=[0.6079,{depth}]}}]"])
    beam = build_structure(scene.structure).beam
    bp = baffle_particles(beam, scene.structure.thickness, l0)
    line = (np.ascontiguousarray(beam.nodes[:, 0]), np.ascontiguousarray(beam.nodes[:, 1]))
    thin = StructureParticles(bp.x0, bp.y0, 0 * bp.x0, 0 * bp.y0, side=bp.side,
                              wall=bp.face != INTERIOR, thickness=bp.thickness,
                              centre_line=line)
    with_baffle = particles_from_scene(scene.fluid, scene.walls, thin)
    without = particles_from_scene(scene.fluid, scene.walls)
    fluid = with_baffle.kind == 0
    assert not inside_band(with_baffle.x[fluid], with_baffle.y[fluid], *line,
                           0.5 * bp.thickness + 0.25 * l0 - 1e-12).any()
    displaced = (without.n_fluid - with_baffle.n_fluid) * l0**2
    assert abs(displaced - bp.thickness * depth) <= 1.5 * l0 * depth + 1e-12
    # each side sees its own copy of the floor under the baffle, and the faces' particles
    sided = (with_baffle.side != 0) & ~with_baffle.driven
    assert sided.any() and np.count_nonzero(with_baffle.side[sided] == 1) == \
        np.count_nonzero(with_baffle.side[sided] == -1)
    assert np.array_equal(with_baffle.side[with_baffle.driven], bp.side)


def test_layers_of_a_baffle_thicker_than_its_faces_walls():
    """t = 10 l0: the two faces' layers (4 each) do not overlap; the middle 2 l0 of the
    section hold no particle (no fluid reaches them)."""
    beam = inclined(5)
    l0 = 1.0 / 40
    thick = baffle_particles(beam, 10 * l0, l0)
    np.testing.assert_allclose(np.unique(thick.d),
                               np.array([-4.5, -3.5, -2.5, -1.5, 1.5, 2.5, 3.5, 4.5]) * l0,
                               atol=1e-15)
    assert np.all(thick.side[thick.d > 0] == FACE_PLUS)
    assert np.all(thick.face[np.abs(thick.d) < 4 * l0] == INTERIOR)
    rest = beam.root + np.outer(thick.s, beam.direction) + np.outer(thick.d, beam.normal)
    np.testing.assert_allclose(np.stack([thick.x0, thick.y0], axis=1), rest, atol=1e-15)


@pytest.mark.parametrize("thickness, l0, key", [
    (-1.0, 0.002, "thickness"),
    (np.nan, 0.002, "thickness"),
    (0.004, 0.0, "l0"),
])
def test_thickness_and_spacing_must_be_positive(thickness, l0, key):
    with pytest.raises(ValueError, match=key):
        baffle_particles(vertical_baffle(), thickness, l0)


@pytest.mark.parametrize("length", [1.5, 0.4, 2.6])
def test_length_must_fit_cells_of_about_l0(length):
    beam = Beam((0.0, 0.0), (length, 0.0), 2, UNIT)
    with pytest.raises(ValueError, match="no spacing"):
        baffle_particles(beam, 2.0, 1.0)


def test_particles_belong_to_their_beam():
    bp = baffle_particles(inclined(5), 0.1, 0.05)
    with pytest.raises(ValueError, match="made for a beam of 5 elements"):
        baffle_kinematics(inclined(4), np.zeros(15), np.zeros(15), bp)
    with pytest.raises(ValueError, match="shape"):
        baffle_kinematics(inclined(5), np.zeros(17), np.zeros(18), bp)


# --------------------------------------------------------------------------- kinematics
def test_rest_state_and_small_displacements_are_the_linear_hermite_interpolation():
    beam = inclined(7)
    bp = baffle_particles(beam, 3 / 40, 1 / 40)  # three layers, 40 stations straddling nodes
    x, m, jac, _ = particle_map(beam, np.zeros(beam.ndof), bp)
    np.testing.assert_allclose(x, np.stack([bp.x0, bp.y0], axis=1), rtol=0, atol=1e-15)
    np.testing.assert_allclose(m, np.tile(beam.normal, (len(bp), 1)), atol=1e-16)
    y = np.random.default_rng(1).standard_normal(beam.ndof)
    _, jac_lin = linear_hermite(beam, y, bp)
    np.testing.assert_allclose(jac, jac_lin, rtol=0, atol=1e-13)
    # positions: the two maps differ at second order in the displacement
    gaps = []
    for eps in (1e-3, 1e-4):
        x_cr = np.stack(baffle_kinematics(beam, eps * y, 0 * y, bp)[:2], axis=1)
        x_lin, _ = linear_hermite(beam, eps * y, bp)
        gaps.append(np.abs(x_cr - x_lin).max())
    assert gaps[0] < 10 * 1e-3**2 and gaps[0] / gaps[1] == pytest.approx(100, rel=0.05)


def test_velocity_is_the_time_derivative_of_the_positions():
    beam = inclined(6)
    bp = baffle_particles(beam, 2 / 30, 1 / 30)
    rng = np.random.default_rng(2)
    y = arc_state(beam, 2.0) + 0.02 * rng.standard_normal(beam.ndof)  # large rotation
    v = rng.standard_normal(beam.ndof)
    _, _, u, w = baffle_kinematics(beam, y, v, bp)
    errors = []
    for h in (2.5e-4, 1.25e-4):
        xp = np.stack(baffle_kinematics(beam, y + h * v, v, bp)[:2], axis=1)
        xm = np.stack(baffle_kinematics(beam, y - h * v, v, bp)[:2], axis=1)
        errors.append(np.abs((xp - xm) / (2 * h) - np.stack([u, w], axis=1)).max())
    assert errors[0] < 1e-4 * np.abs(u).max()
    assert errors[0] / errors[1] == pytest.approx(4, rel=0.05)  # O(h^2): J is the derivative


@pytest.mark.parametrize("turns", [0, 1])
def test_rigid_rotation_and_rigid_spin(turns):
    beam = inclined(8, angle=0.3)
    bp = baffle_particles(beam, 0.1, 0.05)
    alpha, omega = np.radians(30.0), 1.7
    nodes = beam.root + rotate(beam.nodes - beam.root, alpha)
    y = np.zeros(beam.ndof)
    y[0::3], y[1::3] = (nodes - beam.nodes).T
    y[2::3] = alpha + 2 * np.pi * turns  # a full extra turn is the same section
    v = np.zeros(beam.ndof)
    v[0::3], v[1::3] = (omega * rotate(nodes - beam.root, np.pi / 2)).T
    v[2::3] = omega
    x, yy, u, w = baffle_kinematics(beam, y, v, bp)
    rest = np.stack([bp.x0, bp.y0], axis=1)
    expected = beam.root + rotate(rest - beam.root, alpha)
    np.testing.assert_allclose(np.stack([x, yy], axis=1), expected, rtol=0, atol=1e-12)
    spin = omega * rotate(expected - beam.root, np.pi / 2)
    np.testing.assert_allclose(np.stack([u, w], axis=1), spin, rtol=0, atol=1e-12)
    np.testing.assert_allclose(section_normals(beam, y, bp),
                               np.tile(rotate(beam.normal, alpha), (len(bp), 1)), atol=1e-14)


def test_bent_cantilever_puts_layers_on_and_beside_the_deflection_curve():
    L, l0, P = 1.0, 1 / 40, 1e-5
    beam = Beam((0.0, 0.0), (L, 0.0), 20, UNIT)
    bp = baffle_particles(beam, 3 * l0, l0)  # wall layers at -l0, +l0
    K = beam.stiffness()
    F = np.zeros(beam.ndof)
    F[-2] = -P
    y = np.zeros(beam.ndof)
    y[beam.free] = np.linalg.solve(K[np.ix_(beam.free, beam.free)], F[beam.free])
    EI = UNIT.EI
    curve = lambda s: -P * s**2 * (3 * L - s) / (6 * EI)  # noqa: E731
    slope = lambda s: -P * s * (2 * L - s) / (2 * EI)  # noqa: E731
    tip = P * L**3 / (3 * EI)
    assert y[-2] == pytest.approx(-tip, rel=1e-12)
    x, yy, _, _ = baffle_kinematics(beam, y, 0 * y, bp)
    centre = bp.layer == 1  # t = 3 l0: each face's first dummy layer is on the centre line
    np.testing.assert_allclose(yy[centre], curve(x[centre]), rtol=0, atol=1e-6 * tip)
    for side in (FACE_MINUS, FACE_PLUS):
        outer = (bp.layer == 0) & (bp.side == side)
        s = bp.s[outer]  # the material station; the nearest curve point is there to O(tip^2)
        normal = np.stack([-slope(s), np.ones_like(s)], axis=1)
        normal /= np.hypot(*normal.T)[:, None]
        offset = np.stack([x[outer] - s, yy[outer] - curve(s)], axis=1)
        np.testing.assert_allclose(offset, side * l0 * normal, rtol=0, atol=1e-6 * l0)
        thickness = 3 * l0  # the wall layers stand t/2 - l0/2 from the centre line
        assert np.hypot(*offset.T) == pytest.approx(thickness / 2 - l0 / 2, rel=1e-6)


def test_arc_of_large_rotation_keeps_the_outer_layers_at_t_over_2_minus_l0_over_2():
    """A beam rolled into a half circle and beyond (kappa L = 4 rad): the centre layer on the
    arc and the outer layers on the arcs of radius R +- (t/2 - l0/2), to the
    interpolation error O(l_e (kappa l_e)^3) of the element's cubic."""
    L, l0 = 1.0, 1 / 80
    for n in (20, 40, 80):
        beam = inclined(n, length=L, angle=0.4)
        bp = baffle_particles(beam, 3 * l0, l0)
        kappa = 4.0
        centre = beam.root + rotate(np.array([0.0, 1.0 / kappa]), beam.angle)
        x, yy, _, _ = baffle_kinematics(beam, arc_state(beam, kappa), np.zeros(beam.ndof), bp)
        radius = np.hypot(x - centre[0], yy - centre[1])
        error = np.abs(radius - (1 / kappa - bp.d)).max()
        le = beam.element_length
        assert error < 0.01 * le * (kappa * le) ** 3


# ------------------------------------------------------------------------------- forces
def hydrostatic(bp, depth, faces):
    """Fake fluid: still water of the given depth, p = rho g (depth - z), on the faces."""
    p = RHO_F * G * np.clip(depth - bp.y0, 0.0, None)
    return np.where(np.isin(bp.face, faces), p, 0.0)


def clamped_static(beam, F):
    y = np.zeros(beam.ndof)
    K = beam.stiffness()
    y[beam.free] = np.linalg.solve(K[np.ix_(beam.free, beam.free)], F[beam.free])
    return y


def test_fake_fluid_water_on_one_face_bends_the_baffle_by_q0_L4_over_30EI():
    beam = vertical_baffle(29)
    bp = baffle_particles(beam, T1, L01)
    # water on the +x side: the minus face (beam normal is -x)
    F = nodal_forces(beam, np.zeros(beam.ndof), bp, hydrostatic(bp, L1, [FACE_MINUS]))
    q0 = RHO_F * G * L1  # per unit depth, at the clamp
    exact = q0 * L1**4 / (30 * PAPER.EI)
    y = clamped_static(beam, F)
    assert y[-3] == pytest.approx(-exact, rel=5e-3)
    # the only error is the midpoint rule of the pressure at the particles (the Hermite
    # element's nodal values are exact under consistent loads): second order in l0
    errors = []
    for l0 in (0.004, 0.002, 0.001):
        fine = baffle_particles(beam, 2 * l0, l0)
        Fl = nodal_forces(beam, np.zeros(beam.ndof), fine, hydrostatic(fine, L1, [FACE_MINUS]))
        errors.append(abs(clamped_static(beam, Fl)[-3] / -exact - 1))
    assert np.all(np.abs(-np.diff(np.log2(errors)) - 2) < 0.15) and errors[1] < 1e-3
    # total load: q0 L / 2 by the midpoint rule (exact for a linear pressure)
    assert F[0::3].sum() == pytest.approx(-q0 * L1 / 2, rel=1e-13)
    # the same load through the real integrator, heavily damped, settles on it
    omega1 = 1.8751**2 * np.sqrt(PAPER.EI / (PAPER.rhoA * L1**4))
    newmark = LinearNewmark(beam, 2e-3, a1=0.0, a2=2.0 / omega1)
    for _ in range(600):
        newmark.step(F)
    assert newmark.y[-3] == pytest.approx(y[-3], rel=1e-6)


def test_same_water_on_both_faces_gives_no_load():
    beam = vertical_baffle(29)
    bp = baffle_particles(beam, T1, L01)
    p = hydrostatic(bp, L1, [FACE_MINUS, FACE_PLUS])
    F = nodal_forces(beam, np.zeros(beam.ndof), bp, p)
    assert np.abs(F).max() <= 1e-15 * RHO_F * G * L1 * bp.l_s
    one_sided = RHO_F * G * L1 * L1**4 / (30 * PAPER.EI)
    assert np.abs(clamped_static(beam, F)).max() <= 1e-14 * one_sided
    # also in a bent (large rotation) configuration: the two faces cancel exactly
    F = nodal_forces(beam, arc_state(beam, 10.0), bp, p)
    assert np.abs(F).max() <= 1e-15 * RHO_F * G * L1 * bp.l_s


def test_uniform_pressure_converges_to_the_consistent_distributed_load():
    """Point loads at the face stations: total force and moment exact, the nodal vector
    converges to DistributedLoad's consistent loads at second order (midpoint rule)."""
    p = 3.0
    beam = inclined(4, angle=1.1)
    expected = DistributedLoad(p, Constant(), direction=beam.normal).vector(beam, 0.0)
    errors = []
    for l0 in (1 / 8, 1 / 16, 1 / 32, 1 / 64):
        bp = baffle_particles(beam, 2 * l0, l0)
        F = nodal_forces(beam, np.zeros(beam.ndof), bp, np.where(bp.face == FACE_MINUS, p, 0))
        force, moment = nodal_resultants(beam, np.zeros(beam.ndof), F, beam.root)
        np.testing.assert_allclose(force, p * beam.length * beam.normal, rtol=0, atol=1e-14)
        assert moment == pytest.approx(p * beam.length**2 / 2, rel=1e-13)
        errors.append(np.abs(F - expected).max() / np.abs(expected).max())
    rates = -np.diff(np.log2(errors))
    assert np.all(np.abs(rates - 2) < 0.05) and errors[-1] < 1e-3


def test_resultant_and_moment_of_nodal_forces_equal_those_of_the_particles():
    """Any particle forces (tangential too), large rotation, moments about any point."""
    beam = inclined(9)
    bp = baffle_particles(beam, 4 / 45, 1 / 45)
    rng = np.random.default_rng(3)
    y = arc_state(beam, -3.0) + 0.01 * rng.standard_normal(beam.ndof)
    f = rng.standard_normal((len(bp), 2))
    F = assemble_nodal_forces(beam, y, bp, f)
    x, yy, _, _ = baffle_kinematics(beam, y, 0 * y, bp)
    for point in (beam.root, np.array([2.0, -1.5])):
        force, moment = nodal_resultants(beam, y, F, point)
        np.testing.assert_allclose(force, f.sum(axis=0), rtol=1e-13, atol=1e-13)
        arm = np.stack([x, yy], axis=1) - point
        assert moment == pytest.approx(np.sum(arm[:, 0] * f[:, 1] - arm[:, 1] * f[:, 0]),
                                       rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("state", ["small", "large"])
def test_round_trip_virtual_work(state):
    """Power of the particle forces at the particle velocities = F . v, for any v."""
    beam = inclined(11)
    bp = baffle_particles(beam, 2 / 50, 1 / 50)
    rng = np.random.default_rng(4)
    y = (1e-6 * rng.standard_normal(beam.ndof) if state == "small"
         else arc_state(beam, 5.0) + 0.01 * rng.standard_normal(beam.ndof))
    p = rng.uniform(-1.0, 5.0, len(bp))
    F = nodal_forces(beam, y, bp, p)
    f = face_forces(bp, p, section_normals(beam, y, bp))
    for _ in range(5):
        v = rng.standard_normal(beam.ndof)
        _, _, u, w = baffle_kinematics(beam, y, v, bp)
        power = np.sum(f[:, 0] * u + f[:, 1] * w)
        assert F @ v == pytest.approx(power, rel=1e-12, abs=1e-13 * np.abs(f).sum())


# -------------------------------------------------------------------------- face forces
def test_face_forces_signs_and_interior():
    beam = inclined(5)
    l0 = 1 / 20
    bp = baffle_particles(beam, 3 * l0, l0)
    m = section_normals(beam, np.zeros(beam.ndof), bp)
    p = np.where(bp.face == INTERIOR, np.nan, 2.0)  # interior values are ignored
    f = face_forces(bp, p, m)
    np.testing.assert_allclose(f[bp.face == FACE_PLUS], -2.0 * bp.l_s * m[bp.face == FACE_PLUS])
    np.testing.assert_allclose(f[bp.face == FACE_MINUS], 2.0 * bp.l_s * m[bp.face == FACE_MINUS])
    assert np.all(f[bp.face == INTERIOR] == 0.0)
    with pytest.raises(ValueError, match="plus face of baffle particle"):
        face_forces(bp, np.where(bp.face == FACE_PLUS, np.inf, 1.0), m)
    with pytest.raises(ValueError, match="shape"):
        face_forces(bp, np.ones(len(bp) + 1), m)


# ------------------------------------------------------------------------------ Eq. (9)
def test_pressure_average_is_eq_9():
    rng = np.random.default_rng(5)
    history = rng.standard_normal((10, 7))
    average = PressureAverage()
    with pytest.raises(RuntimeError, match="no pressure"):
        average.mean()
    for p in history:
        average.add(p)
    assert average.count == 10
    np.testing.assert_allclose(average.mean(), history.mean(axis=0), rtol=1e-14)
    history[0, 0] = 99.0  # the average holds its own copy
    assert average.mean()[0] != pytest.approx(history[:, 0].mean())
    with pytest.raises(ValueError, match="shape"):
        average.add(np.zeros(6))
    average.reset()
    assert average.count == 0
    with pytest.raises(RuntimeError):
        average.mean()
    average.add(np.ones(3))
    np.testing.assert_array_equal(average.mean(), np.ones(3))
