"""dt2report.render: REPORT.md from a dt2report.model.Model, one function per section (each takes the
Renderer doc: doc.m is the model, doc.w / doc.table append markdown lines)."""
import math
import os
import re
import statistics

import rates
import scale
import verdicts as V
from rates import fmt, read_tsv
from dt2report.env import header_info
from dt2report.model import DOMAINS, FAMILY_TITLE, FIG1_METRICS, COST_COLUMNS, METHOD_ORDER, SAMPLINGS
from dt2report.model import VERDICT_COLUMNS, REGULARITY_COLUMNS, METHODS_COLUMNS, PARETO_COLUMNS
from dt2report.text import metric_name, pct, e3, slope_cell, pct_near, bold


class Renderer:
    """The markdown being written, and the model it is written from."""

    def __init__(self, m):
        self.m = m
        self.lines = []
        self.main_verdicts = []

    def w(self, s=""):
        self.lines.append(s)

    def table(self, head, rows, align=None):
        self.lines.extend(rates.md_table(head, rows, align))
        self.w()


# ------------------------------------------------------------ the headline
HEADLINE = [  # (key, claim, conditions besides the family: metric, level window, rule)
    ("1", "1. linear convergence (Fig. 7)",
     "`err_mass` of `full`, LS slope over the finest %(K)d levels, 95 %% interval >= 0.9; growth `ring`"),
    ("2", "2. Dirac residuals: 2-27 % smaller residual, growth `ring` (default)",
     "`err_mass`, mean/full - 1 on the trend band of the 2 finest levels in [2 %%, 27 %%]; growth `ring`, "
     "the default (the paper grows no patch; ring, by whole vertex rings, was the first rule and keeps the "
     "gate's baseline bit-identical; docs/tensors.md)"),
    ("2edge", "2. the same, growth `edge`",
     "as above with `--growth edge` (boundary patches grown by edge-adjacent faces only): the planar families "
     "the full sweep reruns, levels 0..4; `ring` on the same families and levels: %(ring)s"),
    ("2in", "2. on the interior / away from the poles",
     "`err_mass_in` (faces >= 0.1 from the boundary, >= 0.3 rad from the poles); growth `ring`"),
    ("3a", "3a. Fig. 1 level: 0.7 % at \\|V\\| = 173, 0.1 % at 609",
     "concave polygon, pink; native + 9 translations (1, 3, 10 diameters); `err_mass` within 2x of both"),
    ("3b", "3b. Fig. 1 ratio between the two meshes: 7",
     "h(173)/h(609)^p, p the `err_mass` slope over the finest %(K)d levels with its 95 %% interval, in [4.33, 15]"),
    ("macc", "M1. the paper's `full` is the most accurate method, 1-form sampling",
     "`err_mass` at the finest level against whitney, azencot15, cr20 on the same edge integrals: the trend "
     "band of other/full - 1 (as claim 2) above 0 in every Fig. 7 case; the methods' levels: 0..3 of the default "
     "sweep, 0..4 of the full one (run_all.sh runs them to level 4 at most)"),
    ("maccn", "M1. the same, native sampling",
     "against azencot15, cr20 reading the analytic alpha, beta at their own sample points"),
    ("mrate", "M2. the paper's `full` has the best rate, 1-form sampling",
     "`full`'s 95 %% slope interval (finest %(K)d levels) above whitney's, azencot15's, cr20's"),
    ("mraten", "M2. the same, native sampling", "above azencot15+native's, cr20+native's"),
    ("fig2", "Fig. 2: irregular and uniform sphere agree",
     "`err_mass` of `fig2-sphere` within 2x of `sphere-regular` at equal \\|V\\|, both converging"),
]
# ------------------------------------------------------------ claim x family matrix
CLAIMS = [("1", "1. linear convergence"), ("2", "2. Dirac residuals 2-27 %"),
          ("2in", "2. on the interior / away from the poles"), ("3a", "3a. Fig. 1 level (placement axis)"),
          ("3b", "3b. Fig. 1 ratio (paper 7)"),
          ("macc", "M1. `full` most accurate, 1-form sampling"), ("maccn", "M1. the same, native sampling"),
          ("mrate", "M2. `full` best rate, 1-form sampling"), ("mraten", "M2. the same, native sampling"),
          ("fig2", "Fig. 2 consistency")]


def cells_text(doc, cells, meta=None):
    """{family: verdict} by mesh kind: "reproduced on lattice, cgal (disk, concave); inconclusive on
    cgal (sphere)" -- a kind is named alone when all its families (of these cells) share the verdict."""
    meta = meta or doc.m.fam
    order = {v: i for i, v in enumerate((V.REPRODUCED, V.EXACT, V.PARTLY, V.NOT_REPRODUCED, V.INCONCLUSIVE,
                                         V.NOT_TESTABLE, V.NOT_AS_STATED, V.NOT_MEASURED, "reference"))}
    kind = lambda f: meta.get(f, {}).get("kind", f)
    g = {}
    for f, v in cells.items():
        g.setdefault(v, []).append(f)
    out = []
    for v, fs in sorted(g.items(), key=lambda x: order.get(x[0], 9)):
        parts = []
        for k in sorted(set(kind(f) for f in fs)):
            mine = [f for f in fs if kind(f) == k]
            allk = [f for f in cells if kind(f) == k]
            parts.append("`%s`" % k if len(mine) == len(allk) else "`%s` (%s)" % (
                k, ", ".join(meta.get(f, {}).get("domain", f) for f in mine)))
        out.append("%s on %s" % (v, ", ".join(parts)))
    return "; ".join(out)


def headline(doc):
    """The claims table at the top: per claim the verdict over every family of the default and the full
    sweep (the full sweep decides where the default is inconclusive), and the conditions it rests on."""
    # a claim-2 cell that no case can test (verdicts.DEGENERATE) is shown as such, not as "inconclusive"
    word = lambda v: V.NOT_TESTABLE if v[1].startswith("no case tests it") else v[0]
    fd = {f: {k: word(v) for k, v in d.items()} for f, d in doc.m.family_verdicts().items()}
    full = doc.m.full_model()
    ff = {f: {k: word(v) for k, v in d.items()} for f, d in full.family_verdicts().items()} if full else {}
    gres = doc.m.full_results() if full else doc.m.res
    gc = doc.m.growth_cells(gres) if gres and os.path.isdir(gres) else {}
    meta = dict(doc.m.fam, **(full.fam if full else {}))
    rows = []
    for key, title, cond in HEADLINE:
        if key == "2edge":
            cells, by_full = gc.get("edge", {}), []
            cond = cond % {"ring": cells_text(doc, gc.get("ring", {}), meta) or "-", "K": doc.m.a.finest}
        else:
            cells, by_full = {}, []
            order = (full.fam_order if full else []) + [f for f in doc.m.fam_order if not full or f not in full.fam]
            for f in sorted(set(fd) | set(ff), key=order.index):
                dv, fv = fd.get(f, {}).get(key), ff.get(f, {}).get(key)
                if fv is not None and (dv is None or dv in (V.INCONCLUSIVE, V.NOT_MEASURED, V.NOT_TESTABLE)
                                       or V.contradicts(dv, fv)):
                    if dv is not None and dv != fv:
                        by_full.append(f)
                    cells[f] = fv
                elif dv is not None:
                    cells[f] = dv
            cond = cond % {"K": doc.m.a.finest}
        cells = {f: v for f, v in cells.items() if v != "reference"}
        if not cells:
            continue
        ov = V.overall(cells)["verdict"]
        in_full = any(key in ff.get(f, {}) for f in ff)
        src = "this sweep" if not full else "both sweeps" if in_full else "the default sweep (the full one has none yet)"
        if key == "2edge":
            src = "the full sweep"
        elif by_full:
            src += "; the full sweep decides %s (default inconclusive or contradicted)" % ", ".join(by_full)
        rows.append([title, "%s (%s)" % (bold(ov), cells_text(doc, cells, meta)), cond, src])
    doc.w("## The claims at a glance")
    doc.w()
    doc.table(["claim", "verdict (per mesh family)", "conditions", "decided by"], rows, ["l", "l", "l", "l"])
    lv = lambda m: "levels 0..%d of %d families" % (m.info.get("levels", 0) - 1, len(m.fam_order))
    doc.w("Sweeps: %s%s. Criteria and per-case numbers: [the claims](#the-papers-claims-against-our-measurements); "
           "per family: [claims x mesh families](#claims-x-mesh-families); families and their kinds: "
           "`cases/families.tsv`." % ("this one, " + lv(doc.m) if not full else "default, " + lv(doc.m),
                                      "; full (`./run_all.sh --full`), " + lv(full) if full else ""))
    doc.w()


