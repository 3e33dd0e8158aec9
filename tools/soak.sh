#!/usr/bin/env bash
# Soak runs of issue 14 (tools/soak.py has the details):
#   tools/soak.sh sim   [--hours 2] [--rate 5]   [--output DIR]   the whole system on the simulator
#   tools/soak.sh intel [--loops 5] [--rate 20]  [--output DIR]   the Intel log looped through tag_amcl_node
# Needs the workspace built (scripts/build.sh; TAG_AMCL_WS names another).
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
WS="${TAG_AMCL_WS:-$ROOT/build/.ws}"
[ -f "$WS/devel/setup.bash" ] || { echo "soak: no workspace at $WS (scripts/build.sh)" >&2; exit 1; }
# shellcheck disable=SC1091
source "$WS/devel/setup.bash"
exec /usr/bin/python3 "$ROOT/tools/soak.py" "$@"
