/* hodge.c: the Hodge Laplacian on 1-forms, Delta_1 = d0 M0^-1 d0^t M1 + M1^-1 d1^t M2 d1, and its
 * smallest eigenpairs by ARPACK-NG (dsaupd/dseupd, generalized shift-invert mode 3).
 * Weak form K x = lambda M1 x with K = M1 d0 M0^-1 d0^t M1 + d1^t M2 d1 (docs/hodge.md).  K has a
 * wide stencil, so (K - s M1) y = b is solved through the sparse quasi-definite system
 *     [ d1^t M2 d1 - s M1   M1 d0 ] [y]   [b]
 *     [ d0^t M1             -M0   ] [z] = [0]     (z = M0^-1 d0^t M1 y),
 * which for s < 0 has an LDL^t factorization for every symmetric ordering (SPD and negative
 * definite diagonal blocks): CHOLMOD simplicial LDL^t, factorized once. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <cholmod.h>
#include <arpack/arpack.h>
#include "util.h"

void dt2_hodge_opts_default(dt2_hodge_opts *o)
{
    if (!o) return;
    o->shift = 0.0;
    o->tol = 1e-12;
    o->maxit = 3000;
}

int dt2_hodge1_parts(const dt2_mesh *m, const double *x, double *dx, double *deltax)
{
    dt2_csr *M1 = NULL, *d0 = NULL;
    double *s0 = NULL, *w = NULL;
    int status = DT2_OK, v, f, c;
    if (!m || !x) return DT2_ERROR(DT2_ERR_ARG, "hodge1_parts: NULL argument");
    if (dx)                                            /* d1 x: circulation per face */
        for (f = 0; f < m->nf; f++) {
            dx[f] = 0.0;
            for (c = 0; c < 3; c++) dx[f] += m->fsgn[3 * f + c] * x[m->fe[3 * f + c]];
        }
    if (!deltax) return DT2_OK;
    M1 = dt2_mass1(m);
    d0 = dt2_d0(m);
    s0 = malloc(((size_t)m->nv + 1) * sizeof(double));
    w = malloc(((size_t)m->ne + 1) * sizeof(double));
    if (!M1 || !d0 || !s0 || !w) { status = DT2_ERROR(DT2_ERR_NOMEM, "hodge1_parts: out of memory"); goto done; }
    dt2_star0(m, s0);
    dt2_csr_spmv(M1, x, w);
    memset(deltax, 0, (size_t)m->nv * sizeof(double));  /* delta x = M0^-1 d0^t M1 x */
    for (int e = 0; e < m->ne; e++) {
        deltax[m->ev[2 * e + 1]] += w[e];
        deltax[m->ev[2 * e]] -= w[e];
    }
    for (v = 0; v < m->nv; v++) deltax[v] = s0[v] > 0 ? deltax[v] / s0[v] : 0.0;
done:
    dt2_csr_free(&M1); dt2_csr_free(&d0);
    free(s0); free(w);
    return status;
}

/* The quasi-definite system (upper triangle, CSC = CSR of the symmetric matrix) as
 * triplets: size ne + nv. */
static dt2_csr *hodge_augmented(const dt2_mesh *m, const dt2_csr *M1, double s)
{
    int ne = m->ne, nv = m->nv, f, a, b, r, k, st = DT2_OK;
    dt2_triplet *T = dt2_triplet_new(ne + nv, ne + nv, 9 * m->nf + 2 * M1->p[ne] + nv);
    dt2_csr *M1d0 = NULL, *d0 = dt2_d0(m), *A = NULL;
    double *s0 = malloc(((size_t)nv + 1) * sizeof(double));
    if (!T || !d0 || !s0) goto done;
    M1d0 = dt2_csr_multiply(M1, d0);
    if (!M1d0) goto done;
    dt2_star0(m, s0);
    for (f = 0; f < m->nf; f++)                 /* d1^t M2 d1, M2 = diag(1 / area) */
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++)
                DT2_TADD(st, T, m->fe[3 * f + a], m->fe[3 * f + b],
                         m->fsgn[3 * f + a] * m->fsgn[3 * f + b] / m->area[f]);
    for (r = 0; r < ne; r++)                    /* - s M1 */
        for (k = M1->p[r]; k < M1->p[r + 1]; k++) DT2_TADD(st, T, r, M1->j[k], -s * M1->x[k]);
    for (r = 0; r < ne; r++)                    /* M1 d0 and its transpose */
        for (k = M1d0->p[r]; k < M1d0->p[r + 1]; k++) {
            DT2_TADD(st, T, r, ne + M1d0->j[k], M1d0->x[k]);
            DT2_TADD(st, T, ne + M1d0->j[k], r, M1d0->x[k]);
        }
    for (r = 0; r < nv; r++) DT2_TADD(st, T, ne + r, ne + r, -s0[r]);
    A = dt2_triplet_finish(&T, st);
