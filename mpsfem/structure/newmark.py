r"""Newmark time integration of the beam equation, Eqs. (2)-(8) of the seed paper.

.. math::
    M\ddot y + C\dot y + K y = F(t), \qquad C = \alpha_1 M + \alpha_2 K \quad (2), (3)

advanced by the Newmark scheme (Newmark 1959) in the effective-stiffness form of Bathe,
*Finite Element Procedures*, Prentice Hall 1996, Table 9.3 (linear) and sec. 9.5
(nonlinear, with Newton iterations; used by :mod:`mpsfem.structure.corotational`).
The paper's defaults :math:`\beta = 1/4, \gamma = 1/2` give the average-acceleration
(trapezoidal) rule: unconditionally stable, second order, no numerical damping.

Rayleigh coefficients are called ``a1, a2`` in the public API (the paper's
:math:`\alpha_1, \alpha_2`) and ``alpha1, alpha2`` inside; the Newmark constants are
:math:`a_0 .. a_7` of Eq. (6-d).

All numerical thresholds of the structure solver live in this module:
:data:`PIVOT_TOL`, :data:`NEWTON_TOL`, :data:`NEWTON_MAX_ITER`, :data:`ROUNDOFF_FACTOR`
and :func:`reference_force`.
"""

from dataclasses import dataclass, field

import numpy as np
from numba import njit

from ..checks import positive
from . import banded
from .beam import HALF_BANDWIDTH

PIVOT_TOL = 1e-12
"""An LDL^T pivot with :math:`D_{jj} \\le` PIVOT_TOL :math:`|A_{jj}|` (positive definite
matrices: effective stiffness, mass) or :math:`|D_{jj}| \\le` PIVOT_TOL :math:`|A_{jj}|`
(Newton tangents) is taken as singular."""

NEWTON_TOL = 1e-10
"""Default relative tolerance of the co-rotational Newton iterations."""

NEWTON_MAX_ITER = 30
"""Default cap on the Newton iterations of one co-rotational step or load increment."""

ROUNDOFF_FACTOR = 1.0
"""Newton also stops when the residual is below ROUNDOFF_FACTOR times its worst-case
round-off bound (:func:`mpsfem.structure.corotational.newton`): below that bound the
computed residual may be noise. 1: the bound itself, which is about ten times the noise
observed on inclined 100-element beams, where the noise alone exceeds tol * EI / L^2 for
tol = 1e-10."""


def reference_force(beam) -> float:
    r"""Force scale :math:`EI/L^2` that floors the Newton convergence test.

    It is the tip load that bends a cantilever of length :math:`L` by an angle of order one;
    it keeps the relative test meaningful when both the load and the internal force vanish
    (a beam at rest, or one moved rigidly).
    """
    return beam.section.EI / beam.length**2


class ConvergenceError(RuntimeError):
    """Newton iterations did not reach the tolerance within the iteration cap."""


@dataclass(frozen=True)
class NewmarkConstants:
    r"""Integration constants of Eq. (6-d) (Bathe 1996, Table 9.3).

    .. math::
        a_0 = \frac{1}{\beta\Delta t^2},\ a_1 = \frac{\gamma}{\beta\Delta t},\
        a_2 = \frac{1}{\beta\Delta t},\ a_3 = \frac{1}{2\beta} - 1,\
        a_4 = \frac{\gamma}{\beta} - 1,\ a_5 = \frac{\Delta t}{2}\Big(\frac{\gamma}{\beta}
        - 2\Big),\ a_6 = \Delta t(1 - \gamma),\ a_7 = \gamma\Delta t

    ``dt`` must be positive and finite, ``0 < beta < 1`` and ``0 < gamma < 1`` (the ranges
    of Eqs. (4), (5)).
    """

    dt: float
    beta: float = 0.25
    gamma: float = 0.5
    a0: float = field(init=False)
    a1: float = field(init=False)
    a2: float = field(init=False)
    a3: float = field(init=False)
    a4: float = field(init=False)
    a5: float = field(init=False)
    a6: float = field(init=False)
    a7: float = field(init=False)

    def __post_init__(self):
        positive("Newmark dt", self.dt)
        for name in ("beta", "gamma"):
            value = getattr(self, name)
            if not 0.0 < value < 1.0:
                raise ValueError(f"Newmark {name} must lie in (0, 1), got {value!r}")
        dt, beta, gamma = float(self.dt), float(self.beta), float(self.gamma)
        object.__setattr__(self, "dt", dt)
        object.__setattr__(self, "beta", beta)
        object.__setattr__(self, "gamma", gamma)
        values = {
            "a0": 1.0 / (beta * dt**2),
            "a1": gamma / (beta * dt),
            "a2": 1.0 / (beta * dt),
            "a3": 1.0 / (2.0 * beta) - 1.0,
            "a4": gamma / beta - 1.0,
            "a5": dt / 2.0 * (gamma / beta - 2.0),
            "a6": dt * (1.0 - gamma),
            "a7": gamma * dt,
        }
        for name, value in values.items():
            object.__setattr__(self, name, value)

    def array(self) -> np.ndarray:
        """``[a0, ..., a7]`` as a float64 array (the form the kernels take)."""
        return np.array([self.a0, self.a1, self.a2, self.a3, self.a4, self.a5, self.a6,
                         self.a7])


