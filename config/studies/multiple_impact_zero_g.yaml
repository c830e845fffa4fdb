description: The sieve box in zero gravity for 8, 16 and 32 strokes, on the square and rectangular flat sieves at 200 particles.
kind: compare
motivation: >-
  Section 5.2 (fourth recommendation): investigate multiple-impact sieving in zero gravity
  further. Section 5: the sieve box reached "up to 91% efficiency in only eight strokes". Does
  passing in zero gravity keep rising with more strokes, toward what the same box reaches under
  the Earth's gravity in eight (study zero_gravity_box)?
stages: [preliminary]
config:
  preliminary:
    shapes: [square, rectangular]
    sieve_configs: [flat]
    particle_counts: [200]
    stroke_angles_deg: [0, 45, 90]
    render_case: {shape: square, sieve_config: flat, n_particles: 200, stroke_angle_deg: 45}
    # 32 strokes give a 5 mm sphere time to squeeze through a rectangular slot: at thesis
    # fidelity one case of seeds 100-102 had 3 oversize below (the limit 1% of 200 is 2), so
    # such a case is kept and its oversize counted (oversize_below_count), as tonnage does
    allow_invalid_cases: true
  presets:
    thesis: {replicates: 3}
sweep:
  key: preliminary.simulated_time_s
  values: [0.5, 1.0, 2.0]
