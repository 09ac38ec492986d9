/* dt2-apps.c: single-case driver of the applications: heat geodesics, -div(sigma grad u) = f, ellipticity, Lie bracket.
 *
 * Every subcommand reads one mesh (--mesh FILE.off) and prints TSV: a header row
 * (unless --no-header) and one row per result, numbers as %.6e.  Bad flags:
 * usage on stderr, exit 2.  Bad input (unreadable/invalid mesh, refused tensor):
 * one line on stderr naming the file, exit 1.  See docs/applications.md.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "dt2.h"

#define PI 3.14159265358979323846

/* Print the usage to stderr and exit 2 (bad arguments), or to stdout and exit 0 (--help). */
static void usage_exit(int code)
{
    fprintf(code ? stderr : stdout,
        "usage: dt2-apps heat        --mesh F.off [sigma] [--variant paper|metric|both] [--bc robin|neumann|dirichlet]\n"
        "                            [--tscale T] [--source V | --source-xyz X,Y,Z] [--exact none|plane|sphere]\n"
        "                            [--level C] [--nsrc N] [--peer FILE] [--dist-out FILE] [--contour-out FILE]\n"
        "                            [--contour-step S] [--vtk FILE] [--no-header]\n"
        "       dt2-apps poisson     --mesh F.off --case const|kbar|face [--tensor A,B,C] [--wscale S] [--no-header]\n"
        "       dt2-apps ellipticity --mesh F.off [sigma] [--case const|kbar|face] [--wscale S] [--no-header]\n"
        "       dt2-apps bracket     --mesh TORUS.off [--R 1] [--r 0.4] [--zamp 0.5] [--variant full|mean] [--no-header]\n"
        "  sigma: --iso | --ratio R [--angle DEG] (sigma = Rot diag(1,R) Rot^t) | --tensor SXX,SXY,SYY |\n"
        "         --curvature K (sigma_e = (I + K Lambda_e^2)^-1, Fig. 6)\n");
    exit(code);
}
static void usage(void) { usage_exit(2); }

/* ---------------------------------------------------------------------- */
/* options                                                                 */
/* ---------------------------------------------------------------------- */

typedef struct {
    const char *cmd, *mesh, *variant, *bc, *exact, *peer, *dist_out, *contour_out, *vtk, *pcase;
    int header, source, nsrc, have_xyz, have_sigma, iso, have_level;
    double ratio, angle, tensor[3], curvature, tscale, xyz[3], level, cstep, wscale, R, r, zamp;
    int sigma_kind;        /* 0 iso, 1 constant, 2 curvature */
} opts;

static double num(const char *s)
{
    char *end;
    double x;
    if (!s) usage();
    x = strtod(s, &end);
    if (end == s || *end || !isfinite(x)) { fprintf(stderr, "dt2-apps: bad number '%s'\n", s); usage(); }
    return x;
}

static void num3(const char *s, double v[3])
{
    char buf[256], *a, *b;
    if (!s || strlen(s) >= sizeof buf) usage();
    strcpy(buf, s);
    a = strchr(buf, ',');
    if (!a) usage();
    *a++ = '\0';
    b = strchr(a, ',');
    if (!b) usage();
    *b++ = '\0';
    v[0] = num(buf); v[1] = num(a); v[2] = num(b);
}

static void parse(int argc, char **argv, opts *o)
{
    int i;
    memset(o, 0, sizeof *o);
    o->header = 1; o->source = -1; o->nsrc = 1; o->tscale = 1.0; o->ratio = 1.0; o->wscale = 1.0;
    o->R = 1.0; o->r = 0.4; o->zamp = 0.5; o->cstep = 0.0;
    if (argc < 2) usage();
    o->cmd = argv[1];
    if (!strcmp(o->cmd, "-h") || !strcmp(o->cmd, "--help")) usage_exit(0);
    if (strcmp(o->cmd, "heat") && strcmp(o->cmd, "poisson") && strcmp(o->cmd, "ellipticity") &&
        strcmp(o->cmd, "bracket")) {
        fprintf(stderr, "dt2-apps: unknown command '%s' (heat, poisson, ellipticity, bracket)\n", o->cmd);
        usage();
    }
    for (i = 2; i < argc; i++) {
        const char *k = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
#define ARG (v ? (i++, v) : (usage(), (const char *)NULL))
        if (!strcmp(k, "--mesh")) o->mesh = ARG;
        else if (!strcmp(k, "--no-header")) o->header = 0;
        else if (!strcmp(k, "--iso")) { o->sigma_kind = 0; o->have_sigma = 1; }
        else if (!strcmp(k, "--ratio")) { o->ratio = num(ARG); o->sigma_kind = 1; o->have_sigma = 1;
                                          o->tensor[0] = -1; }
        else if (!strcmp(k, "--angle")) o->angle = num(ARG);
        else if (!strcmp(k, "--tensor")) { num3(ARG, o->tensor); o->sigma_kind = 1; o->have_sigma = 2; }
        else if (!strcmp(k, "--curvature")) { o->curvature = num(ARG); o->sigma_kind = 2; o->have_sigma = 1; }
        else if (!strcmp(k, "--variant")) o->variant = ARG;
        else if (!strcmp(k, "--bc")) o->bc = ARG;
        else if (!strcmp(k, "--tscale")) o->tscale = num(ARG);
        else if (!strcmp(k, "--source")) o->source = (int)num(ARG);
        else if (!strcmp(k, "--source-xyz")) { num3(ARG, o->xyz); o->have_xyz = 1; }
        else if (!strcmp(k, "--exact")) o->exact = ARG;
        else if (!strcmp(k, "--level")) { o->level = num(ARG); o->have_level = 1; }
        else if (!strcmp(k, "--nsrc")) o->nsrc = (int)num(ARG);
        else if (!strcmp(k, "--peer")) o->peer = ARG;
        else if (!strcmp(k, "--dist-out")) o->dist_out = ARG;
        else if (!strcmp(k, "--contour-out")) o->contour_out = ARG;
        else if (!strcmp(k, "--contour-step")) o->cstep = num(ARG);
        else if (!strcmp(k, "--vtk")) o->vtk = ARG;
        else if (!strcmp(k, "--case")) o->pcase = ARG;
        else if (!strcmp(k, "--wscale")) o->wscale = num(ARG);
        else if (!strcmp(k, "--R")) o->R = num(ARG);
        else if (!strcmp(k, "--r")) o->r = num(ARG);
        else if (!strcmp(k, "--zamp")) o->zamp = num(ARG);
        else { fprintf(stderr, "dt2-apps: unknown option '%s'\n", k); usage(); }
#undef ARG
    }
    if (!o->mesh) { fprintf(stderr, "dt2-apps: --mesh is required\n"); usage(); }
    if (o->sigma_kind == 1 && o->have_sigma == 1 && o->tensor[0] < 0 && !(o->ratio > 0)) usage();
    if (o->nsrc < 1 || !(o->tscale > 0)) usage();
}

