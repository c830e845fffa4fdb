$schema: "https://json-schema.org/draft/2020-12/schema"
title: sievedem configuration
description: >
  The whole study's parameters. Every key has a type and a range; unknown keys are rejected.
type: object
additionalProperties: false
required: [fidelity, presets, materials, particle_types, theory, drop_test, preliminary, tube, space]

definitions:
  positive:
    type: number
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
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 0.5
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
    required: [particle_count_scale, simulated_time_scale, replicates, calibration_points]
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

properties:
  fidelity:
    description: cost preset
    type: string
    enum: [thesis, demo, smoke]
    default: thesis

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
        required: [aperture_mm, particle_mm, bar_mm, angle_deg, aspect_ratio]
        properties:
          aperture_mm: {$ref: "#/definitions/positive"}
          particle_mm: {$ref: "#/definitions/positive"}
          bar_mm:
            type: number
            minimum: 0
          angle_deg:
            type: number
            minimum: 0
            exclusiveMaximum: 90
          aspect_ratio:
            type: number
            minimum: 1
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

  preliminary:
    type: object
    additionalProperties: false
    required: [shapes, sieve_configs, particle_counts, stroke_angles_deg, particle_diameters_mm,
               aperture_mm, restitution, friction, density_kg_m3, poisson_ratio, timestep_s,
               gravity_m_s2, frequency_hz, stroke_amplitude_mm, simulated_time_s]
    properties:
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
      aperture_mm: {$ref: "#/definitions/positive"}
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

  tube:
    type: object
    additionalProperties: false
    required: [pellet_count, iron_ore_count, timestep_s, simulated_time_s, drop_height_m,
               impact_speed_m_s, sieve_distance_mm, deflector_angle_deg, restitution_range,
               friction_range]
    properties:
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
      restitution_range:
        type: array
        minItems: 2
        maxItems: 2
        items: {$ref: "#/definitions/restitution"}
      friction_range:
        type: array
        minItems: 2
        maxItems: 2
        items: {$ref: "#/definitions/friction"}

  space:
    type: object
    additionalProperties: false
    required: [particle_count, insertion_speed_m_s, sieve_speed_m_s, chamber_mm, parameters]
    properties:
      particle_count: {$ref: "#/definitions/particle_count"}
      insertion_speed_m_s: {$ref: "#/definitions/positive"}
      sieve_speed_m_s: {$ref: "#/definitions/positive"}
      chamber_mm: {$ref: "#/definitions/positive"}
      parameters:
        type: string
        enum: [thesis, calibrated]
