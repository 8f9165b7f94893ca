"""Compile paper/main.tex with latexmk in a scratch folder; copy the PDF out."""

import logging
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

logging.basicConfig(
    filename=snakemake.log[0], filemode="w", level=logging.INFO, format="%(message)s"
)
tex = Path(snakemake.input.tex).resolve()
search = {Path(p).resolve().parent for p in [*snakemake.input.tables, *snakemake.input.figures]}
# a fixed date and no file paths in the PDF: two builds give the same bytes
env = dict(
    os.environ,
    SOURCE_DATE_EPOCH="0",
    FORCE_SOURCE_DATE="1",
    TEXINPUTS=os.pathsep.join([str(tex.parent), *map(str, sorted(search)), ""]),
)
output = Path(snakemake.output.pdf)
with tempfile.TemporaryDirectory(dir=output.parent, prefix=".build-") as build:
    shutil.copy(tex, Path(build) / tex.name)
    result = subprocess.run(
        ["latexmk", "-pdf", "-interaction=nonstopmode", "-halt-on-error", tex.name],
        cwd=build,
        env=env,
        capture_output=True,
        text=True,
    )
    logging.info("%s", result.stdout[-20000:])
    if result.returncode != 0:
        logging.error("%s", result.stderr)
        raise SystemExit(f"latexmk failed; see {snakemake.log[0]}")
    shutil.copy(Path(build) / f"{tex.stem}.pdf", output)
