/* test_harness_fields.c: symbolic nabla_beta alpha and the exact tensor G against finite differences (plane and sphere). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include <matheval.h>
#include "dt2h.h"
#include "dt2h_test.h"

static const char *const planar[] = {"cases/disk-blue.ini", "cases/disk-pink.ini",
                                     "cases/disk-yellow.ini", "cases/disk-green.ini",
                                     "cases/concave-blue.ini", "cases/fig1-pink.ini",
                                     "harness/tests/data/good_comments.ini"};
static const char *const spherical[] = {"cases/sphere-blue.ini", "cases/sphere-pink.ini",
                                        "cases/sphere-yellow.ini"};

/* A spherical field with phi dependence and non-vanishing components at the
 * samples (omega unknown: parsed without the check). */
static const char generic_sphere[] =
    "[case]\nname = g\ndomain = sphere\nframe = spherical\nlabel = l\ncolor = c\n"
    "[alpha]\ntheta = cos(phi)*sin(theta)^2 + 0.3\nphi = sin(2*phi)*sin(theta) + cos(theta)\n"
    "[beta]\ntheta = sin(phi) + 0.5\nphi = cos(theta)*cos(phi) - 0.2\n"
    "[omega]\ntheta = 0\nphi = 0\n";
static const char generic_plane[] =
    "[case]\nname = g\ndomain = disk\nframe = cartesian\nlabel = l\ncolor = c\n"
    "[alpha]\nx = exp(x)*sin(3*y) + x^3*y\ny = cos(x*y) - y^2\n"
    "[beta]\nx = 1 + y^2\ny = sin(x) - 0.4\n"
    "[omega]\nx = 0\ny = 0\n";


static void planar_fd(const dt2h_case *c)
{
    double pts[2 * DT2H_MAX_SAMPLES];
    int n = dt2h_case_samples(c, pts);
    assert_true(n >= 30);
    for (int i = 0; i < n; i++) {
        const double *q = pts + 2 * i;
        double be[2], w[2], fd[2], h = 1e-3;
        dt2h_eval(c, DT2H_BETA, q, be);
        dt2h_covariant(c, q, w);
        /* d/ds alpha(q + s beta) */
        double vals[4][2], s[4] = {2 * h, h, -h, -2 * h};
        for (int k = 0; k < 4; k++) {
            double p[2] = {q[0] + s[k] * be[0], q[1] + s[k] * be[1]};
            dt2h_eval(c, DT2H_ALPHA, p, vals[k]);
        }
        for (int a = 0; a < 2; a++)
            fd[a] = (-vals[0][a] + 8 * vals[1][a] - 8 * vals[2][a] + vals[3][a]) / (12 * h);
        for (int a = 0; a < 2; a++) assert_near(w[a], fd[a], 1e-8 * (1 + fabs(fd[a])));
        /* G beta = nabla_beta alpha, and G has no z row/column */
        double x[3] = {q[0], q[1], 0.0}, G[9], bv[3] = {be[0], be[1], 0.0};
        dt2h_oracle_grad(x, G, (void *)c);
        for (int a = 0; a < 3; a++) {
            double gb = G[3 * a] * bv[0] + G[3 * a + 1] * bv[1] + G[3 * a + 2] * bv[2];
            assert_near(gb, a < 2 ? w[a] : 0.0, 1e-12 * (1 + fabs(gb)));
        }
        assert_true(G[2] == 0.0 && G[5] == 0.0 && G[8] == 0.0 && G[6] == 0.0 && G[7] == 0.0);
    }
}

static void test_planar_symbolic_vs_fd(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof planar / sizeof planar[0]; i++) {
        dt2h_case *c = test_case_load(planar[i]);
        planar_fd(c);
        dt2h_case_free(&c);
    }
    dt2h_case *c = test_case_from_text(generic_plane);
    planar_fd(c);
    dt2h_case_free(&c);
}

static void proj(const double x[3], double v[3])
{
    double d = v[0] * x[0] + v[1] * x[1] + v[2] * x[2];
    for (int i = 0; i < 3; i++) v[i] -= d * x[i];
}

/* Levi-Civita derivative of the embedded sphere, independently of the frame
 * formulas: P_x d/ds alpha(normalize(x + s u)) at s = 0. */
static void embedded_fd(const dt2h_case *c, const double x[3], const double u[3], double out[3])
{
    dt2h_field_ctx F = {c, DT2H_ALPHA};
    const double h = 1e-3, s[4] = {2 * h, h, -h, -2 * h}, wt[4] = {-1, 8, -8, 1};
    for (int i = 0; i < 3; i++) out[i] = 0.0;
    for (int k = 0; k < 4; k++) {
        double y[3], r = 0.0, v[3];
        for (int i = 0; i < 3; i++) y[i] = x[i] + s[k] * u[i], r += y[i] * y[i];
        r = sqrt(r);
        for (int i = 0; i < 3; i++) y[i] /= r;
        dt2h_field_ambient(y, v, &F);
        for (int i = 0; i < 3; i++) out[i] += wt[k] * v[i] / (12 * h);
    }
    proj(x, out);
}

