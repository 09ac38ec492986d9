/* guard.c: refuse relative errors against an exact omega whose edge integrals are round-off noise. */
#include <math.h>
#include "dt2h.h"

int dt2h_exact_noise_check(const dt2_mesh *m, const dt2h_case *c, const double *we)
{
    double wn = 0.0, an = 0.0;
    if (!m || !c || !we) return DT2_ERROR(DT2_ERR_ARG, "dt2h_exact_noise_check: NULL argument");
    dt2h_field_ctx F = {c, DT2H_OMEGA};
    for (int e = 0; e < m->ne; e++) {
        const double *p = m->pos + 3 * m->ev[2 * e], *q = m->pos + 3 * m->ev[2 * e + 1];
        double mid[3] = {0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), 0.5 * (p[2] + q[2])}, v[3], mx = 0.0;
        const double *pt[3] = {p, q, mid};
        for (int k = 0; k < 3; k++) {   /* |omega| at the ends and the midpoint */
            dt2h_field_ambient(pt[k], v, &F);
            mx = fmax(mx, sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
        }
        wn += we[e] * we[e];
        an += (mx * m->len[e]) * (mx * m->len[e]);
    }
    wn = sqrt(wn), an = sqrt(an);
    if (!(wn > DT2H_NOISE_RATIO * an))
        return DT2_ERROR(DT2_ERR_NUMERIC, "the exact omega's edge integrals are round-off noise on this mesh "
                          "(|we|_2 = %.3e against %.3e for |omega| times the edge lengths, ratio below %.0e): "
                          "relative errors are undefined", wn, an, DT2H_NOISE_RATIO);
    return DT2_OK;
}
