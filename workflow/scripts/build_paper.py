"""Compile paper/main.tex with latexmk against the output folder; copy the PDF out."""

from piperobot.jobs import job_log
from piperobot.latex.pdf import build_pdf

with job_log(snakemake.log[0], "build_paper") as log:
    build_pdf(snakemake.input.tex, snakemake.params.output_dir, snakemake.output.pdf, log)
