r"""A coupled rolling-tank case: its displacement histories measured, compared, checked.

Per level (``convergence.csv``, one row a run): the status of the run, the amplitude and
period of each displacement probe (tank frame) after the first roll period, the
self-convergence error of the tip history against the finest level, the wall time of the
time loop (compile time apart, in its own column) and the particle counts.

* Amplitude: half the peak-to-peak displacement over :math:`t \ge T_{roll} = 1/f`
  (the start-up of the first roll period left out). Period: the mean spacing of the
  upward crossings of the mean over the same window (:func:`mpsfem.compare.period`).
* Self-convergence: :func:`mpsfem.compare.errors` of a level's tip history against the
  finest level's on the finest's sample times (relative RMS, over the finest amplitude);
  a run that did not reach its end has none.
* Coupling residual (:func:`mpsfem.coupled.interface_residual`, recorded by the run with
  the norm of the load the beam carried, ``interface_load``): the median of each over the
  second roll period, :math:`T_{roll} \le t < 2 T_{roll}`, and over the last; reported
  as the residual over the load in each window and the growth of the residual from the
  first window to the last (NaN for a run whose series lacks them).
* Geometry of each level: the fluid's area (fluid particles times :math:`l_0^2`) against
  the paper's, :math:`W h - t h_w` (tank width, Table 1 depth, the baffle's thickness and
  wetted length), as a relative error and as the still depth it amounts to; the baffle's
  faces stand at :math:`\pm t/2` at every level (:mod:`mpsfem.fluid.barrier`).
* Convergence of the tip amplitude over three levels (:func:`mpsfem.compare.richardson`):
  whether the successive differences shrink, the observed order and the Richardson
  estimate of the converged amplitude.
* Exact resonance: the same level run at :math:`f_1` (rule coupled_resonance) against the
  paper's frequency: the amplitudes of both and the RMS of the difference of the two
  histories over the paper run's amplitude.
* Experimental reference: every tidy CSV (``t_s, quantity, value_mm``) of the case's
  reference folder, with its YAML sidecar (``time_offset_s`` is added to the curve's
  times), is compared with the probe of the same name: RMS error and period error against
  the config's bands. Where the folder has none, each probe's row says
  "no experimental reference in this repository": never a pass.

Added mass. The potential-flow added mass per unit depth of a rigid vertical plate
spanning a fluid layer of depth :math:`h` from the (rigid) bottom to a free surface held
at :math:`\phi = 0` (the impulsive, high-frequency limit), translating horizontally, with
fluid of infinite extent on the face, is Westergaard's incompressible series
(H. M. Westergaard, "Water pressures on dams during earthquakes", Trans. ASCE 98, 1933,
418-433): the pressure on the face is
:math:`p(z) = \frac{8 \rho a h}{\pi^2}\sum_n \frac{(-1)^{n+1}}{(2n-1)^2}\cos\lambda_n z`,
:math:`\lambda_n = (2n-1)\pi/(2h)`, and its integral over the depth

.. math:: m_a^{face} = \frac{16}{\pi^3}\sum_{n\ge1}\frac{1}{(2n-1)^3}\,\rho h^2
          = \frac{14\,\zeta(3)}{\pi^3}\,\rho h^2 = 0.5428\,\rho h^2

(Westergaard's own parabolic fit gives :math:`7/12 = 0.583`). With fluid on both faces
:math:`m_a = 2 \cdot 0.5428\,\rho h_w^2`, against the baffle's own mass per unit depth
:math:`m_s = \rho_s t L`. The wetted height :math:`h_w`: :math:`\min(L, h)` for a baffle
standing on the bottom (Cases 1-2: :math:`h_w = L = h`); for a baffle hanging from the
lid (Case 3) its draft :math:`\max(0, h - y_{tip})`, which is 0 at the paper's depth (the
tip at the still surface; the same constant then only gives the order of magnitude,
the plate not reaching the bottom). The sloshing waves wet more than that while the
tank rolls: the ratio is the still-water one. A rigid plate's added mass is an upper
scale of the modal one of the cantilever's first mode. It is the number that decides the
stability of the staggered exchange (Causin, Gerbeau & Nobile 2005, Comput. Methods Appl.
Mech. Eng. 194, 4506; see mpsfem.coupled).
"""

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import yaml
from _common import start
from _fluid import check, log_checks, run_info, status_check, write_metrics

