/* whitney.h: Whitney-field helpers shared by the tensor modules (dirac.c, pairing.c, laplace.c, tensor.c, covariant.c). */
#ifndef DT2_WHITNEY_H
#define DT2_WHITNEY_H
#include "util.h"

/* Normal traces of the three local Whitney fields W_d (d = 0,1,2, oriented
 * counter-clockwise in f: W_d = phi_{d+1} grad phi_{d+2} - phi_{d+2} grad phi_{d+1})
 * along local edge c of face f, against the inward normal of f, as endpoint
 * values at corners p = c+1 and q = c+2: N[2d+0] at p, N[2d+1] at q; il = 1 / the edge's length. */
static inline void dt2_ti_normal_traces_il(const dt2_mesh *m, int f, int c, double il, double N[6])
{
    static const int nx[3] = {1, 2, 0}, pv[3] = {2, 0, 1};   /* (c + 1) % 3, (c + 2) % 3 without a division */
    int p = nx[c], q = pv[c];
    double cp = m->cot[3 * f + p], cq = m->cot[3 * f + q];
    double s = (cp + cq) * il;
    N[2 * c] = -cp * il;  N[2 * c + 1] = cq * il;     /* W_c: (phi_q cot_q - phi_p cot_p)/l */
    N[2 * p] = 0.0;       N[2 * p + 1] = s;           /* W_p = phi_q grad phi_c on edge c */
    N[2 * q] = -s;        N[2 * q + 1] = 0.0;         /* W_q = -phi_p grad phi_c on edge c */
}

/* The same with il = 1 / the length of f's local edge c (callers sharing an edge pass it to _il). */
static inline void dt2_ti_normal_traces(const dt2_mesh *m, int f, int c, double N[6])
{
    dt2_ti_normal_traces_il(m, f, c, 1.0 / m->len[m->fe[3 * f + c]], N);
}

/* dt2_dirac_trace inline (the same operations in the same order): the first pass calls it per
 * patch face edge and side, and the call and N's round trip through memory are not free. */
static inline void dt2_ti_trace(const dt2_mesh *m, int f, int c, double il, const double A[3], double t[2])
{
    double N[6];
    int d;
    dt2_ti_normal_traces_il(m, f, c, il, N);
    t[0] = t[1] = 0.0;
    for (d = 0; d < 3; d++) { t[0] += A[d] * N[2 * d]; t[1] += A[d] * N[2 * d + 1]; }
}

/* int_0^l (t0 l0 + t1 l1)(x0 l0 + x1 l1)(y0 l0 + y1 l1) ds, l0 + l1 = 1 linear along the edge. */
static inline double dt2_ti_cubic(double l, double t0, double t1, double x0, double x1,
                                  double y0, double y1)
{
    return l * (t0 * (x0 * y0 * 3.0 + x0 * y1 + x1 * y0 + x1 * y1)
              + t1 * (x0 * y0 + x0 * y1 + x1 * y0 + x1 * y1 * 3.0)) / 12.0;
}

/* Local values (counter-clockwise orientation in f) of the 1-form a. */
static inline void dt2_ti_local(const dt2_mesh *m, const double *a, int f, double A[3])
{
    int c;
    for (c = 0; c < 3; c++) A[c] = m->fsgn[3 * f + c] * a[m->fe[3 * f + c]];
}


/* The ring-1 patches of edges e0 .. e0 + 7 into p[0..7] where each is the common interior butterfly
 * (butterfly.c, AVX-512): bitwise dt2_patch_edge(m, e, 1, p + l) for the lanes of the returned
 * mask; the others are not written (0 without AVX-512). */
int dt2_patch_edges8(const dt2_mesh *m, int e0, dt2_patch *p);
/* The same for the face patches of faces f0 .. f0 + 7 (dt2_patch_face(m, f, 1, p + l)). */
int dt2_patch_faces8(const dt2_mesh *m, int f0, dt2_patch *p);
/* The ring-1 patches of cnt (<= 8) consecutive edges (is_face 0) or faces from i0 into p[0..cnt-1]
 * (either growth rule: ring 1 is the same), eight at a time where they can be, dt2_patch_edge /
 * _face for the rest.  Returns the mask of the lanes built eight at a time (the common case: 13 edges
 * a butterfly, 9 a face patch), or the first one-patch builder's error. */
int dt2_patches_ring1(const dt2_mesh *m, int is_face, int i0, int cnt, dt2_patch *p);

#endif
