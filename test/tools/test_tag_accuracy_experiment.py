"""Tests of the statistics of tools/tag_accuracy_experiment.py (the Fig. 19
experiment) on tiny CSVs whose means and deviations are worked out by hand."""

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
TOOLS_DIR = REPO_ROOT / "tools"
CLI = TOOLS_DIR / "tag_accuracy_experiment.py"
SYSTEM_PYTHON = "/usr/bin/python3"  # the PATH python may lack matplotlib
sys.path.insert(0, str(TOOLS_DIR))

import tag_accuracy_experiment as experiment  # noqa: E402
from tag_amcl_tools import InputFileError  # noqa: E402

POSE_HEADER = ("distance,repetition,method,ok,n_tags,true_x,true_y,true_yaw,est_x,est_y,est_yaw,"
               "sigma_x,sigma_y,sigma_yaw,why_not\n")
TAG_HEADER = ("distance,repetition,id,visible,detected,decision_margin,reprojection_px,range,incidence,"
              "true_x,true_y,true_normal_yaw,est_x,est_y,est_normal_yaw\n")


def pose_row(distance, rep, method, true_pose, est_pose=None, why_not=""):
    if est_pose is None:
        return "%g,%d,%s,0,0,%r,%r,%r,nan,nan,nan,nan,nan,nan,\"%s\"\n" % (
            (distance, rep, method) + tuple(true_pose) + (why_not,))
    return "%g,%d,%s,1,2,%r,%r,%r,%r,%r,%r,0.01,0.01,0.01,\"\"\n" % (
        (distance, rep, method) + tuple(true_pose) + tuple(est_pose))


# Truth of every repetition: facing the wall (yaw pi), as in distance_sweep.
TRUTH = [(1.1, 0.0, math.pi), (1.12, -0.01, 3.13)]


def write_poses(path, rows):
    path.write_text(POSE_HEADER + "".join(rows))
    return path


@pytest.fixture
def poses_csv(tmp_path):
    """At 1 m: dual errors x = +1, +3 cm, y = 0, -2 cm, yaw = +0.1, +0.3 deg;
    single:0 errors x = 10, 20, 30 cm over three repetitions (one solved by
    every method but multi, which refused the third); at 5 m single:0 is
    refused once."""
    d = math.radians
    rows = [
        pose_row(1, 0, "dual", TRUTH[0], (1.11, 0.0, math.pi + d(0.1))),
        pose_row(1, 1, "dual", TRUTH[1], (1.15, -0.03, 3.13 + d(0.3))),
        pose_row(1, 0, "multi", TRUTH[0], (1.11, 0.0, math.pi + d(0.1))),
        pose_row(1, 1, "multi", TRUTH[1], (1.15, -0.03, 3.13 + d(0.3))),
        pose_row(1, 0, "single:0", TRUTH[0], (1.2, 0.0, math.pi)),
        pose_row(1, 1, "single:0", TRUTH[1], (1.32, -0.01, 3.13)),
        pose_row(1, 2, "single:0", TRUTH[0], (1.4, 0.0, math.pi)),
        pose_row(5, 0, "single:0", TRUTH[0], why_not="tag not detected"),
    ]
    return write_poses(tmp_path / "poses.csv", rows)


def test_wrap_angle_keeps_small_differences_across_pi():
    assert experiment.wrap_angle(-3.13 - 3.13) == pytest.approx(2 * math.pi - 6.26)
    assert experiment.wrap_angle(math.pi) == pytest.approx(-math.pi)
    assert experiment.wrap_angle(0.25) == pytest.approx(0.25)


def test_mean_std_is_the_sample_deviation():
    mean, std = experiment.mean_std([1.0, 2.0, 3.0, 4.0])
    assert mean == pytest.approx(2.5)
    assert std == pytest.approx(math.sqrt(5.0 / 3.0))  # (2.25 + 0.25 + 0.25 + 2.25) / 3
    assert experiment.mean_std([7.0]) == (7.0, 0.0)
    assert all(math.isnan(v) for v in experiment.mean_std([]))


def test_errors_are_estimate_minus_truth_with_yaw_wrapped(tmp_path):
    # Truth yaw just below +pi, estimate just above -pi: the error is +0.4 deg, not -359.6.
    true_yaw = math.pi - math.radians(0.1)
    est_yaw = -math.pi + math.radians(0.3)
    path = write_poses(tmp_path / "poses.csv", [pose_row(2, 0, "dual", (2.1, 0.0, true_yaw), (2.13, -0.04, est_yaw))])
    (row,) = experiment.load_pose_errors(str(path))
    assert row["err_x"] == pytest.approx(0.03)
    assert row["err_y"] == pytest.approx(-0.04)
    assert row["err_pos"] == pytest.approx(0.05)
    assert row["err_yaw_deg"] == pytest.approx(0.4)


def test_summary_per_method_and_distance(poses_csv):
    summary = experiment.summarize_poses(experiment.load_pose_errors(str(poses_csv)))
    assert list(summary) == ["single:0", "dual", "multi"]
    dual = summary["dual"][1.0]
    assert (dual["n"], dual["n_ok"]) == (2, 2)
    assert dual["err_x_mean"] == pytest.approx(0.02)
    assert dual["err_x_std"] == pytest.approx(math.sqrt(2) * 0.01)  # (+-0.01)^2 * 2 / 1
    assert dual["err_y_mean"] == pytest.approx(-0.01)
    assert dual["err_y_std"] == pytest.approx(math.sqrt(2) * 0.01)
    assert dual["err_yaw_deg_mean"] == pytest.approx(0.2)
    assert dual["err_yaw_deg_std"] == pytest.approx(math.sqrt(2) * 0.1)
    # |(0.01, 0)| = 1 cm and |(0.03, -0.02)| = 3.61 cm
    assert dual["err_pos_mean"] == pytest.approx((0.01 + math.hypot(0.03, 0.02)) / 2)
    assert dual["err_pos_max"] == pytest.approx(math.hypot(0.03, 0.02))
    single = summary["single:0"]
    assert single[1.0]["err_x_mean"] == pytest.approx(0.2)
    assert single[1.0]["err_x_std"] == pytest.approx(0.1)
    assert (single[5.0]["n"], single[5.0]["n_ok"]) == (1, 0)
    assert single[5.0]["refusals"] == ["tag not detected"]
    assert math.isnan(single[5.0]["err_x_mean"])


