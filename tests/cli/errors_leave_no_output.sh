#!/usr/bin/env bash
# A model error exits 1 with file:line:col on stderr, creates no output file and leaves an
# existing one untouched; --help documents every option; a good model writes the header.
set -u
gen=$1 src=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$gen" "$src/models/invalid/malformed_undeclared_symbol.yaml" -o "$dir/new.hpp" 2>"$dir/err"
[ $? -eq 1 ] || fail "exit code for a model error is not 1"
grep -q "malformed_undeclared_symbol.yaml:5:18: error: " "$dir/err" || fail "no file:line:col diagnostic: $(cat "$dir/err")"
grep -q "hint:" "$dir/err" || fail "no hint"
[ ! -e "$dir/new.hpp" ] || fail "an output file was created on error"
ls -A "$dir" | grep -q tmp && fail "a temporary file was left behind"

echo "keep" >"$dir/old.hpp"
"$gen" "$src/models/invalid/malformed_nonlinear_constraint.yaml" -o "$dir/old.hpp" 2>/dev/null
[ $? -eq 1 ] || fail "exit code for a model error is not 1"
[ "$(cat "$dir/old.hpp")" = "keep" ] || fail "an existing output was truncated on error"

"$gen" "$src/models/sled.yaml" -o "$dir/missing_folder/x.hpp" 2>/dev/null
[ $? -eq 3 ] || fail "exit code for an unwritable output is not 3"

"$gen" --help >"$dir/help" || fail "--help failed"
for opt in --output --latex --latex-doc --stop-after --stats --quiet; do
  grep -q -- "$opt" "$dir/help" || fail "--help does not document $opt"
done
"$gen" --no-such-flag "$src/models/sled.yaml" 2>/dev/null
[ $? -eq 2 ] || fail "usage error is not exit code 2"

"$gen" "$src/models/sled.yaml" -o "$dir/sled.hpp" -q || fail "sled failed"
grep -q "namespace sled {" "$dir/sled.hpp" || fail "header lacks the namespace"
for stage in parse derive optimize emit; do
  "$gen" "$src/models/sled.yaml" --stop-after=$stage >/dev/null || fail "--stop-after=$stage failed"
done
echo "cli: all checks passed"
