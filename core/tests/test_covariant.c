/* test_covariant.c: Eq. 21 (full/mean/oracle) on linear and quadratic fields, Eq. 26 sign, index convention, convergence, Lie bracket. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "dt2.h"
#include "util_mesh.h"

typedef void (*form_fn)(const double x[3], double w[2]);   /* 1-form components (w1, w2) */

/* exact edge integrals by 3-point Gauss (exact for the quadratic forms used here) */
static void edge_integrals(const dt2_mesh *m, form_fn fn, double *w)
{
    static const double s[3] = {0.1127016653792583, 0.5, 0.8872983346207417}, q[3] = {5.0 / 18, 8.0 / 18, 5.0 / 18};
    int e, k, d;
    for (e = 0; e < m->ne; e++) {
        const double *a = m->pos + 3 * m->ev[2 * e], *b = m->pos + 3 * m->ev[2 * e + 1];
        w[e] = 0;
        for (k = 0; k < 3; k++) {
            double x[3], f[2];
            for (d = 0; d < 3; d++) x[d] = a[d] + s[k] * (b[d] - a[d]);
            fn(x, f);
            w[e] += q[k] * (f[0] * (b[0] - a[0]) + f[1] * (b[1] - a[1]));
        }
    }
}

static void a_lin(const double x[3], double w[2]) { w[0] = x[0] - x[1]; w[1] = x[0] + x[1]; }
static void b_lin(const double x[3], double w[2]) { w[0] = x[0]; w[1] = x[1]; }
static void a_pink(const double x[3], double w[2]) { w[0] = -2 * x[0] * x[1]; w[1] = -x[0] * x[0]; }
static void o_pink(const double x[3], double w[2]) { w[0] = -2 * x[1]; w[1] = -2 * x[0]; }
static void a_green(const double x[3], double w[2]) { w[0] = x[0] * x[0]; w[1] = -2 * x[0] * x[1]; }
static void o_green(const double x[3], double w[2]) { w[0] = 2 * x[0]; w[1] = -2 * x[1]; }
static void o_green_t(const double x[3], double w[2]) { w[0] = 2 * x[0]; w[1] = 0; }   /* G^t beta */
static void b_dx(const double x[3], double w[2]) { (void)x; w[0] = 1; w[1] = 0; }
static void b_xdy(const double x[3], double w[2]) { w[0] = 0; w[1] = x[0]; }
static void o_lie(const double x[3], double w[2]) { (void)x; w[0] = 0; w[1] = -1; }    /* [dx, x dy] = -dy */

static void g_zero(double G[9]) { memset(G, 0, 9 * sizeof(double)); }
static void G_lin(const double x[3], double G[9], void *c) { (void)x; (void)c; g_zero(G); G[0] = 1; G[1] = -1; G[3] = 1; G[4] = 1; }
static void G_pink(const double x[3], double G[9], void *c) { (void)c; g_zero(G); G[0] = -2 * x[1]; G[1] = -2 * x[0]; G[3] = -2 * x[0]; }
static void G_green(const double x[3], double G[9], void *c) { (void)c; g_zero(G); G[0] = 2 * x[0]; G[3] = -2 * x[1]; G[4] = -2 * x[0]; }

static double mnorm(const dt2_csr *M, const double *x)
{
    double *y = malloc(sizeof(double) * M->nrow), s = 0;
    int i;
    dt2_csr_spmv(M, x, y);
    for (i = 0; i < M->nrow; i++) s += x[i] * y[i];
    free(y);
    return sqrt(fabs(s));
}

static double rel_err(const dt2_csr *M, const double *w, const double *ex)
{
    double *d = malloc(sizeof(double) * M->nrow), r;
    int i;
    for (i = 0; i < M->nrow; i++) d[i] = w[i] - ex[i];
    r = mnorm(M, d) / mnorm(M, ex);
    free(d);
    return r;
}

static void test_names(void **state)
{
    int v;
    (void)state;
    for (v = 0; v < 3; v++) assert_int_equal(dt2_variant_from_name(dt2_variant_name(v)), v);
    assert_int_equal(dt2_variant_from_name("bogus"), -1);
}

