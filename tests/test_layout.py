"""Each idea is written once: a read of the package and the workflow says so.

Line tools see repeated lines; these checks see repeated ideas that look
different each time: the friction law (4), the direction from rest, the
phase coefficients, the reduced step (eqs 9-12), the merge rule of the last
step, the case id, each output path and each colour.
"""

import io
import re
import tokenize
from collections import Counter

import pytest
from checkout import REPO

SOURCES = sorted(
    [
        *(REPO / "src" / "piperobot").rglob("*.py"),
        *(REPO / "workflow").rglob("*.smk"),
        *(REPO / "workflow" / "scripts").glob("*.py"),
        REPO / "Snakefile",
    ]
)


def _tokens(path):
    return list(tokenize.generate_tokens(io.StringIO(path.read_text()).readline))


def _code(path):
    """The file's code without its strings and comments (docstrings may quote the maths)."""
    kept = [t.string for t in _tokens(path) if t.type not in (tokenize.STRING, tokenize.COMMENT)]
    return " ".join(kept)


def _strings(path):
    return [t.string.strip("\"'") for t in _tokens(path) if t.type == tokenize.STRING]


CODE = {path: _code(path) for path in SOURCES}
STRINGS = [text for path in SOURCES for text in _strings(path)]


@pytest.mark.parametrize(
    "idea, pattern",
    [
        ("law (4): v = 0 and a > 0", r"== 0\.0 \) & \( \w+ > 0\.0"),
        # the direction from rest: the force's derivative f w cos(wt) where
        # the force is 0 (or f w alone, its value at t = 0)
        ("the direction from rest", r"(?:\w+ \. )?f \* (?:\w+ \. )?omega (?:\* \w+ \. cos|>)"),
        ("the backward coefficient 2 h1", r"2\.0 \* (?:\w+ \. )?h1\b"),
        ("eq (9): the reduced step's length", r"- \w+ / \( \w+ - \w+ \) \* \w+"),
        ("the three figure kinds", r"FIGURE_KINDS ="),
    ],
)
def test_each_rule_of_the_model_and_the_layout_is_written_once(idea, pattern):
    where = [p.relative_to(REPO) for p, code in CODE.items() for _ in re.findall(pattern, code)]
    assert len(where) == 1, (idea, where)


def test_the_merge_rule_of_the_last_step_is_one_leaf_module():
    # the loops' last full start and the step count of the limit are its two uses
    stepping = REPO / "src" / "piperobot" / "numerics" / "stepping.py"
    using = [p.relative_to(REPO) for p, code in CODE.items() if "MERGE_FRACTION" in code]
    assert using == [stepping.relative_to(REPO)]
    assert re.findall(r"MERGE_FRACTION \*", CODE[stepping]) == ["MERGE_FRACTION *"]
    assert re.findall(r"- MERGE_FRACTION \)", CODE[stepping]) == ["- MERGE_FRACTION )"]
    # a leaf: the config's step limit imports it, so it may import nothing of the package
    assert "piperobot" not in CODE[stepping]


def test_a_case_id_is_made_in_one_place():
    # n<steps>-<method>, as an f-string or a format string, anywhere in the code
    pattern = r"f\"n\{\w+\}-\{\w+\}\"|\"n\{\}-\{\}\""
    made = [(p.name, m) for p in SOURCES for m in re.findall(pattern, p.read_text())]
    assert len(made) == 1, made


def test_every_output_path_is_made_in_outputs_py():
    # the rules, scripts and modules take their paths from piperobot.outputs,
    # each relative to the output folder, spelled once
    outputs = REPO / "src" / "piperobot" / "outputs.py"
    spelled = [
        (p.relative_to(REPO), s)
        for p in SOURCES
        for s in _strings(p)
        if re.fullmatch(r"(\.\./)?results/[\w./{}-]+", s)
    ]
    assert spelled == []
    made = Counter(
        re.findall(r"\"((?:logs|studies|figures|tables|paper)/[\w./{}-]+)\"", outputs.read_text())
    )
    assert made["logs/{rule}.log"] == 1 and made["studies/{study}/{name}"] == 1
    assert [p for p, n in made.items() if n > 1] == []


def test_each_colour_is_written_once():
    colours = Counter(m.lower() for s in STRINGS for m in re.findall(r"#[0-9a-fA-F]{6}\b", s))
    assert len(colours) >= 8
    assert [c for c, n in colours.items() if n > 1] == []
