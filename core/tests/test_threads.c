/* test_threads.c: the covariant operator R = M^K(alpha) - 1/2 M^(d1 alpha), direct (two passes or one) and prepared,
 * is bitwise the same for 1 and 2 threads;
 * the supernodal CHOLMOD solve is bitwise the same whatever the caller's OpenBLAS thread count (and that count is
 * restored); an error raised inside the parallel pass reaches the caller's thread with its status and message. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#include "dt2.h"
#include "util_mesh.h"

/* R of alpha on nthreads threads, how: 0 the two passes, 1 prepared, 2 the one pass */
static void operator_with_threads(const dt2_mesh *m, const double *alpha, int nthreads, int how, dt2_csr **R,
                                  int *ngrown)
{
    dt2_cov *c = NULL;
#ifdef _OPENMP
    omp_set_num_threads(nthreads);
#else
    (void)nthreads;
#endif
    assert_true(dt2_cov_new(m, &c) >= 0);
    if (how == 1) {   /* segments of 4096 patches, built and applied in any thread order */
        assert_true(dt2_cov_prepare(c, NULL) >= 0);
        assert_true(dt2_cov_operator_prepared(c, alpha, DT2_VARIANT_FULL, R) >= 0);
    } else if (how == 2) {   /* the groups' entries written by whichever thread made them */
        assert_true(dt2_cov_operator_alpha(c, alpha, tu_opts(DT2_VARIANT_FULL), R) >= 0);
    } else assert_true(tu_operator(c, m, alpha, DT2_VARIANT_FULL, R) >= 0);
    *ngrown = dt2_cov_timings(c)->ngrown;
    dt2_cov_free(&c);
}

static void test_thread_count_invariance(void **state)
{
    int k;
    (void)state;
#ifndef _OPENMP
    skip();
#endif
    for (k = 0; k < 6; k++) {   /* k = 2, 3: the prepared operator (3 has several segments); 4, 5: the one pass */
        dt2_mesh *m = k == 0 || k == 4 ? tu_mesh_disk(24, 0.25, 0, 71)
                    : k == 1 || k == 2 || k == 5 ? tu_mesh_paraboloid(20, 0.2, 0, 0.7, 72) : tu_mesh_disk(60, 0.25, 0, 74);
        int how = k >= 4 ? 2 : k >= 2;
        tu_rng r;
        double *alpha;
        dt2_csr *R1 = NULL, *R2 = NULL;
        int g1, g2;
        tu_rng_seed(&r, 73);
        if (k == 3) assert_true(m->ne > 2 * 4096 && m->nf > 4096);   /* DT2_PREP_SEG patches per segment */
        alpha = tu_rng_vector(&r, m->ne);
        operator_with_threads(m, alpha, 1, how, &R1, &g1);
        operator_with_threads(m, alpha, 2, how, &R2, &g2);
        assert_int_equal(g1, g2);
        assert_int_equal(R1->p[m->ne], R2->p[m->ne]);
        assert_memory_equal(R1->j, R2->j, sizeof(int) * (size_t)R1->p[m->ne]);
        assert_memory_equal(R1->x, R2->x, sizeof(double) * (size_t)R1->p[m->ne]);
        dt2_csr_free(&R1); dt2_csr_free(&R2);
        free(alpha);
        dt2_mesh_free(&m);
    }
}

extern void openblas_set_num_threads(int n) __attribute__((weak));
extern int openblas_get_num_threads(void) __attribute__((weak));

static void test_chol_blas_thread_invariance(void **state)
{
    dt2_mesh *m = tu_mesh_square(205, 0.2, 0, 5);   /* 126k edges: supernodal */
    dt2_csr *M;
    double *b, *x[3];
    tu_rng r;
    int k;
    (void)state;
    if (!openblas_set_num_threads || !openblas_get_num_threads) skip();
    assert_non_null(m);
    assert_int_equal(dt2_chol_variant(m->ne), DT2_CHOL_SUPERNODAL);   /* the BLAS path */
    M = dt2_mass1(m);
    assert_non_null(M);
    tu_rng_seed(&r, 11);
    b = tu_rng_vector(&r, m->ne);
    for (k = 0; k < 3; k++) {
        dt2_chol *C = NULL;
        openblas_set_num_threads(k + 1);
        x[k] = malloc(sizeof(double) * (size_t)m->ne);
        assert_non_null(x[k]);
        assert_int_equal(dt2_chol_factor(M, &C), DT2_OK);
        assert_int_equal(openblas_get_num_threads(), k + 1);   /* the caller's setting restored */
        assert_int_equal(dt2_chol_solve(C, 1, b, x[k]), DT2_OK);
        assert_int_equal(openblas_get_num_threads(), k + 1);
        dt2_chol_free(&C);
        if (k > 0) assert_memory_equal(x[0], x[k], sizeof(double) * (size_t)m->ne);
    }
    openblas_set_num_threads(1);
    for (k = 0; k < 3; k++) free(x[k]);
    free(b);
    dt2_csr_free(&M);
    dt2_mesh_free(&m);
}

