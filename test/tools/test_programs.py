"""Tests of where the tools look for the built programs
(tools/tag_amcl_tools/programs.py): $TAG_AMCL_WS first, then build/.ws."""

import os
import stat
import sys
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO_ROOT / "tools"))

from tag_amcl_tools import programs  # noqa: E402


def fake_program(directory, name):
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / name
    path.write_text("#!/bin/sh\n")
    path.chmod(path.stat().st_mode | stat.S_IXUSR)
    return str(path)


def test_program_path_follows_the_workspace(monkeypatch, tmp_path):
    monkeypatch.setenv("TAG_AMCL_WS", str(tmp_path))
    assert programs.program_path("tag_amcl_offline") == os.path.join(
        str(tmp_path), "devel", "lib", "tag_amcl", "tag_amcl_offline")
    monkeypatch.delenv("TAG_AMCL_WS")
    assert programs.program_path("x") == os.path.join(str(REPO_ROOT), "build", ".ws", "devel", "lib", "tag_amcl", "x")


def test_find_program_takes_bin_dir_then_the_workspace(monkeypatch, tmp_path):
    ws_program = fake_program(tmp_path / "ws" / "devel" / "lib" / "tag_amcl", "prog_under_test")
    monkeypatch.setenv("TAG_AMCL_WS", str(tmp_path / "ws"))
    assert programs.find_program("prog_under_test") == ws_program
    own = fake_program(tmp_path / "bin", "prog_under_test")
    assert programs.find_program("prog_under_test", str(tmp_path / "bin")) == own


def test_find_program_names_where_it_looked(monkeypatch, tmp_path):
    monkeypatch.setenv("TAG_AMCL_WS", str(tmp_path))
    with pytest.raises(SystemExit, match="no_such_program not found in .*%s.*build/.ws" % tmp_path.name):
        programs.find_program("no_such_program")
