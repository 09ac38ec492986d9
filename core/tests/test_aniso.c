/* test_aniso.c: H^sigma of piecewise-constant tensors vs App. C, linear precision of H^Kbar,
 * ellipticity report and refusal, Dirichlet Poisson convergence. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "dt2.h"
#include "util_mesh.h"

static double *const_field(const dt2_mesh *m, double sxx, double sxy, double syy)
{
    double *S = calloc((size_t)9 * m->nf, sizeof(double));
    int f;
    for (f = 0; f < m->nf; f++) {
        S[9 * f + 0] = sxx; S[9 * f + 1] = sxy; S[9 * f + 3] = sxy; S[9 * f + 4] = syy;
        S[9 * f + 8] = 1.0;      /* normal part: ignored (tangential projection) */
    }
    return S;
}

/* S = I gives the cotan weights (Eq. 23). */
static void test_identity_is_cotan(void **state)
{
    dt2_mesh *m = tu_mesh_disk(8, 0.25, 0, 7);
    double *H = malloc((size_t)m->ne * sizeof(double)), *Hc = malloc((size_t)m->ne * sizeof(double));
    dt2_sym_field s = {DT2_TENSOR_FACE3, NULL};
    int e;
    (void)state;
    assert_int_equal(dt2_aniso_weights(m, &s, H), DT2_OK);
    dt2_hodge1_diag(m, Hc);
    for (e = 0; e < m->ne; e++) assert_true(fabs(H[e] - Hc[e]) < 1e-12 * (1 + fabs(Hc[e])));
    free(H); free(Hc); dt2_mesh_free(&m);
}

/* A constant S = a I + b B + c C written in the frame of each edge (x along
 * v0 -> v1, k side at y > 0): the Galerkin weights are a H^Id - b H^B - c H^C
 * with H^B, H^C as printed in App. C (the printed B/C cases carry the opposite
 * sign; see docs/applications.md). */
static void test_constant_tensor_vs_appendix_c(void **state)
{
    dt2_mesh *m = tu_mesh_disk(6, 0.2, 0, 11);
    const double sxx = 1.3, sxy = 0.35, syy = 0.45;
    double *S = const_field(m, sxx, sxy, syy), *H = malloc((size_t)m->ne * sizeof(double)), *Hi = malloc((size_t)m->ne * sizeof(double));
    dt2_sym_field s = {DT2_TENSOR_FACE3, S};
    int e, k;
    (void)state;
    assert_int_equal(dt2_aniso_weights(m, &s, H), DT2_OK);
    dt2_hodge1_diag(m, Hi);
    for (e = 0; e < m->ne; e++) {
        const double *p0 = m->pos + 3 * m->ev[2 * e], *p1 = m->pos + 3 * m->ev[2 * e + 1];
        double t[2] = {(p1[0] - p0[0]) / m->len[e], (p1[1] - p0[1]) / m->len[e]}, n[2] = {-t[1], t[0]};
        double exx = sxx * t[0] * t[0] + 2 * sxy * t[0] * t[1] + syy * t[1] * t[1];
        double eyy = sxx * n[0] * n[0] + 2 * sxy * n[0] * n[1] + syy * n[1] * n[1];
        double exy = sxx * t[0] * n[0] + sxy * (t[0] * n[1] + t[1] * n[0]) + syy * t[1] * n[1];
        double a = 0.5 * (exx + eyy), b = exy, c = 0.5 * (exx - eyy), HB = 0, HC = 0;
        for (k = 0; k < 2; k++) {
            int f = m->ef[2 * e + k], cc, ci, cj;
            double ci_cot, cj_cot;
            if (f < 0) continue;
            cc = m->ec[2 * e + k];
            ci = (cc + 1) % 3; cj = (cc + 2) % 3;
            if (m->fv[3 * f + ci] != m->ev[2 * e]) { int q = ci; ci = cj; cj = q; }
            ci_cot = m->cot[3 * f + ci];      /* angle at i = v0 */
            cj_cot = m->cot[3 * f + cj];      /* angle at j = v1 */
            if (k == 0) {                     /* face ijk */
                HB += (ci_cot - cj_cot) / (2 * (ci_cot + cj_cot));
                HC -= (1 + ci_cot * cj_cot) / (2 * (ci_cot + cj_cot));
            } else {                          /* face ilj: theta_jil at i, theta_lji at j */
                HB += (cj_cot - ci_cot) / (2 * (ci_cot + cj_cot));
                HC -= (1 + ci_cot * cj_cot) / (2 * (ci_cot + cj_cot));
            }
        }
        assert_true(fabs(H[e] - (a * Hi[e] - b * HB - c * HC)) < 1e-11 * (1 + fabs(H[e])));
    }
    free(S); free(H); free(Hi); dt2_mesh_free(&m);
}

