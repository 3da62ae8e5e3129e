# Snakemake workflow profile (picked up automatically; see `snakemake --help`,
# option --workflow-profile).
cores: 2
scheduler: greedy
show-failed-logs: true
keep-going: false
