#!/usr/bin/env python3
"""sweep.py: run every case x level of the convergence study in parallel (python3 stdlib only).

  sweep.py run   --out DIR [--levels N] [--jobs J] [--cases DIR] [--meshes DIR] [--harness BIN]
                 [--family-map DOMAIN=FAMILY ...]   (ablation: the DOMAIN cases on other meshes)
                 [--growth ring|edge]               (the boundary patch rule, harness --growth)
  sweep.py fig1  --out DIR [--meshes DIR] [--case FILE] [--targets 173,609] ...
  sweep.py cases [--cases DIR]              print the case table (name domain color fig7 file error)
  sweep.py meshinfo --out DIR [--levels N]  DIR/meshes.tsv: quality of every mesh (index.tsv + mesh-info)

`run` calls `harness run --case C1 --case C2 ... --mesh MESHES/<domain>/level<l>.off
--variant all --family <domain> --level l --format tsv --header --summary` once per mesh
(every case of that domain in one process, so M^Id is factorized once per mesh), the
largest meshes first, over J worker processes, and writes:
  DIR/<family>.tsv      every row of that family, sorted by case, level, variant
  DIR/failures.tsv      one row per run that failed (exit status, last stderr line); header only if none
  DIR/cases.tsv         the case table, used by the gnuplot scripts for labels and colours
  DIR/run_info.json     levels, jobs, wall time of the sweep and of each run (one per mesh),
                        factorizations of M^Id (from the harness's summary line)

`fig1` meshes the concave polygon with `meshgen concave --h H` at |V| as close as it can
get to each target (deterministic search on h), runs the Fig. 1 case on those meshes and
writes DIR/fig1.tsv (family fig1, level i = i-th target) and DIR/fig1_meshes.tsv.

Progress (case, level, elapsed) goes to stderr when stderr is a terminal and CI is not set.
"""
import argparse
import configparser
import glob
import json
import math
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor, as_completed

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rates  # noqa: E402

# Darker stand-ins for the paper's colour names (gnuplot's "yellow" is unreadable on white).
COLOR_MAP = {"blue": "#1f5fbf", "pink": "#e0509a", "yellow": "#d9a400", "green": "#2ca02c",
             "red": "#d62728", "orange": "#ff7f0e", "purple": "#9467bd", "cyan": "#17becf",
             "black": "#000000", "gray": "#7f7f7f", "grey": "#7f7f7f", "brown": "#8c564b"}


def progress_enabled():
    ci = os.environ.get("CI", "")
    return sys.stderr.isatty() and ci.lower() not in ("1", "true", "yes")


def read_cases(case_dir):
    """The case table: list of dicts name, domain, label, color, fig7, file (sorted by file)."""
    out = []
    for path in sorted(glob.glob(os.path.join(case_dir, "*.ini"))):
        cp = configparser.ConfigParser(inline_comment_prefixes=(";",), interpolation=None)
        try:
            cp.read(path)
            sec = cp["case"]
            name = sec.get("name", os.path.splitext(os.path.basename(path))[0]).strip()
            domain = sec.get("domain", "").strip()
        except (configparser.Error, KeyError) as ex:
            out.append({"name": os.path.splitext(os.path.basename(path))[0], "domain": "?",
                        "label": "", "color": "black", "fig7": "no", "file": path,
                        "error": "unreadable case file: %s" % str(ex).splitlines()[0]})
            continue
        color = sec.get("color", "black").strip()
        out.append({"name": name, "domain": domain,
                    "label": sec.get("label", name).strip().replace("\t", " "),
                    "color": color, "plotcolor": COLOR_MAP.get(color.lower(), color),
                    "fig7": "yes" if sec.get("fig7", "yes").strip().lower() in ("yes", "true", "1") else "no",
                    "file": path})
    dom = {"disk": 0, "concave": 1, "sphere": 2}
    col = {"blue": 0, "pink": 1, "yellow": 2, "green": 3}
    out.sort(key=lambda c: (dom.get(c["domain"], 9), c["fig7"] != "yes", col.get(c["color"].lower(), 9), c["name"]))
    return out