def rayleigh_damping(mass, stiffness, alpha1, alpha2):
    r"""Rayleigh damping, Eq. (3): :math:`C = \alpha_1 M + \alpha_2 K` (any storage)."""
    return alpha1 * mass + alpha2 * stiffness


def effective_stiffness(stiffness, mass, damping, constants):
    r"""Effective stiffness, Eq. (6-b): :math:`\bar K = K + a_0 M + a_1 C` (any storage)."""
    return stiffness + constants.a0 * mass + constants.a1 * damping


@njit(cache=True)
def effective_force(force, mass, damping, y, v, a, c, y_weight, p, q, out):
    r"""Effective force, Eq. (6-c), into ``out`` (bands ``mass``, ``damping``; ``c`` = a0..a7).

    .. math::
        \bar F_{t+\Delta t} = F_{t+\Delta t} + M(a_0 y_t + a_2\dot y_t + a_3\ddot y_t)
        + C(a_1 y_t + a_4\dot y_t + a_5\ddot y_t)

    The paper prints :math:`F_t` as the first term; the Newmark equations (4), (5) with
    Eq. (2) written at :math:`t + \Delta t` give :math:`F_{t+\Delta t}`, as in Bathe 1996,
    Table 9.3, which is what is used here. With ``y_weight = 0`` the :math:`y_t` terms are
    dropped: that is the incremental form
    :math:`\hat F = \bar F - (a_0 M + a_1 C) y_t` (Bathe 1996, sec. 9.5), used by Newton.
    ``p`` and ``q`` are work arrays.
    """
    for i in range(y.shape[0]):
        p[i] = y_weight * c[0] * y[i] + c[2] * v[i] + c[3] * a[i]
        q[i] = y_weight * c[1] * y[i] + c[4] * v[i] + c[5] * a[i]
        out[i] = force[i]
    banded.matvec_add(mass, p, out)
    banded.matvec_add(damping, q, out)


@njit(cache=True)
def acceleration_update(c, y_new, y, v, a):
    r"""Eq. (7): :math:`\ddot y_{t+\Delta t} = a_0(y_{t+\Delta t} - y_t) - a_2\dot y_t
    - a_3\ddot y_t`."""
    return c[0] * (y_new - y) - c[2] * v - c[3] * a


@njit(cache=True)
def velocity_update(c, v, a, a_new):
    r"""Eq. (8): :math:`\dot y_{t+\Delta t} = \dot y_t + a_6\ddot y_t + a_7\ddot y_{t+\Delta t}`."""
    return v + c[6] * a + c[7] * a_new


@njit(cache=True)
def update_kinematics(c, y_new, y, v, a):
    """Advance ``y, v, a`` in place to ``y_new`` with Eqs. (7), (8)."""
    for i in range(y.shape[0]):
        a_new = acceleration_update(c, y_new[i], y[i], v[i], a[i])
        v[i] = velocity_update(c, v[i], a[i], a_new)
        a[i] = a_new
        y[i] = y_new[i]


@njit(cache=True)
def prescribe(matrix, constrained, target, rhs):
    r"""Impose :math:`y_c` = ``target[c]`` on the constrained dofs of :math:`A y = r`.

    The known columns move to the right-hand side, :math:`r_i \leftarrow r_i - A_{ic} y_c`,
    and the constrained rows become :math:`y_c = \mathrm{target}_c`; with the rows and
    columns of :math:`A` zeroed and a unit diagonal (:func:`banded.constrain`) the system
    stays symmetric and banded. ``matrix`` is :math:`A` before :func:`banded.constrain`.
    """
    n = rhs.shape[0]
    b = matrix.shape[0] - 1
    for k in range(constrained.shape[0]):
        j = constrained[k]
        for i in range(max(0, j - b), min(n, j + b + 1)):
            if i != j:
                rhs[i] -= banded.entry(matrix, i, j) * target[j]
    for k in range(constrained.shape[0]):
        rhs[constrained[k]] = target[constrained[k]]


