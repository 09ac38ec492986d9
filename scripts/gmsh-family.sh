#!/bin/sh
# gmsh-family.sh: a mesh family from a gmsh .geo file, level by level (the generator of the
# gmsh-* families in cases/families.tsv).
#
#   scripts/gmsh-family.sh GEO [--algo A] [--format F] --h0 H0 --levels N -o DIR
#
# Level l is `gmsh -2 GEO -setnumber h H0/2^l -algo A -nt 1 -format F`: the .geo file's
# characteristic length h is halved from level to level.  Writes DIR/level<l>.msh (read
# directly by the library: core/src/mesh_io_msh.c) and DIR/index.tsv (level, h_target,
# mesh-info's statistics, seconds).  A = front2d (gmsh's default Frontal-Delaunay) or del2d
# (Delaunay) or any other gmsh -algo value; F = msh41 (default) or msh22.  gmsh runs on one
# thread, so the files are byte-identical from run to run.  The family is written into a
# temporary folder next to DIR and renamed onto DIR at the end: an interrupted run leaves
# the old family (or none), never a partial one.
# Environment: GMSH (default gmsh), MESH_INFO (default $BUILD/bin/mesh-info, BUILD=build).
set -u
GMSH=${GMSH:-gmsh}
MESH_INFO=${MESH_INFO:-${BUILD:-build}/bin/mesh-info}
GEO="" ALGO=front2d FORMAT=msh41 H0="" LEVELS="" OUT=""
die() { echo "gmsh-family.sh: $*" >&2; exit "${2:-1}"; }
while [ $# -gt 0 ]; do
    case $1 in
        --algo) [ $# -ge 2 ] || die "--algo needs a value" 2; ALGO=$2; shift 2 ;;
        --format) [ $# -ge 2 ] || die "--format needs a value" 2; FORMAT=$2; shift 2 ;;
        --h0) [ $# -ge 2 ] || die "--h0 needs a value" 2; H0=$2; shift 2 ;;
        --levels) [ $# -ge 2 ] || die "--levels needs a value" 2; LEVELS=$2; shift 2 ;;
        -o) [ $# -ge 2 ] || die "-o needs a value" 2; OUT=$2; shift 2 ;;
        -h|--help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
        -*) die "unknown option $1" 2 ;;
        *) [ -z "$GEO" ] || die "unexpected argument $1" 2; GEO=$1; shift ;;
    esac
done
[ -n "$GEO" ] && [ -n "$H0" ] && [ -n "$LEVELS" ] && [ -n "$OUT" ] || die "usage: gmsh-family.sh GEO [--algo A] [--format F] --h0 H0 --levels N -o DIR" 2
[ -f "$GEO" ] || die "$GEO: no such .geo file"
case $LEVELS in ''|*[!0-9]*) die "--levels must be a positive integer" 2 ;; esac
[ "$LEVELS" -ge 1 ] || die "--levels must be a positive integer" 2
awk -v h="$H0" 'BEGIN { exit !(h + 0 > 0 && h == h + 0) }' || die "--h0 must be a positive number, got '$H0'" 2
case $FORMAT in msh41|msh22) ;; *) die "--format must be msh41 or msh22" 2 ;; esac
command -v "$GMSH" > /dev/null 2>&1 || die "$GMSH not found (scripts/deps.sh base installs Debian's gmsh)"
[ -x "$MESH_INFO" ] || die "$MESH_INFO not found (make all)"

parent=$(dirname "$OUT")
mkdir -p "$parent" || die "cannot create $parent"
TMP=$(mktemp -d "$parent/.$(basename "$OUT").tmp.XXXXXX") || die "cannot create a temporary folder in $parent"
trap 'rm -rf "$TMP"' EXIT
trap 'rm -rf "$TMP"; exit 130' INT TERM HUP
now() { date +%s.%N; }
printf 'level\th_target\tnv\tne\tnf\teuler\th_mean\th_max\tangle_min_deg\tangle_max_deg\tobtuse_fraction\tseconds\n' > "$TMP/index.tsv"
l=0
while [ "$l" -lt "$LEVELS" ]; do
    h=$(awk -v h="$H0" -v l="$l" 'BEGIN { printf "%.17g", h / 2 ^ l }')
    t0=$(now)
    "$GMSH" -2 "$GEO" -setnumber h "$h" -algo "$ALGO" -nt 1 -format "$FORMAT" -v 1 -o "$TMP/level$l.msh" > "$TMP/gmsh.log" 2>&1 ||
        die "$GEO level $l (h = $h): gmsh failed: $(grep -v '^ *$' "$TMP/gmsh.log" | tail -1)"
    [ -s "$TMP/level$l.msh" ] || die "$GEO level $l: gmsh wrote no mesh"
    "$MESH_INFO" --tsv "$TMP/level$l.msh" > "$TMP/info.tsv" 2> "$TMP/info.err" ||
        die "$GEO level $l: the mesh gmsh wrote is not valid: $(cat "$TMP/info.err")"
    t=$(awk -v a="$t0" -v b="$(now)" 'BEGIN { printf "%.3f", b - a }')
    awk -F'\t' -v l="$l" -v h="$h" -v t="$t" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
        { printf "%d\t%.15g\t%s\t%s\t%s\t%s\t%.6g\t%.6g\t%.4f\t%.4f\t%.4f\t%s\n", l, h, $c["nv"], $c["ne"], $c["nf"],
          $c["euler"], $c["h_mean"], $c["h_max"], $c["angle_min_deg"], $c["angle_max_deg"], $c["obtuse_fraction"], t }' \
        "$TMP/info.tsv" >> "$TMP/index.tsv"
    l=$((l + 1))
done
rm -f "$TMP/gmsh.log" "$TMP/info.tsv" "$TMP/info.err"
chmod 755 "$TMP" && rm -rf "$OUT" && mv "$TMP" "$OUT" || die "cannot rename the family onto $OUT"
trap - EXIT INT TERM HUP
exit 0
