/* test_heat.c: anisotropic heat method: isotropic accuracy (disk, sphere), the metric variant
 * on a constant tensor, factor reuse, eps, factors shared between objects (dt2_heat_new_from),
 * refusal of indefinite tensors, boundary sources. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "dt2.h"
#include "util_mesh.h"

static double *const_field(const dt2_mesh *m, double sxx, double sxy, double syy)
{
    double *S = calloc((size_t)9 * m->nf, sizeof(double));
    int f;
    for (f = 0; f < m->nf; f++) {
        S[9 * f + 0] = sxx; S[9 * f + 1] = sxy; S[9 * f + 3] = sxy; S[9 * f + 4] = syy;
    }
    return S;
}

static int center_vertex(const dt2_mesh *m)
{
    int v, best = 0;
    for (v = 1; v < m->nv; v++)
        if (hypot(m->pos[3 * v], m->pos[3 * v + 1]) < hypot(m->pos[3 * best], m->pos[3 * best + 1])) best = v;
    return best;
}

/* relative L2 (vertex areas) error against sqrt(x^t sigma^{-1} x) */
static double disk_err(int n, double ratio, int variant)
{
    dt2_mesh *m = tu_mesh_disk(n, 0.2, 0, 4);
    double *S = ratio == 1.0 ? NULL : const_field(m, 1.0, 0.0, ratio);
    double *d = malloc((size_t)m->nv * sizeof(double)), *s0 = malloc((size_t)m->nv * sizeof(double));
    double num = 0, den = 0;
    dt2_sym_field s = {DT2_TENSOR_FACE3, S};
    dt2_heat_opts o;
    dt2_heat *h = NULL;
    int v, src = center_vertex(m);
    dt2_heat_opts_default(&o);
    o.step2 = variant;
    assert_int_equal(dt2_heat_new(m, &s, NULL, &o, &h), DT2_OK);
    assert_int_equal(dt2_heat_distance(h, 1, &src, d), DT2_OK);
    dt2_star0(m, s0);
    for (v = 0; v < m->nv; v++) {
        double x = m->pos[3 * v] - m->pos[3 * src], y = m->pos[3 * v + 1] - m->pos[3 * src + 1];
        double ex = sqrt(x * x + y * y / ratio);
        num += s0[v] * (d[v] - ex) * (d[v] - ex); den += s0[v] * ex * ex;
    }
    dt2_heat_free(&h);
    assert_null(h);
    free(S); free(d); free(s0); dt2_mesh_free(&m);
    return sqrt(num / den);
}

static void test_isotropic_disk(void **state)
{
    double e1 = disk_err(16, 1.0, DT2_HEAT_PAPER), e2 = disk_err(32, 1.0, DT2_HEAT_PAPER);
    double e3 = disk_err(32, 1.0, DT2_HEAT_METRIC);
    (void)state;
    assert_true(e1 < 0.06 && e2 < 0.6 * e1);
    assert_true(fabs(e3 - e2) < 1e-12);           /* sigma = I: both variants coincide */
}

/* sigma = diag(1, 0.3): the metric variant is within a few percent of the
 * exact anisotropic distance, the paper's (Euclidean step 2) is not. */
static void test_anisotropic_variants(void **state)
{
    double pm1 = disk_err(16, 0.3, DT2_HEAT_METRIC), pm2 = disk_err(32, 0.3, DT2_HEAT_METRIC);
    double pp2 = disk_err(32, 0.3, DT2_HEAT_PAPER);
    (void)state;
    print_message("ratio 0.3: metric %.4f (n=16) %.4f (n=32), paper %.4f (n=32)\n", pm1, pm2, pp2);
    assert_true(pm1 < 0.05 && pm2 < 0.04);
    assert_true(pp2 > 0.2 && pp2 > 5 * pm2);
}

static void test_sphere_great_circle(void **state)
{
    dt2_mesh *m = tu_mesh_icosphere(3, 0.0, 1);
    double *d = malloc((size_t)m->nv * sizeof(double)), emax = 0;
    dt2_heat *h = NULL;
    int v, src = 0;
    (void)state;
    assert_int_equal(dt2_heat_new(m, NULL, NULL, NULL, &h), DT2_OK);
    assert_int_equal(dt2_heat_distance(h, 1, &src, d), DT2_OK);
    for (v = 0; v < m->nv; v++) {
        const double *p = m->pos + 3 * v, *q = m->pos + 3 * src;
        double ex = acos(fmax(-1.0, fmin(1.0, p[0] * q[0] + p[1] * q[1] + p[2] * q[2])));
        emax = fmax(emax, fabs(d[v] - ex));
    }
    assert_true(emax / 3.14159265358979 < 0.03);
    dt2_heat_free(&h);
    free(d); dt2_mesh_free(&m);
}