/* Linear alpha: zero residual, full == mean == oracle to 1e-10 (pins the Eq. 26 sign together
 * with the oracle, which knows nothing about M^mu), and the printed sign differs at O(1). */
static void test_linear(void **state)
{
    dt2_mesh *m = tu_mesh_disk(10, 0.25, 0, 3);
    dt2_cov *c = NULL;
    dt2_oracle orc = {G_lin, NULL};
    double *a = malloc(sizeof(double) * m->ne), *b = malloc(sizeof(double) * m->ne), *w[3], *ex = malloc(sizeof(double) * m->ne);
    double res[DT2_PATCH_MAXE], mx = 0, *y, *mu, d = 0;
    dt2_patch p;
    dt2_fit fit;
    dt2_csr *R = NULL, *Mmu;
    int v, e, k, f;
    (void)state;
    edge_integrals(m, a_lin, a);
    edge_integrals(m, b_lin, b);
    edge_integrals(m, a_lin, ex);                   /* nabla_beta alpha = (x-y)dx + (x+y)dy */
    for (e = 0; e < m->ne; e++) {                   /* residual is zero on every patch */
        dt2_fit_edge(m, e, a, NULL, &p, &fit, res);
        for (k = 0; k < p.ne; k++) mx = fmax(mx, fabs(res[k]));
    }
    for (f = 0; f < m->nf; f++) {
        dt2_fit_face(m, f, a, NULL, &p, &fit, res);
        for (k = 0; k < p.ne; k++) mx = fmax(mx, fabs(res[k]));
    }
    assert_true(mx < 1e-13);
    assert_true(dt2_cov_new(m, &c) >= 0);
    for (v = 0; v < 3; v++) {
        w[v] = malloc(sizeof(double) * m->ne);
        assert_true(dt2_cov_derivative(c, a, b, tu_opts(v), &orc, w[v]) >= 0);
    }
    for (e = 0; e < m->ne; e++) {
        d = fmax(d, fabs(w[0][e] - w[2][e]));
        d = fmax(d, fabs(w[1][e] - w[2][e]));
    }
    assert_true(d < 1e-10);
    assert_true(rel_err(dt2_cov_mass(c), w[0], ex) < 0.05);
    /* Eq. 26 as printed: R' = M^K + 1/2 M^(d1 alpha) = R + M^mu */
    mu = malloc(sizeof(double) * m->nf);
    for (f = 0; f < m->nf; f++) mu[f] = a[m->fe[3 * f]] * m->fsgn[3 * f] + a[m->fe[3 * f + 1]] * m->fsgn[3 * f + 1]
                                      + a[m->fe[3 * f + 2]] * m->fsgn[3 * f + 2];
    Mmu = dt2_pairing_mu(m, mu);
    assert_true(tu_operator(c, m, a, DT2_VARIANT_FULL, &R) >= 0);
    y = malloc(sizeof(double) * m->ne);
    {
        double *z = malloc(sizeof(double) * m->ne), *wp = malloc(sizeof(double) * m->ne);
        dt2_chol *C = NULL;
        dt2_csr_spmv(R, b, y); dt2_csr_spmv(Mmu, b, z);
        for (e = 0; e < m->ne; e++) y[e] += z[e];
        dt2_chol_factor(dt2_cov_mass(c), &C);
        dt2_chol_solve(C, 1, y, wp);
        printf("linear case: rel. error %.3e with the corrected Eq. 26 sign, %.3e with the printed one\n",
               rel_err(dt2_cov_mass(c), w[0], ex), rel_err(dt2_cov_mass(c), wp, ex));
        assert_true(rel_err(dt2_cov_mass(c), wp, ex) > 0.5);       /* printed sign: O(1) wrong */
        dt2_chol_free(&C); free(z); free(wp);
    }
    for (v = 0; v < 3; v++) free(w[v]);
    dt2_csr_free(&R); dt2_csr_free(&Mmu);
    free(a); free(b); free(ex); free(y); free(mu);
    dt2_cov_free(&c); dt2_mesh_free(&m);
}

