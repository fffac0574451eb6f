"""The coupled MPS-FEM run, end to end at reduced resolution."""

import json
from pathlib import Path

import numpy as np
import pytest

from mpsfem.compare import read_series
from mpsfem.coupled import CoupledRunner
from mpsfem.fluid.settings import WALL
from mpsfem.run import run_scene
from mpsfem.scene import load_scene

CASE1 = Path(__file__).resolve().parent.parent / "workflow" / "scenes" / "case1.toml"
COARSE = ["fluid.l0=0.004", "fluid.blocks=[{min=[0.0005,0.0],max=[0.6085,0.056]}]",
          "output.snapshots=[]"]


@pytest.mark.slow
def test_same_depth_on_both_faces_gives_no_net_load(tmp_path):
    """Case 1's baffle in still oil at rest (no roll): the two faces carry the same
    hydrostatic pressure, so the tip must stay put; compared with the static tip
    deflection q0 L^4 / (30 E I), q0 = rho g h, that the same oil on one face would give."""
    scene = load_scene(CASE1, COARSE + ["time.end=0.3", 'motion={kind="none"}'])
    info = run_scene(scene, tmp_path, None)
    assert info["status"] == "ok" and info["parts"] == ["structure", "fluid"]
    t, tip = read_series(tmp_path / "timeseries.csv", "tip_x")
    s = scene.structure
    length, depth = s.tip[1] - s.root[1], scene.fluid.blocks[0].max[1]
    one_sided = scene.fluid.rho * 9.81 * depth * length**4 / (30 * s.E * s.I)
    assert abs(tip).max() < 0.02 * one_sided
    # 14 stations, each face a wall layer and 3 dummy layers
    assert json.loads((tmp_path / "run.json").read_text())["baffle_particles"] == 14 * 2 * 4


ONE_SIDED = Path(__file__).resolve().parent / "scenes" / "one_sided_wall.toml"


def static_tip(scene):
    r"""Static tip deflection of a cantilever of length L under the hydrostatic load of a
    depth h <= L on one face, :math:`q(y) = \rho g (h - y)`:
    :math:`\delta = \int_0^h q(y)\, y^2 (3L - y) / (6 E I)\, dy
    = \rho g h^4 (L/4 - h/20) / (6 E I)`, i.e. :math:`q_0 L^4 / (30 E I)` for h = L."""
    s = scene.structure
    length, depth = s.tip[1] - s.root[1], scene.fluid.blocks[0].max[1]
    g = abs(scene.fluid.gravity[1])
    return scene.fluid.rho * g * depth**4 * (length / 4 - depth / 20) / (6 * s.E * s.I)


@pytest.mark.slow
def test_one_sided_still_water_bends_the_wall_by_the_static_deflection():
    """A wall clamped at the bottom holding still water on one face settles, with the
    added-mass scheme and no relaxation parameter, on the static deflection of the load
    the fluid puts on it: the mean tip over t = 1-2 s (the tip still moves by about 2 % of
    it, rms, with the pressure noise) within 1 % of the linear static solution
    K y = F under the mean nodal fluid load F of the same window (measured: 0.9999 of it).
    That load is the one a rigid wall of this solver carries: its resultant within 4 % of
    the mean pressure resultant on the tank's left wall, which holds the same water
    (measured: 1.003 of it; that wall carries 1.018 of rho g h^2 / 2). Against the closed
    form the static deflection lies within 4 % (measured: 1.024). Both bands are the
    spread of the particle method's answer from one realisation to the next, not the
    coupling's error: over 12 runs of this scene that differ only in the PPE tolerance
    (1e-9 to 2e-6) the face's resultant ranged over 0.999-1.035 of the left wall's and the
    static deflection over 1.018-1.035 of the closed form. The wall stands 2 l0 above the
    water (the scene says why), so the closed form is that of h < L, not
    q0 L^4 / (30 E I). Settled, fluid and beam agree on the load: the coupling residual
    (mpsfem.coupled.interface_residual), the step-to-step noise of the fluid's load, stays
    below 0.1 of the load the beam carries in nine structure steps of ten over the last
    0.3 s (measured: 0.039; 0.020-0.089 over the 12 runs). The added-mass estimate is of
    the order of the wall's own mass and more, and no particle is lost."""
    scene = load_scene(ONE_SIDED, ["time.end=2.0"])
    assert scene.coupling.scheme == "added_mass"
    runner = CoupledRunner(scene)
    runner.start()
    baffle, dt = runner.baffle, runner.dt
    beam, tip_dof = baffle.beam, 3 * baffle.beam.n_elements
    count = runner.fluid.solver.particles.n_fluid
    q, l0 = runner.fluid.solver.particles, scene.fluid.l0
    left = (q.kind == WALL) & np.isclose(q.x, -l0 / 2) & (q.y > 0.0)  # the wall layer
    tips, loads, left_loads, residuals, ratios = [], [], [], [], []
    for step in range(1, round(2.0 / dt) + 1):
        runner.advance(step, step * dt)
        if step % runner.k == 0 and step * dt > 1.0:
            tips.append(baffle.part.integrator.y[tip_dof])
            loads.append(baffle.load)
            left_loads.append(q.p[left].sum() * l0)
            if step * dt > 1.7:
                residuals.append(baffle.residual / baffle.carried)
                ratios.append(baffle.added_mass_ratio())
    stiffness, free = beam.stiffness(), beam.free
    static = np.linalg.solve(stiffness[np.ix_(free, free)], np.mean(loads, axis=0)[free])
    static_tip_of_load = static[list(free).index(tip_dof)]
    assert np.mean(tips) == pytest.approx(static_tip_of_load, rel=0.01)
    assert np.mean(loads, axis=0)[0::3].sum() == pytest.approx(np.mean(left_loads), rel=0.04)
    assert static_tip_of_load == pytest.approx(static_tip(scene), rel=0.04)
    assert np.percentile(residuals, 90) < 0.1
    assert 1.0 < np.median(ratios) < 20.0
    assert runner.fluid.solver.particles.n_fluid == count