@njit(cache=True)
def _linear_step(mass, damping, keff, factors, constrained, force, target, c, y, v, a, work):
    """One linear Newmark step: Eqs. (6-c), (6-a) (factors of Eq. 6-b), (7), (8)."""
    rhs = work[0]
    effective_force(force, mass, damping, y, v, a, c, 1.0, work[1], work[2], rhs)
    prescribe(keff, constrained, target, rhs)
    banded.ldlt_solve(factors, rhs)
    update_kinematics(c, rhs, y, v, a)


def dof_vector(beam, x, name) -> np.ndarray:
    """``x`` as a float64 array of shape (ndof,); ValueError naming ``name`` otherwise."""
    x = np.asarray(x, dtype=np.float64)
    if x.shape != (beam.ndof,):
        raise ValueError(f"{name} must have shape ({beam.ndof},), got {x.shape}")
    return x


def assembled_band(beam, element_matrix):
    """Lower-band storage of the global matrix of one element matrix repeated on the beam."""
    out = np.zeros((HALF_BANDWIDTH + 1, beam.ndof))
    banded.assemble(np.repeat(element_matrix[None], beam.n_elements, axis=0), out)
    return out


class NewmarkIntegrator:
    """State and operations shared by the linear and co-rotational integrators.

    Attributes ``y, v, a`` (ndof arrays, global axes) start at rest; set them and call
    :meth:`initialise` to start from another state. ``t`` counts ``dt`` per step.
    Subclasses give :meth:`step`, :meth:`strain_energy` and :meth:`internal_force`, and
    may replace :meth:`damping_force`.
    """

    def __init__(self, beam, dt, a1=0.0, a2=0.0):
        for name, value in (("a1", a1), ("a2", a2)):
            if not (np.isfinite(value) and value >= 0.0):
                raise ValueError(f"Rayleigh coefficient {name} must be finite and >= 0, "
                                 f"got {value!r}")
        self.beam = beam
        self.constants = NewmarkConstants(dt)
        self.dt = self.constants.dt
        self.alpha1, self.alpha2 = float(a1), float(a2)
        self._c = self.constants.array()
        self._constrained = beam.constrained
        self._mass = assembled_band(beam, beam.element_mass())
        self._stiffness0 = assembled_band(beam, beam.element_stiffness())
        self._damping = rayleigh_damping(self._mass, self._stiffness0, self.alpha1,
                                         self.alpha2)
        self._inertia = self._mass
        self.y = np.zeros(beam.ndof)
        self.v = np.zeros(beam.ndof)
        self.a = np.zeros(beam.ndof)
        self._steps = 0

    def set_added_mass(self, band) -> None:
        r"""Inertia :math:`(M + M_a)\ddot y` in the steps that follow, :math:`M_a` given as a
        lower band (the storage of :mod:`mpsfem.structure.banded`; zeros: none). The
        Rayleigh damping :math:`C = a_1 M + a_2 K` and the kinetic energy keep the
        structure's own :math:`M`."""
        band = np.asarray(band, dtype=np.float64)
        if band.shape != self._mass.shape:
            raise ValueError(f"added mass band must have shape {self._mass.shape}, "
                             f"got {band.shape}")
        self._inertia = self._mass + band
        self._refactor()

    def _refactor(self) -> None:
        """Rebuild what depends on the inertia matrix (each subclass its own)."""
        raise NotImplementedError

    @property
    def t(self) -> float:
        """Time reached: number of steps taken times dt."""
        return self._steps * self.dt

    def _step_arguments(self, F_next, y_prescribed):
        """Checked force and the constrained-dof target (the current y when not given)."""
        force = dof_vector(self.beam, F_next, "F_next")
        if y_prescribed is None:
            return force, self.y
        return force, dof_vector(self.beam, y_prescribed, "y_prescribed")

    def initialise(self, F0):
        r"""Initial acceleration from Eq. (2) at the current state, on the free dofs.

        .. math:: M_{ff}\ddot y_f = F_{0,f} - f_d(y, \dot y)_f - f_{int}(y)_f
            - M_{fc}\ddot y_c

        (:math:`f_d = C\dot y`, :math:`f_{int} = K y` for the linear beam; :math:`M` with the
        added mass of :meth:`set_added_mass`, if one is set); the constrained accelerations
        are kept.
        """
        rhs = (dof_vector(self.beam, F0, "F0") - self.internal_force(self.y)
               - self.damping_force(self.y, self.v))
        a_constrained = np.zeros(self.beam.ndof)
        a_constrained[self._constrained] = self.a[self._constrained]
        prescribe(self._inertia, self._constrained, a_constrained, rhs)
        mass = self._inertia.copy()
        banded.constrain(mass, self._constrained)
        banded.ldlt_solve(banded.factor(mass, PIVOT_TOL, "mass matrix"), rhs)
        self.a[:] = rhs

    def damping_force(self, y, v) -> np.ndarray:
        """Damping force :math:`C v` of Eq. (3) (``y`` unused: :math:`C` is constant)."""
        out = np.zeros(self.beam.ndof)
        banded.matvec_add(self._damping, np.asarray(v, dtype=np.float64), out)
        return out

    def kinetic_energy(self) -> float:
        r""":math:`T = \tfrac12 \dot y^T M \dot y`."""
        return 0.5 * banded.quadratic_form(self._mass, self.v)

    def balance_force(self, y, v, a) -> np.ndarray:
        r"""The external force the state ``(y, v, a)`` is in balance with under the current
        inertia, Eq. (2) read from left to right,

        .. math:: P = (M + M_a)\ddot y + C\dot y + f_{int}(y):

        at a state a step reached, the applied force on the free dofs (where the step
        solved Eq. 2) and the applied force plus the supports' reaction on the constrained
        ones."""
        out = self.internal_force(y) + self.damping_force(y, v)
        banded.matvec_add(self._inertia, np.asarray(a, dtype=np.float64), out)
        return out

    def inertial_energy(self, y, v) -> float:
        r""":math:`\tfrac12\dot y^T (M + M_a)\dot y + U(y)` with the current inertia (of the
        structure alone when no added mass is set)."""
        return (0.5 * banded.quadratic_form(self._inertia, np.asarray(v, dtype=np.float64))
                + self.strain_energy_at(y))