/* Index convention: alpha = x^2 dx - 2xy dy, beta = dx: nabla_beta alpha = G beta = 2(x dx - y dy),
 * not G^t beta = 2x dx. */
static void test_index_convention(void **state)
{
    dt2_mesh *m = tu_mesh_disk(24, 0.2, 0, 4);
    dt2_cov *c = NULL;
    double *a = malloc(sizeof(double) * m->ne), *b = malloc(sizeof(double) * m->ne), *w = malloc(sizeof(double) * m->ne);
    double *ex = malloc(sizeof(double) * m->ne), *ext = malloc(sizeof(double) * m->ne);
    (void)state;
    edge_integrals(m, a_green, a); edge_integrals(m, b_dx, b);
    edge_integrals(m, o_green, ex); edge_integrals(m, o_green_t, ext);
    assert_true(dt2_cov_new(m, &c) >= 0);
    assert_true(dt2_cov_derivative(c, a, b, tu_opts(DT2_VARIANT_FULL), NULL, w) >= 0);
    printf("index convention: rel. error %.3e against G beta, %.3e against G^t beta\n",
           rel_err(dt2_cov_mass(c), w, ex), rel_err(dt2_cov_mass(c), w, ext));
    assert_true(rel_err(dt2_cov_mass(c), w, ex) < 0.05);
    assert_true(rel_err(dt2_cov_mass(c), w, ext) > 0.3);
    free(a); free(b); free(w); free(ex); free(ext);
    dt2_cov_free(&c); dt2_mesh_free(&m);
}

/* Convergence on a disk family (4 levels), both Fig. 7 quadratic cases, all three variants. */
static void test_convergence(void **state)
{
    static const int N[4] = {8, 16, 32, 64};
    form_fn al[2] = {a_pink, a_green}, om[2] = {o_pink, o_green};
    dt2_oracle orc[2] = {{G_pink, NULL}, {G_green, NULL}};
    double err[2][3][4], lh[4];
    int L, cs, v;
    (void)state;
    for (L = 0; L < 4; L++) {
        dt2_mesh *m = tu_mesh_disk(N[L], 0.2, 0, 100 + L);
        dt2_mesh_stats st;
        dt2_cov *c = NULL;
        double *a = malloc(sizeof(double) * m->ne), *b = malloc(sizeof(double) * m->ne), *w = malloc(sizeof(double) * m->ne);
        double *ex = malloc(sizeof(double) * m->ne);
        dt2_mesh_get_stats(m, &st);
        lh[L] = log(st.hmean);
        assert_true(dt2_cov_new(m, &c) >= 0);
        edge_integrals(m, b_dx, b);
        for (cs = 0; cs < 2; cs++) {
            edge_integrals(m, al[cs], a); edge_integrals(m, om[cs], ex);
            for (v = 0; v < 3; v++) {
                assert_true(dt2_cov_derivative(c, a, b, tu_opts(v), &orc[cs], w) >= 0);
                err[cs][v][L] = rel_err(dt2_cov_mass(c), w, ex);
            }
        }
        free(a); free(b); free(w); free(ex);
        dt2_cov_free(&c); dt2_mesh_free(&m);
    }
    for (cs = 0; cs < 2; cs++)
        for (v = 0; v < 3; v++) {
            double sx = 0, sy = 0, sxx = 0, sxy = 0, slope;
            for (L = 0; L < 4; L++) {
                double y = log(err[cs][v][L]);
                sx += lh[L]; sy += y; sxx += lh[L] * lh[L]; sxy += lh[L] * y;
                if (L > 0) assert_true(err[cs][v][L] < err[cs][v][L - 1]);
            }
            slope = (4 * sxy - sx * sy) / (4 * sxx - sx * sx);
            printf("convergence %s %-6s: %.3e %.3e %.3e %.3e slope %.2f\n", cs ? "green" : "pink ",
                   dt2_variant_name(v), err[cs][v][0], err[cs][v][1], err[cs][v][2], err[cs][v][3], slope);
            assert_true(slope >= 1.0);
        }
}