# ------------------------------------------------------------ sections
def head(doc):
    doc.w("# REPORT: convergence of the discrete covariant derivative (Fig. 7, Fig. 1, Sec. 6.1)")
    doc.w()
    doc.w("Generated by `./run_all.sh` (`scripts/report.py`, from `results/`; do not edit). Paper: de Goes et al., "
           "*Discrete 2-Tensor Fields on Triangulations*, SGP 2014; errata: [docs/errata.md](docs/errata.md).")
    doc.w()


def run_info(doc):
    h = header_info()
    doc.w("## This run")
    doc.w()
    doc.w("The cases (one INI file each, `cases/*.ini`) and their conventions, "
           "e.g. the sphere cases on the orthonormal coframe (dtheta, sin(theta) dphi): "
           "[cases/README.md](cases/README.md).")
    doc.w()
    st = doc.m.info.get("stage_seconds", {})
    fams = getattr(doc.m, "fam_order", None) or doc.m.families
    sweep_desc = "levels 0..%d of %d mesh families (%s), %d cases, %d harness runs on %d jobs, %d failed" % (
        doc.m.info.get("levels", 0) - 1, len(fams), ", ".join(fams), len(doc.m.cases), doc.m.info.get("runs", 0),
        doc.m.info.get("jobs") or doc.m.a.jobs or 0, doc.m.info.get("failures", 0))
    doc.table(["", ""], [
        ["commit", "`%s` %s" % (h["commit"], h["subject"])],
        ["date", doc.m.info.get("date") or "%s (commit date)" % h["date"]],
        ["machine", h["machine"]],
        ["C compiler", h["cc"]],
        ["C++ compiler", h["cxx"]],
        ["CGAL", h["cgal"]],
        ["CHOLMOD", h["cholmod"]],
        ["LAPACK / BLAS", h["lapack"]],
        ["other", h["other"]],
        ["sweep", sweep_desc],
        ["wall time (s)", wall_time_cell(doc, st)],
    ], ["l", "l"])


def wall_time_cell(doc, st):
    if doc.m.no_timings:
        return ("not in this report (it would change on every rerun): this run's stage times are in "
                "`results/timings/run_info.json` (not committed); the last `--full` run's are in "
                "[full/REPORT.md](full/REPORT.md)")
    return ", ".join("%s %s" % (k, v) for k, v in st.items()) if st else "sweep %s" % doc.m.info.get("sweep_seconds", "?")


def full_section(doc):
    """The full sweep's claim x family matrix, quoted from full/REPORT.md (./run_all.sh --full)."""
    p = doc.m.a.full_report
    if not p:
        return
    doc.w("## The full sweep: every mesh family, 6 levels (`./run_all.sh --full`)")
    doc.w()
    if not os.path.exists(p):
        doc.w("No full sweep in this tree yet: `./run_all.sh --full` writes `%s`." % p)
        doc.w()
        return
    d = os.path.dirname(p)
    full = doc.m.full_model()
    doc.w("This report is the default sweep (levels 0..%d of the default families). The full sweep's own report, "
           "with its timings, benchmark and every section below on all families, is [%s](%s); its claim x "
           "family matrix, rendered here from `%s/results/` with this report's criteria:"
           % (doc.m.info.get("levels", 0) - 1, p, p, d))
    doc.w()
    if full is None:
        doc.w("(`%s/results/` has no results)" % d)
        doc.w()
        return
    fr = Renderer(full)
    matrix_section(fr, write=False)
    body = "\n".join(fr.lines[1:]).strip("\n")   # without its heading
    body = re.sub(r"\]\((?=plots/|results/)", "](%s/" % d, body)   # its outputs; sources are shared
    body = body.replace("`results/", "`%s/results/" % d)
    doc.w(re.sub(r"^(#+) ", r"\1## ", body, flags=re.M))
    doc.w()


def fig7(doc):
    doc.w("## Fig. 7")
    doc.w()
    doc.w("![Fig. 7: error against mean edge length, disk / concave polygon / sphere](plots/fig7.png)")
    doc.w()
    doc.w("Also as [SVG](plots/fig7.svg); one plot per case in `plots/case-<name>.png`; "
           "gnuplot scripts `plots/fig7.gp`, `plots/case.gp` rerun on the TSVs.")
    doc.w()
    doc.w("**Which error?** The paper plots \"the residual of the discrete covariant derivative w.r.t. its "
           "analytical solution\" and does not say in which norm. We plot `%s` by default: " % doc.m.metric +
           "the relative error of omega_h in the M^Id norm (the Galerkin mass matrix of the Whitney 1-forms) "
           "against the edge integrals of the exact omega. The tables below also give `err_l2` (relative "
           "continuous L2 error of the Whitney reconstruction), `err_edge_l2` and `err_edge_max` (relative "
           "l2 and max errors of the edge values). h is the mean edge length of the mesh. Variants: `full` "
           "(mean tensor + Dirac residual tensors, the paper's method), `mean` (mean tensor per patch only), "
           "`oracle` (the analytic tensor in place of the fitted one).")
    doc.w()


def rules_text(doc):
    m, K = doc.m.metric, doc.m.a.finest
    doc.w("Criteria (`scripts/verdicts.py`, unit-tested in `tests/verdicts_test.py`). Two of them were revised "
           "on 2026-12-15 after earlier results had been seen, and are marked here for that reason: the slope "
           "window grew from the finest 3 to the finest 4 levels (with 3 points the 95 % Student-t factor is "
           "12.7 and almost every interval straddles the threshold), and claim 2 no longer counts a case whose "
           "Dirac residuals vanish identically (linear alpha: mean and full agree to 1e-6 at every level) "
           "against the claim; under the old rule such a case alone made claim 2 fail on every family. "
           "Everything else is as fixed before the first run:")
    doc.w()
    doc.w("1. *Linear convergence* (Fig. 7): the least-squares slope of log `%s` against log h over the finest "
           "%d levels of the `full` variant, with its standard error and 95 %% interval (Student t, n - 2 "
           "degrees of freedom), in every Fig. 7 case: reproduced if every interval lies at or above %.1f, "
           "not reproduced if some interval lies below it, inconclusive otherwise (an interval straddles "
           "%.1f, or a window of 2 points has no standard error)." % (m, K, V.SLOPE_MIN, V.SLOPE_MIN))
    doc.w("2. *Without the Dirac residuals the relative residual is 2 %% to 27 %% larger* (Sec. 6.1; \"up to "
           "27 %%\" in the Fig. 7 caption): r = `%s(mean) / %s(full) - 1` per Fig. 7 case, judged on its trend "
           "band (the two finest levels and their linear extrapolation one level further). Reproduced if every "
           "band lies in [%.0f %%, %.0f %%]; partly reproduced if every band is positive (the residuals always "
           "help) but some lie outside that range; not reproduced if in some case the band is <= 0 or within "
           "+-%s (the mean-only variant is as good or better); inconclusive if a band straddles one of these "
           "limits. A case whose residuals vanish (|r| < %g at every level: alpha lies in the fit space, e.g. "
           "the linear blue alpha, so full and mean are the same computation) does not test the claim and is "
           "left out. Degenerate comparisons (added 2026-12-24, issue 22, after the full sweep's superconvergent "
           "interiors had been seen): a level whose two errors both lie below %g of the case's own `full` error "
           "at its coarsest level (the errors vanish, e.g. 1e-8 to 4e-11 against 7e-2: their ratio is noise), "
           "or agree to the tables' 7 significant digits, gives no ratio; a case with such a level in its band "
           "is *%s*, one with only such levels *%s*; neither is ever *no help*, and a verdict that only such "
           "cases could decide is inconclusive." % (m, m, 100 * V.DIRAC_LO, 100 * V.DIRAC_HI,
                                                   pct(V.EQUAL_TOL, "%.2f"), V.VANISH_TOL, V.REL_FLOOR,
                                                   V.NOT_TESTABLE, V.NO_RESIDUAL))
    doc.w("3. *Fig. 1*: pink (alpha = -2xy dx - x^2 dy, beta = dx) on the concave polygon has a relative "
           "residual of 0.7 %% at |V| = 173 and 0.1 %% at |V| = 609. Two claims since 2026-12-24 (issue 22: the "
           "earlier single test, `%s` of `full` within a factor %g of both numbers, was decided by where the "
           "polygon sits). (a) *The level*: pink is homogeneous, so scaling the domain about the origin leaves "
           "every relative error unchanged, but a translation by c adds the constant field -2 (c_y dx + c_x dy) "
           "to omega and moves the relative error; the paper gives no coordinates (the polygon is ours, "
           "meshgen/). The case runs on the native polygon and on 9 translations, 1, 3 and 10 diameters "
           "(D = 2 sqrt 2) along x, y and (1, 1) (`cases/placement/`, levels 0..3 of each concave family), its "
           "errors interpolated log-log in |V| to 173 and 609. If the level at a target spreads by more than a "
           "factor %g over the placements: *%s*, with the placements whose two numbers lie within a factor %g "
           "of the paper's; otherwise the factor-%g test of every placement. (b) *The ratio* between the two "
           "meshes: the paper's %g, or [%.2f, %g] from its printed digits (0.65-0.75 %% over 0.05-0.15 %%), "
           "against h(173)/h(609)^p, p the least-squares slope of `%s` over the finest %d levels with its 95 %% "
           "interval (as claim 1): reproduced if the interval's ratios lie in the band, not reproduced if wholly "
           "outside it, inconclusive otherwise. The other metrics and the squared norm (`%s`^2, slope 2p) are "
           "listed beside it; the verdict stays on `%s`."
           % (m, V.FIG1_FACTOR, V.FIG1_FACTOR, V.NOT_AS_STATED, V.FIG1_FACTOR, V.FIG1_FACTOR, V.FIG1_RATIO,
              V.FIG1_RATIO_BAND[0], V.FIG1_RATIO_BAND[1], m, K, m, m))
    doc.w()
    doc.w("Error floor: a relative error below %g (about 4500 machine epsilons) is round-off: that level is "
           "reproduced *exactly*. Such errors give no rate and are left out of every fit, a window entirely "
           "below the floor is reported as `exact` (never as a failure), and the plots draw them at the floor. "
           "Numbers next to a verdict are printed with as many digits as it takes for the printed value to sit "
           "on the same side of the threshold as the exact one." % rates.ERR_FLOOR)
    doc.w()


