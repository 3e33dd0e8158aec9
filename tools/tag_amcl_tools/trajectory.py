"""Loading of trajectory CSVs shared by the scoring and plotting tools."""

import csv
import math
from typing import NamedTuple

import numpy as np

from tag_amcl_tools import InputFileError

REQUIRED_COLUMNS = ("stamp", "x", "y", "yaw")


class Trajectory(NamedTuple):
    """Planar poses sorted by stamp, as parallel arrays (what the metric needs)."""

    stamps: np.ndarray
    xs: np.ndarray
    ys: np.ndarray
    yaws: np.ndarray


def load_trajectory(path):
    """Read `stamp,x,y,yaw[,...]` by header name, so extra columns in any order are fine.

    Rows are sorted by stamp because the scorer binary-searches the stamps.
    """
    try:
        with open(path, newline="") as csv_file:
            reader = csv.reader(csv_file)
            header = [name.strip() for name in next(reader, [])]
            missing = [name for name in REQUIRED_COLUMNS if name not in header]
            if missing:
                raise InputFileError(
                    f"{path}: header lacks column(s) {', '.join(missing)} "
                    f"(need {','.join(REQUIRED_COLUMNS)})")
            column_index = [header.index(name) for name in REQUIRED_COLUMNS]
            rows = []
            for line_number, fields in enumerate(reader, start=2):
                if not fields:
                    continue
                rows.append(_parse_row(path, line_number, fields, column_index))
    except OSError as error:
        raise InputFileError(f"{path}: cannot read ({error.strerror})") from error
    if not rows:
        raise InputFileError(f"{path}: no poses after the header")
    poses = np.array(rows)
    poses = poses[np.argsort(poses[:, 0], kind="stable")]
    return Trajectory(*poses.T)


def _parse_row(path, line_number, fields, column_index):
    try:
        values = [float(fields[i]) for i in column_index]
    except (IndexError, ValueError) as error:
        raise InputFileError(
            f"{path}:{line_number}: expected numbers in columns "
            f"{','.join(REQUIRED_COLUMNS)}") from error
    if not all(math.isfinite(value) for value in values):
        raise InputFileError(f"{path}:{line_number}: non-finite value")
    return values
