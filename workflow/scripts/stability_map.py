"""figures/stability_map.png: the stability map, one panel per pair of axes of the config,
one marker per cell: completed, or stopped, with the guard that fired (a marker per
guard) and the time it fired; read from the table of rule stability_table."""

import math

import matplotlib.pyplot as plt
from matplotlib.ticker import NullFormatter
import pandas as pd
from _common import start

MARKERS = {
    "": ("o", "2e7d32", "completed"),
    "coupling energy": ("X", "c62828", "stopped: coupling energy"),
    "structure energy": ("P", "c62828", "stopped: structure energy"),
    "NaN": ("x", "c62828", "stopped: NaN"),
    "Newton": ("D", "6a1b9a", "stopped: Newton"),
    "PPE": ("s", "6a1b9a", "stopped: PPE"),
    "Courant": ("^", "ef6c00", "stopped: Courant"),
    "crossing": ("v", "ef6c00", "stopped: particle through baffle"),
    "domain": ("<", "ef6c00", "stopped: particle left the tank"),
    "neighbours": (">", "ef6c00", "stopped: neighbour search"),
    "coupling iterations": ("*", "6a1b9a", "stopped: coupling iterations"),
    "other": ("h", "0.0", "stopped: other"),
}
"""Marker, colour and legend text of each outcome (the guard names of stability_table)."""


def _same(value, text) -> bool:
    """Whether an axis value and a table entry are the same name or number."""
    try:
        return float(value) == float(text)
    except (TypeError, ValueError):
        return str(value) == text


def coordinate(values, text):
    """A position on an axis from the table's text: the number for a numeric axis, the
    index of the name for an axis of names."""
    if all(isinstance(v, (int, float)) for v in values):
        return float(text)
    return float([str(v) for v in values].index(text))


def main(snakemake):
    log = start(snakemake)
    panels = snakemake.params.panels
    table = pd.read_csv(snakemake.input.table, keep_default_na=False,
                        dtype={"x": str, "y": str})
    n = len(panels)
    columns = min(n, 3)
    rows = math.ceil(n / columns)
    fig, axes = plt.subplots(rows, columns, figsize=(3.4 * columns, 2.7 * rows),
                             squeeze=False)
    seen = set()
    for ax, (name, panel) in zip(axes.flat, panels.items()):
        cells = table[table.panel == name]
        # the axes' values that the panel's cells take, in the axes' order
        xs = [v for v in panel["x"]["values"] if any(_same(v, c) for c in cells.x)]
        ys = [v for v in panel["y"]["values"] if any(_same(v, c) for c in cells.y)]
        for _, cell in cells.iterrows():
            x, y = coordinate(xs, cell.x), coordinate(ys, cell.y)
            marker, colour, label = MARKERS.get(cell.guard, MARKERS["other"])
            ax.plot(x, y, marker, color=f"#{colour}" if colour[0] != "0" else "k", ms=8,
                    label=label if label not in seen else None)
            seen.add(label)
            if cell.guard:
                ax.annotate(f"{float(cell.stopped_at_t):.2g} s", (x, y), fontsize=6,
                            xytext=(4, 4), textcoords="offset points")
        ax.set_title(name, fontsize=8)
        ax.set_xlabel(panel["x"]["label"], fontsize=7)
        ax.set_ylabel(panel["y"]["label"], fontsize=7)
        for axis, spec, values in ((ax.xaxis, panel["x"], xs), (ax.yaxis, panel["y"], ys)):
            set_scale = ax.set_xscale if axis is ax.xaxis else ax.set_yscale
            if all(isinstance(v, str) for v in values):
                axis.set_ticks(range(len(values)), values)
                (ax.set_xlim if axis is ax.xaxis else ax.set_ylim)(-0.5, len(values) - 0.5)
                continue
            if spec.get("log"):
                set_scale("log")
            axis.set_ticks(values, [f"{v:.3g}" for v in values],
                           rotation=30 if axis is ax.xaxis and len(values) > 4 else 0)
            axis.set_minor_formatter(NullFormatter())
        ax.margins(0.15)
        ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    handles, labels = [], []
    for ax in axes.flat:
        h, l = ax.get_legend_handles_labels()
        handles += h
        labels += l
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=7,
               bbox_to_anchor=(0.5, -0.02 - 0.02 * math.ceil(len(labels) / 3)))
    fig.tight_layout()
    fig.savefig(snakemake.output[0])
    log.info("drew %d cells in %d panels", len(table), n)


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 (the object Snakemake's script directive defines)
