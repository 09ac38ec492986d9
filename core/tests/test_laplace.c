/* test_laplace.c: App. C weights H^sigma == direct -int sigma(grad phi_i, grad phi_j); App. B d0^t M d0 == d0^t H d0; trace. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <cmocka.h>
#include "dt2.h"
#include "util_mesh.h"
#include "util_direct.h"

static dt2_mesh *mesh_k(int k)
{
    switch (k) {
    case 0: return tu_mesh_disk(6, 0.25, 0, 21);
    case 1: return tu_mesh_square(5, 0.2, 1, 22);
    case 2: return tu_mesh_paraboloid(5, 0.2, 0, 0.7, 23);
    default: return tu_mesh_icosphere(2, 0.2, 24);      /* closed */
    }
}
#define NMESH 4


/* max |A - B| / max |B| over A's and B's entries */
static double csr_rel_diff(const dt2_csr *A, const dt2_csr *B)
{
    dt2_csr *D = dt2_csr_add(1.0, A, -1.0, B);
    double mx = 0, sc = 0;
    int k;
    for (k = 0; k < D->p[D->nrow]; k++) mx = fmax(mx, fabs(D->x[k]));
    for (k = 0; k < B->p[B->nrow]; k++) sc = fmax(sc, fabs(B->x[k]));
    dt2_csr_free(&D);
    return mx / (sc > 0 ? sc : 1);
}

static dt2_csr *d0t_M_d0(const dt2_mesh *m, const dt2_csr *M)
{
    dt2_csr *D = dt2_d0(m), *Dt = dt2_csr_transpose(D), *MD = dt2_csr_multiply(M, D), *L = dt2_csr_multiply(Dt, MD);
    dt2_csr_free(&D); dt2_csr_free(&Dt); dt2_csr_free(&MD);
    return L;
}

/* H^Id == cotan weights (dec.c) == direct */
static void test_h_id(void **state)
{
    int k, e;
    (void)state;
    for (k = 0; k < NMESH; k++) {
        dt2_mesh *m = mesh_k(k);
        double *H = malloc(sizeof(double) * m->ne), *H0 = malloc(sizeof(double) * m->ne), *ec = calloc(3 * (size_t)m->ne, sizeof(double));
        for (e = 0; e < m->ne; e++) ec[3 * e] = 1;
        dt2_hsigma_id(m, H);
        dt2_hodge1_diag(m, H0);
        for (e = 0; e < m->ne; e++) {
            assert_true(fabs(H[e] - H0[e]) < 1e-12);
            assert_true(fabs(H[e] - td_h_const(m, e, ec)) < 1e-12);
        }
        free(H); free(H0); free(ec); dt2_mesh_free(&m);
    }
}

/* H^B, H^C (signs and theta_jil corrected), H^K, H^Kbar (sign corrected), H^mu vs direct */
static void test_h_closed_vs_direct(void **state)
{
    tu_rng r;
    int k, e;
    (void)state;
    tu_rng_seed(&r, 31);
    for (k = 0; k < NMESH; k++) {
        dt2_mesh *m = mesh_k(k);
        double *ec = tu_rng_vector(&r, 3 * m->ne), *w = tu_rng_vector(&r, m->ne), *mu = tu_rng_vector(&r, m->nf);
        double *H = malloc(sizeof(double) * m->ne), mx = 0, sc = 0;
        dt2_hsigma_const(m, ec, H);
        for (e = 0; e < m->ne; e++) { double d = td_h_const(m, e, ec); mx = fmax(mx, fabs(H[e] - d)); sc = fmax(sc, fabs(d)); }
        assert_true(mx < 1e-12 * sc);
        mx = sc = 0;
        dt2_hsigma_K(m, w, H);
        for (e = 0; e < m->ne; e++) { double d = td_h_dirac(m, e, w, 0); mx = fmax(mx, fabs(H[e] - d)); sc = fmax(sc, fabs(d)); }
        assert_true(sc > 0.1 && mx < 1e-12 * sc);
        mx = sc = 0;
        dt2_hsigma_Kbar(m, w, H);
        for (e = 0; e < m->ne; e++) { double d = td_h_dirac(m, e, w, 1); mx = fmax(mx, fabs(H[e] - d)); sc = fmax(sc, fabs(d)); }
        assert_true(sc > 0.1 && mx < 1e-12 * sc);
        mx = sc = 0;
        dt2_hsigma_mu(m, mu, H);
        for (e = 0; e < m->ne; e++) { double d = td_h_mu(m, e, mu); mx = fmax(mx, fabs(H[e] - d)); sc = fmax(sc, fabs(d)); }
        assert_true(sc > 0.1 && mx < 1e-12 * sc);
        free(ec); free(w); free(mu); free(H); dt2_mesh_free(&m);
    }
}

