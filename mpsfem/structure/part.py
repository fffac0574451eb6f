"""The structure as a part of a run: beam, integrator, loads, probes and guards.

:class:`StructureRunner` is what the time loop (:mod:`mpsfem.run`) drives for a scene's
``[structure]``; the coupling will drive the same beam and integrator.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from ..guards import GUARDS, RunStopped
from ..scene import HistorySpec, ProbeSpec, StructureSpec
from . import loads
from .beam import Beam, Section


def build_history(spec: HistorySpec):
    """The load-history callable named by a scene's history table."""
    if spec.kind == "ramp_constant":
        return loads.RampConstant(spec.t_ramp)
    if spec.kind == "ramp_ramp":
        return loads.RampRamp(spec.t_up, spec.t_down)
    if spec.kind == "table":
        return loads.Table(spec.times, spec.values)
    return loads.Constant()


@dataclass
class StructurePart:
    """A beam, its integrator and its loads written as F(t) = sum_k h_k(t) P_k."""

    beam: object
    integrator: object
    patterns: list[np.ndarray]
    histories: list[Callable[[float], float]]

    def force(self, t: float) -> np.ndarray:
        """External nodal force vector at time t."""
        force = np.zeros(self.beam.ndof)
        for pattern, history in zip(self.patterns, self.histories):
            force += history(t) * pattern
        return force


def build_structure(spec: StructureSpec) -> StructurePart:
    """Beam, integrator (linear or co-rotational Newmark) and load patterns of a scene; the
    stiffness takes the spec's modulus (E, or E / (1 - nu^2) in plane strain)."""
    beam = Beam(spec.root, spec.tip, spec.elements,
                Section(spec.modulus, spec.rho, spec.A, spec.I),
                root_support=spec.root_support, tip_support=spec.tip_support)
    patterns, histories = [], []
    for load in spec.loads:
        if load.kind == "distributed":
            unit = loads.DistributedLoad(load.magnitude, loads.Constant(), direction=load.direction)
        else:
            unit = loads.PointLoad(load.node, load.magnitude, loads.Constant(),
                                   direction=load.direction, moment=load.kind == "moment")
        patterns.append(unit.vector(beam, 0.0))
        histories.append(build_history(load.history))
    return StructurePart(beam, make_integrator(spec, beam), patterns, histories)


def make_integrator(spec: StructureSpec, beam):
    """The Newmark integrator of the scene's formulation."""
    if spec.formulation == "corotational":
        from .corotational import CorotationalNewmark

        return CorotationalNewmark(beam, spec.dt, a1=spec.a1, a2=spec.a2, tol=spec.tol,
                                   max_iter=spec.max_iter)
    from .newmark import LinearNewmark

    return LinearNewmark(beam, spec.dt, a1=spec.a1, a2=spec.a2)


def beam_probe(beam, integrator, node: int, component: str) -> float:
    """Displacement of a node: global x, y, rotation, or along / across the beam's axis."""
    return displacement_component(beam, *integrator.y[3 * node: 3 * node + 3], component)


def displacement_component(beam, ux, uy, theta, component: str) -> float:
    """The ``component`` of a nodal displacement (ux, uy, theta): x, y, the rotation, or
    along (``axial``) / across the beam's reference axis."""
    if component == "x":
        return ux
    if component == "y":
        return uy
    if component == "theta":
        return theta
    axis = beam.direction if component == "axial" else beam.normal
    return ux * axis[0] + uy * axis[1]


class LoadWork:
    r"""The energy put into a beam from outside it since the start,

    .. math:: W = \sum_n \tfrac12 (P_n + P_{n+1})\cdot(y_{n+1} - y_n),

    the work of the external force :math:`P` of each step, summed with the trapezoid that
    makes the average-acceleration rule's energy balance
    :math:`E_{n+1} - E_n = \tfrac12 (P_n + P_{n+1})\cdot(y_{n+1} - y_n) -` (damping)
    exact on a linear beam, :math:`E` its kinetic and strain energy.

    Two forms. With ``from_state`` false (a structure-only run: supports at rest, the
    inertia fixed) :math:`P` is the applied force given to :meth:`add`. With it true (a
    coupled run) :math:`P` is read from the states at both ends of the step
    (:meth:`~mpsfem.structure.newmark.NewmarkIntegrator.balance_force`), the supports'
    reaction included (a clamp following a rolling tank does work), both under the inertia
    the step was taken with, and :math:`E` is that of the step's inertia, the added-mass
    estimate included (``inertial_energy``); the energy a change of the estimate between
    steps gives the state, :math:`\tfrac12\dot y_n^T(\hat M_a' - \hat M_a)\dot y_n`, is
    added in, so the balance stays exact while the estimate moves (a wave wetting a dry
    tip: a jump from zero)."""

    def __init__(self, integrator, force=None, from_state: bool = False):
        self.integrator, self.from_state = integrator, from_state
        self.total = 0.0
        g = integrator
        self.state = (g.y.copy(), g.v.copy(), g.a.copy())
        self.load = None if from_state else np.asarray(force, dtype=np.float64).copy()
        self.initial = self.energy()
        self.end_energy = self.initial  # the energy at the last step's end, its inertia
        self.peak = self.initial  # the largest allowed energy so far

    def energy(self) -> float:
        """The beam's energy now, in the form the balance is kept in."""
        g = self.integrator
        if self.from_state:
            return g.inertial_energy(g.y, g.v)
        return g.kinetic_energy() + g.strain_energy()

    def add(self, force=None) -> None:
        """The step just taken (under ``force`` at its end, without ``from_state``)."""
        g = self.integrator
        y0, v0, a0 = self.state
        if self.from_state:
            self.total += g.inertial_energy(y0, v0) - self.end_energy
            start, end = g.balance_force(y0, v0, a0), g.balance_force(g.y, g.v, g.a)
        else:
            start, end = self.load, np.asarray(force, dtype=np.float64).copy()
            self.load = end
        self.total += 0.5 * float(np.dot(start + end, g.y - y0))
        self.state = (g.y.copy(), g.v.copy(), g.a.copy())
        self.end_energy = self.energy()
        self.peak = max(self.peak, self.allowed)

    @property
    def allowed(self) -> float:
        """The most energy the beam can hold: its initial energy plus what was put in."""
        return self.initial + self.total


