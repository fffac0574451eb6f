"""Load and validate a TOML scene file.

A scene describes only what a run needs; the run builds only the parts the scene names.
This module turns the TOML text into frozen dataclasses and stops on the first mistake
with a :class:`SceneError` that names the key and the bad value. Nothing here imports
numba or a solver, so a bad scene fails before any compilation.

Top-level layout (every key is documented in the README)::

    name, description
    [time]        end
    [output]      every
    [structure]   a beam: geometry, section, supports, damping, formulation, dt
    [[structure.loads]]   point or distributed loads with a time history
    [fluid]       the MPS fluid: density, viscosity, spacing l0, dt, gravity, switches
    [[fluid.blocks]]      rectangles filled with fluid particles on the l0 lattice
    [[walls]]     polylines: one wall layer (in the pressure solve) + dummy layers behind
    [motion]      prescribed rigid motion of the walls: none, or a roll about a point
    [[probes]]    what to record in the time series
"""

from __future__ import annotations

import copy
import hashlib
import math
import sys
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .constants import COLLISION_DISTANCE, PPE_RTOL
from .geometry import inside_polygon


GRADIENTS = ("sum", "minimum")
"""Pressure-gradient models a scene may name in ``fluid.gradient``."""


class SceneError(ValueError):
    """A scene file holds an unknown key, a missing key or a bad value."""


# --------------------------------------------------------------------------- helpers
def _check_keys(table: dict, allowed: set[str], where: str) -> None:
    """Reject keys of ``table`` not in ``allowed``, naming the closest allowed one."""
    for key in table:
        if key not in allowed:
            raise SceneError(
                f"unknown key '{where}.{key}' (allowed: {', '.join(sorted(allowed))})"
            )


def _require(table: dict, key: str, where: str) -> Any:
    if key not in table:
        raise SceneError(f"missing key '{where}.{key}'")
    return table[key]


def _number(table: dict, key: str, where: str, *, default: float | None = None,
            positive: bool = False, nonnegative: bool = False) -> float:
    """A finite real number, optionally > 0 or >= 0."""
    value = table.get(key, default) if default is not None else _require(table, key, where)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise SceneError(f"'{where}.{key}' must be a finite number, got {value!r}")
    if positive and value <= 0:
        raise SceneError(f"'{where}.{key}' must be > 0, got {value!r}")
    if nonnegative and value < 0:
        raise SceneError(f"'{where}.{key}' must be >= 0, got {value!r}")
    return float(value)


def _integer(table: dict, key: str, where: str, *, minimum: int) -> int:
    value = _require(table, key, where)
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise SceneError(f"'{where}.{key}' must be an integer >= {minimum}, got {value!r}")
    return value


def _pair(value: Any, where: str) -> tuple[float, float]:
    """A pair [x, y] of finite numbers."""
    if (not isinstance(value, (list, tuple)) or len(value) != 2
            or not all(isinstance(c, (int, float)) and not isinstance(c, bool)
                       and math.isfinite(c) for c in value)):
        raise SceneError(f"'{where}' must be a pair of finite numbers, got {value!r}")
    return float(value[0]), float(value[1])


def _point(table: dict, key: str, where: str, *, default=None) -> tuple[float, float]:
    value = table.get(key, default) if default is not None else _require(table, key, where)
    return _pair(value, f"{where}.{key}")


def _choice(table: dict, key: str, where: str, choices: tuple[str, ...],
            default: str | None = None) -> str:
    """One of ``choices``; required when no default is given."""
    value = table.get(key, default) if default is not None else _require(table, key, where)
    if value not in choices:
        raise SceneError(f"'{where}.{key}' must be one of {', '.join(choices)}; got {value!r}")
    return value


def _node(table: dict, key: str, where: str, n_elements: int) -> str | int:
    """A node named 'root', 'tip', 'middle' or an index 0..n_elements."""
    value = _require(table, key, where)
    if value in ("root", "tip", "middle"):
        return value
    if isinstance(value, int) and not isinstance(value, bool) and 0 <= value <= n_elements:
        return value
    raise SceneError(
        f"'{where}.{key}' must be 'root', 'tip', 'middle' or a node index 0..{n_elements}, "
        f"got {value!r}"
    )


# --------------------------------------------------------------------------- parts
@dataclass(frozen=True)
class HistorySpec:
    """A load's time history: ``constant``, ``ramp_constant``, ``ramp_ramp`` or ``table``."""

    kind: str
    t_ramp: float = 0.0
    t_up: float = 0.0
    t_down: float = 0.0
    times: tuple[float, ...] = ()
    values: tuple[float, ...] = ()


