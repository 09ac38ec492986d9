#!/usr/bin/env python3
"""rates.py: convergence rates for the harness TSVs (python3 stdlib only).

Shared helpers (imported by sweep.py, gate.py and report.py):
  pairwise_rates(h, e)      log(e_l/e_{l+1}) / log(h_l/h_{l+1}) between consecutive levels
  ls_slope(h, e, k=3)       least-squares slope of log e against log h over the finest k levels
  read_rows(paths)          rows of harness TSVs (dicts; numeric columns as float)
  summarize(rows, k)        per case, variant and metric: slope, rates, finest error, ...

Command line:
  rates.py summary [--finest K] [--tsv OUT.tsv] [--json OUT.json] FILE.tsv...
      writes the summary table (one row per case, variant and error metric)
  rates.py show [--finest K] [--metric M] FILE.tsv...
      prints the pairwise rates and fitted slope of each case and variant
  rates.py history --summary results/summary.json --out results/history.tsv [--metric M]
                   [--date ISO] [--commit SHA]
      appends one row per case and variant (date commit case family variant metric
      levels finest_k slope err_finest h_finest nv_finest) to the history file

h is the mean edge length (column h_mean). Errors that are zero, negative or not finite
give no rate (NaN), and are left out of the fit.
"""
import argparse
import csv
import json
import math
import os
import sys

COLUMNS = ["case", "family", "level", "variant", "nv", "ne", "nf", "h_mean",
           "err_mass", "err_l2", "err_edge_l2", "err_edge_max",
           "t_load", "t_patches", "t_assembly", "t_factor", "t_solve", "ngrown"]
# Appended by the harness after COLUMNS (harness/regions.c, docs/metrics.md): the errors restricted to
# the interior (planar: faces at distance >= region_r from the boundary) or to the faces away from the
# poles (sphere: geodesic distance >= region_r), "_out" the boundary layer / polar caps; nan if empty.
REGION_COLUMNS = ["region_r", "nf_in", "area_out", "err_mass_in", "err_mass_out", "err_l2_in",
                  "err_l2_out", "share_out"]
REGION_METRICS = ["err_mass_in", "err_mass_out", "err_l2_in", "err_l2_out"]
KEY_COLUMNS = ["case", "family", "variant"]
INT_COLUMNS = ["level", "nv", "ne", "nf", "ngrown", "nf_in"]
METRICS = ["err_mass", "err_l2", "err_edge_l2", "err_edge_max"]
TIMINGS = ["t_load", "t_patches", "t_assembly", "t_factor", "t_solve"]
VARIANTS = ["full", "mean", "oracle"]
DEFAULT_METRIC = "err_mass"
DEFAULT_FINEST = 3
NAN = float("nan")


def _ok(x):
    return x is not None and math.isfinite(x) and x > 0.0


def pairwise_rates(h, e):
    """Rates between consecutive entries (sorted by level, coarse to fine): len(h)-1 values."""
    out = []
    for i in range(len(h) - 1):
        if _ok(h[i]) and _ok(h[i + 1]) and _ok(e[i]) and _ok(e[i + 1]) and h[i] != h[i + 1]:
            out.append(math.log(e[i] / e[i + 1]) / math.log(h[i] / h[i + 1]))
        else:
            out.append(NAN)
    return out


def ls_slope(h, e, k=DEFAULT_FINEST):
    """Least-squares slope of log(e) vs log(h) over the last k (finest) entries.

    NaN if fewer than two usable points remain."""
    pts = [(math.log(a), math.log(b)) for a, b in zip(h[-k:] if k > 0 else h, e[-k:] if k > 0 else e)
           if _ok(a) and _ok(b)]
    if len(pts) < 2:
        return NAN
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    if sxx == 0.0:
        return NAN
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx


