/* util_mesh.h: deterministic test meshes and a small RNG, linked into every core and harness test (prefix tu_). */
#ifndef DT2_UTIL_MESH_H
#define DT2_UTIL_MESH_H

#include <stdint.h>
#include "dt2.h"

/* splitmix64: tiny, seedable, identical on every platform. */
typedef struct { uint64_t s; } tu_rng;
void tu_rng_seed(tu_rng *r, uint64_t seed);
uint64_t tu_rng_next(tu_rng *r);
double tu_rng_uniform(tu_rng *r);                   /* [0, 1) */
double tu_rng_range(tu_rng *r, double a, double b); /* [a, b) */
double *tu_rng_vector(tu_rng *r, int n);             /* n values in [-1, 1), malloc'd */

/* A raw triangle soup: positions (3 per vertex) and faces (3 per face). */
typedef struct {
    int nv, nf;      /* counts */
    double *pos;     /* size 3*nv */
    int *fv;         /* size 3*nf, counter-clockwise */
} tu_soup;
void tu_soup_free(tu_soup *s);

/* Soup generators.  n = cells per side; jitter = random displacement of
 * interior vertices in units of the cell size (keep <= 0.3); obtuse = 1 uses
 * 2:1 cells split through a centre vertex, so about half the triangles have a
 * ~127 degree angle; else each cell is cut by one diagonal. */
tu_soup tu_soup_square(int n, double jitter, int obtuse, uint64_t seed); /* [0,1]^2 */
tu_soup tu_soup_disk(int n, double jitter, int obtuse, uint64_t seed);   /* unit disk */
tu_soup tu_soup_square2(int n, double jitter, uint64_t seed);            /* [-1,1]^2, no obtuse mode */
/* grid over [-1,1]^2 lifted to z = curv (x^2 + y^2) */
tu_soup tu_soup_paraboloid(int n, double jitter, int obtuse, double curv, uint64_t seed);
/* unit disk mapped onto the unit sphere cap of polar angle cap (radians) */
tu_soup tu_soup_sphere_cap(int n, double jitter, int obtuse, double cap, uint64_t seed);
/* unit icosphere, level subdivisions (20 * 4^level faces); jitter moves
 * vertices tangentially by jitter * edge length before reprojection */
tu_soup tu_soup_icosphere(int level, double jitter, uint64_t seed);

/* dt2_mesh_build that asserts (cmocka) status DT2_OK and returns the mesh. */
dt2_mesh *tu_mesh_from_arrays(const char *name, int nv, const double *pos, int nf, const int *fv);
dt2_mesh *tu_mesh_from_soup(const char *name, tu_soup *s);  /* builds, then frees the soup */
dt2_mesh *tu_mesh_scaled(const dt2_mesh *m, double scale);  /* positions times scale */

/* Convenience: the same generators, built into meshes. */
dt2_mesh *tu_mesh_square(int n, double jitter, int obtuse, uint64_t seed);
dt2_mesh *tu_mesh_disk(int n, double jitter, int obtuse, uint64_t seed);
dt2_mesh *tu_mesh_square2(int n, double jitter, uint64_t seed);
dt2_mesh *tu_mesh_paraboloid(int n, double jitter, int obtuse, double curv, uint64_t seed);
dt2_mesh *tu_mesh_sphere_cap(int n, double jitter, int obtuse, double cap, uint64_t seed);
dt2_mesh *tu_mesh_icosphere(int level, double jitter, uint64_t seed);

/* Tensor options: the defaults with this variant (a static copy per call site's
 * use; the tests are single-threaded). */
const dt2_tensor_opts *tu_opts(int variant);
/* dt2_tensor_new that asserts status >= 0 (cmocka) and returns the tensor. */
dt2_tensor *tu_tensor(const dt2_mesh *m, const double *alpha, int variant);
/* R = operator of alpha (both passes); returns the status of dt2_cov_operator. */
int tu_operator(dt2_cov *c, const dt2_mesh *m, const double *alpha, int variant, dt2_csr **R);
/* gamma = [alpha, beta] through the tensors of alpha and beta; returns the
 * first negative status, else that of dt2_lie_bracket. */
int tu_lie_bracket(dt2_cov *c, const dt2_mesh *m, const double *alpha, const double *beta,
                   int variant, double *gamma);

/* Path of a file under tests/data ($DT2_DATA overrides); returns buf. */
const char *tu_data_path(char *buf, size_t size, const char *rel);

#endif