@dataclass(frozen=True)
class LoadSpec:
    """A point load (force or moment) at a node, or a distributed load along the beam."""

    kind: str                      # "point" | "moment" | "distributed"
    magnitude: float               # force, moment, or force per unit length
    history: HistorySpec
    node: str | int = "tip"
    direction: tuple[float, float] = (0.0, 1.0)


@dataclass(frozen=True)
class StructureSpec:
    """A straight 2D beam: geometry, section, supports, damping and integrator."""

    formulation: str               # "linear" | "corotational"
    dt: float
    root: tuple[float, float]
    tip: tuple[float, float]
    elements: int
    E: float
    rho: float
    A: float
    I: float
    root_support: str
    tip_support: str
    a1: float
    a2: float
    tol: float
    max_iter: int
    loads: tuple[LoadSpec, ...]
    thickness: float = 0.0         # > 0: a plate strip per unit depth (A = t, I = t^3/12)
    plane_strain: bool = False     # a plate strip in plane strain: see ``modulus``
    nu: float = 0.0                # Poisson's ratio (used with plane_strain only)

    @property
    def modulus(self) -> float:
        r"""The modulus of the beam's bending and axial stiffness (EI, EA): E as given, or
        for a plate strip in plane strain (``plane_strain``, a wide plate bent into a
        cylinder, no strain across the width)

        .. math:: E' = \frac{E}{1 - \nu^2},

        so that E' I is the plate's flexural rigidity D = E t^3 / (12 (1 - nu^2)) per unit
        width (Timoshenko & Woinowsky-Krieger, Theory of Plates and Shells, 1959, sec. 1)
        and E' A its membrane stiffness E t / (1 - nu^2)."""
        return self.E / (1.0 - self.nu**2) if self.plane_strain else self.E


@dataclass(frozen=True)
class BlockSpec:
    """A rectangle [xmin, xmax] x [ymin, ymax] filled with fluid on the l0 lattice."""

    min: tuple[float, float]
    max: tuple[float, float]


@dataclass(frozen=True)
class FluidSpec:
    """The MPS fluid: properties, resolution, switches of the stabilising models."""

    rho: float
    nu: float
    l0: float
    dt: float
    gravity: tuple[float, float]
    blocks: tuple[BlockSpec, ...]
    courant_max: float
    ppe_tol: float
    collision: bool
    compressibility: bool
    clamp_negative_pressure: bool
    collision_distance: float          # as a fraction of l0
    gradient: str = "sum"              # pressure-gradient model: "sum" or "minimum"
    gradient_correction: bool = False  # corrective matrix on the gradient [KG11]


@dataclass(frozen=True)
class WallSpec:
    """A wall polyline (the physical surface); ``outside`` for open polylines only."""

    name: str
    points: tuple[tuple[float, float], ...]
    closed: bool
    outside: str | None
    moves: bool


@dataclass(frozen=True)
class MotionSpec:
    """Prescribed rigid motion: ``none`` or ``roll`` theta0 sin(omega (t - t0)) about centre."""

    kind: str
    amplitude_deg: float = 0.0
    frequency_hz: float = 0.0
    centre: tuple[float, float] = (0.0, 0.0)
    t0: float = 0.0


COUPLING_SCHEMES = ("added_mass", "implicit", "plain", "low_pass")
"""Coupling schemes a scene may name in ``coupling.scheme`` (mpsfem.coupled)."""


@dataclass(frozen=True)
class CouplingSpec:
    """k fluid steps per structure step, dt_s = k dt_f; ``scheme``: ``added_mass`` (the
    fluid's added mass estimated from the pressure equation and carried by the beam),
    ``implicit`` (iterated structure steps), ``plain`` (the seed paper's exchange) or
    ``low_pass`` (a filter of the load with weight ``low_pass``); see mpsfem.coupled."""

    k: int
    scheme: str = "added_mass"
    low_pass: float = 1.0


@dataclass(frozen=True)
class ProbeSpec:
    """A quantity recorded every ``output.every`` seconds into the tidy time series."""

    name: str
    kind: str
    node: str | int = "tip"
    component: str = "y"
    point: tuple[float, float] = (0.0, 0.0)    # pressure probe, tank frame
    x: float = 0.0                             # surface elevation probe, tank frame
    thickness: float = 0.0                     # layer front probe: water depth (m)


@dataclass(frozen=True)
class Scene:
    name: str
    description: str
    end_time: float
    output_every: float
    snapshots: tuple[float, ...]
    structure: StructureSpec | None
    fluid: FluidSpec | None
    walls: tuple[WallSpec, ...]
    motion: MotionSpec
    coupling: CouplingSpec | None
    probes: tuple[ProbeSpec, ...]
    source: dict = field(repr=False, compare=False)

    @property
    def parts(self) -> tuple[str, ...]:
        """The solver parts this scene needs (a run builds these and nothing else)."""
        return tuple(p for p in ("structure", "fluid") if getattr(self, p) is not None)

    def digest(self) -> str:
        """SHA-256 of the validated scene content (after overrides)."""
        return hashlib.sha256(repr(sorted(_flatten(self.source).items())).encode()).hexdigest()


