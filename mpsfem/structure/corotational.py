r"""Co-rotational 2D Euler-Bernoulli beam: large displacements and rotations, small strains.

Formulation: Crisfield, *Non-linear Finite Element Analysis of Solids and Structures*,
vol. 1, Wiley 1991, ch. 7 (the co-rotational two-node 2D beam). Each element
carries a frame that follows its chord; in that frame the deformation is small and the
linear Euler-Bernoulli element applies:

* chord :math:`x_{21} = X_2 + u_2 - X_1 - u_1`, length :math:`l = |x_{21}|`, angle
  :math:`\beta = \operatorname{atan2}(x_{21,y}, x_{21,x})`, with :math:`l_0, \beta_0` of
  the reference configuration;
* local deformations :math:`\bar u = l - l_0`,
  :math:`\bar\theta_k = \operatorname{wrap}(\theta_k + \beta_0 - \beta)`, ``wrap`` =
  atan2 of sine and cosine (:func:`local_rotation`), so that nodal rotations of any size
  (a beam rolled into a full circle has :math:`\theta = 2\pi` at its tip) give the
  small local rotation;
* local forces :math:`f_l = (N, M_1, M_2) = K_l (\bar u, \bar\theta_1, \bar\theta_2)`,
  :math:`K_l = \mathrm{diag}(EA/l_0, \tfrac{EI}{l_0}[[4, 2], [2, 4]])`;
* internal force :math:`f = B^T f_l` and tangent
  :math:`K_T = B^T K_l B + z z^T N / l + (r z^T + z r^T)(M_1 + M_2)/l^2`, with
  :math:`r = (-c, -s, 0, c, s, 0)`, :math:`z = (s, -c, 0, -s, c, 0)`,
  :math:`B = [r^T;\ e_3^T - z^T/l;\ e_6^T - z^T/l]`, :math:`(c, s) = x_{21}/l`
  (Crisfield 1991, ch. 7).

Mass: the constant consistent mass of the reference configuration in global axes
(:func:`mpsfem.structure.beam.local_mass`), i.e. the inertia of the linear element. This
is an approximation for large rotations (Crisfield, vol. 2, Wiley 1997, on non-linear
dynamics); Le, Battini & Hjiaj, Comput. Mech. 48 (2011) 153-161, find that a constant
mass matrix of this kind gives accurate dynamics of co-rotational 2D beams.

Damping: Rayleigh's two parts, the stiffness-proportional one made objective,

.. math::
    f_d(y, \dot y) = \alpha_1 M\dot y + C_K(y)\,\dot y, \qquad
    C_K(y) = \alpha_2 \sum_e B_e^T K_l B_e,

so that :math:`C_K\dot y = \alpha_2\sum_e B_e^T K_l \dot d_{l,e}` damps the rates of the
local deformations, :math:`\dot d_l = (\dot{\bar u}, \dot{\bar\theta}_1,
\dot{\bar\theta}_2) = B\dot y_e`, with the same :math:`B` that gives :math:`f = B^T f_l`:
it is the material part of the current tangent times the velocity. A damping force must
vanish for a rigid motion and is therefore formed from deformation rates (García-Vallejo,
Valverde & Domínguez, Nonlinear Dyn. 42 (2005) 347-369, for the absolute nodal coordinate
formulation; here the co-rotational frame gives them). Near the reference configuration
:math:`C_K = \alpha_2 K_0`, Eq. (3); a rigid motion of any size has :math:`\dot d_l = 0`
and no stiffness-proportional damping force, where :math:`\alpha_2 K_0 \dot y` of the
reference stiffness would damp the part of a rotated or bent beam's velocity that lies
along the reference axis with :math:`EA/l_0` (the kind of "spurious" damping force that
Chopra & McKenna, Earthquake Eng. Struct. Dyn. 45 (2016) 193-211, find in the Rayleigh
damping of non-linear structures). Only the material part, which is positive
semi-definite: the geometric part of the full tangent is indefinite and could damp
negatively (negative damping is Chopra & McKenna's objection to Rayleigh damping with the
tangent stiffness). The mass-proportional part :math:`\alpha_1 M\dot y` stays as in
Eq. (3): it damps rigid motion too (translations and rotations alike, against the fixed
frame), by the design of Rayleigh damping.

Time stepping: Newmark (Bathe 1996, sec. 9.5) with Newton iterations on the increment
:math:`\Delta = y_{t+\Delta t} - y_t`. With Eqs. (7), (8) for the acceleration
:math:`\ddot y(\Delta)` and the velocity :math:`\dot y(\Delta)`, the residual
:math:`R = M\ddot y + \alpha_1 M\dot y + C_K(y)\dot y + f_{int}(y) - F_{t+\Delta t}` is

.. math:: R(\Delta) = f_{int}(y_t + \Delta) + D\Delta + C_K(y_t + \Delta)\,\dot y(\Delta)
    - \hat F, \qquad D = a_0 M + a_1\alpha_1 M,

with :math:`\hat F` the incremental effective force of the mass-proportional part
(:func:`newmark.effective_force` with ``y_weight = 0`` and :math:`C = \alpha_1 M`).
Jacobian :math:`K_T + D + a_1 C_K`, since :math:`\partial\dot y/\partial\Delta = a_1`;
the derivative of :math:`C_K(y)` with :math:`y`, times :math:`\dot y`, is left out
(quasi-Newton; it is :math:`O(|\dot y|\Delta t/l)` against :math:`a_1 C_K`, the rotation
of an element in a step, and the iterations converge linearly at that rate: two or three
per step on the benchmark cantilever, where full Newton took one or two). Converged when
:math:`\|R_f\| \le \mathrm{tol}\,\max(\|F_f\|, \|f_{int,f}\|, EI/L^2)` over the free dofs
(:func:`newmark.reference_force`), or when :math:`\|R_f\|` is below its own worst-case
round-off bound (:func:`newton`), so that a tolerance finer than double precision allows
(stiff, inclined or far-moved beams under small loads) does not fail spuriously.
A :func:`static_solve` (load stepping + Newton, no inertia, no damping) is provided for
static large-deflection problems.
"""

