"""paper/generated/numbers.tex: one LaTeX macro per number the manuscript quotes.

Macro names are the quantity followed by the case name in CamelCase with digits spelled
out (cantilever_test1 -> CantileverTestOne, case1 -> CaseOne), e.g. \\TimeOrderCantileverTestOne.
Sources: the structural metrics and convergence tables, one structural run.json (machine
and versions), the fluid metrics (one metrics.json per study, in the order of the rule's
``fluid_studies``), the roll and dam-break scenes (amplitude, frequency; the layer front), the tank cases' scenes (depth,
snapshot times, Courant limit, collision distance), the coupled configuration (k, the
levels' time steps), two solver constants, and, where the coupled rules
exist, the coupled metrics ({RUNS}/coupled/<case>/metrics.json). A value that is missing or
not finite is written as n/a; the coupled macros are absent until those runs exist (the
manuscript gives them an n/a default).
"""

import json
import math
from pathlib import Path

import pandas as pd
from _common import start
from paper_tex import NOT_AVAILABLE, camel, fixed, macro_lines, sci, spoken_list, tex

from mpsfem.constants import COLLISION_DISTANCE
from mpsfem.fluid.settings import GAMMA_MIXED_SOURCE
from mpsfem.scene import load_scene


def read(path) -> dict:
    return json.loads(Path(path).read_text())


def entry(metrics: dict, prefix: str, key: str = "checks") -> dict:
    """The check (or report row) whose metric name starts with ``prefix``."""
    for item in metrics.get(key, []):
        if item["metric"].startswith(prefix):
            return item
    raise KeyError(f"no {key} entry starting with {prefix!r} in {sorted(metrics)}")


def percent(x: float, fmt: str = ".2g") -> str:
    return fixed(100.0 * x if x is not None else None, fmt)


def all_pass(metrics: dict) -> bool:
    return all(c["pass"] for c in metrics["checks"])


def verdict(metrics: dict) -> str:
    failed = [c for c in metrics["checks"] if not c["pass"]]
    return "every check passes" if not failed else f"{len(failed)} check(s) fail"


