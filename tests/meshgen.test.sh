#!/bin/sh
# meshgen.test.sh: quick checks of meshgen (issue 3): small families of every shape (validator,
# Euler characteristic, radii, min angle, edge-length ratios, orientation, vertex order),
# byte-identical reruns, polygon files, the curved-boundary projection, and the error cases
# (exit status, one-line message, no output left behind).  BUILD defaults to build.
set -u
cd "$(dirname "$0")/.." || exit 1
BUILD=${BUILD:-build}
MG=$BUILD/bin/meshgen
MI=$BUILD/bin/mesh-info
CF=meshgen/check-family.sh
[ -x "$MG" ] || { echo "meshgen.test.sh: $MG not built (make $MG)"; exit 1; }
T=$(mktemp -d "${TMPDIR:-/tmp}/meshgen-test.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT
fails=0
pass() { echo "ok   $*"; }
fail() { echo "FAIL $*"; fails=$((fails + 1)); }
if [ -x "$MI" ]; then echo "validator: $MI"; else echo "note: $MI not built: validator checks skipped"; fi

# ------------------------------------------------------------------ small families
fam() {  # name "check options" meshgen-args...
    name=$1 chk=$2; shift 2
    if ! "$MG" "$@" -o "$T/$name" 2> "$T/$name.err"; then fail "family $name: meshgen $*: $(cat "$T/$name.err")"; return; fi
    # shellcheck disable=SC2086
    if BUILD=$BUILD sh "$CF" $chk --ratio 1.8 2.2 "$T/$name" > "$T/$name.log" 2>&1; then
        pass "family $name (meshgen $*): $(grep -c '^  ok' "$T/$name.log") checks [$chk, h_mean ratio in [1.8, 2.2]]"
        sed -n 's/^  ok \([^:]*\): nv \([0-9]*\).*angle_min \([0-9.]*\).*/       \1: nv \2, min angle \3/p' "$T/$name.log"
    else
        fail "family $name (meshgen $*):"; sed 's/^/       /' "$T/$name.log"
    fi
}
fam disk        "--circle --euler 1 --loops 1 --min-angle 20" disk --levels 3 --h0 0.3
fam concave     "--planar --euler 1 --loops 1 --min-angle 20" concave --levels 3 --h0 0.3
fam sphere      "--sphere --euler 2 --loops 0"                sphere --levels 3 --h0 0.4
fam sphere-reg  "--sphere --euler 2 --loops 0"                sphere --style regular --levels 3 --h0 0.3
fam disk-lloyd  "--circle --euler 1 --loops 1 --min-angle 20" disk --style lloyd --levels 2 --h0 0.3
fam disk-lat    "--circle --euler 1 --loops 1 --min-angle 20" disk --style lattice --levels 3 --h0 0.2
fam concave-lat "--planar --euler 1 --loops 1 --min-angle 20" concave --style lattice --levels 3 --h0 0.2
fam sphere-fib  "--sphere --euler 2 --loops 0 --min-angle 30" sphere --style fibonacci --levels 3 --h0 0.3

# ------------------------------------------------------------------ format
f=$T/disk/level0.off
if [ "$(sed -n 1p "$f")" = OFF ] && [ "$(sed -n 2p "$f" | awk '{print NF, $3}')" = "3 0" ] &&
   awk 'NR > 2 && NF == 3 && $3 != "0" { exit 1 } NR > 2 && NF == 4 && ($1 != 3 || $2 > $3 || $2 > $4) { exit 1 }' "$f"; then
    pass "OFF format: header, counts, planar z written as 0, faces '3 a b c' with the smallest index first"
else
    fail "OFF format of $f"
fi
if [ "$(awk -F'\t' 'NF != 12 { n++ } END { print n + 0 }' "$T/disk/index.tsv")" = 0 ]; then
    pass "index.tsv: 12 tab-separated columns on every line"
else
    fail "index.tsv: wrong column count"
fi

# ------------------------------------------------------------------ determinism
same=1
for name in disk concave sphere sphere-reg disk-lloyd disk-lat concave-lat sphere-fib; do
    case $name in
        disk) a="disk --levels 3 --h0 0.3" ;; concave) a="concave --levels 3 --h0 0.3" ;;
        sphere) a="sphere --levels 3 --h0 0.4" ;; sphere-reg) a="sphere --style regular --levels 3 --h0 0.3" ;;
        disk-lloyd) a="disk --style lloyd --levels 2 --h0 0.3" ;;
        disk-lat) a="disk --style lattice --levels 3 --h0 0.2" ;; concave-lat) a="concave --style lattice --levels 3 --h0 0.2" ;;
        sphere-fib) a="sphere --style fibonacci --levels 3 --h0 0.3" ;;
    esac
    # shellcheck disable=SC2086
    "$MG" $a -o "$T/$name.again" || { same=0; continue; }
    for f in "$T/$name"/level*.off; do cmp -s "$f" "$T/$name.again/${f##*/}" || { same=0; echo "       differs: $f"; }; done
    cut -f1-11 "$T/$name/index.tsv" > "$T/i1"; cut -f1-11 "$T/$name.again/index.tsv" > "$T/i2"
    cmp -s "$T/i1" "$T/i2" || { same=0; echo "       index.tsv differs: $name"; }
