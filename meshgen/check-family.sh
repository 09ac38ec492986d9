#!/bin/sh
# check-family.sh: acceptance checks for a meshgen family folder (or single OFF files).
#
#   meshgen/check-family.sh [options] DIR        DIR/index.tsv + DIR/level*.off
#   meshgen/check-family.sh [options] FILE.off ...
# options:
#   --euler E        Euler characteristic of every mesh (1 disk/concave, 2 sphere)
#   --loops L        boundary loops (mesh-info), e.g. 1 disk, 0 sphere
#   --circle         boundary vertices at radius 1 within 1e-12, all z = 0
#   --sphere         all vertices at radius 1 within 1e-12, faces oriented outwards
#   --planar         all z = 0, faces counter-clockwise
#   --min-angle A    smallest angle >= A degrees
#   --ratio LO HI    consecutive-level mean edge length ratio in [LO, HI] (families)
#   --mesh-info BIN  validator (default $BUILD/bin/mesh-info, BUILD defaults to build;
#                    skipped with a note when absent)
# Prints one line per mesh and check; exits 1 on the first failed family/file set.
set -u
BUILD=${BUILD:-build}
MI="$BUILD/bin/mesh-info"
EULER="" LOOPS="" CIRCLE=0 SPHERE=0 PLANAR=0 MINANG="" RLO="" RHI=""
while [ $# -gt 0 ]; do
    case $1 in
        --euler) EULER=$2; shift 2 ;;
        --loops) LOOPS=$2; shift 2 ;;
        --circle) CIRCLE=1; PLANAR=1; shift ;;
        --sphere) SPHERE=1; shift ;;
        --planar) PLANAR=1; shift ;;
        --min-angle) MINANG=$2; shift 2 ;;
        --ratio) RLO=$2; RHI=$3; shift 3 ;;
        --mesh-info) MI=$2; shift 2 ;;
        -*) echo "check-family.sh: unknown option $1" >&2; exit 2 ;;
        *) break ;;
    esac
