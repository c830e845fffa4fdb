description: A lunar regolith simulant (density 2900 kg/m^3, Poisson's ratio 0.5, friction 0.633, restitution 0.3) in place of the preliminary spheres' material and the space case's iron ore's; 3 seeds.
kind: compare
motivation: >-
  Section 5.2, seventh recommendation: "Different materials should be analysed". One mineral
  other than the thesis's four, a lunar regolith simulant, with its sources in config/README.md
  ("Study other_material"): particle density and Poisson's ratio from Mlynarczyk, Kolusz and
  Gallina (2023), sliding friction from Zhou et al. (2024); neither gives one restitution, so
  the preliminary grid's 0.3 (Table 4) is kept, inside the range the first samples (0.1-0.4).
  The shapes stay: the preliminary box's spheres and the space case's iron-ore clumps, whose
  cells keep the name iron_ore. Young's modulus stays the thesis's 5 MPa. In zero gravity and
  without cohesion, does the material change what passes?
stages: [preliminary, space]
config:
  preliminary:
    shapes: [square, circular]
    sieve_configs: [flat, extruded]
    particle_counts: [200, 600]
    stroke_angles_deg: [0, 45, 90]
    density_kg_m3: 2900
    poisson_ratio: 0.5
    friction: 0.633
    restitution: 0.3
    render_case: {shape: square, sieve_config: flat, n_particles: 600, stroke_angle_deg: 45}
  particle_types:
    iron_ore: {density_kg_m3: 2900, poisson_ratio: 0.5}
  space:
    parameters:
      iron_ore: {restitution: 0.3, friction: 0.633}
  presets:
    thesis: {replicates: 3}