import math

import numpy as np
from numba import njit, vectorize

from . import banded
from .beam import HALF_BANDWIDTH, is_integer
from .newmark import (NEWTON_MAX_ITER, NEWTON_TOL, PIVOT_TOL, ROUNDOFF_FACTOR,
                      ConvergenceError, NewmarkIntegrator, acceleration_update, dof_vector,
                      effective_force, effective_stiffness, rayleigh_damping,
                      reference_force, update_kinematics, velocity_update)


@njit(cache=True)
def local_rotation(theta, beta0, c, s):
    r"""Local rotation :math:`\bar\theta = \operatorname{wrap}(\theta + \beta_0 - \beta)`
    (Crisfield 1991, ch. 7), wrapped to :math:`(-\pi, \pi]` as atan2 of its sine and
    cosine,

    .. math::
        \bar\theta = \operatorname{atan2}(\sin\varphi\,c - \cos\varphi\,s,\
        \cos\varphi\,c + \sin\varphi\,s), \qquad \varphi = \theta + \beta_0,

    with :math:`(c, s) = (\cos\beta, \sin\beta)` the current chord direction, so that
    nodal rotations of any size (a full circle) give the small local rotation.
    """
    phi = theta + beta0
    sin_phi, cos_phi = math.sin(phi), math.cos(phi)
    return math.atan2(sin_phi * c - cos_phi * s, cos_phi * c + sin_phi * s)


@vectorize(["float64(float64, float64, float64, float64)"], cache=True)
def local_rotations(theta, beta0, c, s):
    """:func:`local_rotation` element by element over arrays (a numpy ufunc)."""
    return local_rotation(theta, beta0, c, s)


@njit(cache=True)
def local_forces(u, theta1, theta2, l0, EA, EI):
    r""":math:`N = \frac{EA}{l_0}\bar u`, :math:`M_1 = \frac{EI}{l_0}(4\bar\theta_1
    + 2\bar\theta_2)`, :math:`M_2 = \frac{EI}{l_0}(2\bar\theta_1 + 4\bar\theta_2)`."""
    return (EA / l0 * u, EI / l0 * (4.0 * theta1 + 2.0 * theta2),
            EI / l0 * (2.0 * theta1 + 4.0 * theta2))


