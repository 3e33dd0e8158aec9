"""The built programs under the bad command-line input of issue 14: each
refuses with one line naming the option or the file, exit 2 (arguments) or
1 (inputs), and none runs on for ever or on silently.

Needs the programs built (make test builds them first): the workspace is
$TAG_AMCL_WS or build/.ws of the repository."""

import os
import subprocess
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
WORKSPACE = Path(os.environ.get("TAG_AMCL_WS", REPO_ROOT / "build" / ".ws"))
BIN = WORKSPACE / "devel" / "lib" / "tag_amcl"
SCENARIO = REPO_ROOT / "scenarios" / "factory.yaml"
MAP = REPO_ROOT / "maps" / "factory.yaml"
PARAMS = REPO_ROOT / "config" / "robotino.yaml"
TIMEOUT = 20  # s: every refusal comes at once; a program still running by then is the bug


def program(name):
    path = BIN / name
    if not path.exists():
        pytest.fail(f"{path} is not built (scripts/build.sh builds it; TAG_AMCL_WS names another workspace)")
    return str(path)


def run(name, *args, cwd=None):
    return subprocess.run([program(name), *map(str, args)], capture_output=True, text=True, timeout=TIMEOUT, cwd=cwd)


@pytest.fixture(scope="module")
def small_bag(tmp_path_factory):
    """3 s of the factory: scans, odometry, tf; no cameras."""
    bag = tmp_path_factory.mktemp("bag") / "factory.bag"
    result = run("tag_amcl_sim_bag", "--scenario", SCENARIO, "--output", bag, "--duration", 3,
                 "--no-camera", "--no-omnicam")
    assert result.returncode == 0, result.stderr
    return bag


@pytest.mark.parametrize("name", ["tag_amcl_sim_bag", "tag_amcl_sim_run"])
@pytest.mark.parametrize("duration", ["0", "-5", "nan", "abc", "inf", "5s"])
def test_simulators_refuse_a_duration_that_is_not_a_positive_number(name, duration, tmp_path):
    args = ["--scenario", SCENARIO, "--duration", duration]
    args += ["--output", tmp_path / "out.bag"] if name == "tag_amcl_sim_bag" else ["--params", PARAMS]
    result = run(name, *args)
    assert result.returncode == 2, result.stdout + result.stderr
    assert f"--duration" in result.stderr and f"'{duration}'" in result.stderr, result.stderr
    assert not (tmp_path / "out.bag").exists()


def test_offline_runs_on_the_small_bag(small_bag, tmp_path):
    """The reference: the same arguments as below, correct, do run."""
    result = run("tag_amcl_offline", "--bag", small_bag, "--params", PARAMS, "--map", MAP,
                 "--initial-pose", 1.0, 2.0, 0.0, "--output", tmp_path / "t.csv")
    assert result.returncode == 0, result.stderr
    assert "filter updates:" in result.stdout


@pytest.mark.parametrize("extra, said", [
    (["--set", "max_particles=abc"], "--set max_particles=abc: 'max_particles' must be an integer"),
    (["--initial-pose", "nan", "0", "0"], "--initial-pose expects a number, got 'nan'"),
    (["--start", "-3"], "--start must be >= 0, got '-3'"),
    (["--duration", "0"], "--duration must be > 0, got '0'"),
])
def test_offline_names_the_option_at_fault(small_bag, extra, said):
    args = ["--bag", small_bag, "--params", PARAMS, "--map", MAP, "--initial-pose", 1.0, 2.0, 0.0]
    result = run("tag_amcl_offline", *args, *extra)
    assert result.returncode in (1, 2), result.stdout
    assert said in result.stderr
    assert "robotino.yaml" not in result.stderr  # the file is not blamed


def test_offline_refuses_inputs_it_cannot_use(small_bag, tmp_path):
    base = ["--bag", small_bag, "--map", MAP, "--initial-pose", 1.0, 2.0, 0.0]
    empty = tmp_path / "empty.yaml"
    empty.write_text("# nothing here\n")
    result = run("tag_amcl_offline", *base, "--params", empty)
    assert result.returncode == 1 and "empty.yaml holds no parameter" in result.stderr, result.stderr

    result = run("tag_amcl_offline", *base, "--params", PARAMS, "--start", 1000)
    assert result.returncode == 1, result.stdout
    assert "factory.bag: no scan in the range asked for" in result.stderr and "the scans span" in result.stderr

    result = run("tag_amcl_offline", *base, "--params", PARAMS, "--scan-topic", "/odom")
    assert result.returncode == 1, result.stdout
    assert "/odom holds nav_msgs/Odometry, not sensor_msgs/LaserScan" in result.stderr, result.stderr

    # A bag cut in the middle (a disk filled during recording).
    cut = tmp_path / "cut.bag"
    data = small_bag.read_bytes()
    cut.write_bytes(data[: len(data) // 2])
    result = run("tag_amcl_offline", *["--bag", cut, *base[2:]], "--params", PARAMS)
    assert result.returncode == 1, result.stdout
    assert "cut.bag" in result.stderr, result.stderr
    assert len(result.stderr.strip().splitlines()) == 1, result.stderr


def test_offline_names_the_map_image_when_its_header_is_absurd(small_bag, tmp_path):
    (tmp_path / "huge.pgm").write_bytes(b"P5\n100000 100000\n255\n" + bytes(100))
    (tmp_path / "huge.yaml").write_text("image: huge.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                        "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    result = run("tag_amcl_offline", "--bag", small_bag, "--params", PARAMS, "--map", tmp_path / "huge.yaml",
                 "--initial-pose", 1.0, 2.0, 0.0)
    assert result.returncode == 1
    assert "huge.yaml" in result.stderr and "100000x100000 cells" in result.stderr, result.stderr
