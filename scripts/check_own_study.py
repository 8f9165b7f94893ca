"""Check a build of configs/own-study.yaml: its sweep in metrics.csv, its figure, its PDF.

    python scripts/check_own_study.py results-own-study

Exits 1 with one line per problem (run by .ci/run after the build).
"""

import sys
from pathlib import Path

import pandas as pd

SWEEP, CASES, OMEGAS = "omega-scan", 104, 26


def problems(folder: Path) -> list[str]:
    """List what the build in ``folder`` lacks of the recipe (README, "Your own study")."""
    found = []
    metrics = pd.read_csv(folder / "metrics.csv")
    swept = metrics[metrics["case"].str.startswith(f"{SWEEP}-")]
    if len(swept) != CASES or swept["omega"].nunique() != OMEGAS:
        found.append(f"metrics.csv: {len(swept)} sweep rows, {swept['omega'].nunique()} omegas")
    if not (swept["h1"] == 0.2).all() or not (swept["f"] == 2.0).all():
        found.append("metrics.csv: the sweep's rows lack the model's h1 = 0.2 and f = 2")
    for name in (f"figures/sweeps/{SWEEP}/omega.pdf", f"figures/sweeps/{SWEEP}/omega.png"):
        if not (folder / name).is_file():
            found.append(f"{name} is missing")
    chunks = list((folder / "logs" / "simulate_chunk").glob("*.log"))
    if len(chunks) < 3:
        found.append(f"{len(chunks)} chunk jobs for {CASES} cases (50 a chunk: 3)")
    return found


if __name__ == "__main__":
    folder = Path(sys.argv[1])
    said = problems(folder)
    for line in said:
        print(f"check_own_study: {folder}/{line}", file=sys.stderr)
    if not said:
        print(f"check_own_study: {folder}: {CASES} sweep cases in chunk jobs, its figure")
    sys.exit(1 if said else 0)
