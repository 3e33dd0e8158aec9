#!/usr/bin/env python3
"""Fits the tag position noise model of TagSolverParams (issue 4, item 3).

Input: the samples tag_amcl_tag_noise_fit writes (rendered C920 frames, one
row per tag and frame: true range and incidence, error of the detected tag
centre in base_link along and across the line of sight, normal-yaw error),
and optionally its rotation-series table (real photos).

Model, per tag, isotropic in the floor plane:

    sigma(r, theta) = (a + b r + c r^2) * (1 + k (1 - cos(theta)))

(k > -1 keeps it positive at every incidence; k < 0: oblique views are
better, k > 0: worse)

fitted to the RMS error along the line of sight (the larger component, the
one that turns into the dual-tag yaw error; bias included, since a robot
sees each geometry once) of each (range, incidence) group, by least squares
on the sigmas in metres: the far groups, whose sigmas matter to the
solvers, weigh most (a fit of relative errors lets the model fall 2.4x
below the measured error at 5 m, 60 deg). Prints the
groups, the constants and, with --rotation-series, the check against the
real photos: the scatter of the tag centre around the circle it must follow
on the turned stand, against what the model predicts for a tag of the same
apparent size in pixels.

usage: fit_tag_noise.py SAMPLES.csv [--rotation-series ROTATION.csv] [--markdown]
"""
import argparse
import csv
import math
import sys

import numpy as np
from scipy.optimize import least_squares


