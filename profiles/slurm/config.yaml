# Run the pipeline on a Slurm cluster through Snakemake's own executor
# (snakemake-executor-plugin-slurm, installed by `pip install -e '.[cluster]'`):
#
#     snakemake --profile profiles/slurm [--configfile my-sweep.yaml]
#
# Run it on the login node, from the checkout, which must be on a file system
# that the compute nodes share. The aggregates and the PDF run there too
# (see `localrules` in the Snakefile): TeX is needed on the login node only.
# profiles/default still applies (greedy scheduling, rerun-incomplete, quiet).
executor: slurm
# Slurm jobs in the queue at once
jobs: 100
# shared file systems can show a new file late
latency-wait: 60
# CPUs a group job may use at once: its jobs run this many at a time
cores: 2
# per-case jobs (simulate, score, draw) go to Slurm 100 at a time, chunks of
# cases without figures and design chunks 10 at a time: a sweep of thousands
# of cases is tens of Slurm jobs
group-components: {cases: 100, chunks: 10, design: 10}
default-resources:
  # SET THESE TWO for your site: `sacctmgr show associations user=$USER
  # format=account` lists your accounts, `sinfo -s` the partitions. (With an
  # account Slurm does not know, the plugin waits without an error.)
  slurm_account: piperobot
  slurm_partition: debug
  runtime: 10       # minutes
  mem_mb: 1000
  cpus_per_task: 1
set-resources:
  simulate_case: {runtime: 2, mem_mb: 1000}
  compute_metrics: {runtime: 2, mem_mb: 1000}
  plot_case: {runtime: 3, mem_mb: 1000}
  compute_convergence: {runtime: 10, mem_mb: 2000}
  compute_design_chunk: {runtime: 30, mem_mb: 2000}
# the first status check after 20 s instead of the plugin's 40
slurm-init-seconds-before-status-checks: 20
