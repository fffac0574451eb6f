"""Physics tests of mpsfem.wet_modes: the added mass of a cantilever baffle in a rectangular
tank (linear potential flow, phi = 0 at the surface) and its wet vibration.

The tank and baffle are Case 2's (B = 0.609 m, baffle at the centre, L = 114.8 mm, t = 4 mm,
E = 6 MPa, rho_s = 1100, oil rho = 917) unless a test says otherwise.
"""

import math

import numpy as np
import pytest
from scipy.special import zeta

from mpsfem.reference import (
    cantilever_beta_L,
    cantilever_frequencies,
    cantilever_mode_shape,
    sloshing_omega,
    static_deflection,
)
from mpsfem.wet_modes import (
    WetCantilever,
    added_mass_matrix,
    density_for_mass_ratio,
    sloshing_frequencies,
    thick_added_mass_matrix,
)

B, C, L, T, E, RHO_S, RHO = 0.609, 0.3045, 0.1148, 0.004, 6.0e6, 1100.0, 917.0
SUBMERGED = dict(B=B, h=0.2, c=C, L=L)        # L < h: the matching across x = c
PIERCING = dict(B=B, h=0.1, c=C, L=L)         # L > h: closed form, 0..h wet


def rigid(y):
    """Unit rigid translation as the only velocity profile."""
    return np.ones((1, y.size))


@pytest.mark.parametrize("geometry, sides", [(SUBMERGED, "both"), (PIERCING, "both"),
                                             (PIERCING, "left")])
def test_first_wet_frequency_converges(geometry, sides):
    """Doubling the cos terms, the dry modes and the jump functions moves f1 by < 0.1 %."""
    coarse = WetCantilever(**geometry, t=T, E=E, rho_s=RHO_S, rho=RHO, sides=sides,
                           n_modes=8, n_cos=1000, n_jump=12)
    fine = WetCantilever(**geometry, t=T, E=E, rho_s=RHO_S, rho=RHO, sides=sides,
                         n_modes=16, n_cos=2000, n_jump=24)
    assert abs(fine.f[0] / coarse.f[0] - 1.0) < 1e-3
    assert fine.f[0] < 0.7 * fine.f_dry[0]    # m_a/m_s > 1: a heavy fluid load


@pytest.mark.parametrize("geometry", [SUBMERGED, PIERCING])
def test_no_fluid_gives_the_dry_frequencies(geometry):
    dry = cantilever_frequencies(E, T**3 / 12.0, RHO_S, T, L, 8) / (2.0 * np.pi)
    model = WetCantilever(**geometry, t=T, E=E, rho_s=RHO_S, rho=0.0)
    np.testing.assert_allclose(model.f_dry, dry, rtol=1e-13)
    np.testing.assert_allclose(model.f, dry, rtol=1e-12)
    # a light fluid: first-order perturbation, d(omega)/omega = -A_11 / (2 m_s)
    light = WetCantilever(**geometry, t=T, E=E, rho_s=RHO_S, rho=1e-3)
    assert light.f[0] / dry[0] - 1.0 == pytest.approx(-0.5 * light.mass_ratio, rel=1e-4)


def test_rigid_wall_gives_westergaard_exact_added_mass():
    """A rigid vertical wall over the full depth, semi-infinite fluid on one side:
    A = rho (2/h) sum 1/mu_n^3 = 14 zeta(3) rho h^2 / pi^3 = 0.5428 rho h^2 (the exact
    potential-flow value that Westergaard's 7/12 rho h^2 approximates)."""
    h = 0.1
    exact = 14.0 * zeta(3) / np.pi**3 * RHO * h**2
    A = added_mass_matrix(math.inf, h, 1.0, h, RHO, sides="left", shapes=rigid)
    assert A[0, 0] == pytest.approx(exact, rel=1e-5)


def _strip_cos_moments(L, h, n_modes, n_cos):
    """C_kn = int_0^h psi_k cos(mu_n y) dy in closed form: four integrations by parts with
    psi'''' = beta^4 psi and psi'(0) = 0 give
    C_kn (1 - beta^4/mu^4) = (-1)^n [psi(h)/mu - psi''(h)/mu^3] + psi'''(0)/mu^4."""
    bL = cantilever_beta_L(n_modes)[:, None]
    mu = ((np.arange(n_cos) + 0.5) * np.pi / h)[None, :]
    sign = (-1.0) ** np.arange(n_cos)[None, :]
    boundary = (sign * (cantilever_mode_shape(h, L, bL) / mu
                        - cantilever_mode_shape(h, L, bL, 2) / mu**3)
                + cantilever_mode_shape(0.0, L, bL, 3) / mu**4)
    return boundary / (1.0 - (bL / L) ** 4 / mu**4), mu[0]


