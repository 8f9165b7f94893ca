"""Draw the errors in time of the grid cases at one step size."""

from piperobot.casedata import time_errors
from piperobot.config import Case
from piperobot.jobs import job_log, read_input_samples
from piperobot.plotting.studies import time_errors_figure
from piperobot.plotting.style import save_figure

with job_log(snakemake.log[0], f"plot_errors n{snakemake.wildcards.steps}"):
    cases = [Case.model_validate_json(text) for text in snakemake.params.cases]
    runs = [
        (read_input_samples(path, case), case)
        for path, case in zip(snakemake.input.samples, cases, strict=True)
    ]
    figure = time_errors_figure(time_errors(runs))
    save_figure(figure, snakemake.output.pdf, snakemake.output.png)
