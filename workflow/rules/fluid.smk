# Fluid validations: simulate (mpsfem run, one rule per run shape),
# compare (one rule per study), and the figures. Every simulation declares threads: 2 and
# passes them to numba: its parallel kernels slow down many times when the cores are
# oversubscribed, so Snakemake must not start a second fluid run beside one on 2 cores.
# Resources from measured runs (2 threads, the shared 2-core machine): CI runs cost 5.2 us
# per particle-step (decay_case2: 92.6 s for 5,000 steps of 3,576 particles); the largest
# paper run of simulate_fluid (a decay at l0 = 2 mm, ~11-20k particles, 15,000-27,500
# steps) comes to ~27 min: runtime 60. Peak memory of the benchmark: 235 MB at 15,880
# particles, 323 MB at 55,690 (mpsfem bench fluid --scaling): mem_mb 1000. The hydrostatic
# tank at its paper level (l0 = 5 mm, 4,000 steps) ~1.5 min: runtime 10.
# A run that stops on a guard (exit code 3) keeps its output and sets status "unstable"
# in run.json: the comparison reports it and the validation gate fails, instead of the
# workflow stopping before the report is written.


rule simulate_fluid:
    input:
        scene=study_scene,
    output:
        series=f"{RUNS}/fluid/{{study}}/l0_{{l0}}_dt_{{dt}}/timeseries.csv",
        info=f"{RUNS}/fluid/{{study}}/l0_{{l0}}_dt_{{dt}}/run.json",
    log:
        f"{RUNS}/fluid/{{study}}/l0_{{l0}}_dt_{{dt}}/run.log",
    wildcard_constraints:
        study="dam_break|decay_[A-Za-z0-9]+|gradient_[A-Za-z0-9]+_(?:corrected|plain)|roll_[A-Za-z0-9]+",
    conda:
        ENV
    threads: 2
    resources:
        mem_mb=1000,
        runtime=60,
    params:
        out=run_folder,
        overrides=study_overrides,
    shell:
        "NUMBA_NUM_THREADS={threads} mpsfem run {input.scene} --out {params.out} --quiet --overwrite"
        " {params.overrides} 2> {log} || [ $? -eq 3 ]"


rule simulate_hydrostatic:
    input:
        scene=study_scene,
    output:
        series=f"{RUNS}/fluid/{{study}}/l0_{{l0}}_dt_{{dt}}/timeseries.csv",
        info=f"{RUNS}/fluid/{{study}}/l0_{{l0}}_dt_{{dt}}/run.json",
        snapshot=f"{RUNS}/fluid/{{study}}/l0_{{l0}}_dt_{{dt}}/{HYDROSTATIC_SNAPSHOT}",
    log:
        f"{RUNS}/fluid/{{study}}/l0_{{l0}}_dt_{{dt}}/run.log",
    wildcard_constraints:
        study="hydrostatic",
    conda:
        ENV
    threads: 2
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        out=run_folder,
        overrides=study_overrides,
    shell:
        "NUMBA_NUM_THREADS={threads} mpsfem run {input.scene} --out {params.out} --quiet --overwrite"
        " {params.overrides} 2> {log}"


rule compare_hydrostatic:
    input:
        series=fluid_runs("hydrostatic")[0],
        info=fluid_runs("hydrostatic", "run.json")[0],
        snapshot=hydrostatic_snapshot(),
        scene=FLUID["hydrostatic"]["scene"],
    output:
        metrics=f"{RUNS}/fluid/hydrostatic/metrics.json",
        profile=f"{RUNS}/fluid/hydrostatic/profile.csv",
    log:
        f"{RUNS}/fluid/hydrostatic/compare.log",
    conda:
        ENV
    threads: 1
    params:
        settings=FLUID["hydrostatic"],
    script:
        "../scripts/compare_hydrostatic.py"


