/* util_mesh.c: deterministic jittered grids, disks, lifted and spherical meshes, icospheres. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "util_mesh.h"

void tu_rng_seed(tu_rng *r, uint64_t seed) { r->s = seed; }

uint64_t tu_rng_next(tu_rng *r)
{
    uint64_t z = (r->s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

double tu_rng_uniform(tu_rng *r) { return (double)(tu_rng_next(r) >> 11) * 0x1.0p-53; }

double tu_rng_range(tu_rng *r, double a, double b) { return a + (b - a) * tu_rng_uniform(r); }

double *tu_rng_vector(tu_rng *r, int n)
{
    double *x = malloc((size_t)(n > 0 ? n : 1) * sizeof(double));
    int i;
    if (!x) return NULL;
    for (i = 0; i < n; i++) x[i] = tu_rng_range(r, -1, 1);
    return x;
}

void tu_soup_free(tu_soup *s)
{
    if (!s) return;
    free(s->pos); free(s->fv);
    s->pos = NULL; s->fv = NULL; s->nv = s->nf = 0;
}

static tu_soup tu_soup_alloc(int nv, int nf)
{
    tu_soup s;
    s.nv = nv; s.nf = nf;
    s.pos = calloc((size_t)3 * nv, sizeof(double));
    s.fv = malloc((size_t)3 * nf * sizeof(int));
    assert_non_null(s.pos);
    assert_non_null(s.fv);
    return s;
}

/* Grid over [x0,x1] x [y0,y1] with nx x ny cells.  mode 0: one diagonal per
 * cell, chosen per quadrant so that it points away from the centre (the disk
 * map keeps corner cells well shaped); mode 1: a centre vertex per cell. */
static tu_soup tu_grid(int nx, int ny, double x0, double x1, double y0, double y1,
                       int mode, double jitter, uint64_t seed)
{
    int nc = (nx + 1) * (ny + 1), i, j, k = 0;
    tu_soup s = tu_soup_alloc(nc + (mode ? nx * ny : 0), (mode ? 4 : 2) * nx * ny);
    double hx = (x1 - x0) / nx, hy = (y1 - y0) / ny;
    tu_rng r;
    tu_rng_seed(&r, seed);
    for (j = 0; j <= ny; j++)
        for (i = 0; i <= nx; i++) {
            double *p = s.pos + 3 * (j * (nx + 1) + i);
            double dx = tu_rng_range(&r, -0.5, 0.5) * jitter, dy = tu_rng_range(&r, -0.5, 0.5) * jitter;
            int inner = i > 0 && i < nx && j > 0 && j < ny;
            p[0] = x0 + hx * (i + (inner ? dx : 0.0));
            p[1] = y0 + hy * (j + (inner ? dy : 0.0));
        }
    for (j = 0; j < ny; j++)
        for (i = 0; i < nx; i++) {
            int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
            if (mode) {
                int m = nc + j * nx + i;
                double *p = s.pos + 3 * m;
                p[0] = x0 + hx * (i + 0.5 + tu_rng_range(&r, -0.5, 0.5) * jitter * 0.5);
                p[1] = y0 + hy * (j + 0.5 + tu_rng_range(&r, -0.5, 0.5) * jitter * 0.5);
                int t[12] = {a, b, m, b, d, m, d, c, m, c, a, m};
                memcpy(s.fv + k, t, sizeof t); k += 12;
            } else {
                double cx = x0 + hx * (i + 0.5) - 0.5 * (x0 + x1), cy = y0 + hy * (j + 0.5) - 0.5 * (y0 + y1);
                if (cx * cy > 0) { int t[6] = {a, b, d, a, d, c}; memcpy(s.fv + k, t, sizeof t); }
                else             { int t[6] = {a, b, c, b, d, c}; memcpy(s.fv + k, t, sizeof t); }
                k += 6;
            }
        }
    return s;
}

tu_soup tu_soup_square2(int n, double jitter, uint64_t seed)
{
    return tu_grid(n, n, -1, 1, -1, 1, 0, jitter, seed);
}

tu_soup tu_soup_square(int n, double jitter, int obtuse, uint64_t seed)
{
    return tu_grid(n, obtuse ? 2 * n : n, 0, 1, 0, 1, obtuse, jitter, seed);
}

