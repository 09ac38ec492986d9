/* field.h: internal helpers of the piecewise-constant tensor fields sigma (field.c), shared by laplace.c,
 * poisson.c and curvature.c. */
#ifndef DT2_FIELD_H
#define DT2_FIELD_H
#include "util.h"

/* Relative tolerance below which a tangential eigenvalue counts as negative. */
#define DT2_PSD_RTOL 1e-12

/* u^t S v for a row-major 3x3 S. */
static inline double dt2_qf3(const double *S, const double *u, const double *v)
{
    int a, b;
    double s = 0.0;
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) s += u[a] * S[3 * a + b] * v[b];
    return s;
}
/* The ambient 3x3 tensor (row-major) that the field gives on face f, seen
 * from edge e (only EDGE3 depends on e; e < 0 means "average of f's edges"). */
void dt2_field_S3(const dt2_mesh *m, const dt2_sym_field *s, int f, int e, double S[9]);
/* DT2_OK, or DT2_ERR_ARG (NULL mesh, unknown kind) naming `who`. */
int dt2_field_check(const dt2_mesh *m, const dt2_sym_field *s, const char *who);

#endif