def claim1_row(doc):
    cf = doc.m.default_case_families()
    c1 = V.claim1({c: doc.m.fam_fit(c, f) for c, f in cf.items()})
    if len(cf) < len(doc.m.fig7_cases()) or not cf:
        return ["1. linear convergence", "-", bold(V.NOT_MEASURED) + " (%d of %d Fig. 7 cases have results)"
                % (len(cf), len(doc.m.fig7_cases()))], c1
    fits = {c: doc.m.fam_fit(c, f) for c, f in cf.items()}
    sl = [(c, fits[c]["slope"]) for c in cf if math.isfinite(fits[c]["slope"])]
    f3 = lambda x: rates.fmt_vs(x, V.SLOPE_MIN, 3)
    meas = "full: slopes %s to %s over %d Fig. 7 cases (intervals in the slope table)" % (
        f3(min(x for _, x in sl)), f3(max(x for _, x in sl)), len(cf)) if sl else "-"
    lows = [(c, fits[c]["lo"]) for c in cf if math.isfinite(fits[c]["lo"])]
    if lows:
        c, lo = min(lows, key=lambda x: x[1])
        meas += "; lowest interval bound %s (%s)" % (f3(lo), c)
    v = c1["verdict"]
    txt = bold(v)
    bad = [(c, r) for c, (x, r) in c1["cases"].items() if x == V.NOT_REPRODUCED]
    unc = [(c, r) for c, (x, r) in c1["cases"].items() if x == V.INCONCLUSIVE]
    if bad:
        txt += ": below %.1f in %s" % (V.SLOPE_MIN, ", ".join("%s %s" % (c, slope_cell(fits[c])) for c, _ in bad))
    elif unc:
        fams = sorted(set(cf[c] for c, _ in unc))
        txt += ": %s (%s); decided by %s" % (", ".join("%s %s" % (c, slope_cell(fits[c])) for c, _ in unc),
                                             "; ".join(sorted(set(r for _, r in unc))),
                                             " / ".join(sorted(set(doc.m.decider(f) for f in fams))))
    return ["1. linear convergence", meas, txt], c1


def claim2_row(doc):
    cf = doc.m.default_case_families()
    m = doc.m.metric
    c2 = V.claim2({c: doc.m.c2_errors(c, f) for c, f in cf.items()})
    if not cf or len(cf) < len(doc.m.fig7_cases()):
        return ["2. Dirac residuals: 2-27 % smaller residual", "-", bold(V.NOT_MEASURED)], c2
    fin = [(c, p["finest"]) for c, p in c2["cases"].items() if p["class"] not in V.DEGENERATE]
    meas = "-"
    if fin:
        lo, hi = min(fin, key=lambda x: x[1]), max(fin, key=lambda x: x[1])
        meas = "%s (%s) to %s (%s) at the finest level (`%s`)" % (pct(lo[1]), lo[0], pct(hi[1]), hi[0], m)
    v = c2["verdict"]
    by = {}
    for c, p in c2["cases"].items():
        by.setdefault(p["class"], []).append(c)
    parts = []
    for cl in (V.NO_HELP, V.UNDECIDED, V.HELPS_OUTSIDE, V.BOTH_EXACT, V.NOT_TESTABLE, V.NO_RESIDUAL):
        if cl in by:
            parts.append("%s: %s" % (cl, ", ".join("%s %s" % (c, band_txt(doc, c2["cases"][c]["band"]))
                                                    for c in by[cl])))
    txt = bold(v) + (": " + "; ".join(parts) if parts and v != V.REPRODUCED else "")
    if v == V.INCONCLUSIVE:
        txt += "; decided by %s" % " / ".join(sorted(set(doc.m.decider(cf[c]) for c in by.get(V.UNDECIDED, []))))
    return ["2. Dirac residuals: 2-27 % smaller residual", meas, txt], c2


def band_txt(doc, band):
    if band is None:
        return ""
    lo, hi = band
    return "(%s)" % pct_near(lo) if lo == hi else "[%s, %s]" % (pct_near(lo), pct_near(hi))


def claim3_rows(doc):
    """The default claims table's rows 3(a) (the level, on the placement axis) and 3(b) (the ratio)."""
    t3a, t3b = "3a. Fig. 1 level: 0.7 % at \\|V\\| = 173, 0.1 % at \\|V\\| = 609", \
        "3b. Fig. 1 ratio: 0.7 % / 0.1 % = 7 between the two meshes"
    fam = "concave" if "concave" in doc.m.fam else None
    if fam is None:
        return [[t3a, "-", bold(V.NOT_MEASURED)], [t3b, "-", bold(V.NOT_MEASURED)]], None, None
    f1 = doc.m.fig1_direct()
    pl = doc.m.placements(fam)
    if 0 in f1 and 1 in f1:   # the native placement on the dedicated Fig. 1 meshes (results/fig1.tsv)
        pl["native"] = [(f1[i]["nv"], f1[i][doc.m.metric]) for i in range(len(V.FIG1_CLAIM))]
    c3 = V.claim3_level(pl)
    meas = doc.m.c3a_text(c3, pl) + " (translations interpolated between the `%s` levels)" % fam
    if 0 in f1 and 1 in f1:
        meas += "; native on the Fig. 1 meshes (\\|V\\| = %d, %d): %s, %s" % (
            f1[0]["nv"], f1[1]["nv"], pct(f1[0][doc.m.metric], "%.2f"), pct(f1[1][doc.m.metric], "%.2f"))
    txt = bold(c3["verdict"])
    if c3["verdict"] == V.NOT_AS_STATED:
        txt += (": the level depends on the unstated placement (a translation changes omega by a constant field: "
                "the level at \\|V\\| = 173 spreads %sx over the placements); placements that meet both of "
                "the paper's numbers within a factor %g: %s" % (rates.fmt_vs(c3["spread"][0], V.FIG1_FACTOR),
                                                                V.FIG1_FACTOR, ", ".join(c3["meets"]) or "none"))
    c3b = doc.m.verdict_claim3b(fam)
    mb = "`%s` on `%s`: %s" % (doc.m.metric, fam, doc.m.ratio_txt(c3b))
    if 0 in f1 and 1 in f1:
        mb += "; on the Fig. 1 meshes directly %s (two points, no interval)" % rates.fmt_vs(
            f1[0][doc.m.metric] / f1[1][doc.m.metric], V.FIG1_RATIO_BAND[0])
    others = ["%s %s (%s)" % (metric_name(m, k), r["verdict"], doc.m.ratio_txt(r, paper=False).replace("ratio ", ""))
              for m, k in FIG1_METRICS if (m, k) != (doc.m.metric, 1) for r in [doc.m.verdict_claim3b(fam, m, k)]]
    tb = bold(c3b["verdict"]) + " (slope interval, finest %d levels, as claim 1); the other metrics: %s" % (
        doc.m.a.finest, "; ".join(others))
    return [[t3a, meas, txt], [t3b, mb, tb]], c3, c3b


