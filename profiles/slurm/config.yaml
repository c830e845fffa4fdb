# Cluster runs with snakemake-executor-plugin-slurm: `tools/snakemake-slurm` (this profile).
# Only LIGGGHTS cases go to SLURM, bundled 20 to a SLURM job (one Snakemake group job each: a
# 1-CPU case of 1-20 s is not worth a job of its own); cubes, tables, figures and geometry run
# on the submitting node (`localrule: True` on each such rule). Resources per case from the benchmarks in
# results/benchmarks/ at thesis fidelity (bench/*.py), with headroom; runtime in minutes.
executor: slurm
jobs: 8
local-cores: 2
latency-wait: 30
keep-going: true
rerun-incomplete: true
printshellcmds: true
# without slurmdbd, sacct hangs: ask squeue; check soon after submitting
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 2
slurm-no-account: true
default-resources:
  runtime: 10
  mem_mb: 500
  cpus_per_task: 1
# a case's runtime (minutes) is the config's case_runtime_min: its rule asks SLURM for it and
# kills LIGGGHTS when it is up (one source for both)
set-resources:
  drop_test_case: {mem_mb: 300}
  preliminary_case: {mem_mb: 600}   # thesis: 19-32 s flat, up to ~150 s extruded
  tube_case: {mem_mb: 400}          # thesis: 2 s pellets, 8 s iron ore; 150 MB RSS
  space_case: {mem_mb: 400}         # thesis: 3-8 s LIGGGHTS, 17 s with overhead
groups:
  drop_test_case: liggghts
  preliminary_case: liggghts
  tube_case: liggghts
  space_case: liggghts
group-components:
  liggghts: 20