@pytest.mark.slow
def test_plain_weak_coupling_diverges_for_a_wall_lighter_than_its_added_mass(tmp_path):
    """The seed paper's plain exchange on the same wall (added mass about 4 times its
    own, above the bound 2 of mpsfem.coupled): the load alternates in sign and grows until
    the coupling-energy guard stops the run (mpsfem.guards.CouplingEnergy, the energy put
    in through the interface and held by the system; measured: t = 0.1 s). That energy at
    the last record is more than five times its value at t = 0.02 s (measured: 41 times),
    and the coupling residual grows with it: its largest value in the last 0.02 s before
    the stop is more than 1.5 times that of the first 0.02 s (measured: 41 against
    13 N/m)."""
    from mpsfem.guards import RunStopped

    scene = load_scene(ONE_SIDED, ['coupling.scheme="plain"'])
    with pytest.raises(RunStopped):
        run_scene(scene, tmp_path, None)
    info = json.loads((tmp_path / "run.json").read_text())
    assert info["status"] == "unstable" and info["stopped_at_t"] < 0.5
    assert "through the interface" in info["message"]
    t, energy = read_series(tmp_path / "timeseries.csv", "interface_energy")
    assert energy[-1] > 5.0 * energy[np.argmin(np.abs(t - 0.02))] > 0.0
    t, residual = read_series(tmp_path / "timeseries.csv", "coupling_residual")
    assert residual[t > t[-1] - 0.02].max() > 1.5 * residual[t <= 0.02].max()


STABILITY_POINTS = [
    # scheme, wall density (kg/m^3), k, stays stable for 0.4 s
    ("plain", 500.0, 10, False),
    ("added_mass", 500.0, 10, True),
    ("added_mass", 100.0, 10, True),
    ("plain", 500.0, 2, False),
    ("added_mass", 500.0, 2, False),
    ("implicit", 500.0, 2, True),
    ("implicit", 100.0, 2, True),
]


@pytest.mark.slow
@pytest.mark.parametrize("scheme, rho_s, k, stable", STABILITY_POINTS)
def test_stability_of_the_coupling_schemes_over_mass_ratio_and_k(tmp_path, scheme, rho_s, k,
                                                                  stable):
    """The one-sided wall at wall densities of 500 and 100 kg/m^3 (modal added-mass ratios
    3.3 and 17 in potential flow, mpsfem.wet_modes) and k = 10 and 2 fluid steps per
    structure step (dt_s = 5 and 1 ms). The plain exchange is stopped by a guard within
    0.4 s at both k; the added-mass scheme holds at dt_s = 5 ms and not at 1 ms, where the
    structure step resolves the wall's second mode and the estimate's excess there (it is
    exact for the first mode only, mpsfem.coupled) is a negative damping. The implicit
    scheme holds at 1 ms at both densities. A run that holds stays bounded (|tip| below
    four times the static deflection) and its mean over the last 0.2 s lies within 10 %
    of the static deflection (the wall still rings)."""
    from mpsfem.guards import RunStopped

    scene = load_scene(ONE_SIDED, [f"structure.rho={rho_s}", f"coupling.k={k}",
                                   f"structure.dt={k * 5e-4}", "time.end=0.4",
                                   f'coupling.scheme="{scheme}"'])
    if not stable:
        with pytest.raises(RunStopped):
            run_scene(scene, tmp_path, None)
        return
    assert run_scene(scene, tmp_path, None)["status"] == "ok"
    t, tip = read_series(tmp_path / "timeseries.csv", "tip_x")
    static = static_tip(scene)
    assert abs(tip).max() < 4.0 * static
    assert tip[t > 0.2].mean() == pytest.approx(static, rel=0.10)


