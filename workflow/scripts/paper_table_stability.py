r"""paper/generated/table_stability.tex and stability.tex: the stability map as a LaTeX
table (one row a cell, read from figures/stability_table.csv of rule stability_table)
and the numbers the manuscript's stability section quotes, as macros.

Macros (n/a where the configuration has no such cell):

- ``\StabilityCells``, ``\StabilityCompleted``, ``\StabilityWallMinutes``: cells of the
  map, how many reached their end, the sum of the time loops' wall times (min);
- per panel P (CamelCase): ``\StabilityCellsP``, ``\StabilityCompletedP`` and
  ``\StabilityStopsP``, the stopped cells as "x, y: guard at t s";
- the plain exchange on the density axis: ``\StabilityPlainStableDensity`` (the
  lightest baffle with which it completes) and ``\StabilityPlainUnstableDensity`` (the
  heaviest with which it stops), with the mean added-mass ratios the added-mass scheme
  estimates for the same baffles, ``\StabilityPlainStableRatio`` and
  ``\StabilityPlainUnstableRatio``;
- the long runs in a tank at rest: ``\StabilityDriftEnd`` (s) and
  ``\StabilityDriftGain`` (the energy gains at the end, mJ/m, one per cell).
"""

import math
from pathlib import Path

import pandas as pd
from _common import start
from paper_tex import NOT_AVAILABLE, camel, fixed, macro_lines, ragged, sci, spoken_list, tex


def value(text) -> str:
    """An axis value for the table: a number in math mode, a name as text."""
    try:
        return sci(float(text))
    except ValueError:
        return tex(text)


def outcome(row) -> str:
    if row.status == "ok":
        return "completed"
    return f"{tex(row.guard)} at {float(row.stopped_at_t):.3g} s"


def plain_bound(table):
    """(density, ratio) of the lightest baffle the plain exchange completes with and of
    the heaviest it stops with, on the density panel (None where there is none)."""
    density = table[table.panel == "density"]
    plain = density[density.scheme == "plain"]
    estimate = density[density.scheme == "added_mass"].set_index("x")["added_mass_ratio"]
    stable = plain[plain.status == "ok"]
    unstable = plain[plain.status != "ok"]
    pick = lambda rows, f: None if rows.empty else f(rows.x.astype(float))
    out = []
    for rows, f in ((stable, min), (unstable, max)):
        x = pick(rows, f)
        ratio = estimate.get(x, math.nan) if x is not None else math.nan
        out.append((x, ratio))
    return out


def main(snakemake):
    log = start(snakemake)
    table = pd.read_csv(snakemake.input.table, keep_default_na=False,
                        dtype={"x": str, "y": str})
    for column in ("stopped_at_t", "error", "wall_s", "energy_gain_mJ", "added_mass_ratio",
                   "tip_max_mm"):
        table[column] = pd.to_numeric(table[column], errors="coerce")
    header = (r"panel & $x$ & $y$ & outcome & tip max (mm) & $\hat m_a/m_s$ & error"
              r" & wall (s) \\")
    columns = ("@{}" + ragged(r"0.10\textwidth") + "rr" + ragged(r"0.22\textwidth")
               + "rrrr@{}")
    lines = ["% Written by the workflow (workflow/scripts/paper_table_stability.py): do not edit.",
             r"\begingroup\footnotesize\setlength{\tabcolsep}{3pt}",
             r"\begin{longtable}{" + columns + "}",
             r"\caption{The stability map (Fig.~\ref{fig:stabilitymap}): per cell its two"
             r" coordinates, its outcome (completed, or the guard that stopped it and when),"
             r" the largest tip displacement, the added-mass ratio of the added-mass scheme's"
             r" estimate, the relative RMS error of the tip history against the panel's"
             r" reference cell, and the wall time of the time loop. Written from"
             r" \texttt{figures/stability\_table.csv}.}\label{tab:stability}\\",
             r"\toprule", header, r"\midrule", r"\endfirsthead",
             r"\toprule", header, r"\midrule", r"\endhead",
             r"\bottomrule", r"\endlastfoot"]
    for row in table.itertuples():
        lines.append(" & ".join([
            tex(row.panel), value(row.x), value(row.y), outcome(row),
            fixed(row.tip_max_mm, ".3g"), fixed(row.added_mass_ratio, ".3g"),
            fixed(row.error, ".2g"), fixed(row.wall_s, ".0f")]) + r" \\")
    lines += [r"\end{longtable}", r"\endgroup"]
    Path(snakemake.output.table).write_text("\n".join(lines) + "\n")

    macros = {
        "StabilityCells": str(len(table)),
        "StabilityCompleted": str(int((table.status == "ok").sum())),
        "StabilityWallMinutes": fixed(table.wall_s.sum() / 60.0, ".1f"),
    }
    for panel, rows in table.groupby("panel", sort=False):
        name = camel(panel)
        macros[f"StabilityCells{name}"] = str(len(rows))
        macros[f"StabilityCompleted{name}"] = str(int((rows.status == "ok").sum()))
        stops = [f"{tex(r.x)}, {tex(r.y)}: {outcome(r)}" for r in rows.itertuples()
                 if r.status != "ok"]
        macros[f"StabilityStops{name}"] = spoken_list(stops) if stops else "none"
    (stable, stable_ratio), (unstable, unstable_ratio) = plain_bound(table)
    macros["StabilityPlainStableDensity"] = NOT_AVAILABLE if stable is None else f"{stable:g}"
    macros["StabilityPlainUnstableDensity"] = (NOT_AVAILABLE if unstable is None
                                               else f"{unstable:g}")
    macros["StabilityPlainStableRatio"] = fixed(stable_ratio, ".2g")
    macros["StabilityPlainUnstableRatio"] = fixed(unstable_ratio, ".2g")
    drift = table[table.panel == "drift"]
    macros["StabilityDriftEnd"] = (spoken_list(sorted({f"{float(x):g}" for x in drift.x}))
                                   if len(drift) else NOT_AVAILABLE)
    macros["StabilityDriftGain"] = (spoken_list([fixed(g, ".2g") for g in drift.energy_gain_mJ])
                                    if len(drift) else NOT_AVAILABLE)
    Path(snakemake.output.numbers).write_text(
        "\n".join(macro_lines(macros, "paper_table_stability.py")) + "\n")
    log.info("wrote %d rows and %d macros", len(table), len(macros))


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 (the object Snakemake's script directive defines)