def claims(doc):
    m = doc.m.metric
    doc.w("## The paper's claims against our measurements")
    doc.w()
    rules_text(doc)
    r1, c1 = claim1_row(doc)
    r2, c2 = claim2_row(doc)
    r3, c3, c3b = claim3_rows(doc)
    doc.main_verdicts = [["1", c1["verdict"]], ["2", c2["verdict"]],
                          ["3a", c3["verdict"] if c3 else V.NOT_MEASURED],
                          ["3b", c3b["verdict"] if c3b else V.NOT_MEASURED]]
    doc.w("On the default mesh families (%s); the same criteria on every family: "
           "[Claims x mesh families](#claims-x-mesh-families)." % ", ".join("`%s`" % f for f in doc.m.families))
    doc.w()
    doc.table(["claim", "measured (`%s`)" % m, "verdict"], [r1, r2] + r3, ["l", "l", "l"])
    # acceptance: decreasing errors, or exact at the finest level
    acc = [(s, V.acceptance([r[m] for r in doc.m.groups.get((s["case"], s["family"], s["variant"]), [])]))
           for s in doc.m.summary if s["metric"] == m]
    bad = [(s, a) for s, a in acc if a == "fails"]
    ex = sorted(set("%s/%s" % (s["case"], s["variant"]) for s, a in acc if a == "exact"))
    ncase = len(set(s["case"] for s in doc.m.summary))
    doc.w("Check of the issue's acceptance rule (the error of every variant decreases from the first to the "
           "last level, or is exact at the last level, in every case): %s." % (
               ("holds for all %d cases x 3 variants" % ncase + (" (exact: %s)" % ", ".join(ex) if ex else ""))
               if not bad else "**fails** for " + ", ".join(
                   "%s/%s (%s -> %s)" % (s["case"], s["variant"], e3(s["err_coarsest"]), e3(s["err_finest"]))
                   for s, _ in bad)))
    doc.w()
    claim3_detail(doc)
    if c2["cases"]:
        doc.w("Claim 2 per case (`%s`; band: the two finest levels and their extrapolation):" % m)
        doc.w()
        cf = doc.m.default_case_families()
        t = []
        for c, p in c2["cases"].items():
            ef, em = doc.m.c2_errors(c, cf[c])
            t.append([doc.m.label(c), doc.m.fam_series(c, cf[c], "full")[2][-1]["nv"], e3(ef[-1]), e3(em[-1]),
                      pct(p["finest"]), band_txt(doc, p["band"]), p["class"], ", ".join(pct(x) for x in p["ratios"])])
        doc.table(["case", "|V|", "full", "mean", "mean/full - 1", "band", "class",
                    "mean/full - 1 at each level (coarse to fine)"], t, ["l", "r", "r", "r", "r", "l", "l", "l"])


def claim3_detail(doc):
    """Claim 3's placement axis (the level) and the ratio per family and metric."""
    fam = "concave" if "concave" in doc.m.fam else None
    if fam is None:
        return
    pl = doc.m.placements(fam)
    if len(pl) > 1:
        doc.w("Claim 3(a), the placement axis on `%s` (`%s` of `full`, interpolated at the paper's |V|; "
               "`x paper`: our error over the paper's; ratio: claim 3(b)'s slope ratio of that placement):"
               % (fam, doc.m.metric))
        doc.w()
        t = []
        for n, pts in sorted(pl.items(), key=lambda x: (x[0] != "native", -x[1][0][1])):
            case = "fig1-pink" if n == "native" else "fig1-pink-" + n
            lab = "the polygon of meshgen/ as it is" if n == "native" else \
                doc.m.pl_cases.get(case, {}).get("label", "-").split(": ", 1)[-1]
            c3 = V.claim3(pts)
            rb = doc.m.verdict_claim3b(fam, case=case, groups=doc.m.fam_groups if n == "native" else doc.m.pl_groups)
            t.append([n, lab] + [x for (_, e), (_, q) in zip(pts, c3["ratios"])
                                 for x in (pct(e, "%.3f"), rates.fmt_vs(q, V.FIG1_FACTOR if q > 1 else 1 / V.FIG1_FACTOR))]
                     + [doc.m.ratio_txt(rb, paper=False).replace("ratio ", ""),
                        "yes" if c3["verdict"] in V.POSITIVE else "no"])
        doc.table(["placement", "translation", "|V| = 173", "x paper", "|V| = 609", "x paper",
                    "ratio (95 % interval)", "both within %gx" % V.FIG1_FACTOR], t, ["l", "l"] + ["r"] * 5 + ["l"])
    fams = [f for f in doc.m.fam_order if doc.m.fam[f]["domain"] == "concave"]
    t = []
    for f in fams:
        rs = doc.m.fam_groups.get(("fig1-pink", f, "full"), [])
        if not rs:
            continue
        row = [f, doc.m.fam[f]["kind"], "%.3f" % doc.m.hratio(rs)]
        for m, k in FIG1_METRICS:
            r = doc.m.verdict_claim3b(f, m, k)
            row.append("%s %s" % (doc.m.ratio_txt(r, paper=False).replace("ratio ", ""), bold(r["verdict"])))
        t.append(row)
    if t:
        doc.w("Claim 3(b), the ratio h(173)/h(609)^p between the two meshes (`fig1-pink`, p the slope over the "
               "finest %d levels, 95 %% interval) per family and metric, against the paper's %g [%.2f, %g]; "
               "the verdict column of the claims table is `%s`'s:" % (doc.m.a.finest, V.FIG1_RATIO,
                                                                      V.FIG1_RATIO_BAND[0], V.FIG1_RATIO_BAND[1],
                                                                      doc.m.metric))
        doc.w()
        doc.table(["family", "kind", "h(173)/h(609)"] + [metric_name(m, k) for m, k in FIG1_METRICS], t,
                   ["l", "l", "r"] + ["l"] * len(FIG1_METRICS))


def slopes(doc):
    K = doc.m.a.finest
    doc.w("## Fitted slopes")
    doc.w()
    doc.w("Least-squares slope of log(error) against log(h) over the finest %d levels of the default families, "
           "with its 95 %% interval [lo, hi] (Student t; `results/summary.tsv` and `results/summary.json` have "
           "the standard errors for every metric and the pairwise rates). Claim 1 column: the verdict of the "
           "`full` interval against %.1f." % (K, V.SLOPE_MIN))
    doc.w()
    t = []
    for c in doc.m.cases:
        n = c["name"]
        if not any((n, v, doc.m.metric) in doc.m.sm for v in rates.VARIANTS):
            continue
        r = [doc.m.label(n), c["domain"], "yes" if c["fig7"] == "yes" else "no"]
        for v in rates.VARIANTS:
            r.append(slope_cell(doc.m.sm.get((n, v, doc.m.metric), {}).get("fit")))
        r.append(V.slope_verdict(doc.m.sm.get((n, "full", doc.m.metric), {}).get("fit"))[0]
                 if c["fig7"] == "yes" else "")
        for mm in ("err_l2", "err_edge_max"):
            r.append(slope_cell(doc.m.sm.get((n, "full", mm), {}).get("fit")))
        t.append(r)
    doc.table(["case", "domain", "Fig. 7", "full", "mean", "oracle", "claim 1", "full err_l2",
                "full err_edge_max"], t, ["l", "l", "l"] + ["r"] * 3 + ["l", "r", "r"])
    doc.w("(full / mean / oracle columns: `%s`)" % doc.m.metric)
    doc.w()


