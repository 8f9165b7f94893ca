"""Draw error against cost for every method of the work-precision study (and against time)."""

import pandas as pd

from piperobot.jobs import job_log
from piperobot.plotting.studies import workprecision_figure
from piperobot.plotting.style import save_figure

with job_log(snakemake.log[0], "plot_workprecision"):
    out = snakemake.output
    cost = pd.read_csv(snakemake.input.cost)
    figure = workprecision_figure(cost, "rhs_calls", "right-hand-side calls (one run)")
    save_figure(figure, out.cost_pdf, out.cost_png)
    if "timings" in snakemake.input.keys():
        timings = pd.read_csv(snakemake.input.timings)
        figure = workprecision_figure(
            timings, "cpu_seconds_per_case", "CPU seconds a run (batch: a case)"
        )
        save_figure(figure, out.time_pdf, out.time_png)
