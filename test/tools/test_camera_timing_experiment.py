"""Tests of tools/camera_timing_experiment.py's summary of one run: false
KIDNAPPED split by cause, inconsistent seeds, the offset estimate against the
simulated offset, and the first report."""

import sys
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO_ROOT / "tools"))

from camera_timing_experiment import summarize  # noqa: E402


def row(t, seed="", kidnap=0, reason="", estimated=0, estimate=0.0, sigma=-1.0, samples=0):
    return {"t": "%.4f" % t, "has_estimate": "1", "x": "1.0", "y": "2.0", "truth_x": "1.0", "truth_y": "2.1",
            "seed": seed, "kidnap_declared": str(kidnap), "reason": reason,
            "offset_estimated": str(estimated), "offset_estimate": "%.6f" % estimate,
            "offset_sigma": "%.6f" % sigma, "offset_samples": str(samples)}


def test_counts_kidnaps_by_cause_and_the_offset_error():
    rows = [row(0.0, seed="seeded"),
            row(30.0, seed="inconsistent"),
            row(30.08, seed="inconsistent", kidnap=1, reason="2 tag seeds in a row disagree with the estimate"),
            row(40.0, kidnap=1, reason="the scan conflicts with the map"),
            row(50.0, seed="consistent", estimated=1, estimate=-0.104, sigma=0.002, samples=40),
            row(60.0, seed="consistent", estimated=1, estimate=-0.103, sigma=0.0015, samples=41)]
    s = summarize(rows, -0.1)
    assert s["kidnapped"] == 2
    assert s["kidnapped_by_seeds"] == 1
    assert s["kidnapped_by_scan"] == 1
    assert s["seeds"] == 5
    assert s["inconsistent"] == 2
    assert abs(s["minutes"] - 1.0) < 1e-9
    assert abs(s["estimate"] - (-0.103)) < 1e-9
    assert abs(s["error"] - (-0.003)) < 1e-9
    assert s["first_report"] == 50.0
    assert s["samples"] == 41
    assert abs(s["max_position_error"] - 0.1) < 1e-6


def test_no_estimate_when_it_never_reports():
    rows = [row(0.0, seed="seeded"), row(10.0, seed="consistent", samples=3)]
    s = summarize(rows, -0.1)
    assert s["estimate"] is None
    assert s["error"] is None
    assert s["first_report"] is None
    assert s["kidnapped"] == 0
