#!/bin/sh
# build_flags.test.sh: the user's CFLAGS/CXXFLAGS/LDFLAGS add to the required flags instead of
# replacing them (`make CFLAGS=-O0` still compiles with OpenMP, -std=c11 and -Icore/include, and
# the object really has OpenMP regions); -Werror only with WERROR=1; a make with other flags rebuilds
# the objects (the flags files $(BUILD)/cflags.txt, cxxflags.txt), the same flags and -Werror do not.
set -u
cd "$(dirname "$0")/.." || exit 1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT INT TERM
fail() { echo "build_flags.test.sh: FAIL: $*"; exit 1; }
# the defaults are under test, not the caller's: `make test WERROR=1` (.ci/run) passes WERROR and
# its other variables down through MAKEFLAGS and the environment
unset MAKEFLAGS MFLAGS MAKELEVEL WERROR CFLAGS CXXFLAGS LDFLAGS
B=$T/b
has() { printf '%s\n' "$1" | grep -q -- "$2" || fail "$3: '$2' missing from: $1"; }
# one compilation for real: an OpenMP source at -O0
make --no-print-directory BUILD="$B" CFLAGS=-O0 "$B/obj/core/tensor.o" > "$T/log" 2>&1 || { cat "$T/log"; fail "make CFLAGS=-O0 does not compile tensor.c"; }
c=$(grep 'tensor\.c' "$T/log")
for f in -O0 -fopenmp -std=c11 -Icore/include -D_POSIX_C_SOURCE; do has "$c" "$f" "CFLAGS=-O0"; done
case $c in *-O2*) fail "CFLAGS=-O0 still compiles with -O2: $c" ;; esac
nm "$B/obj/core/tensor.o" | grep -q 'U GOMP_' || fail "CFLAGS=-O0: tensor.o has no OpenMP region (no GOMP_ reference)"
# the command lines (make -n) of a compilation and a link
cmd() { make --no-print-directory -n -B BUILD="$B" "$@" 2>&1; }
l=$(cmd CFLAGS=-g LDFLAGS=-Wl,--as-needed "$B/bin/mesh-info" | grep -- '-o [^ ]*bin/mesh-info')
has "$l" -Wl,--as-needed "LDFLAGS"; has "$l" -fopenmp "LDFLAGS link"; has "$l" -g "CFLAGS link"
x=$(cmd CXXFLAGS=-O1 "$B/obj/meshgen/mesh_util.o" | grep mesh_util.cpp)
has "$x" -std=c++17 "CXXFLAGS=-O1"; has "$x" -O1 "CXXFLAGS=-O1"
# -Werror: off by default, on with WERROR=1 (environment or command line)
d=$(cmd "$B/obj/core/tensor.o" | grep 'tensor\.c')
case $d in *-Werror*) fail "-Werror on by default: $d" ;; esac
has "$d" -O2 "default CFLAGS"; has "$d" -Wall "default warnings"
has "$(cmd WERROR=1 "$B/obj/core/tensor.o" | grep 'tensor\.c')" -Werror "WERROR=1"
has "$(WERROR=1 cmd "$B/obj/core/tensor.o" | grep 'tensor\.c')" -Werror "WERROR=1 in the environment"
has "$(CFLAGS=-O1 cmd "$B/obj/core/tensor.o" | grep 'tensor\.c')" -fopenmp "CFLAGS from the environment"
# the flags files: the same flags rebuild nothing, -Werror nothing, other flags (CFLAGS, FIT_OPT)
# rebuild the object instead of keeping one compiled with the old ones
o="$B/obj/core/tensor.o"
mk() { make --no-print-directory BUILD="$B" "$@" "$o" 2>&1; }
compiled() { printf '%s\n' "$1" | grep -q 'c core/src/tensor\.c'; }
r=$(mk CFLAGS=-O0) && ! compiled "$r" || fail "the same CFLAGS rebuilt tensor.o: $r"
r=$(mk CFLAGS=-O0 WERROR=1) && ! compiled "$r" || fail "WERROR=1 rebuilt tensor.o: $r"
[ -s "$B/cflags.txt" ] && grep -q -- '-O0' "$B/cflags.txt" && ! grep -q -- '-Werror' "$B/cflags.txt" || fail "cflags.txt: $(cat "$B/cflags.txt")"
r=$(mk CFLAGS=-O1) && compiled "$r" || fail "CFLAGS=-O1 kept the -O0 tensor.o: $r"
printf '%s\n' "$r" | grep 'tensor\.c' | grep -q -- '-O1' || fail "CFLAGS=-O1: $r"
r=$(mk CFLAGS=-O1 FIT_OPT=-O2) && compiled "$r" || fail "another FIT_OPT kept tensor.o: $r"
r=$(mk CFLAGS=-O1 FIT_OPT=-O2) && ! compiled "$r" || fail "the same flags again rebuilt tensor.o: $r"
ls "$B" | grep -q '\.tmp\.' && fail "a flags temp file was left: $(ls "$B")"
echo "build_flags.test.sh: ok"
