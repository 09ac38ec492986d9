#!/bin/sh
# families.test.sh: the mesh families (issue 9): cases/families.tsv and scripts/families.py
# (validation, one-line errors), mesh-quality's statistics on meshes with known values, the
# gmsh families (gmsh-family.sh: byte-identical reruns, MSH 4.1 and 2.2 read directly, disk
# boundary exactly on the circle, concave.geo = meshgen/concave.poly), scripts/mkmeshes.sh
# --check on a gmsh and a meshgen family, and a harness run on an .msh mesh.
set -u
cd "$(dirname "$0")/.." || exit 1
BUILD=${BUILD:-build}
MQ=$BUILD/bin/mesh-quality
MI=$BUILD/bin/mesh-info
H=$BUILD/bin/harness
PY=${PYTHON:-python3}
T=$(mktemp -d "${TMPDIR:-/tmp}/families-test.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT
fails=0
pass() { echo "ok   $*"; }
fail() { echo "FAIL $*"; fails=$((fails + 1)); }
for b in "$MQ" "$MI" "$H" "$BUILD/bin/meshgen"; do [ -x "$b" ] || { echo "families.test.sh: $b not built"; exit 1; }; done

# ------------------------------------------------------------------ the family file
"$PY" scripts/families.py check && pass "cases/families.tsv is valid" || fail "cases/families.tsv"
[ "$("$PY" scripts/families.py list --set gate | tr '\n' ' ')" = "disk concave sphere " ] &&
    pass "gate set = disk concave sphere (results/baseline.tsv's families)" || fail "gate set changed"
for s in default full; do
    np=$("$PY" scripts/families.py list --set $s | while read -r f; do "$PY" scripts/families.py get "$f" domain; done | sort | uniq -c | tr -s ' ' | tr '\n' ',')
    case $np in *" 2 concave,"*" 2 disk,"*" 2 sphere,"*|*" "[3-9]" concave,"*" "[3-9]" disk,"*" "[2-9]" sphere,"*)
        pass "set $s: at least two families per domain ($np)" ;;
        *) fail "set $s: $np" ;;
    esac
done
printf 'disk\tdisk\tcgal\tdefault\tmeshgen disk --h0 0.3\nx\tdisk\tcgal\tfull\t-\n' > "$T/dup.tsv"
printf 'x\tcube\tcgal\tfull\t-\n' > "$T/dom.tsv"
printf 'x\tdisk\tcgal\tweekly\t-\n' > "$T/set.tsv"
printf 'disk\tdisk\tcgal\tfull\n' > "$T/cols.tsv"
for c in "dup.tsv:defined twice" "dom.tsv:unknown domain 'cube'" "set.tsv:sets must be" "cols.tsv:4 tab-separated fields"; do
    f=${c%%:*} want=${c#*:}
    { grep -v '^#' cases/families.tsv | head -2; cat "$T/$f"; } > "$T/bad.tsv"
    "$PY" scripts/families.py check --file "$T/bad.tsv" 2> "$T/err"; rc=$?
    if [ "$rc" = 1 ] && [ "$(wc -l < "$T/err")" = 1 ] && grep -q "$T/bad.tsv:[0-9]*: .*$want" "$T/err"; then
        pass "bad family file ($f): $(cat "$T/err")"
    else
        fail "bad family file ($f): exit $rc: $(cat "$T/err")"
    fi
done

# ------------------------------------------------------------------ mesh-quality, known values
# regular hexagon fan: 6 equilateral triangles, the interior edges are rhombus diagonals
awk 'BEGIN { print "OFF"; print "7 6 0"; print "0 0 0"
             for (k = 0; k < 6; k++) printf "%.17g %.17g 0\n", cos(k * atan2(0, -1) / 3), sin(k * atan2(0, -1) / 3)
             for (k = 0; k < 6; k++) printf "3 0 %d %d\n", k + 1, (k + 1) % 6 + 1 }' > "$T/hex.off"
