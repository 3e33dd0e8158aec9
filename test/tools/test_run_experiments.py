"""tools/run_experiments.py: its statistics on hand-made CSVs, the tag maps it
derives, and a tiny end-to-end run (2 simulated seconds per run) whose tables
and figures must exist and parse."""

import csv
import math
import subprocess
import sys
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
TOOLS_DIR = REPO_ROOT / "tools"
SYSTEM_PYTHON = "/usr/bin/python3"  # the PATH python may lack matplotlib
sys.path.insert(0, str(TOOLS_DIR))

from tag_amcl_tools import programs, tag_map  # noqa: E402
from tag_amcl_tools import scenario as scn  # noqa: E402
from tag_amcl_tools import sim_run_statistics as analysis  # noqa: E402

HEADER = ("t,truth_x,truth_y,truth_yaw,has_estimate,x,y,yaw,state,particles,sigma_x,sigma_y,"
          "sigma_yaw,updated,seed,scan_fit,kidnap_declared,fell_back,reason\n")


def row(t, truth, est, state="TRACKING", particles=500, sigma=0.02, updated=1, seed="", fit=1.0,
        declared=0, fell_back=0, reason=""):
    has = 0 if est is None else 1
    est = est or (0.0, 0.0, 0.0)
    return "%g,%g,%g,%g,%d,%g,%g,%g,%s,%d,%g,%g,0.01,%d,%s,%g,%d,%d,\"%s\"\n" % (
        t, truth[0], truth[1], truth[2], has, est[0], est[1], est[2], state, particles, sigma, sigma,
        updated, seed, fit, declared, fell_back, reason)


def write(tmp_path, rows, name="run.csv"):
    path = tmp_path / name
    path.write_text(HEADER + "".join(rows))
    return analysis.RunData(str(path))


def test_path_points_are_the_waypoint_holds():
    points = scn.path_points(scn.load(str(REPO_ROOT / "scenarios" / "trap.yaml")))
    assert [p[0] for p in points] == ["P%d" % k for k in range(1, 9)]
    assert points[0][1:3] == (0.0, 3.0)
    assert points[0][3][:2] == (-0.8, 0.0) and points[0][3][2] == pytest.approx(math.pi)
    assert points[-1][1:3] == (56.0, 60.0)
    assert len(scn.path_points(scn.load(str(REPO_ROOT / "scenarios" / "factory.yaml")))) == 8


def test_tag_maps_derived_from_the_stations():
    """The derivation reproduces the hand-checked factory map and the committed trap map."""
    for world in ("factory", "trap"):
        derived = tag_map.tag_map_yaml(scn.load(str(REPO_ROOT / "scenarios" / (world + ".yaml"))), [])
        committed = (REPO_ROOT / "config" / "tags" / (world + ".yaml")).read_text()
        lines = [l for l in committed.splitlines() if l.startswith("  - ")]
        assert derived.splitlines()[1:] == lines, world


def test_final_outcome_success_and_twin(tmp_path):
    truth = (1.0, 0.5, 0.0)
    good = write(tmp_path, [row(0, truth, (1.1, 0.5, math.radians(4.0)))], "good.csv")
    twin = write(tmp_path, [row(0, truth, (-1.05, -0.5, math.pi))], "twin.csv")
    off = write(tmp_path, [row(0, truth, (1.0, 0.5, math.radians(6.0)))], "off.csv")
    none = write(tmp_path, [row(0, truth, None, state="UNINITIALIZED")], "none.csv")
    assert analysis.final_outcome(good)["success"] and not analysis.final_outcome(good)["twin"]
    assert not analysis.final_outcome(twin)["success"] and analysis.final_outcome(twin)["twin"]
    o = analysis.final_outcome(off)
    assert not o["success"] and not o["twin"] and o["err_yaw_deg"] == pytest.approx(6.0, abs=1e-3)
    assert not analysis.final_outcome(none)["success"]


