/* bracket.c: dt2-apps bracket: [alpha, z beta] = -alpha#(z) beta on the torus (Sec. 6.2, Fig. 5). */
#include "dt2apps.h"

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

int da_cmd_bracket(const opts *o)
{
    torus_t T;
    dt2_mesh *m;
    dt2_mesh_stats ms;
    dt2_cov *c = NULL;
    dt2_tensor *Ta = NULL, *Tb = NULL;
    dt2_tensor_opts to = DT2_TENSOR_OPTS_INIT;
    const dt2_csr *M;
    double *a, *b, *g, *g2, *gs, *gex, *d, *w, l2m, l2v = 0, l2vd = 0, angm = 0, angw = 0, angmax = 0, anti, self;
    int variant, e, f, k, sgn_ok = 0, sgn_n = 0;
    T.R = o->R; T.r = o->r; T.zamp = o->zamp;
    variant = dt2_variant_from_name(o->variant ? o->variant : "full");
    if (variant != DT2_VARIANT_FULL && variant != DT2_VARIANT_MEAN) { fprintf(stderr, "dt2-apps: bracket --variant full|mean\n"); da_usage(); }
    m = da_load(o);
    for (k = 0; k < m->nv; k++) {           /* the exact bracket is that of this torus only */
        const double *p = m->pos + 3 * k, dist = fabs(hypot(hypot(p[0], p[1]) - T.R, p[2]) - T.r);
        if (!(dist <= DA_SPHERE_TOL * T.r)) {
            fprintf(stderr, "dt2-apps: %s: bracket needs the torus --R %g --r %g: vertex %d is %.3g away from it\n",
                    o->mesh, T.R, T.r, k, dist);
            exit(1);
        }
    }
    if (T.zamp == 0) {
        fprintf(stderr, "dt2-apps: bracket --zamp 0: the exact bracket is zero, its relative error undefined\n");
        exit(2);
    }
    dt2_mesh_get_stats(m, &ms);
    a = da_xcalloc((size_t)m->ne, sizeof(double)); b = da_xcalloc((size_t)m->ne, sizeof(double));
    g = da_xcalloc((size_t)m->ne, sizeof(double)); g2 = da_xcalloc((size_t)m->ne, sizeof(double));
    gs = da_xcalloc((size_t)m->ne, sizeof(double)); gex = da_xcalloc((size_t)m->ne, sizeof(double));
    d = da_xcalloc((size_t)m->ne, sizeof(double)); w = da_xcalloc((size_t)m->ne, sizeof(double));
    deram(&T, m, 0, a); deram(&T, m, 1, b); deram(&T, m, 2, gex);
    to.variant = variant;
    if (dt2_cov_new(m, &c) < 0) da_fail(o, "covariant derivative");
    if (dt2_tensor_new(m, a, &to, &Ta) < 0 || dt2_tensor_new(m, b, &to, &Tb) < 0) da_fail(o, "discrete 2-tensor");
    if (dt2_lie_bracket(c, Ta, Tb, g) < 0 || dt2_lie_bracket(c, Tb, Ta, g2) < 0 ||
        dt2_lie_bracket(c, Ta, Ta, gs) < 0) da_fail(o, "Lie bracket");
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
    {
        const double val[6] = {l2m, sqrt(l2v / l2vd), angw > 0 ? angm / angw : NAN, anti, self,
                                sgn_n ? (double)sgn_ok / sgn_n : NAN};
        static const char *const nm[6] = {"rel_err_M", "rel_err_vec", "angle_mean_deg", "antisym", "self", "sign_ok"};
        for (k = 0; k < 6; k++)
            if (!isfinite(val[k])) {
                fprintf(stderr, "dt2-apps: %s: bracket: %s is not finite\n", o->mesh, nm[k]);
                exit(1);
            }
    }
    if (o->header) printf("mesh\tnv\th\tvariant\tzamp\trel_err_M\trel_err_vec\tangle_mean_deg\tangle_max_deg\tsign_ok\tantisym\tself\n");
    printf("%s\t%d\t%.6e\t%s\t%.6e\t%.6e\t%.6e\t%.6e\t%.6e\t%.6e\t%.6e\t%.6e\n", da_base(o->mesh), m->nv, ms.hmean,
           dt2_variant_name(variant), T.zamp, l2m, sqrt(l2v / l2vd), angw > 0 ? angm / angw : NAN, angmax,
           sgn_n ? (double)sgn_ok / sgn_n : NAN, anti, self);
    if (o->vtk) {   /* ParaView / Fig. 5: the four 1-forms as per-face vectors */
        dt2_vtk_array arr[4] = {{"alpha", DT2_VTK_FORM, a}, {"z_beta", DT2_VTK_FORM, b},
                                {"bracket", DT2_VTK_FORM, g}, {"bracket_exact", DT2_VTK_FORM, gex}};
        if (dt2_vtk_write(o->vtk, m, "dt2-apps bracket", 4, arr) != DT2_OK) da_fail(o, "--vtk");
    }
    dt2_cov_free(&c);
    dt2_tensor_free(&Ta); dt2_tensor_free(&Tb);
    free(a); free(b); free(g); free(g2); free(gs); free(gex); free(d); free(w);
    dt2_mesh_free(&m);
    return 0;
}
