#!/usr/bin/env bash
# Builds tag_amcl (Release) in a catkin workspace under build/.ws of the
# repository, whose build/.ws/src/tag_amcl links to the repository's entries
# (scripts/link_package.sh says why not to the root).
# Usage: scripts/build.sh [extra catkin_make targets, e.g. tests]
# TAG_AMCL_WS=/some/dir puts the workspace elsewhere (parallel builds).
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
set -eo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
WS="${TAG_AMCL_WS:-$ROOT/build/.ws}"
"$ROOT/scripts/link_package.sh" "$WS"
cd "$WS"
catkin_make -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  -DCATKIN_ENABLE_TESTING=ON -j2 "$@"
