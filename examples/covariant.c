/* covariant.c: the smallest complete use of the installed dt2 library.
 *
 *   covariant MESH.off|MESH.obj
 *
 * Loads a planar mesh, samples two 1-forms as edge integrals (the paper's Fig. 1
 * "pink" case: alpha = -2xy dx - x^2 dy, beta = dx), computes omega = nabla_beta alpha
 * with the paper's method (mean tensor + Dirac residuals) through the public API and
 * prints the M^Id norm of omega_h and its relative error against the exact
 * omega = -2y dx - 2x dy = d(-2xy).  Build against an installed copy:
 *
 *   cc covariant.c $(pkg-config --cflags --libs dt2) -o covariant
 *
 * Exit status: 0 ok, 1 failure (one line on stderr), 2 usage. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <dt2.h>

/* Edge integral of the 1-form a(x, y) dx + b(x, y) dy along the segment p -> q by
 * Simpson's rule (exact here: the integrands are quadratic along a segment). */
typedef void (*form_fn)(double x, double y, double *a, double *b);
static double edge_integral(form_fn f, const double *p, const double *q)
{
    const double t[3] = {0.0, 0.5, 1.0}, w[3] = {1.0 / 6, 4.0 / 6, 1.0 / 6};
    double dx = q[0] - p[0], dy = q[1] - p[1], s = 0.0;
    for (int k = 0; k < 3; k++) {
        double a, b;
        f(p[0] + t[k] * dx, p[1] + t[k] * dy, &a, &b);
        s += w[k] * (a * dx + b * dy);
    }
    return s;
}
static void alpha_fn(double x, double y, double *a, double *b) { *a = -2 * x * y; *b = -x * x; }
static void beta_fn(double x, double y, double *a, double *b) { (void)x; (void)y; *a = 1; *b = 0; }

/* u^t M v for M |E| x |E|; tmp (size |E|) is workspace. */
static double mdot(const dt2_csr *M, const double *u, const double *v, double *tmp)
{
    double s = 0.0;
    dt2_csr_spmv(M, v, tmp);
    for (int i = 0; i < M->nrow; i++) s += u[i] * tmp[i];
    return s;
}

int main(int argc, char **argv)
{
    dt2_mesh *m = NULL;
    dt2_cov *cov = NULL;
    double *alpha = NULL, *beta = NULL, *omega = NULL, *exact = NULL, *tmp = NULL;
    int rc = 1;
    if (argc != 2) {
        fprintf(stderr, "usage: covariant MESH.off|MESH.obj\n");
        return 2;
    }
    if (dt2_mesh_read(argv[1], &m) < 0) goto fail;
    if (!m->planar) {
        dt2_error(DT2_ERR_ARG, __FILE__, __LINE__, "%s: the example expects a planar mesh", argv[1]);
        goto fail;
    }
    alpha = malloc(sizeof(double) * m->ne);
    beta = malloc(sizeof(double) * m->ne);
    omega = malloc(sizeof(double) * m->ne);
    exact = malloc(sizeof(double) * m->ne);
    tmp = malloc(sizeof(double) * m->ne);
    if (!alpha || !beta || !omega || !exact || !tmp) {
        dt2_error(DT2_ERR_NOMEM, __FILE__, __LINE__, "out of memory");
        goto fail;
    }
    for (int e = 0; e < m->ne; e++) {
        const double *p = m->pos + 3 * m->ev[2 * e], *q = m->pos + 3 * m->ev[2 * e + 1];
        alpha[e] = edge_integral(alpha_fn, p, q);
        beta[e] = edge_integral(beta_fn, p, q);
        exact[e] = -2 * q[0] * q[1] + 2 * p[0] * p[1];   /* d(-2xy) */
    }
    if (dt2_cov_new(m, &cov) < 0) goto fail;
    if (dt2_cov_derivative(cov, alpha, beta, NULL, NULL, omega) < 0) goto fail;   /* default options: full */
    const dt2_csr *M = dt2_cov_mass(cov);
    double nrm = sqrt(mdot(M, omega, omega, tmp)), nex = sqrt(mdot(M, exact, exact, tmp));
    for (int e = 0; e < m->ne; e++) omega[e] -= exact[e];
    double err = sqrt(mdot(M, omega, omega, tmp)) / nex;
    printf("mesh %s: |V| %d |E| %d |F| %d\n", argv[1], m->nv, m->ne, m->nf);
    printf("|omega_h|_M %.6e  |omega|_M %.6e  relative error %.6e\n", nrm, nex, err);
    rc = isfinite(err) ? 0 : 1;
    if (rc) fprintf(stderr, "covariant: the error is not finite\n");
    goto done;
fail:
    dt2_error_print(stderr, "covariant");   /* the library is silent: one line, ours */
done:
    dt2_cov_free(&cov);
    dt2_mesh_free(&m);
    free(alpha), free(beta), free(omega), free(exact), free(tmp);
    return rc;
}
