"""The install space (`catkin_make install`, which make test runs after the
build) is a package a user can run with nothing of the source tree: every
program, launch, config, map, scenario and plugin description is installed,
the test plugin is not, and `roslaunch tag_amcl demo.launch` from it runs the
whole system with the landmark plugin and the rviz panel loaded by name.

The environment is the install space's setup.bash alone (a clean `env -i`),
so nothing resolves into the source tree or the devel space."""

import os
import re
import shutil
import socket
import subprocess
import tempfile
import time
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
WORKSPACE = Path(os.environ.get("TAG_AMCL_WS", REPO_ROOT / "build" / ".ws"))
INSTALL = WORKSPACE / "install"
SHARE = INSTALL / "share" / "tag_amcl"
PROGRAMS = ["tag_amcl_node", "tag_localizer_node", "tag_amcl_sim_node", "tag_amcl_sim_bag", "tag_amcl_offline",
            "tag_amcl_sensor_mounts", "tag_amcl_play_bag"]
DEMO_TIMEOUT = 120  # s: the demo seeds from the tags within seconds of its start


@pytest.fixture(scope="module")
def install_env():
    if not (INSTALL / "setup.bash").exists():
        pytest.fail(f"{INSTALL} has no setup.bash: make test runs `catkin_make install` after the build")
    dump = subprocess.run(["env", "-i", "HOME=" + os.environ.get("HOME", "/root"), "PATH=/usr/bin:/bin", "bash",
                           "-c", f"source {INSTALL}/setup.bash && env -0"], capture_output=True, check=True)
    env = dict(item.split("=", 1) for item in dump.stdout.decode().split("\0") if "=" in item)
    return env


def run(env, *command, timeout=60):
    return subprocess.run(list(command), capture_output=True, text=True, env=env, timeout=timeout)


def test_the_environment_is_the_install_space_alone(install_env):
    for variable in ("ROS_PACKAGE_PATH", "CMAKE_PREFIX_PATH", "LD_LIBRARY_PATH"):
        value = install_env.get(variable, "")
        assert "devel" not in value and str(REPO_ROOT) + os.sep + "src" not in value, f"{variable}={value}"
    found = run(install_env, "rospack", "find", "tag_amcl")
    assert found.stdout.strip() == str(SHARE), found.stdout + found.stderr


def test_everything_a_user_runs_is_installed():
    for program in PROGRAMS:
        path = INSTALL / "lib" / "tag_amcl" / program
        assert path.exists() and os.access(path, os.X_OK), f"{path} is not installed"
    for library in ("libtag_amcl_localization.so", "libtag_amcl_perception.so", "libtag_amcl_sim.so",
                    "libtag_amcl_localizer_ros.so", "libtag_amcl_landmark_ros.so", "libtag_amcl_ros.so", "libtag_amcl_plugins.so", "libtag_amcl_rviz.so"):
        assert (INSTALL / "lib" / library).exists(), f"{library} is not installed"
    for relative in ("package.xml", "plugins.xml", "rviz_plugins.xml", "launch/demo.launch", "launch/robotino.launch",
                     "launch/bag_playback.launch", "launch/tag_amcl.launch", "launch/rviz.launch",
                     "config/robotino.yaml", "config/landmarks_slam.yaml", "config/rviz/tag_amcl.rviz",
                     "config/tags/factory.yaml", "maps/factory.yaml", "scenarios/factory.yaml",
                     "msg/LocalizationStatus.msg"):
        assert (SHARE / relative).exists(), f"share/tag_amcl/{relative} is not installed"
    assert (INSTALL / "include" / "tag_amcl" / "LocalizationStatus.h").exists(), "message headers"
    python_msgs = list((INSTALL / "lib").glob("python3*/dist-packages/tag_amcl/msg/__init__.py"))
    assert python_msgs, "the Python messages are not installed"


