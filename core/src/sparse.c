/* sparse.c: triplet assembly and CSR algebra, A = sum of (i,j,x) triplets. */
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include "util.h"

dt2_triplet *dt2_triplet_new(int nrow, int ncol, int nmax)
{
    dt2_triplet *T;
    if (nrow < 0 || ncol < 0) { DT2_ERROR(DT2_ERR_ARG, "triplet: negative size"); return NULL; }
    if (nmax < 1) nmax = 1;
    T = calloc(1, sizeof *T);
    if (!T) { DT2_ERROR(DT2_ERR_NOMEM, "triplet: out of memory"); return NULL; }
    T->nrow = nrow; T->ncol = ncol; T->nmax = nmax;
    T->i = malloc((size_t)nmax * sizeof(int));
    T->j = malloc((size_t)nmax * sizeof(int));
    T->x = malloc((size_t)nmax * sizeof(double));
    if (!T->i || !T->j || !T->x) {
        dt2_triplet_free(&T);
        DT2_ERROR(DT2_ERR_NOMEM, "triplet: out of memory (%d entries)", nmax);
    }
    return T;
}

int dt2_triplet_add(dt2_triplet *T, int i, int j, double x)
{
    if (!T) return DT2_ERROR(DT2_ERR_ARG, "triplet_add: NULL triplet");
    if (i < 0 || i >= T->nrow || j < 0 || j >= T->ncol)
        return DT2_ERROR(DT2_ERR_ARG, "triplet_add: (%d,%d) outside %d x %d",
                         i, j, T->nrow, T->ncol);
    if (T->nz == T->nmax) {              /* grow by doubling: amortized O(1) */
        int nmax;
        int *ni, *nj;
        double *nx;
        if (T->nmax > INT_MAX / 2) return DT2_ERROR(DT2_ERR_NOMEM, "triplet_add: too many entries");
        nmax = 2 * T->nmax;
        ni = realloc(T->i, (size_t)nmax * sizeof(int));
        if (ni) T->i = ni;
        nj = realloc(T->j, (size_t)nmax * sizeof(int));
        if (nj) T->j = nj;
        nx = realloc(T->x, (size_t)nmax * sizeof(double));
        if (nx) T->x = nx;
        if (!ni || !nj || !nx) return DT2_ERROR(DT2_ERR_NOMEM, "triplet_add: out of memory");
        T->nmax = nmax;
    }
    T->i[T->nz] = i; T->j[T->nz] = j; T->x[T->nz] = x; T->nz++;
    return DT2_OK;
}

void dt2_triplet_free(dt2_triplet **T)
{
    if (!T || !*T) return;
    free((*T)->i); free((*T)->j); free((*T)->x);
    free(*T); *T = NULL;
}

dt2_csr *dt2_triplet_finish(dt2_triplet **T, int st)
{
    dt2_csr *A = st >= 0 && T && *T ? dt2_csr_from_triplet(*T) : NULL;
    dt2_triplet_free(T);
    return A;
}

/* Allocate an nrow x ncol CSR matrix with room for nz entries. */
static dt2_csr *dt2_csr_alloc(int nrow, int ncol, int nz)
{
    dt2_csr *A = calloc(1, sizeof *A);
    if (!A) { DT2_ERROR(DT2_ERR_NOMEM, "csr: out of memory"); return NULL; }
    A->nrow = nrow; A->ncol = ncol;
    A->p = calloc((size_t)nrow + 1, sizeof(int));
    A->j = malloc((size_t)(nz > 0 ? nz : 1) * sizeof(int));
    A->x = malloc((size_t)(nz > 0 ? nz : 1) * sizeof(double));
    if (!A->p || !A->j || !A->x) {
        dt2_csr_free(&A);
        DT2_ERROR(DT2_ERR_NOMEM, "csr: out of memory (%d x %d, %d entries)", nrow, ncol, nz);
    }
    return A;
}

void dt2_csr_free(dt2_csr **A)
{
    if (!A || !*A) return;
    free((*A)->p); free((*A)->j); free((*A)->x);
    free(*A); *A = NULL;
}

/* Bucket by column, then sweep columns in order into rows: rows come out
 * sorted and duplicates are adjacent, so the whole thing is O(nz + n). */
