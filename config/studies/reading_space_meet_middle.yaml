description: The space case's stream inserted while the plate approaches, so that they meet in the middle of the chamber.
motivation: >-
  Section 2.5.2: the particles are inserted "while the moving sieve plate approached the
  particles", and "the sieves met the particles in the middle of the sieving area". Our plate
  waits 1.5 s until all are in, by when the first bodies reach the far wall. With the stream
  over 0.4 s and the plate starting at 0.77 s, the middle of the stream is at the chamber's
  middle (100 mm above the floor) when the plate reaches the inlet's middle. Iron ore, 3 seeds.
stages: [space]
config:
  space:
    insertion_window_s: 0.4
    fill_time_s: 0.77
  presets:
    thesis: {replicates: 3}
