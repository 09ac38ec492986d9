#!/usr/bin/env python3
"""figures.py: gnuplot pictures of 1-forms (arrows at barycenters, Whitney-interpolated) from VTK.

  figures.py planar --vtk F.vtk [--vtk G.vtk ...] --fields a,b,... --titles 'T1;T2;...' --out BASE
  figures.py surface --vtk F.vtk ... --fields ... --titles ... --out BASE [--view AZ,EL] [--spacing S]
  figures.py curves --vtk F.vtk --curves C.tsv ... (see scripts/figures.sh)

Reads the legacy ASCII VTK files that dt2_vtk_write produces (harness run --vtk, dt2-apps
--vtk, dt2-eigen --vtk), writes gnuplot data and a gnuplot script under --tmp, and runs gnuplot
twice: BASE.png (pngcairo) and BASE.svg.  One row per VTK file, one panel per field.
A field is a cell vector array (arrows, coloured by magnitude) or, with prefix '%', a cell
scalar (faces filled with a colour scale, e.g. the per-face error).  Surfaces are shown in a
fixed orthographic view: faces drawn back to front (painter), arrows only at barycenters whose
ray to the viewer hits no other face, thinned to about one per --spacing mean edge lengths.
"""
import argparse
import math
import os
import subprocess
import sys

import numpy as np


def die(msg):
    print("figures.py: %s" % msg, file=sys.stderr)
    sys.exit(1)


def read_vtk(path):
    """-> dict(pts (nv,3), tris (nf,3), point {name: array}, cell {name: array})."""
    try:
        with open(path) as f:
            tok = f.read().split("\n")
    except OSError as e:
        die("%s: %s" % (path, e.strerror))
    words = " ".join(tok[2:]).split()   # line 2 is the free-text title
    out = {"point": {}, "cell": {}}
    i, where, n = 0, None, 0
    try:
        while i < len(words):
            w = words[i]
            if w in ("ASCII", "DATASET", "POLYDATA", "UNSTRUCTURED_GRID"):
                i += 1
            elif w == "CELL_TYPES":
                i += 2 + int(words[i + 1])
            elif w == "POINTS":
                nv = int(words[i + 1])
                out["pts"] = np.array(words[i + 3:i + 3 + 3 * nv], float).reshape(nv, 3)
                i += 3 + 3 * nv
            elif w in ("POLYGONS", "CELLS"):
                nf, tot = int(words[i + 1]), int(words[i + 2])
                a = np.array(words[i + 3:i + 3 + tot], int).reshape(nf, 4)
                if (a[:, 0] != 3).any():
                    die("%s: only triangles are supported" % path)
                out["tris"] = a[:, 1:]
                i += 3 + tot
            elif w in ("POINT_DATA", "CELL_DATA"):
                where, n = ("point" if w == "POINT_DATA" else "cell"), int(words[i + 1])
                i += 2
            elif w == "SCALARS":
                name = words[i + 1]
                i += 4 + (2 if words[i + 4] == "LOOKUP_TABLE" else 0)
                out[where][name] = np.array(words[i:i + n], float)
                i += n
            elif w == "VECTORS":
                name = words[i + 1]
                out[where][name] = np.array(words[i + 3:i + 3 + 3 * n], float).reshape(n, 3)
                i += 3 + 3 * n
            else:
                die("%s: unexpected token '%s'" % (path, w))
    except (IndexError, ValueError) as e:
        die("%s: malformed VTK (%s)" % (path, e))
    if "pts" not in out or "tris" not in out:
        die("%s: no POINTS/POLYGONS" % path)
    return out


def view_matrix(az, el):
    """Rows: screen x, screen y, towards the viewer."""
    a, e = math.radians(az), math.radians(el)
    d = np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])
    up = np.array([0.0, 0.0, 1.0])
    x = np.cross(up, d)
    x /= np.linalg.norm(x)
    y = np.cross(d, x)
    return np.array([x, y, d])


