description: >-
  A Morris screen of the preliminary grid's unstated contact parameters and readings on the
  cell where we differ most from Appendix E (1800 particles at 90 deg, square and rectangular
  flat), with controls at 200 and 600 particles.
motivation: >-
  At 1800 particles and steep strokes our grid passes 18.6 pp fewer than Appendix E (square
  flat 90 deg: 27% against 57%), and seven one-at-a-time readings moved the cell by at most
  6 pp. Table 4 gives one restitution (0.3) and one friction (0.5) for every contact and no
  rolling friction, Section 2.4.1 takes rolling friction and Young's modulus from the
  literature, and Section 2.2.1's "28.3 mm" may be the total travel rather than the
  amplitude. Which of these can move the 1800-particle, 90 deg cell by the gap while the
  controls keep their agreement, alone or through interactions (Morris's sigma)? The time
  step is a numerical control: it should show no effect.
kind: screen
stages: [preliminary]
config:
  preliminary:
    shapes: [square, rectangular]
    sieve_configs: [flat]
    particle_counts: [200, 600, 1800]
    stroke_angles_deg: [90]  # the largest gap; 75 deg too would cost 2x (sievedem plan)
    render_case: {shape: square, sieve_config: flat, n_particles: 1800, stroke_angle_deg: 90}
design:
  method: morris
  seed: 20261223
  trajectories: 3
  levels: 4
  factors:
    preliminary.restitution: {range: [0.1, 0.6]}
    preliminary.wall_restitution: {range: [0.1, 0.6]}
    preliminary.friction: {range: [0.2, 0.8]}
    preliminary.wall_friction: {range: [0.2, 0.8]}
    preliminary.rolling_friction: {range: [0.0, 0.1]}
    preliminary.youngs_modulus_pa: {range: [5.0e+6, 5.0e+7], log: true}
    preliminary.stroke_amplitude_mm: {choices: [28.3, 14.15]}
    preliminary.timestep_s: {choices: [5.0e-6, 2.5e-6]}
