"""Where the tools find the repository and the shared benchmark data."""

import os

TOOLS = os.path.dirname(os.path.dirname(os.path.realpath(__file__)))
ROOT = os.path.dirname(TOOLS)
# The real logs with their relations and maps (../shared/data/README.md).
BENCHMARK_DATA = os.path.normpath(os.path.join(ROOT, "..", "shared", "data", "benchmark2d"))
