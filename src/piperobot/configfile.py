"""Reading config files strictly, and merging them the way Snakemake does.

PyYAML on its own keeps the last of two equal keys, expands aliases without
limit when the result is copied, and recurses once per nesting level. A
config file here is read as UTF-8 text, composed into YAML nodes, and walked
once before anything is built from it: a repeated key is an error naming its
key path, aliases may not expand to more than :data:`MAX_NODES` nodes, and
nesting stops at :data:`MAX_DEPTH` levels.
"""

from __future__ import annotations

import copy
import math
import re
import sys
from collections.abc import Iterable
from pathlib import Path

import yaml

from piperobot.config import ConfigError, PipelineConfig
from piperobot.plan import Plan, load_plan

#: Nodes a file may expand to, aliases counted at every use. The paper's
#: config has about 40; a case list of thousands stays far below.
MAX_NODES = 200_000
#: Nesting levels a file may have (the config's own depth is 4).
MAX_DEPTH = 32
#: Largest config file read, in bytes.
MAX_BYTES = 10_000_000


class _Loader(yaml.SafeLoader):
    """PyYAML's safe loader, reading numbers as YAML 1.2 does.

    YAML 1.1, which PyYAML follows, wants a dot in a float: ``1e100`` and
    ``5e-324`` would be strings, while the JSON Schema of the config (and
    every editor that uses it) takes them for numbers, as YAML 1.2 does.
    """


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."),
)


def read_config_file(path: str | Path) -> dict:
    """Read one YAML (or JSON) config file into a dict.

    Raises
    ------
    ConfigError
        One line without the file name (the caller names the file): not
        readable, not UTF-8, not YAML, a repeated key (with its key path),
        too many nodes or levels, or a top level that is not a mapping of
        keys (an empty file included: Snakemake refuses it too).
    """
    path = Path(path)
    try:
        if path.is_dir():
            raise ConfigError("is a folder, not a config file")
        if path.stat().st_size > MAX_BYTES:
            raise ConfigError(f"larger than {MAX_BYTES} bytes")
        raw = path.read_bytes()
    except OSError as error:
        raise ConfigError(f"cannot read: {error.strerror or error}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        raise ConfigError(
            f"not UTF-8 text (byte 0x{raw[error.start]:02x} at offset {error.start})"
        ) from None
    try:
        node = yaml.compose(text, Loader=_Loader)
    except yaml.YAMLError as error:
        raise ConfigError("not valid YAML: " + " ".join(str(error).split())) from None
    except RecursionError:
        raise ConfigError(f"nested deeper than {MAX_DEPTH} levels") from None
    if node is None or not isinstance(node, yaml.MappingNode):
        raise ConfigError("the top level must be a mapping of keys (this file has none)")
    _check_nodes(node)
    try:
        return yaml.load(text, Loader=_Loader)
    except yaml.YAMLError as error:
        raise ConfigError("not valid YAML: " + " ".join(str(error).split())) from None
    except ValueError:  # an integer of more digits than Python converts
        limit = sys.get_int_max_str_digits()
        raise ConfigError(f"holds an integer of more than {limit} digits") from None


def _check_nodes(root: yaml.Node) -> None:
    """Walk the node tree: repeated keys, expanded size and depth."""
    budget = MAX_NODES
    todo: list[tuple[yaml.Node, str, int]] = [(root, "", 0)]
    while todo:
        node, path, depth = todo.pop()
        budget -= 1
        if budget < 0:
            raise ConfigError(
                f"expands to more than {MAX_NODES} values (aliases counted at every use)"
            )
        if depth > MAX_DEPTH:
            raise ConfigError(f"{path}: nested deeper than {MAX_DEPTH} levels")
        if isinstance(node, yaml.MappingNode):
            seen = set()
            for key_node, value_node in node.value:
                key = key_node.value if isinstance(key_node, yaml.ScalarNode) else "?"
                where = f"{path}.{key}" if path else key
                if key in seen:
                    raise ConfigError(f"{where}: repeated key; give each key once")
                seen.add(key)
                todo.append((value_node, where, depth + 1))
        elif isinstance(node, yaml.SequenceNode):
            todo += [(item, f"{path}[{i}]", depth + 1) for i, item in enumerate(node.value)]


#: YAML 1.2 core schema: the plain scalars that are not strings, by the type they resolve to.
_CORE_SCALARS = (
    (re.compile(r"~|null|Null|NULL"), lambda text: None),
    (re.compile(r"true|True|TRUE"), lambda text: True),
    (re.compile(r"false|False|FALSE"), lambda text: False),
    (re.compile(r"[-+]?[0-9]+"), lambda text: int(text, 10)),
    (re.compile(r"0o[0-7]+"), lambda text: int(text[2:], 8)),
    (re.compile(r"0x[0-9a-fA-F]+"), lambda text: int(text[2:], 16)),
    (
        re.compile(r"[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"),
        float,
    ),
    # Python writes these without YAML's dot: -.inf as -inf
    (re.compile(r"[-+]?\.(?:inf|Inf|INF)"), lambda text: float(text.replace(".", ""))),
    (re.compile(r"\.(?:nan|NaN|NAN)"), lambda text: math.nan),
)


def retype_cli_values(value):
    """Type the text that ``snakemake --config`` hands over, by YAML 1.2 core resolution.

    Snakemake parses a top-level ``--config key=value`` itself, but reads a
    nested mapping (``model='{h1: 0.2}'``) with YAML's base loader, which
    leaves every scalar a string. Each string, at any depth, that the core
    schema resolves to a number, a boolean or null becomes that value
    (``0.2``, ``1.0e-1``, ``-5``, ``0x1f``, ``true``); every other string
    stays text. Quoting on the command line is gone by then: ``'007'``
    arrives as the integer 7.
    """
    if isinstance(value, dict):
        return {key: retype_cli_values(item) for key, item in value.items()}
    if isinstance(value, list):
        return [retype_cli_values(item) for item in value]
    if isinstance(value, str):
        for pattern, convert in _CORE_SCALARS:
            if pattern.fullmatch(value):
                return convert(value)
    return value


def merge_config(base: dict, override: dict) -> dict:
    """Merge ``override`` into a copy of ``base`` as Snakemake merges ``--configfile``.

    Mappings merge key by key, recursively; any other value (a list
    included) replaces the one before it.
    """
    merged = copy.deepcopy(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = merge_config(merged[key], value)
        else:
            merged[key] = copy.deepcopy(value)
    return merged


def read_config_files(paths: Iterable[str | Path]) -> dict:
    """Read config files strictly and merge them in order.

    Raises
    ------
    ConfigError
        One line that starts with the name of the file at fault.
    """
    merged: dict = {}
    for path in paths:
        try:
            merged = merge_config(merged, read_config_file(path))
        except ConfigError as error:
            raise ConfigError(f"{path}: {error}") from None
    return merged


def plan_config_files(paths: Iterable[str | Path]) -> Plan:
    """Read, merge in order, validate and plan config files (:func:`piperobot.plan.load_plan`).

    Raises
    ------
    ConfigError
        Lines that start with the file name where a file is at fault, or
        with the key path where the merged values are.
    """
    return load_plan(read_config_files(paths))


def load_config_files(paths: Iterable[str | Path]) -> PipelineConfig:
    """Read, merge in order and validate config files, each refused as a run refuses it.

    Raises
    ------
    ConfigError
        As :func:`plan_config_files` raises it.
    """
    return plan_config_files(paths).config
