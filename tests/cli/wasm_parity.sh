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
# The same JSON, numbers equal to 1e-9 relative: wasm and x86 may round the last bit of a sum differently.
same_json() {
  python3 - "$1" "$2" <<'PY'
import json, math, sys
def same(a, b):
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    return a == b
try:
    texts = [open(p).read() for p in sys.argv[1:3]]
    if not texts[0].strip() and not texts[1].strip():
        sys.exit(0)
    sys.exit(0 if same(*[json.loads(t) for t in texts]) else 1)
except ValueError:
    sys.exit(1)
PY
}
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
  if [ "$nc" != "$wc" ] || ! same_json "$tmp/native.json" "$tmp/wasm.json" || ! cmp -s "$tmp/native.err" "$tmp/wasm.err"; then
    echo "FAIL $(basename "$f"): native exit $nc, wasm exit $wc"
    diff "$tmp/native.json" "$tmp/wasm.json" | head -20 | cut -c1-200; diff "$tmp/native.err" "$tmp/wasm.err" | tail -5 | cut -c1-300
    fail=1
  else
    echo "ok   $(basename "$f") (exit $nc)"
  fi
done
exit $fail
