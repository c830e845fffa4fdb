# Default command-line options (Snakemake picks this profile up automatically).
cores: 2
keep-going: true
printshellcmds: true
rerun-incomplete: true
show-failed-logs: true
latency-wait: 5
