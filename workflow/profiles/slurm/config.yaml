# A Slurm cluster through the executor plugin (pip install snakemake-executor-plugin-slurm).
# Each job asks for its rule's threads (cpus_per_task), mem_mb and runtime (minutes).
#   snakemake --workflow-profile workflow/profiles/slurm
executor: slurm
jobs: 50
latency-wait: 60
keep-going: true
printshellcmds: true
rerun-incomplete: true
default-resources:
  mem_mb: 1000
  runtime: 30
