"""Draw the three figures of one case: dynamics, phase trajectories, force."""

import logging

from piperobot import read_samples
from piperobot.plotting import dynamics_figure, force_figure, phase_figure, save_figure

logging.basicConfig(
    filename=snakemake.log[0], filemode="w", level=logging.INFO, format="%(message)s"
)
samples, case = read_samples(snakemake.input.samples)
out = snakemake.output
for kind, figure in [
    ("dynamics", dynamics_figure(samples)),
    ("phase", phase_figure(samples)),
    ("force", force_figure(samples, case.model)),
]:
    save_figure(figure, out[f"{kind}_pdf"], out[f"{kind}_png"])
    logging.info("%s figure: %s", kind, out[f"{kind}_pdf"])
