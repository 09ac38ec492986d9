/* test_harness_run.c: dt2h_run end to end: variants agree on a linear alpha, errors fall as h halves, rows, regions. */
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
#include "util_mesh.h"

static void run(const dt2h_case *c, const dt2_mesh *m, int mask, dt2h_row *rows, int *n)
{
    int st = dt2h_run(c, m, "test mesh", NULL, 3, 0.5, mask, rows, n);
    if (st != DT2_OK) print_error("%s\n", dt2_last_error());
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
    dt2_mesh *g0 = tu_mesh_square2(10, 0.2, 1), *g1 = tu_mesh_square2(20, 0.2, 1);
    converges("cases/disk-pink.ini", g0, g1);
    converges("cases/disk-green.ini", g0, g1);
    dt2_mesh_free(&g0);
    dt2_mesh_free(&g1);
    dt2_mesh *s0 = tu_mesh_icosphere(2, 0.0, 1), *s1 = tu_mesh_icosphere(3, 0.0, 1);
    converges("cases/sphere-blue.ini", s0, s1);
    dt2_mesh_free(&s0);
    dt2_mesh_free(&s1);
}

static void test_mismatch_refused(void **state)
{
    (void)state;
    dt2h_case *c = test_case_load("cases/sphere-pink.ini");
    dt2_mesh *g = tu_mesh_square2(4, 0.0, 1);
    dt2h_row rows[3];
    int n = 5;
    assert_true(dt2h_run(c, g, "grid.off", "x", -1, 0.0, 7, rows, &n) < 0);
    assert_int_equal(n, 0);
    assert_non_null(strstr(dt2_last_error(), "mesh grid.off: vertex 0 is not on the unit sphere"));
    assert_true(dt2h_run(c, g, "grid.off", "x", -1, 0.0, 0, rows, &n) < 0);
    dt2_mesh_free(&g);
    dt2h_case_free(&c);
}

/* Brute force: distance from the centroid of f to the nearest boundary edge (planar). */
static double centroid_boundary_dist(const dt2_mesh *m, int f)
{
    double c[2] = {0.0, 0.0}, best = INFINITY;
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < 2; i++) c[i] += m->pos[3 * m->fv[3 * f + k] + i] / 3.0;
    for (int e = 0; e < m->ne; e++) {
        if (!m->ebnd[e]) continue;
        const double *a = m->pos + 3 * m->ev[2 * e], *b = m->pos + 3 * m->ev[2 * e + 1];
        double ux = b[0] - a[0], uy = b[1] - a[1], t = ((c[0] - a[0]) * ux + (c[1] - a[1]) * uy) / (ux * ux + uy * uy);
        t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
        best = fmin(best, hypot(c[0] - a[0] - t * ux, c[1] - a[1] - t * uy));
    }
    return best;
}

/* The regions: planar faces by the distance of their centroid to the boundary (the grid
 * search agrees with brute force, area_out adds up), sphere faces by the polar angle. */
static void test_regions_classify(void **state)
{
    (void)state;
    static const char *const planar[2] = {"harness/tests/data/disk_h0.3.off", "harness/tests/data/concave_h0.3.off"};
    static const double d[3] = {0.0, 0.1, 0.25};
    for (int p = 0; p < 2; p++) {
        dt2_mesh *m = NULL;
        assert_true(dt2_mesh_read(planar[p], &m) >= 0);
        unsigned char *in = malloc((size_t)m->nf);
        for (int k = 0; k < 3; k++) {
            int nin = -1, count = 0;
            double aout = -1.0, a = 0.0, atot = 0.0;
            assert_int_equal(dt2h_face_regions(m, 0, d[k], in, &nin, &aout), DT2_OK);
            for (int f = 0; f < m->nf; f++) {
                assert_int_equal(in[f], centroid_boundary_dist(m, f) >= d[k]);
                count += in[f];
                atot += m->area[f];
                if (!in[f]) a += m->area[f];
            }
            assert_int_equal(nin, count);
            assert_true(fabs(aout - a / atot) < 1e-14);
            if (k == 0) assert_int_equal(nin, m->nf);
            if (k > 0) assert_true(nin > 0 && nin < m->nf);
        }
        free(in);
        dt2_mesh_free(&m);
    }
    dt2_mesh *s = tu_mesh_icosphere(3, 0.0, 1);
    unsigned char *in = malloc((size_t)s->nf);
    int nin = 0;
    assert_int_equal(dt2h_face_regions(s, 1, 0.3, in, &nin, NULL), DT2_OK);
    for (int f = 0; f < s->nf; f++) {
        double c[3] = {0.0, 0.0, 0.0};
        for (int k = 0; k < 3; k++)
            for (int i = 0; i < 3; i++) c[i] += s->pos[3 * s->fv[3 * f + k] + i];
        double t = acos(c[2] / sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]));
        assert_int_equal(in[f], fmin(t, acos(-1.0) - t) >= 0.3);
    }
    assert_true(nin > 0 && nin < s->nf);
    assert_true(dt2h_face_regions(s, 1, -1.0, in, &nin, NULL) < 0);
    assert_true(dt2h_face_regions(s, 1, NAN, in, &nin, NULL) < 0);
    free(in);
    dt2_mesh_free(&s);
}

