$schema: "https://json-schema.org/draft/2020-12/schema"
title: sievedem configuration
description: >
  The whole study's parameters. Every key has a type and a range; unknown keys are rejected.
type: object
additionalProperties: false
required: [fidelity, presets, materials, particle_types, theory, drop_test, preliminary,
           preliminary_insertion_sweep, tube,
           case_runtime_min,
           calibration, space, figures, geometry]

definitions:
  positive:
    type: number
    exclusiveMinimum: 0
  vtk_every_s:
    description: >-
      ParaView output (optional, off when absent or null): every case of the stage writes VTK
      frames of its particles and meshes every this many simulated seconds into post/ in its
      case folder, with a .pvd series; the counts are the same
    type: [number, "null"]
    exclusiveMinimum: 0
  restitution:
    description: coefficient of restitution, 0 < e <= 1
    type: number
    exclusiveMinimum: 0
    maximum: 1
  friction:
    description: coefficient of friction, >= 0
    type: number
    minimum: 0
  poisson_ratio:
    description: 0 < nu <= 0.5 (0.5 incompressible, as some regolith sources give)
    type: number
    exclusiveMinimum: 0
    maximum: 0.5
  shape:
    type: string
    enum: [square, rectangular, circular, oval]
  sieve_config:
    type: string
    enum: [flat, extruded]
  particle_type_name:
    type: string
    enum: [yellow_pellet, white_pellet, steel_pellet, iron_ore]
  stroke_angle_deg:
    type: number
    minimum: 0
    maximum: 90
  particle_count:
    type: integer
    minimum: 1
  timestep_s:
    type: number
    exclusiveMinimum: 0
    maximum: 0.01
  preset:
    type: object
    additionalProperties: false
    required: [particle_count_scale, simulated_time_scale, replicates, calibration_points,
               calibration_particle_types, calibration_compare_methods]
    properties:
      particle_count_scale:
        description: factor on every particle count (cost only)
        type: number
        exclusiveMinimum: 0
        maximum: 1
      simulated_time_scale:
        description: factor on every simulated time (cost only)
        type: number
        exclusiveMinimum: 0
        maximum: 1
      replicates:
        description: runs per case with different insertion seeds
        type: integer
        minimum: 1
        maximum: 100
      calibration_points:
        description: restitution and friction values per axis of the calibration grid
        type: integer
        minimum: 2
        maximum: 9
      calibration_particle_types:
        description: particle types calibrated in this preset
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/definitions/particle_type_name"}
      calibration_compare_methods:
        description: also run the method calibration.method does not name, and compare
        type: boolean
      stroke_angles_deg:
        description: the preliminary grid's stroke angles this preset runs (default all)
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/definitions/stroke_angle_deg"}
  unit_interval:
    description: a calibration bound, 0 < value <= 1
    type: number
    exclusiveMinimum: 0
    maximum: 1
  length_mm:
    type: number
    exclusiveMinimum: 0
    maximum: 10000
  size2_mm:
    description: two lengths in mm, [x, y]
    type: array
    minItems: 2
    maxItems: 2
    items: {$ref: "#/definitions/length_mm"}
  layout:
    type: object
    additionalProperties: false
    required: [pitch_mm, stagger, margin_mm]
    properties:
      pitch_mm: {$ref: "#/definitions/size2_mm"}
      stagger: {type: boolean}
      margin_mm:
        description: apertures stay this far inside the field, one value or [x, y]
        oneOf:
          - {$ref: "#/definitions/length_mm"}
          - {$ref: "#/definitions/size2_mm"}
  layouts:
    type: object
    additionalProperties: false
    required: [square, rectangular, circular, oval]
    properties:
      square: {$ref: "#/definitions/layout"}
      rectangular: {$ref: "#/definitions/layout"}
      circular: {$ref: "#/definitions/layout"}
      oval: {$ref: "#/definitions/layout"}
  long_axis:
    description: the long side of rectangles and ovals, along the plate's x or y
    type: string
    enum: [x, y]
  particle_type:
    type: object
    additionalProperties: false
    required: [diameter_mm, density_kg_m3, poisson_ratio, restitution_measured, friction_measured]
    properties:
      diameter_mm: {$ref: "#/definitions/positive"}
      density_kg_m3: {$ref: "#/definitions/positive"}
      poisson_ratio: {$ref: "#/definitions/poisson_ratio"}
      restitution_measured: {$ref: "#/definitions/restitution"}
      friction_measured: {$ref: "#/definitions/friction"}
      mass_monte_carlo_points:
        description: clumps (iron ore) only; LIGGGHTS's Monte Carlo points for each clump's volume, centre and inertia (ntry)
        type: integer
        minimum: 1000
        maximum: 100000000
        default: 1000000

