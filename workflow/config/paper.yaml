# Paper resolution (the default). Science only: resolutions, studies, tolerances.
runs: data/runs
figures: figures

structure:
  cantilever_test1:
    scene: workflow/scenes/cantilever_test1.toml
    probe: tip_uy
    figure: fig3
    load_figure: fig2
    history: {elements: 10, dt: 1.0e-4}
    sweep:
      elements: [1, 2, 4, 8, 16]
      dt_fine: 2.5e-6
      dt: [4.0e-4, 2.0e-4, 1.0e-4, 5.0e-5, 2.5e-5]
      elements_fine: 16
      paired: {elements: [2, 4, 8, 16], dt: [4.0e-4, 2.0e-4, 1.0e-4, 5.0e-5]}
    reference_modes: 80
    tolerance: {rms: 0.01, max: 0.02, time_order: [1.8, 2.2]}
  cantilever_test2:
    scene: workflow/scenes/cantilever_test2.toml
    probe: tip_uy
    figure: fig5
    load_figure: fig4
    history: {elements: 10, dt: 1.0e-4}
    sweep:
      elements: [1, 2, 4, 8, 16]
      dt_fine: 2.5e-6
      dt: [4.0e-4, 2.0e-4, 1.0e-4, 5.0e-5, 2.5e-5]
      elements_fine: 16
      paired: {elements: [2, 4, 8, 16], dt: [4.0e-4, 2.0e-4, 1.0e-4, 5.0e-5]}
    reference_modes: 80
    tolerance: {rms: 0.01, max: 0.02, time_order: [1.8, 2.2]}