/* The restricted errors add up: with an empty boundary layer err_mass_in = err_mass, err_l2_in
 * = err_l2 (quadrature of |W(wh - we)|^2 against the M^Id norm), the outside is empty (NaN) and
 * share_out = 0; with a layer wider than the domain the roles swap; in between, both regions'
 * squared errors, weighted by the exact omega's squared norm on them, sum to the global one. */
static void test_region_errors_add_up(void **state)
{
    (void)state;
    dt2h_case *c = test_case_load("cases/disk-pink.ini");
    dt2_mesh *m = NULL;
    assert_true(dt2_mesh_read("harness/tests/data/disk_h0.3.off", &m) >= 0);
    dt2h_opts o;
    dt2h_opts_default(&o);
    assert_true(o.layer == DT2H_LAYER_D && o.cap == DT2H_POLE_CAP);
    dt2h_row r0[3], r1[3], r2[3];
    int n = 0;
    o.layer = 0.0;
    assert_int_equal(dt2h_run_opts(c, m, "disk", NULL, 0, 0.0, 3, &o, r0, &n), DT2_OK);
    o.layer = 10.0;
    assert_int_equal(dt2h_run_opts(c, m, "disk", NULL, 0, 0.0, 3, &o, r1, &n), DT2_OK);
    assert_int_equal(dt2h_run_opts(c, m, "disk", NULL, 0, 0.0, 3, NULL, r2, &n), DT2_OK);
    for (int k = 0; k < 2; k++) {
        const dt2h_errors *e = &r0[k].err;
        assert_int_equal(r0[k].nf_in, m->nf);
        assert_true(fabs(e->err_mass_in - e->err_mass) < 1e-12 * e->err_mass);
        assert_true(fabs(e->err_l2_in - e->err_l2) < 1e-12 * e->err_l2);
        assert_true(isnan(e->err_mass_out) && isnan(e->err_l2_out) && e->share_out == 0.0);
        assert_true(r0[k].area_out == 0.0 && r0[k].region_r == 0.0);
        e = &r1[k].err;
        assert_int_equal(r1[k].nf_in, 0);
        assert_true(fabs(e->err_mass_out - e->err_mass) < 1e-12 * e->err_mass);
        assert_true(isnan(e->err_mass_in) && e->share_out == 1.0 && r1[k].area_out == 1.0);
        e = &r2[k].err;
        assert_true(r2[k].region_r == DT2H_LAYER_D && r2[k].nf_in > 0 && r2[k].nf_in < m->nf);
        assert_true(e->share_out > 0.0 && e->share_out < 1.0);
        /* err_in^2 W_in + err_out^2 W_out = err^2 (W_in + W_out), W_* the exact squared norms:
         * two unknowns W_in/W and W_out/W = 1 - W_in/W, so solve and check they are in (0, 1) */
        double a = e->err_mass_in * e->err_mass_in, b = e->err_mass_out * e->err_mass_out,
               g = e->err_mass * e->err_mass, win = (g - b) / (a - b);
        assert_true(win > 0.0 && win < 1.0);
        assert_true(fabs(e->share_out - (1.0 - win) * b / g) < 1e-10);
    }
    dt2_mesh_free(&m);
    dt2h_case_free(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_linear_alpha_variants_agree),
        cmocka_unit_test(test_errors_fall_with_h),
        cmocka_unit_test(test_mismatch_refused),
        cmocka_unit_test(test_regions_classify),
        cmocka_unit_test(test_region_errors_add_up),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
