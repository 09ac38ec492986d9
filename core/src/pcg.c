/* pcg.c: Jacobi-preconditioned conjugate gradients for SPD CSR matrices (the mass matrix M^Id: few iterations),
 * for one or k right-hand sides sharing one pass over A per iteration; the solver rule. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "util.h"

/* Rows per chunk of the reductions: every dot product is the sum, in chunk order, of per-chunk sums
 * in row order, so the result does not depend on the thread count (chunks are split among the
 * threads, the chunk sums added serially). */
#define PCG_CHUNK 4096
/* Chunks below which a pass runs on one thread (three parallel regions per iteration cost more than
 * they save on a small matrix, and far more on a loaded machine). */
#define PCG_PAR_MIN 8

/* Workspace of a block solve: k interleaved columns (entry i of column c at i k + c) of r, p, q; the
 * iterates are the caller's x[c] themselves (updated in place: 3 k n + n doubles, not 4 k n + n). */
typedef struct {
    int n, k, nch;
    double *d;          /* 1 / diag(A) */
    double *const *x;   /* the caller's solutions, column by column */
    double *r, *p, *q;
    double *part;       /* 3 k sums per chunk */
} pcg_ws;

static void ws_free(pcg_ws *w)
{
    free(w->d), free(w->r), free(w->p), free(w->q), free(w->part);
}

static int ws_alloc(pcg_ws *w, int n, int k)
{
    size_t N = (size_t)n * (size_t)k;
    memset(w, 0, sizeof *w);
    w->n = n, w->k = k, w->nch = (n + PCG_CHUNK - 1) / PCG_CHUNK;
    w->d = dt2_malloc((size_t)n, sizeof(double));
    w->r = dt2_malloc(N, sizeof(double));
    w->p = dt2_malloc(N, sizeof(double)), w->q = dt2_malloc(N, sizeof(double));
    w->part = dt2_malloc((size_t)w->nch * 3 * (size_t)k, sizeof(double));
    return w->d && w->r && w->p && w->q && w->part;
}

/* s[j c + ...] = sum over chunks of part[(ch 3 + j) k + c], in chunk order (j = 0..2). */
static void chunk_sums(const pcg_ws *w, int nj, double *s)
{
    int k = w->k;
    for (int j = 0; j < nj * k; j++) s[j] = 0.0;
    for (int ch = 0; ch < w->nch; ch++)
        for (int j = 0; j < nj; j++)
            for (int c = 0; c < k; c++) s[j * k + c] += w->part[((size_t)ch * 3 + j) * k + c];
}

/* The three passes of an iteration, chunk by chunk.  Each pass's parallel loop calls its chunk
 * step with k a literal for the common block sizes (1: dt2_pcg; 4: the harness's blocks, 2 and 3
 * their remainders; 8, 16), so that the column loops unroll and the sums stay in registers: the
 * same operations in the same order as the generic step, so the same bits (OpenMP outlines the
 * loop before inlining: the literal has to be at the call inside it).  600k edges, 2 threads:
 * k = 1 3.2x, k = 4 1.85x faster than the generic step (docs/performance.md, eleventh pass). */
#define PCG_EACH_K(call, k)                                                                        \
    switch (k) {                                                                                   \
    case 1: call(1); break;                                                                        \
    case 2: call(2); break;                                                                        \
    case 3: call(3); break;                                                                        \
    case 4: call(4); break;                                                                        \
    case 8: call(8); break;                                                                        \
    case 16: call(16); break;                                                                      \
    default: call(k); break;                                                                       \
    }

/* One past the last row of chunk ch. */
static inline int chunk_end(const pcg_ws *w, int ch)
{
    return ch * PCG_CHUNK + PCG_CHUNK < w->n ? ch * PCG_CHUNK + PCG_CHUNK : w->n;
}

/* q = A p on chunk ch for the k columns at once (one pass over A), part[ch][0][c] = p_c . q_c. */
DT2_INLINE void spmm_chunk(const dt2_csr *A, pcg_ws *w, int ch, const int k)
{
    double *pq = w->part + (size_t)ch * 3 * k, acc[DT2_PCG_BLOCK_MAX];
    int i1 = chunk_end(w, ch);
    for (int c = 0; c < k; c++) pq[c] = 0.0;
    for (int i = ch * PCG_CHUNK; i < i1; i++) {
        for (int c = 0; c < k; c++) acc[c] = 0.0;
        for (int t = A->p[i]; t < A->p[i + 1]; t++) {
            const double a = A->x[t], *pj = w->p + (size_t)A->j[t] * k;
            for (int c = 0; c < k; c++) acc[c] += a * pj[c];
        }
        double *qi = w->q + (size_t)i * k;
        const double *pi = w->p + (size_t)i * k;
        for (int c = 0; c < k; c++) qi[c] = acc[c], pq[c] += pi[c] * acc[c];
    }
}

