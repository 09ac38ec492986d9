#!/bin/sh
# cold_build.test.sh: scripts/cold_build.sh with a stub in place of ./run_all.sh (DT2_COLD_RUN_ALL) and
# a hash table of its own (DT2_COLD_HASHES): the cold run sees an empty CCACHE_DIR and the warm run the
# same one, filled; the table's row (totals, build stages, cost = cold - warm, meshes checked) is
# written through a temp file and rendered by report.py; a mesh that differs from its hash, a failed
# run and a bad argument exit non-zero with one line and leave the earlier table as it was.
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
fail() { echo "cold_build.test.sh: FAIL: $*"; exit 1; }
# the stub: cold when the compiler cache is empty (then it fills it), warm otherwise
cat > "$T/stub.sh" <<'EOF'
set -e
mkdir -p results/timings meshes/fam "$CCACHE_DIR"
if [ -z "$(ls -A "$CCACHE_DIR")" ]; then
    : > "$CCACHE_DIR/filled"
    printf 'foreground_s\tbackground_s\twaited_s\tfigures_waited_s\n20.50\t47.25\t11.75\t12.00\n' > results/timings/build.tsv
    tot=80.00 cpu=148.2
else
    printf 'foreground_s\tbackground_s\twaited_s\tfigures_waited_s\n0.60\t0.10\t0.03\t0.01\n' > results/timings/build.tsv
    tot=31.50 cpu=50.8
fi
echo "the mesh" > meshes/fam/level0.off
[ -n "${STUB_FAIL:-}" ] && { echo "stub: failing"; exit 1; }
echo "run_all: sweep (levels 0..3), jobs 2, engine local: build 1 s + other 2 s = total $tot s; CPU $cpu s (1.85 of 2 cores)"
EOF
printf 'fam\tlevel0.off\t%s\nfam\tlevel1.off\t%s\n' "$(echo "the mesh" | sha256sum | cut -c1-64)" "$(printf '0%.0s' $(seq 64))" > "$T/hashes.tsv"
DT2_COLD_RUN_ALL="sh $T/stub.sh" DT2_COLD_HASHES="$T/hashes.tsv" sh scripts/cold_build.sh --out "$T/out" > "$T/stdout" 2> "$T/err" ||
    { cat "$T/err"; fail "exit status"; }
[ -s "$T/out/cold_build.tsv" ] || fail "cold_build.tsv not written"
ls "$T/out" | grep -q tmp && fail "a temp file was left"
cmp -s "$T/stdout" "$T/out/cold_build.tsv" || fail "printed table differs from cold_build.tsv"
[ "$(awk -F'\t' 'NR == 2 { print $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, $14, $15 }' "$T/out/cold_build.tsv")" = \
  "80.00 148.2 20.50 47.25 11.75 12.00 31.50 50.8 0.60 48.50 1 1" ] || { cat "$T/out/cold_build.tsv"; fail "the row's values"; }
[ "$(awk -F'\t' 'NR == 2 { print $1 }' "$T/out/cold_build.tsv")" = "$(git rev-parse --short=12 HEAD)" ] || fail "commit column"
ls -d "${TMPDIR:-/tmp}"/dt2-cold.* 2>/dev/null | while read -r d; do [ -d "$d/cold" ] && [ "$d" -nt "$T/stub.sh" ] && echo "$d"; done |
    grep -q . && fail "the clones were not removed"
# report.py's section
mkdir -p "$T/res/timings" && mv "$T/out/cold_build.tsv" "$T/res/timings/cold_build.tsv" &&
    /usr/bin/python3 tests/render_section.py cold_build_section "$T/res" > "$T/section" || fail "report.py cold_build_section"
grep -q '^## Cold build' "$T/section" && grep -q '^| build stage (s) | 20.50 | 0.60 | 30 |' "$T/section" &&
    grep -q '^| cost of the cold build to the run (s) | 48.50 |' "$T/section" &&
    grep -q '^| meshes identical to meshgen/mesh-hashes.tsv | 1 of 1 | 1 of 1 | all |' "$T/section" &&
    grep -q 'the whole cost of the cold build to the run (48.50 s) does not' "$T/section" ||
    { cat "$T/section"; fail "report section"; }
mv "$T/res/timings/cold_build.tsv" "$T/out/cold_build.tsv"; cp "$T/out/cold_build.tsv" "$T/before"
# a mesh that differs from its hash: exit 1, the file named, the earlier table kept
printf 'fam\tlevel0.off\t%s\n' "$(printf 'f%.0s' $(seq 64))" > "$T/bad.tsv"
DT2_COLD_RUN_ALL="sh $T/stub.sh" DT2_COLD_HASHES="$T/bad.tsv" sh scripts/cold_build.sh --out "$T/out" > /dev/null 2> "$T/err" &&
    fail "a differing mesh was accepted"
grep -q 'meshes/fam/level0.off differs from its hash in bad.tsv' "$T/err" || { cat "$T/err"; fail "the differing mesh not named"; }
cmp -s "$T/before" "$T/out/cold_build.tsv" || fail "the earlier table was changed by a failed check"
# a run that fails
STUB_FAIL=1 DT2_COLD_RUN_ALL="sh $T/stub.sh" DT2_COLD_HASHES="$T/hashes.tsv" sh scripts/cold_build.sh --out "$T/out" > /dev/null 2> "$T/err" &&
    fail "a failed run was accepted"
grep -q 'run_all.sh failed in the cold clone' "$T/err" || { cat "$T/err"; fail "the failed run not said"; }
cmp -s "$T/before" "$T/out/cold_build.tsv" || fail "the earlier table was changed by a failed run"
# bad usage: one line, exit 2
sh scripts/cold_build.sh --bogus > /dev/null 2> "$T/err"; rc=$?
[ "$rc" = 2 ] && [ "$(wc -l < "$T/err")" = 1 ] && grep -q "unknown argument '--bogus'" "$T/err" || fail "bad argument: rc $rc"
echo "cold_build.test.sh: ok"
