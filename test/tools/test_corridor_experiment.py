"""Tests of tools/corridor_experiment.py's statistics on tiny hand-made runs
(no simulation): the along-corridor metrics, the particle-count rule, the
noisy-heading scenario it writes, and the Markdown table."""

import math
import sys
from pathlib import Path

import pytest
import yaml

REPO_ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO_ROOT / "tools"))

import corridor_experiment as experiment  # noqa: E402
from tag_amcl_tools.sim_run import load_run  # noqa: E402

HEADER = ("t,truth_x,truth_y,truth_yaw,has_estimate,x,y,yaw,state,particles,sigma_x,sigma_y,sigma_yaw,"
          "updated,seed,scan_fit,kidnap_declared,fell_back,reason")


def write_run(path, errors, landmarks=False, hints=None):
    """A run along x at 1 m/s whose estimate is off by (ex, ey) at t = 0, 10, 20, ..."""
    lines = [HEADER + (",lines,points,heading_hint,heading_offset" if landmarks else "")]
    for k, (ex, ey) in enumerate(errors):
        t = 10.0 * k
        row = "%g,%g,1,0,1,%g,%g,0,TRACKING,100,0.1,0.1,0.01,1,,0.9,0,0,\"\"" % (t, t, t + ex, 1 + ey)
        if landmarks:
            row += ",2,5,%d,0.0" % (hints[k] if hints else 0)
        lines.append(row)
    path.write_text("\n".join(lines) + "\n")
    return load_run(str(path))


def test_run_metrics_by_hand(tmp_path):
    # t = 0, 10, ..., 60: the straight part ends at 45 s, so its last row is t = 40.
    rows = write_run(tmp_path / "a.csv", [(0, 0), (0.1, 0), (-0.2, 0), (0.3, 0.4), (0.05, 0), (0, 0), (0.6, 0)],
                     landmarks=True, hints=[0, 1, 1, 1, 0, 1, 1])
    m = experiment.run_metrics(rows)
    assert m["along_at_straight_end"] == pytest.approx(0.05)
    assert m["along_final"] == pytest.approx(0.6)
    assert m["along_max_abs"] == pytest.approx(0.6)
    squares = [0, 0.01, 0.04, 0.09, 0.0025, 0, 0.36]
    assert m["along_rms"] == pytest.approx(math.sqrt(sum(squares) / 7))
    assert m["position_max"] == pytest.approx(0.6)
    assert m["position_rms"] == pytest.approx(math.sqrt((sum(squares) + 0.16) / 7))
    assert m["lost"]  # 0.6 m > 0.5 m
    assert m["heading_hint_fraction"] == pytest.approx(5 / 7)


def test_lidar_run_has_no_hint_columns(tmp_path):
    rows = write_run(tmp_path / "b.csv", [(0, 0), (0.01, 0)])
    assert "heading_hint" not in rows[0]
    assert experiment.run_metrics(rows)["heading_hint_fraction"] == 0.0


def test_summarise_along():
    metrics = [{"along_at_straight_end": e, "along_max_abs": abs(e) + 0.1, "along_rms": abs(e), "lost": False}
               for e in (0.1, -0.3, 0.2)]
    s = experiment.summarise_along(metrics)
    assert s["along_end_mean"] == pytest.approx(0.0)
    assert s["along_end_sd"] == pytest.approx(math.sqrt((0.01 + 0.09 + 0.04) / 3))
    assert s["along_end_abs_median"] == pytest.approx(0.2)
    assert s["along_end_abs_max"] == pytest.approx(0.3)
    assert s["along_max_abs_max"] == pytest.approx(0.4)
    assert s["lost"] == 0


def test_particles_needed_takes_the_smallest_count_from_which_all_pass():
    summary = {25: {"rms_median": 0.04, "rms_max": 0.2, "lost": 0},
               50: {"rms_median": 0.12, "rms_max": 0.3, "lost": 0},   # a bad count above 25: 25 does not count
               100: {"rms_median": 0.05, "rms_max": 0.08, "lost": 0},
               200: {"rms_median": 0.04, "rms_max": 0.07, "lost": 0}}
    assert experiment.particles_needed(summary, 0.06) == 100
    assert experiment.particles_needed(summary, 0.09, key="rms_max") == 100
    assert experiment.particles_needed(summary, 0.01) is None
    summary[200]["lost"] = 1
    assert experiment.particles_needed(summary, 0.06) is None


def test_noisy_heading_scenario(tmp_path):
    path = experiment.noisy_heading_scenario(str(REPO_ROOT / "scenarios" / "corridor.yaml"), str(tmp_path), 0.03)
    s = yaml.safe_load(Path(path).read_text())
    odometry = s["sensors"]["odometry"]
    assert odometry["model"] == "alpha"
    assert odometry["alpha2"] == 0.03
    assert "wheel_slip_variance" not in odometry
    assert odometry["translation_scale"] == 1.01  # the systematic part is kept
    assert Path(s["world"]["map"]).is_absolute() and Path(s["world"]["map"]).exists()
    assert Path(s["sensors"]["omnicam"]["calibration"]).exists()


def test_needed_cells_bound_by_the_counts_tested():
    tested = [25, 50, 100, 200]
    assert experiment.needed_cells(50, 200, tested) == ("50", "200", "0.25", "PASS")
    assert experiment.needed_cells(100, 100, tested) == ("100", "100", "1.00", "FAIL")
    assert experiment.needed_cells(25, 100, tested) == ("≤ 25", "100", "≤ 0.25", "PASS")
    assert experiment.needed_cells(25, 25, tested)[3].startswith("not resolved")
    assert experiment.needed_cells(None, 100, tested)[3] == "FAIL"
    assert experiment.needed_cells(50, None, tested) == ("50", "> 200", "< 0.25", "PASS")
    assert experiment.needed_cells(200, None, tested)[3] == "not resolved"
