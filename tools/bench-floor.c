/* bench-floor.c: each stage of the covariant-derivative pipeline next to the bare-library floor measured in
 * the same run (issue 13): M^Id assembly, CHOLMOD analyze+factor+solve, the 6-coefficient fits, the operator. */
#define _DEFAULT_SOURCE   /* madvise, MADV_HUGEPAGE */
#include <math.h>
#include <sys/mman.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <cholmod.h>
#include <lapacke.h>
#include <omp.h>
#include "dt2.h"
#include "../core/src/fit.h"   /* the library's lane kernel (internal), timed alone by the fit kernel rows */
#include "../core/src/whitney.h"   /* dt2_patches_ring1 (internal), the unfolding row */

/* OpenBLAS's thread control (linked by the Makefile's -lopenblas; weak: absent with another BLAS) */
extern void openblas_set_num_threads(int n) __attribute__((weak));
extern int openblas_get_num_threads(void) __attribute__((weak));

#define NSAMPLE 2048   /* patches whose fit is timed alone (the floor of the fit pass) */
#define MAXROWS 64

/* a time: wall and process CPU seconds */
typedef struct { double w, c; } tm;

static tm tnow(void)
{
    struct timespec t;
    tm r;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    r.w = dt2_now();
    r.c = (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
    return r;
}
static const tm TINF = {1e30, 1e30};
/* best = min(best, now - t0), wall and CPU separately; returns the elapsed time */
static tm tmin(tm *best, tm t0)
{
    tm t = tnow();
    t.w -= t0.w; t.c -= t0.c;
    if (t.w < best->w) best->w = t.w;
    if (t.c < best->c) best->c = t.c;
    return t;
}
static tm tadd(tm a, tm b) { a.w += b.w; a.c += b.c; return a; }
static tm tscale(tm a, double s) { a.w *= s; a.c *= s; return a; }

typedef struct {
    const char *mesh;
    int ne;
    char stage[64];
    tm lib, floor;       /* seconds, min over runs */
    char target[24];
    char note[512];
} row;

typedef struct { row *r; int n, cap; } table;

static void die(const char *what)
{
    dt2_error_print(stderr, "bench-floor");
    if (what) fprintf(stderr, "bench-floor: %s\n", what);
    exit(1);
}

static row *add_row(table *t, const char *mesh, int ne, const char *stage, tm lib, tm fl,
                    const char *target, const char *note)
{
    row *r;
    if (t->n == t->cap) {
        t->cap = t->cap ? 2 * t->cap : 32;
        t->r = realloc(t->r, (size_t)t->cap * sizeof *t->r);
        if (!t->r) { fprintf(stderr, "bench-floor: out of memory\n"); exit(1); }
    }
    r = t->r + t->n++;
    r->mesh = mesh; r->ne = ne; r->lib = lib; r->floor = fl;
    snprintf(r->stage, sizeof r->stage, "%s", stage);
    snprintf(r->target, sizeof r->target, "%s", target);
    snprintf(r->note, sizeof r->note, "%s", note);
    return r;
}


/* ---- (a) the bare M^Id assembly: CSR filled from the mesh arrays, no library helper ---- */

typedef struct { int n, *p, *j; double *x; } bare_csr;

static void bare_free(bare_csr *A) { free(A->p); free(A->j); free(A->x); memset(A, 0, sizeof *A); }

/* The library's allocation policy (core/src/util.c): blocks of 8 MB or more on 2 MB boundaries with
 * huge pages.  The bare fill allocates the same way, so that the ratio compares the fills and not
 * 4 kB page faults (with plain calloc the bare fill was 2.3x slower than the library at 600k). */
static void *bare_alloc(size_t bytes, int zero)
{
    void *p = NULL;
    if (bytes < ((size_t)8 << 20)) return zero ? calloc(bytes, 1) : malloc(bytes);
    if (posix_memalign(&p, (size_t)2 << 20, bytes) != 0) return NULL;
#ifdef MADV_HUGEPAGE
    madvise(p, bytes, MADV_HUGEPAGE);
#endif
    if (zero) memset(p, 0, bytes);
    return p;
}

/* Whitney mass matrix: row e = e and the other edges of its faces (sorted); the local matrix of face f
 * is int W_c . W_d = sum over the 4 products I(a,b) G(c,d), I = int phi phi / A, G = A grad phi . grad phi. */
static void bare_mass(const dt2_mesh *m, bare_csr *A)
{
    int ne = m->ne, nf = m->nf, e, f;
    A->n = ne;
    A->p = malloc((size_t)(ne + 1) * sizeof(int));
    A->j = bare_alloc((size_t)5 * ne * sizeof(int), 0);
    if (!A->p || !A->j) { fprintf(stderr, "bench-floor: out of memory\n"); exit(1); }
    A->p[0] = 0;
    for (e = 0; e < ne; e++) {
        int *c = A->j + A->p[e], n = 1, s, k, q;
        c[0] = e;
        for (s = 0; s < 2; s++) {
            int g = m->ef[2 * e + s];
            if (g < 0) continue;
            for (k = 0; k < 3; k++) {
                int E = m->fe[3 * g + k];
                if (E == e) continue;
                for (q = n; q > 0 && c[q - 1] > E; q--) c[q] = c[q - 1];
                c[q] = E; n++;
            }
        }
        A->p[e + 1] = A->p[e] + n;
    }
    A->x = bare_alloc((size_t)A->p[ne] * sizeof(double), 1);
    if (!A->x) { fprintf(stderr, "bench-floor: out of memory\n"); exit(1); }
    for (f = 0; f < nf; f++) {
        const double *ct = m->cot + 3 * f;
        double G[9], M[9];
        int c, d;
        for (c = 0; c < 3; c++) {
            G[4 * c] = 0.5 * (ct[(c + 1) % 3] + ct[(c + 2) % 3]);
            G[3 * c + (c + 1) % 3] = G[3 * ((c + 1) % 3) + c] = -0.5 * ct[(c + 2) % 3];
        }
        for (c = 0; c < 3; c++)
            for (d = c; d < 3; d++) {
                int p = (c + 1) % 3, q = (c + 2) % 3, r = (d + 1) % 3, s = (d + 2) % 3;
                double ipr = p == r ? 2.0 / 12 : 1.0 / 12, ips = p == s ? 2.0 / 12 : 1.0 / 12;
                double iqr = q == r ? 2.0 / 12 : 1.0 / 12, iqs = q == s ? 2.0 / 12 : 1.0 / 12;
                double v = ipr * G[3 * q + s] - ips * G[3 * q + r] - iqr * G[3 * p + s] + iqs * G[3 * p + r];
                M[3 * c + d] = M[3 * d + c] = v * m->fsgn[3 * f + c] * m->fsgn[3 * f + d];
            }
        for (c = 0; c < 3; c++) {
            int r = m->fe[3 * f + c], q0 = A->p[r];
            for (d = 0; d < 3; d++) {
                int g = m->fe[3 * f + d], q = q0;
                while (A->j[q] != g) q++;
                A->x[q] += M[3 * c + d];
            }
        }
    }
}

/* max |A - B| / max |B| over the entries, or -1 if the patterns differ */
static double csr_diff(const bare_csr *A, const dt2_csr *B)
{
    double d = 0, s = 0;
    int k, n = B->nrow;
    if (A->n != n || memcmp(A->p, B->p, (size_t)(n + 1) * sizeof(int))
        || memcmp(A->j, B->j, (size_t)B->p[n] * sizeof(int))) return -1;
    for (k = 0; k < B->p[n]; k++) { d = fmax(d, fabs(A->x[k] - B->x[k])); s = fmax(s, fabs(B->x[k])); }
    return s > 0 ? d / s : d;
}

/* ---- (b) CHOLMOD called directly on the same matrix (a symmetric CSR is a CSC) ---- */

enum { V_SUPER_B1, V_SUPER_B2, V_LL_SIMP, V_LDL_SIMP, NVAR };
static const char *vname[NVAR] = {"LL^T supernodal, OpenBLAS 1 thread", "LL^T supernodal, OpenBLAS 2 threads",
                                  "LL^T simplicial", "LDL^T simplicial"};

typedef struct { tm an, fa, so; double *x; } chol_run;   /* one run: elapsed times */

static void blas_threads(int n) { if (openblas_set_num_threads) openblas_set_num_threads(n); }

static void bare_chol(const dt2_csr *A, int v, const double *b, chol_run *out)
{
    cholmod_common cm;
    cholmod_sparse S;
    cholmod_dense B, *X;
    cholmod_factor *L;
    tm t0, junk = TINF;
    size_t n = (size_t)A->nrow;
    cholmod_start(&cm);
    cm.print = 0;
    cm.nmethods = 1; cm.method[0].ordering = CHOLMOD_AMD; cm.postorder = 1;
    cm.supernodal = v <= V_SUPER_B2 ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
    cm.final_ll = v != V_LDL_SIMP;
    blas_threads(v == V_SUPER_B2 ? 2 : 1);
    memset(&S, 0, sizeof S);
    S.nrow = S.ncol = n; S.nzmax = (size_t)A->p[n];
    S.p = A->p; S.i = A->j; S.x = A->x;
    S.stype = 1; S.itype = CHOLMOD_INT; S.xtype = CHOLMOD_REAL; S.dtype = CHOLMOD_DOUBLE;
    S.sorted = 1; S.packed = 1;
    memset(&B, 0, sizeof B);
    B.nrow = n; B.ncol = 1; B.nzmax = n; B.d = n; B.x = (void *)b;
    B.xtype = CHOLMOD_REAL; B.dtype = CHOLMOD_DOUBLE;
    t0 = tnow();
    L = cholmod_analyze(&S, &cm);
    out->an = tmin(&junk, t0);
    t0 = tnow();
    if (!L || !cholmod_factorize(&S, L, &cm) || cm.status != CHOLMOD_OK) die("CHOLMOD factorization failed");
    out->fa = tmin(&junk, t0);
    t0 = tnow();
    X = cholmod_solve(CHOLMOD_A, L, &B, &cm);
    out->so = tmin(&junk, t0);
    if (!X) die("cholmod_solve failed");
    memcpy(out->x, X->x, n * sizeof(double));
    cholmod_free_dense(&X, &cm);
    cholmod_free_factor(&L, &cm);
    cholmod_finish(&cm);
    blas_threads(1);
}

static double vec_diff(const double *x, const double *y, int n)
{
    double d = 0, s = 0;
    int i;
    for (i = 0; i < n; i++) { d = fmax(d, fabs(x[i] - y[i])); s = fmax(s, fabs(y[i])); }
    return s > 0 ? d / s : d;
}

/* ---- (c) the 6-coefficient fit of one patch by LAPACKE dgels ---- */

/* The design matrix of the fit (docs/tensors.md: the six linear 1-forms integrated along the patch's
 * unfolded edges, frame scaled by 1/h) and dgels on it; returns LAPACK's info. */
static int bare_fit(const dt2_patch *p, const double *alpha, double w[6])
{
    double A[6 * DT2_PATCH_MAXE], b[DT2_PATCH_MAXE + 6], work[64 * 6 + 64], s = 1.0 / p->h;
    int n = p->ne, k, info;
    for (k = 0; k < n; k++) {
        const double *g = p->seg + 4 * k;
        double mx = 0.5 * (g[0] + g[2]) * s, my = 0.5 * (g[1] + g[3]) * s;
        double dx = (g[2] - g[0]) * s, dy = (g[3] - g[1]) * s;
        A[k] = dx; A[k + n] = dy;
        A[k + 2 * n] = mx * dx + my * dy; A[k + 3 * n] = my * dx + mx * dy;
        A[k + 4 * n] = mx * dx - my * dy; A[k + 5 * n] = my * dx - mx * dy;
        b[k] = alpha[p->e[k]];
    }
    info = (int)LAPACKE_dgels_work(LAPACK_COL_MAJOR, 'N', n, 6, 1, A, n, b, n, work,
                                   (lapack_int)(sizeof work / sizeof work[0]));
    memcpy(w, b, 6 * sizeof(double));
    return info;
}

/* The same fit by the normal equations: A^t A w = A^t b by LAPACKE dposv (6 x 6 Cholesky). */
static int bare_fit_normal(const dt2_patch *p, const double *alpha, double w[6])
{
    double N[36] = {0}, s = 1.0 / p->h;
    int n = p->ne, k, i, j;
    memset(w, 0, 6 * sizeof(double));
    for (k = 0; k < n; k++) {
        const double *g = p->seg + 4 * k;
        double mx = 0.5 * (g[0] + g[2]) * s, my = 0.5 * (g[1] + g[3]) * s;
        double dx = (g[2] - g[0]) * s, dy = (g[3] - g[1]) * s, bk = alpha[p->e[k]];
        double a[6] = {dx, dy, mx * dx + my * dy, my * dx + mx * dy, mx * dx - my * dy, my * dx - mx * dy};
        for (j = 0; j < 6; j++) {
            for (i = 0; i <= j; i++) N[i + 6 * j] += a[i] * a[j];
            w[j] += a[j] * bk;
        }
    }
    return (int)LAPACKE_dposv_work(LAPACK_COL_MAJOR, 'U', 6, 1, N, 6, w, 6);
}

/* ---- the benchmark of one mesh ---- */

typedef struct { int runs, all, fit; } opts;   /* all: the simplicial variants at every size; fit: the fits only */

/* simplicial factors above this order: 3x slower than supernodal at 300k (docs/performance.md), skipped
 * by default to keep `make bench` short; --all-variants times them anyway */
#define SIMPLICIAL_MAX 400000

static void alpha_of(const dt2_mesh *m, double *a, double *b)
{
    int e;
    for (e = 0; e < m->ne; e++) {      /* alpha = -2xy dx - x^2 dy (midpoint rule), rhs b = sin(e) */
        const double *p = m->pos + 3 * m->ev[2 * e], *q = m->pos + 3 * m->ev[2 * e + 1];
        double x = 0.5 * (p[0] + q[0]), y = 0.5 * (p[1] + q[1]);
        a[e] = -2 * x * y * (q[0] - p[0]) - x * x * (q[1] - p[1]);
        b[e] = sin((double)e);
    }
}

static void bench_assembly(const dt2_mesh *m, const char *name, const opts *o, table *t, dt2_csr **Mout)
{
    tm tl = TINF, tb = TINF, t0;
    double diff;
    bare_csr B = {0};
    dt2_csr *M = NULL;
    char note[160];
    int r;
    for (r = 0; r < 3 * o->runs; r++) {   /* cheap next to the factorization: more repetitions */
        dt2_csr_free(&M); bare_free(&B);
        if (r % 2) { t0 = tnow(); M = dt2_mass1(m); tmin(&tl, t0); }   /* alternate the order */
        t0 = tnow(); bare_mass(m, &B); tmin(&tb, t0);
        if (!(r % 2)) { t0 = tnow(); M = dt2_mass1(m); tmin(&tl, t0); }
        if (!M) die(NULL);
    }
    diff = csr_diff(&B, M);
    if (diff < 0 || diff > 1e-13) die("the bare M^Id differs from dt2_mass1");
    snprintf(note, sizeof note, "dt2_mass1 vs bare CSR fill; same pattern, values within %.1e", diff);
    add_row(t, name, m->ne, "M^Id assembly", tl, tb, "<= 1.2", note);
    bare_free(&B);
    *Mout = M;
}

/* A variant much slower than the best so far is not a candidate: timed once. */
static int slow_variant(tm vt[][3], int v)
{
    int u;
    for (u = 0; u < NVAR; u++)
        if (vt[u][0].w + vt[u][1].w < 0.5 * (vt[v][0].w + vt[v][1].w)) return 1;
    return 0;
}

static void bench_chol(const char *name, const dt2_csr *M, const double *b, const opts *o, table *t)
{
    int n = M->nrow, r, v, best = -1, libv, nrun[NVAR] = {0};
    tm tf = TINF, ts = TINF, t0, vt[NVAR][3];
    double *xl = malloc((size_t)n * sizeof(double)), *xv[NVAR];
    chol_run cr;
    char note[160];
    if (!xl) die("out of memory");
    for (v = 0; v < NVAR; v++) {
        xv[v] = malloc((size_t)n * sizeof(double));
        if (!xv[v]) die("out of memory");
        vt[v][0] = vt[v][1] = vt[v][2] = TINF;
    }
    int runs = n < 100000 ? 3 * o->runs : o->runs;   /* small systems: more repetitions against noise */
    for (r = 0; r < runs; r++) {
        /* v = -1 or NVAR: the library, first on odd runs and last on even ones */
        for (v = r % 2 ? -1 : 0; v < NVAR + (r % 2 ? 0 : 1); v++) {
            if (v < 0 || v == NVAR) {
                dt2_chol *C = NULL;
                blas_threads(2);          /* the library must not depend on the caller's setting */
                t0 = tnow();
                if (dt2_chol_factor(M, &C) < 0) die(NULL);
                tmin(&tf, t0);
                t0 = tnow();
                if (dt2_chol_solve(C, 1, b, xl) < 0) die(NULL);
                tmin(&ts, t0);
                dt2_chol_free(&C);
                continue;
            }
            if ((r > 0 && slow_variant(vt, v)) || (v >= V_LL_SIMP && n > SIMPLICIAL_MAX && !o->all)) continue;
            cr.x = xv[v];
            bare_chol(M, v, b, &cr);
            nrun[v]++;
            if (cr.an.w < vt[v][0].w) vt[v][0] = cr.an;
            if (cr.fa.w < vt[v][1].w) vt[v][1] = cr.fa;
            if (cr.so.w < vt[v][2].w) vt[v][2] = cr.so;
        }
    }
    /* the floor: the fastest bare variant whose result does not depend on a thread count */
    for (v = 0; v < NVAR; v++)
        if (v != V_SUPER_B2 && nrun[v] && (best < 0 || vt[v][0].w + vt[v][1].w < vt[best][0].w + vt[best][1].w)) best = v;
    libv = dt2_chol_variant(n) == DT2_CHOL_SUPERNODAL ? V_SUPER_B1 : V_LL_SIMP;
    snprintf(note, sizeof note, "dt2_chol_factor (%s) vs the fastest bare variant on 1 BLAS thread: %s", vname[libv], vname[best]);
    add_row(t, name, n, "factor (analyze + factorize)", tf, tadd(vt[best][0], vt[best][1]), "<= 1.1", note);
    snprintf(note, sizeof note, "dt2_chol_solve vs cholmod_solve, same variant (%s), 1 rhs", vname[libv]);
    add_row(t, name, n, "solve", ts, vt[libv][2], "", note);
    for (v = 0; v < NVAR; v++) {
        char st[64];
        if (!nrun[v]) continue;
        snprintf(st, sizeof st, "factor vs %s", vname[v]);
        snprintf(note, sizeof note, "bare (%d run%s): analyze %.4f + factorize %.4f s, solve %.4f s; x vs library: %s%.1e",
                 nrun[v], nrun[v] > 1 ? "s" : "", vt[v][0].w, vt[v][1].w, vt[v][2].w,
                 memcmp(xv[v], xl, (size_t)n * sizeof(double)) ? "max rel " : "bitwise, ", vec_diff(xv[v], xl, n));
        add_row(t, name, n, st, tf, tadd(vt[v][0], vt[v][1]), "", note);
    }
    for (v = 0; v < NVAR; v++) free(xv[v]);
    free(xl);
}

/* Floating-point operations of dt2_fit_patch (Householder) on an n-edge patch, counted from the
 * code: design 22n, QR sum_j [3(n-j-1) + 12 + (5-j)(4(n-j-1) + 2)], rcond 184 (norms, R^-1), solve
 * sum_j [4(n-j-1) + 2] + 36 (back substitution), residual 12n.  (The design was counted 14n before
 * the fifth pass: its 22 operations per row are 3 + 3 + 2 + 2 for the midpoint and the increments
 * and 3 for each of the four products.) */
static double fit_flops(int n)
{
    double f = 22.0 * n + 184.0 + 36.0 + 12.0 * n;
    int j;
    for (j = 0; j < 6; j++) f += 3.0 * (n - j - 1) + 12.0 + (5 - j) * (4.0 * (n - j - 1) + 2.0) + 4.0 * (n - j - 1) + 2.0;
    return f;
}

/* This core's clock from /proc/cpuinfo ("cpu MHz"), GHz; 0 if unknown. */
static double cpu_ghz(void)
{
    FILE *fp = fopen("/proc/cpuinfo", "r");
    char line[256];
    double mhz = 0.0;
    if (!fp) return 0.0;
    while (fgets(line, sizeof line, fp))
        if (!strncmp(line, "cpu MHz", 7) && sscanf(strchr(line, ':') ? strchr(line, ':') + 1 : line, "%lf", &mhz) == 1) break;
    fclose(fp);
    return mhz / 1000.0;
}

/* The clock the core runs at, GHz, measured: a chain of dependent integer additions (one per cycle on
 * every x86-64 core), the fastest of 200 chains of 10^6 (0.3 ms each, so that one of them runs
 * without being preempted on a shared machine); 0 where there is no such chain (not x86-64).
 * /proc/cpuinfo gives the nominal clock under a hypervisor (2.60 GHz here), not the boost one. */
static double measured_ghz(void)
{
#if defined(__GNUC__) && defined(__x86_64__)
    double best = 1e30;
    int r;
    for (r = 0; r < 200; r++) {
        long i = 1000000, y = 0;
        double t0 = dt2_now(), t;
        __asm__ volatile("1:\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tsub $4, %1\n\tjnz 1b"
                         : "+r"(y), "+r"(i));
        t = dt2_now() - t0;
        if (t < best) best = t;
    }
    return 1e6 / best * 1e-9;
#else
    return 0.0;
#endif
}

static double patch_edges(const dt2_patch *P, int n)
{
    double s = 0.0;
    int k;
    for (k = 0; k < n; k++) s += P[k].ne;
    return s / n;
}

/* The prepared operator (dt2_cov_prepare once per mesh, then R of each further 1-form), against the
 * same fit floor ff; the further 1-form's R is compared with the direct one. */
static void bench_prepared(const dt2_mesh *m, dt2_cov *c, const double *a, const opts *o, tm ff,
                           const char *name, table *t)
{
    dt2_tensor_opts to = DT2_TENSOR_OPTS_INIT;
    double *a2 = malloc((size_t)m->ne * sizeof(double)), mx = 0.0, md = 0.0;
    tm tpr = TINF, trep = TINF, t0;
    dt2_tensor *T = NULL;
    dt2_csr *R = NULL, *Q = NULL;
    char note[320];
    int r, k;
    if (!a2) die("out of memory");
    for (k = 0; k < m->ne; k++) a2[k] = a[k] * (1.0 + 0.5 * sin(0.001 * k));   /* another 1-form */
    for (r = 0; r < o->runs; r++) {
        t0 = tnow();
        if (dt2_cov_prepare(c, &to) < 0) die(NULL);
        tmin(&tpr, t0);
        t0 = tnow();
        if (dt2_cov_operator_prepared(c, a2, DT2_VARIANT_FULL, &Q) < 0) die(NULL);
        tmin(&trep, t0);
        if (r < o->runs - 1) dt2_csr_free(&Q);
    }
    if (dt2_tensor_new(m, a2, &to, &T) < 0 || dt2_cov_operator(c, T, &R) < 0) die(NULL);
    for (k = 0; k < R->p[R->nrow]; k++) { mx = fmax(mx, fabs(R->x[k])); md = fmax(md, fabs(R->x[k] - Q->x[k])); }
    snprintf(note, sizeof note, "dt2_cov_prepare (once per mesh: patches, QR, adjoints) vs the fits alone; x 600k/|E| = %.3f s",
             tpr.w * 600000.0 / m->ne);
    add_row(t, name, m->ne, "operator prepare (per mesh)", tpr, ff, "", note);
    snprintf(note, sizeof note, "dt2_cov_operator_prepared (full) vs the fits alone; R vs direct: max rel %.1e; x 600k/|E| = %.3f s",
             md / mx, trep.w * 600000.0 / m->ne);
    add_row(t, name, m->ne, "operator (further 1-form, prepared)", trep, ff, "0.2 s @600k", note);
    dt2_tensor_free(&T); dt2_csr_free(&R); dt2_csr_free(&Q);
    free(a2);
}

/* One group of the kernel rows: the lanes of mask out by the kernel of isa, with the residual; the
 * lanes it leaves (grown patches past 32 edges) one at a time, as the library.  Returns failures. */
static int fit_group(const dt2_patch *const pp[DT2_FIT_LANES], int out, int isa, const double *a,
                     const dt2_tensor_opts *to)
{
    dt2_fit fit[DT2_FIT_LANES];
    double res[DT2_FIT_LANES * DT2_PATCH_MAXE];
    int l, bad = 0, left = dt2_fit_lanes_isa(isa, pp, out, a, fit, res, NULL) & out;
    for (l = 0; l < DT2_FIT_LANES; l++)
        if (left >> l & 1) bad += dt2_fit_patch(pp[l], a, to, fit + l, res) < 0;
    return bad;
}

/* The lane kernel on the groups gp[0..ng-1] (masks gout) with its inputs in cache: each thread takes
 * blocks of KBLOCK groups (8 KBLOCK patches, ~75 kB of the patches' rows and alpha: L2) round robin
 * and fits each block nrep times before the next, as the library fits patches it has just built.
 * Returns the number of failed fits. */
#define KBLOCK 16
static int kernel_in_cache(const dt2_patch *(*gp)[DT2_FIT_LANES], const int *gout, int ng, int nrep, int isa,
                           const double *a, const dt2_tensor_opts *to)
{
    int bad = 0;
#pragma omp parallel reduction(+:bad)
    {
        int nt = omp_get_num_threads(), me = omp_get_thread_num(), b0, g, rep;
        for (b0 = me * KBLOCK; b0 < ng; b0 += nt * KBLOCK)
            for (rep = 0; rep < nrep; rep++)
                for (g = b0; g < b0 + KBLOCK && g < ng; g++) bad += fit_group(gp[g], gout[g], isa, a, to);
    }
    return bad;
}

/* Group q of DT2_FIT_LANES patches over the edges, then the faces (ng_all of them): whether it is a
 * face group, its first id; returns its patch count (0 past the last group). */
enum { L8 = DT2_FIT_LANES };
static int ng_all(const dt2_mesh *m) { return (m->ne + L8 - 1) / L8 + (m->nf + L8 - 1) / L8; }
static int lane_group(const dt2_mesh *m, int q, int *is_face, int *i0)
{
    int nge = (m->ne + L8 - 1) / L8, n;
    *is_face = q >= nge, *i0 = L8 * (*is_face ? q - nge : q), n = *is_face ? m->nf : m->ne;
    return q < ng_all(m) ? (n - *i0 < L8 ? n - *i0 : L8) : 0;
}

/* The ring-1 patches of every edge and face, unfolded as dt2_tensor_new does (in parallel, eight
 * patches per thread reused: dt2_patches_ring1): the part of the fit pass before the fits.  Returns
 * the failures. */
static int unfold_all(const dt2_mesh *m)
{
    int bad = 0, g, ng = ng_all(m);
#pragma omp parallel reduction(+:bad)
    {
        dt2_patch *p = malloc(L8 * sizeof *p);
        if (!p) bad++;
        else {
#pragma omp for schedule(dynamic, 64)
            for (g = 0; g < ng; g++) {
                int is_face, i0, cnt = lane_group(m, g, &is_face, &i0);
                bad += dt2_patches_ring1(m, is_face, i0, cnt, p) < 0;
            }
        }
        free(p);
    }
    return bad;
}

/* The lane fits of every edge and face made as the fit pass makes them: per block of DT2_TENSOR_BLOCK
 * groups (64 patches; the edges' blocks, then the faces'), the block unfolded, then fitted
 * (dt2_fit_lanes_unfold_block, dt2_fit_lanes_fit, as tensor.c), alpha read in the mesh's order.
 * The fit steps' seconds, summed over the threads, go to *tfit, the lanes fitted and their flops to
 * *nfit, *nflop.  Returns the failures. */
static int fit_in_pass(const dt2_mesh *m, const double *a, const dt2_tensor_opts *to, double *tfit, long *nfit,
                       double *nflop)
{
    enum { BP = DT2_TENSOR_BLOCK * DT2_FIT_LANES };   /* the pass's block */
    int bad = 0, g, nbe = (m->ne + BP - 1) / BP, nb = nbe + (m->nf + BP - 1) / BP;
    long nf = 0;
    double fl = 0.0, tf = 0.0;
#pragma omp parallel reduction(+:bad, nf, fl, tf)
    {
        dt2_patch *p = malloc(BP * sizeof *p);
        dt2_fit *fit = malloc(BP * sizeof *fit);
        double *res = malloc(sizeof(double) * BP * DT2_PATCH_MAXE), t0;
        uint64_t left, common, done;
        if (!p || !fit || !res) bad++;
        else {
#pragma omp for schedule(dynamic, 8)
            for (g = 0; g < nb; g++) {
                int is_face = g >= nbe, id0 = BP * (is_face ? g - nbe : g), n = is_face ? m->nf : m->ne;
                dt2_fit_lanes_unfold_block(m, id0, n - id0 < BP ? n - id0 : BP, is_face, to, p, &left, &common);
                t0 = dt2_now();
                done = dt2_fit_lanes_fit(p, left, common, a, to, fit, res, NULL);
                tf += dt2_now() - t0;
                for (; done; done &= done - 1) nf++, fl += fit_flops(p[__builtin_ctzll(done)].ne);
            }
        }
        free(p); free(fit); free(res);
    }
    *tfit = tf; *nfit = nf; *nflop = fl;
    return bad;
}

/* The fits: library pass (dt2_tensor_new, mean: patches + fits) against dgels on NSAMPLE patches times
 * |patches|; the library's fit kernel (dt2_fit_patch) on the same sampled patches; the whole operator. */
static void bench_fit(const dt2_mesh *m, const char *name, const double *a, const opts *o, table *t)
{
    dt2_tensor_opts to = DT2_TENSOR_OPTS_INIT, tmean = DT2_TENSOR_OPTS_INIT;
    int np = m->ne + m->nf, ns = np < NSAMPLE ? np : NSAMPLE, r, k, rep, nrep = 1 + 20000 / ns, bad = 0;
    dt2_patch *P = malloc((size_t)ns * sizeof *P);
    int *ord = malloc((size_t)ns * sizeof *ord), ng = 0, isa = dt2_fit_isa_best(), g;
    const dt2_patch *(*gp)[DT2_FIT_LANES] = malloc((size_t)ns * sizeof *gp);   /* groups of one edge count */
    int *gout = malloc((size_t)ns * sizeof *gout);
    tm tu = TINF, tin = TINF, tc = TINF, tk = TINF, tl = TINF, tb = TINF, tn = TINF, tp = TINF, top = TINF, tot = TINF, t0, ff;
    const char *fl;
    dt2_cov *c = NULL;
    char note[512];
    long nfit = 0;
    double nflp = 0.0;
    if (!P || !ord || !gp || !gout) die("out of memory");
    for (k = 0; k < ns; k++) {          /* every (np/ns)-th patch, as the library grew it: edges, then faces */
        long id = (long)k * np / ns;
        dt2_fit fit;
        int st = id < m->ne ? dt2_fit_edge(m, (int)id, a, &to, P + k, &fit, NULL)
                            : dt2_fit_face(m, (int)(id - m->ne), a, &to, P + k, &fit, NULL);
        if (st < 0) die(NULL);
    }
    {   /* the sampled patches by edge count, DT2_FIT_LANES per kernel call (the rest of a count: lanes
         * repeating its first patch, not stored), as dt2_fit_lanes_fit groups them */
        int n, no = 0, i, l;
        for (n = 0; n <= DT2_PATCH_MAXE; n++)
            for (k = 0; k < ns; k++) if (P[k].ne == n) ord[no++] = k;
        for (i = 0; i < ns; i += l) {
            for (l = 0; l < DT2_FIT_LANES && i + l < ns && P[ord[i + l]].ne == P[ord[i]].ne; l++) ;
            for (k = 0; k < DT2_FIT_LANES; k++) gp[ng][k] = P + ord[i + (k < l ? k : 0)];
            gout[ng++] = (1 << l) - 1;
        }
    }
    tmean.variant = DT2_VARIANT_MEAN;
    if (dt2_cov_new_solver(m, DT2_SOLVER_PCG, 0, &c) < 0) die(NULL);   /* the operator's pattern, no factor */
    for (r = 0; r < o->runs; r++) {
        dt2_tensor *T = NULL;
        dt2_csr *R = NULL;
        t0 = tnow();
        for (rep = 0; rep < nrep; rep++) {
#pragma omp parallel for schedule(static) reduction(+:bad)
            for (k = 0; k < ns; k++) {
                double w[6];
                bad += bare_fit(P + k, a, w) != 0;
            }
        }
        tmin(&tb, t0);
        t0 = tnow();
        for (rep = 0; rep < nrep; rep++) {
#pragma omp parallel for schedule(static) reduction(+:bad)
            for (k = 0; k < ns; k++) {
                double w[6];
                bad += bare_fit_normal(P + k, a, w) != 0;
            }
        }
        tmin(&tn, t0);
        t0 = tnow();
        for (rep = 0; rep < nrep; rep++) {
#pragma omp parallel for schedule(static) reduction(+:bad)
            for (k = 0; k < ns; k++) {
                dt2_fit fit;
                double res[DT2_PATCH_MAXE];
                bad += dt2_fit_patch(P + k, a, &to, &fit, res) < 0;
            }
        }
        tmin(&tk, t0);
        t0 = tnow();
        for (rep = 0; rep < nrep; rep++) {
            /* round robin: the groups are sorted by edge count, so contiguous halves would give one
             * thread the small patches and the other the large ones (~9 % idle, measured) */
#pragma omp parallel for schedule(static, 1) reduction(+:bad)
            for (g = 0; g < ng; g++) bad += fit_group(gp[g], gout[g], isa, a, &to);
        }
        tmin(&tl, t0);
        t0 = tnow();
        bad += kernel_in_cache(gp, gout, ng, nrep, isa, a, &to);
        tmin(&tc, t0);
        t0 = tnow();
        bad += unfold_all(m);
        tmin(&tu, t0);
        {
            double tf;
            bad += fit_in_pass(m, a, &to, &tf, &nfit, &nflp);
            if (tf / omp_get_max_threads() < tin.w) tin.w = tf / omp_get_max_threads(), tin.c = tf;
        }
        t0 = tnow();
        if (dt2_tensor_new(m, a, &tmean, &T) < 0) die(NULL);
        tmin(&tp, t0);
        dt2_tensor_free(&T);
        t0 = tnow();
        if (dt2_tensor_new(m, a, &to, &T) < 0 || dt2_cov_operator(c, T, &R) < 0) die(NULL);
        tmin(&tot, t0);
        dt2_tensor_free(&T); dt2_csr_free(&R);
        t0 = tnow();
        if (dt2_cov_operator_alpha(c, a, &to, &R) < 0) die(NULL);
        tmin(&top, t0);
        dt2_csr_free(&R);
    }
    if (bad) die("a sampled fit failed");
    /* the floor: the faster of dgels (QR) and the normal equations (dposv) */
    tb = tscale(tb, 1.0 / nrep); tn = tscale(tn, 1.0 / nrep); tk = tscale(tk, 1.0 / nrep); tl = tscale(tl, 1.0 / nrep); tc = tscale(tc, 1.0 / nrep);
    fl = tn.w < tb.w ? "normal equations (dposv)" : "dgels";
    if (tn.w < tb.w) tb = tn;
    {   /* the kernels' rates against the AVX-512 peak of the cores they ran on */
        double nfl = 0.0, ghz_info = cpu_ghz(), ghz_meas = measured_ghz(), ghz = fmax(ghz_info, ghz_meas), peak;
        int nt = omp_get_max_threads();
        tm tpk;
        for (k = 0; k < ns; k++) nfl += fit_flops(P[k].ne);
        peak = nt * ghz * 1e9 * 2 * 8 * 2;        /* cores x clock x 2 FMA units x 8 doubles x 2 flop */
        snprintf(note, sizeof note, "dt2_fit_lanes_isa (%s, %d patches per call, with residual) vs LAPACKE %s, %d sampled "
                 "patches; the one-patch dt2_fit_patch %.4g s (%.2fx the lanes); %.0f flop/patch (mean %.1f edges): "
                 "%.2f Gflop/s on %d threads (one patch: %.2f)", dt2_fit_isa_name(isa), DT2_FIT_LANES, fl, ns, tk.w,
                 tk.w / tl.w, nfl / ns, patch_edges(P, ns), nfl / tl.w * 1e-9, nt, nfl / tk.w * 1e-9);
        add_row(t, name, m->ne, "fit kernel (sampled patches)", tl, tb, "", note);
        tpk.w = ghz > 0 ? nfl / peak : NAN;
        tpk.c = tpk.w * nt;
        /* no rate by process CPU time: it counts the OpenMP and OpenBLAS threads' idle spinning too */
        snprintf(note, sizeof note, "%.1f %% of the AVX-512 peak %.0f Gflop/s = %d cores x %.2f GHz x 2 FMA units x 8 "
                 "doubles x 2 flop (clock: %.2f GHz measured by a chain of dependent adds, %.2f in /proc/cpuinfo, the "
                 "larger taken); one patch at a time: %.1f %%; the patches lie 10 kB apart, their alpha spread over the mesh "
                 "(~23 lines from L3 per patch: the bound below the pass, which fits what it has just unfolded)",
                 100.0 * nfl / tl.w / peak, peak * 1e-9,
                 nt, ghz, ghz_meas, ghz_info, 100.0 * nfl / tk.w / peak);
        add_row(t, name, m->ne, "fit kernel on sampled patches vs the AVX-512 peak", tl, tpk, "", note);
        snprintf(note, sizeof note, "%.1f %% of the same peak (%.2f Gflop/s): the same groups, each thread's blocks of %d "
                 "groups fitted %d times in a row (in cache, as the fit pass fits the 64 patches of a block it has just "
                 "unfolded); the row above fits %d patches spread over the mesh", 100.0 * nfl / tc.w / peak,
                 nfl / tc.w * 1e-9, KBLOCK, nrep, ns);
        add_row(t, name, m->ne, "fit kernel in cache vs the AVX-512 peak", tc, tpk, "", note);
        {   /* the kernel timed inside the pass's own sequence of steps */
            tm tpp = {nflp / peak, nflp / peak * nt};
            snprintf(note, sizeof note, "%.1f %% of the same peak (%.2f Gflop/s): the %ld lane fits of every edge and "
                     "face (%.0f flop each) as the fit pass makes them (per block of %d groups of %d patches, the "
                     "groups unfolded, then fitted), the fit steps timed (summed over the threads / %d)",
                     100.0 * nflp / tin.w / peak, nflp / tin.w * 1e-9, nfit, nflp / (double)nfit, DT2_TENSOR_BLOCK,
                     DT2_FIT_LANES, nt);
            add_row(t, name, m->ne, "fit kernel in the pass vs the AVX-512 peak", tin, tpp, "<= 5 (20 %)", note);
        }
    }
    ff = tscale(tb, (double)np / ns);
    snprintf(note, sizeof note, "dt2_patch_edges8 / _faces8 (ring 1, eight at a time; dt2_patch_edge / _face for "
             "the lanes they leave) of every edge and face, the fit pass's unfolding alone: %.0f %% of the fit pass; x 600k/|E| = %.3f s", 100.0 * tu.w / tp.w, tu.w * 600000.0 / m->ne);
    add_row(t, name, m->ne, "patch unfolding (ring 1)", tu, ff, "", note);
    snprintf(note, sizeof note, "dt2_tensor_new (mean: unfold + fit) vs %s of one patch x %d patches", fl, np);
    add_row(t, name, m->ne, "fit pass", tp, ff, "", note);
    snprintf(note, sizeof note, "dt2_cov_operator_alpha (full: both passes at once, no tensor kept) vs the fits alone; "
             "x 600k/|E| = %.3f s; with the tensor kept (the row below) %.2fx", top.w * 600000.0 / m->ne, tot.w / top.w);
    add_row(t, name, m->ne, "operator (first 1-form)", top, ff, "0.15 s @600k", note);
    snprintf(note, sizeof note, "dt2_tensor_new (full) + dt2_cov_operator: the tensor kept for other uses (its ~250 "
             "bytes per edge allocated, written, read back) vs the fits alone; x 600k/|E| = %.3f s", tot.w * 600000.0 / m->ne);
    add_row(t, name, m->ne, "operator with its tensor (first 1-form)", tot, ff, "", note);
    bench_prepared(m, c, a, o, ff, name, t);
    dt2_cov_free(&c);
    free(P); free(ord); free(gp); free(gout);
}

static void bench_mesh(const char *path, const opts *o, table *t)
{
    dt2_mesh *m = NULL;
    dt2_csr *M = NULL;
    double *a, *b;
    if (dt2_mesh_read(path, &m) < 0) die(NULL);
    a = malloc((size_t)m->ne * sizeof(double));
    b = malloc((size_t)m->ne * sizeof(double));
    if (!a || !b) die("out of memory");
    alpha_of(m, a, b);
    if (!o->fit) {
        bench_assembly(m, path, o, t, &M);
        bench_chol(path, M, b, o, t);
    }
    bench_fit(m, path, a, o, t);
    dt2_csr_free(&M);
    free(a); free(b);
    dt2_mesh_free(&m);
}

/* OpenBLAS allocates its buffers and threads at its first parallel call: done once before any timing */
static void blas_warmup(void)
{
    enum { N = 400 };
    double *A = malloc(sizeof(double) * N * N);
    int i, j, t;
    if (!A) die("out of memory");
    for (t = 1; t <= 2; t++) {
        blas_threads(t);
        for (j = 0; j < N; j++)
            for (i = 0; i < N; i++) A[i + N * j] = (i == j ? N : 0) + 1.0 / (1 + i + j);
        if (LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'U', N, A, N) != 0) die("warm-up dpotrf failed");
    }
    blas_threads(1);
    free(A);
}

