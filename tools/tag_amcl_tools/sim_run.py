"""Reading and scoring the CSV of tag_amcl_sim_run (one row per scan).

Columns: t, truth_x, truth_y, truth_yaw, has_estimate, x, y, yaw, state,
particles, sigma_x, sigma_y, sigma_yaw, updated, seed, scan_fit, scan_conflict,
scan_support, kidnap_declared, fell_back, recovered, kidnap_cleared, expanded, reason,
then with --landmarks lines, points, heading_hint, heading_offset
(src/apps/tag_amcl_sim_run_main.cpp). The one reader of it: every tool loads
runs through load_run.
"""

import csv
import math

from tag_amcl_tools import InputFileError

COLUMNS = ("t", "truth_x", "truth_y", "truth_yaw", "has_estimate", "x", "y", "yaw", "state",
           "particles", "sigma_x", "sigma_y", "sigma_yaw", "updated", "seed", "scan_fit",
           "kidnap_declared", "fell_back", "reason")
FLOATS = ("t", "truth_x", "truth_y", "truth_yaw", "x", "y", "yaw", "sigma_x", "sigma_y",
          "sigma_yaw", "scan_fit")
INTS = ("has_estimate", "particles", "updated", "kidnap_declared", "fell_back")
# Columns since issue 12 (scan consistency, recovery); typed when present, so
# CSVs written before them still load.
OPTIONAL_FLOATS = ("scan_conflict", "scan_support")
OPTIONAL_INTS = ("recovered", "kidnap_cleared", "expanded")
# Columns of runs with the landmark plugin (--landmarks).
LANDMARK_FLOATS = ("heading_offset",)
LANDMARK_INTS = ("lines", "points", "heading_hint")
# A truth step longer than this between two scans is a teleport (the robot
# drives at most ~1 m/s, scans come at 12.5 Hz).
TELEPORT_STEP = 0.5  # m


def wrap_angle(a):
    return math.atan2(math.sin(a), math.cos(a))


def load_run(path):
    """List of dicts with typed values, plus pos_err (m) and yaw_err (rad, absolute)."""
    try:
        with open(path, newline="") as handle:
            reader = csv.DictReader(handle)
            missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
            if missing:
                raise InputFileError(f"{path}: missing column(s) {', '.join(missing)}")
            rows = []
            for line, raw in enumerate(reader, start=2):
                try:
                    row = dict(raw)
                    for key in FLOATS:
                        row[key] = float(raw[key])
                    for key in INTS:
                        row[key] = int(raw[key])
                    for key in OPTIONAL_FLOATS + LANDMARK_FLOATS:
                        if raw.get(key) not in (None, ""):
                            row[key] = float(raw[key])
                    for key in OPTIONAL_INTS + LANDMARK_INTS:
                        if raw.get(key) not in (None, ""):
                            row[key] = int(raw[key])
                except (TypeError, ValueError) as error:
                    raise InputFileError(f"{path}:{line}: not a number ({error})") from error
                if row["has_estimate"]:
                    row["pos_err"] = math.hypot(row["x"] - row["truth_x"], row["y"] - row["truth_y"])
                    row["yaw_err"] = abs(wrap_angle(row["yaw"] - row["truth_yaw"]))
                else:
                    row["pos_err"] = row["yaw_err"] = float("nan")
                rows.append(row)
    except OSError as error:
        raise InputFileError(f"{path}: cannot read ({error.strerror})") from error
    if not rows:
        raise InputFileError(f"{path}: no rows")
    return rows


def teleport_times(rows):
    """Scan times at which the truth jumped (kidnaps)."""
    return [b["t"] for a, b in zip(rows, rows[1:])
            if math.hypot(b["truth_x"] - a["truth_x"], b["truth_y"] - a["truth_y"]) > TELEPORT_STEP]


def first(rows, predicate, after=-math.inf):
    for row in rows:
        if row["t"] >= after and predicate(row):
            return row
    return None


def percentile(values, q):
    """Linear-interpolated percentile (q in [0, 100]) of the values that are not NaN."""
    values = sorted(v for v in values if not math.isnan(v))
    if not values:
        return float("nan")
    k = (len(values) - 1) * q / 100.0
    lo, hi = math.floor(k), math.ceil(k)
    return values[lo] + (values[hi] - values[lo]) * (k - lo)


def kidnap_timings(rows, accuracy=(0.05, math.radians(1.0))):
    """Per teleport: detection delay (to KIDNAPPED or a re-seed), recovery and final error."""
    out = []
    kidnaps = teleport_times(rows)
    for k, t_kidnap in enumerate(kidnaps):
        end = kidnaps[k + 1] if k + 1 < len(kidnaps) else math.inf
        window = [r for r in rows if t_kidnap <= r["t"] < end]
        detected = first(window, lambda r: r["state"] in ("KIDNAPPED", "GLOBAL") or r["kidnap_declared"])
        tracking = first(window, lambda r: r["state"] == "TRACKING",
                         after=detected["t"] if detected else math.inf)
        accurate = first(window, lambda r: r["state"] == "TRACKING" and r["pos_err"] <= accuracy[0]
                         and r["yaw_err"] <= accuracy[1], after=t_kidnap)
        out.append({
            "t": t_kidnap,
            "detected_after": detected["t"] - t_kidnap if detected else float("nan"),
            "detected_as": detected["state"] if detected else "",
            "tracking_after_detection": tracking["t"] - detected["t"] if (tracking and detected) else float("nan"),
            "accurate_after": accurate["t"] - t_kidnap if accurate else float("nan"),
            "final_pos_err": window[-1]["pos_err"] if window else float("nan"),
            "final_yaw_err": window[-1]["yaw_err"] if window else float("nan"),
        })
    return out


def state_changes(rows):
    """(t, state, reason) at every change of state."""
    out, previous = [], None
    for row in rows:
        if row["state"] != previous:
            out.append((row["t"], row["state"], row["reason"]))
            previous = row["state"]
    return out
