# sievedem: the whole study as the thesis ran it.
# Every value names the thesis section or table it comes from. config/README.md explains each key.
# SI units inside the simulations; the unit of each value is in its name.

fidelity: thesis                   # thesis | demo | smoke: cost preset, see `presets` below

# What a preset may change: cost only, never physics (config/README.md, "Fidelity presets").
presets:
  thesis:
    particle_count_scale: 1.0      # the thesis's particle counts (Sections 2.2.3, 2.3.1, 2.5.2)
    simulated_time_scale: 1.0      # the thesis's simulated times (Sections 2.2.1, 2.4.3)
    replicates: 1                  # the thesis ran every case once
    calibration_points: 9          # 0.1 ... 0.9 in steps of 0.1 (Section 2.4.1.6)
    calibration_particle_types: [yellow_pellet, white_pellet, steel_pellet, iron_ore]  # Table 10
    calibration_compare_methods: false  # calibration.method only
  demo:
    particle_count_scale: 0.25
    simulated_time_scale: 1.0      # all 8 strokes: curves comparable with Appendix E's
    replicates: 1
    calibration_points: 5
    calibration_particle_types: [yellow_pellet]
    calibration_compare_methods: true
    stroke_angles_deg: [0, 45, 90] # 3 of the 7 angles: both ends and Figure 22's 45 deg
  smoke:
    particle_count_scale: 0.05
    simulated_time_scale: 0.02
    replicates: 1
    calibration_points: 5
    calibration_particle_types: [yellow_pellet]
    calibration_compare_methods: false

# Material constants shared by every stage.
materials:
  youngs_modulus_pa: 5.0e+6        # Tables 4 and 11
  gravity_m_s2: 9.81               # Table 11 (the preliminary and space cases use 0: Table 4)

# The four particle types of the vertical-tube experiment and the space case (Table 11).
particle_types:
  yellow_pellet:
    diameter_mm: 6.0               # Section 2.3.4, Table 8
    density_kg_m3: 1017            # Table 11 (Table 8: 1016.82)
    poisson_ratio: 0.3             # Table 11 (estimated from iron ore)
    restitution_measured: 0.9      # Table 6 (on the VRN500 plate), Table 11
    friction_measured: 0.43        # Table 7, Table 11
  white_pellet:
    diameter_mm: 6.0               # Section 2.3.4, Table 8
    density_kg_m3: 2211            # Table 11 (Table 8: 2210.49)
    poisson_ratio: 0.3             # Table 11
    restitution_measured: 0.74     # Table 6, Table 11
    friction_measured: 0.42        # Table 7, Table 11
  steel_pellet:
    diameter_mm: 6.0               # Section 2.3.4, Table 8
    density_kg_m3: 3183            # Table 11 (Table 8: 3183.10)
    poisson_ratio: 0.3             # Table 11
    restitution_measured: 0.67     # Table 6, Table 11
    friction_measured: 0.46        # Table 7, Table 11
  iron_ore:
    diameter_mm: 0.56              # Section 2.4.1.5: smallest sphere of the multi-sphere clumps
    density_kg_m3: 3280            # Section 2.4.1.4, Table 11
    poisson_ratio: 0.283           # Section 2.4.1.5 (Li et al., 2017), Table 11
    restitution_measured: 0.56     # Table 6, Table 11
    friction_measured: 0.71        # Table 7, Table 11
    mass_monte_carlo_points: 200000   # our choice: LIGGGHTS's ntry per clump, +-0.2% on its mass (config/README)

# Theory: Equations 1-10, no simulation.
theory:
  # Section 2.3.5: the one-impact probability of a 6 mm sphere through the experiment sieves.
  # L_A, d_w and the 3:1 aspect are the experiment sieves' (geometry.experiment_sieves).
  probability:
    particle_mm: 6.0               # Section 2.3.5: d_p (all particles 6 mm)
    angle_deg: 45.0                # Section 2.3.5: theta, the largest deflecting angle
  # Equation 10 inputs.
  rayleigh:
    shear_modulus_pa: 2.0e+6       # Sections 2.2.4 and 2.4.1.5: G_p = 2 MPa
    preliminary_sphere:            # the smallest preliminary sphere
      diameter_mm: 2.0             # Section 2.2.4: d_p = 0.002 m
      density_kg_m3: 2500          # Section 2.2.4, Table 4
      poisson_ratio: 0.25          # Section 2.2.4 uses 0.25 in Eq. 10 (Table 4 lists 0.45)