static const char *base(const char *p)
{
    const char *s = strrchr(p, '/');
    return s ? s + 1 : p;
}

static dt2_mesh *load(const opts *o)
{
    dt2_mesh *m = NULL;
    int st;
    st = dt2_mesh_read(o->mesh, &m);
    if (st < 0) { fprintf(stderr, "dt2-apps: %s\n", dt2_last_error()); exit(1); }
    return m;
}

/* One line naming the file, exit 1 (a refused tensor is bad input too). */
static void fail(const opts *o, const char *what)
{
    fprintf(stderr, "dt2-apps: %s: %s: %s\n", o->mesh, what, dt2_last_error());
    exit(1);
}

static void *xcalloc(size_t n, size_t s)
{
    void *p = calloc(n ? n : 1, s);
    if (!p) { fprintf(stderr, "dt2-apps: out of memory\n"); exit(1); }
    return p;
}

/* The constant tensor of the options: Rot(angle) diag(1, ratio) Rot^t or --tensor. */
static void const_tensor(const opts *o, double s[3])
{
    if (o->have_sigma == 2) { s[0] = o->tensor[0]; s[1] = o->tensor[1]; s[2] = o->tensor[2]; return; }
    {
        double c = cos(o->angle * PI / 180), sn = sin(o->angle * PI / 180), r = o->ratio;
        s[0] = c * c + r * sn * sn;
        s[1] = c * sn * (1 - r);
        s[2] = sn * sn + r * c * c;
    }
}

/* Build the sigma field of the options; *S owned by the caller. */
static dt2_sym_field make_field(const opts *o, const dt2_mesh *m, double **S)
{
    dt2_sym_field fld = {DT2_TENSOR_FACE3, NULL};
    *S = NULL;
    if (o->sigma_kind == 1) {
        double s[3];
        int f;
        const_tensor(o, s);
        *S = xcalloc((size_t)9 * m->nf, sizeof(double));
        for (f = 0; f < m->nf; f++) {
            double *A = *S + 9 * f;
            A[0] = s[0]; A[1] = A[3] = s[1]; A[4] = s[2]; A[8] = 1.0;
        }
        fld.S = *S;
    } else if (o->sigma_kind == 2) {
        *S = xcalloc((size_t)9 * m->ne, sizeof(double));
        if (dt2_aniso_curvature_metric(m, o->curvature, *S) < 0) fail(o, "curvature metric");
        fld.kind = DT2_TENSOR_EDGE3;
        fld.S = *S;
    }
    return fld;
}

static void sigma_label(const opts *o, char *buf, size_t n)
{
    if (o->sigma_kind == 0) snprintf(buf, n, "iso");
    else if (o->sigma_kind == 2) snprintf(buf, n, "curv%.3g", o->curvature);
    else if (o->have_sigma == 2) snprintf(buf, n, "T%.3g,%.3g,%.3g", o->tensor[0], o->tensor[1], o->tensor[2]);
    else snprintf(buf, n, "ratio%.3g@%.3g", o->ratio, o->angle);
}

/* ---------------------------------------------------------------------- */
/* heat                                                                    */
/* ---------------------------------------------------------------------- */

static int nearest_vertex(const dt2_mesh *m, const double x[3])
{
    int v, best = 0;
    double bd = INFINITY;
    for (v = 0; v < m->nv; v++) {
        const double *p = m->pos + 3 * v;
        double d = (p[0] - x[0]) * (p[0] - x[0]) + (p[1] - x[1]) * (p[1] - x[1]) + (p[2] - x[2]) * (p[2] - x[2]);
        if (d < bd) { bd = d; best = v; }
    }
    return best;
}

/* exact distance to vertex s: planar constant tensor (metric sigma^{-1}) or sphere */
static int exact_distance(const opts *o, const dt2_mesh *m, int s, double *d)
{
    int v;
    const double *p0 = m->pos + 3 * s;
    if (!o->exact || !strcmp(o->exact, "none")) return 0;
    if (!strcmp(o->exact, "plane")) {
        double t[3] = {1, 0, 1}, det, a, b, c;
        if (o->sigma_kind == 1) const_tensor(o, t);
        else if (o->sigma_kind == 2) { fprintf(stderr, "dt2-apps: --exact plane needs a constant sigma\n"); usage(); }
        det = t[0] * t[2] - t[1] * t[1];
        if (!(det > 0)) { fprintf(stderr, "dt2-apps: --exact plane needs a positive definite sigma\n"); exit(1); }
        a = t[2] / det; b = -t[1] / det; c = t[0] / det;     /* sigma^{-1} */
        for (v = 0; v < m->nv; v++) {
            double x = m->pos[3 * v] - p0[0], y = m->pos[3 * v + 1] - p0[1], z = m->pos[3 * v + 2] - p0[2];
            d[v] = sqrt(fmax(0.0, a * x * x + 2 * b * x * y + c * y * y) + (o->sigma_kind == 0 ? z * z : 0.0));
        }
        return 1;
    }
    if (!strcmp(o->exact, "sphere")) {
        double R = 0;
        for (v = 0; v < m->nv; v++) R += sqrt(m->pos[3 * v] * m->pos[3 * v] + m->pos[3 * v + 1] * m->pos[3 * v + 1] +
                                             m->pos[3 * v + 2] * m->pos[3 * v + 2]) / m->nv;
        for (v = 0; v < m->nv; v++) {
            const double *p = m->pos + 3 * v;
            double c = (p[0] * p0[0] + p[1] * p0[1] + p[2] * p0[2]) /
                       (sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) * sqrt(p0[0] * p0[0] + p0[1] * p0[1] + p0[2] * p0[2]));
            d[v] = R * acos(fmax(-1.0, fmin(1.0, c)));
        }
        return 1;
    }
    fprintf(stderr, "dt2-apps: unknown --exact '%s'\n", o->exact);
    usage();
    return 0;
}

