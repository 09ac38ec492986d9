/* bench-cov.c: median timings of the covariant-derivative pipeline (patches+fits, assembly, factor, solve). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "dt2.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmpd(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}
static double median(double *x, int n) { qsort(x, (size_t)n, sizeof(double), cmpd); return x[n / 2]; }

/* n x n jittered grid on [0,1]^2 (deterministic LCG jitter 0.2 of a cell), alternating diagonals */
static dt2_mesh *grid(int n)
{
    int nv = (n + 1) * (n + 1), nf = 2 * n * n, i, j, k = 0;
    double *P = malloc(sizeof(double) * 3 * nv);
    int *F = malloc(sizeof(int) * 3 * nf);
    unsigned long long s = 12345;
    dt2_mesh *m = NULL;
    for (j = 0; j <= n; j++)
        for (i = 0; i <= n; i++) {
            double *p = P + 3 * (j * (n + 1) + i), jx, jy;
            s = s * 6364136223846793005ULL + 1442695040888963407ULL; jx = (double)(s >> 11) / 9007199254740992.0 - 0.5;
            s = s * 6364136223846793005ULL + 1442695040888963407ULL; jy = (double)(s >> 11) / 9007199254740992.0 - 0.5;
            p[0] = (i + ((i > 0 && i < n) ? 0.4 * jx : 0)) / n;
            p[1] = (j + ((j > 0 && j < n) ? 0.4 * jy : 0)) / n;
            p[2] = 0;
        }
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
            if ((i + j) % 2) { F[k++] = a; F[k++] = b; F[k++] = c; F[k++] = a; F[k++] = c; F[k++] = d; }
            else { F[k++] = a; F[k++] = b; F[k++] = d; F[k++] = b; F[k++] = c; F[k++] = d; }
        }
    if (dt2_mesh_build("grid", nv, P, nf, F, &m) < 0) m = NULL;
    free(P); free(F);
    return m;
}

static void bench(const char *name, dt2_mesh *m, int runs, int drivers)
{
    dt2_cov *c = NULL;
    double *a = malloc(sizeof(double) * m->ne), *b = malloc(sizeof(double) * m->ne), *w = malloc(sizeof(double) * m->ne);
    double tp[16], ta[16], tf[16], ts[16], tt[16];
    int e, r, drv;
    for (e = 0; e < m->ne; e++) {      /* alpha = -2xy dx - x^2 dy, beta = dx (midpoint integrals) */
        const double *p = m->pos + 3 * m->ev[2 * e], *q = m->pos + 3 * m->ev[2 * e + 1];
        double x = 0.5 * (p[0] + q[0]), y = 0.5 * (p[1] + q[1]);
        a[e] = -2 * x * y * (q[0] - p[0]) - x * x * (q[1] - p[1]);
        b[e] = q[0] - p[0];
    }
    if (dt2_cov_new(m, &c) < 0) { fprintf(stderr, "bench: cov_new failed: %s\n", dt2_last_error()); exit(1); }
    for (r = 0; r < runs; r++) {
        dt2_csr *R = NULL;
        dt2_chol *L = NULL;
        double t0, *y = malloc(sizeof(double) * m->ne);
        dt2_timings T0 = *dt2_cov_timings(c);
        t0 = now();
        dt2_cov_operator(c, a, DT2_VARIANT_FULL, NULL, &R);
        tt[r] = now() - t0;
        tp[r] = dt2_cov_timings(c)->t_patches - T0.t_patches;
        ta[r] = dt2_cov_timings(c)->t_assembly - T0.t_assembly;
        t0 = now(); dt2_chol_factor(dt2_cov_mass(c), &L); tf[r] = now() - t0;
        dt2_csr_spmv(R, b, y);
        t0 = now(); dt2_chol_solve(L, 1, y, w); ts[r] = now() - t0;
        dt2_chol_free(&L); dt2_csr_free(&R); free(y);
    }
    printf("%-12s V=%-7d E=%-7d F=%-7d ngrown=%-5d patches+fits %8.4f s  assembly(M^K, M^d1a) %8.4f s  "
           "operator total %8.4f s  factor(M^Id) %8.4f s  solve %8.4f s  (median of %d)\n",
           name, m->nv, m->ne, m->nf, dt2_cov_timings(c)->ngrown, median(tp, runs), median(ta, runs),
           median(tt, runs), median(tf, runs), median(ts, runs), runs);
    if (drivers)
        for (drv = 0; drv < 3; drv++) {
            static const char *dn[3] = {"householder", "dgels+dtrcon", "dgelss(svd)"};
            dt2_fit_set_driver(drv);
            for (r = 0; r < 3; r++) {
                dt2_csr *R = NULL;
                dt2_timings T0 = *dt2_cov_timings(c);
                dt2_cov_operator(c, a, DT2_VARIANT_FULL, NULL, &R);
                tp[r] = dt2_cov_timings(c)->t_patches - T0.t_patches;
                dt2_csr_free(&R);
            }
            printf("    fit driver %-13s patches+fits %8.4f s = %.3f us per patch\n", dn[drv], median(tp, 3),
                   1e6 * median(tp, 3) / (m->ne + m->nf));
            dt2_fit_set_driver(DT2_FIT_HOUSEHOLDER);
        }
    free(a); free(b); free(w); dt2_cov_free(&c);
}

int main(int argc, char **argv)
{
    int runs = 5, i;
    if (argc > 1 && !strcmp(argv[1], "-h")) {
        printf("usage: bench-cov [mesh.off ...]   (no argument: jittered grids of ~10k, ~100k vertices and 600k edges)\n");
        return 0;
    }
    if (argc > 1) {
        for (i = 1; i < argc; i++) {
            dt2_mesh *m = NULL;
            if (dt2_mesh_read(argv[i], &m) < 0) { fprintf(stderr, "bench: %s: %s\n", argv[i], dt2_last_error()); return 1; }
            bench(argv[i], m, runs, 0);
            dt2_mesh_free(&m);
        }
        return 0;
    }
    {
        static const int n[3] = {100, 316, 447};
        static const char *nm[3] = {"grid-10k", "grid-100k", "grid-600kE"};
        for (i = 0; i < 3; i++) {
            dt2_mesh *m = grid(n[i]);
            if (!m) { fprintf(stderr, "bench: grid failed: %s\n", dt2_last_error()); return 1; }
            bench(nm[i], m, runs, i == 1);
            dt2_mesh_free(&m);
        }
    }
    return 0;
}
