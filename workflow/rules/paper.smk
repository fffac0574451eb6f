# The manuscript: generated numbers and tables (part of the default target), and the PDF
# (target `paper`, needs latexmk and a TeX installation; see the README).
#
# The coupled tank cases come from workflow/rules/coupled.smk, which (when included before
# this file) defines coupled_figures() and coupled_metrics(); until then the manuscript is
# built without them and says, figure by figure and number by number, what is missing.
import yaml

# Module-level values rather than functions (the linter asks rule files not to mix rules
# and functions). The coupled rule file's helpers are used only where it defines them.
COUPLED_METRICS = (
    globals()["coupled_metrics"]() if "coupled_metrics" in globals() else []
)
COUPLED_FIGURES = (
    globals()["coupled_figures"]() if "coupled_figures" in globals() else []
)

# The sloshing-period band of the paper configuration, per decay case: the
# manuscript compares every run with it, whatever band the running config enforces.
PAPER_CONFIG = "workflow/config/paper.yaml"
with open(PAPER_CONFIG) as paper_config:
    PAPER_DECAY = yaml.safe_load(paper_config)["fluid"]["decay"]
DECAY_PERIOD_TARGETS = {
    case: PAPER_DECAY.get(case, s)["tolerance"]["period"]
    for case, s in FLUID["decay"].items()
}

# run.json of every structural run (refinement studies and tip histories) and of every
# fluid run, study by study in report order
STRUCTURE_RUN_INFOS = sorted(
    {
        os.path.join(os.path.dirname(run), "run.json")
        for case in STRUCTURE
        for run in sweep_runs(case) + list(history_runs(case).values())
    }
)
FLUID_RUN_INFOS = [info for s in fluid_studies() for info in fluid_runs(s, "run.json")]

# The scenes of the seed paper's three rolling-tank cases (Tables 1 and 2)
TANK_SCENES = [f"workflow/scenes/case{k}.toml" for k in (1, 2, 3)]

# Every file of paper/generated/: common.smk's paper_generated() and this file's tables
MANUSCRIPT_GENERATED = paper_generated()

# The experimental and published curves the comparisons need; the slots are those of
# data/reference/README.md. While a file is absent the validation table says "no reference".
REFERENCE_SLOTS = [
    {
        "case": case,
        "quantity": "tip displacement history",
        "source": "Behdinan et al. (1998), as plotted in the seed paper",
        "path": f"data/reference/{case}/behdinan1998_tip.csv",
    }
    for case in STRUCTURE
] + [
    {
        "case": f"tank {case}",
        "quantity": f"{what}, {series}",
        "source": source,
        "path": f"data/reference/{case}/{stem}.csv",
    }
    for case, what, series, source, stem in [
        (
            "case1",
            "tip x",
            "experiment",
            "Idelsohn et al. (2008)",
            "idelsohn2008_experiment",
        ),
        ("case1", "tip x", "PFEM", "Idelsohn et al. (2008)", "idelsohn2008_pfem"),
        (
            "case1",
            "tip x",
            "simulation",
            "Paik and Carrica (2014)",
            "paik_simulation",
        ),
        (
            "case2",
            "tip x",
            "experiment",
            "Idelsohn et al. (2008)",
            "idelsohn2008_experiment",
        ),
        (
            "case3",
            "middle x",
            "experiment",
            "Idelsohn et al. (2008)",
            "idelsohn2008_experiment",
        ),
        (
            "case3",
            "tip x",
            "experiment",
            "Idelsohn et al. (2008)",
            "idelsohn2008_experiment",
        ),
    ]
]


rule paper_numbers:
    input:
        metrics=expand(f"{RUNS}/structure/{{case}}/metrics.json", case=STRUCTURE),
        convergence=expand(f"{RUNS}/structure/{{case}}/convergence.csv", case=STRUCTURE),
        run_info=first_history_run_info(),
        fluid=fluid_metrics(),
        gradient=gradient_files("metrics.json"),
        roll_scenes=[s["scene"] for s in FLUID["roll"].values()],
        dam_break_scene=FLUID["dam_break"]["scene"],
        tank_scenes=TANK_SCENES,
        paper_config=PAPER_CONFIG,
        coupled=COUPLED_METRICS,
    output:
        "paper/generated/numbers.tex",
    log:
        f"{RUNS}/logs/paper_numbers.log",
    conda:
        ENV
    threads: 1
    params:
        cases=list(STRUCTURE),
        settings=STRUCTURE,
        fluid_studies=fluid_studies(),
        fluid=FLUID,
        period_targets=DECAY_PERIOD_TARGETS,
        coupled=COUPLED,
    script:
        "../scripts/paper_numbers.py"


rule paper_table_benchmarks:
    input:
        scenes=[c["scene"] for c in STRUCTURE.values()],
    output:
        "paper/generated/table_benchmarks.tex",
    log:
        f"{RUNS}/logs/paper_table_benchmarks.log",
    conda:
        ENV
    threads: 1
    script:
        "../scripts/paper_table_benchmarks.py"


rule paper_table_cases:
    input:
        scenes=TANK_SCENES,
    output:
        fluid="paper/generated/table_cases_fluid.tex",
        structure="paper/generated/table_cases_structure.tex",
    log:
        f"{RUNS}/logs/paper_table_cases.log",
    conda:
        ENV
    threads: 1
    script:
        "../scripts/paper_table_cases.py"


rule paper_table_validation:
    input:
        structure=expand(f"{RUNS}/structure/{{case}}/metrics.json", case=STRUCTURE),
        fluid=fluid_metrics(),
        coupled=COUPLED_METRICS,
    output:
        "paper/generated/table_validation.tex",
    log:
        f"{RUNS}/logs/paper_table_validation.log",
    conda:
        ENV
    threads: 1
    params:
        cases=list(STRUCTURE),
        fluid_studies=fluid_studies(),
        references=REFERENCE_SLOTS,
    script:
        "../scripts/paper_table_validation.py"


rule paper_runs:
    input:
        runs=STRUCTURE_RUN_INFOS + FLUID_RUN_INFOS,
        coupled=COUPLED_METRICS,
    output:
        "paper/generated/runs.tex",
    log:
        f"{RUNS}/logs/paper_runs.log",
    conda:
        ENV
    threads: 1
    script:
        "../scripts/paper_runs.py"


rule paper:
    input:
        ms="paper/ms.tex",
        bib="paper/refs.bib",
        generated=MANUSCRIPT_GENERATED,
        figures=structure_figures() + fluid_figures() + COUPLED_FIGURES + stability_figures(),
    output:
        "paper/ms.pdf",
    log:
        f"{RUNS}/logs/paper.log",
    conda:
        ENV
    threads: 1
    shell:
        "if ! command -v latexmk > /dev/null; then"
        " echo 'paper: latexmk not found; install TeX (README, section The manuscript)."
        " Every figure, table and number is built without it.' | tee {log} >&2; exit 1; fi;"
        " latexmk -pdf -cd -interaction=nonstopmode -halt-on-error {input.ms}"
        " > {log} 2>&1 || (tail -n 40 {log} >&2; exit 1)"


rule paper_table_stability:
    input:
        table=f"{FIGURES}/stability_table.csv",
    output:
        table="paper/generated/table_stability.tex",
        numbers="paper/generated/stability.tex",
    log:
        f"{RUNS}/logs/paper_table_stability.log",
    conda:
        ENV
    threads: 1
    script:
        "../scripts/paper_table_stability.py"
