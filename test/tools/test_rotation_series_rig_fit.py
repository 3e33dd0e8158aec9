"""Tests of tools/rotation_series_rig_fit.py on synthetic rotation series
whose truth is known: a square tag turned about one axis by given angles,
seen through a known pinhole K."""

import csv
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

REPO_ROOT = Path(__file__).resolve().parents[2]
TOOL = REPO_ROOT / "tools" / "rotation_series_rig_fit.py"
SYSTEM_PYTHON = "/usr/bin/python3"
sys.path.insert(0, str(REPO_ROOT / "tools"))

import rotation_series_rig_fit as rig  # noqa: E402

K = [330.0, 325.0, 530.0, 380.0]
SIZE = 0.065


def write_series(path, turned_by_deg, offset=0.007, noise_px=0.0, tilt_deg=0.0, seed=3):
    """Views of a tag whose centre sits `offset` m off a turn axis tipped
    12 deg towards the camera. The CSV's poses (what the estimator would give)
    are the truth perturbed a little, as a start for the fits."""
    rng = np.random.default_rng(seed)
    h = SIZE / 2.0
    tag = np.array([[-h, -h, 0], [h, -h, 0], [h, h, 0], [-h, h, 0]])
    axis_frame = Rotation.from_rotvec([math.radians(90 + 12), 0, 0]).as_matrix()  # z -> camera -y, tipped
    front = axis_frame.T @ np.diag([1.0, -1.0, -1.0])  # tag facing the camera at angle 0
    on_axis = np.array([0.005, -0.03, 0.21])
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["angle_deg", "x", "y", "z"] + [f"r{k}" for k in range(9)] +
                   ["incidence_deg", "reprojection_px", "fx", "tag_size"] +
                   [f"{c}{k}" for k in range(4) for c in "uv"])
        for name, turned in turned_by_deg:
            z = Rotation.from_rotvec([0, 0, math.radians(turned)]).as_matrix()
            wobble = Rotation.from_rotvec(rng.normal(0, math.radians(tilt_deg), 3)).as_matrix()
            r = wobble @ axis_frame @ z @ front
            t = on_axis + axis_frame @ z @ np.array([0.0, offset, 0.0])
            c = tag @ r.T + t
            uv = np.column_stack([K[0] * c[:, 0] / c[:, 2] + K[2], K[1] * c[:, 1] / c[:, 2] + K[3]])
            uv += rng.normal(0, noise_px, uv.shape) if noise_px > 0 else 0.0
            r_start = r @ Rotation.from_rotvec(rng.normal(0, 0.01, 3)).as_matrix()
            w.writerow([name] + list(t + rng.normal(0, 0.002, 3)) + list(r_start.ravel()) +
                       [0.0, 0.0, K[0], SIZE] + list(uv.ravel()))


def fits(path):
    data = rig.load(str(path))
    return {
        (fit_k, rotation, centre, angles): rig.fit(data, K, fit_k, rotation, centre, angles)
        for fit_k, rotation, centre, angles in [(False, "free", "free", False), (False, "axis", "rig", True),
                                                (False, "axis", "rig", False), (True, "free", "free", False)]
    }


def test_exact_series_fits_every_model_and_recovers_the_offset(tmp_path):
    angles = list(range(-70, 71, 10))
    path = tmp_path / "poses.csv"
    write_series(path, [(a, a) for a in angles])
    r = fits(path)
    for row in r.values():
        assert row["rms"] < 1e-4, row
    assert r[(False, "axis", "rig", True)]["worst_pair"] < 1e-3
    assert abs(r[(False, "axis", "rig", False)]["offset"] - 0.007) < 1e-5
    np.testing.assert_allclose(r[(True, "free", "free", False)]["k"], K, atol=1e-2)


def test_mislabelled_angle_is_found_and_rejects_the_file_names(tmp_path):
    # The 10 deg view was really turned by 12 deg.
    angles = list(range(-70, 71, 10))
    path = tmp_path / "poses.csv"
    write_series(path, [(a, 12 if a == 10 else a) for a in angles], noise_px=0.05)
    r = fits(path)
    fitted = r[(False, "axis", "rig", True)]
    assert abs(fitted["worst_pair"] - 2.0) < 0.3
    assert abs(fitted["errors"][angles.index(10)] - 2.0) < 0.3
    # With the file names imposed the residual is well above the noise.
    assert r[(False, "axis", "rig", False)]["sigma"] > 3 * r[(False, "free", "free", False)]["sigma"]
    assert fitted["sigma"] < 0.08


def test_cli_prints_the_table(tmp_path):
    path = tmp_path / "poses.csv"
    write_series(path, [(a, a) for a in range(-70, 71, 10)], noise_px=0.05)
    info = tmp_path / "info.yaml"
    info.write_text(f"K: [{K[0]}, 0, {K[2]}, 0, {K[1]}, {K[3]}, 0, 0, 1]\n")
    out = subprocess.run([SYSTEM_PYTHON, str(TOOL), str(path), "--info", str(info)], check=True,
                         capture_output=True, text=True).stdout
    assert out.count("\n| given |") == 5 and out.count("\n| fitted |") == 5
    assert "tag centre off the turn axis" in out
    missing = subprocess.run([SYSTEM_PYTHON, str(TOOL), str(tmp_path / "none.csv")], capture_output=True,
                             text=True)
    assert missing.returncode != 0 and "missing" in missing.stderr
