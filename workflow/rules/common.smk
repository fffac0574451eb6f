# Config validation and the helpers every rule file uses (no logic inside rules).
import glob
import shlex

from snakemake.utils import validate

validate(config, "../schemas/config.schema.yaml")

RUNS = config["runs"]
FIGURES = config["figures"]
STRUCTURE = config["structure"]
FLUID = config["fluid"]
ENV = "../envs/mpsfem.yaml"


wildcard_constraints:
    case="[A-Za-z0-9_]+",
    formulation="linear|corotational",
    ne="[0-9]+",
    dt="[0-9.e+-]+",
    fig="fig[0-9]+",
    l0="[0-9.e+-]+",
    study="[A-Za-z0-9_]+",
    panel="[A-Za-z0-9_]+",
    cell="[A-Za-z0-9_.+=-]+",


def fmt_dt(dt):
    """The time step as it appears in a run folder name, e.g. 1e-05."""
    return f"{float(dt):g}"


def structure_run(case, formulation, ne, dt, name="timeseries.csv"):
    """Path of one structure run's output file."""
    return f"{RUNS}/structure/{case}/{formulation}_ne{ne}_dt{fmt_dt(dt)}/{name}"


def history_runs(case):
    """The runs shown in a tip-history figure: linear and co-rotational, same resolution."""
    h = STRUCTURE[case]["history"]
    return {
        f: structure_run(case, f, h["elements"], h["dt"])
        for f in ("linear", "corotational")
    }


def sweep_runs(case):
    """All runs of a case's refinement study (elements at dt_fine, dt at elements_fine)."""
    s = STRUCTURE[case]["sweep"]
    runs = [structure_run(case, "linear", ne, s["dt_fine"]) for ne in s["elements"]]
    runs += [structure_run(case, "linear", s["elements_fine"], dt) for dt in s["dt"]]
    # the time-step study's own reference: the same mesh at dt_fine
    runs += [structure_run(case, "linear", s["elements_fine"], s["dt_fine"])]
    p = s["paired"]
    runs += [
        structure_run(case, "linear", ne, dt) for ne, dt in zip(p["elements"], p["dt"])
    ]
    return sorted(set(runs))


# Input and params functions of the rules (they take the job's wildcards).
def case_scene(wildcards):
    return STRUCTURE[wildcards.case]["scene"]


def case_setting(key):
    """A params function returning one setting of the job's case."""

    def setting(wildcards):
        return STRUCTURE[wildcards.case][key]

    return setting


def case_history_runs(wildcards):
    return list(history_runs(wildcards.case).values())


def case_sweep_runs(wildcards):
    return sweep_runs(wildcards.case)


def run_folder(wildcards, output):
    return os.path.dirname(output[0])


def first_structure_scene():
    """The scene Fig. 1 (beam geometry) is drawn from: both tests share the beam."""
    return STRUCTURE[next(iter(STRUCTURE))]["scene"]


def structure_figures():
    """Every structural figure: geometry, load histories, tip histories, work-precision."""
    out = [f"{FIGURES}/fig1_beam_geometry.png"]
    for case, c in STRUCTURE.items():
        out += [
            f"{FIGURES}/{c['load_figure']}_load_{case}.png",
            f"{FIGURES}/{c['figure']}_tip_{case}.png",
            f"{FIGURES}/work_precision_{case}.png",
        ]
    return out


def first_history_run_info():
    """A run.json whose machine and versions the manuscript quotes."""
    case = next(iter(STRUCTURE))
    h = STRUCTURE[case]["history"]
    return structure_run(case, "linear", h["elements"], h["dt"], "run.json")


def paper_generated():
    """Every generated file the manuscript inputs (numbers, tables, runs): default target."""
    return [
        "paper/generated/numbers.tex",
        "paper/generated/table_benchmarks.tex",
        "paper/generated/table_cases_fluid.tex",
        "paper/generated/table_cases_structure.tex",
        "paper/generated/table_validation.tex",
        "paper/generated/runs.tex",
        "paper/generated/table_stability.tex",
        "paper/generated/stability.tex",
    ]


