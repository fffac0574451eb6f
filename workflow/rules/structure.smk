# Structural benchmarks: simulate (mpsfem run), exact reference, comparison. Resources
# from measured runs: the paper's finest, 200,000 steps of 16 elements (dt = 2.5e-6),
# 15 s in all, 203 MB peak: runtime 5, mem_mb 500.


rule simulate_structure:
    input:
        scene=case_scene,
    output:
        series=f"{RUNS}/structure/{{case}}/{{formulation}}_ne{{ne}}_dt{{dt}}/timeseries.csv",
        info=f"{RUNS}/structure/{{case}}/{{formulation}}_ne{{ne}}_dt{{dt}}/run.json",
    log:
        f"{RUNS}/structure/{{case}}/{{formulation}}_ne{{ne}}_dt{{dt}}/run.log",
    conda:
        ENV
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        out=run_folder,
    shell:
        "NUMBA_NUM_THREADS={threads} mpsfem run {input.scene} --out {params.out} --quiet --overwrite"
        " --set structure.formulation={wildcards.formulation}"
        " --set structure.elements={wildcards.ne}"
        " --set structure.dt={wildcards.dt} 2> {log}"


rule reference_structure:
    input:
        scene=case_scene,
    output:
        f"{RUNS}/structure/{{case}}/reference.csv",
    log:
        f"{RUNS}/structure/{{case}}/reference.log",
    conda:
        ENV
    threads: 1
    resources:
        mem_mb=1000,
    params:
        probe=case_setting("probe"),
        modes=case_setting("reference_modes"),
    script:
        "../scripts/reference_cantilever.py"


rule compare_structure:
    input:
        reference=f"{RUNS}/structure/{{case}}/reference.csv",
        history=case_history_runs,
        sweep=case_sweep_runs,
    output:
        metrics=f"{RUNS}/structure/{{case}}/metrics.json",
        convergence=f"{RUNS}/structure/{{case}}/convergence.csv",
    log:
        f"{RUNS}/structure/{{case}}/compare.log",
    conda:
        ENV
    threads: 1
    params:
        probe=case_setting("probe"),
        sweep=case_setting("sweep"),
        tolerance=case_setting("tolerance"),
    script:
        "../scripts/compare_structure.py"