def check_structure(integrator, step: int, t: float, work: float, energy=None,
                    scale=None) -> None:
    """NaN/inf and energy-growth guards of a beam's ``integrator`` (``work``: its initial
    energy plus the work done on it, :attr:`LoadWork.allowed`): its ``energy`` (kinetic
    and strain if not given, :meth:`LoadWork.energy`) may exceed that by GUARDS.energy_growth
    of ``scale`` (``work`` if not given; :attr:`LoadWork.peak` for a beam that gives
    energy back)."""
    y = integrator.y
    if not np.all(np.isfinite(y)):
        worst = int(np.flatnonzero(~np.isfinite(y))[0])
        raise RunStopped(f"step {step}, t = {t:.6g} s: non-finite structure displacement "
                         f"at dof {worst} (node {worst // 3})")
    if energy is None:
        energy = integrator.kinetic_energy() + integrator.strain_energy()
    scale = max(work, 0.0) if scale is None else scale
    limit = (max(work, 0.0) + GUARDS.energy_growth * scale
             + GUARDS.energy_floor * max(1.0, abs(work)))
    if energy > limit:
        raise RunStopped(f"step {step}, t = {t:.6g} s: structure energy {energy:.6g} exceeds "
                         f"the work done on it {work:.6g} (energy growth: unstable)")


class StructureRunner:
    """A structure-only run: loads from the scene, one Newmark step per time step.

    The work of the external loads (:class:`LoadWork`; the supports are at rest) is kept
    for the energy guard and the ``beam_energy`` probe.
    """

    name = "structure"

    def __init__(self, spec: StructureSpec, probes: tuple[ProbeSpec, ...]):
        self.spec, self.probes = spec, probes
        self.dt = spec.dt
        self.part: StructurePart | None = None
        self.work: LoadWork | None = None
        self.newton = 0

    def warm_up(self) -> float:
        """Compile (or load from numba's cache) the kernels on a 2-element beam; seconds."""
        start = time.perf_counter()
        small = build_structure(replace(self.spec, elements=2, loads=()))
        small.integrator.initialise(np.zeros(small.beam.ndof))
        for _ in range(2):
            small.integrator.step(np.zeros(small.beam.ndof))
        return time.perf_counter() - start

    def start(self) -> None:
        self.part = build_structure(self.spec)
        force = self.part.force(0.0)
        self.part.integrator.initialise(force)
        self.work = LoadWork(self.part.integrator, force)

    def advance(self, step: int, t: float) -> None:
        integrator = self.part.integrator
        force = self.part.force(t)
        integrator.step(force)
        self.work.add(force)
        self.newton += getattr(integrator, "last_iterations", 0)

    def unsafe(self) -> bool:
        """Cheap test every step: a non-finite displacement makes the work non-finite."""
        return not math.isfinite(self.work.total)

    def check(self, step: int, t: float) -> None:
        check_structure(self.part.integrator, step, t, self.work.allowed)

    def record(self, series, t: float) -> None:
        beam, integrator = self.part.beam, self.part.integrator
        for probe in self.probes:
            if probe.kind == "beam_displacement":
                series.add(t, probe.name, beam_probe(beam, integrator,
                                                     beam.node_index(probe.node),
                                                     probe.component))
            elif probe.kind == "beam_energy":
                series.add(t, f"{probe.name}_kinetic", integrator.kinetic_energy())
                series.add(t, f"{probe.name}_strain", integrator.strain_energy())
                series.add(t, f"{probe.name}_work", self.work.total)

    def info(self, steps: int) -> dict:
        out = {"structure_dof": self.part.beam.ndof, "structure_elements": self.spec.elements,
               "structure_dt": self.spec.dt, "formulation": self.spec.formulation}
        if self.spec.formulation == "corotational":
            out["newton_iterations_per_step"] = self.newton / max(steps, 1)
        return out