/* ---- output ---- */

static const char *base(const char *p) { const char *s = strrchr(p, '/'); return s ? s + 1 : p; }

static void write_tsv(FILE *fp, const table *t, int runs)
{
    int i;
    fprintf(fp, "mesh\tne\tstage\tlib_s\tfloor_s\tratio\tlib_cpu_s\tfloor_cpu_s\tcpu_ratio\ttarget\truns\tthreads\tnote\n");
    for (i = 0; i < t->n; i++) {
        const row *r = t->r + i;
        /* %.5g: a stage on a tiny mesh takes microseconds, which %.5f printed as 0 */
        fprintf(fp, "%s\t%d\t%s\t%.5g\t%.5g\t%.3f\t%.5g\t%.5g\t%.3f\t%s\t%d\t%d\t%s\n", base(r->mesh), r->ne, r->stage,
                r->lib.w, r->floor.w, r->lib.w / r->floor.w, r->lib.c, r->floor.c, r->lib.c / r->floor.c, r->target, runs,
                omp_get_max_threads(), r->note);
    }
}

static void write_md(FILE *fp, const table *t, int runs)
{
    int i;
    const char *tun = getenv("GLIBC_TUNABLES");
    fprintf(fp, "Each stage next to the bare-library floor measured in the same run (min of %d runs, %d OpenMP "
                "threads; ratio = library / floor, wall and process CPU seconds; GLIBC_TUNABLES %s).\n\n", runs,
            omp_get_max_threads(), tun && *tun ? tun : "unset");
    fprintf(fp, "| mesh | \\|E\\| | stage | library s | floor s | ratio | CPU ratio | target | note |\n");
    fprintf(fp, "|---|---:|---|---:|---:|---:|---:|---|---|\n");
    for (i = 0; i < t->n; i++) {
        const row *r = t->r + i;
        fprintf(fp, "| %s | %d | %s | %.4g | %.4g | %.2f | %.2f | %s | %s |\n", base(r->mesh), r->ne, r->stage, r->lib.w,
                r->floor.w, r->lib.w / r->floor.w, r->lib.c / r->floor.c, r->target, r->note);
    }
}

