#!/bin/sh
# apps_cli.test.sh: dt2-apps exit statuses and one-line messages (usage 2, bad input 1, refusal 1),
# a TSV header + row per subcommand on tiny meshes, param-mesh output accepted by the library.
BUILD=${BUILD:-build}
A=$BUILD/bin/dt2-apps
PM=$BUILD/bin/param-mesh
T=${TMPDIR:-/tmp}/dt2_apps_cli.$$
fail=0
trap 'rm -f "$T".*' EXIT
bad() { echo "FAIL: $*"; fail=1; }
[ -x "$A" ] && [ -x "$PM" ] || { echo "missing $A or $PM (make BUILD=$BUILD all)"; exit 1; }
G=tests/data/good/square2d.off

"$A" >/dev/null 2>&1; [ $? -eq 2 ] || bad "no arguments: want exit 2"
"$A" heat --mesh "$G" --bogus >/dev/null 2>&1; [ $? -eq 2 ] || bad "unknown flag: want exit 2"
"$A" heat --mesh "$G" --ratio x >/dev/null 2>&1; [ $? -eq 2 ] || bad "bad number: want exit 2"
"$A" heat --mesh "$T.none.off" >/dev/null 2>"$T.err"; rc=$?
[ $rc -eq 1 ] && [ "$(wc -l < "$T.err")" -eq 1 ] && grep -q "$T.none.off" "$T.err" || bad "missing mesh: want one line naming it, exit 1 (rc $rc)"
"$A" heat --mesh tests/data/bad/empty.off >/dev/null 2>"$T.err"; rc=$?
[ $rc -eq 1 ] && [ "$(wc -l < "$T.err")" -eq 1 ] && grep -q "empty.off" "$T.err" || bad "bad mesh: want one line, exit 1"

# a non-PSD tensor is refused with one clear line
"$PM" torus --nu 12 --nv 6 -o "$T.torus.off" || bad "param-mesh torus"
"$PM" ellipsoid --level 1 --a 1 --b 0.7 --c 0.5 -o "$T.ell.off" || bad "param-mesh ellipsoid"
"$A" heat --mesh "$T.ell.off" --tensor 1,0,-1 >/dev/null 2>"$T.err"; rc=$?
[ $rc -eq 1 ] && [ "$(wc -l < "$T.err")" -eq 1 ] && grep -q "not positive definite" "$T.err" || bad "indefinite heat: want one line, exit 1"
"$A" poisson --mesh harness/tests/data/disk_h0.3.off --case const --tensor 1,0,-1 >/dev/null 2>"$T.err"; rc=$?
[ $rc -eq 1 ] && grep -q "refusing" "$T.err" || bad "indefinite Poisson: want a refusal, exit 1"

# one header + one row per run (two for heat --variant both)
n=$("$A" heat --mesh "$T.ell.off" --iso --exact none | wc -l); [ "$n" -eq 3 ] || bad "heat rows: $n"
n=$("$A" ellipticity --mesh "$G" --ratio 0.5 | wc -l); [ "$n" -eq 2 ] || bad "ellipticity rows: $n"
n=$("$A" bracket --mesh "$T.torus.off" | wc -l); [ "$n" -eq 2 ] || bad "bracket rows: $n"
"$A" heat --mesh "$T.ell.off" --curvature 0.1 --vtk "$T.vtk" >/dev/null || bad "heat --curvature --vtk"
grep -q "SCALARS distance_metric" "$T.vtk" || bad "vtk without distance field"
[ $fail -eq 0 ] && echo "apps_cli: ok"
exit $fail
