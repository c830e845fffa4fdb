description: The sieve box's retained count as our first reading (the undersize below the counting plane) against the baseline's manual count (every undersize particle below the sieve's plane).
kind: compare
motivation: >-
  Section 2.2: "In order not to count the particles which pass back through the sieve a manual
  count will be done once the simulation has ended." Our retained is the undersize below the
  counting plane at the end, a subset of the passed; the thesis's retained exceeds its passed in
  26 of 168 cases, mostly at 0-15 deg. Counted below the sieve's plane (apertures and funnels
  included, the baseline since this study decided it), can ours? This study is the first
  reading, run against that baseline.
stages: [preliminary]
config:
  preliminary:
    shapes: [square]
    sieve_configs: [flat, extruded]
    particle_counts: [200, 600]
    stroke_angles_deg: [0, 15, 90]
    retained_count: plane
    render_case: {shape: square, sieve_config: flat, n_particles: 600, stroke_angle_deg: 15}
