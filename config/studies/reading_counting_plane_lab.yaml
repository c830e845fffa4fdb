description: The sieve box's counting plane at a height fixed in the lab instead of moving with the box.
kind: compare
motivation: >-
  Section 2.2: "A surface (later referred to as the counting plane) positioned on the other side
  of the mesh will count the number of particles which pass through the mesh"; it does not say
  whether it strokes with the box. Fixed in the lab, the box moves past it by the stroke's
  vertical part, which grows with the stroke angle, where we pass too few at 1800 particles.
stages: [preliminary]
config:
  preliminary:
    shapes: [square]
    sieve_configs: [flat]
    particle_counts: [200, 1800]
    stroke_angles_deg: [0, 45, 90]
    counting_plane_frame: lab
    render_case: {shape: square, sieve_config: flat, n_particles: 1800, stroke_angle_deg: 45}