/* FACE2 (face frame) and FACE3 (ambient) descriptions of the same field agree. */
static void test_face2_matches_face3(void **state)
{
    dt2_mesh *m = tu_mesh_paraboloid(5, 0.2, 0, 0.4, 3);
    double *S3 = calloc((size_t)9 * m->nf, sizeof(double)), *S2 = calloc((size_t)4 * m->nf, sizeof(double));
    double *H3 = malloc((size_t)m->ne * sizeof(double)), *H2 = malloc((size_t)m->ne * sizeof(double));
    dt2_sym_field s3 = {DT2_TENSOR_FACE3, S3}, s2 = {DT2_TENSOR_FACE2, S2};
    int f, e;
    (void)state;
    for (f = 0; f < m->nf; f++) {
        double A[9] = {2, 0.3, 0.1, 0.3, 1, 0.2, 0.1, 0.2, 0.7};
        memcpy(S3 + 9 * f, A, sizeof A);
        dt2_aniso_face_tensor(m, &s3, f, -1, S2 + 4 * f);
    }
    assert_int_equal(dt2_aniso_weights(m, &s3, H3), DT2_OK);
    assert_int_equal(dt2_aniso_weights(m, &s2, H2), DT2_OK);
    for (e = 0; e < m->ne; e++) assert_true(fabs(H3[e] - H2[e]) < 1e-12 * (1 + fabs(H3[e])));
    free(S3); free(S2); free(H3); free(H2); dt2_mesh_free(&m);
}

/* For quadratic w, H^Kbar of the interpolant equals the Galerkin weights of the
 * constant tensor J Hess(w) J^t on interior edges. */
static void test_kbar_quadratic_is_conjugated_hessian(void **state)
{
    dt2_mesh *m = tu_mesh_disk(8, 0.25, 0, 5);
    const double A = 0.7, B = -0.2, C = 0.4;            /* w = A x^2/2 + B x y + C y^2/2 */
    double *w = malloc((size_t)m->nv * sizeof(double)), *Hk = malloc((size_t)m->ne * sizeof(double));
    double *Hc = malloc((size_t)m->ne * sizeof(double)), *S = const_field(m, C, -B, A);
    dt2_sym_field s = {DT2_TENSOR_FACE3, S};
    int v, e;
    (void)state;
    for (v = 0; v < m->nv; v++) {
        double x = m->pos[3 * v], y = m->pos[3 * v + 1];
        w[v] = 0.5 * A * x * x + B * x * y + 0.5 * C * y * y;
    }
    assert_int_equal(dt2_aniso_weights_cofhess_pl(m, w, Hk), DT2_OK);
    assert_int_equal(dt2_aniso_weights(m, &s, Hc), DT2_OK);
    for (e = 0; e < m->ne; e++)
        if (!m->ebnd[e]) assert_true(fabs(Hk[e] - Hc[e]) < 1e-10 * (1 + fabs(Hc[e])));
        else assert_true(Hk[e] == 0.0);
    free(w); free(Hk); free(Hc); free(S); dt2_mesh_free(&m);
}

/* Linear precision (Sec. 2.4/5.1): Delta^sigma z = 0 at interior vertices for a
 * linear z and a divergence-free sigma = Kbar(d0 w), w not quadratic. */
static void test_linear_precision_kbar(void **state)
{
    dt2_mesh *m = tu_mesh_disk(10, 0.3, 0, 19);
    double *w = malloc((size_t)m->nv * sizeof(double)), *z = malloc((size_t)m->nv * sizeof(double));
    double *H = malloc((size_t)m->ne * sizeof(double)), *Lz = malloc((size_t)m->nv * sizeof(double));
    double *H1 = malloc((size_t)m->ne * sizeof(double)), worst = 0, scale = 0;
    dt2_csr *L;
    int v, e;
    (void)state;
    for (v = 0; v < m->nv; v++) {
        double x = m->pos[3 * v], y = m->pos[3 * v + 1];
        w[v] = sin(2 * x) * exp(y) + x * x * x * y;
        z[v] = 0.3 + 1.7 * x - 0.9 * y;
    }
    assert_int_equal(dt2_aniso_weights_cofhess_pl(m, w, H), DT2_OK);
    dt2_hodge1_diag(m, H1);                           /* I + Kbar(d0 w): precise too */
    for (e = 0; e < m->ne; e++) { H[e] += H1[e]; scale = fmax(scale, fabs(H[e])); }
    L = dt2_delta_sigma(m, H, 0);
    assert_non_null(L);
    dt2_csr_spmv(L, z, Lz);
    for (v = 0; v < m->nv; v++) if (!m->vbnd[v]) worst = fmax(worst, fabs(Lz[v]));
    assert_true(worst < 1e-12 * scale);
    dt2_csr_free(&L);
    free(w); free(z); free(H); free(H1); free(Lz); dt2_mesh_free(&m);
}

