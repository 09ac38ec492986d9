#!/usr/bin/env python3
"""report.py: generate REPORT.md from results/ (python3 stdlib only). Never edit REPORT.md by hand.

  report.py [--results results] [--out REPORT.md] [--finest K] [--metric err_mass]
            [--timing build=S,meshing=S,...] [--jobs N] [--levels N]

Reads results/<family>.tsv (every harness row), results/cases.tsv, results/failures.tsv,
results/meshes.tsv, results/run_info.json, results/fig1.tsv and results/fig1_meshes.tsv; every
number in the report comes from one of them (the header's commit, machine and package
versions come from git, /proc and dpkg). --timing stage seconds measured by run_all.sh are
stored in results/run_info.json as "stage_seconds" before the report is written.
"""
import argparse
import csv
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rates  # noqa: E402
from rates import fmt  # noqa: E402

FAMILIES = ["disk", "concave", "sphere"]
FAMILY_TITLE = {"disk": "Unit disk", "concave": "Concave polygon", "sphere": "Unit sphere", "fig1": "Fig. 1 meshes"}

# Criteria (stated in the report; fixed before looking at any result).
SLOPE_MIN = 0.9                    # claim 1: LS slope of the full variant >= 0.9 in every Fig. 7 case
DIRAC_LO, DIRAC_HI = 0.02, 0.27    # claim 2: err_mean / err_full - 1 in [2 %, 27 %]
FIG1_CLAIM = [(173, 0.007), (609, 0.001)]   # claim 3: |V| and relative error
FIG1_FACTOR = 2.0                  # claim 3: measured within a factor 2 of the stated error
FIG2_FACTOR = 2.0                  # Fig. 2: irregular vs uniform sphere errors within a factor 2 per level
ABLATION = {"disk": "disk-lloyd", "concave": "concave-lloyd", "sphere": "sphere-regular"}
EQUAL_TOL = 5e-4                   # claim 2 wording only: |mean/full - 1| below this is reported as "equal"


def sh(cmd):
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, shell=isinstance(cmd, str))
        return p.stdout.strip() if p.returncode == 0 else ""
    except OSError:
        return ""


def read_tsv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f, delimiter="\t"))


def dpkg_versions(patterns):
    out = []
    for pat in patterns:
        for ln in sh(["dpkg-query", "-W", "-f=${db:Status-Abbrev} ${Package} ${Version}\n", pat]).splitlines():
            f = ln.split()
            if len(f) >= 3 and f[0].startswith("ii"):
                out.append("%s %s" % (f[1], f[2]))
    return ", ".join(sorted(set(out))) or "not installed"


def header_info():
    commit = sh(["git", "rev-parse", "--short=12", "HEAD"]) or "unknown"
    subject = sh(["git", "log", "-1", "--format=%s"])
    dirty = sh(["git", "status", "--porcelain", "--untracked-files=no", "--", "core", "harness", "meshgen",
                "cases", "tools", "scripts", "plots/*.gp", "run_all.sh", "Makefile"])
    cpu = ""
    try:
        with open("/proc/cpuinfo") as f:
            for ln in f:
                if ln.startswith("model name"):
                    cpu = ln.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    mem = ""
    try:
        with open("/proc/meminfo") as f:
            for ln in f:
                if ln.startswith("MemTotal"):
                    mem = "%.1f GiB" % (int(ln.split()[1]) / 1048576.0)
                    break
    except OSError:
        pass
    return {
        "commit": commit + (" (with uncommitted changes to tracked sources)" if dirty else ""),
        "subject": subject,
        "date": time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime()),
        "machine": "%s %s %s; %s; %d cores; %s" % (platform.system(), platform.release(), platform.machine(),
                                                   cpu or "cpu unknown", os.cpu_count() or 0, mem or "memory unknown"),
        "cc": sh("${CC:-gcc} --version | head -n 1") or "unknown",
        "cxx": sh("${CXX:-g++} --version | head -n 1") or "unknown",
        "cgal": dpkg_versions(["libcgal-dev"]),
        "cholmod": dpkg_versions(["libcholmod*", "libsuitesparse-dev"]),
        "lapack": dpkg_versions(["liblapack3", "liblapacke", "libopenblas0*"]),
        "other": dpkg_versions(["libinih1", "libinih-dev", "libmatheval1", "libmatheval-dev", "gnuplot-nox", "python3"]),
    }


