"""Tests of the odometry corruption (tools/corrupt_odometry.py) by hand: a
straight drive is stretched by the scale and bent by the heading bias per
metre, a turn on the spot by the rotation scale; bad values are refused."""

import math
import subprocess
import sys
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
TOOLS_DIR = REPO_ROOT / "tools"
sys.path.insert(0, str(TOOLS_DIR))

from corrupt_odometry import OdometryCorruption  # noqa: E402
from tag_amcl_tools import InputFileError  # noqa: E402


def test_unchanged_with_no_error():
    c = OdometryCorruption(1.0, 1.0, 0.0)
    for k in range(10):
        x, y, yaw = c.apply(0.1 * k, 0.05 * k, 0.02 * k)
        assert (x, y, yaw) == pytest.approx((0.1 * k, 0.05 * k, 0.02 * k), abs=1e-12)


def test_straight_drive_is_stretched_and_bent():
    c = OdometryCorruption(1.1, 1.0, 0.02)
    c.apply(1.0, 2.0, 0.0)  # the first pose is kept
    x, y, yaw = c.apply(2.0, 2.0, 0.0)  # 1 m ahead
    assert (x, y) == pytest.approx((2.1, 2.0))
    assert yaw == pytest.approx(0.02)  # 0.02 rad per (true) metre
    x, y, yaw = c.apply(3.0, 2.0, 0.0)  # the next metre goes along the bent heading
    assert x == pytest.approx(2.1 + 1.1 * math.cos(0.02))
    assert y == pytest.approx(2.0 + 1.1 * math.sin(0.02))
    assert yaw == pytest.approx(0.04)


def test_turn_on_the_spot_is_scaled():
    c = OdometryCorruption(1.0, 0.9, 0.5)
    c.apply(0.0, 0.0, 0.0)
    assert c.apply(0.0, 0.0, 1.0) == pytest.approx((0.0, 0.0, 0.9))  # no metre driven: no bias


def test_bad_values_are_refused():
    for args in ((0.0, 1.0, 0.0), (1.0, -1.0, 0.0), (1.0, 1.0, float("nan"))):
        with pytest.raises(InputFileError):
            OdometryCorruption(*args)


def test_cli_names_a_missing_bag(tmp_path):
    result = subprocess.run(["/usr/bin/python3", str(TOOLS_DIR / "corrupt_odometry.py"), str(tmp_path / "none.bag"),
                             str(tmp_path / "out.bag")], capture_output=True, text=True)
    assert result.returncode == 2
    assert "none.bag: no such bag" in result.stderr
