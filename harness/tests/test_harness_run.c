/* test_harness_run.c: dt2h_run end to end: variants agree on a linear alpha, errors fall as h halves, rows. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "dt2h.h"
#include "dt2h_test.h"
#include "dt2h_testmesh.h"

static void run(const dt2h_case *c, const dt2_mesh *m, int mask, dt2h_row *rows, int *n)
{
    int st = dt2h_run(c, m, "test mesh", NULL, 3, 0.5, mask, rows, n);
    if (st != DT2_OK) print_error("%s\n", dt2h_last_error());
    assert_int_equal(st, DT2_OK);
}

/* A linear alpha has zero residual: full, mean and oracle give one omega. */
static void test_linear_alpha_variants_agree(void **state)
{
    (void)state;
    dt2h_case *c = test_case_load("cases/disk-blue.ini");
    dt2_mesh *m = NULL;
    assert_true(dt2_mesh_read("harness/tests/data/disk_h0.3.off", &m) >= 0);
    dt2h_row rows[3];
    int n = 0;
    run(c, m, 7, rows, &n);
    assert_int_equal(n, 3);
    static const char *const names[3] = {"full", "mean", "oracle"};
    for (int k = 0; k < 3; k++) {
        assert_string_equal(rows[k].variant, names[k]);
        assert_string_equal(rows[k].casename, "disk-blue");
        assert_string_equal(rows[k].family, "disk"); /* the case's domain by default */
        assert_int_equal(rows[k].level, 3);
        assert_int_equal(rows[k].nv, m->nv);
        assert_int_equal(rows[k].ne, m->ne);
        assert_int_equal(rows[k].nf, m->nf);
        assert_near(rows[k].t_load, 0.5, 0.0);
        assert_true(rows[k].t_factor > 0.0 && rows[k].t_solve >= 0.0);
        assert_true(rows[k].err.err_mass > 1e-4 && rows[k].err.err_mass < 0.1);
        assert_near(rows[k].err.err_mass, rows[2].err.err_mass, 1e-8 * rows[2].err.err_mass);
        assert_near(rows[k].err.err_l2, rows[2].err.err_l2, 1e-8 * rows[2].err.err_l2);
        assert_near(rows[k].err.err_edge_max, rows[2].err.err_edge_max, 1e-8);
    }
    assert_int_equal(rows[2].ngrown, 0); /* the oracle fits no patches */
    /* one variant alone gives the same numbers as within "all" */
    dt2h_row one;
    run(c, m, 1 << DT2_VARIANT_ORACLE, &one, &n);
    assert_int_equal(n, 1);
    assert_string_equal(one.variant, "oracle");
    assert_true(memcmp(&one.err, &rows[2].err, sizeof one.err) == 0);
    dt2_mesh_free(&m);
    dt2h_case_free(&c);
}

static void converges(const char *casefile, dt2_mesh *coarse, dt2_mesh *fine)
{
    dt2h_case *c = test_case_load(casefile);
    dt2h_row r0[3], r1[3];
    int n0, n1;
    run(c, coarse, 7, r0, &n0);
    run(c, fine, 7, r1, &n1);
    assert_int_equal(n0, 3);
    assert_int_equal(n1, 3);
    double hr = r0[0].h_mean / r1[0].h_mean;
    assert_true(hr > 1.8 && hr < 2.2);
    for (int k = 0; k < 3; k++) {
        double rate = log(r0[k].err.err_mass / r1[k].err.err_mass) / log(hr);
        if (!(rate > 0.8)) print_error("%s %s: rate %.3f\n", casefile, r0[k].variant, rate);
        assert_true(rate > 0.8);
        assert_true(r1[k].err.err_l2 < r0[k].err.err_l2);
        assert_true(r1[k].err.err_edge_l2 < r0[k].err.err_edge_l2);
    }
    dt2h_case_free(&c);
}

static void test_errors_fall_with_h(void **state)
{
    (void)state;
    dt2_mesh *g0 = testmesh_grid(10, 0.2), *g1 = testmesh_grid(20, 0.2);
    converges("cases/disk-pink.ini", g0, g1);
    converges("cases/disk-green.ini", g0, g1);
    dt2_mesh_free(&g0);
    dt2_mesh_free(&g1);
    dt2_mesh *s0 = testmesh_icosphere(2), *s1 = testmesh_icosphere(3);
    converges("cases/sphere-blue.ini", s0, s1);
    dt2_mesh_free(&s0);
    dt2_mesh_free(&s1);
}

static void test_mismatch_refused(void **state)
{
    (void)state;
    dt2h_case *c = test_case_load("cases/sphere-pink.ini");
    dt2_mesh *g = testmesh_grid(4, 0.0);
    dt2h_row rows[3];
    int n = 5;
    dt2h_error_set_quiet(1);
    assert_true(dt2h_run(c, g, "grid.off", "x", -1, 0.0, 7, rows, &n) < 0);
    assert_int_equal(n, 0);
    assert_non_null(strstr(dt2h_last_error(), "mesh grid.off: vertex 0 is not on the unit sphere"));
    assert_true(dt2h_run(c, g, "grid.off", "x", -1, 0.0, 0, rows, &n) < 0);
    dt2h_error_set_quiet(0);
    dt2_mesh_free(&g);
    dt2h_case_free(&c);
}

int main(void)
{
    dt2_error_set_quiet(1);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_linear_alpha_variants_agree),
        cmocka_unit_test(test_errors_fall_with_h),
        cmocka_unit_test(test_mismatch_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
