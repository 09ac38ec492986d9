/* chol.c: A = L L^t by CHOLMOD (AMD ordering); factor once, solve many b. */
#include <stdlib.h>
#include <string.h>
#include <cholmod.h>
#include "dt2.h"

/* Supernodal beats simplicial only on larger systems (M^Id measured here:
 * 0.023 vs 0.032 s at 30k unknowns, 1.71 vs 0.58 s at 300k, 2.28 vs 0.90 s at
 * 600k), so the choice is made by size rather than by CHOLMOD's flop heuristic. */
#define DT2_CHOL_SUPERNODAL_MIN 40000

struct dt2_chol {
    cholmod_common cm;   /* CHOLMOD workspace and settings */
    cholmod_factor *L;   /* the factor */
    int n;               /* order of A */
};

void dt2_chol_free(dt2_chol **C)
{
    if (!C || !*C) return;
    if ((*C)->L) cholmod_l_free_factor(&(*C)->L, &(*C)->cm);
    cholmod_l_finish(&(*C)->cm);
    free(*C); *C = NULL;
}

int dt2_chol_factor(const dt2_csr *A, dt2_chol **out)
{
    dt2_chol *C = NULL;
    cholmod_sparse *S = NULL;
    SuiteSparse_long *Sp, *Si;
    double *Sx;
    int r, k, status = DT2_OK;
    long long nzu = 0;
    /* check inputs */
    if (!out) return DT2_ERROR(DT2_ERR_ARG, "chol_factor: NULL output");
    *out = NULL;
    if (!A || A->nrow != A->ncol || A->nrow < 1)
        return DT2_ERROR(DT2_ERR_ARG, "chol_factor: matrix must be square and non-empty");
    C = calloc(1, sizeof *C);
    if (!C) return DT2_ERROR(DT2_ERR_NOMEM, "chol_factor: out of memory");
    cholmod_l_start(&C->cm);
    C->n = A->nrow;
    C->cm.print = 0;                 /* failures are reported through dt2_error */
    C->cm.nmethods = 1;              /* AMD only: fast and deterministic */
    C->cm.method[0].ordering = CHOLMOD_AMD;
    C->cm.postorder = 1;
    C->cm.final_ll = 1;              /* simplicial LL^t too: an indefinite A must fail */
    C->cm.supernodal = A->nrow >= DT2_CHOL_SUPERNODAL_MIN ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
    /* CSR of a symmetric A is its CSC; keep the upper triangle (row <= col). */
    for (r = 0; r < A->nrow; r++)
        for (k = A->p[r]; k < A->p[r + 1]; k++) nzu += (A->j[k] <= r);
    S = cholmod_l_allocate_sparse(A->nrow, A->ncol, nzu > 0 ? nzu : 1, 1, 1, 1,
                                  CHOLMOD_REAL, &C->cm);
    if (!S) { status = DT2_ERROR(DT2_ERR_NOMEM, "chol_factor: out of memory (n = %d)", A->nrow); goto done; }
    Sp = S->p; Si = S->i; Sx = S->x;
    Sp[0] = 0;
    for (r = 0; r < A->nrow; r++) {
        SuiteSparse_long q = Sp[r];
        for (k = A->p[r]; k < A->p[r + 1] && A->j[k] <= r; k++) { Si[q] = A->j[k]; Sx[q] = A->x[k]; q++; }
        Sp[r + 1] = q;
    }
    C->L = cholmod_l_analyze(S, &C->cm);
    if (!C->L) { status = DT2_ERROR(DT2_ERR_NUMERIC, "chol_factor: analysis failed (CHOLMOD status %d)", C->cm.status); goto done; }
    cholmod_l_factorize(S, C->L, &C->cm);
    if (C->cm.status == CHOLMOD_NOT_POSDEF || C->L->minor < (size_t)C->n) {
        status = DT2_ERROR(DT2_ERR_NUMERIC, "chol_factor: matrix (n = %d) is not positive definite "
                           "(pivot %ld)", C->n, (long)C->L->minor);
        goto done;
    }
    if (C->cm.status != CHOLMOD_OK) {
        status = DT2_ERROR(C->cm.status == CHOLMOD_OUT_OF_MEMORY ? DT2_ERR_NOMEM : DT2_ERR_NUMERIC,
                           "chol_factor: CHOLMOD status %d", C->cm.status);
        goto done;
    }
done:
    if (S) cholmod_l_free_sparse(&S, &C->cm);
    if (status < 0) dt2_chol_free(&C);
    *out = C;
    return status;
}

int dt2_chol_solve(dt2_chol *C, int nrhs, const double *b, double *x)
{
    cholmod_dense *B = NULL, *X = NULL;
    int status = DT2_OK;
    size_t n;
    /* check inputs */
    if (!C || !C->L || nrhs < 0 || (nrhs > 0 && (!b || !x)))
        return DT2_ERROR(DT2_ERR_ARG, "chol_solve: bad arguments");
    if (nrhs == 0) return DT2_OK;
    n = (size_t)C->n;
    B = cholmod_l_allocate_dense(n, (size_t)nrhs, n, CHOLMOD_REAL, &C->cm);
    if (!B) { status = DT2_ERROR(DT2_ERR_NOMEM, "chol_solve: out of memory"); goto done; }
    memcpy(B->x, b, n * (size_t)nrhs * sizeof(double));
    X = cholmod_l_solve(CHOLMOD_A, C->L, B, &C->cm);
    if (!X) { status = DT2_ERROR(DT2_ERR_NUMERIC, "chol_solve: CHOLMOD status %d", C->cm.status); goto done; }
    memcpy(x, X->x, n * (size_t)nrhs * sizeof(double));
done:
    if (B) cholmod_l_free_dense(&B, &C->cm);
    if (X) cholmod_l_free_dense(&X, &C->cm);
    return status;
}