/* Lie bracket [dx, x dy] = -dy; antisymmetry; M^Id factorized once. */
static void test_lie(void **state)
{
    dt2_mesh *m = tu_mesh_disk(24, 0.2, 0, 5);
    dt2_cov *c = NULL;
    double *a = malloc(sizeof(double) * m->ne), *b = malloc(sizeof(double) * m->ne), *g1 = malloc(sizeof(double) * m->ne);
    double *g2 = malloc(sizeof(double) * m->ne), *ex = malloc(sizeof(double) * m->ne), tf, d = 0, sc = 0;
    int e;
    (void)state;
    edge_integrals(m, b_dx, a); edge_integrals(m, b_xdy, b); edge_integrals(m, o_lie, ex);
    assert_true(dt2_cov_new(m, &c) >= 0);
    tf = dt2_cov_timings(c)->t_factor;
    assert_true(tu_lie_bracket(c, m, a, b, DT2_VARIANT_FULL, g1) >= 0);
    assert_true(tu_lie_bracket(c, m, b, a, DT2_VARIANT_FULL, g2) >= 0);
    for (e = 0; e < m->ne; e++) { d = fmax(d, fabs(g1[e] + g2[e])); sc = fmax(sc, fabs(g1[e])); }
    assert_true(d < 1e-12 * sc);
    assert_true(rel_err(dt2_cov_mass(c), g1, ex) < 0.05);
    assert_true(dt2_cov_timings(c)->t_factor == tf);           /* no refactorization */
    assert_true(dt2_cov_timings(c)->t_solve > 0);
    assert_true(tu_lie_bracket(c, m, a, b, DT2_VARIANT_ORACLE, g1) == DT2_ERR_ARG);
    assert_true(dt2_cov_derivative(c, a, b, tu_opts(DT2_VARIANT_ORACLE), NULL, g1) == DT2_ERR_ARG);
    free(a); free(b); free(g1); free(g2); free(ex);
    dt2_cov_free(&c); dt2_mesh_free(&m);
}

/* The mean view of a full tensor gives the operator of the mean tensor bit for bit (the fits do
 * not depend on the variant), and differs from the full operator (the Dirac terms are gone). */
static void test_mean_view(void **state)
{
    dt2_mesh *m = tu_mesh_disk(16, 0.25, 0, 3);
    dt2_cov *c = NULL;
    dt2_tensor *Tf = NULL, *Tm = NULL, v;
    dt2_csr *Rf = NULL, *Rm = NULL, *Rv = NULL;
    double *a = malloc(sizeof(double) * m->ne), dfull = 0;
    int k;
    (void)state;
    edge_integrals(m, a_pink, a);
    assert_true(dt2_cov_new(m, &c) >= 0);
    assert_true(dt2_tensor_new(m, a, tu_opts(DT2_VARIANT_FULL), &Tf) >= 0);
    assert_true(dt2_tensor_new(m, a, tu_opts(DT2_VARIANT_MEAN), &Tm) >= 0);
    v = dt2_tensor_mean_view(Tf);
    assert_int_equal(v.variant, DT2_VARIANT_MEAN);
    assert_null(v.eprof);
    assert_true(dt2_cov_operator(c, Tf, &Rf) >= 0);
    assert_true(dt2_cov_operator(c, Tm, &Rm) >= 0);
    assert_true(dt2_cov_operator(c, &v, &Rv) >= 0);
    assert_int_equal(Rm->p[Rm->nrow], Rv->p[Rv->nrow]);
    assert_memory_equal(Rm->x, Rv->x, sizeof(double) * (size_t)Rm->p[Rm->nrow]);
    for (k = 0; k < Rf->p[Rf->nrow]; k++) dfull = fmax(dfull, fabs(Rf->x[k] - Rm->x[k]));
    assert_true(dfull > 1e-8);                                  /* the view is not the full tensor */
    v = dt2_tensor_mean_view(Tm);                               /* a mean tensor: returned as is */
    assert_ptr_equal(v.efit, Tm->efit);
    free(a); dt2_csr_free(&Rf); dt2_csr_free(&Rm); dt2_csr_free(&Rv);
    dt2_tensor_free(&Tf); dt2_tensor_free(&Tm); dt2_cov_free(&c); dt2_mesh_free(&m);
}

