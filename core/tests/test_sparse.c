/* test_sparse.c: triplet/CSR algebra against dense references, CHOLMOD wrapper (analysis reuse,
 * shared factors), error funnel. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "util_mesh.h"

/* Random sparse matrix (density ~p) as CSR, and its dense copy (row-major). */
static dt2_csr *rand_csr(int nr, int nc, double p, tu_rng *r, double *D)
{
    dt2_triplet *T = dt2_triplet_new(nr, nc, 1);   /* tiny nmax: exercises growth */
    dt2_csr *A;
    int i, j;
    assert_non_null(T);
    if (D) memset(D, 0, (size_t)nr * nc * sizeof(double));
    for (i = 0; i < nr; i++)
        for (j = 0; j < nc; j++)
            if (tu_rng_uniform(r) < p) {
                double x = tu_rng_range(r, -1, 1), y = tu_rng_range(r, -1, 1);
                assert_int_equal(dt2_triplet_add(T, i, j, x), DT2_OK);
                assert_int_equal(dt2_triplet_add(T, i, j, y), DT2_OK); /* duplicate: summed */
                if (D) D[i * nc + j] += x + y;
            }
    A = dt2_csr_from_triplet(T);
    dt2_triplet_free(&T);
    assert_null(T);
    assert_non_null(A);
    return A;
}

static void assert_csr_valid(const dt2_csr *A)
{
    int i, k;
    assert_int_equal(A->p[0], 0);
    for (i = 0; i < A->nrow; i++) {
        assert_true(A->p[i] <= A->p[i + 1]);
        for (k = A->p[i]; k < A->p[i + 1]; k++) {
            assert_true(A->j[k] >= 0 && A->j[k] < A->ncol);
            if (k > A->p[i]) assert_true(A->j[k - 1] < A->j[k]);   /* sorted, no duplicates */
        }
    }
}

static void assert_csr_dense(const dt2_csr *A, const double *D, double tol)
{
    int i, j;
    assert_csr_valid(A);
    for (i = 0; i < A->nrow; i++)
        for (j = 0; j < A->ncol; j++)
            assert_true(fabs(dt2_csr_get(A, i, j) - D[i * A->ncol + j]) <= tol);
}

static void test_triplet_to_csr(void **state)
{
    dt2_triplet *T = dt2_triplet_new(3, 4, 2);
    dt2_csr *A, *At;
    (void)state;
    assert_int_equal(dt2_triplet_add(T, 2, 3, 1.5), DT2_OK);
    assert_int_equal(dt2_triplet_add(T, 0, 1, 2.0), DT2_OK);
    assert_int_equal(dt2_triplet_add(T, 2, 0, -1.0), DT2_OK);
    assert_int_equal(dt2_triplet_add(T, 2, 3, 0.5), DT2_OK);
    assert_int_equal(dt2_triplet_add(T, 1, 2, 0.0), DT2_OK);   /* explicit zero is kept */
    assert_int_equal(dt2_triplet_add(T, 3, 0, 1.0), DT2_ERR_ARG);
    assert_int_equal(dt2_triplet_add(T, 0, -1, 1.0), DT2_ERR_ARG);
    assert_int_equal(T->nz, 5);
    A = dt2_csr_from_triplet(T);
    assert_csr_valid(A);
    assert_int_equal(A->p[3], 4);
    assert_int_equal(A->p[2] - A->p[1], 1);
    assert_true(dt2_csr_get(A, 2, 3) == 2.0);
    assert_true(dt2_csr_get(A, 0, 1) == 2.0);
    assert_true(dt2_csr_get(A, 2, 0) == -1.0);
    assert_true(dt2_csr_get(A, 1, 1) == 0.0);
    assert_true(dt2_csr_get(A, 7, 1) == 0.0);
    assert_null(dt2_csr_multiply(A, A));                 /* 3 x 4 times 3 x 4 */
    At = dt2_csr_transpose(A);
    assert_null(dt2_csr_add(1.0, A, 1.0, At));           /* 3 x 4 plus 4 x 3 */
    dt2_csr_free(&At);
    dt2_csr_free(&A); dt2_triplet_free(&T);
    assert_null(A); assert_null(T);
    dt2_csr_free(NULL); dt2_triplet_free(NULL); dt2_csr_free(&A);   /* NULL-safe */
}

