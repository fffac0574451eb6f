"""Linear Newmark integrator: kernel against a dense numpy twin, and the physics."""

import numpy as np
import pytest

from mpsfem.structure.beam import Beam, Section
from mpsfem.structure.loads import PointLoad, RampConstant, external_force
from mpsfem.structure.newmark import LinearNewmark, NewmarkConstants
from beam_helpers import STEEL, free_modes

UNIT = Section(E=1.0, rho=1.0, A=1.0, I=1e-2)


def cantilever(n=10, section=STEEL, length=100.0, angle=0.0):
    return Beam((0.0, 0.0), (length * np.cos(angle), length * np.sin(angle)), n, section)



def tip_force(beam, load):
    return PointLoad("tip", load, RampConstant(1.0), direction=beam.normal).vector(beam, 1.0)


def static(beam, force):
    y = np.zeros(beam.ndof)
    free = beam.free
    y[free] = np.linalg.solve(beam.stiffness()[np.ix_(free, free)], force[free])
    return y


def dense_newmark_step(beam, solver, force, target):
    """Slow twin: Eqs. (6)-(8) with dense matrices and a solve on the free dofs."""
    c = solver.constants
    k, m = beam.stiffness(), beam.mass()
    damping = solver.alpha1 * m + solver.alpha2 * k
    keff = k + c.a0 * m + c.a1 * damping
    y, v, a = solver.y, solver.v, solver.a
    feff = (force + m @ (c.a0 * y + c.a2 * v + c.a3 * a)
            + damping @ (c.a1 * y + c.a4 * v + c.a5 * a))
    free, fixed = beam.free, beam.constrained
    y_new = target.copy()
    y_new[free] = np.linalg.solve(keff[np.ix_(free, free)],
                                  feff[free] - keff[np.ix_(free, fixed)] @ target[fixed])
    a_new = c.a0 * (y_new - y) - c.a2 * v - c.a3 * a
    return y_new, v + c.a6 * a + c.a7 * a_new, a_new


def test_newmark_constants_are_eq_6d():
    dt = 0.01
    c = NewmarkConstants(dt)
    expected = [4 / dt**2, 2 / dt, 4 / dt, 1.0, 1.0, 0.0, dt / 2, dt / 2]
    np.testing.assert_allclose(c.array(), expected, rtol=1e-15)
    c = NewmarkConstants(dt, beta=0.3, gamma=0.6)
    assert c.a5 == pytest.approx(dt / 2 * (0.6 / 0.3 - 2.0), abs=1e-18)
    for kwargs, key in ((dict(dt=0.0), "dt"), (dict(dt=np.nan), "dt"),
                        (dict(dt=1.0, beta=0.0), "beta"), (dict(dt=1.0, gamma=1.0), "gamma")):
        with pytest.raises(ValueError, match=key):
            NewmarkConstants(**kwargs)


def test_bad_solver_input_is_named():
    beam = cantilever()
    with pytest.raises(ValueError, match="a2.*-0.1"):
        LinearNewmark(beam, 1e-3, a2=-0.1)
    solver = LinearNewmark(beam, 1e-3)
    with pytest.raises(ValueError, match=r"F_next must have shape \(33,\)"):
        solver.step(np.zeros(5))


@pytest.mark.parametrize("a1, a2, angle", [(0.0, 0.0, 0.0), (3.0, 2e-4, 0.7)])
def test_step_kernel_matches_dense_twin(a1, a2, angle):
    rng = np.random.default_rng(1)
    beam = Beam((0.0, 0.0), (np.cos(angle), np.sin(angle)), 6, UNIT, tip_support="pinned")
    solver = LinearNewmark(beam, 0.05, a1=a1, a2=a2)
    for _ in range(3):
        solver.y[:], solver.v[:], solver.a[:] = rng.normal(size=(3, beam.ndof))
        force, target = rng.normal(size=(2, beam.ndof))
        expected = dense_newmark_step(beam, solver, force, target)
        solver.step(force, y_prescribed=target)
        for got, want in zip((solver.y, solver.v, solver.a), expected):
            np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * np.abs(want).max())