done
[ $same = 1 ] && pass "rerun of every family: byte-identical OFF files (cmp), index.tsv identical but for seconds" \
    || fail "reruns differ"
# Lloyd visits vertices in handle order: by creation (time stamps), never by heap address, which
# moves with the length of the -o path (the old meshgen gave 3 different level 2 meshes for the
# 4 path lengths below)
ll=""
for n in 1 20 40 200; do
    d=$T/ll$(printf "%${n}s" | tr ' ' y)
    "$MG" disk --style lloyd --levels 3 --h0 0.3 -o "$d" > /dev/null 2>&1 || { ll="meshgen failed"; break; }
    [ -z "$ll" ] && ll=$d/level2.off
    cmp -s "$ll" "$d/level2.off" || { ll="level 2 differs with an -o path $n characters long"; break; }
done
case $ll in */level2.off) "$MG" disk --style lloyd --h 0.075 -o "$T/ll2.off" > /dev/null 2>&1 && cmp -s "$T/ll2.off" "$ll" ||
        ll="--h 0.075 differs from level 2 of --levels 3 --h0 0.3" ;; esac
case $ll in */level2.off) pass "lloyd: the same level 2 with -o paths of 4 lengths and from --h alone (no heap-address order)" ;;
    *) fail "lloyd: $ll (handles compared by address?)" ;; esac
same=1
"$MG" disk --h 0.15 -o "$T/d1.off" && cmp -s "$T/d1.off" "$T/disk/level1.off" || same=0
"$MG" sphere --h 0.2 -o "$T/s1.off" && cmp -s "$T/s1.off" "$T/sphere/level1.off" || same=0
"$MG" sphere --style regular --h 0.15 -o "$T/r1.off" && cmp -s "$T/r1.off" "$T/sphere-reg/level1.off" || same=0
"$MG" concave --style lattice --h 0.1 -o "$T/l1.off" && cmp -s "$T/l1.off" "$T/concave-lat/level1.off" || same=0
"$MG" sphere --style fibonacci --h 0.15 -o "$T/f1.off" && cmp -s "$T/f1.off" "$T/sphere-fib/level1.off" || same=0
# the Fibonacci sphere has the point count round(8 pi / (sqrt(3) h^2)): 645 at h = 0.15
[ "$(sed -n 2p "$T/f1.off" | cut -d' ' -f1)" = 645 ] || { same=0; echo "       fibonacci h = 0.15: $(sed -n 2p "$T/f1.off")"; }
"$MG" disk --style lattice --jitter 0 --h 0.1 -o "$T/l0.off" && ! cmp -s "$T/l0.off" "$T/disk-lat/level1.off" || same=0
[ $same = 1 ] && pass "--h h0/2 equals level 1 of the --levels family (disk, sphere, regular sphere, lattice, fibonacci); --jitter changes the lattice" \
    || fail "--h and --levels disagree"

