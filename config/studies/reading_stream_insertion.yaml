description: The sieve box's particles inserted as a stream over one or four strokes instead of all at once.
kind: compare
motivation: >-
  Section 2.2: the particles are "randomly inserted in the top half of the box (via the insertion
  plane which uses a defined input velocity)". We insert all at once; does a stream through a
  plane under the lid change passing at 1800 particles and steep strokes, where we pass too few
  (docs/why-we-differ.md)?
stages: [preliminary]
config:
  preliminary:
    shapes: [square]
    sieve_configs: [flat]
    particle_counts: [200, 1800]
    stroke_angles_deg: [0, 45, 90]
    render_case: {shape: square, sieve_config: flat, n_particles: 1800, stroke_angle_deg: 45}
sweep:
  key: preliminary.insertion_window_s
  values: [0.0625, 0.25]