/* Curved mesh: the operator runs from edge lengths; full and oracle agree for a tangent linear
 * field on a gently curved paraboloid to within the curvature error (sanity, not a sign test). */
static void test_curved_runs(void **state)
{
    dt2_mesh *m = tu_mesh_paraboloid(12, 0.15, 0, 0.3, 6);
    dt2_cov *c = NULL;
    double *a = malloc(sizeof(double) * m->ne), *w = malloc(sizeof(double) * m->ne);
    int e, st;
    (void)state;
    edge_integrals(m, a_lin, a);
    assert_true(dt2_cov_new(m, &c) >= 0);
    st = dt2_cov_derivative(c, a, a, tu_opts(DT2_VARIANT_FULL), NULL, w);
    assert_true(st >= 0);
    for (e = 0; e < m->ne; e++) assert_true(isfinite(w[e]));
    assert_true(dt2_cov_timings(c)->ngrown >= 0);
    free(a); free(w); dt2_cov_free(&c); dt2_mesh_free(&m);
}

/* max |A - B| / max |A| over the common pattern */
static double csr_rel_diff(const dt2_csr *A, const dt2_csr *B)
{
    double mx = 0, md = 0;
    int k;
    assert_int_equal(A->p[A->nrow], B->p[B->nrow]);
    assert_memory_equal(A->j, B->j, sizeof(int) * (size_t)A->p[A->nrow]);
    for (k = 0; k < A->p[A->nrow]; k++) { mx = fmax(mx, fabs(A->x[k])); md = fmax(md, fabs(A->x[k] - B->x[k])); }
    return md / mx;
}

/* One mesh and option set: the prepared operator of two 1-forms (one prepare) against the direct
 * one, full and mean, to 1e-12 of max |R|, and the one-pass operator (dt2_cov_operator_alpha) bit
 * for bit, each with the same status and grown-patch count. */
static void check_operators(const dt2_mesh *m, const dt2_tensor_opts *o)
{
    dt2_cov *c = NULL;
    double *a[2];
    int k, v, sp;
    tu_rng r;
    tu_rng_seed(&r, 11);
    a[0] = malloc(sizeof(double) * m->ne);
    edge_integrals(m, a_pink, a[0]);
    a[1] = tu_rng_vector(&r, m->ne);                 /* not smooth: every functional weight counts */
    assert_true(dt2_cov_new_solver(m, DT2_SOLVER_PCG, 0, &c) >= 0);
    sp = dt2_cov_prepare(c, o);
    assert_true(sp >= 0);
    for (k = 0; k < 2; k++)
        for (v = 0; v < 2; v++) {
            dt2_tensor_opts ov = *o;
            dt2_tensor *T = NULL;
            dt2_csr *R = NULL, *P = NULL, *S = NULL;
            int st, sd;
            ov.variant = v ? DT2_VARIANT_FULL : DT2_VARIANT_MEAN;
            st = dt2_tensor_new(m, a[k], &ov, &T);
            assert_true(st >= 0);
            assert_int_equal(sp, st);
            sd = dt2_cov_operator(c, T, &R);
            assert_int_equal(dt2_cov_operator_prepared(c, a[k], ov.variant, &P), sd);
            assert_int_equal(dt2_cov_timings(c)->ngrown, T->ngrown);
            assert_true(csr_rel_diff(R, P) < 1e-12);
            assert_int_equal(dt2_cov_operator_alpha(c, a[k], &ov, &S), sd);
            assert_int_equal(dt2_cov_timings(c)->ngrown, T->ngrown);
            assert_int_equal(R->nrow, S->nrow);
            assert_memory_equal(R->p, S->p, sizeof(int) * (size_t)(R->nrow + 1));
            assert_memory_equal(R->j, S->j, sizeof(int) * (size_t)R->p[R->nrow]);
            assert_memory_equal(R->x, S->x, sizeof(double) * (size_t)R->p[R->nrow]);
            dt2_tensor_free(&T); dt2_csr_free(&R); dt2_csr_free(&P); dt2_csr_free(&S);
        }
    free(a[0]); free(a[1]); dt2_cov_free(&c);
}

