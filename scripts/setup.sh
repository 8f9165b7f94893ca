#!/usr/bin/env bash
# Set up piperobot on a Debian or Ubuntu machine, from a clone:
#   - Debian packages, with apt-get (sudo when not root): TeX for the paper's
#     PDF, poppler-utils for the font check of the tests, and python3-venv
#     when the Python in use cannot make a virtual environment;
#   - a virtual environment .venv in the checkout holding piperobot with its
#     pipeline, test and cluster tools at the versions of requirements/lock.txt
#     (checked against the lock's hashes). The operating system's python3
#     refuses `pip install` outside one (PEP 668); inside it, pip works anywhere.
# Safe to run again: it installs only what is missing, and nothing at all when
# .venv was already set up from the same lock and pyproject.toml.
# PYTHON=/path/to/python3 picks the interpreter the environment is made from.
# PIPEROBOT_UNLOCKED=1 installs the newest releases pyproject.toml allows
# instead of the lock's, to try them; run it again without to go back.
set -euo pipefail
cd "$(dirname "$0")/.."
python="${PYTHON:-python3}"
# texlive-science holds siunitx (the tables' aligned numbers), texlive-latex-extra
# placeins (each float in its section)
packages=(
  latexmk texlive-latex-base texlive-latex-recommended texlive-latex-extra
  texlive-science texlive-fonts-recommended lmodern poppler-utils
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
pip=(.venv/bin/python -m pip install --quiet --disable-pip-version-check)
lock=requirements/lock.txt
# what .venv was set up from: the mode, the lock and the project file
# (pyproject.toml makes the editable install's entry points)
stamp=.venv/piperobot-setup
if [ "${PIPEROBOT_UNLOCKED:-0}" = 1 ]; then
  # every run asks the index again: the newest allowed releases are the point
  echo "setup: PIPEROBOT_UNLOCKED=1: installing the newest releases pyproject.toml allows" >&2
  rm -f "$stamp"
  "${pip[@]}" --upgrade --upgrade-strategy eager -e '.[pipeline,test,cluster]'
  echo unlocked > "$stamp"
else
  want="locked $(cat "$lock" pyproject.toml | sha256sum | cut -d' ' -f1)"
  if [ "$(cat "$stamp" 2> /dev/null)" != "$want" ]; then
    echo "setup: installing the locked versions of $lock" >&2
    rm -f "$stamp"
    # --no-deps: the lock names every package, and pip check says if one is missing
    # --use-pep517: build the one sdist (connection-pool) as newer pips do, quietly
    "${pip[@]}" --require-hashes --no-deps --use-pep517 -r "$lock"
    "${pip[@]}" --no-deps -e .
    check="$(.venv/bin/python -m pip check 2>&1)" || { echo "setup: $check" >&2; exit 1; }
    echo "$want" > "$stamp"
  fi
fi
echo "setup: done; run the pipeline with .venv/bin/snakemake (or: source .venv/bin/activate)" >&2