/* The printed H^B (App. C) is the negative of the direct value: pins the sign erratum. */
static void test_h_b_printed_sign(void **state)
{
    dt2_mesh *m = mesh_k(0);
    double *ec = calloc(3 * (size_t)m->ne, sizeof(double)), H;
    int e, n = 0;
    (void)state;
    for (e = 0; e < m->ne; e++) ec[3 * e + 1] = 1;          /* sigma = B in every edge frame */
    for (e = 0; e < m->ne; e++) {
        int fk = m->ef[2 * e], fl = m->ef[2 * e + 1];
        double ci, cj, pi, pj, printed;
        if (fk < 0 || fl < 0) continue;
        ci = m->cot[3 * fk + (m->ec[2 * e] + 1) % 3]; cj = m->cot[3 * fk + (m->ec[2 * e] + 2) % 3];
        pj = m->cot[3 * fl + (m->ec[2 * e + 1] + 1) % 3]; pi = m->cot[3 * fl + (m->ec[2 * e + 1] + 2) % 3];
        printed = (ci - cj) / (2 * (ci + cj)) + (pj - pi) / (2 * (pi + pj));   /* theta_jik read as theta_jil */
        H = td_h_const(m, e, ec);
        if (fabs(H) < 1e-3) continue;
        assert_true(fabs(H + printed) < 1e-12);
        n++;
    }
    assert_true(n > 10);
    free(ec); dt2_mesh_free(&m);
}

/* App. B: d0^t M^sigma d0 == d0^t H^sigma d0 for Id, K(w), Kbar(w) (every mesh), a constant tensor
 * (planar meshes, coefficients rotated into each frame), and mu (antisymmetric form). */
static void test_app_b(void **state)
{
    tu_rng r;
    int k, e, f;
    (void)state;
    tu_rng_seed(&r, 41);
    for (k = 0; k < NMESH; k++) {
        dt2_mesh *m = mesh_k(k);
        double *w = tu_rng_vector(&r, m->ne), *mu = tu_rng_vector(&r, m->nf), *H = malloc(sizeof(double) * m->ne);
        dt2_csr *M, *L1, *L2;
        M = dt2_mass1(m); L1 = d0t_M_d0(m, M); dt2_hsigma_id(m, H); L2 = dt2_delta_sigma(m, H, 0);
        assert_true(csr_rel_diff(L1, L2) < 1e-12);
        dt2_csr_free(&M); dt2_csr_free(&L1); dt2_csr_free(&L2);
        M = dt2_pairing_K(m, w); L1 = d0t_M_d0(m, M); dt2_hsigma_K(m, w, H); L2 = dt2_delta_sigma(m, H, 0);
        assert_true(csr_rel_diff(L1, L2) < 1e-12);
        dt2_csr_free(&M); dt2_csr_free(&L1); dt2_csr_free(&L2);
        M = dt2_pairing_Kbar(m, w); L1 = d0t_M_d0(m, M); dt2_hsigma_Kbar(m, w, H); L2 = dt2_delta_sigma(m, H, 0);
        assert_true(csr_rel_diff(L1, L2) < 1e-12);
        for (e = 0; e < m->ne; e++) H[e] = -H[e];           /* the printed +T/l^2 fails */
        dt2_csr_free(&L2); L2 = dt2_delta_sigma(m, H, 0);
        assert_true(csr_rel_diff(L1, L2) > 0.5);
        dt2_csr_free(&M); dt2_csr_free(&L1); dt2_csr_free(&L2);
        M = dt2_pairing_mu(m, mu); L1 = d0t_M_d0(m, M); dt2_hsigma_mu(m, mu, H); L2 = dt2_delta_sigma(m, H, 1);
        assert_true(csr_rel_diff(L1, L2) < 1e-12);
        dt2_csr_free(&M); dt2_csr_free(&L1); dt2_csr_free(&L2);
        if (m->planar) {                                    /* S = [[1.3, 0.4], [0.4, -0.2]] everywhere */
            double S11 = 1.3, S12 = 0.4, S22 = -0.2, *ec = malloc(sizeof(double) * 3 * m->ne), *fc = malloc(sizeof(double) * 3 * m->nf);
            for (e = 0; e < m->ne + m->nf; e++) {
                int isf = e >= m->ne, id = isf ? e - m->ne : e;
                const double *a = m->pos + 3 * (isf ? m->fv[3 * id] : m->ev[2 * id]);
                const double *b = m->pos + 3 * (isf ? m->fv[3 * id + 1] : m->ev[2 * id + 1]);
                double ux = b[0] - a[0], uy = b[1] - a[1], L = hypot(ux, uy), c2, s2, bb, cc, *o = isf ? fc + 3 * id : ec + 3 * id;
                ux /= L; uy /= L; c2 = ux * ux - uy * uy; s2 = 2 * ux * uy;
                bb = S12; cc = 0.5 * (S11 - S22);              /* R^t S R in the frame at angle theta */
                o[0] = 0.5 * (S11 + S22); o[1] = bb * c2 - cc * s2; o[2] = cc * c2 + bb * s2;
            }
            M = dt2_pairing_const(m, ec, fc); L1 = d0t_M_d0(m, M); dt2_hsigma_const(m, ec, H); L2 = dt2_delta_sigma(m, H, 0);
            assert_true(csr_rel_diff(L1, L2) < 1e-12);
            dt2_csr_free(&M); dt2_csr_free(&L1); dt2_csr_free(&L2); free(ec); free(fc);
        }
        (void)f;
        free(w); free(mu); free(H); dt2_mesh_free(&m);
    }
}

