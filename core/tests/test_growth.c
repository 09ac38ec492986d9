/* test_growth.c: the boundary patch growth rules (dt2_tensor_opts.growth): ring vs edge-adjacent growth. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "dt2.h"
#include "util_mesh.h"

static int has_face(const dt2_patch *p, int g)
{
    for (int k = 0; k < p->nf; k++)
        if (p->f[k] == g) return 1;
    return 0;
}

static int shares_vertex(const dt2_mesh *m, const dt2_patch *p, int g)
{
    for (int c = 0; c < 3; c++)
        for (int k = 0; k < p->nv; k++)
            if (p->v[k] == m->fv[3 * g + c]) return 1;
    return 0;
}

static void check_isometric(const dt2_mesh *m, const dt2_patch *p)
{
    for (int k = 0; k < p->nf; k++)
        for (int c = 0; c < 3; c++) {
            const double *a = p->fxy + 6 * k + 2 * ((c + 1) % 3), *b = p->fxy + 6 * k + 2 * ((c + 2) % 3);
            assert_true(fabs(hypot(a[0] - b[0], a[1] - b[1]) - m->len[m->fe[3 * p->f[k] + c]]) < 1e-12);
        }
}

/* Step s + 1 of the edge rule = step s plus exactly the faces across the edges of the
 * step-s faces (computed here from the mesh's adjacency), and it is contained in the ring
 * patch of the same step count; step 1 is the ring-1 stencil under both rules. */
static void test_edge_growth_is_edge_adjacency(void **state)
{
    (void)state;
    dt2_mesh *m = tu_mesh_disk(7, 0.25, 1, 3);
    dt2_patch a, b, r;
    for (int id = 0; id < m->ne + m->nf; id++) {
        int face = id >= m->ne, x = face ? id - m->ne : id;
        assert_true((face ? dt2_patch_face(m, x, 1, &r) : dt2_patch_edge(m, x, 1, &r)) >= 0);
        for (int s = 1; s <= 3; s++) {
            assert_true((face ? dt2_patch_face_grow(m, x, s, DT2_GROW_EDGES, &a)
                              : dt2_patch_edge_grow(m, x, s, DT2_GROW_EDGES, &a)) >= 0);
            assert_int_equal((face ? dt2_patch_face_grow(m, x, s + 1, DT2_GROW_EDGES, &b)
                                   : dt2_patch_edge_grow(m, x, s + 1, DT2_GROW_EDGES, &b)), DT2_OK);
            check_isometric(m, &b);
            if (s == 1) {
                assert_int_equal(a.nf, r.nf);
                assert_memory_equal(a.f, r.f, sizeof(int) * (size_t)r.nf);
            }
            int expect = 0;
            for (int g = 0; g < m->nf; g++) {
                int across = 0;
                for (int k = 0; k < a.nf && !across; k++)
                    for (int c = 0; c < 3; c++) {
                        int E = m->fe[3 * a.f[k] + c];
                        if (m->ef[2 * E] == g || m->ef[2 * E + 1] == g) across = 1;
                    }
                int want = has_face(&a, g) || across;
                expect += want;
                assert_int_equal(has_face(&b, g), want);
            }
            assert_int_equal(b.nf, expect);
            assert_true(b.rings == s + 1 || b.nf == a.nf);
            /* every edge-grown face shares a vertex with the previous patch: inside the ring patch */
            assert_true((face ? dt2_patch_face(m, x, s + 1, &r) : dt2_patch_edge(m, x, s + 1, &r)) >= 0);
            if (r.rings == s + 1) /* (unless the ring patch stopped at its capacity, DT2_PATCH_MAXF) */
                for (int k = 0; k < b.nf; k++) assert_true(has_face(&r, b.f[k]));
            for (int k = a.nf; k < b.nf; k++) assert_true(shares_vertex(m, &a, b.f[k]));
        }
    }
    dt2_mesh_free(&m);
}

/* With the edge rule the grown boundary patches are no larger than the ring ones, at least
 * one is strictly smaller, the same patches grow, and the fits still reproduce a linear
 * 1-form exactly (residual at round-off). */
static void test_edge_growth_fits(void **state)
{
    (void)state;
    dt2_mesh *m = tu_mesh_disk(8, 0.2, 1, 5);
    double *alpha = malloc(sizeof(double) * (size_t)m->ne), resid[DT2_PATCH_MAXE];
    for (int e = 0; e < m->ne; e++) { /* alpha = (1 + 2x - y) dx + (0.5 + x + 3y) dy, exact edge integrals */
        const double *p = m->pos + 3 * m->ev[2 * e], *q = m->pos + 3 * m->ev[2 * e + 1];
        double mx = 0.5 * (p[0] + q[0]), my = 0.5 * (p[1] + q[1]);
        alpha[e] = (1 + 2 * mx - my) * (q[0] - p[0]) + (0.5 + mx + 3 * my) * (q[1] - p[1]);
    }
    int ngrown[2] = {0, 0}, smaller = 0;
    dt2_tensor_opts oring = DT2_TENSOR_OPTS_INIT, oedge = DT2_TENSOR_OPTS_INIT;
    oedge.growth = DT2_GROW_EDGES;
    assert_int_equal(dt2_tensor_opts_check(&oedge), DT2_OK);
    for (int e = 0; e < m->ne; e++) {
        dt2_patch pr, pe;
        dt2_fit fr, fe;
        assert_true(dt2_fit_edge(m, e, alpha, &oring, &pr, &fr, NULL) >= 0);
        assert_true(dt2_fit_edge(m, e, alpha, &oedge, &pe, &fe, resid) >= 0);
        ngrown[0] += fr.grown, ngrown[1] += fe.grown;
        assert_int_equal(fr.grown, fe.grown);
        assert_true(pe.nf <= pr.nf);
        smaller += pe.nf < pr.nf;
        if (pe.ne >= 6)
            for (int k = 0; k < pe.ne; k++) assert_true(fabs(resid[k]) < 1e-12);
    }
    assert_true(ngrown[0] > 0 && ngrown[0] == ngrown[1]);
    assert_true(smaller > 0);
    free(alpha);
    dt2_mesh_free(&m);
}

static void test_growth_names_and_args(void **state)
{
    (void)state;
    assert_int_equal(dt2_grow_from_name("ring"), DT2_GROW_RINGS);
    assert_int_equal(dt2_grow_from_name("edge"), DT2_GROW_EDGES);
    assert_int_equal(dt2_grow_from_name("rings"), -1);
    assert_int_equal(dt2_grow_from_name(NULL), -1);
    assert_string_equal(dt2_grow_name(DT2_GROW_EDGES), "edge");
    assert_null(dt2_grow_name(7));
    dt2_tensor_opts o = DT2_TENSOR_OPTS_INIT;
    assert_int_equal(o.growth, DT2_GROW_RINGS); /* the default */
    o.growth = 7;
    assert_int_equal(dt2_tensor_opts_check(&o), DT2_ERR_ARG);
    dt2_mesh *m = tu_mesh_disk(3, 0.0, 0, 1);
    dt2_patch p;
    assert_int_equal(dt2_patch_edge_grow(m, 0, 2, 5, &p), DT2_ERR_ARG);
    assert_int_equal(dt2_patch_face_grow(m, 0, 0, DT2_GROW_EDGES, &p), DT2_ERR_ARG);
    dt2_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_edge_growth_is_edge_adjacency),
        cmocka_unit_test(test_edge_growth_fits),
        cmocka_unit_test(test_growth_names_and_args),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