SUPPORTS = ("clamped", "pinned", "free")
FORMULATIONS = ("linear", "corotational")
HISTORIES = ("constant", "ramp_constant", "ramp_ramp", "table")
LOAD_KINDS = ("point", "moment", "distributed")
BEAM_PROBES = ("beam_displacement", "beam_energy")
FLUID_PROBES = ("pressure", "surface_elevation", "surge_front", "connected_front",
                "layer_front", "particle_count", "kinetic_energy")
PROBE_KINDS = BEAM_PROBES + FLUID_PROBES
COUPLED_PROBES = ("beam_displacement",) + FLUID_PROBES
MOTIONS = ("none", "roll")
COMPONENTS = ("x", "y", "theta", "axial", "transverse")


def _history(table: Any, where: str) -> HistorySpec:
    if not isinstance(table, dict):
        raise SceneError(f"'{where}' must be a table such as {{ kind = \"ramp_constant\", "
                         f"t_ramp = 0.01 }}, got {table!r}")
    kind = _choice(table, "kind", where, HISTORIES)
    allowed = {"constant": {"kind"}, "ramp_constant": {"kind", "t_ramp"},
               "ramp_ramp": {"kind", "t_up", "t_down"}, "table": {"kind", "times", "values"}}
    _check_keys(table, allowed[kind], where)
    if kind == "ramp_constant":
        return HistorySpec(kind, t_ramp=_number(table, "t_ramp", where, positive=True))
    if kind == "ramp_ramp":
        t_up = _number(table, "t_up", where, positive=True)
        t_down = _number(table, "t_down", where, positive=True)
        if t_down <= t_up:
            raise SceneError(f"'{where}.t_down' must exceed t_up = {t_up}, got {t_down}")
        return HistorySpec(kind, t_up=t_up, t_down=t_down)
    if kind == "table":
        times, values = _require(table, "times", where), _require(table, "values", where)
        if not (isinstance(times, list) and isinstance(values, list)
                and len(times) == len(values) >= 2):
            raise SceneError(f"'{where}.times' and '.values' must be lists of equal length >= 2")
        if any(b <= a for a, b in zip(times, times[1:])):
            raise SceneError(f"'{where}.times' must increase strictly, got {times!r}")
        return HistorySpec(kind, times=tuple(map(float, times)), values=tuple(map(float, values)))
    return HistorySpec(kind)


def _load(table: Any, where: str, n_elements: int) -> LoadSpec:
    if not isinstance(table, dict):
        raise SceneError(f"'{where}' must be a table, got {table!r}")
    kind = _choice(table, "kind", where, LOAD_KINDS)
    allowed = {"kind", "magnitude", "history", "direction"} | ({"node"} if kind != "distributed"
                                                               else set())
    if kind == "moment":
        allowed.discard("direction")
    _check_keys(table, allowed, where)
    direction = _point(table, "direction", where, default=(0.0, 1.0))
    if math.hypot(*direction) == 0.0:
        raise SceneError(f"'{where}.direction' must not be the zero vector")
    return LoadSpec(
        kind=kind,
        magnitude=_number(table, "magnitude", where),
        history=_history(_require(table, "history", where), f"{where}.history"),
        node=_node(table, "node", where, n_elements) if kind != "distributed" else "tip",
        direction=direction,
    )


def _section(table: dict, where: str) -> tuple[float, float, float]:
    """(A, I, thickness): A and I as given, or per unit depth of a plate strip of
    thickness t, A = t and I = t^3 / 12 (a baffle in a 2D tank); thickness 0 if not given."""
    if "thickness" in table:
        for key in ("A", "I"):
            if key in table:
                raise SceneError(f"'{where}.{key}' and '{where}.thickness' exclude each other: "
                                 "the thickness gives A = t and I = t^3/12 per unit depth")
        t = _number(table, "thickness", where, positive=True)
        return t, t**3 / 12.0, t
    return (_number(table, "A", where, positive=True), _number(table, "I", where, positive=True),
            0.0)


