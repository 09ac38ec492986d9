/* cov.h: the covariant-derivative context and its prepared operator, shared by covariant.c and prepared.c
 * (internal; prepared.c builds on covariant.c, never the other way), and the first pass's sink
 * (tensor.c runs it, covariant.c's one-pass operator is one). */
#ifndef DT2_COV_H
#define DT2_COV_H
#include "util.h"

/* The prepared operator (prepared.c builds it): R's entries as functionals of alpha. */
#define DT2_PREP_SEG 4096   /* patches per segment: built and stored independently of thread count */
typedef struct {
    int lo, n;           /* patches lo .. lo+n-1 (edges or faces) */
    int *off;            /* n+1: entries of patch lo+i are off[i] .. off[i+1]-1 */
    int *idx;            /* off[n]: global edge of each entry */
    double *g[2];        /* mean, full: w*off[n] coefficients, g[w*entry + k] (w = 1 edges, 3 faces) */
    int cap;             /* entries allocated */
} dt2_prep_seg;

typedef struct dt2_cov_prep {
    dt2_tensor_opts o;          /* the options it was prepared for */
    int nseg[2];                /* [0] edge, [1] face segments */
    dt2_prep_seg *seg[2];       /* NULL until the functionals are built (bound pairs only: never) */
    int ngrown, nill;           /* as dt2_tensor_new counts them */
    /* dt2_cov_prepare_bind: pairs (alpha, beta) whose right-hand sides R(alpha) beta of both variants
       one pass computes without storing the functionals (pending until the first is asked for) */
    int nbind, pending, counted;
    const double *alpha[DT2_PREP_BIND_MAX], *beta[DT2_PREP_BIND_MAX];
    double *y[2 * DT2_PREP_BIND_MAX]; /* [2 k + v] (v 0 mean, 1 full); NULL once handed out */
} dt2_cov_prep;

struct dt2_cov {
    const dt2_mesh *m;   /* not owned */
    dt2_csr *M;          /* M^Id, |E| x |E| */
    dt2_chol *L;         /* its factorization, computed once */
    int *fpos;           /* 9*nf: index in M->x of entry (fe[3f+c], fe[3f+d]) */
    int *dpos;           /* ne: index of the diagonal entry */
    dt2_cov_prep *prep;  /* NULL until dt2_cov_prepare */
    dt2_timings tm;      /* accumulated */
};

/* The first pass (tensor.c) hands each group of patches id0 .. id0+cnt-1 (cnt <= DT2_FIT_LANES;
 * edges, or faces if is_face) to fn as soon as its block (8 groups) is made: entry l (for the bits l of ok: the
 * patches that did not fail) has fit[l], prof + 12 l (edges) or + 6 l (faces; prof NULL for the
 * mean variant) and, faces only, curl[l].  Called by the pass's threads, each on its own groups. */
typedef struct {
    void (*fn)(void *ctx, int is_face, int id0, int cnt, int ok, const dt2_fit *fit, const double *prof,
               const double *curl);
    void *ctx;
} dt2_tensor_sink;
/* dt2_tensor_opts_check(o), and the oracle variant refused (its tensor is dt2_tensor_oracle's): the
 * options of a first pass; who names the caller in the message. */
int dt2_tensor_pass_check(const dt2_tensor_opts *o, const char *who);
/* dt2_tensor_new with the sink sk (NULL: none); keep 0: T's arrays are not allocated (the groups
 * are made in the threads' work spaces, the sink takes them; *out has the counts and the time only). */
int dt2_tensor_run(const dt2_mesh *m, const double *alpha, const dt2_tensor_opts *o, int keep,
                   const dt2_tensor_sink *sk, dt2_tensor **out);

/* An empty R (values 0) on the pattern of M^Id in *out. */
int dt2_cov_pattern(const dt2_cov *c, dt2_csr **out);
/* omega = (M^Id)^-1 R beta (sizes ne); frees *R.  DT2_OK or < 0. */
int dt2_cov_solve_R(dt2_cov *c, dt2_csr **R, const double *beta, double *omega);
/* Frees a prepared operator (segments included); *p = NULL. */
void dt2_cov_prep_free(dt2_cov_prep **p);

#endif