static void errors(const dt2_mesh *m, const double *s0, const double *d, const double *ex, double *l2, double *mx)
{
    double num_ = 0, den = 0, emax = 0, dmax = 0;
    int v;
    for (v = 0; v < m->nv; v++) {
        num_ += s0[v] * (d[v] - ex[v]) * (d[v] - ex[v]);
        den += s0[v] * ex[v] * ex[v];
        emax = fmax(emax, fabs(d[v] - ex[v]));
        dmax = fmax(dmax, fabs(ex[v]));
    }
    *l2 = den > 0 ? sqrt(num_ / den) : NAN;
    *mx = dmax > 0 ? emax / dmax : NAN;
}

/* Level set {d = c} by marching triangles; least-squares conic A x^2 + B xy +
 * C y^2 = 1 about the source (in the xy plane); aspect = minor/major axis. */
static double levelset_aspect(const dt2_mesh *m, const double *d, int s, double c, int *npts)
{
    double N[9] = {0}, r[3] = {0}, x[3], l0, l1, mean, dif, rad;
    int f, k, n = 0;
    for (f = 0; f < m->nf; f++)
        for (k = 0; k < 3; k++) {
            int a = m->fv[3 * f + (k + 1) % 3], b = m->fv[3 * f + (k + 2) % 3];
            double da = d[a] - c, db = d[b] - c, t, px, py, row[3];
            int i, j;
            if (!(da * db < 0) || a > b) continue;  /* each crossing once per face side (a < b) */
            t = da / (da - db);
            px = (1 - t) * m->pos[3 * a] + t * m->pos[3 * b] - m->pos[3 * s];
            py = (1 - t) * m->pos[3 * a + 1] + t * m->pos[3 * b + 1] - m->pos[3 * s + 1];
            row[0] = px * px; row[1] = px * py; row[2] = py * py;
            for (i = 0; i < 3; i++) { r[i] += row[i]; for (j = 0; j < 3; j++) N[3 * i + j] += row[i] * row[j]; }
            n++;
        }
    *npts = n;
    if (n < 5) return NAN;
    {   /* 3x3 solve by Cramer */
        double det = N[0] * (N[4] * N[8] - N[5] * N[7]) - N[1] * (N[3] * N[8] - N[5] * N[6]) + N[2] * (N[3] * N[7] - N[4] * N[6]);
        int i;
        for (i = 0; i < 3; i++) {
            double M[9];
            memcpy(M, N, sizeof M);
            M[i] = r[0]; M[3 + i] = r[1]; M[6 + i] = r[2];
            x[i] = (M[0] * (M[4] * M[8] - M[5] * M[7]) - M[1] * (M[3] * M[8] - M[5] * M[6]) + M[2] * (M[3] * M[7] - M[4] * M[6])) / det;
        }
    }
    mean = 0.5 * (x[0] + x[2]); dif = 0.5 * (x[0] - x[2]); rad = sqrt(dif * dif + 0.25 * x[1] * x[1]);
    l0 = mean - rad; l1 = mean + rad;
    if (!(l0 > 0)) return NAN;
    return sqrt(l0 / l1);
}

static void write_contours(FILE *fp, const dt2_mesh *m, const double *d, double step, double dmax)
{
    double c;
    int f, k;
    for (c = step; c < dmax; c += step)
        for (f = 0; f < m->nf; f++) {
            double pts[2][2];
            int np = 0;
            for (k = 0; k < 3 && np < 2; k++) {
                int a = m->fv[3 * f + (k + 1) % 3], b = m->fv[3 * f + (k + 2) % 3];
                double da = d[a] - c, db = d[b] - c, t;
                if (!((da < 0 && db >= 0) || (da >= 0 && db < 0))) continue;
                t = da / (da - db);
                pts[np][0] = (1 - t) * m->pos[3 * a] + t * m->pos[3 * b];
                pts[np][1] = (1 - t) * m->pos[3 * a + 1] + t * m->pos[3 * b + 1];
                np++;
            }
            if (np == 2) fprintf(fp, "%.6e %.6e %.4g\n%.6e %.6e %.4g\n\n", pts[0][0], pts[0][1], c, pts[1][0], pts[1][1], c);
        }
    fprintf(fp, "\n\n");
}

static double *read_peer(const opts *o, int nv, double *tset, double *tsol)
{
    FILE *fp = fopen(o->peer, "r");
    char line[512];
    double *d;
    int n = 0;
    if (!fp) { fprintf(stderr, "dt2-apps: %s: cannot open peer distances\n", o->peer); exit(1); }
    d = xcalloc((size_t)nv, sizeof(double));
    *tset = *tsol = NAN;
    while (fgets(line, sizeof line, fp)) {
        char *end;
        double x;
        if (line[0] == '#') {
            sscanf(line, "# t_setup %lf", tset);
            sscanf(line, "# t_solve %lf", tsol);
            continue;
        }
        x = strtod(line, &end);
        if (end == line) continue;
        if (n >= nv) { fprintf(stderr, "dt2-apps: %s: more than %d distances\n", o->peer, nv); exit(1); }
        d[n++] = x;
    }
    fclose(fp);
    if (n != nv) { fprintf(stderr, "dt2-apps: %s: %d distances for %d vertices\n", o->peer, n, nv); exit(1); }
    return d;
}

