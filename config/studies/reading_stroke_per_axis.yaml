description: The sieve box's stroke read as 20 mm along each axis it uses, not 28.3 mm along the stroke at every angle.
kind: compare
motivation: >-
  Section 2.2.1: "the amplitude of the stroke was tested to be 28.3 mm (20 mm in the x- and
  y-directions)". We stroke 28.3 mm at every angle; read per axis it is 20 mm at 0 and 90 deg
  and 28.3 mm at 45 deg. Which one matches the steep strokes at 1800 particles?
stages: [preliminary]
config:
  preliminary:
    shapes: [square]
    sieve_configs: [flat]
    particle_counts: [200, 1800]
    stroke_angles_deg: [0, 45, 90]
    stroke_axis_amplitude_mm: 20.0
    render_case: {shape: square, sieve_config: flat, n_particles: 1800, stroke_angle_deg: 45}
