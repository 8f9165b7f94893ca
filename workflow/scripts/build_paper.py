"""Compile paper/main.tex with latexmk against results/; copy the PDF out."""

from piperobot.jobs import job_log
from piperobot.latex.pdf import build_pdf
from piperobot.outputs import RESULTS

with job_log(snakemake.log[0], "build_paper") as log:
    build_pdf(snakemake.input.tex, RESULTS, snakemake.output.pdf, log)
