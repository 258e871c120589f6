#!/usr/bin/env bash
# The command-line contract of DESIGN.md: --help, --version, exit codes 0/2/3/4 with one `error: ` line.
# Usage: contract.sh SKYLANTERN TESTDATA_DIR SOURCE_DIR
set -u
cli=$1; data=$2
fail=0
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
check() {  # check NAME EXPECTED_CODE COMMAND...
  local name=$1 expected=$2; shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"; local code=$?
  if [ "$code" != "$expected" ]; then
    echo "FAIL $name: exit $code, expected $expected"; cat "$tmp/err"; fail=1; return
  fi
  if [ "$expected" != 0 ]; then
    if [ "$(wc -l <"$tmp/err")" != 1 ] || ! grep -q '^error: ' "$tmp/err"; then
      echo "FAIL $name: stderr must be one line starting 'error: ', got:"; cat "$tmp/err"; fail=1; return
    fi
  fi
  echo "ok   $name"
}
check help 0 "$cli" --help
grep -q "design" "$tmp/out" || { echo "FAIL help does not list design"; fail=1; }
check version 0 "$cli" --version
grep -Eq '[0-9]+\.[0-9]+\.[0-9]+' "$tmp/out" || { echo "FAIL version prints no version"; fail=1; }
check no-command 2 "$cli"
check unknown-option 2 "$cli" info --no-such-option x
check missing-file 3 "$cli" info "$tmp/does-not-exist.obj"
printf 'v 0 0 0\nv 1 0 0\n' >"$tmp/points.obj"
check no-faces 3 "$cli" info "$tmp/points.obj"
check sample-list 0 "$cli" sample --list
check sample-classic 0 "$cli" sample classic --out "$tmp/classic.obj"
check info-sample 0 "$cli" info "$tmp/classic.obj" --json
grep -q '"closed": *true' "$tmp/out" || { echo "FAIL sample classic is not closed"; fail=1; }
check bad-cut 2 "$cli" design "$tmp/classic.obj" --out "$tmp/o1" --cut 1.5
check bad-up 2 "$cli" design "$tmp/classic.obj" --out "$tmp/o1" --up w
check bad-preset 2 "$cli" design "$tmp/classic.obj" --out "$tmp/o1" --preset nonsense
if [ -f "$data/MANIFEST.tsv" ]; then
  check nonmanifold-design 4 "$cli" design "$data/bad/trimesh/joined_tetrahedra.obj" --out "$tmp/o2"
  check empty-design 3 "$cli" design "$data/bad/assimp/invalid/empty.obj" --out "$tmp/o4"
else
  echo "skip testdata cases: $data is absent"
fi
exit $fail