SUBMERGED = Path(__file__).resolve().parent / "scenes" / "submerged_baffle.toml"


def damped_fit(t, x, guess):
    """c + exp(-s t) (a cos 2 pi f t + b sin 2 pi f t) fitted to x(t) by least squares:
    the frequency f (Hz), the mean c and the fitted curve (a callable of t)."""
    from scipy.optimize import curve_fit

    def model(t, c, a, b, s, f):
        return c + np.exp(-s * t) * (a * np.cos(2 * np.pi * f * t) + b * np.sin(2 * np.pi * f * t))

    p, _ = curve_fit(model, t, x, p0=[x.mean(), -x.mean(), 0.0, 5.0, guess], maxfev=20000)
    return p[4], p[0], lambda t: model(t, *p)


WET_POINTS = [
    # scheme, k, wall density (kg/m^3)
    ("added_mass", 10, 7613.6),
    ("added_mass", 10, 380.7),
    ("added_mass", 10, 177.0),
    ("implicit", 2, 380.7),
]


@pytest.mark.slow
@pytest.mark.parametrize("scheme, k, rho_s", WET_POINTS)
def test_submerged_baffle_vibrates_at_the_wet_frequency_of_potential_flow(tmp_path, scheme, k,
                                                                          rho_s):
    """The submerged baffle under a step tip load, at densities that give modal
    added-mass ratios of about 1, 23 and 50 in linear potential flow with the beam's dry
    modes (mpsfem.wet_modes, a method independent of the particles) around the baffle of
    the scene's thickness with its blunt tip (the fluid meets the faces at +-t/2; the
    line baffle's added mass is 16 % smaller). The fitted mean deflection is the static
    one, P L^3 / (3 E I), within 3 % (measured: 0.977-0.985; the fit of 2.5 to 3.5
    cycles of a lightly damped ring). The fitted frequency of the first 0.2 s lies within
    3 % of the wet frequency of potential flow: with the added-mass scheme at
    dt_s = 5 ms (measured at l0 = 5 mm: -1.7 %, -2.5 % and -2.6 % at ratios 1.2, 23 and
    50; of that, Newmark's period error at omega dt_s of 0.4-0.5 is 1.2-2.1 %, the rest
    the lag of an estimate exact for the first mode's shape), and with the implicit
    scheme at dt_s = 1 ms, which has no lag (measured: -1.3 % at ratio 23): the particle
    fluid's added mass is potential flow's. Both far from the dry frequency (1.5 to 7.2
    times the wet one). The impulsive start: the first peak of the fitted curve comes
    within 5 % of the time of the reference's step response (measured: +4.3, +1.5, +3.7
    and -3.0 %), and reaches 0.85 of its height or more (measured: 0.87-0.91; the
    reference is undamped, the particle fluid damps the ring by a tenth a half cycle)."""
    from mpsfem.wet_modes import WetCantilever

    scene = load_scene(SUBMERGED, [f"structure.rho={rho_s}", "time.end=0.2",
                                   f'coupling.scheme="{scheme}"', f"coupling.k={k}",
                                   f"structure.dt={k * 5e-4}"])
    assert run_scene(scene, tmp_path, None)["status"] == "ok"
    t, tip = read_series(tmp_path / "timeseries.csv", "tip_x")
    s = scene.structure
    length = s.tip[1] - s.root[1]
    reference = WetCantilever(0.3, 0.2, 0.15, length, s.thickness, s.E, s.rho, scene.fluid.rho,
                              fluid_thickness=s.thickness)

    def static(y):  # the deflection under the tip load P = 12.5 N/m: P y^2 (3 L - y) / (6 E I)
        return 12.5 * y**2 * (3 * length - y) / (6 * s.E * s.I)

    frequency, mean, fit = damped_fit(t, tip, reference.f[0])
    assert mean == pytest.approx(static(length), rel=0.03)
    assert frequency == pytest.approx(reference.f[0], rel=0.03)
    window = np.linspace(0.0, 0.75 / reference.f[0], 3001)
    step_response = static(length) - reference.tip_history(window, static)
    fitted = fit(window)
    assert (window[np.argmax(fitted)]
            == pytest.approx(window[np.argmax(step_response)], rel=0.05))
    assert fitted.max() > 0.85 * step_response.max()
    assert reference.f_dry[0] > 1.3 * reference.f[0]


