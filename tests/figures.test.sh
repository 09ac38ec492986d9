#!/bin/sh
# figures.test.sh: harness run --vtk and dt2-apps bracket --vtk files opened by readers we did not
# write (VTK's vtkUnstructuredGridReader from python3-vtk9, and meshio), arrays checked against the
# harness's own numbers; scripts/figures.py renders PNG + SVG from them (one command or a batch
# of them; SVGs well-formed); bad --vtk targets fail with one line.
set -u
cd "$(dirname "$0")/.." || exit 1
B=${BUILD:-build}/bin
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT INT TERM
fail() { echo "figures.test.sh: FAIL: $*"; exit 1; }
PY=""
for p in ${PYTHON:-} python3 /usr/bin/python3; do
    "$p" -c 'import numpy, vtk' 2>/dev/null && { PY=$p; break; }
done
[ -n "$PY" ] || fail "no python3 with numpy and vtk (python3-vtk9)"

M=harness/tests/data/concave_h0.3.off
"$B/harness" run --case cases/fig1-pink.ini --mesh "$M" --variant all --vtk "$T/v" > "$T/rows.tsv" || fail "harness --vtk"
F=$T/v/fig1-pink_concave_h0.3.vtk
[ -s "$F" ] || fail "no $F"
ls "$T/v" | grep -q tmp && fail "temp file left behind"
"$PY" - "$F" "$M" <<'PYEOF' || fail "VTK arrays (vtk reader)"
import sys
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy
r = vtk.vtkUnstructuredGridReader(); r.SetFileName(sys.argv[1]); r.ReadAllScalarsOn(); r.ReadAllVectorsOn(); r.Update()
pd = r.GetOutput()
with open(sys.argv[2]) as f:
    w = f.read().split()
nv, nf = int(w[1]), int(w[2])
assert pd.GetNumberOfPoints() == nv and pd.GetNumberOfCells() == nf, (pd.GetNumberOfPoints(), pd.GetNumberOfCells())
cd, pt = pd.GetCellData(), pd.GetPointData()
names = {cd.GetArrayName(i) for i in range(cd.GetNumberOfArrays())}
need = {"alpha", "beta", "omega_exact", "omega_analytic", "omega_full", "omega_mean", "omega_oracle", "err_full", "err_mean", "err_oracle"}
assert need <= names, names
beta = vtk_to_numpy(cd.GetArray("beta"))
assert beta.shape == (nf, 3) and np.abs(beta - [1, 0, 0]).max() < 1e-7   # beta = dx exactly
ex, om = vtk_to_numpy(cd.GetArray("omega_analytic")), vtk_to_numpy(cd.GetArray("omega_full"))
err = vtk_to_numpy(cd.GetArray("err_full"))
assert err.shape == (nf,) and np.allclose(err, np.linalg.norm(om - ex, axis=1) / np.linalg.norm(ex, axis=1).max(), atol=1e-7)
# omega = -2y dx - 2x dy at the barycenters (the analytic field, on a planar mesh)
P = vtk_to_numpy(pd.GetPoints().GetData())
C = vtk_to_numpy(pd.GetCells().GetData()).reshape(-1, 4)[:, 1:]
b = P[C].mean(1)
assert np.abs(ex[:, 0] + 2 * b[:, 1]).max() < 1e-7 and np.abs(ex[:, 1] + 2 * b[:, 0]).max() < 1e-7
assert pt.GetArray("alpha_norm").GetNumberOfTuples() == nv and pt.GetArray("omega_full_norm") is not None
assert 0 < err.mean() < 0.5
PYEOF
"$PY" -c 'import meshio' 2>/dev/null && { "$PY" - "$F" <<'PYEOF' || fail "VTK arrays (meshio)"
import sys
import meshio
m = meshio.read(sys.argv[1])
assert m.cells[0].type == "triangle"
assert m.cell_data["omega_full"][0].shape[1] == 3 and "alpha_norm" in m.point_data
PYEOF
}
# figures.py renders it
"$PY" scripts/figures.py planar --vtk "$F" --fields alpha,omega_full,%err_full --titles "a;b;c" --out "$T/fig" --tmp "$T/tmp" ||
    fail "figures.py planar"
[ -s "$T/fig.png" ] && [ -s "$T/fig.svg" ] || fail "no PNG/SVG"
grep -q "<svg" "$T/fig.svg" || fail "not an SVG"
"$PY" scripts/figures.py planar --vtk "$F" --fields nosuch --titles "a" --out "$T/fig2" --tmp "$T/tmp" 2> "$T/err" && fail "unknown array accepted"
grep -q "no cell array 'nosuch'" "$T/err" || fail "unknown array message: $(cat "$T/err")"
# the bracket's VTK on a torus, rendered as a surface
"$B/param-mesh" torus --nu 16 --nv 7 -o "$T/t.off" || fail "param-mesh"
"$B/dt2-apps" bracket --mesh "$T/t.off" --vtk "$T/b.vtk" > /dev/null || fail "bracket --vtk"
"$PY" - "$T/b.vtk" <<'PYEOF' || fail "bracket VTK arrays"
import sys
import vtk
r = vtk.vtkUnstructuredGridReader(); r.SetFileName(sys.argv[1]); r.ReadAllScalarsOn(); r.ReadAllVectorsOn(); r.Update()
cd = r.GetOutput().GetCellData()
for n in ("alpha", "z_beta", "bracket", "bracket_exact"):
    assert cd.GetArray(n) is not None and cd.GetArray(n).GetNumberOfTuples() == 16 * 7 * 2, n
