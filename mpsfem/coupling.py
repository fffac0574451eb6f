r"""Fluid-structure interface of the weak MPS-FEM coupling: the building blocks.

The seed paper's procedure ("MPS-FEM coupling strategy", steps (1)-(5), Eq. 9): the
fluid runs :math:`k` steps of :math:`\Delta t_f`; the pressure of each of the
structure's boundary particles is averaged over them (:class:`PressureAverage`, Eq. 9);
the averaged pressures become the external force vector :math:`F_{t+\Delta t_s}` of the
beam (:func:`nodal_forces`); the beam advances one Newmark step; the structure's
particles take the positions and velocities of the deformed beam
(:func:`baffle_kinematics`). This module gives those pieces; the coupled time loop that
calls them lives elsewhere.

The baffle (:func:`baffle_particles`) is a beam of any thickness :math:`t > 0` whose two
long faces the fluid sees where they are, :math:`t/2` either side of the centre line: each
face is a wall of particles, a wall layer :math:`l_0/2` inside the face and the dummy
layers behind it, seen by the fluid on that face's side only
(:mod:`mpsfem.fluid.barrier`). The wall layers carry the fluid's pressure.

One map from the nodal dofs to the particles serves both directions. For a particle of
element :math:`e` at the local coordinate :math:`\xi` with offset :math:`d` (co-rotational
frame of Crisfield, *Non-linear Finite Element Analysis of Solids and Structures*, vol. 1,
Wiley 1991, ch. 7, as in :mod:`mpsfem.structure.corotational`),

.. math::
    x(y) = x_1 + \xi x_{21} + w\,n_c + d\,m(\psi),\qquad
    w = l_c\big(N_2(\xi)\bar\theta_1 + N_4(\xi)\bar\theta_2\big),\qquad
    \psi = \beta + N_2'(\xi)\bar\theta_1 + N_4'(\xi)\bar\theta_2,

with the current chord :math:`x_{21} = X_{21} + u_2 - u_1` (length :math:`l_c`, angle
:math:`\beta`, unit vectors :math:`t_c, n_c`), the local end rotations
:math:`\bar\theta_k = \operatorname{wrap}(\theta_k + \beta_0 - \beta)`, the Hermite
functions :math:`N_2 = \xi(1-\xi)^2`, :math:`N_4 = \xi^2(\xi - 1)` (those of the rotations,
divided by the element length) and the section's normal :math:`m(\psi) = (-\sin\psi,
\cos\psi)`, which at the nodes is the reference normal turned by the nodal rotation.
The particle velocities are its exact time derivative and the nodal forces its exact
transpose,

.. math::
    \dot x = J(y)\,\dot y,\qquad F = \sum_p J_p(y)^T f_p,\qquad J = \partial x/\partial y,

so that the power of the particle forces at the particle velocities equals
:math:`F\cdot\dot y` (discrete virtual work) in any configuration, and, since the map
commutes with rigid motions, the nodal forces and moments have the resultant force and
the moment about any point of the particle forces.
"""

from dataclasses import dataclass

import numpy as np

from .checks import positive
from .fluid.settings import RE_LAPLACIAN
from .geometry import SPACING_TOLERANCE, n_dummy_layers
from .structure.corotational import local_rotations

FACE_MINUS = -1
"""``side`` of the particles of the face opposite the beam's normal, and ``face`` of its
wall layer (layer k = 0)."""
INTERIOR = 0
"""``face`` of a dummy layer (k > 0): it carries no pressure."""
FACE_PLUS = 1
"""``side`` of the particles of the face on the side of the beam's normal, and ``face``
of its wall layer (layer k = 0)."""