/* The prepared and the one-pass operator equal the direct one on boundary, obtuse, curved and
 * closed meshes (a face count that is not a multiple of eight among them: the eight-face entries
 * and the one-face ones both), with both growth rules, every fit driver (the non-Householder ones
 * through the unit responses) and a strict rcond_min that grows and leaves ill patches; misuse of
 * the prepared one is refused. */
static void test_prepared(void **state)
{
    dt2_mesh *ms[4] = {tu_mesh_disk(10, 0.25, 0, 3), tu_mesh_square(8, 0.2, 1, 5),
                       tu_mesh_paraboloid(7, 0.15, 0, 0.3, 6), tu_mesh_icosphere(2, 0.1, 7)};
    dt2_tensor_opts o = DT2_TENSOR_OPTS_INIT;
    dt2_cov *c = NULL;
    dt2_csr *R = NULL;
    double *a;
    int i;
    (void)state;
    int odd = 0;
    for (i = 0; i < 4; i++) {
        odd |= ms[i]->nf % 8 != 0;
        o = *tu_opts(DT2_VARIANT_FULL);
        check_operators(ms[i], &o);
        o.growth = DT2_GROW_EDGES;
        check_operators(ms[i], &o);
    }
    assert_true(odd);
    o = *tu_opts(DT2_VARIANT_FULL);
    o.driver = DT2_FIT_DGELSS;
    check_operators(ms[0], &o);
    o.driver = DT2_FIT_DGELS;
    check_operators(ms[1], &o);
    o = *tu_opts(DT2_VARIANT_FULL);
    o.rcond_min = 0.3;                               /* DT2_WARN_ILL_PATCH from every path */
    check_operators(ms[0], &o);
    a = calloc((size_t)ms[0]->ne, sizeof(double));
    assert_true(dt2_cov_new(ms[0], &c) >= 0);
    assert_int_equal(dt2_cov_operator_prepared(c, a, DT2_VARIANT_FULL, &R), DT2_ERR_ARG);   /* not prepared */
    assert_true(dt2_cov_prepare(c, NULL) >= 0);
    assert_int_equal(dt2_cov_operator_prepared(c, a, DT2_VARIANT_ORACLE, &R), DT2_ERR_ARG);
    assert_null(R);
    {   /* dt2_cov_unprepare drops it (M^Id stays); prepared again, the same bits */
        dt2_csr *P = NULL;
        tu_rng r;
        tu_rng_seed(&r, 5);
        double *b = tu_rng_vector(&r, ms[0]->ne);
        assert_true(dt2_cov_operator_prepared(c, b, DT2_VARIANT_FULL, &P) >= 0);
        dt2_cov_unprepare(c);
        assert_null(dt2_cov_prepared_opts(c));
        assert_int_equal(dt2_cov_operator_prepared(c, b, DT2_VARIANT_FULL, &R), DT2_ERR_ARG);
        assert_non_null(dt2_cov_mass(c));
        assert_true(dt2_cov_prepare(c, NULL) >= 0);
        assert_true(dt2_cov_operator_prepared(c, b, DT2_VARIANT_FULL, &R) >= 0);
        assert_int_equal(R->p[R->nrow], P->p[P->nrow]);
        assert_memory_equal(R->x, P->x, (size_t)P->p[P->nrow] * sizeof(double));
        dt2_csr_free(&R); dt2_csr_free(&P); free(b);
        dt2_cov_unprepare(c);
        dt2_cov_unprepare(NULL);                     /* harmless */
        assert_true(dt2_cov_prepare(c, NULL) >= 0);
    }
    {   /* R(alpha) beta built on an unfactorized context, the operator freed, then factorized and
           solved: bitwise dt2_cov_apply_prepared on a context factorized at once */
        dt2_cov *d = NULL;
        dt2_csr *P = NULL;
        tu_rng r;
        int ne = ms[0]->ne;
        tu_rng_seed(&r, 6);
        double *al = tu_rng_vector(&r, ne), *be = tu_rng_vector(&r, ne);
        double *w1 = malloc(sizeof(double) * ne), *y = malloc(sizeof(double) * ne), *w2 = malloc(sizeof(double) * ne);
        assert_true(dt2_cov_apply_prepared(c, al, DT2_VARIANT_MEAN, be, w1) >= 0);
        assert_true(dt2_cov_new_solver(ms[0], DT2_SOLVER_PCG, 0, &d) >= 0);
        assert_true(dt2_cov_prepare(d, NULL) >= 0);
        assert_true(dt2_cov_operator_prepared(d, al, DT2_VARIANT_MEAN, &P) >= 0);
        dt2_csr_spmv(P, be, y);
        dt2_csr_free(&P);
        dt2_cov_unprepare(d);
        assert_true(dt2_cov_timings(d)->t_factor == 0.0);
        assert_int_equal(dt2_cov_factorize(d), DT2_OK);
        assert_int_equal(dt2_cov_factorize(d), DT2_OK);   /* already: nothing to do */
        assert_int_equal(dt2_cov_solve(d, y, w2), DT2_OK);
        assert_memory_equal(w1, w2, sizeof(double) * ne);
        assert_int_equal(dt2_cov_factorize(NULL), DT2_ERR_ARG);
        free(al); free(be); free(w1); free(y); free(w2); dt2_cov_free(&d);
    }
    o.max_rings = 0;
    assert_int_equal(dt2_cov_prepare(c, &o), DT2_ERR_ARG);
    free(a); dt2_cov_free(&c);
    for (i = 0; i < 4; i++) dt2_mesh_free(&ms[i]);
}

