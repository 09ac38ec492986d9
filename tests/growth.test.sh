#!/bin/sh
# growth.test.sh: harness run --growth ring|edge (the boundary patch rule, dt2_tensor_opts.growth) and
# scripts/growth.py (REPORT.md's claim 2 under both rules):
#   - --growth ring is the default, bit for bit; edge grows the same patches (ngrown) but changes the
#     mean variant; a linear alpha (blue) is exact under both; a bad value is a usage error (exit 2);
#   - growth.py pairs the two sweeps: edge/ring - 1 and mean/full - 1 recomputed here from the rows.
BUILD=${BUILD:-build}
H=$BUILD/bin/harness
PY=${PYTHON:-python3}
D=harness/tests/data
T=${TMPDIR:-/tmp}/dt2_growth.$$
fail=0
trap 'rm -rf "$T"' EXIT
bad() { echo "FAIL: $*"; fail=1; }
[ -x "$H" ] || { echo "missing $H (make BUILD=$BUILD all)"; exit 1; }
mkdir -p "$T/res/growth-edge"
run() {  # growth-args... -> rows of disk-pink and disk-blue on the test disk, level 0, family disk
    "$H" run --case cases/disk-pink.ini --case cases/disk-blue.ini --mesh "$D/disk_h0.3.off" --variant all \
        --family disk --level 0 --header "$@"
}
run > "$T/default.tsv" || bad "default run failed"
run --growth ring > "$T/res/disk.tsv" || bad "--growth ring failed"
run --growth edge > "$T/res/growth-edge/disk.tsv" || bad "--growth edge failed"
noclock() { cut -f1-12,18- "$1"; }   # every column but the timings
[ "$(noclock "$T/default.tsv")" = "$(noclock "$T/res/disk.tsv")" ] || bad "--growth ring differs from the default"
awk -F'\t' 'FNR == 1 { next } FNR == NR { r[$1 "/" $4] = $0; g[$1 "/" $4] = $18; e[$1 "/" $4] = $9; next }
    { k = $1 "/" $4
      if ($18 != g[k]) { print "ngrown differs for " k ": " g[k] " vs " $18; bad = 1 }
      if ($1 == "disk-blue" && $9 != e[k]) { print "blue (linear) differs for " k; bad = 1 }
      if (k == "disk-pink/mean" && $9 == e[k]) { print "edge growth left disk-pink mean unchanged"; bad = 1 }
      if (k == "disk-pink/full" && $18 + 0 <= 0) { print "no patch grew on the disk"; bad = 1 } }
    END { exit bad }' "$T/res/disk.tsv" "$T/res/growth-edge/disk.tsv" || fail=1
"$H" run --case cases/disk-pink.ini --mesh "$D/disk_h0.3.off" --variant full --growth rings > /dev/null 2> "$T/err"
[ $? -eq 2 ] && grep -q "growth needs ring or edge" "$T/err" || bad "--growth rings: $(head -1 "$T/err")"

# growth.py on the two result sets
printf 'name\tdomain\tlabel\tcolor\tplotcolor\tfig7\tfile\ndisk-pink\tdisk\tx\tpink\tp\tyes\tc\ndisk-blue\tdisk\tx\tblue\tb\tyes\tc\n' \
    > "$T/res/cases.tsv"
"$PY" scripts/growth.py --results "$T/res" || bad "growth.py failed"
want=$(awk -F'\t' 'FNR == 1 { next } $1 == "disk-pink" { v[FILENAME == ARGV[1] ? "r" $4 : "e" $4] = $9 }
    END { printf "| %+.1f %% | %+.1f %% | %+.1f %% | %+.1f %% |", 100 * (v["efull"] / v["rfull"] - 1),
          100 * (v["emean"] / v["rmean"] - 1), 100 * (v["rmean"] / v["rfull"] - 1), 100 * (v["emean"] / v["efull"] - 1) }' \
    "$T/res/disk.tsv" "$T/res/growth-edge/disk.tsv")
grep "^| disk-pink | disk |" "$T/res/growth.md" | grep -qF "$want" || bad "growth.md row: $(grep '^| disk-pink' "$T/res/growth.md"), want $want"
grep -q "claim 2 on \`disk\`: rule ring .*; rule edge " "$T/res/growth.md" || bad "no claim-2 line per rule"
rm -r "$T/res/growth-edge"
"$PY" scripts/growth.py --results "$T/res" || bad "growth.py without edge results failed"
[ ! -e "$T/res/growth.md" ] || bad "stale growth.md kept"
exit $fail
