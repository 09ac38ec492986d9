#!/bin/sh
# run_tests.sh: run every cmocka binary and every tests/*.test.sh; print one summary line.
BUILD=${BUILD:-build}
pass=0; fail=0; failed=""
R=$(mktemp -d "${TMPDIR:-/tmp}/dt2_tests.XXXXXX") || exit 2
trap 'rm -rf "$R"' EXIT
export BUILD R
# python3 resolved once: when it is a launcher (a pyenv shim: a shell script that finds the
# interpreter again on every call, ~0.1 s of CPU each, hundreds of calls), the tests call the
# interpreter it resolves to directly. The same interpreter runs; only the launcher is skipped.
py=$(python3 -c 'import sys; print(sys.executable)' 2>/dev/null)
if [ -x "$py" ] && [ "$py" != "$(command -v python3)" ]; then
    mkdir -p "$R/bin" && ln -s "$py" "$R/bin/python3" && PATH="$R/bin:$PATH" && export PATH
fi
# every cmocka binary and shell test, TEST_JOBS at a time (default: nproc; each shell test works
# in its own temp dir or tree copy), reported in name order; the longest ones first (by their CPU
# time alone, measured: $BUILD/test_times.tsv has each one's start, wall and CPU seconds) so that
# the pool drains evenly
{ ls tests/*.test.sh 2>/dev/null; for t in "$BUILD"/tests/test_*; do [ -x "$t" ] && echo "$t"; done; } |
    awk -v first="stable lock gate figures interrupt bad_inputs fuzz families verdict_runs meshgen gate_input test_sparse hodge_real report progress test_covariant test_threads install" '
        BEGIN { n = split(first, f, " "); for (i = 1; i <= n; i++) w[f[i]] = i }
        { b = $0; sub(/.*\//, "", b); sub(/\.test\.sh$/, "", b); print ((b in w) ? w[b] : n + 1) "\t" $0 }' |
    sort -k1,1n -k2 | cut -f2 |
    xargs -P "${TEST_JOBS:-$(nproc 2>/dev/null || echo 2)}" -I{} sh -c 'n=$(basename "$1")
        t0=$(date +%s.%N)
        case $1 in *.test.sh) sh "$1" ;; *) "$1" ;; esac > "$R/$n.out" 2>&1; echo $? > "$R/$n.rc"
        times > "$R/$n.times"   # not in a pipe: a subshell would count no children
        echo "$n $t0 $(date +%s.%N) $(tail -n 1 "$R/$n.times")" > "$R/$n.time"' _ {}
# per-test times: name, start (s after the first start), wall, CPU (user + system of the test's processes)
cat "$R"/*.time 2>/dev/null | awk -v OFS='\t' '{ gsub(/[ms]/, " ", $4); gsub(/[ms]/, " ", $5)
        split($4, u, " "); split($5, y, " "); t[NR] = $1; a[NR] = $2; w[NR] = $3 - $2
        c[NR] = u[1] * 60 + u[2] + y[1] * 60 + y[2]; if (NR == 1 || $2 < m) m = $2 }
    END { print "test", "start_s", "wall_s", "cpu_s"
          for (i = 1; i <= NR; i++) printf "%s\t%.1f\t%.1f\t%.1f\n", t[i], a[i] - m, w[i], c[i] }' |
    { read -r h; echo "$h"; sort -t "$(printf '\t')" -k4,4nr; } > "$BUILD/test_times.tsv.tmp" &&
    mv "$BUILD/test_times.tsv.tmp" "$BUILD/test_times.tsv"
for t in "$BUILD"/tests/test_*; do
    [ -x "$t" ] || continue
    n=$(basename "$t")
    out=$(cat "$R/$n.out" 2>/dev/null); rc=$(cat "$R/$n.rc" 2>/dev/null || echo 1)
    printf '%s\n' "$out" | grep -E '^\[ *(PASSED|FAILED|==========) *\]' | sed "s|^|$n: |"
    np=$(printf '%s\n' "$out" | sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' | awk '{s+=$1} END {print s+0}')
    f=$(printf '%s\n' "$out" | sed -n 's/^\[  FAILED  \] \([0-9]*\) test.*/\1/p' | awk '{s+=$1} END {print s+0}')
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; fi
    [ "$f" -gt 0 ] && { printf '%s\n' "$out" | grep -E 'FAILED|ERROR|Failure|error' | head -20; failed="$failed $n"; }
    pass=$((pass + np)); fail=$((fail + f))
done
for s in tests/*.test.sh; do
    [ -f "$s" ] || continue
    n=$(basename "$s")
    if [ "$(cat "$R/$n.rc" 2>/dev/null)" = 0 ]; then
        pass=$((pass + 1)); echo "$n: ok"
    else
        fail=$((fail + 1)); failed="$failed $n"
        tail -20 "$R/$n.out" 2>/dev/null
        echo "$n: FAILED"
    fi
done
[ -n "$failed" ] && echo "failed:$failed"
echo "tests: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
