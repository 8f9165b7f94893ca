#!/usr/bin/env bash
# Set up piperobot on a Debian or Ubuntu machine, from a clone:
#   - Debian packages, with apt-get (sudo when not root): TeX for the paper's
#     PDF, poppler-utils for the font check of the tests, and python3-venv
#     when the Python in use cannot make a virtual environment;
#   - a virtual environment .venv in the checkout holding piperobot with its
#     pipeline, test and cluster tools at the versions of requirements/lock.txt
#     (checked against the lock's hashes). The operating system's python3
#     refuses `pip install` outside one (PEP 668); inside it, pip works anywhere.
# Safe to run again: it installs from the lock only when .venv does not hold
# every pin of the lock that applies to its Python (piperobot.environment
# decides, from what is installed), and piperobot itself again only when
# pyproject.toml changed. Two runs at once take turns (flock on .setup.lock).
# PYTHON=/path/to/python3 picks the interpreter the environment is made from.
# PIPEROBOT_UNLOCKED=1 installs the newest releases pyproject.toml allows
# instead of the lock's, to try them; run it again without to go back.
set -euo pipefail
cd "$(dirname "$0")/.."

# Characters of the checkout's path that break .venv (tried with Python 3.11,
# pip 23.2 and setuptools 80): setuptools expands $ { } in the install paths
# of the editable install; a newline or a tab breaks the scripts' #! line;
# " and ` break bin/activate; venv refuses a path with the PATH separator :.
# (Spaces, ' \ # % ! ( ; & * ~ and non-ASCII letters work.)
bad=()
for char in '$' '{' '}' $'\n' $'\t' '"' '`' ':'; do
  [[ $PWD != *"$char"* ]] || bad+=("${char/$'\n'/a newline}")
done
bad=("${bad[@]/$'\t'/a tab}")
if [ "${#bad[@]}" -gt 0 ]; then
  echo "setup: the checkout's path $(printf %q "$PWD") holds ${bad[*]}, which .venv" \
    "cannot carry; move or clone it to a path without \$ { } \" \` : a tab or a newline" >&2
  exit 2
fi

# one run at a time: a second run waits for the first, then finds its work done
if command -v flock > /dev/null; then # util-linux, on every Debian and Ubuntu
  exec 9> .setup.lock
  if ! flock -n 9; then
    echo "setup: waiting for the other run of scripts/setup.sh in this checkout" >&2
    flock 9
  fi
fi

python="${PYTHON:-python3}"
if [ -n "${PYTHON:-}" ]; then
  # the interpreter .venv is made from, by its installation and version
  which='import sys; print(sys.version.split()[0], "in", sys.base_prefix)'
  if ! wanted="$("$PYTHON" -c "$which" 2> /dev/null)"; then
    echo "setup: PYTHON=$PYTHON runs no Python; name one:" \
      "rm -rf .venv && PYTHON=/path/to/python3 bash scripts/setup.sh" >&2
    exit 2
  fi
  made="$(.venv/bin/python -c "$which" 2> /dev/null)" || made="$wanted"
  if [ "$made" != "$wanted" ]; then
    echo "setup: .venv was made from Python $made, not from PYTHON=$PYTHON (Python $wanted);" \
      "to make it anew from that one: rm -rf .venv && PYTHON=$(printf %q "$PYTHON")" \
      "bash scripts/setup.sh" >&2
    exit 2
  fi
fi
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
# whether .venv holds the lock's pins, by the code that names the environment
# in the results (from the checkout: piperobot may not be installed yet)
locked() { PYTHONPATH=src .venv/bin/python -m piperobot.environment; }
# the pyproject.toml piperobot's editable install was made from (its entry
# points come from it); it says nothing of the other packages
stamp=.venv/piperobot-project
rm -f .venv/piperobot-setup # the stamp of older versions of this script
if [ "${PIPEROBOT_UNLOCKED:-0}" = 1 ]; then
  # every run asks the index again: the newest allowed releases are the point
  echo "setup: PIPEROBOT_UNLOCKED=1: installing the newest releases pyproject.toml allows" >&2
  rm -f "$stamp"
  "${pip[@]}" --upgrade --upgrade-strategy eager -e '.[pipeline,test,cluster]'
  sha256sum pyproject.toml > "$stamp"
else
  installed=0
  if ! locked; then
    echo "setup: installing the locked versions of $lock" >&2
    # --no-deps: the lock names every package, and pip check says if one is missing
    # --use-pep517: build the one sdist (connection-pool) as newer pips do, quietly
    "${pip[@]}" --require-hashes --no-deps --use-pep517 -r "$lock"
    locked || exit 1
    installed=1
  fi
  if [ ! -x .venv/bin/piperobot ] || ! sha256sum --status -c "$stamp" 2> /dev/null; then
    echo "setup: installing piperobot from this checkout (pyproject.toml is new or changed)" >&2
    rm -f "$stamp"
    "${pip[@]}" --no-deps -e .
    sha256sum pyproject.toml > "$stamp"
    installed=1
  fi
  if [ "$installed" = 1 ]; then
    check="$(.venv/bin/python -m pip check 2>&1)" || { echo "setup: $check" >&2; exit 1; }
  fi
fi
echo "setup: done; run the pipeline with .venv/bin/snakemake (or: source .venv/bin/activate)" >&2
