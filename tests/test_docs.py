"""Every command the docs show works: it runs here, `.ci/run` runs it, or the docs say why not.

A command is a line of an ``sh`` block of README.md, docs/*.md or
benchmarks/README.md (``#`` starts a comment line, a trailing ``\\``
continues a line). Each is held to exactly one of:

- :data:`RUN`: run here, in a scratch copy of the checkout whose ``.venv``
  is the tests' environment, with the exit status given (a plain call of
  ``piperobot`` runs its ``main()`` in this process);
- :data:`SNAKEMAKE`: the same for a Snakemake command, as its dry run
  (``-n`` added) where it would build; these tests are marked ``pipeline``;
- :data:`CI`: its words appear, in order, in a command of ``.ci/run``;
- the exemptions of docs/development.md, each with its reason.

A ``yaml`` block whose first line is ``# NAME.yaml`` is written to NAME.yaml
in the page's scratch copy before the page's commands run, in page order.
"""

from __future__ import annotations

import contextlib
import os
import re
import shlex
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest
from checkout import REPO, checkout
from clirun import run_cli

PAGES = [
    REPO / "README.md",
    *sorted((REPO / "docs").glob("*.md")),
    REPO / "benchmarks" / "README.md",
]
DEVELOPMENT = REPO / "docs" / "development.md"
EXEMPTIONS_HEADING = "### Commands the tests do not run"
#: The fence languages a page may use: commands are `sh`, output and usage `text`.
LANGUAGES = {"sh", "text", "yaml", "python"}

#: Commands run in a scratch copy, with the exit status they must give.
RUN: dict[str, int] = {
    # README.md
    ".venv/bin/piperobot --help": 0,
    "source .venv/bin/activate": 0,
    ".venv/bin/piperobot check-config mine.yaml": 0,
    ".venv/bin/piperobot simulate --steps-per-period 40 --method improved --out n40.parquet": 0,
    ".venv/bin/piperobot metrics n40.parquet": 0,
    # docs/config.md
    ".venv/bin/piperobot check-config configs/design-large.yaml": 0,
    ".venv/bin/piperobot check-config bad.yaml": 2,
    ".venv/bin/piperobot schema --out config.schema.json": 0,
    # docs/studies.md
    ".venv/bin/piperobot design --omega-num 20 --steps-per-period 40 --out design.parquet": 0,
    # docs/cli.md
    ".venv/bin/piperobot --version": 0,
    ".venv/bin/piperobot simulate --help": 0,
    ".venv/bin/piperobot simulate --time-step 0.05 --method conventional --periods 2 --f=-1"
    " --out slow.parquet": 0,
    ".venv/bin/piperobot exact --periods 2 --out exact.parquet": 0,
    ".venv/bin/piperobot metrics slow.parquet": 0,
    ".venv/bin/piperobot design --omega-num 10 --h-ratio 0 --h-ratio 0.5 --forcing constant"
    " --out map.parquet": 0,
    ".venv/bin/piperobot simulate --steps-per-period 40 --method improved --h1 1 --h1 2"
    " --out twice.parquet": 2,
    # docs/development.md
    ".venv/bin/piperobot compare-metrics tests/baseline/metrics.csv tests/baseline/metrics.csv"
    " --rtol 1e-9 --atol 1e-12": 0,
}

#: Snakemake commands run in a scratch copy: "dry" adds -n, "run" runs as written.
SNAKEMAKE: dict[str, tuple[str, int]] = {
    ".venv/bin/snakemake -c2 --configfile mine.yaml": ("dry", 0),
    ".venv/bin/snakemake -c2 --configfile mine.yaml --config output_dir=results-mine": ("dry", 0),
    ".venv/bin/snakemake -c2": ("dry", 0),
    ".venv/bin/snakemake -c8": ("dry", 0),
    ".venv/bin/snakemake --unlock": ("run", 0),
    ".venv/bin/snakemake -c2 --configfile configs/design-large.yaml": ("dry", 0),
    ".venv/bin/snakemake -n --config model='{h1: 0.2, h2: 5.0e-2}'": ("run", 0),
    # two warnings left on purpose (docs/development.md)
    ".venv/bin/snakemake --lint": ("run", 1),
}