# Virtual drop test (Section 2.4.1.1, Eq. 8): a single sphere dropped on a steel plane.
drop_test:
  particle_types: [yellow_pellet, white_pellet, steel_pellet]   # the pellets of Table 6
  drop_height_mm: 20.0             # Section 2.4.1.1: dropped from 12-20 mm
  timestep_s: 1.95e-5              # Section 2.4.1.5, Table 11
  simulated_time_s: 0.2            # long enough for the first rebound apex (about 0.13 s)
  plate_poisson_ratio: 0.3         # steel plate: the pellets' value (Table 11 footnote)

# The 168-case preliminary grid in the zero-g sieve box (Section 2.2, Table 4).
preliminary:
  shapes: [square, rectangular, circular, oval]          # Section 2.2.2.2
  sieve_configs: [flat, extruded]                        # Section 2.2.2.1
  particle_counts: [200, 600, 1800]                      # Section 2.2.3
  stroke_angles_deg: [0, 15, 30, 45, 60, 75, 90]         # Section 2.2.1, Figure 12
  particle_diameters_mm: [2.0, 3.0, 5.0, 6.0]            # Section 2.2.3, 25% each by number
  restitution: 0.3                                       # Table 4
  friction: 0.5                                          # Table 4
  wall_restitution: null                                 # ours: null = restitution (Table 4 gives one)
  wall_friction: null                                    # ours: null = friction (Table 4 gives one)
  rolling_friction: 0.0                                  # Table 4 names none (2.4.1: "from literature")
  wall_rolling_friction: null                            # ours: null = rolling_friction
  youngs_modulus_pa: null                                # ours: null = materials.youngs_modulus_pa
  density_kg_m3: 2500                                    # Table 4
  poisson_ratio: 0.45                                    # Table 4
  timestep_s: 5.0e-6                                     # Table 4, Section 2.2.4
  gravity_m_s2: 0.0                                      # Table 4
  frequency_hz: 16.0                                     # Section 2.2.1: 8 strokes in 0.5 s
  stroke_amplitude_mm: 28.3                              # Section 2.2.1: 20 mm + 20 mm at 45 deg
  simulated_time_s: 0.5                                  # Section 2.2.1
  insertion_velocity_m_s: [0.0, 0.0, -1.2]               # ours: from preliminary_insertion_sweep
  neighbor_skin_mm: 2.0                                  # our choice: the fastest of 1, 2, 4, 6 mm (liggghts-facts)
  contact_interval_s: 2.5e-4                             # our choice: particles near the sieve sampled
  frame: box                                             # our choice: box (inertial force) | lab (moving meshes)
  # Readings of the thesis's words, each tested by a study (docs/why-we-differ.md):
  insertion_window_s: 0.0                                # Section 2.2: 0 all at once | > 0 a stream over s
  counting_plane_frame: box                              # Section 2.2: box (moves with it) | lab (height fixed)
  stroke_axis_amplitude_mm: null                         # Section 2.2.1: null (28.3 along the stroke) | 20 per axis
  retained_count: below_sieve                            # Section 2.2: the "manual count" (decided) | plane
  particle_count_per: all                                # Section 4.2's bed: all sizes | size_class
  allow_invalid_cases: false                             # oversize below / lost particles fail
  max_lost_pct: 1.0                                      # our choice: pinched through a wall, counted
  max_oversize_below_pct: 1.0                            # our choice: squeezed through a slot, counted
  render_case: {shape: square, sieve_config: flat, n_particles: 1800, stroke_angle_deg: 45}  # Figure 22

# The sweep that sets preliminary.insertion_velocity_m_s: the speed toward the sieve
# at which the first-stroke share of the screened particles, pooled over this small set, is
# Section 5's "approximately 20% - 25%". Its own target: `snakemake -j2 insertion_sweep`.
preliminary_insertion_sweep:
  speeds_m_s: [0.1, 0.5, 1.0, 1.2, 2.0]                  # our choice: the range, and the choice
  shapes: [square, rectangular, circular, oval]          # our choice: every shape,
  sieve_configs: [flat, extruded]                        # both configurations (Section 5 averages)
  particle_counts: [200]                                 # the cheapest count
  stroke_angles_deg: [0, 45, 90]                         # both ends of the range and the middle
  target_first_stroke_share_pct: [20.0, 25.0]            # Section 5 (conclusions)

