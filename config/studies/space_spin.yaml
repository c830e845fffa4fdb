description: The space case with every body entering at 200 rad/s about the chamber's width (y) instead of not turning; 3 seeds.
kind: compare
motivation: >-
  Section 5.2 (first and second recommendations): give the bodies random orientations and an
  angular velocity before they reach the sieve; the thesis found LIGGGHTS could not give
  multi-sphere bodies one and proposed a deflector before the chamber. Bodies already enter in
  random orientations. LIGGGHTS 3.8.0 spins a pellet at insertion but not a clump (its body's
  angular momentum starts at zero, multisphere.cpp), so this study answers for the pellets;
  for the iron ore it measures only what collisions give it.
stages: [space]
config:
  space:
    insertion_spin_rad_s: [0.0, 200.0, 0.0]
  presets:
    thesis: {replicates: 3}
unchanged:
  cells: [{particle_type: iron_ore}]
  why: >-
    the iron-ore cells: LIGGGHTS 3.8.0 sets a clump's spin at insertion and then zeroes its
    angular momentum (multisphere.cpp, measured in tests/stages/test_space.py), so the overlay
    cannot reach them; they are neither tested nor counted.
