# The stability map: one run per cell (the config's stability.panels), the table of
# outcomes, the figure, each from files only. Helpers: workflow/rules/common.smk. A run
# that a guard stops (exit code 3) is an outcome: the rule succeeds, run.json holds the
# status and the guard's message. Any other exit (a traceback) fails the rule.


rule simulate_stability:
    input:
        scene=stability_scene,
    output:
        series=f"{RUNS}/stability/{{panel}}/{{cell}}/timeseries.csv",
        info=f"{RUNS}/stability/{{panel}}/{{cell}}/run.json",
    log:
        f"{RUNS}/stability/{{panel}}/{{cell}}/run.log",
    conda:
        ENV
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    params:
        out=run_folder,
        overrides=stability_overrides,
    shell:
        "NUMBA_NUM_THREADS={threads} mpsfem run {input.scene} --out {params.out} --quiet --overwrite"
        " {params.overrides} 2> {log} || [ $? -eq 3 ]"


rule stability_table:
    input:
        info=stability_runs("run.json"),
        series=stability_runs("timeseries.csv"),
    output:
        csv=f"{FIGURES}/stability_table.csv",
        md=f"{FIGURES}/stability_table.md",
    log:
        f"{RUNS}/logs/stability_table.log",
    conda:
        ENV
    threads: 1
    params:
        cells=stability_settings(),
        panels=STABILITY_PANELS,
    script:
        "../scripts/stability_table.py"


rule stability_map:
    input:
        table=f"{FIGURES}/stability_table.csv",
    output:
        f"{FIGURES}/stability_map.png",
    log:
        f"{RUNS}/logs/stability_map.log",
    conda:
        ENV
    threads: 1
    params:
        panels=STABILITY_PANELS,
    script:
        "../scripts/stability_map.py"