@njit(cache=True)
def element_state(props, y, e):
    r"""Chord ``(l, c, s)``, local deformations :math:`(\bar u = l - l_0, \bar\theta_1,
    \bar\theta_2)` and local forces :math:`(N, M_1, M_2)` of element ``e``.

    ``props = (X21, Y21, l0, beta0, EA, EI, alpha2)`` with :math:`(X_{21}, Y_{21})` the
    reference chord of every element and :math:`\alpha_2` the stiffness-proportional
    damping coefficient. The current chord is formed as
    :math:`X_{21} + (u_2 - u_1)`, so that its round-off is that of the displacements and
    not that of the (larger) nodal coordinates.
    """
    chord_x, chord_y, l0, beta0, EA, EI, _ = props
    d = 3 * e
    dx = chord_x + (y[d + 3] - y[d])
    dy = chord_y + (y[d + 4] - y[d + 1])
    l = math.hypot(dx, dy)
    c, s = dx / l, dy / l
    u = l - l0
    t1 = local_rotation(y[d + 2], beta0, c, s)
    t2 = local_rotation(y[d + 5], beta0, c, s)
    n, m1, m2 = local_forces(u, t1, t2, l0, EA, EI)
    return l, c, s, u, t1, t2, n, m1, m2


@njit(cache=True)
def element_forces_tangents(props, y, fe, ke, ce):
    r"""Internal force :math:`f_e = B^T f_l`, tangent :math:`K_{T,e}` and damping
    :math:`C_{K,e} = \alpha_2 B^T K_l B` of every element.

    .. math::
        K_{T,e} = B^T K_l B + \frac{N}{l} z z^T + \frac{M_1 + M_2}{l^2}(r z^T + z r^T),
        \qquad B = [r^T;\ b_1^T;\ b_2^T],\ b_1 = e_3 - z/l,\ b_2 = e_6 - z/l

    (Crisfield 1991, ch. 7), with
    :math:`B^T K_l B = \frac{EA}{l_0} r r^T + \frac{EI}{l_0}(4 b_1 b_1^T + 2 b_1 b_2^T
    + 2 b_2 b_1^T + 4 b_2 b_2^T)`, the material part of which :math:`C_{K,e}` is
    :math:`\alpha_2` times (module docstring). ``fe`` is ``(n_elements, 6)``, ``ke`` and
    ``ce`` ``(n_elements, 6, 6)``, all global axes.
    """
    l0, EA, EI, alpha2 = props[2], props[4], props[5], props[6]
    b1 = np.zeros(6)
    b2 = np.zeros(6)
    z = np.zeros(6)
    r = np.zeros(6)
    kb1 = np.zeros(6)
    kb2 = np.zeros(6)
    axial, bending = EA / l0, EI / l0
    for e in range(fe.shape[0]):
        l, c, s, _, _, _, n, m1, m2 = element_state(props, y, e)
        r[0], r[1], r[3], r[4] = -c, -s, c, s
        z[0], z[1], z[3], z[4] = s, -c, -s, c
        for k in range(6):
            b1[k] = -z[k] / l
            b2[k] = -z[k] / l
        b1[2] += 1.0
        b2[5] += 1.0
        for k in range(6):  # rows 2, 3 of K_l B
            kb1[k] = bending * (4.0 * b1[k] + 2.0 * b2[k])
            kb2[k] = bending * (2.0 * b1[k] + 4.0 * b2[k])
        geometric_n, geometric_m = n / l, (m1 + m2) / l**2
        for j in range(6):
            fe[e, j] = r[j] * n + b1[j] * m1 + b2[j] * m2
            for k in range(j + 1):
                material = axial * r[j] * r[k] + b1[j] * kb1[k] + b2[j] * kb2[k]
                ke[e, j, k] = (material + geometric_n * z[j] * z[k]
                               + geometric_m * (r[j] * z[k] + z[j] * r[k]))
                ke[e, k, j] = ke[e, j, k]
                ce[e, j, k] = ce[e, k, j] = alpha2 * material


@njit(cache=True)
def assemble_vector(fe, out):
    r""":math:`f = \sum_e P_e^T f_e` into ``out`` (element ``e`` owns dofs ``3e .. 3e+5``)."""
    out[:] = 0.0
    for e in range(fe.shape[0]):
        for j in range(6):
            out[3 * e + j] += fe[e, j]