PYEOF
"$PY" scripts/figures.py surface --vtk "$T/b.vtk" --fields bracket --titles "g" --out "$T/s" --tmp "$T/tmp" || fail "figures.py surface"
[ -s "$T/s.png" ] || fail "no surface PNG"
# Fig. 3's pipeline on a small torus: eigenfields, curves, VTK arrays, the curves picture
"$B/dt2-eigen" --mesh "$T/t.off" --nev 4 --seeds 10 --vtk "$T/e.vtk" --curves "$T/e.curves" > "$T/e.tsv" 2>/dev/null || fail "dt2-eigen"
[ "$(cut -f7 "$T/e.tsv" | tail -1)" = 2 ] || fail "torus: not 2 zero eigenvalues: $(cat "$T/e.tsv")"
grep -q "^# omega " "$T/e.curves" || fail "no omega curves"
"$PY" - "$T/e.vtk" <<'PYEOF' || fail "dt2-eigen VTK arrays"
import sys
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy
r = vtk.vtkUnstructuredGridReader(); r.SetFileName(sys.argv[1]); r.ReadAllScalarsOn(); r.ReadAllVectorsOn(); r.Update()
cd = r.GetOutput().GetCellData()
for n in ("ev0", "ev1", "ev2", "ev3", "alpha", "beta", "omega"):
    assert cd.GetArray(n) is not None, n
a, e0 = vtk_to_numpy(cd.GetArray("alpha")), vtk_to_numpy(cd.GetArray("ev0"))
assert np.allclose(a, e0)            # alpha = eigenvector 0 by default
PYEOF
"$PY" scripts/figures.py curves --vtk "$T/e.vtk" --curves "$T/e.curves" --fields alpha,omega --titles "a;w" --out "$T/c" \
    --tmp "$T/tmp" --res 80 || fail "figures.py curves"
[ -s "$T/c.png" ] && [ -s "$T/c.svg" ] || fail "no curves PNG/SVG"
# line integral convolution: along a constant horizontal field the texture is smooth along x,
# white noise along y; the picture of a surface
"$PY" - <<'PYEOF' || fail "LIC of a constant field"
import sys
sys.path.insert(0, "scripts")
import numpy as np
import figures
res = 64
f = np.zeros((res * res, 2)); f[:, 0] = 1.0
t = figures.lic(f, np.ones(res * res, bool), res, 8).reshape(res, res)
dx, dy = np.abs(np.diff(t, axis=1)).mean(), np.abs(np.diff(t, axis=0)).mean()
assert dx < 0.35 * dy, (dx, dy)
PYEOF
"$PY" scripts/figures.py lic --vtk "$T/e.vtk" --fields alpha,omega --titles "a;w" --out "$T/l" --tmp "$T/tmp" --res 60 ||
    fail "figures.py lic"
[ -s "$T/l.png" ] && [ -s "$T/l.svg" ] || fail "no LIC PNG/SVG"
# batch: several commands in one process; the SVGs are well-formed XML, no temp file is left
printf '%s\n' "# a comment" "planar --vtk $F --fields alpha --titles 'a' --out $T/b1 --tmp $T/tmp" \
    "curves --vtk $T/e.vtk --curves $T/e.curves --fields beta --titles 'b' --out $T/b2 --tmp $T/tmp --res 60" > "$T/jobs"
"$PY" scripts/figures.py batch "$T/jobs" || fail "figures.py batch"
for f in b1.png b1.svg b2.png b2.svg; do [ -s "$T/$f" ] || fail "batch: no $f"; done
"$PY" -c 'import sys, xml.etree.ElementTree as E; [E.parse(f) for f in sys.argv[1:]]' "$T"/*.svg || fail "an SVG is not well-formed XML"
ls "$T" | grep -q '\.tmp\.' && fail "figures.py left a temp file"
printf '%s\n' "planar --vtk $T/nosuch.vtk --fields alpha --titles a --out $T/b3 --tmp $T/tmp" > "$T/jobs"
"$PY" scripts/figures.py batch "$T/jobs" 2> "$T/err" && fail "batch with a missing VTK succeeded"
[ "$(wc -l < "$T/err")" -eq 1 ] && grep -q nosuch.vtk "$T/err" || fail "batch missing VTK message: $(cat "$T/err")"
"$PY" scripts/figures.py batch "$T/nosuch.jobs" 2> "$T/err" && fail "missing batch file accepted"
grep -q nosuch.jobs "$T/err" || fail "missing batch file message: $(cat "$T/err")"
# bad --vtk targets: one line, exit 1
: > "$T/file"
"$B/harness" run --case cases/fig1-pink.ini --mesh "$M" --variant full --vtk "$T/file/sub" > /dev/null 2> "$T/err"
[ $? -eq 1 ] || fail "harness --vtk into a file: exit status"
[ "$(wc -l < "$T/err")" -eq 1 ] && grep -q "$T/file/sub" "$T/err" || fail "harness --vtk message: $(cat "$T/err")"
"$B/harness" run --case cases/fig1-pink.ini --mesh "$M" --variant full --vtk > /dev/null 2>&1
[ $? -eq 2 ] || fail "--vtk without a value accepted"
"$B/dt2-apps" bracket --mesh "$T/t.off" --vtk "$T/file/x.vtk" > /dev/null 2> "$T/err"
[ $? -eq 1 ] && grep -q "x.vtk" "$T/err" || fail "bracket --vtk bad path: $(cat "$T/err")"
exit 0
