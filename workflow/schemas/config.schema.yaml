$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Science settings of the mpsfem workflow (resolutions, end times, tolerances).
  Machines (threads, resources) come from the command line or a profile, not from here.
type: object
required: [runs, figures, structure, fluid, coupled]
additionalProperties: false
properties:
  runs:
    type: string
    description: folder for simulation outputs (ignored by git)
  figures:
    type: string
    description: folder for figures and the validation report
  structure:
    type: object
    description: the structural benchmarks, one entry per case
    additionalProperties:
      type: object
      required: [scene, probe, figure, load_figure, history, sweep, reference_modes, tolerance]
      additionalProperties: false
      properties:
        scene: {type: string}
        probe: {type: string, description: probe of the scene compared with the reference}
        figure: {type: string, pattern: '^fig[0-9]+$', description: paper figure number of the tip history}
        load_figure: {type: string, pattern: '^fig[0-9]+$', description: paper figure number of the load history}
        history:
          type: object
          description: resolution of the run shown in the tip-history figure
          required: [elements, dt]
          additionalProperties: false
          properties:
            elements: {type: integer, minimum: 1}
            dt: {type: number, exclusiveMinimum: 0}
        sweep:
          type: object
          description: >
            refinement study: elements refined at dt_fine (error against the exact
            solution); dt refined at elements_fine (error against the same mesh at
            dt_fine, so dt_fine should be ten times below the smallest dt).
            Every dt must divide the scene's output.every so that samples coincide.
          required: [elements, dt_fine, dt, elements_fine, paired]
          additionalProperties: false
          properties:
            paired:
              type: object
              description: >
                elements and dt refined together (the work-precision line): the k-th run
                has elements[k] elements and time step dt[k]
              required: [elements, dt]
              additionalProperties: false
              properties:
                elements: {type: array, items: {type: integer, minimum: 1}, minItems: 3}
                dt: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 3}
            elements: {type: array, items: {type: integer, minimum: 1}, minItems: 3}
            dt_fine: {type: number, exclusiveMinimum: 0}
            dt: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 3}
            elements_fine: {type: integer, minimum: 1}
        reference_modes: {type: integer, minimum: 1}
        tolerance:
          type: object
          description: bands the validation rule enforces
          required: [rms, max, time_order]
          additionalProperties: false
          properties:
            rms: {type: number, exclusiveMinimum: 0, description: relative RMS error of the history run}
            max: {type: number, exclusiveMinimum: 0, description: relative max error of the history run}
            time_order:
              type: array
              description: band [low, high] for the fitted order in dt
              items: {type: number}
              minItems: 2
              maxItems: 2
  fluid:
    type: object
    description: >
      the fluid validations. Every run is a scene of
      workflow/scenes/ with l0, dt (and where stated end time and fluid blocks) set by
      --set overrides; the run folder is named after l0 and dt.
    required: [hydrostatic, dam_break, decay, gradient, roll]
    additionalProperties: false
    properties:
      hydrostatic:
        type: object
        description: water column at rest; the criteria of tests/test_fluid_solver.py::test_hydrostatic_tank
        required: [scene, l0, dt, end, depth, probe, surface_probe, count_probe, window, tolerance]
        additionalProperties: false
        properties:
          scene: {type: string}
          l0: {type: number, exclusiveMinimum: 0, description: particle spacing (m)}
          dt: {type: number, exclusiveMinimum: 0, description: "fluid time step (s); must divide the scene's output.every"}
          end: {type: number, exclusiveMinimum: 0, description: end time (s); the pressure profile is the snapshot at this time}
          depth: {type: number, exclusiveMinimum: 0, description: height H of the scene's water column (m)}
          probe: {type: string, description: name prefix of the bottom pressure probes (their mean is checked)}
          surface_probe: {type: string, description: name prefix of the surface elevation probes}
          count_probe: {type: string, description: particle count probe}
          window: {type: number, exclusiveMinimum: 0, description: the pressure is averaged over the last window seconds}
          tolerance:
            type: object
            required: [pressure, surface, lost]
            additionalProperties: false
            properties:
              pressure: {type: number, exclusiveMinimum: 0, description: "relative error of the mean bottom pressure against rho g (H - y_probe)"}
              surface: {type: number, exclusiveMinimum: 0, description: "time-averaged surface: spread across the tank and largest |eta - H|, in l0"}
              lost: {type: integer, minimum: 0, description: fluid particles that may be lost}
      dam_break:
        type: object
        description: >
          Koshizuka & Oka (1996) dam break at three resolutions; the RMS of Z = z / L over
          the reference points at T = t sqrt(2 g / L) up to the end of the run
        required: [scene, reference, L, probe, variants, column, experiments, levels, tolerance]
        additionalProperties: false
        properties:
          scene: {type: string}
          reference: {type: string, description: tidy CSV (t = T, value = Z) with its YAML sidecar}
          L: {type: number, exclusiveMinimum: 0, description: column width (m), a whole number of every l0}
          probe: {type: string, description: surge-front probe of the scene compared with the band}
          variants: {type: array, items: {type: string}, description: other front probes of the scene, reported}
          column: {type: string, description: "surface elevation probe at the left wall: its self-convergence is reported"}
          experiments: {type: array, items: {type: string}, description: further experiments (tidy CSV with sidecar, same axes), reported}
          levels:
            type: object
            description: the k-th run has spacing l0[k] and time step dt[k], coarse to fine
            required: [l0, dt]
            additionalProperties: false
            properties:
              l0: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 3}
              dt: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 3}
          tolerance:
            type: object
            required: [rms, ratio]
            additionalProperties: false
            properties:
              rms: {type: array, items: {type: number, minimum: 0}, minItems: 2, maxItems: 2, description: "band [low, high] for the RMS of Z of the finest run"}
              ratio: {type: number, exclusiveMinimum: 0, description: "largest ratio of the last two distances between successive levels (the front converges)"}
      decay:
        type: object
        description: free sloshing decay, one entry per case
        additionalProperties:
          type: object
          required: [scene, tank, depth, step_height, l0, dt, end, probes, tolerance]
          additionalProperties: false
          properties:
            scene: {type: string}
            tank: {type: array, description: "tank length and height (m), as in the scene's wall", items: {type: number, exclusiveMinimum: 0}, minItems: 2, maxItems: 2}
            depth: {type: number, exclusiveMinimum: 0, description: the case's mean depth (m); the run uses the nearest whole number of l0}
            step_height: {type: number, exclusiveMinimum: 0, description: "initial step of the surface (m), rounded to whole l0, at least one (left third up, right third down)"}
            l0: {type: number, exclusiveMinimum: 0, description: particle spacing (m)}
            dt: {type: number, exclusiveMinimum: 0, description: "fluid time step (s); must divide the scene's output.every"}
            end: {type: number, exclusiveMinimum: 0}
            probes: {type: string, description: prefix of the scene's elevation probes at x_k = (k + 1/2) L / n}
            tolerance:
              type: object
              required: [period]
              additionalProperties: false
              properties:
                period: {type: number, exclusiveMinimum: 0, description: band on |T / T_theory - 1| of the first mode}
      gradient:
        type: object
        description: sensitivity to the pressure-gradient model, the decay of one case run once per model; reported, not checked
        required: [decay, l0, dt, end, models]
        additionalProperties: false
        properties:
          decay: {type: string, description: the fluid.decay case whose scene and initial surface are run}
          l0: {type: number, exclusiveMinimum: 0, description: particle spacing (m)}
          dt: {type: number, exclusiveMinimum: 0, description: "fluid time step (s); must divide the scene's output.every"}
          end: {type: number, exclusiveMinimum: 0}
          models: {type: array, minItems: 1, items: {type: string, enum: [sum, minimum]}, description: "values of fluid.gradient, one run each"}
      roll:
        type: object
        description: the tank rolling as in its case, one entry per case; the guards must stay quiet
        additionalProperties:
          type: object
          required: [scene, tank, depth, l0, dt, end, count_probe]
          additionalProperties: false
          properties:
            scene: {type: string}
            tank: {type: array, description: "tank length and height (m), as in the scene's wall", items: {type: number, exclusiveMinimum: 0}, minItems: 2, maxItems: 2}
            depth: {type: number, exclusiveMinimum: 0, description: the case's depth (m); the run uses the nearest whole number of l0}
            l0: {type: number, exclusiveMinimum: 0, description: particle spacing (m)}
            dt: {type: number, exclusiveMinimum: 0, description: "fluid time step (s); must divide the scene's output.every"}
            end: {type: number, exclusiveMinimum: 0}
            count_probe: {type: string}
  coupled:
    type: object
    description: >
      the coupled MPS-FEM rolling-tank cases (seed paper Figs. 8-13). Every run
      is a case scene of workflow/scenes/ with l0, fluid dt, structure dt = k fluid dt, end
      time, output interval, snapshot instants and the fluid block (re-made on the level's
      lattice) set by --set overrides; the run folder is named after l0 and dt.
    required: [tank, k, output_every, animation, cases]
    additionalProperties: false
    properties:
      tank: {type: array, description: "tank length and height (m), as in the scenes' wall", items: {type: number, exclusiveMinimum: 0}, minItems: 2, maxItems: 2}
      k: {type: integer, minimum: 1, description: fluid steps per structure step at every level (structure dt = k fluid dt)}
      output_every: {type: number, exclusiveMinimum: 0, description: "probe sampling interval (s); a whole number of every level's fluid dt, so that the levels' samples coincide"}
      animation:
        type: object
        required: [enabled, every]
        additionalProperties: false
        properties:
          enabled: {type: boolean, description: "one gif per case (the finest level's run then also writes a snapshot every `every` s)"}
          every: {type: number, exclusiveMinimum: 0, description: interval of the animation's frames (s)}
      cases:
        type: object
        description: one entry per case, named as its scene
        additionalProperties:
          type: object
          required: [scene, depth, probes, figures, levels, end, resonance_l0, reference]
          additionalProperties: false
          properties:
            scene: {type: string}
            depth: {type: number, exclusiveMinimum: 0, description: "the case's fluid depth (m, Table 1); each level's block is the nearest whole number of l0; the exact resonance is taken at this depth"}
            probes:
              type: array
              description: beam_displacement probes of the scene (tank frame, x), the tip first
              items: {type: string}
              minItems: 1
            figures:
              type: object
              description: file names (without .png) of the displacement and snapshot figures
              required: [displacement, snapshots]
              additionalProperties: false
              properties:
                displacement: {type: string, pattern: '^fig[0-9]+_[A-Za-z0-9]+_(tip|displacement)$'}
                snapshots: {type: string, pattern: '^fig[0-9]+_[A-Za-z0-9]+_snapshots$'}
            levels:
              type: object
              description: the k-th run has spacing l0[k] and fluid time step dt[k], coarse to fine; the last is the figures' run and the self-convergence reference
              required: [l0, dt]
              additionalProperties: false
              properties:
                l0: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 1}
                dt: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 1}
            end: {type: number, exclusiveMinimum: 0, description: "end time (s); the scene's snapshot instants after it are left out"}
            resonance_l0: {type: number, exclusiveMinimum: 0, description: "l0 of the level (one of levels.l0) that also runs at the exact linear resonance"}
            set:
              type: object
              description: further --set overrides of every run of the case (scene key -> TOML value), each with its reason in a comment
              additionalProperties: {type: [number, string, boolean]}
            reference:
              type: object
              description: the folder of digitised experimental curves (tidy CSV + YAML sidecar, see its README) and the bands a curve found there is held to
              required: [folder, rms, period]
              additionalProperties: false
              properties:
                folder: {type: string}
                rms: {type: number, exclusiveMinimum: 0, description: RMS error over the reference amplitude}
                period: {type: number, exclusiveMinimum: 0, description: "band on |T / T_ref - 1|"}
            regression:
              type: object
              description: >
                stored values of the finest level (measured by the workflow itself; the
                config says how), each with its tolerance: a regression guard, not a
                physics claim. Where the stored run stopped on a guard, its status and
                stopped_at_t are stored, and the amplitude and period only if it ran
                past t = 1/f (the first roll period, left out of both).
              required: [fluid_particles, status]
              additionalProperties: false
              properties:
                stopped_at_t:
                  type: object
                  description: where a stored run that stopped on a guard stopped (s); required unless status is ok
                  required: [value, atol]
                  additionalProperties: false
                  properties:
                    value: {type: number, minimum: 0}
                    atol: {type: number, minimum: 0}
                tip_amplitude_mm:
                  type: object
                  required: [value, rtol]
                  additionalProperties: false
                  properties:
                    value: {type: number}
                    rtol: {type: number, exclusiveMinimum: 0}
                tip_period_s:
                  type: object
                  required: [value, rtol]
                  additionalProperties: false
                  properties:
                    value: {type: number}
                    rtol: {type: number, exclusiveMinimum: 0}
                fluid_particles:
                  type: object
                  required: [value, atol]
                  additionalProperties: false
                  properties:
                    value: {type: integer, minimum: 0}
                    atol: {type: integer, minimum: 0}
                status: {type: string, enum: [ok, unstable, error]}
  stability:
    type: object
    description: >
      the stability map: cells derived from the case and test scenes by --set overrides
      (workflow/rules/stability.smk); a panel is a pair of axes, its cells the product of
      their values or its `points`.
    required: [output_every, cases, base, panels]
    additionalProperties: false
    properties:
      output_every: {type: number, exclusiveMinimum: 0, description: probe sampling interval (s)}
      cases:
        type: object
        description: the scenes a cell may start from
        additionalProperties:
          type: object
          required: [scene, l0, probe]
          additionalProperties: false
          properties:
            scene: {type: string}
            depth: {type: number, exclusiveMinimum: 0, description: "fluid depth (m): the block is re-made on the l0 lattice of the coupled tank (coupled.tank); without it the scene's blocks stay"}
            l0: {type: number, exclusiveMinimum: 0}
            probe: {type: string, description: the tip probe compared between cells}
            set: {type: object, description: further --set items of the case}
      base:
        type: object
        description: every cell's settings before its panel's and axes' values
        required: [case, scheme, k, courant, end]
        properties:
          case: {type: string}
          scheme: {enum: [plain, added_mass, implicit, low_pass]}
          k: {type: integer, minimum: 1}
          courant: {type: number, exclusiveMinimum: 0}
          end: {type: number, exclusiveMinimum: 0}
      panels:
        type: object
        additionalProperties:
          type: object
          required: [x, y]
          additionalProperties: false
          properties:
            x: {type: object, required: [key, label, values], additionalProperties: false, properties: {key: {type: string}, label: {type: string}, log: {type: boolean}, values: {type: array, minItems: 1}}}
            y: {type: object, required: [key, label, values], additionalProperties: false, properties: {key: {type: string}, label: {type: string}, log: {type: boolean}, values: {type: array, minItems: 1}}}
            points: {type: array, items: {type: array, minItems: 2, maxItems: 2}}
            settings: {type: object, description: the panel's own settings (case, end, ...)}
            set: {type: object, description: "the panel's own --set items (scene keys)"}
            reference: {type: object, description: "the reference cell's x and/or y (the other coordinate is the cell's own)", additionalProperties: false, properties: {x: {}, y: {}}}
