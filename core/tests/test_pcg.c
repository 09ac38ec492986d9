/* test_pcg.c: Jacobi-PCG on M^Id agrees with CHOLMOD to 1e-10 relative; dt2_cov with the PCG solver gives the direct omega. */
#include <math.h>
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

static double rel_inf(int n, const double *x, const double *y)
{
    double d = 0.0, s = 0.0;
    for (int i = 0; i < n; i++) d = fmax(d, fabs(x[i] - y[i])), s = fmax(s, fabs(y[i]));
    return s > 0 ? d / s : d;
}

static void test_pcg_matches_cholmod(void **state)
{
    (void)state;
    for (int k = 0; k < 3; k++) {
        dt2_mesh *m = k == 0 ? tu_mesh_disk(24, 0.25, 0, 71)
                    : k == 1 ? tu_mesh_sphere_cap(16, 0.2, 1, 0.8, 6) : tu_mesh_icosphere(3, 0.1, 7);
        assert_non_null(m);
        dt2_csr *M = dt2_mass1(m);
        tu_rng r;
        tu_rng_seed(&r, 5 + k);
        double *b = tu_rng_vector(&r, m->ne), *x = malloc(sizeof(double) * m->ne), *y = malloc(sizeof(double) * m->ne);
        dt2_chol *C = NULL;
        int it = 0;
        assert_true(dt2_chol_factor(M, &C) >= 0);
        assert_true(dt2_chol_solve(C, 1, b, y) >= 0);
        assert_int_equal(dt2_pcg(M, b, DT2_PCG_RTOL, DT2_PCG_MAXIT, x, &it), DT2_OK);
        assert_true(it > 0 && it < 60);                    /* a mass matrix: few iterations */
        assert_true(rel_inf(m->ne, x, y) < 1e-10);
        /* too few iterations: a clear failure, not a silent approximation */
        assert_int_equal(dt2_pcg(M, b, DT2_PCG_RTOL, 2, x, &it), DT2_ERR_NUMERIC);
        assert_non_null(strstr(dt2_last_error(), "no convergence"));
        dt2_chol_free(&C);
        free(b), free(x), free(y);
        dt2_csr_free(&M);
        dt2_mesh_free(&m);
    }
}

/* omega of dt2_cov_derivative: PCG solver vs direct, every variant-free path (full, mean) and the bracket */
static void test_cov_pcg_solver(void **state)
{
    (void)state;
    dt2_mesh *m = tu_mesh_paraboloid(14, 0.2, 0, 0.7, 5);
    dt2_cov *cd = NULL, *cp = NULL;
    tu_rng r;
    tu_rng_seed(&r, 11);
    double *a = tu_rng_vector(&r, m->ne), *b = tu_rng_vector(&r, m->ne);
    double *wd = malloc(sizeof(double) * m->ne), *wp = malloc(sizeof(double) * m->ne);
    assert_true(dt2_cov_new(m, &cd) >= 0);
    assert_true(dt2_cov_new_solver(m, DT2_SOLVER_PCG, 0, &cp) >= 0);
    assert_true(dt2_cov_timings(cp)->t_factor == 0.0);
    for (int v = DT2_VARIANT_FULL; v <= DT2_VARIANT_MEAN; v++) {
        dt2_tensor_opts o = DT2_TENSOR_OPTS_INIT;
        o.variant = v;
        assert_true(dt2_cov_derivative(cd, a, b, &o, NULL, wd) >= 0);
        assert_true(dt2_cov_derivative(cp, a, b, &o, NULL, wp) >= 0);
        assert_true(rel_inf(m->ne, wp, wd) < 1e-10);
    }
    dt2_cov_free(&cp);
    assert_int_equal(dt2_cov_new_solver(m, 7, 0, &cp), DT2_ERR_ARG);
    assert_null(cp);
    dt2_cov_free(&cd);
    free(a), free(b), free(wd), free(wp);
    dt2_mesh_free(&m);
}

/* The rule by size: CHOLMOD below DT2_SOLVER_PCG_MIN edges, PCG from there on, whatever the solve count */
static void test_solver_rule(void **state)
{
    (void)state;
    assert_int_equal(dt2_solver_choose(4000, 3), DT2_SOLVER_DIRECT);
    assert_int_equal(dt2_solver_choose(DT2_SOLVER_PCG_MIN - 1, 1), DT2_SOLVER_DIRECT);
    assert_int_equal(dt2_solver_choose(DT2_SOLVER_PCG_MIN, 40), DT2_SOLVER_PCG);
    assert_int_equal(dt2_solver_choose(300000, 13), DT2_SOLVER_PCG);
    assert_int_equal(dt2_solver_from_name("pcg"), DT2_SOLVER_PCG);
    assert_int_equal(dt2_solver_from_name("auto"), DT2_SOLVER_AUTO);
    assert_int_equal(dt2_solver_from_name("cg"), -1);
}

static void set_threads(int n)
{
#ifdef _OPENMP
    omp_set_num_threads(n);
#else
    (void)n;
#endif
}

/* Block PCG: column c bitwise the single solve of b_c, and the same bits on 1, 2 and 3 threads (the
 * reductions are summed in fixed chunks) and for k = 2, 4, 5, 8, 16 (literal and generic column loops,
 * the SSE2 and the AVX-512 pass over A); a mesh of > 8 chunks of 4096 rows, so the passes run in
 * parallel; a zero right-hand side gives x = 0; in place (x = b) the same. */
