#!/usr/bin/env bash
# Makes WS/src/tag_amcl the catkin workspace's view of this repository: a real
# folder holding one link per top-level entry of the repository, all but
# build/ and .git. A single link to the repository root would contain a
# workspace under build/ inside itself, and every `rosrun` (which searches the
# package with `find -L`) would print "File system loop detected".
# Usage: scripts/link_package.sh WS   (idempotent; used by build.sh, sanitize.sh)
set -eo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
PKG="${1:?usage: link_package.sh WORKSPACE}/src/tag_amcl"
mkdir -p "$(dirname "$PKG")"
if [ -L "$PKG" ]; then rm "$PKG"; fi  # the older layout: one link to the root
mkdir -p "$PKG"
for link in "$PKG"/* "$PKG"/.[!.]*; do  # entries that left the repository
  if [ -L "$link" ] && [ ! -e "$link" ]; then rm "$link"; fi
done
for entry in "$ROOT"/* "$ROOT"/.[!.]*; do
  [ -e "$entry" ] || continue  # an unmatched pattern
  name="$(basename "$entry")"
  case "$name" in build | .git) continue ;; esac
  [ -e "$PKG/$name" ] || ln -s "$entry" "$PKG/$name"
done