static void write_vtk(const opts *o, const dt2_mesh *m, double **fields, const char **names, int nfld)
{
    FILE *fp = fopen(o->vtk, "w");
    int v, f, k;
    if (!fp) { fprintf(stderr, "dt2-apps: %s: cannot open for writing\n", o->vtk); exit(1); }
    fprintf(fp, "# vtk DataFile Version 3.0\ndt2-apps heat %s\nASCII\nDATASET POLYDATA\nPOINTS %d double\n", base(o->mesh), m->nv);
    for (v = 0; v < m->nv; v++) fprintf(fp, "%.9g %.9g %.9g\n", m->pos[3 * v], m->pos[3 * v + 1], m->pos[3 * v + 2]);
    fprintf(fp, "POLYGONS %d %d\n", m->nf, 4 * m->nf);
    for (f = 0; f < m->nf; f++) fprintf(fp, "3 %d %d %d\n", m->fv[3 * f], m->fv[3 * f + 1], m->fv[3 * f + 2]);
    fprintf(fp, "POINT_DATA %d\n", m->nv);
    for (k = 0; k < nfld; k++) {
        if (!fields[k]) continue;
        fprintf(fp, "SCALARS %s double 1\nLOOKUP_TABLE default\n", names[k]);
        for (v = 0; v < m->nv; v++) fprintf(fp, "%.9g\n", fields[k][v]);
    }
    if (fclose(fp) != 0) { fprintf(stderr, "dt2-apps: %s: write failed\n", o->vtk); exit(1); }
}