def write_cases_tsv(cases, path):
    with open(path, "w") as f:
        f.write("name\tdomain\tlabel\tcolor\tplotcolor\tfig7\tfile\n")
        for c in cases:
            f.write("\t".join([c["name"], c["domain"], c["label"] or c["name"], c["color"],
                               c.get("plotcolor", c["color"]), c["fig7"], c["file"]]) + "\n")


def mesh_path(meshes, family, level):
    return os.path.join(meshes, family, "level%d.off" % level)


def off_counts(path):
    """(nv, nf) from an OFF header, or (-1, -1)."""
    try:
        with open(path) as f:
            toks = []
            for line in f:
                line = line.split("#")[0].strip()
                if not line:
                    continue
                toks += line.split()
                if toks and toks[0] == "OFF":
                    toks = toks[1:]
                if len(toks) >= 2:
                    return int(toks[0]), int(toks[1])
    except (OSError, ValueError):
        pass
    return -1, -1


class Runner:
    def __init__(self, harness, jobs, verbose, timeout=None, extra=None):
        self.harness = harness
        self.extra = list(extra or [])   # more harness options (--growth edge)
        self.timeout = timeout if timeout and timeout > 0 else None
        self.jobs = max(1, jobs)
        self.verbose = verbose
        self.t0 = time.time()
        self.done = 0
        self.total = 0

    def one(self, cases, mesh, family, level):
        """One harness process for every case in `cases` on one mesh (M^Id factorized once)."""
        cmd = [self.harness, "run"]
        for c in cases:
            cmd += ["--case", c["file"]]
        cmd += ["--mesh", mesh, "--variant", "all", "--family", family, "--level", str(level),
                "--format", "tsv", "--header", "--summary"] + self.extra
        t = time.time()
        try:
            p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               timeout=self.timeout)
            rc, out, err = p.returncode, p.stdout, p.stderr
        except subprocess.TimeoutExpired:
            rc, out, err = 124, "", "timed out after %g s (sweep.py --timeout)" % self.timeout
        except OSError as ex:
            rc, out, err = 127, "", str(ex)
        summary = [ln for ln in err.splitlines() if ln.startswith("harness: summary:")]
        err = "\n".join(ln for ln in err.splitlines() if not ln.startswith("harness: summary:"))
        nfac = -1
        if summary and "factorized " in summary[-1]:
            try:
                nfac = int(summary[-1].split("factorized ")[1].split()[0])
            except (IndexError, ValueError):
                pass
        return {"cases": cases, "case": ",".join(c["name"] for c in cases), "family": family,
                "level": level, "mesh": mesh, "rc": rc, "stdout": out, "stderr": err,
                "seconds": time.time() - t, "factorizations": nfac, "cmd": " ".join(cmd)}

    def run_all(self, tasks):
        """tasks: list of (cases, mesh, family, level). Returns results in completion order."""
        self.total = len(tasks)
        res = []
        with ThreadPoolExecutor(max_workers=self.jobs) as ex:
            futs = [ex.submit(self.one, *t) for t in tasks]
            for fu in as_completed(futs):
                r = fu.result()
                self.done += 1
                if self.verbose:
                    sys.stderr.write("[%3d/%3d] %-22s %-8s level %d  %6.2fs  (elapsed %6.1fs)%s\n" % (
                        self.done, self.total, r["case"], r["family"], r["level"], r["seconds"],
                        time.time() - self.t0, "" if r["rc"] == 0 else "  FAILED rc=%d" % r["rc"]))
                res.append(r)
        return res


