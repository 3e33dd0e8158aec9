# Two commands do everything on a fresh Debian 12 machine:
#   make demo   install dependencies, build (Release), run the demo
#   make test   install dependencies, build, run every test; last line "N passed, N failed"
# and, slower: make sanitize (ASan+UBSan build in build/.ws_asan, the gtests and
# six rostests under it; scripts/sanitize.sh thread runs ThreadSanitizer) and
# make lint (clang-tidy and clang-format, scripts/lint.sh; not part of make test).
SHELL := /bin/bash
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)

.PHONY: all deps build test demo bench pcl-bench sanitize lint fuzz fuzz-replay catkin-tools colcon portability clean

all: build

deps:
	bash scripts/install_deps.sh

build: deps
	bash scripts/build.sh

test: deps
	bash scripts/run_tests.sh

demo: deps
	bash scripts/build.sh
	bash scripts/demo.sh

bench: deps
	bash scripts/build.sh
	bash benchmarks/run_benchmarks.sh

# Our nearest-neighbour search, voxel cells and landmark clustering against
# PCL's (benchmarks/README.md, "PCL comparison"): installs libpcl-dev (only
# here: the package does not depend on PCL), builds the benchmark (Release;
# --force-cmake: a workspace configured before PCL was there finds it now)
# and runs it; output in build/benchmarks/pcl_comparison_bench.txt.
pcl-bench: deps
	bash scripts/install_deps.sh --pcl
	bash scripts/build.sh --force-cmake pcl_comparison_bench
	mkdir -p build/benchmarks
	set -o pipefail; OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 "$${TAG_AMCL_WS:-build/.ws}/devel/lib/tag_amcl/pcl_comparison_bench" \
	  $${PCL_BENCH_ARGS:-} | tee build/benchmarks/pcl_comparison_bench.txt

sanitize: deps
	bash scripts/sanitize.sh address

# clang-tidy (.clang-tidy) on every src/**/*.cpp and the headers it includes,
# clang-format --dry-run (.clang-format) on scripts/lint_format_files.txt
# (scripts/lint.sh says why a list). Installs clang-format / clang-tidy 14
# (--lint, only here); compile_commands.json from its own workspace
# build/.ws_lint. Minutes (every source is parsed): not part of `make test`.
lint: deps
	bash scripts/install_deps.sh --lint
	bash scripts/lint.sh

# libFuzzer harnesses (clang, ASan + UBSan, build/fuzz): FUZZ_SECONDS per harness.
fuzz: deps
	bash tools/fuzz_all.sh $${FUZZ_SECONDS:-600}

fuzz-replay: deps
	bash tools/fuzz_all.sh --replay

# `catkin build` with an install space and the install-space test on it
# (scripts/catkin_tools_check.sh; a full build, not part of `make test`).
catkin-tools: deps
	bash scripts/catkin_tools_check.sh

# colcon build + colcon test (gtests) of the package in a fresh workspace, colcon
# from PyPI in a venv (scripts/colcon_check.sh; long, not part of `make test`).
colcon: deps
	bash scripts/colcon_check.sh

# Build and unit tests in a Debian 11 (bullseye) root, Noetic's toolchain
# generation (scripts/portability_check.sh; long, not part of `make test`).
portability:
	bash scripts/portability_check.sh

clean:
	rm -rf build