def _structure(table: Any) -> StructureSpec:
    where = "structure"
    if not isinstance(table, dict):
        raise SceneError(f"'{where}' must be a table")
    _check_keys(table, {"formulation", "dt", "root", "tip", "elements", "E", "rho", "A", "I",
                        "thickness", "root_support", "tip_support", "a1", "a2", "tol",
                        "max_iter", "loads", "plane_strain", "nu"}, where)
    area, inertia, thickness = _section(table, where)
    root, tip = _point(table, "root", where), _point(table, "tip", where)
    if root == tip:
        raise SceneError(f"'{where}.tip' must differ from root, both are {root!r}")
    elements = _integer(table, "elements", where, minimum=1)
    loads = table.get("loads", [])
    if not isinstance(loads, list):
        raise SceneError(f"'{where}.loads' must be an array of tables ([[structure.loads]])")
    plane_strain = _bool(table, "plane_strain", where, False)
    formulation = _choice(table, "formulation", where, FORMULATIONS, default="linear")
    for key in ("tol", "max_iter"):
        if key in table and formulation != "corotational":
            raise SceneError(f"'{where}.{key}' has no effect with formulation = "
                             f"{formulation!r}: it sets the co-rotational Newton iterations")
    supports = {"root": _choice(table, "root_support", where, SUPPORTS, default="clamped"),
                "tip": _choice(table, "tip_support", where, SUPPORTS, default="free")}
    parsed = tuple(_load(item, f"{where}.loads[{k}]", elements) for k, item in enumerate(loads))
    for k, load in enumerate(parsed):
        _check_load_not_held(load, f"{where}.loads[{k}]", elements, supports)
    return StructureSpec(
        formulation=formulation,
        dt=_number(table, "dt", where, positive=True),
        root=root, tip=tip, elements=elements,
        E=_number(table, "E", where, positive=True),
        rho=_number(table, "rho", where, positive=True),
        A=area, I=inertia, thickness=thickness,
        root_support=supports["root"], tip_support=supports["tip"],
        a1=_number(table, "a1", where, default=0.0, nonnegative=True),
        a2=_number(table, "a2", where, default=0.0, nonnegative=True),
        tol=_number(table, "tol", where, default=1e-10, positive=True),
        max_iter=int(_number(table, "max_iter", where, default=30, positive=True)),
        loads=parsed, plane_strain=plane_strain, nu=_poisson(table, where, plane_strain),
    )


def _check_load_not_held(load: LoadSpec, where: str, elements: int,
                         supports: dict[str, str]) -> None:
    """A point force or moment on an end node whose support holds every component it acts
    on goes into the reaction and moves nothing."""
    from .structure.beam import SUPPORT_DOFS

    if load.kind == "distributed":
        return
    end = {0: "root", elements: "tip"}.get(load.node, load.node)
    if end not in supports:
        return
    acts_on = {2} if load.kind == "moment" else {c for c in (0, 1) if load.direction[c] != 0}
    if acts_on <= set(SUPPORT_DOFS[supports[end]]):
        raise SceneError(f"'{where}' has no effect: a {load.kind} load on the {end}, which the "
                         f"{supports[end]} support holds")


def _poisson(table: dict, where: str, plane_strain: bool) -> float:
    """Poisson's ratio, required by (and only by) ``plane_strain = true``; in (-1, 0.5)."""
    if not plane_strain:
        if "nu" in table:
            raise SceneError(f"'{where}.nu' has no effect without '{where}.plane_strain' = true "
                             "(E is used as given)")
        return 0.0
    if "nu" not in table:
        raise SceneError(f"'{where}.plane_strain' = true needs '{where}.nu' (Poisson's ratio)")
    nu = _number(table, "nu", where)
    if not -1.0 < nu < 0.5:
        raise SceneError(f"'{where}.nu' must lie in (-1, 0.5), got {nu!r}")
    return nu


def _probe(table: Any, where: str, structure: StructureSpec | None,
           fluid: FluidSpec | None, coupled: bool) -> ProbeSpec:
    if not isinstance(table, dict):
        raise SceneError(f"'{where}' must be a table")
    kind = _choice(table, "kind", where, PROBE_KINDS)
    extra = {"beam_displacement": {"node", "component"}, "pressure": {"point"},
             "surface_elevation": {"x"}, "layer_front": {"thickness"}}.get(kind, set())
    _check_keys(table, {"name", "kind"} | extra, where)
    name = _require(table, "name", where)
    if not isinstance(name, str) or not name.isidentifier():
        raise SceneError(f"'{where}.name' must be an identifier-like string, got {name!r}")
    if kind in BEAM_PROBES and structure is None:
        raise SceneError(f"'{where}' is a {kind} probe but the scene has no [structure]")
    if kind in FLUID_PROBES and fluid is None:
        raise SceneError(f"'{where}' is a {kind} probe but the scene has no [fluid]")
    if kind not in COUPLED_PROBES and coupled:
        raise SceneError(f"'{where}' is a {kind} probe, which a coupled run does not record "
                         f"(it records {', '.join(COUPLED_PROBES)})")
    if kind == "beam_displacement":
        return ProbeSpec(name, kind, node=_node(table, "node", where, structure.elements),
                         component=_choice(table, "component", where, COMPONENTS, default="y"))
    if kind == "pressure":
        return ProbeSpec(name, kind, point=_point(table, "point", where))
    if kind == "surface_elevation":
        return ProbeSpec(name, kind, x=_number(table, "x", where))
    if kind == "layer_front":
        return ProbeSpec(name, kind, thickness=_number(table, "thickness", where, positive=True))
    return ProbeSpec(name, kind)


