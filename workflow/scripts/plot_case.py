"""Draw the three figures of one case: dynamics, phase trajectories, force."""

from piperobot.jobs import job_log, read_input_samples
from piperobot.plotting.figures import case_figures, save_figure

with job_log(snakemake.log[0], f"plot_case {snakemake.wildcards.case}") as log:
    samples, case = read_input_samples(snakemake.input.samples)
    out = snakemake.output
    for kind, figure in case_figures(samples, case).items():
        save_figure(figure, out[f"{kind}_pdf"], out[f"{kind}_png"])
        log.info("%s figure: %s", kind, out[f"{kind}_pdf"])
