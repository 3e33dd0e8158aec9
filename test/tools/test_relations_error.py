"""Tests of the relative-pose metric (tools/tag_amcl_tools/relations.py) and
its CLI, with numbers worked out by hand."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
TOOLS_DIR = REPO_ROOT / "tools"
CLI = TOOLS_DIR / "relations_error.py"
SYSTEM_PYTHON = "/usr/bin/python3"  # the PATH python may lack numpy
sys.path.insert(0, str(TOOLS_DIR))

from tag_amcl_tools.relations import load_relations, score, wrap_angle  # noqa: E402
from tag_amcl_tools.trajectory import load_trajectory  # noqa: E402


def score_poses(poses, relations, max_dt=0.0005):
    """poses: rows (stamp, x, y, yaw); relations: rows (t1, t2, dx, dy, dyaw)."""
    stamps, xs, ys, yaws = np.array(poses, dtype=float).T
    return score(stamps, xs, ys, yaws, relations, max_dt)


def test_identity_trajectory_against_zero_relations_has_zero_error():
    poses = [(t, 0.0, 0.0, 0.0) for t in range(5)]
    relations = [(0, 1, 0, 0, 0), (1, 4, 0, 0, 0), (3, 2, 0, 0, 0)]
    result = score_poses(poses, relations)
    assert result.n_scored == 3
    assert result.n_total == 3
    summary = result.as_dict()
    for key in ("trans_mean", "trans_std", "trans_max", "rot_mean_deg", "rot_std_deg",
                "rot_max_deg"):
        assert summary[key] == 0.0


def test_constant_translation_error_in_one_delta():
    # Straight line along x, 1 m per second; the first relation claims 1.1 m.
    poses = [(0, 0.0, 0.0, 0.0), (1, 1.0, 0.0, 0.0), (2, 2.0, 0.0, 0.0)]
    relations = [(0, 1, 1.1, 0.0, 0.0), (1, 2, 1.0, 0.0, 0.0)]
    result = score_poses(poses, relations)
    assert result.trans_errors == pytest.approx([0.1, 0.0])
    summary = result.as_dict()
    assert summary["trans_mean"] == pytest.approx(0.05)
    assert summary["trans_std"] == pytest.approx(0.05)  # population std of {0.1, 0}
    assert summary["trans_max"] == pytest.approx(0.1)
    assert summary["rot_max_deg"] == 0.0


def test_delta_is_expressed_in_the_frame_of_the_first_pose():
    # Facing +y (yaw 90 deg) and moving 1 m along world +y is 1 m forward.
    poses = [(0, 1.0, 2.0, math.pi / 2), (1, 1.0, 3.0, math.pi / 2)]
    forward = score_poses(poses, [(0, 1, 1.0, 0.0, 0.0)])
    assert forward.trans_errors[0] == pytest.approx(0.0, abs=1e-12)
    world_frame = score_poses(poses, [(0, 1, 0.0, 1.0, 0.0)])
    assert world_frame.trans_errors[0] == pytest.approx(math.sqrt(2))


def test_rotated_frame_with_turn():
    # From (0,0) facing +y to (-1,0) facing -x: world delta (-1,0) is (0,1) to
    # the left in the first frame, with a +90 deg turn.
    poses = [(0, 0.0, 0.0, math.pi / 2), (1, -1.0, 0.0, math.pi)]
    result = score_poses(poses, [(0, 1, 0.0, 1.0, math.pi / 2)])
    assert result.trans_errors[0] == pytest.approx(0.0, abs=1e-12)
    assert result.rot_errors[0] == pytest.approx(0.0, abs=1e-12)
    # Reverse relation: from the pose facing -x, the world step (+1, 0) back to
    # the start is straight behind, (-1, 0), with a -90 deg turn.
    reverse = score_poses(poses, [(1, 0, -1.0, 0.0, -math.pi / 2)])
    assert reverse.trans_errors[0] == pytest.approx(0.0, abs=1e-12)
    assert reverse.rot_errors[0] == pytest.approx(0.0, abs=1e-12)


def test_yaw_wraps_around_pi():
    # 179 deg to -179 deg is a +2 deg turn, not -358 deg.
    poses = [(0, 0.0, 0.0, math.radians(179)), (1, 0.0, 0.0, math.radians(-179))]
    turn_left = score_poses(poses, [(0, 1, 0.0, 0.0, math.radians(2))])
    assert turn_left.rot_errors[0] == pytest.approx(0.0, abs=1e-12)
    turn_right = score_poses(poses, [(0, 1, 0.0, 0.0, math.radians(-2))])
    assert math.degrees(turn_right.rot_errors[0]) == pytest.approx(4.0)
    # A relation of +pi against an estimated -pi is the same rotation.
    half_turn = [(0, 0.0, 0.0, 0.0), (1, 0.0, 0.0, -math.pi)]
    assert score_poses(half_turn, [(0, 1, 0, 0, math.pi)]).rot_errors[0] == pytest.approx(
        0.0, abs=1e-12)
    assert wrap_angle(np.array([3 * math.pi / 2]))[0] == pytest.approx(-math.pi / 2)


def test_relations_with_stamps_beyond_max_dt_are_skipped():
    poses = [(0, 0.0, 0.0, 0.0), (1, 1.0, 0.0, 0.0), (2, 2.0, 0.0, 0.0)]
    relations = [
        (0.0004, 1.0, 1.0, 0.0, 0.0),  # within 0.0005 s: scored
        (0.0006, 1.0, 9.0, 0.0, 0.0),  # t1 too far
        (1.0, 2.0007, 9.0, 0.0, 0.0),  # t2 too far
        (-5.0, 1.0, 9.0, 0.0, 0.0),  # before the trajectory
    ]
    result = score_poses(poses, relations, max_dt=0.0005)
    assert (result.n_scored, result.n_total) == (1, 4)
    assert result.trans_errors[0] == pytest.approx(0.0)
    assert score_poses(poses, relations, max_dt=0.001).n_scored == 3


def test_nearest_stamp_within_a_burst_is_used():
    # Two scans 0.3 ms apart (as in Intel's bursts): each relation end must
    # land on its own scan, not on the neighbour.
    poses = [(10.0, 0.0, 0.0, 0.0), (10.0003, 0.5, 0.0, 0.0), (11.0, 1.0, 0.0, 0.0)]
    result = score_poses(poses, [(10.0003, 11.0, 0.5, 0.0, 0.0), (10.0, 11.0, 1.0, 0.0, 0.0)])
    assert result.n_scored == 2
    assert result.trans_errors == pytest.approx([0.0, 0.0])


def test_unsorted_trajectory_is_sorted_before_matching():
    poses = [(2, 2.0, 0.0, 0.0), (0, 0.0, 0.0, 0.0), (1, 1.0, 0.0, 0.0)]
    result = score_poses(poses, [(0, 2, 2.0, 0.0, 0.0)])
    assert result.trans_errors == pytest.approx([0.0])


def run_cli(*args):
    return subprocess.run([SYSTEM_PYTHON, str(CLI), *map(str, args)],
                          capture_output=True, text=True, check=False)


@pytest.fixture
def straight_run(tmp_path):
    """A trajectory in the tag_amcl output format and one relation 0.1 m off."""
    trajectory = tmp_path / "trajectory.csv"
    trajectory.write_text(
        "stamp,x,y,yaw,sx,sy,syaw,n_particles,update_ms\n"
        "100.000000,0.0,0.0,0.0,0.01,0.01,0.01,500,3.0\n"
        "101.000000,1.0,0.0,0.0,0.01,0.01,0.01,500,3.0\n")
    relations = tmp_path / "run.relations"
    relations.write_text("100.000000 101.000000 1.1 0 0 0 0 0\n")
    return trajectory, relations


def test_cli_prints_and_writes_json(straight_run, tmp_path):
    trajectory, relations = straight_run
    json_path = tmp_path / "score.json"
    completed = run_cli(trajectory, relations, "--json", json_path)
    assert completed.returncode == 0, completed.stderr
    assert "relations: scored 1 of 1 (max_dt 0.0005)" in completed.stdout
    assert "translational error: 0.1000 ± 0.0000 m" in completed.stdout
    summary = json.loads(json_path.read_text())
    assert summary["n_scored"] == 1 and summary["n_total"] == 1
    assert summary["trans_mean"] == pytest.approx(0.1)
    assert {"trans_std", "trans_max", "rot_mean_deg", "rot_std_deg",
            "rot_max_deg"} <= summary.keys()


def test_cli_accepts_minimal_csv_with_extra_columns(tmp_path, straight_run):
    _, relations = straight_run
    trajectory = tmp_path / "reference.csv"
    trajectory.write_text("stamp,x,y,yaw,dt_to_corrected_scan\n"
                          "100.0,0,0,0,0\n101.0,1,0,0,0.5\n")
    assert run_cli(trajectory, relations).returncode == 0


@pytest.mark.parametrize("bad_relations", [
    "100.0 101.0 1.1 0 0 0 0\n",  # 7 fields
    "100.0 101.0 one 0 0 0 0 0\n",
    "",
])
def test_cli_exits_2_on_malformed_relations(straight_run, bad_relations):
    trajectory, relations = straight_run
    relations.write_text(bad_relations)
    completed = run_cli(trajectory, relations)
    assert completed.returncode == 2
    assert len(completed.stderr.strip().splitlines()) == 1
    assert str(relations) in completed.stderr


@pytest.mark.parametrize("bad_csv", [
    "stamp,x,y\n100,0,0\n",  # no yaw column
    "stamp,x,y,yaw\n100,0,0,zero\n",
    "stamp,x,y,yaw\n",  # header only
])
def test_cli_exits_2_on_malformed_trajectory(straight_run, bad_csv):
    trajectory, relations = straight_run
    trajectory.write_text(bad_csv)
    completed = run_cli(trajectory, relations)
    assert completed.returncode == 2
    assert len(completed.stderr.strip().splitlines()) == 1


def test_cli_exits_2_on_missing_file(straight_run, tmp_path):
    _, relations = straight_run
    completed = run_cli(tmp_path / "absent.csv", relations)
    assert completed.returncode == 2
    assert "absent.csv" in completed.stderr


def test_cli_exits_1_when_no_relation_matches(straight_run):
    trajectory, relations = straight_run
    relations.write_text("100.001 101.0 1.0 0 0 0 0 0\n")
    completed = run_cli(trajectory, relations)
    assert completed.returncode == 1
    assert "scored 0 of 1" in completed.stdout


BENCHMARK_DIR = REPO_ROOT.parent / "shared" / "data" / "benchmark2d" / "intel"


def test_gmapping_reference_on_intel_matches_the_data_readme():
    """The README's 90 relations / 0.036 m are for the GMapping-corrected scans
    only (rows of gmapping_dense.csv with dt_to_corrected_scan == 0)."""
    reference_csv = BENCHMARK_DIR / "gmapping_dense.csv"
    relations_file = BENCHMARK_DIR / "intel.relations"
    if not (reference_csv.is_file() and relations_file.is_file()):
        pytest.skip(f"benchmark data missing: need {reference_csv} and {relations_file} "
                    "(the shared data folder next to the repository, see its README.md)")
    relations = load_relations(relations_file)
    table = np.genfromtxt(reference_csv, delimiter=",", names=True)
    corrected = table["dt_to_corrected_scan"] == 0
    exact = score(table["stamp"][corrected], table["x"][corrected], table["y"][corrected],
                  table["yaw"][corrected], relations, max_dt=0.0005)
    assert exact.n_scored == 90
    assert exact.as_dict()["trans_mean"] == pytest.approx(0.036, abs=0.001)
    loose = score(table["stamp"][corrected], table["x"][corrected], table["y"][corrected],
                  table["yaw"][corrected], relations, max_dt=0.02)
    assert loose.n_scored == 154
    assert loose.as_dict()["trans_mean"] == pytest.approx(0.115, abs=0.001)

    dense = score(*load_trajectory(reference_csv), relations)
    assert dense.n_scored == dense.n_total == 2984
