"""Where the built programs are: the devel space of the catkin workspace
$TAG_AMCL_WS, else of the repository's build/.ws (where scripts/build.sh
builds). The one place that knows the layout, so a workspace elsewhere needs
only the variable."""

import os

from tag_amcl_tools.paths import ROOT

SIM_RUN = "tag_amcl_sim_run"
OFFLINE = "tag_amcl_offline"
TAG_ACCURACY = "tag_amcl_tag_accuracy"
DEFAULT_WORKSPACE = os.path.join(ROOT, "build", ".ws")


def workspace():
    """$TAG_AMCL_WS, else the repository's build/.ws."""
    return os.environ.get("TAG_AMCL_WS", DEFAULT_WORKSPACE)


def devel_lib(workspace_dir):
    """The folder of the package's programs in a workspace's devel space."""
    return os.path.join(workspace_dir, "devel", "lib", "tag_amcl")


def program_path(name):
    """Where program `name` of the workspace is, built or not (the caller says how to build it)."""
    return os.path.join(devel_lib(workspace()), name)


def find_program(name=SIM_RUN, bin_dir=None):
    """The first executable `name` in bin_dir, $TAG_AMCL_WS's devel space or
    build/.ws's; SystemExit naming where it looked otherwise."""
    candidates = []
    if bin_dir:
        candidates.append(bin_dir)
    if os.environ.get("TAG_AMCL_WS"):
        candidates.append(devel_lib(os.environ["TAG_AMCL_WS"]))
    candidates.append(devel_lib(DEFAULT_WORKSPACE))
    for directory in candidates:
        path = os.path.join(directory, name)
        if os.access(path, os.X_OK):
            return path
    raise SystemExit("%s not found in %s: build it (scripts/build.sh %s) or pass --bin-dir"
                     % (name, ", ".join(candidates), name))
