#!/usr/bin/env python3
"""Which of the rotation series' stated facts do its corners agree with?

The rotation series (../shared/data/apriltag/rotation_series) is one tag on a
stand turned about its vertical axis by the angles in the file names; its
README says the tag centre is one point in every image. This tool fits the
refined corners of the 15 images (written by
`tag_amcl_tag_noise_fit --rotation-series DIR --rotation-output POSES.csv`)
with pinhole models of increasing constraint and prints, for each, the
reprojection residual and, where the angles are fitted, how far their
differences are from the file names':

  views free       every view its own tag pose (6 parameters)
  one axis         rotations R_i = A Rz(theta_i) B about one fixed axis,
                   centres free per view
  one axis, rig    as above and the tag rigidly on the stand: its centre
                   turns with it about the axis (a fixed point when it sits
                   on the axis)

each with the given K or a fitted one (fx, fy, cx, cy; the images are
rectified, no distortion), and the angles fitted or fixed to the file names.
A model whose per-coordinate sigma (residual over its degrees of freedom)
is well above the free model's does not describe the images: the free
model's sigma is what the corners scatter by.

usage: rotation_series_rig_fit.py POSES.csv [--info test_info.yaml]
"""

import argparse
import csv
import itertools
import math
import os
import sys

import numpy as np
import yaml
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_INFO = os.path.join(HERE, "..", "..", "shared", "data", "apriltag", "rotation_series", "test_info.yaml")


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "u0" not in rows[0]:
        sys.exit(f"{path}: no corner columns (u0..v3); write it with a current tag_amcl_tag_noise_fit")
    rows.sort(key=lambda r: float(r["angle_deg"]))
    angles = np.radians([float(r["angle_deg"]) for r in rows])
    corners = np.array([[float(r[f"{c}{k}"]) for k in range(4) for c in "uv"] for r in rows]).reshape(-1, 4, 2)
    rotations = [np.array([float(r[f"r{k}"]) for k in range(9)]).reshape(3, 3) for r in rows]
    centres = np.array([[float(r[c]) for c in "xyz"] for r in rows])
    return angles, corners, rotations, centres, float(rows[0]["tag_size"])


def turn_axis(angles, rotations):
    """Mean axis of R_i R_0^T, signed so that a positive file-name angle turns positively."""
    ref = int(np.argmin(np.abs(angles)))
    axis = np.zeros(3)
    for a, r in zip(angles, rotations):
        if a != angles[ref]:
            axis += np.sign(a - angles[ref]) * Rotation.from_matrix(r @ rotations[ref].T).as_rotvec()
    return axis / np.linalg.norm(axis), ref


def frame_with_z(axis):
    """A rotation whose z column is `axis`."""
    x = np.cross([0.0, 0.0, 1.0], axis) if abs(axis[2]) < 0.9 else np.cross([1.0, 0.0, 0.0], axis)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(axis, x), axis])


class Model:
    """One hypothesis: a parameter vector, its poses, its residuals."""

    def __init__(self, data, k_given, fit_k, rotation, centre, angles_fitted):
        self.angles, self.uv, rotations, centres, size = data
        self.n = len(self.angles)
        h = size / 2.0
        self.tag = np.array([[-h, -h, 0], [h, -h, 0], [h, h, 0], [-h, h, 0]], float)  # our tag frame
        self.k_given, self.fit_k = np.asarray(k_given, float), fit_k
        self.rotation, self.centre, self.angles_fitted = rotation, centre, angles_fitted
        self.axis, self.ref = turn_axis(self.angles, rotations)
        self.r0 = rotations
        self.a0 = frame_with_z(self.axis)
        self.b0 = self.a0.T @ rotations[self.ref]
        self.t0 = centres
        p = list(self.k_given) if fit_k else []
        if rotation == "free":
            p += [0.0] * (3 * self.n)
        else:
            p += [0.0, 0.0] + [0.0] * 3  # axis tilt, B
            if angles_fitted:
                p += list(np.delete(self.angles - self.angles[self.ref], self.ref))
        if centre == "free":
            p += list(centres.ravel())
        else:  # a point on the axis and the centre's offset from it (across the axis)
            p += list(centres.mean(axis=0)) + [0.0, 0.0]
        self.p0 = np.array(p)

    def poses(self, p):
        k, i = (p[:4], 4) if self.fit_k else (self.k_given, 0)
        if self.rotation == "free":
            rs = [self.r0[v] @ Rotation.from_rotvec(p[i + 3 * v:i + 3 * v + 3]).as_matrix() for v in range(self.n)]
            i += 3 * self.n
            thetas = None
        else:
            a = self.a0 @ Rotation.from_rotvec([p[i], p[i + 1], 0.0]).as_matrix()
            b = Rotation.from_rotvec(p[i + 2:i + 5]).as_matrix() @ self.b0
            i += 5
            if self.angles_fitted:
                thetas = np.insert(p[i:i + self.n - 1], self.ref, 0.0)
                i += self.n - 1
            else:
                thetas = self.angles - self.angles[self.ref]
            turns = [Rotation.from_rotvec([0.0, 0.0, t]).as_matrix() for t in thetas]
            rs = [a @ z @ b for z in turns]
        if self.centre == "free":
            ts = p[i:i + 3 * self.n].reshape(self.n, 3)
        else:
            on_axis, offset = p[i:i + 3], np.array([p[i + 3], p[i + 4], 0.0])
            ts = np.array([on_axis + a @ z @ offset for z in turns])
        return k, rs, ts, thetas

    def residuals(self, p):
        k, rs, ts, _ = self.poses(p)
        out = []
        for r, t, uv in zip(rs, ts, self.uv):
            c = self.tag @ r.T + t
            out.append(np.column_stack([k[0] * c[:, 0] / c[:, 2] + k[2], k[1] * c[:, 1] / c[:, 2] + k[3]]) - uv)
        return np.concatenate(out).ravel()


