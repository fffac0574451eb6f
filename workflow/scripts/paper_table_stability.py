r"""paper/generated/table_stability.tex and stability.tex: the stability map as a LaTeX
table (one row a cell, read from figures/stability_table.csv of rule stability_table)
and the numbers the manuscript's stability section quotes, as macros.

Macros (n/a where the configuration has no such cell):

- ``\StabilityCells``, ``\StabilityCompleted``, ``\StabilityLoopMinutes``: cells of the
  map, how many reached their end, the sum of the time loops' wall times (min);
- per panel P (CamelCase): ``\StabilityStopsP``, the stopped cells as "x, y: guard at
  t s", and ``\StabilityErrorsP``, "x, y: error" of the cells with a reference;
- the plain exchange on the density panels P (density, undamped), densities at which
  the added-mass scheme stops too left out:
  ``\StabilityPPlainUnstable`` (the heaviest baffle, kg/m^3, with which it stops) and
  ``\StabilityPPlainStable`` (the lightest with which it completes), with the mean
  added-mass ratios the added-mass scheme estimates for the same baffles,
  ``\StabilityPPlainUnstableRatio`` and ``\StabilityPPlainStableRatio``, and
  ``\StabilityPPlainBound``, the bound they make in words ("completes at ... and stops
  at ..., estimated ratios of ...: the measured bound lies between these", or that
  there is none);
- ``\StabilityBaseEnd``, ``\StabilityRollEnd``, ``\StabilitySlamEnd`` (s): the end
  times of the stiffness, roll and slam panels; ``\StabilityTankSpacing`` (mm): the
  spacing of the tank cells;
- ``\StabilitySoftestDrop``: the largest drop of the tip (mm) of the softest baffle of
  the stiffness panel with the added-mass scheme;
- the long runs in a tank at rest: ``\StabilityDriftEnd`` (s), ``\StabilityDriftGain``
  (the energy gains at the end or the stop, mJ/m, one per cell), the wall time of one
  fluid step (``\StabilityDriftStepMs``, ms) and what a 60 s run would take at that rate
  (``\StabilityDriftMinuteCost``, min).
"""

import math
from pathlib import Path

import pandas as pd
from _common import start
from paper_tex import (NOT_AVAILABLE, camel, fixed, longtable, macro_lines, ragged, sci,
                       spoken_list, tex)


def value(text) -> str:
    """An axis value for the table: a number in math mode, a name as text."""
    try:
        return sci(float(text), 4)
    except ValueError:
        return tex(text)


def text(value) -> str:
    """An axis value in running text: a number as %g, a name escaped."""
    try:
        return f"{float(value):g}"
    except ValueError:
        return tex(value)


def outcome(row) -> str:
    if row.status == "ok":
        return "completed"
    return f"{tex(row.guard)} at {float(row.stopped_at_t):.3g} s"


def plain_bound(table, panel):
    """(density, ratio) of the heaviest baffle the plain exchange stops with and of the
    lightest it completes with, on a density panel (None and NaN where there is none):
    the ratio is the mean estimate of the added-mass cell of the same density. A density
    at which the added-mass scheme stops too says nothing of the exchange and counts on
    neither side."""
    rows = table[table.panel == panel]
    added = rows[rows.scheme == "added_mass"]
    estimate = dict(zip(added.x.astype(float), added.added_mass_ratio))
    both_stop = set(added[added.status != "ok"].x.astype(float))
    plain = rows[(rows.scheme == "plain") & ~rows.x.astype(float).isin(both_stop)]
    out = []
    for cells, pick in ((plain[plain.status != "ok"], max), (plain[plain.status == "ok"], min)):
        x = pick(cells.x.astype(float)) if len(cells) else None
        out.append((x, estimate.get(x, math.nan) if x is not None else math.nan))
    return out


def bound_words(unstable, stable) -> str:
    """The plain exchange's bound on a density panel in words, from the (density, ratio)
    pairs of :func:`plain_bound`."""
    (stop, stop_ratio), (done, done_ratio) = unstable, stable
    if done is None:
        return "completes at none of the densities at which the added-mass scheme completes"
    if stop is None:
        return f"stops at none of them (it completes down to {done:g}~kg/m$^3$)"
    if done < stop:
        return (f"completes at {done:g}~kg/m$^3$ yet stops at {stop:g}~kg/m$^3$: no single"
                " bound")
    return (f"completes at {done:g}~kg/m$^3$ and stops at {stop:g}~kg/m$^3$, estimated ratios"
            f" of {fixed(done_ratio, '.3g')} and {fixed(stop_ratio, '.3g')}: the measured"
            " bound lies between these")