def test_initialise_solves_the_equation_of_motion():
    beam = cantilever(8, UNIT, 1.0)
    solver = LinearNewmark(beam, 0.01, a1=0.5, a2=0.01)
    rng = np.random.default_rng(2)
    solver.y[beam.free], solver.v[beam.free] = rng.normal(size=(2, len(beam.free)))
    force = rng.normal(size=beam.ndof)
    solver.initialise(force)
    k, m = beam.stiffness(), beam.mass()
    residual = (m @ solver.a + (0.5 * m + 0.01 * k) @ solver.v + k @ solver.y - force)[beam.free]
    assert np.abs(residual).max() < 1e-11 * np.abs(k @ solver.y).max()
    assert np.all(solver.a[beam.constrained] == 0.0)


def test_undamped_free_vibration_conserves_energy():
    beam = cantilever(10)
    omega, _ = free_modes(beam)
    solver = LinearNewmark(beam, 2 * np.pi / omega[0] / 50)
    solver.y[:] = static(beam, tip_force(beam, 1000.0))
    solver.initialise(np.zeros(beam.ndof))
    energy0 = solver.kinetic_energy() + solver.strain_energy()
    drift = 0.0
    for _ in range(1000):
        solver.step(np.zeros(beam.ndof))
        drift = max(drift, abs(solver.kinetic_energy() + solver.strain_energy() - energy0))
    assert drift / energy0 < 1e-10
    assert solver.t == pytest.approx(1000 * solver.dt, rel=1e-15)


def test_time_step_far_above_the_highest_period_stays_bounded():
    beam = cantilever(10)
    omega, _ = free_modes(beam)
    solver = LinearNewmark(beam, 100 * 2 * np.pi / omega[-1])
    y0 = static(beam, tip_force(beam, 1000.0))
    solver.y[:] = y0
    solver.initialise(np.zeros(beam.ndof))
    energy0 = solver.strain_energy()
    tip = []
    for _ in range(500):
        solver.step(np.zeros(beam.ndof))
        tip.append(solver.y[-2])
    assert np.all(np.isfinite(tip))
    assert np.max(np.abs(tip)) <= 1.01 * abs(y0[-2])
    assert abs(solver.kinetic_energy() + solver.strain_energy() - energy0) < 1e-9 * energy0


def test_second_order_convergence_in_time():
    """Free vibration in modes 1 and 2 against the exact modal solution of the semi-discrete
    system; the trapezoidal rule's phase error omega t (omega dt)^2 / 12 is the bound."""
    beam = cantilever(4, UNIT, 1.0)
    omega, modes = free_modes(beam)
    amplitude = np.array([1.0, 0.5])
    t_end = 2 * np.pi / omega[0]
    errors, bounds, dts = [], [], []
    for per_period in (40, 80, 160):
        dt = t_end / round(per_period * omega[1] / omega[0])
        solver = LinearNewmark(beam, dt)
        solver.y[:] = modes[:, :2] @ amplitude
        solver.initialise(np.zeros(beam.ndof))
        error = 0.0
        while solver.t < t_end - dt / 2:
            solver.step(np.zeros(beam.ndof))
            exact = modes[-2, :2] @ (amplitude * np.cos(omega[:2] * solver.t))
            error = max(error, abs(solver.y[-2] - exact))
        errors.append(error)
        dts.append(dt)
        bounds.append(np.sum(np.abs(modes[-2, :2] * amplitude) * omega[:2] * t_end
                             * (omega[:2] * dt) ** 2 / 12))
    order = np.polyfit(np.log(dts), np.log(errors), 1)[0]
    assert 1.8 < order < 2.2
    assert np.all(np.array(errors) < 1.1 * np.array(bounds))


