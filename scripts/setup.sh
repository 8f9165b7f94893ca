#!/usr/bin/env bash
# Install what piperobot needs on a Debian or Ubuntu machine: TeX for the
# paper's PDF (latexmk and the LaTeX packages paper/main.tex uses) and the
# Python package with the pipeline and test tools.
set -euo pipefail
cd "$(dirname "$0")/.."
tex_packages=(latexmk texlive-latex-base texlive-latex-recommended texlive-fonts-recommended)
if command -v apt-get > /dev/null; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
    "${tex_packages[@]}" > /dev/null
else
  echo "setup: no apt-get here; install latexmk and LaTeX yourself to build the PDF" >&2
fi
python3 -m pip install --quiet -e '.[pipeline,test]'
