"""Relative-pose error of Kümmerle et al. 2009, "On measuring the accuracy of
SLAM algorithms", Autonomous Robots 27(4).

A trajectory is scored by the displacements it implies between pairs of poses
(the relations), not by absolute poses, so the error does not depend on the
map frame and each relation counts local accuracy only.
"""

import math
from dataclasses import dataclass

import numpy as np

from tag_amcl_tools import InputFileError

DEFAULT_MAX_DT = 0.0005
"""Relations name scan stamps exactly; Intel's scans come in bursts < 1 ms
apart, so a looser match would pair a relation with a neighbouring scan."""

RELATION_FIELDS = 8  # t1 t2 dx dy dz roll pitch yaw


def load_relations(path):
    """Read a benchmark `.relations` file into an (M, 5) array [t1, t2, dx, dy, dyaw].

    dz, roll and pitch are dropped: the benchmark is planar.
    """
    relations = []
    try:
        with open(path) as relations_file:
            for line_number, line in enumerate(relations_file, start=1):
                fields = line.split()
                if not fields:
                    continue
                if len(fields) != RELATION_FIELDS:
                    raise InputFileError(
                        f"{path}:{line_number}: expected {RELATION_FIELDS} fields "
                        f"'t1 t2 dx dy dz roll pitch yaw', got {len(fields)}")
                try:
                    t1, t2, dx, dy, _, _, _, dyaw = (float(field) for field in fields)
                except ValueError as error:
                    raise InputFileError(f"{path}:{line_number}: non-numeric field") from error
                if not all(math.isfinite(value) for value in (t1, t2, dx, dy, dyaw)):
                    raise InputFileError(f"{path}:{line_number}: non-finite value")
                relations.append((t1, t2, dx, dy, dyaw))
    except OSError as error:
        raise InputFileError(f"{path}: cannot read ({error.strerror})") from error
    if not relations:
        raise InputFileError(f"{path}: no relations")
    return np.array(relations)


@dataclass
class RelationsScore:
    """Per-relation errors of the scored relations plus how many were scored."""

    n_total: int
    max_dt: float
    trans_errors: np.ndarray  # m
    rot_errors: np.ndarray  # rad, absolute

    @property
    def n_scored(self):
        return len(self.trans_errors)

    def as_dict(self):
        """Summary in the units people report (m, deg); std is the population std."""
        if self.n_scored == 0:
            raise ValueError("no relation was scored: nothing to summarise")
        rot_deg = np.degrees(self.rot_errors)
        return {
            "n_scored": self.n_scored,
            "n_total": self.n_total,
            "max_dt": self.max_dt,
            "trans_mean": float(np.mean(self.trans_errors)),
            "trans_std": float(np.std(self.trans_errors)),
            "trans_max": float(np.max(self.trans_errors)),
            "rot_mean_deg": float(np.mean(rot_deg)),
            "rot_std_deg": float(np.std(rot_deg)),
            "rot_max_deg": float(np.max(rot_deg)),
        }


def wrap_angle(angles):
    """Map angles to [-pi, pi] so a yaw error of 359 deg counts as 1 deg."""
    return np.arctan2(np.sin(angles), np.cos(angles))


def nearest_indices(sorted_stamps, query_stamps):
    """Index of the nearest stamp for each query, by binary search."""
    if len(sorted_stamps) == 1:
        return np.zeros(len(query_stamps), dtype=int)
    upper = np.clip(np.searchsorted(sorted_stamps, query_stamps), 1, len(sorted_stamps) - 1)
    lower = upper - 1
    lower_is_nearer = (query_stamps - sorted_stamps[lower]) <= (sorted_stamps[upper] - query_stamps)
    return np.where(lower_is_nearer, lower, upper)


def score(traj_stamps, xs, ys, yaws, relations, max_dt=DEFAULT_MAX_DT):
    """Score a trajectory against relations rows [t1, t2, dx, dy, dyaw].

    A relation is skipped when no pose lies within max_dt of t1 or of t2.
    For the others, the estimated displacement inv(pose_t1) * pose_t2 is
    compared with the true one through the error transform
    inv(rel_true) * rel_est: translational error = norm of its translation,
    rotational error = |its wrapped yaw|.
    """
    stamps = np.asarray(traj_stamps, dtype=float)
    order = np.argsort(stamps, kind="stable")
    stamps = stamps[order]
    xs, ys, yaws = (np.asarray(values, dtype=float)[order] for values in (xs, ys, yaws))
    relations = np.asarray(relations, dtype=float).reshape(-1, 5)
    t1, t2, true_dx, true_dy, true_dyaw = relations.T
    n_total = len(relations)
    if len(stamps) == 0 or n_total == 0:
        return RelationsScore(n_total, max_dt, np.empty(0), np.empty(0))

    i1, i2 = nearest_indices(stamps, t1), nearest_indices(stamps, t2)
    matched = (np.abs(stamps[i1] - t1) <= max_dt) & (np.abs(stamps[i2] - t2) <= max_dt)
    i1, i2 = i1[matched], i2[matched]

    # Estimated displacement, expressed in the frame of the pose at t1.
    cos1, sin1 = np.cos(yaws[i1]), np.sin(yaws[i1])
    world_dx, world_dy = xs[i2] - xs[i1], ys[i2] - ys[i1]
    est_dx = cos1 * world_dx + sin1 * world_dy
    est_dy = -sin1 * world_dx + cos1 * world_dy
    est_dyaw = yaws[i2] - yaws[i1]

    # Rotating by -true_dyaw (the inverse in the error transform) keeps the norm.
    trans_errors = np.hypot(est_dx - true_dx[matched], est_dy - true_dy[matched])
    rot_errors = np.abs(wrap_angle(est_dyaw - true_dyaw[matched]))
    return RelationsScore(n_total, max_dt, trans_errors, rot_errors)
