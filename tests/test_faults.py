"""A corpus of bad inputs and faults: every refusal is one line, exit 2, nothing written.

Grow it: each entry is an input that once did harm (a hang, a traceback, a
clobbered file, a wrong number). Work that must be refused before it starts
runs in a child process with a memory limit and a timeout, so a regression
fails fast instead of exhausting the machine.
"""

import json
import os
import re
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from builds import NO_PDF, SNAKEMAKE, built_copy, result_files, snakemake
from checkout import REPO
from clirun import Ran, run_cli

from piperobot.cli import main
from piperobot.config import Case
from piperobot.numerics.exact import solve_exact
from piperobot.numerics.methods import simulate

SIMULATE = ["simulate", "--steps-per-period", "40", "--method", "improved"]
MEMORY_LIMIT = 1 << 30  # 1 GiB: far above a refusal's needs, far below a runaway's


#: Run each command of the JSON list on stdin with ``main`` and print what it did.
_BATCH = f"""
import resource
resource.setrlimit(resource.RLIMIT_AS, ({MEMORY_LIMIT}, {MEMORY_LIMIT}))
import contextlib, io, json, sys
from piperobot.cli import main
ran = []
for args in json.load(sys.stdin):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main(args)
    ran.append([status, out.getvalue(), err.getvalue()])
json.dump(ran, sys.stdout)
"""


def run_limited(commands: list[list[str]], cwd: Path | None = None) -> list[Ran]:
    """Run ``commands`` one after the other in one child with a memory limit and a timeout.

    For work that must be refused before it starts: a regression that starts
    it fails here at the limit, instead of exhausting the machine running the
    tests.
    """
    child = subprocess.run(
        [sys.executable, "-c", _BATCH],
        input=json.dumps(commands),
        capture_output=True,
        text=True,
        timeout=120,  # a hang guard for a runaway, not a bound the test asserts
        cwd=cwd,
    )
    assert child.returncode == 0, child.stderr[-3000:]
    return [Ran(*ran) for ran in json.loads(child.stdout)]


