"""The README's parameter tables against what the nodes really read.

`tag_amcl_node --defaults` and `tag_localizer_node --defaults` print every
parameter their loaders read, with its default (the loaders are the one
declaration: the dynamic_reconfigure cfg is held to them by
config_values_test). Each table must name every parameter of its node (the
ones the node writes itself excepted) and nothing else, with the default the
node has.

Needs the programs built (make test builds them first): the workspace is
$TAG_AMCL_WS or build/.ws of the repository."""

import math
import os
import re
import subprocess
from pathlib import Path

import pytest
import yaml

REPO_ROOT = Path(__file__).resolve().parents[2]
WORKSPACE = Path(os.environ.get("TAG_AMCL_WS", REPO_ROOT / "build" / ".ws"))
BIN = WORKSPACE / "devel" / "lib" / "tag_amcl"
README = REPO_ROOT / "README.md"
# Defaults the table gives in words: not compared.
IN_WORDS = {"unset", "required", "from tf", "none"}


def defaults(program):
    path = BIN / program
    if not path.exists():
        pytest.fail(f"{path} is not built (scripts/build.sh builds it)")
    # In the workspace's environment: tag_amcl_node finds its plugins through ROS_PACKAGE_PATH.
    setup = WORKSPACE / "devel" / "setup.bash"
    result = subprocess.run(["/bin/bash", "-c", 'source "$0" && exec "$1" --defaults', str(setup), str(path)],
                            capture_output=True, text=True, timeout=20)
    assert result.returncode == 0, result.stderr
    return yaml.safe_load(result.stdout)


def table_after(text, header_pattern):
    """The rows (cells) of the first table whose header line matches."""
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if re.match(header_pattern, line):
            rows = []
            for row in lines[i + 2:]:
                if not row.startswith("|"):
                    break
                rows.append([cell.strip() for cell in row.strip().strip("|").split("|")])
            return rows
    pytest.fail(f"README has no table headed {header_pattern!r}")


def names_of(cell, declared):
    """`a`, `b`, `_suffix` -> full names; a `_suffix` takes the first name's longest prefix
    that makes a declared name."""
    names = re.findall(r"`([^`]+)`", cell)
    ellipsis = re.fullmatch(r"`(\w*?)(\d+)` … `\1(\d+)`", cell)  # `odom_alpha1` … `odom_alpha5`
    if ellipsis:
        stem, first, last = ellipsis.group(1), int(ellipsis.group(2)), int(ellipsis.group(3))
        return [f"{stem}{k}" for k in range(first, last + 1)]
    full = []
    for name in names:
        if name.startswith("_") and full:
            parts = full[0].split("_")
            candidates = ["_".join(parts[:k]) + name for k in range(len(parts) - 1, 0, -1)]
            full.append(next((c for c in candidates if c in declared), candidates[0]))
        else:
            full.append(name)
    return full


def parse_value(token):
    """A README default as a number, bool or string (None: given in words)."""
    token = token.strip().strip('"').strip()
    if token in IN_WORDS or token.startswith("required") or token.startswith("from "):
        return None
    special = {"π/6 rad": math.pi / 6, "π/2": math.pi / 2, "(π/12)²": (math.pi / 12) ** 2}
    if token in special:
        return special[token]
    if token in ("true", "false"):
        return token == "true"
    match = re.fullmatch(r"(-?[0-9.e-]+)\s*(°|m|s|rad|Hz|px|m per rad/s)?", token)
    if match:
        value = float(match.group(1))
        return math.radians(value) if match.group(2) == "°" else value
    return token.strip("`")


def split_defaults(cell):
    cell = re.sub(r"\((?!π)[^)]*\)", "", cell)  # notes in parentheses, not (π/12)²
    return [t for t in (part.strip() for part in cell.split(",")) if t != ""]


def same(readme, actual):
    if isinstance(readme, bool) or isinstance(actual, bool):
        return readme == actual
    if isinstance(readme, float) and isinstance(actual, (int, float)):
        return math.isclose(readme, actual, rel_tol=0.02, abs_tol=1e-9)
    return str(readme) == str(actual)


def check_table(rows, declared, name_column=0, default_column=1):
    problems, documented = [], set()
    for row in rows:
        names = names_of(row[name_column], declared)
        values = split_defaults(row[default_column])
        for i, name in enumerate(names):
            documented.add(name)
            if name not in declared:
                problems.append(f"`{name}` is in the README but the node does not read it")
                continue
            if i >= len(values) and len(values) == 1:
                value = parse_value(values[0])  # one default for all the names
            elif i < len(values):
                value = parse_value(values[i])
            else:
                problems.append(f"`{name}`: no default in '{row[default_column]}'")
                continue
            if value is not None and not same(value, declared[name]):
                problems.append(f"`{name}`: README says {values[min(i, len(values) - 1)]!r}, the node's default is "
                                f"{declared[name]!r}")
    for name in sorted(set(declared) - documented):
        problems.append(f"`{name}` is read by the node but not in the README's table")
    return problems


@pytest.fixture(scope="module")
def readme():
    return README.read_text()


def test_tag_amcl_node_table(readme):
    declared = defaults("tag_amcl_node")["tag_amcl_node"]
    problems = check_table(table_after(readme, r"^\| parameter \| default \| \| meaning \|"), declared)
    assert not problems, "\n".join(problems)


def test_landmark_plugin_table(readme):
    declared = defaults("tag_amcl_node")["landmark_plugin"]
    problems = check_table(table_after(readme, r"^\| parameter \(`~landmarks/`\) \| default \| meaning \|"), declared)
    assert not problems, "\n".join(problems)


def test_tag_localizer_node_table(readme):
    declared = defaults("tag_localizer_node")["tag_localizer_node"]
    section = readme[readme.index("## The tag localizer"):]
    problems = check_table(table_after(section, r"^\| parameter \| default \| meaning \|"), declared)
    assert not problems, "\n".join(problems)


def test_the_check_finds_a_wrong_default_and_a_missing_parameter():
    declared = {"laser_max_beams": 30, "kld_err": 0.01}
    rows = [["`laser_max_beams`", "60", "amcl", ""]]
    assert names_of("`odom_alpha1` … `odom_alpha3`", {}) == ["odom_alpha1", "odom_alpha2", "odom_alpha3"]
    problems = check_table(rows, declared)
    assert any("laser_max_beams" in p and "60" in p for p in problems)
    assert any("`kld_err` is read by the node but not" in p for p in problems)
