/* util_direct.h: the "direct path" for the pairing tests (prefix td_): exact quadrature of Whitney fields in
 * each triangle unfolded on its own from edge lengths, and line integrals of the normal-jump profile. */
#ifndef DT2_UTIL_DIRECT_H
#define DT2_UTIL_DIRECT_H
#include "dt2.h"

/* Face f unfolded alone: corner 0 at (0,0), corner 1 at (l,0) (the face frame), corner 2 above. */
void td_face_xy(const dt2_mesh *m, int f, double P[6]);
/* Global Whitney field Phi_a (edge a, global orientation) in face f at barycentric b, in f's own
 * coordinates (zero if a is not an edge of f).  out size 2. */
void td_whitney(const dt2_mesh *m, int f, int a, const double b[3], double out[2]);
/* Whitney interpolation of the 1-form w in face f at barycentric b (f's coordinates). */
void td_field(const dt2_mesh *m, int f, const double *w, const double b[3], double out[2]);
/* Gradient of phi_v in face f (f's coordinates), zero if v is not a corner of f. */
void td_grad(const dt2_mesh *m, int f, int v, double out[2]);
/* Unit inward normal (into f) of edge E in f's coordinates; tangent v0 -> v1 in *tan (may be NULL). */
void td_edge_frame(const dt2_mesh *m, int f, int E, double n[2], double tan[2]);
/* Barycentric coordinates in f of the point at parameter s in [0,1] along E from v0 to v1. */
void td_edge_bary(const dt2_mesh *m, int f, int E, double s, double b[3]);
/* The normal jump t_E(s) of the Whitney field of w (0 on boundary edges: Neumann). */
double td_jump(const dt2_mesh *m, const double *w, int E, double s);
/* M_ab = int Phi_a^t S Phi_b over faces containing both: S given as (a,b,c) of a I + b B + c C in the
 * edge frame of a (if a == b) or the face frame (if a != b); ecoef size 3*ne, fcoef 3*nf. */
double td_pair_const(const dt2_mesh *m, int a, int b, const double *ecoef, const double *fcoef);
/* M^mu_ab = int s Phi_a x Phi_b, s = mu_f / a_f. */
double td_pair_mu(const dt2_mesh *m, int a, int b, const double *mu);
/* Dirac pairing int_E t_E(w) * 1/2 sum_(f adj E) (Phi_a|f . n)(Phi_b|f . n), summed over the edges of the
 * faces containing a and b (kbar = 1: -t (Phi_a . e)(Phi_b . e) instead). */
double td_pair_dirac(const dt2_mesh *m, int a, int b, const double *w, int kbar);
/* H_e = -int sigma(grad phi_v0, grad phi_v1) for the same tensors (const: edge frame coefficients). */
double td_h_const(const dt2_mesh *m, int e, const double *ecoef);
double td_h_dirac(const dt2_mesh *m, int e, const double *w, int kbar);
double td_h_mu(const dt2_mesh *m, int e, const double *mu);
#endif