def matrix_section(doc, write=True):
    """The claim x family matrix; write: also results/verdicts.tsv and regularity.tsv (not when the
    default report renders the full sweep's matrix from full/results)."""
    if not doc.m.fam_order:
        return
    fv = doc.m.family_verdicts()
    doc.w("## Claims x mesh families")
    doc.w()
    doc.w("Every claim judged on every mesh family found in `results/` with the criteria above (`%s`; slopes "
           "over the finest %d levels of each family). Claim 3 per family: (a) the errors of `fig1-pink` and of its "
           "translations (`cases/placement/`, levels 0..3) interpolated (log-log in |V|) to |V| = 173 and 609 "
           "between the family's levels; (b) the ratio h(173)/h(609)^p from `fig1-pink`'s slope interval. Fig. 2: the `fig2-sphere` error of each sphere family against the uniform family `%s` at "
           "the same |V| (log-log interpolation), within a factor %g at every level, both converging. "
           "Claim 2 on the interior / away from the poles: the same rule on `err_mass_in` (the harness's region "
           "columns, docs/metrics.md; families run before they existed have none). "
           "Machine-readable: `results/verdicts.tsv`." % (doc.m.metric, doc.m.a.finest, doc.m.uniform_sphere() or "-",
                                                           V.FIG2_FACTOR))
    doc.w()
    t, vt = [], []
    for fam in doc.m.fam_order:
        meta = doc.m.fam[fam]
        reg = doc.m.regularity.get(fam)
        row = [fam, meta["domain"], meta["kind"], meta["nlevels"], meta["nv"], "%.3f" % reg[0] if reg else "-",
               "%.3f" % reg[1] if reg and math.isfinite(reg[1]) else "-"]
        for k, _ in CLAIMS:
            v = fv[fam].get(k)
            row.append("%s (%s)" % (bold(v[0]), v[1]) if v else "")
            if v:
                # a method claim rests on the methods' levels, not the sweep's (verdicts.tsv's levels)
                nl = doc.m.m_nlevels(fam) if k.startswith("m") else meta["nlevels"]
                vt.append([k, fam, meta["domain"], meta["kind"], nl or meta["nlevels"], v[0], v[1]])
        t.append(row)
    doc.table(["family", "domain", "kind", "levels", "max \\|V\\|", "obtuse", "par_dev"] + [x for _, x in CLAIMS],
               t, ["l", "l", "l", "r", "r", "r", "r"] + ["l"] * len(CLAIMS))
    # the claims table of the default families first (family "all-default")
    vt = [[k, "all-default", "-", "-", doc.m.info.get("levels", "-"), v, "-"]
          for k, v in doc.main_verdicts] + vt
    if write:
        doc.m.write_tsv("verdicts.tsv", VERDICT_COLUMNS, vt)
    doc.w("Overall, with its conditions (per mesh kind; a kind is one generator across the domains):")
    doc.w()
    for k, title in CLAIMS:
        cells = {}
        for fam in doc.m.fam_order:
            v = fv[fam].get(k)
            if v and v[0] != "reference":
                cells.setdefault(doc.m.fam[fam]["kind"], []).append(v[0])
        kinds = {kind: vs[0] if len(set(vs)) == 1 else doc.m.combine_claim2(vs) if k.startswith("2")
                 else V.combine_all(vs) for kind, vs in cells.items()}
        ov = V.overall(kinds)
        parts = ["%s on %s" % (v, ", ".join("`%s`" % x for x in sorted(fs))) for v, fs in sorted(ov["groups"].items())]
        # more levels decide an inconclusive family, not one that no case can test (verdicts.DEGENERATE)
        undecided = [f for f in doc.m.fam_order if fv[f].get(k, ("",))[0] == V.INCONCLUSIVE
                     and not fv[f][k][1].startswith("no case tests it")]
        tail = ("; the inconclusive families are decided by %s" % " / ".join(sorted(set(
            doc.m.decider(f) for f in undecided)))) if undecided else ""
        doc.w("- %s: %s%s%s." % (title, bold(ov["verdict"]), " (%s)" % "; ".join(parts) if parts else
                                   " (no family has the data)", tail))
    doc.w()
    reg = doc.m.regularity_rows(fv)
    if write and not reg and os.path.exists(os.path.join(doc.m.res, "regularity.tsv")):
        os.remove(os.path.join(doc.m.res, "regularity.tsv"))   # no stale table for the plot
    if reg and write:
        doc.m.write_tsv("regularity.tsv", REGULARITY_COLUMNS,
                       [[f, d, k, "%.6f" % x, "%.6f" % pd, "%.6f" % s, "%.6f" % r] for f, d, k, x, pd, s, r in reg])
    if reg:
        doc.w("![rate and mean/full against mesh regularity](plots/regularity.png)")
        doc.w()
        doc.w("Per family (`results/regularity.tsv`, `plots/regularity.gp`): the regularity of the finest mesh, "
               "`par_dev` (mean deviation of edge-adjacent triangle pairs from a parallelogram, "
               "[meshgen/README.md](meshgen/README.md); 0 on a uniform lattice), against the median `full` slope and "
               "the median `mean/full - 1` at the finest level over the family's Fig. 7 cases; the obtuse-triangle "
               "fraction is listed next to it. On the planar domains, slopes well above 1 (superconvergence, ~1.5) "
               "go with small `par_dev` (the gmsh frontal meshes), and the mean/full gap of claim 2 is largest "
               "on the near-parallelogram meshes (gmsh frontal, lattice) and negative on the Delaunay-refinement "
               "meshes (`par_dev` ~0.2). On the sphere a small `par_dev` does not raise the median slope: the "
               "pink and yellow fields are not smooth at the poles, and that error dominates (the region "
               "section).")
        doc.w()
        doc.table(["family", "kind", "par_dev", "obtuse", "median slope full", "median mean/full - 1"],
                   [[f, k, "%.3f" % pd if math.isfinite(pd) else "-", "%.3f" % x, "%.3f" % s, pct(r)]
                    for f, d, k, x, pd, s, r in reg], ["l", "l", "r", "r", "r", "r"])


def domain_tables(doc):
    m = doc.m.metric
    doc.w("## Errors per domain")
    doc.w()
    doc.w("`%s` per level for the three variants, and the pairwise rate log(e_l/e_{l+1}) / log(h_l/h_{l+1}) "
           "into each level; `full err_l2` is the continuous L2 error of the full variant. Rows come from "
           "`results/<domain>.tsv`." % m)
    doc.w()
    for fam in doc.m.families:
        doc.w("### %s (`results/%s.tsv`)" % (FAMILY_TITLE.get(fam, fam), fam))
        doc.w()
        for c in [x["name"] for x in doc.m.cases if x["domain"] == fam]:
            g = {v: doc.m.groups.get((c, fam, v), []) for v in rates.VARIANTS}
            if not any(g.values()):
                continue
            doc.w("**%s** - %s" % (doc.m.label(c), doc.m.case_by_name[c]["label"]))
            doc.w()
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
            doc.table(["level", "|V|", "h", "full", "mean", "oracle", "rate full", "rate mean",
                        "rate oracle", "full err_l2"], t)


def fig1_section(doc):
    if not doc.m.fig1 and not doc.m.fig1_meshes:
        return
    doc.w("## Fig. 1 runs (`results/fig1.tsv`)")
    doc.w()
    if doc.m.fig1_meshes:
        doc.w("Meshes: `meshgen concave --h H`, H found by a deterministic search for the |V| closest to each "
               "target (`results/fig1_meshes.tsv`).")
        doc.w()
    ms = {int(r["level"]): r for r in doc.m.fig1_meshes}
    t = []
    for r in sorted(doc.m.fig1, key=lambda r: (r["level"], rates.VARIANTS.index(r["variant"]) if r["variant"] in rates.VARIANTS else 9)):
        mm = ms.get(r["level"], {})
        t.append([r["level"], mm.get("target_nv", "-"), mm.get("h_target", "-"), r["nv"], "%.4f" % r["h_mean"],
                  r["variant"]] + [pct(r[x], "%.3f") for x in rates.METRICS])
    doc.table(["level", "target |V|", "H", "|V|", "h", "variant"] + rates.METRICS, t)
    for r in doc.m.fig1_fail:
        doc.w("- FAILED: level %s: %s" % (r.get("level"), r.get("reason")))
    if doc.m.fig1_fail:
        doc.w()


def mesh_section(doc):
    if not doc.m.meshes:
        return
    doc.w("## Mesh quality (`results/meshes.tsv`)")
    doc.w()
    import sweep   # meshes.tsv's columns (sweep.MESH_COLUMNS) but the path, and the meshing time (timings/)
    cols = [c for c in sweep.MESH_COLUMNS if c != "mesh"] + ["seconds"]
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
    if doc.m.no_timings:   # meshing seconds are a timing
        cols, heads = cols[:-1], heads[:-1]
    doc.table(heads, [[short(c, r.get(c, "-")) for c in cols] for r in doc.m.meshes], ["l"] + ["r"] * (len(cols) - 1))