/* Square [-1,1]^2 to unit disk: p * max(|x|,|y|) / |p| (a bijection). */
tu_soup tu_soup_disk(int n, double jitter, int obtuse, uint64_t seed)
{
    tu_soup s = tu_grid(n, obtuse ? 2 * n : n, -1, 1, -1, 1, obtuse, jitter, seed);
    int v;
    for (v = 0; v < s.nv; v++) {
        double *p = s.pos + 3 * v, r = hypot(p[0], p[1]);
        double q = r > 0 ? fmax(fabs(p[0]), fabs(p[1])) / r : 0.0;
        p[0] *= q; p[1] *= q;
    }
    return s;
}

tu_soup tu_soup_paraboloid(int n, double jitter, int obtuse, double curv, uint64_t seed)
{
    tu_soup s = tu_grid(n, obtuse ? 2 * n : n, -1, 1, -1, 1, obtuse, jitter, seed);
    int v;
    for (v = 0; v < s.nv; v++) {
        double *p = s.pos + 3 * v;
        p[2] = curv * (p[0] * p[0] + p[1] * p[1]);
    }
    return s;
}

tu_soup tu_soup_sphere_cap(int n, double jitter, int obtuse, double cap, uint64_t seed)
{
    tu_soup s = tu_soup_disk(n, jitter, obtuse, seed);
    int v;
    for (v = 0; v < s.nv; v++) {            /* radius r -> polar angle r * cap */
        double *p = s.pos + 3 * v, r = hypot(p[0], p[1]), th = r * cap;
        double c = r > 0 ? p[0] / r : 1.0, sn = r > 0 ? p[1] / r : 0.0;
        p[0] = sin(th) * c; p[1] = sin(th) * sn; p[2] = cos(th);
    }
    return s;
}

static void tu_normalize(double *p)
{
    double r = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    p[0] /= r; p[1] /= r; p[2] /= r;
}

/* Subdivide via the library's own edge list: one new vertex per edge. */
tu_soup tu_soup_icosphere(int level, double jitter, uint64_t seed)
{
    tu_soup s = tu_soup_alloc(12, 20);
    tu_rng r;
    int v, l, f, c;
    dt2_icosahedron(s.pos, s.fv);
    for (l = 0; l < level; l++) {
        dt2_mesh *m = tu_mesh_from_arrays("icosphere", s.nv, s.pos, s.nf, s.fv);
        tu_soup n = tu_soup_alloc(m->nv + m->ne, 4 * m->nf);
        memcpy(n.pos, m->pos, (size_t)3 * m->nv * sizeof(double));
        for (c = 0; c < m->ne; c++) {
            double *p = n.pos + 3 * (m->nv + c), *a = m->pos + 3 * m->ev[2 * c], *b = m->pos + 3 * m->ev[2 * c + 1];
            p[0] = a[0] + b[0]; p[1] = a[1] + b[1]; p[2] = a[2] + b[2];
            tu_normalize(p);
        }
        for (f = 0; f < m->nf; f++) {       /* midpoint of edge opposite corner c is m_c */
            int *q = n.fv + 12 * f, a = m->fv[3 * f], b = m->fv[3 * f + 1], d = m->fv[3 * f + 2];
            int m0 = m->nv + m->fe[3 * f], m1 = m->nv + m->fe[3 * f + 1], m2 = m->nv + m->fe[3 * f + 2];
            int tt[12] = {a, m2, m1, b, m0, m2, d, m1, m0, m0, m1, m2};
            memcpy(q, tt, sizeof tt);
        }
        dt2_mesh_free(&m);
        tu_soup_free(&s);
        s = n;
    }
    tu_rng_seed(&r, seed);
    if (jitter > 0) {
        double h = 1.1 / (1 << level);      /* about the edge length */
        for (v = 0; v < s.nv; v++) {
            double *p = s.pos + 3 * v;
            for (c = 0; c < 3; c++) p[c] += jitter * h * tu_rng_range(&r, -0.5, 0.5);
            tu_normalize(p);
        }
    }
    return s;
}

