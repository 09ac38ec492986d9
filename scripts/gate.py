#!/usr/bin/env python3
"""gate.py: compare a fresh sweep with the committed baseline (python3 stdlib only).

  gate.py --baseline results/baseline.tsv [--failures F.tsv] [--slope-tol 0.1] [--err-tol 0.05]
          [--finest K] [--metrics err_mass,err_l2,...] [--err-floor 1e-12] RESULT.tsv...

The baseline and the results are harness TSVs (rows case family level variant ... errors).
Exit 1 (gate fails) when
  - a run failed (a row of --failures), or a (case, variant, level) of the baseline is missing
    from the results, or an error in the results is not a finite number;
  - a fitted slope (least squares of log error against log h over the finest K levels present
    in both, default 3) is more than --slope-tol below the baseline's;
  - an error rises more than --err-tol (relative, default 0.05 = 5 %) above the baseline's.
Errors below --err-floor in both files (round-off level, e.g. an exact oracle) are not compared.
Prints a table of regressions and, separately, one of improvements (beyond the same tolerances).
Exit 2 on a usage or input error.
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rates  # noqa: E402


def key(r):
    return (r["case"], r["variant"], r["level"])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--baseline", required=True)
    ap.add_argument("--failures", help="failures.tsv of the sweep (any row = failure)")
    ap.add_argument("--slope-tol", type=float, default=0.1)
    ap.add_argument("--err-tol", type=float, default=0.05)
    ap.add_argument("--err-floor", type=float, default=1e-12)
    ap.add_argument("--finest", type=int, default=rates.DEFAULT_FINEST)
    ap.add_argument("--metrics", default=",".join(rates.METRICS))
    ap.add_argument("results", nargs="+")
    a = ap.parse_args(argv)
    metrics = [m for m in a.metrics.split(",") if m]
    bad = [m for m in metrics if m not in rates.METRICS]
    if bad:
        ap.error("unknown metric(s): %s" % ",".join(bad))
    try:
        base = rates.read_rows([a.baseline])
        new = rates.read_rows([p for p in a.results if os.path.exists(p)])
    except (OSError, ValueError) as ex:
        print("gate: %s" % ex, file=sys.stderr)
        return 2
    if not base:
        print("gate: baseline %s has no rows" % a.baseline, file=sys.stderr)
        return 2
    missing_files = [p for p in a.results if not os.path.exists(p)]

    problems = []   # (kind, case, variant, level/-, metric, baseline, new, change)
    improvements = []
    notes = []
    for p in missing_files:
        problems.append(("no-results", p, "-", "-", "-", "-", "-", "file missing"))
    if a.failures and os.path.exists(a.failures):
        with open(a.failures) as f:
            next(f, None)
            for ln in f:
                fl = ln.rstrip("\n").split("\t")
                if len(fl) >= 4 and fl[0]:
                    problems.append(("run-failed", fl[0], "all", fl[2], "-", "-", "-", fl[3][:80]))

    bmap = {key(r): r for r in base}
    nmap = {key(r): r for r in new}
    for k in sorted(bmap):
        if k not in nmap:
            problems.append(("missing", k[0], k[1], str(k[2]), "-", "present", "absent", "-"))
    extra = sorted(set(nmap) - set(bmap))
    if extra:
        notes.append("%d row(s) not in the baseline (new cases or levels), not compared: %s" % (
            len(extra), ", ".join("%s/%s/L%d" % k for k in extra[:8]) + (" ..." if len(extra) > 8 else "")))

    # per-level errors
    ncmp = 0
    mesh_changed = set()
    for k in sorted(set(bmap) & set(nmap)):
        b, n = bmap[k], nmap[k]
        if b.get("nv") != n.get("nv") and (b["family"], k[2]) not in mesh_changed:
            mesh_changed.add((b["family"], k[2]))
            notes.append("%s level %d: |V| changed %s -> %s (the mesh changed: errors compare different meshes; "
                         "after an intended meshgen change, ./run_all.sh --update-baseline)"
                         % (b["family"], k[2], b.get("nv"), n.get("nv")))
        for m in metrics:
            if m not in b or m not in n:
                continue
            eb, en = b[m], n[m]
            if not math.isfinite(en):
                problems.append(("error-nan", k[0], k[1], str(k[2]), m, rates.fmt(eb, "%.4e"), str(en), "-"))
                continue
            if not math.isfinite(eb) or (abs(eb) < a.err_floor and abs(en) < a.err_floor):
                continue
            ncmp += 1
            rel = (en - eb) / eb if eb != 0 else float("inf")
            row = ("error", k[0], k[1], str(k[2]), m, "%.4e" % eb, "%.4e" % en, "%+.2f%%" % (100 * rel))
            if rel > a.err_tol:
                problems.append(row)
            elif rel < -a.err_tol:
                improvements.append(row)

    # fitted slopes over the levels present in both
    gb, gn = rates.group(base), rates.group(new)
    nslope = 0
    for gk in sorted(gb):
        if gk not in gn:
            continue
        levels = sorted(set(r["level"] for r in gb[gk]) & set(r["level"] for r in gn[gk]))
        if len(levels) < 2:
            continue
        rb = [r for r in gb[gk] if r["level"] in levels]
        rn = [r for r in gn[gk] if r["level"] in levels]
        for m in metrics:
            if m not in rb[0]:
                continue
            eb = [r[m] for r in rb]
            en = [r[m] for r in rn]
            if max(abs(x) for x in eb) < a.err_floor and max(abs(x) for x in en) < a.err_floor:
                continue
            sb = rates.ls_slope([r["h_mean"] for r in rb], eb, a.finest)
            sn = rates.ls_slope([r["h_mean"] for r in rn], en, a.finest)
            if not math.isfinite(sb):
                continue
            nslope += 1
            lv = "L%d-%d" % (levels[-min(a.finest, len(levels))], levels[-1])
            if not math.isfinite(sn):
                problems.append(("slope", gk[0], gk[2], lv, m, "%.3f" % sb, "nan", "-"))
                continue
            row = ("slope", gk[0], gk[2], lv, m, "%.3f" % sb, "%.3f" % sn, "%+.3f" % (sn - sb))
            if sn < sb - a.slope_tol:
                problems.append(row)
            elif sn > sb + a.slope_tol:
                improvements.append(row)

    hdr = ("kind", "case", "variant", "level", "metric", "baseline", "new", "change")

    def table(title, rows):
        print("%s (%d)" % (title, len(rows)))
        if not rows:
            print("  none")
            return
        w = [max(len(str(r[i])) for r in rows + [hdr]) for i in range(len(hdr))]
        for r in [hdr] + rows:
            print("  " + "  ".join(str(x).ljust(w[i]) for i, x in enumerate(r)).rstrip())

    print("gate: baseline %s (%d rows), results %d rows; tolerances: slope -%g, error +%g%% "
          "(floor %g); slopes fitted over the finest %d common levels" % (
              a.baseline, len(base), len(new), a.slope_tol, 100 * a.err_tol, a.err_floor, a.finest))
    table("regressions", problems)
    table("improvements", improvements)
    for n in notes:
        print("note: " + n)
    verdict = "FAIL" if problems else "PASS"
    print("gate: %s (%d errors and %d slopes compared, %d regressions, %d improvements)" % (
        verdict, ncmp, nslope, len(problems), len(improvements)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