@njit(cache=True)
def internal_force_tangent(props, y, fe, ke, ce, f, tangent, damping_k):
    """Assembled internal force ``f``, tangent band ``tangent`` and stiffness-proportional
    damping band ``damping_k`` (:math:`C_K`) at the state ``y``."""
    element_forces_tangents(props, y, fe, ke, ce)
    assemble_vector(fe, f)
    tangent[:, :] = 0.0
    banded.assemble(ke, tangent)
    damping_k[:, :] = 0.0
    banded.assemble(ce, damping_k)


@njit(cache=True)
def strain_energy_kernel(props, y, n_elements):
    r""":math:`U = \sum_e \tfrac12 (N\bar u + M_1\bar\theta_1 + M_2\bar\theta_2)`."""
    total = 0.0
    for e in range(n_elements):
        _, _, _, u, t1, t2, n, m1, m2 = element_state(props, y, e)
        total += 0.5 * (n * u + m1 * t1 + m2 * t2)
    return total


@njit(cache=True)
def _free_norm(x, free):
    total = 0.0
    for i in range(x.shape[0]):
        if free[i]:
            total += x[i] * x[i]
    return math.sqrt(total)


@njit(cache=True)
def _residual(props, c, y_t, v_t, a_t, delta, dynamic, f_hat, constrained, free, rounding,
              work, fe, ke, ce, jac, damping_k):
    r"""Residual :math:`R = f_{int}(y_t + \Delta) + D\Delta + C_K(y_t + \Delta)\,\dot y(\Delta)
    - \hat F` (zero on the constrained dofs) into ``work[2]``, tangent :math:`K_T` into
    ``jac`` and :math:`C_K` into ``damping_k``.

    :math:`\dot y(\Delta)` by Eqs. (7), (8) from the increment itself (``c`` = a0..a7 and
    the state ``v_t, a_t`` at t; all zero for a static solve), not from
    :math:`y - y_t`, whose cancellation would cost :math:`a_1\epsilon|y|`.
    Returns :math:`\|R_f\|`, :math:`\|f_{int,f}\|` and the round-off floor of the residual,

    .. math::
        \epsilon\,\big\|\big(|K_T|(|y| + \ell) + |D||\Delta| + |C_K|\,w
        + |\hat F|\big)_f\big\|,\qquad
        w = |\dot y_t| + |a_6\ddot y_t| + a_7\big(a_0|\Delta| + a_2|\dot y_t|
        + |a_3\ddot y_t|\big),

    the change of :math:`R` that a relative change :math:`\epsilon` of each rounded
    quantity makes (the forward-error bound of a sum, Higham, *Accuracy and Stability of
    Numerical Algorithms*, 2nd ed. 2002, ch. 3): the displacements, the element chords and
    angles (``rounding`` = :math:`\ell`: :math:`l_0` on translations, 1 on rotations),
    the inertia terms, the terms of Eqs. (7), (8) that make :math:`\dot y(\Delta)`
    (:math:`w`; they cancel to a small velocity when the accelerations alternate, as under
    a prescribed motion started from rest), and the load.
    """
    y, f, r, g, w = work[0], work[1], work[2], work[3], work[4]
    for i in range(y.shape[0]):
        y[i] = y_t[i] + delta[i]
    internal_force_tangent(props, y, fe, ke, ce, f, jac, damping_k)
    for i in range(y.shape[0]):
        r[i] = f[i] - f_hat[i]
        g[i] = abs(f_hat[i])
        w[i] = velocity_update(c, v_t[i], a_t[i],
                               acceleration_update(c, delta[i], 0.0, v_t[i], a_t[i]))
    banded.matvec_add(dynamic, delta, r)
    banded.matvec_add(damping_k, w, r)
    for i in range(y.shape[0]):
        w[i] = (abs(v_t[i]) + abs(c[6] * a_t[i])
                + c[7] * (c[0] * abs(delta[i]) + c[2] * abs(v_t[i]) + abs(c[3] * a_t[i])))
    banded.abs_matvec_add(damping_k, w, g)
    for i in range(y.shape[0]):
        w[i] = abs(y[i]) + rounding[i]
    banded.abs_matvec_add(jac, w, g)
    banded.abs_matvec_add(dynamic, delta, g)
    for k in range(constrained.shape[0]):
        r[constrained[k]] = 0.0
    eps = np.finfo(np.float64).eps
    return _free_norm(r, free), _free_norm(f, free), eps * _free_norm(g, free)


