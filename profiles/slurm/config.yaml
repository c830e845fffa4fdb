# Cluster runs with snakemake-executor-plugin-slurm: `tools/snakemake-slurm` (this profile, and
# not profiles/default: its `cores: 2` would make every group job ask for two CPUs).
# Only LIGGGHTS cases go to SLURM; cubes, tables, figures and geometry run on the submitting node
# (`localrule: True` on each such rule). Resources per case from the benchmarks in
# results/benchmarks/ at thesis fidelity (bench/*.py), with headroom; runtime in minutes.
executor: slurm
# a group job asks for as many CPUs as this (its members run one after another anyway: the
# job-step plugin starts them with --jobs 1), so one CPU per group job, and SLURM runs as many
# group jobs side by side as there are CPUs
cores: 1
jobs: 8
local-cores: 2
latency-wait: 30
keep-going: true
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
scheduler: greedy  # as in profiles/default (why: there)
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
# Bundles of cases, one SLURM job each (a Snakemake group job): a 1-CPU case of 1-20 s is not
# worth a job of its own. Each case still starts its own Snakemake inside the group job (an
# `srun` step each: that is the job-step plugin's design). The group names hold wildcards, so
# that each bundle is bounded by construction: one fixed `group-components` number would not do,
# since Snakemake merges the components again at every DAG update (each calibration or search
# round), and after a few rounds every case was in one group job. A name also holds the
# replicate (and, where the cases of one variant share it, the case hash), because a case that
# a checkpoint adds under the name of a group already running is merged into it and Snakemake
# submits the merged group again beside the running one: the same case twice at once in one
# folder (a search's trials, seeds from 100, beside the baseline's space cases, seeds from 0;
# CI, 2026-12-24). So a bundle is the 4 space cases of one particle type and variant, the 4 tube
# cases of one pair and release, the 21 preliminary cases of one sieve and replicate.
groups:
  drop_test_case: drop_test
  preliminary_case: "preliminary_{shape}_{sieve_config}_r{replicate}"
  tube_case: "tube_{particle_type}_e{restitution}_mu{friction}_r{replicate}_{case_hash}"
  space_case: "space_{particle_type}_r{replicate}_{case_hash}"
group-components:  # a group's unconnected cases in one job: every case its name holds
  drop_test: 1000
  "preliminary_{shape}_{sieve_config}_r{replicate}": 1000
  "tube_{particle_type}_e{restitution}_mu{friction}_r{replicate}_{case_hash}": 1000
  "space_{particle_type}_r{replicate}_{case_hash}": 1000