#: Commands that .ci/run runs (long builds, the suite, the checkers, a real Slurm).
CI: set[str] = {
    "bash scripts/setup.sh && .venv/bin/snakemake -c2",
    "bash scripts/setup.sh && .venv/bin/python -m pytest",
    ".venv/bin/snakemake --report results/report.html",
    ".venv/bin/python scripts/check_venv.py",
    ".venv/bin/python scripts/check_lock.py",
    "bash tests/slurm/run_sweep.sh",
    ".venv/bin/ruff check src tests benchmarks workflow/scripts scripts",
    ".venv/bin/ruff format --check src tests benchmarks workflow/scripts scripts",
    ".venv/bin/mypy src/piperobot src/snakemake_logger_plugin_piperobot",
    ".venv/bin/snakefmt --check Snakefile workflow/rules",
    ".venv/bin/piperobot compare-metrics results/metrics.csv tests/baseline/metrics.csv",
    ".venv/bin/snakemake -c2 --configfile configs/own-study.yaml",
}


def _blocks(page: Path) -> list[tuple[str, list[str], int]]:
    """The fenced blocks of a page: (language, lines, line number of the fence)."""
    blocks, current = [], None
    for number, line in enumerate(page.read_text().splitlines(), 1):
        if line.startswith("```"):
            if current is None:
                current = (line[3:].strip(), [], number)
            else:
                blocks.append(current)
                current = None
        elif current is not None:
            current[1].append(line)
    assert current is None, f"{page.name}: the block of line {current[2]} is not closed"
    return blocks


def _commands(page: Path) -> list[str]:
    commands = []
    for language, lines, _ in _blocks(page):
        if language != "sh":
            continue
        pending = ""
        for line in lines:
            line = pending + line.strip()
            pending = ""
            if line.endswith("\\"):
                pending = line[:-1].rstrip() + " "
            elif line and not line.startswith("#"):
                commands.append(line)
        assert not pending, f"{page.name}: a command ends with a continuation: {pending}"
    return commands


def _files(page: Path) -> dict[str, str]:
    """The yaml blocks of a page that name a file on their first line."""
    files = {}
    for language, lines, _ in _blocks(page):
        if language == "yaml" and lines and re.fullmatch(r"# [\w.-]+\.yaml", lines[0]):
            files[lines[0][2:]] = "\n".join(lines[1:]) + "\n"
    return files


def _exemptions() -> dict[str, str]:
    """The exemption list of docs/development.md: command -> reason."""
    text = DEVELOPMENT.read_text()
    assert EXEMPTIONS_HEADING in text, f"docs/development.md lost {EXEMPTIONS_HEADING!r}"
    section = text.split(EXEMPTIONS_HEADING, 1)[1].split("\n#", 1)[0]
    entries = {}
    for line in section.splitlines():
        if line.startswith("- "):
            match = re.fullmatch(r"- `([^`]+)`: (\S.*)", line)
            assert match, f"an exemption is '- `command`: reason', not {line!r}"
            assert match[1] not in entries, f"exempted twice: {match[1]}"
            entries[match[1]] = match[2]
    return entries


DOCUMENTED = {page: _commands(page) for page in PAGES}
EXEMPT = _exemptions()


def _words(command: str) -> list[str]:
    return [word.removeprefix(".venv/bin/") for word in command.split()]


def _ci_commands() -> list[list[str]]:
    """The commands of .ci/run, each as its words, split at &&, ;, | and parentheses."""
    text = (REPO / ".ci" / "run").read_text().replace("\\\n", " ")
    commands = []
    for line in text.splitlines():
        if line.strip().startswith("#"):
            continue
        for part in re.split(r"&&|\|\||;|\||\(|\)", line):
            if words := _words(part):
                commands.append(words)
    return commands


def _in_order(words: list[str], within: list[str]) -> bool:
    rest = iter(within)
    return words[0] == within[0] and all(word in rest for word in words)


def test_every_page_has_commands_and_only_sh_blocks_hold_them():
    for page in PAGES:
        for language, lines, number in _blocks(page):
            assert language in LANGUAGES, (
                f"{page.relative_to(REPO)}:{number}: a ```{language} block; command blocks are"
                f" ```sh, output ```text (docs/development.md)"
            )
            if language == "sh":
                prompts = [line for line in lines if line.lstrip().startswith("$ ")]
                assert not prompts, f"{page.relative_to(REPO)}:{number}: no prompts: {prompts}"
    assert all(DOCUMENTED[page] for page in PAGES if page.parent.name == "docs")


def test_every_command_is_run_matched_or_exempted():
    lists = {"RUN": set(RUN), "SNAKEMAKE": set(SNAKEMAKE), "CI": CI, "exempt": set(EXEMPT)}
    problems = []
    for page, commands in DOCUMENTED.items():
        for command in commands:
            ways = [name for name, held in lists.items() if command in held]
            if len(ways) != 1:
                problems.append(f"{page.relative_to(REPO)}: {command!r} is in {ways or 'none'}")
    shown = {command for commands in DOCUMENTED.values() for command in commands}
    for name, held in lists.items():
        problems += [f"{name} holds {c!r}, which no page shows" for c in sorted(held - shown)]
    assert not problems, (
        "every command of the docs is run by tests/test_docs.py, matched against .ci/run or"
        " exempted in docs/development.md:\n" + "\n".join(problems)
    )


