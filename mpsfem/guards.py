"""Stability guards shared by every part of a run: the exception, the thresholds and the
energy balance of a coupled run.

A guard that fires raises :class:`RunStopped` with one line naming the step, the time,
the cause and the worst particle or degree of freedom; the time loop then keeps what was
written and marks ``status`` in run.json.
"""

from dataclasses import dataclass

import numpy as np


class RunStopped(RuntimeError):
    """A stability guard fired; the message names step, time and cause."""


@dataclass(frozen=True)
class Guards:
    """Thresholds of the stability guards (one place for all of them).

    energy_growth: the structure's mechanical energy may exceed the work done on it by
    this relative margin before the run is stopped (in a coupled run, of the largest
    energy put in so far: a rolling tank's clamp takes back what it gives each half
    roll). For linear Newmark (average acceleration) the discrete energy balance is
    exact, so any visible excess means instability; the co-rotational form balances
    energy only approximately.
    coupling_energy: the mechanical energy of a coupled system in a tank at rest may rise
    above its initial value by this fraction of the fluid's initial potential energy
    (:class:`CouplingEnergy`).
    progress_every_s: the time loop prints progress at most this often.
    """

    energy_growth: float = 0.05
    energy_floor: float = 1e-12
    coupling_energy: float = 0.01
    progress_every_s: float = 3.0


GUARDS = Guards()


class CouplingEnergy:
    r"""The energy the coupling puts into a fluid-structure system whose walls are at rest.

    With no moving wall and no load on the beam but gravity, nothing outside the system
    does work on it, and viscosity, the collision model and the beam's damping only take
    energy out: the mechanical energy

    .. math:: E = \tfrac12\sum_i m\,|u_i|^2 - \sum_i m\,g\cdot x_i
              + \tfrac12\dot y^T M\dot y + U(y) - W\cdot y

    (fluid particles of mass :math:`m = \rho l_0^2` per unit depth; the beam's kinetic and
    strain energy and the potential of its nodal weight :math:`W`) cannot rise. A
    partitioned exchange that lags the fluid's reaction feeds energy in through the
    interface load (the added-mass instability, :mod:`mpsfem.coupled`); the guard stops the
    run when :math:`E(t) - E(0)` exceeds ``GUARDS.coupling_energy`` times the fluid's
    initial potential energy above its lowest particle, a margin above the particle
    method's own fluctuation of :math:`E` (tests/test_stability_guards.py). A tank that
    moves, or a load on the beam, does work on the system that is not added up: the
    guard is then off (``active`` false).
    """

    def __init__(self, fluid_solver, integrator, weight, rho: float, l0: float, gravity,
                 active: bool):
        self.solver, self.integrator, self.weight = fluid_solver, integrator, weight
        self.mass = rho * l0**2
        self.gravity = np.asarray(gravity, float)
        self.active = active
        q, f = fluid_solver.particles, fluid_solver.f
        height = -(q.x[f] * self.gravity[0] + q.y[f] * self.gravity[1])  # g * height
        self.scale = self.mass * float(np.sum(height - height.min())) if height.size else 0.0
        self.initial = self.energy()

    def energy(self) -> float:
        """The mechanical energy E of the class docstring (J per metre of depth)."""
        q, f = self.solver.particles, self.solver.f
        fluid = self.mass * float(0.5 * np.sum(q.u[f] ** 2 + q.v[f] ** 2)
                                  - np.sum(q.x[f] * self.gravity[0] + q.y[f] * self.gravity[1]))
        g = self.integrator
        return (fluid + g.kinetic_energy() + g.strain_energy()
                - float(np.dot(self.weight, g.y)))

    def check(self, step: int, t: float) -> None:
        if not self.active or self.scale <= 0.0:
            return
        gain = self.energy() - self.initial
        if gain > GUARDS.coupling_energy * self.scale:
            raise RunStopped(
                f"step {step}, t = {t:.6g} s: the coupled system gained {gain:.3g} J/m of "
                f"mechanical energy in a tank at rest, more than {GUARDS.coupling_energy:g} "
                f"of the fluid's potential energy {self.scale:.3g} J/m (energy put in by the "
                f"coupling: unstable)")
