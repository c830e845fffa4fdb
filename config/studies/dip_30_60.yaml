description: The passed % between 30 and 60 deg every 5 deg, at 600 and 1800 particles, 3 seeds.
kind: compare
motivation: >-
  Section 4.2 finds a dip in the passed % between 30 and 60 deg that it does not explain: is it
  larger than the spread between seeds?
stages: [preliminary]
config:
  preliminary:
    shapes: [square, rectangular]
    sieve_configs: [flat]
    particle_counts: [600, 1800]
    stroke_angles_deg: [30, 35, 40, 45, 50, 55, 60]
  presets:
    thesis: {replicates: 3}
