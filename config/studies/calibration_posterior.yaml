description: The calibration of restitution and friction as a posterior per particle type, from the tube experiment's batch drops with their own scatter, carried into the tube's single drops and the space case.
motivation: >-
  Section 2.4.1.6 picks one pair per particle type by the least deviation from the batch drops
  (Table 10), and the region study (calibration_region) tests every other pair of the grid
  with a binomial chi2 that the experiment's own three batches contradict (iron ore on the
  rectangular sieve passed 43, 54 and 80 of 200). Which pairs does the experiment support
  once its scatter is in the likelihood, how few runs reach that answer (a surrogate placed in
  rounds, config calibration.posterior), does it agree with the grid's runs scored alike, and
  how far do Tables 18, 21 and 22 move across the pairs it allows?
kind: calibrate
config: {}