def parse_output(r, want_variants):
    """Header and rows from a harness run; raises ValueError on a malformed output.
    No output at all is no rows (every case of the run failed)."""
    lines = [ln for ln in r["stdout"].splitlines() if ln.strip() and not ln.startswith("#")]
    if not lines:
        if r["rc"] != 0:
            return None, []
        raise ValueError("no output")
    header = lines[0].split("\t")
    if header[:len(rates.COLUMNS)] != rates.COLUMNS:
        raise ValueError("unexpected header: %s" % lines[0][:200])
    rows = []
    for ln in lines[1:]:
        f = ln.split("\t")
        if len(f) != len(header):
            raise ValueError("row with %d fields, header has %d" % (len(f), len(header)))
        rows.append(f)
    for f in rows:
        for c, v in zip(header, f):
            # the global metrics must be finite; a region-restricted one is nan when its region is empty
            if c in rates.METRICS and not math.isfinite(rates.to_float(v)):
                raise ValueError("%s = %s for variant %s" % (c, v, f[3]))
    return header, rows


def case_rows(r, rows, case, want_variants):
    """The rows of one case of a run, or a ValueError saying why there are none."""
    mine = [f for f in rows if f[0] == case["name"]]
    if not mine:
        said = [ln for ln in r["stderr"].splitlines() if case["file"] in ln]
        why = last_line("\n".join(said)) or last_line(r["stderr"]) or last_line(r["stdout"])
        raise ValueError("exit status %d: %s" % (r["rc"], why) if r["rc"] else "no rows for this case")
    got = set(f[3] for f in mine)
    miss = [v for v in want_variants if v not in got]
    if miss:
        raise ValueError("variant(s) missing from output: %s" % ",".join(miss))
    return mine


def last_line(s):
    ls = [x.strip() for x in s.splitlines() if x.strip()]
    return ls[-1][:300].replace("\t", " ") if ls else ""


def collect(results, out_dir, name_of=lambda fam: fam):
    """Write <family>.tsv files; return (failures, header, nrows).  A failure is one
    (result-like dict for one case, reason)."""
    fails, header, byfam = [], None, {}
    for r in results:
        try:
            h, rows = parse_output(r, rates.VARIANTS)
        except ValueError as ex:
            h, rows, bad = None, [], "bad output: %s" % ex
        else:
            bad = None
        header = header or h
        for c in r["cases"]:
            one = dict(r, case=c["name"])
            if bad:
                fails.append((one, bad))
                continue
            try:
                byfam.setdefault(r["family"], []).extend(case_rows(r, rows, c, rates.VARIANTS))
            except ValueError as ex:
                fails.append((one, str(ex)))
    header = header or rates.COLUMNS
    vorder = {v: i for i, v in enumerate(rates.VARIANTS)}
    for fam, rows in byfam.items():
        rows.sort(key=lambda f: (f[0], int(f[2]), vorder.get(f[3], 99), f[3]))
        with open(os.path.join(out_dir, "%s.tsv" % name_of(fam)), "w") as fo:
            fo.write("\t".join(header) + "\n")
            for f in rows:
                fo.write("\t".join(f) + "\n")
    return fails, header, sum(len(v) for v in byfam.values())


def write_failures(fails, path, extra=()):
    with open(path, "w") as f:
        f.write("case\tfamily\tlevel\treason\n")
        for r, why in fails:
            f.write("%s\t%s\t%s\t%s\n" % (r["case"], r["family"], r["level"], why))
        for case, fam, lev, why in extra:
            f.write("%s\t%s\t%s\t%s\n" % (case, fam, lev, why))


