#!/bin/sh
# cold_build.sh: issue 25 item 4's measurement, the cost of a cold build to a first run.  Clones the
# repository's committed HEAD twice into a temporary directory and runs ./run_all.sh (the default
# sweep) in each: first with an empty compiler cache (CCACHE_DIR in the temporary directory), then
# in the second clone with that cache, now warm.  The difference of the two totals is what the cold
# build costs the run (the build stage itself is only its foreground part: the rest compiles beside
# the meshing and the sweep, docs/performance.md "Cold build").  Each clone's meshes are checked
# against the committed meshgen/mesh-hashes.tsv (the meshes a build change must leave unchanged).
# Writes DIR/cold_build.tsv (temp file + rename; one header line, one row) and prints it; exits 1,
# leaving an earlier table as it was, when a run fails or a mesh differs from its committed hash.  full/REPORT.md shows
# full/results/timings/cold_build.tsv: `scripts/cold_build.sh --out full/results/timings`.
# Timings of a shared machine: take it when the machine is quiet.  Uncommitted changes are not
# measured (the clones are of HEAD).
#   scripts/cold_build.sh [--out DIR] [--keep]
#   --out DIR: where cold_build.tsv goes (default results/timings); --keep: keep the clones (the
#   directory is printed).  Environment (tests): DT2_COLD_RUN_ALL, the command run in each clone
#   instead of ./run_all.sh; DT2_COLD_HASHES, the hash table instead of meshgen/mesh-hashes.tsv.
set -u
cd "$(dirname "$0")/.." || exit 2
OUT=results/timings KEEP=0
while [ $# -gt 0 ]; do
    case "$1" in
        --out) [ $# -ge 2 ] || { echo "cold_build.sh: --out needs a directory" >&2; exit 2; }; OUT=$2; shift ;;
        --keep) KEEP=1 ;;
        -h|--help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
        *) echo "cold_build.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
    esac
    shift
done
REPO=$(pwd)
COMMIT=$(git rev-parse --short=12 HEAD 2>/dev/null) || { echo "cold_build.sh: $REPO is not a git checkout" >&2; exit 2; }
HASHES=${DT2_COLD_HASHES:-$REPO/meshgen/mesh-hashes.tsv}
[ -r "$HASHES" ] || { echo "cold_build.sh: $HASHES: cannot read the mesh hashes" >&2; exit 2; }
mkdir -p "$OUT" || { echo "cold_build.sh: cannot create $OUT" >&2; exit 1; }
TMP=$(mktemp -d "${TMPDIR:-/tmp}/dt2-cold.XXXXXX") || exit 1
[ "$KEEP" = 1 ] || trap 'rm -rf "$TMP"' EXIT
trap 'exit 130' INT TERM

# run NAME: clone HEAD into $TMP/NAME and run the default sweep there with CCACHE_DIR=$TMP/ccache;
# prints "total cpu build background waited figures_waited" (seconds) from run_all.sh's last line and
# results/timings/build.tsv
run() {
    git clone -q "$REPO" "$TMP/$1" || { echo "cold_build.sh: git clone failed" >&2; return 1; }
    ( cd "$TMP/$1" && CCACHE_DIR=$TMP/ccache ${DT2_COLD_RUN_ALL:-./run_all.sh} ) > "$TMP/$1.log" 2>&1 ||
        { tail -n 20 "$TMP/$1.log" >&2; echo "cold_build.sh: ./run_all.sh failed in the $1 clone (log: $TMP/$1.log)" >&2; return 1; }
    tot=$(tail -n 1 "$TMP/$1.log" | sed -n 's/.* = total \([0-9.]*\) s; CPU \([0-9.]*\) s .*/\1 \2/p')
    [ -n "$tot" ] || { echo "cold_build.sh: the $1 run's last line has no 'total ... s; CPU ... s'" >&2; return 1; }
    b=$(awk -F'\t' 'NR == 2 && NF == 4 { print $1, $2, $3, $4 }' "$TMP/$1/results/timings/build.tsv" 2>/dev/null)
    [ -n "$b" ] || { echo "cold_build.sh: the $1 run wrote no results/timings/build.tsv" >&2; return 1; }
    echo "$tot $b"
}

# meshes NAME: "checked identical" of the clone's meshes/<family>/<file> that the hash table lists
# (those the run wrote); names every file that differs on stderr
meshes() {
    checked=0 same=0
    while IFS="$(printf '\t')" read -r fam file sum; do
        f=$TMP/$1/meshes/$fam/$file
        [ -f "$f" ] || continue
        checked=$((checked + 1))
        if [ "$(sha256sum < "$f" | cut -c1-64)" = "$sum" ]; then same=$((same + 1))
        else echo "cold_build.sh: $1 clone: meshes/$fam/$file differs from its hash in ${HASHES##*/}" >&2; fi
    done < "$HASHES"
    echo "$checked $same"
}

echo "cold_build.sh: $COMMIT, cold run (empty compiler cache) in $TMP/cold" >&2
cold=$(run cold) || exit 1
echo "cold_build.sh: warm run (the same cache) in $TMP/warm" >&2
warm=$(run warm) || exit 1
mc=$(meshes cold) mw=$(meshes warm)
# shellcheck disable=SC2086
set -- $cold $warm $mc $mw   # words: the numbers
# $1-6 cold: total cpu build background waited figures_waited; $7-12 warm; $13-14 cold meshes; $15-16 warm
# a mesh that differs (or none checked) is a failed measurement: the earlier table stays
[ "${13}" -gt 0 ] && [ "${13}" = "${14}" ] && [ "${15}" = "${13}" ] && [ "${16}" = "${13}" ] ||
    { echo "cold_build.sh: meshes: cold ${14} of ${13}, warm ${16} of ${15} identical to ${HASHES##*/} (none checked, or some differ); $OUT/cold_build.tsv not written" >&2; exit 1; }
{
    printf 'commit\tdate_utc\tcores\tcold_total_s\tcold_cpu_s\tcold_build_s\tcold_background_s\tcold_waited_s\t'
    printf 'cold_figures_waited_s\twarm_total_s\twarm_cpu_s\twarm_build_s\tcost_s\tmeshes_checked\tmeshes_identical\n'
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$COMMIT" "$(date -u '+%Y-%m-%d %H:%M')" \
        "$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)" "$1" "$2" "$3" "$4" "$5" "$6" "$7" "$8" "$9" \
        "$(awk -v c="$1" -v w="$7" 'BEGIN { printf "%.2f", c - w }')" "${13}" "${14}"
} > "$OUT/cold_build.tsv.tmp" && mv -f "$OUT/cold_build.tsv.tmp" "$OUT/cold_build.tsv" ||
    { rm -f "$OUT/cold_build.tsv.tmp"; echo "cold_build.sh: cannot write $OUT/cold_build.tsv" >&2; exit 1; }
cat "$OUT/cold_build.tsv"
[ "$KEEP" = 1 ] && echo "cold_build.sh: clones kept in $TMP" >&2
exit 0
