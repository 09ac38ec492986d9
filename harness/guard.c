/* guard.c: refuse relative errors against an exact omega whose edge integrals are round-off noise. */
#include <math.h>
#include <stdlib.h>
#include "dt2h.h"

/* |omega| at x */
static double omega_norm(const double x[3], const dt2h_field_ctx *F)
{
    double v[3];
    dt2h_field_ambient(x, v, (void *)F);
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

int dt2h_exact_noise_check(const dt2_mesh *m, const dt2h_case *c, const double *we)
{
    double wn = 0.0, an = 0.0, *vn;
    unsigned char *done;
    if (!m || !c || !we) return DT2_ERROR(DT2_ERR_ARG, "dt2h_exact_noise_check: NULL argument");
    dt2h_field_ctx F = {c, DT2H_OMEGA};
    /* |omega| at a vertex once, not once per edge end (the same doubles) */
    vn = malloc(sizeof(double) * (size_t)(m->nv > 0 ? m->nv : 1));
    done = calloc((size_t)(m->nv > 0 ? m->nv : 1), 1);
    if (!vn || !done) {
        free(vn);
        free(done);
        return DT2_ERROR(DT2_ERR_NOMEM, "dt2h_exact_noise_check: out of memory");
    }
    for (int e = 0; e < m->ne; e++) {
        const double *p = m->pos + 3 * m->ev[2 * e], *q = m->pos + 3 * m->ev[2 * e + 1];
        double mid[3] = {0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), 0.5 * (p[2] + q[2])}, mx = 0.0;
        for (int k = 0; k < 2; k++) {   /* |omega| at the ends and the midpoint */
            int i = m->ev[2 * e + k];
            if (!done[i]) vn[i] = omega_norm(m->pos + 3 * i, &F), done[i] = 1;
            mx = fmax(mx, vn[i]);
        }
        mx = fmax(mx, omega_norm(mid, &F));
        wn += we[e] * we[e];
        an += (mx * m->len[e]) * (mx * m->len[e]);
    }
    free(vn);
    free(done);
    wn = sqrt(wn), an = sqrt(an);
    if (!(wn > DT2H_NOISE_RATIO * an))
        return DT2_ERROR(DT2_ERR_NUMERIC, "the exact omega's edge integrals are round-off noise on this mesh "
                          "(|we|_2 = %.3e against %.3e for |omega| times the edge lengths, ratio below %.0e): "
                          "relative errors are undefined", wn, an, DT2H_NOISE_RATIO);
    return DT2_OK;
}
