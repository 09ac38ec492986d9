/* bench-pcg.c: Jacobi-preconditioned CG against the CHOLMOD factorization on M^Id, for k right-hand sides. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "dt2.h"

/* CPU seconds of this process (less sensitive to a loaded machine than wall time) */
static double cpu_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Y = A X for k vectors stored one after another (n each): one pass over A for all k */
static void spmm(const dt2_csr *A, int k, const double *X, double *Y)
{
    int n = A->nrow;
    for (int r = 0; r < n; r++) {
        double acc[16] = {0};
        for (int q = A->p[r]; q < A->p[r + 1]; q++) {
            double a = A->x[q];
            const double *xc = X + A->j[q];
            for (int c = 0; c < k; c++) acc[c] += a * xc[(size_t)c * n];
        }
        for (int c = 0; c < k; c++) Y[(size_t)c * n + r] = acc[c];
    }
}

/* CG with the Jacobi preconditioner on k systems A x_c = b_c at once (k <= 16), x0 = 0,
 * until |r_c| <= tol |b_c| for every c.  Returns the iteration count, -1 on no convergence
 * within maxit.  x has k*n entries. */
static int pcg_jacobi(const dt2_csr *A, int k, const double *b, double tol, int maxit, double *x)
{
    int n = A->nrow, it = 0, done = 0;
    size_t N = (size_t)n * k;
    double *dinv = malloc(sizeof(double) * n), *r = malloc(sizeof(double) * N);
    double *z = malloc(sizeof(double) * N), *p = malloc(sizeof(double) * N), *q = malloc(sizeof(double) * N);
    double rz[16], bn[16];
    if (!dinv || !r || !z || !p || !q) { it = -2; goto out; }
    for (int i = 0; i < n; i++) dinv[i] = 1.0 / dt2_csr_get(A, i, i);
    for (int c = 0; c < k; c++) {
        double s = 0.0, t = 0.0;
        for (int i = 0; i < n; i++) {
            size_t o = (size_t)c * n + i;
            x[o] = 0.0, r[o] = b[o], z[o] = dinv[i] * r[o], p[o] = z[o];
            s += r[o] * z[o], t += b[o] * b[o];
        }
        rz[c] = s, bn[c] = sqrt(t);
    }
    while (!done && it < maxit) {
        spmm(A, k, p, q);
        it++;
        done = 1;
        for (int c = 0; c < k; c++) {
            double *pc = p + (size_t)c * n, *qc = q + (size_t)c * n, *rc = r + (size_t)c * n;
            double *zc = z + (size_t)c * n, *xc = x + (size_t)c * n, pq = 0.0, rn = 0.0, s = 0.0;
            for (int i = 0; i < n; i++) pq += pc[i] * qc[i];
            double al = rz[c] / pq;
            for (int i = 0; i < n; i++) {
                xc[i] += al * pc[i], rc[i] -= al * qc[i];
                zc[i] = dinv[i] * rc[i];
                s += rc[i] * zc[i], rn += rc[i] * rc[i];
            }
            double be = s / rz[c];
            rz[c] = s;
            for (int i = 0; i < n; i++) pc[i] = zc[i] + be * pc[i];
            if (sqrt(rn) > tol * bn[c]) done = 0;
        }
    }
    if (!done) it = -1;
out:
    free(dinv), free(r), free(z), free(p), free(q);
    return it;
}

/* max_c |x_c - y_c|_inf / |y_c|_inf */
static double rel_diff(int n, int k, const double *x, const double *y)
{
    double worst = 0.0;
    for (int c = 0; c < k; c++) {
        double d = 0.0, s = 0.0;
        for (int i = 0; i < n; i++) {
            size_t o = (size_t)c * n + i;
            d = fmax(d, fabs(x[o] - y[o])), s = fmax(s, fabs(y[o]));
        }
        worst = fmax(worst, s > 0 ? d / s : d);
    }
    return worst;
}

/* k deterministic right-hand sides b = M w_c, w_c = edge integrals of a smooth 1-form
 * (a different one per c) plus a small LCG perturbation */
