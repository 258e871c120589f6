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
exit $fail