done
[ $# -ge 1 ] || { echo "usage: check-family.sh [options] DIR | FILE.off ..." >&2; exit 2; }

fail=0
bad() { echo "  FAIL $*"; fail=1; nbad=$((nbad + 1)); }
nbad=0

# Geometry checks straight from the OFF text (awk doubles; %.17g parses exactly).
geom() {  # file -> key value lines
    awk -v circle="$CIRCLE" -v sphere="$SPHERE" -v planar="$PLANAR" '
    function abs(x) { return x < 0 ? -x : x }
    BEGIN { iv = 0; jf = 0; ng = 0; gap = 0; badorient = 0; state = 0 }
    /^[ \t]*#/ || NF == 0 { next }
    state == 0 { if ($1 != "OFF") { print "error not_OFF"; exit 1 } state = 1; if (NF > 1) { nv = $2; nf = $3; state = 2 } next }
    state == 1 { nv = $1; nf = $2; state = 2; next }
    state == 2 && iv < nv { X[iv] = $1; Y[iv] = $2; Z[iv] = $3; iv++; next }
    state == 2 {
        if ($1 != 3) { print "error non_triangle"; exit 1 }
        a = $2; b = $3; c = $4
        ux = X[b]-X[a]; uy = Y[b]-Y[a]; uz = Z[b]-Z[a]
        vx = X[c]-X[a]; vy = Y[c]-Y[a]; vz = Z[c]-Z[a]
        nx = uy*vz - uz*vy; ny = uz*vx - ux*vz; nz = ux*vy - uy*vx
        if (planar && nz <= 0) badorient++
        if (sphere && nx*(X[a]+X[b]+X[c]) + ny*(Y[a]+Y[b]+Y[c]) + nz*(Z[a]+Z[b]+Z[c]) <= 0) badorient++
        e[a < b ? a " " b : b " " a]++; e[b < c ? b " " c : c " " b]++; e[a < c ? a " " c : c " " a]++
        gap += abs(a-b) + abs(b-c) + abs(a-c); ng += 3
        jf++; next
    }
    END {
        if (iv != nv || jf != nf) { print "error truncated"; exit 1 }
        maxz = 0; for (i = 0; i < nv; i++) if (abs(Z[i]) > maxz) maxz = abs(Z[i])
        dev = 0
        if (sphere) for (i = 0; i < nv; i++) { r = sqrt(X[i]^2 + Y[i]^2 + Z[i]^2); if (abs(r-1) > dev) dev = abs(r-1) }
        nb = 0
        if (circle) for (k in e) if (e[k] == 1) { split(k, p, " "); for (j = 1; j <= 2; j++) {
            r = sqrt(X[p[j]]^2 + Y[p[j]]^2); if (abs(r-1) > dev) dev = abs(r-1) } nb++ }
        printf "nv %d\nnf %d\nmax_abs_z %.3g\nradius_dev %.3g\nbad_orientation %d\nboundary_edges %d\nmean_index_gap %.6g\n", nv, nf, maxz, dev, badorient, nb, (ng ? gap/ng : 0)
    }' "$1"
}

val() { printf '%s\n' "$1" | awk -v k="$2" '$1 == k { print $2; exit }'; }

check_file() {  # file [index nv ne nf] -> prints, sets fail
    f=$1
    nbad0=$nbad
    g=$(geom "$f") || { bad "$f: $(val "$g" error)"; return; }
    nv=$(val "$g" nv)
    line="$f: nv $nv"
    if [ -x "$MI" ]; then
        if ! m=$("$MI" "$f" 2>&1); then bad "$f: mesh-info rejects it: $(printf '%s' "$m" | tail -1)"; return; fi
        eu=$(val "$m" euler); lo=$(val "$m" boundary_loops); amin=$(val "$m" angle_min_deg)
        line="$line ne $(val "$m" ne) nf $(val "$m" nf) euler $eu loops $lo h_mean $(val "$m" h_mean) angle_min $amin"
        [ -n "$EULER" ] && [ "$eu" != "$EULER" ] && bad "$f: Euler characteristic $eu, expected $EULER"
        [ -n "$LOOPS" ] && [ "$lo" != "$LOOPS" ] && bad "$f: $lo boundary loops, expected $LOOPS"
        if [ -n "${2:-}" ]; then
            [ "$nv $(val "$m" ne) $(val "$m" nf)" = "$2 $3 $4" ] || bad "$f: counts differ from index.tsv ($2 $3 $4)"
        fi
    else
        amin=${5:-}
        line="$line (no mesh-info at $MI: validator checks skipped)"
        if [ -n "$EULER" ] && [ -n "${2:-}" ]; then
            [ $(($2 - $3 + $4)) = "$EULER" ] || bad "$f: Euler characteristic $(($2 - $3 + $4)) (index.tsv), expected $EULER"
        fi
    fi
    if [ -n "$MINANG" ] && [ -n "$amin" ]; then
        awk -v a="$amin" -v m="$MINANG" 'BEGIN { exit !(a >= m) }' || bad "$f: min angle $amin < $MINANG degrees"
    fi
    [ "$(val "$g" bad_orientation)" = 0 ] || bad "$f: $(val "$g" bad_orientation) faces with wrong orientation"
    if [ "$PLANAR" = 1 ]; then
        [ "$(val "$g" max_abs_z)" = 0 ] || bad "$f: planar mesh with z != 0"
    fi
    if [ "$CIRCLE" = 1 ] || [ "$SPHERE" = 1 ]; then
        d=$(val "$g" radius_dev)
        awk -v d="$d" 'BEGIN { exit !(d <= 1e-12) }' || bad "$f: vertex radius off by $d (> 1e-12)"
        line="$line radius_dev $d"
    fi
    gap=$(val "$g" mean_index_gap)
    # Space-filling-curve order: the mean index gap along edges is about
    # 1-1.4 sqrt(nv) in Hilbert order, about nv/3 in a random order.
    if [ "$nv" -ge 1000 ]; then
        awk -v g="$gap" -v n="$nv" 'BEGIN { exit !(g < 4 * sqrt(n)) }' || bad "$f: mean edge index gap $gap > 4 sqrt(nv): vertices not in space-filling-curve order"
    fi
    if [ "$nbad" = "$nbad0" ]; then echo "  ok $line index_gap $gap"; else echo "  FAIL $line index_gap $gap"; fi
}

if [ -d "$1" ]; then
    dir=$1
    [ -f "$dir/index.tsv" ] || { echo "  FAIL $dir/index.tsv missing"; exit 1; }
    hdr=$(head -1 "$dir/index.tsv")
    want=$(printf 'level\th_target\tnv\tne\tnf\teuler\th_mean\th_max\tangle_min_deg\tangle_max_deg\tobtuse_fraction\tseconds')
    [ "$hdr" = "$want" ] || bad "$dir/index.tsv: unexpected header"
    prev=""
    tail -n +2 "$dir/index.tsv" > "${TMPDIR:-/tmp}/cf.$$"
    while IFS='	' read -r lev ht nv ne nf eu hm hx amin amax obt secs; do
        [ -f "$dir/level$lev.off" ] || { bad "$dir/level$lev.off missing"; continue; }
        check_file "$dir/level$lev.off" "$nv" "$ne" "$nf" "$amin"
        if [ -n "$prev" ] && [ -n "$RLO" ]; then
            r=$(awk -v a="$prev" -v b="$hm" 'BEGIN { printf "%.4f", a / b }')
            awk -v r="$r" -v lo="$RLO" -v hi="$RHI" 'BEGIN { exit !(r >= lo && r <= hi) }' \
                && echo "  ok $dir: h_mean ratio level $((lev - 1))/$lev = $r" \
                || bad "$dir: h_mean ratio level $((lev - 1))/$lev = $r outside [$RLO, $RHI]"
        fi
        prev=$hm
    done < "${TMPDIR:-/tmp}/cf.$$"
    rm -f "${TMPDIR:-/tmp}/cf.$$"
else
    for f in "$@"; do check_file "$f"; done
fi
exit $fail
