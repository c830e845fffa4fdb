description: The pairs of restitution and friction the vertical-tube experiment allows, per particle type; whether each is identified, and whether Table 10's pair lies among them.
motivation: >-
  Section 2.4.1.6 calibrates restitution and friction by the least deviation from the tube
  experiment's batch drops (Tables 14-17), and Table 10 gives one pair per particle type. A
  least deviation picks a pair even where many fit as well: which pairs does the experiment
  allow (a chi2 test of the batch counts on every sieve), is each parameter identified, and
  is Table 10's pair among them? Every other pair of the calibration grid and Table 10's run
  the batch release with calibration.region's seeds (config/README.md), more where the first
  verdict is uncertain.
kind: computed
config: {}
