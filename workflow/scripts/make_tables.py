"""Collect the metrics of every case: the CSV, the LaTeX tables, numbers and figure lists."""

import json
from pathlib import Path

from piperobot import Case, ModelParams
from piperobot.jobs import job_log
from piperobot.latex.cases import paper_tex

with job_log(snakemake.log[0], "make_tables") as log:
    params = snakemake.params
    cases = {i: Case.model_validate_json(text) for i, text in params.cases.items()}
    rows = {
        i: json.loads(Path(p).read_text())
        for i, p in zip(cases, snakemake.input.metrics, strict=True)
    }
    model = ModelParams.model_validate_json(params.model)
    metrics, texts = paper_tex(rows, cases, model, list(params.drawn), list(params.grid_steps))
    metrics.to_csv(snakemake.output.csv, index=False)
    for name, text in texts.items():
        Path(snakemake.output[name]).write_text(text)
    log.info("%d cases tabulated", len(cases))
