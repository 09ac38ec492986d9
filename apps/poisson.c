/* poisson.c: dt2-apps poisson and ellipticity: -div(sigma grad u) = f with Dirichlet data; H^sigma sign checks. */
#include "dt2apps.h"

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
    da_usage();
    return -1;
}

/* H^sigma of a case; S (face field, may stay NULL) owned by the caller. */
static void case_weights(const opts *o, const dt2_mesh *m, int cs, double *H, double **S, dt2_sym_field *fld)
{
    int f, e;
    fld->kind = DT2_TENSOR_FACE3; fld->S = NULL; *S = NULL;
    if (cs == 0 || cs == 2) {
        *S = da_xcalloc((size_t)9 * m->nf, sizeof(double));
        for (f = 0; f < m->nf; f++) {
            double t[3], *A = *S + 9 * f;
            if (cs == 0) {
                if (o->have_sigma) da_const_tensor(o, t); else { t[0] = 1.0; t[1] = 0.3; t[2] = 0.4; }
            } else {
                const int *q = m->fv + 3 * f;
                double x = (m->pos[3 * q[0]] + m->pos[3 * q[1]] + m->pos[3 * q[2]]) / 3;
                double y = (m->pos[3 * q[0] + 1] + m->pos[3 * q[1] + 1] + m->pos[3 * q[2] + 1]) / 3;
                sigma_kbar(o->wscale, x, y, t);
            }
            A[0] = t[0]; A[1] = A[3] = t[1]; A[4] = t[2]; A[8] = 1.0;
        }
        fld->S = *S;
        if (dt2_aniso_weights(m, fld, H) < 0) da_fail(o, "H^sigma");
    } else {
        double *w = da_xcalloc((size_t)m->nv, sizeof(double)), *dw = da_xcalloc((size_t)m->ne, sizeof(double));
        double *H1 = da_xcalloc((size_t)m->ne, sizeof(double));
        dt2_csr *D0 = dt2_d0(m);
        int v;
        if (!D0) da_fail(o, "d0");
        for (v = 0; v < m->nv; v++) w[v] = w_fun(o->wscale, m->pos[3 * v], m->pos[3 * v + 1]);
        dt2_csr_spmv(D0, w, dw);
        if (dt2_hsigma_Kbar(m, dw, H) < 0) da_fail(o, "H^Kbar");      /* the tensor core's App. C */
        if (dt2_hsigma_id(m, H1) < 0) da_fail(o, "H^Id");
        for (e = 0; e < m->ne; e++) H[e] += H1[e];
        dt2_csr_free(&D0);
        free(w); free(dw); free(H1);
    }
}

