description: A tiny search of the space case's plate speed and sieve for iron ore.
motivation: test
kind: optimise
stages: [space]
config:
  space: {sieves: [square]}
design:
  factors:
    space.sieve_speed_m_s: {range: [0.5, 2.0]}
    space.sieves: {choices: [[square], [rectangular]]}
  objective: {quantity: screened_pct, cells: {particle_type: iron_ore}, goal: maximise}
  constraints:
    - {quantity: stray_count, cells: {particle_type: iron_ore}, max: 5}
  budget: 4
  batch: 2
  sampler: tpe
  seed: 7
  confirm_replicates: 2
