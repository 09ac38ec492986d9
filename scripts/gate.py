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

Before comparing anything the baseline is validated (--check-only: only that): the header has
the key and error columns, every row has as many fields as the header, level/nv are integers,
h_mean and the errors finite and >= 0, no (case, variant, level) twice, and every case of the
baseline that is in --cases DIR has all --levels levels x all variants (a truncated baseline is
refused); the tolerances must be finite and > 0 (the floor finite and >= 0). A malformed
baseline or tolerance is refused with one line and exit 2, before any sweep runs.

--junit FILE writes JUnit XML (one <testcase> per case x family x variant x check: each error
of each level and metric, each fitted slope, each missing row or failed run; <failure> with the
numbers; comparisons below the floor are <skipped/>); --summary-md FILE a short Markdown summary
for a CI job page (e.g. cat it into $GITHUB_STEP_SUMMARY).
Exit status: 0 pass, 1 regression (or nothing compared), 2 usage or setup error.
"""
import argparse
import csv
import math
import os
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rates  # noqa: E402
import runtools  # noqa: E402


class BadInput(Exception):
    pass


def finite_positive(name, x, allow_zero=False):
    try:
        v = float(x)
    except ValueError:
        raise BadInput("%s must be a number, got '%s'" % (name, x))
    if not math.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
        raise BadInput("%s must be finite and %s, got '%s'" % (name, ">= 0" if allow_zero else "> 0", x))
    return v


def case_names(case_dir):
    """Case names of case_dir (sweep.py's reader: only regular files, errors skipped)."""
    import sweep
    return set(c["name"] for c in sweep.read_cases(case_dir) if not c.get("error"))


def validate_baseline(path, metrics, cases=None, levels=None):
    """Refuse a malformed baseline (BadInput with one line); returns the number of rows."""
    if not os.path.isfile(path):
        raise BadInput("%s: %s" % (path, "not found" if not os.path.exists(path) else "not a regular file"))
    need = ["case", "family", "level", "variant", "nv", "h_mean"] + metrics
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f, delimiter="\t"))
    except (OSError, UnicodeDecodeError) as ex:
        raise BadInput("%s: unreadable: %s" % (path, ex))
    if not rows:
        raise BadInput("%s: empty (no header)" % path)
    head = rows[0]
    miss = [c for c in need if c not in head]
    if miss:
        raise BadInput("%s: header lacks column(s) %s" % (path, ",".join(miss)))
    col = {c: head.index(c) for c in need}
    seen, bycase = set(), {}
    for i, r in enumerate(rows[1:], start=2):
        if len(r) != len(head):
            raise BadInput("%s line %d: %d fields, header has %d" % (path, i, len(r), len(head)))
        for c in ("level", "nv"):
            if not r[col[c]].isdigit():
                raise BadInput("%s line %d: %s = '%s' is not a non-negative integer" % (path, i, c, r[col[c]]))
        for c in ["h_mean"] + metrics:
            v = rates.to_float(r[col[c]])
            if not math.isfinite(v) or v < 0:
                raise BadInput("%s line %d: %s = '%s' is not a finite number >= 0" % (path, i, c, r[col[c]]))
        if r[col["variant"]] not in rates.VARIANTS:
            raise BadInput("%s line %d: unknown variant '%s'" % (path, i, r[col["variant"]]))
        k = (r[col["case"]], r[col["variant"]], int(r[col["level"]]))
        if k in seen:
            raise BadInput("%s line %d: %s %s level %d appears twice" % (path, i, k[0], k[1], k[2]))
        seen.add(k)
        bycase.setdefault(k[0], set()).add((k[1], k[2]))
    if len(rows) < 2:
        raise BadInput("%s: no rows" % path)
    if cases is not None and levels:
        for c in sorted(set(bycase) & cases):
            want = set((v, l) for v in rates.VARIANTS for l in range(levels))
            lack = sorted(want - bycase[c], key=lambda x: (x[1], x[0]))
            if lack:
                raise BadInput("%s: case %s lacks %d of its %d rows (e.g. %s level %d): truncated? "
                               "(./run_all.sh --update-baseline rewrites it)"
                               % (path, c, len(lack), len(want), lack[0][0], lack[0][1]))
    return len(rows) - 1


