"""Score one case against the exact solution; write its metrics as JSON."""

from piperobot.atomic import write_text
from piperobot.config import Case
from piperobot.jobs import job_log, read_input_samples
from piperobot.metrics import compute_metrics, metrics_json

with job_log(snakemake.log[0], f"compute_metrics {snakemake.wildcards.case}") as log:
    case = Case.model_validate_json(snakemake.params.case)
    samples = read_input_samples(snakemake.input.samples, case)
    metrics = compute_metrics(samples, case)
    write_text(metrics_json(metrics, case), snakemake.output.metrics)
    log.info("%s: %s", snakemake.wildcards.case, metrics)