# ------------------------------------------------------------------ polygon files
"$MG" polygon --poly meshgen/concave.poly --h 0.15 -o "$T/p.off" && cmp -s "$T/p.off" "$T/concave/level1.off" \
    && pass "meshgen/concave.poly through 'polygon' equals the built-in concave shape" \
    || fail "meshgen/concave.poly differs from concave"
cat > "$T/holes.poly" <<'EOF'
# square with two holes; outer clockwise, closing vertex repeated
outer
-1 -1
-1 1   # comment after a vertex
1 1
1 -1
-1 -1
hole
-0.6 -0.2
-0.2 -0.2
-0.2 0.2
-0.6 0.2
hole
0.3 -0.5
0.7 -0.5
0.5 0.1
EOF
if "$MG" polygon --poly "$T/holes.poly" --h 0.1 -o "$T/holes.off" 2> "$T/err" &&
   BUILD=$BUILD sh "$CF" --planar --euler -1 --loops 3 --min-angle 20 "$T/holes.off" > "$T/log"; then
    pass "polygon file with 2 holes (clockwise outer, comments, repeated closing vertex): Euler -1, 3 loops, min angle >= 20"
else
    fail "polygon with holes: $(cat "$T/err" "$T/log" 2>/dev/null)"
fi

if "$MG" polygon --poly "$T/holes.poly" --style lloyd --h 0.1 -o "$T/holesl.off" 2> "$T/err" &&
   BUILD=$BUILD sh "$CF" --planar --euler -1 --loops 3 --min-angle 20 "$T/holesl.off" > "$T/log"; then
    pass "same polygon with --style lloyd: holes stay empty (Euler -1, 3 loops), min angle >= 20"
else
    fail "polygon with holes, lloyd: $(cat "$T/err" "$T/log" 2>/dev/null)"
fi

# the lattice keeps a point only at distance >= margin * h (0.6 h) from every boundary edge:
# meshgen tests a point against the edges of its horizontal band only, so a band missing an
# edge would let a point closer than that in (or one inside a hole, which the Euler check sees)
if "$MG" polygon --poly "$T/holes.poly" --style lattice --h 0.05 -o "$T/holest.off" 2> "$T/err" &&
   BUILD=$BUILD sh "$CF" --planar --euler -1 --loops 3 "$T/holest.off" > "$T/log" &&
   dmin=$(python3 - "$T/holes.poly" "$T/holest.off" <<'PY'
import math, sys
loops = []
for ln in open(sys.argv[1]):
    ln = ln.split("#")[0].strip()
    if ln in ("outer", "hole"):
        loops.append([])
    elif ln:
        loops[-1].append(tuple(map(float, ln.split())))
segs = [(a, b) for l in loops for a, b in zip(l, l[1:] + l[:1]) if a != b]
f = open(sys.argv[2]); f.readline(); nv = int(f.readline().split()[0])
best = math.inf
for _ in range(nv):
    x, y = map(float, f.readline().split()[:2])
    d = math.inf
    for (ax, ay), (bx, by) in segs:
        ex, ey = bx - ax, by - ay
        t = min(1.0, max(0.0, ((x - ax) * ex + (y - ay) * ey) / (ex * ex + ey * ey)))
        d = min(d, math.hypot(x - ax - t * ex, y - ay - t * ey))
    if d > 1e-9:   # not a boundary sample: a lattice point
        best = min(best, d)
print("%.6f" % (best / 0.05))
PY
) && awk -v d="$dmin" 'BEGIN { exit !(d >= 0.6) }'; then
    pass "polygon with 2 holes, --style lattice: Euler -1, 3 loops, every lattice point >= 0.6 h from the boundary (closest $dmin h)"
else
    fail "polygon with holes, lattice: closest ${dmin:-?} h $(cat "$T/err" "$T/log" 2>/dev/null)"
fi

# ------------------------------------------------------------------ curved boundary
if "$MG" disk --h 0.1 --boundary-spacing 1.5 -v -o "$T/bs.off" 2> "$T/bs.err"; then
    passes=$(sed -n 's/.* passes \([0-9]*\) .*/\1/p' "$T/bs.err")
    if [ "${passes:-0}" -ge 2 ] && BUILD=$BUILD sh "$CF" --circle --euler 1 --loops 1 --min-angle 20 "$T/bs.off" > "$T/log"; then
        pass "disk with coarse boundary samples: Mesh_2 split chords, projected and remeshed ($passes passes); boundary radius within 1e-12, min angle >= 20"
    else
        fail "boundary projection: passes=$passes $(cat "$T/log")"
    fi
