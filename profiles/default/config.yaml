# Default command-line settings, read by snakemake from this folder.
# greedy: with this few jobs the default ILP scheduler only adds start-up time.
scheduler: greedy
# a job killed mid-write (power loss, kill -9) is redone on the next run
rerun-incomplete: true