def cmd_run(a):
    verbose = progress_enabled()
    os.makedirs(a.out, exist_ok=True)
    cases = read_cases(a.cases)
    if not cases:
        print("sweep.py: no case files in %s" % a.cases, file=sys.stderr)
        return 2
    write_cases_tsv(cases, os.path.join(a.out, "cases.tsv"))
    fmap = {}
    for kv in a.family_map or []:
        dom, _, fam = kv.partition("=")
        if not dom or not fam:
            print("sweep.py: --family-map wants DOMAIN=FAMILY, got '%s'" % kv, file=sys.stderr)
            return 2
        fmap[dom] = fam
    if fmap:   # only the cases of the mapped domains, run on the other family
        cases = [c for c in cases if c["domain"] in fmap or c.get("error")]
    family_of = lambda c: fmap.get(c["domain"], c["domain"])
    tasks, extra = [], []
    for c in cases:
        if c.get("error"):
            extra.append((c["name"], c["domain"], "-", c["error"]))
            continue
        for lev in range(a.levels):
            m = mesh_path(a.meshes, family_of(c), lev)
            if not os.path.exists(m):
                extra.append((c["name"], family_of(c), lev, "mesh not found: %s" % m))
                continue
            tasks.append((c, m, family_of(c), lev))
    # One job per (family, level): every case of that mesh in one harness process, so
    # M^Id is factorized once per mesh.  Largest meshes first: the sweep's wall time is
    # then close to total work / jobs.
    jobs = {}
    for c, m, fam, lev in tasks:
        jobs.setdefault((fam, lev, m), []).append(c)
    ncase_runs = len(tasks)
    tasks = sorted(((cs, m, fam, lev) for (fam, lev, m), cs in jobs.items()),
                   key=lambda t: (-os.path.getsize(t[1]) * len(t[0]), t[2]))
    # Remove stale family files so a vanished case cannot survive in the results.
    for fam in set(family_of(c) for c in cases):
        p = os.path.join(a.out, "%s.tsv" % fam)
        if os.path.exists(p):
            os.remove(p)
    t0 = time.time()
    runner = Runner(a.harness, a.jobs, verbose, a.timeout,
                    ["--growth", a.growth] if getattr(a, "growth", None) else None)
    res = runner.run_all(tasks)
    wall = time.time() - t0
    fails, header, nrows = collect(res, a.out)
    write_failures(fails, os.path.join(a.out, "failures.tsv"), extra)
    info = {"levels": a.levels, "jobs": a.jobs, "runs": len(tasks), "case_runs": ncase_runs,
            "growth": getattr(a, "growth", None) or "ring",
            "rows": nrows, "factorizations": sum(max(r["factorizations"], 0) for r in res),
            "failures": len(fails) + len(extra), "sweep_seconds": round(wall, 3),
            "cpu_seconds_in_runs": round(sum(r["seconds"] for r in res), 3),
            "per_run": sorted([{"case": r["case"], "family": r["family"], "level": r["level"],
                                "seconds": round(r["seconds"], 3), "rc": r["rc"],
                                "factorizations": r["factorizations"]} for r in res],
                              key=lambda x: (x["family"], x["level"]))}
    with open(os.path.join(a.out, "run_info.json"), "w") as f:
        json.dump(info, f, indent=1)
        f.write("\n")
    for r, why in fails:
        print("sweep: FAILED %s %s level %s: %s" % (r["case"], r["family"], r["level"], why), file=sys.stderr)
        if verbose or os.environ.get("CI"):
            print("  command: %s" % r["cmd"], file=sys.stderr)
    for case, fam, lev, why in extra:
        print("sweep: FAILED %s %s level %s: %s" % (case, fam, lev, why), file=sys.stderr)
    print("sweep: %d harness runs (%d cases x %d levels, one run per mesh), %d rows, %d failed, "
          "M^Id factorized %d times, %.1f s wall on %d jobs" % (
              len(tasks), len(cases), a.levels, nrows, len(fails) + len(extra), info["factorizations"],
              wall, a.jobs), file=sys.stderr)
    return 1 if (fails or extra) else 0


