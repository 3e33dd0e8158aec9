"""A benchmark case: a folder with case.yaml naming its bag, relations, map and
start pose (../shared/data/README.md)."""

import os

import yaml

from tag_amcl_tools import InputFileError

REQUIRED_KEYS = ("name", "bag", "relations", "map", "initial_pose")


def load_case(case_dir):
    """case.yaml as a dict, plus "dir": case_dir (its file names are relative to it)."""
    path = os.path.join(case_dir, "case.yaml")
    try:
        with open(path) as case_file:
            case = yaml.safe_load(case_file)
    except OSError as error:
        raise InputFileError(f"{path}: cannot read ({error.strerror})") from error
    for key in REQUIRED_KEYS:
        if key not in case:
            raise InputFileError(f"{path}: missing key '{key}'")
    case["dir"] = case_dir
    return case