def timing_section(doc):
    if not doc.m.rows:
        return
    if doc.m.no_timings:
        doc.w("## Timings")
        doc.w()
        doc.w("Not in this report, so that a rerun of unchanged code leaves it unchanged: this run's harness "
               "stage times, run wall times, peak RSS and benchmark are in `results/timings/` (not committed); "
               "the last `--full` run's timings and benchmark are in [full/REPORT.md](full/REPORT.md) "
               "(committed from `--full` only).")
        doc.w()
        return
    doc.w("## Timings")
    doc.w()
    doc.w("Stage times reported by the harness (seconds; median over the rows of each family and level, "
           "all cases and variants), wall time of one harness run (all three variants; median and max over "
           "cases, `results/run_info.json`), and the number of patches the boundary rule had to grow "
           "(max over rows).")
    doc.w()
    per = {}
    for x in doc.m.info.get("per_run", []):
        per.setdefault((x["family"], x["level"]), []).append(x["seconds"])
    t = []
    for fam in doc.m.families:
        for L in sorted(set(r["level"] for r in doc.m.rows if r["family"] == fam)):
            rs = [r for r in doc.m.rows if r["family"] == fam and r["level"] == L]
            row = [fam, L, rs[0]["nv"]]
            for c in rates.TIMINGS:
                vals = [r[c] for r in rs if c in r and math.isfinite(r[c])]
                row.append("%.4f" % statistics.median(vals) if vals else "-")
            pr = per.get((fam, L), [])
            row += ["%.3f" % statistics.median(pr) if pr else "-", "%.3f" % max(pr) if pr else "-"]
            row.append(max(int(r.get("ngrown", 0)) for r in rs))
            t.append(row)
    doc.table(["family", "level", "|V|", "load", "patches", "assembly", "factor", "solve", "run median",
                "run max", "grown"], t, ["l"] + ["r"] * 10)


def scale_section(doc):
    """results/scale.tsv (scripts/scale.py, docs/nightly.md): wall time and peak RSS per level of a
    run beyond the sweep's levels, measured once by the command the table's note names."""
    p, rows = doc.m.measured("scale.tsv")
    if not rows:
        return
    doc.w("## Scale: levels to a million vertices (`%s`)" % p)
    doc.w()
    doc.w("Not run by `--full`: `./run_all.sh --scale` (scripts/scale.sh, the last step of `--nightly`; "
           "docs/nightly.md) meshes the disk to level 8 in a scratch tree and runs one harness process per level "
           "(every disk case, all variants, `--jobs 1`, M^Id's solver by the rule: CHOLMOD below 300 000 edges, "
           "block PCG above), then `scripts/scale.py`. Per level: meshgen's time, the harness's wall time and "
           "peak RSS (`wait4`). docs/nightly.md gives the commit, the machine and its load when this table was "
           "measured; a shared machine gives upper bounds for the wall times, while the peak RSS does not "
           "depend on the load.%s" % scale_slope(rows))
    doc.w()
    t = []
    for r in rows:
        nv = rates.to_float(r.get("nv"))
        rss = rates.to_float(r.get("peak_rss_mb"))
        t.append([r["family"], r["level"], r["nv"], r["ne"], r["cases"], r["mesh_seconds"], r["run_seconds"],
                  r["peak_rss_mb"], "%.2f" % (1024.0 * rss / nv) if nv > 0 and math.isfinite(rss) else "-",
                  r.get("solver") or "-", r["status"]])
    doc.table(["family", "level", "|V|", "|E|", "cases", "meshgen (s)", "harness (s)", "peak RSS (MB)",
                "kB per vertex", "solver", "status"], t, ["l"] + ["r"] * 8 + ["l", "l"])


def scale_slope(rows, lo=6, hi=8):
    """' Time slope ...' of the harness seconds against |V| (scale.py's family_slopes: log-log, levels lo
    to hi, ok rows), or '' when the table lacks them."""
    sl = scale.family_slopes(rows, lo, hi)
    return " Time slope (log harness seconds / log |V|) from level %d to %d, %s." % (
        lo, hi, "; ".join("%s: %.3f" % x for x in sl)) if sl else ""


def bench_section(doc):
    rows = [] if doc.m.no_timings else read_tsv(os.path.join(doc.m.res, "timings", "bench.tsv"))
    if not rows:
        return
    doc.w("## Benchmark: stages of the covariant-derivative operator")
    doc.w()
    doc.w("`build/bin/bench-cov` (`results/timings/bench.tsv`, not committed): jittered grids, alpha = -2xy dx - x^2 dy, variant `full`; "
           "median of %s runs per stage. `operator` = patches and fits + assembly of M^K(alpha) and "
           "M^(d1 alpha); `us/edge` = operator time per edge (constant when the stage scales linearly in |E|). "
           "Each run does what a user run does (assemble and factorize M^Id, build the operator, solve), and "
           "the grids go from small to large, so the peak RSS of the process is that of one run on the "
           "largest grid so far, the 600k-edge (200k-vertex) one. Only `--full` runs it (the default run's report "
           "has no timings)." % rows[0].get("runs", "?"))
    doc.w()
    doc.table(["mesh", "|V|", "|E|", "grown", "patches+fits (s)", "assembly (s)", "operator (s)", "us/edge",
                "factor M^Id (s)", "solve (s)", "peak RSS (MB)"],
               [[r["mesh"], r["nv"], r["ne"], r["ngrown"], r["t_patches"], r["t_assembly"], r["t_operator"],
                 r["us_per_edge"], r["t_factor"], r["t_solve"], r["peak_rss_mb"]] for r in rows],
               ["l"] + ["r"] * 10)
    doc.w()


def bench_floor_section(doc):
    """`make bench`'s table (tools/bench-floor via scripts/bench.sh), when it has been run."""
    p, rows = doc.m.measured("timings", "bench_floor.tsv")
    if not rows:
        return
    doc.w("## Benchmark: each stage against the bare-library floor")
    doc.w()
    doc.w("`make bench` (`%s`; measured by `make bench` in `full/`, committed from there): every stage of the library next to a "
           "bare program calling the same libraries in the same run (a CSR fill of M^Id, CHOLMOD's "
           "analyze/factorize/solve called directly, LAPACKE fits of one patch x |patches|); min of %s runs, "
           "%s OpenMP threads; ratio = library / floor (docs/performance.md)."
           % (p, rows[0].get("runs", "?"), rows[0].get("threads", "?")))
    doc.w()
    doc.table(["mesh", "|E|", "stage", "library (s)", "floor (s)", "ratio", "CPU ratio", "target"],
               [[r["mesh"], r["ne"], r["stage"], r["lib_s"], r["floor_s"], r["ratio"], r["cpu_ratio"],
                 r["target"] or "-"] for r in rows], ["l", "r", "l"] + ["r"] * 4 + ["l"])
    doc.w()
    big = max(rows, key=lambda r: int(r["ne"]))["mesh"]
    for r in rows:   # the notes that carry a measurement of their own, on the largest mesh
        if r["mesh"] == big and r["stage"] in ("fit kernel (sampled patches)", "fit kernel on sampled patches vs the AVX-512 peak",
                                                "fit kernel in cache vs the AVX-512 peak",
                                                "fit kernel in the pass vs the AVX-512 peak", "patch unfolding (ring 1)",
                                                "operator (first 1-form)", "operator with its tensor (first 1-form)",
                                                "operator prepare (per mesh)", "operator (further 1-form, prepared)"):
            doc.w("- %s, %s: %s." % (r["stage"], big, r["note"]))
    doc.w()


def bench_pcg_section(doc):
    """`make bench`'s block PCG rows (tools/bench-pcg --bandwidth via scripts/bench.sh): the bytes an
    iteration moves against a STREAM triad of the same run (issue 25 item 2)."""
    p, rows = doc.m.measured("timings", "bench_pcg.tsv")
    if not rows:
        return
    doc.w("Block PCG on M^Id (`%s`, the same `make bench`: %s, |E| = %s, %s nonzeros; best of the runs, wall; "
           "a STREAM triad alternated with it gives the machine's measured bandwidth):"
           % (p, os.path.basename(rows[0]["mesh"]), rows[0]["ne"], rows[0]["nnz"]))
    doc.w()
    doc.table(["k (right-hand sides)", "iterations", "s", "GB/s", "triad GB/s", "fraction of the measured bandwidth",
                "s per rhs / k = 1"],
               [[r["k"], r["iters"], r["seconds"], r["gb_s"], r["triad_gb_s"], r["fraction"], r["per_rhs_vs_k1"]]
                for r in rows], ["r"] * 7)


