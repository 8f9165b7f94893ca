"""Draw the conventional/improved ratios of the sensitivity study against the time step."""

import pandas as pd

from piperobot.config import PAPER_STEPS
from piperobot.jobs import job_log
from piperobot.plotting.studies import sensitivity_figure
from piperobot.plotting.style import save_figure

with job_log(snakemake.log[0], "plot_sensitivity"):
    ratios = pd.read_csv(snakemake.input.ratios)
    figure = sensitivity_figure(ratios, PAPER_STEPS)
    save_figure(figure, snakemake.output.pdf, snakemake.output.png)
