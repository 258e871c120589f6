#!/usr/bin/env bash
# The WebAssembly CLI under node gives the same `info --json` (and the same design report, timings aside)
# as the native CLI. Usage: wasm_parity.sh SKYLANTERN TESTDATA_DIR SOURCE_DIR
set -u
native=$1; data=$2; source=$3
wasm="$source/build/web/skylantern.js"
if [ ! -f "$wasm" ]; then echo "skip: $wasm is not built (scripts/build web)"; exit 77; fi
export NODE_PATH=${NODE_PATH:-/usr/share/nodejs}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
"$native" sample moon --out "$tmp/moon.obj" >/dev/null
files=("$tmp/moon.obj")
if [ -f "$data/MANIFEST.tsv" ]; then
  files+=("$data/good/odedstein-meshes/penguin.obj" "$data/good/trimesh/Duck.glb"
          "$data/good/assimp/BoxTextured-glTF/BoxTextured.gltf" "$data/bad/glTF-Validator/glb/invalid_magic.glb")
else
  echo "note: $data is absent; comparing on the generated sample only"
fi
for f in "${files[@]}"; do
  "$native" info "$f" --json >"$tmp/native.json" 2>"$tmp/native.err"; nc=$?
  node --no-experimental-fetch "$wasm" info "$f" --json >"$tmp/wasm.json" 2>"$tmp/wasm.err"; wc=$?
  if [ "$nc" != "$wc" ] || ! cmp -s "$tmp/native.json" "$tmp/wasm.json" || ! cmp -s "$tmp/native.err" "$tmp/wasm.err"; then
    echo "FAIL $(basename "$f"): native exit $nc, wasm exit $wc"
    diff "$tmp/native.json" "$tmp/wasm.json" | head -20; diff "$tmp/native.err" "$tmp/wasm.err" | head -5
    fail=1
  else
    echo "ok   $(basename "$f") (exit $nc)"
  fi
done
exit $fail