# ----------------------------------------------------------------------------- particles
@dataclass(frozen=True, eq=False)
class BaffleParticles:
    r"""The particles of a baffle of thickness :math:`t`, per unit depth: the walls of its
    two faces.

    Ordered face by face (minus, then plus), each face layer by layer (k = 0, the wall
    layer, then the dummy layers k = 1 .. n_d), each layer from root to tip: particle
    ``(f * (n_d + 1) + k) * n_along + i`` is station i of layer k of face f (0 minus,
    1 plus). All arrays have one entry per particle and are read-only.

    Attributes
    ----------
    x0, y0 : rest positions, :math:`X(s_i) + d\,n_0`.
    s : station along the centre line, :math:`s_i = (i + 1/2) l_s`.
    e, xi : the element that holds the station and the local coordinate in it,
        :math:`s_i = (e + \xi) l_e`, :math:`\xi \in [0, 1]`.
    d : offset across, along the beam's normal: :math:`\pm(t/2 - l_0/2 - k l_0)`.
    layer : k.
    side : the face the particle belongs to, :data:`FACE_PLUS` or :data:`FACE_MINUS`: the
        side of the centre line whose fluid sees it.
    face : ``side`` on the wall layer (k = 0, the particles that carry the face's
        pressure), :data:`INTERIOR` on the dummy layers.
    l_s : the spacing along the beam, the face length each face particle represents.
    thickness, l0 : t and the particle spacing.
    n_along, n_across : n and the number of layers, 2 (n_d + 1).
    n_elements, length : of the beam the particles were made for (checked on use).
    free_tip : the beam's tip is free (not clamped or pinned into a wall).
    """

    x0: np.ndarray
    y0: np.ndarray
    s: np.ndarray
    e: np.ndarray
    xi: np.ndarray
    d: np.ndarray
    layer: np.ndarray
    side: np.ndarray
    face: np.ndarray
    l_s: float
    thickness: float
    l0: float
    n_along: int
    n_across: int
    n_elements: int
    length: float
    free_tip: bool = True

    def __len__(self):
        return self.x0.shape[0]



def _frozen(a):
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


def baffle_particles(beam, thickness, l0) -> BaffleParticles:
    r"""The particles of a baffle: ``beam`` (its centre line) of thickness :math:`t`.

    Along the beam: :math:`n = \operatorname{round}(L/l_0)` stations
    :math:`s_i = (i + 1/2) l_s`, :math:`l_s = L/n`, the centres of the cells that tile
    :math:`[0, L]` (the root is a cell edge on the clamping wall, the tip a cell edge on
    the free end, as for the free end of a wall in :mod:`mpsfem.geometry`);
    :math:`|l_s/l_0 - 1|` must not exceed ``geometry.SPACING_TOLERANCE``.

    Across: each face is a wall as :mod:`mpsfem.geometry` draws one, seen from the fluid
    on its side: the wall layer :math:`l_0/2` inside the face and
    :math:`n_d` = ``geometry.n_dummy_layers`` (for the Laplacian radius) dummy layers
    :math:`l_0` apart behind it,

    .. math:: d_{\pm,k} = \pm\left(\frac t2 - \frac{l_0}2 - k\,l_0\right),
              \qquad k = 0, \dots, n_d,

    for any :math:`t > 0`: the face stands at :math:`\pm t/2` at every :math:`l_0`. When
    :math:`t < (2 n_d + 1) l_0` the two faces' layers overlap in space (for
    :math:`t < l_0` a wall layer lies beyond the centre line); the fluid keeps them apart
    (:mod:`mpsfem.fluid.barrier`: each face is seen from its own side only).

    The wall layers carry the pressure of the two long faces, each particle a length
    :math:`l_s` of it. The tip face (at :math:`s = L`, :math:`t` wide) carries no
    pressure: its force lies along the beam, an axial load :math:`\le p_{tip} t` that
    bends the beam only through the geometric stiffness (neglected by the linear beam, an
    :math:`O(t/L)` share of the load for the co-rotational one). The root face is on the
    wall.

    Raises ValueError when :math:`t` or :math:`l_0` is not a finite positive number or
    when no spacing within the tolerance fits :math:`L`.
    """
    t = positive("baffle thickness", thickness)
    l0 = positive("l0", l0)
    length = beam.length
    n = round(length / l0)
    l_s = length / n if n > 0 else np.inf
    if n < 1 or abs(l_s / l0 - 1.0) > SPACING_TOLERANCE:
        raise ValueError(f"baffle length {length:g} is {length / l0:g} l0: no spacing within "
                         f"{SPACING_TOLERANCE:.0%} of l0 = {l0:g} divides it into whole cells")
    layers = n_dummy_layers(l0, RE_LAPLACIAN * l0) + 1
    s_along = (np.arange(n) + 0.5) * l_s
    k = np.tile(np.repeat(np.arange(layers), n), 2)
    side = np.repeat(np.array([FACE_MINUS, FACE_PLUS], np.int8), layers * n)
    d = side * (0.5 * t - 0.5 * l0 - k * l0)
    s = np.tile(s_along, 2 * layers)
    le = beam.element_length
    e = np.minimum(np.floor(s / le).astype(np.int64), beam.n_elements - 1)
    xi = np.clip(s / le - e, 0.0, 1.0)
    face = np.where(k == 0, side, INTERIOR).astype(np.int8)
    x0 = beam.root[0] + s * beam.direction[0] + d * beam.normal[0]
    y0 = beam.root[1] + s * beam.direction[1] + d * beam.normal[1]
    return BaffleParticles(x0=_frozen(x0), y0=_frozen(y0), s=_frozen(s), e=_frozen(e),
                           xi=_frozen(xi), d=_frozen(d), layer=_frozen(k), side=_frozen(side),
                           face=_frozen(face), l_s=float(l_s), thickness=t, l0=l0,
                           n_along=int(n), n_across=2 * layers, n_elements=beam.n_elements,
                           length=length, free_tip=beam.tip_support == "free")


