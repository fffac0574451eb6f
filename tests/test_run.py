"""The time loop end to end: outputs, exactness against the modal solution, guards."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from mpsfem.structure import part as structure_part
from mpsfem.cli import main
from mpsfem.compare import errors, read_series
from mpsfem.reference import CantileverModal
from mpsfem.guards import RunStopped
from mpsfem.run import run_scene
from mpsfem.structure.part import build_history
from mpsfem.scene import load_scene

SCENES = Path(__file__).resolve().parent.parent / "workflow" / "scenes"
TEST1 = SCENES / "cantilever_test1.toml"
SHORT = ["structure.elements=8", "time.end=0.2"]


def test_structure_scene_never_imports_the_fluid_solver(tmp_path):
    code = (
        "import sys; from mpsfem.scene import load_scene; from mpsfem.run import run_scene;"
        f"run_scene(load_scene({str(TEST1)!r}, ['time.end=0.01']), {str(tmp_path)!r}, None);"
        "print(sorted(m for m in sys.modules if m.startswith('mpsfem.fluid')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
    info = json.loads((tmp_path / "run.json").read_text())
    assert info["status"] == "ok" and info["parts"] == ["structure"]
    assert set(info["wall_time_s"]) == {"compile", "structure", "output"}


@pytest.mark.parametrize("formulation", ["linear", "corotational"])
def test_run_agrees_with_the_exact_modal_solution(tmp_path, formulation):
    scene = load_scene(TEST1, SHORT + [f"structure.formulation={formulation}"])
    run_scene(scene, tmp_path, None)
    t, y = read_series(tmp_path / "timeseries.csv", "tip_uy")
    spec = scene.structure
    model = CantileverModal(spec.E, spec.I, spec.rho, spec.A, math.dist(spec.root, spec.tip),
                            n_modes=40)
    load = spec.loads[0]
    exact = model.tip_displacement(t, load.magnitude, build_history(load.history).breakpoints)
    e = errors(t, y, t, exact)
    assert e["rms"] < 5e-3 and e["max"] < 1e-2
    # the compared response is not trivially small: about 1.6 % of L at the tip
    assert 1.0 < np.max(np.abs(exact)) < 2.0


def test_undamped_energy_balance_is_exact(tmp_path):
    """Average-acceleration Newmark: E_{n+1} - E_n = (F_n + F_{n+1})/2 . (y_{n+1} - y_n)."""
    run_scene(load_scene(TEST1, SHORT), tmp_path, None)
    frame = pd.read_csv(tmp_path / "timeseries.csv").pivot(index="t", columns="quantity",
                                                            values="value")
    energy = frame.energy_kinetic + frame.energy_strain
    assert frame.energy_work.max() > 0
    assert np.max(np.abs(energy - frame.energy_work)) < 1e-9 * frame.energy_work.max()


class NaNAfter:
    """Wraps an integrator and spoils its displacement after a number of steps."""

    def __init__(self, inner, steps):
        self.inner, self.steps = inner, steps

    def step(self, force):
        self.inner.step(force)
        self.steps -= 1
        if self.steps <= 0:
            self.inner.y[5] = np.nan

    def __getattr__(self, name):
        return getattr(self.inner, name)


def test_unstable_run_stops_keeps_output_and_marks_status(tmp_path, monkeypatch):
    real = structure_part.make_integrator
    monkeypatch.setattr(structure_part, "make_integrator",
                        lambda spec, beam: NaNAfter(real(spec, beam), 50))
    scene = load_scene(TEST1, SHORT)
    with pytest.raises(RunStopped, match=r"step \d+, t = .* non-finite .* dof 5 \(node 1\)"):
        run_scene(scene, tmp_path, None)
    info = json.loads((tmp_path / "run.json").read_text())
    assert info["status"] == "unstable" and "non-finite" in info["message"]
    # steps: those done (the 50th spoiled the state and was caught), not those planned
    assert info["steps"] == info["stopped_at_step"] == 50 and info["planned_steps"] == 2000
    kept = pd.read_csv(tmp_path / "timeseries.csv")
    assert 0 < kept.t.max() < scene.end_time


def test_run_json_names_the_commit_the_run_started_from(tmp_path, monkeypatch):
    """A long run outlives commits made while it runs: run.json keeps the commit of the
    start (the code that was imported), not the one at the time it is written."""
    import mpsfem.outputs
    import mpsfem.run
    monkeypatch.setattr(mpsfem.run, "git_commit", lambda: "commit-at-start")
    monkeypatch.setattr(mpsfem.outputs, "git_commit", lambda: "commit-at-end")
    run_scene(load_scene(TEST1, SHORT), tmp_path, None)
    assert json.loads((tmp_path / "run.json").read_text())["git_commit"] == "commit-at-start"


def test_energy_growth_guard():
    class Fake:
        y = np.zeros(6)

        def kinetic_energy(self):
            return 2.0

        def strain_energy(self):
            return 0.0

    with pytest.raises(RunStopped, match="energy growth"):
        structure_part.check_structure(Fake(), 7, 0.1, work=1.0)
    structure_part.check_structure(Fake(), 7, 0.1, work=2.0)


def test_cli_reports_scene_errors_with_exit_code_2(tmp_path, capsys):
    code = main(["run", str(TEST1), "--out", str(tmp_path), "--set", "structure.E=0"])
    assert code == 2
    assert "'structure.E' must be > 0, got 0" in capsys.readouterr().err
    assert not (tmp_path / "run.json").exists()


def static_tip(spec):
    """Tip deflection (x, y) of the scene's beam under its loads at full magnitude,
    K_ff y_f = F_f with the stiffness the runs use."""
    part = structure_part.build_structure(spec)
    beam, free = part.beam, part.beam.free
    y = np.zeros(beam.ndof)
    force = sum(part.patterns)
    y[free] = np.linalg.solve(beam.stiffness()[np.ix_(free, free)], force[free])
    tip = 3 * beam.node_index("tip")
    return y[tip], y[tip + 1]


def test_plane_strain_stiffens_bending_and_stretching_by_one_minus_nu_squared():
    """E/(1 - nu^2) for plane strain; E as given by default: the cantilever's static tip
    deflection is P L^3 / (3 E I) across and N L / (E A) along (exact for cubic
    elements), and shrinks by 1 - nu^2 = 0.91 for nu = 0.3 in plane strain."""
    load = "structure.loads=[{kind='point', node='tip', magnitude=9000.0, direction=[0.6, 0.8], "\
           "history={kind='constant'}}]"
    plain = load_scene(TEST1, [load]).structure
    strip = load_scene(TEST1, [load, "structure.plane_strain=true", "structure.nu=0.3"]).structure
    ux, uy = static_tip(plain)
    L, P = 100.0, 9000.0
    assert uy == pytest.approx(0.8 * P * L**3 / (3 * plain.E * plain.I), rel=1e-10)
    assert ux == pytest.approx(0.6 * P * L / (plain.E * plain.A), rel=1e-10)
    sx, sy = static_tip(strip)
    assert sx / ux == pytest.approx(1 - 0.3**2, rel=1e-12)
    assert sy / uy == pytest.approx(1 - 0.3**2, rel=1e-12)
