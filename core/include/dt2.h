/* dt2.h: discrete 2-tensor fields on triangulations (de Goes et al., SGP 2014).
 *
 * Sections: 1 status and errors, 2 sparse matrices and CHOLMOD, 3 mesh model,
 * 4 DEC basics, 5 discrete 2-tensors (patches, fits, Dirac residuals),
 * 6 pairing and Laplacian weights, 7 covariant derivative and Lie bracket,
 * 8 heat method.
 *
 * Conventions (pinned by tests):
 *  - Indices are 0-based int.  Edge e = (v0,v1) with v0 < v1 is oriented v0 -> v1.
 *  - Face f = (a,b,c) is counter-clockwise; its local edge c (c = 0,1,2) joins
 *    corners c+1 -> c+2 (mod 3), i.e. it is opposite corner c; fsgn = +1 when
 *    that direction agrees with the edge's orientation.
 *  - d0 (|E| x |V|): (d0 f)_e = f(v1) - f(v0).  d1 (|F| x |E|): (d1 a)_f =
 *    sum_c fsgn[f][c] a[fe[f][c]] (counter-clockwise circulation).
 *  - For edge e = i->j the "k side" face is the one where i->j runs
 *    counter-clockwise (k lies to the left of i->j); the "l side" face is the
 *    other one.  On a boundary edge one of the two is -1.
 *  - A discrete 1-form holds alpha_e = integral of alpha along e (oriented).
 *  - Geometry comes from edge lengths only (planar and curved meshes share one
 *    code path); 3-D positions are kept for I/O and for analytic test data.
 *  - nabla alpha as a matrix G_{ab} = d_b alpha_a (first slot: component of
 *    alpha, second slot: direction of differentiation); nabla_beta alpha =
 *    G beta^#, so G = K(alpha) - 1/2 (d alpha) J^t with J^t = [[0,1],[-1,0]].
 */
#ifndef DT2_H
#define DT2_H

#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------- */
/* 1. status and errors                                                    */
/* ---------------------------------------------------------------------- */

/* Negative status is fatal, positive is a warning, 0 is success. */
enum {
    DT2_OK = 0,
    DT2_WARN_UNUSED_VERTEX = 1,  /* mesh has vertices used by no face */
    DT2_WARN_ILL_PATCH = 2,      /* a patch had to be grown to fit */
    DT2_ERR_NOMEM = -1,          /* out of memory */
    DT2_ERR_IO = -2,             /* file cannot be opened/read/written */
    DT2_ERR_PARSE = -3,          /* malformed input */
    DT2_ERR_MESH = -4,           /* invalid mesh (topology or geometry) */
    DT2_ERR_ARG = -5,            /* invalid argument */
    DT2_ERR_NUMERIC = -6,        /* factorization or fit failed */
    DT2_ERR_NOT_PSD = -7         /* tensor field is not positive semidefinite */
};

/* The error funnel: every failure goes through dt2_error.  It records the
 * message (retrievable by dt2_last_error) and, unless silenced, prints one line
 * "dt2: <where>: <message>" to stderr.  Returns status. */