def mean_edge(pts, tris):
    e = np.concatenate([pts[tris[:, 1]] - pts[tris[:, 0]], pts[tris[:, 2]] - pts[tris[:, 1]],
                        pts[tris[:, 0]] - pts[tris[:, 2]]])
    return float(np.linalg.norm(e, axis=1).mean())


def visible(pts, tris, q, d, h):
    """Boolean per point q (k,3): the ray q + t d (t > 0) meets no triangle (Moller-Trumbore)."""
    a, b, c = pts[tris[:, 0]], pts[tris[:, 1]], pts[tris[:, 2]]
    e1, e2 = b - a, c - a
    p = np.cross(d, e2)
    det = (e1 * p).sum(1)
    ok = np.abs(det) > 1e-14
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    res = np.ones(len(q), bool)
    for k in range(len(q)):
        s = q[k] - a
        u = (s * p).sum(1) * inv
        qq = np.cross(s, e1)
        v = (qq @ d) * inv
        t = (qq * e2).sum(1) * inv
        hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 1e-6 * h)
        res[k] = not hit.any()
    return res


def thin(q, spacing):
    """Greedy deterministic subset of points at mutual distance >= spacing (index order)."""
    keep = []
    cell = {}
    for k, x in enumerate(q):
        key = tuple(np.floor(x / spacing).astype(int))
        near = False
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for j in cell.get((key[0] + dx, key[1] + dy, key[2] + dz), ()):
                        if np.linalg.norm(q[j] - x) < spacing:
                            near = True
                            break
        if not near:
            keep.append(k)
            cell.setdefault(key, []).append(k)
    return np.array(keep, int)


def closed(tris):
    """Every edge in exactly two faces."""
    e = np.sort(np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]]), axis=1)
    _, cnt = np.unique(e, axis=0, return_counts=True)
    return bool((cnt == 2).all())


class Scene:
    """One mesh in one view: screen coordinates, painter order, shading, arrow sites."""

    def __init__(self, vtk, planar, view, spacing):
        self.v = vtk
        pts, tris = vtk["pts"], vtk["tris"]
        self.h = mean_edge(pts, tris)
        self.bary = pts[tris].mean(1)
        n = np.cross(pts[tris[:, 1]] - pts[tris[:, 0]], pts[tris[:, 2]] - pts[tris[:, 0]])
        n /= np.linalg.norm(n, axis=1)[:, None]
        if planar:
            self.R = np.eye(3)
            self.order = np.arange(len(tris))
            self.shade = np.full(len(tris), 0.97)
            self.sites = np.arange(len(tris)) if spacing <= 0 else thin(self.bary, spacing * self.h)
        else:
            self.R = view_matrix(*view)
            d = self.R[2]
            depth = self.bary @ d
            front = n @ d
            order = np.argsort(depth, kind="stable")
            # closed surface: back faces are always hidden, drop them (smaller SVG)
            self.order = order[front[order] > 0] if closed(tris) else order
            light = np.clip(0.35 + 0.6 * np.abs(n @ (d + 0.4 * self.R[1]) / np.linalg.norm(d + 0.4 * self.R[1])), 0, 1)
            self.shade = 0.55 + 0.4 * light
            cand = np.nonzero(front > 0.05)[0]
            cand = cand[visible(pts, tris, self.bary[cand] + 1e-4 * self.h * n[cand], d, self.h)]
            sub = thin(self.bary[cand], spacing * self.h) if spacing > 0 else np.arange(len(cand))
            self.sites = cand[sub]
        self.xy = pts @ self.R[:2].T

    def write_faces(self, path, values=None):
        """Polygons back to front: x y value (grey level, or the scalar for a colour scale)."""
        tris = self.v["tris"]
        with open(path, "w") as f:
            for k in self.order:
                val = self.shade[k] if values is None else values[k]
                for c in tris[k]:
                    f.write("%.6g %.6g %.6g\n" % (self.xy[c, 0], self.xy[c, 1], val))
                f.write("\n")

    def write_arrows(self, path, vec, scale):
        """x y dx dy |v| at the arrow sites; length = scale * |v| / max|v| * h, centred."""
        mag = np.linalg.norm(vec, axis=1)
        vmax = float(mag.max()) if len(mag) and mag.max() > 0 else 1.0
        with open(path, "w") as f:
            for k in self.sites:
                s = vec[k] / vmax * scale * self.h
                p = self.bary[k] @ self.R[:2].T
                dv = s @ self.R[:2].T
                f.write("%.6g %.6g %.6g %.6g %.6g\n" % (p[0] - dv[0] / 2, p[1] - dv[1] / 2, dv[0], dv[1], mag[k]))
        return vmax


