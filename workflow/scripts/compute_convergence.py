"""Run the convergence study: errors, observed orders, their table and numbers."""

from pathlib import Path

from piperobot.config import ConvergenceStudy, ModelParams
from piperobot.jobs import job_log
from piperobot.latex.cases import macros_tex
from piperobot.studies.convergence import (
    convergence_errors,
    convergence_macros,
    observed_orders,
    orders_table_tex,
)

with job_log(snakemake.log[0], "compute_convergence") as log:
    study = ConvergenceStudy.model_validate_json(snakemake.params.study)
    model = ModelParams.model_validate_json(snakemake.params.model)
    errors = convergence_errors(study, model)
    orders = observed_orders(errors, study.fit_from)
    out = snakemake.output
    errors.to_csv(out.errors, index=False)
    orders.to_csv(out.orders, index=False)
    Path(out.table).write_text(orders_table_tex(orders))
    values = convergence_macros(errors, orders, study)
    Path(out.macros).write_text(macros_tex(values, "Numbers of the convergence study"))
    log.info("%d cases; orders:\n%s", len(errors), orders.to_string(index=False))
