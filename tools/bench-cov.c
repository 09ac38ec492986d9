/* bench-cov.c: median timings of the covariant-derivative pipeline (patches+fits, assembly, factor, solve). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include "dt2.h"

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

typedef struct {
    int runs;      /* repetitions; medians are reported */
    int drivers;   /* 1: also time every least-squares driver on the middle mesh */
    int tsv;       /* 1: one TSV row per mesh instead of the human-readable line */
} opts;

static double peak_rss_mb(void)
{
    struct rusage u;
    getrusage(RUSAGE_SELF, &u);
    return (double)u.ru_maxrss / 1024.0;   /* Linux: kilobytes */
}

/* The operator of alpha with options o: both passes (tensor, assembly); the
 * tensor pass's time is returned in *tp, the tensor in *keep (freed if keep is
 * NULL).  Exits on failure (one line). */
static void operator(const dt2_mesh *m, dt2_cov *c, const double *a, const dt2_tensor_opts *o, double *tp,
                     dt2_tensor **keep)
{
    dt2_tensor *T = NULL;
    dt2_csr *R = NULL;
    if (dt2_tensor_new(m, a, o, &T) < 0 || dt2_cov_operator(c, T, &R) < 0) {
        dt2_error_print(stderr, "bench-cov");
        exit(1);
    }
    *tp = T->seconds;
    if (keep) *keep = T;
    else dt2_tensor_free(&T);
    dt2_csr_free(&R);
}

static int bench(const char *name, dt2_mesh *m, const opts *o, int drivers)
{
    dt2_cov *c = NULL;
    double *a = malloc(sizeof(double) * m->ne), *b = malloc(sizeof(double) * m->ne), *w = malloc(sizeof(double) * m->ne);
    double tp[16], ta[16], tf[16], ts[16], tt[16];
    dt2_tensor_opts to = DT2_TENSOR_OPTS_INIT;
    int e, r, drv, runs = o->runs;
    if (!a || !b || !w) { fprintf(stderr, "bench: out of memory\n"); free(a); free(b); free(w); return 1; }
    for (e = 0; e < m->ne; e++) {      /* alpha = -2xy dx - x^2 dy, beta = dx (midpoint integrals) */
        const double *p = m->pos + 3 * m->ev[2 * e], *q = m->pos + 3 * m->ev[2 * e + 1];
        double x = 0.5 * (p[0] + q[0]), y = 0.5 * (p[1] + q[1]);
        a[e] = -2 * x * y * (q[0] - p[0]) - x * x * (q[1] - p[1]);
        b[e] = q[0] - p[0];
    }
        /* each run is what a user run does: assemble and factorize M^Id (dt2_cov_new),
     * build the operator, solve; so the peak RSS is that of one such run */
    for (r = 0; r < runs; r++) {
        dt2_timings T0;
        dt2_tensor *T = NULL;
        double t0;
        if (dt2_cov_new(m, &c) < 0) {
            dt2_error_context(dt2_last_status(), "%s", name);
            dt2_error_print(stderr, "bench-cov");
            free(a); free(b); free(w);
            return 1;
        }
        tf[r] = dt2_cov_timings(c)->t_factor;
        T0 = *dt2_cov_timings(c);
        t0 = dt2_now();
        operator(m, c, a, &to, &tp[r], &T);
        tt[r] = dt2_now() - t0;
        ta[r] = dt2_cov_timings(c)->t_assembly - T0.t_assembly;
        T0 = *dt2_cov_timings(c);
        /* the solve of omega = nabla_beta alpha, from the tensor just timed: the fits are not
         * redone (dt2_cov_derivative would build the tensor of alpha a second time per run) */
        if (dt2_cov_apply(c, T, b, w) < 0) { dt2_error_print(stderr, "bench-cov"); exit(1); }
        ts[r] = dt2_cov_timings(c)->t_solve - T0.t_solve;
        dt2_tensor_free(&T);
        if (r < runs - 1) dt2_cov_free(&c);
    }
    {
        double mp = median(tp, runs), ma = median(ta, runs), mt = median(tt, runs);
        double mf = median(tf, runs), ms = median(ts, runs);
        if (o->tsv)
            printf("%s\t%d\t%d\t%d\t%d\t%.4f\t%.4f\t%.4f\t%.4f\t%.4f\t%.3f\t%.1f\t%d\n", name, m->nv, m->ne, m->nf,
                   dt2_cov_timings(c)->ngrown, mp, ma, mt, mf, ms, 1e6 * mt / m->ne, peak_rss_mb(), runs);
        else
            printf("%-12s V=%-7d E=%-7d F=%-7d ngrown=%-5d patches+fits %8.4f s  assembly(M^K, M^d1a) %8.4f s  "
                   "operator total %8.4f s (%.3f us/edge)  factor(M^Id) %8.4f s  solve %8.4f s  peak RSS %.0f MB  (median of %d)\n",
                   name, m->nv, m->ne, m->nf, dt2_cov_timings(c)->ngrown, mp, ma, mt, 1e6 * mt / m->ne, mf, ms,
                   peak_rss_mb(), runs);
    }
    if (drivers)
        for (drv = 0; drv < 3; drv++) {
            static const char *dn[3] = {"householder", "dgels+dtrcon", "dgelss(svd)"};
            dt2_tensor_opts od = DT2_TENSOR_OPTS_INIT;
            od.driver = drv;
            for (r = 0; r < 3; r++) operator(m, c, a, &od, &tp[r], NULL);
            fprintf(o->tsv ? stderr : stdout, "    fit driver %-13s patches+fits %8.4f s = %.3f us per patch\n", dn[drv],
                    median(tp, 3), 1e6 * median(tp, 3) / (m->ne + m->nf));
        }
    free(a); free(b); free(w); dt2_cov_free(&c);
    return 0;
}

