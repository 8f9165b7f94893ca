#!/usr/bin/env bash
# The paper's four cases through the command line: samples and metrics.
set -euo pipefail
mkdir -p results/simulations results/metrics
for n in 40 80; do
  for method in conventional improved; do
    id="n${n}-${method}"
    piperobot simulate --steps-per-period "$n" --method "$method" \
      --out "results/simulations/${id}.parquet"
    piperobot metrics "results/simulations/${id}.parquet" > "results/metrics/${id}.json"
    echo "${id}: $(cat "results/metrics/${id}.json")"
  done
done
