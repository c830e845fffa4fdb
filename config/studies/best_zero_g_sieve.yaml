description: >-
  The zero-g sieve chamber's sieve and plate motion that screen the most iron ore: aperture shape
  (the four of Table 12), plate speed and insertion speed (together the approach angle), searched
  by Optuna's TPE in rounds, the best design then set against the thesis's rectangular sieve at
  its own speeds on fresh seeds.
motivation: >-
  Chapter 5 recommends the rectangular aperture for a zero-g screen from four shapes at one
  aperture size and one plate speed (Section 2.5.2: 1 m/s, bodies at 0.15 m/s). Is there a
  better sieve and motion among those the chamber allows? Aperture size is not searched: the
  meshes are generated once for all studies (a study cannot change geometry.* yet).
kind: optimise
stages: [space]
config:
  space: {sieves: [rectangular]}
design:
  factors:
    space.sieves: {choices: [[square], [rectangular], [circular], [oval]]}
    space.sieve_speed_m_s: {range: [0.5, 2.0]}
    space.insertion_speed_m_s: {range: [0.1, 0.3]}
  objective: {quantity: screened_pct, cells: {particle_type: iron_ore}, goal: maximise}
  constraints:
    # bodies knocked back into the duct, neither through nor swept along: at most 5 of 100
    - {quantity: stray_count, cells: {particle_type: iron_ore}, max: 5}
  budget: 40
  batch: 5
  sampler: tpe
  seed: 2026
  confirm_replicates: 5
