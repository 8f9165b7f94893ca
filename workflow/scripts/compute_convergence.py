"""Run the convergence study: errors, observed orders, their table and numbers."""

from piperobot.atomic import write_text
from piperobot.config import ConvergenceStudy, ModelParams
from piperobot.jobs import job_log
from piperobot.latex.studies import convergence_macros, orders_table_tex
from piperobot.latex.text import macros_tex
from piperobot.studies.convergence import convergence_errors, halving_ratios, observed_orders

with job_log(snakemake.log[0], "compute_convergence") as log:
    study = ConvergenceStudy.model_validate_json(snakemake.params.study)
    model = ModelParams.model_validate_json(snakemake.params.model)
    errors = convergence_errors(study, model)
    orders = observed_orders(errors, study.fit_from)
    out = snakemake.output
    write_text(errors.to_csv(index=False), out.errors)
    write_text(orders.to_csv(index=False), out.orders)
    write_text(orders_table_tex(orders), out.table)
    values = convergence_macros(orders, halving_ratios(errors, study.fit_from), study)
    write_text(macros_tex(values, "Numbers of the convergence study"), out.macros)
    log.info("%d cases; orders:\n%s", len(errors), orders.to_string(index=False))