int da_cmd_poisson(const opts *o)
{
    static const char *cname[3] = {"const", "kbar", "face"};
    dt2_mesh *m = da_load(o);
    dt2_mesh_stats ms;
    dt2_sym_field fld;
    double *H, *S = NULL, *f, *g, *u, *s0, *z, *Lz, l2 = 0, nrm = 0, mx = 0, lp = 0, hmax = 0;
    int cs = case_id(o), v, e, st, nin = 0;
    dt2_csr *L;
    for (v = 0; v < m->nv; v++) nin += !m->vbnd[v];
    if (!nin) {
        fprintf(stderr, "dt2-apps: %s: poisson: no interior vertex (every vertex carries Dirichlet data), "
                "nothing to solve\n", o->mesh);
        exit(1);
    }
    dt2_mesh_get_stats(m, &ms);
    H = da_xcalloc((size_t)m->ne, sizeof(double));
    f = da_xcalloc((size_t)m->nv, sizeof(double)); g = da_xcalloc((size_t)m->nv, sizeof(double));
    u = da_xcalloc((size_t)m->nv, sizeof(double)); s0 = da_xcalloc((size_t)m->nv, sizeof(double));
    z = da_xcalloc((size_t)m->nv, sizeof(double)); Lz = da_xcalloc((size_t)m->nv, sizeof(double));
    case_weights(o, m, cs, H, &S, &fld);
    for (v = 0; v < m->nv; v++) {
        double x = m->pos[3 * v], y = m->pos[3 * v + 1], t[3], Hu[3];
        if (cs == 0) { if (o->have_sigma) da_const_tensor(o, t); else { t[0] = 1.0; t[1] = 0.3; t[2] = 0.4; } }
        else sigma_kbar(o->wscale, x, y, t);
        u_hess(x, y, Hu);
        f[v] = -(t[0] * Hu[0] + 2 * t[1] * Hu[1] + t[2] * Hu[2]);   /* div sigma = 0 in every case */
        g[v] = u_fun(x, y);
        z[v] = 0.3 + 1.7 * x - 0.9 * y;
    }
    st = (cs == 1) ? dt2_aniso_poisson(m, H, f, g, u) : dt2_aniso_poisson_field(m, &fld, f, g, u);
    if (st < 0) da_fail(o, "Poisson solve");
    dt2_star0(m, s0);
    for (v = 0; v < m->nv; v++) {
        double d = u[v] - g[v];
        l2 += s0[v] * d * d; nrm += s0[v] * g[v] * g[v]; mx = fmax(mx, fabs(d));
    }
    /* linear precision residual: max |Delta^sigma z| / max |H| at interior vertices */
    L = dt2_delta_sigma(m, H, 0);
    if (!L) da_fail(o, "Laplacian");
    dt2_csr_spmv(L, z, Lz);
    for (e = 0; e < m->ne; e++) hmax = fmax(hmax, fabs(H[e]));
    for (v = 0; v < m->nv; v++) if (!m->vbnd[v]) lp = fmax(lp, fabs(Lz[v]));
    if (!isfinite(l2) || !(nrm > 0) || !isfinite(mx) || !(hmax > 0) || !isfinite(lp)) {
        fprintf(stderr, "dt2-apps: %s: poisson: the error or the linear-precision residual is not finite\n", o->mesh);
        exit(1);
    }
    if (o->header) printf("mesh\tnv\th\tcase\twscale\tl2\trel_l2\tmax\tlinprec\n");
    printf("%s\t%d\t%.6e\t%s\t%.6e\t%.6e\t%.6e\t%.6e\t%.6e\n", da_base(o->mesh), m->nv, ms.hmean, cname[cs],
           cs == 0 ? 0.0 : o->wscale, sqrt(l2), sqrt(l2 / nrm), mx, lp / hmax);
    dt2_csr_free(&L);
    free(H); free(S); free(f); free(g); free(u); free(s0); free(z); free(Lz);
    dt2_mesh_free(&m);
    return 0;
}

int da_cmd_ellipticity(const opts *o)
{
    dt2_mesh *m = da_load(o);
    dt2_sym_field fld;
    dt2_ellip_report r;
    double *H = da_xcalloc((size_t)m->ne, sizeof(double)), *S = NULL;
    char lab[64];
    if (o->pcase) {
        int cs = case_id(o);
        case_weights(o, m, cs, H, &S, &fld);
        if (cs == 0) da_sigma_label(o, lab, sizeof lab);
        else snprintf(lab, sizeof lab, "%s_w%.3g", cs == 1 ? "kbar" : "face", o->wscale);
        if (cs == 1) fld.S = NULL;
    } else {
        fld = da_make_field(o, m, &S);
        da_sigma_label(o, lab, sizeof lab);
        if (dt2_aniso_weights(m, &fld, H) < 0) da_fail(o, "H^sigma");
    }
    if (dt2_aniso_ellipticity(m, H, fld.S ? &fld : NULL, &r) < 0) da_fail(o, "ellipticity");
    if (o->header)
        printf("mesh\tnv\tne\tsigma\tnneg\tfrac_neg\thmin\thmax\tndd_fail\tdd_margin\tsufficient\ttensor_nbad\ttensor_lmin_rel\tchol_pd\n");
    printf("%s\t%d\t%d\t%s\t%d\t%.6e\t%.6e\t%.6e\t%d\t%.6e\t%d\t%d\t%.6e\t%d\n", da_base(o->mesh), m->nv, m->ne, lab,
           r.nneg, (double)r.nneg / r.ne, r.hmin, r.hmax, r.ndd_fail, r.dd_margin, r.sufficient,
           r.tensor_given ? r.tensor_nbad : -1, r.tensor_given ? r.tensor_lmin_rel : NAN, r.chol_pd);
    free(H); free(S);
    dt2_mesh_free(&m);
    return 0;
}
