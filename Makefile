# Two commands do everything on a fresh Debian 12 machine:
#   make demo   install dependencies, build (Release), run the demo
#   make test   install dependencies, build, run every test; last line "N passed, N failed"
# and, slower: make sanitize (ASan+UBSan build in build/.ws_asan, the gtests and
# six rostests under it; scripts/sanitize.sh thread runs ThreadSanitizer).
SHELL := /bin/bash
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)

.PHONY: all deps build test demo bench sanitize fuzz fuzz-replay colcon portability clean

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

sanitize: deps
	bash scripts/sanitize.sh address

# libFuzzer harnesses (clang, ASan + UBSan, build/fuzz): FUZZ_SECONDS per harness.
fuzz: deps
	bash tools/fuzz_all.sh $${FUZZ_SECONDS:-600}

fuzz-replay: deps
	bash tools/fuzz_all.sh --replay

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
