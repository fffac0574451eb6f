# Reduced resolution for CI: the same cases, fewer and coarser refinement levels.
runs: data/runs/ci
figures: figures

structure:
  cantilever_test1:
    scene: workflow/scenes/cantilever_test1.toml
    probe: tip_uy
    figure: fig3
    load_figure: fig2
    history: {elements: 8, dt: 1.0e-4}
    sweep:
      elements: [1, 2, 4, 8]
      dt_fine: 5.0e-6
      dt: [2.0e-4, 1.0e-4, 5.0e-5]
      elements_fine: 8
      paired: {elements: [2, 4, 8], dt: [4.0e-4, 2.0e-4, 1.0e-4]}
    reference_modes: 40
    tolerance: {rms: 0.01, max: 0.02, time_order: [1.8, 2.2]}
  cantilever_test2:
    scene: workflow/scenes/cantilever_test2.toml
    probe: tip_uy
    figure: fig5
    load_figure: fig4
    history: {elements: 8, dt: 1.0e-4}
    sweep:
      elements: [1, 2, 4, 8]
      dt_fine: 5.0e-6
      dt: [2.0e-4, 1.0e-4, 5.0e-5]
      elements_fine: 8
      paired: {elements: [2, 4, 8], dt: [4.0e-4, 2.0e-4, 1.0e-4]}
    reference_modes: 40
    tolerance: {rms: 0.01, max: 0.02, time_order: [1.8, 2.2]}

# Fluid validations at reduced resolution, the same bands as
# workflow/config/paper.yaml (reasons there). All fluid runs together: about 6-8 min here
# on 2 cores.
fluid:
  hydrostatic:
    # the scene's own resolution: 400 fluid particles, 2,000 steps (~10 s)
    scene: workflow/scenes/hydrostatic.toml
    l0: 0.01
    dt: 1.0e-3
    end: 2.0
    depth: 0.2
    probe: p_bottom
    surface_probe: eta
    count_probe: count
    window: 0.5
    tolerance: {pressure: 0.02, surface: 1.0, lost: 0}
  dam_break:
    # L/10, L/20, L/40 (~2 s, 10 s, 1 min)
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
      l0: [0.0146, 0.0073, 0.00365]
      dt: [6.0e-4, 3.0e-4, 1.5e-4]
    # Measured: RMS 0.105, 0.221, 0.279 (against KO); distance between successive levels
    # 0.125 (L/10-L/20), 0.062 (L/20-L/40): ratio 0.50. Band as in paper.yaml: the finest
    # RMS within the last refinement's distance, 0.279 -+ 0.062.
    tolerance: {rms: [0.22, 0.34], ratio: 1.0}
  decay:
    # l0 = 5.25 mm = 0.609 / 116 (11 l0 = 57.75 mm, 22 l0 = 115.5 mm deep), a step of
    # 2 l0 (step_height 10.5 mm, a1 = 11.6 mm: larger than paper.yaml's for case 1, a
    # regression guard at a coarse lattice, not a test of linear theory), about 2.5
    # periods each (~1.5 min each). Band: 3 % of the linear period, as in paper.yaml.
    # Measured, with the scenes' gradient correction: Case 1 2.3 % short (11 layers, 5
    # crossings, damping ratio 0.04), Case 2 2.1 % short (22 layers, 0.02); without the
    # correction 10.5 % and 3.9 % short (Case 1 damping ratio 0.23).
    case1:
      scene: workflow/scenes/sloshing_case1_decay.toml
      tank: [0.609, 0.3445]
      depth: 0.0574
      step_height: 0.0105
      l0: 0.00525
      dt: 6.0e-4
      end: 4.2
      probes: eta_
      tolerance: {period: 0.03}
    case2:
      scene: workflow/scenes/sloshing_case2_decay.toml
      tank: [0.609, 0.3445]
      depth: 0.1148
      step_height: 0.0105
      l0: 0.00525
      dt: 6.0e-4
      end: 3.0
      probes: eta_
      tolerance: {period: 0.03}
  gradient:
    # Sensitivity to the pressure-gradient model (fluid.gradient, mpsfem/fluid/solver.py):
    # the decay of `decay` run once per model, with and without the gradient correction
    # (fluid.gradient_correction), at one coarse level, all else as its scene (collision
    # distance 0.9 l0 for all). Reported in the manuscript, not checked: the seed paper's
    # uncorrected (p_i + p_j) is the model the scenes do not use. At l0 = 7 mm (16 l0 =
    # 112 mm deep), coarser than `decay` (Courant 0.15 for sqrt(2 g h)): 4 x ~40 s.
    decay: case2
    l0: 0.007
    dt: 7.0e-4
    end: 3.0
    models: [minimum, sum]
  roll:
    case1:
      # l0 = 7 mm (8 l0 = 56 mm deep), 2 s (1.2 periods of the roll), ~1.5 min. dt = 2.5e-4:
      # at l0 = 5.25 mm with dt = 5e-4 (Courant 0.1 for sqrt(2 g h)) the Courant guard
      # stops the run at t = 1.95 s (one particle at 2.4 m/s; at dt = 2.5e-4 the fastest
      # particle moves at 0.8 m/s)
      scene: workflow/scenes/sloshing_case1_roll.toml
      tank: [0.609, 0.3445]
      depth: 0.0574
      l0: 0.007
      dt: 2.5e-4
      end: 2.0
      count_probe: count

