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

/* Quadrature point q of face f added to the block B (size 9). */
static void dt2_oracle_point(const dt2_oracle *orc, const double *P[3], const double g[9], double A,
                             int q, double B[9])
{
    double x[3], G[9], W[9], GW[9];
    int c, d, k, r;
    for (k = 0; k < 3; k++) x[k] = dt2_qb[q][0] * P[0][k] + dt2_qb[q][1] * P[1][k] + dt2_qb[q][2] * P[2][k];
    orc->grad(x, G, orc->ctx);
    for (c = 0; c < 3; c++) {                /* W_c = phi_p g_q - phi_q g_p */
        int pp = (c + 1) % 3, qq = (c + 2) % 3;
        for (k = 0; k < 3; k++) W[3 * c + k] = dt2_qb[q][pp] * g[3 * qq + k] - dt2_qb[q][qq] * g[3 * pp + k];
    }
    for (d = 0; d < 3; d++)
        for (r = 0; r < 3; r++)
            GW[3 * d + r] = G[3 * r] * W[3 * d] + G[3 * r + 1] * W[3 * d + 1] + G[3 * r + 2] * W[3 * d + 2];
    for (c = 0; c < 3; c++)
        for (d = 0; d < 3; d++)
            B[3 * c + d] += dt2_qw[q] * A * (W[3 * c] * GW[3 * d] + W[3 * c + 1] * GW[3 * d + 1]
                                             + W[3 * c + 2] * GW[3 * d + 2]);
}

int dt2_tensor_oracle(const dt2_mesh *m, const dt2_oracle *orc, dt2_tensor **out)
{
    dt2_tensor *T = NULL;
    double t0 = dt2_now();
    int f, k, q, status = DT2_OK;
    /* check inputs */
    if (!out) return DT2_ERROR(DT2_ERR_ARG, "tensor_oracle: NULL output");
    *out = NULL;
    if (!m || !orc || !orc->grad)
        return DT2_ERROR(DT2_ERR_ARG, "tensor_oracle: the oracle variant needs a mesh and a dt2_oracle callback");
    T = calloc(1, sizeof *T);
    if (T) T->blk = dt2_malloc((size_t)9 * m->nf, sizeof(double));
    if (!T || !T->blk) { status = DT2_ERROR(DT2_ERR_NOMEM, "tensor_oracle: out of memory"); goto done; }
    T->ne = m->ne; T->nf = m->nf; T->variant = DT2_VARIANT_ORACLE;
    for (f = 0; f < m->nf; f++) {
        const double *P[3] = {m->pos + 3 * m->fv[3 * f], m->pos + 3 * m->fv[3 * f + 1], m->pos + 3 * m->fv[3 * f + 2]};
        double g[9], *B = T->blk + 9 * (size_t)f, A = dt2_oracle_area(P[0], P[1], P[2]);
        dt2_face_gradients(m, f, g, NULL);
        for (k = 0; k < 9; k++) B[k] = 0.0;
        for (q = 0; q < 7; q++) dt2_oracle_point(orc, P, g, A, q, B);
        for (k = 0; k < 9; k++) if (!isfinite(B[k])) {
            status = DT2_ERROR(DT2_ERR_NUMERIC, "tensor_oracle: oracle tensor is not finite on face %d", f);
            goto done;
        }
    }
    T->seconds = dt2_now() - t0;
done:
    if (status < 0) dt2_tensor_free(&T);
    *out = T;
    return status;
}