# --------------------------------------------------------------------------- fluid
# The fluid validations. A study is one folder of runs under
# {RUNS}/fluid/: "hydrostatic", "dam_break", "decay_<case>", "roll_<case>"; each run is
# one resolution, l0_<l0>_dt_<dt>, and is the study's scene with --set overrides.


def fluid_run(study, l0, dt, name="timeseries.csv"):
    """Path of one fluid run's output file."""
    return f"{RUNS}/fluid/{study}/l0_{fmt_dt(l0)}_dt_{fmt_dt(dt)}/{name}"


def fluid_settings(study):
    """The config entry of a study: fluid.hydrostatic, .dam_break, .decay.<c>, .roll.<c>;
    for "gradient_<model>_<corrected|plain>", the decay case fluid.gradient names, at its
    level, with ``gradient`` set to the model and ``gradient_correction`` on or off (a
    sensitivity run: no tolerance, so no check)."""
    if study.startswith("gradient_"):
        g = FLUID["gradient"]
        _, model, correction = study.split("_")
        base = {k: v for k, v in FLUID["decay"][g["decay"]].items() if k != "tolerance"}
        level = {k: g[k] for k in ("l0", "dt", "end")}
        return {**base, **level, "gradient": model,
                "gradient_correction": correction == "corrected"}
    for group in ("decay", "roll"):
        if study.startswith(f"{group}_"):
            return FLUID[group][study[len(group) + 1 :]]
    return FLUID[study]


def fluid_studies():
    """Every fluid study of the config, in report order."""
    return (
        ["hydrostatic", "dam_break"]
        + [f"decay_{c}" for c in FLUID["decay"]]
        + [f"roll_{c}" for c in FLUID["roll"]]
    )


def gradient_studies():
    """The pressure-gradient sensitivity runs: every model of fluid.gradient, with and
    without the gradient correction."""
    return [f"gradient_{m}_{'corrected' if c else 'plain'}"
            for m in FLUID["gradient"]["models"] for c in (True, False)]


def gradient_files(name):
    """File ``name`` (metrics.json, modal.csv) of every gradient sensitivity study."""
    return [f"{RUNS}/fluid/{s}/{name}" for s in gradient_studies()]


def fluid_levels(study):
    """(l0, dt) of every run of a study: the dam break's three levels, else one run."""
    s = fluid_settings(study)
    if study == "dam_break":
        return list(zip(s["levels"]["l0"], s["levels"]["dt"]))
    return [(s["l0"], s["dt"])]


def fluid_runs(study, name="timeseries.csv"):
    return [fluid_run(study, l0, dt, name) for l0, dt in fluid_levels(study)]


def snapshot_name(t):
    """File name of the snapshot at time t (as mpsfem.fluid.part writes it)."""
    return f"snapshots/t{float(t):.4f}.npz"


def hydrostatic_snapshot():
    """The snapshot the pressure profile is drawn from: the end of the run."""
    h = FLUID["hydrostatic"]
    return fluid_run("hydrostatic", h["l0"], h["dt"], snapshot_name(h["end"]))


HYDROSTATIC_SNAPSHOT = snapshot_name(FLUID["hydrostatic"]["end"])