/* Factors are reused: a sequence of sources gives the results of fresh objects. */
static void test_reuse_and_eps(void **state)
{
    dt2_mesh *m = tu_mesh_disk(12, 0.2, 0, 8);
    double *S = const_field(m, 4.0, 0.0, 4.0), *d1 = malloc((size_t)m->nv * sizeof(double));
    double *d2 = malloc((size_t)m->nv * sizeof(double)), *d3 = malloc((size_t)m->nv * sizeof(double)), hm = 0;
    dt2_sym_field s = {DT2_TENSOR_FACE3, S};
    dt2_heat *h = NULL, *g = NULL;
    const dt2_heat_stats *st;
    int a = 5, b = m->nv / 2, v, e;
    (void)state;
    assert_int_equal(dt2_heat_new(m, &s, NULL, NULL, &h), DT2_OK);
    assert_int_equal(dt2_heat_distance(h, 1, &a, d1), DT2_OK);
    assert_int_equal(dt2_heat_distance(h, 1, &b, d2), DT2_OK);
    assert_int_equal(dt2_heat_distance(h, 1, &a, d3), DT2_OK);
    for (v = 0; v < m->nv; v++) assert_true(d1[v] == d3[v]);
    assert_int_equal(dt2_heat_new(m, &s, NULL, NULL, &g), DT2_OK);
    assert_int_equal(dt2_heat_distance(g, 1, &b, d3), DT2_OK);
    for (v = 0; v < m->nv; v++) assert_true(d2[v] == d3[v]);
    st = dt2_heat_get_stats(h);
    for (e = 0; e < m->ne; e++) hm += m->len[e] / m->ne;
    assert_true(fabs(st->eps - hm * hm / 4.0) < 1e-12 * st->eps);   /* lengths in sigma^{-1} */
    assert_int_equal(st->nsolve, 3);
    dt2_heat_free(&h); dt2_heat_free(&g);
    free(S); free(d1); free(d2); free(d3); dt2_mesh_free(&m);
}

/* dt2_heat_new_from: a sequence of (sigma, tscale, variant, bc) objects, each built from the
 * latest one of each variant (the one it replaces is freed right after), gives bit for bit
 * the distances of fresh objects; sharing a factor of another matrix (another eps, sigma,
 * variant or bc) would not. */