@pytest.mark.parametrize("h", [L, 0.8 * L])
def test_wide_tank_follows_the_semi_infinite_strip(h):
    """Walls 100 h away: each cos term decays like exp(-mu_n |x - c|) and the face
    potential is sum (2/h) <psi, cos mu_n y> / mu_n cos mu_n y on each side, so
    A_kl = rho (2/h) sum 2 C_kn C_ln / mu_n (two sides), half of it on one side."""
    n_modes = 6
    Ck, mu = _strip_cos_moments(L, h, n_modes, 20000)
    strip = RHO * (2.0 / h) * (Ck / mu) @ Ck.T
    wide = dict(B=200.0 * h, h=h, c=100.0 * h, L=L, rho=RHO, n_modes=n_modes)
    np.testing.assert_allclose(added_mass_matrix(**wide, sides="left"), strip,
                               rtol=1e-5, atol=1e-7 * strip[0, 0])
    np.testing.assert_allclose(added_mass_matrix(**wide, sides="both"), 2.0 * strip,
                               rtol=1e-5, atol=1e-7 * strip[0, 0])


def test_one_side_of_a_symmetric_tank_is_half_of_both():
    both = added_mass_matrix(**PIERCING, rho=RHO, sides="both")
    left = added_mass_matrix(**PIERCING, rho=RHO, sides="left")
    right = added_mass_matrix(**PIERCING, rho=RHO, sides="right")
    np.testing.assert_allclose(left, right, rtol=1e-12, atol=1e-14 * both[0, 0])
    np.testing.assert_allclose(left, 0.5 * both, rtol=1e-12, atol=1e-14 * both[0, 0])
    # off-centre: the narrow side's far wall sits closer, so its added mass is larger
    narrow = added_mass_matrix(B, 0.1, 0.1, L, RHO, sides="left")[0, 0]
    wide = added_mass_matrix(B, 0.1, 0.1, L, RHO, sides="right")[0, 0]
    assert narrow > wide


def test_submerged_plate_in_deep_wide_tank_gives_the_flat_plate_added_mass():
    """Rigid translation of a baffle of length a on the floor, far from walls and surface:
    by the floor's mirror it is half a flat plate of width 2a in unbounded fluid,
    rho pi a^2 / 2 (Newman 1977, ch. 4). The phi = 0 surface lowers it by O((a/h)^2)."""
    a = 0.05
    exact = RHO * np.pi * a**2 / 2.0
    error = {}
    for depth in (10, 20, 40):
        A = added_mass_matrix(math.inf, depth * a, 1e4, a, RHO, n_cos=4000, n_jump=4,
                              shapes=rigid)
        error[depth] = A[0, 0] / exact - 1.0
    assert all(e < 0.0 for e in error.values())
    for coarse, fine in ((10, 20), (20, 40)):
        assert error[coarse] / error[fine] == pytest.approx(4.0, rel=0.05)  # order 2
    assert abs(error[40]) < 2e-4


def test_submerged_solution_joins_the_surface_piercing_one():
    """The edge-singular Galerkin (L < h) and the closed form (L = h) are independent
    computations; as the gap h - L above the tip closes, the first tends to the second,
    linearly in the gap."""
    flush = added_mass_matrix(B, L, C, L, RHO, n_modes=4)
    gaps = [1e-2, 1e-3]
    diff = [np.diag(added_mass_matrix(B, L * (1.0 + g), C, L, RHO, n_modes=4))[:2]
            / np.diag(flush)[:2] - 1.0 for g in gaps]
    assert np.all(np.abs(diff[1]) < 1e-2)
    ratio = np.abs(diff[0] / diff[1])
    assert np.all((ratio > 5.0) & (ratio < 20.0))


@pytest.mark.parametrize("geometry", [SUBMERGED, PIERCING])
def test_added_mass_matrix_is_symmetric_positive_definite(geometry):
    A = added_mass_matrix(**geometry, rho=RHO)
    np.testing.assert_allclose(A, A.T, rtol=1e-12, atol=1e-12 * A[0, 0])
    assert np.all(np.linalg.eigvalsh(A) > 0.0)


