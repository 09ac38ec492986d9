#!/bin/sh
# bench_floor.test.sh: `make bench`'s table (scripts/bench.sh -> build/bin/bench-floor) on a tiny mesh:
# every stage present with a positive library and floor time and a finite ratio, TSV and markdown
# written (no temp file left); the methods' cost per omega (bench_methods.{tsv,md}), block PCG's bandwidth (bench_pcg.{tsv,md}), rendered by report.py; bad input refused with one line naming the file.
BUILD=${BUILD:-build}
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
fail() { echo "bench_floor.test.sh: FAIL: $*"; exit 1; }
[ -x "$BUILD/bin/bench-floor" ] && [ -x "$BUILD/bin/meshgen" ] || fail "bench-floor / meshgen not built"
M=harness/tests/data/disk_h0.3.off
OMP_NUM_THREADS=2 BUILD="$BUILD" sh scripts/bench.sh --runs 1 --out "$T/out" "$M" > "$T/stdout" 2> "$T/err" ||
    { cat "$T/stdout" "$T/err"; fail "bench.sh exit status"; }
[ -s "$T/out/bench_floor.tsv" ] && [ -s "$T/out/bench_floor.md" ] || fail "bench_floor.{tsv,md} not written"
ls "$T/out" | grep -q tmp && fail "a temp file was left in the output directory"
head -c "$(wc -c < "$T/out/bench_floor.md")" "$T/stdout" | cmp -s - "$T/out/bench_floor.md" ||
    fail "printed table differs from bench_floor.md"
# the methods' cost per omega, same harness process (docs/methods.md): every method, positive times
grep -qF "$(head -1 "$T/out/bench_methods.md")" "$T/stdout" || fail "methods table not printed"
[ "$(awk -F'\t' 'NR > 1 { print $3 }' "$T/out/bench_methods.tsv" | tr '\n' ' ')" = \
  "full mean projection whitney azencot15 cr20 azencot15+native cr20+native " ] ||
    { cat "$T/out/bench_methods.tsv"; fail "bench_methods.tsv: one row per method"; }
awk -F'\t' 'NR > 1 && !($4 + 0 > 0 && $5 + 0 > 0) { bad = 1 } END { exit bad }' "$T/out/bench_methods.tsv" ||
    fail "a method's cost per omega is not positive"
# block PCG's bandwidth (bench-pcg --bandwidth): k = 1, 8, 16, positive GB/s, a positive fraction of the triad (above 1 on a tiny mesh: in cache)
[ "$(awk -F'\t' 'NR > 1 && $8 + 0 > 0 && $9 + 0 > 0 && $10 + 0 > 0 && $10 + 0 < 1000 { print $4 }' "$T/out/bench_pcg.tsv" | tr '\n' ' ')" = "1 8 16 " ] ||
    { cat "$T/out/bench_pcg.tsv"; fail "bench_pcg.tsv: k = 1, 8, 16 with a positive, finite bandwidth fraction expected"; }
grep -q '^| block PCG, k = 8 | ' "$T/stdout" || fail "block PCG row not printed"
for s in "M^Id assembly" "factor (analyze + factorize)" "solve" "factor vs LL^T supernodal, OpenBLAS 1 thread" \
         "factor vs LL^T supernodal, OpenBLAS 2 threads" "factor vs LL^T simplicial" "factor vs LDL^T simplicial" \
         "fit kernel (sampled patches)" "fit kernel on sampled patches vs the AVX-512 peak" "fit kernel in cache vs the AVX-512 peak" "fit kernel in the pass vs the AVX-512 peak" "patch unfolding (ring 1)" "fit pass" "operator (first 1-form)" "operator with its tensor (first 1-form)" "operator prepare (per mesh)" \
         "operator (further 1-form, prepared)"; do
    n=$(awk -F'\t' -v s="$s" 'NR > 1 && $3 == s' "$T/out/bench_floor.tsv" | wc -l)
    [ "$n" -eq 1 ] || { cat "$T/out/bench_floor.tsv"; fail "stage '$s': $n rows, 1 expected"; }
    grep -qF "| $s |" "$T/out/bench_floor.md" || fail "stage '$s' missing from the markdown"