def tank_blocks(tank, depth, l0, step_height, width=None):
    """Fluid blocks filling a tank of length tank[0] to the depth nearest to ``depth`` in
    whole spacings l0, as a TOML array of inline tables.

    The columns (as many whole l0 as fit in ``width``, the tank's length if not given) are
    centred in the tank. With step_height > 0 the
    left third is higher and the right third lower by the whole number of spacings nearest
    to ``step_height`` (at least one; the middle third at the mean depth): the initial tilt
    of a free-decay run, whose cosine series has no mode 2 or 3 and whose first mode has
    the amplitude (4 / pi) sin(pi / 3) = 1.10 times the step. With step_height = 0, one
    block at rest.
    """
    length = tank[0]
    columns = int((length if width is None else width) / l0 + 1e-9)
    rows = round(depth / l0)
    x0 = 0.5 * (length - columns * l0)
    if step_height == 0:
        widths, heights = [columns], [rows]
    else:
        step = max(1, round(step_height / l0))
        side = round(columns / 3)
        widths, heights = [side, columns - 2 * side, side], [
            rows + step,
            rows,
            rows - step,
        ]
    blocks, start = [], 0
    for width, height in zip(widths, heights):
        lo, hi = x0 + start * l0, x0 + (start + width) * l0
        blocks.append(
            f"{{min = [{lo:.12g}, 0.0], max = [{hi:.12g}, {height * l0:.12g}]}}"
        )
        start += width
    return "[" + ", ".join(blocks) + "]"


def fluid_override_items(study, l0):
    """The --set items of one run of a study at spacing l0 (the dt comes from the path)."""
    s = fluid_settings(study)
    items = [f"time.end={s['end']}"] if "end" in s else []
    if study == "hydrostatic":
        items.append(f"output.snapshots=[{s['end']}]")
    elif study.startswith(("decay_", "gradient_")):
        items.append(
            f"fluid.blocks={tank_blocks(s['tank'], s['depth'], l0, s['step_height'])}"
        )
    elif study.startswith("roll_"):
        items.append(f"fluid.blocks={tank_blocks(s['tank'], s['depth'], l0, 0)}")
    if "gradient" in s:
        items.append(f"fluid.gradient={s['gradient']}")
        items.append(f"fluid.gradient_correction={str(s['gradient_correction']).lower()}")
    return items


# Input and params functions of the fluid rules (they take the job's wildcards).
def study_scene(wildcards):
    return fluid_settings(wildcards.study)["scene"]


def study_overrides(wildcards):
    """The run's --set options, shell-quoted (l0 and dt from the path, the rest from the config)."""
    items = [f"fluid.l0={wildcards.l0}", f"fluid.dt={wildcards.dt}"]
    items += fluid_override_items(wildcards.study, float(wildcards.l0))
    return " ".join(f"--set {shlex.quote(item)}" for item in items)


def study_settings(wildcards):
    return fluid_settings(wildcards.study)


def study_file(name):
    """An input function: file ``name`` of the single run of the job's study."""

    def path(wildcards):
        return fluid_runs(wildcards.study, name)[0]

    return path


def sidecars(csvs):
    """The YAML sidecar (its provenance) of each reference CSV."""
    return [f"{os.path.splitext(p)[0]}.yaml" for p in csvs]


def fluid_figures():
    """The fluid validation figures: dam-break front, hydrostatic pressure, decays, the
    gradient sensitivity, rolls."""
    out = [
        f"{FIGURES}/fluid_dam_break_front.png",
        f"{FIGURES}/fluid_hydrostatic_pressure.png",
    ]
    out += [f"{FIGURES}/fluid_decay_{c}.png" for c in FLUID["decay"]]
    out.append(f"{FIGURES}/fluid_gradient_sensitivity.png")
    out += [f"{FIGURES}/fluid_roll_{c}.png" for c in FLUID["roll"]]
    return out


def fluid_metrics():
    return [f"{RUNS}/fluid/{s}/metrics.json" for s in fluid_studies()]


# --------------------------------------------------------------------------- coupled
# The coupled rolling-tank cases. A case's runs live under {RUNS}/coupled/<case>/:
# "paper/l0_<l0>_dt_<dt>" at the paper's roll frequency (one run per level) and
# "resonance/l0_<l0>_dt_<dt>" at the exact linear resonance (one level); each is the
# case's scene with --set overrides.
COUPLED = config["coupled"]
COUPLED_CASES = COUPLED["cases"]


def coupled_run(case, variant, l0, dt, name="timeseries.csv"):
    """Path of one coupled run's output file (variant "paper" or "resonance")."""
    return f"{RUNS}/coupled/{case}/{variant}/l0_{fmt_dt(l0)}_dt_{fmt_dt(dt)}/{name}"


