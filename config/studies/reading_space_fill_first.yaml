description: The space case's former reading, the plate waiting until the whole stream is in, against the baseline's meeting in the middle.
kind: compare
motivation: >-
  Section 2.5.2: the particles are inserted "while the moving sieve plate approached the
  particles", and "the sieves met the particles in the middle of the sieving area". The
  baseline does this (the stream over 0.4 s, the plate starting at 0.77 s: they meet 110 mm
  above the floor). Our first reading let the stream in over 1.0 s and started the plate at
  1.5 s, when the first bodies had reached the far wall; this study keeps that reading, all
  particle types, 3 seeds, so the decision's evidence stays rerunnable.
stages: [space]
config:
  space:
    insertion_window_s: 1.0
    fill_time_s: 1.5
  presets:
    thesis: {replicates: 3}
