/* pcg.c: Jacobi-preconditioned conjugate gradients for SPD CSR matrices (the mass matrix M^Id: few iterations). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "dt2.h"

int dt2_pcg(const dt2_csr *A, const double *b, double rtol, int maxit, double *x, int *iters)
{
    int n, it = 0, status = DT2_OK;
    double *d = NULL, *r = NULL, *z = NULL, *p = NULL, *q = NULL, rz = 0.0, bn = 0.0, rn;
    /* check inputs */
    if (iters) *iters = 0;
    if (!A || !b || !x || A->nrow != A->ncol || A->nrow < 1 || !(rtol > 0) || maxit < 1)
        return DT2_ERROR(DT2_ERR_ARG, "pcg: bad arguments");
    n = A->nrow;
    d = malloc((size_t)n * sizeof(double)), r = malloc((size_t)n * sizeof(double));
    z = malloc((size_t)n * sizeof(double)), p = malloc((size_t)n * sizeof(double));
    q = malloc((size_t)n * sizeof(double));
    if (!d || !r || !z || !p || !q) { status = DT2_ERROR(DT2_ERR_NOMEM, "pcg: out of memory (n = %d)", n); goto done; }
    for (int i = 0; i < n; i++) {
        double a = dt2_csr_get(A, i, i);
        if (!(a > 0)) { status = DT2_ERROR(DT2_ERR_NUMERIC, "pcg: diagonal entry %d is %g, not positive", i, a); goto done; }
        d[i] = 1.0 / a;
        x[i] = 0.0, r[i] = b[i], z[i] = d[i] * b[i], p[i] = z[i];
        rz += r[i] * z[i], bn += b[i] * b[i];
    }
    bn = sqrt(bn), rn = bn;
    while (rn > rtol * bn && it < maxit) {
        double pq = 0.0, rz1 = 0.0, al, be;
        dt2_csr_spmv(A, p, q);
        for (int i = 0; i < n; i++) pq += p[i] * q[i];
        if (!(pq > 0)) { status = DT2_ERROR(DT2_ERR_NUMERIC, "pcg: p^t A p = %g: not positive definite", pq); goto done; }
        al = rz / pq, rn = 0.0;
        for (int i = 0; i < n; i++) {
            x[i] += al * p[i], r[i] -= al * q[i], z[i] = d[i] * r[i];
            rz1 += r[i] * z[i], rn += r[i] * r[i];
        }
        be = rz1 / rz, rz = rz1, rn = sqrt(rn), it++;
        for (int i = 0; i < n; i++) p[i] = z[i] + be * p[i];
    }
    if (rn > rtol * bn)
        status = DT2_ERROR(DT2_ERR_NUMERIC, "pcg: no convergence in %d iterations (|r|/|b| = %.3g)", it,
                           bn > 0 ? rn / bn : rn);
done:
    if (iters) *iters = it;
    free(d), free(r), free(z), free(p), free(q);
    return status;
}

int dt2_solver_choose(int n, int k)
{
    return (k <= 8 || (k <= 16 && n >= 50000)) ? DT2_SOLVER_PCG : DT2_SOLVER_DIRECT;
}

int dt2_solver_from_name(const char *name)
{
    if (!name) return -1;
    if (!strcmp(name, "direct")) return DT2_SOLVER_DIRECT;
    if (!strcmp(name, "pcg")) return DT2_SOLVER_PCG;
    if (!strcmp(name, "auto")) return DT2_SOLVER_AUTO;
    return -1;
}