done:
    dt2_triplet_free(&T);
    dt2_csr_free(&M1d0); dt2_csr_free(&d0);
    free(s0);
    return A;
}

typedef struct {
    cholmod_common cm;
    cholmod_factor *L;
    cholmod_dense *rhs;
    int n, ne;
} hodge_solver;

static int solver_factor(hodge_solver *S, const dt2_csr *A, int ne)
{
    cholmod_sparse *C = NULL;
    SuiteSparse_long *Cp, *Ci;
    long long nzu = 0;
    int r, k, status = DT2_OK;
    S->n = A->nrow; S->ne = ne;
    cholmod_l_start(&S->cm);
    S->cm.print = 0;
    S->cm.nmethods = 1;
    S->cm.method[0].ordering = CHOLMOD_AMD;
    S->cm.supernodal = CHOLMOD_SIMPLICIAL;     /* LDL^t: the system is indefinite */
    S->cm.final_ll = 0;
    for (r = 0; r < A->nrow; r++)
        for (k = A->p[r]; k < A->p[r + 1]; k++) nzu += (A->j[k] <= r);
    C = cholmod_l_allocate_sparse(A->nrow, A->ncol, nzu, 1, 1, 1, CHOLMOD_REAL, &S->cm);
    S->rhs = cholmod_l_allocate_dense(A->nrow, 1, A->nrow, CHOLMOD_REAL, &S->cm);
    if (!C || !S->rhs) { status = DT2_ERROR(DT2_ERR_NOMEM, "hodge: out of memory (n = %d)", A->nrow); goto done; }
    Cp = C->p; Ci = C->i;
    Cp[0] = 0;
    for (r = 0; r < A->nrow; r++) {            /* column r of the upper triangle */
        SuiteSparse_long q = Cp[r];
        for (k = A->p[r]; k < A->p[r + 1] && A->j[k] <= r; k++) { Ci[q] = A->j[k]; ((double *)C->x)[q] = A->x[k]; q++; }
        Cp[r + 1] = q;
    }
    S->L = cholmod_l_analyze(C, &S->cm);
    if (!S->L || !cholmod_l_factorize(C, S->L, &S->cm) || S->cm.status != CHOLMOD_OK)
        status = DT2_ERROR(DT2_ERR_NUMERIC, "hodge: LDL^t factorization of the shifted operator failed (CHOLMOD status %d)",
                           S->cm.status);
done:
    cholmod_l_free_sparse(&C, &S->cm);
    return status;
}

/* y = (K - s M1)^-1 b (sizes ne). */
static int solver_solve(hodge_solver *S, const double *b, double *y)
{
    double *r = S->rhs->x;
    cholmod_dense *X;
    memcpy(r, b, (size_t)S->ne * sizeof(double));
    memset(r + S->ne, 0, (size_t)(S->n - S->ne) * sizeof(double));
    X = cholmod_l_solve(CHOLMOD_A, S->L, S->rhs, &S->cm);
    if (!X) return DT2_ERROR(DT2_ERR_NUMERIC, "hodge: solve failed");
    memcpy(y, X->x, (size_t)S->ne * sizeof(double));
    cholmod_l_free_dense(&X, &S->cm);
    return DT2_OK;
}

static void solver_free(hodge_solver *S)
{
    if (S->n == 0) return;                     /* never started */
    if (S->L) cholmod_l_free_factor(&S->L, &S->cm);
    if (S->rhs) cholmod_l_free_dense(&S->rhs, &S->cm);
    cholmod_l_finish(&S->cm);
}

/* ARPACK's reverse-communication loop (mode 3: OP = (K - sM)^-1 M, B = M). */
static int arpack_loop(hodge_solver *S, const dt2_csr *M1, int nev, int ncv, double tol, int maxit,
                       double *resid, double *V, double *workd, double *workl, int lworkl,
                       a_int *iparam, a_int *ipntr, int *nops)
{
    a_int ido = 0, info = 0, n = S->ne;
    int status = DT2_OK;
    double *tmp = malloc((size_t)n * sizeof(double));
    if (!tmp) return DT2_ERROR(DT2_ERR_NOMEM, "hodge: out of memory");
    iparam[0] = 1; iparam[2] = maxit; iparam[6] = 3;
    for (;;) {
        dsaupd_c(&ido, "G", n, "LM", nev, tol, resid, ncv, V, n, iparam, ipntr, workd, workl, lworkl, &info);
        double *x = workd + ipntr[0] - 1, *y = workd + ipntr[1] - 1;
        if (ido == -1) {
            dt2_csr_spmv(M1, x, tmp);
            status = solver_solve(S, tmp, y);
            ++*nops;
        } else if (ido == 1) {
            status = solver_solve(S, workd + ipntr[2] - 1, y);
            ++*nops;
        } else if (ido == 2) {
            dt2_csr_spmv(M1, x, y);
        } else break;
        if (status != DT2_OK) break;
    }
    free(tmp);
    if (status == DT2_OK && info < 0) status = DT2_ERROR(DT2_ERR_NUMERIC, "hodge: ARPACK dsaupd error %d", (int)info);
    if (status == DT2_OK && info == 1)
        status = DT2_ERROR(DT2_ERR_NUMERIC, "hodge: ARPACK reached %d iterations with %d of %d eigenpairs converged",
                           maxit, (int)iparam[4], nev);
    return status;
}

