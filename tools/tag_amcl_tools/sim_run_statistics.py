"""Statistics of tag_amcl_sim_run's per-scan CSVs (columns: the program's header)."""

import math

import numpy as np

from tag_amcl_tools.sim_run import load_run

NUMERIC = ("t", "truth_x", "truth_y", "truth_yaw", "has_estimate", "x", "y", "yaw", "particles",
           "sigma_x", "sigma_y", "sigma_yaw", "updated", "scan_fit", "kidnap_declared", "fell_back")
SUCCESS_XY = 0.2                 # m
SUCCESS_YAW = math.radians(5.0)  # rad


def wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


class RunData:
    """One run's columns as numpy arrays (state, seed, reason as lists of str).

    Read with tag_amcl_tools.sim_run.load_run, the one parser of the program's
    CSV (raises InputFileError, a ValueError, naming the file and line)."""

    def __init__(self, path):
        rows = load_run(path)
        self.path = path
        for key in NUMERIC:
            setattr(self, key, np.array([float(r[key]) for r in rows]))
        self.state = [r["state"] for r in rows]
        self.seed = [r["seed"] for r in rows]
        self.reason = [r["reason"] for r in rows]
        self.err_xy = np.array([r["pos_err"] for r in rows])
        self.err_yaw = np.array([r["yaw_err"] for r in rows])

    def __len__(self):
        return len(self.t)

    def index_at(self, t):
        """The last row at or before t (the first row if none)."""
        return max(0, int(np.searchsorted(self.t, t + 1e-6, side="right")) - 1)


def first(indices):
    return int(indices[0]) if len(indices) else None


# --- path points (Fig. 14, 15, 17) -----------------------------------------------------

def path_point_rows(run, points):
    """One dict per path point, taken at the end of its hold."""
    out = []
    for name, t0, t1, pose in points:
        i = run.index_at(t1)
        out.append({"point": name, "t": run.t[i], "truth_x": pose[0], "truth_y": pose[1],
                    "state": run.state[i], "particles": int(run.particles[i]),
                    "var_x": run.sigma_x[i] ** 2, "var_y": run.sigma_y[i] ** 2,
                    "err_xy": run.err_xy[i], "err_yaw_deg": math.degrees(run.err_yaw[i])})
    return out


def time_to_tracking(run):
    i = first(np.flatnonzero(np.array(run.state) == "TRACKING"))
    return None if i is None else float(run.t[i])


# --- final pose over seeds (trap) -----------------------------------------------------

def final_outcome(run, twin_center=(0.0, 0.0)):
    """Final error, success (within 0.2 m / 5 deg), and whether the estimate is
    the truth's twin under a 180 deg turn about twin_center (the trap's symmetry)."""
    i = len(run) - 1
    cx, cy = twin_center
    tx, ty, tyaw = 2 * cx - run.truth_x[i], 2 * cy - run.truth_y[i], run.truth_yaw[i] + math.pi
    ok = run.has_estimate[i] > 0
    err_xy, err_yaw = float(run.err_xy[i]), float(run.err_yaw[i])
    twin_xy = math.hypot(run.x[i] - tx, run.y[i] - ty) if ok else float("nan")
    twin_yaw = abs(float(wrap(run.yaw[i] - tyaw))) if ok else float("nan")
    success = bool(ok and err_xy <= SUCCESS_XY and err_yaw <= SUCCESS_YAW)
    twin = bool(ok and not success and twin_xy <= SUCCESS_XY and twin_yaw <= SUCCESS_YAW)
    return {"success": success, "twin": twin, "final_state": run.state[i], "err_xy": err_xy,
            "err_yaw_deg": math.degrees(err_yaw), "time_to_tracking": time_to_tracking(run),
            "max_particles": int(np.max(run.particles))}


# --- kidnaps ----------------------------------------------------------------------------