def test_the_test_plugin_is_not_installed(install_env):
    assert not list(INSTALL.rglob("*example_plugin*")), "the test plugin's library is installed"
    assert "test/plugins" not in (SHARE / "package.xml").read_text(), "the installed package.xml exports the test plugin"
    plugins = run(install_env, "rospack", "plugins", "--attrib=plugin", "tag_amcl")
    assert plugins.stdout.split() == ["tag_amcl", str(SHARE / "plugins.xml")], plugins.stdout + plugins.stderr
    # The source package.xml still exports it (the devel space's tests load it).
    assert "test/plugins/example_plugins.xml" in (REPO_ROOT / "package.xml").read_text()


def free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def wait_for(predicate, timeout, period=0.2):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(period)
    return predicate()


@pytest.fixture
def display(tmp_path):
    """A virtual X display for rviz."""
    if shutil.which("Xvfb") is None:
        pytest.fail("Xvfb is missing (scripts/install_deps.sh installs xvfb)")
    for number in range(120, 140):
        if Path(f"/tmp/.X11-unix/X{number}").exists():
            continue
        log = open(tmp_path / "xvfb.log", "w")
        xvfb = subprocess.Popen(["Xvfb", f":{number}", "-screen", "0", "1280x800x24", "-nolisten", "tcp"],
                                stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        if wait_for(lambda: Path(f"/tmp/.X11-unix/X{number}").exists() or xvfb.poll() is not None, 10):
            if xvfb.poll() is None:
                yield f":{number}"
                xvfb.terminate()
                xvfb.wait(10)
                return
    pytest.fail("no Xvfb could start on :120 to :139")


def stop(process):
    if process.poll() is None:
        os.killpg(process.pid, 2)
        try:
            process.wait(20)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, 9)
            process.wait()


def test_demo_launch_from_the_install_space(install_env, display, tmp_path):
    params = tmp_path / "localizer.yaml"
    params.write_text((SHARE / "config" / "robotino.yaml").read_text() + "\n" +
                      (SHARE / "config" / "landmarks_slam.yaml").read_text())
    port = free_port()
    env = dict(install_env, ROS_MASTER_URI=f"http://localhost:{port}", ROS_HOME=str(tmp_path / "ros_home"),
               DISPLAY=display, ROSCONSOLE_STDOUT_LINE_BUFFERED="1")
    log_path = tmp_path / "demo.log"
    with open(log_path, "w") as log:
        launch = subprocess.Popen(["roslaunch", "-p", str(port), "tag_amcl", "demo.launch", "rviz:=true",
                                   f"localizer_params:={params}"], stdout=log, stderr=subprocess.STDOUT,
                                  stdin=subprocess.DEVNULL, env=env, cwd=tmp_path, start_new_session=True)
        try:
            def output():
                return log_path.read_text()

            tracking = wait_for(lambda: re.search(r"state \w+ -> TRACKING", output()) is not None or
                                launch.poll() is not None, DEMO_TIMEOUT)
            text = output()
            assert tracking and launch.poll() is None, "demo.launch from the install space:\n" + text[-4000:]
            assert "measurement plugin 'landmarks' (tag_amcl/LandmarkMeasurementModel) loaded" in text, text[-4000:]

            def panel_subscribed():
                info = run(env, "rostopic", "info", "/tag_amcl/status", timeout=20)
                return re.search(r"Subscribers:.*\* /rviz", info.stdout, re.DOTALL) is not None

            assert wait_for(panel_subscribed, 60, period=1.0), \
                "rviz does not subscribe to /tag_amcl/status: the Localization panel did not load\n" + output()[-4000:]
            text = output()
            assert "failed to load" not in text, text[-4000:]
            for path_line in re.findall(r"/\S*/tag_amcl/\S+", text):
                assert str(WORKSPACE / "devel") not in path_line and "/src/tag_amcl" not in path_line, path_line
        finally:
            stop(launch)
