"""scripts/install_deps.sh's plan (INSTALL_DEPS_DRY_RUN=1: printed, not run):
Debian's ROS 1 packages on Debian; on a machine with ROS Noetic, rosdep for
package.xml's keys and apt-get for the tools only, never a Debian ROS
package beside Noetic's."""

import os
import re
import subprocess
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]
SCRIPT = REPO_ROOT / "scripts" / "install_deps.sh"
# What Debian's ROS 1 packages are called (ros-core-dev, libroscpp-dev, python3-rospy, rviz, catkin, ...).
DEBIAN_ROS = re.compile(r"^(ros-|catkin(-tools)?$|rviz$|librviz|python3-ros(?!dep)|python3-(tf2|std|geometry|nav|sensor|diagnostic)"
                        r"|lib(ros|tf2|message-filters|angles|diagnostic|std-|geometry-msgs|nav-msgs|sensor-msgs"
                        r"|visualization-msgs|cv-bridge|image-transport|rostest|apriltag)|pluginlib|image-transport"
                        r"|python3-gen)")


def plan(tmp_path, noetic):
    env = dict(os.environ, INSTALL_DEPS_DRY_RUN="1")
    prefix = tmp_path / "noetic"
    if noetic:
        prefix.mkdir()
        (prefix / "setup.bash").write_text("")
    env["TAG_AMCL_NOETIC_PREFIX"] = str(prefix)
    result = subprocess.run(["bash", str(SCRIPT)], capture_output=True, text=True, env=env, timeout=60)
    assert result.returncode == 0, result.stdout + result.stderr
    packages = re.search(r"^install_deps: packages: (.*)$", result.stdout, re.MULTILINE)
    assert packages, result.stdout
    return packages.group(1).split(), result.stdout


def test_debian_installs_debian_ros(tmp_path):
    packages, output = plan(tmp_path, noetic=False)
    assert "ros-core-dev" in packages and "libapriltag-dev" in packages
    assert "rosdep install" not in output


def test_noetic_uses_rosdep_and_no_debian_ros_package(tmp_path):
    packages, output = plan(tmp_path, noetic=True)
    ros = [p for p in packages if DEBIAN_ROS.search(p)]
    assert not ros, "Debian ROS packages planned beside Noetic: %s" % ros
    assert "xvfb" in packages and "python3-rosdep" in packages
    assert re.search(r"would run: rosdep install --from-paths %s --ignore-src --rosdistro noetic -y"
                     % re.escape(str(REPO_ROOT)), output), output


def test_the_debian_ros_pattern_knows_the_debian_list(tmp_path):
    # The check above can fail: on Debian most of the plan is Debian ROS.
    packages, _ = plan(tmp_path, noetic=False)
    assert len([p for p in packages if DEBIAN_ROS.search(p)]) >= 30


def test_pcl_only_when_asked(tmp_path):
    # PCL is for benchmarks/pcl_comparison_bench only: never in the default plan.
    packages, _ = plan(tmp_path, noetic=False)
    assert "libpcl-dev" not in packages
    env = dict(os.environ, INSTALL_DEPS_DRY_RUN="1", TAG_AMCL_NOETIC_PREFIX=str(tmp_path / "none"))
    for extra_env, args in (({}, ["--pcl"]), ({"INSTALL_DEPS_PCL": "1"}, [])):
        result = subprocess.run(["bash", str(SCRIPT)] + args, capture_output=True, text=True,
                                env=dict(env, **extra_env), timeout=60)
        assert result.returncode == 0, result.stdout + result.stderr
        assert "libpcl-dev" in re.search(r"^install_deps: packages: (.*)$", result.stdout, re.MULTILINE).group(1).split()
    bad = subprocess.run(["bash", str(SCRIPT), "--bogus"], capture_output=True, text=True, env=env, timeout=60)
    assert bad.returncode == 2 and "unknown argument" in bad.stderr


def test_lint_tools_only_when_asked(tmp_path):
    # clang-format / clang-tidy are for `make lint` only: never in the default plan.
    packages, _ = plan(tmp_path, noetic=False)
    assert "clang-format" not in packages and "clang-tidy" not in packages
    env = dict(os.environ, INSTALL_DEPS_DRY_RUN="1", TAG_AMCL_NOETIC_PREFIX=str(tmp_path / "none"))
    for extra_env, args in (({}, ["--lint"]), ({"INSTALL_DEPS_LINT": "1"}, []), ({}, ["--pcl", "--lint"])):
        result = subprocess.run(["bash", str(SCRIPT)] + args, capture_output=True, text=True,
                                env=dict(env, **extra_env), timeout=60)
        assert result.returncode == 0, result.stdout + result.stderr
        planned = re.search(r"^install_deps: packages: (.*)$", result.stdout, re.MULTILINE).group(1).split()
        assert "clang-format" in planned and "clang-tidy" in planned
        assert ("libpcl-dev" in planned) == ("--pcl" in args)
