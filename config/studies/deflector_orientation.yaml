description: Iron ore's single drops in the vertical tube, every body entering in a random orientation against all in their clump file's orientation; each body's orientation at the deflector against its flight angle after it.
motivation: >-
  Section 5.2, first recommendation: "investigate whether the approaching orientation of the
  particle towards the deflector plate has an effect on the deflection angle after impact";
  Section 3.2.2: some particles "would slide along its surface", which "suggests that the
  orientation in which the particle impacts the deflector plate is important". Iron ore at
  Table 10's pair (0.2, 0.7), single drops (no body meets another), square sieve (the flight
  before the sieve does not depend on it), 5 seeds of 204 bodies per setting.
kind: computed
sweep:
  key: tube.insertion_orientation
  values: [random, template]
config:
  tube:
    sieves: [square]
  presets:
    thesis: {replicates: 5}