def to_float(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return NAN


def read_rows(paths):
    """Rows of one or more harness TSVs (with header line). Numbers parsed."""
    rows = []
    for p in paths:
        with open(p, newline="") as f:
            rd = csv.DictReader(f, delimiter="\t")
            if rd.fieldnames is None:
                continue
            missing = [c for c in ("case", "family", "level", "variant", "h_mean") if c not in rd.fieldnames]
            if missing:
                raise ValueError("%s: missing columns %s" % (p, ",".join(missing)))
            for r in rd:
                if r.get("case") is None or r["case"].startswith("#"):
                    continue
                for c in list(r.keys()):
                    if c is None:
                        raise ValueError("%s: row with too many fields: %r" % (p, r))
                    if c in KEY_COLUMNS:
                        continue
                    if c in INT_COLUMNS:
                        try:
                            r[c] = int(r[c])
                        except (TypeError, ValueError):
                            r[c] = int(to_float(r[c])) if math.isfinite(to_float(r[c])) else -1
                    else:
                        r[c] = to_float(r[c])
                rows.append(r)
    return rows


def group(rows):
    """{(case, family, variant): [rows sorted by level]}."""
    g = {}
    for r in rows:
        g.setdefault((r["case"], r["family"], r["variant"]), []).append(r)
    for v in g.values():
        v.sort(key=lambda r: r["level"])
    return g


def fmt(x, spec="%.3f"):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "nan"
    return spec % x


def summarize(rows, k=DEFAULT_FINEST, metrics=METRICS):
    """One dict per (case, family, variant, metric), sorted."""
    out = []
    for (case, fam, var), rs in sorted(group(rows).items()):
        h = [r["h_mean"] for r in rs]
        for m in metrics:
            if m not in rs[0]:
                continue
            e = [r[m] for r in rs]
            rates = pairwise_rates(h, e)
            fin = [x for x in e if math.isfinite(x)]
            out.append({
                "case": case, "family": fam, "variant": var, "metric": m,
                "levels": [r["level"] for r in rs],
                "nlevels": len(rs),
                "finest_k": min(k, len(rs)),
                "slope": ls_slope(h, e, k),
                "rates": rates,
                "err_coarsest": e[0],
                "err_finest": e[-1],
                "h_finest": h[-1],
                "nv_finest": rs[-1].get("nv", -1),
                "level_finest": rs[-1]["level"],
                "decreasing": bool(len(fin) == len(e) and len(e) >= 2 and e[-1] < e[0]),
                "monotone": bool(len(fin) == len(e) and all(e[i + 1] < e[i] for i in range(len(e) - 1))),
            })
    return out


SUMMARY_COLUMNS = ["case", "family", "variant", "metric", "nlevels", "finest_k", "slope",
                   "rates", "err_coarsest", "err_finest", "h_finest", "nv_finest",
                   "decreasing", "monotone"]


def write_summary_tsv(summary, path):
    with open(path, "w") as f:
        f.write("\t".join(SUMMARY_COLUMNS) + "\n")
        for s in summary:
            vals = []
            for c in SUMMARY_COLUMNS:
                v = s[c]
                if c == "rates":
                    v = ",".join(fmt(x, "%.4f") for x in v) if v else "-"
                elif c == "slope":
                    v = fmt(v, "%.4f")
                elif c in ("err_coarsest", "err_finest", "h_finest"):
                    v = fmt(v, "%.6e")
                elif c in ("decreasing", "monotone"):
                    v = "yes" if v else "no"
                vals.append(str(v))
            f.write("\t".join(vals) + "\n")


def _json_clean(x):
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, list):
        return [_json_clean(y) for y in x]
    if isinstance(x, dict):
        return {k: _json_clean(v) for k, v in x.items()}
    return x


def write_summary_json(summary, path, meta=None):
    """{"meta": ..., "cases": {case: {"family": F, "variants": {variant: {metric: {...}}}}}}."""
    cases = {}
    for s in summary:
        c = cases.setdefault(s["case"], {"family": s["family"], "variants": {}})
        d = {k: v for k, v in s.items() if k not in ("case", "family", "variant", "metric")}
        c["variants"].setdefault(s["variant"], {})[s["metric"]] = d
    doc = {"meta": meta or {}, "cases": cases}
    with open(path, "w") as f:
        json.dump(_json_clean(doc), f, indent=1, sort_keys=True)
        f.write("\n")


