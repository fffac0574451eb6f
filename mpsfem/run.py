"""The time loop: build the part a scene names, advance it, record probes, guard.

``run_scene`` is the one entry point used by the command line and the workflow. It
imports a solver only when the scene names its part, so a structure-only scene never
imports (or compiles) the fluid solver. Whatever happens, the outputs recorded so far
and a ``run.json`` with the run's ``status`` are written.

A part is driven through a small runner interface: ``warm_up()`` (compile, timed apart),
``start()``, ``advance(step, t)``, ``unsafe()`` (a cheap per-step test), ``check(step, t)``
(the guards), ``record(series, t)``, ``info(steps)`` and optionally ``snapshot(dir, t)``
and ``timings()``.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

from .guards import GUARDS, RunStopped
from .outputs import TimeSeries, git_commit, write_run_json
from .scene import Scene


class Progress:
    """Prints simulated time, steps per second and ETA at most every few seconds."""

    def __init__(self, end_time: float, stream=sys.stderr, every_s: float = GUARDS.progress_every_s):
        self.end_time, self.stream, self.every_s = end_time, stream, every_s
        self.start = self.last = time.perf_counter()

    def update(self, t: float, step: int) -> None:
        now = time.perf_counter()
        if self.stream is None or now - self.last < self.every_s:
            return
        self.last = now
        rate = step / (now - self.start)
        eta = (self.end_time - t) / t * (now - self.start) if t > 0 else math.inf
        print(f"  t = {t:.4g} / {self.end_time:.4g} s ({100 * t / self.end_time:.0f} %), "
              f"{rate:.0f} steps/s, ETA {eta:.0f} s", file=self.stream, flush=True)


def make_runner(scene: Scene):
    """The runner of the part the scene names (imported only when named)."""
    if scene.coupling is not None:
        from .coupled import CoupledRunner

        return CoupledRunner(scene)
    if scene.fluid is not None:
        from .fluid.part import FluidRunner

        return FluidRunner(scene)
    from .structure.part import StructureRunner

    return StructureRunner(scene.structure, scene.probes)


def run_scene(scene: Scene, out_dir: str | Path, progress_stream=sys.stderr) -> dict:
    """Run a scene, write ``timeseries.csv`` and ``run.json`` into ``out_dir``; return run.json."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    info: dict = {"scene": scene.name, "scene_digest": scene.digest(), "parts": list(scene.parts),
                  "status": "running", "end_time": scene.end_time, "git_commit": git_commit()}
    runner = make_runner(scene)
    wall = {"compile": 0.0, runner.name: 0.0, "output": 0.0}
    series = TimeSeries()
    step, t = 0, 0.0
    loop_start = None
    try:
        wall["compile"] = runner.warm_up()
        runner.start()
        n_steps = int(round(scene.end_time / runner.dt))
        stride = max(1, int(round(scene.output_every / runner.dt)))
        snapshot_steps = {int(round(s / runner.dt)) for s in scene.snapshots}
        info.update(steps=n_steps, **runner.info(n_steps))
        runner.record(series, 0.0)
        if 0 in snapshot_steps:
            runner.snapshot(out, 0.0)
        progress = Progress(scene.end_time, progress_stream)
        loop_start = time.perf_counter()
        for step in range(1, n_steps + 1):
            t = step * runner.dt
            runner.advance(step, t)
            if step % stride == 0 or step == n_steps or runner.unsafe():
                runner.check(step, t)
                runner.record(series, t)
                progress.update(t, step)
            if step in snapshot_steps:
                runner.snapshot(out, t)
        info["status"] = "ok"
    except RunStopped as err:
        info.update(status="unstable", message=str(err), stopped_at_step=step, stopped_at_t=t)
        raise
    except Exception as err:  # keep what was written, say why, then re-raise
        info.update(status="error", message=f"{type(err).__name__}: {err}", stopped_at_step=step,
                    stopped_at_t=t)
        raise
    finally:
        if loop_start is not None:  # the loop's time and counters, also when a guard stopped it
            wall[runner.name] = time.perf_counter() - loop_start
            info.update(runner.info(n_steps))
        start = time.perf_counter()
        series.write(out / "timeseries.csv")
        wall["output"] = time.perf_counter() - start
        if hasattr(runner, "timings"):
            info["time_split_s"] = runner.timings()
        info["wall_time_s"] = wall
        write_run_json(out / "run.json", info)
    return info
