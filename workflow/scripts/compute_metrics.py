"""Score one case against the exact solution; write its metrics as JSON."""

import json
import logging

from piperobot import compute_metrics, read_samples

logging.basicConfig(
    filename=snakemake.log[0], filemode="w", level=logging.INFO, format="%(message)s"
)
samples, case = read_samples(snakemake.input.samples)
metrics = compute_metrics(samples, case)
with open(snakemake.output.metrics, "w") as handle:
    json.dump(metrics, handle, indent=1)
    handle.write("\n")
logging.info("%s: %s", snakemake.wildcards.get("case", ""), metrics)
