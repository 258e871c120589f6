#!/usr/bin/env bash
# The model limits (issue 8): a file over 256 MB or a model over 2,000,000 triangles is refused with exit 3
# and one `error: ` line that names the limit and what to try — never an out-of-memory crash. The big inputs
# are made on the fly and cheaply: sparse files (no disk blocks), an STL header that claims millions of
# triangles, an OBJ of 2,000,001 one-line faces (16 MB).
# Usage: limits.sh SKYLANTERN TESTDATA_DIR SOURCE_DIR
set -u
cli=$1
fail=0
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
check() {  # check NAME EXPECTED_CODE PATTERN COMMAND...: exit code, one error line, the line matches PATTERN
  local name=$1 expected=$2 pattern=$3; shift 3
  "$@" >"$tmp/out" 2>"$tmp/err"; local code=$?
  if [ "$code" != "$expected" ]; then
    echo "FAIL $name: exit $code, expected $expected"; head -c 2000 "$tmp/err"; fail=1; return
  fi
  if [ "$(wc -l <"$tmp/err")" != 1 ] || ! grep -q '^error: ' "$tmp/err"; then
    echo "FAIL $name: stderr must be one line starting 'error: ', got:"; head -c 2000 "$tmp/err"; fail=1; return
  fi
  if ! grep -Eq -- "$pattern" "$tmp/err"; then
    echo "FAIL $name: the error does not match /$pattern/:"; cat "$tmp/err"; fail=1; return
  fi
  echo "ok   $name: $(cut -c1-160 "$tmp/err")"
}

# A 300 MB file (sparse): refused from its size, before it is read.
truncate -s 300M "$tmp/huge.obj"
check file-over-256MB-info 3 "300 MB, over .*limit of 256 MB; simplify" "$cli" info "$tmp/huge.obj"
check file-over-256MB-design 3 "300 MB, over .*limit of 256 MB; simplify" "$cli" design "$tmp/huge.obj" --out "$tmp/o"
# Just over the limit: 256 MB + 1 byte.
truncate -s $(( (256 << 20) + 1 )) "$tmp/edge.stl"
check file-just-over-256MB 3 "257 MB, over .*limit of 256 MB" "$cli" info "$tmp/edge.stl"

# A binary STL of 3,000,000 triangles (150 MB, sparse: the records are zeros): the count is over the limit.
stl_header() {  # stl_header FILE COUNT: an 80-byte header and the little-endian triangle count
  head -c 80 /dev/zero >"$1"
  printf "$(printf '\\x%02x\\x%02x\\x%02x\\x%02x' $(( $2 & 255 )) $(( ($2 >> 8) & 255 )) $(( ($2 >> 16) & 255 )) \
    $(( ($2 >> 24) & 255 )))" >>"$1"
}
stl_header "$tmp/three-million.stl" 3000000
truncate -s $(( 84 + 50 * 3000000 )) "$tmp/three-million.stl"
check stl-3M-triangles 3 "3,000,000 triangles, over .*limit of 2,000,000; simplify" "$cli" info "$tmp/three-million.stl"
# The same header on a file that stops after it: the file is truncated (and nothing is allocated for 3M).
stl_header "$tmp/claims.stl" 3000000
check stl-header-claims-3M 3 "declares 3000000 triangles.*truncated" "$cli" info "$tmp/claims.stl"
# A header claiming 4 billion triangles in a 84-byte file.
stl_header "$tmp/claims-max.stl" 4294967295
check stl-header-claims-4G 3 "truncated" "$cli" design "$tmp/claims-max.stl" --out "$tmp/o"

# An OBJ with 2,000,001 faces (3 vertices, 16 MB): over the limit while reading, long before intake.
{ printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\n'; yes 'f 1 2 3' | head -n 2000001; } >"$tmp/many-faces.obj"
check obj-2M-faces 3 "over .*limit of 2,000,000; simplify" "$cli" design "$tmp/many-faces.obj" --out "$tmp/o"
# 1,000,001 quads are 2,000,002 triangles: the limit counts triangles, not polygons.
{ printf 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n'; yes 'f 1 2 3 4' | head -n 1000001; } >"$tmp/many-quads.obj"
check obj-1M-quads 3 "over .*limit of 2,000,000; simplify" "$cli" info "$tmp/many-quads.obj"

# PLY and OFF headers that declare millions of faces.
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 3000000\nproperty list uchar int vertex_indices\nend_header\n' >"$tmp/many.ply"
truncate -s $(( 200 + 36 + 13 * 3000000 )) "$tmp/many.ply"
check ply-3M-faces 3 "3,000,000 triangles, over .*limit of 2,000,000; simplify" "$cli" info "$tmp/many.ply"
{ printf 'OFF\n3 3000000 0\n0 0 0\n1 0 0\n0 1 0\n'; yes '3 0 1 2' | head -n 3000000; } >"$tmp/many.off"
check off-3M-faces 3 "3,000,000 triangles, over .*limit of 2,000,000; simplify" "$cli" info "$tmp/many.off"

# (Exactly 2,000,000 triangles still reads: io_test Limits.ObjOverTheTriangleLimitIsRefusedWhileReading.)
exit $fail