done
# issue 25's 20 % of the AVX-512 peak sits on the kernel as the pass runs it, and on no other kernel row
[ "$(awk -F'\t' 'NR > 1 && $3 ~ /^fit kernel/ && $10 != "" { print $3 ": " $10 }' "$T/out/bench_floor.tsv")" = \
  "fit kernel in the pass vs the AVX-512 peak: <= 5 (20 %)" ] || fail "the fit kernel's target: on the in-pass row only"
# columns by name; every time positive, every ratio finite and positive
awk -F'\t' 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    { for (k = split("lib_s floor_s ratio lib_cpu_s floor_cpu_s cpu_ratio", n, " "); k > 0; k--) {
          v = $(c[n[k]]); if (v !~ /^[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?$/ || !(v + 0 > 0) || v + 0 > 1e6) {
              print "row " NR ": " n[k] " = " v; bad = 1 } } }
    END { exit bad }' "$T/out/bench_floor.tsv" || fail "a time or ratio is not finite and positive"
[ "$(awk -F'\t' 'NR > 1 { print $1 }' "$T/out/bench_floor.tsv" | sort -u)" = "disk_h0.3.off" ] || fail "mesh column"
# the library's solve equals the bare solve of its own variant bitwise (same CHOLMOD calls)
grep -F "factor vs LL^T simplicial" "$T/out/bench_floor.tsv" | grep -q "bitwise" || fail "LL^T simplicial not bitwise"
# scripts/report.py renders the table as REPORT.md's section
mkdir -p "$T/out/res/timings" && mv "$T/out/bench_floor.tsv" "$T/out/res/timings/bench_floor.tsv" &&
    /usr/bin/python3 tests/render_section.py bench_floor_section "$T/out/res" > "$T/section" || fail "report.py bench_floor_section"
[ "$(grep -c '^| disk_h0.3.off | 270 |' "$T/section")" -eq 17 ] || { cat "$T/section"; fail "report section: 17 rows expected"; }
# the first 1-form in one pass against the same with its tensor kept (the note carries the ratio)
awk -F'\t' '$3 == "operator (first 1-form)"' "$T/out/res/timings/bench_floor.tsv" |
    grep -q 'dt2_cov_operator_alpha.*with the tensor kept (the row below) [0-9.]*x' || fail "first 1-form: the one-pass note"
grep -q '^- fit kernel (sampled patches), disk_h0.3.off: .* flop/patch' "$T/section" &&
    grep -q '^- fit kernel on sampled patches vs the AVX-512 peak, disk_h0.3.off: [0-9.]* % of the AVX-512 peak [0-9.]* Gflop/s' "$T/section" &&
    grep -q '^- fit kernel in cache vs the AVX-512 peak, disk_h0.3.off: [0-9.]* % of the same peak ([0-9.]* Gflop/s)' "$T/section" &&
    grep -q '^- fit kernel in the pass vs the AVX-512 peak, disk_h0.3.off: -*[0-9.]* % of the same peak (-*[0-9.]* Gflop/s): the [0-9]* lane fits' "$T/section" ||
    { cat "$T/section"; fail "report section: the fit kernel's rate against the peak"; }
# the prepared operator of a further 1-form equals the direct one (the note carries the comparison)
awk -F'\t' '$3 == "operator (further 1-form, prepared)"' "$T/out/res/timings/bench_floor.tsv" |
    sed -n 's/.*R vs direct: max rel \([0-9.e+-]*\);.*/\1/p' | awk '{ n++; ok = $1 + 0 < 1e-12 } END { exit !(n == 1 && ok) }' ||
    fail "prepared R vs direct: one note with max rel < 1e-12 expected"
# bad input: one line naming the file, exit 1
printf 'junk\n' > "$T/junk.off"
"$BUILD/bin/bench-floor" --runs 1 "$T/junk.off" > /dev/null 2> "$T/e"; rc=$?
[ "$rc" -eq 1 ] && [ "$(wc -l < "$T/e")" -eq 1 ] && grep -q junk.off "$T/e" || { cat "$T/e"; fail "bad mesh: exit $rc"; }
"$BUILD/bin/bench-floor" --runs 0 "$M" > /dev/null 2>&1 && fail "--runs 0 accepted"
echo "bench_floor.test.sh: ok"
