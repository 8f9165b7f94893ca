# Everything that is not a rule: config validation, the case list and the
# package files each stage depends on.
import os
import re
import shutil
import sys
from pathlib import Path

SRC = Path(workflow.basedir) / "src"
# this file and every job import the package from this checkout, so that the
# code the rules list as input is the code that runs, whatever else is installed
sys.path.insert(0, str(SRC))
os.environ["PYTHONPATH"] = str(SRC)

from piperobot.config import ConfigError, load_pipeline_config  # noqa: E402

try:
    SETTINGS = load_pipeline_config(config)
except ConfigError as error:
    sys.exit("\n".join(f"config error: {line}" for line in str(error).splitlines()))

CASES = SETTINGS.case_list()
CASE_IDS = list(CASES)


wildcard_constraints:
    case="|".join(map(re.escape, CASE_IDS)),


def package_files(*modules):
    """Source files of the package modules a rule runs, as rule inputs."""
    return [str(SRC / "piperobot" / f"{name}.py") for name in ("__init__", *modules)]


CORE = ("config", "model", "integrators", "methods", "samples", "io")
SIMULATE_CODE = package_files(*CORE)
METRICS_CODE = package_files(*CORE, "exact", "metrics")
PLOT_CODE = package_files(*CORE, "plotting")
TABLE_CODE = package_files(*CORE, "exact", "metrics", "latex")


def case_json(wildcards):
    return CASES[wildcards.case].model_dump_json()


TEX_HINT = (
    "install TeX with `bash scripts/setup.sh` or `apt-get install latexmk texlive-latex-base "
    "texlive-latex-recommended texlive-fonts-recommended`"
)


def paper_pdf():
    """The PDF target, or nothing when paper.pdf says not to build it."""
    mode = SETTINGS.paper.pdf
    has_tex = shutil.which("latexmk") is not None
    if mode == "always" and not has_tex:
        sys.exit(f"config error: paper.pdf is 'always' but latexmk is not installed; {TEX_HINT}")
    if mode == "auto" and not has_tex:
        print(f"paper.pdf: latexmk not found, skipping the PDF; {TEX_HINT}", file=sys.stderr)
    return ["results/paper/main.pdf"] if mode == "always" or (mode == "auto" and has_tex) else []


PAPER_PDF = paper_pdf()


def _figure_numbers():
    from piperobot.latex import figure_numbers

    return {case_id: figure_numbers(i) for i, case_id in enumerate(CASE_IDS)}


FIGURE_NUMBERS = _figure_numbers()
ALL_FIGURES = [
    f"results/figures/fig{n}.{ext}"
    for numbers in FIGURE_NUMBERS.values()
    for n in numbers.values()
    for ext in ("pdf", "png")
]