/* through dt2_output (temp file + rename; a device or FIFO written through, a link refused);
 * returns 0 or prints one line and returns 1 */
static int write_file(const char *path, void (*fn)(FILE *, const table *, int), const table *t, int runs)
{
    dt2_output o;
    if (dt2_output_open(&o, path) != DT2_OK) { dt2_error_print(stderr, "bench-floor"); return 1; }
    fn(o.fp, t, runs);
    if (dt2_output_finish(&o) != DT2_OK) { dt2_error_print(stderr, "bench-floor"); return 1; }
    return 0;
}

static void usage(FILE *fp)
{
    fprintf(fp, "usage: bench-floor [--runs N] [--all-variants] [--fit-only] [--tsv FILE] [--md FILE] mesh.off ...\n"
                "  per mesh: M^Id assembly (dt2_mass1 vs a bare CSR fill), CHOLMOD (dt2_chol vs cholmod_analyze/\n"
                "  factorize/solve called directly: LL^T supernodal with OpenBLAS 1 and 2 threads, LL^T and LDL^T\n"
                "  simplicial), the fits (dt2_tensor_new vs LAPACKE dgels of one patch x |patches|), the operator.\n"
                "  --runs N  repetitions, min reported (1..15, default 3)\n"
                "  --all-variants  the simplicial factorizations above 400k unknowns too (skipped by default)\n"
                "  --fit-only  the fits and the operator only (no assembly, no CHOLMOD)\n"
                "  --tsv / --md FILE  also write the table there (temp file + rename); the markdown goes to stdout\n");
}