else
    fail "disk --boundary-spacing 1.5: $(cat "$T/bs.err")"
fi

# ------------------------------------------------------------------ errors
mkdir -p "$T/bad" && : > "$T/afile"
printf '0 0\n1 1\n1 0\n0 1\n' > "$T/bowtie.poly"
printf 'outer\n0 0\n2 0\n2 2\n0 2\nhole\n1 1\n3 1\n3 1.5\n' > "$T/cross.poly"
printf 'outer\n0 0\n2 0\n2 2\n0 2\nhole\n5 5\n6 5\n6 6\n' > "$T/outside.poly"
printf '0 0\n1 0\n' > "$T/two.poly"
printf '0 0\n1 zero\n1 1\n' > "$T/nan.poly"
printf '0 0\n1 0\n2 0\n' > "$T/flat.poly"
expect() {  # status description output-path meshgen-args...
    want=$1 what=$2 out=$3; shift 3
    "$MG" "$@" > "$T/out" 2> "$T/err"; rc=$?
    lines=$(wc -l < "$T/err"); msg=$(cat "$T/err")
    left=$(ls -A "$T/bad")
    if [ "$rc" = "$want" ] && [ "$lines" = 1 ] && case $msg in "meshgen: "*) true ;; *) false ;; esac &&
       [ ! -e "$out" ] && [ -z "$left" ]; then
        pass "$what: exit $rc, '$msg'"
    else
        fail "$what: exit $rc (want $want), $lines line(s) '$msg', output exists: $([ -e "$out" ] && echo yes || echo no), left: $left"
    fi
    rm -rf "$T/bad" && mkdir -p "$T/bad"
}
o=$T/bad/x.off
expect 2 "unknown shape"          "$o" torus --h 0.1 -o "$o"
expect 2 "unknown style"          "$o" sphere --style bumpy --h 0.1 -o "$o"
expect 2 "jitter out of range"    "$o" disk --style lattice --jitter 0.7 --h 0.1 -o "$o"
expect 1 "fibonacci over the cap" "$o" sphere --style fibonacci --h 0.0001 -o "$o"
expect 2 "unknown option"         "$o" disk --h 0.1 --frobnicate -o "$o"
expect 2 "h = 0"                  "$o" disk --h 0 -o "$o"
expect 2 "h < 0"                  "$o" disk --h -0.1 -o "$o"
expect 2 "h not a number"         "$o" disk --h abc -o "$o"
expect 2 "h = nan"                "$o" disk --h nan -o "$o"
expect 2 "h0 = 0 with --levels"   "$T/bad/f" disk --levels 3 --h0 0 -o "$T/bad/f"
expect 2 "--levels without --h0"  "$T/bad/f" disk --levels 3 -o "$T/bad/f"
expect 2 "missing -o"             "$o" disk --h 0.1
expect 2 "polygon without --poly" "$o" polygon --h 0.1 -o "$o"
expect 1 "absurd h (over the vertex cap)"            "$o" disk --h 1e-5 -o "$o"
expect 1 "absurd h for the irregular sphere"         "$o" sphere --h 1e-4 -o "$o"
expect 1 "family whose finest level is over the cap" "$T/bad/f" concave --levels 12 --h0 0.3 -o "$T/bad/f"
expect 1 "--max-vertices below the estimate"         "$o" disk --h 0.05 --max-vertices 1000 -o "$o"
expect 1 "missing polygon file"        "$o" polygon --poly "$T/none.poly" --h 0.1 -o "$o"
expect 1 "polygon file is a directory" "$o" polygon --poly "$T" --h 0.1 -o "$o"
expect 1 "self-intersecting polygon (bow-tie)"  "$o" polygon --poly "$T/bowtie.poly" --h 0.1 -o "$o"
expect 1 "hole crossing the outer boundary"     "$o" polygon --poly "$T/cross.poly" --h 0.1 -o "$o"
expect 1 "hole outside the outer boundary"      "$o" polygon --poly "$T/outside.poly" --h 0.1 -o "$o"
expect 1 "polygon with 2 vertices"              "$o" polygon --poly "$T/two.poly" --h 0.1 -o "$o"
expect 1 "polygon with a non-numeric coordinate" "$o" polygon --poly "$T/nan.poly" --h 0.1 -o "$o"
expect 1 "degenerate (collinear) polygon"       "$o" polygon --poly "$T/flat.poly" --h 0.1 -o "$o"
expect 1 "output in a missing directory"        "$T/bad/no/x.off" disk --h 0.1 -o "$T/bad/no/x.off"
expect 1 "output below a regular file"          "$T/afile/x.off" disk --h 0.1 -o "$T/afile/x.off"
expect 1 "family folder below a regular file"   "$T/afile/f" disk --levels 2 --h0 0.3 -o "$T/afile/f"
expect 1 "output path is a directory"           "$T/bad/none" disk --h 0.1 -o "$T/bad"
expect 1 "output under /proc"                   "/proc/meshgen-test.off" disk --h 0.1 -o /proc/meshgen-test.off

