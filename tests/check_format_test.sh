#!/usr/bin/env bash
# scripts/check-format in a small git repository made here, with the project's .clang-format: it
# must pass a formatted file, fail naming a file that is not, and --fix must make it pass.
# Usage: check_format_test.sh SOURCE_DIR
set -euo pipefail
src=$1
major=$(clang-format --version | sed -n 's/.*version \([0-9]*\).*/\1/p')
if [ "$major" != 14 ]; then echo "clang-format $major: the style is clang-format 14's"; exit 77; fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/scripts" "$tmp/lib"
cp "$src/scripts/check-format" "$tmp/scripts/"
cp "$src/.clang-format" "$tmp/"
printf 'inline int one() {\n    return 1;\n}\n' > "$tmp/lib/good.h"
printf 'int  two( ) {return 2 ;}\n' > "$tmp/lib/bad.cpp"
git -C "$tmp" init -q
git -C "$tmp" add -A

code=0
out=$("$tmp/scripts/check-format" 2>&1) || code=$?
[ $code -eq 1 ] || { echo "expected exit 1 for an unformatted file, got $code: $out"; exit 1; }
grep -q 'lib/bad.cpp' <<<"$out" || { echo "the unformatted file is not named: $out"; exit 1; }
if grep -q 'lib/good.h' <<<"$out"; then echo "a formatted file is named: $out"; exit 1; fi

"$tmp/scripts/check-format" --fix
[ "$(cat "$tmp/lib/bad.cpp")" = "$(printf 'int two() {\n    return 2;\n}')" ] || { echo "--fix did not format:"; cat "$tmp/lib/bad.cpp"; exit 1; }
out=$("$tmp/scripts/check-format" 2>&1) || { echo "fails after --fix: $out"; exit 1; }
grep -q '2 files formatted' <<<"$out" || { echo "unexpected output: $out"; exit 1; }
echo "check-format: passes, fails and fixes as it should"
