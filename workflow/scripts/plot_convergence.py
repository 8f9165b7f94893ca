"""Draw the errors of the convergence study against the time step."""

import pandas as pd

from piperobot.jobs import job_log
from piperobot.plotting.studies import convergence_figure
from piperobot.plotting.style import save_figure
from piperobot.studies.convergence import ORDER_METRICS

with job_log(snakemake.log[0], "plot_convergence"):
    errors = pd.read_csv(snakemake.input.errors)
    shown = [m for m in ORDER_METRICS if m[0] not in ("x_end_error", "drift_per_period_error")]
    figure = convergence_figure(errors, shown)
    save_figure(figure, snakemake.output.pdf, snakemake.output.png)
