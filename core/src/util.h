/* util.h: internal utilities of the library (not installed): monotonic clock,
 * allocation helpers, mesh navigation, errors of parallel regions. */
#ifndef DT2_UTIL_H
#define DT2_UTIL_H
#include <stdlib.h>
#include "dt2.h"

#ifdef _OPENMP
#define DT2_OMP(clauses) _Pragma(clauses)
#else
#define DT2_OMP(clauses)
#endif

/* A helper inlined into each caller whatever the compiler's size heuristics say: the per-patch
 * steps (unfolding, profiles, the lane kernels) called a few times per patch, where the calls
 * and their argument spills cost more than the work (inlining the unfolding's four helpers made
 * a 600k-edge mesh's patches 1.2x faster; docs/performance.md).  IEEE results do not change: the
 * library is built without FP contraction (-std=c11). */
#define DT2_INLINE static inline __attribute__((always_inline))

/* The eight-lane AVX-512 paths beside the scalar ones (butterfly.c, covariant.c): compiled where
 * DT2_X86_AVX512 (GCC or clang on x86-64, unless -DDT2_NO_AVX512), their functions under
 * DT2_TGT_AVX512, taken at run time where dt2_cpu_avx512() (the CPU and the OS run AVX-512 F, VL
 * and DQ); both give the scalar path's bits.  fit.c's AVX-512 kernel, one of its instruction sets
 * chosen by dt2_fit_isa_best, uses the same target and dt2_cpu_avx512_fvd (-DDT2_NO_AVX512 aside). */
#if defined(__GNUC__) && defined(__x86_64__)
#define DT2_TGT_AVX512 __attribute__((target("avx512f,avx512vl,avx512dq,avx2")))
#ifndef DT2_NO_AVX512
#define DT2_X86_AVX512 1
#endif
static inline int dt2_cpu_avx512_fvd(void)
{
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq");
}
#endif
static inline int dt2_cpu_avx512(void)
{
#ifdef DT2_X86_AVX512
    return dt2_cpu_avx512_fvd();
#else
    return 0;
#endif
}

/* r[i] (row i, lane l) -> r[l] (lane l, row i) for 8 GCC vectors r of 8 elements of type T (doubles
 * or ints): the 8 x 8 transpose, by three rounds of shuffles. */
#define DT2_TRANSPOSE8(T, r)                                                                              \
    do {                                                                                                  \
        T t_[8], u_[8];                                                                                   \
        int i_;                                                                                           \
        for (i_ = 0; i_ < 8; i_ += 2) {                                                                   \
            t_[i_] = __builtin_shufflevector(r[i_], r[i_ + 1], 0, 8, 2, 10, 4, 12, 6, 14);                \
            t_[i_ + 1] = __builtin_shufflevector(r[i_], r[i_ + 1], 1, 9, 3, 11, 5, 13, 7, 15);            \
        }                                                                                                 \
        for (i_ = 0; i_ < 8; i_ += 4) {                                                                   \
            u_[i_] = __builtin_shufflevector(t_[i_], t_[i_ + 2], 0, 1, 8, 9, 4, 5, 12, 13);               \
            u_[i_ + 2] = __builtin_shufflevector(t_[i_], t_[i_ + 2], 2, 3, 10, 11, 6, 7, 14, 15);         \
            u_[i_ + 1] = __builtin_shufflevector(t_[i_ + 1], t_[i_ + 3], 0, 1, 8, 9, 4, 5, 12, 13);       \
            u_[i_ + 3] = __builtin_shufflevector(t_[i_ + 1], t_[i_ + 3], 2, 3, 10, 11, 6, 7, 14, 15);     \
        }                                                                                                 \
        for (i_ = 0; i_ < 4; i_++) {                                                                      \
            r[i_] = __builtin_shufflevector(u_[i_], u_[i_ + 4], 0, 1, 2, 3, 8, 9, 10, 11);                \
            r[i_ + 4] = __builtin_shufflevector(u_[i_], u_[i_ + 4], 4, 5, 6, 7, 12, 13, 14, 15);          \
        }                                                                                                 \
    } while (0)


/* malloc / calloc of n elements of `size` bytes, n = 0 allocating one (so an
 * empty mesh never looks like a failure); NULL on overflow or exhaustion.
 * Blocks of DT2_BIG_BYTES or more come from dt2_alloc_big (free() them as usual). */
#define DT2_BIG_BYTES ((size_t)8 << 20)
void *dt2_alloc_big(size_t bytes, int zero);
static inline void *dt2_alloc_n(size_t n, size_t size, int zero)
{
    if (n == 0) n = 1;
    if (size && n > (size_t)-1 / size) return NULL;
    if (n * size >= DT2_BIG_BYTES) return dt2_alloc_big(n * size, zero);
    return zero ? calloc(n, size) : malloc(n * size);
}
static inline void *dt2_malloc(size_t n, size_t size) { return dt2_alloc_n(n, size, 0); }
static inline void *dt2_calloc(size_t n, size_t size) { return dt2_alloc_n(n, size, 1); }

/* dt2_triplet_add unless an earlier add failed: st keeps the first failure, so
 * an assembly loop checks every status and tests st once at its end. */
#define DT2_TADD(st, T, i, j, x) ((st) = (st) < 0 ? (st) : dt2_triplet_add((T), (i), (j), (x)))
/* The CSR of T if every add succeeded (st >= 0), else NULL; frees T. */
dt2_csr *dt2_triplet_finish(dt2_triplet **T, int st);

/* ---- mesh navigation ---- */
/* Corner (0..2) of global vertex v in face f, -1 if absent. */
static inline int dt2_nav_corner(const dt2_mesh *m, int f, int v)
{
    int c;
    for (c = 0; c < 3; c++) if (m->fv[3 * f + c] == v) return c;
    return -1;
}
/* The face across edge e from face f (-1 if none). */
static inline int dt2_nav_other_face(const dt2_mesh *m, int e, int f)
{
    return m->ef[2 * e] == f ? m->ef[2 * e + 1] : m->ef[2 * e];
}
/* The edge of face f joining vertices a and b, -1 if none. */
static inline int dt2_nav_face_edge(const dt2_mesh *m, int f, int a, int b)
{
    int c;
    for (c = 0; c < 3; c++) {
        int E = m->fe[3 * f + c];
        if ((m->ev[2 * E] == a && m->ev[2 * E + 1] == b) || (m->ev[2 * E] == b && m->ev[2 * E + 1] == a)) return E;
    }
    return -1;
}

/* ---- errors raised inside a parallel loop (error.c) ----
 * Each item of a parallel loop runs between dt2_par_begin() and
 * dt2_par_end(pe, item, st): a DT2_ERROR raised meanwhile is only recorded in
 * the thread's scratch record; dt2_par_end keeps the failure of the lowest item
 * (so the message does not depend on the thread count), and after the loop the
 * caller's thread calls dt2_par_raise(pe), which records it in the caller's
 * context and runs its handler once.  Same behaviour with 1 thread or without
 * OpenMP. */
typedef struct {
    long item;        /* lowest failed item, -1 if none */
    dt2_common rec;   /* its status, message and place */
} dt2_par_err;
void dt2_par_init(dt2_par_err *pe);
void dt2_par_begin(void);
void dt2_par_end(dt2_par_err *pe, long item, int status);
int dt2_par_raise(const dt2_par_err *pe);   /* DT2_OK if nothing failed */
/* error.c's side: leave an item, returning the thread's scratch record; raise a
 * recorded error again in the current context. */
const dt2_common *dt2_par_leave(void);
int dt2_error_reraise(const dt2_common *rec);

#endif