static void sphere_fd(const dt2h_case *c)
{
    double pts[2 * DT2H_MAX_SAMPLES];
    int n = dt2h_case_samples(c, pts);
    assert_true(n >= 30);
    for (int i = 0; i < n; i++) {
        const double *q = pts + 2 * i;
        double e0[3], e1[3], x[3], be[2], w[2], bv[3], wv[3], fd[3], G[9];
        dt2h_frame_vectors(DT2H_SPHERICAL, q, e0, e1);
        x[0] = sin(q[0]) * cos(q[1]), x[1] = sin(q[0]) * sin(q[1]), x[2] = cos(q[0]);
        /* the frame is orthonormal and tangent, and dt2h_coords inverts it */
        double qq[2];
        dt2h_coords(DT2H_SPHERICAL, x, qq);
        assert_near(qq[0], q[0], 1e-13);
        assert_near(cos(qq[1]), cos(q[1]), 1e-13);
        assert_near(sin(qq[1]), sin(q[1]), 1e-13);
        double d00 = 0, d11 = 0, d01 = 0, d0x = 0, d1x = 0;
        for (int k = 0; k < 3; k++) {
            d00 += e0[k] * e0[k], d11 += e1[k] * e1[k], d01 += e0[k] * e1[k];
            d0x += e0[k] * x[k], d1x += e1[k] * x[k];
        }
        assert_near(d00, 1, 1e-14);
        assert_near(d11, 1, 1e-14);
        assert_near(d01, 0, 1e-14);
        assert_near(d0x, 0, 1e-14);
        assert_near(d1x, 0, 1e-14);
        /* e_theta points south: along d/dtheta of the position */
        assert_near(e0[2], -sin(q[0]), 1e-14);

        dt2h_eval(c, DT2H_BETA, q, be);
        dt2h_covariant(c, q, w);
        for (int k = 0; k < 3; k++) bv[k] = be[0] * e0[k] + be[1] * e1[k];
        for (int k = 0; k < 3; k++) wv[k] = w[0] * e0[k] + w[1] * e1[k];
        embedded_fd(c, x, bv, fd);
        for (int k = 0; k < 3; k++) assert_near(wv[k], fd[k], 1e-8);
        /* G u = nabla_u alpha for any tangent u; G x = 0 (tangent columns) */
        dt2h_oracle_grad(x, G, (void *)c);
        double u[3];
        for (int k = 0; k < 3; k++) u[k] = 0.6 * e0[k] - 1.3 * e1[k];
        embedded_fd(c, x, u, fd);
        for (int a = 0; a < 3; a++) {
            double gu = 0, gx = 0, gb = 0;
            for (int b = 0; b < 3; b++)
                gu += G[3 * a + b] * u[b], gx += G[3 * a + b] * x[b], gb += G[3 * a + b] * bv[b];
            assert_near(gu, fd[a], 1e-8);
            assert_near(gx, 0.0, 1e-13);
            assert_near(gb, wv[a], 1e-12);
        }
        /* off the sphere the same (evaluated at x/|x|) */
        double x2[3] = {2 * x[0], 2 * x[1], 2 * x[2]}, G2[9];
        dt2h_oracle_grad(x2, G2, (void *)c);
        for (int k = 0; k < 9; k++) assert_near(G2[k], G[k], 1e-13);
    }
}

static void test_sphere_symbolic_vs_fd(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof spherical / sizeof spherical[0]; i++) {
        dt2h_case *c = test_case_load(spherical[i]);
        sphere_fd(c);
        dt2h_case_free(&c);
    }
    dt2h_case *c = test_case_from_text(generic_sphere);
    sphere_fd(c);
    dt2h_case_free(&c);
}

/* The closed form against hand-computed values (sphere pink, Fig. 7). */
static void test_sphere_formula_values(void **state)
{
    (void)state;
    /* alpha = a e_t + b e_p, beta = e_p: the Christoffel terms alone */
    double t = 0.7, al[2] = {2.0, 3.0}, D[4] = {0, 0, 0, 0}, be[2] = {0.0, 1.0}, w[2];
    dt2h_sphere_covariant(t, al, D, be, w);
    assert_near(w[0], -3.0 * cos(t) / sin(t), 1e-14);
    assert_near(w[1], 2.0 * cos(t) / sin(t), 1e-14);
    /* beta = e_t: plain theta derivatives */
    double D2[4] = {1.5, 7.0, -2.5, 9.0}, be2[2] = {1.0, 0.0};
    dt2h_sphere_covariant(t, al, D2, be2, w);
    assert_near(w[0], 1.5, 1e-15);
    assert_near(w[1], -2.5, 1e-15);
}

