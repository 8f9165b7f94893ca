# Defaults for every run in this folder. Snakemake applies this workflow
# profile under any --profile too (profiles/slurm, say), so it holds only
# what suits both local and cluster runs.
# greedy: with this few jobs the default ILP scheduler only adds start-up time.
scheduler: greedy
# a job killed mid-write (power loss, kill -9) is redone on the next run
rerun-incomplete: true
# short output: a line as each job starts and one as it ends
# (src/snakemake_logger_plugin_piperobot). For Snakemake's full report of
# every job (inputs, outputs, reasons), delete these two lines or run with
# --workflow-profile none (which drops the settings above as well).
logger: [piperobot]
quiet: [host, reason]
