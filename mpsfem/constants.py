"""Constants shared by the scene layer (mpsfem.scene, mpsfem.geometry) and the fluid solver.

This module imports nothing, so reading a scene and building its particles never import
the fluid package; the fluid reads these through :mod:`mpsfem.fluid.settings` with its
other constants. References [KO96] and [KSKM18] as listed there.

Numba kernels read the particle kinds as compile-time constants, and numba's on-disk cache
keys on the kernel's own source file only: after editing a kind here, delete the
__pycache__ folders under mpsfem/fluid.
"""

# -- particle kinds (structure of arrays: kind is int8) ---------------------------------
FLUID = 0
"""Fluid particle: moves, carries pressure."""
WALL = 1
"""Wall particle: prescribed motion, carries pressure (takes part in the PPE)."""
DUMMY = 2
"""Dummy particle behind the wall layer: counts in number density only [KO96]."""

# -- collision model [KO96], [KSKM18] ---------------------------------------------------
COLLISION_DISTANCE = 0.5
"""Default of ``fluid.collision_distance``: pairs closer than this many l0 collide [KSKM18].
The scenes of workflow/ set 0.9 with the (p_j - min p) gradient, whose pairs repel only
with the local pressure differences (``fluid.gradient``; mpsfem.fluid.solver, "Gradient").
Measured: with 0.5 the Case 2 free decay (l0 = 5.25 mm) stops at t = 0.06 s; with 0.9 the
hydrostatic bottom pressure (l0 = 1 cm) is 1.3 % low. With the (p_i + p_j) gradient, Case 1
at l0 = 4 mm (3 s of roll) needs 0.8: with 0.5 a falling cluster of surface particles comes
within 0.55 l0 of a particle below it, whose pressure spike throws it at 4.4 m/s (Courant
guard, t = 1.32 s); with 0.7 a surface particle settles in the notch between the two top
particles of the baffle and is counted as crossing it (t = 0.23 s)."""

# -- pressure solve ----------------------------------------------------------------------
PPE_RTOL = 1e-6
"""Default relative residual ||b - A p|| / ||b|| of the PPE solve, set from the error of
the pressure, not from iteration counts. Measured on the fluid benchmark's PPE after 200
steps (12,008 unknowns, warm start from the last pressure), the largest error of p
against a solve to 1e-13, in units of rho g H: 7e-5 at rtol 1e-4 (4 iterations), 4e-6 at
1e-5 (6), 9e-7 at 1e-6 (7), 1e-8 at 1e-8 (10), where the particle method's own pressures
differ from hydrostatics by 0.7 % (the hydrostatic tank's bottom) to 7 % (the still
tanks' walls at l0 = 8 mm). On Case 1 (Courant number 0.1) the tip's error against the
finest cell of the paper's stability map (Courant panel) is 0.075, 0.075 and 0.061 at
rtol 1e-8, 1e-6 and 1e-3: within the spread of realisations. 1e-6 takes 6.5 iterations a
step on the benchmark against 9.4 at 1e-8 (28-30 against 34 ms a step, 2 threads)."""
