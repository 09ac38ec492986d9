#!/bin/sh
# mkmeshes.sh: generate meshgen's default mesh families, printing the wall time of each.
#
#   scripts/mkmeshes.sh [--levels N] [--out DIR] [--check] [FAMILY ...]
#
# Families (meshgen/README.md explains the choices):
#   disk            meshgen disk    --h0 0.3    level 0 ~100 vertices, level 5 ~90k
#   concave         meshgen concave --h0 0.3    level 0 ~115 vertices, level 5 ~90k
#   sphere          meshgen sphere --style irregular --h0 0.4   ~160 .. ~168k
#   sphere-regular  meshgen sphere --style regular   --h0 0.3   162 .. 163842
#   disk-lloyd, concave-lloyd   --style lloyd, same h0 (not default: ~70 s each at level 5)
# Default: the first four, 6 levels, into DIR = meshes (DIR/FAMILY/level*.off + index.tsv).
# --check runs meshgen/check-family.sh on each family (validator, Euler characteristic,
# radii, min angle, edge-length ratios).
# Environment: MESHGEN (default $BUILD/bin/meshgen), BUILD (default build).
set -eu
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
MESHGEN=${MESHGEN:-$BUILD/bin/meshgen}
LEVELS=6 OUT=meshes CHECK=0
while [ $# -gt 0 ]; do
    case $1 in
        --levels) LEVELS=$2; shift 2 ;;
        --out) OUT=$2; shift 2 ;;
        --check) CHECK=1; shift ;;
        -h|--help) sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
        -*) echo "mkmeshes.sh: unknown option $1" >&2; exit 2 ;;
        *) break ;;
    esac
done
FAMS=${*:-disk concave sphere sphere-regular}
[ -x "$MESHGEN" ] || { echo "mkmeshes.sh: $MESHGEN not found (make $BUILD/bin/meshgen, or set MESHGEN)" >&2; exit 1; }

now() { date +%s.%N; }
total0=$(now)
rc=0
for fam in $FAMS; do
    case $fam in
        disk)           args="disk --h0 0.3";                      chk="--circle --euler 1 --loops 1 --min-angle 20" ;;
        concave)        args="concave --h0 0.3";                   chk="--planar --euler 1 --loops 1 --min-angle 20" ;;
        sphere)         args="sphere --style irregular --h0 0.4";  chk="--sphere --euler 2 --loops 0" ;;
        sphere-regular) args="sphere --style regular --h0 0.3";    chk="--sphere --euler 2 --loops 0" ;;
        disk-lloyd)     args="disk --style lloyd --h0 0.3";        chk="--circle --euler 1 --loops 1 --min-angle 20" ;;
        concave-lloyd)  args="concave --style lloyd --h0 0.3";     chk="--planar --euler 1 --loops 1 --min-angle 20" ;;
        *) echo "mkmeshes.sh: unknown family '$fam' (disk concave sphere sphere-regular disk-lloyd concave-lloyd)" >&2; exit 2 ;;
    esac
    t0=$(now)
    # shellcheck disable=SC2086
    "$MESHGEN" $args --levels "$LEVELS" -o "$OUT/$fam" || { echo "mkmeshes.sh: $fam: meshgen failed" >&2; exit 1; }
    t1=$(now)
    # drop levels left over from an earlier, longer run (index.tsv is the truth)
    for f in "$OUT/$fam"/level*.off; do
        l=${f##*/level}; l=${l%.off}
        case $l in *[!0-9]*|'') continue ;; esac
        [ "$l" -ge "$LEVELS" ] && rm -f "$f"
    done
    printf 'mkmeshes: %s: meshgen %s --levels %s: %.2f s wall\n' "$fam" "$args" "$LEVELS" \
        "$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')"
    awk -F'\t' 'NR == 1 { printf "  %5s %8s %8s %10s %7s %9s %9s %8s\n", "level", "h", "nv", "h_mean", "ratio", "min_ang", "max_ang", "seconds"; next }
        { r = prev ? sprintf("%.3f", prev / $7) : "-"; prev = $7
          printf "  %5d %8.5g %8d %10.5g %7s %9.3f %9.3f %8.3f\n", $1, $2, $3, $7, r, $9, $10, $12 }' "$OUT/$fam/index.tsv"
    if [ "$CHECK" = 1 ]; then
        # shellcheck disable=SC2086
        log=$(mktemp)
        if BUILD=$BUILD sh meshgen/check-family.sh $chk --ratio 1.8 2.2 "$OUT/$fam" > "$log" 2>&1; then
            echo "  check: ok ($(grep -c '^  ok' "$log") checks passed)"
        else
            sed 's/^/  /' "$log"
            echo "  check: FAILED"
            rc=1
        fi
        rm -f "$log"
    fi
done
printf "mkmeshes: total (all families%s): %.2f s wall\n" "$([ "$CHECK" = 1 ] && echo ", with checks")" "$(awk -v a="$total0" -v b="$(now)" 'BEGIN { print b - a }')"
exit $rc
