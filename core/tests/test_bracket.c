/* test_bracket.c: discrete Lie bracket [a,b] = nabla_b# a - nabla_a# b (Sec. 6.2): antisymmetry,
 * [a,a] = 0, and the torus example [d_u, z d_v] = d_u(z) d_v (Fig. 5) with dt2's sign. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "dt2.h"
#include "util_mesh.h"

#define PI 3.14159265358979323846
static const double RR = 1.0, rr = 0.4, ZA = 0.5;

/* torus p(u,v), nu x nv grid, quads split along one diagonal (counter-clockwise outside) */
static dt2_mesh *torus(int nu, int nv)
{
    double *p = malloc((size_t)3 * nu * nv * sizeof(double));
    int *f = malloc((size_t)6 * nu * nv * sizeof(int)), i, j, k = 0;
    dt2_mesh *m;
    for (i = 0; i < nu; i++)
        for (j = 0; j < nv; j++) {
            double u = 2 * PI * i / nu, v = 2 * PI * j / nv, *q = p + 3 * (i * nv + j);
            q[0] = (RR + rr * cos(v)) * cos(u); q[1] = (RR + rr * cos(v)) * sin(u); q[2] = rr * sin(v);
        }
    for (i = 0; i < nu; i++)
        for (j = 0; j < nv; j++) {
            int a = i * nv + j, b = ((i + 1) % nu) * nv + j, c = ((i + 1) % nu) * nv + (j + 1) % nv, d = i * nv + (j + 1) % nv;
            f[k++] = a; f[k++] = b; f[k++] = c; f[k++] = a; f[k++] = c; f[k++] = d;
        }
    m = tu_mesh_from_arrays("torus", nu * nv, p, 2 * nu * nv, f);
    free(p); free(f);
    return m;
}

/* edge integrals of A du + B dv along the (unwrapped) parameter segment, 3-point Gauss:
 * which 0: (R + r cos v)^2 du = flat(d_u); 1: z r^2 dv, z = 1 + ZA sin u; 2: -ZA cos(u) r^2 dv */
static void deram(const dt2_mesh *m, int which, double *w)
{
    static const double gx[3] = {-0.7745966692414834, 0.0, 0.7745966692414834}, gw[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
    int e, q;
    for (e = 0; e < m->ne; e++) {
        const double *a = m->pos + 3 * m->ev[2 * e], *b = m->pos + 3 * m->ev[2 * e + 1];
        double u0 = atan2(a[1], a[0]), v0 = atan2(a[2], hypot(a[0], a[1]) - RR);
        double u1 = atan2(b[1], b[0]), v1 = atan2(b[2], hypot(b[0], b[1]) - RR);
        double du = remainder(u1 - u0, 2 * PI), dv = remainder(v1 - v0, 2 * PI), s = 0;
        for (q = 0; q < 3; q++) {
            double t = 0.5 * (gx[q] + 1), u = u0 + t * du, v = v0 + t * dv, A = 0, B = 0;
            if (which == 0) A = (RR + rr * cos(v)) * (RR + rr * cos(v));
            else if (which == 1) B = (1 + ZA * sin(u)) * rr * rr;
            else B = -ZA * cos(u) * rr * rr;
            s += 0.5 * gw[q] * (A * du + B * dv);
        }
        w[e] = s;
    }
}

static double mdot(const dt2_csr *M, const double *x, const double *y, double *w)
{
    double s = 0;
    int i;
    dt2_csr_spmv(M, y, w);
    for (i = 0; i < M->nrow; i++) s += x[i] * w[i];
    return s;
}

static void test_antisymmetry_and_self(void **state)
{
    dt2_mesh *m = torus(24, 10);
    dt2_cov *c = NULL;
    double *a = malloc((size_t)m->ne * sizeof(double)), *b = malloc((size_t)m->ne * sizeof(double));
    double *g1 = malloc((size_t)m->ne * sizeof(double)), *g2 = malloc((size_t)m->ne * sizeof(double));
    double *g3 = malloc((size_t)m->ne * sizeof(double)), *w = malloc((size_t)m->ne * sizeof(double)), n1 = 0, d = 0, s = 0;
    int e, var;
    (void)state;
    deram(m, 0, a); deram(m, 1, b);
    assert_int_equal(dt2_cov_new(m, &c), DT2_OK);
    for (var = DT2_VARIANT_FULL; var <= DT2_VARIANT_MEAN; var++) {
        assert_int_equal(tu_lie_bracket(c, m, a, b, var, g1), DT2_OK);
        assert_int_equal(tu_lie_bracket(c, m, b, a, var, g2), DT2_OK);
        assert_int_equal(tu_lie_bracket(c, m, a, a, var, g3), DT2_OK);
        n1 = 0; d = 0; s = 0;
        for (e = 0; e < m->ne; e++) { n1 = fmax(n1, fabs(g1[e])); d = fmax(d, fabs(g1[e] + g2[e])); s = fmax(s, fabs(g3[e])); }
        assert_true(n1 > 0 && d <= 1e-12 * n1);
        assert_true(s <= 1e-12 * n1);
    }
    dt2_cov_free(&c);
    free(a); free(b); free(g1); free(g2); free(g3); free(w); dt2_mesh_free(&m);
}

/* [alpha, z beta] with alpha = flat(d_u), beta = flat(d_v): dt2's convention
 * nabla_(zb)# a - nabla_a# (zb) = -d_u(z) beta; the error shrinks with h. */
static double torus_err(int nu, int nv)
{
    dt2_mesh *m = torus(nu, nv);
    dt2_cov *c = NULL;
    double *a = malloc((size_t)m->ne * sizeof(double)), *b = malloc((size_t)m->ne * sizeof(double));
    double *g = malloc((size_t)m->ne * sizeof(double)), *gx = malloc((size_t)m->ne * sizeof(double));
    double *w = malloc((size_t)m->ne * sizeof(double)), err;
    int e;
    deram(m, 0, a); deram(m, 1, b); deram(m, 2, gx);
    assert_int_equal(dt2_cov_new(m, &c), DT2_OK);
    assert_int_equal(tu_lie_bracket(c, m, a, b, DT2_VARIANT_FULL, g), DT2_OK);
    for (e = 0; e < m->ne; e++) g[e] -= gx[e];
    err = sqrt(mdot(dt2_cov_mass(c), g, g, w) / mdot(dt2_cov_mass(c), gx, gx, w));
    dt2_cov_free(&c);
    free(a); free(b); free(g); free(gx); free(w); dt2_mesh_free(&m);
    return err;
}

static void test_torus_example(void **state)
{
    double e1 = torus_err(24, 10), e2 = torus_err(48, 20);
    (void)state;
    print_message("torus [a, z b]: relative error %.4f (24x10), %.4f (48x20)\n", e1, e2);
    assert_true(e1 < 0.3 && e2 < 0.5 * e1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_antisymmetry_and_self),
        cmocka_unit_test(test_torus_example),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
