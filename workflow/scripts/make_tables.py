"""Collect the metrics of every case into the CSV, the LaTeX table and the macros."""

import json
import logging
from pathlib import Path

from piperobot import Case, ModelParams, solve_exact
from piperobot.latex import figures_tex, macros_tex, metrics_table_tex
from piperobot.metrics import metrics_frame

logging.basicConfig(
    filename=snakemake.log[0], filemode="w", level=logging.INFO, format="%(message)s"
)
cases = {i: Case.model_validate_json(text) for i, text in snakemake.params.cases.items()}
rows = {
    i: json.loads(Path(p).read_text()) for i, p in zip(cases, snakemake.input.metrics, strict=True)
}
metrics = metrics_frame(rows)
model = ModelParams.model_validate_json(snakemake.params.model)
switches = solve_exact(model, 2 * model.period).switch_times

out = snakemake.output
metrics.to_csv(out.csv, index=False)
Path(out.table).write_text(metrics_table_tex(metrics, cases))
Path(out.macros).write_text(macros_tex(metrics, cases, model, list(switches)))
Path(out.figures).write_text(figures_tex(cases))
logging.info("%d cases tabulated", len(cases))