static void test_new_from(void **state)
{
    static const struct { int field, step2, bc; double tscale; } run[] = {
        {1, DT2_HEAT_PAPER, DT2_BC_ROBIN, 1}, {1, DT2_HEAT_METRIC, DT2_BC_ROBIN, 1},
        {1, DT2_HEAT_PAPER, DT2_BC_ROBIN, 4}, {1, DT2_HEAT_METRIC, DT2_BC_ROBIN, 4},
        {2, DT2_HEAT_PAPER, DT2_BC_ROBIN, 4}, {2, DT2_HEAT_METRIC, DT2_BC_ROBIN, 4},
        {2, DT2_HEAT_METRIC, DT2_BC_NEUMANN, 4}, {2, DT2_HEAT_PAPER, DT2_BC_DIRICHLET, 4},
        {0, DT2_HEAT_METRIC, DT2_BC_ROBIN, 1}, {0, DT2_HEAT_PAPER, DT2_BC_ROBIN, 1},
        {0, DT2_HEAT_PAPER, DT2_BC_NEUMANN, 1}, {1, DT2_HEAT_METRIC, DT2_BC_DIRICHLET, 1},
        /* field 3: S1's entries in other memory (geometry copied); 4: S1 but for one face (not) */
        {3, DT2_HEAT_PAPER, DT2_BC_ROBIN, 2}, {4, DT2_HEAT_PAPER, DT2_BC_ROBIN, 2},
        {4, DT2_HEAT_METRIC, DT2_BC_ROBIN, 2}, {3, DT2_HEAT_METRIC, DT2_BC_ROBIN, 2},
    };
    dt2_mesh *m = tu_mesh_disk(14, 0.25, 0, 11);
    double *S1 = const_field(m, 1.0, 0.0, 0.3), *S2 = const_field(m, 0.8, 0.2, 0.5);
    double *S3 = const_field(m, 1.0, 0.0, 0.3), *S4 = const_field(m, 1.0, 0.0, 0.3);
    double *d1 = malloc((size_t)m->nv * sizeof(double)), *d2 = malloc((size_t)m->nv * sizeof(double));
    dt2_sym_field f[5] = {{DT2_TENSOR_FACE3, NULL}, {DT2_TENSOR_FACE3, S1}, {DT2_TENSOR_FACE3, S2},
                          {DT2_TENSOR_FACE3, S3}, {DT2_TENSOR_FACE3, S4}};
    dt2_heat *last[2] = {NULL, NULL};
    int k, src = center_vertex(m);
    (void)state;
    S4[9 * (m->nf / 2) + 4] = 0.6;   /* one face's yy entry */
    for (k = 0; k < (int)(sizeof run / sizeof run[0]); k++) {
        dt2_heat_opts o;
        dt2_heat *h = NULL, *g = NULL;
        const dt2_heat *prev[3] = {last[0], NULL, last[1]};
        dt2_heat_opts_default(&o);
        o.step2 = run[k].step2; o.bc = run[k].bc; o.tscale = run[k].tscale;
        assert_int_equal(dt2_heat_new(m, &f[run[k].field], NULL, &o, &h), DT2_OK);
        assert_int_equal(dt2_heat_new_from(m, &f[run[k].field], NULL, &o, prev, 3, &g), DT2_OK);
        dt2_heat_free(&last[o.step2]);                  /* g must not depend on it */
        last[o.step2] = g;
        assert_int_equal(dt2_heat_distance(h, 1, &src, d1), DT2_OK);
        assert_int_equal(dt2_heat_distance(g, 1, &src, d2), DT2_OK);
        assert_memory_equal(d1, d2, (size_t)m->nv * sizeof(double));
        assert_true(dt2_heat_get_stats(g)->eps == dt2_heat_get_stats(h)->eps);
        assert_true(dt2_heat_get_stats(g)->t_setup >= 0);
        dt2_heat_free(&h);
    }
    {   /* a bad list: DT2_ERR_ARG, the output NULL (a pointer of its own: last[0] is still to free) */
        dt2_heat *bad = (dt2_heat *)&k;
        assert_int_equal(dt2_heat_new_from(m, NULL, NULL, NULL, NULL, 1, &bad), DT2_ERR_ARG);
        assert_null(bad);
    }
    dt2_heat_free(&last[0]); dt2_heat_free(&last[1]);
    free(S1); free(S2); free(S3); free(S4); free(d1); free(d2); dt2_mesh_free(&m);
}

static void test_refusals(void **state)
{
    dt2_mesh *m = tu_mesh_disk(8, 0.1, 0, 3);
    double *S = const_field(m, 1.0, 0.0, -1.0), *d = malloc((size_t)m->nv * sizeof(double));
    dt2_sym_field s = {DT2_TENSOR_FACE3, S};
    dt2_heat_opts o;
    dt2_heat *h = (dt2_heat *)&o;
    int bsrc = 0, v;
    (void)state;
    assert_int_equal(dt2_heat_new(m, &s, NULL, NULL, &h), DT2_ERR_NOT_PSD);
    assert_null(h);
    dt2_heat_opts_default(&o);
    o.tscale = -1;
    assert_int_equal(dt2_heat_new(m, NULL, NULL, &o, &h), DT2_ERR_ARG);
    /* Dirichlet-only step 1 with a boundary source is refused; Robin falls back */
    for (v = 0; v < m->nv; v++) if (m->vbnd[v]) { bsrc = v; break; }
    dt2_heat_opts_default(&o);
    o.bc = DT2_BC_DIRICHLET;
    assert_int_equal(dt2_heat_new(m, NULL, NULL, &o, &h), DT2_OK);
    assert_int_equal(dt2_heat_distance(h, 1, &bsrc, d), DT2_ERR_ARG);
    dt2_heat_free(&h);
    o.bc = DT2_BC_ROBIN;
    assert_int_equal(dt2_heat_new(m, NULL, NULL, &o, &h), DT2_OK);
    assert_int_equal(dt2_heat_distance(h, 1, &bsrc, d), DT2_OK);
    assert_true(d[bsrc] == 0.0);
    dt2_heat_free(&h);
    free(S); free(d); dt2_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_isotropic_disk),
        cmocka_unit_test(test_anisotropic_variants),
        cmocka_unit_test(test_sphere_great_circle),
        cmocka_unit_test(test_reuse_and_eps),
        cmocka_unit_test(test_new_from),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