def _bool(table: dict, key: str, where: str, default: bool) -> bool:
    value = table.get(key, default)
    if not isinstance(value, bool):
        raise SceneError(f"'{where}.{key}' must be true or false, got {value!r}")
    return value


def _block(table: Any, where: str, l0: float) -> BlockSpec:
    """A fluid block whose sides are whole numbers of spacings l0."""
    if not isinstance(table, dict):
        raise SceneError(f"'{where}' must be a table with min = [x, y] and max = [x, y]")
    _check_keys(table, {"min", "max"}, where)
    lo, hi = _point(table, "min", where), _point(table, "max", where)
    for axis, name in ((0, "width"), (1, "height")):
        size = hi[axis] - lo[axis]
        if size <= 0:
            raise SceneError(f"'{where}': block {name} max - min must be > 0, got {size:g}")
        count = size / l0
        if abs(count - round(count)) > 1e-6 * max(1.0, count):
            below, above = math.floor(count) * l0, math.ceil(count) * l0
            raise SceneError(f"'{where}': block {name} {size:g} is {count:.4g} l0, not a whole "
                             f"number of spacings l0 = {l0:g} (nearest: {below:g} or {above:g})")
    return BlockSpec(lo, hi)


def _fluid(table: Any) -> FluidSpec:
    where = "fluid"
    if not isinstance(table, dict):
        raise SceneError(f"'{where}' must be a table")
    _check_keys(table, {"rho", "nu", "l0", "dt", "gravity", "blocks", "courant_max", "ppe_tol",
                        "collision", "collision_distance", "compressibility",
                        "clamp_negative_pressure", "gradient", "gradient_correction"}, where)
    l0 = _number(table, "l0", where, positive=True)
    blocks = table.get("blocks", [])
    if not isinstance(blocks, list) or not blocks:
        raise SceneError(f"'{where}.blocks' must be a non-empty array of tables "
                         "([[fluid.blocks]])")
    parsed = tuple(_block(b, f"{where}.blocks[{k}]", l0) for k, b in enumerate(blocks))
    for a in range(len(parsed)):
        for b in range(a + 1, len(parsed)):
            if _overlap(parsed[a], parsed[b]):
                raise SceneError(
                    f"'{where}.blocks[{a}]' and '{where}.blocks[{b}]' overlap: min {parsed[a].min}"
                    f" max {parsed[a].max} and min {parsed[b].min} max {parsed[b].max}")
    return FluidSpec(
        rho=_number(table, "rho", where, positive=True),
        nu=_number(table, "nu", where, nonnegative=True),
        l0=l0,
        dt=_number(table, "dt", where, positive=True),
        gravity=_point(table, "gravity", where, default=(0.0, -9.81)),
        blocks=parsed,
        courant_max=_number(table, "courant_max", where, default=0.2, positive=True),
        ppe_tol=_number(table, "ppe_tol", where, default=PPE_RTOL, positive=True),
        collision=_collision(table, where),
        compressibility=_bool(table, "compressibility", where, False),
        clamp_negative_pressure=_bool(table, "clamp_negative_pressure", where, True),
        collision_distance=_collision_distance(table, where),
        gradient=_gradient(table, where),
        gradient_correction=_bool(table, "gradient_correction", where, False),
    )


def _gradient(table: dict, where: str) -> str:
    """The pressure-gradient model (mpsfem.fluid.operators): "sum", the (p_i + p_j) form
    of the improved MPS (default), or "minimum", the (p_j - min p) form of Koshizuka & Oka
    (1996)."""
    value = table.get("gradient", "sum")
    if value not in GRADIENTS:
        raise SceneError(f"'{where}.gradient' must be one of {', '.join(map(repr, GRADIENTS))}, "
                         f"got {value!r}")
    return value


def _collision(table: dict, where: str) -> bool:
    """The collision switch; its distance is a key of the model and needs it on."""
    collision = _bool(table, "collision", where, True)
    if not collision and "collision_distance" in table:
        raise SceneError(f"'{where}.collision_distance' has no effect with "
                         f"'{where}.collision' = false")
    return collision


