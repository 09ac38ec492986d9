/* dt2.h: discrete 2-tensor fields on triangulations (de Goes et al., SGP 2014).
 *
 * Sections (each names its source files; docs/architecture.md is the map):
 * 1 version, status and errors, 2 sparse matrices and CHOLMOD, 3 mesh model, 4 DEC
 * basics, 5 discrete 2-tensors (patches, fits, Dirac residuals, the tensor
 * object), 6 pairing and Laplacian weights, 7 covariant derivative and Lie
 * bracket, 8 tensor fields sigma, 9 curvature metric, 10 anisotropic Poisson
 * and ellipticity, 11 heat method, 12 VTK output, 13 Hodge Laplacian on
 * 1-forms, 14 integral curves.
 *
 * Constructor convention: an object type dt2_X is made by
 * int dt2_X_new(..., dt2_X **out) (status returned, *out NULL on failure) and
 * freed by dt2_X_free(dt2_X **) (NULL-safe, sets the pointer to NULL); sparse
 * matrices (dt2_csr, dt2_triplet) are values of the CSR algebra and are
 * returned directly (NULL on failure, the status in the context). 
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
/* 1. version (version.c), status and errors (error.c, par.c, util.c)     */
/* ---------------------------------------------------------------------- */

/* The version's one source: the Makefile's VERSION (shared library name, dt2.pc) is read
 * from these three lines.  DT2_VERSION_NUMBER = 10000 major + 100 minor + patch, for #if. */
#define DT2_VERSION_MAJOR 0
#define DT2_VERSION_MINOR 1
#define DT2_VERSION_PATCH 0
#define DT2_VERSION_NUMBER (10000 * DT2_VERSION_MAJOR + 100 * DT2_VERSION_MINOR + DT2_VERSION_PATCH)
#define DT2_VERSION_STR_(a, b, c) #a "." #b "." #c
#define DT2_VERSION_STR(a, b, c) DT2_VERSION_STR_(a, b, c)
#define DT2_VERSION_STRING DT2_VERSION_STR(DT2_VERSION_MAJOR, DT2_VERSION_MINOR, DT2_VERSION_PATCH)
/* The version of the library that is linked ("0.1.0"), to compare with the header's
 * DT2_VERSION_STRING at run time. */
const char *dt2_version(void);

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

/* The error path (error.c), in the style of CHOLMOD's cholmod_common.  The
 * library prints nothing.  Every status != 0 it raises is recorded, with a
 * one-line message and the source place, in the calling thread's context and
 * handed to that context's handler (if any).  A thread's context is its
 * private default one until the caller attaches its own (dt2_common_attach):
 * contexts are owned by the caller, never shared behind its back, so the
 * library holds no process-wide mutable state.  An error raised inside the
 * library's OpenMP regions is kept by the worker and re-raised on the caller's
 * thread when the region ends (the failure of the lowest edge/face index wins,
 * so the message does not depend on the thread count); handlers therefore
 * always run on the caller's thread, never concurrently. */
#define DT2_MSG_MAX 1024
typedef void (*dt2_handler)(int status, const char *file, int line, const char *msg, void *data);
typedef struct {
    int status;             /* last status raised (DT2_OK after init/clear) */
    char msg[DT2_MSG_MAX];  /* its one-line message, "" if none */
    const char *file;       /* library source file (base name) that raised it, NULL if none */
    int line;               /* and its line */
    dt2_handler handler;    /* setting: called on every raise (< 0 error, > 0 warning); NULL: silent */
    void *handler_data;     /* setting: passed to handler */
} dt2_common;
/* Default initializer: silent, nothing recorded (same as dt2_common_init). */
#define DT2_COMMON_INIT {DT2_OK, "", NULL, 0, NULL, NULL}
void dt2_common_init(dt2_common *cm);
/* Route the calling thread's errors to cm (NULL: back to the thread's default
 * context); returns the previously attached context.  cm must outlive its use. */
dt2_common *dt2_common_attach(dt2_common *cm);
/* A ready handler: prints "dt2: <file>:<line>: [warning: ]<message>" to stderr. */
void dt2_handler_stderr(int status, const char *file, int line, const char *msg, void *data);

/* Raise: record the message in the current context, run its handler, return
 * status.  Used by the library (DT2_ERROR) and by programs for their own errors. */
