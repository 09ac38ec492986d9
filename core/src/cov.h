/* cov.h: the covariant-derivative context, shared by covariant.c and prepared.c (internal). */
#ifndef DT2_COV_H
#define DT2_COV_H
#include "util.h"

typedef struct dt2_cov_prep dt2_cov_prep;   /* prepared.c: R's entries as functionals of alpha */

struct dt2_cov {
    const dt2_mesh *m;   /* not owned */
    dt2_csr *M;          /* M^Id, |E| x |E| */
    dt2_chol *L;         /* its factorization, computed once */
    int *fpos;           /* 9*nf: index in M->x of entry (fe[3f+c], fe[3f+d]) */
    int *dpos;           /* ne: index of the diagonal entry */
    dt2_cov_prep *prep;  /* NULL until dt2_cov_prepare */
    dt2_timings tm;      /* accumulated */
};

/* An empty R (values 0) on the pattern of M^Id in *out. */
int dt2_cov_pattern(const dt2_cov *c, dt2_csr **out);
/* M^Id omega = y by the solver chosen at dt2_cov_new_solver (timed as t_solve). */
int dt2_cov_solve(dt2_cov *c, const double *y, double *omega);
/* omega = (M^Id)^-1 R beta (sizes ne); frees *R.  DT2_OK or < 0. */
int dt2_cov_solve_R(dt2_cov *c, dt2_csr **R, const double *beta, double *omega);
void dt2_cov_prep_free(dt2_cov_prep **p);

#endif