/* Sort eigenpairs ascending (dseupd returns them ascending in practice; make it a contract). */
static void sort_pairs(int nev, int n, double *lambda, double *X)
{
    for (int i = 1; i < nev; i++)
        for (int j = i; j > 0 && lambda[j] < lambda[j - 1]; j--) {
            double t = lambda[j]; lambda[j] = lambda[j - 1]; lambda[j - 1] = t;
            for (int k = 0; k < n; k++) {
                double u = X[(size_t)j * n + k];
                X[(size_t)j * n + k] = X[(size_t)(j - 1) * n + k];
                X[(size_t)(j - 1) * n + k] = u;
            }
        }
}

int dt2_hodge1_eigs(const dt2_mesh *m, int nev, const dt2_hodge_opts *opts, double *lambda,
                    double *X, dt2_hodge_stats *st)
{
    dt2_hodge_opts o;
    dt2_hodge_stats S0 = {0};
    hodge_solver S;
    dt2_csr *M1 = NULL, *A = NULL;
    double *resid = NULL, *V = NULL, *workd = NULL, *workl = NULL, area = 0, t0 = dt2_now();
    a_int iparam[11] = {0}, ipntr[14] = {0}, info = 0, *select = NULL;
    int status = DT2_OK, n, ncv, lworkl, f;
    memset(&S, 0, sizeof S);
    if (!m || !lambda || !X) return DT2_ERROR(DT2_ERR_ARG, "hodge1_eigs: NULL argument");
    n = m->ne;
    if (nev < 1 || nev >= n - 1) return DT2_ERROR(DT2_ERR_ARG, "hodge1_eigs: nev = %d must be in [1, %d)", nev, n - 1);
    dt2_hodge_opts_default(&o);
    if (opts) o = *opts;
    for (f = 0; f < m->nf; f++) area += m->area[f];
    if (o.shift == 0.0) o.shift = -1e-2 * 4.0 * 3.14159265358979323846 / area;  /* ~1 % of the sphere's first */
    if (!(o.shift < 0.0)) return DT2_ERROR(DT2_ERR_ARG, "hodge1_eigs: shift %g must be negative", o.shift);
    ncv = 2 * nev + 1 < 24 ? 24 : 2 * nev + 1;
    if (ncv > n) ncv = n;
    lworkl = ncv * (ncv + 8);
    M1 = dt2_mass1(m);
    A = M1 ? hodge_augmented(m, M1, o.shift) : NULL;
    resid = calloc((size_t)n, sizeof(double));
    V = malloc((size_t)n * ncv * sizeof(double));
    workd = malloc((size_t)3 * n * sizeof(double));
    workl = malloc((size_t)lworkl * sizeof(double));
    select = calloc((size_t)ncv, sizeof(a_int));
    if (!M1 || !A || !resid || !V || !workd || !workl || !select) {
        status = DT2_ERROR(DT2_ERR_NOMEM, "hodge1_eigs: out of memory (ne = %d)", n);
        goto done;
    }
    for (int k = 0; k < n; k++) resid[k] = 1.0 + 0.5 * sin(0.7 * k + 0.3);  /* deterministic start */
    status = solver_factor(&S, A, n);
    S0.t_factor = dt2_now() - t0;
    if (status == DT2_OK)
        status = arpack_loop(&S, M1, nev, ncv, o.tol, o.maxit, resid, V, workd, workl, lworkl, iparam, ipntr, &S0.nops);
    if (status == DT2_OK) {
        dseupd_c(1, "A", select, lambda, X, n, o.shift, "G", n, "LM", nev, o.tol, resid, ncv, V, n,
                 iparam, ipntr, workd, workl, lworkl, &info);
        if (info != 0) status = DT2_ERROR(DT2_ERR_NUMERIC, "hodge: ARPACK dseupd error %d", (int)info);
        else sort_pairs(nev, n, lambda, X);
    }
    S0.nconv = (int)iparam[4];
    S0.niter = (int)iparam[2];
    S0.shift = o.shift;
    S0.t_total = dt2_now() - t0;
done:
    if (st) *st = S0;
    solver_free(&S);
    dt2_csr_free(&M1); dt2_csr_free(&A);
    free(resid); free(V); free(workd); free(workl); free(select);
    return status;
}