# two obtuse triangles across the long diagonal of a rhombus: one non-Delaunay interior edge
printf 'OFF\n4 2 0\n0 0 0\n2 0 0\n1 0.3 0\n1 -0.3 0\n3 0 1 2\n3 1 0 3\n' > "$T/kite.off"
"$MQ" --header "$T/hex.off" "$T/kite.off" > "$T/q.tsv" || fail "mesh-quality failed: $(cat "$T/q.tsv")"
row() { awk -F'\t' -v r="$1" -v c="$2" 'NR == 1 { for (i = 1; i <= NF; i++) k[$i] = i } NR == r + 1 { print $k[c] }' "$T/q.tsv"; }
hexv="$(row 1 angle_min) $(row 1 angle_max) $(row 1 obtuse_frac) $(row 1 angle_dev) $(row 1 par_dev) $(row 1 par_frac) $(row 1 valence6_frac) $(row 1 valence_hist) $(row 1 nondelaunay_frac)"
[ "$hexv" = "60.0000 60.0000 0.0000 0.0000 0.0000 1.0000 1.0000 6:1 0.0000" ] &&
    pass "mesh-quality, hexagon fan: angles 60, angle_dev 0, par_dev 0, valence 6:1" || fail "mesh-quality hexagon: $hexv"
kitev="$(row 2 nondelaunay_frac) $(row 2 obtuse_frac) $(row 2 par_dev) $(row 2 valence_hist)"
[ "$kitev" = "1.0000 1.0000 0.0000 -" ] && pass "mesh-quality, obtuse rhombus: nondelaunay_frac 1, par_dev 0, no interior vertex" ||
    fail "mesh-quality rhombus: $kitev"
"$MQ" tests/data/bad/nan_coordinate.off > /dev/null 2> "$T/err"; rc=$?
[ "$rc" = 1 ] && [ "$(wc -l < "$T/err")" = 1 ] && grep -q "nan_coordinate.off:.*non-finite" "$T/err" &&
    pass "mesh-quality on a bad mesh: exit 1, one line: $(cat "$T/err")" || fail "mesh-quality bad mesh: exit $rc $(cat "$T/err")"

# ------------------------------------------------------------------ concave.geo is concave.poly
awk '!/^#/ && NF >= 2 && $1 !~ /outer|hole/ { printf "%.6f %.6f\n", $1, $2 }' meshgen/concave.poly > "$T/poly.xy"
sed -n 's/^Point([0-9]*) = {\([^,]*\),\([^,]*\),.*/\1 \2/p' meshgen/gmsh/concave.geo | awk '{ printf "%.6f %.6f\n", $1, $2 }' > "$T/geo.xy"
[ -s "$T/poly.xy" ] && cmp -s "$T/poly.xy" "$T/geo.xy" && pass "meshgen/gmsh/concave.geo has meshgen/concave.poly's $(wc -l < "$T/poly.xy") vertices, in order" ||
    fail "concave.geo and concave.poly differ: $(diff "$T/poly.xy" "$T/geo.xy" | head -4 | tr '\n' ' ')"