/* One pass of an iteration: call(kk) (a step on chunk ch with k = kk, PCG_EACH_K) on every chunk,
 * in parallel.  A macro, not a function: OpenMP outlines the loop in the function that holds it, so
 * the loop has to be written in each pass's (and for the pass over A, in each target's). */
#define PCG_PASS(w, call)                                                                          \
    do {                                                                                           \
        int nch = (w)->nch;                                                                        \
        DT2_OMP("omp parallel for schedule(static) if (nch >= PCG_PAR_MIN)")                      \
        for (int ch = 0; ch < nch; ch++) {                                                         \
            PCG_EACH_K(call, (w)->k)                                                               \
        }                                                                                          \
    } while (0)
/* The pass over A; under DT2_TGT_AVX512 (spmm_pq_avx512), each of A's values multiplies a row of
 * p as one vector of k doubles. */
#define PCG_SPMM_CALL(kk) spmm_chunk(A, w, ch, kk)

#ifdef DT2_X86_AVX512
/* The pass over A as AVX-512 code, for k >= 4 on a CPU that has it: k = 4 1.05x, 8 1.2x, 16 1.27x
 * faster at 600k edges on 2 threads (the compiler's SSE2 code for 8 or 16 columns was bound by its
 * instructions, not by memory); the same products and sums in the same order, so the same bits
 * (no contraction under -std=c11; test_pcg: block columns of k = 4, 5, 8, 16 bitwise the single
 * solve, which takes the SSE2 pass).  The x/r and p passes gain nothing from it (measured). */
DT2_TGT_AVX512 static void spmm_pq_avx512(const dt2_csr *A, pcg_ws *w)
{
    PCG_PASS(w, PCG_SPMM_CALL);
}
#endif

static void spmm_pq(const dt2_csr *A, pcg_ws *w)
{
#ifdef DT2_X86_AVX512
    if (w->k >= 4 && dt2_cpu_avx512()) {
        spmm_pq_avx512(A, w);
        return;
    }
#endif
    PCG_PASS(w, PCG_SPMM_CALL);
}

/* x += al p, r -= al q on the active columns of chunk ch (al[c] = 0 on the others leaves them as
 * they are); part[ch][1][c] = r . D r, part[ch][2][c] = r . r. */
DT2_INLINE void update_xr_chunk(pcg_ws *w, const double *al, int ch, const int k)
{
    double *rz = w->part + ((size_t)ch * 3 + 1) * k, *rr = rz + k;
    int i1 = chunk_end(w, ch);
    for (int c = 0; c < k; c++) rz[c] = rr[c] = 0.0;
    for (int i = ch * PCG_CHUNK; i < i1; i++) {
        size_t o = (size_t)i * k;
        for (int c = 0; c < k; c++) {
            if (al[c] != 0.0) w->x[c][i] += al[c] * w->p[o + c], w->r[o + c] -= al[c] * w->q[o + c];
            double r = w->r[o + c];
            rz[c] += r * (w->d[i] * r), rr[c] += r * r;
        }
    }
}

static void update_xr(pcg_ws *w, const double *al)
{
#define PCG_CALL(kk) update_xr_chunk(w, al, ch, kk)
    PCG_PASS(w, PCG_CALL);
#undef PCG_CALL
}

/* p = D r + be p on the active columns of chunk ch (be[c] < 0: frozen; first: p = D r). */
DT2_INLINE void update_p_chunk(pcg_ws *w, const double *be, int first, int ch, const int k)
{
    int i1 = chunk_end(w, ch);
    for (int i = ch * PCG_CHUNK; i < i1; i++) {
        size_t o = (size_t)i * k;
        for (int c = 0; c < k; c++) {
            if (first) w->p[o + c] = w->d[i] * w->r[o + c];
            else if (be[c] >= 0.0) w->p[o + c] = w->d[i] * w->r[o + c] + be[c] * w->p[o + c];
        }
    }
}

static void update_p(pcg_ws *w, const double *be, int first)
{
#define PCG_CALL(kk) update_p_chunk(w, be, first, ch, kk)
    PCG_PASS(w, PCG_CALL);
#undef PCG_CALL
}