dt2_csr *dt2_csr_from_triplet(const dt2_triplet *T)
{
    dt2_csr *A = NULL;
    int *cp = NULL, *ci = NULL, *rp = NULL, *last = NULL;
    double *cx = NULL;
    int k, j, i, nz, q;
    if (!T) { DT2_ERROR(DT2_ERR_ARG, "csr_from_triplet: NULL"); return NULL; }
    nz = T->nz;
    cp = calloc((size_t)T->ncol + 1, sizeof(int));
    ci = malloc((size_t)(nz > 0 ? nz : 1) * sizeof(int));
    cx = malloc((size_t)(nz > 0 ? nz : 1) * sizeof(double));
    rp = calloc((size_t)T->nrow + 1, sizeof(int));
    last = malloc((size_t)(T->nrow > 0 ? T->nrow : 1) * sizeof(int));
    if (!cp || !ci || !cx || !rp || !last) { DT2_ERROR(DT2_ERR_NOMEM, "csr_from_triplet: out of memory"); goto done; }
    for (k = 0; k < nz; k++) cp[T->j[k] + 1]++;
    for (j = 0; j < T->ncol; j++) cp[j + 1] += cp[j];
    for (k = 0; k < nz; k++) {                     /* scatter into columns */
        q = cp[T->j[k]]++;
        ci[q] = T->i[k]; cx[q] = T->x[k];
    }
    for (j = T->ncol; j > 0; j--) cp[j] = cp[j - 1];
    cp[0] = 0;
    /* count distinct entries per row */
    for (i = 0; i < T->nrow; i++) last[i] = -1;
    for (j = 0; j < T->ncol; j++)
        for (k = cp[j]; k < cp[j + 1]; k++)
            if (last[ci[k]] != j) { last[ci[k]] = j; rp[ci[k] + 1]++; }
    for (i = 0; i < T->nrow; i++) rp[i + 1] += rp[i];
    A = dt2_csr_alloc(T->nrow, T->ncol, rp[T->nrow]);
    if (!A) goto done;
    memcpy(A->p, rp, ((size_t)T->nrow + 1) * sizeof(int));
    for (i = 0; i < T->nrow; i++) last[i] = -1;
    for (j = 0; j < T->ncol; j++)
        for (k = cp[j]; k < cp[j + 1]; k++) {
            i = ci[k];
            if (last[i] == j) { A->x[rp[i] - 1] += cx[k]; continue; } /* duplicate */
            last[i] = j;
            A->j[rp[i]] = j; A->x[rp[i]] = cx[k]; rp[i]++;
        }
done:
    free(cp); free(ci); free(cx); free(rp); free(last);
    return A;
}

dt2_csr *dt2_csr_transpose(const dt2_csr *A)
{
    dt2_csr *C;
    int *w, i, k, q;
    if (!A) { DT2_ERROR(DT2_ERR_ARG, "csr_transpose: NULL"); return NULL; }
    C = dt2_csr_alloc(A->ncol, A->nrow, A->p[A->nrow]);
    w = calloc((size_t)A->ncol + 1, sizeof(int));
    if (!C || !w) { dt2_csr_free(&C); free(w); DT2_ERROR(DT2_ERR_NOMEM, "csr_transpose: out of memory"); return NULL; }
    for (k = 0; k < A->p[A->nrow]; k++) w[A->j[k]]++;
    for (i = 0; i < A->ncol; i++) C->p[i + 1] = C->p[i] + w[i];
    for (i = 0; i < A->ncol; i++) w[i] = C->p[i];
    for (i = 0; i < A->nrow; i++)                  /* rows in order: C sorted */
        for (k = A->p[i]; k < A->p[i + 1]; k++) {
            q = w[A->j[k]]++;
            C->j[q] = i; C->x[q] = A->x[k];
        }
    free(w);
    return C;
}

/* Gustavson row-by-row product; columns are sorted by a double transpose. */
dt2_csr *dt2_csr_multiply(const dt2_csr *A, const dt2_csr *B)
{
    dt2_csr *C = NULL, *Ct = NULL, *out = NULL;
    int *mark = NULL, i, k, kb, j, nz = 0;
    double *acc = NULL;
    long long cap = 0;
    if (!A || !B) { DT2_ERROR(DT2_ERR_ARG, "csr_multiply: NULL"); return NULL; }
    if (A->ncol != B->nrow) {
        DT2_ERROR(DT2_ERR_ARG, "csr_multiply: %d x %d times %d x %d", A->nrow, A->ncol, B->nrow, B->ncol);
        return NULL;
    }
    mark = malloc((size_t)(B->ncol > 0 ? B->ncol : 1) * sizeof(int));
    acc = malloc((size_t)(B->ncol > 0 ? B->ncol : 1) * sizeof(double));
    if (!mark || !acc) { DT2_ERROR(DT2_ERR_NOMEM, "csr_multiply: out of memory"); goto done; }
    for (j = 0; j < B->ncol; j++) mark[j] = -1;
    for (i = 0; i < A->nrow; i++) {                 /* symbolic: count row sizes */
        int rn = 0;
        for (k = A->p[i]; k < A->p[i + 1]; k++)
            for (kb = B->p[A->j[k]]; kb < B->p[A->j[k] + 1]; kb++)
                if (mark[B->j[kb]] != i) { mark[B->j[kb]] = i; rn++; }
        cap += rn;
    }
    if (cap > INT_MAX) { DT2_ERROR(DT2_ERR_NOMEM, "csr_multiply: product too large"); goto done; }
    C = dt2_csr_alloc(A->nrow, B->ncol, (int)cap);
    if (!C) goto done;
    for (j = 0; j < B->ncol; j++) mark[j] = -1;
    for (i = 0; i < A->nrow; i++) {                 /* numeric */
        int start = nz;
        for (k = A->p[i]; k < A->p[i + 1]; k++) {
            double a = A->x[k];
            for (kb = B->p[A->j[k]]; kb < B->p[A->j[k] + 1]; kb++) {
                j = B->j[kb];
                if (mark[j] != i) { mark[j] = i; acc[j] = 0.0; C->j[nz++] = j; }
                acc[j] += a * B->x[kb];
            }
        }
        for (k = start; k < nz; k++) C->x[k] = acc[C->j[k]];
        C->p[i + 1] = nz;
    }
    Ct = dt2_csr_transpose(C);
    if (Ct) out = dt2_csr_transpose(Ct);
done:
    dt2_csr_free(&C); dt2_csr_free(&Ct);
    free(mark); free(acc);
    return out;
}

