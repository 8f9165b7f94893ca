"""Simulate and score one chunk of the cases without figures; write each case's files."""

from piperobot.atomic import write_text
from piperobot.chunkjob import simulate_and_score
from piperobot.config import Case
from piperobot.io import write_samples
from piperobot.jobs import job_log
from piperobot.metrics import metrics_json

with job_log(snakemake.log[0], f"simulate_chunk {snakemake.params.chunk}") as log:
    cases = [Case.model_validate_json(text) for text in snakemake.params.cases]
    out = snakemake.output
    ids = snakemake.params.ids
    for k, samples, metrics in simulate_and_score(cases, ids=ids):
        write_samples(samples, cases[k], out.samples[k])
        write_text(metrics_json(metrics, cases[k]), out.metrics[k])
        log.info("%s: %d samples, %s", ids[k], len(samples), metrics)