@njit(cache=True)
def _iteration_matrix(jac, dynamic, damping_k, a1):
    r""":math:`K_T + D + a_1 C_K` into ``jac`` (holding :math:`K_T`), all bands."""
    for k in range(jac.shape[0]):
        for j in range(jac.shape[1]):
            jac[k, j] += dynamic[k, j] + a1 * damping_k[k, j]


@njit(cache=True)
def newton(props, c, y_t, v_t, a_t, delta, dynamic, f_hat, force, constrained, free,
           rounding, settings, work, fe, ke, ce, jac, damping_k):
    r"""Newton iterations for :math:`R(\Delta) = f_{int}(y_t + \Delta) + D\Delta
    + C_K(y)\,\dot y(\Delta) - \hat F = 0`.

    ``dynamic`` is the band of :math:`D = a_0 M + a_1\alpha_1 M` (zero for a static solve,
    with ``c``, ``v_t``, ``a_t`` zero and :math:`\alpha_2 = 0` in ``props``: no damping).
    ``delta`` enters with the prescribed increments on the constrained dofs (kept) and the
    predictor elsewhere, and leaves with the last iterate. Each iteration solves
    :math:`(K_T + D + a_1 C_K)\,\delta = -R` with the constrained rows and columns replaced
    by the identity; the derivative of :math:`C_K(y)` with :math:`y`, times
    :math:`\dot y`, is left out (quasi-Newton, module docstring).
    ``settings = (tol, ref, max_iter, pivot_tol, roundoff_factor)``. Converged when

    .. math::
        \|R_f\| \le \max\big(\mathrm{tol}\max(\|F_f\|, \|f_{int,f}\|, \mathrm{ref}),\
        \mathrm{roundoff\_factor}\cdot\mathrm{floor}\big)

    with the round-off bound of :func:`_residual` (it takes over only when ``tol`` asks for
    more than double precision can give: stiff, inclined or far-moved beams under small
    loads).
    Returns ``(converged, iterations, residual, tolerance, bad_pivot)``, ``bad_pivot``
    = -1 unless a tangent had a (near) zero pivot. ``work`` is ``(5, ndof)``.
    """
    tol, ref, max_iter, pivot_tol, roundoff_factor = settings
    force_norm = _free_norm(force, free)
    r = work[2]
    it = 0
    while True:
        residual, f_norm, floor = _residual(props, c, y_t, v_t, a_t, delta, dynamic, f_hat,
                                            constrained, free, rounding, work, fe, ke, ce,
                                            jac, damping_k)
        tolerance = max(tol * max(force_norm, f_norm, ref), roundoff_factor * floor)
        if residual <= tolerance or it == max_iter:
            return residual <= tolerance, it, residual, tolerance, -1
        _iteration_matrix(jac, dynamic, damping_k, c[1])
        banded.constrain(jac, constrained)
        bad = banded.ldlt_factor(jac, pivot_tol, False)
        if bad >= 0:
            return False, it, residual, tolerance, bad
        banded.ldlt_solve(jac, r)
        for i in range(delta.shape[0]):
            delta[i] -= r[i]
        it += 1


@njit(cache=True)
def _corotational_step(props, mass, damping, dynamic, constrained, free, rounding, force,
                       target, c, settings, y, v, a, work, fe, ke, ce, jac, damping_k):
    """One Newmark step with Newton: effective force, iterations, Eqs. (7), (8) if converged.

    ``damping`` is the constant band :math:`\\alpha_1 M`, ``damping_k`` the band of
    :math:`C_K(y)` (work)."""
    f_hat, delta = work[0], work[1]
    effective_force(force, mass, damping, y, v, a, c, 0.0, work[2], work[3], f_hat)
    delta[:] = 0.0
    for k in range(constrained.shape[0]):
        delta[constrained[k]] = target[constrained[k]] - y[constrained[k]]
    status = newton(props, c, y, v, a, delta, dynamic, f_hat, force, constrained, free,
                    rounding, settings, work[2:7], fe, ke, ce, jac, damping_k)
    if status[0]:
        y_new = work[2]
        for i in range(y.shape[0]):
            y_new[i] = y[i] + delta[i]
        update_kinematics(c, y_new, y, v, a)
    return status