def cold_build_section(doc):
    """scripts/cold_build.sh's measurement (issue 25 item 4), when it has been taken: ./run_all.sh on a
    fresh clone with an empty compiler cache and then with that cache warm; the cost of the cold build
    to a first run is the difference of the two totals."""
    p, rows = doc.m.measured("timings", "cold_build.tsv")
    if not rows:
        return
    r = rows[0]
    doc.w("## Cold build")
    doc.w()
    doc.w("`scripts/cold_build.sh` (`%s`; commit `%s`, %s UTC, %s cores): `./run_all.sh` on a fresh clone "
          "with an empty compiler cache, then on a second fresh clone with that cache warm.  The build stage is "
          "the build's foreground (what the meshing waits for); the rest compiles beside the meshing and the "
          "sweep, which wait for their own tools (docs/performance.md, \"Cold build\")."
          % (p, r["commit"], r["date_utc"], r["cores"]))
    doc.w()
    doc.table(["", "cold cache", "warm cache", "target"],
              [["`./run_all.sh` total (s)", r["cold_total_s"], r["warm_total_s"], "60 (warm)"],
               ["CPU (s)", r["cold_cpu_s"], r["warm_cpu_s"], "-"],
               ["build stage (s)", r["cold_build_s"], r["warm_build_s"], "30"],
               ["background build (s)", r["cold_background_s"], "-", "-"],
               ["waited for it: sweep and applications / figures (s)",
                "%s / %s" % (r["cold_waited_s"], r["cold_figures_waited_s"]), "-", "-"],
               ["cost of the cold build to the run (s)", r["cost_s"], "-", "-"],
               ["meshes identical to meshgen/mesh-hashes.tsv", "%s of %s" % (r["meshes_identical"], r["meshes_checked"]),
                "%s of %s" % (r["meshes_identical"], r["meshes_checked"]), "all"]],
              ["l", "r", "r", "l"])
    doc.w("Issue 25 asks for the build in 30 s: the build stage meets it; the whole cost of the cold build to "
          "the run (%s s) does not, and that cost is compiler CPU (the four CGAL units), not idle cores "
          "(docs/performance.md)." % r["cost_s"])
    doc.w()


def apps_section(doc, sub="apps"):
    p = os.path.join(doc.m.res, sub, "section.md")
    if not os.path.exists(p):
        return
    with open(p) as f:
        # section.md links are relative to results/<sub>/; REPORT.md sits at the top
        doc.w(f.read().rstrip("\n").replace("](../../", "]("))
    doc.w()


def md_section(doc, name):
    """A section written by another script into results/: regions.md (scripts/regions.py), growth.md
    (scripts/growth.py), peer_fenicsx.md
    (scripts/peer_fenicsx.py, --full and --nightly only: the default report quotes the full sweep's)."""
    p = os.path.join(doc.m.res, name)
    if not os.path.exists(p) and name == "peer_fenicsx.md" and doc.m.a.full_report:
        p = doc.m.full_results(name)
    if os.path.exists(p):
        with open(p) as f:
            doc.w(f.read().rstrip("\n"))
        doc.w()


def ablation_section(doc):
    # every family in results/ other than the default one of its domain (results/<family>.tsv; older
    # result sets: results/ablation/); Fig. 2 is judged even when there is none
    abl = [f for f in doc.m.fam_order if f not in doc.m.families]
    if not abl:
        fig2_section(doc)
        return
    m, K = doc.m.metric, doc.m.a.finest
    doc.w("## Mesh ablation: the same cases on smoother meshes")
    doc.w()
    doc.w("The cases of each domain on the other mesh families (`results/<family>.tsv`, `cases/families.tsv`): "
           "%s. `mean/full - 1` is taken at the finest ablation level and, for comparison, at "
           "the same level of the default family. Slopes: least squares over the finest %d levels of `%s`, "
           "with 95 %% intervals." % (", ".join("`%s`" % f for f in abl), K, m))
    doc.w()
    t = []
    for fam in abl:
        dom = doc.m.fam[fam]["domain"]
        for c in [x["name"] for x in doc.m.cases if x["domain"] == dom]:
            if (c, fam, "full") not in doc.m.fam_groups or (c, fam, "mean") not in doc.m.fam_groups:
                continue
            _, ef, rf = doc.m.fam_series(c, fam, "full")
            _, em, _ = doc.m.fam_series(c, fam, "mean")
            L = rf[-1]["level"]
            gf = {x["level"]: x[m] for x in doc.m.groups.get((c, dom, "full"), [])}
            gm = {x["level"]: x[m] for x in doc.m.groups.get((c, dom, "mean"), [])}
            dflt = pct(gm[L] / gf[L] - 1.0) if L in gf and L in gm and gf[L] > 0 else "-"
            t.append([doc.m.label(c), fam, rf[-1]["nv"]] +
                     [slope_cell(doc.m.fam_fit(c, fam, v)) for v in rates.VARIANTS] +
                     [e3(ef[-1]), e3(em[-1]), pct(em[-1] / ef[-1] - 1.0) if ef[-1] > 0 else "-", dflt])
    doc.table(["case", "family", "|V|", "slope full", "slope mean", "slope oracle", "full", "mean",
                "mean/full - 1", "same, default family"], t, ["l", "l"] + ["r"] * 8)
    fig2_section(doc)


def fig2_section(doc):
    m, ref = doc.m.metric, doc.m.uniform_sphere()
    irr = "sphere" if "sphere" in doc.m.fam else None
    if ref is None or irr is None or ("fig2-sphere", irr, "full") not in doc.m.fam_groups:
        return
    f2 = doc.m.verdict_fig2(irr)
    doc.w("**Fig. 2** (alpha = sin(theta) dtheta, beta = sin(theta) dphi, `cases/fig2-sphere.ini`): the paper "
           "shows the result on an irregular and on a uniform sphere mesh and calls them consistent. "
           "Criterion: consistent if the `full` error of the irregular family `%s` is within a factor %g of the "
           "uniform family `%s` at the same |V| (log-log interpolation) at every level, and both converge "
           "(claim 1's slope criterion)." % (irr, V.FIG2_FACTOR, ref))
    doc.w()
    _, eu, ru = doc.m.fam_series("fig2-sphere", ref, "full")
    _, ei, ri = doc.m.fam_series("fig2-sphere", irr, "full")
    t = []
    for r, x in zip(ri, ei):
        u = V.loglog_interp([y["nv"] for y in ru], eu, r["nv"])
        t.append([r["level"], r["nv"], e3(x), e3(u) if math.isfinite(u) else "-",
                  rates.fmt_vs(x / u, V.FIG2_FACTOR) if math.isfinite(u) else "-"])
    doc.table(["level", "|V| irregular", "full, irregular", "full, uniform at that |V|", "ratio"], t, ["r"] * 5)
    fi, fu = doc.m.fam_fit("fig2-sphere", irr), doc.m.fam_fit("fig2-sphere", ref)
    txt = bold(f2["verdict"])
    qs = [q for _, q in f2["ratios"]]
    if f2["verdict"] == V.NOT_REPRODUCED and qs:
        txt += " by this criterion: the error ratio irregular/uniform is %s to %s, outside [%g, %g]" % (
            rates.fmt_vs(min(qs), 1 / V.FIG2_FACTOR), rates.fmt_vs(max(qs), V.FIG2_FACTOR), 1 / V.FIG2_FACTOR,
            V.FIG2_FACTOR) if not all(V.within_factor(q, V.FIG2_FACTOR) for q in qs) else " (a family does not converge)"
        if all(c in V.POSITIVE for c in f2["conv"]):
            txt += (". Both families converge to the exact answer, so the two results agree in the limit, but "
                    "the uniform family converges faster")
    doc.w("Slopes: irregular %s, uniform %s. Verdict: %s." % (slope_cell(fi), slope_cell(fu), txt))
    doc.w()


# ------------------------------------------------------------ methods (issue 21)
def m_cell(doc, c, fam, m):
    rs = doc.m.m_series(c, fam, m)
    if not rs:
        return "-"
    return "%s, %s" % (e3(rs[-1][doc.m.metric]), slope_cell(doc.m.m_fit(c, fam, m)))