def main(snakemake):
    log = start(snakemake)
    table = pd.read_csv(snakemake.input.table, keep_default_na=False,
                        dtype={"x": str, "y": str})
    for column in ("stopped_at_t", "error", "wall_s", "energy_gain_mJ", "added_mass_ratio",
                   "tip_max_mm", "tip_drop_mm", "steps", "fluid_dt", "end", "l0"):
        table[column] = pd.to_numeric(table[column], errors="coerce")
    header = (r"panel & $x$ & $y$ & outcome & tip max (mm) & tip drop (mm)"
              r" & $\hat m_a/m_s$ & error & wall (s) \\")
    columns = ("@{}lrr" + ragged(r"0.15\textwidth")
               + "rrrrr@{}")
    rows = [[tex(row.panel), value(row.x), value(row.y), outcome(row),
             fixed(row.tip_max_mm, ".3g"), fixed(row.tip_drop_mm, ".3g"),
             fixed(row.added_mass_ratio, ".3g"), fixed(row.error, ".2g"),
             fixed(row.wall_s, ".0f")]
            for row in table.itertuples()]
    caption = (r"\caption{The stability map (Fig.~\ref{fig:stabilitymap}): per cell its two"
               r" coordinates, its outcome (completed, or the guard that stopped it and when),"
               r" the largest tip displacement and, for Case~1, the largest drop of the tip,"
               r" the added-mass ratio of the added-mass scheme's"
               r" estimate, the relative RMS error of the tip history against the panel's"
               r" reference cell, and the wall time of the time loop. Written from"
               r" \texttt{figures/stability\_table.csv}.}\label{tab:stability}")
    lines = longtable("paper_table_stability.py", columns, caption, header, rows)
    Path(snakemake.output.table).write_text("\n".join(lines) + "\n")

    macros = {
        "StabilityCells": str(len(table)),
        "StabilityCompleted": str(int((table.status == "ok").sum())),
        "StabilityLoopMinutes": fixed(table.wall_s.sum() / 60.0, ".1f"),
    }
    for panel, rows in table.groupby("panel", sort=False):
        name = camel(panel)
        stops = [f"{text(r.x)}, {text(r.y)}: {outcome(r)}" for r in rows.itertuples()
                 if r.status != "ok"]
        macros[f"StabilityStops{name}"] = spoken_list(stops) if stops else "none"
        errors = [f"{text(r.x)}, {text(r.y)}: {r.error:.2g}" for r in rows.itertuples()
                  if math.isfinite(r.error)]
        macros[f"StabilityErrors{name}"] = spoken_list(errors) if errors else NOT_AVAILABLE
    for panel in ("density", "undamped"):
        name = camel(panel)
        bound = plain_bound(table, panel)
        for side, (x, ratio) in zip(("Unstable", "Stable"), bound):
            macros[f"Stability{name}Plain{side}"] = NOT_AVAILABLE if x is None else f"{x:g}"
            macros[f"Stability{name}Plain{side}Ratio"] = fixed(ratio, ".3g")
        macros[f"Stability{name}PlainBound"] = (bound_words(*bound)
                                                if (table.panel == panel).any() else NOT_AVAILABLE)
    for name, panel in (("Base", "stiffness"), ("Roll", "roll"), ("Slam", "slam")):
        rows = table[table.panel == panel]
        macros[f"Stability{name}End"] = (spoken_list(sorted({f"{e:g}" for e in rows.end}))
                                         if len(rows) else NOT_AVAILABLE)
    tank = table[table.case.str.startswith("case")]
    macros["StabilityTankSpacing"] = spoken_list(sorted({f"{1e3 * l:g}" for l in tank.l0}))
    stiffness = table[(table.panel == "stiffness") & (table.scheme == "added_mass")]
    softest = stiffness.loc[stiffness.x.astype(float).idxmin()] if len(stiffness) else None
    macros["StabilitySoftestDrop"] = (NOT_AVAILABLE if softest is None
                                      else fixed(softest.tip_drop_mm, ".3g"))
    drift = table[table.panel == "drift"]
    step = (drift.wall_s / drift.steps).mean() if len(drift) else math.nan
    macros["StabilityDriftStepMs"] = fixed(1e3 * step, ".2g")
    macros["StabilityDriftMinuteCost"] = (fixed(60.0 / drift.fluid_dt.iloc[0] * step / 60.0,
                                                ".2g") if len(drift) else NOT_AVAILABLE)
    macros["StabilityDriftEnd"] = (spoken_list(sorted({f"{float(x):g}" for x in drift.x}))
                                   if len(drift) else NOT_AVAILABLE)
    macros["StabilityDriftGain"] = (spoken_list([fixed(g, ".2g") for g in drift.energy_gain_mJ])
                                    if len(drift) else NOT_AVAILABLE)
    Path(snakemake.output.numbers).write_text(
        "\n".join(macro_lines(macros, "paper_table_stability.py")) + "\n")
    log.info("wrote %d rows and %d macros", len(table), len(macros))


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 (the object Snakemake's script directive defines)
