description: The space case with 100, 200, 400 and 800 bodies per run through the same chamber, on the square sieve.
kind: compare
motivation: >-
  Section 5.2 (fifth recommendation): the tonnage the zero-g sieve chamber can screen. With more
  bodies in the same stream (space.insertion_window_s), does the screened % hold, and how does
  the screened mass per second grow with the throughput?
stages: [space]
config:
  space:
    sieves: [square]
    allow_invalid_cases: true  # at 800 a body can still be in the crowded duct: counted apart
sweep:
  key: space.particle_count
  values: [100, 200, 400, 800]
