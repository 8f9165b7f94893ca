#!/usr/bin/env bash
# A small sweep through Snakemake's Slurm executor on a real single-node Slurm
# cluster (tests/slurm/cluster.sh), checked byte for byte against the same
# sweep run locally.
#
#   tests/slurm/run_sweep.sh [CONFIG]     (default tests/slurm/sweep.yaml)
#   SWEEP_TIMEOUT=3600 tests/slurm/run_sweep.sh configs/design-large.yaml
#
# Needs root (cluster.sh installs and starts Slurm) and the checkout's .venv
# with the cluster extra: .venv/bin/pip install -e '.[cluster]'. Every step
# has a time limit; the whole test takes two to four minutes.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
config="${1:-tests/slurm/sweep.yaml}"
limit="${SWEEP_TIMEOUT:-600}"   # seconds for each of the two runs
venv="$repo/.venv"
[[ -x $venv/bin/python ]] || { echo "run_sweep.sh: no $venv; run scripts/setup.sh" >&2; exit 2; }
"$venv/bin/python" -c 'import snakemake_executor_plugin_slurm' 2> /dev/null \
  || { echo "run_sweep.sh: install the plugin: $venv/bin/pip install -e '.[cluster]'" >&2; exit 2; }

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# two copies of this checkout's sources (uncommitted edits included)
for name in local cluster; do
  mkdir "$work/$name"
  tar -C "$repo" --exclude=./.git --exclude=./.venv --exclude=./results \
    --exclude=./.snakemake --exclude='*/__pycache__' -cf - . | tar -C "$work/$name" -xf -
done

echo "run_sweep.sh: local run of $config"
start=$(date +%s)
(cd "$work/local" && timeout "$limit" "$venv/bin/snakemake" -c2 --configfile "$config")
local_seconds=$(($(date +%s) - start))

echo "run_sweep.sh: the same sweep through Slurm"
start=$(date +%s)
# the plugin hangs without an error on a bad account: a time limit stops it
bash "$here/cluster.sh" run -- timeout "$limit" bash -c '
  set -euo pipefail
  cd "$1"
  PATH="$2/bin:$PATH" "$2/bin/snakemake" --profile profiles/slurm \
    --slurm-init-seconds-before-status-checks 5 --configfile "$3"
  echo "run_sweep.sh: Slurm jobs (sacct):"
  sacct -X -n -P -o JobID,JobName%20,State,AllocCPUS,ReqMem,Elapsed | sed "s/^/    /"
  test "$(sacct -X -n -P -o State | grep -cv COMPLETED)" -eq 0
' run "$work/cluster" "$venv" "$config"
cluster_seconds=$(($(date +%s) - start))

echo "run_sweep.sh: comparing results (logs aside)"
"$venv/bin/python" - "$work/local/results" "$work/cluster/results" <<'EOF'
import sys
from pathlib import Path

local, cluster = (Path(p) for p in sys.argv[1:])


def files(root):
    return {
        str(p.relative_to(root)): p.read_bytes()
        for p in sorted(root.rglob("*"))
        if p.is_file() and p.relative_to(root).parts[0] != "logs"
    }


a, b = files(local), files(cluster)
missing = sorted(a.keys() ^ b.keys())
differ = sorted(name for name in a.keys() & b.keys() if a[name] != b[name])
print(f"run_sweep.sh: {len(a)} files locally, {len(b)} on Slurm; "
      f"{len(missing)} in one run only, {len(differ)} differ")
for name in (missing + differ)[:20]:
    print(f"    {name}")
sys.exit(1 if missing or differ else 0)
EOF
echo "run_sweep.sh: identical; wall time ${local_seconds} s locally, ${cluster_seconds} s on Slurm (cluster start included)"