/* The report: H^Id on a good mesh is non-negative; a strongly anisotropic PSD
 * tensor loses the sufficient condition but stays positive definite; a
 * non-PSD tensor is flagged. */
static void test_ellipticity_report(void **state)
{
    dt2_mesh *m = tu_mesh_disk(8, 0.0, 0, 1);
    double *H = malloc((size_t)m->ne * sizeof(double));
    double *S = const_field(m, 1.0, 0.0, 0.01), *Sr = const_field(m, 0.5, 0.495, 0.5), *Sn = const_field(m, 1.0, 0.0, -0.5);
    dt2_sym_field s = {DT2_TENSOR_FACE3, S}, sr = {DT2_TENSOR_FACE3, Sr}, sn = {DT2_TENSOR_FACE3, Sn};
    dt2_ellip_report r;
    (void)state;
    dt2_hodge1_diag(m, H);
    assert_int_equal(dt2_aniso_ellipticity(m, H, NULL, &r), DT2_OK);
    assert_true(r.nneg == 0 && r.sufficient && r.ndd_fail == 0 && r.chol_pd);
    assert_int_equal(dt2_aniso_weights(m, &sr, H), DT2_OK);  /* eigenvalues 0.995, 0.005 at 45 deg */
    assert_int_equal(dt2_aniso_ellipticity(m, H, &sr, &r), DT2_OK);
    assert_true(r.nneg > 0 && !r.sufficient && r.ndd_fail > 0);
    assert_true(r.tensor_nbad == 0 && r.chol_pd);
    assert_int_equal(dt2_aniso_weights(m, &s, H), DT2_OK);
    assert_int_equal(dt2_aniso_ellipticity(m, H, &s, &r), DT2_OK);
    assert_true(r.tensor_nbad == 0 && r.chol_pd);
    assert_int_equal(dt2_aniso_weights(m, &sn, H), DT2_OK);
    assert_int_equal(dt2_aniso_ellipticity(m, H, &sn, &r), DT2_OK);
    assert_true(r.tensor_nbad == m->nf && r.tensor_worst >= 0 && !r.chol_pd);
    free(H); free(S); free(Sr); free(Sn); dt2_mesh_free(&m);
}

/* Refusal: a non-PSD tensor, and weights whose Laplacian is not PD. */
static void test_poisson_refuses_non_psd(void **state)
{
    dt2_mesh *m = tu_mesh_disk(6, 0.1, 0, 2);
    double *S = const_field(m, 1.0, 0.0, -0.5), *H = malloc((size_t)m->ne * sizeof(double));
    double *f = calloc((size_t)m->nv, sizeof(double)), *g = calloc((size_t)m->nv, sizeof(double));
    double *u = calloc((size_t)m->nv, sizeof(double));
    dt2_sym_field s = {DT2_TENSOR_FACE3, S};
    int e;
    (void)state;
    assert_int_equal(dt2_aniso_poisson_field(m, &s, f, g, u), DT2_ERR_NOT_PSD);
    assert_non_null(strstr(dt2_last_error(), "not positive semidefinite"));
    assert_non_null(strstr(dt2_last_error(), "refusing"));
    dt2_hodge1_diag(m, H);
    for (e = 0; e < m->ne; e++) H[e] = -H[e];
    assert_int_equal(dt2_aniso_poisson(m, H, f, g, u), DT2_ERR_NOT_PSD);
    assert_non_null(strstr(dt2_last_error(), "not positive definite"));
    free(S); free(H); free(f); free(g); free(u); dt2_mesh_free(&m);
}