# ------------------------------------------------------------------------------ the map
def _check(beam, particles, y):
    if not isinstance(particles, BaffleParticles):
        raise ValueError(f"particles must be BaffleParticles, got {type(particles).__name__}")
    if (particles.n_elements != beam.n_elements
            or not np.isclose(particles.length, beam.length, rtol=1e-12, atol=0.0)):
        raise ValueError(f"these particles were made for a beam of {particles.n_elements} "
                         f"elements and length {particles.length:g}, not for {beam!r}")
    y = np.asarray(y, dtype=np.float64)
    if y.shape != (beam.ndof,):
        raise ValueError(f"nodal vector must have shape ({beam.ndof},), got {y.shape}")
    return y


def _hermite(xi):
    r""":math:`N_2 = \xi(1-\xi)^2`, :math:`N_4 = \xi^2(\xi-1)` and their
    :math:`\xi`-derivatives :math:`(1-\xi)(1-3\xi)`, :math:`\xi(3\xi-2)`: the Hermite
    functions of the end rotations divided by the element length (Przemieniecki 1968,
    ch. 5)."""
    return (xi * (1.0 - xi) ** 2, xi**2 * (xi - 1.0), (1.0 - xi) * (1.0 - 3.0 * xi),
            xi * (3.0 * xi - 2.0))


def particle_map(beam, y, particles):
    r"""Current positions, section normals and Jacobians of the baffle particles.

    For nodal displacements ``y`` (ndof, global ``(ux, uy, theta)`` per node) returns
    ``(x, m, J, dofs)``: positions ``x`` (n, 2) by the map of the module docstring,
    the section's unit normal ``m`` (n, 2) at each particle's station,
    :math:`J = \partial x/\partial y_e` (n, 2, 6) on the element's dofs ``dofs`` (n, 6).
    With :math:`\delta x_{21} = \delta u_2 - \delta u_1`,
    :math:`\delta l_c = t_c\cdot\delta x_{21}`, :math:`\delta\beta = n_c\cdot\delta x_{21}
    / l_c`, :math:`\delta\bar\theta_k = \delta\theta_k - \delta\beta`,
    :math:`\delta t_c = n_c\delta\beta`, :math:`\delta n_c = -t_c\delta\beta`,
    :math:`\delta m = -\tau\,\delta\psi`, :math:`\tau = (\cos\psi, \sin\psi)`:

    .. math::
        \delta x = (1-\xi)\delta u_1 + \xi\delta u_2 + n_c\,\delta w - w\,t_c\,\delta\beta
        - d\,\tau\,\delta\psi,\quad
        \delta w = \frac{w}{l_c}\delta l_c + l_c(N_2\delta\bar\theta_1
        + N_4\delta\bar\theta_2),\quad
        \delta\psi = \delta\beta + N_2'\delta\bar\theta_1 + N_4'\delta\bar\theta_2.
    """
    y = _check(beam, particles, y)
    e, xi, d = particles.e, particles.xi, particles.d
    dofs = beam.element_dofs[e]
    q = y[dofs]
    x21 = beam.element_length * beam.direction + (q[:, 3:5] - q[:, 0:2])
    l_c = np.hypot(x21[:, 0], x21[:, 1])
    c, s = x21[:, 0] / l_c, x21[:, 1] / l_c
    th1 = local_rotations(q[:, 2], beam.angle, c, s)
    th2 = local_rotations(q[:, 5], beam.angle, c, s)
    n2, n4, dn2, dn4 = _hermite(xi)
    shape = n2 * th1 + n4 * th2
    w = l_c * shape
    phi = dn2 * th1 + dn4 * th2
    cos_psi = c * np.cos(phi) - s * np.sin(phi)
    sin_psi = s * np.cos(phi) + c * np.sin(phi)
    t_c = np.stack([c, s], axis=1)
    n_c = np.stack([-s, c], axis=1)
    tau = np.stack([cos_psi, sin_psi], axis=1)
    m = np.stack([-sin_psi, cos_psi], axis=1)
    x1 = beam.nodes[e] + q[:, 0:2]
    x = x1 + xi[:, None] * x21 + w[:, None] * n_c + d[:, None] * m

    count = len(particles)
    g_l = np.zeros((count, 6))
    g_l[:, 0:2], g_l[:, 3:5] = -t_c, t_c
    g_beta = np.zeros((count, 6))
    g_beta[:, 0:2], g_beta[:, 3:5] = -n_c / l_c[:, None], n_c / l_c[:, None]
    g_th1, g_th2 = -g_beta.copy(), -g_beta.copy()
    g_th1[:, 2] += 1.0
    g_th2[:, 5] += 1.0
    g_w = shape[:, None] * g_l + l_c[:, None] * (n2[:, None] * g_th1 + n4[:, None] * g_th2)
    g_psi = g_beta + dn2[:, None] * g_th1 + dn4[:, None] * g_th2
    jac = np.zeros((count, 2, 6))
    jac[:, 0, 0] = jac[:, 1, 1] = 1.0 - xi
    jac[:, 0, 3] = jac[:, 1, 4] = xi
    jac += (n_c[:, :, None] * g_w[:, None, :]
            - (w[:, None] * t_c)[:, :, None] * g_beta[:, None, :]
            - (d[:, None] * tau)[:, :, None] * g_psi[:, None, :])
    return x, m, jac, dofs