/* Near a pole the oracle stays finite for the Fig. 7 fields. */
static void test_oracle_at_pole(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof spherical / sizeof spherical[0]; i++) {
        dt2h_case *c = test_case_load(spherical[i]);
        const double xs[2][3] = {{0, 0, 1}, {0, 0, -1}};
        for (int k = 0; k < 2; k++) {
            double G[9];
            dt2h_oracle_grad(xs[k], G, c);
            for (int j = 0; j < 9; j++) assert_true(isfinite(G[j]));
        }
        dt2h_case_free(&c);
    }
}

/* dt2h_eval / dt2h_eval_dalpha (only the variables an expression uses passed, constants
 * evaluated once) give the doubles of libmatheval called with both frame variables. */
static void expr_check(const dt2h_case *c)
{
    double pts[2 * DT2H_CHECK_MAXPTS];
    int n = dt2h_case_check_points(c, pts), nconst = 0;
    char *names[2] = {(char *)dt2h_frame_var(c->frame, 0), (char *)dt2h_frame_var(c->frame, 1)};
    for (int f = 0; f < 3; f++)
        for (int k = 0; k < 2; k++) nconst += c->ex[f][k].nvar == 0;
    assert_true(nconst <= 6);
    for (int i = 0; i < n; i++) {
        double *q = pts + 2 * i, v[2], D[4];
        for (int f = 0; f < 3; f++) {
            dt2h_eval(c, f, q, v);
            for (int k = 0; k < 2; k++) {
                double ref = evaluator_evaluate(c->ev[f][k], 2, names, q);
                assert_memory_equal(&v[k], &ref, sizeof ref);
            }
        }
        dt2h_eval_dalpha(c, q, D);
        for (int a = 0; a < 2; a++)
            for (int b = 0; b < 2; b++) {
                double ref = evaluator_evaluate(c->dalpha[a][b], 2, names, q);
                assert_memory_equal(&D[2 * a + b], &ref, sizeof ref);
            }
    }
}

static void test_prepared_expressions(void **state)
{
    (void)state;
    static const char *const more[] = {"cases/sphere-blue.ini", "cases/disk-green.ini"};
    for (size_t i = 0; i < sizeof planar / sizeof *planar + sizeof spherical / sizeof *spherical; i++) {
        size_t np = sizeof planar / sizeof *planar;
        dt2h_case *c = test_case_load(i < np ? planar[i] : spherical[i - np]);
        expr_check(c);
        dt2h_case_free(&c);
    }
    dt2h_case *g = test_case_from_text(generic_sphere);
    expr_check(g);
    assert_int_equal(g->ex[DT2H_ALPHA][0].nvar, 2);
    assert_int_equal(g->ex[DT2H_BETA][0].nvar, 1);
    assert_string_equal(g->ex[DT2H_BETA][0].names[0], "phi");
    assert_int_equal(g->ex[DT2H_OMEGA][0].nvar, 0);
    dt2h_case_free(&g);
    g = test_case_from_text(generic_plane);
    expr_check(g);
    dt2h_case_free(&g);
    /* constants: beta = dx of disk-green, the derivatives of its phi component 0 in sphere-blue */
    g = test_case_load(more[1]);
    assert_int_equal(g->ex[DT2H_BETA][0].nvar, 0);
    assert_true(g->ex[DT2H_BETA][0].cst == 1.0);
    dt2h_case_free(&g);
    g = test_case_load(more[0]);
    assert_int_equal(g->dex[1][0].nvar, 0);
    assert_int_equal(g->dex[1][1].nvar, 0);
    assert_int_equal(g->dex[0][1].nvar, 1); /* libmatheval keeps (0*theta)*cos(2*theta): not folded */
    assert_int_equal(g->dex[0][0].nvar, 1);
    assert_string_equal(g->dex[0][0].names[0], "theta");
    dt2h_case_free(&g);
    /* the same text evaluated once per point: alpha = omega in disk-blue (beta = x dx + y dy:
     * the variables themselves); both components of alpha and omega in sphere-yellow */
    g = test_case_load("cases/disk-blue.ini");
    assert_true(g->ex[DT2H_BETA][0].ident && g->ex[DT2H_BETA][1].ident && !g->ex[DT2H_ALPHA][0].ident);
    assert_int_equal(g->ex[DT2H_OMEGA][0].same, 0);
    assert_int_equal(g->ex[DT2H_OMEGA][1].same, 1);
    assert_int_equal(g->ex[DT2H_BETA][0].same, 2);
    dt2h_case_free(&g);
    g = test_case_load("cases/sphere-yellow.ini");
    assert_int_equal(g->ex[DT2H_ALPHA][1].same, 0);
    assert_int_equal(g->ex[DT2H_OMEGA][1].same, 4);
    assert_int_equal(g->dex[1][0].same, 6);
    assert_int_equal(g->dex[1][1].same, 7);
    assert_int_equal(g->dex[0][1].same, 7);
    dt2h_case_free(&g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_planar_symbolic_vs_fd),
        cmocka_unit_test(test_sphere_symbolic_vs_fd),
        cmocka_unit_test(test_sphere_formula_values),
        cmocka_unit_test(test_oracle_at_pole),
        cmocka_unit_test(test_prepared_expressions),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