int dt2_error(int status, const char *file, int line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
#define DT2_ERROR(status, ...) dt2_error((status), __FILE__, __LINE__, __VA_ARGS__)
const char *dt2_last_error(void);        /* message of the current context, "" if none */
int dt2_last_status(void);               /* status of the current context */
void dt2_error_clear(void);              /* forget the current context's record */
/* The one funnel of the programs (harness, dt2-apps, tools): add context to
 * the recorded message ("<context>: <message>", no handler call) and set its
 * status; returns status.  dt2_error_print writes "<prog>: [warning: ]<message>"
 * (one line) to fp.  A program calls dt2_error_context on the way up and
 * dt2_error_print once, where it gives up. */
int dt2_error_context(int status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
void dt2_error_print(FILE *fp, const char *prog);
/* Monotonic seconds (util.c): the clock of every stage timing. */
double dt2_now(void);

/* ---------------------------------------------------------------------- */
/* 2. sparse matrices (CSR) and CHOLMOD (sparse.c, chol.c)               */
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
/* The symmetric submatrix of A on rows/cols with map[r] >= 0 (renumbered map[r]),
 * nsub x nsub. */
dt2_csr *dt2_csr_submatrix(const dt2_csr *A, const int *map, int nsub);

/* A factorization of a symmetric positive definite matrix (CHOLMOD). */
typedef struct dt2_chol dt2_chol;
/* Factorize A (AMD ordering; only the upper triangle is read, so A must be
 * symmetric).  Fails with DT2_ERR_NUMERIC if A is not positive definite.
 * CHOLMOD's BLAS kernels run on one OpenBLAS thread (the caller's count is
 * restored after), so factors and solutions do not depend on
 * OPENBLAS_NUM_THREADS.  Not to be called concurrently with other BLAS use. */
int dt2_chol_factor(const dt2_csr *A, dt2_chol **out);
/* The factorization dt2_chol_factor uses for a matrix of order n, chosen by
 * size from tools/bench-floor's measurements (docs/performance.md). */
enum { DT2_CHOL_LL = 0,          /* simplicial L L^t */
       DT2_CHOL_SUPERNODAL = 1   /* supernodal L L^t (BLAS kernels) */ };
int dt2_chol_variant(int n);
/* Solve A x = b for nrhs right-hand sides stored column by column (n each). */
int dt2_chol_solve(dt2_chol *C, int nrhs, const double *b, double *x);
/* Bytes held by the numeric factor L (values, indices, permutation; 0 for NULL): what the direct
 * solver costs in memory beyond M^Id (docs/performance.md, the solver rule). */
size_t dt2_chol_bytes(const dt2_chol *C);
/* dt2_chol_factor, reusing the symbolic analysis (ordering, elimination tree) of the
 * first of like[0..nlike-1] (entries may be NULL) made by dt2_chol_factor_like from a
 * matrix with exactly A's pattern; the factor is bit for bit dt2_chol_factor's.  The
 * result keeps its analysis and A's pattern (about nnz(A) ints) to serve as a later like. */
int dt2_chol_factor_like(const dt2_csr *A, const dt2_chol *const *like, int nlike, dt2_chol **out);
/* Another reference to C (each dt2_chol_free drops one; the last one frees C).
 * Not thread-safe: share a factor between objects of one thread. */
dt2_chol *dt2_chol_share(dt2_chol *C);
void dt2_chol_free(dt2_chol **C);

/* ---------------------------------------------------------------------- */
/* 3. mesh model (mesh.c, mesh_io.c)                                     */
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
 * inconsistent orientation, area <= 1e-8 h^2 with h the face's longest edge,
 * clockwise faces of planar meshes); `name` is used in messages.  On failure
 * *out is NULL.  On a warning (unused vertices) *out is still set and the
 * warning returned.  Linear time.  See docs/conventions.md. */
int dt2_mesh_build(const char *name, int nv, const double *pos, int nf,
                   const int *fv, dt2_mesh **out);
/* Read an OFF (also COFF, NOFF, CNOFF), OBJ, gmsh MSH (2.2/4.1, ASCII and binary; triangles
 * read, points and lines skipped, other elements refused) or PLY (ASCII, binary little and big
 * endian) file, chosen by extension, else by content, and build it (mesh_io.c, mesh_io_msh.c,
 * mesh_io_ply.c); parse errors name "path:line".  Memory is bounded by the file's content.
 * = dt2_mesh_read_ex(path, 0, NULL, out). */
int dt2_mesh_read(const char *path, dt2_mesh **out);
/* Reader options (flags of dt2_mesh_read_ex); by default both cases are refused. */
#define DT2_READ_TRIANGULATE 1u  /* polygon faces (OFF, OBJ, PLY; MSH quadrangles) cut into triangles */
#define DT2_READ_REORIENT    2u  /* a planar mesh with every face clockwise: all faces flipped */
typedef struct {
    int npoly;         /* polygon faces triangulated */
    int ntri;          /* triangles they became */
    int nflipped;      /* faces flipped by DT2_READ_REORIENT (0 or nf) */
} dt2_read_info;
/* dt2_mesh_read with flags (DT2_READ_*); info (may be NULL) says what was changed. */
int dt2_mesh_read_ex(const char *path, unsigned flags, dt2_read_info *info, dt2_mesh **out);
/* The one OFF writer: positions (3 per vertex) and triangles, "%.17g"
 * coordinates (round trip exact), written to "<path>.tmp" and renamed. */
int dt2_write_off(const char *path, int nv, const double *pos, int nf, const int *fv);
int dt2_mesh_write_off(const char *path, const dt2_mesh *m);   /* dt2_write_off of m */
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
/* Connected components over edges: comp (size nv) gets a component id per
 * vertex; returns their number (or a negative status). */
int dt2_mesh_components(const dt2_mesh *m, int *comp);
/* The regular icosahedron on the unit sphere: pos (12 x 3), fv (20 x 3, faces
 * counter-clockwise seen from outside); the seed of every icosphere. */
void dt2_icosahedron(double pos[36], int fv[60]);

/* ---------------------------------------------------------------------- */
/* 4. DEC basics (dec.c)                                                 */
/* ---------------------------------------------------------------------- */

dt2_csr *dt2_d0(const dt2_mesh *m);          /* |E| x |V| */
dt2_csr *dt2_d1(const dt2_mesh *m);          /* |F| x |E| */
/* Barycentric vertex areas (one third of each incident face), size nv. */
void dt2_star0(const dt2_mesh *m, double *s0);
/* H^Id (Eq. 23): cotan weights 1/2 (cot k + cot l), one term on the boundary, size ne. */
void dt2_hodge1_diag(const dt2_mesh *m, double *h);
/* Galerkin Whitney mass matrix M^Id (Eq. 25), |E| x |E|, SPD. */
dt2_csr *dt2_mass1(const dt2_mesh *m);
/* Ambient gradients of the barycentric functions of face f: g[3*c+0..2] for
 * corner c (size 9), and the unit normal nrm (size 3, may be NULL). */
void dt2_face_gradients(const dt2_mesh *m, int f, double g[9], double nrm[3]);
/* Whitney interpolation of the 1-form alpha (size ne) at barycentric point
 * b (size 3) of face f, as an ambient vector out (size 3). */
void dt2_whitney_eval(const dt2_mesh *m, const double *alpha, int f,
                      const double b[3], double out[3]);
/* The same at npts barycentric points b (size 3*npts) of face f into out (size 3*npts), the face's
 * gradients computed once: each point bitwise what dt2_whitney_eval gives. */
void dt2_whitney_eval_pts(const dt2_mesh *m, const double *alpha, int f, int npts, const double *b, double *out);
/* The same in two steps, for several 1-forms on one face: the local Whitney fields W_c of face f at
 * the npts points b into B (size 9*npts: B[9i+3c+k], component k of W_c at point i; zeros for an
 * invalid face), then sum_c alpha_c W_c from B into out (size 3*npts), bitwise dt2_whitney_eval_pts. */
void dt2_whitney_basis(const dt2_mesh *m, int f, int npts, const double *b, double *B);
void dt2_whitney_apply(const dt2_mesh *m, const double *alpha, int f, int npts, const double *B, double *out);

/* ---------------------------------------------------------------------- */
/* 5. discrete 2-tensors (patch.c, butterfly.c, fit.c, tensor.c, oracle.c, dirac.c) */
/* ---------------------------------------------------------------------- */

/* A patch unfolded isometrically into the plane (patch.c).
 * Edge patch of e (the "butterfly"): the faces of e and their flaps (up to 6
 * faces, 13 edges); frame: origin at the midpoint of e, x along e's
 * orientation v0 -> v1, the k-side face (ef[2e]) at y > 0.
 * Face patch of f: f and its flaps (up to 4 faces, 9 edges); frame: origin at
 * the centroid of f, x along local edge fe[3f+2] (corner 0 -> corner 1),
 * corner 2 at y > 0.
 * Faces are unfolded one at a time across an already placed edge (a tree), so
 * each face is exactly isometric to its edge lengths; an edge reached by two
 * faces (curved meshes, valence-3 vertices) keeps the segment of the first.
 * A patch grown to r rings holds, in addition, every face sharing a vertex
 * with the (r-1)-ring patch; the ring-1 faces always come first, in the order
 * seed face(s), then flaps. */
#define DT2_PATCH_MAXV 64
#define DT2_PATCH_MAXE 128
#define DT2_PATCH_MAXF 64
typedef struct {
    int nv, ne, nf;                  /* local counts */
    int v[DT2_PATCH_MAXV];           /* global vertex ids, size nv */
    double xy[2 * DT2_PATCH_MAXV];   /* vertex coordinates (first placement), 2*nv */
    int e[DT2_PATCH_MAXE];           /* global edge ids, size ne */
    double seg[4 * DT2_PATCH_MAXE];  /* edge k runs (seg[4k],seg[4k+1]) -> (seg[4k+2],seg[4k+3]),
                                        i.e. from ev[2e] to ev[2e+1], 4*ne */
    int f[DT2_PATCH_MAXF];           /* global face ids, size nf */
    double fxy[6 * DT2_PATCH_MAXF];  /* corner c of face k at (fxy[6k+2c], fxy[6k+2c+1]), 6*nf */
    int fle[3 * DT2_PATCH_MAXF];     /* local edge index of fe[3f+c], 3*nf */
    int nring1;                      /* number of ring-1 faces (they come first) */
    int rings;                       /* 1 = paper's stencil; >1 = grown */
    double h;                        /* reference length: |e|, or mean edge of f */
} dt2_patch;

/* Build the edge patch of e / the face patch of f grown to `rings` (>= 1).
 * Inputs: m, e in [0,ne) or f in [0,nf), rings.  Output: *p.  Returns DT2_OK,
 * or DT2_ERR_ARG; if the patch would exceed the DT2_PATCH_MAX* capacities it
 * stops at the last ring that fits and returns DT2_WARN_ILL_PATCH. */
int dt2_patch_edge(const dt2_mesh *m, int e, int rings, dt2_patch *p);
int dt2_patch_face(const dt2_mesh *m, int f, int rings, dt2_patch *p);
/* The same grown by rule `growth` (DT2_GROW_*, below) to `steps` (>= 1; 1 = the
 * ring-1 stencil; p->rings counts the steps): RINGS as above; EDGES: each step
 * adds the faces across the edges of the faces present when it starts. */
int dt2_patch_edge_grow(const dt2_mesh *m, int e, int steps, int growth, dt2_patch *p);
int dt2_patch_face_grow(const dt2_mesh *m, int f, int steps, int growth, dt2_patch *p);
/* "ring" / "edge" <-> DT2_GROW_RINGS / DT2_GROW_EDGES (-1 / NULL if unknown). */
int dt2_grow_from_name(const char *name);
const char *dt2_grow_name(int growth);

typedef struct {
    double v[6];      /* coefficients v1..v6 of the linear 1-form (Sec. 4.2), in the
                         patch frame (unscaled coordinates, origin of dt2_patch) */
    double rcond;     /* 1 / (||R||_F ||R^-1||_F) of the fit's design matrix in the frame
                         scaled by 1/h (R its QR factor); within a factor 6 of
                         sigma_min / sigma_max; 0 if rank deficient */
    int grown;        /* 1 if the patch had to be grown */
    int rings;        /* rings of the patch that was used */
} dt2_fit;

/* Options of the discrete 2-tensor of a 1-form (fit.c, tensor.c): passed in,
 * never global.  Least-squares drivers of the 6-coefficient fit: HOUSEHOLDER,
 * an in-register Householder QR (the unblocked algorithm of LAPACK's dgeqr2;
 * default, fastest); DGELS: LAPACK dgels through LAPACKE_dgels_work plus
 * dtrcon (rcond from LAPACK's 1-norm estimate instead); DGELSS: LAPACK's SVD
 * driver (rcond = sigma_min/sigma_max exactly).  Rank-deficient fits always
 * use DGELSS (minimum-norm solution).  Patch growth rules (the boundary rule
 * of docs/tensors.md): RINGS adds every face sharing a vertex with the
 * previous patch (the dt2_patch_* rings); EDGES adds only the faces across the
 * previous patch's edges (its edge-adjacent faces), the smallest growth that
 * adds edges to the fit (dt2_patch_*_grow).  Both grow the same patches (those
 * with fewer than 6 edges or rcond < rcond_min); only the size differs. */
enum { DT2_FIT_HOUSEHOLDER = 0, DT2_FIT_DGELS = 1, DT2_FIT_DGELSS = 2 };
enum { DT2_GROW_RINGS = 0, DT2_GROW_EDGES = 1 };
enum { DT2_VARIANT_FULL = 0,  /* mean tensor + Dirac residuals (paper) */
       DT2_VARIANT_MEAN = 1,  /* mean tensor only ("without residuals") */
       DT2_VARIANT_ORACLE = 2 /* exact analytic nabla alpha, by quadrature */ };
typedef struct {
    int variant;       /* DT2_VARIANT_FULL (default) or DT2_VARIANT_MEAN; ORACLE only
                          through dt2_cov_derivative (dt2_tensor_oracle) */
    int driver;        /* DT2_FIT_* (default HOUSEHOLDER) */
    double rcond_min;  /* grow while rcond < rcond_min (default 0.02, in [0, 1)) */
    int max_rings;     /* grow up to this many rings (default 4, >= 1) */
    int growth;        /* DT2_GROW_* (default RINGS) */
    int test_fail_edge;/* testing only: >= 0 makes the fit of that edge patch fail
                          with DT2_ERR_NUMERIC (default -1, off) */
} dt2_tensor_opts;
/* The documented defaults, as an initializer and as a function. */
#define DT2_TENSOR_OPTS_INIT {DT2_VARIANT_FULL, DT2_FIT_HOUSEHOLDER, 0.02, 4, DT2_GROW_RINGS, -1}
void dt2_tensor_opts_default(dt2_tensor_opts *o);
/* DT2_OK, or DT2_ERR_ARG naming the bad field. */
int dt2_tensor_opts_check(const dt2_tensor_opts *o);

/* Fit the 6-coefficient linear 1-form to alpha (size ne, global) on patch p
 * with driver o->driver (o NULL: defaults).  Output: fit (v, rcond;
 * grown/rings copied from p), resid (size p->ne, may be NULL): alpha minus the
 * fitted form's edge integrals, in p's edge order.  Returns DT2_OK,
 * DT2_WARN_ILL_PATCH when p has fewer than 6 edges or is rank deficient
 * (minimum-norm solution), or a negative status. */
int dt2_fit_patch(const dt2_patch *p, const double *alpha, const dt2_tensor_opts *o,
                  dt2_fit *fit, double *resid);
/* Edge/face fit with the boundary rule: start from the paper's ring-1
 * stencil and grow (rule o->growth) while (ne < 6 or rcond < o->rcond_min)
 * and rings < o->max_rings.  p is workspace and holds the patch used; resid as
 * above (size p->ne <= DT2_PATCH_MAXE).  Returns DT2_OK, DT2_WARN_ILL_PATCH if
 * the last patch still fails the rule, or < 0. */
int dt2_fit_edge(const dt2_mesh *m, int e, const double *alpha, const dt2_tensor_opts *o,
                 dt2_patch *p, dt2_fit *fit, double *resid);
int dt2_fit_face(const dt2_mesh *m, int f, const double *alpha, const dt2_tensor_opts *o,
                 dt2_patch *p, dt2_fit *fit, double *resid);

/* Exact tensor for the oracle variant: at ambient point x (size 3) write
 * G (size 9, row-major) with G[3a+b] = d_b alpha_a in ambient coordinates
 * (tangential part is used: it is projected onto each triangle's plane). */
typedef struct {
    void (*grad)(const double x[3], double G[9], void *ctx); /* callback */
    void *ctx;                                                /* user data */
} dt2_oracle;

/* The discrete 2-tensor nabla alpha of a 1-form alpha (tensor.c): the one
 * representation that the covariant operator, the Lie bracket and the trace
 * take.  Full/mean: per edge and face patch the fitted linear 1-form (its
 * mean tensor sigma_bar = v3 I + v4 B + v5 C in the patch frame), (d1 alpha)
 * per face for the antisymmetric part, and for full the Dirac residual
 * profiles of each patch.  Oracle: the Galerkin blocks of an exact tensor. */
typedef struct {
    int ne, nf;           /* sizes */
    int variant;          /* DT2_VARIANT_* it was built for */
    dt2_fit *efit;        /* edge-patch fits, size ne (frame: x along e); NULL for oracle */
    dt2_fit *ffit;        /* face-patch fits, size nf (frame: x along fe[3f+2]); NULL for oracle */
    double *eprof;        /* full: residual normal-jump profiles of edge e's patch on the
                             edges of its k-side (s = 0) and l-side (s = 1) faces, 12*ne:
                             [12e + 6s + 2c], [.. + 1] = local edge c of that face at its
                             corners c+1, c+2 (0 on boundary edges and missing faces);
                             NULL otherwise */
    double *fprof;        /* full: the same for face f's patch on f's edges, 6*nf; NULL otherwise */
    double *curl;         /* (d1 alpha)_f, size nf; NULL for oracle */
    double *blk;          /* oracle: blk[9f+3c+d] = int_f W_c^t G W_d (local counter-clockwise
                             fields), 9*nf; NULL otherwise */
    double *alpha;        /* copy of alpha (size ne); NULL for oracle */
    int ngrown;           /* how many patches the boundary rule grew */
    int nill;             /* how many still failed the rule at the largest ring */
    double seconds;       /* time spent building it */
} dt2_tensor;
/* The first pass (in parallel over patches): all fits of alpha (size ne) and,
 * for the full variant, their Dirac residual profiles.  o NULL: defaults.
 * Output: *out.  Returns DT2_OK, DT2_WARN_ILL_PATCH (some patch failed the
 * rule) or a negative status (an error of any patch, its message on the
 * caller's thread). */
int dt2_tensor_new(const dt2_mesh *m, const double *alpha, const dt2_tensor_opts *o,
                   dt2_tensor **out);
/* The mean tensor of the same 1-form as a view of a full one T (shares T's arrays, no profiles;
 * do not free it, and keep T alive while it is used). The fits do not depend on the variant,
 * so the view equals dt2_tensor_new(..DT2_VARIANT_MEAN..) bit for bit and saves a first pass
 * (pinned by test_covariant: test_mean_view). A mean T is returned as it is. */
dt2_tensor dt2_tensor_mean_view(const dt2_tensor *T);
/* The oracle variant's tensor (oracle.c): 7-point degree-5 quadrature of
 * int_f W_c^t G W_d on every face with G from orc.  Output: *out. */
int dt2_tensor_oracle(const dt2_mesh *m, const dt2_oracle *orc, dt2_tensor **out);
/* n exact tensors at one point: G[j] (size 9, as dt2_oracle's) for j < n. */
typedef struct {
    void (*grad_n)(const double x[3], int n, double (*G)[9], void *ctx); /* callback */
    void *ctx;                                                           /* user data */
} dt2_oracle_n;
/* The tensors of n oracles in one pass (the quadrature points and Whitney fields computed once
 * for all, e.g. for several cases on one mesh): out[j] (j < n) bitwise dt2_tensor_oracle of the
 * oracle whose tensor is G[j]; each one's seconds is the pass's time / n.  On error every out[j]
 * is NULL (the first non-finite face of any of them is named). */
int dt2_tensor_oracle_n(const dt2_mesh *m, const dt2_oracle_n *orc, int n, dt2_tensor **out);
void dt2_tensor_free(dt2_tensor **T);

/* Residual edge-based Dirac tensors (dirac.c).  For face f and its local edge
 * c (corners p = c+1 -> q = c+2), A = the 1-form's values on f's local edges in
 * f's counter-clockwise orientation (size 3).
 * dt2_dirac_trace: t^f (Eq. 17), the normal component of f's Whitney field
 *   along edge c against f's inward normal, linear along the edge; output t
 *   (size 2): values at p and q.
 * dt2_dirac_Tk: T^f = int t^f (Eq. 18, with d1 in place of the printed d0). */
void dt2_dirac_trace(const dt2_mesh *m, int f, int c, const double A[3], double t[2]);
double dt2_dirac_Tk(const dt2_mesh *m, int f, int c, const double A[3]);
/* Global edge Dirac data of a 1-form w (size ne), no fitting: T[e] = T_e(w)
 * and D[e] = t_e(v1) - t_e(v0), the change of the (linear) normal-jump profile
 * t_e = t^k + t^l along e, so t_e(v0) = T/l - D/2, t_e(v1) = T/l + D/2.
 * Neumann convention: T = D = 0 on boundary edges (t_e == 0).  Outputs: T, D
 * (size ne each; D may be NULL).  Returns DT2_OK or DT2_ERR_ARG. */
int dt2_dirac_T(const dt2_mesh *m, const double *w, double *T, double *D);

/* ---------------------------------------------------------------------- */
/* 6. pairing M^sigma (pairing.c), weights H^sigma (laplace.c)           */
/* ---------------------------------------------------------------------- */

/* Closed forms of App. D (pairing.c), errata corrected (docs/errata.md).
 * Local pairs: in face f the ordered pair (c, c+1) of local edges is the
 * pair (ij, jk) of App. D with i = corner c+1, j = corner c+2, k = corner c,
 * the fields taken counter-clockwise in f (multiply by fsgn for global edges).
 * Diagonal entries use the edge frame of e (x along v0 -> v1, k side at
 * y > 0); off-diagonal ones the face frame of f (x along corner 0 -> 1). */
/* M^Id (Eq. 25): diagonal entry of edge e; local pair (c, c+1) of face f. */
double dt2_pair_id_diag(const dt2_mesh *m, int e);
double dt2_pair_id_off(const dt2_mesh *m, int f, int c);
/* M^B and M^C: diagonal in the edge frame (outputs mb, mc); off-diagonal for
 * pair (c, c+1) of f given (cos 2 eta, sin 2 eta), eta the angle from the
 * frame's x axis to the direction k -> i (local edge c+2). */
void dt2_pair_bc_diag(const dt2_mesh *m, int e, double *mb, double *mc);
void dt2_pair_bc_off(const dt2_mesh *m, int f, int c, double c2, double s2, double *mb, double *mc);
/* (cos 2 eta, sin 2 eta) of pair (c, c+1) of f in f's face frame. */
void dt2_face_eta2(const dt2_mesh *m, int f, int c, double *c2, double *s2);
/* Dirac block of face f: K (3 x 3, row-major, counter-clockwise local fields)
 * K[3d+d'] = sum_c 1/2 int_(edge c) t_c (W_d . n)(W_d' . n) ds, where t (size 6)
 * holds each local edge's normal-jump profile at corners (c+1, c+2):
 * t[2c], t[2c+1].  The 1/2 is the average of the two one-sided products
 * (W = 0 on the side outside its support): this is what App. D encodes. */
void dt2_pair_dirac_face(const dt2_mesh *m, int f, const double t[6], double K[9]);
/* App. D's M^K(omega) as printed, with its index typos corrected, from global
 * T (size ne) and d1 omega (size nf): for interior entries only (NAN if a
 * face of the stencil is missing).  Diagonal of e; local pair (c, c+1) of f. */
double dt2_pair_K_appd_diag(const dt2_mesh *m, int e, const double *T, const double *d1w);
double dt2_pair_K_appd_off(const dt2_mesh *m, int f, int c, const double *T, const double *d1w);

/* Global pairing matrices, |E| x |E| CSR (NULL on error, via dt2_error).
 * mu: M^mu of the face 2-form mu (size nf, mu_f = int_f mu), antisymmetric,
 *   M_(ij,jk) = +mu_ijk / (6 a_ijk) (Eq. 26 with its sign corrected).
 * const: piecewise-constant symmetric tensor, ecoef (size 3*ne: a, b, c of
 *   a I + b B + c C in each edge frame) for the diagonal, fcoef (size 3*nf,
 *   face frames) for the off-diagonal entries.
 * K: the Dirac tensor K(omega) of a global 1-form omega (size ne) with T = 0
 *   on boundary edges.  Kbar: -T_e / l_e^2 on the diagonal. */
dt2_csr *dt2_pairing_mu(const dt2_mesh *m, const double *mu);
dt2_csr *dt2_pairing_const(const dt2_mesh *m, const double *ecoef, const double *fcoef);
dt2_csr *dt2_pairing_K(const dt2_mesh *m, const double *omega);
dt2_csr *dt2_pairing_Kbar(const dt2_mesh *m, const double *omega);

/* Generalized Laplacian weights H^sigma of App. C (laplace.c), diagonal, size
 * ne, with H_e = - int sigma(grad phi_v0, grad phi_v1) (Eq. 19), errata
 * corrected: Delta^sigma = d0^t diag(H) d0 = d0^t M^sigma d0 (App. B).
 * id: Eq. 23.  mu: Eq. 24 (oriented: H_e for i = v0, j = v1).  const: ecoef as
 * above (edge frames).  K / Kbar: of a global 1-form omega, T = 0 on the
 * boundary.  Return DT2_OK or a negative status. */
int dt2_hsigma_id(const dt2_mesh *m, double *H);
int dt2_hsigma_mu(const dt2_mesh *m, const double *mu, double *H);
int dt2_hsigma_const(const dt2_mesh *m, const double *ecoef, double *H);
int dt2_hsigma_K(const dt2_mesh *m, const double *omega, double *H);
int dt2_hsigma_Kbar(const dt2_mesh *m, const double *omega, double *H);
/* The one Laplacian assembler: Delta^sigma (|V| x |V|, diagonal always
 * stored) from H (size ne).  antisym = 0: d0^t diag(H) d0;
 * antisym = 1 (for mu): entry (v0,v1) = -H_e, (v1,v0) = +H_e, zero diagonal. */
dt2_csr *dt2_delta_sigma(const dt2_mesh *m, const double *H, int antisym);
/* Cotan Laplacian d0^t H^Id d0 (dt2_delta_sigma of dt2_hodge1_diag), |V| x |V|,
 * positive semidefinite. */
dt2_csr *dt2_cotan_laplacian(const dt2_mesh *m);
/* Discrete trace (Sec. 5.3) of the Dirac tensor K(omega): tr_i = sum_E int_E
 * t_E phi_i ds (T = 0 on the boundary), size nv.  At interior vertices it
 * equals -(d0^t M^Id omega)_i, so it vanishes for omega = (M^Id)^-1 d1^t g. */
int dt2_trace_K(const dt2_mesh *m, const double *omega, double *tr);
/* Discrete trace of the mean-tensor part: tr_i = <phi_i, tr sigma_bar> with
 * sigma_bar of each face patch (tr = 2 v3), i.e. sum over faces f at i of
 * a_f/3 * 2 v3(f).  Input: fits T from dt2_tensor_new.  Output: tr (size nv).
 * The full discrete trace of K(alpha) is dt2_trace_mean(fits of alpha) +
 * dt2_trace_K(residual), the residual being patch-local. */
int dt2_trace_mean(const dt2_mesh *m, const dt2_tensor *T, double *tr);

/* ---------------------------------------------------------------------- */
/* 7. covariant derivative and Lie bracket (covariant.c)                 */
/* ---------------------------------------------------------------------- */

/* Parse "full" / "mean" / "oracle"; -1 if unknown. */
int dt2_variant_from_name(const char *name);
const char *dt2_variant_name(int variant);

typedef struct {
    double t_patches;  /* seconds: patches and least-squares fits */
    double t_assembly; /* seconds: assembly of M^K(alpha) and M^(d1 alpha) */
    double t_factor;   /* seconds: CHOLMOD analysis + factorization of M^Id */
    double t_solve;    /* seconds: solves (accumulated) */
    int ngrown;        /* patches grown by the boundary rule (last operator) */
} dt2_timings;

/* Index convention (pinned by test_covariant: test_index_convention): omega =
 * nabla_(beta#) alpha = G beta# with G_ab = d_b alpha_a, i.e. beta contracts
 * the second (differentiation) slot.  Timings accumulate over calls (take
 * differences); ngrown is that of the last operator.  Nothing is cached but
 * M^Id: a tensor is built (dt2_tensor_new) once per 1-form and can be reused. */
typedef struct dt2_cov dt2_cov;
/* Assemble M^Id and factorize it once; m must outlive the object. */
int dt2_cov_new(const dt2_mesh *m, dt2_cov **out);
/* The second pass: R = M^K(alpha) - 1/2 M^(d1 alpha), |E| x |E|, from the
 * tensor T of alpha, so that M^Id omega = R beta (Eq. 21).  Returns T's
 * warning (DT2_WARN_ILL_PATCH) or DT2_OK, or a negative status. */
int dt2_cov_operator(dt2_cov *c, const dt2_tensor *T, dt2_csr **R);
/* Both passes at once: R of alpha (size ne) for o->variant full or mean (o NULL: defaults), bitwise
 * dt2_cov_operator(c, T) of T = dt2_tensor_new(mesh, alpha, o), without the tensor: each group of
 * patches writes its entries of R as soon as its block's fits and profiles are made (a block: 64
 * patches per thread), so none of T's arrays
 * (~250 bytes per edge, full) is allocated, written or read back.  Timed as t_patches.  Returns
 * DT2_WARN_ILL_PATCH or DT2_OK, or a negative status (*R NULL). */
int dt2_cov_operator_alpha(dt2_cov *c, const double *alpha, const dt2_tensor_opts *o, dt2_csr **R);
/* omega = (M^Id)^-1 R(T) beta (sizes ne). */
int dt2_cov_apply(dt2_cov *c, const dt2_tensor *T, const double *beta, double *omega);
/* Both passes: omega = nabla_(beta#) alpha (sizes ne) for o->variant (o NULL:
 * defaults; full and mean by dt2_cov_operator_alpha); orc is used (and required)
 * only for DT2_VARIANT_ORACLE. */
int dt2_cov_derivative(dt2_cov *c, const double *alpha, const double *beta,
                       const dt2_tensor_opts *o, const dt2_oracle *orc, double *omega);
/* gamma = [alpha, beta] = nabla_(beta#) alpha - nabla_(alpha#) beta (Sec. 6.2's
 * definition; it is minus the usual vector-field bracket [X, Y] = nabla_X Y -
 * nabla_Y X with X = alpha#, Y = beta#) from the tensors Ta of alpha and Tb of
 * beta (full or mean; they hold alpha and beta).  Output gamma (size ne).
 * M^Id's factor is reused. */
int dt2_lie_bracket(dt2_cov *c, const dt2_tensor *Ta, const dt2_tensor *Tb, double *gamma);
/* The operator prepared for every 1-form on c's mesh (prepared.c).  With the options o fixed (o NULL:
 * defaults; variant ignored) the patch choice and every fit's QR depend on the mesh only, so each
 * entry of R(alpha) = M^K(alpha) - 1/2 M^(d1 alpha) is a linear functional of alpha over its patch's
 * edges.  dt2_cov_prepare computes them once for the mean and the full variant (about the cost of one
 * dt2_tensor_new; memory ~20 bytes per edge-patch edge + ~52 per face-patch edge, ~330 MB at 600k
 * edges), timed as t_patches; returns DT2_WARN_ILL_PATCH when dt2_tensor_new would.
 * dt2_cov_operator_prepared: R (output, on the pattern of M^Id) of alpha (size ne) for variant full or
 * mean, equal to dt2_cov_operator(c, dt2_tensor_new(alpha, o)) up to round-off (the sums run in
 * another order: ~1e-15 relative; test_covariant: test_prepared), timed as t_assembly.
 * dt2_cov_apply_prepared: omega (size ne) = M^Id^-1 R(alpha) beta. */
int dt2_cov_prepare(dt2_cov *c, const dt2_tensor_opts *o);
int dt2_cov_operator_prepared(dt2_cov *c, const double *alpha, int variant, dt2_csr **R);
int dt2_cov_apply_prepared(dt2_cov *c, const double *alpha, int variant, const double *beta, double *omega);
/* The prepared operator of options o bound to n (1..DT2_PREP_BIND_MAX) pairs (alpha[k], beta[k]),
 * kept by pointer (they must stay valid and unchanged until used): the first dt2_cov_rhs_prepared
 * computes, in one pass over the patches (timed as t_patches) that never stores the functionals
 * (dt2_cov_prepare's ~20 + 52 bytes per patch edge: here 8 n doubles per face transiently), the
 * right-hand sides R(alpha[k]) beta[k] of both variants for every k, bitwise those of
 * dt2_cov_operator_prepared then dt2_csr_spmv; each is handed out once.  Any other use (another
 * 1-form, a second ask, dt2_cov_operator_prepared) builds the functionals then. */
int dt2_cov_prepare_bind(dt2_cov *c, const dt2_tensor_opts *o, int n, const double *const *alpha,
                         const double *const *beta);
#define DT2_PREP_BIND_MAX 16
/* y (size ne) = R(alpha) beta of variant full or mean: a bound pair's (compared by pointer), else
 * from the functionals (dt2_cov_prepare first if c has none).  DT2_WARN_ILL_PATCH as dt2_cov_prepare. */
int dt2_cov_rhs_prepared(dt2_cov *c, const double *alpha, int variant, const double *beta, double *y);
/* The options c was prepared (or bound) with, NULL if neither dt2_cov_prepare nor
 * dt2_cov_prepare_bind has succeeded on c. */
const dt2_tensor_opts *dt2_cov_prepared_opts(const dt2_cov *c);
/* Frees c's prepared operator (nothing else: M^Id and its factor stay), e.g. once its last full or
 * mean variant is done and the memory is wanted for others; dt2_cov_prepare builds it again. */
void dt2_cov_unprepare(dt2_cov *c);
const dt2_csr *dt2_cov_mass(const dt2_cov *c);      /* M^Id, |E| x |E| */
const dt2_timings *dt2_cov_timings(const dt2_cov *c);
void dt2_cov_free(dt2_cov **c);

/* ---------------------------------------------------------------------- */
/* 8. tensor fields sigma (field.c) and their H^sigma (laplace.c)        */
/* ---------------------------------------------------------------------- */
/* Applications, docs/applications.md: a piecewise-constant sigma given per face
 * or per edge, as the input of Poisson (section 10) and heat (section 11). */

/* A piecewise-constant symmetric tensor field sigma.  S == NULL means sigma = I. */
enum { DT2_TENSOR_FACE3 = 0,  /* ambient 3x3 row-major per face, S size 9*nf (the
                                 tangential part P S P is what is used) */
       DT2_TENSOR_FACE2 = 1,  /* 2x2 row-major per face in the face frame of
                                 dt2_face_frame, S size 4*nf */
       DT2_TENSOR_EDGE3 = 2   /* ambient 3x3 row-major per edge, S size 9*ne: a mean
                                 tensor per edge patch, as App. C's I/B/C cases */ };
typedef struct {
    int kind;          /* DT2_TENSOR_* */
    const double *S;   /* tensor data (not owned), or NULL for the identity */
} dt2_sym_field;

/* Face frame of f: ex = unit(p[fv1] - p[fv0]), ey = n x ex (each size 3). */
void dt2_face_frame(const dt2_mesh *m, int f, double ex[3], double ey[3]);
/* The field's tensor on face f as a 2x2 (size 4, row-major) in f's face frame.
 * For EDGE3, e >= 0 selects edge e's tensor, e < 0 the mean of f's three edges. */
void dt2_aniso_face_tensor(const dt2_mesh *m, const dt2_sym_field *s, int f, int e, double S2[4]);
/* Tangential PSD check of a field: returns the number of faces (edges for
 * EDGE3) whose tangential tensor has lambda_min < -1e-12 |lambda|_max, or a
 * negative status.  bad (may be NULL): worst index or -1; lmin_rel (may be
 * NULL): the smallest lambda_min/|lambda|_max seen. */
int dt2_aniso_psd_check(const dt2_mesh *m, const dt2_sym_field *s, int *bad, double *lmin_rel);
/* Edge lengths measured in the distance metric sigma^{-1}: sqrt(t^t sigma^{-1} t),
 * averaged (in the square) over the incident faces.  Output lsig size ne.
 * DT2_ERR_NOT_PSD if sigma is not positive definite on some face. */
int dt2_aniso_edge_lengths(const dt2_mesh *m, const dt2_sym_field *s, double *lsig);

/* H^sigma (Eq. 19-20) of a piecewise-constant field, the exact Galerkin weights:
 *   H_e = - sum_(faces f of e) a_f g_i^t S g_j,   e = (i,j), g = grad phi (f),
 * with S = S_f (FACE kinds) or S_e (EDGE3).  For S = I it is the cotan formula
 * (Eq. 23); for S = a I + b B + c C in the frame of e it is App. C's
 * a H^Id + b H^B + c H^C.  Inputs: m, s (NULL or S NULL: identity).
 * Output: H, size ne.  Returns DT2_OK or a negative status. */
int dt2_aniso_weights(const dt2_mesh *m, const dt2_sym_field *s, double *H);
/* Weights of the divergence-free Dirac tensor cof(Hess w_h) = J Hess(w_h) J^t
 * of the piecewise-linear interpolant w_h of w: H_e = [d_n w]_e / l_e, the jump
 * of the normal derivative across e (0 on boundary edges, T = 0).  This is App.
 * C's "+T/l^2" and equals -dt2_hsigma_Kbar(d0 w): the tensor core follows the
 * paper's star-conjugate J Hess J = -cof(Hess), which flips the sign.  For
 * w = |x|^2/2 it gives the cotan weights on interior edges; linear precision
 * holds at every interior vertex for any w.  Inputs: w size nv.  Output: H size ne. */
int dt2_aniso_weights_cofhess_pl(const dt2_mesh *m, const double *w, double *H);
/* ---------------------------------------------------------------------- */
/* 9. curvature metric (curvature.c)                                     */
/* ---------------------------------------------------------------------- */

/* Per-edge shape operator (Cohen-Steiner & Morvan 2003) as an ambient 3x3 per
 * edge (Lam size 9*ne): Lambda_e = 1/|B| sum_(e' in B) w beta_e' l_e' p p^t over
 * B = the faces of e (w = 1 for e, 1/2 for the other edges), beta the signed
 * dihedral angle (> 0 convex), p = n x t the bending direction (so that the
 * eigenvectors are the principal directions, not swapped as in CSM03's e e^t). */
int dt2_aniso_shape_operator(const dt2_mesh *m, double *Lam);
/* Fig. 6 tensor: S_e = (I + K Lambda_e^2)^{-1} in the tangent plane of e (the
 * paper uses K = 0.1).  Output S size 9*ne (use as DT2_TENSOR_EDGE3). */
int dt2_aniso_curvature_metric(const dt2_mesh *m, double K, double *S);

/* ---------------------------------------------------------------------- */
/* 10. anisotropic Poisson and ellipticity (poisson.c)                   */
/* ---------------------------------------------------------------------- */

/* Ellipticity report for Delta^sigma (Sec. 5.1). */
typedef struct {
    int ne, nv;          /* sizes */
    int nneg;            /* edges with H_e < 0 */
    double hmin, hmax;   /* range of H^sigma */
    int ndiag_neg;       /* rows of Delta^sigma with a negative diagonal */
    int ndd_fail;        /* rows of Delta^sigma that are not diagonally dominant */
    double dd_margin;    /* min over rows of (|L_ii| - sum|L_ij|) / sum|L_ij| */
    int sufficient;      /* 1: H >= 0, so Delta^sigma is DD with L_ii >= 0, hence PSD */
    int tensor_given;    /* 1 if a field was passed */
    int tensor_nbad;     /* faces/edges whose tensor is not PSD */
    int tensor_worst;    /* worst face/edge, -1 if none */
    double tensor_lmin_rel; /* min lambda_min/|lambda|_max */
    int nint;            /* size of the block tested by Cholesky */
    int chol_pd;         /* 1: Dirichlet block (boundary) / pinned Delta^sigma (closed) is PD */
} dt2_ellip_report;
/* Inputs: m, H (size ne), s (may be NULL).  Output: r. */
int dt2_aniso_ellipticity(const dt2_mesh *m, const double *H, const dt2_sym_field *s,
                          dt2_ellip_report *r);
/* Dirichlet Poisson problem -div(sigma grad u) = f, u = g on the boundary:
 * (d0^t H d0)_II u_I = star0 f - (d0^t H d0)_IB g (lumped load).  Inputs: H
 * size ne, f and g size nv (g read on boundary vertices only).  Output: u
 * size nv.  DT2_ERR_NOT_PSD (clear message, u untouched inside) if the
 * interior block is not positive definite; DT2_ERR_MESH on a closed mesh. */
int dt2_aniso_poisson(const dt2_mesh *m, const double *H, const double *f, const double *g, double *u);
/* Same from a field: refuses (DT2_ERR_NOT_PSD, naming the face or edge) a
 * tensor that is not PSD before assembling anything. */
int dt2_aniso_poisson_field(const dt2_mesh *m, const dt2_sym_field *s, const double *f,
                            const double *g, double *u);

/* ---------------------------------------------------------------------- */
/* 11. heat method (heat.c)                                              */
/* ---------------------------------------------------------------------- */

/* Anisotropic heat method (Sec. 6.3).  Step 1: (star0 + eps Delta^sigma) z =
 * star0 z0, eps = tscale * (mean edge length in the metric sigma^{-1})^2.
 * Step 2: X = -grad z / |grad z| per face and L phi = div X with natural
 * (Neumann) conditions, phi shifted so that min over the sources is 0.
 *  - DT2_HEAT_PAPER:  |.| Euclidean, L = cotan Laplacian (the paper's "unchanged").
 *  - DT2_HEAT_METRIC: |v| = sqrt(v^t sigma v), div_i X = sum_f a_f g_i^t sigma X,
 *                     L = Delta^sigma (minimizes int |grad phi - X|^2_sigma).
 * Step-1 boundary conditions (meshes with boundary): NEUMANN (natural),
 * DIRICHLET (z = 0 on boundary vertices), ROBIN (the average of the two, as
 * Crane et al. 2013 advocate); a source on the boundary falls back to Neumann.
 * The CHOLMOD factors are computed once in dt2_heat_new and reused. */
enum { DT2_HEAT_PAPER = 0, DT2_HEAT_METRIC = 1 };
enum { DT2_BC_ROBIN = 0, DT2_BC_NEUMANN = 1, DT2_BC_DIRICHLET = 2 };
typedef struct {
    int step2;       /* DT2_HEAT_PAPER or DT2_HEAT_METRIC */
    int bc;          /* DT2_BC_*, step 1 */
    double tscale;   /* eps multiplier, 1 = paper */
} dt2_heat_opts;
typedef struct {
    double eps;      /* time step used */
    double hsig;     /* mean edge length in sigma^{-1} */
    double t_setup;  /* seconds: assembly + factorizations */
    double t_solve;  /* seconds: all dt2_heat_distance calls */
    int nsolve;      /* number of dt2_heat_distance calls */
    int nzneg;       /* last call: vertices with z <= 0 after step 1 (lost maximum principle) */
} dt2_heat_stats;
typedef struct dt2_heat dt2_heat;
void dt2_heat_opts_default(dt2_heat_opts *o);   /* paper, robin, tscale 1 */
int dt2_heat_variant_from_name(const char *s);  /* "paper"/"metric", -1 if unknown */
int dt2_heat_bc_from_name(const char *s);       /* "robin"/"neumann"/"dirichlet", -1 */
/* Inputs: m (must outlive h), s (sigma; NULL = identity), H (optional H^sigma,
 * size ne, e.g. from the tensor core; NULL = dt2_aniso_weights(m, s)), o (NULL
 * = defaults).  Output: *out.  DT2_ERR_NOT_PSD if a system is not PD. */
int dt2_heat_new(const dt2_mesh *m, const dt2_sym_field *s, const double *H,
                 const dt2_heat_opts *o, dt2_heat **out);
/* dt2_heat_new, sharing with prev[0..nprev-1] (entries may be NULL; objects on
 * another mesh are ignored; any may be freed afterwards) every factor of the same
 * matrix: step 1 for the same H^sigma and eps, step 2 for the same variant (the
 * cotan one for any sigma, Delta^sigma for the same H^sigma); a factor of another
 * matrix with the same pattern reuses its analysis.  The distances are bit for bit
 * dt2_heat_new's; t_setup counts a shared factor at the time it took first. */
int dt2_heat_new_from(const dt2_mesh *m, const dt2_sym_field *s, const double *H,
                      const dt2_heat_opts *o, const dt2_heat *const *prev, int nprev, dt2_heat **out);
/* Distance to the source set src (nsrc vertex ids).  Output: dist size nv. */
int dt2_heat_distance(dt2_heat *h, int nsrc, const int *src, double *dist);
const dt2_heat_stats *dt2_heat_get_stats(const dt2_heat *h);
void dt2_heat_free(dt2_heat **h);

/* ---------------------------------------------------------------------- */
/* 12. field output (VTK) and sampling of 1-forms (vtk.c)                */
/* ---------------------------------------------------------------------- */
/* core/src/vtk.c.  Legacy ASCII VTK (UNSTRUCTURED_GRID of triangles; one SCALARS
 * or VECTORS block per array), readable by ParaView, VTK and meshio; written to
 * PATH.tmp and renamed. */

/* Whitney interpolation of alpha (size ne) at every face barycenter: vec
 * (size 3*nf, ambient vectors). */
void dt2_form_face_vectors(const dt2_mesh *m, const double *alpha, double *vec);
/* Area-weighted mean over the incident faces: fval (size nf) -> vval (size nv). */
void dt2_face_to_vertex(const dt2_mesh *m, const double *fval, double *vval);

enum { DT2_VTK_POINT_SCALAR = 0, /* data size nv */
       DT2_VTK_CELL_SCALAR = 1,  /* data size nf */
       DT2_VTK_CELL_VECTOR = 2,  /* data size 3*nf, ambient vectors */
       DT2_VTK_FORM = 3          /* 1-form, size ne: cell VECTORS <name> (Whitney at the
                                    barycenters) and point SCALARS <name>_norm */ };
typedef struct {
    const char *name;    /* [A-Za-z0-9_.-]+ */
    int kind;            /* DT2_VTK_* */
    const double *data;  /* not owned */
} dt2_vtk_array;
/* Write mesh m with n arrays a to path; title is the header line.  Refuses bad
 * names and non-finite values (nothing is left at path then). */
int dt2_vtk_write(const char *path, const dt2_mesh *m, const char *title, int n,
                  const dt2_vtk_array *a);

/* ---------------------------------------------------------------------- */
/* 13. Hodge Laplacian on 1-forms (hodge.c)                              */
/* ---------------------------------------------------------------------- */
/* core/src/hodge.c; docs/hodge.md.  Delta_1 = d0 M0^-1 d0^t M1 + M1^-1 d1^t M2 d1
 * with M0 = dt2_star0 (barycentric vertex areas), M1 = M^Id (dt2_mass1, Whitney
 * Galerkin) and M2 = diag(1 / face area).  Its eigenpairs solve K x = lambda M1 x,
 * K = M1 d0 M0^-1 d0^t M1 + d1^t M2 d1 (symmetric PSD; kernel = the discrete
 * harmonic 1-forms, of dimension 2g on a closed surface of genus g).  On a closed
 * mesh the exact eigenforms d0 f have the eigenvalues of the cotan Laplacian
 * (d0^t M1 d0 f = lambda M0 f); the coexact ones M1^-1 d1^t g those of a face-based
 * Laplacian; both tend to the continuous spectrum. */
typedef struct {
    double shift;  /* s < 0 of the shift-invert (K - s M1)^-1 M1; 0: -0.04 pi / area */
    double tol;    /* ARPACK relative tolerance (default 1e-12) */
    int maxit;     /* ARPACK iteration limit (default 3000) */
} dt2_hodge_opts;
typedef struct {
    int nconv;       /* converged Ritz values */
    int niter;       /* Arnoldi update iterations */
    int nops;        /* solves with the factor */
    double shift;    /* shift used */
    double t_factor; /* seconds: assembly + LDL^t factorization */
    double t_total;  /* seconds: everything */
} dt2_hodge_stats;
void dt2_hodge_opts_default(dt2_hodge_opts *o);
/* The nev smallest eigenpairs, by ARPACK-NG (dsaupd/dseupd, mode 3, B = M1) with
 * the CHOLMOD LDL^t factor of the shifted operator (a sparse quasi-definite
 * augmented form of K - s M1).  Inputs: m, nev in [1, ne - 1), o (NULL:
 * defaults).  Outputs: lambda (size nev, ascending), X (size ne * nev, column k
 * = eigenvector k, M1-orthonormal), st (may be NULL).  DT2_ERR_NUMERIC (with
 * ARPACK's code) if the iteration does not converge. */
int dt2_hodge1_eigs(const dt2_mesh *m, int nev, const dt2_hodge_opts *o, double *lambda,
                    double *X, dt2_hodge_stats *st);
/* The two parts of a 1-form x (size ne): dx = d1 x (size nf, may be NULL) and
 * deltax = M0^-1 d0^t M1 x (size nv, may be NULL; the codifferential up to sign).
 * A harmonic form has both zero. */
int dt2_hodge1_parts(const dt2_mesh *m, const double *x, double *dx, double *deltax);

/* ---------------------------------------------------------------------- */
/* 14. integral curves (trace.c)                                         */
/* ---------------------------------------------------------------------- */
/* core/src/trace.c.  Unit-speed integral curves of the Whitney interpolant of a
 * 1-form (its sharp): midpoint steps inside a face, cut where the step leaves the
 * face and continued in the neighbour across that edge (points on shared edges are
 * shared, so curves are continuous across faces and exact straight lines for a
 * constant field on a planar mesh). */
enum { DT2_TRACE_STEPS = 0,    /* max_steps or the point capacity reached */
       DT2_TRACE_LENGTH = 1,   /* max_length reached */
       DT2_TRACE_BOUNDARY = 2, /* left the mesh through a boundary edge */
       DT2_TRACE_ZERO = 3,     /* the field vanishes */
       DT2_TRACE_SINK = 4,     /* the field turns back at an edge (convergence line) */
       DT2_TRACE_CLOSED = 5    /* back within step/2 of the seed (closed orbit) */ };
typedef struct {
    double step;       /* arc length per step (> 0) */
    double max_length; /* total arc length (> 0) */
    int max_steps;     /* iteration limit, face crossings included (>= 1; default 10000) */
    int direction;     /* +1 along the field, -1 against it */
    int stop_closed;   /* 1 (default): stop when the curve closes */
} dt2_trace_opts;
void dt2_trace_opts_default(dt2_trace_opts *o);  /* step, max_length 0: must be set */
/* Trace from barycentric point b0 (size 3, >= 0, sum 1) of face f0 along alpha
 * (size ne).  Outputs: pts (3 * maxpts, ambient points, the seed first), pface
 * (maxpts face ids, may be NULL), *npts (>= 1), *why (DT2_TRACE_*, may be NULL).
 * Always terminates: at most max_steps iterations. */
int dt2_trace(const dt2_mesh *m, const double *alpha, int f0, const double b0[3],
              const dt2_trace_opts *o, int maxpts, double *pts, int *pface, int *npts, int *why);

/* ---------------------------------------------------------------------- */
/* 15. iterative solves (pcg.c)                                           */
/* ---------------------------------------------------------------------- */
/* M^Id is a mass matrix (condition number bounded under refinement): Jacobi-PCG
 * needs ~24 iterations for |r| <= 1e-12 |b| from 4k to 4M edges, one pass over
 * M^Id per iteration for k right-hand sides at once (dt2_pcg_block).  The rule
 * (dt2_solver_choose): the CHOLMOD factorization below DT2_SOLVER_PCG_MIN edges,
 * PCG from there on (docs/performance.md, "The solver rule": the factor's memory
 * grows faster than |E| and is the peak above it, PCG's time is linear). */
/* x = A^-1 b by CG with the Jacobi preconditioner, x0 = 0, until |r| <= rtol |b|
 * (A: n x n SPD CSR with a positive diagonal; b, x: size n).  *iters (may be
 * NULL) gets the count.  DT2_ERR_NUMERIC if not converged within maxit.  The
 * reductions are summed in fixed chunks of rows: the result does not depend on
 * the OpenMP thread count. */
int dt2_pcg(const dt2_csr *A, const double *b, double rtol, int maxit, double *x, int *iters);
/* The same for k (1..DT2_PCG_BLOCK_MAX) right-hand sides b[0..k-1] (size n each) into
 * x[0..k-1] (x[c] may be b[c]): one pass over A per iteration for all k (interleaved
 * workspace, 3 k n + n doubles: the iterates are x[c] themselves, left partial on a
 * failure), each column stopped once it converges; column c is bitwise dt2_pcg of b[c].
 * *iters: the iterations of the slowest column. */
int dt2_pcg_block(const dt2_csr *A, int k, const double *const *b, double rtol, int maxit, double *const *x,
                  int *iters);
#define DT2_PCG_BLOCK_MAX 16
#define DT2_PCG_RTOL 1e-12   /* solution within ~2e-11 relative of the direct one */
#define DT2_PCG_MAXIT 1000
enum { DT2_SOLVER_DIRECT = 0, /* CHOLMOD factorization once, then solves */
       DT2_SOLVER_PCG = 1,    /* dt2_pcg per solve, nothing factorized */
       DT2_SOLVER_AUTO = 2    /* dt2_solver_choose */ };
/* The measured rule: DT2_SOLVER_PCG for a matrix of order n >= DT2_SOLVER_PCG_MIN,
 * else DT2_SOLVER_DIRECT (k, the solves per matrix, is no longer used). */
#define DT2_SOLVER_PCG_MIN 300000
int dt2_solver_choose(int n, int k);
int dt2_solver_from_name(const char *name); /* direct | pcg | auto; -1 if unknown */
/* dt2_cov_new with a solver for M^Id: DT2_SOLVER_PCG does not factorize (the
 * solves of dt2_cov_apply / dt2_lie_bracket run dt2_pcg, t_factor stays 0);
 * DT2_SOLVER_AUTO needs nsolves, the expected solves (dt2_solver_choose). */
int dt2_cov_new_solver(const dt2_mesh *m, int solver, int nsolves, dt2_cov **out);
/* A context made with DT2_SOLVER_PCG factorized now (CHOLMOD, as dt2_cov_new; timed as t_factor;
 * DT2_OK if it already is): e.g. once a prepared operator's right-hand sides are built and the operator
 * freed, so that the two are never held at once.  Later solves use the factor. */
int dt2_cov_factorize(dt2_cov *c);
/* omega (size ne) with M^Id omega = y: by the factor if there is one, else by PCG (timed as t_solve;
 * y and omega distinct). */
int dt2_cov_solve(dt2_cov *c, const double *y, double *omega);
/* k solves at once (y[j] -> omega[j], omega[j] may be y[j]): by the factor one after another
 * (bitwise dt2_cov_solve), else by dt2_pcg_block in groups of at most DT2_PCG_BLOCK_MAX. */
int dt2_cov_solve_block(dt2_cov *c, int k, const double *const *y, double *const *omega);

/* ---------------------------------------------------------------------- */
/* 16. input and output files (file.c)                                     */
/* ---------------------------------------------------------------------- */
/* Open path for reading ("r" or "rb") only if it is a regular file: FIFOs
 * (which would block), devices (which never end), directories and sockets are
 * refused without blocking.  Returns the stream, or NULL with *why (may be
 * NULL) set to a short reason for the caller's one-line message, e.g. "is a
 * FIFO (named pipe), not a regular file" or strerror's text.  Prints nothing. */
FILE *dt2_fopen_input(const char *path, const char *mode, const char **why);

/* An output file, published only when complete.  A regular file (or a new path) is
 * written to a hidden temporary next to it ("dir/.name.tmp.PID.N"), flushed, fsync'ed
 * and renamed onto it; a character/block device or a FIFO is written through (opened
 * and written directly: /dev/null stays a device, a FIFO's reader gets the bytes); a
 * symbolic link is refused (never replaced by a file), as are directories and sockets.
 * Every function returns DT2_OK or DT2_ERR_IO/ARG/NOMEM with a message naming the path
 * (dt2_last_error); on failure the temporary is removed and the target left as it was. */
typedef struct dt2_output {
    FILE *fp;     /* write here */
    char *path;   /* the target */
    char *tmp;    /* the temporary, NULL when written through */
    int slot;     /* internal: its entry for dt2_output_cleanup */
} dt2_output;
int dt2_output_open(dt2_output *o, const char *path);
/* ferror + fflush + fsync + fclose: a short write (full disk, /dev/full) is an error. */
int dt2_output_close(dt2_output *o);
/* Rename a closed output's temporary onto its target (nothing for a written-through one). */
int dt2_output_commit(dt2_output *o);
/* dt2_output_close then dt2_output_commit: the usual end of an output. */
int dt2_output_finish(dt2_output *o);
/* Close (if open) and remove the temporary; the target is untouched. */
void dt2_output_abort(dt2_output *o);
/* Remove every open output's temporary (async-signal-safe: for a signal handler). */
void dt2_output_cleanup(void);
/* Install handlers for SIGINT, SIGTERM and SIGHUP that call dt2_output_cleanup and
 * re-raise the signal (for programs that have none of their own). */
void dt2_output_signals(void);
/* Flush stdout and check its error flag: a program's last step, so that a full disk or
 * a write error behind stdout gives a non-zero exit instead of a silently short table. */
int dt2_stdout_close(void);

#ifdef __cplusplus
}
#endif
#endif