# Fluid validations. Wall times (2 cores, numba with 2 threads): the cost of the first
# 200-300 steps of each run (ms per step in each entry) times its steps; the whole fluid
# part about 2 h.
fluid:
  hydrostatic:
    # 1,600 fluid particles, 4,000 steps: about 1 min.
    scene: workflow/scenes/hydrostatic.toml
    l0: 0.005
    dt: 5.0e-4
    end: 2.0
    depth: 0.2
    probe: p_bottom
    surface_probe: eta
    count_probe: count
    window: 0.5
    # bands, with the definitions of tests/test_fluid_solver.py: the mean of
    # the three bottom probes over the last 0.5 s within 2 % of rho g (H - y_probe), the
    # time-averaged surface flat within l0, no particle lost, pressure monotone in depth
    tolerance: {pressure: 0.02, surface: 1.0, lost: 0}
  dam_break:
    # L/20, L/40, L/80 (800, 3,200, 12,800 fluid particles), dt halved with l0: Courant
    # 0.1 for sqrt(2 g 2L) = 2.39 m/s; end T = 2.92 (the scene's). 840, 1,680, 3,360 steps
    # at about 12, 22, 72 ms: 10 s, 40 s, 4 min (L/80: 16,000 particles with walls).
    scene: workflow/scenes/dam_break.toml
    reference: data/reference/dam_break/koshizuka1996_front.csv
    L: 0.146
    probe: front
    variants: [front_layer, front_particle]
    column: column
    experiments:
      - data/reference/dam_break/martinmoyce1952_front_a1125.csv
      - data/reference/dam_break/martinmoyce1952_front_a225.csv
    levels:
      l0: [0.0073, 0.00365, 0.001825]
      dt: [3.0e-4, 1.5e-4, 7.5e-5]
    # probe: the connected water (connected_front), what the experiments photograph; the
    # layer at least L/20 deep and the leading particle are reported beside it. RMS of Z
    # over the KO points up to the end of the run (the scene ends at T = 2.92, before the
    # front meets the far wall: 8 points). Measured (one numba thread beside other runs):
    # RMS 0.221, 0.279, 0.316 (layer 0.222, 0.267, 0.285; leading particle 0.221, 0.283,
    # 0.320); the distance between successive levels (RMS of the difference of Z) 0.062
    # (L/20-L/40), 0.043 (L/40-L/80): the front converges, slowly (ratio 0.69, observed
    # order 0.5), to a front ahead of both experiments, which lie 0.09 and 0.10 from each
    # other (Martin & Moyce against KO). Every change of the model that damps the front less
    # moves it further ahead (collision distance 0.5 l0, the (p_i + p_j) gradient, surface
    # threshold n < 0.90 n0); the floor's viscosity changes it by < 0.01 (nu = 0). Band:
    # the finest run's RMS within the distance the last refinement still moved the front,
    # 0.316 -+ 0.043: [0.27, 0.36]. ratio: the front converges (< 1; 0.69 measured; 0.86
    # with nu = 0: its order is not sharper than this).
    tolerance: {rms: [0.27, 0.36], ratio: 1.0}
  decay:
    # Free decay from a step of the surface (tank at rest), the case fluid (oil). Depth: the
    # nearest whole number of l0 (case 1: 29 l0 = 58 mm; case 2: 57 l0 = 114 mm); the theory
    # is taken at the run's depth. step_height: the step, rounded to whole l0; the first
    # mode starts at 1.10 times it. The weakly nonlinear correction to the period,
    # estimated as (9/64)(a/h)^2/(kh)^2 (shallow water), is near 1 % for case 1 at 4 mm
    # (a = 4.4 mm, a/h = 0.076, kh = 0.30), the most that case allows. Case 2: 10 mm
    # (a = 11 mm, a/h = 0.096, kh = 0.59: correction 0.4 %); a 4 mm step gives a wave
    # small against the particle noise (measured: -5.3 %).
    # Band: 3 % of the linear period.
    case1:
      # 8,800 fluid particles (11,400 with walls), 27,500 steps: measured: 3,075 s with one
      # numba thread beside another run, -1.3 % from full periods, seven crossings, damping
      # ratio 0.03 (without the gradient correction -9.4 %, two crossings, 0.25).
      scene: workflow/scenes/sloshing_case1_decay.toml
      tank: [0.609, 0.3445]
      depth: 0.0574
      step_height: 0.004
      l0: 0.002
      dt: 2.0e-4
      end: 5.5
      probes: eta_
      tolerance: {period: 0.03}
    case2:
      # 17,300 fluid particles (20,000 with walls), 15,000 steps: measured: 3,565 s with one
      # numba thread beside another run, -0.9 % from full periods, five crossings, damping
      # ratio 0.013 (without the gradient correction -2.2 %). End 3 s, as in ci.yaml: 2.5
      # periods, enough for the crossings the period is taken from.
      scene: workflow/scenes/sloshing_case2_decay.toml
      tank: [0.609, 0.3445]
      depth: 0.1148
      step_height: 0.010
      l0: 0.002
      dt: 2.0e-4
      end: 3.0
      probes: eta_
      tolerance: {period: 0.03}
  gradient:
    # Sensitivity to the pressure-gradient model (fluid.gradient, mpsfem/fluid/solver.py):
    # the decay of `decay` run once per model, with and without the gradient correction
    # (fluid.gradient_correction), at one coarse level, all else as its scene (collision
    # distance 0.9 l0 for all). Reported in the manuscript, not checked: the seed paper's
    # uncorrected (p_i + p_j) is the model the scenes do not use. 4 x ~1.5 min.
    decay: case2
    l0: 0.00525
    dt: 6.0e-4
    end: 3.0
    models: [minimum, sum]
  roll:
    case1:
      # The seed paper's resolution: l0 = 2 mm, dt = 2e-4 (Courant 0.11 for sqrt(2 g h));
      # 8,800 fluid particles (12,700 with walls and lid), 25,000 steps at 65 ms: about 27 min.
      # At dt = 2e-4 the default Courant guard (0.2) stops the run at t = 1.98 s (one
      # particle at 2.1 m/s on the left wall line); the scene loosens it to 0.3, and the run
      # reaches 5 s with no particle lost (measured: 1,730 s with 2 threads beside other
      # runs). dt = 1e-4 would double the cost.
      scene: workflow/scenes/sloshing_case1_roll.toml
      tank: [0.609, 0.3445]
      depth: 0.0574
      l0: 0.002
      dt: 2.0e-4
      end: 5.0
      count_probe: count

