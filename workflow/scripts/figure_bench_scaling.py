"""Cost against size of the fluid step: median ms per step and peak memory against the
particle count N on log axes, with the fitted power law ms ~ N^a (the table of
``mpsfem bench fluid --scaling``)."""

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from _common import start


def main(snakemake):
    log = start(snakemake)
    table = pd.read_csv(snakemake.input.csv)
    n = table.particles.to_numpy(float)
    a = float(table.exponent.iloc[0])
    fig, (ax_t, ax_m) = plt.subplots(1, 2, figsize=(8.0, 3.4))
    ax_t.loglog(n, table.ms_per_step, "o", color="C0", label="median of the timed steps")
    fit = np.exp(np.polyfit(np.log(n), np.log(table.ms_per_step), 1)[1]) * n**a
    ax_t.loglog(n, fit, "-", color="C1", lw=0.8, label=f"fit: ms ~ N^{a:.2f}")
    ax_t.set_xlabel("particles N")
    ax_t.set_ylabel("ms per step")
    ax_t.set_title(f"dam break, {int(table.threads.iloc[0])} numba thread(s)", fontsize=9)
    ax_t.legend(fontsize=7)
    ax_m.loglog(n, table.peak_mb, "s", color="C2")
    ax_m.set_xlabel("particles N")
    ax_m.set_ylabel("peak resident memory [MB]")
    ax_m.set_title("one process per size (interpreter and kernels included)", fontsize=9)
    fig.tight_layout()
    fig.savefig(snakemake.output[0])
    log.info("wrote %s: %d sizes, exponent %.2f", snakemake.output[0], len(table), a)


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
