"""Wall time of the pipeline against Snakemake's own floor, measured side by side.

The pipeline: a cold ``snakemake -c2`` of everything but the PDF (studies
included) in a fresh copy of the checkout, then a no-op run. The floor: a
generated workflow with the same jobs and the same dependencies (read from
``snakemake --d3dag``), where each job is a ``script:`` that imports what the
real job's script imports (the same library stack) and writes one file, run
with the same workflow profile. The difference is the work of the pipeline
itself. Every round runs the four timings in turn, after building the jobs
of :data:`SOLVER_WORK` on both sides (timed on their own); reported are medians over
``--repeats`` rounds and the ratios of the medians.

With ``--against OTHER``, the cold build of ``--configfile`` (default: the
paper without the PDF) in a fresh copy of this checkout is timed beside the
same build in a fresh copy of the checkout OTHER (say, a clone of main
before a change), alternating within each round, with the jobs each ran:

    python benchmarks/bench_pipeline.py [--repeats 5] [--cores 2]
    python benchmarks/bench_pipeline.py --against ../main --configfile configs/design-large.yaml
"""

from __future__ import annotations

import argparse
import ast
import json
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from checkout import GENERATED, REPO, checkout  # noqa: E402

SNAKEMAKE = [sys.executable, "-m", "snakemake"]
NO_PDF = "paper: {pdf: never}\n"
#: Jobs whose time is real solver work (scipy's solvers run many times over),
#: built before the timed cold builds on both sides and timed on their own.
SOLVER_WORK = ("compute_workprecision", "compute_workprecision_part")


def timed(cwd: Path, *args: str) -> float:
    start = time.perf_counter()
    subprocess.run([*SNAKEMAKE, *args], cwd=cwd, capture_output=True, text=True, check=True)
    return time.perf_counter() - start


def script_imports(script: Path) -> list[str]:
    """The import statements of a workflow script, as source lines."""
    tree = ast.parse(script.read_text())
    return [
        ast.unparse(node) for node in tree.body if isinstance(node, ast.Import | ast.ImportFrom)
    ]