def pct(x, spec="%.1f"):
    return "nan" if x is None or not math.isfinite(x) else (spec % (100.0 * x)) + " %"


def e3(x):
    return fmt(x, "%.3e")


class Report:
    def __init__(self, a):
        self.a = a
        self.res = a.results
        self.metric = a.metric
        self.lines = []
        self.cases = read_tsv(os.path.join(self.res, "cases.tsv"))
        self.case_by_name = {c["name"]: c for c in self.cases}
        self.rows = []
        self.families = []
        for fam in FAMILIES + sorted(set(c["domain"] for c in self.cases) - set(FAMILIES)):
            p = os.path.join(self.res, "%s.tsv" % fam)
            if os.path.exists(p):
                self.rows += rates.read_rows([p])
                self.families.append(fam)
        self.groups = rates.group(self.rows)
        self.summary = rates.summarize(self.rows, a.finest)
        self.sm = {(s["case"], s["variant"], s["metric"]): s for s in self.summary}
        self.failures = read_tsv(os.path.join(self.res, "failures.tsv"))
        self.meshes = read_tsv(os.path.join(self.res, "meshes.tsv"))
        self.fig1 = rates.read_rows([os.path.join(self.res, "fig1.tsv")]) if os.path.exists(
            os.path.join(self.res, "fig1.tsv")) else []
        self.fig1_meshes = read_tsv(os.path.join(self.res, "fig1_meshes.tsv"))
        self.fig1_fail = read_tsv(os.path.join(self.res, "fig1_failures.tsv"))
        self.info = {}
        ip = os.path.join(self.res, "run_info.json")
        if os.path.exists(ip):
            with open(ip) as f:
                self.info = json.load(f)

    def w(self, s=""):
        self.lines.append(s)

    def table(self, head, rows, align=None):
        esc = lambda x: str(x).replace("\\|", "|").replace("|", "\\|")
        head = [esc(h) for h in head]
        rows = [[esc(x) for x in r] for r in rows]
        self.w("| " + " | ".join(head) + " |")
        al = align or ["r"] * len(head)
        self.w("|" + "|".join(":---" if x == "l" else "---:" if x == "r" else ":---:" for x in al) + "|")
        for r in rows:
            self.w("| " + " | ".join(str(x) for x in r) + " |")
        self.w()

    def fig7_cases(self, fam=None):
        return [c["name"] for c in self.cases if c["fig7"] == "yes" and (fam is None or c["domain"] == fam)]

    def label(self, name):
        c = self.case_by_name.get(name)
        return "%s (%s)" % (name, c["color"]) if c else name

    # ------------------------------------------------------------ sections
    def head(self):
        h = header_info()
        self.w("# REPORT: convergence of the discrete covariant derivative (Fig. 7, Fig. 1, Sec. 6.1)")
        self.w()
        self.w("Generated by `./run_all.sh` through `scripts/report.py` from the files in `results/`: "
               "do not edit by hand. Paper: de Goes et al., *Discrete 2-Tensor Fields on Triangulations*, SGP 2014. "
               "Known differences between the paper's printed formulas and what we implement: "
               "[docs/errata.md](docs/errata.md). The cases (one INI file each, `cases/*.ini`) and their conventions, "
               "e.g. the sphere cases on the orthonormal coframe (dtheta, sin(theta) dphi): "
               "[cases/README.md](cases/README.md).")
        self.w()
        st = self.info.get("stage_seconds", {})
        sweep_desc = "levels 0..%d of the default families (%s), %d cases, %d harness runs on %d jobs, %d failed" % (
            self.info.get("levels", 0) - 1, ", ".join(self.families), len(self.cases), self.info.get("runs", 0),
            self.info.get("jobs", 0), self.info.get("failures", 0))
        self.table(["", ""], [
            ["commit", "`%s` %s" % (h["commit"], h["subject"])],
            ["date", h["date"]],
            ["machine", h["machine"]],
            ["C compiler", h["cc"]],
            ["C++ compiler", h["cxx"]],
            ["CGAL", h["cgal"]],
            ["CHOLMOD", h["cholmod"]],
            ["LAPACK / BLAS", h["lapack"]],
            ["other", h["other"]],
            ["sweep", sweep_desc],
            ["wall time (s)", ", ".join("%s %s" % (k, v) for k, v in st.items()) if st else
             "sweep %s" % self.info.get("sweep_seconds", "?")],
        ], ["l", "l"])

    def fig7(self):
        self.w("## Fig. 7")
        self.w()
        self.w("![Fig. 7: error against mean edge length, disk / concave polygon / sphere](plots/fig7.png)")
        self.w()
        self.w("Also as [SVG](plots/fig7.svg); one plot per case in `plots/case-<name>.png`; "
               "gnuplot scripts `plots/fig7.gp`, `plots/case.gp` rerun on the TSVs.")
        self.w()
        self.w("**Which error?** The paper plots \"the residual of the discrete covariant derivative w.r.t. its "
               "analytical solution\" and does not say in which norm. We plot `%s` by default: " % self.metric +
               "the relative error of omega_h in the M^Id norm (the Galerkin mass matrix of the Whitney 1-forms) "
               "against the edge integrals of the exact omega. The tables below also give `err_l2` (relative "
               "continuous L2 error of the Whitney reconstruction), `err_edge_l2` and `err_edge_max` (relative "
               "l2 and max errors of the edge values). h is the mean edge length of the mesh. Variants: `full` "
               "(mean tensor + Dirac residual tensors, the paper's method), `mean` (mean tensor per patch only), "
               "`oracle` (the analytic tensor in place of the fitted one).")
        self.w()

    def claims(self):
        m, K = self.metric, self.a.finest
        self.w("## The paper's claims against our measurements")
        self.w()
        self.w("Criteria, fixed before any run and not tuned afterwards:")
        self.w()
        self.w("1. *Linear convergence* (Fig. 7): reproduced if the least-squares slope of log `%s` against log h "
               "over the finest %d levels is >= %.1f for the `full` variant in every Fig. 7 case." % (m, K, SLOPE_MIN))
        self.w("2. *Without the Dirac residuals the relative residual is 2 %% to 27 %% larger* (Sec. 6.1; \"up to "
               "27 %%\" in the Fig. 7 caption): we compute `%s(mean) / %s(full) - 1` per Fig. 7 case at the finest "
               "level. Reproduced if every case lies in [%.0f %%, %.0f %%]; partly reproduced if every case is "
               "positive (the residuals always help) but some lie outside that range; not reproduced if in some "
               "case the mean-only variant is as good or better." % (m, m, 100 * DIRAC_LO, 100 * DIRAC_HI))
        self.w("3. *Fig. 1*: pink (alpha = -2xy dx - x^2 dy, beta = dx) on the concave polygon has a relative "
               "residual of 0.7 %% at |V| = 173 and 0.1 %% at |V| = 609. Our meshes come from `meshgen concave --h H` "
               "with H searched deterministically for |V| closest to each target. Reproduced if `%s` of `full` is "
               "within a factor %g of the stated value on both meshes (the paper's meshes and its metric are "
               "unknown: the concave polygon is ours, see meshgen/)." % (m, FIG1_FACTOR))
        self.w()
        rows = []
        # (1)
        f7 = self.fig7_cases()
        sl = [(c, self.sm.get((c, "full", m), {}).get("slope", float("nan"))) for c in f7]
        have = [x for x in sl if math.isfinite(x[1])]
        if have and len(have) == len(f7):
            lo = min(have, key=lambda x: x[1])
            hi = max(have, key=lambda x: x[1])
            below = [c for c, s in have if s < SLOPE_MIN]
            verdict = "**reproduced**" if not below else "**not reproduced** (below %.1f: %s)" % (
                SLOPE_MIN, ", ".join("%s %.2f" % (c, s) for c, s in have if s < SLOPE_MIN))
            meas = "full: slopes %.2f (%s) to %.2f (%s) over %d Fig. 7 cases" % (lo[1], lo[0], hi[1], hi[0], len(have))
            for v in ("mean", "oracle"):
                vs = [self.sm.get((c, v, m), {}).get("slope", float("nan")) for c in f7]
                vs = [x for x in vs if math.isfinite(x)]
                if vs:
                    meas += "; %s: %.2f to %.2f" % (v, min(vs), max(vs))
        else:
            verdict = "**not measured** (%d of %d Fig. 7 cases have a slope)" % (len(have), len(f7))
            meas = "-"
        rows.append(["1. linear convergence", meas, verdict])
        # (2)
        rr = []
        for c in f7:
            rf, rm = self.sm.get((c, "full", m)), self.sm.get((c, "mean", m))
            if rf and rm and rf["err_finest"] > 0:
                rr.append((c, rm["err_finest"] / rf["err_finest"] - 1.0, rf["nv_finest"]))
        if rr and len(rr) == len(f7):
            lo, hi = min(rr, key=lambda x: x[1]), max(rr, key=lambda x: x[1])
            if all(DIRAC_LO <= r <= DIRAC_HI for _, r, _ in rr):
                verdict = "**reproduced**"
            elif all(r > 0 for _, r, _ in rr):
                out = [(c, r) for c, r, _ in rr if not DIRAC_LO <= r <= DIRAC_HI]
                verdict = "**partly reproduced**: the residuals help in every case, but %d of %d cases lie outside " \
                          "[2 %%, 27 %%] (%s)" % (len(out), len(rr), ", ".join("%s %s" % (c, pct(r)) for c, r in out))
            else:
                better = [(c, r) for c, r, _ in rr if r < -EQUAL_TOL]
                equal = [(c, r) for c, r, _ in rr if -EQUAL_TOL <= r <= 0]
                parts = []
                if better:
                    parts.append("the mean-only variant is better in %s" % ", ".join(
                        "%s (%s)" % (c, pct(r)) for c, r in better))
                if equal:
                    parts.append("equal to within %s in %s" % (pct(EQUAL_TOL, "%.2f"), ", ".join(c for c, _ in equal)))
                verdict = "**not reproduced**: " + "; ".join(parts)
            meas = "%s (%s) to %s (%s) at the finest level" % (pct(lo[1]), lo[0], pct(hi[1]), hi[0])
        else:
            verdict, meas = "**not measured**", "-"
        rows.append(["2. Dirac residuals: 2-27 % smaller residual", meas, verdict])
        # (3)
        if len(self.fig1) and not self.fig1_fail:
            f1 = {r["level"]: r for r in self.fig1 if r["variant"] == "full"}
            parts, ratios = [], []
            for i, (nv_c, e_c) in enumerate(FIG1_CLAIM):
                r = f1.get(i)
                if r is None:
                    parts.append("|V| %d: no result" % nv_c)
                    ratios.append((nv_c, float("nan")))
                    continue
                q = r[m] / e_c
                ratios.append((r["nv"], q))
                parts.append("|V| = %d (target %d): %s (paper %s, ratio %.2f)" % (r["nv"], nv_c, pct(r[m], "%.2f"),
                                                                                pct(e_c, "%.1f"), q))
            if all(math.isfinite(q) and 1.0 / FIG1_FACTOR <= q <= FIG1_FACTOR for _, q in ratios):
                verdict = "**reproduced** (within a factor %g)" % FIG1_FACTOR
            else:
                verdict = "**not reproduced**: our error is " + " and ".join(
                    "%.2fx the paper's at |V| = %d" % (q, nv) for nv, q in ratios) + \
                    " (criterion: within a factor %g)" % FIG1_FACTOR
            meas = "; ".join(parts)
        else:
            verdict, meas = "**not measured** (no results/fig1.tsv or a failed run)", "-"
        rows.append(["3. Fig. 1: 0.7 % at |V| = 173, 0.1 % at |V| = 609", meas, verdict])
        self.table(["claim", "measured (`%s`)" % m, "verdict"], rows, ["l", "l", "l"])
        # acceptance: decreasing errors
        nondec = [s for s in self.summary if s["metric"] == m and not s["decreasing"]]
        ncase = len(set(s["case"] for s in self.summary))
        self.w("Check of the issue's acceptance rule (the error of every variant decreases from the first to the "
               "last level, in every case): %s." % (
                   "holds for all %d cases x 3 variants" % ncase if not nondec else "**fails** for " + ", ".join(
                       "%s/%s (%s -> %s)" % (s["case"], s["variant"], e3(s["err_coarsest"]), e3(s["err_finest"]))
                       for s in nondec)))
        self.w()
        if len(self.fig1) and not self.fig1_fail:
            f1 = {r["level"]: r for r in self.fig1 if r["variant"] == "full"}
            sq = ["%s at |V| = %d" % (pct(f1[i][m] ** 2, "%.2f"), f1[i]["nv"]) for i in range(len(FIG1_CLAIM)) if i in f1]
            if sq:
                rate = "-"
                if 0 in f1 and 1 in f1 and f1[0]["h_mean"] > f1[1]["h_mean"] > 0:
                    rate = "%.2f" % (math.log(FIG1_CLAIM[0][1] / FIG1_CLAIM[1][1]) /
                                     math.log(f1[0]["h_mean"] / f1[1]["h_mean"]))
                self.w("Observation on claim 3, not a verdict: the paper does not define its \"numerical residual\". "
                       "The *squared* relative error (`%s`^2) of `full` on the same meshes is %s, against the paper's "
                       "0.7 %% and 0.1 %%. The paper's two numbers imply a rate of %s against the mean edge lengths "
                       "of our two meshes, far above the linear convergence of Fig. 7, and a squared-norm ratio "
                       "would fit them better than the norm ratio; we keep the norm ratio everywhere."
                       % (m, " and ".join(sq), rate))
                self.w()
        # per case table for claim 2
        if rr:
            self.w("Claim 2 per case (finest level, `%s`):" % m)
            self.w()
            t = []
            for c, r, nv in rr:
                rf, rm = self.sm[(c, "full", m)], self.sm[(c, "mean", m)]
                fam = self.case_by_name[c]["domain"]
                gf = {x["level"]: x[m] for x in self.groups.get((c, fam, "full"), [])}
                gm = {x["level"]: x[m] for x in self.groups.get((c, fam, "mean"), [])}
                per = [gm[L] / gf[L] - 1.0 for L in sorted(gf) if L in gm and gf[L] > 0]
                t.append([self.label(c), nv, e3(rf["err_finest"]), e3(rm["err_finest"]), pct(r),
                          ", ".join(pct(x) for x in per)])
            self.table(["case", "|V|", "full", "mean", "mean/full - 1", "mean/full - 1 at each level (coarse to fine)"],
                       t, ["l", "r", "r", "r", "r", "l"])

    def slopes(self):
        K = self.a.finest
        self.w("## Fitted slopes")
        self.w()
        self.w("Least-squares slope of log(error) against log(h) over the finest %d levels (`results/summary.tsv`, "
               "`results/summary.json` have them for every metric and the pairwise rates)." % K)
        self.w()
        t = []
        for c in self.cases:
            n = c["name"]
            if not any((n, v, self.metric) in self.sm for v in rates.VARIANTS):
                continue
            r = [self.label(n), c["domain"], "yes" if c["fig7"] == "yes" else "no"]
            for v in rates.VARIANTS:
                r.append(fmt(self.sm.get((n, v, self.metric), {}).get("slope"), "%.2f"))
            for mm in ("err_l2", "err_edge_l2", "err_edge_max"):
                r.append(fmt(self.sm.get((n, "full", mm), {}).get("slope"), "%.2f"))
            t.append(r)
        self.table(["case", "domain", "Fig. 7", "full", "mean", "oracle", "full err_l2", "full err_edge_l2",
                    "full err_edge_max"], t, ["l", "l", "l"] + ["r"] * 6)
        self.w("(first three slope columns: `%s`)" % self.metric)
        self.w()

    def domain_tables(self):
        m = self.metric
        self.w("## Errors per domain")
        self.w()
        self.w("`%s` per level for the three variants, and the pairwise rate log(e_l/e_{l+1}) / log(h_l/h_{l+1}) "
               "into each level; `full err_l2` is the continuous L2 error of the full variant. Rows come from "
               "`results/<domain>.tsv`." % m)
        self.w()
        for fam in self.families:
            self.w("### %s (`results/%s.tsv`)" % (FAMILY_TITLE.get(fam, fam), fam))
            self.w()
            for c in [x["name"] for x in self.cases if x["domain"] == fam]:
                g = {v: self.groups.get((c, fam, v), []) for v in rates.VARIANTS}
                if not any(g.values()):
                    continue
                self.w("**%s** - %s" % (self.label(c), self.case_by_name[c]["label"]))
                self.w()
                levels = sorted(set(r["level"] for v in g.values() for r in v))
                rate = {}
                for v in rates.VARIANTS:
                    rs = g[v]
                    rr = rates.pairwise_rates([r["h_mean"] for r in rs], [r[m] for r in rs])
                    rate[v] = {rs[i + 1]["level"]: rr[i] for i in range(len(rr))}
                byl = {v: {r["level"]: r for r in g[v]} for v in rates.VARIANTS}
                t = []
                for L in levels:
                    any_r = next(byl[v][L] for v in rates.VARIANTS if L in byl[v])
                    row = [L, any_r["nv"], "%.4f" % any_r["h_mean"]]
                    row += [e3(byl[v][L][m]) if L in byl[v] else "-" for v in rates.VARIANTS]
                    row += [fmt(rate[v].get(L), "%.2f") if L in rate[v] else "" for v in rates.VARIANTS]
                    row += [e3(byl["full"][L]["err_l2"]) if L in byl["full"] else "-"]
                    t.append(row)
                self.table(["level", "|V|", "h", "full", "mean", "oracle", "rate full", "rate mean",
                            "rate oracle", "full err_l2"], t)

    def fig1_section(self):
        if not self.fig1 and not self.fig1_meshes:
            return
        self.w("## Fig. 1 runs (`results/fig1.tsv`)")
        self.w()
        if self.fig1_meshes:
            self.w("Meshes: `meshgen concave --h H`, H found by a deterministic search for the |V| closest to each "
                   "target (`results/fig1_meshes.tsv`).")
            self.w()
        ms = {int(r["level"]): r for r in self.fig1_meshes}
        t = []
        for r in sorted(self.fig1, key=lambda r: (r["level"], rates.VARIANTS.index(r["variant"]) if r["variant"] in rates.VARIANTS else 9)):
            mm = ms.get(r["level"], {})
            t.append([r["level"], mm.get("target_nv", "-"), mm.get("h_target", "-"), r["nv"], "%.4f" % r["h_mean"],
                      r["variant"]] + [pct(r[x], "%.3f") for x in rates.METRICS])
        self.table(["level", "target |V|", "H", "|V|", "h", "variant"] + rates.METRICS, t)
        for r in self.fig1_fail:
            self.w("- FAILED: level %s: %s" % (r.get("level"), r.get("reason")))
        if self.fig1_fail:
            self.w()

    def mesh_section(self):
        if not self.meshes:
            return
        self.w("## Mesh quality (`results/meshes.tsv`)")
        self.w()
        cols = ["family", "level", "h_target", "nv", "ne", "nf", "euler", "boundary_loops", "h_mean", "h_min",
                "h_max", "angle_min_deg", "angle_max_deg", "obtuse_fraction", "seconds"]
        heads = ["family", "level", "target h", "|V|", "|E|", "|F|", "Euler", "bd loops", "h mean", "h min",
                 "h max", "min angle", "max angle", "obtuse", "meshing s"]

        def short(c, v):
            x = rates.to_float(v)
            if v in ("", "-") or not math.isfinite(x):
                return v or "-"
            if c in ("h_mean", "h_min", "h_max", "h_target"):
                return "%.4g" % x
            if c.startswith("angle"):
                return "%.2f" % x
            if c == "obtuse_fraction":
                return "%.3f" % x
            if c == "seconds":
                return "%.2f" % x
            return v
        self.table(heads, [[short(c, r.get(c, "-")) for c in cols] for r in self.meshes], ["l"] + ["r"] * 14)

    def timing_section(self):
        if not self.rows:
            return
        self.w("## Timings")
        self.w()
        self.w("Stage times reported by the harness (seconds; median over the rows of each family and level, "
               "all cases and variants), wall time of one harness run (all three variants; median and max over "
               "cases, `results/run_info.json`), and the number of patches the boundary rule had to grow "
               "(max over rows).")
        self.w()
        per = {}
        for x in self.info.get("per_run", []):
            per.setdefault((x["family"], x["level"]), []).append(x["seconds"])
        t = []
        for fam in self.families:
            for L in sorted(set(r["level"] for r in self.rows if r["family"] == fam)):
                rs = [r for r in self.rows if r["family"] == fam and r["level"] == L]
                row = [fam, L, rs[0]["nv"]]
                for c in rates.TIMINGS:
                    vals = [r[c] for r in rs if c in r and math.isfinite(r[c])]
                    row.append("%.4f" % statistics.median(vals) if vals else "-")
                pr = per.get((fam, L), [])
                row += ["%.3f" % statistics.median(pr) if pr else "-", "%.3f" % max(pr) if pr else "-"]
                row.append(max(int(r.get("ngrown", 0)) for r in rs))
                t.append(row)
        self.table(["family", "level", "|V|", "load", "patches", "assembly", "factor", "solve", "run median",
                    "run max", "grown"], t, ["l"] + ["r"] * 10)

    def bench_section(self):
        rows = read_tsv(os.path.join(self.res, "bench.tsv"))
        if not rows:
            return
        self.w("## Benchmark: stages of the covariant-derivative operator")
        self.w()
        self.w("`build/bin/bench-cov` (`results/bench.tsv`): jittered grids, alpha = -2xy dx - x^2 dy, variant `full`; "
               "median of %s runs per stage. `operator` = patches and fits + assembly of M^K(alpha) and "
               "M^(d1 alpha); `us/edge` = operator time per edge (constant when the stage scales linearly in |E|). "
               "Each run does what a user run does (assemble and factorize M^Id, build the operator, solve), and "
               "the grids go from small to large, so the peak RSS of the process is that of one run on the "
               "largest grid so far. The default sweep runs the two smaller grids, `--full` adds the 600k-edge "
               "(200k-vertex) one." % rows[0].get("runs", "?"))
        self.w()
        self.table(["mesh", "|V|", "|E|", "grown", "patches+fits (s)", "assembly (s)", "operator (s)", "us/edge",
                    "factor M^Id (s)", "solve (s)", "peak RSS (MB)"],
                   [[r["mesh"], r["nv"], r["ne"], r["ngrown"], r["t_patches"], r["t_assembly"], r["t_operator"],
                     r["us_per_edge"], r["t_factor"], r["t_solve"], r["peak_rss_mb"]] for r in rows],
                   ["l"] + ["r"] * 10)
        self.w()

    def apps_section(self, sub="apps"):
        p = os.path.join(self.res, sub, "section.md")
        if not os.path.exists(p):
            return
        with open(p) as f:
            # section.md links are relative to results/<sub>/; REPORT.md sits at the top
            self.w(f.read().rstrip("\n").replace("](../../", "]("))
        self.w()

    def md_section(self, name):
        """A section written by another script into results/: regions.md (scripts/regions.py), peer_fenicsx.md
        (scripts/peer_fenicsx.py, --full and --nightly only)."""
        p = os.path.join(self.res, name)
        if os.path.exists(p):
            with open(p) as f:
                self.w(f.read().rstrip("\n"))
            self.w()

    def ablation_section(self):
        d = os.path.join(self.res, "ablation")
        rows = []
        for fam in ABLATION.values():
            p = os.path.join(d, "%s.tsv" % fam)
            if os.path.exists(p):
                rows += rates.read_rows([p])
        if not rows:
            return
        m, K = self.metric, self.a.finest
        groups = rates.group(rows)
        sm = {(x["case"], x["family"], x["variant"]): x for x in rates.summarize(rows, K, [m])}
        base = {(x["case"], x["family"], x["variant"]): x for x in self.summary if x["metric"] == m}
        self.w("## Mesh ablation: the same cases on smoother meshes")
        self.w()
        self.w("The cases of each domain rerun on a second mesh family (`results/ablation/`, `scripts/sweep.py run "
               "--family-map`): %s. `mean/full - 1` is taken at the finest ablation level and, for comparison, at "
               "the same level of the default family. Slopes: least squares over the finest %d levels of `%s`."
               % (", ".join("%s -> `%s`" % (k, v) for k, v in ABLATION.items()), K, m))
        self.w()
        t = []
        for c in self.cases:
            fam = ABLATION.get(c["domain"])
            key = (c["name"], fam, "full")
            if key not in sm or (c["name"], fam, "mean") not in sm:
                continue
            f, mn = sm[key], sm[(c["name"], fam, "mean")]
            o = sm.get((c["name"], fam, "oracle"))
            L = f["level_finest"]
            gf = {x["level"]: x[m] for x in self.groups.get((c["name"], c["domain"], "full"), [])}
            gm = {x["level"]: x[m] for x in self.groups.get((c["name"], c["domain"], "mean"), [])}
            dflt = pct(gm[L] / gf[L] - 1.0) if L in gf and L in gm and gf[L] > 0 else "-"
            t.append([self.label(c["name"]), fam, f["nv_finest"], "%.2f" % f["slope"], "%.2f" % mn["slope"],
                      "%.2f" % o["slope"] if o else "-", e3(f["err_finest"]), e3(mn["err_finest"]),
                      pct(mn["err_finest"] / f["err_finest"] - 1.0), dflt])
        self.table(["case", "family", "|V|", "slope full", "slope mean", "slope oracle", "full", "mean",
                    "mean/full - 1", "same, default family"], t, ["l", "l"] + ["r"] * 8)
        # Fig. 2: irregular (default sphere family) vs uniform (sphere-regular) meshes
        irr = {x["level"]: x for x in self.groups.get(("fig2-sphere", "sphere", "full"), [])}
        uni = {x["level"]: x for x in groups.get(("fig2-sphere", "sphere-regular", "full"), [])}
        common = sorted(set(irr) & set(uni))
        if not common:
            return
        self.w("**Fig. 2** (alpha = sin(theta) dtheta, beta = sin(theta) dphi, `cases/fig2-sphere.ini`): the paper "
               "shows the result on an irregular and on a uniform sphere mesh and calls them consistent. "
               "Criterion: consistent if the `full` error on the two families differs by less than a factor %g at "
               "every common level and both converge (slope >= %.1f)." % (FIG2_FACTOR, SLOPE_MIN))
        self.w()
        t, ok = [], True
        for L in common:
            q = irr[L][m] / uni[L][m] if uni[L][m] > 0 else float("nan")
            ok = ok and math.isfinite(q) and 1.0 / FIG2_FACTOR <= q <= FIG2_FACTOR
            t.append([L, irr[L]["nv"], e3(irr[L][m]), uni[L]["nv"], e3(uni[L][m]), "%.2f" % q])
        self.table(["level", "|V| irregular", "full, irregular", "|V| uniform", "full, uniform", "ratio"], t,
                   ["r"] * 6)
        si = base.get(("fig2-sphere", "sphere", "full"), {}).get("slope", float("nan"))
        su = sm.get(("fig2-sphere", "sphere-regular", "full"), {}).get("slope", float("nan"))
        conv = si >= SLOPE_MIN and su >= SLOPE_MIN
        ratios = [irr[L][m] / uni[L][m] for L in common if uni[L][m] > 0]
        if ok and conv:
            verdict = "**reproduced** (consistent by the criterion above)"
        else:
            why = []
            if not conv:
                why.append("a family does not converge")
            if not ok:
                why.append("the error ratio irregular/uniform is %.2f to %.2f, outside [%.2f, %g]" % (
                    min(ratios), max(ratios), 1.0 / FIG2_FACTOR, FIG2_FACTOR))
            verdict = "**not reproduced** by this criterion: " + "; ".join(why)
            if conv:
                verdict += (". Both families converge to the exact answer, so the two results agree in the limit, "
                            "but the uniform (icosahedral) family converges faster (slope %.2f against %.2f)" % (su, si))
        self.w("Slopes: irregular %.2f, uniform %.2f. Verdict: %s." % (si, su, verdict))
        self.w()

    def failure_section(self):
        self.w("## Failed runs")
        self.w()
        if not self.failures:
            self.w("None (`results/failures.tsv` is empty).")
        else:
            self.table(["case", "family", "level", "reason"],
                       [[r["case"], r["family"], r["level"], r["reason"].replace("|", "/")] for r in self.failures],
                       ["l", "l", "r", "l"])
        self.w()

    def build(self):
        self.head()
        self.fig7()
        self.claims()
        self.slopes()
        self.md_section("regions.md")
        self.domain_tables()
        self.fig1_section()
        self.mesh_section()
        self.timing_section()
        self.bench_section()
        self.ablation_section()
        self.md_section("peer_fenicsx.md")
        self.failure_section()
        self.apps_section()
        self.apps_section("figures")
        self.w("---")
        self.w("Errata and deviations from the paper: [docs/errata.md](docs/errata.md). "
               "Regenerate with `./run_all.sh` (`--full` for all 6 levels).")
        return "\n".join(self.lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--results", default="results")
    ap.add_argument("--out", default="REPORT.md")
    ap.add_argument("--finest", type=int, default=rates.DEFAULT_FINEST)
    ap.add_argument("--metric", default=rates.DEFAULT_METRIC, choices=rates.METRICS)
    ap.add_argument("--timing", default="", help="stage=seconds,... measured by run_all.sh")
    ap.add_argument("--jobs", type=int)
    ap.add_argument("--levels", type=int)
    a = ap.parse_args(argv)
    ip = os.path.join(a.results, "run_info.json")
    if a.timing:
        info = {}
        if os.path.exists(ip):
            with open(ip) as f:
                info = json.load(f)
        st = {}
        for kv in a.timing.split(","):
            if "=" in kv:
                k, v = kv.split("=", 1)
                st[k.strip()] = rates.to_float(v)
        info["stage_seconds"] = st
        with open(ip, "w") as f:
            json.dump(info, f, indent=1)
            f.write("\n")
    try:
        text = Report(a).build()
    except (OSError, ValueError) as ex:
        print("report.py: %s" % ex, file=sys.stderr)
        return 1
    tmp = a.out + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
