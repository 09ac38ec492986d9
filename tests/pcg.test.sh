#!/bin/sh
# pcg.test.sh: Jacobi-PCG on M^Id (tools/bench-pcg) agrees with the CHOLMOD solve to 1e-10
# relative for 1, 3 and 13 right-hand sides, and its iteration count does not grow under
# refinement (M^Id is a mass matrix: bounded condition number).
BUILD=${BUILD:-build}
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
fail() { echo "pcg.test.sh: FAIL: $*"; exit 1; }
[ -x "$BUILD/bin/bench-pcg" ] && [ -x "$BUILD/bin/param-mesh" ] || fail "bench-pcg / param-mesh not built"
"$BUILD/bin/param-mesh" torus --nu 24 --nv 10 -o "$T/t1.off" > /dev/null || fail "param-mesh"
"$BUILD/bin/param-mesh" torus --nu 96 --nv 40 -o "$T/t2.off" > /dev/null || fail "param-mesh"
OMP_NUM_THREADS=1 "$BUILD/bin/bench-pcg" harness/tests/data/disk_h0.3.off harness/tests/data/sphere_regular_h0.3.off \
    "$T/t1.off" "$T/t2.off" > "$T/out" 2> "$T/err" || { cat "$T/out" "$T/err"; fail "bench-pcg exit status"; }
[ "$(tail -n +2 "$T/out" | wc -l)" -eq 12 ] || { cat "$T/out"; fail "4 meshes x 3 k = 12 rows expected"; }
awk -F'\t' 'NR > 1 && !($11 + 0 <= 1e-10) { print "rel_diff " $11 " on " $1; bad = 1 } END { exit bad }' "$T/out" || fail "PCG vs direct"
i1=$(awk -F'\t' 'NR > 1 && $1 ~ /t1.off/ { print $8; exit }' "$T/out")
i2=$(awk -F'\t' 'NR > 1 && $1 ~ /t2.off/ { print $8; exit }' "$T/out")
[ "$i2" -le $((i1 + 5)) ] || fail "PCG iterations grow under 4x refinement: $i1 -> $i2"
# bad input: one line naming the file, exit 1
printf 'junk\n' > "$T/junk.off"
"$BUILD/bin/bench-pcg" "$T/junk.off" > /dev/null 2> "$T/e"; rc=$?
[ "$rc" -eq 1 ] && [ "$(wc -l < "$T/e")" -eq 1 ] && grep -q junk.off "$T/e" || { cat "$T/e"; fail "bad mesh: exit $rc"; }
echo "pcg.test.sh: ok (iterations $i1 -> $i2 under 4x refinement)"
