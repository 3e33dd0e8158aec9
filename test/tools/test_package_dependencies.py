"""package.xml against what `rosdep install --from-paths src --ignore-src -y`
resolves on a Noetic robot (Ubuntu 20.04 focal), and against what the
package really uses.

Every dependency key must be a rosdep key with an `ubuntu: focal` rule
(../shared/data/rosdep/base.yaml, python.yaml) or a package released into
Noetic (noetic-distribution.yaml); otherwise rosdep stops on the robot. And
every catkin component, pkg-config module, launch-file package and Python
import of the rostests must be declared, or a robot that installed only what
package.xml lists cannot build or test the package."""

import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import yaml

REPO_ROOT = Path(__file__).resolve().parents[2]
ROSDEP_DATA = REPO_ROOT.parent / "shared" / "data" / "rosdep"
PACKAGE_XML = REPO_ROOT / "package.xml"

# What a CMake module, pkg-config module or Python import is called as a rosdep key.
CMAKE_PACKAGE_KEYS = {"Eigen3": "eigen", "OpenCV": "libopencv-dev", "PNG": "libpng-dev"}
PKG_CONFIG_KEYS = {"yaml-cpp": "yaml-cpp", "apriltag": "apriltag"}
PYTHON_IMPORT_KEYS = {
    "numpy": "python3-numpy", "yaml": "python3-yaml", "PIL": "python3-pil", "rospy": "rospy",
    "rostest": "rostest", "rosbag": "rosbag", "rospkg": "python3-rospkg", "rosgraph": "rosgraph",
    "rosnode": "rosnode", "tf2_ros": "tf2_ros", "tf2_msgs": "tf2_msgs", "std_msgs": "std_msgs",
    "geometry_msgs": "geometry_msgs", "nav_msgs": "nav_msgs", "sensor_msgs": "sensor_msgs",
    "diagnostic_msgs": "diagnostic_msgs", "rosgraph_msgs": "rosgraph_msgs",
}


def load_yaml(name):
    path = ROSDEP_DATA / name
    if not path.exists():
        pytest.skip(f"{path} is missing: the rosdep key lists come with ../shared/data (see its README)")
    with open(path) as f:
        return yaml.safe_load(f)


@pytest.fixture(scope="module")
def rosdep_rules():
    rules = {}
    for name in ("base.yaml", "python.yaml"):
        rules.update(load_yaml(name))
    return rules


@pytest.fixture(scope="module")
def noetic_packages():
    distribution = load_yaml("noetic-distribution.yaml")
    packages = set()
    for repo_name, repo in distribution["repositories"].items():
        release = repo.get("release")
        if release:
            packages.update(release.get("packages", [repo_name]))
    return packages


def declared_keys():
    """(tag, key) for every dependency element of package.xml."""
    root = ET.parse(PACKAGE_XML).getroot()
    return [(e.tag, e.text.strip()) for e in root if e.tag.endswith("depend")]


def focal_rule(rule):
    """The packages a rosdep rule installs on Ubuntu focal, or None."""
    ubuntu = rule.get("ubuntu") if isinstance(rule, dict) else None
    if isinstance(ubuntu, dict):
        ubuntu = ubuntu.get("focal", ubuntu.get("*"))
    return ubuntu


def test_every_key_resolves_on_noetic(rosdep_rules, noetic_packages):
    unresolved = []
    for tag, key in declared_keys():
        if key in noetic_packages:
            continue
        if key in rosdep_rules and focal_rule(rosdep_rules[key]):
            continue
        unresolved.append(f"<{tag}>{key}</{tag}>")
    assert not unresolved, "rosdep cannot resolve on Noetic (ubuntu focal): " + ", ".join(unresolved)


def test_resolver_rejects_unknown_keys(rosdep_rules, noetic_packages):
    # The check above can fail: a made-up key and a key with no focal rule are not resolved.
    assert "tag_amcl_no_such_key" not in noetic_packages and "tag_amcl_no_such_key" not in rosdep_rules
    no_focal = [k for k, r in rosdep_rules.items() if isinstance(r, dict) and "ubuntu" not in r]
    assert no_focal, "expected some rosdep keys without an Ubuntu rule"
    assert focal_rule(rosdep_rules[no_focal[0]]) is None


def build_and_run_keys():
    return {key for tag, key in declared_keys() if tag in ("depend", "build_depend", "exec_depend",
                                                             "buildtool_depend")}


def all_keys():
    return {key for _, key in declared_keys()}


def test_cmake_dependencies_are_declared():
    cmake = (REPO_ROOT / "CMakeLists.txt").read_text()
    components = re.search(r"find_package\(catkin REQUIRED COMPONENTS([^)]*)\)", cmake).group(1).split()
    needed = set(components)
    for name in re.findall(r"find_package\((\w+) REQUIRED", cmake):
        if name != "catkin" and name not in ("PkgConfig", "rostest"):
            needed.add(CMAKE_PACKAGE_KEYS.get(name, name))
    for module in re.findall(r"pkg_check_modules\(\w+ REQUIRED ([\w-]+)\)", cmake):
        needed.add(PKG_CONFIG_KEYS.get(module, module))
    missing = sorted(needed - build_and_run_keys())
    assert not missing, "CMakeLists.txt uses what package.xml does not declare: " + ", ".join(missing)


def test_launch_file_packages_are_declared():
    used = set()
    for launch in (REPO_ROOT / "launch").glob("*.launch"):
        used.update(re.findall(r'pkg="([^"]+)"', launch.read_text()))
    used.discard("tag_amcl")
    missing = sorted(used - build_and_run_keys())
    assert not missing, "launch/ starts nodes of undeclared packages: " + ", ".join(missing)


def test_rostest_imports_are_declared():
    local = {p.stem for p in (REPO_ROOT / "test" / "ros").glob("*.py")} | {"tag_amcl", "tag_amcl_tools"}
    used = set()
    for script in (REPO_ROOT / "test" / "ros").rglob("*.py"):
        for module in re.findall(r"^(?:from|import) (\w+)", script.read_text(), re.MULTILINE):
            if module in PYTHON_IMPORT_KEYS and module not in local:
                used.add(PYTHON_IMPORT_KEYS[module])
    missing = sorted(used - all_keys())
    assert not missing, "the rostests import what package.xml does not declare: " + ", ".join(missing)
