/* test_trace.c: integral curves (trace.c): a constant field on a planar mesh gives straight
 * lines to round-off that stop on the boundary; a rotation field gives closed curves (planar disk
 * and a sphere's rotation about z); step / length limits, zero fields and bad arguments. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "util_mesh.h"

#define PI 3.14159265358979323846
#define MAXP 20000

/* Exact edge integrals: constant form c.dx (kind 0) or the rotation -y dx + x dy (kind 1,
 * exact along a straight segment p -> q: p_x q_y - p_y q_x). */
static double *form(const dt2_mesh *m, int kind, const double c[3])
{
    double *a = malloc(m->ne * sizeof(double));
    for (int e = 0; e < m->ne; e++) {
        const double *p = m->pos + 3 * m->ev[2 * e], *q = m->pos + 3 * m->ev[2 * e + 1];
        a[e] = kind == 0 ? c[0] * (q[0] - p[0]) + c[1] * (q[1] - p[1]) + c[2] * (q[2] - p[2])
                         : p[0] * q[1] - p[1] * q[0];
    }
    return a;
}

/* The face whose barycenter is closest to x. */
static int nearest_face(const dt2_mesh *m, const double x[3])
{
    int best = 0;
    double bd = 1e300;
    for (int f = 0; f < m->nf; f++) {
        double d = 0;
        for (int k = 0; k < 3; k++) {
            double c = (m->pos[3 * m->fv[3 * f] + k] + m->pos[3 * m->fv[3 * f + 1] + k] + m->pos[3 * m->fv[3 * f + 2] + k]) / 3 - x[k];
            d += c * c;
        }
        if (d < bd) bd = d, best = f;
    }
    return best;
}

static const double bc[3] = {1.0 / 3, 1.0 / 3, 1.0 / 3};

static void test_constant_straight(void **state)
{
    (void)state;
    dt2_mesh *m = tu_mesh_square(12, 0.3, 0, 5);
    double c[3] = {0.8, 0.35, 0}, *a = form(m, 0, c), *pts = malloc(3 * MAXP * sizeof(double));
    double x0[3] = {0.5, 0.5, 0}, u[3];
    int f0 = nearest_face(m, x0), n, why, *pf = malloc(MAXP * sizeof(int));
    dt2_trace_opts o;
    dt2_trace_opts_default(&o);
    o.step = 0.01; o.max_length = 10;
    for (int dir = -1; dir <= 1; dir += 2) {
        o.direction = dir;
        assert_int_equal(dt2_trace(m, a, f0, bc, &o, MAXP, pts, pf, &n, &why), DT2_OK);
        assert_int_equal(why, DT2_TRACE_BOUNDARY);
        assert_true(n > 20);
        double nc = hypot(c[0], c[1]);
        u[0] = c[0] / nc; u[1] = c[1] / nc;
        for (int i = 0; i < n; i++) {      /* distance to the line through the seed along c */
            double dx = pts[3 * i] - pts[0], dy = pts[3 * i + 1] - pts[1];
            assert_true(fabs(dx * u[1] - dy * u[0]) < 1e-12);
            assert_true(dir * (dx * u[0] + dy * u[1]) >= -1e-12);   /* monotone along +-c */
        }
        const double *e = pts + 3 * (n - 1);   /* ends on the square's boundary */
        double db = fmin(fmin(e[0], 1 - e[0]), fmin(e[1], 1 - e[1]));
        assert_true(fabs(db) < 1e-9);
    }
    free(a); free(pts); free(pf);
    dt2_mesh_free(&m);
}

static void test_rotation_closes(void **state)
{
    (void)state;
    dt2_mesh *m = tu_mesh_disk(24, 0.25, 0, 9);
    double *a = form(m, 1, NULL), *pts = malloc(3 * MAXP * sizeof(double));
    double x0[3] = {0.5, 0.1, 0};
    int f0 = nearest_face(m, x0), n, why;
    dt2_trace_opts o;
    dt2_trace_opts_default(&o);
    o.step = 0.004; o.max_length = 20;
    assert_int_equal(dt2_trace(m, a, f0, bc, &o, MAXP, pts, NULL, &n, &why), DT2_OK);
    assert_int_equal(why, DT2_TRACE_CLOSED);
    double r0 = hypot(pts[0], pts[1]), dev = 0, len = 0;
    for (int i = 0; i < n; i++) dev = fmax(dev, fabs(hypot(pts[3 * i], pts[3 * i + 1]) - r0));
    for (int i = 1; i < n; i++) len += hypot(pts[3 * i] - pts[3 * i - 3], pts[3 * i + 1] - pts[3 * i - 2]);
    print_message("rotation (disk): r0 = %.4f, max |r - r0| = %.2e, length / (2 pi r0) = %.5f, %d points\n",
                  r0, dev, len / (2 * PI * r0), n);
    assert_true(dev < 0.002 * r0);
    assert_true(fabs(len / (2 * PI * r0) - 1) < 0.002);
    free(a); free(pts);
    dt2_mesh_free(&m);
}