static void usage(FILE *fp)
{
    fprintf(fp, "usage: bench-cov [--quick] [--runs N] [--drivers] [--tsv] [mesh.off ...]\n"
                "  no mesh: jittered grids of ~10k, ~100k vertices and 600k edges (--quick: the first two)\n"
                "  --runs N   repetitions, medians reported (1..15, default 5)\n"
                "  --drivers  also time the three least-squares drivers on the ~100k grid\n"
                "  --tsv      one row per mesh: mesh nv ne nf ngrown t_patches t_assembly t_operator\n"
                "             t_factor t_solve us_per_edge peak_rss_mb runs (peak RSS of the process so far:\n"
                "             one run = factorize M^Id, build the operator, solve; grids small to large)\n");
}

int main(int argc, char **argv)
{
    opts o = {5, 0, 0};
    int i, quick = 0, nmesh = 0, rc = 0;
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) { usage(stdout); return 0; }
        else if (!strcmp(argv[i], "--quick")) quick = 1;
        else if (!strcmp(argv[i], "--drivers")) o.drivers = 1;
        else if (!strcmp(argv[i], "--tsv")) o.tsv = 1;
        else if (!strcmp(argv[i], "--runs") && i + 1 < argc) {
            char *end;
            long v = strtol(argv[++i], &end, 10);
            if (*end || v < 1 || v > 15) { fprintf(stderr, "bench-cov: --runs must be 1..15\n"); return 2; }
            o.runs = (int)v;
        } else if (argv[i][0] == '-') { fprintf(stderr, "bench-cov: unknown option '%s'\n", argv[i]); usage(stderr); return 2; }
        else nmesh++;
    }
    if (o.tsv)
        printf("mesh\tnv\tne\tnf\tngrown\tt_patches\tt_assembly\tt_operator\tt_factor\tt_solve\tus_per_edge\tpeak_rss_mb\truns\n");
    if (nmesh) {
        for (i = 1; i < argc && !rc; i++) {
            dt2_mesh *m = NULL;
            if (argv[i][0] == '-') { if (!strcmp(argv[i], "--runs")) i++; continue; }
            if (dt2_mesh_read(argv[i], &m) < 0) { dt2_error_print(stderr, "bench-cov"); return 1; }
            rc = bench(argv[i], m, &o, 0);
            dt2_mesh_free(&m);
        }
        return rc;
    }
    {
        static const int n[3] = {100, 316, 447};
        static const char *nm[3] = {"grid-10k", "grid-100k", "grid-600kE"};
        for (i = 0; i < (quick ? 2 : 3) && !rc; i++) {
            dt2_mesh *m = grid(n[i]);
            if (!m) { dt2_error_context(DT2_ERR_MESH, "grid failed"); dt2_error_print(stderr, "bench-cov"); return 1; }
            rc = bench(nm[i], m, &o, o.drivers && i == 1);
            dt2_mesh_free(&m);
        }
    }
    return rc;
}