static int cmd_heat(const opts *o)
{
    dt2_mesh *m = load(o);
    dt2_mesh_stats ms;
    double *S = NULL, *ex, *s0, *dvar[3] = {NULL, NULL, NULL}, *peer = NULL, tps = NAN, tpl = NAN;
    double lev = 0, aspect_ex = NAN;
    dt2_sym_field fld;
    int variants[2], nvar = 0, k, src, bc, have_ex, v;
    char lab[64];
    static const char *vname[2] = {"paper", "metric"};
    if (!o->variant || !strcmp(o->variant, "both")) { variants[nvar++] = DT2_HEAT_PAPER; variants[nvar++] = DT2_HEAT_METRIC; }
    else if ((variants[0] = dt2_heat_variant_from_name(o->variant)) >= 0) nvar = 1;
    else { fprintf(stderr, "dt2-apps: unknown --variant '%s'\n", o->variant); usage(); }
    bc = dt2_heat_bc_from_name(o->bc ? o->bc : "robin");
    if (bc < 0) { fprintf(stderr, "dt2-apps: unknown --bc '%s'\n", o->bc); usage(); }
    dt2_mesh_get_stats(m, &ms);
    fld = make_field(o, m, &S);
    sigma_label(o, lab, sizeof lab);
    if (o->source >= 0) {
        if (o->source >= m->nv) { fprintf(stderr, "dt2-apps: %s: --source %d out of range [0,%d)\n", o->mesh, o->source, m->nv); exit(1); }
        src = o->source;
    } else {
        double c[3] = {0, 0, 0};
        src = nearest_vertex(m, o->have_xyz ? o->xyz : c);
    }
    ex = xcalloc((size_t)m->nv, sizeof(double));
    s0 = xcalloc((size_t)m->nv, sizeof(double));
    dt2_star0(m, s0);
    have_ex = exact_distance(o, m, src, ex);
    if (have_ex && o->sigma_kind == 1 && !strcmp(o->exact, "plane")) {
        double t[3], l0, l1, mean, dif, rad;
        const_tensor(o, t);
        mean = 0.5 * (t[0] + t[2]); dif = 0.5 * (t[0] - t[2]); rad = sqrt(dif * dif + t[1] * t[1]);
        l0 = mean - rad; l1 = mean + rad;
        aspect_ex = sqrt(l0 / l1);
    } else if (have_ex && o->sigma_kind == 0 && !strcmp(o->exact, "plane")) aspect_ex = 1.0;
    if (o->have_level) lev = o->level;
    else if (have_ex) {                     /* 0.6 x the exact distance to the nearest boundary vertex */
        double bmin = INFINITY;
        for (v = 0; v < m->nv; v++) if (m->vbnd[v]) bmin = fmin(bmin, ex[v]);
        lev = isfinite(bmin) ? 0.6 * bmin : 0.0;
    }
    if (o->peer) peer = read_peer(o, m->nv, &tps, &tpl);
    if (o->header)
        printf("mesh\tnv\th\tsigma\tvariant\tbc\ttscale\teps\tsource\trel_l2\trel_max\taspect_fit\taspect_exact\tlevel\tnpts\tdpeer\tzneg\tt_setup\tt_solve\n");
    for (k = 0; k < nvar; k++) {
        dt2_heat *h = NULL;
        dt2_heat_opts ho;
        const dt2_heat_stats *st;
        double l2 = NAN, mx = NAN, asp = NAN, dp = NAN, tsolve;
        int npts = 0, j;
        dt2_heat_opts_default(&ho);
        ho.step2 = variants[k]; ho.bc = bc; ho.tscale = o->tscale;
        if (dt2_heat_new(m, &fld, NULL, &ho, &h) < 0) fail(o, "heat method");
        dvar[variants[k]] = xcalloc((size_t)m->nv, sizeof(double));
        /* timing over nsrc sources (factorization reused); the reported field is the first */
        for (j = o->nsrc - 1; j >= 0; j--) {
            int sj = (int)(((long long)src + (long long)j * 7919) % m->nv);
            if (dt2_heat_distance(h, 1, &sj, dvar[variants[k]]) < 0) fail(o, "heat distance");
        }
        st = dt2_heat_get_stats(h);
        tsolve = st->t_solve / st->nsolve;
        if (have_ex) {
            errors(m, s0, dvar[variants[k]], ex, &l2, &mx);
            if (lev > 0 && !strcmp(o->exact, "plane")) asp = levelset_aspect(m, dvar[variants[k]], src, lev, &npts);
        }
        if (peer) {
            double dmax = 0, emax = 0;
            for (v = 0; v < m->nv; v++) { emax = fmax(emax, fabs(dvar[variants[k]][v] - peer[v])); dmax = fmax(dmax, fabs(peer[v])); }
            dp = dmax > 0 ? emax / dmax : NAN;
        }
        printf("%s\t%d\t%.6e\t%s\t%s\t%s\t%.6e\t%.6e\t%d\t%.6e\t%.6e\t%.6e\t%.6e\t%.6e\t%d\t%.6e\t%.6e\t%.6e\t%.6e\n",
               base(o->mesh), m->nv, ms.hmean, lab, vname[variants[k]], o->bc ? o->bc : "robin", o->tscale,
               st->eps, src, l2, mx, asp, aspect_ex, lev, npts, dp, (double)st->nzneg / m->nv, st->t_setup, tsolve);
        dt2_heat_free(&h);
    }
    if (peer) {
        double l2 = NAN, mx = NAN, asp = NAN;
        int npts = 0;
        if (have_ex) {
            errors(m, s0, peer, ex, &l2, &mx);
            if (lev > 0 && !strcmp(o->exact, "plane")) asp = levelset_aspect(m, peer, src, lev, &npts);
        }
        printf("%s\t%d\t%.6e\t%s\t%s\t%s\t%.6e\t%.6e\t%d\t%.6e\t%.6e\t%.6e\t%.6e\t%.6e\t%d\t%.6e\t%.6e\t%.6e\t%.6e\n",
               base(o->mesh), m->nv, ms.hmean, lab, "cgal", "neumann", 1.0, ms.hmean * ms.hmean, src, l2, mx, asp,
               aspect_ex, lev, npts, 0.0, NAN, tps, tpl);
    }
    if (o->dist_out) {
        FILE *fp = fopen(o->dist_out, "w");
        if (!fp) { fprintf(stderr, "dt2-apps: %s: cannot open for writing\n", o->dist_out); exit(1); }
        fprintf(fp, "# x\ty\tz\td_paper\td_metric\td_exact\n");
        for (v = 0; v < m->nv; v++)
            fprintf(fp, "%.6e\t%.6e\t%.6e\t%.6e\t%.6e\t%.6e\n", m->pos[3 * v], m->pos[3 * v + 1], m->pos[3 * v + 2],
                    dvar[0] ? dvar[0][v] : NAN, dvar[1] ? dvar[1][v] : NAN, have_ex ? ex[v] : NAN);
        fclose(fp);
    }
    if (o->contour_out) {
        FILE *fp = fopen(o->contour_out, "w");
        double dmax = 0, step = o->cstep;
        if (!fp) { fprintf(stderr, "dt2-apps: %s: cannot open for writing\n", o->contour_out); exit(1); }
        for (v = 0; v < m->nv; v++) dmax = fmax(dmax, have_ex ? ex[v] : (dvar[0] ? dvar[0][v] : dvar[1][v]));
        if (!(step > 0)) step = dmax / 12;
        fprintf(fp, "# iso-distance segments; index 0 exact, 1 paper, 2 metric (empty if not run)\n");
        if (have_ex) write_contours(fp, m, ex, step, dmax); else fprintf(fp, "\n\n");
        for (k = 0; k < 2; k++) if (dvar[k]) write_contours(fp, m, dvar[k], step, dmax); else fprintf(fp, "\n\n");
        fclose(fp);
    }
    if (o->vtk) {
        double *fl[4] = {dvar[0], dvar[1], have_ex ? ex : NULL, peer};
        const char *nm[4] = {"distance_paper", "distance_metric", "distance_exact", "distance_peer"};
        write_vtk(o, m, fl, nm, 4);
    }
    free(S); free(ex); free(s0); free(dvar[0]); free(dvar[1]); free(peer);
    dt2_mesh_free(&m);
    return 0;
}

/* ---------------------------------------------------------------------- */
/* Poisson and ellipticity                                                 */
/* ---------------------------------------------------------------------- */

/* w = wscale * 0.3 exp(x) cos(y) (harmonic).  sigma = I + Kbar(dw) with the
 * paper's star-conjugate Kbar(dw) = J Hess(w) J = -cof(Hess w) (the tensor
 * core's dt2_hsigma_Kbar): divergence-free, PD on the unit disk for
 * wscale < 1/(0.3 e) = 1.23. */
static double w_fun(double s, double x, double y) { return s * 0.3 * exp(x) * cos(y); }
static void w_hess(double s, double x, double y, double Hs[3])
{
    double e = s * 0.3 * exp(x);
    Hs[0] = e * cos(y);        /* w_xx */
    Hs[1] = -e * sin(y);       /* w_xy */
    Hs[2] = -e * cos(y);       /* w_yy */
}
/* sigma = I - cof(Hess w) = [[1 - w_yy, w_xy], [w_xy, 1 - w_xx]] */
static void sigma_kbar(double s, double x, double y, double t[3])
{
    double Hs[3];
    w_hess(s, x, y, Hs);
    t[0] = 1 - Hs[2]; t[1] = Hs[1]; t[2] = 1 - Hs[0];
}
/* u = exp(x) sin(2y) + x y^2 */
static double u_fun(double x, double y) { return exp(x) * sin(2 * y) + x * y * y; }
static void u_hess(double x, double y, double Hs[3])
{
    double e = exp(x);
    Hs[0] = e * sin(2 * y);
    Hs[1] = 2 * e * cos(2 * y) + 2 * y;
    Hs[2] = -4 * e * sin(2 * y) + 2 * x;
}

