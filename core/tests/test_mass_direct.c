/* test_mass_direct.c: dt2_mass1 fills the CSR pattern directly; bitwise equal to the triplet assembly it replaced. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "dt2.h"
#include "util_mesh.h"

/* The former assembly, kept here as the reference: local Whitney mass matrices
 * from the cotangents (see dec.c), nine triplets per face, duplicates summed by
 * dt2_csr_from_triplet in insertion order. */
static double gg(const double *ct, int a, int b)
{
    if (a == b) return 0.5 * (ct[(a + 1) % 3] + ct[(a + 2) % 3]);
    return -0.5 * ct[3 - a - b];
}

static dt2_csr *mass1_triplets(const dt2_mesh *m)
{
    dt2_triplet *T = dt2_triplet_new(m->ne, m->ne, 9 * m->nf);
    assert_non_null(T);
    for (int f = 0; f < m->nf; f++) {
        const double *ct = m->cot + 3 * f;
        double Ml[9];
        for (int c = 0; c < 3; c++)
            for (int d = c; d < 3; d++) {
                int p = (c + 1) % 3, q = (c + 2) % 3, r = (d + 1) % 3, s = (d + 2) % 3;
#define I2(a, b) ((a) == (b) ? 2.0 / 12.0 : 1.0 / 12.0)
                double v = I2(p, r) * gg(ct, q, s) - I2(p, s) * gg(ct, q, r)
                         - I2(q, r) * gg(ct, p, s) + I2(q, s) * gg(ct, p, r);
#undef I2
                Ml[3 * c + d] = Ml[3 * d + c] = v * m->fsgn[3 * f + c] * m->fsgn[3 * f + d];
            }
        for (int c = 0; c < 3; c++)
            for (int d = 0; d < 3; d++) dt2_triplet_add(T, m->fe[3 * f + c], m->fe[3 * f + d], Ml[3 * c + d]);
    }
    dt2_csr *M = dt2_csr_from_triplet(T);
    dt2_triplet_free(&T);
    return M;
}

static void check_bitwise(dt2_mesh *m)
{
    assert_non_null(m);
    dt2_csr *A = dt2_mass1(m), *B = mass1_triplets(m);
    assert_non_null(A);
    assert_non_null(B);
    assert_int_equal(A->nrow, B->nrow);
    assert_int_equal(A->ncol, B->ncol);
    assert_memory_equal(A->p, B->p, (size_t)(A->nrow + 1) * sizeof(int));
    assert_memory_equal(A->j, B->j, (size_t)A->p[A->nrow] * sizeof(int));
    assert_memory_equal(A->x, B->x, (size_t)A->p[A->nrow] * sizeof(double)); /* signed zeros too */
    for (int r = 0; r < A->nrow; r++)                                        /* sorted, no repeats */
        for (int q = A->p[r] + 1; q < A->p[r + 1]; q++) assert_true(A->j[q - 1] < A->j[q]);
    dt2_csr_free(&A);
    dt2_csr_free(&B);
    dt2_mesh_free(&m);
}

/* right-angled grid (exact zero cotangents), jittered and obtuse disks, curved
 * surfaces, a closed icosphere */
static void test_mass1_bitwise(void **state)
{
    (void)state;
    check_bitwise(tu_mesh_square(6, 0.0, 0, 1));
    check_bitwise(tu_mesh_square(9, 0.3, 1, 2));
    check_bitwise(tu_mesh_disk(24, 0.25, 0, 71));
    check_bitwise(tu_mesh_disk(6, 0.25, 1, 2));
    check_bitwise(tu_mesh_paraboloid(10, 0.2, 0, 0.7, 5));
    check_bitwise(tu_mesh_sphere_cap(10, 0.2, 1, 0.8, 6));
    check_bitwise(tu_mesh_icosphere(2, 0.1, 7));
}

/* a grid big enough (235k edges) for M^Id's value array to be a big block (>= 8 MB: 2 MB-aligned
 * huge pages, util.c dt2_alloc_big): still bitwise the triplet assembly */
static void test_mass1_big_block(void **state)
{
    (void)state;
    dt2_mesh *m = tu_mesh_square(280, 0.3, 1, 3);
    assert_non_null(m);
    dt2_csr *A = dt2_mass1(m);
    assert_non_null(A);
    assert_true((size_t)A->p[A->nrow] * sizeof(double) >= ((size_t)8 << 20));
    assert_int_equal((uintptr_t)A->x % ((uintptr_t)2 << 20), 0);
    dt2_csr_free(&A);
    check_bitwise(m);
}

/* one triangle: 3 x 3 dense; NULL mesh refused */
static void test_mass1_small_and_null(void **state)
{
    (void)state;
    static const double pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    static const int fv[3] = {0, 1, 2};
    dt2_mesh *m = tu_mesh_from_arrays("tri", 3, pos, 1, fv);
    assert_non_null(m);
    dt2_csr *A = dt2_mass1(m);
    assert_non_null(A);
    assert_int_equal(A->p[3], 9);
    dt2_csr_free(&A);
    check_bitwise(m);
    assert_null(dt2_mass1(NULL));
    /* two faces on the same three vertices (a closed "pillow"): every row meets its other two
     * edges in both faces, and holds each once */
    static const double pos3[9] = {0, 0, 0, 1, 0, 0, 0, 1, 1};   /* off the plane z = 0: a surface */
    static const int fv2[6] = {0, 1, 2, 0, 2, 1};
    dt2_mesh *p = tu_mesh_from_arrays("pillow", 3, pos3, 2, fv2);
    dt2_csr *B = dt2_mass1(p);
    assert_non_null(B);
    assert_int_equal(B->p[3], 9);
    dt2_csr_free(&B);
    check_bitwise(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mass1_bitwise),
        cmocka_unit_test(test_mass1_small_and_null),
        cmocka_unit_test(test_mass1_big_block),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
