/* dirac.c: residual line-Dirac tensors t_ij = t^k + t^l (Eq. 17), T_ij^k (Eq. 18 with d1), profile slopes. */
#include <math.h>
#include "whitney.h"

void dt2_dirac_trace(const dt2_mesh *m, int f, int c, const double A[3], double t[2])
{
    dt2_ti_trace(m, f, c, 1.0 / m->len[m->fe[3 * f + c]], A, t);
}

double dt2_dirac_Tk(const dt2_mesh *m, int f, int c, const double A[3])
{
    double t[2];
    dt2_dirac_trace(m, f, c, A, t);
    return 0.5 * m->len[m->fe[3 * f + c]] * (t[0] + t[1]);
}

int dt2_dirac_T(const dt2_mesh *m, const double *w, double *T, double *D)
{
    int e;
    if (!m || !w || !T) return DT2_ERROR(DT2_ERR_ARG, "dirac_T: NULL argument");
    for (e = 0; e < m->ne; e++) {
        double t0 = 0.0, t1 = 0.0, t[2], A[3];
        int s;
        if (m->ef[2 * e] < 0 || m->ef[2 * e + 1] < 0) {   /* Neumann: no Dirac on the boundary */
            T[e] = 0.0;
            if (D) D[e] = 0.0;
            continue;
        }
        for (s = 0; s < 2; s++) {
            int f = m->ef[2 * e + s];
            dt2_ti_local(m, w, f, A);
            dt2_dirac_trace(m, f, m->ec[2 * e + s], A, t);
            /* k side runs v0 -> v1 (p = v0), l side runs v1 -> v0 (p = v1) */
            if (s == 0) { t0 += t[0]; t1 += t[1]; } else { t1 += t[0]; t0 += t[1]; }
        }
        T[e] = 0.5 * m->len[e] * (t0 + t1);
        if (D) D[e] = t1 - t0;
    }
    return DT2_OK;
}
