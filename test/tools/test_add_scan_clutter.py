"""Tests of the synthetic scan clutter (tools/add_scan_clutter.py): it only
ever shortens beams, reaches the share asked for, keeps objects from scan to
scan, is deterministic for a seed, and refuses a bad share."""

import math
import subprocess
import sys
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
TOOLS_DIR = REPO_ROOT / "tools"
sys.path.insert(0, str(TOOLS_DIR))

from add_scan_clutter import ScanCluttering  # noqa: E402
from tag_amcl_tools import InputFileError  # noqa: E402

N = 181
ANGLE_MIN = -math.pi / 2
INCREMENT = math.pi / (N - 1)


def room_scan():
    """A 6 m x 6 m room seen from its centre, with two no-return beams."""
    ranges = []
    for i in range(N):
        a = ANGLE_MIN + i * INCREMENT
        ranges.append(min(3.0 / max(abs(math.cos(a)), 1e-9), 3.0 / max(abs(math.sin(a)), 1e-9)))
    ranges[10] = float("inf")
    ranges[20] = float("nan")
    return ranges


def run(fraction, seed, scans=50):
    clutter = ScanCluttering(fraction, seed)
    out = []
    for k in range(scans):
        ranges, shortened = clutter.apply(room_scan(), ANGLE_MIN, INCREMENT, 0.1, 30.0, 100.0 + 0.1 * k)
        out.append((ranges, shortened))
    return out


def test_zero_fraction_changes_nothing():
    for ranges, shortened in run(0.0, 1):
        assert shortened == 0
        assert [r for r in ranges if math.isfinite(r)] == [r for r in room_scan() if math.isfinite(r)]


@pytest.mark.parametrize("fraction", [0.1, 0.3, 0.5])
def test_reaches_the_share_and_only_shortens(fraction):
    original = room_scan()
    for ranges, shortened in run(fraction, 3):
        assert shortened >= fraction * N
        changed = [i for i in range(N) if ranges[i] != original[i] and not (
            math.isnan(ranges[i]) and math.isnan(original[i]))]
        assert len(changed) == shortened
        for i in changed:
            assert ranges[i] > 0.0
            assert not math.isfinite(original[i]) or ranges[i] < original[i]


def test_objects_persist_between_scans():
    out = run(0.3, 5, scans=2)
    first = {i for i in range(N) if out[0][0][i] != room_scan()[i]}
    second = {i for i in range(N) if out[1][0][i] != room_scan()[i]}
    assert len(first & second) > 0.5 * len(first)  # 0.1 s later most objects are still there


def test_deterministic_for_a_seed():
    a, b, c = run(0.3, 7), run(0.3, 7), run(0.3, 8)
    assert str(a) == str(b)  # str: the NaN beam compares unequal to itself
    assert str(a) != str(c)


def test_bad_fraction_is_refused():
    with pytest.raises(InputFileError):
        ScanCluttering(1.0, 0)
    with pytest.raises(InputFileError):
        ScanCluttering(-0.1, 0)


def test_cli_names_a_missing_bag(tmp_path):
    result = subprocess.run(["/usr/bin/python3", str(TOOLS_DIR / "add_scan_clutter.py"), str(tmp_path / "none.bag"),
                             str(tmp_path / "out.bag"), "--fraction", "0.2"], capture_output=True, text=True)
    assert result.returncode == 2
    assert "none.bag: no such bag" in result.stderr