def _collision_distance(table: dict, where: str) -> float:
    """Pairs closer than this fraction of l0 collide (mpsfem.fluid.collision); below 1."""
    value = _number(table, "collision_distance", where, default=COLLISION_DISTANCE,
                    positive=True)
    if value >= 1.0:
        raise SceneError(f"'{where}.collision_distance' is a fraction of l0 below 1 (pairs of "
                         f"a lattice at rest stand 1 l0 apart), got {value!r}")
    return value


def _overlap(a: BlockSpec, b: BlockSpec) -> bool:
    """Rectangles sharing an area (touching edges do not count)."""
    return (min(a.max[0], b.max[0]) > max(a.min[0], b.min[0])
            and min(a.max[1], b.max[1]) > max(a.min[1], b.min[1]))


def _wall(table: Any, where: str, has_motion: bool) -> WallSpec:
    if not isinstance(table, dict):
        raise SceneError(f"'{where}' must be a table")
    _check_keys(table, {"name", "points", "closed", "outside", "moves"}, where)
    points = _require(table, "points", where)
    if not isinstance(points, list) or len(points) < 2:
        raise SceneError(f"'{where}.points' must list at least two [x, y] points")
    parsed = tuple(_pair(p, f"{where}.points[{k}]") for k, p in enumerate(points))
    closed = _bool(table, "closed", where, False)
    outside = table.get("outside")
    if closed and outside is not None:
        raise SceneError(f"'{where}.outside' is only for open walls (closed walls know their "
                         "outside)")
    if not closed and outside not in ("left", "right"):
        raise SceneError(f"'{where}.outside' must be 'left' or 'right' of the direction of "
                         f"travel for an open wall, got {outside!r}")
    moves = _bool(table, "moves", where, has_motion)
    if moves and not has_motion:
        raise SceneError(f"'{where}.moves' = true has no effect: the scene's [motion] is none")
    return WallSpec(name=str(table.get("name", where)), points=parsed, closed=closed,
                    outside=outside, moves=moves)


def _motion(table: Any) -> MotionSpec:
    where = "motion"
    if not isinstance(table, dict):
        raise SceneError(f"'{where}' must be a table")
    kind = _choice(table, "kind", where, MOTIONS)
    if kind == "none":
        _check_keys(table, {"kind"}, where)
        return MotionSpec("none")
    _check_keys(table, {"kind", "amplitude_deg", "frequency_hz", "centre", "t0"}, where)
    return MotionSpec(kind, amplitude_deg=_number(table, "amplitude_deg", where),
                      frequency_hz=_number(table, "frequency_hz", where, positive=True),
                      centre=_point(table, "centre", where),
                      t0=_number(table, "t0", where, default=0.0, nonnegative=True))


def _coupling(table: Any, structure: StructureSpec | None,
              fluid: FluidSpec | None) -> CouplingSpec:
    """k fluid steps per structure step; the structure's dt must be k times the fluid's."""
    where = "coupling"
    if not isinstance(table, dict):
        raise SceneError(f"'{where}' must be a table")
    _check_keys(table, {"k", "scheme", "low_pass"}, where)
    k = _integer(table, "k", where, minimum=1)
    scheme = table.get("scheme", "added_mass")
    if scheme not in COUPLING_SCHEMES:
        raise SceneError(f"'{where}.scheme' must be one of {', '.join(COUPLING_SCHEMES)}, "
                         f"got {scheme!r}")
    if (scheme == "low_pass") != ("low_pass" in table):
        raise SceneError(f"'{where}.low_pass' (the filter's weight) goes with, and only with, "
                         f"scheme = \"low_pass\"")
    low_pass = _number(table, "low_pass", where, default=1.0)
    if not 0.0 < low_pass <= 1.0:
        raise SceneError(f"'{where}.low_pass' must lie in (0, 1], got {low_pass!r}")
    if structure is None or fluid is None:
        raise SceneError(f"'[{where}]' needs both a [structure] and a [fluid]")
    if structure.thickness <= 0:
        raise SceneError("a coupled [structure] is a baffle: give 'structure.thickness' "
                         "(A = t, I = t^3/12 per unit depth) instead of A and I")
    if abs(structure.dt - k * fluid.dt) > 1e-9 * structure.dt:
        raise SceneError(f"'structure.dt' = {structure.dt:g} must equal coupling.k * fluid.dt "
                         f"= {k} x {fluid.dt:g} = {k * fluid.dt:g}")
    return CouplingSpec(k, scheme, low_pass)


