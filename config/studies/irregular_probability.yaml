description: Each iron-ore clump's chance through one space-case aperture, by Monte Carlo on its geometry (no LIGGGHTS).
motivation: >-
  Section 5.2 (sixth recommendation): "a more rigorous statistical approach" to the passing
  probability of irregular particles, which Table 20 bounds only by the clumps' min and max
  bounding spheres. Random positions and orientations of each clump against one aperture of
  each space-case sieve, at normal incidence and at the space case's approximately 81.5 deg.
kind: computed
config:
  passing_monte_carlo:
    samples: 20000