def _check_newton_settings(tol, max_iter):
    if not (np.isfinite(tol) and tol > 0.0):
        raise ValueError(f"Newton tol must be finite and > 0, got {tol!r}")
    if not is_integer(max_iter) or max_iter < 1:
        raise ValueError(f"Newton max_iter must be an integer >= 1, got {max_iter!r}")


def _raise_if_failed(status, where):
    converged, iterations, residual, tolerance, bad = status
    if bad >= 0:
        raise ConvergenceError(
            f"Newton failed {where}: the tangent K_T + a0 M + a1 C has a zero pivot "
            f"at dof {bad} (node {bad // 3}) after {iterations} iterations "
            f"(residual {residual:.3e}); the step or increment is too large, or the "
            f"structure lost stability")
    if not converged:
        raise ConvergenceError(
            f"Newton did not converge {where} after {iterations} iterations: residual "
            f"{residual:.3e} > tolerance {tolerance:.3e}")


class _Kernels:
    """Element properties, settings and work arrays the co-rotational kernels take."""

    def __init__(self, beam, tol, max_iter, alpha2=0.0):
        chord_x, chord_y = (float(c) for c in beam.element_length * beam.direction)
        # l0, beta0 of the chord itself, so that the reference state is exactly unstrained
        self.props = (chord_x, chord_y, math.hypot(chord_x, chord_y),
                      math.atan2(chord_y, chord_x), beam.section.EA, beam.section.EI,
                      float(alpha2))
        self.settings = (float(tol), reference_force(beam), int(max_iter), PIVOT_TOL,
                         ROUNDOFF_FACTOR)
        self.n_elements = beam.n_elements
        self.free = np.zeros(beam.ndof, dtype=np.bool_)
        self.free[beam.free] = True
        self.rounding = np.ones(beam.ndof)
        self.rounding[0::3] = self.rounding[1::3] = beam.element_length
        self.fe = np.zeros((beam.n_elements, 6))
        self.ke = np.zeros((beam.n_elements, 6, 6))
        self.ce = np.zeros((beam.n_elements, 6, 6))
        self.jac = np.zeros((HALF_BANDWIDTH + 1, beam.ndof))
        self.damping_k = np.zeros((HALF_BANDWIDTH + 1, beam.ndof))
        self.work = np.zeros((7, beam.ndof))

    def internal_force(self, y):
        """Assembled internal force at ``y`` (a new array); leaves :math:`K_T(y)` in
        ``jac`` and :math:`C_K(y)` in ``damping_k``."""
        f = np.zeros_like(y)
        internal_force_tangent(self.props, y, self.fe, self.ke, self.ce, f, self.jac,
                               self.damping_k)
        return f

    def stiffness_damping_force(self, y, v):
        r""":math:`C_K(y)\,v = \alpha_2\sum_e B_e^T K_l B_e v_e` (a new array), as in the
        Newton residual."""
        self.internal_force(y)
        out = np.zeros_like(y)
        banded.matvec_add(self.damping_k, v, out)
        return out

    def strain_energy(self, y):
        """Strain energy at ``y``."""
        return strain_energy_kernel(self.props, y, self.n_elements)