static int case_id(const opts *o)
{
    const char *c = o->pcase ? o->pcase : "const";
    if (!strcmp(c, "const")) return 0;
    if (!strcmp(c, "kbar")) return 1;
    if (!strcmp(c, "face")) return 2;
    fprintf(stderr, "dt2-apps: unknown --case '%s'\n", c);
    usage();
    return -1;
}

/* H^sigma of a case; S (face field, may stay NULL) owned by the caller. */
static void case_weights(const opts *o, const dt2_mesh *m, int cs, double *H, double **S, dt2_sym_field *fld)
{
    int f, e;
    fld->kind = DT2_TENSOR_FACE3; fld->S = NULL; *S = NULL;
    if (cs == 0 || cs == 2) {
        *S = xcalloc((size_t)9 * m->nf, sizeof(double));
        for (f = 0; f < m->nf; f++) {
            double t[3], *A = *S + 9 * f;
            if (cs == 0) {
                if (o->have_sigma) const_tensor(o, t); else { t[0] = 1.0; t[1] = 0.3; t[2] = 0.4; }
            } else {
                const int *q = m->fv + 3 * f;
                double x = (m->pos[3 * q[0]] + m->pos[3 * q[1]] + m->pos[3 * q[2]]) / 3;
                double y = (m->pos[3 * q[0] + 1] + m->pos[3 * q[1] + 1] + m->pos[3 * q[2] + 1]) / 3;
                sigma_kbar(o->wscale, x, y, t);
            }
            A[0] = t[0]; A[1] = A[3] = t[1]; A[4] = t[2]; A[8] = 1.0;
        }
        fld->S = *S;
        if (dt2_aniso_weights(m, fld, H) < 0) fail(o, "H^sigma");
    } else {
        double *w = xcalloc((size_t)m->nv, sizeof(double)), *dw = xcalloc((size_t)m->ne, sizeof(double));
        double *H1 = xcalloc((size_t)m->ne, sizeof(double));
        dt2_csr *D0 = dt2_d0(m);
        int v;
        if (!D0) fail(o, "d0");
        for (v = 0; v < m->nv; v++) w[v] = w_fun(o->wscale, m->pos[3 * v], m->pos[3 * v + 1]);
        dt2_csr_spmv(D0, w, dw);
        if (dt2_hsigma_Kbar(m, dw, H) < 0) fail(o, "H^Kbar");      /* the tensor core's App. C */
        if (dt2_hsigma_id(m, H1) < 0) fail(o, "H^Id");
        for (e = 0; e < m->ne; e++) H[e] += H1[e];
        dt2_csr_free(&D0);
        free(w); free(dw); free(H1);
    }
}

static int cmd_poisson(const opts *o)
{
    static const char *cname[3] = {"const", "kbar", "face"};
    dt2_mesh *m = load(o);
    dt2_mesh_stats ms;
    dt2_sym_field fld;
    double *H, *S = NULL, *f, *g, *u, *s0, *z, *Lz, l2 = 0, nrm = 0, mx = 0, lp = 0, hmax = 0;
    int cs = case_id(o), v, e, st;
    dt2_csr *L;
    dt2_mesh_get_stats(m, &ms);
    H = xcalloc((size_t)m->ne, sizeof(double));
    f = xcalloc((size_t)m->nv, sizeof(double)); g = xcalloc((size_t)m->nv, sizeof(double));
    u = xcalloc((size_t)m->nv, sizeof(double)); s0 = xcalloc((size_t)m->nv, sizeof(double));
    z = xcalloc((size_t)m->nv, sizeof(double)); Lz = xcalloc((size_t)m->nv, sizeof(double));
    case_weights(o, m, cs, H, &S, &fld);
    for (v = 0; v < m->nv; v++) {
        double x = m->pos[3 * v], y = m->pos[3 * v + 1], t[3], Hu[3];
        if (cs == 0) { if (o->have_sigma) const_tensor(o, t); else { t[0] = 1.0; t[1] = 0.3; t[2] = 0.4; } }
        else sigma_kbar(o->wscale, x, y, t);
        u_hess(x, y, Hu);
        f[v] = -(t[0] * Hu[0] + 2 * t[1] * Hu[1] + t[2] * Hu[2]);   /* div sigma = 0 in every case */
        g[v] = u_fun(x, y);
        z[v] = 0.3 + 1.7 * x - 0.9 * y;
    }
    st = (cs == 1) ? dt2_aniso_poisson(m, H, f, g, u) : dt2_aniso_poisson_field(m, &fld, f, g, u);
    if (st < 0) fail(o, "Poisson solve");
    dt2_star0(m, s0);
    for (v = 0; v < m->nv; v++) {
        double d = u[v] - g[v];
        l2 += s0[v] * d * d; nrm += s0[v] * g[v] * g[v]; mx = fmax(mx, fabs(d));
    }
    /* linear precision residual: max |Delta^sigma z| / max |H| at interior vertices */
    L = dt2_aniso_laplacian(m, H);
    if (!L) fail(o, "Laplacian");
    dt2_csr_spmv(L, z, Lz);
    for (e = 0; e < m->ne; e++) hmax = fmax(hmax, fabs(H[e]));
    for (v = 0; v < m->nv; v++) if (!m->vbnd[v]) lp = fmax(lp, fabs(Lz[v]));
    if (o->header) printf("mesh\tnv\th\tcase\twscale\tl2\trel_l2\tmax\tlinprec\n");
    printf("%s\t%d\t%.6e\t%s\t%.6e\t%.6e\t%.6e\t%.6e\t%.6e\n", base(o->mesh), m->nv, ms.hmean, cname[cs],
           cs == 0 ? 0.0 : o->wscale, sqrt(l2), sqrt(l2 / nrm), mx, lp / hmax);
    dt2_csr_free(&L);
    free(H); free(S); free(f); free(g); free(u); free(s0); free(z); free(Lz);
    dt2_mesh_free(&m);
    return 0;
}