static void make_rhs(const dt2_mesh *m, const dt2_csr *M, int k, double *b)
{
    int n = m->ne;
    double *w = malloc(sizeof(double) * n * (size_t)k);
    unsigned long long s = 2014;
    for (int c = 0; c < k; c++)
        for (int e = 0; e < n; e++) {
            const double *p = m->pos + 3 * m->ev[2 * e], *q = m->pos + 3 * m->ev[2 * e + 1];
            double mx = 0.5 * (p[0] + q[0]), my = 0.5 * (p[1] + q[1]), mz = 0.5 * (p[2] + q[2]);
            s = s * 6364136223846793005ULL + 1442695040888963407ULL;
            double u = (double)(s >> 11) / 9007199254740992.0 - 0.5;
            w[(size_t)c * n + e] = (cos((c + 1) * mx) + my * mz) * (q[0] - p[0]) +
                                   (sin((c + 2) * my) - mx) * (q[1] - p[1]) + mz * (q[2] - p[2]) + 1e-3 * u;
        }
    spmm(M, k, w, b);
    free(w);
}

int main(int argc, char **argv)
{
    double tol = 1e-12, maxrel = 1e-10;
    int ks[3] = {1, 3, 13}, bad = 0;
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        fprintf(argc < 2 ? stderr : stdout,
                "usage: bench-pcg MESH.off...\n"
                "  M^Id of each mesh: CHOLMOD (analyze+factor, then k solves) against Jacobi-PCG\n"
                "  (k systems at once, |r| <= %g |b|) for k = 1, 3, 13; CPU seconds; one TSV row per\n"
                "  (mesh, k).  Exit 1 if a PCG solution differs from the direct one by more than\n"
                "  %g relative (max norm), or does not converge.\n", tol, maxrel);
        return argc < 2 ? 2 : 0;
    }
    printf("mesh\tne\tnnz\tk\tt_factor\tt_solve\tt_direct\tpcg_iters\tt_pcg\tratio_pcg_direct\trel_diff\n");
    for (int a = 1; a < argc; a++) {
        dt2_mesh *m = NULL;
        if (dt2_mesh_read(argv[a], &m) < 0 || !m) {
            dt2_error_print(stderr, "bench-pcg");
            return 1;
        }
        dt2_csr *M = dt2_mass1(m);
        int n = m->ne;
        double *b = malloc(sizeof(double) * n * 13), *xd = malloc(sizeof(double) * n * 13);
        double *xc = malloc(sizeof(double) * n * 13);
        if (!M || !b || !xd || !xc) { fprintf(stderr, "bench-pcg: %s: out of memory\n", argv[a]); return 1; }
        make_rhs(m, M, 13, b);
        for (int t = 0; t < 3; t++) {
            int k = ks[t];
            dt2_chol *C = NULL;
            double t0 = cpu_now();
            if (dt2_chol_factor(M, &C) < 0) {
                dt2_error_context(dt2_last_status(), "%s", argv[a]);
                dt2_error_print(stderr, "bench-pcg");
                return 1;
            }
            double t1 = cpu_now();
            dt2_chol_solve(C, k, b, xd);
            double t2 = cpu_now();
            int it = pcg_jacobi(M, k, b, tol, 1000, xc);
            double t3 = cpu_now(), rd = rel_diff(n, k, xc, xd);
            dt2_chol_free(&C);
            if (it < 0 || !(rd <= maxrel)) bad = 1;
            printf("%s\t%d\t%d\t%d\t%.4f\t%.4f\t%.4f\t%d\t%.4f\t%.3f\t%.2e\n", argv[a], n, M->p[n], k,
                   t1 - t0, t2 - t1, t2 - t0, it, t3 - t2, (t3 - t2) / (t2 - t0), rd);
            fflush(stdout);
        }
        free(b), free(xd), free(xc);
        dt2_csr_free(&M);
        dt2_mesh_free(&m);
    }
    if (bad) fprintf(stderr, "bench-pcg: a PCG solution missed the direct one by more than %g\n", maxrel);
    return bad;
}
