# Default command-line options (Snakemake picks this profile up automatically).
cores: 2
# the ILP scheduler re-solves a knapsack whenever a job ends: with 100+ ready cases it kept 40%
# of a core busy in the thesis-fidelity study; greedy picks the same kind of jobs for free
scheduler: greedy
# Snakemake's default, 100/1s, re-runs the scheduler every second whether or not a job ended
# (resetting the params of every ready job: 10% of a core with 150 cases waiting); a job's end
# still wakes it at once, so only that idle loop goes
max-jobs-per-timespan: 1000/10m
keep-going: true
printshellcmds: true
rerun-incomplete: true
show-failed-logs: true
latency-wait: 5