def coupled_levels(case):
    """(l0, fluid dt) of every level of a case, coarse to fine."""
    levels = COUPLED_CASES[case]["levels"]
    return list(zip(levels["l0"], levels["dt"]))


def coupled_fluid_width(case):
    """The width of a case's fluid at every level: the whole spacings of the coarsest
    level that fit in the tank (at the levels h/7, h/14, h/28 of the configs, 74, 148 and
    296 columns; a level whose own whole spacings would fill more keeps this width)."""
    coarsest = coupled_levels(case)[0][0]
    return int(COUPLED["tank"][0] / coarsest + 1e-9) * coarsest


def coupled_resonance_level(case):
    """(l0, fluid dt) of the level that also runs at the exact linear resonance."""
    l0 = COUPLED_CASES[case]["resonance_l0"]
    for level in coupled_levels(case):
        if abs(level[0] - l0) <= 1e-9 * l0:
            return level
    raise ValueError(
        f"coupled.cases.{case}.resonance_l0 = {l0} is none of the case's levels.l0"
    )


def coupled_runs(case, name="timeseries.csv"):
    """The file ``name`` of every level's run of a case at the paper's frequency."""
    return [coupled_run(case, "paper", l0, dt, name) for l0, dt in coupled_levels(case)]


def coupled_finest_run(case, name="timeseries.csv"):
    """The finest level's run: the one the figures show."""
    return coupled_runs(case, name)[-1]


def coupled_resonance_run(case, name="timeseries.csv"):
    return coupled_run(case, "resonance", *coupled_resonance_level(case), name)


def coupled_scene_table(case):
    """The case's scene file as a TOML table (its end time and snapshot instants)."""
    import tomllib

    with open(COUPLED_CASES[case]["scene"], "rb") as scene:
        return tomllib.load(scene)


def coupled_snapshot_times(case):
    """The scene's snapshot instants (the paper's) up to the case's end time."""
    end = COUPLED_CASES[case]["end"]
    times = coupled_scene_table(case).get("output", {}).get("snapshots", [])
    return [float(t) for t in times if t <= end + 1e-9]


def coupled_frame_times(case):
    """Instants of the animation's frames (none when the animation is off)."""
    animation = COUPLED["animation"]
    if not animation["enabled"]:
        return []
    count = int(COUPLED_CASES[case]["end"] / animation["every"] + 1e-9)
    return [round(k * animation["every"], 9) for k in range(count + 1)]


def coupled_override_items(case, variant, l0, dt):
    """The --set items of one coupled run: resolution, end, sampling, snapshots, fluid block
    on the level's lattice and the case's own overrides (the resonance's frequency is
    added by the rule, from the file its script writes)."""
    s = COUPLED_CASES[case]
    times = coupled_snapshot_times(case)
    finest = coupled_levels(case)[-1][0]
    if variant == "paper" and abs(l0 - finest) <= 1e-9 * finest:
        times = sorted(set(times) | set(coupled_frame_times(case)))
    items = [
        f"fluid.l0={l0:.12g}",
        f"fluid.dt={dt:.12g}",
        f"structure.dt={COUPLED['k'] * dt:.12g}",
        f"coupling.k={COUPLED['k']}",
        f"time.end={s['end']}",
        f"output.every={COUPLED['output_every']}",
        "output.snapshots=[" + ", ".join(f"{t:.12g}" for t in times) + "]",
        f"fluid.blocks={tank_blocks(COUPLED['tank'], s['depth'], l0, 0, coupled_fluid_width(case))}",
    ]
    items += [f"{key}={value}" for key, value in s.get("set", {}).items()]
    return items


def coupled_reference_curves(case):
    """The digitised experimental curves placed in the case's reference folder (CSV files
    with their YAML sidecars); none is in this repository."""
    folder = COUPLED_CASES[case]["reference"]["folder"]
    curves = sorted(glob.glob(os.path.join(folder, "*.csv")))
    return curves + [f"{os.path.splitext(c)[0]}.yaml" for c in curves]