def main(snakemake):
    log = start(snakemake)
    macros = {}

    # ------------------------------------------------------------------ structural benchmarks
    for case, metrics_path, table_path in zip(snakemake.params.cases, snakemake.input.metrics,
                                              snakemake.input.convergence):
        c = snakemake.params.settings[case]
        metrics = read(metrics_path)
        table = pd.read_csv(table_path)
        suffix = camel(case)
        h = c["history"]
        for formulation, name in (("linear", "Linear"), ("corotational", "Corot")):
            row = table[(table.formulation == formulation) & (table.elements == h["elements"])
                        & (abs(table["dt"] - h["dt"]) < 1e-15)].iloc[0]
            macros[f"HistoryRms{name}{suffix}"] = f"{100 * row.e_rms:.2g}"
            macros[f"HistoryMax{name}{suffix}"] = f"{100 * row.e_max:.2g}"
        macros[f"HistoryElements{suffix}"] = str(h["elements"])
        macros[f"HistoryDt{suffix}"] = f"{h['dt']:g}"
        macros[f"RefModes{suffix}"] = str(c["reference_modes"])
        macros[f"TimeOrder{suffix}"] = f"{metrics['time_order']:.2f}"
        macros[f"SpaceOrder{suffix}"] = f"{metrics['space_order']:.1f}"
        macros[f"Compile{suffix}"] = f"{metrics['median_compile_s']:.2f}"

    info = read(snakemake.input.run_info)
    macros.update(RunCommit=tex(info["git_commit"][:12]),
                  RunMachine=tex(f"{info['machine']['cpu']} ({info['machine']['cores']} cores)"),
                  RunPython=info["versions"]["python"], RunNumpy=info["versions"]["numpy"],
                  RunNumba=info["versions"]["numba"])

    # ------------------------------------------------------------------------- fluid studies
    fluid = dict(zip(snakemake.params.fluid_studies, map(read, snakemake.input.fluid)))
    settings = snakemake.params.fluid

    # hydrostatic tank
    m, s = fluid["hydrostatic"], settings["hydrostatic"]
    pressure = entry(m, "bottom pressure |p")
    macros.update(
        HydroLzero=f"{1e3 * m['l0']:g}", HydroDt=f"{m['dt']:g}", HydroDepth=f"{1e3 * s['depth']:g}",
        HydroEnd=f"{s['end']:g}", HydroWindow=f"{s['window']:g}",
        HydroYProbe=f"{1e3 * m['y_probe']:g}", HydroPMean=fixed(m["p_mean"], ".0f"),
        HydroPRef=fixed(m["p_ref"], ".0f"), HydroRhoGH=fixed(m["p_rho_g_H"], ".0f"),
        HydroPressureError=percent(pressure["value"]),
        HydroPressureBand=percent(pressure["band"][1], "g"),
        HydroPressureInside="inside" if pressure["pass"] else "outside",
        HydroSurfaceSpread=fixed(entry(m, "surface, time-averaged at")["value"], ".2f"),
        HydroSurfaceMax=fixed(entry(m, "surface, time-averaged: max")["value"], ".2f"),
        HydroLost=fixed(entry(m, "fluid particles lost")["value"], ".0f"),
        HydroNonMonotone=fixed(entry(m, "rows of decreasing pressure")["value"], ".0f"),
        HydroRhoGHError=percent(entry(m, "bottom pressure p/(rho g H)", "report")["value"], "+.2g"),
        HydroRowOffset=percent(entry(m, "fluid rows of the snapshot", "report")["value"], "+.2g"),
        HydroVerdict=verdict(m))

    # dam break: one entry per resolution, coarse to fine
    m = fluid["dam_break"]
    levels = m["levels"]
    labels = [lv["label"].split(" (")[0] for lv in levels]
    rms = [lv["rms"] for lv in levels]
    macros.update(
        DamBreakLevels=spoken_list([f"${x}$" for x in labels]),
        DamBreakRmsList=spoken_list([fixed(x, ".3f") for x in rms]),
        DamBreakParticlesList=spoken_list([f"{lv['particles']:,}" for lv in levels]),
        DamBreakPoints=str(levels[-1]["points"]), DamBreakL=f"{settings['dam_break']['L']:g}",
        DamBreakBand=fixed(entry(m, "RMS of Z")["band"][1], ".2f"),
        DamBreakBandLow=fixed(entry(m, "RMS of Z")["band"][0], ".2f"),
        DamBreakFinest=f"${labels[-1]}$",
        DamBreakParticleRmsList=spoken_list([fixed(lv["rms_variants"]["front_particle"], ".3f")
                                             for lv in levels]),
        DamBreakLayerRmsList=spoken_list([fixed(lv["rms_variants"]["front_layer"], ".3f")
                                          for lv in levels]),
        DamBreakMartinMoyceFinest=spoken_list([fixed(x, ".3f")
                                               for x in levels[-1]["rms_experiments"].values()]),
        DamBreakSpread=spoken_list([fixed(x, ".2f") for x in m["spread"].values()]),
        DamBreakSelfList=spoken_list([fixed(lv["front_to_next"], ".3f") for lv in levels[:-1]]),
        DamBreakColumnSelfList=spoken_list([fixed(lv["column_to_next"], ".3f")
                                            for lv in levels[:-1]]),
        DamBreakSelfRatio=fixed(m["ratio"], ".2f"),
        DamBreakRatioBand=fixed(entry(m, "front self-convergence")["band"][1], ".1f"),
        DamBreakShiftList=spoken_list([fixed(lv["best_shift"], ".2f") for lv in levels]),
        DamBreakShiftRmsList=spoken_list([fixed(lv["rms_best_shift"], ".3f") for lv in levels]),
        DamBreakVerdict=verdict(m))
    if all(b > a for a, b in zip(rms, rms[1:])):
        macros["DamBreakTrend"] = "grows with every refinement"
    elif all(b < a for a, b in zip(rms, rms[1:])):
        macros["DamBreakTrend"] = "falls with every refinement"
    else:
        macros["DamBreakTrend"] = "does not change monotonically with refinement"
    unstable = [lab for lab, lv in zip(labels, levels) if lv["status"] != "ok"]
    macros["DamBreakStatus"] = ("every level reached its end time with the guards quiet"
                                if not unstable else
                                f"the guards stopped {spoken_list([f'${x}$' for x in unstable])}")

    # sloshing decays: the period against linear theory, and the band of the paper
    # configuration, which the text compares with
    sentences, passed = [], []
    for case in settings["decay"]:
        m, suffix = fluid[f"decay_{case}"], camel(case)
        target = snakemake.params.period_targets[case]
        error = m["period_error"]
        full = math.isfinite(m["T_measured"])
        inside = math.isfinite(error) and abs(error) <= target
        macros.update({
            f"DecayDepth{suffix}": f"{1e3 * m['depth']:.1f}",
            f"DecayCaseDepth{suffix}": f"{1e3 * m['case_depth']:.1f}",
            f"DecayLzero{suffix}": f"{1e3 * m['l0']:g}", f"DecayDt{suffix}": f"{m['dt']:g}",
            f"DecayLayers{suffix}": f"{m['depth'] / m['l0']:.0f}",
            f"DecayStep{suffix}": f"{1e3 * settings['decay'][case]['step_height']:g}",
            f"DecayAmplitude{suffix}": fixed(1e3 * m["first_peak"], ".1f"),
            f"DecayNonlinear{suffix}": fixed(
                100 * 9 / 64 * (m["first_peak"] / m["depth"]) ** 2
                / (math.pi * m["depth"] / settings["decay"][case]["tank"][0]) ** 2, ".1f"),
            f"DecayTheory{suffix}": fixed(m["T_theory"], ".3f"),
            f"DecayPeriod{suffix}": fixed(m["T_theory"] * (1 + error), ".3f"),
            f"DecayError{suffix}": percent(error, "+.1f"),
            f"DecayCrossings{suffix}": str(len(m["crossings"])),
            f"DecayMethod{suffix}": ("full periods between zero crossings" if full else
                                     "the only half period between its two zero crossings"),
            f"DecayZeta{suffix}": fixed(m["zeta_fit"], ".2f"),
            f"DecayFitPeriod{suffix}": fixed(m["T_fit"], ".3f"),
            f"DecayWall{suffix}": fixed(m["wall_s"], ".0f"),
            f"DecayBand{suffix}": percent(entry(m, "first-mode period error")["band"][1], "g"),
            f"DecayTarget{suffix}": percent(target, "g"),
            f"DecayVerdict{suffix}": "inside" if inside else "outside",
        })
        name = case.replace("case", "Case~")
        passed.append(inside and full)
        if not inside:
            sentences.append(f"{name} misses it ({percent(error, '+.1f')}\\,\\%)")
        elif not full:
            sentences.append(f"{name} falls inside it ({percent(error, '+.1f')}\\,\\%) only on a "
                             "half-period estimate, which does not establish a pass")
        else:
            sentences.append(f"{name} falls inside it ({percent(error, '+.1f')}\\,\\%)")
    targets = {percent(t, "g") for t in snakemake.params.period_targets.values()}
    macros["DecayTargetBand"] = " and ".join(sorted(targets))
    macros["DecaySummary"] = "; ".join(sentences)
    macros["DecayOutlook"] = ("Every period therefore passes this check." if all(passed) else
                              "The sloshing period therefore does not pass this validation at the "
                              "resolution run.")

    # the pressure-gradient sensitivity: the same decay with each model of fluid.gradient,
    # corrected (GradientErrorSum, ...) and not (GradientErrorSumPlain, ...)
    g = snakemake.params.fluid["gradient"]
    macros["GradientCase"] = g["decay"].replace("case", "Case~")
    macros["GradientDepth"] = f"{1e3 * read(snakemake.input.gradient[0])['depth']:.1f}"
    macros["GradientLzero"] = f"{1e3 * g['l0']:g}"
    for path in snakemake.input.gradient:
        m = read(path)
        suffix = camel(m["gradient"]) + ("" if m["gradient_correction"] else "Plain")
        macros.update({
            f"GradientError{suffix}": percent(m["period_error"], "+.1f"),
            f"GradientZeta{suffix}": fixed(m["zeta_fit"], ".2f"),
            f"GradientMethod{suffix}": ("full periods" if math.isfinite(m["T_measured"])
                                        else "a half period"),
        })

    # the rolling tank without a baffle
    for case, scene_path in zip(settings["roll"], snakemake.input.roll_scenes):
        m, suffix, scene = fluid[f"roll_{case}"], camel(case), load_scene(scene_path)
        macros.update({
            f"RollLzero{suffix}": f"{1e3 * m['l0']:g}", f"RollDt{suffix}": f"{m['dt']:g}",
            f"RollEnd{suffix}": f"{m['end']:g}", f"RollSteps{suffix}": f"{m['steps']:,}",
            f"RollWall{suffix}": fixed(m["wall_s"], ".0f"),
            f"RollAmplitude{suffix}": f"{scene.motion.amplitude_deg:g}",
            f"RollFrequency{suffix}": f"{scene.motion.frequency_hz:g}",
            f"RollLost{suffix}": fixed(entry(m, "fluid particles lost")["value"], ".0f"),
            f"RollStatus{suffix}": ("reached its end time with the guards quiet" if m["status"] == "ok"
                                    else f"stopped on a guard (status {tex(m['status'])})"),
            f"RollKeMax{suffix}": fixed(entry(m, "max kinetic energy", "report")["value"], ".2f"),
        })
        for probe in scene.probes:
            if probe.kind == "surface_elevation":
                row = entry(m, f"max elevation {probe.name},", "report")
                macros[f"RollMax{camel(probe.name)}{suffix}"] = fixed(1e3 * row["value"], ".0f")
                macros[f"RollX{camel(probe.name)}{suffix}"] = f"{1e3 * probe.x:g}"

    # ------------------------------------------------- the tank cases' scenes (Tables 1, 2)
    distances, courant_max = set(), {}
    for scene_path in snakemake.input.tank_scenes:
        scene = load_scene(scene_path)
        suffix = camel(scene.name)
        blocks = scene.fluid.blocks
        area = sum((b.max[0] - b.min[0]) * (b.max[1] - b.min[1]) for b in blocks)
        width = max(b.max[0] for b in blocks) - min(b.min[0] for b in blocks)
        macros[f"SceneDepth{suffix}"] = f"{1e3 * area / width:.4g}"  # as in Table 1
        macros[f"SceneSnapshots{suffix}"] = spoken_list([f"{t:g}" for t in scene.snapshots])
        macros[f"SceneEnd{suffix}"] = f"{scene.end_time:g}"
        courant_max[scene.name] = scene.fluid.courant_max
        distances.add(scene.fluid.collision_distance)
    if len(distances) != 1:
        raise ValueError(f"the tank scenes set different collision distances {sorted(distances)}: "
                         "the manuscript quotes one")
    macros["SceneCollisionDistance"] = f"{distances.pop():g}"
    macros["DefaultCollisionDistance"] = f"{COLLISION_DISTANCE:g}"
    macros["MixedSourceGamma"] = f"{GAMMA_MIXED_SOURCE:g}"

    # the dam break's layer front: its depth as a fraction 1/n of the column width L
    layers = [probe.thickness for probe in load_scene(snakemake.input.dam_break_scene).probes
              if probe.kind == "layer_front"]
    macros["DamBreakLayerDivisor"] = spoken_list(
        [f"{settings['dam_break']['L'] / t:.3g}" for t in layers]) if layers else NOT_AVAILABLE

    # ----------------------------------------- the coupled configuration (levels, k)
    coupled = snakemake.params.coupled
    k = coupled["k"]
    macros["CoupledK"] = f"{k:d}"
    for case, c in coupled["cases"].items():
        macros[f"CoupledPaperDepth{camel(case)}"] = f"{1e3 * c['depth']:g}"  # the seed paper's
    exceptions = []
    for case, c in coupled["cases"].items():
        l0s, dts = c["levels"]["l0"], c["levels"]["dt"]
        for l0, dt in zip(l0s, dts):
            scaled = dts[0] * l0 / l0s[0]   # the fluid step scaled with l0 from the coarsest
            if abs(dt - scaled) > 1e-9 * scaled:
                exceptions.append(
                    rf"{case.replace('case', 'Case~')} at {1e3 * l0:g}~mm, run at {sci(dt)}~s "
                    rf"(structure step {sci(k * dt)}~s) instead of the scaled {sci(scaled)}~s "
                    rf"(the scene's Courant limit: {courant_max[case]:g})")
    macros["CoupledStepExceptions"] = (
        "The fluid step of every level is the scaled one." if not exceptions else
        ("The one exception is " if len(exceptions) == 1 else "The exceptions are ")
        + "; ".join(exceptions) + ".")

    # ------------------------------------------------------- coupled cases, where they exist
    for path in snakemake.input.coupled:
        m, suffix = read(path), camel(Path(path).parent.name)
        for key, name, fmt in (("tip_amplitude_mm", "TipAmplitude", ".3g"),
                               ("tip_period_s", "TipPeriod", ".3g"), ("wall_s", "Wall", ".0f")):
            value = m.get(key)
            macros[f"Coupled{name}{suffix}"] = (fixed(float(value), fmt) if value is not None
                                                else NOT_AVAILABLE)
        particles = m.get("fluid_particles")
        macros[f"CoupledParticles{suffix}"] = f"{particles:,}" if particles else NOT_AVAILABLE
        macros[f"CoupledStatus{suffix}"] = tex(m.get("status", "unknown"))
        macros[f"CoupledAddedMass{suffix}"] = fixed(m["added_mass"]["ratio"], ".3g")
        for key, name in (("residual_over_load_second", "ResidualEarly"),
                          ("residual_over_load_last", "ResidualLate"),
                          ("residual_growth", "ResidualGrowth")):
            macros[f"Coupled{name}{suffix}"] = fixed(m.get(key), ".2g")
        coarse = [level for level in m["levels"][:-1] if level["e_rms"] is not None]
        macros[f"CoupledSelfError{suffix}"] = (
            spoken_list([rf"{percent(level['e_rms'])}\,\% at {1e3 * level['l0']:g}~mm"
                         for level in coarse]) if coarse else NOT_AVAILABLE)
        macros[f"CoupledLevelWalls{suffix}"] = spoken_list(
            [f"{fixed(level['wall_s'], '.0f')}" for level in m["levels"]])
        macros[f"CoupledLevelSpacings{suffix}"] = spoken_list(
            [f"{1e3 * level['l0']:g}" for level in m["levels"]])
        macros[f"CoupledLevelAmplitudes{suffix}"] = spoken_list(
            [fixed(level[f"{m['tip_probe']}_amplitude_mm"], ".4g") for level in m["levels"]])
        macros[f"CoupledAreaErrors{suffix}"] = spoken_list(
            [rf"{percent(level['area_error'], '+.2g')}\,\%" for level in m["levels"]])
        c = m.get("convergence")
        macros[f"CoupledConvergence{suffix}"] = (
            NOT_AVAILABLE if c is None else
            (f"the differences shrink, an observed order of {fixed(c['order'], '.2g')} and a "
             f"Richardson estimate of {fixed(c['extrapolated'], '.4g')}~mm" if c["converging"]
             else "the differences do not shrink, so no order or limit can be given"))
        r = m["resonance"]
        macros[f"CoupledResonanceFrequency{suffix}"] = fixed(r["frequency_hz"], ".4f")
        macros[f"CoupledResonanceLzero{suffix}"] = f"{1e3 * r['l0']:g}"
        macros[f"CoupledResonanceChange{suffix}"] = percent(r["amplitude_change"], "+.2g")
        macros[f"CoupledResonanceDifference{suffix}"] = percent(r["rms_difference"])

    Path(snakemake.output[0]).write_text("\n".join(macro_lines(macros, "paper_numbers.py")) + "\n")
    log.info("wrote %d macros", len(macros))


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 (the object Snakemake's script directive defines)