# The coupled cases at reduced resolution: l0 = 8.2 mm only (h / 7, the coarsest level of
# paper.yaml; fluid dt 8e-4 s, structure dt = k fluid dt = 8e-3 s; the scene's number of
# elements, coupling scheme and collision distance), the full 5 s. No self-convergence at one level; the exact-resonance run at
# the same level. All six runs: about 5 min here with --cores 2 (numba 2 threads; the
# machine shared), compile or cache load 0.15 s each.
# Regression values (per case, `regression`): measured by this workflow on a 2-core machine,
# numba 0.68.1, numpy 2.4.6, with the scenes' added-mass coupling and each face of the
# baffle a wall at its true position (mpsfem.fluid.barrier).
# To measure them again: run the workflow and read tip_amplitude_mm, tip_period_s,
# fluid_particles, status, stopped_at_t from {runs}/coupled/<case>/metrics.json. A guard
# against unintended change of the solver or the workflow, not a statement about the
# physics. All three cases reach their end. Tolerances:
# amplitude and period 5 %, particle count exact (the solver adds or removes none).
# Case 1's amplitude at this level moves by up to 4 % from one realisation to the next
# (runs that differ only in the PPE tolerance, 1e-9 to 1e-5: 10.03-10.81 mm), so a change
# that alters the realisation can come near the band without changing the physics.
# Case 3 moves as much: with the multigrid built on the PPE matrix itself rather than on
# its near part (both solve to the same tolerance) its amplitude and period were 49.72 mm
# and 1.490 s against 47.27 mm and 1.554 s (5 % and 4 %).
coupled:
  tank: [0.609, 0.3445]
  k: 10
  output_every: 0.008
  animation: {enabled: false, every: 0.04}
  cases:
    case1:
      scene: workflow/scenes/case1.toml
      depth: 0.0574
      probes: [tip_x]
      figures: {displacement: fig9_case1_tip, snapshots: fig8_case1_snapshots}
      levels: {l0: [0.0082], dt: [8.0e-4]}
      end: 5.0
      resonance_l0: 0.0082
      reference: {folder: data/reference/case1, rms: 0.3, period: 0.1}
      regression:
        status: ok
        tip_amplitude_mm: {value: 10.59, rtol: 0.05}
        tip_period_s: {value: 1.6482, rtol: 0.05}
        fluid_particles: {value: 518, atol: 0}
    case2:
      scene: workflow/scenes/case2.toml
      depth: 0.1148
      probes: [tip_x]
      figures: {displacement: fig10_case2_tip, snapshots: fig11_case2_snapshots}
      levels: {l0: [0.0082], dt: [8.0e-4]}
      end: 5.0
      resonance_l0: 0.0082
      reference: {folder: data/reference/case2, rms: 0.3, period: 0.1}
      regression:
        status: ok
        tip_amplitude_mm: {value: 88.01, rtol: 0.05}
        tip_period_s: {value: 1.1689, rtol: 0.05}
        fluid_particles: {value: 1036, atol: 0}
    case3:
      scene: workflow/scenes/case3.toml
      depth: 0.0574
      probes: [tip_x, middle_x]
      figures: {displacement: fig12_case3_displacement, snapshots: fig13_case3_snapshots}
      levels: {l0: [0.0082], dt: [8.0e-4]}
      end: 5.0
      resonance_l0: 0.0082
      reference: {folder: data/reference/case3, rms: 0.3, period: 0.1}
      regression:
        status: ok
        tip_amplitude_mm: {value: 47.27, rtol: 0.05}
        tip_period_s: {value: 1.5537, rtol: 0.05}
        fluid_particles: {value: 518, atol: 0}

