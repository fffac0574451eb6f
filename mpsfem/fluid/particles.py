"""The particle set of a fluid scene, as structure-of-arrays.

Fluid particles come first (from the scene's blocks, in block order), then the wall and
dummy particles of each wall in turn (wall layer, then dummy layers). The solver relies on
that order: it updates the fluid as the slice ``[:n_fluid]`` of every array. Every particle keeps
its rest position in the tank (body) frame, ``x0, y0``: moving walls are placed from it
exactly each step, and probes are read in that frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry import (BLOCK_RTOL, FACE_CLEARANCE, fluid_block, n_dummy_layers,
                        remove_overlaps, wall_particles)
from ..scene import FluidSpec, WallSpec
from .barrier import centre_line_sides, inside_band, near_segments
from .settings import DUMMY, FLUID, RE_LAPLACIAN, WALL


@dataclass(frozen=True)
class StructureParticles:
    """A thin structure's particles as the fluid takes them (:mod:`mpsfem.fluid.barrier`).

    ``x, y, u, v`` of each particle; ``side`` (+1 / -1) the face it belongs to, seen by
    the fluid on that side of the centre line only; ``wall`` True on the wall layers (they
    carry the faces' pressure), False on the dummy layers; ``thickness`` t, the centre
    line ``(bx, by)`` as it stands when the particles are laid, from root to tip, and
    ``free_tip``: its last point is a free end (not on a wall).
    """

    x: np.ndarray
    y: np.ndarray
    u: np.ndarray
    v: np.ndarray
    side: np.ndarray
    wall: np.ndarray
    thickness: float
    centre_line: tuple
    free_tip: bool = True


@dataclass
class Particles:
    """Positions, velocities, pressure, kind and free-surface flag of every particle."""

    x: np.ndarray
    y: np.ndarray
    u: np.ndarray
    v: np.ndarray
    p: np.ndarray
    kind: np.ndarray        # int8: settings.FLUID, WALL, DUMMY
    surface: np.ndarray     # int8: 1 on the free surface
    x0: np.ndarray          # rest position in the tank frame
    y0: np.ndarray
    moving: np.ndarray      # bool: follows the scene's motion (walls that move)
    driven: np.ndarray = None  # bool: a structure's particle, moved by its partner solver
    side: np.ndarray = None    # int8: +1 / -1 on a thin structure's particles and on the
    #                            wall particles laid once per side near it, 0 elsewhere

    def __post_init__(self):
        if self.driven is None:
            self.driven = np.zeros(self.x.size, bool)
        if self.side is None:
            self.side = np.zeros(self.x.size, np.int8)

    @property
    def fluid(self) -> np.ndarray:
        return self.kind == FLUID

    @property
    def n_fluid(self) -> int:
        """Number of fluid particles (the first ``n_fluid`` of the arrays)."""
        return int(np.count_nonzero(self.kind == FLUID))

    def __len__(self) -> int:
        return self.x.size


def near_the_faces(x, y, structure: StructureParticles, radius: float) -> np.ndarray:
    """Mask of the points closer to the centre line than the structure's farthest
    particle plus ``radius``: those whose kernel support may hold a face's particles;
    beyond a free tip none. (A wall there, under a tip that stands free in the fluid,
    has fluid of both sides above it and no face's layers: a copy per side would miss
    the other side's fluid in its support, and stand on its own view's free surface.)"""
    bx, by = structure.centre_line
    sx = np.ascontiguousarray(structure.x, dtype=np.float64)
    sy = np.ascontiguousarray(structure.y, dtype=np.float64)
    _, d, _ = centre_line_sides(sx, sy, bx, by, *near_segments(sx, sy, bx, by, np.inf))
    reach = float(d.max()) + radius
    x = np.ascontiguousarray(x, dtype=np.float64)
    y = np.ascontiguousarray(y, dtype=np.float64)
    _, d, beyond = centre_line_sides(x, y, bx, by, *near_segments(x, y, bx, by, reach))
    near = d < reach
    if structure.free_tip:
        u = (x - bx[-2]) * (bx[-1] - bx[-2]) + (y - by[-2]) * (by[-1] - by[-2])
        near &= ~(beyond & (u > 0.0))  # beyond the last point, not the first
    return near


def particles_from_scene(fluid: FluidSpec, walls: tuple[WallSpec, ...],
                         structure: StructureParticles | None = None) -> Particles:
    """Fill the blocks, lay the walls with enough dummy layers for the Laplacian radius.

    Fluid particles closer than l0/2 to a wall particle are dropped (a block drawn across
    a wall), as are wall particles of a later wall that fall on an earlier wall's.
    ``structure`` appends a thin structure's particles (a baffle) as wall and dummy
    particles ``driven`` by the structure solver, each with the ``side`` of its face;
    the fluid particles whose centre lies in its solid section or closer than
    ``geometry.FACE_CLEARANCE`` l0 to a face are dropped, so that the fluid fills the
    tank up to each face to within 3/4 of a cell.

    Where the baffle meets a wall (a clamp) the wall must be whole for each face: the
    wall particles under the plus face's layers belong to the plus side's view, those
    under the minus face's layers to the minus side's, and for t below the layers' depth
    these are the same particles. The tank-wall particles near the faces
    (:func:`near_the_faces`) are therefore laid twice, one copy per side (``side`` +1 /
    -1), each seen from its own side only, as the faces are: each side sees its face and
    the wall once, and no wall particle sees both faces' layers (a double number density
    where they overlap). The farther wall particles are seen from both sides.
    """
    l0 = fluid.l0
    n_dummy = n_dummy_layers(l0, RE_LAPLACIAN * l0)
    fx, fy = [], []
    for block in fluid.blocks:
        x, y = fluid_block(block.min[0], block.min[1], block.max[0], block.max[1], l0)
        fx.append(x)
        fy.append(y)
    fx, fy = np.concatenate(fx), np.concatenate(fy)
    wx, wy, wkind, wmoving = [np.zeros(0)], [np.zeros(0)], [np.zeros(0, np.int8)], [np.zeros(0, bool)]
    for wall in walls:
        layer = wall_particles(wall.points, l0, n_dummy, wall.closed, wall.outside)
        keep = (remove_overlaps((layer.x, layer.y), (np.concatenate(wx), np.concatenate(wy)), l0)
                if len(wx) > 1 else np.ones(layer.x.size, bool))
        wx.append(layer.x[keep])
        wy.append(layer.y[keep])
        wkind.append(layer.kind[keep].astype(np.int8))
        wmoving.append(np.full(int(keep.sum()), wall.moves))
    wx, wy = np.concatenate(wx), np.concatenate(wy)
    wkind, wmoving = np.concatenate(wkind), np.concatenate(wmoving)
    wside = np.zeros(wx.size, np.int8)
    keep = remove_overlaps((fx, fy), (wx, wy), l0)
    if structure is not None:
        near = near_the_faces(wx, wy, structure, RE_LAPLACIAN * l0 + l0)
        wx, wy = np.concatenate([wx, wx[near]]), np.concatenate([wy, wy[near]])
        wkind, wmoving = np.concatenate([wkind, wkind[near]]), np.concatenate([wmoving, wmoving[near]])
        wside = np.concatenate([np.where(near, 1, 0), np.full(int(near.sum()), -1)]).astype(np.int8)
        # BLOCK_RTOL: a centre exactly FACE_CLEARANCE l0 from a face is kept, whatever
        # the rounding of its distance
        keep &= ~inside_band(fx, fy, *structure.centre_line,
                             0.5 * structure.thickness + (FACE_CLEARANCE - BLOCK_RTOL) * l0)
        sx, sy, su, sv = (np.asarray(a, dtype=float) for a in
                          (structure.x, structure.y, structure.u, structure.v))
        skind = np.where(structure.wall, WALL, DUMMY).astype(np.int8)
        sside = np.asarray(structure.side, np.int8)
    else:
        sx = sy = su = sv = np.zeros(0)
        skind, sside = np.zeros(0, np.int8), np.zeros(0, np.int8)
    fx, fy = fx[keep], fy[keep]
    x = np.concatenate([fx, wx, sx])
    y = np.concatenate([fy, wy, sy])
    kind = np.concatenate([np.full(fx.size, FLUID, np.int8), wkind, skind])
    moving = np.concatenate([np.zeros(fx.size, bool), wmoving, np.zeros(sx.size, bool)])
    size = x.size
    driven = np.zeros(size, bool)
    driven[size - sx.size:] = True
    side = np.concatenate([np.zeros(fx.size, np.int8), wside, sside])
    u, v = np.zeros(size), np.zeros(size)
    u[driven], v[driven] = su, sv
    return Particles(x=x.copy(), y=y.copy(), u=u, v=v, p=np.zeros(size), kind=kind,
                     surface=np.zeros(size, np.int8), x0=x.copy(), y0=y.copy(),
                     moving=moving, driven=driven, side=side)