# The coupled MPS-FEM cases (Figs. 8-13 of the seed paper). Each case runs at three
# levels l0 = h/7, h/14, h/28 = 8.2, 4.1, 2.05 mm with h = 57.4 mm the depth of Cases 1
# and 3 (Case 2's 114.8 mm is 2 h): every case's depth, and the baffle tips of Cases 1
# and 3 at the still surface, are whole numbers of rows at every level. The finest level
# is the seed paper's 2 mm (Table 1) rounded up by 2.5 %. The fluid dt is scaled with l0
# (2e-4 s at 2.05 mm, Courant sqrt(2 g h) dt / l0 = 0.10 at every level) and the structure
# dt = k fluid dt with the paper's k = 10; the number of beam elements is the scene's at
# every level (Case 2 at 4.1 and 2.05 mm, Case 3 at 2.05 mm: half of it, below). The fluid is the same 606.8 mm wide
# block (74 columns of the coarsest level, centred) at every level, re-made on each
# level's lattice. The figures show the finest level; the self-convergence error is
# against it. Wall times measured with l0 = 8, 4, 2 mm (time loop, 2 numba threads,
# other runs beside some): Case 1 35 / 353 / 1,490 s, Case 2 55 / 387 / 3,813 s, Case 3
# 31 / 198 / 3,498 s (2 mm at dt 1e-4 s). The exact-resonance runs (4 mm) 190-390 s each.
coupled:
  tank: [0.609, 0.3445]
  k: 10
  output_every: 0.008           # s; a whole number of every level's fluid dt
  # one gif per case from snapshots of the finest run every `every` seconds (PillowWriter)
  animation: {enabled: true, every: 0.04}
  # reference: the folder of digitised experimental curves (data/reference/<case>/README.md
  # gives the format; none is in this repository, so the report says "no experimental
  # reference" and never "pass"). Bands for a curve placed there: RMS error over the
  # reference amplitude and |T / T_ref - 1|. The seed paper calls its agreement
  # "acceptable" without a number; these are ours (the dam break's RMS band is 0.35).
  cases:
    case1:
      scene: workflow/scenes/case1.toml
      depth: 0.0574               # the case's depth (Table 1): lattice and resonance use it
      probes: [tip_x]             # horizontal displacement in the tank frame, tip first
      figures: {displacement: fig9_case1_tip, snapshots: fig8_case1_snapshots}
      levels: {l0: [0.0082, 0.0041, 0.00205], dt: [8.0e-4, 4.0e-4, 2.0e-4]}
      end: 5.0
      resonance_l0: 0.0041        # the level of the exact-resonance sensitivity run
      reference: {folder: data/reference/case1, rms: 0.3, period: 0.1}
    case2:
      scene: workflow/scenes/case2.toml
      depth: 0.1148
      probes: [tip_x]
      figures: {displacement: fig10_case2_tip, snapshots: fig11_case2_snapshots}
      # 4.1 and 2.05 mm at half the scaled dt (2e-4 and 1e-4 s, structure 2e-3 and 1e-3 s
      # with k = 10): at 4.1 mm and 4e-4 the Courant guard (0.2) stops the run at
      # t = 3.79 s, a spray particle at 2.05 m/s at the right wall; at 2e-4 it runs its
      # 5 s (measured: 1,098 s with 2 numba threads). The guard is kept and the step halved.
      levels: {l0: [0.0082, 0.0041, 0.00205], dt: [8.0e-4, 2.0e-4, 1.0e-4]}
      end: 5.0
      resonance_l0: 0.0041
      reference: {folder: data/reference/case2, rms: 0.3, period: 0.1}
    case3:
      scene: workflow/scenes/case3.toml
      depth: 0.0574
      probes: [tip_x, middle_x]
      figures: {displacement: fig12_case3_displacement, snapshots: fig13_case3_snapshots}
      # 2.05 mm at dt = 1e-4 s (structure 1e-3 s with k = 10), not the paper's 2e-4: at 2e-4
      # its Courant guard (0.3) stops the run at t = 2.87 s, one particle at 3.1 m/s in
      # the run-up at the right wall; the guard is kept and the step halved.
      levels: {l0: [0.0082, 0.0041, 0.00205], dt: [8.0e-4, 4.0e-4, 1.0e-4]}
      end: 5.0
      resonance_l0: 0.0041
      reference: {folder: data/reference/case3, rms: 0.3, period: 0.1}