ONE_FACE_CASE1 = [
    'motion={kind="none"}', "output.snapshots=[]", "time.end=0.4", "output.every=4e-4",
    "fluid.l0=0.0041", "fluid.dt=4e-4", "fluid.rho=1000.0", "fluid.nu=1e-6",
    "fluid.blocks=[{min=[0.0032,0.0],max=[0.3025,0.0574]}]",
    'coupling.scheme="implicit"', "coupling.k=5", "structure.dt=2e-3",
    'structure.formulation="linear"', "structure.E=6e7", "structure.a1=0.0",
    "structure.a2=0.0"]
"""Case 1's tank at rest with water (rho 1000 kg/m^3, nu 1e-6 m^2/s: the potential-flow
reference has no viscosity; the oil's Stokes layer, sqrt(2 nu / omega) = 1.7 mm, damps the
ring) on the baffle's left face only, 73 spacings of l0 = 4.1 mm up to the face; the
baffle ten times stiffer than the case's (the hydrostatic load bends its tip by 0.6 mm),
linear, undamped."""


@pytest.mark.slow
def test_case1_baffle_wet_on_one_face_rings_at_the_wet_frequency_of_potential_flow(tmp_path):
    """The Case 1 baffle, wet on one face, released straight into the water's hydrostatic
    load (an impulsive start) rings about its static deflection at its first wet
    frequency: the fitted frequency of 0.4 s lies within 3 % of linear potential flow with
    the beam's dry modes in the same tank, p = 0 at the surface (mpsfem.wet_modes; modal
    added-mass ratio 3.1; omega_1^2 L / g = 117, so the surface condition holds), far from
    the dry frequency (2.0 times the wet one). Measured: 23.01 Hz against 22.49 Hz
    (+2.3 %), the same with 1 and 2 numba threads (at PPE tolerance 1e-8) and at
    tolerances 1e-6, 1e-8 and 2e-9. The implicit scheme (no lag) at dt_s = 2 ms: the
    default added-mass scheme on this undamped baffle loses it (the Courant guard stops
    it at t = 0.23 s: its estimate's excess on the short modes, mpsfem.coupled)."""
    from mpsfem.wet_modes import WetCantilever

    scene = load_scene(CASE1, ONE_FACE_CASE1)
    assert run_scene(scene, tmp_path, None)["status"] == "ok"
    t, tip = read_series(tmp_path / "timeseries.csv", "tip_x")
    s = scene.structure
    length = s.tip[1] - s.root[1]
    reference = WetCantilever(0.609, 0.0574, s.root[0], length, s.thickness, s.E, s.rho,
                              scene.fluid.rho, "left")
    frequency, _, _ = damped_fit(t, tip, reference.f[0])
    assert frequency == pytest.approx(reference.f[0], rel=0.03)
    assert reference.f_dry[0] > 1.3 * reference.f[0]


EIGHT_MM = ["fluid.l0=0.008", "fluid.dt=8e-4", "structure.dt=8e-3", "time.end=1.2",
            "fluid.blocks=[{min=[0.0005,0.0],max=[0.6085,0.056]}]", "output.snapshots=[]"]


