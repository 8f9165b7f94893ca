"""Time the tests and CI beside another commit's: the quick loop, the whole suite, ``.ci/run``.

Each side is a clone of its commit in a scratch folder (this checkout's
``HEAD``, and ``--base``), set up by its own ``scripts/setup.sh``. Then, in
each round, one after the other and base first:

- the quick loop, as each side's ``docs/development.md`` writes it: CPU time
  (user + system, the children it waited for included) and wall time;
- the whole suite (``python -m pytest``), wall time (``--suite`` only: about
  ten minutes a side), as ``.ci/run`` runs it: a side whose tests read a
  given build of the paper (``PIPEROBOT_TEST_PAPER_BUILD``) is given one,
  built before the rounds and not timed, as CI's rebuild is;
- ``bash .ci/run`` in a fresh clone, as CI runs it, wall time (``--ci``
  only: about 15 minutes a side).

Every command runs with a stock environment (``PATH=/usr/bin:/bin``, ``HOME``,
``CI=true`` for ``.ci/run``), so nothing of the caller's shell changes the
figures. Reported are each figure's median over ``--rounds`` with its range,
and the ratio now/base of the medians. Run it on an otherwise idle machine:

    python benchmarks/bench_tests.py [--base cdc276b] [--rounds 3] [--suite] [--ci] [--no-quick]
"""

from __future__ import annotations

import argparse
import os
import re
import shlex
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from sides import spread

HERE = Path(__file__).resolve().parents[1]
STOCK = {"PATH": "/usr/bin:/bin", "HOME": os.environ.get("HOME", "/root"), "LANG": "C.UTF-8"}


def clone(rev: str, dest: Path, setup: bool = True) -> Path:
    """A clone of this repository at ``rev`` in ``dest``, with its .venv set up if ``setup``."""
    subprocess.run(["git", "clone", "--quiet", str(HERE), str(dest)], check=True)
    subprocess.run(["git", "-C", str(dest), "checkout", "--quiet", rev], check=True)
    if setup:
        subprocess.run(["bash", "scripts/setup.sh"], cwd=dest, env=STOCK, check=True)
    return dest


def quick_loop(root: Path) -> list[str]:
    """The quick loop's command, as the side's docs/development.md writes it."""
    text = (root / "docs" / "development.md").read_text()
    section = text.split("## The quick loop", 1)[1]
    line = re.search(r"^\.venv/bin/python -m pytest .*$", section, re.MULTILINE)
    assert line, f"{root}: no quick loop in docs/development.md"
    return shlex.split(line[0])


def run(root: Path, command: list[str], env: dict[str, str]) -> tuple[float, float]:
    """Run ``command`` in ``root``; its (wall, CPU) seconds, children included."""
    start = time.perf_counter()
    child = subprocess.Popen(
        command, cwd=root, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE
    )
    _, status, usage = os.wait4(child.pid, 0)
    wall = time.perf_counter() - start
    child.returncode = os.waitstatus_to_exitcode(status)
    if child.returncode != 0:
        sys.exit(f"{shlex.join(command)} in {root} exited {child.returncode}")
    return wall, usage.ru_utime + usage.ru_stime


def suite_environment(root: Path) -> dict[str, str]:
    """The environment of the side's suite: its paper built first, where its tests read one."""
    if "PIPEROBOT_TEST_PAPER_BUILD" not in (root / "tests" / "conftest.py").read_text():
        return STOCK  # the side's suite builds the paper itself
    (root / "ci.yaml").write_text("paper: {pdf: always}\n")
    build = [".venv/bin/snakemake", "-c2", "--configfile", "ci.yaml"]
    subprocess.run(build, cwd=root, env=STOCK, check=True, capture_output=True)
    return {**STOCK, "PIPEROBOT_TEST_PAPER_BUILD": str(root)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", default="cdc276b", help="the commit to compare with")
    parser.add_argument("--rounds", type=int, default=3, help="rounds of every measurement")
    parser.add_argument("--suite", action="store_true", help="time the whole suite too")
    parser.add_argument("--ci", action="store_true", help="time .ci/run too")
    parser.add_argument("--no-quick", action="store_true", help="leave out the quick loop")
    args = parser.parse_args()
    head = subprocess.run(
        ["git", "-C", str(HERE), "rev-parse", "--short", "HEAD"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    names = [] if args.no_quick else ["quick loop CPU (s)", "quick loop wall (s)"]
    names += ["suite wall (s)"] if args.suite else []
    names += ["ci wall (s)"] if args.ci else []
    figures: dict[str, dict[str, list[float]]] = {name: {"base": [], "now": []} for name in names}
    with tempfile.TemporaryDirectory() as scratch:
        sides = {
            "base": clone(args.base, Path(scratch) / "base"),
            "now": clone(head, Path(scratch) / "now"),
        }
        suite_env = {side: suite_environment(root) for side, root in sides.items() if args.suite}
        for k in range(args.rounds):
            for side, root in sides.items() if not args.no_quick else ():
                wall, cpu = run(root, quick_loop(root), STOCK)
                figures["quick loop CPU (s)"][side].append(cpu)
                figures["quick loop wall (s)"][side].append(wall)
                print(f"round {k + 1}, {side}: quick loop {cpu:.1f} s CPU, {wall:.1f} s wall")
            for side, root in sides.items() if args.suite else ():
                wall, _ = run(root, [".venv/bin/python", "-m", "pytest", "-q"], suite_env[side])
                figures["suite wall (s)"][side].append(wall)
                print(f"round {k + 1}, {side}: suite {wall:.1f} s wall")
            for side in sides if args.ci else ():
                # a fresh clone, as CI's: .ci/run makes its environments itself
                rev = args.base if side == "base" else head
                fresh = clone(rev, Path(scratch) / f"ci-{side}-{k}", setup=False)
                wall, _ = run(fresh, ["bash", ".ci/run"], {**STOCK, "CI": "true"})
                figures["ci wall (s)"][side].append(wall)
                print(f"round {k + 1}, {side}: .ci/run {wall:.1f} s wall")
    print(f"\nbase {args.base}, now {head}; {args.rounds} round(s); median [range]")
    print("| figure | base | now | now/base |")
    print("|---|---|---|---|")
    for name, by_side in figures.items():
        cells = [spread(v, 1) for v in by_side.values()]
        ratio = statistics.median(by_side["now"]) / statistics.median(by_side["base"])
        print(f"| {name} | {cells[0]} | {cells[1]} | {ratio:.2f}x |")


if __name__ == "__main__":
    main()