# The stability map (workflow/rules/stability.smk): cells derived from the case and test
# scenes by --set overrides, at a coarse level and short end times. A panel is one pair
# of axes; its cells are the product of the two axes' values (or the panel's `points`).
# An axis key is a scene key (structure.E, fluid.ppe_tol, ...) or one of the cell's own
# settings: case (a scene of `cases`), scheme, k, courant (fluid dt = courant l0 /
# sqrt(2 g depth)), end. A panel's `reference` names the cell each cell's tip history is
# compared with (x and/or y; the other coordinate is the cell's own). Budget: 69 cells,
# one numba thread each, two at a time: the time loops take 49 min together, 29 min on
# the 2-core machine they were measured on while others shared it (load average about
# 6; a Case 1 cell of 1.5 s took 45-55 s there against 11 s on the idle machine, so
# about 8-10 min idle). The long run is 5 s, not 60 s (below).
stability:
  output_every: 0.008
  cases:
    # Case 1 with the tip's vertical displacement recorded too (a soft baffle folds)
    case1:
      scene: workflow/scenes/case1.toml
      depth: 0.0574
      l0: 0.0082
      probe: tip_x
      set: {probes: "[{name = \"tip_x\", kind = \"beam_displacement\", node = \"tip\", component = \"x\"}, {name = \"tip_y\", kind = \"beam_displacement\", node = \"tip\", component = \"y\"}]"}
    case2: {scene: workflow/scenes/case2.toml, depth: 0.1148, l0: 0.0082, probe: tip_x}
    case3: {scene: workflow/scenes/case3.toml, depth: 0.0574, l0: 0.0082, probe: tip_x}
    # the one-sided wall of the tests (l0 = 5 mm) with its water as a column 4 cm wide:
    # the column collapses and slams into the wall; half the scene's fluid dt (with it the
    # front, at 2.1 m/s, stopped on the Courant guard at t = 0.1 s); the tank closed by a
    # lid 0.2 m up (open, the jet up the wall leaves over the tank's side walls at
    # t = 0.48 s and the domain guard stops the run)
    slam:
      scene: tests/scenes/one_sided_wall.toml
      l0: 0.005
      probe: tip_x
      set: {fluid.blocks: "[{min = [0.0, 0.0], max = [0.04, 0.1]}]", fluid.dt: 2.5e-4,
            walls: "[{name = \"tank\", points = [[0.0, 0.0], [0.2, 0.0], [0.2, 0.2], [0.0, 0.2]], closed = true}]"}
    # the one-sided wall in still water, for the energy drift of a long run (5 s and
    # 60 s, 120,000 steps at about 4 ms)
    wall: {scene: tests/scenes/one_sided_wall.toml, l0: 0.005, probe: tip_x}
  base: {case: case1, scheme: added_mass, k: 10, courant: 0.1, end: 1.5}
  panels:
    stiffness:
      x: {key: structure.E, label: "baffle modulus E (Pa)", log: true, values: [6.0e+4, 6.0e+5, 6.0e+6, 6.0e+7, 6.0e+8, 2.0e+11]}
      y: {key: scheme, label: coupling scheme, values: [plain, added_mass]}
      reference: {y: added_mass}
    density:
      x: {key: structure.rho, label: "baffle density (kg/m$^3$; oil 917)", log: true, values: [91.7, 275.0, 917.0, 2751.0, 9170.0]}
      y: {key: scheme, label: coupling scheme, values: [plain, added_mass]}
      reference: {y: added_mass}
    substeps:
      x: {key: k, label: "fluid steps per structure step k", log: true, values: [1, 2, 5, 10, 50]}
      y: {key: scheme, label: coupling scheme, values: [plain, added_mass]}
      reference: {x: 1, y: added_mass}
    # the density axis without the baffle's damping (a2 = 0): the bound of the plain
    # exchange against the theory of mpsfem.coupled
    undamped:
      x: {key: structure.rho, label: "baffle density (kg/m$^3$; oil 917), $a_2 = 0$", log: true, values: [917.0, 2751.0, 9170.0, 27510.0]}
      y: {key: scheme, label: coupling scheme, values: [plain, added_mass]}
      set: {structure.a2: 0.0}
      reference: {y: added_mass}
    courant:
      x: {key: courant, label: "fluid Courant number $\\sqrt{2gh}\\,\\Delta t_f/l_0$", log: true, values: [0.05, 0.1, 0.2, 0.5]}
      y: {key: fluid.ppe_tol, label: PPE tolerance, log: true, values: [1.0e-8, 1.0e-6, 1.0e-3]}
      reference: {x: 0.05, y: 1.0e-8}
    roll:
      x: {key: motion.amplitude_deg, label: "roll amplitude (deg)", values: [2.0, 4.0, 8.0, 12.0, 20.0]}
      y: {key: case, label: case, values: [case1, case3]}
      # two and three times the paper's amplitudes, and five (Case 1) and four (Case 3)
      # times to look for the axis' boundary
      points: [[4.0, case1], [8.0, case1], [12.0, case1], [20.0, case1], [2.0, case3],
               [4.0, case3], [8.0, case3]]
      settings: {end: 3.0}
    slam:
      x: {key: structure.rho, label: "wall density (kg/m$^3$; water 1000)", log: true, values: [500.0, 1000.0, 5000.0]}
      y: {key: scheme, label: coupling scheme, values: [plain, added_mass]}
      settings: {case: slam, end: 0.6}
      reference: {y: added_mass}
    drift:
      x: {key: end, label: "end time (s)", values: [5.0, 60.0]}
      y: {key: structure.a1, label: "mass damping $a_1$ (1/s)", values: [0.0, 300.0]}
      settings: {case: wall}
