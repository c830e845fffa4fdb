# 3 seeds of every N = 200 preliminary case at thesis fidelity (the thesis ran one).
presets:
  thesis:
    replicates: 3
preliminary:
  particle_counts: [200]
  render_case: {shape: square, sieve_config: flat, n_particles: 200, stroke_angle_deg: 45}