static int cmd_ellipticity(const opts *o)
{
    dt2_mesh *m = load(o);
    dt2_sym_field fld;
    dt2_ellip_report r;
    double *H = xcalloc((size_t)m->ne, sizeof(double)), *S = NULL;
    char lab[64];
    if (o->pcase) {
        int cs = case_id(o);
        case_weights(o, m, cs, H, &S, &fld);
        if (cs == 0) sigma_label(o, lab, sizeof lab);
        else snprintf(lab, sizeof lab, "%s_w%.3g", cs == 1 ? "kbar" : "face", o->wscale);
        if (cs == 1) fld.S = NULL;
    } else {
        fld = make_field(o, m, &S);
        sigma_label(o, lab, sizeof lab);
        if (dt2_aniso_weights(m, &fld, H) < 0) fail(o, "H^sigma");
    }
    if (dt2_aniso_ellipticity(m, H, fld.S ? &fld : NULL, &r) < 0) fail(o, "ellipticity");
    dt2_error_set_quiet(1);                 /* the report un-silences the funnel */
    if (o->header)
        printf("mesh\tnv\tne\tsigma\tnneg\tfrac_neg\thmin\thmax\tndd_fail\tdd_margin\tsufficient\ttensor_nbad\ttensor_lmin_rel\tchol_pd\n");
    printf("%s\t%d\t%d\t%s\t%d\t%.6e\t%.6e\t%.6e\t%d\t%.6e\t%d\t%d\t%.6e\t%d\n", base(o->mesh), m->nv, m->ne, lab,
           r.nneg, (double)r.nneg / r.ne, r.hmin, r.hmax, r.ndd_fail, r.dd_margin, r.sufficient,
           r.tensor_given ? r.tensor_nbad : -1, r.tensor_given ? r.tensor_lmin_rel : NAN, r.chol_pd);
    free(H); free(S);
    dt2_mesh_free(&m);
    return 0;
}

/* ---------------------------------------------------------------------- */
/* Lie bracket (Sec. 6.2, Fig. 5)                                          */
/* ---------------------------------------------------------------------- */

typedef struct { double R, r, zamp; } torus_t;

static void torus_uv(const torus_t *T, const double *p, double *u, double *v)
{
    *u = atan2(p[1], p[0]);
    *v = atan2(p[2], hypot(p[0], p[1]) - T->R);
}

/* 1-form A du + B dv: which = 0 alpha = flat(d_u) = (R + r cos v)^2 du;
 * 1 z beta = z r^2 dv with z = 1 + zamp sin u; 2 exact gamma = -zamp cos(u) r^2 dv. */
static void form_ab(const torus_t *T, int which, double u, double v, double *A, double *B)
{
    double rho = T->R + T->r * cos(v);
    *A = 0; *B = 0;
    if (which == 0) *A = rho * rho;
    else if (which == 1) *B = (1 + T->zamp * sin(u)) * T->r * T->r;
    else *B = -T->zamp * cos(u) * T->r * T->r;
}

/* Edge integrals along the straight (u,v) segment (unwrapped), 5-point Gauss. */
static void deram(const torus_t *T, const dt2_mesh *m, int which, double *w)
{
    static const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
    static const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665, 0.2369268850561891};
    int e, q;
    for (e = 0; e < m->ne; e++) {
        double u0, v0, u1, v1, du, dv, s = 0;
        torus_uv(T, m->pos + 3 * m->ev[2 * e], &u0, &v0);
        torus_uv(T, m->pos + 3 * m->ev[2 * e + 1], &u1, &v1);
        du = remainder(u1 - u0, 2 * PI); dv = remainder(v1 - v0, 2 * PI);
        for (q = 0; q < 5; q++) {
            double t = 0.5 * (gx[q] + 1), A, B;
            form_ab(T, which, u0 + t * du, v0 + t * dv, &A, &B);
            s += 0.5 * gw[q] * (A * du + B * dv);
        }
        w[e] = s;
    }
}

/* Ambient vector of A du + B dv (sharp) at (u,v). */
static void form_vec(const torus_t *T, int which, double u, double v, double out[3])
{
    double A, B, rho = T->R + T->r * cos(v), pu[3], pv[3];
    int k;
    form_ab(T, which, u, v, &A, &B);
    pu[0] = -rho * sin(u); pu[1] = rho * cos(u); pu[2] = 0;
    pv[0] = -T->r * sin(v) * cos(u); pv[1] = -T->r * sin(v) * sin(u); pv[2] = T->r * cos(v);
    for (k = 0; k < 3; k++) out[k] = A / (rho * rho) * pu[k] + B / (T->r * T->r) * pv[k];
}

static double mnorm2(const dt2_csr *M, const double *x, double *w)
{
    double s = 0;
    int i;
    dt2_csr_spmv(M, x, w);
    for (i = 0; i < M->nrow; i++) s += x[i] * w[i];
    return s;
}

/* At the centroid of face f: the Whitney vector gh of g, the exact bracket ge
 * (ambient), beta projected onto the face plane bt, and the face normal nrm. */
static void bracket_face(const dt2_mesh *m, const torus_t *T, const double *g, int f,
                         double gh[3], double ge[3], double bt[3], double nrm[3])
{
    static const double bc3[3] = {1.0 / 3, 1.0 / 3, 1.0 / 3};
    double x[3] = {0, 0, 0}, u, v, gg[9], s;
    int k;
    for (k = 0; k < 3; k++) {
        const double *p = m->pos + 3 * m->fv[3 * f + k];
        x[0] += p[0] / 3; x[1] += p[1] / 3; x[2] += p[2] / 3;
    }
    torus_uv(T, x, &u, &v);
    dt2_whitney_eval(m, g, f, bc3, gh);
    form_vec(T, 2, u, v, ge);
    form_vec(T, 1, u, v, bt);
    dt2_face_gradients(m, f, gg, nrm);
    s = bt[0] * nrm[0] + bt[1] * nrm[1] + bt[2] * nrm[2];
    for (k = 0; k < 3; k++) bt[k] -= s * nrm[k];
}