# ------------------------------------------------------------------ gmsh families
if command -v gmsh > /dev/null 2>&1; then
    for g in "disk:front2d:msh41:4.1" "concave:del2d:msh22:2.2"; do
        dom=${g%%:*} r=${g#*:}; algo=${r%%:*} r=${r#*:}; fmt=${r%%:*} ver=${r#*:}
        for k in 1 2; do   # the rerun makes level 0 only
            scripts/gmsh-family.sh "meshgen/gmsh/$dom.geo" --algo "$algo" --format "$fmt" --h0 0.25 --levels $((3 - k)) -o "$T/g$dom$k" > "$T/gerr" 2>&1 ||
                fail "gmsh-family.sh $dom: $(cat "$T/gerr")"
        done
        same=1
        cmp -s "$T/g${dom}1/level0.msh" "$T/g${dom}2/level0.msh" || same=0
        [ "$same" = 1 ] && pass "gmsh $dom ($algo): rerun byte-identical" || fail "gmsh $dom ($algo): reruns differ"
        [ "$(sed -n 2p "$T/g${dom}1/level0.msh" | cut -d' ' -f1)" = "$ver" ] && pass "gmsh $dom writes MSH $ver" || fail "gmsh $dom: not MSH $ver"
        "$MQ" --header "$T/g${dom}1/level0.msh" "$T/g${dom}1/level1.msh" > "$T/q.tsv" || fail "mesh-quality on gmsh $dom"
        nv0=$(row 1 nv) nv1=$(row 2 nv)
        [ "$nv1" -gt $((3 * nv0)) ] && [ "$nv1" -lt $((5 * nv0)) ] && pass "gmsh $dom: halving h: |V| $nv0 -> $nv1" || fail "gmsh $dom: |V| $nv0 -> $nv1"
        if [ "$dom" = disk ]; then
            rd="$(row 1 radius_dev) $(row 2 radius_dev)"
            awk -v a="$(row 1 radius_dev)" -v b="$(row 2 radius_dev)" 'BEGIN { exit !(a <= 2.3e-16 && b <= 2.3e-16) }' &&
                pass "gmsh disk: boundary nodes on the unit circle (max | |p| - 1 |: $rd)" || fail "gmsh disk boundary off the circle: $rd"
            ang=$(row 2 angle_min)
            awk -v a="$ang" 'BEGIN { exit !(a > 30) }' && pass "gmsh frontal disk: min angle $ang > 30" || fail "gmsh frontal disk min angle $ang"
        fi
    done
    # the harness reads .msh directly
    "$H" run --case cases/disk-pink.ini --mesh "$T/gdisk1/level1.msh" --variant full --family disk-gmsh-frontal \
        --level 1 --format tsv --header > "$T/run.tsv" 2> "$T/err" && [ "$(grep -c '^disk-pink' "$T/run.tsv")" = 1 ] &&
        pass "harness run on an MSH 4.1 mesh: $(cut -f2,5,9 "$T/run.tsv" | tail -1)" || fail "harness on .msh: $(cat "$T/err")"
    # mkmeshes.sh --check: a gmsh and a meshgen family, quality.tsv and generator.txt written
    if scripts/mkmeshes.sh --levels 2 --out "$T/mm" --check concave-gmsh-frontal sphere-fibonacci > "$T/mm.log" 2>&1 &&
       [ "$(grep -c 'check: .*ok' "$T/mm.log")" -ge 3 ] && [ "$(wc -l < "$T/mm/sphere-fibonacci/quality.tsv")" = 3 ] &&
       [ "$(cat "$T/mm/concave-gmsh-frontal/generator.txt")" = "$("$PY" scripts/families.py get concave-gmsh-frontal generator)" ]; then
        pass "mkmeshes.sh --check concave-gmsh-frontal sphere-fibonacci: quality.tsv, generator.txt, checks ok"
    else
        fail "mkmeshes.sh --check:"; sed 's/^/       /' "$T/mm.log"
    fi
    "$PY" scripts/families.py table --out "$T/fam.tsv" --levels 2 --meshes "$T/mm" --families concave-gmsh-frontal,sphere-fibonacci &&
        [ "$(head -1 "$T/fam.tsv" | cut -f1-5)" = "$(printf 'family\tdomain\tkind\tlevel\th_target')" ] && [ "$(wc -l < "$T/fam.tsv")" = 5 ] &&
        pass "families.py table: header and one row per family and level" || fail "families.py table: $(head -3 "$T/fam.tsv")"
    "$PY" scripts/families.py table --out "$T/fam2.tsv" --levels 2 --meshes "$T/mm" --families concave-gmsh-frontal,sphere-fibonacci &&
        cmp -s "$T/fam.tsv" "$T/fam2.tsv" && pass "families.py table: rerun byte-identical" || fail "families.py table reruns differ"
else
    fail "gmsh not installed (scripts/deps.sh base installs it)"
fi

[ "$fails" -eq 0 ] && echo "families.test.sh: all checks passed"
exit "$fails"