rule compare_dam_break:
    input:
        reference=FLUID["dam_break"]["reference"],
        experiments=FLUID["dam_break"]["experiments"],
        sidecars=sidecars([FLUID["dam_break"]["reference"], *FLUID["dam_break"]["experiments"]]),
        scene=FLUID["dam_break"]["scene"],
        series=fluid_runs("dam_break"),
        info=fluid_runs("dam_break", "run.json"),
    output:
        metrics=f"{RUNS}/fluid/dam_break/metrics.json",
        front=f"{RUNS}/fluid/dam_break/front.csv",
    log:
        f"{RUNS}/fluid/dam_break/compare.log",
    conda:
        ENV
    threads: 1
    params:
        settings=FLUID["dam_break"],
    script:
        "../scripts/compare_dam_break.py"


rule compare_decay:
    input:
        series=study_file("timeseries.csv"),
        info=study_file("run.json"),
        scene=study_scene,
    output:
        metrics=f"{RUNS}/fluid/{{study}}/metrics.json",
        modal=f"{RUNS}/fluid/{{study}}/modal.csv",
    log:
        f"{RUNS}/fluid/{{study}}/compare.log",
    wildcard_constraints:
        study="decay_[A-Za-z0-9]+|gradient_[A-Za-z0-9]+_(?:corrected|plain)",
    conda:
        ENV
    threads: 1
    params:
        settings=study_settings,
    script:
        "../scripts/compare_decay.py"


rule compare_roll:
    input:
        series=study_file("timeseries.csv"),
        info=study_file("run.json"),
    output:
        metrics=f"{RUNS}/fluid/{{study}}/metrics.json",
    log:
        f"{RUNS}/fluid/{{study}}/compare.log",
    wildcard_constraints:
        study="roll_[A-Za-z0-9]+",
    conda:
        ENV
    threads: 1
    params:
        settings=study_settings,
    script:
        "../scripts/compare_roll.py"


rule figure_dam_break:
    input:
        reference=FLUID["dam_break"]["reference"],
        experiments=FLUID["dam_break"]["experiments"],
        front=f"{RUNS}/fluid/dam_break/front.csv",
        metrics=f"{RUNS}/fluid/dam_break/metrics.json",
    output:
        f"{FIGURES}/fluid_dam_break_front.png",
    log:
        f"{RUNS}/logs/figure_dam_break.log",
    conda:
        ENV
    threads: 1
    script:
        "../scripts/figure_dam_break.py"


rule figure_hydrostatic:
    input:
        series=fluid_runs("hydrostatic")[0],
        profile=f"{RUNS}/fluid/hydrostatic/profile.csv",
        metrics=f"{RUNS}/fluid/hydrostatic/metrics.json",
    output:
        f"{FIGURES}/fluid_hydrostatic_pressure.png",
    log:
        f"{RUNS}/logs/figure_hydrostatic.log",
    conda:
        ENV
    threads: 1
    params:
        settings=FLUID["hydrostatic"],
    script:
        "../scripts/figure_hydrostatic.py"


rule figure_decay:
    input:
        modal=f"{RUNS}/fluid/{{study}}/modal.csv",
        metrics=f"{RUNS}/fluid/{{study}}/metrics.json",
    output:
        f"{FIGURES}/fluid_{{study}}.png",
    log:
        f"{RUNS}/logs/figure_{{study}}.log",
    wildcard_constraints:
        study="decay_[A-Za-z0-9]+",
    conda:
        ENV
    threads: 1
    script:
        "../scripts/figure_decay.py"


rule figure_gradient:
    input:
        modal=gradient_files("modal.csv"),
        metrics=gradient_files("metrics.json"),
    output:
        f"{FIGURES}/fluid_gradient_sensitivity.png",
    log:
        f"{RUNS}/logs/figure_gradient.log",
    conda:
        ENV
    threads: 1
    script:
        "../scripts/figure_gradient.py"


rule figure_roll:
    input:
        series=study_file("timeseries.csv"),
        scene=study_scene,
        metrics=f"{RUNS}/fluid/{{study}}/metrics.json",
    output:
        f"{FIGURES}/fluid_{{study}}.png",
    log:
        f"{RUNS}/logs/figure_{{study}}.log",
    wildcard_constraints:
        study="roll_[A-Za-z0-9]+",
    conda:
        ENV
    threads: 1
    script:
        "../scripts/figure_roll.py"