def floor_workflow(root: Path, dest: Path, cores: int) -> tuple[int, list[str]]:
    """Write the floor workflow of the pipeline in ``root`` to ``dest``.

    Returns its job count and the outputs of the jobs that stand for
    :data:`SOLVER_WORK`.
    """
    dag = subprocess.run(
        [*SNAKEMAKE, f"-c{cores}", "--d3dag", "--configfile", "nopdf.yaml"],
        cwd=root,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    graph = json.loads(dag[dag.index("{") :])
    rules = {node["id"]: node["value"]["rule"] for node in graph["nodes"]}
    parents: dict[int, list[int]] = {job: [] for job in rules}
    for link in graph["edges"]:
        parents[link["v"]].append(link["u"])
    dest.mkdir(parents=True)
    shutil.copytree(REPO / "profiles" / "default", dest / "profiles" / "default")
    scripts = dest / "scripts"
    scripts.mkdir()
    lines = []
    for rule in sorted(set(rules.values()) - {"all"}):
        imports = script_imports(REPO / "workflow" / "scripts" / f"{rule}.py")
        body = "\n".join([*imports, "open(snakemake.output[0], 'w').write('done')", ""])
        (scripts / f"{rule}.py").write_text(body)
    for job, rule in rules.items():
        inputs = [f'"out/{p}.txt"' for p in parents[job]]
        if rule == "all":
            lines += [f"rule all:\n    input: {', '.join(inputs)}\n    default_target: True\n"]
            continue
        lines += [f"rule job_{job}:"]
        lines += [f"    input: {', '.join(inputs)}"] if inputs else []
        lines += [f'    output: "out/{job}.txt"', f'    script: "scripts/{rule}.py"', ""]
    (dest / "Snakefile").write_text(
        f'import os\nos.environ["PYTHONPATH"] = "{REPO / "src"}"\n\n' + "\n".join(lines)
    )
    solver_work = [f"out/{job}.txt" for job, rule in rules.items() if rule in SOLVER_WORK]
    return len(rules), solver_work


def result_bytes(root: Path) -> dict[str, bytes]:
    """Every file under ``root/results`` but the logs, by its path there."""
    results = root / "results"
    return {
        str(p.relative_to(results)): p.read_bytes()
        for p in sorted(results.rglob("*"))
        if p.is_file() and "logs" not in p.relative_to(results).parts
    }


def cold_build(source: Path, dest: Path, cores: str, configfile: Path | None) -> tuple[float, int]:
    """Time a cold build of ``configfile`` in a copy of ``source`` at ``dest``, with its jobs."""
    shutil.copytree(source, dest, ignore=GENERATED)
    configs = [dest / "nopdf.yaml"]
    configs[0].write_text(NO_PDF)
    if configfile:
        configs.append(dest / "bench.yaml")
        configs[1].write_text(configfile.read_text())
    start = time.perf_counter()
    result = subprocess.run(
        [*SNAKEMAKE, cores, "--configfile", *(p.name for p in configs)],
        cwd=dest,
        capture_output=True,
        text=True,
        check=True,
    )
    elapsed = time.perf_counter() - start
    done = [line for line in result.stderr.splitlines() if "steps (100%) done" in line]
    return elapsed, int(done[-1].split()[2]) if done else -1


def against(other: Path, configfile: Path | None, cores: str, repeats: int) -> None:
    """Time cold builds of this checkout and of ``other`` side by side, alternating."""
    times: dict[str, list[float]] = {"other": [], "this": []}
    jobs, files = {}, {}
    for _ in range(repeats):
        for name, source in (("other", other), ("this", REPO)):
            with tempfile.TemporaryDirectory() as tmp:
                root = Path(tmp) / "piperobot"
                elapsed, jobs[name] = cold_build(source, root, cores, configfile)
                files[name] = result_bytes(root)
            times[name].append(elapsed)
    what = configfile or "the paper"
    print(
        f"## cold snakemake {cores} of {what}, no PDF (medians of {repeats} rounds, alternating)"
    )
    for name, label in (("other", str(other)), ("this", "this checkout")):
        values = times[name]
        print(
            f"{label:40s} {statistics.median(values):7.1f} s (min {min(values):.1f}, "
            f"max {max(values):.1f}), {jobs[name]} jobs"
        )
    differ = sorted(
        path
        for path in files["other"].keys() | files["this"].keys()
        if files["other"].get(path) != files["this"].get(path)
    )
    print(
        f"results (logs aside): {len(files['this'])} files, "
        + (f"{len(differ)} differ: {', '.join(differ[:10])}" if differ else "the same bytes")
    )
    paired = [t / o for t, o in zip(times["this"], times["other"], strict=True)]
    ratio = statistics.median(times["this"]) / statistics.median(times["other"])
    print(
        f"this / other: ratio of medians {ratio:.2f}, "
        f"paired per round {', '.join(f'{r:.2f}' for r in paired)}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--cores", type=int, default=2)
    parser.add_argument("--against", type=Path, help="another checkout to time beside this one")
    parser.add_argument("--configfile", type=Path, help="with --against: the config to build")
    args = parser.parse_args()
    cores = f"-c{args.cores}"
    if args.against:
        against(args.against.resolve(), args.configfile, cores, args.repeats)
        return
    times: dict[str, list[float]] = {
        "cold": [],
        "floor_cold": [],
        "noop": [],
        "floor_noop": [],
        "solver_work": [],
    }
    jobs = None
    for _ in range(args.repeats):
        with tempfile.TemporaryDirectory() as tmp:
            root = checkout(Path(tmp) / "piperobot")
            (root / "nopdf.yaml").write_text(NO_PDF)
            floor = Path(tmp) / "floor"
            jobs, floor_solver_work = floor_workflow(root, floor, args.cores)
            # the targets first: --configfile takes every word after it
            times["solver_work"].append(
                timed(root, cores, *SOLVER_WORK, "--configfile", "nopdf.yaml")
            )
            timed(floor, cores, *floor_solver_work)
            times["cold"].append(timed(root, cores, "--configfile", "nopdf.yaml"))
            times["floor_cold"].append(timed(floor, cores))
            times["noop"].append(timed(root, cores, "--configfile", "nopdf.yaml"))
            times["floor_noop"].append(timed(floor, cores))
    median = {name: statistics.median(values) for name, values in times.items()}
    print(
        f"## snakemake {cores}, everything but the PDF, {jobs} jobs "
        f"(medians of {args.repeats} rounds; {', '.join(SOLVER_WORK)} built before 'cold' "
        "on both sides)"
    )
    for kind in ("cold", "noop"):
        ours, floor = times[kind], times[f"floor_{kind}"]
        print(
            f"{kind:5s} pipeline {statistics.median(ours):6.2f} s "
            f"(min {min(ours):.2f}, max {max(ours):.2f})   "
            f"floor {statistics.median(floor):6.2f} s (min {min(floor):.2f}, max {max(floor):.2f})"
            f"   ratio {median[kind] / median['floor_' + kind]:.2f}"
        )
    work = times["solver_work"]
    print(
        f"{', '.join(SOLVER_WORK)} alone {median['solver_work']:6.2f} s "
        f"(min {min(work):.2f}, max {max(work):.2f})"
    )


if __name__ == "__main__":
    main()