@pytest.mark.slow
@pytest.mark.parametrize("stiffer", [1e3, 1e4])
def test_stiff_baffle_stays_stable_and_acts_as_a_rigid_wall(tmp_path, stiffer):
    """Case 1 (rolling) at l0 = 8 mm with E a thousand and ten thousand times the case's:
    the run stays stable (the beam's modes now far above what dt_s resolves), the tip
    moves like 1/E relative to the flexible baffle, and the free surface near the wall
    is that of a baffle a hundred thousand times stiffer (the rigid limit): RMS difference
    within 0.5 l0, largest within 1.5 l0. Measured: RMS 0.38 / 0.15 l0 and largest
    1.05 / 0.50 l0 (E x 1e3 / 1e4); two runs whose baffles differ by micrometres drift
    apart by a good part of a particle within the 1.2 s, and the surface probe moves by
    whole rows of particles, the particle method's sensitivity rather than the
    baffle's."""
    def run(factor, folder):
        scene = load_scene(CASE1, EIGHT_MM + [f"structure.E={6e6 * factor:g}"])
        info = run_scene(scene, folder, None)
        assert info["status"] == "ok"
        _, tip = read_series(folder / "timeseries.csv", "tip_x")
        _, eta = read_series(folder / "timeseries.csv", "eta_left")
        return abs(tip).max(), eta

    flexible, _ = run(1.0, tmp_path / "flexible")
    stiff, eta = run(stiffer, tmp_path / "stiff")
    _, eta_rigid = run(1e5, tmp_path / "rigid")
    assert stiff < 3.0 * flexible / stiffer
    assert np.sqrt(np.mean((eta - eta_rigid) ** 2)) < 0.5 * 0.008
    assert abs(eta - eta_rigid).max() < 1.5 * 0.008


TIP_PULSE = {"kind": "point", "node": "tip", "magnitude": 20.0, "direction": [1.0, 0.0],
             "history": {"kind": "ramp_ramp", "t_up": 0.01, "t_down": 0.02}}
"""A short tip impulse on the one-sided wall (N per metre of depth): 20 N/m is about a
tenth of the hydrostatic resultant the wall holds."""


def _one_sided_data():
    import tomllib

    return tomllib.loads(ONE_SIDED.read_text(encoding="utf-8"))


@pytest.mark.slow
def test_structure_loads_in_a_dry_coupled_run_match_the_structure_alone(tmp_path):
    """The scene's structure loads act in coupled runs. With the fluid far from the wall
    (a small block in the opposite corner, out of every kernel's reach, and no gravity
    to make it flow) the coupled run with a tip pulse must give the tip history of the
    structure-only run of the same beam under the same pulse, to round-off: the tank's
    wall particles beside the clamp, in relative motion with the baffle's, make no
    pressure on it (mpsfem.fluid.operators.divergence)."""
    from mpsfem.scene import parse_scene

    data = _one_sided_data()
    data["time"]["end"] = 0.2
    data["structure"]["loads"] = [TIP_PULSE]
    data["fluid"]["blocks"] = [{"min": [0.0, 0.0], "max": [0.03, 0.03]}]
    data["fluid"]["gravity"] = [0.0, 0.0]
    coupled = parse_scene(data)
    dry = {key: data[key] for key in ("name", "description", "time", "output")}
    dry["structure"] = {**data["structure"], "loads": [TIP_PULSE]}
    dry["probes"] = [p for p in data["probes"] if p["kind"] == "beam_displacement"]
    run_scene(coupled, tmp_path / "coupled", None)
    run_scene(parse_scene(dry), tmp_path / "dry", None)
    t, wet_tip = read_series(tmp_path / "coupled" / "timeseries.csv", "tip_x")
    _, dry_tip = read_series(tmp_path / "dry" / "timeseries.csv", "tip_x")
    assert abs(dry_tip).max() > 1e-4
    np.testing.assert_allclose(wet_tip, dry_tip, rtol=0.0, atol=1e-9 * abs(dry_tip).max())


@pytest.mark.slow
def test_a_tip_pulse_under_water_changes_the_tip_history(tmp_path):
    """The same pulse on the wall holding its water: the tip history departs from the
    unloaded run's by more than a tenth of the pulse's dry peak (the fluid's added mass
    slows the answer but does not cancel it)."""
    from mpsfem.scene import parse_scene

    data = _one_sided_data()
    data["time"]["end"] = 0.15
    run_scene(parse_scene(data), tmp_path / "still", None)
    data["structure"]["loads"] = [TIP_PULSE]
    run_scene(parse_scene(data), tmp_path / "pulse", None)
    _, still = read_series(tmp_path / "still" / "timeseries.csv", "tip_x")
    _, pulse = read_series(tmp_path / "pulse" / "timeseries.csv", "tip_x")
    s = parse_scene(data).structure
    length = s.tip[1] - s.root[1]
    static_peak = 20.0 * length**3 / (3 * s.E * s.I)
    assert abs(pulse - still).max() > 0.1 * static_peak
