"""paper/generated/table_validation.tex: the validation report as a LaTeX table.

The rows are those of figures/validation.md (workflow/scripts/validation_report.py), read
from the same metrics files: every check with its value, band, reference and pass / fail,
and every reported value without a band. Added here: one row per experimental or published
reference the comparison needs (the rule's ``references``), saying "no reference" while its
digitised curve is not in data/reference/, and the checks of the coupled cases where their
metrics exist.
"""

import json
from pathlib import Path

from _common import start
from paper_tex import breakable, longtable, ragged, tex
RESULT = {True: r"pass", False: r"\textbf{FAIL}"}


def number(x) -> str:
    return tex(f"{x:.3g}")


def check_rows(case: str, metrics: dict) -> list[list[str]]:
    rows = []
    for c in metrics.get("checks", []):
        band = f"[{c['band'][0]:g}, {c['band'][1]:g}]"
        rows.append([case, c["metric"], number(c["value"]), band, c["source"], RESULT[c["pass"]]])
    for r in metrics.get("report", []):
        rows.append([case, r["metric"], number(r["value"]), "none", r["note"], "report only"])
    return rows
COLUMNS = (ragged(r"0.11\textwidth") + ragged(r"0.32\textwidth") + "r"
           + ragged(r"0.08\textwidth") + ragged(r"0.25\textwidth") + ragged(r"0.09\textwidth"))


def main(snakemake):
    log = start(snakemake)

    rows = []
    for case, path in zip(snakemake.params.cases, snakemake.input.structure):
        metrics = json.loads(Path(path).read_text())
        rows += check_rows(case, metrics)
        rows.append([case, "order in element size", number(metrics["space_order"]), "none",
                     metrics["space_order_note"], "report only"])
    for study, path in zip(snakemake.params.fluid_studies, snakemake.input.fluid):
        rows += check_rows(study, json.loads(Path(path).read_text()))
    for path in snakemake.input.coupled:
        rows += check_rows(f"coupled {Path(path).parent.name}", json.loads(Path(path).read_text()))
    for ref in snakemake.params.references:
        present = Path(ref["path"]).exists()
        rows.append([ref["case"], ref["quantity"], "--", "--", f"{ref['source']} ({ref['path']})",
                     "curve present, not yet compared" if present else r"\emph{no reference}"])

    escaped = [[breakable(cell) if k in (0, 1, 4) else tex(cell) if k == 3 else cell
                for k, cell in enumerate(row)] for row in rows]
    header = r"case & metric & value & band & reference & result \\"
    caption = (r"\caption{Validation: every metric of the workflow against its band (from the"
               r" configuration), with its reference and result; rows without a band are reported"
               r" only, and a reference the comparison needs but the repository does not hold is"
               r" marked \emph{no reference}. Written from the metrics files of the runs.}"
               r"\label{tab:validation}")
    lines = longtable("paper_table_validation.py", "@{}" + COLUMNS + "@{}", caption, header,
                      escaped)
    Path(snakemake.output[0]).write_text("\n".join(lines) + "\n")
    failed = sum(row[5] == RESULT[False] for row in rows)
    log.info("wrote %d rows (%d fail)", len(rows), failed)


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 (the object Snakemake's script directive defines)