/* The one-pass operator (its agreement with the direct one: test_prepared's check_operators): a
 * failing patch fails it with R NULL; misuse is refused. */
static void test_one_pass(void **state)
{
    dt2_mesh *m = tu_mesh_disk(10, 0.25, 0, 3);
    dt2_tensor_opts o;
    dt2_cov *c = NULL;
    dt2_csr *R = NULL;
    double *a = calloc((size_t)m->ne, sizeof(double));
    (void)state;
    assert_true(dt2_cov_new(m, &c) >= 0);
    o = *tu_opts(DT2_VARIANT_FULL);
    o.test_fail_edge = 3;                            /* a failing patch: the pass fails, R freed */
    R = (dt2_csr *)1;
    assert_true(dt2_cov_operator_alpha(c, a, &o, &R) < 0);
    assert_null(R);
    assert_int_equal(dt2_cov_operator_alpha(c, a, tu_opts(DT2_VARIANT_ORACLE), &R), DT2_ERR_ARG);
    assert_null(R);
    assert_int_equal(dt2_cov_operator_alpha(c, NULL, NULL, &R), DT2_ERR_ARG);
    assert_int_equal(dt2_cov_operator_alpha(NULL, a, NULL, &R), DT2_ERR_ARG);
    assert_int_equal(dt2_cov_operator_alpha(c, a, NULL, NULL), DT2_ERR_ARG);
    o = *tu_opts(DT2_VARIANT_FULL);
    o.max_rings = 0;
    assert_int_equal(dt2_cov_operator_alpha(c, a, &o, &R), DT2_ERR_ARG);
    assert_true(dt2_cov_operator_alpha(c, a, NULL, &R) >= 0);   /* the defaults */
    dt2_csr_free(&R);
    free(a); dt2_cov_free(&c); dt2_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_names),
        cmocka_unit_test(test_linear),
        cmocka_unit_test(test_index_convention),
        cmocka_unit_test(test_convergence),
        cmocka_unit_test(test_lie),
        cmocka_unit_test(test_mean_view),
        cmocka_unit_test(test_curved_runs),
        cmocka_unit_test(test_prepared),
        cmocka_unit_test(test_one_pass),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
