"""Tests of the benchmark case loader (tools/tag_amcl_tools/benchmark_case.py)
and of the tag map entry point (tools/make_tag_map.py)."""

import subprocess
import sys
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
SYSTEM_PYTHON = "/usr/bin/python3"
sys.path.insert(0, str(REPO_ROOT / "tools"))

from tag_amcl_tools import InputFileError  # noqa: E402
from tag_amcl_tools.benchmark_case import load_case  # noqa: E402


def test_load_case_keeps_its_folder(tmp_path):
    (tmp_path / "case.yaml").write_text("name: c\nbag: c.bag\nrelations: c.relations\nmap: map.yaml\n"
                                        "initial_pose: [0, 0, 0]\n")
    case = load_case(str(tmp_path))
    assert case["name"] == "c" and case["dir"] == str(tmp_path)


def test_load_case_names_what_is_missing(tmp_path):
    with pytest.raises(InputFileError, match="case.yaml: cannot read"):
        load_case(str(tmp_path))
    (tmp_path / "case.yaml").write_text("name: c\nbag: c.bag\n")
    with pytest.raises(InputFileError, match="missing key 'relations'"):
        load_case(str(tmp_path))


def test_make_tag_map_writes_the_committed_trap_map():
    done = subprocess.run([SYSTEM_PYTHON, str(REPO_ROOT / "tools" / "make_tag_map.py"),
                           str(REPO_ROOT / "scenarios" / "trap.yaml")], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    committed = (REPO_ROOT / "config" / "tags" / "trap.yaml").read_text()
    assert [l for l in done.stdout.splitlines() if l.startswith("  - ")] == \
        [l for l in committed.splitlines() if l.startswith("  - ")]
    assert done.stdout.startswith("# Tag map of the trap world")