def assert_one_line_refusal(result, *expected):
    assert result.returncode == 2, (result.returncode, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert "Traceback" not in result.stderr
    for text in expected:
        assert text in lines[0], lines[0]
    return lines[0]


# --- bounded work: refused before any work, in a fixed limit -------------------------

PAST_TWO_MILLION = ["--steps-per-period", "200001", "--periods", "10"]
UNBOUNDED = [
    ([*SIMULATE[:1], "--time-step", "1e-300", "--method", "improved"], "--steps-per-period"),
    ([*SIMULATE[:1], "--time-step", "5e-324", "--method", "improved"], "--steps-per-period"),
    ([*SIMULATE[:1], "--time-step", "1e-12", "--method", "improved"], "limit of 2,000,000"),
    ([*SIMULATE, "--periods", "1e9"], "--periods"),
    ([*SIMULATE, "--periods", "1e308"], "--periods"),
    (["simulate", "--steps-per-period", "10000000", "--method", "improved"], "2000000"),
    (["exact", "--periods", "1e9"], "--periods"),
    (["exact", "--points-per-period", "1000000", "--periods", "1000"], "limit of 4000000"),
    ([*SIMULATE, "--omega", "1e-308"], "--omega"),
    (["exact", "--omega", "1e-308"], "--omega"),
    ([*SIMULATE, "--f", "1e308"], "--f"),
    ([*SIMULATE, "--v0", "1e308"], "--v0"),
    ([*SIMULATE, "--h1", "1e308"], "--h1"),
    # one step past the limit of 2,000,000 (exactly 2,000,000 runs)
    (
        ["simulate", *PAST_TWO_MILLION, "--method", "conventional"],
        "2,000,010 time steps exceed the limit of 2,000,000",
    ),
    (["design", *PAST_TWO_MILLION, "--omega-num", "1", "--h-ratio", "0.1"], "limit of 2,000,000"),
]


#: Friction too strong for the exact solution's arithmetic (the limit is 1e12).
PAST_THE_LIMIT = [
    ["exact", "--h1", "1e50"],
    ["exact", "--h2", "1e100"],
    ["exact", "--omega", "1e-50"],
    ["simulate", "--steps-per-period", "40", "--method", "improved", "--h1", "1e100"],
    ["exact", "--h1", "1.0001e12"],
    ["design", "--h1", "1e100", "--omega-num", "2"],
    ["design", "--h1", "2e11", "--omega-num", "2"],  # h1 over the lowest omega, 0.1
]


@pytest.fixture(scope="module")
def refused_up_front(tmp_path_factory):
    """What each command of UNBOUNDED and PAST_THE_LIMIT did, all in one limited child.

    Keyed by the command's words without ``--out``; also the ``--out`` they
    were all given, which must not exist after.
    """
    out = tmp_path_factory.mktemp("refused") / "out.parquet"
    commands = [args for args, _ in UNBOUNDED] + PAST_THE_LIMIT
    ran = run_limited([[*args, "--out", str(out)] for args in commands])
    return {tuple(args): r for args, r in zip(commands, ran, strict=True)}, out


@pytest.mark.parametrize("k", range(len(UNBOUNDED)), ids=[e for _, e in UNBOUNDED])
def test_unbounded_work_is_refused_before_it_starts(refused_up_front, k):
    ran, out = refused_up_front
    args, expected = UNBOUNDED[k]
    assert_one_line_refusal(ran[tuple(args)], expected)
    assert not out.exists()


def test_a_run_that_overflows_stops_with_one_line():
    # the validated ranges do not keep every run finite (omega 1e-100 with
    # f 1e100 overflows within them); the loop's own check stops such a run
    from piperobot import Case, ModelParams, simulate
    from piperobot.numerics.methods import SimulationError

    model = ModelParams.model_construct(omega=1.0, f=1e308, h1=1.0, h2=0.1, x0=0.0, v0=0.0)
    case = Case.model_construct(
        model=model, steps_per_period=40, T=None, method="improved", periods=10.0
    )
    with pytest.raises(SimulationError) as info:
        simulate(case)
    assert "overflowed at t = " in str(info.value) and "\n" not in str(info.value)


# --- one line, never a traceback -----------------------------------------------------


def _out_cases(tmp_path):
    (tmp_path / "file").write_text("")
    (tmp_path / "dir").mkdir()
    return [
        str(tmp_path / "dir"),
        "",
        f"{tmp_path}/newdir/",
        str(tmp_path / "file" / "x.parquet"),
        str(tmp_path / ("n" * 250 + ".parquet")),
        "/proc/piperobot/x.parquet",
    ]


def test_bad_out_paths_give_one_line(tmp_path):
    before = sorted(p.name for p in tmp_path.iterdir())
    for out in _out_cases(tmp_path):
        assert_one_line_refusal(run_cli(*SIMULATE, "--out", out), "--out")
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted({*before, "dir", "file"})
    assert list((tmp_path / "dir").iterdir()) == []


def test_schema_out_gives_one_line(tmp_path):
    (tmp_path / "file").write_text("")
    assert_one_line_refusal(run_cli("schema", "--out", str(tmp_path / "file" / "s.json")))
    assert run_cli("schema", "--out", str(tmp_path / "new" / "s.json")).returncode == 0


CONFIGS = {
    "binary": b"\x00\x01\x02\xff\xfe",
    "latin-1": "model: {f: 1.0}  # caf\xe9\n".encode("latin-1"),
    # deeper than the composer's recursion goes (about 500 levels); PyYAML's
    # scanner takes time quadratic in the depth (2 s at 5,000 levels, 0.3 s here)
    "nested lists": b"model: " + b"[" * 800 + b"]" * 800 + b"\n",
    "nested maps": b"model: " + b"{a: " * 400 + b"1" + b"}" * 400 + b"\n",
    "alias bomb": (
        b"a: &a [x, x, x, x, x, x, x, x, x]\n"
        + b"".join(
            f"{c}: &{c} [{', '.join(['*' + p] * 9)}]\n".encode()
            for p, c in zip("abcdefgh", "bcdefghi", strict=True)
        )
        + b"model: {f: *i}\n"
    ),
    "empty": b"",
    "comment only": b"# nothing here\n",
    "duplicate key": b"model: {f: 1.0, f: 2.0}\n",
    "not a mapping": b"- 1\n- 2\n",
    "bad yaml": b"model: {f: [1, 2}\n",
    "python tag": b"model: !!python/object/apply:os.system ['true']\n",
    "huge list": b"cases: {grid: {steps_per_period: [" + b"40, " * 5000 + b"40]}}\n",
    "bool number": b"cases: {grid: {steps_per_period: [true]}}\n",
    "string number": b"model: {h1: '1.0'}\n",
    "huge periods": b"simulation: {periods: 1e9}\n",
    "periodic name": (
        b"cases: {extra: [{name: run00000000000000000000, steps_per_period: 8, "
        b"method: improved}]}\n"
    ),
    "h_ratio one": b"studies: {design: {h_ratio: [1.0]}}\n",
    "design too long": b"studies: {design: {periods: 100000, steps_per_period: [80]}}\n",
    "removed integrator": b"simulation: {integrator: newmark}\n",
}


@pytest.fixture(scope="module")
def bad_config_refusals(tmp_path_factory):
    """What check-config did with each of CONFIGS, all in one limited child (a bomb may blow)."""
    folder = tmp_path_factory.mktemp("configs")
    for k, text in enumerate(CONFIGS.values()):
        (folder / f"bad{k}.yaml").write_bytes(text)
    commands = [["check-config", f"bad{k}.yaml"] for k in range(len(CONFIGS))]
    return dict(zip(CONFIGS, run_limited(commands, cwd=folder), strict=True))


@pytest.mark.parametrize("name", CONFIGS)
def test_bad_config_files_give_one_short_line(bad_config_refusals, name):
    line = assert_one_line_refusal(bad_config_refusals[name])
    assert len(line) < 400


def _write_csv(path, text):
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    return str(path)


@pytest.mark.parametrize(
    "text, expected",
    [
        ("", "empty"),
        ("case,x_end\nn40,abc\n", "not a number"),
        (b"case,x_end\nn40,1.0\ncaf\xe9,2\n", "UTF-8"),
        ("case,x_end\nn40,1.0\nn40,2.0\n", "more than once"),
        ("a,b\n1,2\n", "no 'case' column"),
    ],
)
def test_compare_metrics_refuses_bad_tables_with_status_2(tmp_path, text, expected):
    good = _write_csv(tmp_path / "good.csv", "case,x_end\nn40,1.0\n")
    bad = _write_csv(tmp_path / "bad.csv", text)
    assert_one_line_refusal(run_cli("compare-metrics", bad, good), expected)
    assert_one_line_refusal(run_cli("compare-metrics", good, bad), expected)


def test_metrics_of_bad_files_give_one_line(tmp_path):
    from samplefiles import samples_bytes

    from piperobot import Case, simulate

    case = Case(steps_per_period=40)
    samples = simulate(case)
    files = {
        "zero rows": samples_bytes(samples.iloc[:0], case),
        "nan": samples_bytes(samples.assign(x=float("nan")), case),
        "random": os.urandom(2000),
    }
    for name, data in files.items():
        path = tmp_path / f"{name}.parquet"
        path.write_bytes(data)
        assert_one_line_refusal(run_cli("metrics", str(path)), "FILE")
    assert_one_line_refusal(run_cli("metrics", str(tmp_path / "missing.parquet")), "no such")


def test_metrics_json_is_valid_even_without_a_full_period(tmp_path, capsys):
    import json

    out = tmp_path / "short.parquet"
    assert main([*SIMULATE, "--periods", "0.3", "--out", str(out)]) == 0
    capsys.readouterr()
    assert main(["metrics", str(out)]) == 0
    text = capsys.readouterr().out
    assert "NaN" not in text and "Infinity" not in text
    assert json.loads(text)["drift_per_period"] is None


HOOKS = REPO / "tests" / "hooks"  # its sitecustomize.py: the Ctrl-C tests' hooks


def _hooked_child(command, tmp_path, **hooks):
    """Start ``command`` with the hooks of ``tests/hooks`` (``PIPEROBOT_TEST_<name>``).

    The child runs this checkout's package (``src`` next on ``PYTHONPATH``);
    returns it and the read end of the pipe its hooks report on.
    """
    report, write_end = os.pipe()
    path = [str(HOOKS), str(REPO / "src"), os.environ.get("PYTHONPATH", "")]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, path)))
    env.update({f"PIPEROBOT_TEST_{name.upper()}": value for name, value in hooks.items()})
    env["PIPEROBOT_TEST_FD"] = str(write_end)
    child = subprocess.Popen(
        command,
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        pass_fds=[write_end],
        env=env,
        cwd=tmp_path,
    )
    os.close(write_end)  # the child's copy is the only one: its exit ends the pipe
    return child, os.fdopen(report, "rb")


