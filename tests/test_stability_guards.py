"""The stability guards of a run: each fires on a set-up made unstable on purpose, with
exit code 3 and the partial output kept, and stays quiet on a stable one."""

import json
from pathlib import Path

import numpy as np
import pytest

from mpsfem.cli import main
from mpsfem.compare import read_series
from mpsfem.coupled import CoupledRunner
from mpsfem.guards import GUARDS, RunStopped
from mpsfem.run import run_scene
from mpsfem.scene import load_scene

SCENES = Path(__file__).resolve().parent / "scenes"
ONE_SIDED = SCENES / "one_sided_wall.toml"
CASE1 = Path(__file__).resolve().parent.parent / "workflow" / "scenes" / "case1.toml"
CASE1_COARSE = ["fluid.l0=0.008", "fluid.dt=8e-4", "structure.dt=8e-3",
                "fluid.blocks=[{min=[0.0005,0.0],max=[0.6085,0.056]}]", "output.snapshots=[]"]


def run_cli(scene, tmp_path, overrides):
    """Exit code and run.json of ``mpsfem run`` on ``scene`` with ``overrides``."""
    out = tmp_path / "run"
    args = ["run", str(scene), "--out", str(out), "--quiet"]
    for item in overrides:
        args += ["--set", item]
    code = main(args)
    return code, json.loads((out / "run.json").read_text()), out


@pytest.mark.slow
def test_coupling_energy_guard_stops_the_plain_exchange_on_a_light_wall(tmp_path):
    """The one-sided wall at 500 kg/m^3 (modal added-mass ratio 3.3, above the plain
    exchange's bound 2 of mpsfem.coupled): the energy the lagged load feeds in stops the
    run, before any fluid guard (measured without this guard: the Courant guard at
    t = 0.16 s). Exit code 3, the series up to the stop kept, the gain recorded in it."""
    code, info, out = run_cli(ONE_SIDED, tmp_path, ['coupling.scheme="plain"',
                                                    "structure.rho=500", "time.end=0.4"])
    assert code == 3 and info["status"] == "unstable"
    assert "mechanical energy" in info["message"] and info["stopped_at_t"] < 0.16
    t, gain = read_series(out / "timeseries.csv", "energy_gain")
    assert t[-1] == pytest.approx(info["stopped_at_t"], abs=0.006)
    assert gain[-1] > gain[t < 0.03].max()


@pytest.mark.slow
def test_coupling_energy_guard_is_quiet_on_the_added_mass_scheme(tmp_path):
    """The scene's own wall (1000 kg/m^3, uniform-translation added-mass ratio 5.4) with
    the added-mass scheme holds for 3 s: the system's energy never rises above its
    initial value by half the guard's margin (measured: at most 13.2 mJ/m, 0.28 of it,
    in the first 0.4 s as the wall swings out) and ends below it, the wall's damping
    taking out more than the estimate's excess feeds in (measured: -6.9 mJ/m)."""
    scene = load_scene(ONE_SIDED, ["time.end=3.0"])
    assert run_scene(scene, tmp_path, None)["status"] == "ok"
    t, gain = read_series(tmp_path / "timeseries.csv", "energy_gain")
    runner = CoupledRunner(scene)
    runner.start()
    margin = GUARDS.coupling_energy * runner.energy.scale
    assert gain.max() < 0.5 * margin
    assert gain[-1] < 0.0


def test_coupling_energy_guard_is_off_in_a_rolling_tank():
    """A tank that rolls does work on the fluid that the balance does not add up."""
    runner = CoupledRunner(load_scene(CASE1, CASE1_COARSE))
    runner.start()
    assert not runner.energy.active
    still = CoupledRunner(load_scene(CASE1, CASE1_COARSE + ['motion={kind="none"}']))
    still.start()
    assert still.energy.active and still.energy.scale > 0.0


def test_non_finite_baffle_displacement_stops_the_run():
    """A NaN in the beam's state is named with its degree of freedom and node."""
    runner = CoupledRunner(load_scene(ONE_SIDED))
    runner.start()
    runner.check(1, 5e-4)  # a finite state passes
    runner.baffle.part.integrator.y[3 * 4 + 1] = np.nan
    assert runner.unsafe()
    with pytest.raises(RunStopped, match="non-finite structure displacement at dof 13 .node 4"):
        runner.check(2, 1e-3)


@pytest.mark.slow
def test_newton_failure_of_the_corotational_beam_stops_with_exit_3(tmp_path):
    """Case 1 at l0 = 8 mm with a Newton tolerance below round-off and one iteration: the
    first structure step fails, exit 3, the cause in run.json; with the scene's settings
    the same 0.1 s completes."""
    code, info, _ = run_cli(CASE1, tmp_path, CASE1_COARSE + ["time.end=0.1",
                                                           "structure.tol=1e-15",
                                                           "structure.max_iter=1"])
    assert code == 3 and info["status"] == "unstable"
    assert "Newton did not converge" in info["message"]
    assert info["stopped_at_t"] == pytest.approx(8e-3)
    code, info, _ = run_cli(CASE1, tmp_path / "ok", CASE1_COARSE + ["time.end=0.1"])
    assert code == 0 and info["status"] == "ok"


@pytest.mark.slow
def test_pressure_solve_that_does_not_converge_stops_with_exit_3(tmp_path):
    """A PPE tolerance below round-off cannot be reached: the solve hits its iteration
    cap and the run stops with exit 3, naming the pressure solve; at the scene's
    tolerance the same steps complete."""
    code, info, _ = run_cli(ONE_SIDED, tmp_path, ["fluid.ppe_tol=1e-30", "time.end=0.01"])
    assert code == 3 and info["status"] == "unstable"
    assert "pressure solve failed" in info["message"]
    code, info, _ = run_cli(ONE_SIDED, tmp_path / "ok", ["time.end=0.01"])
    assert code == 0 and info["status"] == "ok"