def baffle_kinematics(beam, y, v, particles):
    r"""Positions and velocities of the baffle particles: ``(x, y, u, v)``, each (n,).

    Positions by the co-rotational map of the module docstring (chord point, Hermite
    deflection :math:`w` in the chord frame, offset :math:`d` along the section normal
    turned by :math:`\psi`), valid for rotations of any size with small local
    deformation. Velocities are the exact time derivative of that map,
    :math:`\dot x = J(y)\,\dot y` (:func:`particle_map`), no simplification: for a rigid
    spin :math:`\omega` they are :math:`\omega\times(x - x_O)`, and near the reference
    they are the linear Hermite interpolation of the nodal velocities plus
    :math:`\dot\theta(\xi)\times d\,m`.
    """
    x, _, jac, dofs = particle_map(beam, y, particles)
    v = np.asarray(v, dtype=np.float64)
    if v.shape != (beam.ndof,):
        raise ValueError(f"nodal velocity must have shape ({beam.ndof},), got {v.shape}")
    vel = np.einsum("pij,pj->pi", jac, v[dofs])
    return x[:, 0], x[:, 1], vel[:, 0], vel[:, 1]


def section_normals(beam, y, particles) -> np.ndarray:
    r"""The section's unit normal :math:`m = (-\sin\psi, \cos\psi)` at each particle's
    station (n, 2) in the configuration ``y``; the outward normal of the plus face is
    :math:`m`, that of the minus face :math:`-m`."""
    return particle_map(beam, y, particles)[1]


# ------------------------------------------------------------------------------- forces
def face_forces(particles, p, normals) -> np.ndarray:
    r"""Pressure force per unit depth on each baffle particle, (n, 2).

    .. math:: f_i = -p_i\,l_s\,n_{face,i}, \qquad n_{face} = \pm m

    (the outward normal of the particle's face: pressure pushes inward), applied at the
    particle; zero on interior particles. ``normals`` (n, 2) are the section normals
    :math:`m` of :func:`section_normals`. ``p`` is one pressure per particle (n,), the
    fluid's value of each baffle particle (non-face entries ignored, even if not finite).
    The face length is the reference :math:`l_s` (small strains; the stretch
    :math:`1 \pm \kappa t/2` of a face of a curved beam is neglected), which makes an
    equal pressure on both faces cancel exactly.
    """
    p = np.asarray(p, dtype=np.float64)
    count = len(particles)
    normals = np.asarray(normals, dtype=np.float64)
    if normals.shape != (count, 2):
        raise ValueError(f"normals must have shape ({count}, 2), got {normals.shape}")
    if p.shape != (count,):
        raise ValueError(f"p must have shape ({count},), got {p.shape}")
    plus, minus = particles.face == FACE_PLUS, particles.face == FACE_MINUS
    for side, name in ((plus, "plus"), (minus, "minus")):
        bad = np.flatnonzero(side & ~np.isfinite(p))
        if bad.size:
            raise ValueError(f"pressure on the {name} face of baffle particle {bad[0]} is "
                             f"{p[bad[0]]!r}, not finite")
    net = np.where(plus, p, 0.0) - np.where(minus, p, 0.0)
    return -particles.l_s * net[:, None] * normals


