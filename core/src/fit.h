/* fit.h: the least-squares fit's factored design, shared by fit.c and prepared.c (the operator as
 * functionals of alpha reuses a patch's QR for every 1-form). */
#ifndef DT2_FIT_H
#define DT2_FIT_H
#include <stdint.h>
#include "util.h"

/* Householder QR of a patch's n x 6 design (column-major, leading dimension n). */
typedef struct {
    int n;                         /* rows = the patch's edges */
    int ok;                        /* 1: the fit used this QR (Householder, R nonsingular) */
    double A0[6 * DT2_PATCH_MAXE]; /* the design (dt2_fit_design), kept for the residual */
    double A[6 * DT2_PATCH_MAXE];  /* R on and above the diagonal, reflector j below it: v_j = (1, A[j+1.., j]) */
    double tau[6];                 /* reflector weights; 0 where column j was already reduced */
} dt2_fit_qr;

/* The design of p in the frame scaled by 1/p->h: A (n x 6) holds the integrals of the six
 * basis 1-forms along the patch's edges. */
void dt2_fit_design(const dt2_patch *p, double *A);
/* w (size 6) = R^-1 Q^T b: the least-squares solution; b (size n) is overwritten by Q^T b. */
void dt2_fit_qr_solve(const dt2_fit_qr *q, double *b, double w[6]);
/* The fit rule of dt2_fit_edge (is_face 0) / dt2_fit_face (1), with the design and the QR of the
 * patch used in *qr (qr->ok 0 when that fit did not go through the Householder QR).  alpha NULL (resid NULL):
 * the patch choice only, which depends on the mesh alone (fit->v is then 0). */
int dt2_fit_rule_qr(const dt2_mesh *m, int id, int is_face, const double *alpha, const dt2_tensor_opts *o,
                    dt2_patch *p, dt2_fit *fit, double *resid, dt2_fit_qr *qr);

/* Patches fitted side by side by dt2_fit_lanes_fit (one AVX-512 register of doubles); their largest
 * edge count (ring-1 patches: <= 13). */
#define DT2_FIT_LANES 8
#define DT2_FIT_LANES_MAXE 32
/* The fit rule of ring-1 patches, in two steps so that a caller can unfold several groups before
 * it fits them all (each step's code then stays in the instruction cache, and the kernel's lanes
 * fill across the groups; docs/performance.md, tenth and eleventh passes).
 * dt2_fit_lanes_unfold builds the patches of ids id0 .. id0+cnt-1 (cnt <= DT2_FIT_LANES) into
 * p[0..cnt-1] and returns the lanes the kernel may fit (0: none; the scalar rule then builds and
 * raises any error), *common those of them the eight-lane builders made (one edge count).
 * dt2_fit_lanes_fit fits the patches p[s] of the slots s of the mask left (s < 64): a group of 8
 * slots (8 j .. 8 j + 7) all in common as it is, the other slots DT2_FIT_LANES of one edge count per
 * kernel call, whatever their groups.  It returns the mask of the slots where dt2_fit_rule_qr
 * accepts the ring-1 Householder fit, with that very fit (bitwise) in fit[s], resid + s *
 * DT2_PATCH_MAXE (alpha and resid not NULL), qr[s] (qr not NULL); the other slots (other drivers,
 * growth) need dt2_fit_rule_qr. */
int dt2_fit_lanes_unfold(const dt2_mesh *m, int id0, int cnt, int is_face, const dt2_tensor_opts *o,
                         dt2_patch *p, int *common);
/* Groups of DT2_FIT_LANES patches the first pass (tensor.c) unfolds before it fits them (<= 64
 * patches: one mask). */
#define DT2_TENSOR_BLOCK 8
/* The first step on a block: the patches of ids id0 .. id0+cnt-1 (cnt <= 8 DT2_TENSOR_BLOCK) unfolded
 * group by group into p[0..cnt-1], their masks (slot 8 j + l: group j's lane l) in *left, *common. */
void dt2_fit_lanes_unfold_block(const dt2_mesh *m, int id0, int cnt, int is_face, const dt2_tensor_opts *o,
                                dt2_patch *p, uint64_t *left, uint64_t *common);
uint64_t dt2_fit_lanes_fit(const dt2_patch *p, uint64_t left, uint64_t common, const double *alpha,
                           const dt2_tensor_opts *o, dt2_fit *fit, double *resid, dt2_fit_qr *qr);
/* Both steps on one group (dt2_cov_prepare's patches, each group's functionals made at once: blocks
 * measured 0.99x there, 12 pairs). */
int dt2_fit_rule_lanes(const dt2_mesh *m, int id0, int cnt, int is_face, const double *alpha,
                       const dt2_tensor_opts *o, dt2_patch *p, dt2_fit *fit, double *resid, dt2_fit_qr *qr);
/* g (size n) = Q [R^-T y; 0], the functional b -> y . w(b) of the least-squares solution, of the
 * cnt <= DT2_FIT_LANES vectors y = Y + 6 l into g = G + l * DT2_PATCH_MAXE, at once. */
void dt2_fit_qr_adjoint_lanes(const dt2_fit_qr *q, int cnt, const double *Y, double *G);

/* The instruction sets the lane kernels are compiled for (chosen at run time: the best the CPU
 * runs); every one gives the same bits.  Exposed for the tests and the benchmark. */
enum { DT2_ISA_BASE, DT2_ISA_AVX2, DT2_ISA_AVX512 };
int dt2_fit_isa_best(void);
int dt2_fit_isa_supported(int isa);
const char *dt2_fit_isa_name(int isa);
/* The Householder fits of the patches pp[0..DT2_FIT_LANES-1] (one edge count n in [6,
 * DT2_FIT_LANES_MAXE]; a patch may fill several lanes) by the kernel of instruction set isa: lane l's
 * fit (alpha NULL: rcond only), residual and QR as dt2_fit_patch_qr computes them, into fit[l],
 * resid + l * DT2_PATCH_MAXE, qr[l] for the lanes of the mask out.  Returns the mask of the lanes
 * that are not the plain Householder case (their outputs are not valid). */
int dt2_fit_lanes_isa(int isa, const dt2_patch *const pp[DT2_FIT_LANES], int out, const double *alpha,
                      dt2_fit *fit, double *resid, dt2_fit_qr *qr);
/* The same, lane l's outputs in slot slot[l] (fit[slot[l]], resid + slot[l] * DT2_PATCH_MAXE,
 * qr[slot[l]]) instead of l. */
int dt2_fit_lanes_slots(int isa, const dt2_patch *const pp[DT2_FIT_LANES], const unsigned char slot[DT2_FIT_LANES],
                        int out, const double *alpha, dt2_fit *fit, double *resid, dt2_fit_qr *qr);
/* dt2_fit_qr_adjoint_lanes by the kernel of instruction set isa. */
void dt2_fit_qr_adjoint_isa(int isa, const dt2_fit_qr *q, int cnt, const double *Y, double *G);

#endif