def test_one_sided_submerged_baffle_is_refused():
    with pytest.raises(ValueError, match="reach the surface"):
        added_mass_matrix(**SUBMERGED, rho=RHO, sides="left")


def test_tip_history_of_one_mode_is_the_damped_oscillator():
    """One dry mode: (m_s + A_11) q'' + a1 m_s q' + m_s omega_d^2 q = 0, released at rest."""
    a1 = 0.5
    model = WetCantilever(**SUBMERGED, t=T, E=E, rho_s=RHO_S, rho=RHO, a1=a1, n_modes=1)
    w0 = lambda y: static_deflection(y, 1e-3, L, E, T**3 / 12.0)  # noqa: E731
    q0 = model.modal_coordinates(w0)[0]
    omega = model.omega[0]
    zeta_ = a1 * model.m_s / (2.0 * omega * (model.m_s + model.A[0, 0]))
    wd = omega * math.sqrt(1.0 - zeta_**2)
    t = np.linspace(0.0, 3.0 / model.f[0], 301)
    expected = 2.0 * q0 * np.exp(-zeta_ * omega * t) * (
        np.cos(wd * t) + zeta_ / math.sqrt(1.0 - zeta_**2) * np.sin(wd * t))
    np.testing.assert_allclose(model.tip_history(t, w0), expected, rtol=0,
                               atol=1e-10 * abs(2.0 * q0))


def test_tip_history_starts_from_the_static_deflection_at_rest():
    """Released from the tip-load static shape: w(L, 0) = P L^3 / 3EI within the modal
    truncation (0.041 / N^3, mpsfem.reference), zero initial velocity, and bounded by
    the initial value without damping."""
    n_modes = 8
    model = WetCantilever(**SUBMERGED, t=T, E=E, rho_s=RHO_S, rho=RHO, n_modes=n_modes)
    I = T**3 / 12.0
    w0 = lambda y: static_deflection(y, 1e-3, L, E, I)  # noqa: E731
    tip0 = 1e-3 * L**3 / (3.0 * E * I)
    period = 1.0 / model.f[0]
    dt = 1e-2 * period
    tip = model.tip_history([0.0, -dt, dt], w0)
    assert tip[0] == pytest.approx(tip0, rel=2.0 * 0.041 / n_modes**3)
    # at rest: the free vibration is even in t
    assert abs(tip[2] - tip[1]) < 1e-8 * abs(tip[0] - tip[2])
    history = model.tip_history(np.linspace(0.0, 3.0 * period, 2001), w0)
    assert np.max(np.abs(history)) <= tip[0] * (1.0 + 1e-9)
    assert history.min() < -0.9 * tip[0]        # swings through (mode 1 dominates)


def test_sloshing_frequencies_of_the_compartments():
    piercing = sloshing_frequencies(**PIERCING)
    assert set(piercing) == {"left", "right"}
    assert piercing["left"] == pytest.approx(sloshing_omega(C, 0.1) / (2.0 * np.pi))
    submerged = sloshing_frequencies(**SUBMERGED)
    assert submerged["tank"] == pytest.approx(sloshing_omega(B, 0.2) / (2.0 * np.pi))
    assert submerged["tank"] < submerged["left"]


def test_density_for_mass_ratio_hits_the_ratio():
    for ratio in (1.0, 50.0):
        rho_s = density_for_mass_ratio(ratio, **SUBMERGED, t=T, rho=RHO)
        model = WetCantilever(**SUBMERGED, t=T, E=E, rho_s=rho_s, rho=RHO)
        assert model.mass_ratio == pytest.approx(ratio, rel=1e-12)


# the submerged_baffle scene's tank (tests/scenes/submerged_baffle.toml): cells of 1 mm fit
SCENE_TANK = dict(B=0.3, h=0.2, c=0.15, L=0.1)


@pytest.mark.parametrize("geometry, sides", [(SCENE_TANK, "both"),
                                             (dict(SCENE_TANK, h=0.08), "left")])