static void test_ops_vs_dense(void **state)
{
    tu_rng r;
    int trial;
    (void)state;
    tu_rng_seed(&r, 7);
    for (trial = 0; trial < 20; trial++) {
        int n1 = 1 + (int)(tu_rng_uniform(&r) * 30), n2 = 1 + (int)(tu_rng_uniform(&r) * 30);
        int n3 = 1 + (int)(tu_rng_uniform(&r) * 30), i, j, k;
        double *A = malloc((size_t)n1 * n2 * sizeof(double)), *B = malloc((size_t)n2 * n3 * sizeof(double));
        double *C = calloc((size_t)n1 * n3, sizeof(double)), *At = malloc((size_t)n1 * n2 * sizeof(double));
        double *B2 = malloc((size_t)n2 * n3 * sizeof(double)), *S = malloc((size_t)n2 * n3 * sizeof(double));
        double *x = malloc((size_t)n2 * sizeof(double)), *y = malloc((size_t)n1 * sizeof(double));
        dt2_csr *sA = rand_csr(n1, n2, 0.2, &r, A), *sB = rand_csr(n2, n3, 0.3, &r, B);
        dt2_csr *sB2 = rand_csr(n2, n3, 0.3, &r, B2), *sC, *sAt, *sS, *sD;
        assert_csr_dense(sA, A, 0);
        for (i = 0; i < n1; i++)
            for (j = 0; j < n3; j++)
                for (k = 0; k < n2; k++) C[i * n3 + j] += A[i * n2 + k] * B[k * n3 + j];
        for (i = 0; i < n1; i++) for (j = 0; j < n2; j++) At[j * n1 + i] = A[i * n2 + j];
        for (i = 0; i < n2 * n3; i++) S[i] = 2.0 * B[i] - 0.5 * B2[i];
        sC = dt2_csr_multiply(sA, sB);
        sAt = dt2_csr_transpose(sA);
        sS = dt2_csr_add(2.0, sB, -0.5, sB2);
        assert_csr_dense(sC, C, 1e-14);
        assert_csr_dense(sAt, At, 0);
        assert_csr_dense(sS, S, 1e-15);
        for (k = 0; k < n2; k++) x[k] = tu_rng_range(&r, -1, 1);
        dt2_csr_spmv(sA, x, y);
        for (i = 0; i < n1; i++) {
            double s = 0;
            for (k = 0; k < n2; k++) s += A[i * n2 + k] * x[k];
            assert_true(fabs(s - y[i]) < 1e-14);
        }
        sD = dt2_csr_diag(n2, x);
        assert_csr_valid(sD);
        for (k = 0; k < n2; k++) assert_true(dt2_csr_get(sD, k, k) == x[k]);
        dt2_csr_free(&sA); dt2_csr_free(&sB); dt2_csr_free(&sB2); dt2_csr_free(&sC);
        dt2_csr_free(&sAt); dt2_csr_free(&sS); dt2_csr_free(&sD);
        free(A); free(B); free(C); free(At); free(B2); free(S); free(x); free(y);
    }
}

/* SPD A = B^t B + I: factor once, solve several right-hand sides. */
static void test_chol_solve(void **state)
{
    tu_rng r;
    int n = 200, nrhs = 3, k;
    dt2_csr *B, *Bt, *BtB, *I, *A;
    dt2_chol *C = NULL;
    double *ones = malloc((size_t)n * sizeof(double)), *x = malloc((size_t)n * nrhs * sizeof(double));
    double *b = malloc((size_t)n * nrhs * sizeof(double)), *y = malloc((size_t)n * nrhs * sizeof(double));
    (void)state;
    tu_rng_seed(&r, 11);
    B = rand_csr(n, n, 0.02, &r, NULL);
    Bt = dt2_csr_transpose(B);
    BtB = dt2_csr_multiply(Bt, B);
    for (k = 0; k < n; k++) ones[k] = 1.0;
    I = dt2_csr_diag(n, ones);
    A = dt2_csr_add(1.0, BtB, 1.0, I);
    for (k = 0; k < n * nrhs; k++) x[k] = tu_rng_range(&r, -1, 1);
    for (k = 0; k < nrhs; k++) dt2_csr_spmv(A, x + k * n, b + k * n);
    assert_int_equal(dt2_chol_factor(A, &C), DT2_OK);
    assert_int_equal(dt2_chol_solve(C, nrhs, b, y), DT2_OK);
    for (k = 0; k < n * nrhs; k++) assert_true(fabs(y[k] - x[k]) < 1e-10);
    assert_int_equal(dt2_chol_solve(C, 1, b + n, y), DT2_OK);   /* reuse the factor */
    for (k = 0; k < n; k++) assert_true(fabs(y[k] - x[n + k]) < 1e-10);
    dt2_chol_free(&C);
    assert_null(C);
    dt2_chol_free(&C); dt2_chol_free(NULL);
    dt2_csr_free(&B); dt2_csr_free(&Bt); dt2_csr_free(&BtB); dt2_csr_free(&I); dt2_csr_free(&A);
    free(ones); free(x); free(b); free(y);
}