def test_every_exemption_gives_its_reason():
    assert EXEMPT
    for command, reason in EXEMPT.items():
        assert len(reason.split()) >= 3, f"the reason for {command!r} says too little: {reason}"


@pytest.mark.parametrize("command", sorted(CI))
def test_ci_runs_the_commands_it_is_credited_with(command):
    ci = _ci_commands()
    for part in command.split("&&"):
        words = _words(part)
        assert any(_in_order(words, within) for within in ci), (
            f"{part.strip()!r} is in no command of .ci/run"
        )


def _scratch(page: Path, dest: Path) -> Path:
    """A copy of the checkout with the tests' environment as .venv and the page's files."""
    venv = Path(sys.prefix)
    if not (venv / "bin" / "piperobot").exists():
        pytest.skip(f"the tests' Python ({sys.prefix}) is no environment with piperobot")
    root = checkout(dest)
    (root / ".venv").symlink_to(venv, target_is_directory=True)
    for name, text in _files(page).items():
        (root / name).write_text(text)
    return root


def _run(root: Path, command: str) -> subprocess.CompletedProcess:
    env = {
        **os.environ,
        "PATH": os.pathsep.join([str(root / ".venv" / "bin"), os.environ.get("PATH", "")]),
        # the copy's package first, whatever the environment has installed
        "PYTHONPATH": str(root / "src"),
    }
    return subprocess.run(
        ["bash", "-c", command], cwd=root, env=env, capture_output=True, text=True, timeout=600
    )


def _in_process(command: str) -> bool:
    """Whether ``command`` is one call of the command line, which main() runs alike here.

    Each child would pay a second of imports; what a child adds (the console
    script, the environment) is tested by tests/test_faults.py and test_setup.py.
    """
    return command.startswith(".venv/bin/piperobot ") and not set(command) & set("|;&<>$`")


def _check(page: Path, tmp_path: Path, plan: dict[str, tuple[str, int]], at_once: int = 1) -> None:
    """Run the commands of ``page`` that ``plan`` names, in order or ``at_once`` at a time."""
    todo = [command for command in DOCUMENTED[page] if command in plan]
    root = _scratch(page, tmp_path / "piperobot")

    def failure(command: str) -> str | None:
        how, status = plan[command]
        if _in_process(command):
            result = run_cli(*shlex.split(command)[1:], cwd=root)
        else:
            result = _run(root, f"{command} -n" if how == "dry" else command)
        if result.returncode == status:
            return None
        return (
            f"{command!r} ({how}) exited {result.returncode}, not {status}:\n"
            f"{result.stdout[-2000:]}{result.stderr[-2000:]}"
        )

    if at_once == 1:  # in this thread: main() in-process sets signal handlers
        failures = [text for text in map(failure, todo) if text]
    else:
        assert not any(map(_in_process, todo)), "in-process commands run one at a time"
        with ThreadPoolExecutor(at_once) as pool:
            failures = [text for text in pool.map(failure, todo) if text]
    assert not failures, f"{page.relative_to(REPO)}:\n" + "\n".join(failures)


def _pages(plan) -> list:
    """The pages that show a command of ``plan``, each a parameter named by its path."""
    return [
        pytest.param(page, id=str(page.relative_to(REPO)))
        for page in PAGES
        if any(command in plan for command in DOCUMENTED[page])
    ]


@pytest.mark.parametrize("page", _pages(RUN))
def test_the_commands_of_a_page_run(page, tmp_path):
    _check(page, tmp_path, {command: ("run", status) for command, status in RUN.items()})


@pytest.mark.pipeline
@pytest.mark.parametrize("page", _pages(SNAKEMAKE))
def test_the_snakemake_commands_of_a_page_run(page, tmp_path):
    # dry runs, --unlock and --lint change nothing the others read: two at a time
    _check(page, tmp_path, SNAKEMAKE, at_once=2)


def _python(page: Path) -> str:
    return "\n".join(
        "\n".join(lines) for language, lines, _ in _blocks(page) if language == "python"
    )


@pytest.mark.parametrize(
    "page", [pytest.param(page, id=str(page.relative_to(REPO))) for page in PAGES if _python(page)]
)
def test_the_python_of_a_page_runs(page, tmp_path):
    # in this process, in a namespace of its own: a child would only add a
    # second of imports (the package is this checkout's in both)
    code = compile(_python(page), f"{page.relative_to(REPO)} (python blocks)", "exec")
    with contextlib.chdir(tmp_path):
        exec(code, {"__name__": "__main__"})
