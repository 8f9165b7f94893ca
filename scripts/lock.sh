#!/usr/bin/env bash
# Refresh the hash-pinned locks from pyproject.toml:
#
#   bash scripts/lock.sh
#
# requirements/lock.txt: every package of the pipeline, test and cluster
# extras, one version each for Linux and Python 3.11 to 3.13, with the hashes
# pip checks (`--require-hashes` in scripts/setup.sh). requirements/ci/*.txt:
# the checkers .ci/run installs into throw-away environments of their own,
# because their dependencies clash with Snakemake's.
#
# It asks the package index for the newest releases that pyproject.toml
# allows, so run it after editing a requirement, commit the new locks with
# that edit, and rebuild the paper (the baselines say whether a number moved).
# uv resolves; it is installed next to the virtual environment, not into it,
# so the environment stays exactly what the lock says.
set -euo pipefail
cd "$(dirname "$0")/.."
readonly UV_VERSION=0.13.15
tools=.venv/lock-tools
[[ -x .venv/bin/python ]] || { echo "lock.sh: no .venv; run bash scripts/setup.sh first" >&2; exit 2; }
if [[ "$(PYTHONPATH=$tools .venv/bin/python -m uv --version 2> /dev/null)" != "uv $UV_VERSION"* ]]; then
  rm -rf "$tools"
  .venv/bin/python -m pip install --quiet --disable-pip-version-check --target "$tools" \
    "uv==$UV_VERSION"
fi
uv() { PYTHONPATH=$tools .venv/bin/python -m uv "$@"; }

# One resolution for every Python from 3.11 on (--universal), and where the
# newest release of a package has dropped 3.11, the release that still has
# it for all of them (--fork-strategy fewest): one lock, one environment.
compile() {
  uv pip compile --quiet --universal --python-version 3.11 --fork-strategy fewest \
    --generate-hashes --custom-compile-command 'bash scripts/lock.sh' "$@"
}

mkdir -p requirements/ci
compile pyproject.toml --extra pipeline --extra test --extra cluster -o requirements/lock.txt

# The checkers, each pinned by version here and locked with its dependencies.
# cffconvert 2.0.0 needs jsonschema 3, check-jsonschema needs 4: two locks.
declare -A checkers=(
  [cffconvert]="cffconvert==2.0.0"
  [check-jsonschema]="check-jsonschema==0.39.0"
  [report]="playwright==1.66.0"
)
for name in "${!checkers[@]}"; do
  echo "${checkers[$name]}" | compile - -o "requirements/ci/$name.txt"
done

# one pin per package: a name twice would mean two environments in one file
for lock in requirements/lock.txt requirements/ci/*.txt; do
  twice="$(grep -oE '^[A-Za-z0-9][A-Za-z0-9._-]*==' "$lock" | sort | uniq -d | tr -d '=')"
  [[ -z $twice ]] || { echo "lock.sh: $lock pins more than one version of: $twice" >&2; exit 1; }
done
.venv/bin/python scripts/check_lock.py
echo "lock.sh: wrote requirements/lock.txt ($(grep -cE '^[A-Za-z0-9]' requirements/lock.txt) packages)" \
  "and requirements/ci/{$(IFS=,; echo "${!checkers[*]}")}.txt; run bash scripts/setup.sh to install" >&2