/* a A + b B by merging sorted rows. */
dt2_csr *dt2_csr_add(double a, const dt2_csr *A, double b, const dt2_csr *B)
{
    dt2_csr *C;
    int i, ka, kb, nz = 0;
    long long cap;
    if (!A || !B) { DT2_ERROR(DT2_ERR_ARG, "csr_add: NULL"); return NULL; }
    if (A->nrow != B->nrow || A->ncol != B->ncol) {
        DT2_ERROR(DT2_ERR_ARG, "csr_add: %d x %d plus %d x %d", A->nrow, A->ncol, B->nrow, B->ncol);
        return NULL;
    }
    cap = (long long)A->p[A->nrow] + B->p[B->nrow];
    if (cap > INT_MAX) { DT2_ERROR(DT2_ERR_NOMEM, "csr_add: sum too large"); return NULL; }
    C = dt2_csr_alloc(A->nrow, A->ncol, (int)cap);
    if (!C) return NULL;
    for (i = 0; i < A->nrow; i++) {
        ka = A->p[i]; kb = B->p[i];
        while (ka < A->p[i + 1] || kb < B->p[i + 1]) {
            int ja = ka < A->p[i + 1] ? A->j[ka] : A->ncol;
            int jb = kb < B->p[i + 1] ? B->j[kb] : B->ncol;
            if (ja < jb)      { C->j[nz] = ja; C->x[nz] = a * A->x[ka++]; }
            else if (jb < ja) { C->j[nz] = jb; C->x[nz] = b * B->x[kb++]; }
            else              { C->j[nz] = ja; C->x[nz] = a * A->x[ka++] + b * B->x[kb++]; }
            nz++;
        }
        C->p[i + 1] = nz;
    }
    return C;
}

dt2_csr *dt2_csr_diag(int n, const double *d)
{
    dt2_csr *A;
    int i;
    if (n < 0 || (n > 0 && !d)) { DT2_ERROR(DT2_ERR_ARG, "csr_diag: bad arguments"); return NULL; }
    A = dt2_csr_alloc(n, n, n);
    if (!A) return NULL;
    for (i = 0; i < n; i++) { A->p[i + 1] = i + 1; A->j[i] = i; A->x[i] = d[i]; }
    return A;
}

void dt2_csr_spmv(const dt2_csr *A, const double *x, double *y)
{
    int i, k;
    if (!A || !x || !y) return;
    for (i = 0; i < A->nrow; i++) {
        double s = 0.0;
        for (k = A->p[i]; k < A->p[i + 1]; k++) s += A->x[k] * x[A->j[k]];
        y[i] = s;
    }
}

double dt2_csr_get(const dt2_csr *A, int i, int j)
{
    int lo, hi;
    if (!A || i < 0 || i >= A->nrow) return 0.0;
    lo = A->p[i]; hi = A->p[i + 1] - 1;
    while (lo <= hi) {                                  /* rows are sorted */
        int mid = lo + (hi - lo) / 2;
        if (A->j[mid] == j) return A->x[mid];
        if (A->j[mid] < j) lo = mid + 1; else hi = mid - 1;
    }
    return 0.0;
}

dt2_csr *dt2_csr_submatrix(const dt2_csr *A, const int *map, int nsub)
{
    dt2_triplet *T;
    dt2_csr *B;
    int r, k;
    if (!A || !map) { DT2_ERROR(DT2_ERR_ARG, "submatrix: NULL argument"); return NULL; }
    T = dt2_triplet_new(nsub, nsub, A->p[A->nrow] + 1);
    if (!T) return NULL;
    for (r = 0; r < A->nrow; r++) {
        if (map[r] < 0) continue;
        for (k = A->p[r]; k < A->p[r + 1]; k++)
            if (map[A->j[k]] >= 0) dt2_triplet_add(T, map[r], map[A->j[k]], A->x[k]);
    }
    B = dt2_csr_from_triplet(T);
    dt2_triplet_free(&T);
    return B;
}