# issue 10: hostile inputs (FIFO/device polygon files, tiny angles, underflowing h)
mkfifo "$T/fifo.poly"
expect 1 "polygon file is a FIFO (used to block forever)" "$o" polygon --poly "$T/fifo.poly" --h 0.1 -o "$o"
expect 1 "polygon file is a device"     "$o" polygon --poly /dev/zero --h 0.1 -o "$o"
expect 1 "h = 1e-320 (subnormal: over the cap, not 'not finite')" "$o" disk --h 1e-320 -o "$o"
"$MG" disk --h 1e-320 -o "$o" 2>&1 | grep -q "over the cap" || fail "--h 1e-320: want the cap message"
expect 2 "h = 1e-400 (underflows to 0)" "$o" disk --h 1e-400 -o "$o"
# a polygon with a tiny angle passed the area/perimeter estimate and grew ~30 MB/s without
# end; now the refinement stops past 10x the estimate: one line, fast, bounded memory
printf 'outer\n0 0\n1 0\n0.5 1e-12\n' > "$T/thin.poly"
printf 'outer\n0 0\n1 0\n0.5 1e-6\n' > "$T/thin6.poly"
for p in thin thin6; do
    t0=$(date +%s)
    ( ulimit -v 600000; exec timeout 60 "$MG" polygon --poly "$T/$p.poly" --h 0.1 -o "$o" ) > "$T/out" 2> "$T/err"; rc=$?
    t1=$(date +%s)
    if [ "$rc" = 1 ] && [ "$(wc -l < "$T/err")" = 1 ] && grep -q "tiny angle" "$T/err" && [ ! -e "$o" ]; then
        pass "$p.poly: refused in $((t1 - t0)) s under ulimit -v 600000: $(cat "$T/err")"
    else
        fail "$p.poly: exit $rc (want 1, one line, under 600 MB), $(head -c 300 "$T/err")"
    fi
done
expect 1 "thin polygon with an explicit --max-vertices" "$o" polygon --poly "$T/thin.poly" --h 0.1 --max-vertices 20000 -o "$o"

# interrupted run: SIGTERM mid-mesh removes the temporary file
mkdir -p "$T/sig"
"$MG" sphere --h 0.012 -o "$T/sig/x.off" 2> /dev/null &
pid=$!
sleep 1
kill -TERM "$pid" 2> /dev/null
wait "$pid" 2> /dev/null; rc=$?
if [ "$rc" -ne 0 ] && [ -z "$(ls -A "$T/sig")" ]; then
    pass "SIGTERM during meshing: exit $rc, no file left in the output folder"
else
    fail "SIGTERM: exit $rc, left: $(ls -A "$T/sig")"
fi

if [ "$fails" -eq 0 ]; then echo "meshgen.test.sh: all checks passed"; else echo "meshgen.test.sh: $fails check(s) failed"; fi
[ "$fails" -eq 0 ]
