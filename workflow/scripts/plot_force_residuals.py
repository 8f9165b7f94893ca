"""Draw the force-law residual of every sample of the grid cases."""

from piperobot.jobs import job_log, read_input_samples
from piperobot.plotting.studies import residuals_figure
from piperobot.plotting.style import save_figure
from piperobot.studies.cases import residuals

with job_log(snakemake.log[0], "plot_force_residuals"):
    runs = dict(
        zip(snakemake.params.cases, map(read_input_samples, snakemake.input.samples), strict=True)
    )
    save_figure(residuals_figure(residuals(runs)), snakemake.output.pdf, snakemake.output.png)