from mpsfem.compare import errors, period, read_series, richardson
from mpsfem.scene import load_scene

WESTERGAARD = 14.0 * 1.2020569031595942 / math.pi**3

NO_REFERENCE = "no experimental reference in this repository"


def window_measures(series_path, probe: str, t_from: float) -> dict:
    """Amplitude (half peak-to-peak, mm) and period (s) of a probe over t >= t_from."""
    t, y = read_series(series_path, probe)
    late = t >= t_from - 1e-12
    if late.sum() < 3:
        return {"amplitude_mm": float("nan"), "period_s": float("nan")}
    return {"amplitude_mm": 0.5e3 * float(np.ptp(y[late])),
            "period_s": period(t[late], y[late])}


def residual_measures(series_path, t_roll: float) -> dict:
    """Median coupling residual and carried load over the second roll period and over the
    last (docstring), and from them the residual over the load in each window and the
    residual's growth; NaN where the run did not record them."""
    keys = ("residual_over_load_second", "residual_over_load_last", "residual_growth")
    try:
        t, r = read_series(series_path, "coupling_residual")
        _, load = read_series(series_path, "interface_load")
    except KeyError:
        return dict.fromkeys(keys, float("nan"))
    second = (t >= t_roll - 1e-12) & (t < 2.0 * t_roll)
    last = t >= t[-1] - t_roll
    if not second.any():
        return dict.fromkeys(keys, float("nan"))
    early, late = np.median(r[second]), np.median(r[last])  # numpy floats: 0 / 0 is NaN
    with np.errstate(divide="ignore", invalid="ignore"):
        ratios = (early / np.median(load[second]), late / np.median(load[last]), late / early)
    return dict(zip(keys, map(float, ratios)))


