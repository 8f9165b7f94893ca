"""Draw the errors in time of the grid cases at one step size."""

from piperobot.jobs import job_log, read_input_samples
from piperobot.plotting.figures import errors_figure, save_figure

with job_log(snakemake.log[0], f"plot_errors n{snakemake.wildcards.steps}"):
    runs = [read_input_samples(path) for path in snakemake.input.samples]
    save_figure(errors_figure(runs), snakemake.output.pdf, snakemake.output.png)