static void test_sphere_rotation_closes(void **state)
{
    (void)state;
    dt2_mesh *m = tu_mesh_icosphere(4, 0.0, 3);
    double *a = form(m, 1, NULL), *pts = malloc(3 * MAXP * sizeof(double));
    double x0[3] = {0.8, 0.0, 0.6};
    int f0 = nearest_face(m, x0), n, why;
    dt2_trace_opts o;
    dt2_trace_opts_default(&o);
    o.step = 0.01; o.max_length = 30;
    assert_int_equal(dt2_trace(m, a, f0, bc, &o, MAXP, pts, NULL, &n, &why), DT2_OK);
    assert_int_equal(why, DT2_TRACE_CLOSED);
    double z0 = pts[2], dev = 0;
    for (int i = 0; i < n; i++) dev = fmax(dev, fabs(pts[3 * i + 2] - z0));   /* a circle of latitude */
    print_message("rotation (sphere): z0 = %.4f, max |z - z0| = %.2e, %d points\n", z0, dev, n);
    assert_true(dev < 0.005);
    free(a); free(pts);
    dt2_mesh_free(&m);
}

static void test_limits(void **state)
{
    (void)state;
    dt2_mesh *m = tu_mesh_disk(10, 0.2, 0, 2);
    double *a = form(m, 1, NULL), *z = calloc(m->ne, sizeof(double)), *pts = malloc(3 * MAXP * sizeof(double));
    double x0[3] = {0.5, 0.0, 0};
    int f0 = nearest_face(m, x0), n, why;
    dt2_trace_opts o;
    dt2_trace_opts_default(&o);
    o.step = 0.01; o.max_length = 100; o.stop_closed = 0;
    o.max_steps = 50;                              /* a closed orbit without stop: the step limit */
    assert_int_equal(dt2_trace(m, a, f0, bc, &o, MAXP, pts, NULL, &n, &why), DT2_OK);
    assert_int_equal(why, DT2_TRACE_STEPS);
    assert_true(n <= 51);
    o.max_steps = 100000; o.max_length = 0.3;       /* the length limit */
    assert_int_equal(dt2_trace(m, a, f0, bc, &o, MAXP, pts, NULL, &n, &why), DT2_OK);
    assert_int_equal(why, DT2_TRACE_LENGTH);
    o.max_length = 1000;                            /* the point capacity */
    assert_int_equal(dt2_trace(m, a, f0, bc, &o, 40, pts, NULL, &n, &why), DT2_OK);
    assert_int_equal(why, DT2_TRACE_STEPS);
    assert_int_equal(n, 40);
    assert_int_equal(dt2_trace(m, z, f0, bc, &o, MAXP, pts, NULL, &n, &why), DT2_OK);
    assert_int_equal(why, DT2_TRACE_ZERO);
    assert_int_equal(n, 1);
    double bad[3] = {0.5, 0.6, -0.1};
    assert_int_equal(dt2_trace(m, a, f0, bad, &o, MAXP, pts, NULL, &n, &why), DT2_ERR_ARG);
    assert_int_equal(dt2_trace(m, a, m->nf, bc, &o, MAXP, pts, NULL, &n, &why), DT2_ERR_ARG);
    o.step = 0;
    assert_int_equal(dt2_trace(m, a, f0, bc, &o, MAXP, pts, NULL, &n, &why), DT2_ERR_ARG);
    free(a); free(z); free(pts);
    dt2_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_constant_straight),
        cmocka_unit_test(test_rotation_closes),
        cmocka_unit_test(test_sphere_rotation_closes),
        cmocka_unit_test(test_limits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