def test_stiffness_proportional_damping_gives_the_log_decrement():
    beam = cantilever(20)
    omega, modes = free_modes(beam)
    zeta = 0.02
    period = 2 * np.pi / omega[0]
    solver = LinearNewmark(beam, period / 200, a2=2 * zeta / omega[0])
    solver.y[:] = modes[:, 0]
    solver.initialise(np.zeros(beam.ndof))
    tip = [solver.y[-2]]
    for _ in range(1000):
        solver.step(np.zeros(beam.ndof))
        tip.append(solver.y[-2])
    tip = np.abs(tip)
    peaks = [i for i in range(1, len(tip) - 1) if tip[i - 1] < tip[i] >= tip[i + 1]]
    heights = []
    for i in peaks:  # parabola through the three samples around each peak of |tip|
        left, mid, right = tip[i - 1], tip[i], tip[i + 1]
        heights.append(mid + (right - left) ** 2 / (8 * (2 * mid - left - right)))
    measured = np.mean(2 * np.diff(-np.log(heights)))  # |tip| peaks twice per period
    assert len(heights) >= 8
    assert measured == pytest.approx(2 * np.pi * zeta / np.sqrt(1 - zeta**2), rel=0.02)


def test_ramped_load_on_a_1e4_times_stiffer_beam_gives_the_scaled_static_answer():
    length, load = 100.0, 1000.0
    soft = cantilever(10)
    omega, _ = free_modes(soft)
    dt = 2 * np.pi / omega[0] / 20
    stiff_section = Section(STEEL.E * 1e4, STEEL.rho, STEEL.A, STEEL.I)
    stiff = cantilever(10, stiff_section)
    solver = LinearNewmark(stiff, dt)
    loads = [PointLoad("tip", load, RampConstant(100 * dt))]
    static_tip = load * length**3 / (3 * stiff_section.EI)
    tip = []
    for _ in range(300):
        solver.step(external_force(stiff, loads, solver.t + dt))
        tip.append(solver.y[-2])
    tip = np.array(tip)
    assert np.all(np.isfinite(tip)) and np.abs(tip).max() < 1.01 * static_tip
    # after the ramp: the static answer, with a residual oscillation ~ 1/(omega_1 t_ramp)
    np.testing.assert_allclose(tip[100:], static_tip, rtol=2e-3)


def test_1000_elements_few_steps_reach_the_static_deflection():
    length, load = 100.0, 1000.0
    beam = cantilever(1000)
    period = 2 * np.pi / (1.8751040687**2 * np.sqrt(STEEL.EI / (STEEL.rhoA * length**4)))
    dt = 1e4 * period  # quasi-static: omega_1 * t_ramp = 2 pi 2e4
    solver = LinearNewmark(beam, dt)
    loads = [PointLoad("tip", load, RampConstant(2 * dt))]
    for _ in range(4):
        solver.step(external_force(beam, loads, solver.t + dt))
    assert solver.y[-2] == pytest.approx(load * length**3 / (3 * STEEL.EI), rel=1e-4)


def test_support_moving_at_constant_velocity_carries_the_beam_rigidly():
    """Uniform motion is exact in Newmark: start the whole beam at the support's velocity."""
    beam = cantilever(10, angle=0.4)
    solver = LinearNewmark(beam, 1e-3, a2=1e-3)
    velocity = np.array([3.0, -2.0])
    solver.v[0::3], solver.v[1::3] = velocity
    target = np.zeros(beam.ndof)
    for _ in range(50):
        target[:2] = velocity * (solver.t + solver.dt)
        solver.step(np.zeros(beam.ndof), y_prescribed=target)
    scale = 1e-10 * np.abs(velocity).max() * solver.t  # round-off: cond(K_eff) eps per step
    np.testing.assert_allclose(solver.y[0::3], velocity[0] * solver.t, rtol=0, atol=scale)
    np.testing.assert_allclose(solver.y[1::3], velocity[1] * solver.t, rtol=0, atol=scale)
    np.testing.assert_allclose(solver.y[2::3], 0.0, atol=scale / beam.length)


def test_prescribed_root_translation_moves_a_massless_damped_beam_rigidly():
    """Negligible mass, stiffness damping: the beam follows any root motion as a rigid body."""
    nearly_massless = Section(STEEL.E, STEEL.rho * 1e-12, STEEL.A, STEEL.I)
    beam = cantilever(10, nearly_massless, angle=-1.1)
    solver = LinearNewmark(beam, 1e-3, a2=1e-2)
    target = np.zeros(beam.ndof)
    motion = np.array([0.5, 0.2])
    worst = 0.0
    for _ in range(200):
        target[:2] = motion * np.sin(7.0 * (solver.t + solver.dt))
        solver.step(np.zeros(beam.ndof), y_prescribed=target)
        rigid = np.tile(np.append(target[:2], 0.0), beam.n_elements + 1)
        worst = max(worst, np.abs(solver.y - rigid).max())
    assert worst < 1e-9 * np.abs(motion).max()