def test_kidnap_events(tmp_path):
    """A kidnap at t = 1: declared at 1.5 by an inconsistent seed, next seed at 1.7,
    TRACKING at 1.7; the
    fit after the kidnap 0.5, 0.4, 0.45 before the declaration."""
    a, b = (0.0, 0.0, 0.0), (5.0, 5.0, 1.0)
    rows = [row(0.0, a, a), row(0.5, a, a), row(1.0, b, a, fit=0.5), row(1.2, b, a, fit=0.4),
            row(1.4, b, a, fit=0.45), row(1.5, b, a, state="KIDNAPPED", declared=1, seed="inconsistent",
                                           reason="2 tag seeds disagree"),
            row(1.6, b, a, state="KIDNAPPED", updated=0), row(1.7, b, b, seed="seeded"),
            row(2.0, b, (5.03, 5.0, 1.0))]
    (e,) = analysis.kidnap_events(write(tmp_path, rows), [1.0], fit_persistence=3)
    assert e["detected"] and e["detect_delay"] == pytest.approx(0.5)
    assert e["first_seed_delay"] == pytest.approx(0.2)
    assert e["track_after_seed"] == pytest.approx(0.0)
    assert e["recovery_delay"] == pytest.approx(0.7)
    assert e["fit_detect_threshold"] == pytest.approx(0.5)
    assert e["end_err_xy"] == pytest.approx(0.03)
    assert "seeds" in e["reason"] and not e["fell_back"]


def test_nominal_stats_windows(tmp_path):
    """Fits 1, 0.3, 0.2, 0.9, 0.8, 0.95, 0.9 (persistence 3): one low fit never
    lasts three updates, the lowest window maximum is 0.9 (0.3, 0.2, 0.9)."""
    a = (0.0, 0.0, 0.0)
    fits = [1.0, 0.3, 0.2, 0.9, 0.8, 0.95, 0.9]
    rows = [row(0.1 * k, a, a, fit=f, sigma=0.01 * (k + 1)) for k, f in enumerate(fits)]
    rows.append(row(0.8, a, a, seed="inconsistent", updated=0))
    rows.append(row(0.9, a, a, seed="inconsistent", updated=0))
    rows.append(row(1.0, a, a, seed="consistent", updated=0))
    rows.append(row(1.1, a, a, seed="inconsistent", updated=0))
    st = analysis.nominal_stats(write(tmp_path, rows), persistence=3)
    assert st["false_alarms"] == 0
    assert st["min_fit"] == pytest.approx(0.2)
    assert st["worst_fit"] == pytest.approx(0.9)   # window maxima 1, .9, .9, .95, .95
    assert st["worst_sigma"] == pytest.approx(0.05)  # min of the last window (0.05, 0.06, 0.07)
    assert st["inconsistent_seeds"] == 3 and st["max_inconsistent_streak"] == 2


def test_tiny_end_to_end(tmp_path):
    try:
        programs.find_program(programs.SIM_RUN)
    except SystemExit as e:
        pytest.skip(str(e))
    out = tmp_path / "exp"
    done = subprocess.run([SYSTEM_PYTHON, str(TOOLS_DIR / "run_experiments.py"), "--out", str(out),
                           "--duration", "2", "--trap-seeds", "1", "--sweep-seeds", "1", "--kidnap-seeds", "1",
                           "--nominal-runs", "1"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    for name in ("factory_path_points", "trap_path_points", "trap_success", "classic_particles", "kidnap",
                 "false_alarms"):
        assert (out / (name + ".md")).read_text().startswith("### "), name
        with open(out / (name + ".csv"), newline="") as f:
            reader = csv.DictReader(f)
            rows = list(reader)
        if name == "kidnap":  # the first kidnap is at 12 s: none in 2 s
            assert "detect_delay" in reader.fieldnames and rows == []
        else:
            assert rows, name
    for name in ("factory_variance", "factory_particles", "factory_error", "factory_paths", "trap_variance",
                 "trap_particles", "trap_error", "trap_paths", "trap_seeds", "kidnap", "scan_fit"):
        png = out / "figures" / ("exp_%s.png" % name)
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
    with open(out / "factory_path_points.csv", newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["method"] == "proposed"]
    # Seeded from the dual tag of M0 at the first frames: P1 tracked within 0.1 m on <= 2000 particles.
    assert rows[0]["point"] == "P1" and rows[0]["state"] == "TRACKING"
    assert float(rows[0]["err_xy"]) < 0.1 and int(rows[0]["particles"]) <= 2000
    assert "| proposed (dual tag) |" in (out / "tables.md").read_text()
