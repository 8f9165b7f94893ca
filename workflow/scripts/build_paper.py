"""Compile paper/main.tex with latexmk against the output folder; copy the PDF out."""

from piperobot.jobs import job_log
from piperobot.latex.pdf import build_pdf
from piperobot.outputs import PAPER_PDF

with job_log(snakemake.log[0], "build_paper") as log:
    # the output folder, where the LaTeX finds its inputs: the PDF's path without PAPER_PDF
    output_dir = str(snakemake.output.pdf).removesuffix(f"/{PAPER_PDF}")
    build_pdf(snakemake.input.tex, output_dir, snakemake.output.pdf, log)