static int cmd_bracket(const opts *o)
{
    torus_t T;
    dt2_mesh *m;
    dt2_mesh_stats ms;
    dt2_cov *c = NULL;
    const dt2_csr *M;
    double *a, *b, *g, *g2, *gs, *gex, *d, *w, l2m, l2v = 0, l2vd = 0, angm = 0, angw = 0, angmax = 0, anti, self;
    int variant, e, f, k, sgn_ok = 0, sgn_n = 0;
    T.R = o->R; T.r = o->r; T.zamp = o->zamp;
    variant = dt2_variant_from_name(o->variant ? o->variant : "full");
    if (variant != DT2_VARIANT_FULL && variant != DT2_VARIANT_MEAN) { fprintf(stderr, "dt2-apps: bracket --variant full|mean\n"); usage(); }
    m = load(o);
    dt2_mesh_get_stats(m, &ms);
    a = xcalloc((size_t)m->ne, sizeof(double)); b = xcalloc((size_t)m->ne, sizeof(double));
    g = xcalloc((size_t)m->ne, sizeof(double)); g2 = xcalloc((size_t)m->ne, sizeof(double));
    gs = xcalloc((size_t)m->ne, sizeof(double)); gex = xcalloc((size_t)m->ne, sizeof(double));
    d = xcalloc((size_t)m->ne, sizeof(double)); w = xcalloc((size_t)m->ne, sizeof(double));
    deram(&T, m, 0, a); deram(&T, m, 1, b); deram(&T, m, 2, gex);
    if (dt2_cov_new(m, &c) < 0) fail(o, "covariant derivative");
    if (dt2_lie_bracket(c, a, b, variant, g) < 0 || dt2_lie_bracket(c, b, a, variant, g2) < 0 ||
        dt2_lie_bracket(c, a, a, variant, gs) < 0) fail(o, "Lie bracket");
    M = dt2_cov_mass(c);
    for (e = 0; e < m->ne; e++) d[e] = g[e] - gex[e];
    l2m = sqrt(mnorm2(M, d, w) / mnorm2(M, gex, w));
    for (e = 0; e < m->ne; e++) d[e] = g[e] + g2[e];
    anti = sqrt(mnorm2(M, d, w) / mnorm2(M, g, w));
    self = sqrt(mnorm2(M, gs, w) / mnorm2(M, a, w));
    /* face centroids: Whitney vector vs the exact field; angle to beta */
    {
        double vmax = 0;
        for (f = 0; f < m->nf; f++) {
            double gh[3], ge[3], bt[3], nrm[3], s;
            bracket_face(m, &T, g, f, gh, ge, bt, nrm);
            s = ge[0] * nrm[0] + ge[1] * nrm[1] + ge[2] * nrm[2];          /* tangential part */
            for (k = 0; k < 3; k++) ge[k] -= s * nrm[k];
            for (k = 0; k < 3; k++) { l2v += m->area[f] * (gh[k] - ge[k]) * (gh[k] - ge[k]); l2vd += m->area[f] * ge[k] * ge[k]; }
            vmax = fmax(vmax, sqrt(ge[0] * ge[0] + ge[1] * ge[1] + ge[2] * ge[2]));
        }
        for (f = 0; f < m->nf; f++) {
            double gh[3], ge[3], bt[3], nrm[3], ang, nge, ngh, nb, cb;
            bracket_face(m, &T, g, f, gh, ge, bt, nrm);
            nge = sqrt(ge[0] * ge[0] + ge[1] * ge[1] + ge[2] * ge[2]);
            ngh = sqrt(gh[0] * gh[0] + gh[1] * gh[1] + gh[2] * gh[2]);
            nb = sqrt(bt[0] * bt[0] + bt[1] * bt[1] + bt[2] * bt[2]);
            if (nge < 0.2 * vmax || !(ngh > 0) || !(nb > 0)) continue;   /* away from cos u = 0 */
            cb = (gh[0] * bt[0] + gh[1] * bt[1] + gh[2] * bt[2]) / (ngh * nb);
            ang = acos(fmin(1.0, fabs(cb))) * 180 / PI;                    /* angle between lines */
            angm += m->area[f] * nge * ang; angw += m->area[f] * nge;
            angmax = fmax(angmax, ang);
            sgn_n++;
            if (cb * (ge[0] * bt[0] + ge[1] * bt[1] + ge[2] * bt[2]) > 0) sgn_ok++;
            (void)ngh;
        }
    }
    if (o->header) printf("mesh\tnv\th\tvariant\tzamp\trel_err_M\trel_err_vec\tangle_mean_deg\tangle_max_deg\tsign_ok\tantisym\tself\n");
    printf("%s\t%d\t%.6e\t%s\t%.6e\t%.6e\t%.6e\t%.6e\t%.6e\t%.6e\t%.6e\t%.6e\n", base(o->mesh), m->nv, ms.hmean,
           dt2_variant_name(variant), T.zamp, l2m, sqrt(l2v / l2vd), angw > 0 ? angm / angw : NAN, angmax,
           sgn_n ? (double)sgn_ok / sgn_n : NAN, anti, self);
    dt2_cov_free(&c);
    free(a); free(b); free(g); free(g2); free(gs); free(gex); free(d); free(w);
    dt2_mesh_free(&m);
    return 0;
}

int main(int argc, char **argv)
{
    opts o;
    parse(argc, argv, &o);
    dt2_error_set_quiet(1);                 /* failures are printed once, by fail() */
    if (!strcmp(o.cmd, "heat")) return cmd_heat(&o);
    if (!strcmp(o.cmd, "poisson")) return cmd_poisson(&o);
    if (!strcmp(o.cmd, "ellipticity")) return cmd_ellipticity(&o);
    if (!strcmp(o.cmd, "bracket")) return cmd_bracket(&o);
    fprintf(stderr, "dt2-apps: unknown command '%s'\n", o.cmd);
    usage();
    return 2;
}
