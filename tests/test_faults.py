"""A corpus of bad inputs and faults: every refusal is one line, exit 2, nothing written.

Grow it: each entry is an input that once did harm (a hang, a traceback, a
clobbered file, a wrong number). Work that must be refused before it starts
runs in a child process with a memory limit and a timeout, so a regression
fails fast instead of exhausting the machine.
"""

import os
import resource
import signal
import subprocess
import sys
import time

import pytest

from piperobot.cli import main
from piperobot.config import Case
from piperobot.numerics.exact import solve_exact

SIMULATE = ["simulate", "--steps-per-period", "40", "--method", "improved"]
MEMORY_LIMIT = 1 << 30  # 1 GiB: far above a refusal's needs, far below a runaway's


def _limited():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))


def run_cli(*args, timeout=30, **kwargs):
    return subprocess.run(
        [sys.executable, "-m", "piperobot.cli", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        preexec_fn=_limited,
        **kwargs,
    )


def assert_one_line_refusal(result, *expected):
    assert result.returncode == 2, (result.returncode, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert "Traceback" not in result.stderr
    for text in expected:
        assert text in lines[0], lines[0]
    return lines[0]


# --- bounded work: refused before any work, in a fixed limit -------------------------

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
]


@pytest.mark.parametrize("args, expected", UNBOUNDED)
def test_unbounded_work_is_refused_before_it_starts(tmp_path, args, expected):
    out = tmp_path / "out.parquet"
    assert_one_line_refusal(run_cli(*args, "--out", str(out)), expected)
    assert not out.exists()


def test_a_run_that_overflows_stops_with_one_line():
    # the validated ranges keep every admissible run finite; past them (here
    # by skipping validation) the loop's own check stops the run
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
    "nested lists": b"model: " + b"[" * 5000 + b"]" * 5000 + b"\n",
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
    "huge list": b"cases: {grid: {steps_per_period: [" + b"40, " * 20000 + b"40]}}\n",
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


@pytest.mark.parametrize("name", CONFIGS)
def test_bad_config_files_give_one_short_line(tmp_path, name):
    path = tmp_path / "bad.yaml"
    path.write_bytes(CONFIGS[name])
    line = assert_one_line_refusal(run_cli("check-config", str(path), cwd=tmp_path))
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
    from piperobot import Case, simulate
    from piperobot.io import samples_bytes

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


def test_ctrl_c_exits_130_quietly(tmp_path):
    child = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "piperobot.cli",
            "exact",
            "--periods",
            "100000",
            "--points-per-period",
            "2",
            "--out",
            str(tmp_path / "x.parquet"),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    time.sleep(2.0)  # well inside the solve, which takes several seconds
    child.send_signal(signal.SIGINT)
    _, err = child.communicate(timeout=30)
    assert child.returncode == 130
    assert err == ""
    assert not (tmp_path / "x.parquet").exists()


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