class LinearNewmark(NewmarkIntegrator):
    r"""Linear Euler-Bernoulli beam advanced by Newmark, Eqs. (6)-(8) of the seed paper.

    :math:`\bar K` of Eq. (6-b) is constant: it is assembled, constrained and factored
    (banded LDL^T) once. Each :meth:`step` is one numba call.

    Parameters
    ----------
    beam : Beam
    dt : float
    a1, a2 : float
        Rayleigh coefficients of Eq. (3), :math:`C = a_1 M + a_2 K`.
    """

    def __init__(self, beam, dt, a1=0.0, a2=0.0):
        super().__init__(beam, dt, a1, a2)
        self._refactor()
        self._work = np.zeros((3, beam.ndof))

    def _refactor(self) -> None:
        """Effective stiffness of Eq. (6-b) on the inertia matrix, constrained and factored."""
        self._keff = effective_stiffness(self._stiffness0, self._inertia, self._damping,
                                         self.constants)
        constrained = self._keff.copy()
        banded.constrain(constrained, self._constrained)
        self._factors = banded.factor(constrained, PIVOT_TOL,
                                      "effective stiffness K + a0 M + a1 C")

    def step(self, F_next, y_prescribed=None):
        """Advance from t to t + dt under the external nodal force ``F_next`` at t + dt.

        ``y_prescribed`` (ndof array, optional): its constrained entries are the
        displacements of the constrained dofs at t + dt (prescribed support motion); their
        velocity and acceleration follow from Eqs. (7), (8). Without it the constrained
        dofs keep their current displacement.

        A support motion must start from a consistent state: if it does not start at rest,
        set ``v`` (and ``a``) of the beam to the motion's rigid velocity (acceleration) at
        the start, then call :meth:`initialise`. Otherwise the velocity jump makes the
        constrained accelerations of Eq. (7) alternate in sign with a linearly growing
        amplitude (the average-acceleration rule has no numerical damping), and they drive
        the free dofs through the mass coupling.
        """
        force, target = self._step_arguments(F_next, y_prescribed)
        _linear_step(self._inertia, self._damping, self._keff, self._factors, self._constrained,
                     force, target, self._c, self.y, self.v, self.a, self._work)
        self._steps += 1

    def internal_force(self, y) -> np.ndarray:
        """:math:`K y`."""
        out = np.zeros(self.beam.ndof)
        banded.matvec_add(self._stiffness0, y, out)
        return out

    def strain_energy(self) -> float:
        r""":math:`U = \tfrac12 y^T K y`."""
        return self.strain_energy_at(self.y)

    def strain_energy_at(self, y) -> float:
        r""":math:`U = \tfrac12 y^T K y` at ``y``."""
        return 0.5 * banded.quadratic_form(self._stiffness0, np.asarray(y, dtype=np.float64))