def test_ctrl_c_while_it_solves_exits_130_quietly_and_writes_nothing(tmp_path):
    # the hook holds the child inside solve_exact until its stdin closes: the
    # signal comes during the work, which cannot have finished first (a sleep
    # of 2 s guessed this: on a loaded machine the signal could come before
    # main() had started, or after the solve had finished)
    out = tmp_path / "x.parquet"
    command = [sys.executable, "-m", "piperobot.cli", "exact", "--out", str(out)]
    child, report = _hooked_child(command, tmp_path, hold="piperobot.numerics.exact:solve_exact")
    try:
        assert report.readline() == b"ready in piperobot.numerics.exact.solve_exact\n"
        child.send_signal(signal.SIGINT)
        _, err = child.communicate(timeout=60)  # closes stdin: the hold ends
    finally:
        child.kill()
        report.close()
    # the mistakes caught: a traceback or another status for Ctrl-C in the
    # work, or a file (or its temporary) written after it
    assert (child.returncode, err) == (130, b"")
    assert list(tmp_path.iterdir()) == []


def test_tiny_forcing_still_counts_the_crossings(capsys, tmp_path):
    import json

    out = tmp_path / "tiny.parquet"
    assert (
        main(
            [
                "simulate",
                "--steps-per-period",
                "40",
                "--method",
                "conventional",
                "--f",
                "1e-300",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    capsys.readouterr()
    assert main(["metrics", str(out)]) == 0
    # eqs (1)-(4) are linear in f once the signs are fixed: the switches of f = 1
    paper = Case(steps_per_period=40, method="conventional")
    switches = solve_exact(paper.model, paper.t_end).switch_times
    assert json.loads(capsys.readouterr().out)["n_crossings"] == len(switches)


def test_version_and_help():
    from importlib.metadata import version

    result = run_cli("--version")
    assert result.stdout.strip() == f"piperobot {version('piperobot')}"
    help_text = run_cli("simulate", "--help").stdout
    assert "{conventional,improved}" in help_text and "where to write" in help_text
    assert "Newmark" in help_text
    assert run_cli("metrics", "--help").stdout.count("written by simulate or exact") == 1


# --- wrong data never reaches the tables (issue: a swapped or edited input) -----------


def _refused(root, *targets):
    """Run the build to ``targets``; it must fail with one line per failed job, naming a file."""
    result = snakemake(root, *targets, "--configfile", "nopdf.yaml", check=False)
    assert result.returncode != 0
    failed = [line for line in result.stderr.splitlines() if " failed: " in line]
    assert failed and all("Traceback" not in line for line in failed), result.stderr
    return failed


@pytest.mark.pipeline
def test_swapped_samples_are_refused_by_the_job_and_the_advice_restores(tmp_path, small_builds):
    # each way a samples file can be wrong is refused by read_input_samples
    # (tests/test_jobs.py); here the job that reads one says so in one line
    # naming it, and its advice (delete it, run again) restores the build
    root = built_copy(small_builds, tmp_path / "piperobot")
    (root / "nopdf.yaml").write_text(NO_PDF)
    samples = root / "results" / "simulations"
    target = samples / "n40-improved.parquet"
    shutil.copy(samples / "n80-improved.parquet", target)
    failed = _refused(root, "results/metrics/n40-improved.json")
    assert any(f"{target.relative_to(root)} cannot be used" in line for line in failed)
    assert any("delete it and run again" in line for line in failed)
    target.unlink()  # the advice, which makes it anew
    snakemake(root, "--configfile", "nopdf.yaml")
    rebuilt, reference = result_files(root), result_files(small_builds[1])
    assert rebuilt.pop("paper/main.pdf") == reference.pop("paper/main.pdf")  # not rebuilt
    assert rebuilt == reference


@pytest.mark.pipeline
def test_a_chunk_of_another_design_study_is_refused(tmp_path, small_builds):
    root = built_copy(small_builds, tmp_path / "piperobot")
    (root / "nopdf.yaml").write_text(NO_PDF)
    chunk = root / "results" / "studies" / "design" / "chunks" / "0.parquet"
    before = chunk.read_bytes()
    main(["design", "--omega-num", "3", "--h-ratio", "0.3", "--out", str(chunk)])
    failed = _refused(root, "results/studies/design/design.parquet")
    assert any("another study or chunk" in line for line in failed)
    chunk.unlink()
    snakemake(root, "results/studies/design/design.parquet", "--configfile", "nopdf.yaml")
    assert chunk.read_bytes() == before


@pytest.mark.pipeline
def test_a_hand_edited_metrics_file_is_refused_by_the_tables_job(tmp_path, small_builds):
    # each way a metrics file can be wrong is refused by read_input_metrics
    # (tests/test_jobs.py); here the job that reads them says so in one line
    # naming the file, and the good file makes the same table again
    root = built_copy(small_builds, tmp_path / "piperobot")
    (root / "nopdf.yaml").write_text(NO_PDF)
    path = root / "results" / "metrics" / "n40-improved.json"
    good = path.read_text()
    values = json.loads(good)
    values.pop("v_end")
    path.write_text(json.dumps(values))
    (failed,) = _refused(root, "results/metrics.csv")
    assert "make_tables failed:" in failed and str(path.relative_to(root)) in failed
    assert "v_end: Field required" in failed
    path.write_text(good)
    snakemake(root, "results/metrics.csv", "--configfile", "nopdf.yaml")
    assert (root / "results" / "metrics.csv").read_bytes() == (
        small_builds[1] / "results" / "metrics.csv"
    ).read_bytes()


@pytest.mark.pipeline
def test_a_results_folder_that_cannot_be_written_stops_the_run_in_one_line(tmp_path, small_builds):
    root = built_copy(small_builds, tmp_path / "piperobot")
    (root / "nopdf.yaml").write_text(NO_PDF)
    simulations = root / "results" / "simulations"
    command = [*SNAKEMAKE, "-c2", "--forcerun", "simulate_case", "--configfile", "nopdf.yaml"]
    if os.geteuid() == 0:  # root writes through permissions: a read-only mount stops it
        script = (
            f"mount --bind {simulations} {simulations} && "
            f"mount -o remount,bind,ro {simulations} && exec {' '.join(command)}"
        )
        command = ["unshare", "-m", "sh", "-c", script]
    else:
        simulations.chmod(0o555)
    result = subprocess.run(command, cwd=root, capture_output=True, text=True, timeout=300)
    simulations.chmod(0o755)
    assert result.returncode != 0
    assert "Traceback" not in result.stderr
    (line,) = [x for x in result.stderr.splitlines() if "not writable" in x]
    assert "results/simulations" in line


# --- limits that hold at their edges ------------------------------------------------------


def test_a_planted_fifo_with_a_temporary_name_does_not_hang_the_writer(tmp_path):
    from piperobot.atomic import _temporary_prefix

    out = tmp_path / "n40.parquet"
    os.mkfifo(tmp_path / f"{_temporary_prefix(out)}planted.tmp")
    os.symlink("/dev/zero", tmp_path / f"{_temporary_prefix(out)}link.tmp")
    # in a child: a writer that opens the fifo hangs, and the guard ends it
    (result,) = run_limited([[*SIMULATE, "--out", str(out)]])
    assert result.returncode == 0 and out.is_file()
    # neither was ours: both stay
    assert len(list(tmp_path.glob(".piperobot-*.tmp"))) == 2


def test_a_config_that_makes_too_many_jobs_is_refused_at_once(tmp_path, monkeypatch, capsys):
    # the mistake caught: counting the jobs by making them (ten million chunk
    # names and rows are hundreds of MB), which a time bound told only on a
    # quiet machine; the memory Python allocates is the same on every machine
    import tracemalloc

    path = tmp_path / "jobs.yaml"
    config = "studies: {{design: {{omega: {{num: {}}}, h_ratio: [0.1], chunk_size: 1}}}}\n"
    monkeypatch.chdir(tmp_path)
    path.write_text(config.format(10) + "paper: {pdf: never}\n")
    assert main(["check-config", str(path)]) == 0  # loads what the check needs
    path.write_text(config.format(10_000_000) + "paper: {pdf: never}\n")
    capsys.readouterr()
    tracemalloc.start()
    try:
        status = main(["check-config", str(path)])
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert_one_line_refusal(Ran(status, stderr=capsys.readouterr().err), "limit of 40,000")
    assert peak < 10 * 2**20, peak  # measured: 0.4 MB


def _no_work(*args, **kwargs):
    raise AssertionError("the work started before its --out was checked")


def test_a_bad_out_is_refused_before_the_work(tmp_path, monkeypatch, capsys):
    # the mistake caught: checking --out after the work (a design map of
    # minutes, a 0.5 GB run), which a time bound told only on a quiet
    # machine; here the work fails the test if it starts at all
    import piperobot.numerics.methods
    import piperobot.studies.design

    monkeypatch.setattr(piperobot.studies.design, "design_table", _no_work)
    monkeypatch.setattr(piperobot.numerics.methods, "simulate", _no_work)
    status = main(["design", "--omega-num", "5000", "--out", str(tmp_path)])
    assert_one_line_refusal(Ran(status, stderr=capsys.readouterr().err), "--out", "is a folder")
    args = ["simulate", "--steps-per-period", "200000", "--method", "improved", "--out", "."]
    assert_one_line_refusal(Ran(main(args), stderr=capsys.readouterr().err), "--out")


@pytest.mark.parametrize("k", range(len(PAST_THE_LIMIT)))
def test_friction_past_the_limit_is_refused(refused_up_front, k):
    ran, out = refused_up_front
    assert_one_line_refusal(ran[tuple(PAST_THE_LIMIT[k])], "1e+12")
    assert not out.exists()


@pytest.mark.parametrize(
    "model",
    [
        ["--h1", "1e12"],
        ["--h2", "1e12"],
        ["--h1", "1e12", "--h2", "0"],
        ["--omega", "1e-88", "--h1", "1e-76", "--h2", "1e-77", "--f", "1e-100"],
        ["--omega", "1e100", "--h1", "1e100", "--h2", "1e100", "--f", "1e100"],
    ],
)
def test_friction_at_the_limit_is_solved_and_scored(tmp_path, model):
    out = tmp_path / "out.parquet"
    for command in (["exact"], ["simulate", "--steps-per-period", "40", "--method", "improved"]):
        result = run_cli(*command, *model, "--periods", "3", "--out", str(out))
        assert result.returncode == 0, result.stderr
        scored = run_cli("metrics", str(out))
        assert scored.returncode == 0 and json.loads(scored.stdout)["n_steps"] >= 1


@pytest.mark.sweep
def test_exactly_two_million_steps_are_run_and_scored(tmp_path):
    # in-process: this one does the work (0.5 GB), above run_limited's bound
    out = tmp_path / "out.parquet"
    at_limit = ["--steps-per-period", "200000", "--periods", "10"]
    result = run_cli("simulate", *at_limit, "--method", "conventional", "--out", str(out))
    assert result.returncode == 0, result.stderr
    assert json.loads(run_cli("metrics", str(out)).stdout)["n_steps"] == 2_000_000


def test_one_step_past_two_million_is_refused_in_a_config_too(tmp_path):
    # the commands' refusals one step past the limit are in UNBOUNDED
    config = tmp_path / "c.yaml"
    config.write_text("cases: {extra: [{steps_per_period: 200000, method: improved}]}\n")
    assert run_cli("check-config", str(config), cwd=tmp_path).returncode == 0
    config.write_text("cases: {extra: [{steps_per_period: 200001, method: improved}]}\n")
    assert_one_line_refusal(run_cli("check-config", str(config), cwd=tmp_path), "2,000,000")


def test_a_run_shorter_than_a_float_is_refused_up_front(tmp_path):
    out = tmp_path / "out.parquet"
    args = ["--periods", "1e-300", "--omega", "1e100", "--steps-per-period", "4"]
    assert_one_line_refusal(run_cli("simulate", *args, "--method", "improved", "--out", str(out)))
    assert not out.exists()


def test_metadata_that_is_not_text_and_null_crossings_give_one_line(tmp_path):
    import pyarrow as pa
    import pyarrow.parquet as pq
    from samplefiles import samples_bytes

    case = Case(steps_per_period=40)
    path = tmp_path / "a.parquet"
    path.write_bytes(samples_bytes(simulate(case), case))
    table = pq.read_table(path)
    metadata = dict(table.schema.metadata) | {b"piperobot.run": b"\xff\xfe"}
    pq.write_table(table.replace_schema_metadata(metadata), path)
    assert_one_line_refusal(run_cli("metrics", str(path)), "not UTF-8")
    crossing = pa.array([None] * table.num_rows, type=pa.bool_())
    pq.write_table(table.set_column(7, "crossing", crossing), path)
    assert_one_line_refusal(run_cli("metrics", str(path)), "missing values")


@pytest.mark.parametrize("command", [["schema"], ["check-config", "config.yaml"]])
def test_stdout_full_or_closed_is_one_line_and_a_failure(command):
    with open("/dev/full", "w") as full:
        result = subprocess.run(
            [sys.executable, "-m", "piperobot.cli", *command],
            stdout=full,
            stderr=subprocess.PIPE,
            text=True,
            cwd=REPO,
        )
    assert result.returncode != 0 and len(result.stderr.strip().splitlines()) == 1
    assert "No space left" in result.stderr
    closed = subprocess.run(
        f"{sys.executable} -m piperobot.cli {' '.join(command)} >&-",
        shell=True,
        stderr=subprocess.PIPE,
        text=True,
        cwd=REPO,
    )
    assert closed.returncode != 0 and "stdout is closed" in closed.stderr


@pytest.mark.parametrize(
    "value", ["-1e0", "-1e-3", "-1E3", "-5.", "-.5", "-2"], ids=lambda v: f"x0={v}"
)
def test_negative_numbers_in_every_spelling_are_values(tmp_path, value, capsys):
    # in-process: argparse's reading of "-.5" is the same in a child, which
    # only cost a Python start-up per spelling
    out = tmp_path / "out.parquet"
    assert main([*SIMULATE, "--x0", value, "--out", str(out)]) == 0
    assert main([*SIMULATE, f"--x0={value}", "--out", str(out)]) == 0
    capsys.readouterr()
    status = main(["compare-metrics", "a", "b", "--rtol", value])
    assert_one_line_refusal(Ran(status, stderr=capsys.readouterr().err), "--rtol")


@pytest.mark.parametrize("number", ["1e100", "1e+100", "1E-3", "5e-324", "2.5e1"])
def test_yaml_numbers_in_exponent_form_are_numbers(tmp_path, number):
    path = tmp_path / "c.yaml"
    path.write_text(f"model: {{f: {number}, x0: -{number}}}\npaper: {{pdf: never}}\n")
    result = run_cli("check-config", str(path), cwd=tmp_path)
    assert result.returncode == 0, result.stderr


def test_small_wrong_messages(tmp_path):
    out = str(tmp_path / "d.parquet")
    line = assert_one_line_refusal(
        run_cli("design", "--omega-start", "5", "--omega-stop", "1", "--out", out)
    )
    assert line.split(": ")[2] == "--omega-start/--omega-stop"
    assert_one_line_refusal(run_cli("check-config", ""), "empty path")
    result = run_cli("design", "--f", "0", "--omega-num", "3", "--out", out)
    assert result.returncode == 0 and result.stderr == ""  # no numpy warning
    config = tmp_path / "mine.yaml"
    config.write_text("paper: {pdf: never}\n")
    for make in (
        lambda p: p.mkdir(),
        lambda p: os.mkfifo(p),
        lambda p: p.symlink_to(tmp_path / "missing.yaml"),
    ):
        base = tmp_path / "config.yaml"
        make(base)
        assert_one_line_refusal(run_cli("check-config", str(config), cwd=tmp_path), "config.yaml")
        base.rmdir() if base.is_dir() and not base.is_symlink() else base.unlink()


def test_a_long_integer_in_a_config_is_one_line(tmp_path):
    path = tmp_path / "big.yaml"
    path.write_text("model: {f: " + "9" * 5000 + "}\n")
    assert_one_line_refusal(run_cli("check-config", str(path), cwd=tmp_path), "digits")


def _frames_before_the_handler(err: bytes) -> bool:
    """Whether the only frame of ours in ``err`` is the package's, raised before its handler.

    CPython raises a signal that came while the package was loading at the
    package's first instructions, before a line of it could install a
    handler: a frame there is Python's start-up, not ours. It must be the
    last frame, though: a module imported before the handler (a window of
    its whole import) would show its own frames after it.
    """
    source = (REPO / "src" / "piperobot" / "__init__.py").read_text().splitlines()
    handler = next(i for i, line in enumerate(source, 1) if "_signal.signal(" in line)
    frames = re.findall(rb'File "([^"]+)", line (\d+)', err)
    package = re.compile(rb"piperobot/[\w/]+\.py$")
    ours = [(path, int(line)) for path, line in frames if package.search(path)]
    if not ours:
        return True
    (path, line), last = ours[0], frames[-1][0]
    return (
        len(ours) == 1
        and path.endswith(b"piperobot/__init__.py")
        and line <= handler
        and last == path
    )


def _piperobot_command(tmp_path):
    """The ``piperobot`` command, as pip installs it (the package's handler needs its name)."""
    script = Path(sys.executable).with_name("piperobot")
    if not script.exists():  # pip's launcher of [project.scripts], for an uninstalled checkout
        script = tmp_path / "bin" / "piperobot"
        script.parent.mkdir()
        script.write_text("import sys\nfrom piperobot.cli import main\nsys.exit(main())\n")
    return [sys.executable, str(script)]


#: Where Ctrl-C lands as the command starts: the import that begins, and
#: whether the package's handler or main() owns the moment (so that exit 130
#: with nothing on stderr is the rule), or only Python does (so that no frame
#: of the package may show, beyond its lines before the handler).
STARTUP_POINTS = {
    "re": False,  # the launcher's first import: Python's start-up
    "piperobot": False,  # before the package's first line
    "piperobot.cli": True,  # the package's handler is in place
    "argparse": True,  # the command's module loading: the handler ends it
    "signal": True,  # which runs enum's Python code
    "pydantic": True,  # inside main(), whose handler turns it into 130
    "numpy": True,
    "pyarrow": True,
}


@pytest.mark.parametrize("module", STARTUP_POINTS)
def test_ctrl_c_while_the_command_starts_is_quiet(tmp_path, module):
    # the child sends itself SIGINT as `module` begins to load (tests/hooks):
    # the mistakes caught are a traceback through the package's modules, or a
    # status other than 130, when Ctrl-C comes at that point of the start-up;
    # the hook's line proves the point was reached (a point the command no
    # longer imports would otherwise pass, by running to the end)
    out = tmp_path / "d.parquet"
    command = [*_piperobot_command(tmp_path), "design", "--omega-num", "500", "--out", str(out)]
    child, report = _hooked_child(command, tmp_path, sigint_at=module)
    try:
        _, err = child.communicate(timeout=120)
    finally:
        child.kill()
    with report:
        assert report.read() == f"sigint at {module}\n".encode()
    assert _frames_before_the_handler(err), err
    if STARTUP_POINTS[module]:
        assert (child.returncode, err) == (130, b"")
    assert not out.exists()