def main(snakemake):
    """Added mass of one face of a rigid plate spanning the depth h, over rho h^2 (docstring)."""

    log = start(snakemake)
    s = snakemake.params.settings
    case = snakemake.wildcards.case
    scene = load_scene(snakemake.input.scene)
    probes = s["probes"]
    tip = probes[0]
    resonance = json.loads(open(snakemake.input.resonance).read())

    def level_row(series_path, info_path, frequency: float) -> dict:
        """What the comparison reads from one run."""
        info = run_info(info_path)
        wall = info.get("wall_time_s", {})
        row = {"l0": info.get("l0"), "dt": info.get("fluid_dt"),
               "structure_dt": info.get("structure_dt"), "status": info.get("status"),
               "message": info.get("message", ""), "stopped_at_t": info.get("stopped_at_t"),
               "end": float(pd.read_csv(series_path)["t"].max()),
               "wall_s": wall.get("coupled"), "compile_s": wall.get("compile"),
               "steps": info.get("steps"), "particles": info.get("particles"),
               "fluid_particles": info.get("fluid_particles"), "path": str(series_path)}
        for probe in probes:
            m = window_measures(series_path, probe, 1.0 / frequency)
            row[f"{probe}_amplitude_mm"], row[f"{probe}_period_s"] = m["amplitude_mm"], m["period_s"]
        row.update(residual_measures(series_path, 1.0 / frequency))
        return row

    f_paper = scene.motion.frequency_hz
    table = pd.DataFrame([level_row(p, i, f_paper)
                          for p, i in zip(snakemake.input.series, snakemake.input.info)])
    # --- geometry of each level against the paper's (docstring)
    st = scene.structure
    length = math.dist(st.root, st.tip)
    depth = s["depth"]
    bottom = min(st.root[1], st.tip[1]) <= 1e-9
    wetted = min(length, depth) if bottom else max(0.0, depth - min(st.root[1], st.tip[1]))
    xs = [x for x, _ in scene.walls[0].points]
    width = max(xs) - min(xs)
    area = width * depth - st.thickness * wetted
    fluid_area = table["fluid_particles"].astype(float) * table["l0"].astype(float) ** 2
    table["area_error"] = fluid_area / area - 1.0
    table["still_depth_mm"] = 1e3 * (fluid_area + st.thickness * wetted) / width
    finest = table.iloc[-1]
    t_f, y_f = read_series(finest["path"], tip)
    table["e_rms"] = np.nan
    table["e_max"] = np.nan
    for k in table.index[:-1]:
        if table.at[k, "status"] == "ok" and finest["status"] == "ok":
            t, y = read_series(table.at[k, "path"], tip)
            err = errors(t, y, t_f, y_f)
            table.at[k, "e_rms"], table.at[k, "e_max"] = err["rms"], err["max"]
    table.to_csv(snakemake.output.convergence, index=False)

    # --- the exact resonance against the paper's frequency at the same level
    res = level_row(snakemake.input.resonance_series, snakemake.input.resonance_info,
                    resonance["frequency_hz"])
    same = table[np.isclose(table.l0.astype(float), float(res["l0"]))].iloc[0]
    t_p, y_p = read_series(same["path"], tip)
    t_r, y_r = read_series(snakemake.input.resonance_series, tip)
    # over the time both runs reached (a run that stopped is compared up to where it stopped)
    common = min(res["end"], same["end"])
    keep_p, keep_r = t_p <= common + 1e-12, t_r <= common + 1e-12
    difference = (errors(t_r[keep_r], y_r[keep_r], t_p[keep_p], y_p[keep_p])["rms"]
                  if keep_p.sum() > 2 and np.abs(y_p[keep_p]).max() > 0 else float("nan"))
    resonance_summary = {
        "frequency_hz": resonance["frequency_hz"], "paper_frequency_hz": f_paper,
        "l0": res["l0"], "status": res["status"], "paper_status": same["status"],
        "tip_amplitude_mm": res[f"{tip}_amplitude_mm"],
        "paper_tip_amplitude_mm": same[f"{tip}_amplitude_mm"],
        "tip_period_s": res[f"{tip}_period_s"],
        "amplitude_change": res[f"{tip}_amplitude_mm"] / same[f"{tip}_amplitude_mm"] - 1.0,
        "rms_difference": difference,
        "compared_to_t": common,
        "rms_difference_note": "RMS of (tip at f_1 - tip at the paper's f) over the paper run's "
                               "amplitude, tank frame, the paper run's sample times up to "
                               "compared_to_t (where the first of the two stopped)",
    }

    # --- convergence of the tip amplitude over the last three levels (docstring)
    amplitudes = table[f"{tip}_amplitude_mm"].astype(float).to_numpy()
    ok = bool((table["status"] == "ok").all())
    convergence = (richardson(amplitudes[-3:]) if len(table) >= 3 and ok else None)

    # --- added mass (docstring)
    added = 2.0 * WESTERGAARD * scene.fluid.rho * wetted**2
    own = st.rho * st.thickness * length
    added_mass = {"ratio": added / own, "added_kg_per_m": added, "baffle_kg_per_m": own,
                  "wetted_m": wetted, "mounting": "bottom" if bottom else "lid",
                  "formula": "m_a = 2 (14 zeta(3) / pi^3) rho h_w^2 (Westergaard 1933, both faces, "
                             "rigid plate, phi = 0 at the surface); m_s = rho_s t L"}

    # --- checks: the finest run's guards (paper configuration), or, where the config stores
    # regression values (CI), the run against them: its status (and where it stopped), the
    # amplitude and period where stored (not where the stored run stopped before t = 1/f),
    # the final fluid particle count
    label = f"l0 {finest['l0'] * 1e3:g} mm, dt {finest['dt']:g} s, to {finest['end']:g} s"
    regression = s.get("regression")
    if not regression:
        checks = [status_check(run_info(snakemake.input.info[-1]), label)]
    else:
        source = "regression value of workflow/config (measured at this level; not a physics claim)"
        stored = regression["status"]
        checks = [check(f"run status '{finest['status']}' is the stored '{stored}'",
                        1.0 if finest["status"] == stored else 0.0, 1.0, 1.0, source)]
        if stored != "ok":
            r = regression["stopped_at_t"]
            stop = finest["stopped_at_t"]
            checks.append(check(f"stopped at t [s] against {r['value']:g} (atol {r['atol']:g})",
                                float("nan") if stop is None else float(stop),
                                r["value"] - r["atol"], r["value"] + r["atol"], source))
        for key, column in (("tip_amplitude_mm", f"{tip}_amplitude_mm"),
                            ("tip_period_s", f"{tip}_period_s")):
            if key in regression:
                r = regression[key]
                low, high = sorted((r["value"] * (1 - r["rtol"]), r["value"] * (1 + r["rtol"])))
                checks.append(check(f"{key} against {r['value']:g} (rtol {r['rtol']:g})",
                                    float(finest[column]), low, high, source))
        r = regression["fluid_particles"]
        checks.append(check(f"final fluid particles against {r['value']} (atol {r['atol']})",
                            float(finest["fluid_particles"]), r["value"] - r["atol"],
                            r["value"] + r["atol"], source))

    # --- the experimental reference slot
    references = []
    curves = [Path(p) for p in snakemake.input.references if p.endswith(".csv")]
    for curve in curves:
        meta = yaml.safe_load(curve.with_suffix(".yaml").read_text())
        data = pd.read_csv(curve)
        offset = float(meta.get("time_offset_s", 0.0))
        for quantity, rows in data.groupby("quantity"):
            if quantity not in probes:
                log.warning("%s: quantity %r is no probe of the case (%s)", curve, quantity, probes)
                continue
            t_sim, y_sim = read_series(finest["path"], quantity)
            err = errors(t_sim, 1e3 * y_sim, rows.t_s.to_numpy() + offset, rows.value_mm.to_numpy())
            where = f"{meta.get('citation', curve.name)}, {meta.get('figure', '')}"
            checks.append(check(f"{quantity} vs {curve.name}: RMS error", err["rms"], 0.0,
                                s["reference"]["rms"], where))
            checks.append(check(f"{quantity} vs {curve.name}: |period error|", abs(err["period"]),
                                0.0, s["reference"]["period"], where))
            references.append({"metric": f"{quantity} vs {curve.name}", "result": "compared",
                               "note": where})
    if not curves:
        references = [{"metric": f"{probe} against experiment", "result": "no reference",
                       "note": f"{NO_REFERENCE} ({s['reference']['folder']}/README.md gives the "
                               "format of one)"} for probe in probes]

    # --- report-only rows
    report = [{"metric": "added-mass ratio m_a / m_s (still water)", "value": added_mass["ratio"],
               "note": f"Westergaard rigid plate, both faces, h_w = {wetted * 1e3:.1f} mm"}]
    if regression:
        guards = "quiet" if finest["status"] == "ok" else finest["message"]
        report.append({"metric": f"guards of the run ({label}): {guards}",
                       "value": 1.0 if finest["status"] == "ok" else 0.0,
                       "note": "1: reached the end time; checked against the stored status"})
    for _, row in table.iterrows():
        at = f"l0 {row['l0'] * 1e3:g} mm"
        report.append({"metric": f"tip amplitude [mm], {at} ({row['status']})",
                       "value": row[f"{tip}_amplitude_mm"], "note": "half peak-to-peak, t >= 1/f"})
        report.append({"metric": f"tip period [s], {at}", "value": row[f"{tip}_period_s"],
                       "note": f"roll period {1 / f_paper:.4g} s"})
        report.append({"metric": f"time-loop wall time [s], {at}", "value": row['wall_s'],
                       "note": f"compile {row['compile_s']:.1f} s apart"})
        if np.isfinite(row["residual_growth"]):
            report.append({"metric": f"coupling residual over the carried load, last roll "
                                     f"period, {at}",
                           "value": row["residual_over_load_last"],
                           "note": f"{row['residual_over_load_second']:.3g} over the second; "
                                   f"residual growth x {row['residual_growth']:.3g} (medians)"})
        report.append({"metric": f"fluid area error against the paper's, {at}",
                       "value": row["area_error"],
                       "note": f"still depth {row['still_depth_mm']:.2f} mm against "
                               f"{depth * 1e3:g} mm; faces at +-t/2 = "
                               f"{st.thickness * 5e2:g} mm"})
        if np.isfinite(row["e_rms"]):
            report.append({"metric": f"self-convergence RMS error of the tip, {at}",
                           "value": row['e_rms'], "note": f"against l0 {finest['l0'] * 1e3:g} mm"})
    if convergence is not None:
        converging = "shrink" if convergence["converging"] else "do not shrink"
        report.append({"metric": "observed order of the tip amplitude (last three levels)",
                       "value": convergence["order"],
                       "note": f"successive differences {convergence['difference_coarse']:.3g}, "
                               f"{convergence['difference_fine']:.3g} mm: they {converging}"})
        report.append({"metric": "Richardson estimate of the converged tip amplitude [mm]",
                       "value": convergence["extrapolated"],
                       "note": "NaN where the differences do not shrink monotonically"})
    report.append({"metric": f"tip amplitude change at f_1 = {resonance['frequency_hz']:.4f} Hz",
                   "value": resonance_summary["amplitude_change"],
                   "note": f"against {f_paper:g} Hz, l0 {res['l0'] * 1e3:g} mm"})
    report.append({"metric": "RMS difference of the tip, f_1 against the paper's f",
                   "value": difference,
                   "note": f"over the paper run's amplitude, t <= {common:.3g} s"})

    measures = {probe: {"amplitude_mm": float(finest[f"{probe}_amplitude_mm"]),
                                           "period_s": float(finest[f"{probe}_period_s"])}
                for probe in probes}
    write_metrics(
        snakemake.output.metrics, checks, report=report, references=references,
        case=case, tip_probe=tip, tip_amplitude_mm=float(finest[f"{tip}_amplitude_mm"]),
        tip_period_s=float(finest[f"{tip}_period_s"]), probes=measures,
        wall_s=float(finest["wall_s"]), compile_s=float(finest["compile_s"]),
        fluid_particles=int(finest["fluid_particles"]), particles=int(finest["particles"]),
        status=finest["status"], message=finest["message"], end=float(finest["end"]),
        **{key: float(finest[key]) if np.isfinite(finest[key]) else None
           for key in ("residual_over_load_second", "residual_over_load_last", "residual_growth")},
        stopped_at_t=None if finest["status"] == "ok" else float(finest["stopped_at_t"]),
        l0=float(finest["l0"]), dt=float(finest["dt"]), structure_dt=float(finest["structure_dt"]),
        roll_frequency_hz=f_paper, roll_amplitude_deg=scene.motion.amplitude_deg,
        levels=json.loads(table.drop(columns="path").to_json(orient="records")),
        resonance=resonance_summary, added_mass=added_mass, convergence=convergence,
        notes={"amplitude": "half peak-to-peak of the tank-frame x displacement, t >= 1/f",
               "period": "mean spacing of upward crossings of the mean, t >= 1/f",
               "wall_s": "the time loop of the finest level; compile time apart (compile_s)"})
    log_checks(log, checks)
    log.info("%s: tip amplitude %.3g mm, period %.4g s, added-mass ratio %.3g", case,
             finest[f"{tip}_amplitude_mm"], finest[f"{tip}_period_s"], added_mass["ratio"])


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 (the object Snakemake's script directive defines)
