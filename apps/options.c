/* options.c: dt2-apps command line (--mesh, sigma, variants) and the helpers every command shares. */
#include "dt2apps.h"
/* Print the usage to stderr and exit 2 (bad arguments), or to stdout and exit 0 (--help). */
static void da_usage_exit(int code)
{
    fprintf(code ? stderr : stdout,
        "usage: dt2-apps heat        --mesh F.off [sigma] [--variant paper|metric|both] [--bc robin|neumann|dirichlet]\n"
        "                            [--tscale T] [--source V | --source-xyz X,Y,Z] [--exact none|plane|sphere]\n"
        "                            [--level C] [--nsrc N] [--peer FILE] [--dist-out FILE] [--contour-out FILE]\n"
        "                            [--contour-step S] [--vtk FILE] [--no-header]\n"
        "       dt2-apps poisson     --mesh F.off --case const|kbar|face [--tensor A,B,C] [--wscale S] [--no-header]\n"
        "       dt2-apps ellipticity --mesh F.off [sigma] [--case const|kbar|face] [--wscale S] [--no-header]\n"
        "       dt2-apps bracket     --mesh TORUS.off [--R 1] [--r 0.4] [--zamp 0.5] [--variant full|mean] [--vtk FILE] [--no-header]\n"
        "  sigma: --iso | --ratio R [--angle DEG] (sigma = Rot diag(1,R) Rot^t) | --tensor SXX,SXY,SYY |\n"
        "         --curvature K (sigma_e = (I + K Lambda_e^2)^-1, Fig. 6)\n");
    exit(code);
}
void da_usage(void) { da_usage_exit(2); }

/* ---------------------------------------------------------------------- */
/* options                                                                 */
/* ---------------------------------------------------------------------- */


static double num(const char *s)
{
    char *end;
    double x;
    if (!s) da_usage();
    x = strtod(s, &end);
    if (end == s || *end || !isfinite(x)) { fprintf(stderr, "dt2-apps: bad number '%s'\n", s); da_usage(); }
    return x;
}

static void num3(const char *s, double v[3])
{
    char buf[256], *a, *b;
    if (!s || strlen(s) >= sizeof buf) da_usage();
    strcpy(buf, s);
    a = strchr(buf, ',');
    if (!a) da_usage();
    *a++ = '\0';
    b = strchr(a, ',');
    if (!b) da_usage();
    *b++ = '\0';
    v[0] = num(buf); v[1] = num(a); v[2] = num(b);
}

void da_parse(int argc, char **argv, opts *o)
{
    int i;
    memset(o, 0, sizeof *o);
    o->header = 1; o->source = -1; o->nsrc = 1; o->tscale = 1.0; o->ratio = 1.0; o->wscale = 1.0;
    o->R = 1.0; o->r = 0.4; o->zamp = 0.5; o->cstep = 0.0;
    if (argc < 2) da_usage();
    o->cmd = argv[1];
    if (!strcmp(o->cmd, "-h") || !strcmp(o->cmd, "--help")) da_usage_exit(0);
    if (strcmp(o->cmd, "heat") && strcmp(o->cmd, "poisson") && strcmp(o->cmd, "ellipticity") &&
        strcmp(o->cmd, "bracket")) {
        fprintf(stderr, "dt2-apps: unknown command '%s' (heat, poisson, ellipticity, bracket)\n", o->cmd);
        da_usage();
    }
    for (i = 2; i < argc; i++) {
        const char *k = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
#define ARG (v ? (i++, v) : (da_usage(), (const char *)NULL))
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
        else { fprintf(stderr, "dt2-apps: unknown option '%s'\n", k); da_usage(); }
#undef ARG
    }
    if (!o->mesh) { fprintf(stderr, "dt2-apps: --mesh is required\n"); da_usage(); }
    if (o->sigma_kind == 1 && o->have_sigma == 1 && o->tensor[0] < 0 && !(o->ratio > 0)) da_usage();
    if (o->nsrc < 1 || !(o->tscale > 0)) da_usage();
}

const char *da_base(const char *p)
{
    const char *s = strrchr(p, '/');
    return s ? s + 1 : p;
}

dt2_mesh *da_load(const opts *o)
{
    dt2_mesh *m = NULL;
    int st;
    st = dt2_mesh_read(o->mesh, &m);
    if (st < 0) { dt2_error_print(stderr, "dt2-apps"); exit(1); }
    return m;
}

/* One line naming the file, exit 1 (a refused tensor is bad input too). */
void da_fail(const opts *o, const char *what)
{
    dt2_error_context(dt2_last_status(), "%s: %s", o->mesh, what);
    dt2_error_print(stderr, "dt2-apps");
    exit(1);
}

void *da_xcalloc(size_t n, size_t s)
{
    void *p = calloc(n ? n : 1, s);
    if (!p) { fprintf(stderr, "dt2-apps: out of memory\n"); exit(1); }
    return p;
}

/* The constant tensor of the options: Rot(angle) diag(1, ratio) Rot^t or --tensor. */
void da_const_tensor(const opts *o, double s[3])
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
dt2_sym_field da_make_field(const opts *o, const dt2_mesh *m, double **S)
{
    dt2_sym_field fld = {DT2_TENSOR_FACE3, NULL};
    *S = NULL;
    if (o->sigma_kind == 1) {
        double s[3];
        int f;
        da_const_tensor(o, s);
        *S = da_xcalloc((size_t)9 * m->nf, sizeof(double));
        for (f = 0; f < m->nf; f++) {
            double *A = *S + 9 * f;
            A[0] = s[0]; A[1] = A[3] = s[1]; A[4] = s[2]; A[8] = 1.0;
        }
        fld.S = *S;
    } else if (o->sigma_kind == 2) {
        *S = da_xcalloc((size_t)9 * m->ne, sizeof(double));
        if (dt2_aniso_curvature_metric(m, o->curvature, *S) < 0) da_fail(o, "curvature metric");
        fld.kind = DT2_TENSOR_EDGE3;
        fld.S = *S;
    }
    return fld;
}

void da_sigma_label(const opts *o, char *buf, size_t n)
{
    if (o->sigma_kind == 0) snprintf(buf, n, "iso");
    else if (o->sigma_kind == 2) snprintf(buf, n, "curv%.3g", o->curvature);
    else if (o->have_sigma == 2) snprintf(buf, n, "T%.3g,%.3g,%.3g", o->tensor[0], o->tensor[1], o->tensor[2]);
    else snprintf(buf, n, "ratio%.3g@%.3g", o->ratio, o->angle);
}