def read_samples(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def groups_of(rows):
    groups = {}
    for r in rows:
        key = (float(r["range_set"]), float(r["incidence_set_deg"]))
        groups.setdefault(key, []).append(r)
    out = []
    for key in sorted(groups):
        rs = groups[key]
        found = [r for r in rs if r["detected"] == "1"]
        g = {
            "range_set": key[0],
            "incidence_set": key[1],
            "views": len(rs),
            "detected": len(found),
            "range": np.mean([float(r["range"]) for r in rs]),
            "incidence": np.mean([float(r["incidence_deg"]) for r in rs]),
        }
        if len(found) >= 5:
            along = np.array([float(r["err_along"]) for r in found])
            across = np.array([float(r["err_across"]) for r in found])
            yaw = np.array([float(r["normal_yaw_err_deg"]) for r in found])
            g.update(
                rms_along=math.sqrt(np.mean(along**2)),
                mean_along=float(np.mean(along)),
                rms_across=math.sqrt(np.mean(across**2)),
                rms_yaw=math.sqrt(np.mean(yaw**2)),
                median_abs_yaw=float(np.median(np.abs(yaw))),
            )
        out.append(g)
    return out


def model(params, r, theta_rad):
    a, b, c, k = params
    return (a + b * r + c * r * r) * (1.0 + k * (1.0 - np.cos(theta_rad)))


def fit(groups):
    use = [g for g in groups if "rms_along" in g]
    r = np.array([g["range"] for g in use])
    th = np.radians([g["incidence"] for g in use])
    s = np.array([g["rms_along"] for g in use])
    res = least_squares(lambda p: model(p, r, th) - s, x0=[0.001, 0.001, 0.001, 0.0],
                        bounds=([1e-5, 0.0, 0.0, -0.95], [0.1, 0.1, 0.1, 10.0]))
    ratio = s / model(res.x, r, th)
    return res.x, ratio


def rotation_series_check(path, params):
    """Scatter of the real tag centre around its circle, against the model."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    angles = np.radians([float(r["angle_deg"]) for r in rows])
    centres = np.array([[float(r["x"]), float(r["y"]), float(r["z"])] for r in rows])
    rotations = [np.array([float(r["r%d" % k]) for k in range(9)]).reshape(3, 3) for r in rows]
    ref = int(np.argmin(np.abs(angles)))
    # Axis of the turn: mean rotation axis of R_i R_ref^T, signed by the angle.
    axis = np.zeros(3)
    for i, R in enumerate(rotations):
        if i == ref:
            continue
        rel = R @ rotations[ref].T
        angle = math.acos(max(-1.0, min(1.0, (np.trace(rel) - 1.0) / 2.0)))
        w = np.array([rel[2, 1] - rel[1, 2], rel[0, 2] - rel[2, 0], rel[1, 0] - rel[0, 1]])
        w = w / np.linalg.norm(w) * angle
        axis += np.sign(angles[i] - angles[ref]) * w
    axis /= np.linalg.norm(axis)

    def turn(theta):
        kx = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        return np.eye(3) + math.sin(theta) * kx + (1 - math.cos(theta)) * kx @ kx

    # c_i = p + Rot(axis, theta_i - theta_ref) d: the tag centre sits at an
    # offset d from a point p of the stand's axis. Linear in (p, d).
    A = np.zeros((3 * len(rows), 6))
    for i, th in enumerate(angles):
        A[3 * i:3 * i + 3, :3] = np.eye(3)
        A[3 * i:3 * i + 3, 3:] = turn(th - angles[ref])
    x, *_ = np.linalg.lstsq(A, centres.reshape(-1), rcond=None)
    residuals = (centres.reshape(-1) - A @ x).reshape(-1, 3)
    # Along the line of sight (camera z) and across it.
    dist = np.linalg.norm(centres, axis=1).mean()
    sight = centres.mean(axis=0) / np.linalg.norm(centres.mean(axis=0))
    along = residuals @ sight
    rms_along = math.sqrt(np.mean(along**2))
    rms_3d = math.sqrt(np.mean(np.sum(residuals**2, axis=1)))
    # The model's prediction for a tag of the same apparent size: the
    # rendered C920 (f 906 px, 0.16 m tags) at the range where its tag looks
    # as large as the real one, the error scaled by the range ratio (a
    # relative depth error depends on the apparent size only).
    f_real = float(rows[0]["fx"])
    size_real = float(rows[0]["tag_size"])
    size_px = f_real * size_real / dist
    r_eq = 906.0 * 0.16 / size_px
    mean_incidence = np.mean([float(r["incidence_deg"]) for r in rows])
    predicted = model(params, r_eq, math.radians(mean_incidence)) * dist / r_eq
    return {
        "images": len(rows),
        "distance": dist,
        "offset_from_axis": float(np.linalg.norm(x[3:] - x[3:].dot(axis) * axis)),
        "rms_along": rms_along,
        "rms_3d": rms_3d,
        "size_px": size_px,
        "r_eq": r_eq,
        "mean_incidence": mean_incidence,
        "predicted": predicted,
    }


def print_pivots(groups, params):
    """Markdown tables, range down, incidence across."""
    ranges = sorted({g["range_set"] for g in groups})
    incidences = sorted({g["incidence_set"] for g in groups})
    cell = {(g["range_set"], g["incidence_set"]): g for g in groups}
    header = "| camera range (m) | " + " | ".join("%.0f deg" % i for i in incidences) + " |"
    rule = "|---:|" + "---:|" * len(incidences)
    tables = [
        ("RMS error along the line of sight, mm (model in brackets)",
         lambda g: "%.1f (%.1f)" % (g["rms_along"] * 1e3,
                                    model(params, g["range"], math.radians(g["incidence"])) * 1e3)),
        ("mean error along the line of sight (bias), mm", lambda g: "%+.1f" % (g["mean_along"] * 1e3)),
        ("RMS error across the line of sight, mm", lambda g: "%.2f" % (g["rms_across"] * 1e3)),
        ("RMS error of the normal yaw (single-tag solver input), deg", lambda g: "%.2f" % g["rms_yaw"]),
        ("tag views detected", None),
    ]
    for title, fmt in tables:
        print("%s:\n" % title)
        print(header)
        print(rule)
        for r in ranges:
            row = []
            for i in incidences:
                g = cell.get((r, i))
                if g is None:
                    row.append("")
                elif fmt is None:
                    row.append("%d/%d" % (g["detected"], g["views"]))
                else:
                    row.append(fmt(g) if "rms_along" in g else "-")
            print("| %.1f | %s |" % (r, " | ".join(row)))
        print()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("samples")
    ap.add_argument("--rotation-series")
    ap.add_argument("--markdown", action="store_true", help="print the groups as Markdown tables")
    args = ap.parse_args()
    groups = groups_of(read_samples(args.samples))
    params, ratio = fit(groups)
    a, b, c, k = params
    if args.markdown:
        print_pivots(groups, params)
    else:
        print("range_set incidence_set range incidence detected rms_along mean_along rms_across model rms_yaw")
        for g in groups:
            m = model(params, g["range"], math.radians(g["incidence"])) * 1e3
            head = "%.1f %.0f %.2f %.1f %d/%d" % (g["range_set"], g["incidence_set"], g["range"], g["incidence"],
                                                  g["detected"], g["views"])
            if "rms_along" not in g:
                print(head + " - - - %.2f -" % m)
                continue
            print(head + " %.2f %+.2f %.2f %.2f %.2f" % (g["rms_along"] * 1e3, g["mean_along"] * 1e3,
                                                         g["rms_across"] * 1e3, m, g["rms_yaw"]))
    print()
    print("fit: sigma(r, theta) = (%.6f + %.6f r + %.6f r^2) * (1 %+.3f (1 - cos(theta))) m" % (a, b, c, k))
    print("measured / model over the groups: min %.2f, median %.2f, max %.2f" %
          (ratio.min(), np.median(ratio), ratio.max()))
    detected = sum(g["detected"] for g in groups)
    views = sum(g["views"] for g in groups)
    print("tag views detected: %d of %d" % (detected, views))
    if args.rotation_series:
        chk = rotation_series_check(args.rotation_series, params)
        print()
        print("rotation series (real): %d images, tag %.3f m from the camera (%.0f px wide), centre %.1f mm off the "
              "stand's axis" % (chk["images"], chk["distance"], chk["size_px"], chk["offset_from_axis"] * 1e3))
        print("  centre scatter around its circle: %.2f mm along the line of sight, %.2f mm 3D RMS" %
              (chk["rms_along"] * 1e3, chk["rms_3d"] * 1e3))
        print("  model for the same apparent size (C920 at %.2f m, mean incidence %.0f deg), scaled to %.3f m: "
              "%.2f mm" % (chk["r_eq"], chk["mean_incidence"], chk["distance"], chk["predicted"] * 1e3))
        ratio_real = chk["rms_along"] / chk["predicted"]
        print("  real / rendered: %.2f" % ratio_real)
        print("defaults for real cameras (the rendered fit times real / rendered): position_sigma_base %.6f, "
              "position_sigma_per_m %.6f, position_sigma_per_m2 %.6f, position_sigma_incidence_gain %.3f" %
              (a * ratio_real, b * ratio_real, c * ratio_real, k))
    return 0


if __name__ == "__main__":
    sys.exit(main())