def fit(data, k_given, fit_k, rotation, centre, angles_fitted):
    m = Model(data, k_given, fit_k, rotation, centre, angles_fitted)
    r = least_squares(m.residuals, m.p0, method="lm", max_nfev=20000)
    k, _, _, thetas = m.poses(r.x)
    dof = r.fun.size - r.x.size
    row = {
        "K": "fitted" if fit_k else "given",
        "rotations": {"free": "views free", "axis": "one axis"}[rotation],
        "centre": {"free": "per view", "rig": "rig"}[centre],
        "angles": "fitted" if angles_fitted else ("file names" if rotation == "axis" else "-"),
        "rms": math.sqrt(np.mean(r.fun ** 2) * 2.0),
        "sigma": math.sqrt(np.sum(r.fun ** 2) / dof),
        "dof": dof,
        "k": k,
        "worst_pair": None,
        "errors": None,
        # m, the tag centre's distance from the turn axis (rig models)
        "offset": math.hypot(r.x[-2], r.x[-1]) if centre == "rig" else None,
    }
    if thetas is not None and angles_fitted:
        err = np.degrees(thetas - (m.angles - m.angles[m.ref]))
        row["errors"] = err
        row["worst_pair"] = max(abs(a - b) for a, b in itertools.combinations(err, 2))
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("poses", help="POSES.csv of tag_amcl_tag_noise_fit --rotation-output")
    ap.add_argument("--info", default=DEFAULT_INFO, help="the series' test_info.yaml (for K)")
    args = ap.parse_args()
    if not os.path.isfile(args.poses):
        sys.exit(f"{args.poses}: missing (write it with tag_amcl_tag_noise_fit --rotation-series DIR "
                 "--rotation-output POSES.csv)")
    if not os.path.isfile(args.info):
        sys.exit(f"{args.info}: missing (the rotation series' test_info.yaml; pass --info)")
    with open(args.info) as f:
        kk = yaml.safe_load(f)["K"]
    k_given = [kk[0], kk[4], kk[2], kk[5]]
    data = load(args.poses)

    rows = []
    for fit_k in (False, True):
        rows.append(fit(data, k_given, fit_k, "free", "free", False))
        for centre in ("free", "rig"):
            for angles_fitted in (True, False):
                rows.append(fit(data, k_given, fit_k, "axis", centre, angles_fitted))
    free_sigma = {r["K"]: r["sigma"] for r in rows if r["rotations"] == "views free"}

    print("| K | rotations | centre | angles | RMS (px) | σ per coordinate (px) | σ / views-free σ | "
          "fx, fy, cx, cy | worst pair of fitted angles vs file names (°) |")
    print("|---|---|---|---|---:|---:|---:|---|---:|")
    for r in rows:
        wp = "" if r["worst_pair"] is None else f"{r['worst_pair']:.2f}"
        print(f"| {r['K']} | {r['rotations']} | {r['centre']} | {r['angles']} | {r['rms']:.3f} | "
              f"{r['sigma']:.3f} | {r['sigma'] / free_sigma[r['K']]:.2f} | "
              f"{', '.join(f'{v:.1f}' for v in r['k'])} | {wp} |")
    print()
    angles_deg = np.degrees(data[0])
    for r in rows:
        if r["errors"] is not None:
            print(f"fitted - file-name angle (°), K {r['K']}, {r['rotations']}, centre {r['centre']}: " +
                  " ".join(f"{a:+.0f}:{e:+.2f}" for a, e in zip(angles_deg, r["errors"])))
    for r in rows:
        if r["offset"] is not None:
            print(f"tag centre off the turn axis, K {r['K']}, angles {r['angles']}: {r['offset'] * 1e3:.1f} mm")
    return 0


if __name__ == "__main__":
    sys.exit(main())