static void test_pcg_block_bitwise(void **state)
{
    (void)state;
    dt2_mesh *m = tu_mesh_disk(150, 0.25, 0, 17);
    assert_non_null(m);
    dt2_csr *M = dt2_mass1(m);
    int n = m->ne, k = 5;
    assert_true(n > 8 * 4096);
    tu_rng r;
    tu_rng_seed(&r, 3);
    double *b[5], *x[5], *ref[5], *x1 = malloc(sizeof(double) * n);
    for (int c = 0; c < k; c++) {
        b[c] = tu_rng_vector(&r, n), x[c] = malloc(sizeof(double) * n), ref[c] = malloc(sizeof(double) * n);
        for (int i = 0; i < n; i++) b[c][i] *= 1.0 + c;   /* columns of different scales */
    }
    memset(b[3], 0, sizeof(double) * n);
    for (int t = 1; t <= 3; t++) {
        int it = 0;
        set_threads(t);
        assert_int_equal(dt2_pcg_block(M, k, (const double *const *)b, DT2_PCG_RTOL, DT2_PCG_MAXIT, x, &it), DT2_OK);
        assert_true(it > 0 && it < 60);
        for (int c = 0; c < k; c++) {
            if (t == 1) memcpy(ref[c], x[c], sizeof(double) * n);
            else assert_memory_equal(x[c], ref[c], sizeof(double) * n);   /* thread count: same bits */
        }
        for (int c = 0; c < k; c++) {
            assert_int_equal(dt2_pcg(M, b[c], DT2_PCG_RTOL, DT2_PCG_MAXIT, x1, NULL), DT2_OK);
            assert_memory_equal(x1, ref[c], sizeof(double) * n);           /* block = single, bitwise */
        }
    }
    set_threads(2);
    {   /* the steps with k a literal (pcg.c), k >= 4 by the AVX-512 pass over A where the CPU has it:
         * the same bits as the single solves (k = 1, the SSE2 pass); b's columns repeated past 5 */
        const double *bk[16];
        double *xk[16];
        for (int c = 0; c < 16; c++) bk[c] = b[c % k], xk[c] = malloc(sizeof(double) * n), assert_non_null(xk[c]);
        for (int kk = 2; kk <= 16; kk *= 2) {
            assert_int_equal(dt2_pcg_block(M, kk, bk, DT2_PCG_RTOL, DT2_PCG_MAXIT, xk, NULL), DT2_OK);
            for (int c = 0; c < kk; c++) assert_memory_equal(xk[c], ref[c % k], sizeof(double) * n);
        }
        for (int c = 0; c < 16; c++) free(xk[c]);
    }
    for (int i = 0; i < n; i++) assert_true(ref[3][i] == 0.0);
    assert_int_equal(dt2_pcg_block(M, k, (const double *const *)b, DT2_PCG_RTOL, DT2_PCG_MAXIT, b, NULL), DT2_OK);
    for (int c = 0; c < k; c++) assert_memory_equal(b[c], ref[c], sizeof(double) * n);   /* in place */
    assert_int_equal(dt2_pcg_block(M, 0, (const double *const *)b, DT2_PCG_RTOL, DT2_PCG_MAXIT, x, NULL), DT2_ERR_ARG);
    assert_int_equal(dt2_pcg_block(M, DT2_PCG_BLOCK_MAX + 1, (const double *const *)b, DT2_PCG_RTOL, DT2_PCG_MAXIT, x,
                                   NULL), DT2_ERR_ARG);
    /* dt2_cov_solve_block: PCG context = the block, a factored one = dt2_cov_solve one by one */
    dt2_cov *cp = NULL, *cd = NULL;
    assert_true(dt2_cov_new_solver(m, DT2_SOLVER_PCG, 0, &cp) >= 0);
    assert_true(dt2_cov_new(m, &cd) >= 0);
    for (int c = 0; c < k; c++) tu_rng_seed(&r, 3), free(b[c]), b[c] = NULL;
    for (int c = 0; c < k; c++) {
        b[c] = tu_rng_vector(&r, n);
        for (int i = 0; i < n; i++) b[c][i] *= 1.0 + c;
    }
    memset(b[3], 0, sizeof(double) * n);
    assert_int_equal(dt2_cov_solve_block(cp, k, (const double *const *)b, x), DT2_OK);
    for (int c = 0; c < k; c++) assert_memory_equal(x[c], ref[c], sizeof(double) * n);
    assert_int_equal(dt2_cov_solve_block(cd, k, (const double *const *)b, x), DT2_OK);
    for (int c = 0; c < k; c++) {
        assert_int_equal(dt2_cov_solve(cd, b[c], x1), DT2_OK);
        assert_memory_equal(x1, x[c], sizeof(double) * n);
    }
    dt2_cov_free(&cp), dt2_cov_free(&cd);
    for (int c = 0; c < k; c++) free(b[c]), free(x[c]), free(ref[c]);
    free(x1);
    dt2_csr_free(&M);
    dt2_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pcg_matches_cholmod),
        cmocka_unit_test(test_cov_pcg_solver),
        cmocka_unit_test(test_solver_rule),
        cmocka_unit_test(test_pcg_block_bitwise),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
