#!/bin/sh
# multicase.test.sh: `harness run` with several cases on one mesh factorizes M^Id once and gives
# byte-identical rows (error columns) to one run per case; a failing case does not stop the others;
# the prepared (default) and direct operators agree.
BUILD=${BUILD:-build}
H=$BUILD/bin/harness
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
fail() { echo "multicase.test.sh: FAIL: $*"; exit 1; }
[ -x "$H" ] || fail "$H not built"
M=harness/tests/data/disk_h0.3.off
S=harness/tests/data/sphere_regular_h0.3.off
errs() { cut -f1-12,18 "$1"; }   # every column but the timings

# 1. four planar cases, one by one and in one process: the same rows, one factorization
for c in disk-blue disk-pink concave-green fig1-pink; do
    "$H" run --case cases/$c.ini --mesh "$M" --variant all --family disk --level 2 >> "$T/one.tsv" || fail "single run of $c"
done
"$H" run --case cases/disk-blue.ini --case cases/disk-pink.ini --case=cases/concave-green.ini --case cases/fig1-pink.ini \
    --mesh "$M" --variant all --family disk --level 2 --summary > "$T/many.tsv" 2> "$T/many.err" || { cat "$T/many.err"; fail "multi-case run"; }
[ "$(wc -l < "$T/many.tsv")" -eq 12 ] || fail "4 cases x 3 variants = 12 rows expected, got $(wc -l < "$T/many.tsv")"
errs "$T/one.tsv" > "$T/a"; errs "$T/many.tsv" > "$T/b"
cmp -s "$T/a" "$T/b" || { diff "$T/a" "$T/b" | head; fail "multi-case rows differ from single runs"; }
grep -q "^harness: summary: mesh $M: 4 case(s), 4 ok, 0 failed, 12 row(s); M^Id factorized 1 time(s)" "$T/many.err" ||
    { cat "$T/many.err"; fail "summary line: one factorization for 4 cases expected"; }

# 2. a directory of cases: its *.ini in name order; the spherical ones fail on a planar mesh
#    (one line each, naming the case), the planar ones still run; exit 1; still one factorization
mkdir -p "$T/cases"
cp cases/sphere-blue.ini cases/disk-blue.ini cases/disk-green.ini "$T/cases/"
"$H" run --case "$T/cases" --mesh "$M" --variant full --header --summary > "$T/dir.tsv" 2> "$T/dir.err"
rc=$?
[ "$rc" -eq 1 ] || fail "a failed case among good ones: exit 1 expected, got $rc"
[ "$(cut -f1 "$T/dir.tsv" | tr '\n' ' ')" = "case disk-blue disk-green " ] || { cat "$T/dir.tsv"; fail "directory: rows of disk-blue, disk-green in name order expected"; }
[ "$(grep -c "sphere-blue.ini" "$T/dir.err")" -eq 1 ] || { cat "$T/dir.err"; fail "one line naming the failed case expected"; }
grep -q "3 case(s), 2 ok, 1 failed, 2 row(s); M^Id factorized 1 time(s)" "$T/dir.err" || { cat "$T/dir.err"; fail "directory summary"; }

# 3. JSON: one array over all cases
"$H" run --case cases/sphere-blue.ini --case cases/sphere-pink.ini --mesh "$S" --variant mean --format json > "$T/j.json" ||
    fail "multi-case JSON run"
python3 -c 'import json, sys; r = json.load(open(sys.argv[1])); assert [x["case"] for x in r] == ["sphere-blue", "sphere-pink"], r' "$T/j.json" ||
    fail "multi-case JSON is not one array of both cases"

# 4. bad usage and an empty directory
mkdir -p "$T/empty"
"$H" run --case "$T/empty" --mesh "$M" --variant all > /dev/null 2> "$T/e.err" && fail "empty case directory accepted"
grep -q "no \*.ini files" "$T/e.err" || { cat "$T/e.err"; fail "empty directory message"; }
"$H" run --case "" --mesh "$M" --variant all > /dev/null 2>&1; [ $? -eq 2 ] || fail "--case '' should be a usage error"
# 5. --solver pcg: nothing factorized, error columns within 1e-8 relative of the direct ones
"$H" run --case cases/disk-blue.ini --case cases/disk-pink.ini --mesh "$M" --variant all --solver pcg --summary > "$T/pcg.tsv" 2> "$T/pcg.err" ||
    { cat "$T/pcg.err"; fail "--solver pcg run"; }
grep -q "M^Id factorized 0 time(s) (0.000 s); solver pcg" "$T/pcg.err" || { cat "$T/pcg.err"; fail "pcg summary"; }
head -6 "$T/many.tsv" | paste - "$T/pcg.tsv" | awk -F'\t' '{ n = NF / 2; for (i = 9; i <= 12; i++) { d = $i - $(i + n); d = d < 0 ? -d : d;
    if (d > 1e-8 * $i) { print "row " NR " column " i ": " $i " vs " $(i + n); bad = 1 } } } END { exit bad }' || fail "pcg vs direct errors"
"$H" run --case cases/disk-blue.ini --mesh "$M" --variant all --solver cg > /dev/null 2>&1; [ $? -eq 2 ] || fail "--solver cg should be a usage error"
# 6. --operator direct (tensor fitted per case) against the default prepared operator: the same
#    rows to the printed precision (7 digits: within 2e-6 relative, the operators agree to ~1e-14),
#    the same grown-patch counts; a bad value is a usage error
"$H" run --case cases/disk-blue.ini --case cases/disk-pink.ini --case cases/concave-green.ini --case cases/fig1-pink.ini \
    --mesh "$M" --variant all --family disk --level 2 --operator direct > "$T/direct.tsv" || fail "--operator direct run"
paste "$T/many.tsv" "$T/direct.tsv" | awk -F'\t' '{ n = NF / 2; if ($18 != $(18 + n)) { print "row " NR ": ngrown " $18 " vs " $(18 + n); bad = 1 }
    for (i = 9; i <= 12; i++) { d = $i - $(i + n); d = d < 0 ? -d : d;
    if (d > 2e-6 * $i) { print "row " NR " column " i ": " $i " vs " $(i + n); bad = 1 } } } END { exit bad }' || fail "prepared vs direct operator"
"$H" run --case cases/disk-blue.ini --mesh "$M" --variant all --operator fast > /dev/null 2>&1; [ $? -eq 2 ] || fail "--operator fast should be a usage error"
echo "multicase.test.sh: ok"
