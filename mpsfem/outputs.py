"""What a run writes: a tidy time series and a ``run.json`` of metadata.

``timeseries.csv`` has three columns, ``t, quantity, value`` (one row per sample and
quantity), so any number of probes fit one file and pandas reads it with no schema.
``run.json`` records what ran (scene name and digest, git commit, package versions,
machine), how long each part took (compile / structure / fluid / output) and how it
ended (``status``: ``ok`` or the guard that stopped it).
"""

from __future__ import annotations

import csv
import json
import os
import platform
import subprocess
import sys
from importlib import metadata
from pathlib import Path


class TimeSeries:
    """Probe samples collected in memory and written as one tidy CSV."""

    def __init__(self) -> None:
        self.rows: list[tuple[float, str, float]] = []

    def add(self, t: float, quantity: str, value: float) -> None:
        self.rows.append((t, quantity, float(value)))

    def write(self, path: Path) -> None:
        with open(path, "w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(("t", "quantity", "value"))
            writer.writerows((f"{t:.10g}", q, f"{v:.12g}") for t, q, v in self.rows)


def git_commit() -> str:
    """The commit of the source tree this package runs from, '+dirty' if changed."""
    root = Path(__file__).resolve().parent.parent
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True,
                                text=True, check=True, timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               cwd=root, capture_output=True, text=True, timeout=10).stdout
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return commit + ("+dirty" if dirty.strip() else "")


def versions() -> dict[str, str]:
    """Versions of Python and of the packages a result depends on."""
    out = {"python": platform.python_version()}
    for name in ("mpsfem", "numpy", "scipy", "numba", "pandas", "matplotlib"):
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def machine() -> dict[str, str | int]:
    """Where the run happened: enough to tell two timings' machines apart."""
    cpu = platform.processor() or "unknown"
    try:
        with open("/proc/cpuinfo") as handle:
            for line in handle:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {"node": platform.node(), "system": platform.platform(), "cpu": cpu,
            "cores": os.cpu_count() or 0,
            "numba_threads": int(os.environ.get("NUMBA_NUM_THREADS", os.cpu_count() or 1))}


def write_run_json(path: Path, info: dict) -> None:
    """Write the run metadata, adding versions, machine, the command line and, unless
    ``info`` holds it (taken when the run started: a long run outlives commits made
    while it runs), the commit."""
    info = {**info, "versions": versions(), "machine": machine(), "command": " ".join(sys.argv)}
    if "git_commit" not in info:
        info["git_commit"] = git_commit()
    path.write_text(json.dumps(info, indent=2, sort_keys=True) + "\n")