def assemble_nodal_forces(beam, y, particles, f) -> np.ndarray:
    r"""Nodal force vector (ndof) of particle forces ``f`` (n, 2) by virtual work,

    .. math:: F = \sum_p J_p(y)^T f_p

    with the Jacobian of :func:`particle_map` in the current (co-rotated) configuration:
    the axial share through the linear functions, the transverse one through the Hermite
    functions, and the moment of the force about the centre line through their
    derivative (the :math:`-d\,\tau\,\delta\psi` term). Sum of nodal forces = sum of
    particle forces; sum of nodal moments (plus the moments of the nodal forces) about
    any point = that of the particle forces; :math:`F\cdot\dot y = \sum_p f_p\cdot\dot x_p`.
    """
    _, _, jac, dofs = particle_map(beam, y, particles)
    f = np.asarray(f, dtype=np.float64)
    if f.shape != (len(particles), 2):
        raise ValueError(f"f must have shape ({len(particles)}, 2), got {f.shape}")
    return _assemble(beam, jac, dofs, f)


def _assemble(beam, jac, dofs, f):
    r""":math:`\sum_p P_p^T J_p^T f_p` (``P_p`` places the element dofs in the vector)."""
    element = np.einsum("pij,pi->pj", jac, f)
    return np.bincount(dofs.ravel(), weights=element.ravel(), minlength=beam.ndof)


def particle_nodal_forces(beam, y, particles, f) -> np.ndarray:
    r"""The nodal force vector (ndof) of forces ``f`` (n, 2, per unit depth) applied at the
    baffle particles, :math:`F = \sum_p J_p(y)^T f_p` (the transpose of the velocity map
    of :func:`baffle_kinematics`, so that :math:`F\cdot\dot y = \sum_p f_p\cdot\dot x_p`)."""
    _, _, jac, dofs = particle_map(beam, y, particles)
    return _assemble(beam, jac, dofs, np.asarray(f, dtype=np.float64))


def nodal_forces(beam, y, particles, p_face) -> np.ndarray:
    r"""Step (3) of the paper: the external force vector of the beam (ndof, per unit depth)
    from the (averaged, Eq. 9) pressures of the baffle particles,
    :math:`F = \sum_p J_p(y)^T(-p_p\,l_s\,n_{face,p})` (:func:`face_forces`,
    :func:`assemble_nodal_forces`), the normals and the Jacobian in the configuration
    ``y`` (follower pressure). ``p_face`` as ``p`` of :func:`face_forces`. The entries
    of constrained dofs are returned too (the integrators ignore them)."""
    _, m, jac, dofs = particle_map(beam, y, particles)
    return _assemble(beam, jac, dofs, face_forces(particles, p_face, m))


# ----------------------------------------------------------------------------- Eq. (9)
class PressureAverage:
    r"""Average of the boundary particles' pressure over the fluid steps of one structure
    step, Eq. (9) of the seed paper:

    .. math:: \bar p_{n+1} = \frac{1}{k}\sum_{i=1}^{k} p_{n+i}

    :meth:`add` the pressures of each of the :math:`k` fluid steps, take :meth:`mean`,
    then :meth:`reset` for the next structure step. ``count`` is the number added so far.
    """

    def __init__(self):
        self._sum = None
        self.count = 0

    def add(self, p):
        """Add the pressures ``p`` (any fixed shape) of one fluid step."""
        p = np.asarray(p, dtype=np.float64)
        if self._sum is None:
            self._sum = p.copy()
        elif p.shape != self._sum.shape:
            raise ValueError(f"pressure shape {p.shape} differs from the shape "
                             f"{self._sum.shape} added before")
        else:
            self._sum += p
        self.count += 1

    def mean(self) -> np.ndarray:
        r""":math:`\bar p = \frac1k\sum_i p_{n+i}` over the ``count`` = k pressures added."""
        if self.count == 0:
            raise RuntimeError("PressureAverage.mean: no pressure was added since the last "
                               "reset")
        return self._sum / self.count

    def reset(self):
        """Forget the pressures added (start the next structure step)."""
        self._sum = None
        self.count = 0