/* Sec. 5.3: the discrete trace of K(omega) vanishes for co-exact omega = (M^Id)^-1 d1^t g (closed
 * mesh: everywhere; disk: at interior vertices) and not for exact omega = d0 f. */
static void test_trace(void **state)
{
    tu_rng r;
    int k, i;
    (void)state;
    tu_rng_seed(&r, 51);
    for (k = 0; k < NMESH; k++) {
        dt2_mesh *m = mesh_k(k);
        double *g = tu_rng_vector(&r, m->nf), *fz = tu_rng_vector(&r, m->nv), *b = malloc(sizeof(double) * m->ne), *w = malloc(sizeof(double) * m->ne);
        double *tr = malloc(sizeof(double) * m->nv), mx = 0, mx2 = 0, sc = 0;
        dt2_csr *M = dt2_mass1(m), *D1 = dt2_d1(m), *D1t = dt2_csr_transpose(D1), *D0 = dt2_d0(m);
        dt2_chol *C = NULL;
        assert_int_equal(dt2_chol_factor(M, &C), DT2_OK);
        dt2_csr_spmv(D1t, g, b);
        dt2_chol_solve(C, 1, b, w);
        dt2_trace_K(m, w, tr);
        for (i = 0; i < m->ne; i++) sc = fmax(sc, fabs(w[i]));
        for (i = 0; i < m->nv; i++) if (!m->vbnd[i]) mx = fmax(mx, fabs(tr[i]));
        assert_true(mx < 1e-12 * sc);
        dt2_csr_spmv(D0, fz, w);
        dt2_trace_K(m, w, tr);
        for (i = 0; i < m->nv; i++) if (!m->vbnd[i]) mx2 = fmax(mx2, fabs(tr[i]));
        assert_true(mx2 > 1e-2);
        dt2_chol_free(&C); dt2_csr_free(&M); dt2_csr_free(&D1); dt2_csr_free(&D1t); dt2_csr_free(&D0);
        free(g); free(fz); free(b); free(w); free(tr); dt2_mesh_free(&m);
    }
}

/* Mean-tensor trace: alpha = x dx + y dy has K = I (trace 2), alpha = y dx + x dy
 * has K = B (traceless); the fits are exact for linear forms, so the discrete
 * trace is 2 star0 and 0 at every vertex, boundary included. */
static void test_trace_mean(void **state)
{
    int k, i, e;
    (void)state;
    for (k = 0; k < NMESH; k++) {
        dt2_mesh *m = mesh_k(k);
        double *a = malloc(sizeof(double) * m->ne), *tr = malloc(sizeof(double) * m->nv);
        double *s0 = malloc(sizeof(double) * m->nv), err = 0.0, err2 = 0.0;
        dt2_tensor *T = NULL;
        if (!m->planar) { free(a); free(tr); free(s0); dt2_mesh_free(&m); continue; }
        dt2_star0(m, s0);
        for (e = 0; e < m->ne; e++) {            /* exact edge integrals of x dx + y dy */
            const double *p = m->pos + 3 * m->ev[2 * e], *q = m->pos + 3 * m->ev[2 * e + 1];
            a[e] = 0.5 * (q[0] * q[0] - p[0] * p[0] + q[1] * q[1] - p[1] * p[1]);
        }
        assert_true(dt2_tensor_new(m, a, NULL, &T) >= 0);
        assert_int_equal(dt2_trace_mean(m, T, tr), DT2_OK);
        for (i = 0; i < m->nv; i++) err = fmax(err, fabs(tr[i] - 2.0 * s0[i]) / s0[i]);
        assert_true(err < 1e-10);
        dt2_tensor_free(&T);
        for (e = 0; e < m->ne; e++) {            /* y dx + x dy = d(xy) */
            const double *p = m->pos + 3 * m->ev[2 * e], *q = m->pos + 3 * m->ev[2 * e + 1];
            a[e] = q[0] * q[1] - p[0] * p[1];
        }
        assert_true(dt2_tensor_new(m, a, NULL, &T) >= 0);
        dt2_trace_mean(m, T, tr);
        for (i = 0; i < m->nv; i++) err2 = fmax(err2, fabs(tr[i]) / s0[i]);
        assert_true(err2 < 1e-10);
        dt2_tensor_free(&T);
        free(a); free(tr); free(s0); dt2_mesh_free(&m);
    }
    assert_int_equal(dt2_trace_mean(NULL, NULL, NULL), DT2_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_h_id),
        cmocka_unit_test(test_h_closed_vs_direct),
        cmocka_unit_test(test_h_b_printed_sign),
        cmocka_unit_test(test_app_b),
        cmocka_unit_test(test_trace),
        cmocka_unit_test(test_trace_mean),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