def key(r):
    return (r["case"], r["variant"], r["level"])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--baseline", required=True)
    ap.add_argument("--failures", help="failures.tsv of the sweep (any row = failure)")
    ap.add_argument("--slope-tol", default="0.1")
    ap.add_argument("--err-tol", default="0.05")
    ap.add_argument("--err-floor", default="1e-12")
    ap.add_argument("--finest", type=int, default=rates.DEFAULT_FINEST)
    ap.add_argument("--metrics", default=",".join(rates.METRICS))
    ap.add_argument("--cases", help="case directory: the baseline's cases must have all --levels levels")
    ap.add_argument("--levels", type=int, help="levels of the gate sweep (with --cases)")
    ap.add_argument("--check-only", action="store_true", help="validate baseline and tolerances, then exit")
    ap.add_argument("--junit", help="write JUnit XML here")
    ap.add_argument("--summary-md", help="write a Markdown summary here")
    ap.add_argument("results", nargs="*")
    a = ap.parse_args(argv)
    metrics = [m for m in a.metrics.split(",") if m]
    bad = [m for m in metrics if m not in rates.METRICS]
    if bad:
        ap.error("unknown metric(s): %s" % ",".join(bad))
    try:
        a.slope_tol = finite_positive("--slope-tol", a.slope_tol)
        a.err_tol = finite_positive("--err-tol", a.err_tol)
        a.err_floor = finite_positive("--err-floor", a.err_floor, allow_zero=True)
        if a.finest < 2:
            raise BadInput("--finest must be >= 2, got %d" % a.finest)
        nbase = validate_baseline(a.baseline, metrics, case_names(a.cases) if a.cases else None, a.levels)
    except BadInput as ex:
        print("gate: %s" % ex, file=sys.stderr)
        return 2
    if a.check_only:
        print("gate: baseline %s valid (%d rows); tolerances ok" % (a.baseline, nbase))
        return 0
    if not a.results:
        ap.error("no result files given")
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
    checks = []     # JUnit: (family, case, variant, check name, "pass"/"fail"/"skip", message)
    for p in missing_files:
        problems.append(("no-results", p, "-", "-", "-", "-", "-", "file missing"))
        checks.append(("-", p, "-", "results file", "fail", "results file %s missing" % p))
    if a.failures and os.path.exists(a.failures):
        with open(a.failures) as f:
            next(f, None)
            for ln in f:
                fl = ln.rstrip("\n").split("\t")
                if len(fl) >= 4 and fl[0]:
                    problems.append(("run-failed", fl[0], "all", fl[2], "-", "-", "-", fl[3][:80]))
                    checks.append((fl[1], fl[0], "all", "run level %s" % fl[2], "fail", "run failed: %s" % fl[3]))

    bmap = {key(r): r for r in base}
    nmap = {key(r): r for r in new}
    for k in sorted(bmap):
        if k not in nmap:
            problems.append(("missing", k[0], k[1], str(k[2]), "-", "present", "absent", "-"))
            checks.append((bmap[k]["family"], k[0], k[1], "level %d present" % k[2], "fail",
                           "level %d is in the baseline but not in the results" % k[2]))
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
            cid = (b["family"], k[0], k[1], "level %d %s" % (k[2], m))
            if not math.isfinite(en):
                problems.append(("error-nan", k[0], k[1], str(k[2]), m, rates.fmt(eb, "%.4e"), str(en), "-"))
                checks.append(cid + ("fail", "%s = %s (baseline %s): not a finite number" % (m, en, rates.fmt(eb, "%.4e"))))
                continue
            if not math.isfinite(eb) or (abs(eb) < a.err_floor and abs(en) < a.err_floor):
                checks.append(cid + ("skip", "baseline %.4e and new %.4e below the floor %g" % (eb, en, a.err_floor)))
                continue
            ncmp += 1
            rel = (en - eb) / eb if eb != 0 else float("inf")
            row = ("error", k[0], k[1], str(k[2]), m, "%.4e" % eb, "%.4e" % en, "%+.2f%%" % (100 * rel))
            msg = "%s baseline %.6e new %.6e change %+.2f%% (tolerance +%g%%)" % (m, eb, en, 100 * rel, 100 * a.err_tol)
            if rel > a.err_tol:
                problems.append(row)
            elif rel < -a.err_tol:
                improvements.append(row)
            checks.append(cid + ("fail" if rel > a.err_tol else "pass", msg))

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
            lv = "L%d-%d" % (levels[-min(a.finest, len(levels))], levels[-1])
            cid = (gk[1], gk[0], gk[2], "slope %s %s" % (lv, m))
            if max(abs(x) for x in eb) < a.err_floor and max(abs(x) for x in en) < a.err_floor:
                checks.append(cid + ("skip", "errors below the floor %g" % a.err_floor))
                continue
            sb = rates.ls_slope([r["h_mean"] for r in rb], eb, a.finest)
            sn = rates.ls_slope([r["h_mean"] for r in rn], en, a.finest)
            if not math.isfinite(sb):
                checks.append(cid + ("skip", "no finite baseline slope"))
                continue
            nslope += 1
            if not math.isfinite(sn):
                problems.append(("slope", gk[0], gk[2], lv, m, "%.3f" % sb, "nan", "-"))
                checks.append(cid + ("fail", "slope baseline %.3f new nan" % sb))
                continue
            row = ("slope", gk[0], gk[2], lv, m, "%.3f" % sb, "%.3f" % sn, "%+.3f" % (sn - sb))
            if sn < sb - a.slope_tol:
                problems.append(row)
            elif sn > sb + a.slope_tol:
                improvements.append(row)
            checks.append(cid + ("fail" if sn < sb - a.slope_tol else "pass",
                                 "slope of %s baseline %.4f new %.4f change %+.4f (tolerance -%g)"
                                 % (m, sb, sn, sn - sb, a.slope_tol)))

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
    if ncmp + nslope == 0 and not problems:
        problems.append(("nothing-compared", "-", "-", "-", "-", "-", "-", "no error or slope compared"))
        checks.append(("-", "-", "-", "anything compared", "fail", "no error and no slope was compared"))
        print("gate: nothing was compared (no common rows above the floor): not a pass")
    verdict = "FAIL" if problems else "PASS"
    print("gate: %s (%d errors and %d slopes compared, %d regressions, %d improvements)" % (
        verdict, ncmp, nslope, len(problems), len(improvements)))
    if a.junit:
        write_junit(a.junit, checks)
    if a.summary_md:
        write_summary_md(a.summary_md, verdict, checks, problems, improvements, notes, ncmp, nslope, a)
    return 1 if problems else 0