def _check_blocks_inside_walls(fluid: FluidSpec, walls: tuple[WallSpec, ...]) -> None:
    """Every block's corners lie inside the region enclosed by some wall (an open wall
    counts as closed by the segment between its ends, e.g. a tank without a lid)."""
    for k, block in enumerate(fluid.blocks):
        corners_x = [block.min[0], block.max[0], block.max[0], block.min[0]]
        corners_y = [block.min[1], block.min[1], block.max[1], block.max[1]]
        # test points just inside the block, so a block flush with a wall counts as inside
        shrink = 1e-9 * max(1.0, abs(block.max[0] - block.min[0]))
        xs = [min(max(x, block.min[0] + shrink), block.max[0] - shrink) for x in corners_x]
        ys = [min(max(y, block.min[1] + shrink), block.max[1] - shrink) for y in corners_y]
        if not any(all(inside_polygon(w.points, xs, ys)) for w in walls):
            raise SceneError(f"'fluid.blocks[{k}]' (min {block.min}, max {block.max}) lies "
                             "outside every wall")


def _in_region(points: tuple[tuple[float, float], ...], x: float, y: float) -> bool:
    """(x, y) lies inside the region a wall encloses (an open wall closed by the segment
    between its ends) or on its edge, to round-off of the wall's size."""
    from .geometry import inside_polygon

    if inside_polygon(points, [x], [y])[0]:
        return True
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    tol = 1e-9 * max(1.0, max(xs) - min(xs), max(ys) - min(ys))
    for (ax, ay), (bx, by) in zip(points, points[1:] + points[:1]):
        dx, dy = bx - ax, by - ay
        s = ((x - ax) * dx + (y - ay) * dy) / (dx * dx + dy * dy) if dx or dy else 0.0
        s = min(max(s, 0.0), 1.0)
        if math.hypot(x - ax - s * dx, y - ay - s * dy) <= tol:
            return True
    return False


def _check_probes_in_tank(probes: tuple[ProbeSpec, ...], walls: tuple[WallSpec, ...]) -> None:
    """A pressure probe's point lies in a wall's region or on it; a surface-elevation
    probe's x lies within the walls' span (tank frame, as the probes are read)."""
    xs = [p[0] for w in walls for p in w.points]
    for k, probe in enumerate(probes):
        if probe.kind == "pressure" and not any(_in_region(w.points, *probe.point)
                                                for w in walls):
            raise SceneError(f"'probes[{k}].point' = {list(probe.point)} of pressure probe "
                             f"'{probe.name}' lies outside every wall: it would record 0 "
                             "(no particle near)")
        if probe.kind == "surface_elevation" and not min(xs) <= probe.x <= max(xs):
            raise SceneError(f"'probes[{k}].x' = {probe.x:g} of surface-elevation probe "
                             f"'{probe.name}' lies outside the walls' span [{min(xs):g}, "
                             f"{max(xs):g}]: it would record nothing")


def _warn_courant(fluid: FluidSpec) -> None:
    """Warn when dt exceeds the Courant limit for the scene's velocity scale sqrt(2 g H)."""
    depth = max(b.max[1] - b.min[1] for b in fluid.blocks)
    speed = math.sqrt(2.0 * math.hypot(*fluid.gravity) * depth)
    courant = speed * fluid.dt / fluid.l0
    if courant > fluid.courant_max:
        print(f"mpsfem: warning: fluid.dt = {fluid.dt:g} s gives a Courant number "
              f"{courant:.3g} > courant_max = {fluid.courant_max:g} for the velocity scale "
              f"sqrt(2 g H) = {speed:.3g} m/s (H = {depth:g} m)", file=sys.stderr)


