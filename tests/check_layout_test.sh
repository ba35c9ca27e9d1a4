#!/usr/bin/env bash
# scripts/check-layout against a small CMake project made here: it must pass the project as
# made, and fail — naming the file, the line and the folder — once a library includes from a
# folder it does not link, and once a function grows past the limit.
# Usage: check_layout_test.sh SOURCE_DIR
set -euo pipefail
check=$1/scripts/check-layout
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/low" "$tmp/high"
cat > "$tmp/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.22)
project(layout_fixture LANGUAGES NONE)
add_subdirectory(low)
add_subdirectory(high)
CM
echo 'add_library(fixture_low INTERFACE)' > "$tmp/low/CMakeLists.txt"
printf 'add_library(fixture_high INTERFACE)\ntarget_link_libraries(fixture_high INTERFACE fixture_low)\n' > "$tmp/high/CMakeLists.txt"
echo 'inline int low() { return 1; }' > "$tmp/low/low.h"
printf '#include "low/low.h"\ninline int high() { return low() + 1; }\n' > "$tmp/high/high.h"
cmake -S "$tmp" -B "$tmp/build" >/dev/null

expect() {  # expect PASS|FAIL PATTERN: runs the check, compares exit status and output
    local want=$1 pattern=$2 out code=0
    out=$("$check" "$tmp/build" --source "$tmp" --max-function-lines 10 2>&1) || code=$?
    if [ "$want" = PASS ] && [ $code -ne 0 ]; then echo "expected a pass, got:"; echo "$out"; exit 1; fi
    if [ "$want" = FAIL ] && [ $code -ne 1 ]; then echo "expected exit 1, got $code:"; echo "$out"; exit 1; fi
    grep -q -- "$pattern" <<<"$out" || { echo "output lacks '$pattern':"; echo "$out"; exit 1; }
}

expect PASS "includes follow the libraries"
# low/ links nothing: including from high/ breaks the layout
printf '#include "high/high.h"\ninline int up() { return high(); }\n' > "$tmp/low/up.h"
expect FAIL 'low/up.h:1: includes high/high.h, but low/ (fixture_low) links no library of high/'
rm "$tmp/low/up.h"
expect PASS "includes follow the libraries"
# a 12-line function against a limit of 10
{ echo 'inline int longOne() {'; for i in $(seq 1 10); do echo "    int v$i = $i;"; done; echo '}'; } > "$tmp/high/long.h"
expect FAIL 'high/long.h:1: longOne is 12 lines (at most 10)'
echo "check-layout: passes a good layout, names an upward include and a long function"