int dt2_pcg_block(const dt2_csr *A, int k, const double *const *b, double rtol, int maxit, double *const *x,
                  int *iters)
{
    pcg_ws w;
    int n, it = 0, status = DT2_OK, active = 0;
    double s0[3 * DT2_PCG_BLOCK_MAX], rz[DT2_PCG_BLOCK_MAX], bn[DT2_PCG_BLOCK_MAX], rn[DT2_PCG_BLOCK_MAX];
    double al[DT2_PCG_BLOCK_MAX], be[DT2_PCG_BLOCK_MAX];
    int on[DT2_PCG_BLOCK_MAX];
    /* check inputs */
    if (iters) *iters = 0;
    if (!A || !b || !x || A->nrow != A->ncol || A->nrow < 1 || !(rtol > 0) || maxit < 1 || k < 1 ||
        k > DT2_PCG_BLOCK_MAX)
        return DT2_ERROR(DT2_ERR_ARG, "pcg: bad arguments");
    for (int c = 0; c < k; c++)
        if (!b[c] || !x[c]) return DT2_ERROR(DT2_ERR_ARG, "pcg: bad arguments");
    n = A->nrow;
    if (!ws_alloc(&w, n, k)) {
        ws_free(&w);
        return DT2_ERROR(DT2_ERR_NOMEM, "pcg: out of memory (n = %d, k = %d)", n, k);
    }
    for (int i = 0; i < n; i++) {
        double a = dt2_csr_get(A, i, i);
        if (!(a > 0)) { status = DT2_ERROR(DT2_ERR_NUMERIC, "pcg: diagonal entry %d is %g, not positive", i, a); goto done; }
        w.d[i] = 1.0 / a;
    }
    for (int c = 0; c < k; c++)          /* r = b (interleaved), then x = 0 (x[c] may be b[c]) */
        for (int i = 0; i < n; i++) w.r[(size_t)i * k + c] = b[c][i];
    w.x = x;
    for (int c = 0; c < k; c++) memset(x[c], 0, (size_t)n * sizeof(double));
    for (int c = 0; c < k; c++) al[c] = 0.0;
    update_xr(&w, al);                   /* the sums r . D r and r . r of r = b */
    chunk_sums(&w, 3, s0);
    update_p(&w, NULL, 1);
    for (int c = 0; c < k; c++) {
        rz[c] = s0[k + c], bn[c] = rn[c] = sqrt(s0[2 * k + c]);
        on[c] = rn[c] > rtol * bn[c], active += on[c];
    }
    while (active > 0 && it < maxit) {
        spmm_pq(A, &w);
        chunk_sums(&w, 1, s0);
        for (int c = 0; c < k; c++) {
            al[c] = 0.0;
            if (!on[c]) continue;
            if (!(s0[c] > 0)) { status = DT2_ERROR(DT2_ERR_NUMERIC, "pcg: p^t A p = %g: not positive definite", s0[c]); goto done; }
            al[c] = rz[c] / s0[c];
        }
        update_xr(&w, al);
        chunk_sums(&w, 3, s0);
        it++, active = 0;
        for (int c = 0; c < k; c++) {
            be[c] = -1.0;
            if (!on[c]) continue;
            double rz1 = s0[k + c];
            be[c] = rz1 / rz[c], rz[c] = rz1, rn[c] = sqrt(s0[2 * k + c]);
            on[c] = rn[c] > rtol * bn[c], active += on[c];
            if (!on[c]) be[c] = -1.0;    /* converged: p no longer needed */
        }
        if (active > 0) update_p(&w, be, 0);
    }
    for (int c = 0; c < k && status == DT2_OK; c++)
        if (rn[c] > rtol * bn[c])
            status = DT2_ERROR(DT2_ERR_NUMERIC, "pcg: no convergence in %d iterations (|r|/|b| = %.3g%s)", it,
                               bn[c] > 0 ? rn[c] / bn[c] : rn[c], k > 1 ? ", a block column" : "");
done:
    if (iters) *iters = it;
    ws_free(&w);
    return status;
}

int dt2_pcg(const dt2_csr *A, const double *b, double rtol, int maxit, double *x, int *iters)
{
    const double *bb[1] = {b};
    double *xx[1] = {x};
    return dt2_pcg_block(A, 1, bb, rtol, maxit, xx, iters);
}

int dt2_solver_choose(int n, int k)
{
    (void)k;   /* the solves per matrix no longer decide: see dt2.h */
    return n >= DT2_SOLVER_PCG_MIN ? DT2_SOLVER_PCG : DT2_SOLVER_DIRECT;
}

int dt2_solver_from_name(const char *name)
{
    if (!name) return -1;
    if (!strcmp(name, "direct")) return DT2_SOLVER_DIRECT;
    if (!strcmp(name, "pcg")) return DT2_SOLVER_PCG;
    if (!strcmp(name, "auto")) return DT2_SOLVER_AUTO;
    return -1;
}