dt2_mesh *tu_mesh_from_arrays(const char *name, int nv, const double *pos, int nf, const int *fv)
{
    dt2_mesh *m = NULL;
    int status = dt2_mesh_build(name, nv, pos, nf, fv, &m);
    if (status != DT2_OK) fprintf(stderr, "tu_mesh_from_arrays(%s): %s\n", name, dt2_last_error());
    assert_int_equal(status, DT2_OK);
    assert_non_null(m);
    return m;
}

dt2_mesh *tu_mesh_from_soup(const char *name, tu_soup *s)
{
    dt2_mesh *m = tu_mesh_from_arrays(name, s->nv, s->pos, s->nf, s->fv);
    tu_soup_free(s);
    return m;
}

dt2_mesh *tu_mesh_scaled(const dt2_mesh *m, double scale)
{
    double *p = malloc((size_t)3 * m->nv * sizeof(double));
    dt2_mesh *out;
    int k;
    assert_non_null(p);
    for (k = 0; k < 3 * m->nv; k++) p[k] = scale * m->pos[k];
    out = tu_mesh_from_arrays("scaled", m->nv, p, m->nf, m->fv);
    free(p);
    return out;
}

dt2_mesh *tu_mesh_square(int n, double jitter, int obtuse, uint64_t seed)
{
    tu_soup s = tu_soup_square(n, jitter, obtuse, seed);
    return tu_mesh_from_soup("square", &s);
}

dt2_mesh *tu_mesh_disk(int n, double jitter, int obtuse, uint64_t seed)
{
    tu_soup s = tu_soup_disk(n, jitter, obtuse, seed);
    return tu_mesh_from_soup("disk", &s);
}

dt2_mesh *tu_mesh_square2(int n, double jitter, uint64_t seed)
{
    tu_soup s = tu_soup_square2(n, jitter, seed);
    return tu_mesh_from_soup("grid", &s);
}

dt2_mesh *tu_mesh_paraboloid(int n, double jitter, int obtuse, double curv, uint64_t seed)
{
    tu_soup s = tu_soup_paraboloid(n, jitter, obtuse, curv, seed);
    return tu_mesh_from_soup("paraboloid", &s);
}

dt2_mesh *tu_mesh_sphere_cap(int n, double jitter, int obtuse, double cap, uint64_t seed)
{
    tu_soup s = tu_soup_sphere_cap(n, jitter, obtuse, cap, seed);
    return tu_mesh_from_soup("sphere_cap", &s);
}

dt2_mesh *tu_mesh_icosphere(int level, double jitter, uint64_t seed)
{
    tu_soup s = tu_soup_icosphere(level, jitter, seed);
    return tu_mesh_from_soup("icosphere", &s);
}

const char *tu_data_path(char *buf, size_t size, const char *rel)
{
    const char *d = getenv("DT2_DATA");
    snprintf(buf, size, "%s/%s", d && *d ? d : "tests/data", rel);
    return buf;
}

const dt2_tensor_opts *tu_opts(int variant)
{
    static dt2_tensor_opts o;
    dt2_tensor_opts_default(&o);
    o.variant = variant;
    return &o;
}

dt2_tensor *tu_tensor(const dt2_mesh *m, const double *alpha, int variant)
{
    dt2_tensor *T = NULL;
    assert_true(dt2_tensor_new(m, alpha, tu_opts(variant), &T) >= 0);
    return T;
}

int tu_operator(dt2_cov *c, const dt2_mesh *m, const double *alpha, int variant, dt2_csr **R)
{
    dt2_tensor *T = NULL;
    int st = dt2_tensor_new(m, alpha, tu_opts(variant), &T);
    if (st >= 0) st = dt2_cov_operator(c, T, R);
    dt2_tensor_free(&T);
    return st;
}

int tu_lie_bracket(dt2_cov *c, const dt2_mesh *m, const double *alpha, const double *beta,
                   int variant, double *gamma)
{
    dt2_tensor *Ta = NULL, *Tb = NULL;
    int st = dt2_tensor_new(m, alpha, tu_opts(variant), &Ta);
    if (st >= 0) st = dt2_tensor_new(m, beta, tu_opts(variant), &Tb);
    if (st >= 0) st = dt2_lie_bracket(c, Ta, Tb, gamma);
    dt2_tensor_free(&Ta); dt2_tensor_free(&Tb);
    return st;
}
