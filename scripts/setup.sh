#!/usr/bin/env bash
# Set up piperobot on a Debian or Ubuntu machine, from a clone:
#   - Debian packages, with apt-get (sudo when not root): TeX for the paper's
#     PDF, poppler-utils for the font check of the tests, and python3-venv
#     when the Python in use cannot make a virtual environment;
#   - a virtual environment .venv in the checkout holding piperobot with its
#     pipeline and test tools. The operating system's python3 refuses
#     `pip install` outside one (PEP 668); inside it, pip works anywhere.
# Safe to run again: it installs only what is missing.
# PYTHON=/path/to/python3 picks the interpreter the environment is made from.
set -euo pipefail
cd "$(dirname "$0")/.."
python="${PYTHON:-python3}"
packages=(
  latexmk texlive-latex-base texlive-latex-recommended
  texlive-fonts-recommended lmodern poppler-utils
)
"$python" -c 'import ensurepip, venv' 2> /dev/null || packages+=(python3-venv)

if command -v apt-get > /dev/null; then
  missing=()
  for package in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$package" 2> /dev/null | grep -q 'install ok installed' \
      || missing+=("$package")
  done
  if [ "${#missing[@]}" -gt 0 ]; then
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    echo "setup: apt-get install ${missing[*]}" >&2
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
      "${missing[@]}" > /dev/null
  fi
else
  echo "setup: no apt-get here; install latexmk, LaTeX and python3-venv yourself" >&2
fi

if ! .venv/bin/python -c 'import sys' 2> /dev/null; then
  echo "setup: creating the virtual environment .venv with $("$python" --version)" >&2
  rm -rf .venv
  "$python" -m venv .venv
fi
.venv/bin/python -m pip install --quiet --disable-pip-version-check -e '.[pipeline,test]'
echo "setup: done; run the pipeline with .venv/bin/snakemake (or: source .venv/bin/activate)" >&2
