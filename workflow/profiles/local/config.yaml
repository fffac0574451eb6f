# The 2-core machine: one fluid or coupled run at a time (each declares threads: 2), the
# structure runs and the scripts beside one another on what is left.
#   snakemake --workflow-profile workflow/profiles/local
cores: 2
resources:
  mem_mb: 6000
keep-going: true
printshellcmds: true
rerun-incomplete: true
