#!/usr/bin/env bash
# `make lint`: clang-tidy (.clang-tidy) on every src/**/*.cpp and the
# package headers they include, and clang-format --dry-run (.clang-format)
# on the files of scripts/lint_format_files.txt. Exits non-zero on any
# finding. Slow (minutes: every source is parsed), so not part of `make test`.
#
# Why a list for clang-format: the code was formatted by hand, and about a
# third of the files differ from .clang-format in some line (a hand-aligned
# comment, a wrapped call). The list holds the files that match it; a file
# joins it once formatted (format only files you touch, or all at once in a
# commit that changes nothing else), and `--add-clean` appends every file
# that matches now. A listed file must stay formatted.
#
# compile_commands.json comes from a catkin workspace of its own
# (TAG_AMCL_LINT_WS, default build/.ws_lint), where only the generated
# message and dynamic_reconfigure headers are built.
# Usage: scripts/lint.sh [--add-clean] [files...]   (files: clang-tidy on those only)
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
set -eo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
LIST="$ROOT/scripts/lint_format_files.txt"
WS="${TAG_AMCL_LINT_WS:-$ROOT/build/.ws_lint}"
JOBS="${LINT_JOBS:-2}"
cd "$ROOT"

sources() { find src include -name '*.cpp' -o -name '*.h' | sort; }

if [ "${1:-}" = "--add-clean" ]; then
  tmp="$(mktemp)"
  for f in $(sources); do
    if clang-format --dry-run -Werror "$f" 2>/dev/null; then echo "$f"; fi
  done | cat "$LIST" - | sort -u > "$tmp"
  cat "$tmp" > "$LIST"  # not mv: keep the list's mode
  rm -f "$tmp"
  echo "lint: $(grep -vc '^#' "$LIST") files in $LIST"
  exit 0
fi

for tool in clang-tidy clang-format; do
  command -v "$tool" >/dev/null || { echo "lint: $tool missing (scripts/install_deps.sh --lint)" >&2; exit 2; }
done

status=0
# clang-format first: seconds, and the cheaper finding to fix.
mapfile -t listed < <(grep -v '^#' "$LIST" | grep .)
missing=()
for f in "${listed[@]}"; do [ -f "$f" ] || missing+=("$f"); done
if [ ${#missing[@]} -gt 0 ]; then
  echo "lint: $LIST names files that do not exist: ${missing[*]}" >&2
  status=1
fi
present=()
for f in "${listed[@]}"; do [ -f "$f" ] && present+=("$f"); done
if ! clang-format --dry-run -Werror "${present[@]}"; then
  echo "lint: clang-format: the files above differ from .clang-format (clang-format -i FILE)" >&2
  status=1
else
  echo "lint: clang-format: ${#present[@]} files formatted"
fi

# The generated headers (messages, dynamic_reconfigure) and compile_commands.json.
TAG_AMCL_WS="$WS" bash "$ROOT/scripts/build.sh" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
  tag_amcl_generate_messages_cpp tag_amcl_gencfg > "$WS.log" 2>&1 ||
  { tail -30 "$WS.log"; echo "lint: configuring $WS failed (log: $WS.log)" >&2; exit 1; }
# The workspace's view of the repository (scripts/link_package.sh): the paths
# compile_commands.json names.
PKG="$WS/src/tag_amcl"
if [ $# -gt 0 ]; then files=("$@"); else mapfile -t files < <(find src -name '*.cpp' | sort); fi
out="$WS/clang-tidy.txt"
tidy_status=0
printf '%s\n' "${files[@]}" | sed "s|^|$PKG/|" |
  xargs -P "$JOBS" -n 4 clang-tidy -p "$WS/build" --quiet > "$out" 2>&1 || tidy_status=$?
# A finding ends with its check's name: "...: warning: ... [bugprone-foo]".
findings=$(grep -cE '(warning|error): .*\[[a-zA-Z0-9.,-]+\]$' "$out" || true)
if [ "$findings" -gt 0 ]; then
  grep -E -A2 '(warning|error): .*\]$' "$out" | sed "s|$PKG/||g"
  echo "lint: clang-tidy: $findings findings in ${#files[@]} files (checks: .clang-tidy)" >&2
  status=1
elif [ "$tidy_status" -ne 0 ]; then
  cat "$out"; echo "lint: clang-tidy failed (exit $tidy_status)" >&2; status=1
else
  echo "lint: clang-tidy: ${#files[@]} files, no findings"
fi
exit $status
