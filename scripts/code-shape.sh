#!/usr/bin/env bash
# code-shape.sh — the module graph and the longest functions, for architecture reviews.
#
#   bash scripts/code-shape.sh [--top N]
#
# Prints every CMake target_link_libraries line (the module graph) and the N longest
# C/C++ functions of libcov/, daemons/ and tools/ (pmccabe: lines, file(line): name),
# then how many functions exceed 60 lines.
set -euo pipefail
top=25
while [ $# -gt 0 ]; do
  case "$1" in
    --top) top="$2"; shift 2 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "code-shape: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
cd "$(dirname "$0")/.."
command -v pmccabe >/dev/null || { echo "code-shape: pmccabe not installed (bash scripts/deps.sh)" >&2; exit 1; }

echo "## Module graph (target_link_libraries)"
find libcov daemons tools -name CMakeLists.txt | sort | while read -r f; do
  # join continuation lines of each call, then print it on one line
  awk -v f="$f" '/target_link_libraries\(/ {buf=$0; while (buf !~ /\)/ && (getline line) > 0) buf = buf " " line;
       gsub(/[ \t]+/, " ", buf); print f ": " buf}' "$f"
done

echo
echo "## Longest functions (lines, file(line): function)"
# pmccabe does not parse C++17 nested namespaces (namespace a::b {): read a copy of
# each file with them joined into one name (the braces stay balanced).
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
find libcov daemons tools \( -name '*.c' -o -name '*.cpp' \) | while read -r f; do
  mkdir -p "$tmp/$(dirname "$f")"
  sed -E 's/namespace ([A-Za-z_][A-Za-z0-9_]*)::([A-Za-z_][A-Za-z0-9_:]*) *\{/namespace \1__\2 {/' "$f" > "$tmp/$f"
done
list=$(cd "$tmp" && find libcov daemons tools \( -name '*.c' -o -name '*.cpp' \) -print0 |
  xargs -0 pmccabe 2>/dev/null | awk '{print $5, $6, $7}' | sed 's/__/::/g' | sort -n -r)
head -n "$top" <<< "$list" # a here-string: echo into head dies of SIGPIPE under pipefail
echo
echo "functions over 60 lines: $(echo "$list" | awk '$1 > 60' | wc -l) of $(echo "$list" | wc -l)"
