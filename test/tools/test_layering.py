"""The libraries' layering (docs/architecture.md), read from the #include lines.

Each folder may include only from the folders its library depends on: the
localization library (common, map, filter) nothing else; perception
(camera, tags, features) nothing of the simulator or ROS; the simulator
(sim, experiments) nothing of ROS; the filter node's ROS shell only the
localization library and itself; the node mains (src/nodes) only ROS shells,
and no library the programs' folders (src/nodes, src/apps).
"""
import os
import re
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
INCLUDE = re.compile(r'^\s*#\s*include\s+"tag_amcl/([a-z_]+)/([A-Za-z0-9_]+)\.h"', re.M)
LOCALIZATION = {"common", "map", "filter"}
PERCEPTION = LOCALIZATION | {"camera", "tags", "features"}
SIM = PERCEPTION | {"sim", "experiments"}
# What tag_amcl_localizer_ros holds (CMakeLists.txt, LOCALIZER_ROS_NAMES) and may include.
LOCALIZER_ROS = {"localizer_node", "localizer_node_params", "config_values", "map_to_odom_stamps",
                 "measurement_plugin_list", "message_checks", "msg_conversion", "param_reader", "pose_saver",
                 "scan_fit_cloud", "scan_queue"}
LOCALIZER_ROS_HEADERS = LOCALIZER_ROS | {"measurement_model", "node_constants", "reason_throttle"}


def includes(path):
    return INCLUDE.findall(path.read_text(errors="replace"))


def files(folder):
    for base in (REPO / "include" / "tag_amcl" / folder, REPO / "src" / folder):
        yield from sorted(base.glob("*.h"))
        yield from sorted(base.glob("*.cpp"))


def violations(folders, allowed):
    found = []
    for folder in folders:
        for path in files(folder):
            found += ["%s includes tag_amcl/%s/%s.h" % (path.relative_to(REPO), f, n)
                      for f, n in includes(path) if f not in allowed]
    return found


def test_the_localization_library_includes_nothing_else():
    assert violations(LOCALIZATION, LOCALIZATION) == []


def test_perception_includes_no_simulator_and_no_ros():
    assert violations(PERCEPTION - LOCALIZATION, PERCEPTION) == []


# Within the localization library: each folder and what it may include (docs/architecture.md).
FOLDER_USES = {"common": set(), "camera": {"common"}, "map": {"common"}, "filter": {"common", "map"},
               "tags": {"common", "camera"}, "features": {"common", "camera", "map", "filter"}}


def test_the_localization_folders_are_layered():
    found = []
    for folder, uses in FOLDER_USES.items():
        found += violations({folder}, uses | {folder})
    assert found == []


def test_the_simulator_includes_no_ros():
    assert violations({"sim", "experiments"}, SIM) == []


def test_the_filter_nodes_ros_shell_includes_only_itself_and_the_localization():
    paths = [REPO / "src" / "nodes" / "tag_amcl_node_main.cpp"]
    for name in sorted(LOCALIZER_ROS):
        paths += [REPO / "src" / "ros" / (name + ".cpp"), REPO / "include" / "tag_amcl" / "ros" / (name + ".h")]
    found = []
    for path in paths:
        if path.exists():
            found += ["%s includes tag_amcl/%s/%s.h" % (path.relative_to(REPO), f, n) for f, n in includes(path)
                      if not (f in LOCALIZATION or (f == "ros" and n in LOCALIZER_ROS_HEADERS))]
    assert found == []


# The programs (CMakeLists.txt builds every src/{nodes,apps}/*_main.cpp): a
# node's main is a few lines over its ROS shell and includes only ROS
# shells; the experiment and tool programs (src/apps) may use everything.
PROGRAM_FOLDERS = ("nodes", "apps")


def test_the_program_folders_hold_only_mains():
    found = []
    for folder in PROGRAM_FOLDERS:
        found += [str(path.relative_to(REPO)) for path in sorted((REPO / "src" / folder).iterdir())
                  if not path.name.endswith("_main.cpp")]
        if (REPO / "include" / "tag_amcl" / folder).exists():
            found.append("include/tag_amcl/%s" % folder)
    assert found == []


def test_the_node_mains_include_only_ros_shells():
    found = []
    for path in sorted((REPO / "src" / "nodes").glob("*_main.cpp")):
        found += ["%s includes tag_amcl/%s/%s.h" % (path.relative_to(REPO), f, n)
                  for f, n in includes(path) if f != "ros"]
    assert found == []


def test_no_library_includes_a_program_folder():
    folders = {path.name for path in (REPO / "src").iterdir() if path.is_dir()} - set(PROGRAM_FOLDERS)
    assert violations(folders, folders) == []


def test_the_shell_list_matches_cmake():
    cmake = (REPO / "CMakeLists.txt").read_text()
    listed = re.search(r"set\(LOCALIZER_ROS_NAMES([^)]*)\)", cmake).group(1).split()
    assert set(listed) == LOCALIZER_ROS


def test_the_built_filter_node_loads_no_opencv_and_no_simulator():
    workspace = Path(os.environ.get("TAG_AMCL_WS", REPO / "build" / ".ws"))
    node = workspace / "devel" / "lib" / "tag_amcl" / "tag_amcl_node"
    if not node.exists():
        pytest.skip("tag_amcl_node is not built (scripts/build.sh)")
    libraries = subprocess.run(["ldd", str(node)], capture_output=True, text=True, check=True).stdout
    loaded = [line.split()[0] for line in libraries.splitlines() if line.strip()]
    unwanted = [name for name in loaded
                if name.startswith(("libopencv", "libgdal", "libtag_amcl_sim", "libtag_amcl_perception", "librosbag"))]
    assert unwanted == [], "tag_amcl_node loads %s" % unwanted
