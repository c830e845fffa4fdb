# Default command-line options (Snakemake picks this profile up automatically).
cores: 2
# the ILP scheduler re-solves a knapsack whenever a job ends: with 100+ ready cases it kept 40%
# of a core busy in the thesis-fidelity study; greedy picks the same kind of jobs for free
scheduler: greedy
keep-going: true
printshellcmds: true
rerun-incomplete: true
show-failed-logs: true
latency-wait: 5