properties:
  from_archive:
    description: remake figures, tables and the report from this archive's cubes
    type: string
  studies:
    description: the studies the target `studies` makes (names in config/studies/, comma-separated)
    type: string
  fidelity:
    description: cost preset
    type: string
    enum: [thesis, demo, smoke]
    default: thesis

  replicate_offset:
    description: the first replicate's number (its seeds); a study's own start at 100
    type: integer
    minimum: 0
    default: 0

  presets:
    type: object
    additionalProperties: false
    required: [thesis, demo, smoke]
    properties:
      thesis: {$ref: "#/definitions/preset"}
      demo: {$ref: "#/definitions/preset"}
      smoke: {$ref: "#/definitions/preset"}

  materials:
    type: object
    additionalProperties: false
    required: [youngs_modulus_pa, gravity_m_s2]
    properties:
      youngs_modulus_pa: {$ref: "#/definitions/positive"}
      gravity_m_s2:
        type: number
        minimum: 0

  particle_types:
    type: object
    additionalProperties: false
    required: [yellow_pellet, white_pellet, steel_pellet, iron_ore]
    properties:
      yellow_pellet: {$ref: "#/definitions/particle_type"}
      white_pellet: {$ref: "#/definitions/particle_type"}
      steel_pellet: {$ref: "#/definitions/particle_type"}
      iron_ore: {$ref: "#/definitions/particle_type"}

  theory:
    type: object
    additionalProperties: false
    required: [probability, rayleigh]
    properties:
      probability:
        type: object
        additionalProperties: false
        required: [particle_mm, angle_deg]
        properties:
          particle_mm: {$ref: "#/definitions/positive"}
          angle_deg:
            type: number
            minimum: 0
            exclusiveMaximum: 90
      rayleigh:
        type: object
        additionalProperties: false
        required: [shear_modulus_pa, preliminary_sphere]
        properties:
          shear_modulus_pa: {$ref: "#/definitions/positive"}
          preliminary_sphere:
            type: object
            additionalProperties: false
            required: [diameter_mm, density_kg_m3, poisson_ratio]
            properties:
              diameter_mm: {$ref: "#/definitions/positive"}
              density_kg_m3: {$ref: "#/definitions/positive"}
              poisson_ratio: {$ref: "#/definitions/poisson_ratio"}

  drop_test:
    type: object
    additionalProperties: false
    required: [particle_types, drop_height_mm, timestep_s, simulated_time_s, plate_poisson_ratio]
    properties:
      vtk_every_s: {$ref: "#/definitions/vtk_every_s"}
      particle_types:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/definitions/particle_type_name"}
      drop_height_mm:
        type: number
        exclusiveMinimum: 0
        maximum: 1000
      timestep_s: {$ref: "#/definitions/timestep_s"}
      simulated_time_s: {$ref: "#/definitions/positive"}
      plate_poisson_ratio: {$ref: "#/definitions/poisson_ratio"}

  preliminary_insertion_sweep:
    type: object
    additionalProperties: false
    required: [speeds_m_s, shapes, sieve_configs, particle_counts, stroke_angles_deg,
               target_first_stroke_share_pct]
    properties:
      speeds_m_s:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0}
      shapes:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/definitions/shape"}
      sieve_configs:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [flat, extruded]}
      particle_counts:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 1}
      stroke_angles_deg:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, minimum: 0, maximum: 90}
      target_first_stroke_share_pct:
        type: array
        minItems: 2
        maxItems: 2
        items: {type: number, minimum: 0, maximum: 100}
  preliminary:
    type: object
    additionalProperties: false
    required: [shapes, sieve_configs, particle_counts, stroke_angles_deg, particle_diameters_mm,
               restitution, friction, density_kg_m3, poisson_ratio, timestep_s,
               gravity_m_s2, frequency_hz, stroke_amplitude_mm, simulated_time_s,
               insertion_velocity_m_s, neighbor_skin_mm, allow_invalid_cases, max_lost_pct,
               max_oversize_below_pct, render_case, frame,
               contact_interval_s]
    properties:
      vtk_every_s: {$ref: "#/definitions/vtk_every_s"}
      shapes:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/definitions/shape"}
      sieve_configs:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/definitions/sieve_config"}
      particle_counts:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/definitions/particle_count"}
      stroke_angles_deg:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/definitions/stroke_angle_deg"}
      particle_diameters_mm:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/definitions/positive"}
      restitution: {$ref: "#/definitions/restitution"}
      friction: {$ref: "#/definitions/friction"}
      density_kg_m3: {$ref: "#/definitions/positive"}
      poisson_ratio: {$ref: "#/definitions/poisson_ratio"}
      timestep_s: {$ref: "#/definitions/timestep_s"}
      gravity_m_s2:
        type: number
        minimum: 0
      frequency_hz: {$ref: "#/definitions/positive"}
      stroke_amplitude_mm: {$ref: "#/definitions/positive"}
      simulated_time_s: {$ref: "#/definitions/positive"}
      insertion_velocity_m_s:
        type: array
        minItems: 3
        maxItems: 3
        items: {type: number, minimum: -10, maximum: 10}
      neighbor_skin_mm: {$ref: "#/definitions/length_mm"}
      allow_invalid_cases: {type: boolean}
      max_lost_pct: {type: number, minimum: 0, maximum: 100}
      max_oversize_below_pct: {type: number, minimum: 0, maximum: 100}
      contact_interval_s: {$ref: "#/definitions/positive"}
      frame:
        description: box (static meshes, inertial force) or lab (moving meshes)
        type: string
        enum: [box, lab]
      # readings of the thesis's words (docs/why-we-differ.md); optional, so that archives made
      # before they were added still remake (from_archive), each defaulting to our first reading
      insertion_window_s:
        description: 0 inserts all at once; more streams them in over this time (s)
        type: number
        minimum: 0
        default: 0.0
      counting_plane_frame:
        description: the counting plane moves with the box, or its height stays in the lab
        type: string
        enum: [box, lab]
        default: box
      stroke_axis_amplitude_mm:
        description: null (stroke_amplitude_mm along the stroke) or the larger axis's amplitude
        anyOf:
          - {type: "null"}
          - {$ref: "#/definitions/positive"}
        default: null
      particle_count_per:
        description: the grid's particle count is of all sizes together, or of each size class
        type: string
        enum: [all, size_class]
        default: all
      retained_count:
        description: retained = undersize below the counting plane, or below the sieve's plane
        type: string
        enum: [plane, below_sieve]
        default: below_sieve
      # the contact model beyond Table 4's one restitution and friction (the screen_1800_steep
      # study): optional, each defaulting to the input Table 4 gives
      wall_restitution:
        description: particle-wall restitution; null is restitution (Table 4 gives one)
        anyOf:
          - {type: "null"}
          - {$ref: "#/definitions/restitution"}
        default: null
      wall_friction:
        description: particle-wall friction; null is friction (Table 4 gives one)
        anyOf:
          - {type: "null"}
          - {$ref: "#/definitions/friction"}
        default: null
      rolling_friction:
        description: coefficient of rolling friction (rolling_friction cdt); 0 none, as Table 4
        type: number
        minimum: 0
        maximum: 1
        default: 0.0
      youngs_modulus_pa:
        description: the preliminary grid's own Young's modulus; null is materials.youngs_modulus_pa
        anyOf:
          - {type: "null"}
          - {$ref: "#/definitions/positive"}
        default: null
      wall_rolling_friction:
        description: particle-wall rolling friction; null is rolling_friction
        anyOf:
          - {type: "null"}
          - {type: number, minimum: 0, maximum: 1}
        default: null
      render_case:
        description: the case whose end state Figure 22 shows
        type: object
        additionalProperties: false
        required: [shape, sieve_config, n_particles, stroke_angle_deg]
        properties:
          shape: {$ref: "#/definitions/shape"}
          sieve_config: {$ref: "#/definitions/sieve_config"}
          n_particles: {$ref: "#/definitions/particle_count"}
          stroke_angle_deg: {$ref: "#/definitions/stroke_angle_deg"}

  tube:
    type: object
    additionalProperties: false
    required: [pellet_count, iron_ore_count, timestep_s, simulated_time_s, drop_height_m,
               impact_speed_m_s, min_simulated_time_s,
               release_window_s, release_extrude_mm, track_interval_s, neighbor_skin_mm, sieves, flight_plane_mm,
               counting]
    properties:
      vtk_every_s: {$ref: "#/definitions/vtk_every_s"}
      pellet_count: {$ref: "#/definitions/particle_count"}
      iron_ore_count: {$ref: "#/definitions/particle_count"}
      timestep_s: {$ref: "#/definitions/timestep_s"}
      simulated_time_s: {$ref: "#/definitions/positive"}
      drop_height_m: {$ref: "#/definitions/positive"}
      impact_speed_m_s: {$ref: "#/definitions/positive"}
      sieve_distance_mm: {$ref: "#/definitions/positive"}
      deflector_angle_deg:
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 90
      min_simulated_time_s: {$ref: "#/definitions/positive"}
      release_window_s: {$ref: "#/definitions/positive"}
      release_extrude_mm: {$ref: "#/definitions/length_mm"}
      track_interval_s: {$ref: "#/definitions/positive"}
      neighbor_skin_mm: {$ref: "#/definitions/length_mm"}
      sieves:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/definitions/shape"}
      flight_plane_mm: {$ref: "#/definitions/length_mm"}
      counting: {enum: [end, first]}
      insertion_orientation: {enum: [random, template], default: random}

  calibration:
    type: object
    additionalProperties: false
    required: [method, restitution_range, friction_range, adaptive_keep, confirm]
    properties:
      method:
        type: string
        enum: [grid, adaptive]
      restitution_range:
        type: array
        minItems: 2
        maxItems: 2
        items: {$ref: "#/definitions/unit_interval"}
      friction_range:
        type: array
        minItems: 2
        maxItems: 2
        items: {$ref: "#/definitions/unit_interval"}
      adaptive_keep:
        type: integer
        minimum: 1
        maximum: 9
      confirm:
        type: object
        additionalProperties: false
        required: [pairs, replicates]
        properties:
          pairs: {type: integer, minimum: 0}
          replicates: {type: integer, minimum: 1}
      heldout_seeds: {type: integer, minimum: 1, default: 3}
      region:
        type: object
        additionalProperties: false
        default: {seeds: 1, extra_seeds: 2, uncertain_p: [0.01, 0.2]}
        required: [seeds, extra_seeds, uncertain_p]
        properties:
          seeds: {type: integer, minimum: 1}
          extra_seeds: {type: integer, minimum: 0}
          uncertain_p:
            type: array
            minItems: 2
            maxItems: 2
            items: {$ref: "#/definitions/unit_interval"}
      posterior:
        type: object
        additionalProperties: false
        default: {budget_pairs: 15, initial_pairs: 7, batch_pairs: 4, draws: 20, seed: 2026,
                  credible: 0.95, grid_points: 41}
        required: [budget_pairs, initial_pairs, batch_pairs, draws, seed, credible, grid_points]
        properties:
          budget_pairs: {type: integer, minimum: 2}
          initial_pairs: {type: integer, minimum: 2}
          batch_pairs: {type: integer, minimum: 1}
          draws: {type: integer, minimum: 2}
          seed: {type: integer, minimum: 0}
          credible: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          grid_points: {type: integer, minimum: 3}

  space:
    type: object
    additionalProperties: false
    required: [particle_count, insertion_speed_m_s, sieve_speed_m_s, parameters, sieves,
               timestep_s, insertion_window_s, fill_time_s,
               neighbor_skin_mm]
    properties:
      vtk_every_s: {$ref: "#/definitions/vtk_every_s"}
      # optional, so that archives made before it was added still remake (from_archive)
      allow_invalid_cases: {type: boolean, default: false}
      gravity_m_s2: {type: number, minimum: 0, default: 0.0}
      insertion_spin_rad_s:
        description: every body's angular velocity as it enters (x, y, z; rad/s)
        type: array
        minItems: 3
        maxItems: 3
        items: {type: number, minimum: -1000, maximum: 1000}
        default: [0.0, 0.0, 0.0]
      particle_count: {$ref: "#/definitions/particle_count"}
      insertion_speed_m_s: {$ref: "#/definitions/positive"}
      sieve_speed_m_s: {$ref: "#/definitions/positive"}
      parameters:
        description: thesis (Table 10), calibrated, or some types' own pairs (Table 10 for the rest)
        anyOf:
          - {type: string, enum: [thesis, calibrated]}
          - type: object
            minProperties: 1
            propertyNames: {enum: [yellow_pellet, white_pellet, steel_pellet, iron_ore]}
            additionalProperties:
              type: object
              additionalProperties: false
              required: [restitution, friction]
              properties:
                restitution: {$ref: "#/definitions/restitution"}
                friction: {$ref: "#/definitions/friction"}
      sieves:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/definitions/shape"}
      timestep_s: {$ref: "#/definitions/timestep_s"}
      insertion_window_s: {$ref: "#/definitions/positive"}
      fill_time_s: {$ref: "#/definitions/positive"}
      neighbor_skin_mm: {$ref: "#/definitions/length_mm"}

  passing_monte_carlo:
    type: object
    additionalProperties: false
    required: [samples, approach_angles_deg, seed]
    properties:
      samples: {type: integer, minimum: 100, maximum: 10000000}
      approach_angles_deg:
        type: array
        minItems: 1
        items: {type: number, exclusiveMinimum: 0, maximum: 90}
      seed: {type: integer, minimum: 0}

  case_runtime_min:
    description: minutes one LIGGGHTS case may run before it is killed
    type: object
    additionalProperties: false
    required: [drop_test, preliminary, tube, space]
    properties:
      drop_test: {type: number, exclusiveMinimum: 0}
      preliminary: {type: number, exclusiveMinimum: 0}
      tube: {type: number, exclusiveMinimum: 0}
      space: {type: number, exclusiveMinimum: 0}

  reproduction:
    type: object
    additionalProperties: false
    default: {}
    properties:
      seed_dispersion:
        description: a cell's seed-to-seed variance over counting's, per stage quantity
        type: object
        additionalProperties: false
        default: {}
        properties:
          preliminary_passed: {type: number, minimum: 1, default: 1}
          preliminary_retained: {type: number, minimum: 1, default: 1}

  figures:
    type: object
    additionalProperties: false
    required: [dpi]
    properties:
      dpi:
        type: integer
        minimum: 50
        maximum: 600

  geometry:
    type: object
    additionalProperties: false
    required: [circle_segments, ellipse_segments, min_triangle_angle_deg, preliminary_sieves,
               experiment_sieves,
               space_sieves, sieve_box, tube_rig, zero_g_chamber, iron_ore]
    properties:
      circle_segments: &segments
        description: polygon sides, a multiple of 4
        type: integer
        minimum: 8
        maximum: 256
        multipleOf: 4
      ellipse_segments: *segments
      min_triangle_angle_deg:
        description: quality floor of the plate triangulation (above LIGGGHTS's 0.256 deg)
        type: number
        minimum: 0.5
        maximum: 20
      preliminary_sieves:
        type: object
        additionalProperties: false
        required: [plate_mm, cut_size_mm, aspect_ratio, long_axis, taper, layouts]
        properties:
          plate_mm: {$ref: "#/definitions/size2_mm"}
          cut_size_mm: {$ref: "#/definitions/length_mm"}
          aspect_ratio: &aspect
            type: number
            minimum: 1
            maximum: 20
          long_axis: {$ref: "#/definitions/long_axis"}
          taper:
            type: object
            additionalProperties: false
            required: [height_mm, wall_angle_deg]
            properties:
              height_mm: {$ref: "#/definitions/length_mm"}
              wall_angle_deg:
                type: number
                minimum: 0
                exclusiveMaximum: 90
          layouts:
            type: object
            additionalProperties: false
            required: [flat, extruded]
            properties:
              flat: {$ref: "#/definitions/layouts"}
              extruded: {$ref: "#/definitions/layouts"}
      experiment_sieves:
        type: object
        additionalProperties: false
        required: [field_mm, plate_mm, cut_size_mm, bar_mm, aspect_ratio, long_axis, layouts]
        properties:
          field_mm: {$ref: "#/definitions/size2_mm"}
          plate_mm: {$ref: "#/definitions/size2_mm"}
          cut_size_mm: {$ref: "#/definitions/length_mm"}
          bar_mm: {$ref: "#/definitions/length_mm"}
          aspect_ratio: *aspect
          long_axis: {$ref: "#/definitions/long_axis"}
          layouts: {$ref: "#/definitions/layouts"}
      space_sieves:
        type: object
        additionalProperties: false
        required: [plate_mm, reference_plate_mm, cut_size_mm, bar_mm, aspect_ratio, long_axis,
                   layouts]
        properties:
          plate_mm: {$ref: "#/definitions/size2_mm"}
          reference_plate_mm: {$ref: "#/definitions/size2_mm"}
          cut_size_mm: {$ref: "#/definitions/length_mm"}
          bar_mm: {$ref: "#/definitions/length_mm"}
          aspect_ratio: *aspect
          long_axis: {$ref: "#/definitions/long_axis"}
          layouts: {$ref: "#/definitions/layouts"}
      sieve_box:
        type: object
        additionalProperties: false
        required: [size_mm, counting_gap_mm]
        properties:
          size_mm:
            type: array
            minItems: 3
            maxItems: 3
            items: {$ref: "#/definitions/length_mm"}
          counting_gap_mm: {$ref: "#/definitions/length_mm"}
      tube_rig:
        type: object
        additionalProperties: false
        required: [box_inner_mm, box_back_mm, sieve_distance_mm, tube_diameter_mm,
                   tube_length_mm, deflector_mm, deflector_lower_edge_mm, deflector_angle_deg, counting_gap_mm,
                   catch_depth_mm, return_gap_mm, release_height_mm]
        properties:
          box_inner_mm: {$ref: "#/definitions/size2_mm"}
          box_back_mm: {$ref: "#/definitions/length_mm"}
          sieve_distance_mm: {$ref: "#/definitions/length_mm"}
          tube_diameter_mm: {$ref: "#/definitions/length_mm"}
          tube_length_mm: {$ref: "#/definitions/length_mm"}
          deflector_mm: {$ref: "#/definitions/size2_mm"}
          deflector_lower_edge_mm:
            type: array
            minItems: 2
            maxItems: 2
            items: {type: number}
          deflector_angle_deg:
            type: number
            exclusiveMinimum: 0
            exclusiveMaximum: 90
          counting_gap_mm: {$ref: "#/definitions/length_mm"}
          catch_depth_mm: {$ref: "#/definitions/length_mm"}
          return_gap_mm: {$ref: "#/definitions/length_mm"}
          release_height_mm: {$ref: "#/definitions/length_mm"}
      zero_g_chamber:
        type: object
        additionalProperties: false
        required: [cross_section_mm, sieve_start_mm, inlet_mm, inlet_depth_mm,
                   counting_plane_mm, trap_length_mm, trap_segments]
        properties:
          cross_section_mm: {$ref: "#/definitions/length_mm"}
          sieve_start_mm: {$ref: "#/definitions/length_mm"}
          inlet_mm: {$ref: "#/definitions/size2_mm"}
          inlet_depth_mm: {$ref: "#/definitions/length_mm"}
          counting_plane_mm: {$ref: "#/definitions/length_mm"}
          trap_length_mm: {$ref: "#/definitions/length_mm"}
          trap_segments:
            type: integer
            minimum: 4
            maximum: 256
      iron_ore:
        type: object
        additionalProperties: false
        required: [scales, edge_sphere_mm, templates]
        properties:
          scales:
            type: array
            minItems: 1
            uniqueItems: true
            items: {$ref: "#/definitions/positive"}
          edge_sphere_mm: {$ref: "#/definitions/length_mm"}
          templates:
            type: array
            minItems: 1
            items:
              type: object
              additionalProperties: false
              required: [length_mm, width_mm, thickness_mm, core_spheres, edge_spheres]
              properties:
                length_mm: {$ref: "#/definitions/length_mm"}
                width_mm: {$ref: "#/definitions/length_mm"}
                thickness_mm: {$ref: "#/definitions/length_mm"}
                core_spheres: {type: integer, minimum: 1, maximum: 100}
                edge_spheres: {type: integer, minimum: 0, maximum: 100}