# Input and params functions of the coupled rules (they take the job's wildcards).
def coupled_case_scene(wildcards):
    return COUPLED_CASES[wildcards.case]["scene"]


def coupled_overrides(wildcards):
    """The run's --set options, shell-quoted (l0 and dt from the path)."""
    items = coupled_override_items(
        wildcards.case, wildcards.variant, float(wildcards.l0), float(wildcards.dt)
    )
    return " ".join(f"--set {shlex.quote(item)}" for item in items)


def coupled_frequency_input(wildcards):
    """The resonance run reads its roll frequency from the file of rule
    coupled_resonance; a run at the paper's frequency needs nothing."""
    if wildcards.variant == "resonance":
        return f"{RUNS}/coupled/{wildcards.case}/resonance.set"
    return []


def coupled_frequency_option(wildcards, input):
    """The --set option of the resonance's roll frequency, read by the shell."""
    if wildcards.variant == "resonance":
        return f'--set "$(cat {input.frequency})"'
    return ""


def coupled_case_settings(wildcards):
    return COUPLED_CASES[wildcards.case]


def coupled_case_depth(wildcards):
    return COUPLED_CASES[wildcards.case]["depth"]


def coupled_case_runs(name):
    """An input function: file ``name`` of every level's run of the job's case."""

    def paths(wildcards):
        return coupled_runs(wildcards.case, name)

    return paths


def coupled_case_file(run, name):
    """An input function: file ``name`` of the job's case's finest or resonance run."""

    def path(wildcards):
        if run == "resonance":
            return coupled_resonance_run(wildcards.case, name)
        return coupled_finest_run(wildcards.case, name)

    return path


def coupled_case_snapshot_times(wildcards):
    return coupled_snapshot_times(wildcards.case)


def coupled_case_references(wildcards):
    return coupled_reference_curves(wildcards.case)


def coupled_figure_case(kind):
    """A params function: the case whose ``kind`` figure (displacement or snapshots) the
    job's file name is; the name must be the one the config gives."""

    def case(wildcards):
        view = wildcards.get("view", "snapshots")
        name = f"{wildcards.fig}_{wildcards.case}_{view}"
        if COUPLED_CASES[wildcards.case]["figures"][kind] != name:
            raise ValueError(f"{name}.png is not the {kind} figure of the config")
        return wildcards.case

    return case


def coupled_figures():
    """Every coupled figure: Figs. 6-13, the exact-resonance difference, the
    work-precision of the self-convergence study, and one animation per case when on."""
    out = [f"{FIGURES}/fig6_coupling.png", f"{FIGURES}/fig7_setups.png"]
    for case, c in COUPLED_CASES.items():
        out += [
            f"{FIGURES}/{c['figures']['snapshots']}.png",
            f"{FIGURES}/{c['figures']['displacement']}.png",
        ]
    out += [
        f"{FIGURES}/coupled_resonance.png",
        f"{FIGURES}/coupled_work_precision.png",
    ]
    if COUPLED["animation"]["enabled"]:
        out += [f"{FIGURES}/animation_{case}.gif" for case in COUPLED_CASES]
    return out


def coupled_metrics():
    return [f"{RUNS}/coupled/{case}/metrics.json" for case in COUPLED_CASES]


# --------------------------------------------------------------------------- stability
# The stability map. A cell is one run under {RUNS}/stability/<panel>/<cell>/, the scene of
# its case with --set overrides; its name holds its two coordinates.
STABILITY = config["stability"]
STABILITY_PANELS = STABILITY["panels"]


def stability_points(panel):
    """The (x, y) coordinates of a panel's cells: its `points`, else the axes' product."""
    p = STABILITY_PANELS[panel]
    if "points" in p:
        return [tuple(point) for point in p["points"]]
    return [(x, y) for y in p["y"]["values"] for x in p["x"]["values"]]


