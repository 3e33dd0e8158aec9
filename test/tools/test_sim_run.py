"""Tests of the one reader of tag_amcl_sim_run's CSV (tools/tag_amcl_tools/sim_run.py):
the errors it names the file and line with, the optional columns, and the
percentile the reports share."""

import math
import sys
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO_ROOT / "tools"))

from tag_amcl_tools import InputFileError  # noqa: E402
from tag_amcl_tools.sim_run import load_run, percentile, teleport_times  # noqa: E402

HEADER = ("t,truth_x,truth_y,truth_yaw,has_estimate,x,y,yaw,state,particles,sigma_x,sigma_y,sigma_yaw,"
          "updated,seed,scan_fit,kidnap_declared,fell_back,reason")
ROW = "%g,%g,1,0,1,%g,1.1,0,TRACKING,100,0.1,0.1,0.01,1,,0.9,0,0,\"\""


def test_rows_are_typed_with_their_errors(tmp_path):
    path = tmp_path / "run.csv"
    path.write_text(HEADER + "\n" + ROW % (0.0, 2.0, 2.3) + "\n" + ROW % (0.08, 3.0, 3.0) + "\n")
    first, second = load_run(str(path))
    assert first["t"] == 0.0 and first["particles"] == 100 and first["state"] == "TRACKING"
    assert first["pos_err"] == pytest.approx(math.hypot(0.3, 0.1))
    assert second["yaw_err"] == 0.0
    assert teleport_times([first, second]) == [0.08]  # 1 m in one scan


def test_landmark_columns_are_typed_when_present(tmp_path):
    lidar = tmp_path / "lidar.csv"
    lidar.write_text(HEADER + "\n" + ROW % (0.0, 1.0, 1.0) + "\n")
    assert "heading_hint" not in load_run(str(lidar))[0]
    plugin = tmp_path / "plugin.csv"
    plugin.write_text(HEADER + ",lines,points,heading_hint,heading_offset\n" + ROW % (0.0, 1.0, 1.0) + ",2,5,1,0.25\n")
    (row,) = load_run(str(plugin))
    assert (row["lines"], row["points"], row["heading_hint"], row["heading_offset"]) == (2, 5, 1, 0.25)


def test_errors_name_the_file_and_line(tmp_path):
    with pytest.raises(InputFileError, match="none.csv: cannot read"):
        load_run(str(tmp_path / "none.csv"))
    short = tmp_path / "short.csv"
    short.write_text(HEADER + "\n1,2,3\n")
    with pytest.raises(InputFileError, match="short.csv:2: not a number"):
        load_run(str(short))
    header_only = tmp_path / "empty.csv"
    header_only.write_text(HEADER + "\n")
    with pytest.raises(InputFileError, match="empty.csv: no rows"):
        load_run(str(header_only))
    no_state = tmp_path / "no_state.csv"
    no_state.write_text(HEADER.replace(",state,", ",mode,") + "\n")
    with pytest.raises(InputFileError, match="missing column"):
        load_run(str(no_state))


def test_percentile():
    assert percentile([1, 2, 3, 4], 50) == pytest.approx(2.5)
    assert percentile([5], 90) == 5
    assert percentile([0, 10], 90) == pytest.approx(9.0)
    assert percentile([float("nan"), 1.0, 3.0], 50) == pytest.approx(2.0)  # NaN (no estimate) left out
    assert math.isnan(percentile([], 50))
