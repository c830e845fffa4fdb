description: The sieve box under gravity from zero to the Earth's, on the square and rectangular flat sieves.
kind: compare
motivation: >-
  Does multiple-impact sieving in the sieve box work as well in zero gravity as in the Moon's,
  Mars's and the Earth's gravity (Section 5.2: "multiple impact sieving in zero gravity"), or
  does gravity, which carries undersize particles back to the sieve, matter?
stages: [preliminary]
config:
  preliminary:
    shapes: [square, rectangular]
    sieve_configs: [flat]
    particle_counts: [200]
    stroke_angles_deg: [0, 45, 90]
    render_case: {shape: square, sieve_config: flat, n_particles: 200, stroke_angle_deg: 45}
  presets:
    thesis: {replicates: 3}
sweep:
  key: preliminary.gravity_m_s2
  values: [0.0, 1.62, 3.71, 9.81]
