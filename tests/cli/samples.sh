#!/usr/bin/env bash
# The sample models served with the app (public/models/*.obj) are exactly what `skylantern sample` generates,
# and every one is a closed, manifold, single-part mesh. Usage: samples.sh SKYLANTERN TESTDATA_DIR SOURCE_DIR
set -u
cli=$1; source=$3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
names=$("$cli" sample --list)
[ -n "$names" ] || { echo "FAIL no samples listed"; exit 1; }
for name in $names; do
  committed="$source/public/models/$name.obj"
  "$cli" sample "$name" --out "$tmp/$name.obj"
  if ! cmp -s "$committed" "$tmp/$name.obj"; then
    echo "FAIL $committed differs from the generator's output (run scripts/samples)"; fail=1; continue
  fi
  "$cli" info "$committed" --json >"$tmp/info.json" || { echo "FAIL info $name"; fail=1; continue; }
  for expect in '"closed": true' '"manifold": true' '"components": 1' '"genus": 0'; do
    grep -q "$expect" "$tmp/info.json" || { echo "FAIL $name: expected $expect"; fail=1; }
  done
  echo "ok   $name"
done
exit $fail
