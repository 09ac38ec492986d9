/* many_forms.c: nabla_beta alpha for several 1-forms alpha on one mesh, through the prepared operator.
 *
 *   many_forms MESH.off|MESH.obj [K]
 *
 * dt2_cov_prepare stores the covariant operator's entries as functionals of alpha once per mesh;
 * each further 1-form then costs sparse dot products and one solve with the kept factor of M^Id.
 * The program samples K (default 8) 1-forms alpha_k = (x^k - y) dx + (x y^k) dy and beta = dx,
 * computes omega_k both through dt2_cov_apply_prepared and through the per-1-form path
 * (dt2_cov_derivative, which fits every patch again), and prints the seconds of each path and the
 * largest relative difference of the two omegas (round-off: the sums run in another order).
 * Build against an installed copy:
 *
 *   cc many_forms.c $(pkg-config --cflags --libs dt2) -lm -o many_forms
 *
 * Exit status: 0 ok, 1 failure (one line on stderr), 2 usage. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <dt2.h>

/* Edge integral of (x^k - y) dx + (x y^k) dy along p -> q by 8-point Gauss-Legendre on [0, 1]
 * (exact for k <= 7 along a segment). */
static double edge_integral(int k, const double *p, const double *q)
{
    static const double t[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
    static const double w[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
    double dx = q[0] - p[0], dy = q[1] - p[1], s = 0.0;
    for (int i = 0; i < 8; i++) {
        double u = 0.5 * (1.0 + (i % 2 ? t[i / 2] : -t[i / 2])), x = p[0] + u * dx, y = p[1] + u * dy;
        s += 0.5 * w[i / 2] * ((pow(x, k) - y) * dx + x * pow(y, k) * dy);
    }
    return s;
}

int main(int argc, char **argv)
{
    dt2_mesh *m = NULL;
    dt2_cov *cov = NULL;
    double *alpha = NULL, *beta = NULL, *w1 = NULL, *w2 = NULL, t_prep = 0.0, t_direct = 0.0, diff = 0.0;
    int rc = 1, K = argc > 2 ? atoi(argv[2]) : 8;
    if (argc < 2 || argc > 3 || K < 1 || K > 64) {
        fprintf(stderr, "usage: many_forms MESH.off|MESH.obj [K in 1..64]\n");
        return 2;
    }
    if (dt2_mesh_read(argv[1], &m) < 0) goto fail;
    alpha = malloc(sizeof(double) * m->ne);
    beta = malloc(sizeof(double) * m->ne);
    w1 = malloc(sizeof(double) * m->ne);
    w2 = malloc(sizeof(double) * m->ne);
    if (!alpha || !beta || !w1 || !w2) {
        dt2_error(DT2_ERR_NOMEM, __FILE__, __LINE__, "out of memory");
        goto fail;
    }
    for (int e = 0; e < m->ne; e++) beta[e] = m->pos[3 * m->ev[2 * e + 1]] - m->pos[3 * m->ev[2 * e]];   /* dx */
    if (dt2_cov_new(m, &cov) < 0) goto fail;                  /* M^Id factorized once */
    double t0 = dt2_now();
    if (dt2_cov_prepare(cov, NULL) < 0) goto fail;            /* default options: the full variant's fits */
    t_prep = dt2_now() - t0;
    for (int k = 0; k < K; k++) {
        double num = 0.0, den = 0.0;
        for (int e = 0; e < m->ne; e++)
            alpha[e] = edge_integral(k, m->pos + 3 * m->ev[2 * e], m->pos + 3 * m->ev[2 * e + 1]);
        t0 = dt2_now();
        if (dt2_cov_apply_prepared(cov, alpha, DT2_VARIANT_FULL, beta, w1) < 0) goto fail;
        t_prep += dt2_now() - t0;
        t0 = dt2_now();
        if (dt2_cov_derivative(cov, alpha, beta, NULL, NULL, w2) < 0) goto fail;
        t_direct += dt2_now() - t0;
        for (int e = 0; e < m->ne; e++) {
            num = fmax(num, fabs(w1[e] - w2[e]));
            den = fmax(den, fabs(w2[e]));
        }
        if (den > 0) diff = fmax(diff, num / den);
    }
    printf("%s: |E| %d, %d 1-forms: prepared %.4f s (prepare included), direct %.4f s, max relative difference %.2e\n",
           argv[1], m->ne, K, t_prep, t_direct, diff);
    rc = 0;
fail:
    if (rc) dt2_error_print(stderr, "many_forms");
    dt2_cov_free(&cov);
    dt2_mesh_free(&m);
    free(alpha); free(beta); free(w1); free(w2);
    return rc;
}