# The stability map reduced for CI (the layout of workflow/config/paper.yaml): fewer
# values per axis, the long run shortened to 2 s. Budget: 17 cells, 3.5 min on 2 cores
# shared with other work (load average about 6; the time loops 6 min together).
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
    slam:
      scene: tests/scenes/one_sided_wall.toml
      l0: 0.005
      probe: tip_x
      set: {fluid.blocks: "[{min = [0.0, 0.0], max = [0.04, 0.1]}]", fluid.dt: 2.5e-4,
            walls: "[{name = \"tank\", points = [[0.0, 0.0], [0.2, 0.0], [0.2, 0.2], [0.0, 0.2]], closed = true}]"}
    wall: {scene: tests/scenes/one_sided_wall.toml, l0: 0.005, probe: tip_x}
  base: {case: case1, scheme: added_mass, k: 10, courant: 0.1, end: 1.0}
  panels:
    stiffness:
      x: {key: structure.E, label: "baffle modulus E (Pa)", log: true, values: [6.0e+4, 6.0e+6, 2.0e+11]}
      y: {key: scheme, label: coupling scheme, values: [added_mass]}
    density:
      x: {key: structure.rho, label: "baffle density (kg/m$^3$; oil 917)", log: true, values: [91.7, 9170.0]}
      y: {key: scheme, label: coupling scheme, values: [plain, added_mass]}
      reference: {y: added_mass}
    substeps:
      x: {key: k, label: "fluid steps per structure step k", log: true, values: [2, 50]}
      y: {key: scheme, label: coupling scheme, values: [added_mass]}
    courant:
      x: {key: courant, label: "fluid Courant number $\\sqrt{2gh}\\,\\Delta t_f/l_0$", log: true, values: [0.1, 0.5]}
      y: {key: fluid.ppe_tol, label: PPE tolerance, log: true, values: [1.0e-8]}
      reference: {x: 0.1}
    slam:
      x: {key: structure.rho, label: "wall density (kg/m$^3$; water 1000)", log: true, values: [1000.0]}
      y: {key: scheme, label: coupling scheme, values: [plain, added_mass]}
      settings: {case: slam, end: 0.6}
      reference: {y: added_mass}
    drift:
      x: {key: end, label: "end time (s)", values: [2.0]}
      y: {key: structure.a1, label: "mass damping $a_1$ (1/s)", values: [0.0]}
      settings: {case: wall}
    # the paper config's roll panel (configs merge), reduced to its largest roll
    roll:
      points: [[12.0, case1]]
      settings: {end: 1.0}
    # the paper config's undamped density axis, reduced to the plain exchange on either
    # side of its bound
    undamped:
      points: [[2751.0, plain], [27510.0, plain]]