int dt2_error(int status, const char *file, int line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
#define DT2_ERROR(status, ...) dt2_error((status), __FILE__, __LINE__, __VA_ARGS__)
const char *dt2_last_error(void);        /* last message, "" if none */
void dt2_error_set_quiet(int quiet);     /* 1: record but do not print */

/* ---------------------------------------------------------------------- */
/* 2. sparse matrices (CSR) and CHOLMOD                                    */
/* ---------------------------------------------------------------------- */

typedef struct {
    int nrow;        /* number of rows */
    int ncol;        /* number of columns */
    int nz;          /* number of stored entries, nmax >= nz */
    int nmax;        /* allocated capacity */
    int *i;          /* row indices, size nmax */
    int *j;          /* column indices, size nmax */
    double *x;       /* values, size nmax */
} dt2_triplet;

typedef struct {
    int nrow;        /* number of rows */
    int ncol;        /* number of columns */
    int *p;          /* row pointers, size nrow+1 */
    int *j;          /* column indices (sorted within a row), size p[nrow] */
    double *x;       /* values, size p[nrow] */
} dt2_csr;

dt2_triplet *dt2_triplet_new(int nrow, int ncol, int nmax);
int dt2_triplet_add(dt2_triplet *T, int i, int j, double x); /* grows as needed */
void dt2_triplet_free(dt2_triplet **T);
/* Sums duplicates; drops nothing (explicit zeros are kept). */
dt2_csr *dt2_csr_from_triplet(const dt2_triplet *T);
dt2_csr *dt2_csr_transpose(const dt2_csr *A);
dt2_csr *dt2_csr_multiply(const dt2_csr *A, const dt2_csr *B); /* A*B */
dt2_csr *dt2_csr_add(double a, const dt2_csr *A, double b, const dt2_csr *B);
dt2_csr *dt2_csr_diag(int n, const double *d);                /* diag(d) */
/* y = A x (y has nrow entries; x has ncol entries) */
void dt2_csr_spmv(const dt2_csr *A, const double *x, double *y);
double dt2_csr_get(const dt2_csr *A, int i, int j);           /* 0 if absent */
void dt2_csr_free(dt2_csr **A);

/* A factorization of a symmetric positive definite matrix (CHOLMOD). */
typedef struct dt2_chol dt2_chol;
/* Factorize A (only its numerical values; A must be symmetric).  Fails with
 * DT2_ERR_NUMERIC if A is not positive definite. */
int dt2_chol_factor(const dt2_csr *A, dt2_chol **out);
/* Solve A x = b for nrhs right-hand sides stored column by column (n each). */
int dt2_chol_solve(dt2_chol *C, int nrhs, const double *b, double *x);
void dt2_chol_free(dt2_chol **C);

/* ---------------------------------------------------------------------- */
/* 3. mesh model                                                           */
/* ---------------------------------------------------------------------- */

typedef struct {
    int nv;            /* |V| */
    int ne;            /* |E| */
    int nf;            /* |F| */
    double *pos;       /* vertex positions, size 3*nv (z = 0 for planar) */
    int planar;        /* 1 if every z is 0 */
    int *fv;           /* face corners, size 3*nf, counter-clockwise */
    int *fe;           /* face edges, size 3*nf; fe[3f+c] opposite corner c */
    signed char *fsgn; /* +1/-1 orientation of fe[3f+c] in f, size 3*nf */
    int *ev;           /* edge endpoints (v0 < v1), size 2*ne */
    int *ef;           /* edge faces, size 2*ne: [2e] k side, [2e+1] l side, -1 if none */
    int *ec;           /* corner (0..2) of the opposite vertex in ef, size 2*ne, -1 if none */
    unsigned char *ebnd; /* 1 if edge is on the boundary, size ne */
    unsigned char *vbnd; /* 1 if vertex is on the boundary, size nv */
    int nbloops;       /* number of boundary loops */
    /* geometry, from edge lengths only */
    double *len;       /* edge lengths, size ne */
    double *area;      /* face areas (Heron, guarded), size nf */
    double *cot;       /* cot of corner angles, size 3*nf; cot[3f+c] at corner c */
    double *angle;     /* corner angles in radians, size 3*nf */
} dt2_mesh;

/* Build connectivity and geometry from positions (3 per vertex) and faces.
 * Validates (index range, repeated indices, non-manifold edges and vertices,
 * inconsistent orientation, degenerate triangles); `name` is used in messages.
 * On a warning (unused vertices) *out is still set and the warning returned. */
int dt2_mesh_build(const char *name, int nv, const double *pos, int nf,
                   const int *fv, dt2_mesh **out);
/* Read an OFF or OBJ file (chosen by content/extension) and build it. */
int dt2_mesh_read(const char *path, dt2_mesh **out);
int dt2_mesh_write_off(const char *path, const dt2_mesh *m);
void dt2_mesh_free(dt2_mesh **m);
/* Recompute len/area/cot/angle from the given edge lengths (size ne). */
int dt2_mesh_set_lengths(dt2_mesh *m, const double *len);

typedef struct {
    int nv, ne, nf;   /* counts */
    int euler;        /* V - E + F */
    int nbloops;      /* boundary loops */
    double hmean;     /* mean edge length */
    double hmin;      /* min edge length */
    double hmax;      /* max edge length */
    double amin_deg;  /* min corner angle, degrees */
    double amax_deg;  /* max corner angle, degrees */
    double obtuse;    /* fraction of triangles with an angle > 90 degrees */
} dt2_mesh_stats;
void dt2_mesh_get_stats(const dt2_mesh *m, dt2_mesh_stats *s);

/* ---------------------------------------------------------------------- */
/* 4. DEC basics                                                           */
/* ---------------------------------------------------------------------- */

dt2_csr *dt2_d0(const dt2_mesh *m);          /* |E| x |V| */
dt2_csr *dt2_d1(const dt2_mesh *m);          /* |F| x |E| */
/* Barycentric vertex areas (one third of each incident face), size nv. */
void dt2_star0(const dt2_mesh *m, double *s0);
/* H^Id (Eq. 23): cotan weights 1/2 (cot k + cot l), one term on the boundary, size ne. */
void dt2_hodge1_diag(const dt2_mesh *m, double *h);
/* Galerkin Whitney mass matrix M^Id (Eq. 25), |E| x |E|, SPD. */
dt2_csr *dt2_mass1(const dt2_mesh *m);
/* Cotan Laplacian d0^T H^Id d0, |V| x |V| (positive semidefinite). */
dt2_csr *dt2_cotan_laplacian(const dt2_mesh *m);
/* Ambient gradients of the barycentric functions of face f: g[3*c+0..2] for
 * corner c (size 9), and the unit normal nrm (size 3, may be NULL). */
void dt2_face_gradients(const dt2_mesh *m, int f, double g[9], double nrm[3]);
/* Whitney interpolation of the 1-form alpha (size ne) at barycentric point
 * b (size 3) of face f, as an ambient vector out (size 3). */
void dt2_whitney_eval(const dt2_mesh *m, const double *alpha, int f,
                      const double b[3], double out[3]);

/* ---------------------------------------------------------------------- */
/* 5. discrete 2-tensors                                                   */
/* ---------------------------------------------------------------------- */

/* A patch unfolded isometrically into the plane. */
#define DT2_PATCH_MAXV 64
#define DT2_PATCH_MAXE 128
#define DT2_PATCH_MAXF 64
typedef struct {
    int nv, ne, nf;              /* local counts */
    int v[DT2_PATCH_MAXV];       /* global vertex ids, size nv */
    double xy[2 * DT2_PATCH_MAXV]; /* unfolded coordinates in the patch frame */
    int e[DT2_PATCH_MAXE];       /* global edge ids, size ne */
    int f[DT2_PATCH_MAXF];       /* global face ids, size nf */
    int rings;                   /* 1 = paper's stencil; >1 = grown */
} dt2_patch;

typedef struct {
    double v[6];      /* coefficients v1..v6 of the linear 1-form (Sec. 4.2) */
    double rcond;     /* smallest / largest singular value of the fit */
    int grown;        /* 1 if the patch had to be grown */
} dt2_fit;

/* Per-edge and per-face tensor data of a discrete 1-form alpha:
 * the mean tensor per patch plus residual Dirac tensors. */
typedef struct {
    int ne, nf;           /* sizes */
    dt2_fit *efit;        /* edge-patch fits, size ne (frame: x along e) */
    dt2_fit *ffit;        /* face-patch fits, size nf (frame: x along fe[3f+2]) */
    int ngrown;           /* how many patches the boundary rule grew */
} dt2_tensor;

/* ---------------------------------------------------------------------- */
/* 6. pairing matrices M^sigma and Laplacian weights H^sigma               */
/* ---------------------------------------------------------------------- */

/* ---------------------------------------------------------------------- */
/* 7. covariant derivative and Lie bracket                                 */
/* ---------------------------------------------------------------------- */

enum { DT2_VARIANT_FULL = 0,  /* mean tensor + Dirac residuals (paper) */
       DT2_VARIANT_MEAN = 1,  /* mean tensor only ("without residuals") */
       DT2_VARIANT_ORACLE = 2 /* exact analytic nabla alpha, by quadrature */ };
/* Parse "full" / "mean" / "oracle"; -1 if unknown. */
int dt2_variant_from_name(const char *name);
const char *dt2_variant_name(int variant);

/* Exact tensor for the oracle variant: at ambient point x (size 3) write
 * G (size 9, row-major) with G[3a+b] = d_b alpha_a in ambient coordinates
 * (tangential part is used: it is projected onto each triangle's plane). */
typedef struct {
    void (*grad)(const double x[3], double G[9], void *ctx); /* callback */
    void *ctx;                                                /* user data */
} dt2_oracle;

typedef struct {
    double t_patches;  /* seconds: patches and least-squares fits */
    double t_assembly; /* seconds: assembly of M^K(alpha) and M^(d1 alpha) */
    double t_factor;   /* seconds: CHOLMOD analysis + factorization of M^Id */
    double t_solve;    /* seconds: solves (accumulated) */
    int ngrown;        /* patches grown by the boundary rule (last operator) */
} dt2_timings;

typedef struct dt2_cov dt2_cov;
/* Assemble M^Id and factorize it once; m must outlive the object. */
int dt2_cov_new(const dt2_mesh *m, dt2_cov **out);
/* R = M^K(alpha) - 1/2 M^(d1 alpha), |E| x |E|, so that M^Id omega = R beta
 * (Eq. 21).  orc is used (and required) only for DT2_VARIANT_ORACLE. */
int dt2_cov_operator(dt2_cov *c, const double *alpha, int variant,
                     const dt2_oracle *orc, dt2_csr **R);
/* omega = nabla_(beta#) alpha (sizes ne). */
int dt2_cov_derivative(dt2_cov *c, const double *alpha, const double *beta,
                       int variant, const dt2_oracle *orc, double *omega);
/* gamma = [alpha, beta] = nabla_(beta#) alpha - nabla_(alpha#) beta (Sec. 6.2);
 * variant full or mean. */
int dt2_lie_bracket(dt2_cov *c, const double *alpha, const double *beta,
                    int variant, double *gamma);
const dt2_csr *dt2_cov_mass(const dt2_cov *c);      /* M^Id, |E| x |E| */
const dt2_timings *dt2_cov_timings(const dt2_cov *c);
void dt2_cov_free(dt2_cov **c);

/* ---------------------------------------------------------------------- */
/* 8. heat method                                                          */
/* ---------------------------------------------------------------------- */

#ifdef __cplusplus
}
#endif
#endif