def write_junit(path, checks):
    """One <testsuite> per family, one <testcase> per check (classname gate.FAMILY.CASE.VARIANT)."""
    root = ET.Element("testsuites", name="dt2 gate", tests=str(len(checks)),
                      failures=str(sum(1 for c in checks if c[4] == "fail")), errors="0",
                      skipped=str(sum(1 for c in checks if c[4] == "skip")))
    for fam in sorted(set(c[0] for c in checks)):
        cs = [c for c in checks if c[0] == fam]
        suite = ET.SubElement(root, "testsuite", name="gate.%s" % fam, tests=str(len(cs)),
                              failures=str(sum(1 for c in cs if c[4] == "fail")), errors="0",
                              skipped=str(sum(1 for c in cs if c[4] == "skip")), time="0")
        for f, case, var, name, st, msg in cs:
            tc = ET.SubElement(suite, "testcase", classname="gate.%s.%s.%s" % (f, case, var), name=name, time="0")
            if st == "fail":
                ET.SubElement(tc, "failure", message=msg, type="regression").text = msg
            elif st == "skip":
                ET.SubElement(tc, "skipped", message=msg)
    if hasattr(ET, "indent"):
        ET.indent(root)
    with runtools.atomic_open(path) as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n')
        f.write(ET.tostring(root, encoding="unicode"))
        f.write("\n")


def write_summary_md(path, verdict, checks, problems, improvements, notes, ncmp, nslope, a):
    nfail = sum(1 for c in checks if c[4] == "fail")
    L = ["## dt2 gate: %s" % ("PASS :white_check_mark:" if verdict == "PASS" else "FAIL :x:"), "",
         "%d checks: %d errors and %d slopes compared, %d failed, %d skipped (below the floor %g); "
         "tolerances: error +%g %%, slope -%g. Baseline `%s`." % (
             len(checks), ncmp, nslope, nfail, sum(1 for c in checks if c[4] == "skip"), a.err_floor,
             100 * a.err_tol, a.slope_tol, a.baseline), ""]
    for title, rows in (("Regressions", problems), ("Improvements", improvements)):
        if rows:
            L += ["### %s (%d)" % (title, len(rows)), "",
                  "| kind | case | variant | level | metric | baseline | new | change |",
                  "|:---|:---|:---|---:|:---|---:|---:|---:|"]
            L += ["| " + " | ".join(str(x).replace("|", "\\|") for x in r) + " |" for r in rows[:30]]
            if len(rows) > 30:
                L.append("| ... %d more | | | | | | | |" % (len(rows) - 30))
            L.append("")
    L += ["- note: %s" % n for n in notes]
    L.append("")
    L.append("Exit status: 0 pass, 1 regression, 2 usage or setup error. Details: `results/gate.xml` (JUnit).")
    runtools.atomic_write(path, "\n".join(L) + "\n")


if __name__ == "__main__":
    runtools.on_signals()
    sys.exit(main())