@pytest.mark.parametrize("formulation", ["linear", "corotational"])
def test_added_mass_band_acts_as_a_denser_beam_with_the_same_damping(formulation):
    """An added mass equal to f times the beam's own consistent mass (set_added_mass) must
    give, to round-off, the motion of the same beam with density (1 + f) rho and Rayleigh
    coefficient a1 / (1 + f): the added mass enters the inertia only, the damping keeps
    C = a1 M + a2 K of the structure's own M."""
    from mpsfem.structure.corotational import CorotationalNewmark

    make = LinearNewmark if formulation == "linear" else CorotationalNewmark
    f, a1, a2, dt = 3.0, 2.0, 1e-4, 2e-4
    light = Beam((0.0, 0.0), (100.0, 0.0), 10, STEEL)
    heavy = Beam((0.0, 0.0), (100.0, 0.0), 10,
                 Section(E=STEEL.E, rho=(1 + f) * STEEL.rho, A=STEEL.A, I=STEEL.I))
    carried = make(light, dt, a1=a1, a2=a2)
    carried.set_added_mass(f * carried._mass)
    dense = make(heavy, dt, a1=a1 / (1 + f), a2=a2)
    load = PointLoad("tip", 9000.0, RampConstant(0.02), direction=(0.0, 1.0))
    tips = []
    for integrator, beam in ((carried, light), (dense, heavy)):
        for n in range(200):
            integrator.step(external_force(beam, [load], (n + 1) * dt))
        tips.append(integrator.y[-2])
    assert abs(tips[0]) > 0.1
    assert tips[0] == pytest.approx(tips[1], rel=1e-9)


def test_added_mass_band_of_the_wrong_shape_is_refused():
    integrator = LinearNewmark(Beam((0.0, 0.0), (100.0, 0.0), 4, STEEL), 1e-4)
    with pytest.raises(ValueError, match="added mass band must have shape"):
        integrator.set_added_mass(np.zeros((3, 3)))


@pytest.mark.parametrize("a2, added", [(0.0, False), (0.0, True), (1e-3, False)])
def test_work_of_a_moving_clamp_balances_the_energy(a2, added):
    """A cantilever whose clamp is driven sideways, x_root = A (1 - cos w t), from rest, no
    load: all the energy comes through the clamp's reaction, read from the state
    (NewmarkIntegrator.balance_force, structure.part.LoadWork). The average-acceleration
    rule makes E = W exact on a linear beam without damping (the trapezoid of the work is
    its discrete energy identity), also when an added mass on the inertia changes from step
    to step (``added``: a consistent mass of 0 to 3 times the beam's, switched each step,
    its jumps counted at the state they meet); with damping E stays below W."""
    from mpsfem.structure.part import LoadWork

    beam = cantilever(8, UNIT, length=1.0)
    solver = LinearNewmark(beam, 0.01, a2=a2)
    amplitude, omega = 0.05, 3.0
    root_x = 3 * beam.node_index("root")
    solver.a[root_x] = amplitude * omega**2  # consistent start: at rest, accelerating
    zero = np.zeros(beam.ndof)
    solver.initialise(zero)
    work = LoadWork(solver, from_state=True)
    mass_band = solver._mass.copy()
    excess = []
    for n in range(1, 301):
        if added:
            solver.set_added_mass((n % 4) * mass_band)
        target = solver.y.copy()
        target[root_x] = amplitude * (1.0 - np.cos(omega * n * solver.dt))
        solver.step(zero, target)
        work.add()
        excess.append(work.energy() - work.allowed)
    scale = work.allowed
    assert scale > 0.0
    if a2 == 0.0:
        assert np.max(np.abs(excess)) < 1e-10 * scale
    else:
        assert np.max(excess) < 1e-12 * scale and excess[-1] < -1e-3 * scale
