description: The space case's iron ore at our calibrated restitution and friction (0.9, 0.8) instead of Table 10's (0.2, 0.7).
kind: compare
motivation: >-
  Table 21's iron ore used Table 10's pair, e 0.2 and mu 0.7, which our calibration against
  the tube experiment rejects (p = 0.0014, docs/calibration.md); it selects e 0.9, mu 0.8 (a
  fit), and allows e 0.6-0.9, mu 0.4-0.9. Does the iron ore's screening in the space case
  depend on the pair? 3 seeds; the pellets keep Table 10's pairs.
stages: [space]
config:
  space:
    parameters:
      iron_ore: {restitution: 0.9, friction: 0.8}
  presets:
    thesis: {replicates: 3}