def test_finite_volumes_of_a_line_baffle_give_the_series(geometry, sides):
    """The finite volumes of a zero-thickness baffle (cut cell links) solve the problem of
    the eigenfunction series by another method: the extrapolated matrices agree within
    0.1 % of A_11 (measured: 1e-5 submerged, the edge-singular Galerkin; the same for the
    surface-piercing closed form)."""
    series = added_mass_matrix(**geometry, rho=RHO, sides=sides, n_modes=3)
    volumes = thick_added_mass_matrix(**geometry, fluid_thickness=0.0, rho=RHO, sides=sides,
                                      n_modes=3)
    np.testing.assert_allclose(volumes, series, rtol=0, atol=1e-3 * series[0, 0])


@pytest.mark.parametrize("ratio, c_a", [(10.0, 1.14), (5.0, 1.21)])
def test_thick_plate_in_deep_water_gives_the_rectangle_added_mass(ratio, c_a):
    """Rigid translation of a baffle of length a and thickness 2b on the floor, in water
    10 a deep and 20 a wide: by the floor's mirror a rectangle of sides 2a (across the
    motion) and 2b, whose added mass in unbounded fluid is C_A rho pi a^2 with
    C_A = 1.14 for a/b = 10 and 1.21 for a/b = 5 (DNV-RP-C205, 2010, Table A-1, from
    Wendel's conformal maps); the line baffle (b = 0) gives C_A = 1 (Newman 1977). Within
    1 % on cells of a/10 and a/20 (measured: 1.133 and 1.211; the distant surface lowers
    it by about 3e-3)."""
    a = 0.1
    translation = lambda y: np.ones((1, y.size))  # noqa: E731
    tank = dict(B=20 * a, h=10 * a, c=10 * a, L=a, rho=RHO, shapes=translation, cell=a / 10)
    plate = RHO * np.pi * a**2 / 2.0
    assert thick_added_mass_matrix(fluid_thickness=0.0, **tank)[0, 0] == pytest.approx(
        plate, rel=2e-3)
    thick = thick_added_mass_matrix(fluid_thickness=2.0 * a / ratio, **tank)[0, 0]
    assert thick == pytest.approx(c_a * plate, rel=1e-2)


def test_thick_baffle_extrapolation_converges_and_adds_mass():
    """The scene's baffle as the particles draw it, 10 mm thick: the extrapolations from
    cells of 2.5 / 1.25 mm and 1 / 0.5 mm differ by less than 0.5 % of A_11 (measured 0.23 %),
    the matrix is symmetric positive definite, and the thickness adds about a sixth to
    the line's modal added mass (measured 1.164; 1.09 for a rigid translation)."""
    line = added_mass_matrix(**SCENE_TANK, rho=RHO, n_modes=3)
    coarse = thick_added_mass_matrix(**SCENE_TANK, fluid_thickness=0.01, rho=RHO, n_modes=3,
                                     cell=2.5e-3)
    fine = thick_added_mass_matrix(**SCENE_TANK, fluid_thickness=0.01, rho=RHO, n_modes=3)
    np.testing.assert_allclose(coarse, fine, rtol=0, atol=5e-3 * fine[0, 0])
    np.testing.assert_allclose(fine, fine.T, rtol=1e-12)
    assert np.all(np.linalg.eigvalsh(fine) > 0.0)
    assert 1.1 < fine[0, 0] / line[0, 0] < 1.25


def test_thick_baffle_misfit_cells_are_refused():
    with pytest.raises(ValueError, match="does not divide"):
        thick_added_mass_matrix(**SCENE_TANK, fluid_thickness=0.01, rho=RHO, cell=3e-3)


def test_wet_cantilever_with_a_thick_baffle_rings_lower():
    """The same beam with the fluid seeing a 10 mm baffle: the larger added mass lowers
    the wet frequency, by 6.2 % at m_a/m_s = 5 (of the line)."""
    rho_s = density_for_mass_ratio(5.0, **SCENE_TANK, t=0.01, rho=1000.0)
    line = WetCantilever(**SCENE_TANK, t=0.01, E=1e8, rho_s=rho_s, rho=1000.0)
    thick = WetCantilever(**SCENE_TANK, t=0.01, E=1e8, rho_s=rho_s, rho=1000.0,
                          fluid_thickness=0.01)
    np.testing.assert_allclose(thick.f_dry, line.f_dry, rtol=1e-14)
    assert thick.f[0] / line.f[0] - 1.0 == pytest.approx(-0.0617, abs=3e-3)
