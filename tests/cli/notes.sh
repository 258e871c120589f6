#!/usr/bin/env bash
# What `design` prints besides its files: every note a person needs, and none that is wrong.
# - a piece budget the pieces stage cannot meet is printed as a note (it was only in report.json);
# - "up axis guessed" is not printed when --up is given.
# Usage: notes.sh SKYLANTERN TESTDATA_DIR SOURCE_DIR
set -u
cli=$1
fail=0
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$cli" sample classic --out "$tmp/classic.obj" || { echo "FAIL sample classic"; exit 1; }

"$cli" design "$tmp/classic.obj" --out "$tmp/budget" --pieces 2 >"$tmp/out" 2>"$tmp/err"
code=$?
if [ "$code" != 0 ]; then echo "FAIL budget: exit $code"; cat "$tmp/err"; fail=1; fi
if grep -q '^note: the piece budget of 2 could not be met' "$tmp/out"; then echo "ok   budget note printed"
else echo "FAIL the missed piece budget is not printed:"; cat "$tmp/out"; fail=1; fi
grep -q 'the piece budget of 2 could not be met' "$tmp/budget/report.json" || { echo "FAIL report.json lost the budget note"; fail=1; }
if grep -q '^note: up axis guessed' "$tmp/out"; then echo "ok   guessed axis noted without --up"
else echo "FAIL no guessed-axis note without --up"; fail=1; fi

"$cli" design "$tmp/classic.obj" --out "$tmp/given" --up +z >"$tmp/out" 2>"$tmp/err"
code=$?
if [ "$code" != 0 ]; then echo "FAIL --up +z: exit $code"; cat "$tmp/err"; fail=1; fi
if grep -q 'up axis guessed' "$tmp/out" "$tmp/given/report.json"; then
  echo "FAIL 'up axis guessed' printed or reported although --up was given:"; grep 'up axis guessed' "$tmp/out" "$tmp/given/report.json"; fail=1
else echo "ok   no guessed-axis note with --up"; fi

# `info` counts the whole file; with several parts it also says what `design` (which keeps the largest) counts.
cube() {  # cube X0 SIZE FIRST_INDEX: 8 vertices and 12 outward triangles
  local x=$1 s=$2 o=$3
  for k in 0 1 2 3 4 5 6 7; do
    echo "v $(( x + k % 2 * s )) $(( (k / 2) % 2 * s )) $(( k / 4 * s ))"
  done
  for f in "1 3 4" "1 4 2" "5 6 8" "5 8 7" "1 2 6" "1 6 5" "3 7 8" "3 8 4" "1 5 7" "1 7 3" "2 4 8" "2 8 6"; do
    set -- $f; echo "f $(($1 + o)) $(($2 + o)) $(($3 + o))"
  done
}
{ cube 0 2 0; cube 5 1 8; } >"$tmp/two.obj"
"$cli" info "$tmp/two.obj" >"$tmp/out" 2>"$tmp/err" || { echo "FAIL info two.obj"; cat "$tmp/err"; fail=1; }
if grep -q 'components 2' "$tmp/out" && grep -q 'design keeps the largest part: triangles 12, boundary loops 0' "$tmp/out"; then
  echo "ok   info says what design keeps"
else echo "FAIL info does not say what design keeps:"; cat "$tmp/out"; fail=1; fi
exit $fail