def kidnap_events(run, kidnap_times, fit_persistence=3):
    """Per kidnap: detection delay, reason, re-seed and recovery times, error at the
    end of its segment (just before the next kidnap or the end), and the lowest
    kidnap_min_scan_fit that would have detected it from the scan fit alone
    (the max fit over the first window of `fit_persistence` updates after the kidnap
    before the detection)."""
    out = []
    states = np.array(run.state)
    seeds = np.array(run.seed)
    for k, tk in enumerate(kidnap_times):
        t_end = kidnap_times[k + 1] if k + 1 < len(kidnap_times) else run.t[-1] + 1.0
        window = (run.t >= tk) & (run.t < t_end)
        det = first(np.flatnonzero(window & ((states == "KIDNAPPED") | (run.kidnap_declared > 0))))
        e = {"kidnap": k + 1, "t_kidnap": tk, "detected": det is not None}
        end = max(0, int(np.flatnonzero(window)[-1])) if window.any() else len(run) - 1
        if det is not None:
            e["detect_delay"] = float(run.t[det] - tk)
            e["reason"] = run.reason[det]
            after = window & (run.t >= run.t[det])
            # The next dual-tag sighting: the first seed after the one that
            # may have declared KIDNAPPED (seeds apply with the next scan).
            seed = first(np.flatnonzero(after & (run.t > run.t[det]) & (seeds != "")))
            track = first(np.flatnonzero(after & (states == "TRACKING")))
            e["fell_back"] = bool(np.any(run.fell_back[after] > 0))
            e["first_seed_delay"] = None if seed is None else float(run.t[seed] - run.t[det])
            e["recovered"] = track is not None
            e["track_after_seed"] = (None if track is None or seed is None
                                     else float(run.t[track] - run.t[seed]))
            e["recovery_delay"] = None if track is None else float(run.t[track] - tk)
            fit_end = run.t[det]
        else:
            e.update(detect_delay=None, reason="", fell_back=False, first_seed_delay=None, recovered=False,
                     track_after_seed=None, recovery_delay=None)
            fit_end = t_end
        fits = run.scan_fit[window & (run.updated > 0) & (run.t < fit_end)]
        e["fit_detect_threshold"] = (float(np.min([fits[i:i + fit_persistence].max()
                                                   for i in range(len(fits) - fit_persistence + 1)]))
                                     if len(fits) >= fit_persistence else None)
        e["end_state"] = run.state[end]
        e["end_err_xy"] = float(run.err_xy[end])
        e["end_err_yaw_deg"] = math.degrees(float(run.err_yaw[end]))
        out.append(e)
    return out


# --- false alarms -------------------------------------------------------------------------

def window_extreme(values, k, inner, outer):
    """outer over the windows of k consecutive values of inner over the window."""
    if len(values) < k:
        return None
    return float(outer([inner(values[i:i + k]) for i in range(len(values) - k + 1)]))


def nominal_stats(run, persistence=3):
    """False alarms of a run without kidnaps and the margins of the monitor's tests:
    worst_fit = the highest kidnap_min_scan_fit that still raises no alarm would be
    just below it (min over K-update windows of the window's max fit); worst_sigma =
    the lowest kidnapped_sigma_xy that raises none is just above it."""
    states = np.array(run.state)
    tracking = states == "TRACKING"
    upd = tracking & (run.updated > 0)
    fits = run.scan_fit[upd]
    sig = np.maximum(run.sigma_x, run.sigma_y)[upd]
    streak = best = 0
    for s in run.seed:
        if s == "inconsistent":
            streak += 1
            best = max(best, streak)
        elif s:
            streak = 0
    alarms = [i for i in range(len(run)) if run.kidnap_declared[i] > 0]
    dt = np.diff(run.t, append=run.t[-1])
    return {"duration": float(run.t[-1] - run.t[0]), "tracking_time": float(np.sum(dt[tracking])),
            "false_alarms": len(alarms),
            "alarm_reasons": "; ".join("t=%.2f: %s" % (run.t[i], run.reason[i]) for i in alarms),
            "fell_back": int(np.sum(run.fell_back > 0)),
            "min_fit": float(fits.min()) if len(fits) else None,
            "worst_fit": window_extreme(fits, persistence, np.max, np.min),
            "max_sigma": float(sig.max()) if len(sig) else None,
            "worst_sigma": window_extreme(sig, persistence, np.min, np.max),
            "inconsistent_seeds": int(sum(1 for s in run.seed if s == "inconsistent")),
            "max_inconsistent_streak": best,
            "final_err_xy": float(run.err_xy[-1])}