/* u = exp(x) sin(2y) + x y^2 for a constant anisotropic tensor: second order. */
static double poisson_err(int n)
{
    dt2_mesh *m = tu_mesh_disk(n, 0.2, 0, 9);
    const double a = 1.0, b = 0.3, c = 0.4;
    double *S = const_field(m, a, b, c), *f = malloc((size_t)m->nv * sizeof(double));
    double *g = malloc((size_t)m->nv * sizeof(double)), *u = malloc((size_t)m->nv * sizeof(double)), err = 0;
    dt2_sym_field s = {DT2_TENSOR_FACE3, S};
    int v;
    for (v = 0; v < m->nv; v++) {
        double x = m->pos[3 * v], y = m->pos[3 * v + 1], ex = exp(x);
        double uxx = ex * sin(2 * y), uxy = 2 * ex * cos(2 * y) + 2 * y, uyy = -4 * ex * sin(2 * y) + 2 * x;
        g[v] = ex * sin(2 * y) + x * y * y;
        f[v] = -(a * uxx + 2 * b * uxy + c * uyy);
    }
    assert_int_equal(dt2_aniso_poisson_field(m, &s, f, g, u), DT2_OK);
    for (v = 0; v < m->nv; v++) err = fmax(err, fabs(u[v] - g[v]));
    free(S); free(f); free(g); free(u); dt2_mesh_free(&m);
    return err;
}

static void test_poisson_constant_converges(void **state)
{
    double e1 = poisson_err(12), e2 = poisson_err(24);
    (void)state;
    assert_true(e2 < e1 && log(e1 / e2) / log(2.0) > 1.7);
}


/* Cross-checks with the tensor core (laplace.c): H^Kbar of d0 w (J Hess J) is minus
 * dt2_aniso_weights_cofhess_pl (J Hess J^t), and its constant case (errata
 * corrected) is the Galerkin weight of a constant tensor. */
static void test_tensor_core_agrees(void **state)
{
    dt2_mesh *m = tu_mesh_disk(8, 0.25, 0, 13);
    double *w = malloc((size_t)m->nv * sizeof(double)), *dw = malloc((size_t)m->ne * sizeof(double));
    double *H1 = malloc((size_t)m->ne * sizeof(double)), *H2 = malloc((size_t)m->ne * sizeof(double));
    double *ec = malloc((size_t)3 * m->ne * sizeof(double)), *S = const_field(m, 1.3, 0.35, 0.45), scale = 0;
    dt2_sym_field s = {DT2_TENSOR_FACE3, S};
    dt2_csr *D0 = dt2_d0(m);
    int v, e;
    (void)state;
    for (v = 0; v < m->nv; v++) w[v] = sin(2 * m->pos[3 * v]) * exp(m->pos[3 * v + 1]);
    dt2_csr_spmv(D0, w, dw);
    assert_int_equal(dt2_aniso_weights_cofhess_pl(m, w, H1), DT2_OK);
    assert_int_equal(dt2_hsigma_Kbar(m, dw, H2), DT2_OK);
    for (e = 0; e < m->ne; e++) scale = fmax(scale, fabs(H1[e]));
    for (e = 0; e < m->ne; e++) assert_true(fabs(H1[e] + H2[e]) < 1e-12 * scale);  /* opposite signs */
    for (e = 0; e < m->ne; e++) {
        const double *p0 = m->pos + 3 * m->ev[2 * e], *p1 = m->pos + 3 * m->ev[2 * e + 1];
        double t[2] = {(p1[0] - p0[0]) / m->len[e], (p1[1] - p0[1]) / m->len[e]}, n[2] = {-t[1], t[0]};
        double exx = 1.3 * t[0] * t[0] + 2 * 0.35 * t[0] * t[1] + 0.45 * t[1] * t[1];
        double eyy = 1.3 * n[0] * n[0] + 2 * 0.35 * n[0] * n[1] + 0.45 * n[1] * n[1];
        double exy = 1.3 * t[0] * n[0] + 0.35 * (t[0] * n[1] + t[1] * n[0]) + 0.45 * t[1] * n[1];
        ec[3 * e] = 0.5 * (exx + eyy); ec[3 * e + 1] = exy; ec[3 * e + 2] = 0.5 * (exx - eyy);
    }
    assert_int_equal(dt2_aniso_weights(m, &s, H1), DT2_OK);
    assert_int_equal(dt2_hsigma_const(m, ec, H2), DT2_OK);
    for (e = 0; e < m->ne; e++) assert_true(fabs(H1[e] - H2[e]) < 1e-11 * (1 + fabs(H1[e])));
    dt2_csr_free(&D0);
    free(w); free(dw); free(H1); free(H2); free(ec); free(S); dt2_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_identity_is_cotan),
        cmocka_unit_test(test_constant_tensor_vs_appendix_c),
        cmocka_unit_test(test_face2_matches_face3),
        cmocka_unit_test(test_kbar_quadratic_is_conjugated_hessian),
        cmocka_unit_test(test_linear_precision_kbar),
        cmocka_unit_test(test_ellipticity_report),
        cmocka_unit_test(test_poisson_refuses_non_psd),
        cmocka_unit_test(test_poisson_constant_converges),
        cmocka_unit_test(test_tensor_core_agrees),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