class CorotationalNewmark(NewmarkIntegrator):
    r"""Co-rotational beam advanced by Newmark (:math:`\beta = 1/4, \gamma = 1/2`) + Newton.

    Same interface as :class:`mpsfem.structure.newmark.LinearNewmark`; in addition
    ``last_iterations`` is the number of Newton iterations (linear solves) of the last
    step. A step that does not converge within ``max_iter`` iterations raises
    :class:`ConvergenceError` and leaves the state at time ``t``.

    Parameters
    ----------
    beam : Beam
    dt : float
    a1, a2 : float
        Rayleigh coefficients: damping force :math:`a_1 M\dot y + C_K(y)\dot y`,
        :math:`C_K = a_2\sum_e B_e^T K_l B_e` on the co-rotational deformation rates
        (module docstring); :math:`a_2 K_0\dot y` for small displacements.
    tol, max_iter : float, int
        Newton tolerance (relative, see the module docstring) and iteration cap.
    """

    def __init__(self, beam, dt, a1=0.0, a2=0.0, tol=NEWTON_TOL, max_iter=NEWTON_MAX_ITER):
        _check_newton_settings(tol, max_iter)
        super().__init__(beam, dt, a1, a2)
        self.tol, self.max_iter = float(tol), int(max_iter)
        self._kernels = _Kernels(beam, tol, max_iter, self.alpha2)
        # the constant part alpha1 M; alpha2 acts through C_K(y) in the kernels
        self._damping = rayleigh_damping(self._mass, self._stiffness0, self.alpha1, 0.0)
        self._refactor()
        self.last_iterations = 0

    def _refactor(self) -> None:
        """The band :math:`D = a_0(M + M_a) + a_1\\alpha_1 M` of the Newton iterations."""
        self._dynamic = effective_stiffness(0.0, self._inertia, self._damping, self.constants)

    def step(self, F_next, y_prescribed=None):
        """Advance from t to t + dt; arguments as :meth:`LinearNewmark.step`."""
        force, target = self._step_arguments(F_next, y_prescribed)
        k = self._kernels
        status = _corotational_step(k.props, self._inertia, self._damping, self._dynamic,
                                    self._constrained, k.free, k.rounding, force, target,
                                    self._c, k.settings, self.y, self.v, self.a, k.work,
                                    k.fe, k.ke, k.ce, k.jac, k.damping_k)
        self.last_iterations = int(status[1])
        _raise_if_failed(status, f"in the step t = {self.t:.6g} -> {self.t + self.dt:.6g}")
        self._steps += 1

    def internal_force(self, y) -> np.ndarray:
        """Co-rotational internal force :math:`f_{int}(y) = \\sum_e B^T f_l`."""
        return self._kernels.internal_force(np.asarray(y, dtype=np.float64))

    def damping_force(self, y, v) -> np.ndarray:
        r""":math:`a_1 M v + C_K(y)\,v`, the co-rotational Rayleigh damping force."""
        return super().damping_force(y, v) + self._kernels.stiffness_damping_force(
            np.asarray(y, dtype=np.float64), np.asarray(v, dtype=np.float64))

    def strain_energy(self) -> float:
        r""":math:`U = \sum_e \tfrac12 (N\bar u + M_1\bar\theta_1 + M_2\bar\theta_2)`."""
        return self.strain_energy_at(self.y)

    def strain_energy_at(self, y) -> float:
        """The strain energy at ``y``."""
        return self._kernels.strain_energy(np.asarray(y, dtype=np.float64))


def static_solve(beam, F, n_increments=10, tol=NEWTON_TOL, max_iter=NEWTON_MAX_ITER):
    r"""Static co-rotational equilibrium :math:`f_{int}(y) = F` by load stepping + Newton.

    The load :math:`\lambda_k F`, :math:`\lambda_k = k/n`, is applied in ``n_increments``
    equal increments, each solved by full Newton from the previous equilibrium (constrained
    dofs held at zero). Raises :class:`ConvergenceError` naming the increment that fails.
    Returns the displacement vector ``y`` (ndof).

    Newton starts each increment from the last equilibrium, whose linearisation stretches
    the rotated elements; with many slender elements it diverges unless the rotation per
    increment stays moderate (the 100-element STEEL cantilever rolled up by its end moment
    needs about 0.2 rad per increment, 32 increments for the full circle).
    """
    _check_newton_settings(tol, max_iter)
    if not is_integer(n_increments) or n_increments < 1:
        raise ValueError(f"n_increments must be an integer >= 1, got {n_increments!r}")
    force = dof_vector(beam, F, "F")
    k = _Kernels(beam, tol, max_iter)
    zero_band = np.zeros((HALF_BANDWIDTH + 1, beam.ndof))
    at_rest = np.zeros(beam.ndof)  # no velocity (and Newmark constants zero): no damping
    y = np.zeros(beam.ndof)
    for step in range(1, n_increments + 1):
        load = step / n_increments * force
        delta = np.zeros(beam.ndof)
        status = newton(k.props, np.zeros(8), y, at_rest, at_rest, delta, zero_band, load,
                        load, beam.constrained, k.free, k.rounding, k.settings, k.work[:5],
                        k.fe, k.ke, k.ce, k.jac, k.damping_k)
        _raise_if_failed(status, f"in load increment {step} of {n_increments}")
        y = y + delta
    return y