/* Solve A x = b with a fresh factor and with one made like cands; the two bit for bit. */
static void chol_like_check(const dt2_csr *A, const dt2_chol *const *cands, int nc, dt2_chol **made)
{
    int n = A->nrow, k;
    dt2_chol *F = NULL;
    double *b = malloc((size_t)n * sizeof(double)), *y1 = malloc((size_t)n * sizeof(double));
    double *y2 = malloc((size_t)n * sizeof(double));
    for (k = 0; k < n; k++) b[k] = sin(0.37 * k) + 0.5;
    assert_int_equal(dt2_chol_factor(A, &F), DT2_OK);
    assert_int_equal(dt2_chol_factor_like(A, cands, nc, made), DT2_OK);
    assert_int_equal(dt2_chol_solve(F, 1, b, y1), DT2_OK);
    assert_int_equal(dt2_chol_solve(*made, 1, b, y2), DT2_OK);
    assert_memory_equal(y1, y2, (size_t)n * sizeof(double));
    dt2_chol_free(&F);
    free(b); free(y1); free(y2);
}

/* dt2_chol_factor_like: the analysis of a same-pattern factor is reused (simplicial and,
 * above the size rule, supernodal) with dt2_chol_factor's bits; another pattern is analysed
 * afresh; dt2_chol_share keeps a factor alive until its last free. */
static void test_chol_like(void **state)
{
    int sizes[2] = {30, 347}, t, k;                         /* 961 and 121104 unknowns */
    (void)state;
    for (t = 0; t < 2; t++) {
        dt2_mesh *m = tu_mesh_square(sizes[t], 0.2, 0, 5);
        dt2_csr *L = dt2_cotan_laplacian(m), *D, *A1, *A2, *A3;
        double *s0 = malloc((size_t)m->nv * sizeof(double));
        dt2_chol *C1 = NULL, *C2 = NULL, *C3 = NULL, *S;
        const dt2_chol *c[3] = {NULL, NULL, NULL};
        int *map = malloc((size_t)m->nv * sizeof(int));
        assert_int_equal(dt2_chol_variant(m->nv), t ? DT2_CHOL_SUPERNODAL : DT2_CHOL_LL);
        dt2_star0(m, s0);
        D = dt2_csr_diag(m->nv, s0);
        A1 = dt2_csr_add(1.0, D, 0.01, L);
        A2 = dt2_csr_add(1.0, D, 0.5, L);                   /* same pattern, other values */
        for (k = 0; k < m->nv; k++) map[k] = k - 1;          /* drop row 0: another pattern */
        A3 = dt2_csr_submatrix(A2, map, m->nv - 1);
        chol_like_check(A1, c, 0, &C1);
        c[1] = C1;
        chol_like_check(A2, c, 3, &C2);
        chol_like_check(A3, c, 3, &C3);
        S = dt2_chol_share(C2);
        dt2_chol_free(&C2);
        assert_null(C2);
        assert_int_equal(dt2_chol_solve(S, 1, s0, s0), DT2_OK);   /* still alive */
        assert_true(isfinite(s0[0]));
        dt2_chol_free(&S);
        assert_int_equal(dt2_chol_factor_like(A1, NULL, 1, &C2), DT2_ERR_ARG);
        assert_null(C2);
        dt2_chol_free(&C1); dt2_chol_free(&C3);
        dt2_csr_free(&L); dt2_csr_free(&D); dt2_csr_free(&A1); dt2_csr_free(&A2); dt2_csr_free(&A3);
        free(s0); free(map); dt2_mesh_free(&m);
    }
}

static void test_chol_not_spd(void **state)
{
    double d[4] = {2.0, 1.0, -1.0, 3.0};
    dt2_csr *A = dt2_csr_diag(4, d), *R;
    dt2_chol *C = (dt2_chol *)&d;   /* must be reset to NULL */
    dt2_triplet *T = dt2_triplet_new(2, 3, 1);
    (void)state;
    assert_int_equal(dt2_chol_factor(A, &C), DT2_ERR_NUMERIC);
    assert_null(C);
    assert_non_null(strstr(dt2_last_error(), "not positive definite"));
    dt2_triplet_add(T, 0, 0, 1.0);
    R = dt2_csr_from_triplet(T);
    assert_int_equal(dt2_chol_factor(R, &C), DT2_ERR_ARG);           /* not square */
    assert_int_equal(dt2_chol_factor(NULL, &C), DT2_ERR_ARG);
    dt2_csr_free(&A); dt2_csr_free(&R); dt2_triplet_free(&T);
}

static void test_error_funnel(void **state)
{
    (void)state;
    assert_int_equal(DT2_ERROR(DT2_ERR_PARSE, "thing %d went %s", 3, "wrong"), DT2_ERR_PARSE);
    assert_string_equal(dt2_last_error(), "thing 3 went wrong");
    assert_int_equal(DT2_ERROR(DT2_WARN_UNUSED_VERTEX, "just a warning"), DT2_WARN_UNUSED_VERTEX);
    assert_string_equal(dt2_last_error(), "just a warning");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_triplet_to_csr),
        cmocka_unit_test(test_ops_vs_dense),
        cmocka_unit_test(test_chol_solve),
        cmocka_unit_test(test_chol_like),
        cmocka_unit_test(test_chol_not_spd),
        cmocka_unit_test(test_error_funnel),
    };
    return cmocka_run_group_tests_name("sparse", tests, NULL, NULL);
}