def test_multi_equal_to_dual_is_recognised(poses_csv, tmp_path):
    rows = experiment.load_pose_errors(str(poses_csv))
    assert experiment.identical_methods(rows, "dual", "multi")
    changed = poses_csv.read_text().replace("1,1,multi,1,2,1.12,-0.01,3.13,1.15", "1,1,multi,1,2,1.12,-0.01,3.13,1.16")
    other = write_poses(tmp_path / "changed.csv", [changed[len(POSE_HEADER):]])
    assert not experiment.identical_methods(experiment.load_pose_errors(str(other)), "dual", "multi")


def goal_rows(dual_error_x, single_error_x, dual_yaw_deg):
    """Two repetitions at 1 m and 5 m; the dual yaw errors are +-dual_yaw_deg."""
    rows = []
    for distance in (1, 5):
        for rep, sign in enumerate((1, -1)):
            truth = (distance + 0.1, 0.0, math.pi)
            rows.append(pose_row(distance, rep, "dual", truth,
                                 (truth[0] + dual_error_x, 0.0, math.pi + sign * math.radians(dual_yaw_deg))))
            rows.append(pose_row(distance, rep, "single:0", truth, (truth[0] + single_error_x, 0.0, math.pi)))
    return rows


def test_goals_met_and_missed(tmp_path):
    met = experiment.check_goals(experiment.summarize_poses(experiment.load_pose_errors(
        str(write_poses(tmp_path / "met.csv", goal_rows(0.01, 0.04, 0.3))))))
    assert [c["passed"] for c in met] == [True, True, True]
    # yaw std of +-0.4 deg is 0.566 deg; 4 cm at 5 m; single only 1.5 x dual
    missed = experiment.check_goals(experiment.summarize_poses(experiment.load_pose_errors(
        str(write_poses(tmp_path / "missed.csv", goal_rows(0.04, 0.06, 0.4))))))
    assert [c["passed"] for c in missed] == [False, False, False]
    assert "0.566" in missed[0]["measured"]
    assert "1.5 x" in missed[2]["measured"]


def test_tag_errors_along_and_across_the_line_of_sight(tmp_path):
    # Tag truly at (3, 4) in base_link (range 5): the estimate (3.06, 4.08) is
    # 10 cm farther along the line of sight, 0 across; (2.92, 4.06) is 0 along and 10 cm to the left.
    path = tmp_path / "tags.csv"
    path.write_text(TAG_HEADER +
                    "5,0,0,1,1,50,0.1,5.1,0.1,3,4,3.0,3.06,4.08,3.1\n"
                    "5,1,0,1,1,50,0.1,5.0,0.1,3,4,3.0,2.92,4.06,2.8\n"
                    "5,2,0,1,0,nan,nan,nan,nan,3,4,3.0,nan,nan,nan\n")
    summary = experiment.summarize_tags(experiment.load_tag_errors(str(path)))
    s = summary[0][5.0]
    assert (s["n"], s["n_visible"], s["n_detected"]) == (3, 3, 2)
    assert s["err_range_mean"] == pytest.approx(0.05)
    assert s["err_lateral_mean"] == pytest.approx(0.05)
    assert s["err_normal_yaw_deg_mean"] == pytest.approx(math.degrees(-0.05))
    assert s["err_normal_yaw_deg_std"] == pytest.approx(math.degrees(math.sqrt(2) * 0.15))


def test_missing_column_names_the_file(tmp_path):
    path = tmp_path / "poses.csv"
    path.write_text("distance,repetition,method\n1,0,dual\n")
    with pytest.raises(InputFileError, match="poses.csv: missing column"):
        experiment.load_pose_errors(str(path))


def test_cli_from_csv_writes_tables_json_and_figure(poses_csv, tmp_path):
    (tmp_path / "tags.csv").write_text(TAG_HEADER + "1,0,0,1,1,50,0.1,1.1,0.1,1.1,0.3,3.0,1.101,0.3,3.01\n")
    out = tmp_path / "out"
    result = subprocess.run([SYSTEM_PYTHON, str(CLI), "--from-csv", str(tmp_path), "--output-dir", str(out)],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    table = (out / "summary.md").read_text()
    # sigma_yaw 0.01 rad in every solved row: 0.57 deg
    assert "| 1 | dual | 2/2 | 2.00 ± 1.41 | -1.00 ± 1.41 | 0.20 ± 0.14 | 2.30 / 3.61 | 0.57 |" in table
    assert "multi-tag solver gave exactly the dual-tag pose" in table
    data = json.loads((out / "summary.json").read_text())
    assert data["multi_is_dual"] is True
    assert (out / "tag_accuracy.png").stat().st_size > 10000


def test_cli_missing_csv_exits_2(tmp_path):
    result = subprocess.run([SYSTEM_PYTHON, str(CLI), "--from-csv", str(tmp_path / "nothing"),
                             "--output-dir", str(tmp_path / "out"), "--no-plot"], capture_output=True, text=True)
    assert result.returncode == 2
    assert "poses.csv: cannot read" in result.stderr
