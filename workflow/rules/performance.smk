# Cost of the fluid step against size: the benchmark (a simulation: it writes the CSV) and
# its figure (reads the CSV only). Not in the default target: about two minutes on 2 cores;
# ask for it by name, `snakemake --cores 2 bench`.


rule bench_scaling:
    output:
        csv=f"{RUNS}/bench/scaling.csv",
        table=f"{RUNS}/bench/scaling.txt",
    log:
        f"{RUNS}/bench/scaling.log",
    conda:
        ENV
    threads: 2
    resources:
        mem_mb=2500,
        runtime=15,
    shell:
        "NUMBA_NUM_THREADS={threads} mpsfem bench fluid --scaling --threads {threads}"
        " --csv {output.csv} > {output.table} 2> {log}"


rule figure_bench_scaling:
    input:
        csv=f"{RUNS}/bench/scaling.csv",
    output:
        f"{FIGURES}/bench_scaling.png",
    log:
        f"{RUNS}/logs/figure_bench_scaling.log",
    conda:
        ENV
    threads: 1
    script:
        "../scripts/figure_bench_scaling.py"


rule bench:
    input:
        f"{FIGURES}/bench_scaling.png",