/* What the handler saw: calls, last status and message, and whether every call
 * ran on the caller's thread outside any parallel region. */
typedef struct { int calls, status, on_caller; char msg[DT2_MSG_MAX]; } seen_t;

static void record(int status, const char *file, int line, const char *msg, void *data)
{
    seen_t *s = data;
    (void)file; (void)line;
    s->calls++;
    s->status = status;
    snprintf(s->msg, sizeof s->msg, "%s", msg);
#ifdef _OPENMP
    if (omp_in_parallel() || omp_get_thread_num() != 0) s->on_caller = 0;
#endif
}

/* Force the fit of edge patch e to fail (test_fail_edge) inside the parallel
 * first pass, on 1 and 2 threads, with a stale message already recorded: the
 * caller gets DT2_ERR_NUMERIC, the message naming edge e, in its own context,
 * and its handler runs once on its thread.  Same through dt2_cov_derivative. */
static void test_error_in_parallel_pass(void **state)
{
    dt2_mesh *m = tu_mesh_disk(24, 0.25, 0, 74);
    tu_rng r;
    double *alpha, *w;
    dt2_cov *c = NULL;
    int nt, k;
    (void)state;
    tu_rng_seed(&r, 75);
    alpha = tu_rng_vector(&r, m->ne);
    w = malloc(sizeof(double) * (size_t)m->ne);
    assert_true(dt2_cov_new(m, &c) >= 0);
    for (nt = 1; nt <= 2; nt++)
        for (k = 0; k < 4; k++) {
            int e = k * (m->ne - 1) / 3;                  /* first, inner and last chunks */
            dt2_common cm = DT2_COMMON_INIT, *prev;
            dt2_tensor_opts o = DT2_TENSOR_OPTS_INIT;
            dt2_tensor *T = (dt2_tensor *)&cm;            /* must come back NULL */
            seen_t seen = {0, 0, 1, ""};
            char want[64];
#ifdef _OPENMP
            omp_set_num_threads(nt);
#endif
            snprintf(want, sizeof want, "edge %d: forced failure", e);
            o.test_fail_edge = e;
            cm.handler = record;
            cm.handler_data = &seen;
            prev = dt2_common_attach(&cm);
            DT2_ERROR(DT2_ERR_IO, "a stale message");
            seen.calls = 0;
            assert_int_equal(dt2_tensor_new(m, alpha, &o, &T), DT2_ERR_NUMERIC);
            assert_null(T);
            assert_int_equal(cm.status, DT2_ERR_NUMERIC);
            assert_non_null(strstr(cm.msg, want));
            assert_string_equal(dt2_last_error(), cm.msg);
            assert_int_equal(seen.calls, 1);
            assert_int_equal(seen.status, DT2_ERR_NUMERIC);
            assert_string_equal(seen.msg, cm.msg);
            assert_true(seen.on_caller);
            assert_int_equal(dt2_cov_derivative(c, alpha, alpha, &o, NULL, w), DT2_ERR_NUMERIC);
            assert_non_null(strstr(dt2_last_error(), want));
            assert_int_equal(seen.calls, 2);
            dt2_common_attach(prev);
        }
    /* silent by default: no context attached, the record is still kept */
    {
        dt2_tensor_opts o = DT2_TENSOR_OPTS_INIT;
        dt2_tensor *T = NULL;
        o.test_fail_edge = 0;
        assert_int_equal(dt2_tensor_new(m, alpha, &o, &T), DT2_ERR_NUMERIC);
        assert_non_null(strstr(dt2_last_error(), "edge 0: forced failure"));
        assert_int_equal(dt2_last_status(), DT2_ERR_NUMERIC);
    }
    dt2_cov_free(&c);
    free(alpha); free(w);
    dt2_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_thread_count_invariance),
        cmocka_unit_test(test_chol_blas_thread_invariance),
        cmocka_unit_test(test_error_in_parallel_pass),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
