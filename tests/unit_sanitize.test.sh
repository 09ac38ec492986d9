#!/bin/sh
# unit_sanitize.test.sh: every cmocka unit test built under ASan + UBSan ($BUILD/asan/tests/, linked
# to the library's ASan objects of `make sanitize`) passes with zero sanitizer reports, leaks
# included: the tests' own frees are checked as well as the library's.  Leaks inside other
# libraries are suppressed by name in tests/lsan.supp (libmatheval's parse-error path only).
BUILD=${BUILD:-build}
D=$BUILD/asan/tests
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
n=0; bad=0
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export LSAN_OPTIONS=suppressions=$(pwd)/tests/lsan.supp:print_suppressions=0
for src in core/tests/test_*.c harness/tests/test_*.c; do
    t=$D/$(basename "$src" .c)
    [ -x "$t" ] || { echo "FAIL: missing $t (make $t)"; bad=1; continue; }
    n=$((n + 1))
    "$t" > "$T/out" 2>&1; rc=$?
    if [ "$rc" -ne 0 ] || grep -qE 'Sanitizer|runtime error' "$T/out"; then
        echo "FAIL: $(basename "$t") under ASan/UBSan: exit $rc"
        grep -E -A6 'ERROR|runtime error|FAILED' "$T/out" | head -20
        bad=1
    fi
done
[ "$bad" -eq 0 ] && echo "unit_sanitize.test.sh: ok ($n unit tests under ASan + UBSan, leak checks on)"
exit $bad