# The vertical-tube experiment in DEM (Sections 2.3, 2.4, Table 11).
tube:
  pellet_count: 50                                       # Section 2.3.1, step 3
  iron_ore_count: 200                                    # Section 2.3.1, step 3
  timestep_s: 1.95e-5                                    # Section 2.4.1.5, Table 11
  simulated_time_s: 0.39                                 # Section 2.4.3
  drop_height_m: 2.2                                     # Section 2.3.1
  impact_speed_m_s: 6.26                                 # Section 3.3.2
  min_simulated_time_s: 0.39                             # release window + 0.1 s (first contacts: 0.08 s)
  release_window_s: 0.29                                 # Section 2.4.3: the 0.39 s run less the last one's 0.1 s
  release_extrude_mm: 30.0                               # insertion volume above the release face
  neighbor_skin_mm: 6.0                                  # measured: 4x less CPU than 2 mm for pellets (config/README)
  track_interval_s: 0.001                                # body positions every 1 ms (one chance)
  sieves: [square, rectangular, circular, oval]          # Section 2.3.1, Table 12
  flight_plane_mm: 70.0                                  # our choice: flight angle taken here (x)
  counting: end                                          # Section 2.3.1 step 4: counted at the end
  insertion_orientation: random                          # our choice (Section 3.2.2: it matters): random | template

# Calibration of restitution and friction against the tube experiment's batch drops
# (Section 2.4.1.6, Appendix D).
calibration:
  method: adaptive                                       # our choice: grid (reference) | adaptive
  restitution_range: [0.1, 0.9]                          # Section 2.4.1.6
  friction_range: [0.1, 0.9]                             # Section 2.4.1.6
  adaptive_keep: 1                                       # our choice: best pairs refined per round
  confirm: {pairs: 2, replicates: 3}                     # our choice: the best 2 rerun, 3 seeds pooled
  heldout_seeds: 3                                       # our choice: fresh seeds at the selected pairs
  region: {seeds: 1, extra_seeds: 2, uncertain_p: [0.01, 0.2]}  # our choice (config/README.md)
  # the calibrate study's posterior (sievedem.calibrate, docs/calibration.md): pairs of batch drops
  # on every sieve (4 tube cases each), the first spread by a Halton sequence, then rounds chosen
  # where the posterior is and the surrogate is unsure; draws carried into the tube and space case
  posterior: {budget_pairs: 15, initial_pairs: 7, batch_pairs: 4, draws: 20, seed: 2026, credible: 0.95, grid_points: 41}  # our choice (config/README.md)

# The zero-g space case (Section 2.5).
space:
  particle_count: 100                                    # Section 2.5.2
  insertion_speed_m_s: 0.15                              # Section 2.5.2 (z)
  insertion_spin_rad_s: [0.0, 0.0, 0.0]                  # Section 3.4: none (LIGGGHTS "could not")
  sieve_speed_m_s: 1.0                                   # Section 2.5.2 (x)
  gravity_m_s2: 0.0                                      # Section 2.5: zero gravity (along -z)
  parameters: thesis                                     # thesis (Table 10) | calibrated
  sieves: [square, rectangular, circular, oval]          # Section 2.5.3, Table 12
  timestep_s: 1.95e-5                                    # Table 11 (as the tube case)
  insertion_window_s: 0.4                                # Section 2.5.2: inserted while the plate approaches
  fill_time_s: 0.77                                      # Section 2.5.2: they meet in the middle (config/README)
  neighbor_skin_mm: 3.0                                  # measured: the fastest of 2, 3, 6 mm (config/README)
  allow_invalid_cases: true                              # a body knocked back into the duct is counted apart

# The chance of each iron-ore clump through one space-case aperture by Monte Carlo on its
# geometry (Section 5.2, sixth recommendation; no LIGGGHTS): study irregular_probability.
passing_monte_carlo:
  samples: 20000                   # our choice: random meetings per clump, sieve and angle
  approach_angles_deg: [90.0, 81.5]  # normal, and Section 2.5's "approximately 81.5 deg"
  seed: 20261218                   # our choice: the Monte Carlo's random seed

# The longest one LIGGGHTS case may run, in minutes, before it is killed and fails (its rule's
# `runtime` resource, which the SLURM profile also requests): about 5x the slowest case of each
# stage at thesis fidelity in bench/ and results/benchmarks/.
case_runtime_min:
  drop_test: 5                     # our choice: thesis fidelity takes about 1 s
  preliminary: 15                  # our choice: up to about 150 s (extruded, 1800 particles)
  tube: 5                          # our choice: up to about 10 s (iron ore, batch)
  space: 5                         # our choice: up to about 20 s

