"""Draw the errors in time of the grid cases at one step size."""

from piperobot.jobs import job_log, read_input_samples
from piperobot.plotting.studies import time_errors_figure
from piperobot.plotting.style import save_figure
from piperobot.studies.cases import time_errors

with job_log(snakemake.log[0], f"plot_errors n{snakemake.wildcards.steps}"):
    runs = [read_input_samples(path) for path in snakemake.input.samples]
    figure = time_errors_figure(time_errors(runs))
    save_figure(figure, snakemake.output.pdf, snakemake.output.png)