def methods_section(doc):
    fams = [f for f in doc.m.fam_order if doc.m.methods_of(f)[3:]]
    if not fams:
        return
    m = doc.m.metric
    doc.w("## Methods: the paper's covariant derivative against the published alternatives")
    doc.w()
    nl = max(doc.m.m_nlevels(f) for f in fams)
    doc.w("Every method of [docs/methods.md](docs/methods.md) on every family and Fig. 7 case (the sweep's harness "
           "runs, one per mesh, at levels 0..%d also compute `projection,whitney,azencot15,cr20` and " % (nl - 1) +
           "`azencot15+native,cr20+native`, written to `results/methods-1form/` and `results/methods-native/` by "
           "`scripts/sweep.py --route`; the paper's `mean` and `oracle` are the sweep's rows). 1-form sampling: every method reads the same edge integrals of alpha and "
           "beta; native sampling: azencot15 and cr20 read the analytic fields at their own sample points "
           "(`+native`). Each competing omega is the Galerkin projection of the method's vector field onto the "
           "Whitney space, so every metric applies unchanged; `projection` (the exact omega projected) is the "
           "level an exact field would reach, not a method. Cells: `%s` at the finest level, then the slope over "
           "the finest %d levels with its 95 %% interval. Verdicts (also in the claims table and the family "
           "matrix): M1, `full` is the most accurate at the finest level against whitney, azencot15, cr20 and "
           "their native versions (per case the trend band of other/full - 1, as claim 2: above 0, `full` "
           "better; below, the other); M2, `full`'s slope interval lies above every other's (overlap: "
           "undecided). Numbers only from this project's runs." % (m, doc.m.a.finest))
    doc.w()
    rows_tsv = []
    for fam in fams:
        ms = doc.m.methods_of(fam)
        cs = doc.m.fam_cases(fam)
        L = doc.m.m_series(cs[0], fam, "full")[-1] if cs and doc.m.m_series(cs[0], fam, "full") else None
        doc.w("**%s** (%s, kind `%s`%s)" % (fam, doc.m.fam[fam]["domain"], doc.m.fam[fam]["kind"],
                                            "; finest level %d, |V| = %d" % (L["level"], L["nv"]) if L else ""))
        doc.w()
        doc.table(["case"] + ms, [[doc.m.label(c)] + [m_cell(doc, c, fam, x) for x in ms] for c in cs],
                   ["l"] + ["r"] * len(ms))
        for k, title in ((0, "M1 (most accurate at the finest level)"), (1, "M2 (best rate)")):
            parts = []
            for smp in SAMPLINGS:
                pb = doc.m.verdict_methods(fam, smp)[k]
                if pb["verdict"] != V.NOT_MEASURED:
                    parts.append("against %s sampling %s (%s)" % (smp, bold(pb["verdict"]), doc.m.winners_txt(pb)))
            doc.w("- %s: %s; overall %s." % (title, "; ".join(parts), bold(doc.m.verdict_methods(fam)[k]["verdict"])))
        doc.w()
        for c in cs:
            for x in ms:
                for r in doc.m.m_series(c, fam, x):
                    rows_tsv.append([fam, doc.m.fam[fam]["domain"], c, x, r["level"], r["nv"], "%.6e" % r["h_mean"],
                                     "%.6e" % r[m]])
    doc.m.write_tsv("methods.tsv", METHODS_COLUMNS + (m,), rows_tsv)
    methods_cost(doc, fams)
    doms = [d for d in DOMAINS if d in fams]
    for d in doms:
        doc.w("![methods on %s](plots/methods-%s.png)" % (d, d))
        doc.w()
    doc.w("(`plots/methods-<domain>.png`: Fig. 7's layout, one panel per case of the default family, every method; "
           "drawn by `plots/methods.gp` from `results/methods.tsv`.)")
    doc.w()


def methods_cost(doc, fams):
    """Seconds per omega (the stages one more 1-form costs on a mesh whose M^Id is factored: reconstruction
    and operator + assembly + solve) at the finest level, median over the Fig. 7 cases; from this run's
    timings, or in the default report from the last --full's (committed, so the report stays byte-stable)."""
    if not doc.m.m_cost:
        doc.w("Cost per omega: not measured yet (`./run_all.sh --full` writes the timings it is read from).")
        doc.w()
        return
    ms = [x for x in METHOD_ORDER if x not in rates.VARIANTS[1:]]
    t, pareto = [], []
    for fam in sorted(set(k[1] for k in doc.m.m_cost), key=lambda f: (doc.m.fam_order.index(f) if f in doc.m.fam_order else 99, f)):
        cs = [c for c in doc.m.fig7_cases() if doc.m.case_by_name[c]["domain"] == doc.m.fam.get(fam, {}).get("domain",
                                                                                                       "?")]
        lv = sorted(set(k[3] for k in doc.m.m_cost if k[1] == fam))
        if not lv:
            continue
        row = [fam, lv[-1]]
        for x in ms:
            v = [doc.m.m_cost[(c, fam, x, lv[-1])] for c in cs if (c, fam, x, lv[-1]) in doc.m.m_cost]
            row.append("%.2g" % statistics.median(v) if v else "-")
        t.append(row)
        if fam in DOMAINS:
            for x in ms:
                for L in lv:
                    v = [doc.m.m_cost[(c, fam, x, L)] for c in cs if (c, fam, x, L) in doc.m.m_cost]
                    es = [r[doc.m.metric] for c in cs for r in doc.m.m_series(c, fam, x) if r["level"] == L]
                    if v and es and all(e > 0 for e in es):
                        pareto.append([fam, x, L, "%.6g" % statistics.median(v),
                                       "%.6e" % math.exp(sum(math.log(e) for e in es) / len(es))])
    src = doc.m.m_cost_src
    doc.w("Cost per omega (seconds, harness stage times `%s`, median over the Fig. 7 cases at the finest level; "
           "M^Id's factorization, shared by every method and done once per mesh, is not in it; `full` includes "
           "its per-mesh preparation; measured on a shared 2-core machine, so read the ratios; from `%s`):"
           % (" + ".join(COST_COLUMNS), src))
    doc.w()
    doc.table(["family", "level"] + ms, t, ["l", "r"] + ["r"] * len(ms))
    if not doc.m.no_timings and pareto:
        doc.m.write_tsv(os.path.join("timings", "pareto.tsv"), PARETO_COLUMNS, pareto)
    pre = "" if not doc.m.no_timings else (os.path.dirname(doc.m.a.full_report) + "/" if doc.m.a.full_report else "")
    for d in DOMAINS:
        if os.path.exists(os.path.join(pre or ".", "plots", "pareto-%s.png" % d)) or not doc.m.no_timings:
            doc.w("![error against cost per omega, %s](%splots/pareto-%s.png)" % (d, pre, d))
            doc.w()
    doc.w("(`plots/pareto-<domain>.png`: the geometric mean of `%s` over the domain's Fig. 7 cases against the median "
           "seconds per omega, every level of the default family, every method; `plots/pareto.gp` on "
           "`results/timings/pareto.tsv` of the run that measured the times.)" % doc.m.metric)
    doc.w()


def failure_section(doc):
    doc.w("## Failed runs")
    doc.w()
    if not doc.m.failures:
        doc.w("None (`results/failures.tsv` is empty).")
    else:
        doc.table(list(rates.FAILURE_COLUMNS),
                   [[r[c].replace("|", "/") if c == "reason" else r[c] for c in rates.FAILURE_COLUMNS]
                    for r in doc.m.failures],
                   ["l", "l", "r", "l"])
    doc.w()


def build(doc):
    head(doc)
    headline(doc)
    fig7(doc)
    run_info(doc)
    claims(doc)
    slopes(doc)
    matrix_section(doc)
    full_section(doc)
    md_section(doc, "regions.md")
    md_section(doc, "growth.md")
    domain_tables(doc)
    fig1_section(doc)
    mesh_section(doc)
    timing_section(doc)
    bench_section(doc)
    bench_floor_section(doc)
    bench_pcg_section(doc)
    scale_section(doc)
    cold_build_section(doc)
    ablation_section(doc)
    methods_section(doc)
    md_section(doc, "peer_fenicsx.md")
    failure_section(doc)
    apps_section(doc)
    apps_section(doc, "figures")
    doc.w("---")
    doc.w("Errata and deviations from the paper: [docs/errata.md](docs/errata.md). "
           "Hostile inputs, fuzzing and allocation-failure tests: [docs/reliability.md](docs/reliability.md). "
           "Regenerate with `./run_all.sh` (`--full` for all 6 levels).")
    return "\n".join(doc.lines) + "\n"


def render(m):
    """REPORT.md's text from a Model."""
    return build(Renderer(m))