# How the reproduction summary reads ours beside the thesis (results/tables/reproduction_summary.csv).
reproduction:
  # A cell's seed-to-seed variance over the binomial's (counting's), for the coverage of a
  # thesis value by one seed a cell on each side: the baseline runs one seed a cell, so it is
  # measured where seeds were repeated (config/README.md, "Reproduction").
  seed_dispersion:
    preliminary_passed: 1.30       # dip_30_60, thesis fidelity, 1800 particles: SD 1.14 x binomial
    preliminary_retained: 1.69     # the same cells: SD 1.30 x binomial

# Figures (matplotlib): presentation only, so editing this reruns figure rules and nothing else.
figures:
  dpi: 130                                               # our choice: resolution of every chart

# All geometry, generated by workflow/rules/geometry.smk (trimesh) into results/geometry/.
# Lengths in mm here, metres in the STL files. Layouts: apertures tile a field as densely as
# `pitch_mm` (x, y) allows, `margin_mm` inside its edge; `stagger` shifts every other row by
# half a pitch. Pitches are this pipeline's choice, made to meet the thesis's open areas.
geometry:
  circle_segments: 12              # sides of a circular aperture's polygon (incircle = cut size)
  ellipse_segments: 20             # sides of an oval aperture's polygon (minor axis = cut size)
  min_triangle_angle_deg: 5.0      # target; LIGGGHTS refuses angles below its curvature (0.256 deg)
  preliminary_sieves:              # Section 2.2.2, Figures 15-20, Tables 2 and 3
    plate_mm: [200.0, 100.0]       # Section 2.2.1: the sieve box's length x width
    cut_size_mm: 4.0               # Section 2.2.2.2: A
    aspect_ratio: 3.0              # Section 2.2.2.2: long side 3A (rectangle, oval)
    long_axis: x                   # our choice: the long side along the box's 200 mm length
    taper:                         # Section 2.2.2.2, Figure 15: the extruded apertures
      height_mm: 4.0               # H
      wall_angle_deg: 10.0         # theta; top opening A + 2 H tan(theta) = 5.411 mm
    layouts:
      flat:                        # Table 2/3 flat: 42.2 / 40.6 / 41.8 / 42.2 %
        square: {pitch_mm: [6.0, 6.0], stagger: false, margin_mm: 1.0}          # Table 2
        rectangular: {pitch_mm: [15.0, 7.5], stagger: false, margin_mm: 1.0}    # Table 2
        circular: {pitch_mm: [6.0, 4.8], stagger: true, margin_mm: 1.0}         # Table 2
        oval: {pitch_mm: [12.3, 7.0], stagger: false, margin_mm: 1.0}           # Table 2
      extruded:                    # Table 2 top 49.5 / 61.3 / 46.0 / 61.3 %, Table 3 bottom
        square: {pitch_mm: [7.6, 7.6], stagger: false, margin_mm: 1.0}          # Tables 2, 3
        rectangular: {pitch_mm: [15.0, 7.5], stagger: false, margin_mm: 1.0}    # Tables 2, 3
        circular: {pitch_mm: [7.0, 7.0], stagger: false, margin_mm: 1.0}        # Tables 2, 3
        oval: {pitch_mm: [13.8, 6.1], stagger: true, margin_mm: 1.0}            # Tables 2, 3
  experiment_sieves:               # Section 2.3.2, Appendices A-B, Table 5
    field_mm: [170.0, 170.0]       # Appendix A: the 170 x 170 mm perforated field
    plate_mm: [230.0, 230.0]       # Appendix A: 230 mm inner box face, a solid frame around it
    cut_size_mm: 8.0               # Section 2.3.5: L_A
    bar_mm: 2.0                    # Section 2.3.5: d_w, the narrowest bar between apertures
    aspect_ratio: 3.0              # Section 1.4.8 (Eq. 3, 5)
    long_axis: y                   # Section 4.4: long axis vertical (y of the plate = up)
    layouts:                       # Table 5: 50.00 / 52.00 / 50.44 / 51.31 %
      square: {pitch_mm: [10.0, 10.0], stagger: false, margin_mm: 11.0}         # Appendix A: 15 x 15
      rectangular: {pitch_mm: [10.0, 26.0], stagger: false, margin_mm: [21.0, 8.0]}  # Table 5: 13 x 6
      circular: {pitch_mm: [10.0, 8.67], stagger: true, margin_mm: 5.0}         # Figure 30: staggered
      oval: {pitch_mm: [10.0, 26.0], stagger: false, margin_mm: 5.0}            # Figure 30: rows, columns
  space_sieves:                    # Section 2.5.3, Appendix C, Table 12
    plate_mm: [200.0, 200.0]       # Section 2.5.2: the chamber's cross-section
    reference_plate_mm: [250.0, 250.0]  # Table 12: % of a 250 x 250 mm plate (0.02067 / 33.08 %)
    cut_size_mm: 8.0               # as the experiment sieves (Section 2.5.3)
    bar_mm: 2.0                    # as the experiment sieves
    aspect_ratio: 3.0              # Section 1.4.8
    long_axis: y                   # as the experiment sieves
    layouts:                       # Table 12: 33.08 / 32.26 / 32.09 / 32.09 %
      square: {pitch_mm: [10.0, 10.0], stagger: false, margin_mm: 10.0}         # Table 12
      rectangular: {pitch_mm: [10.0, 26.0], stagger: false, margin_mm: [25.0, 5.0]}  # Table 12: 15 x 7
      circular: {pitch_mm: [10.0, 8.67], stagger: true, margin_mm: 5.0}         # Table 12
      oval: {pitch_mm: [10.0, 26.0], stagger: false, margin_mm: 5.0}            # Table 12
  sieve_box:                       # Section 2.2.1, Figures 13-14
    size_mm: [200.0, 100.0, 200.0] # length x width x height; sieve at mid-height
    counting_gap_mm: 1.0           # counting plane this far below the sieve's lowest point
  tube_rig:                        # Section 2.3.1, Figure 27, Appendix A
    box_inner_mm: [230.0, 230.0]   # Appendix A: inner cross-section (y x z) at the sieve face
    box_back_mm: 100.0             # our choice: back wall this far behind the tube axis
    sieve_distance_mm: 130.0       # Section 2.3.1: tube centre to sieve
    tube_diameter_mm: 50.0         # our assumption (not given in the thesis)
    tube_length_mm: 300.0          # our choice: drawn stub; the 2.2 m drop is not simulated
    deflector_mm: [230.0, 325.0]   # our inference: the box's width (y) x up the slope to the back wall
    deflector_lower_edge_mm: [130.0, -115.0]  # Section 3.2.2: its lower edge at the sieve's (x, z)
    deflector_angle_deg: 45.0      # Section 2.3.1
    counting_gap_mm: 10.0          # counting plane this far behind the sieve
    return_gap_mm: 12.0            # our choice: a particle back through this plane had its chance
    release_height_mm: 70.0        # our choice: release this far above where the tube axis meets the deflector
    catch_depth_mm: 100.0          # closed catch box behind the sieve (no particle leaves)
  zero_g_chamber:                  # Section 2.5.2, Figure 45
    cross_section_mm: 200.0        # Section 2.5.2: 200 x 200 mm square tube along x
    sieve_start_mm: 50.0           # our choice: x of the sieve plate at t = 0
    inlet_mm: [200.0, 300.0]       # our choice: x span of the side entry in the floor
    inlet_depth_mm: 30.0           # our choice: duct below the floor, the insertion volume
    counting_plane_mm: 550.0       # our choice: x of the counting plane
    trap_length_mm: 100.0          # our choice: straight tube beyond the counting plane
    trap_segments: 24              # facets of the curved end (a half cylinder, Figure 45)
  iron_ore:                        # Sections 2.4.1.3, 2.4.1.5, 2.4.2, Table 19
    scales: [1.0, 1.25, 1.5, 2.0]  # Section 2.4.2
    edge_sphere_mm: 0.56           # Section 2.4.1.5: the smallest sphere of the clumps
    # Slabs: a chain of core spheres (diameter = thickness) spanning the length, and small edge
    # spheres widening it; sized to Table 19's scale-1 min and max bounding spheres.
    templates:
      - {length_mm: 4.87, width_mm: 4.2, thickness_mm: 3.20, core_spheres: 3, edge_spheres: 3}  # Table 19 #1
      - {length_mm: 4.92, width_mm: 3.4, thickness_mm: 2.38, core_spheres: 4, edge_spheres: 4}  # Table 19 #2
      - {length_mm: 5.26, width_mm: 4.6, thickness_mm: 3.72, core_spheres: 3, edge_spheres: 3}  # Table 19 #3
