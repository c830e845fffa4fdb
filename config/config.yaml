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
  demo:
    particle_count_scale: 0.25
    simulated_time_scale: 0.5
    replicates: 3
    calibration_points: 5
  smoke:
    particle_count_scale: 0.05
    simulated_time_scale: 0.1
    replicates: 1
    calibration_points: 3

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

# Theory: Equations 1-10, no simulation.
theory:
  # Section 2.3.5: the one-impact probability of a 6 mm sphere through the experiment sieves.
  probability:
    aperture_mm: 8.0               # Section 2.3.5: cut size L_A
    particle_mm: 6.0               # Section 2.3.5: d_p (all particles 6 mm)
    bar_mm: 2.0                    # Section 2.3.5: d_w, the bar between apertures
    angle_deg: 45.0                # Section 2.3.5: theta, the largest deflecting angle
    aspect_ratio: 3.0              # Section 1.4.8: long side 3x the short side (Eq. 3, 5)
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
  aperture_mm: 4.0                                       # Section 2.2.2.2: cut size A
  restitution: 0.3                                       # Table 4
  friction: 0.5                                          # Table 4
  density_kg_m3: 2500                                    # Table 4
  poisson_ratio: 0.45                                    # Table 4
  timestep_s: 5.0e-6                                     # Table 4, Section 2.2.4
  gravity_m_s2: 0.0                                      # Table 4
  frequency_hz: 16.0                                     # Section 2.2.1: 8 strokes in 0.5 s
  stroke_amplitude_mm: 28.3                              # Section 2.2.1: 20 mm + 20 mm at 45 deg
  simulated_time_s: 0.5                                  # Section 2.2.1

# The vertical-tube experiment in DEM (Sections 2.3, 2.4, Table 11).
tube:
  pellet_count: 50                                       # Section 2.3.1, step 3
  iron_ore_count: 200                                    # Section 2.3.1, step 3
  timestep_s: 1.95e-5                                    # Section 2.4.1.5, Table 11
  simulated_time_s: 0.39                                 # Section 2.4.3
  drop_height_m: 2.2                                     # Section 2.3.1
  impact_speed_m_s: 6.26                                 # Section 3.3.2
  sieve_distance_mm: 130.0                               # Section 2.3.1: tube centre to sieve
  deflector_angle_deg: 45.0                              # Section 2.3.1
  restitution_range: [0.1, 0.9]                          # Section 2.4.1.6
  friction_range: [0.1, 0.9]                             # Section 2.4.1.6

# The zero-g space case (Section 2.5).
space:
  particle_count: 100                                    # Section 2.5.2
  insertion_speed_m_s: 0.15                              # Section 2.5.2 (z)
  sieve_speed_m_s: 1.0                                   # Section 2.5.2 (x)
  chamber_mm: 200.0                                      # Section 2.5.2: square tube
  parameters: thesis                                     # thesis (Table 10) | calibrated