def stability_cell_name(panel, x, y):
    """The folder of a cell: its axes' keys and values, e.g. structure.E_6e+07__scheme_plain."""
    p = STABILITY_PANELS[panel]
    value = lambda v: f"{v:g}" if isinstance(v, (int, float)) else str(v)
    return f"{p['x']['key']}_{value(x)}__{p['y']['key']}_{value(y)}"


def stability_cells():
    """(panel, cell name, x, y) of every cell of the map, panel by panel."""
    return [(panel, stability_cell_name(panel, x, y), x, y)
            for panel in STABILITY_PANELS for x, y in stability_points(panel)]


def stability_cell(panel, cell):
    """The settings of one cell: the map's base, the panel's settings, the two axes'
    values (scene keys among them go to `set`, after the panel's own `set`), and the
    case's scene, spacing and probe."""
    p = STABILITY_PANELS[panel]
    for name_panel, name, x, y in stability_cells():
        if name_panel == panel and name == cell:
            break
    else:
        raise ValueError(f"{panel}/{cell} is no cell of the stability map")
    settings = {**STABILITY["base"], **p.get("settings", {})}
    scene_set = dict(p.get("set", {}))
    for axis, value in (("x", x), ("y", y)):
        key = p[axis]["key"]
        if key in ("case", "scheme", "k", "courant", "end"):
            settings[key] = value
        else:
            scene_set[key] = value
    case = STABILITY["cases"][settings["case"]]
    return {**settings, **case, "set": {**case.get("set", {}), **scene_set},
            "panel": panel, "cell": cell, "x": x, "y": y}


def stability_override_items(c):
    """The --set items of a cell: spacing; for a tank case the fluid dt of its Courant
    number and the block on the lattice (a test scene keeps its own dt and blocks);
    structure dt = k fluid dt, the coupling table, end, sampling, no snapshots, the
    cell's own set."""
    import math
    import tomllib

    items = [f"fluid.l0={c['l0']:.12g}"]
    if "depth" in c:
        dt = float(f"{c['courant'] * c['l0'] / math.sqrt(2 * 9.81 * c['depth']):.3g}")
        items += [f"fluid.dt={dt:.12g}",
                  f"fluid.blocks={tank_blocks(COUPLED['tank'], c['depth'], c['l0'], 0)}"]
    else:
        with open(c["scene"], "rb") as scene:
            dt = float(c["set"].get("fluid.dt", tomllib.load(scene)["fluid"]["dt"]))
    items += [
        f"structure.dt={c['k'] * dt:.12g}",
        f'coupling={{k = {c["k"]}, scheme = "{c["scheme"]}"}}',
        f"time.end={c['end']}",
        f"output.every={STABILITY['output_every']}",
        "output.snapshots=[]",
    ]
    items += [f"{key}={value}" for key, value in c["set"].items()]
    return items


def stability_run(panel, cell, name="run.json"):
    return f"{RUNS}/stability/{panel}/{cell}/{name}"


def stability_runs(name="run.json"):
    return [stability_run(panel, cell, name) for panel, cell, _, _ in stability_cells()]


# Input and params functions of the stability rules (they take the job's wildcards).
def stability_scene(wildcards):
    return stability_cell(wildcards.panel, wildcards.cell)["scene"]


def stability_overrides(wildcards):
    items = stability_override_items(stability_cell(wildcards.panel, wildcards.cell))
    return " ".join(f"--set {shlex.quote(item)}" for item in items)


def stability_settings():
    """Every cell's settings, in map order (for the table script)."""
    return [stability_cell(panel, cell) for panel, cell, _, _ in stability_cells()]


def stability_figures():
    return [f"{FIGURES}/stability_map.png", f"{FIGURES}/stability_table.csv",
            f"{FIGURES}/stability_table.md"]


def all_targets():
    return (
        structure_figures()
        + fluid_figures()
        + coupled_figures()
        + stability_figures()
        + [f"{FIGURES}/validation.md", f"{RUNS}/validation.passed"]
        + paper_generated()
    )
