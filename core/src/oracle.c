/* oracle.c: the oracle variant's tensor: Galerkin blocks int_f W_c^t G W_d of an exact nabla alpha
 * (7-point degree-5 quadrature), the reference that isolates the discretization of the tensor. */
#include <math.h>
#include "util.h"

static const double dt2_qb[7][3] = {
    {1.0 / 3, 1.0 / 3, 1.0 / 3},
    {0.059715871789770, 0.470142064105115, 0.470142064105115},
    {0.470142064105115, 0.059715871789770, 0.470142064105115},
    {0.470142064105115, 0.470142064105115, 0.059715871789770},
    {0.797426985353087, 0.101286507323456, 0.101286507323456},
    {0.101286507323456, 0.797426985353087, 0.101286507323456},
    {0.101286507323456, 0.101286507323456, 0.797426985353087}};
static const double dt2_qw[7] = {0.225, 0.132394152788506, 0.132394152788506, 0.132394152788506,
                                 0.125939180544827, 0.125939180544827, 0.125939180544827};

/* Ambient area of face f (the oracle is ambient). */
static double dt2_oracle_area(const double *p0, const double *p1, const double *p2)
{
    double u[3], w[3], N[3];
    int k;
    for (k = 0; k < 3; k++) { u[k] = p1[k] - p0[k]; w[k] = p2[k] - p0[k]; }
    N[0] = u[1] * w[2] - u[2] * w[1]; N[1] = u[2] * w[0] - u[0] * w[2]; N[2] = u[0] * w[1] - u[1] * w[0];
    return 0.5 * sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
}

/* The local Whitney fields W_c = phi_p g_q - phi_q g_p (c = 0..2, rows of W) at point q. */
static void dt2_oracle_whitney(const double g[9], int q, double W[9])
{
    int c, k;
    for (c = 0; c < 3; c++) {
        int pp = (c + 1) % 3, qq = (c + 2) % 3;
        for (k = 0; k < 3; k++) W[3 * c + k] = dt2_qb[q][pp] * g[3 * qq + k] - dt2_qb[q][qq] * g[3 * pp + k];
    }
}

/* The tensor G at quadrature point q (Whitney fields W there) added to the block B (size 9). */
static void dt2_oracle_add(const double G[9], const double W[9], double A, int q, double B[9])
{
    double GW[9];
    int c, d, r;
    for (d = 0; d < 3; d++)
        for (r = 0; r < 3; r++)
            GW[3 * d + r] = G[3 * r] * W[3 * d] + G[3 * r + 1] * W[3 * d + 1] + G[3 * r + 2] * W[3 * d + 2];
    for (c = 0; c < 3; c++)
        for (d = 0; d < 3; d++)
            B[3 * c + d] += dt2_qw[q] * A * (W[3 * c] * GW[3 * d] + W[3 * c + 1] * GW[3 * d + 1]
                                             + W[3 * c + 2] * GW[3 * d + 2]);
}

/* dt2_oracle_n of one dt2_oracle */
static void dt2_oracle_one(const double x[3], int n, double (*G)[9], void *ctx)
{
    const dt2_oracle *orc = ctx;
    (void)n;
    orc->grad(x, G[0], orc->ctx);
}

int dt2_tensor_oracle(const dt2_mesh *m, const dt2_oracle *orc, dt2_tensor **out)
{
    dt2_oracle_n one = {dt2_oracle_one, (void *)orc};
    if (!out) return DT2_ERROR(DT2_ERR_ARG, "tensor_oracle: NULL output");
    *out = NULL;
    if (!m || !orc || !orc->grad)
        return DT2_ERROR(DT2_ERR_ARG, "tensor_oracle: the oracle variant needs a mesh and a dt2_oracle callback");
    return dt2_tensor_oracle_n(m, &one, 1, out);
}

int dt2_tensor_oracle_n(const dt2_mesh *m, const dt2_oracle_n *orc, int n, dt2_tensor **out)
{
    double (*G)[9] = NULL;
    double t0 = dt2_now();
    int f, j, k, q, status = DT2_OK;
    /* check inputs */
    if (!out || n < 1) return DT2_ERROR(DT2_ERR_ARG, "tensor_oracle: NULL output or no oracle");
    for (j = 0; j < n; j++) out[j] = NULL;
    if (!m || !orc || !orc->grad_n)
        return DT2_ERROR(DT2_ERR_ARG, "tensor_oracle: the oracle variant needs a mesh and a dt2_oracle callback");
    G = dt2_malloc((size_t)n, sizeof *G);
    for (j = 0; G && j < n; j++) {
        dt2_tensor *T = out[j] = calloc(1, sizeof *T);
        if (!T || !(T->blk = dt2_malloc((size_t)9 * m->nf, sizeof(double)))) break;
        T->ne = m->ne; T->nf = m->nf; T->variant = DT2_VARIANT_ORACLE;
    }
    if (!G || j < n) { status = DT2_ERROR(DT2_ERR_NOMEM, "tensor_oracle: out of memory"); goto done; }
    for (f = 0; f < m->nf; f++) {
        const double *P[3] = {m->pos + 3 * m->fv[3 * f], m->pos + 3 * m->fv[3 * f + 1], m->pos + 3 * m->fv[3 * f + 2]};
        double g[9], W[9], A = dt2_oracle_area(P[0], P[1], P[2]);
        dt2_face_gradients(m, f, g, NULL);
        for (j = 0; j < n; j++)
            for (k = 0; k < 9; k++) out[j]->blk[9 * (size_t)f + k] = 0.0;
        for (q = 0; q < 7; q++) {   /* the point, its Whitney fields: once for the n oracles */
            double x[3];
            for (k = 0; k < 3; k++) x[k] = dt2_qb[q][0] * P[0][k] + dt2_qb[q][1] * P[1][k] + dt2_qb[q][2] * P[2][k];
            orc->grad_n(x, n, G, orc->ctx);
            dt2_oracle_whitney(g, q, W);
            for (j = 0; j < n; j++) dt2_oracle_add(G[j], W, A, q, out[j]->blk + 9 * (size_t)f);
        }
        for (j = 0; j < n; j++)
            for (k = 0; k < 9; k++) if (!isfinite(out[j]->blk[9 * (size_t)f + k])) {
                status = DT2_ERROR(DT2_ERR_NUMERIC, "tensor_oracle: oracle tensor is not finite on face %d", f);
                goto done;
            }
    }
    double sec = (dt2_now() - t0) / n;   /* the pass's time, shared */
    for (j = 0; j < n; j++) out[j]->seconds = sec;
done:
    free(G);
    if (status < 0)
        for (j = 0; j < n; j++) dt2_tensor_free(&out[j]);
    return status;
}
