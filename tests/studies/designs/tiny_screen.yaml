description: A tiny screen of the contact model on one preliminary cell.
motivation: test
kind: screen
stages: [preliminary]
config:
  preliminary:
    shapes: [square]
    sieve_configs: [flat]
    particle_counts: [200]
    stroke_angles_deg: [90]
    render_case: {shape: square, sieve_config: flat, n_particles: 200, stroke_angle_deg: 90}
design:
  method: morris
  seed: 1
  trajectories: 2
  levels: 4
  factors:
    preliminary.restitution: {range: [0.1, 0.6]}
    preliminary.rolling_friction: {range: [0.0, 0.1]}
    preliminary.wall_friction: {range: [0.3, 0.7]}
