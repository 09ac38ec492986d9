/* test_threads.c: the covariant operator R = M^K(alpha) - 1/2 M^(d1 alpha) is bitwise the same for 1 and 2 threads. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#include "dt2.h"
#include "util_mesh.h"

static void operator_with_threads(const dt2_mesh *m, const double *alpha, int nthreads, dt2_csr **R, int *ngrown)
{
    dt2_cov *c = NULL;
#ifdef _OPENMP
    omp_set_num_threads(nthreads);
#else
    (void)nthreads;
#endif
    assert_true(dt2_cov_new(m, &c) >= 0);
    assert_true(dt2_cov_operator(c, alpha, DT2_VARIANT_FULL, NULL, R) >= 0);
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
    for (k = 0; k < 2; k++) {
        dt2_mesh *m = k == 0 ? tu_mesh_disk(24, 0.25, 0, 71) : tu_mesh_paraboloid(20, 0.2, 0, 0.7, 72);
        tu_rng r;
        double *alpha;
        dt2_csr *R1 = NULL, *R2 = NULL;
        int g1, g2;
        tu_rng_seed(&r, 73);
        alpha = tu_rng_vector(&r, m->ne);
        operator_with_threads(m, alpha, 1, &R1, &g1);
        operator_with_threads(m, alpha, 2, &R2, &g2);
        assert_int_equal(g1, g2);
        assert_int_equal(R1->p[m->ne], R2->p[m->ne]);
        assert_memory_equal(R1->j, R2->j, sizeof(int) * (size_t)R1->p[m->ne]);
        assert_memory_equal(R1->x, R2->x, sizeof(double) * (size_t)R1->p[m->ne]);
        dt2_csr_free(&R1); dt2_csr_free(&R2);
        free(alpha);
        dt2_mesh_free(&m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_thread_count_invariance),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
