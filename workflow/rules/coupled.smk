# The coupled MPS-FEM rolling-tank cases (the seed paper's Figs. 6-13): simulate
# each case at the config's levels and once at the exact linear resonance, compare (one rule
# per case), then the figures, each from files only. Resources from measured runs (2
# threads): CI levels 5.5 us per particle-step (Case 2, l0 = 8 mm: 72 s for 6,250 steps
# of 2,080 particles); Case 1 at l0 = 2 mm took 25-30 min, so the largest run, Case 2 at
# 2 mm (~20k particles, 25,000 steps), ~46 min: runtime 100; mem_mb 1500 above the
# fluid's 1000 for the structure, the snapshots and the coupling's copies of the state. Helpers: workflow/rules/common.smk
# (the linter keeps functions out of rule files). Every simulation declares threads: 2 and
# passes them to numba, as the fluid rules do. A run that stops on a guard (exit code 3)
# keeps its output and sets status "unstable" in run.json: the comparison and the report
# say so instead of the workflow stopping before the report is written.


rule coupled_resonance:
    input:
        scene=coupled_case_scene,
    output:
        info=f"{RUNS}/coupled/{{case}}/resonance.json",
        set=f"{RUNS}/coupled/{{case}}/resonance.set",
    log:
        f"{RUNS}/coupled/{{case}}/resonance.log",
    conda:
        ENV
    threads: 1
    params:
        tank=COUPLED["tank"],
        depth=coupled_case_depth,
    script:
        "../scripts/coupled_resonance.py"


rule simulate_coupled:
    input:
        scene=coupled_case_scene,
        frequency=coupled_frequency_input,
    output:
        series=f"{RUNS}/coupled/{{case}}/{{variant}}/l0_{{l0}}_dt_{{dt}}/timeseries.csv",
        info=f"{RUNS}/coupled/{{case}}/{{variant}}/l0_{{l0}}_dt_{{dt}}/run.json",
        snapshots=directory(
            f"{RUNS}/coupled/{{case}}/{{variant}}/l0_{{l0}}_dt_{{dt}}/snapshots"
        ),
    log:
        f"{RUNS}/coupled/{{case}}/{{variant}}/l0_{{l0}}_dt_{{dt}}/run.log",
    wildcard_constraints:
        variant="paper|resonance",
    conda:
        ENV
    threads: 2
    resources:
        mem_mb=1500,
        runtime=100,
    params:
        out=run_folder,
        overrides=coupled_overrides,
        frequency=coupled_frequency_option,
    shell:
        "NUMBA_NUM_THREADS={threads} mpsfem run {input.scene} --out {params.out} --quiet --overwrite"
        " {params.overrides} {params.frequency} 2> {log} || [ $? -eq 3 ];"
        " mkdir -p {output.snapshots}"


rule compare_coupled:
    input:
        series=coupled_case_runs("timeseries.csv"),
        info=coupled_case_runs("run.json"),
        resonance_series=coupled_case_file("resonance", "timeseries.csv"),
        resonance_info=coupled_case_file("resonance", "run.json"),
        resonance=f"{RUNS}/coupled/{{case}}/resonance.json",
        scene=coupled_case_scene,
        references=coupled_case_references,
    output:
        metrics=f"{RUNS}/coupled/{{case}}/metrics.json",
        convergence=f"{RUNS}/coupled/{{case}}/convergence.csv",
    log:
        f"{RUNS}/coupled/{{case}}/compare.log",
    conda:
        ENV
    threads: 1
    params:
        settings=coupled_case_settings,
    script:
        "../scripts/compare_coupled.py"


rule figure_coupling:
    input:
        module="mpsfem/coupled.py",
        scenes=[c["scene"] for c in COUPLED_CASES.values()],
    output:
        f"{FIGURES}/fig6_coupling.png",
    log:
        f"{RUNS}/logs/figure_coupling.log",
    conda:
        ENV
    threads: 1
    script:
        "../scripts/figure_coupling.py"


rule figure_setups:
    input:
        scenes=[c["scene"] for c in COUPLED_CASES.values()],
    output:
        f"{FIGURES}/fig7_setups.png",
    log:
        f"{RUNS}/logs/figure_setups.log",
    conda:
        ENV
    threads: 1
    script:
        "../scripts/figure_setups.py"


rule figure_coupled_snapshots:
    input:
        snapshots=coupled_case_file("finest", "snapshots"),
        info=coupled_case_file("finest", "run.json"),
        scene=coupled_case_scene,
    output:
        f"{FIGURES}/{{fig}}_{{case}}_snapshots.png",
    log:
        f"{RUNS}/logs/{{fig}}_{{case}}_snapshots.log",
    conda:
        ENV
    threads: 1
    params:
        case=coupled_figure_case("snapshots"),
        times=coupled_case_snapshot_times,
    script:
        "../scripts/figure_snapshots.py"


rule figure_coupled_displacement:
    input:
        series=coupled_case_runs("timeseries.csv"),
        metrics=f"{RUNS}/coupled/{{case}}/metrics.json",
        scene=coupled_case_scene,
        references=coupled_case_references,
    output:
        f"{FIGURES}/{{fig}}_{{case}}_{{view}}.png",
    log:
        f"{RUNS}/logs/{{fig}}_{{case}}_{{view}}.log",
    wildcard_constraints:
        view="tip|displacement",
    conda:
        ENV
    threads: 1
    params:
        case=coupled_figure_case("displacement"),
        settings=coupled_case_settings,
    script:
        "../scripts/figure_displacement.py"


rule figure_coupled_resonance:
    input:
        metrics=coupled_metrics(),
        paper=[
            coupled_run(c, "paper", *coupled_resonance_level(c)) for c in COUPLED_CASES
        ],
        resonance=[coupled_resonance_run(c) for c in COUPLED_CASES],
    output:
        f"{FIGURES}/coupled_resonance.png",
    log:
        f"{RUNS}/logs/figure_coupled_resonance.log",
    conda:
        ENV
    threads: 1
    params:
        cases=list(COUPLED_CASES),
    script:
        "../scripts/figure_resonance.py"


rule figure_work_precision_coupled:
    input:
        convergence=expand(
            f"{RUNS}/coupled/{{case}}/convergence.csv", case=COUPLED_CASES
        ),
        metrics=coupled_metrics(),
    output:
        f"{FIGURES}/coupled_work_precision.png",
    log:
        f"{RUNS}/logs/figure_work_precision_coupled.log",
    conda:
        ENV
    threads: 1
    params:
        cases=list(COUPLED_CASES),
    script:
        "../scripts/figure_work_precision_coupled.py"


rule figure_animation:
    input:
        snapshots=coupled_case_file("finest", "snapshots"),
        info=coupled_case_file("finest", "run.json"),
        scene=coupled_case_scene,
    output:
        f"{FIGURES}/animation_{{case}}.gif",
    log:
        f"{RUNS}/logs/animation_{{case}}.log",
    conda:
        ENV
    threads: 1
    params:
        every=COUPLED["animation"]["every"],
    script:
        "../scripts/figure_animation.py"
