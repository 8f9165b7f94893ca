"""Draw the force-law residual of every sample of the grid cases."""

from pathlib import Path

from piperobot.jobs import job_log, read_input_samples
from piperobot.plotting.figures import residuals_figure, save_figure

with job_log(snakemake.log[0], "plot_force_residuals"):
    runs = {Path(p).stem: read_input_samples(p) for p in snakemake.input.samples}
    save_figure(residuals_figure(runs), snakemake.output.pdf, snakemake.output.png)
