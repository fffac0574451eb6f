# mpsfem: one command regenerates every figure, table and number of the paper.
#   snakemake --cores all                                      # paper resolution
#   snakemake --cores all --configfile workflow/config/ci.yaml  # reduced resolution (CI)


configfile: "workflow/config/paper.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/structure.smk"
include: "workflow/rules/fluid.smk"
include: "workflow/rules/coupled.smk"
include: "workflow/rules/stability.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/validate.smk"
include: "workflow/rules/paper.smk"
include: "workflow/rules/performance.smk"


rule all:
    default_target: True
    input:
        all_targets(),
