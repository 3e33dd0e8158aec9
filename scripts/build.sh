#!/usr/bin/env bash
# Builds tag_amcl (Release) in a catkin workspace under build/.ws of the
# repository: build/.ws/src/tag_amcl links back to the repository root. The
# folder is hidden on purpose: roslaunch/rostest search a package's tree for
# scripts and skip hidden folders, so the link does not make them see the
# package inside itself again.
# Usage: scripts/build.sh [extra catkin_make targets, e.g. tests]
# TAG_AMCL_WS=/some/dir puts the workspace elsewhere (parallel builds).
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
set -eo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
WS="${TAG_AMCL_WS:-$ROOT/build/.ws}"
mkdir -p "$WS/src"
if [ ! -e "$WS/src/tag_amcl" ]; then ln -s "$ROOT" "$WS/src/tag_amcl"; fi
cd "$WS"
catkin_make -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  -DCATKIN_ENABLE_TESTING=ON -j2 "$@"