# --------------------------------------------------------------------------- entry points
def parse_scene(data: dict) -> Scene:
    """Validate a scene given as a dict (the parsed TOML) and return a :class:`Scene`."""
    _check_keys(data, {"name", "description", "time", "output", "structure", "fluid", "walls",
                       "motion", "coupling", "probes"}, "scene")
    name = _require(data, "name", "scene")
    if not isinstance(name, str) or not name:
        raise SceneError(f"'scene.name' must be a non-empty string, got {name!r}")
    time = _require(data, "time", "scene")
    _check_keys(time, {"end"}, "time")
    end = _number(time, "end", "time", positive=True)
    output = data.get("output", {})
    _check_keys(output, {"every", "snapshots"}, "output")
    every = _number(output, "every", "output", default=end / 1000, positive=True)
    snapshots = output.get("snapshots", [])
    if (not isinstance(snapshots, list)
            or not all(isinstance(s, (int, float)) and 0 <= s <= end for s in snapshots)):
        raise SceneError(f"'output.snapshots' must list times in [0, {end:g}], got {snapshots!r}")

    structure = _structure(data["structure"]) if "structure" in data else None
    fluid = _fluid(data["fluid"]) if "fluid" in data else None
    if structure is None and fluid is None:
        raise SceneError("the scene names no part to run: add a [structure] or a [fluid] table")
    coupling = _coupling(data["coupling"], structure, fluid) if "coupling" in data else None
    if structure is not None and fluid is not None and coupling is None:
        raise SceneError("a scene with a [structure] and a [fluid] needs a [coupling] table "
                         "(k fluid steps per structure step)")
    motion = _motion(data["motion"]) if "motion" in data else MotionSpec("none")
    if motion.kind != "none" and motion.t0 >= end:
        raise SceneError(f"'motion.t0' = {motion.t0:g} has the roll start at or after 'time.end' "
                         f"= {end:g}: it would have no effect")
    walls = data.get("walls", [])
    if not isinstance(walls, list):
        raise SceneError("'walls' must be an array of tables ([[walls]])")
    walls = tuple(_wall(w, f"walls[{k}]", motion.kind != "none") for k, w in enumerate(walls))
    if fluid is not None:
        if not walls:
            raise SceneError("a [fluid] scene needs at least one [[walls]] polyline")
        _check_blocks_inside_walls(fluid, walls)
        _warn_courant(fluid)
    elif walls:
        raise SceneError("'walls' are given but the scene has no [fluid]")
    elif "motion" in data:
        raise SceneError("'[motion]' has no effect: it moves the walls of a [fluid], and the "
                         "scene has none")
    elif snapshots:
        raise SceneError("'output.snapshots' has no effect: a structure-only run writes no "
                         "snapshots (its probes record the beam)")
    if coupling is not None:
        for end_name in ("root", "tip"):
            point = getattr(structure, end_name)
            if not any(_in_region(w.points, *point) for w in walls):
                raise SceneError(f"'structure.{end_name}' = {list(point)} lies outside every "
                                 "wall: the baffle must stand in the tank")
    for part, spec in (("structure", structure), ("fluid", fluid)):
        if spec is not None and spec.dt > end:
            raise SceneError(f"'{part}.dt' = {spec.dt} exceeds 'time.end' = {end}")

    probes = data.get("probes", [])
    if not isinstance(probes, list) or not probes:
        raise SceneError("'probes' must be a non-empty array of tables ([[probes]])")
    parsed = tuple(_probe(p, f"probes[{k}]", structure, fluid, coupling is not None)
                   for k, p in enumerate(probes))
    names = [p.name for p in parsed]
    if len(set(names)) != len(names):
        raise SceneError(f"probe names must be unique, got {names!r}")
    if fluid is not None:
        _check_probes_in_tank(parsed, walls)
    return Scene(name=name, description=str(data.get("description", "")), end_time=end,
                 output_every=every, snapshots=tuple(float(s) for s in snapshots),
                 structure=structure, fluid=fluid, walls=walls, motion=motion,
                 coupling=coupling, probes=parsed,
                 source=data)


def apply_overrides(data: dict, overrides: list[str]) -> dict:
    """Return a copy of ``data`` with dotted ``key=value`` overrides applied.

    Values are parsed as TOML values, e.g. ``structure.elements=20``,
    ``structure.formulation="corotational"`` (quotes optional for plain words).
    """
    data = copy.deepcopy(data)
    for item in overrides:
        if "=" not in item:
            raise SceneError(f"override {item!r} must look like key.sub=value")
        key, text = item.split("=", 1)
        try:
            value = tomllib.loads(f"v = {text}")["v"]
        except tomllib.TOMLDecodeError:
            value = text
        *parents, leaf = key.strip().split(".")
        table = data
        for part in parents:
            if not isinstance(table.get(part), dict):
                raise SceneError(f"override {item!r}: '{part}' is not a table of the scene")
            table = table[part]
        table[leaf] = value
    return data


def load_scene(path: str | Path, overrides: list[str] | None = None) -> Scene:
    """Read a TOML scene file, apply overrides, validate it."""
    path = Path(path)
    if path.is_dir():
        raise SceneError(f"scene file {str(path)!r} is a directory")
    if not path.exists():
        raise SceneError(f"scene file {str(path)!r} does not exist")
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError as err:
        raise SceneError(f"{path}: not UTF-8 text (TOML is UTF-8): byte {err.start} "
                         f"is 0x{err.object[err.start]:02x}") from None
    except OSError as err:
        raise SceneError(f"scene file {str(path)!r} cannot be read: {err.strerror}") from None
    except tomllib.TOMLDecodeError as err:
        raise SceneError(f"{path}: not valid TOML: {err}") from None
    return parse_scene(apply_overrides(data, overrides or []))


def _flatten(obj: Any, prefix: str = "") -> dict:
    if isinstance(obj, dict):
        out = {}
        for key, value in obj.items():
            out.update(_flatten(value, f"{prefix}{key}."))
        return out
    if isinstance(obj, list):
        out = {}
        for k, value in enumerate(obj):
            out.update(_flatten(value, f"{prefix}{k}."))
        return out
    return {prefix.rstrip("."): obj}