def gp_str(s):
    return '"%s"' % s.replace("\\", "\\\\").replace('"', '\\"')


def render(script, out, tmp):
    """Run the script for PNG and SVG (variable 'term')."""
    for term in ("png", "svg"):
        r = subprocess.run(["gnuplot", "-e", "term='%s'; out='%s.%s'" % (term, out + ".tmp", term), script],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            die("gnuplot %s failed: %s" % (script, r.stderr.strip().splitlines()[-1] if r.stderr.strip() else "?"))
        os.replace("%s.tmp.%s" % (out, term), "%s.%s" % (out, term))


def cmd_fields(a, planar):
    fields = a.fields.split(",")
    titles = a.titles.split(";")
    rows = a.row_titles.split(";") if a.row_titles else [""] * len(a.vtk)
    if len(titles) != len(fields) or len(rows) != len(a.vtk):
        die("--titles needs one title per field, --row-titles one per --vtk")
    os.makedirs(a.tmp, exist_ok=True)
    base = os.path.join(a.tmp, os.path.basename(a.out))
    view = tuple(float(x) for x in a.view.split(","))
    nr, nc = len(a.vtk), len(fields)
    L = ["load 'plots/figures_style.gp'",
         "eval set_term(%d, %d)" % (a.panel * nc, int(a.panel * a.aspect) * nr),
         "set multiplot layout %d,%d" % (nr, nc)]
    for r, path in enumerate(a.vtk):
        v = read_vtk(path)
        sc = Scene(v, planar, view, a.spacing)
        x0, y0 = sc.xy.min(0), sc.xy.max(0)
        pad = 0.03 * float((y0 - x0).max())
        for c, fld in enumerate(fields):
            stem = "%s_r%dc%d" % (base, r, c)
            scalar = fld.startswith("%")
            name = fld[1:] if scalar else fld
            arr = v["cell"].get(name)
            if arr is None:
                die("%s: no cell array '%s' (has: %s)" % (path, name, ", ".join(sorted(v["cell"]))))
            t = titles[c] + (("  " + rows[r]) if rows[r] else "")
            L.append("set title %s" % gp_str(t))
            L.append("set xrange [%.6g:%.6g]; set yrange [%.6g:%.6g]" % (x0[0] - pad, y0[0] + pad, x0[1] - pad, y0[1] + pad))
            if scalar:
                sc.write_faces(stem + ".tri", arr)
                hi = float(np.max(arr)) if len(arr) else 1.0
                L.append("set cbrange [0:%.6g]; set cblabel %s" % (hi if hi > 0 else 1.0, gp_str(a.scalar_label)))
                L.append("set style fill solid 1.0 border lc rgb '#b0b0b0'")
                L.append("plot %s using 1:2:3 with polygons fc palette z notitle"
                         % gp_str(stem + ".tri"))
            else:
                if arr.ndim != 2:
                    die("%s: '%s' is not a vector array" % (path, name))
                sc.write_faces(stem + ".tri")
                vmax = sc.write_arrows(stem + ".arr", arr, a.scale)
                L.append("set cbrange [0:%.6g]; set cblabel '|v|'" % vmax)
                L.append("set style fill solid 1.0 border lc rgb '#a8a8a8'")
                L.append(("plot %s using 1:2:(rgb($3)) with polygons fc rgb variable notitle, "
                          "%s using 1:2:3:4:5 with vectors head filled size screen 0.006,20 lc palette lw 1.2 notitle")
                         % (gp_str(stem + ".tri"), gp_str(stem + ".arr")))
    L.append("unset multiplot")
    script = base + ".gp"
    with open(script, "w") as f:
        f.write("\n".join(L) + "\n")
    render(script, a.out, a.tmp)


def read_rows(path):
    with open(path) as f:
        lines = [l.rstrip("\n").split("\t") for l in f if l.strip()]
    return [dict(zip(lines[0], l)) for l in lines[1:]]


def pct(x):
    return "%.2f%%" % (100 * float(x))


def cmd_section(a):
    rows = read_rows(a.rows)
    by = {}
    for r in rows:
        by.setdefault(r["figure"], []).append(r)
    L = ["## Figures 1, 2 and 5 as pictures", "",
         "Vector fields are the Whitney interpolants of the discrete 1-forms at face barycenters "
         "(arrow length proportional to the magnitude, colour = magnitude), over the mesh (faint edges); "
         "surfaces in a fixed orthographic view, back faces and hidden barycenters removed, arrows thinned "
         "to about one per 1.5 mean edge lengths. Written by `scripts/figures.sh` (VTK files of every field "
         "for ParaView in `results/figures/vtk/`); numbers from `results/figures/figures.tsv`.", ""]
    cap = {"fig1": "**Fig. 1** (concave polygon, alpha = -2xy dx - x^2 dy, beta = dx, `cases/fig1-pink.ini`; "
                   "the paper: 0.7% at |V| = 173, 0.1% at |V| = 609; the last column is the per-face error "
                   "|W(omega_h) - omega| / max|omega| at the barycenters).",
           "fig2": "**Fig. 2** (alpha = sin(theta) dtheta, beta = sin(theta) dphi, `cases/fig2-sphere.ini`, "
                   "an irregular and a uniform sphere mesh).",
           "fig5": "**Fig. 5** (the torus example of Sec. 6.2: [alpha, z beta] with alpha = flat(d_u), "
                   "`dt2-apps bracket`; error columns: relative M^Id norm and Whitney vector error)."}
    for fig in ("fig1", "fig2", "fig5"):
        if fig not in by:
            continue
        L += [cap[fig], "", "| mesh | \\|V\\| | variant | error (M^Id norm) | error (L2 of Whitney field) |",
              "|:--|--:|:--|--:|--:|"]
        for r in by[fig]:
            L.append("| %s | %s | %s | %s | %s |" % (r["mesh"], r["nv"], r["variant"], pct(r["err_mass"]), pct(r["err_l2"])))
        L += ["", "![%s](../../plots/figures/%s.png) ([SVG](../../plots/figures/%s.svg))" % (fig, fig, fig), ""]
    tmp = a.out + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(L).rstrip("\n") + "\n")
    os.replace(tmp, a.out)
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    for name in ("planar", "surface"):
        p = sub.add_parser(name)
        p.add_argument("--vtk", action="append", required=True)
        p.add_argument("--fields", required=True)
        p.add_argument("--titles", required=True)
        p.add_argument("--row-titles", default="")
        p.add_argument("--out", required=True)
        p.add_argument("--tmp", default="results/tmp/figures")
        p.add_argument("--view", default="-60,25")
        p.add_argument("--spacing", type=float, default=0.0 if name == "planar" else 2.5)
        p.add_argument("--scale", type=float, default=0.9)
        p.add_argument("--panel", type=int, default=330)
        p.add_argument("--aspect", type=float, default=1.0)
        p.add_argument("--scalar-label", default="error")
    p = sub.add_parser("section")
    p.add_argument("--rows", required=True)
    p.add_argument("--out", required=True)
    a = ap.parse_args(argv)
    if a.cmd == "section":
        return cmd_section(a)
    cmd_fields(a, a.cmd == "planar")
    return 0


if __name__ == "__main__":
    sys.exit(main())