int main(int argc, char **argv)
{
    opts o = {3, 0, 0};
    const char *tsv = NULL, *md = NULL;
    table t = {0};
    int i, rc = 0, nmesh = 0;
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) { usage(stdout); return 0; }
        else if (!strcmp(argv[i], "--runs") && i + 1 < argc) {
            char *end;
            long v = strtol(argv[++i], &end, 10);
            if (*end || v < 1 || v > 15) { fprintf(stderr, "bench-floor: --runs must be 1..15\n"); return 2; }
            o.runs = (int)v;
        } else if (!strcmp(argv[i], "--all-variants")) o.all = 1;
        else if (!strcmp(argv[i], "--fit-only")) o.fit = 1;
        else if (!strcmp(argv[i], "--tsv") && i + 1 < argc) tsv = argv[++i];
        else if (!strcmp(argv[i], "--md") && i + 1 < argc) md = argv[++i];
        else if (argv[i][0] == '-') { fprintf(stderr, "bench-floor: unknown option '%s'\n", argv[i]); usage(stderr); return 2; }
        else nmesh++;
    }
    if (!nmesh) { usage(stderr); return 2; }
    blas_warmup();
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--runs") || !strcmp(argv[i], "--tsv") || !strcmp(argv[i], "--md")) { i++; continue; }
        if (argv[i][0] == '-') continue;
        bench_mesh(argv[i], &o, &t);
    }
    write_md(stdout, &t, o.runs);
    if (tsv) rc |= write_file(tsv, write_tsv, &t, o.runs);
    if (md) rc |= write_file(md, write_md, &t, o.runs);
    free(t.r);
    return rc;
}
