description: The sieve box's particle count read as the count of each of the four sizes (four times as many particles), at 600.
kind: compare
motivation: >-
  Section 4.2: "The simulations with 600 and 1800 particles showed that the sieve box was so full
  that the particles formed a bed that was 3 - 5 particles high". From 600 particles in all the
  box's floor holds a bed under one mean diameter high; from 600 of each size about 2.3. Does
  that reading bring our 600-particle cells nearer Appendix E's, or farther?
stages: [preliminary]
config:
  preliminary:
    shapes: [square]
    sieve_configs: [flat]
    particle_counts: [600]
    stroke_angles_deg: [0, 45, 90]
    particle_count_per: size_class
    render_case: {shape: square, sieve_config: flat, n_particles: 600, stroke_angle_deg: 45}