HISTORY_COLUMNS = ["date", "commit", "case", "family", "variant", "metric", "levels", "finest_k",
                   "slope", "err_finest", "h_finest", "nv_finest"]


def append_history(summary_json, out, metric, date, commit):
    with open(summary_json) as f:
        doc = json.load(f)
    new = not os.path.exists(out) or os.path.getsize(out) == 0
    n = 0
    with open(out, "a") as f:
        if new:
            f.write("\t".join(HISTORY_COLUMNS) + "\n")
        for case in sorted(doc["cases"]):
            c = doc["cases"][case]
            for var in VARIANTS:
                d = c["variants"].get(var, {}).get(metric)
                if d is None:
                    continue
                num = lambda x, sp: "nan" if x is None else sp % x
                f.write("\t".join([date, commit, case, c["family"], var, metric, str(d["nlevels"]),
                                   str(d["finest_k"]), num(d["slope"], "%.4f"), num(d["err_finest"], "%.6e"),
                                   num(d["h_finest"], "%.6e"), str(d["nv_finest"])]) + "\n")
                n += 1
    return n


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    a = sub.add_parser("summary", help="write summary TSV/JSON")
    a.add_argument("--finest", type=int, default=DEFAULT_FINEST, help="levels in the LS fit (default 3)")
    a.add_argument("--tsv")
    a.add_argument("--json")
    a.add_argument("files", nargs="+")
    b = sub.add_parser("show", help="print rates")
    b.add_argument("--finest", type=int, default=DEFAULT_FINEST)
    b.add_argument("--metric", default=DEFAULT_METRIC)
    b.add_argument("files", nargs="+")
    c = sub.add_parser("history", help="append to the nightly history")
    c.add_argument("--summary", default="results/summary.json")
    c.add_argument("--out", default="results/history.tsv")
    c.add_argument("--metric", default=DEFAULT_METRIC)
    c.add_argument("--date", default=None, help="ISO date (default: now, UTC)")
    c.add_argument("--commit", default=None, help="default: git rev-parse --short HEAD")
    args = ap.parse_args(argv)
    if args.cmd == "history":
        import subprocess
        import time
        date = args.date or time.strftime("%Y-%m-%dT%H:%M:%S", time.gmtime())
        commit = args.commit
        if commit is None:
            try:
                commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], stdout=subprocess.PIPE,
                                        stderr=subprocess.DEVNULL, text=True).stdout.strip() or "unknown"
            except OSError:
                commit = "unknown"
        try:
            n = append_history(args.summary, args.out, args.metric, date, commit)
        except (OSError, ValueError, KeyError) as ex:
            print("rates.py history: %s" % ex, file=sys.stderr)
            return 2
        print("rates.py: %d rows appended to %s" % (n, args.out), file=sys.stderr)
        return 0
    if args.finest < 2:
        ap.error("--finest must be >= 2")
    try:
        rows = read_rows(args.files)
    except (OSError, ValueError) as ex:
        print("rates.py: %s" % ex, file=sys.stderr)
        return 2
    if args.cmd == "summary":
        s = summarize(rows, args.finest)
        if args.tsv:
            write_summary_tsv(s, args.tsv)
        if args.json:
            write_summary_json(s, args.json, {"finest_k": args.finest, "sources": args.files})
        if not args.tsv and not args.json:
            write_summary_tsv(s, "/dev/stdout")
        return 0
    s = summarize(rows, args.finest, [args.metric])
    print("%-24s %-8s %8s  %s" % ("case", "variant", "slope", "pairwise rates"))
    for x in s:
        print("%-24s %-8s %8s  %s" % (x["case"], x["variant"], fmt(x["slope"]),
                                       " ".join(fmt(r) for r in x["rates"])))
    return 0


if __name__ == "__main__":
    sys.exit(main())