# ---------------------------------------------------------------- Fig. 1 meshes
def mesh_at(meshgen, h, path):
    p = subprocess.run([meshgen, "concave", "--h", "%.8g" % h, "-o", path],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        raise RuntimeError("meshgen concave --h %.8g failed: %s" % (h, last_line(p.stderr)))
    nv, _ = off_counts(path)
    return nv


def search_h(meshgen, target, h_start, path, max_iter=16):
    """Deterministic search for h with |V| = target: log-secant steps inside a bracket,
    log-bisection when a step leaves it. Returns (h, nv, tried) for the best mesh."""
    tried = []
    lo = hi = None  # lo: h giving nv > target (too fine); hi: h giving nv < target
    h = h_start
    best = None
    for _ in range(max_iter):
        h = float("%.6g" % h)
        if any(abs(t[0] - h) <= 1e-12 * h for t in tried):
            break
        nv = mesh_at(meshgen, h, path)
        tried.append((h, nv))
        if best is None or abs(nv - target) < abs(best[1] - target) or (
                abs(nv - target) == abs(best[1] - target) and h > best[0]):
            best = (h, nv)
        if nv == target:
            break
        if nv > target:
            lo = (h, nv) if lo is None or h > lo[0] else lo
        else:
            hi = (h, nv) if hi is None or h < hi[0] else hi
        # nv ~ C h^-2: the step that would hit the target
        guess = h * math.sqrt(nv / float(target))
        if lo and hi:
            if hi[0] / lo[0] < 1.0 + 1e-5:
                break
            if not (lo[0] < guess < hi[0]):
                guess = math.sqrt(lo[0] * hi[0])
        h = guess
    # regenerate the best one (the file holds the last attempt)
    if tried[-1][0] != best[0]:
        mesh_at(meshgen, best[0], path)
    return best[0], best[1], tried


def cmd_fig1(a):
    verbose = progress_enabled()
    os.makedirs(a.out, exist_ok=True)
    d = os.path.join(a.meshes, "fig1")
    os.makedirs(d, exist_ok=True)
    cases = [c for c in read_cases(a.cases) if os.path.abspath(c["file"]) == os.path.abspath(a.case)]
    if not cases:
        print("sweep.py fig1: case file %s not found" % a.case, file=sys.stderr)
        return 2
    case = cases[0]
    targets = [int(x) for x in a.targets.split(",")]
    # start from the concave family's level 0 when we have it: nv ~ C / h^2
    h_start = 0.1
    idx = os.path.join(a.meshes, "concave", "index.tsv")
    if os.path.exists(idx):
        with open(idx) as f:
            hd = f.readline().rstrip("\n").split("\t")
            r = dict(zip(hd, f.readline().rstrip("\n").split("\t")))
        try:
            h_start = float(r["h_target"]) * math.sqrt(float(r["nv"]) / targets[0])
        except (KeyError, ValueError):
            pass
    meshes, t0 = [], time.time()
    for i, tg in enumerate(targets):
        path = os.path.join(d, "v%d.off" % tg)
        try:
            h, nv, tried = search_h(a.meshgen, tg, h_start if i == 0 else meshes[-1][1] * math.sqrt(meshes[-1][2] / tg), path)
        except RuntimeError as ex:
            print("sweep.py fig1: %s" % ex, file=sys.stderr)
            return 1
        meshes.append((tg, h, nv, path, len(tried)))
        if verbose:
            sys.stderr.write("fig1: |V| target %d -> h = %.6g gives |V| = %d (%d meshes tried, %.1fs)\n" % (
                tg, h, nv, len(tried), time.time() - t0))
    with open(os.path.join(a.out, "fig1_meshes.tsv"), "w") as f:
        f.write("level\ttarget_nv\th_target\tnv\ttries\tmesh\n")
        for i, (tg, h, nv, path, nt) in enumerate(meshes):
            f.write("%d\t%d\t%.6g\t%d\t%d\t%s\n" % (i, tg, h, nv, nt, path))
    runner = Runner(a.harness, a.jobs, verbose, a.timeout)
    res = runner.run_all([([case], m[3], "fig1", i) for i, m in enumerate(meshes)])
    fails, _, _ = collect(res, a.out)
    for r, why in fails:
        print("sweep.py fig1: FAILED level %s: %s" % (r["level"], why), file=sys.stderr)
    if fails:
        write_failures(fails, os.path.join(a.out, "fig1_failures.tsv"))
    elif os.path.exists(os.path.join(a.out, "fig1_failures.tsv")):
        os.remove(os.path.join(a.out, "fig1_failures.tsv"))
    return 1 if fails else 0


def mesh_info(binary, path):
    """mesh-info's "key value" lines as a dict (empty if the tool is missing or fails)."""
    if not binary or not os.access(binary, os.X_OK):
        return {}
    p = subprocess.run([binary, path], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        return {}
    out = {}
    for ln in p.stdout.splitlines():
        f = ln.split()
        if len(f) >= 2:
            out[f[0]] = f[1]
    return out


MESH_COLUMNS = ["family", "level", "h_target", "nv", "ne", "nf", "euler", "boundary_loops", "h_mean",
                "h_min", "h_max", "angle_min_deg", "angle_max_deg", "obtuse_fraction", "seconds", "mesh"]


def cmd_meshinfo(a):
    """results/meshes.tsv: quality of every mesh used (meshgen's index.tsv, completed by mesh-info)."""
    rows = []
    fams = sorted(set(c["domain"] for c in read_cases(a.cases) if not c.get("error")))
    for fam in fams:
        idx = {}
        ip = os.path.join(a.meshes, fam, "index.tsv")
        if os.path.exists(ip):
            with open(ip) as f:
                hd = f.readline().rstrip("\n").split("\t")
                for ln in f:
                    r = dict(zip(hd, ln.rstrip("\n").split("\t")))
                    if r.get("level", "").isdigit():
                        idx[int(r["level"])] = r
        for lev in range(a.levels):
            m = mesh_path(a.meshes, fam, lev)
            if not os.path.exists(m):
                continue
            r = dict(idx.get(lev, {}))
            for k, v in mesh_info(a.mesh_info, m).items():
                r.setdefault(k, v)
            r.update({"family": fam, "level": str(lev), "mesh": m})
            rows.append(r)
    fp = os.path.join(a.out, "fig1_meshes.tsv")
    if os.path.exists(fp):
        with open(fp) as f:
            hd = f.readline().rstrip("\n").split("\t")
            for ln in f:
                r0 = dict(zip(hd, ln.rstrip("\n").split("\t")))
                r = {"family": "fig1", "level": r0["level"], "h_target": r0["h_target"], "mesh": r0["mesh"]}
                for k, v in mesh_info(a.mesh_info, r0["mesh"]).items():
                    r.setdefault(k, v)
                r.setdefault("nv", r0["nv"])
                rows.append(r)
    with open(os.path.join(a.out, "meshes.tsv"), "w") as f:
        f.write("\t".join(MESH_COLUMNS) + "\n")
        for r in rows:
            f.write("\t".join(str(r.get(c, "-")) or "-" for c in MESH_COLUMNS) + "\n")
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    for name in ("run", "fig1", "cases", "meshinfo"):
        p = sub.add_parser(name)
        p.add_argument("--cases", default="cases", help="case directory (default cases)")
        if name == "cases":
            continue
        if name == "meshinfo":
            p.add_argument("--out", required=True)
            p.add_argument("--meshes", default="meshes")
            p.add_argument("--levels", type=int, default=6)
            p.add_argument("--mesh-info", default="build/bin/mesh-info")
            continue
        p.add_argument("--out", required=True)
        p.add_argument("--meshes", default="meshes")
        p.add_argument("--harness", default="build/bin/harness")
        p.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
        p.add_argument("--timeout", type=float, default=900.0,
                       help="seconds before one harness run counts as failed (default 900; 0 = none)")
        if name == "run":
            p.add_argument("--levels", type=int, default=4)
            p.add_argument("--family-map", action="append", metavar="DOMAIN=FAMILY",
                           help="run the cases of DOMAIN on meshes/FAMILY instead (repeatable); "
                                "only mapped domains are run")
            p.add_argument("--growth", choices=["ring", "edge"],
                           help="boundary patch growth rule passed to the harness (default: the harness's, ring)")
        else:
            p.add_argument("--meshgen", default="build/bin/meshgen")
            p.add_argument("--case", default="cases/fig1-pink.ini")
            p.add_argument("--targets", default="173,609")
    a = ap.parse_args(argv)
    if a.cmd == "cases":
        for c in read_cases(a.cases):
            print("\t".join([c["name"], c["domain"], c["color"], c["fig7"], c["file"], c.get("error", "")]))
        return 0
    if a.cmd == "meshinfo":
        return cmd_meshinfo(a)
    if a.cmd == "run":
        if a.levels < 1:
            ap.error("--levels must be >= 1")
        return cmd_run(a)
    return cmd_fig1(a)


if __name__ == "__main__":
    sys.exit(main())
