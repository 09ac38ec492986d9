/* tensor.c: the discrete 2-tensor nabla alpha of a 1-form (Sec. 4): the first pass, in parallel over
 * edge and face patches -- least-squares fit (mean tensor, Sec. 4.2) and Dirac residual profiles (Sec. 4.3). */
#include <string.h>
#include "whitney.h"
#include "fit.h"
#include "cov.h"

void dt2_tensor_opts_default(dt2_tensor_opts *o)
{
    dt2_tensor_opts d = DT2_TENSOR_OPTS_INIT;
    if (o) *o = d;
}

int dt2_tensor_opts_check(const dt2_tensor_opts *o)
{
    if (!o) return DT2_ERROR(DT2_ERR_ARG, "tensor options: NULL");
    if (o->variant != DT2_VARIANT_FULL && o->variant != DT2_VARIANT_MEAN && o->variant != DT2_VARIANT_ORACLE)
        return DT2_ERROR(DT2_ERR_ARG, "tensor options: unknown variant %d", o->variant);
    if (o->driver < DT2_FIT_HOUSEHOLDER || o->driver > DT2_FIT_DGELSS)
        return DT2_ERROR(DT2_ERR_ARG, "tensor options: unknown fit driver %d", o->driver);
    if (!(o->rcond_min >= 0 && o->rcond_min < 1))
        return DT2_ERROR(DT2_ERR_ARG, "tensor options: rcond_min %g outside [0, 1)", o->rcond_min);
    if (o->max_rings < 1) return DT2_ERROR(DT2_ERR_ARG, "tensor options: max_rings %d < 1", o->max_rings);
    if (!dt2_grow_name(o->growth))
        return DT2_ERROR(DT2_ERR_ARG, "tensor options: unknown growth rule %d", o->growth);
    return DT2_OK;
}

dt2_tensor dt2_tensor_mean_view(const dt2_tensor *T)
{
    dt2_tensor v = *T;
    if (v.variant == DT2_VARIANT_FULL) {
        v.variant = DT2_VARIANT_MEAN;
        v.eprof = v.fprof = NULL;
    }
    return v;
}

void dt2_tensor_free(dt2_tensor **T)
{
    if (!T || !*T) return;
    free((*T)->efit); free((*T)->ffit); free((*T)->eprof); free((*T)->fprof);
    free((*T)->curl); free((*T)->blk); free((*T)->alpha);
    free(*T); *T = NULL;
}

/* The local residuals A[k] (F's local orientation) of p's ring-1 faces k < nr (nr <= DT2_PATCH_MAXF):
 * the products dt2_ti_local forms, once per face instead of once per (edge, side) using it. */
DT2_INLINE void dt2_tensor_face_res(const dt2_mesh *m, const dt2_patch *p, const double *res, int nr, double (*A)[3])
{
    int k;
    for (k = 0; k < nr; k++) {
        const int F = p->f[k], *le = p->fle + 3 * k;
        const signed char *sg = m->fsgn + 3 * F;
        A[k][0] = sg[0] * res[le[0]]; A[k][1] = sg[1] * res[le[1]]; A[k][2] = sg[2] * res[le[2]];
    }
}

/* dt2_ti_trace(m, X, cX, il, A) = sum_d A[d] N[2d + j] (j = 0, 1) without the array N, as two terms:
 * the third has N = 0 (A[p] N[2p] for j = 0, A[q] N[2q + 1] for j = 1), and for finite A the sum
 * 0.0 + x + y + (+-0), in any order, is the IEEE (0.0 + x) + y (a signed zero changes no nonzero sum,
 * a sum started at +0.0 is never -0.0, x + y = y + x).  The caller adds u to a sum started at +0.0,
 * which makes x + y's -0.0 (x = y = -0.0) the +0.0 of (0.0 + x) + y: the same bits from x + y. */
static inline void dt2_tensor_trace(const dt2_mesh *m, int X, int cX, double il, const double A[3], double *u0, double *u1)
{
    static const int nx[3] = {1, 2, 0}, pv[3] = {2, 0, 1};   /* (c + 1) % 3, (c + 2) % 3 */
    int p = nx[cX], q = pv[cX];
    double cp = m->cot[3 * X + p], cq = m->cot[3 * X + q], s = (cp + cq) * il;
    *u0 = A[cX] * (-cp * il) + A[q] * (-s);         /* N[2c] = -cp il, N[2q] = -s */
    *u1 = A[cX] * (cq * il) + A[p] * s;             /* N[2c+1] = cq il, N[2p+1] = s */
}

/* Normal-jump profiles of the patch residual on the three edges of face F
 * (patch face index kF), at F's corners (c+1, c+2): t[2c], t[2c+1], from the ring-1 faces' local
 * residuals A (dt2_tensor_face_res).  Every face across an edge of F must be a ring-1 face of p
 * (true for the butterfly of an edge of F and for the face patch of F).  Boundary edges: t = 0. */
DT2_INLINE void dt2_tensor_profiles(const dt2_mesh *m, const dt2_patch *p, const double *res, const double (*A)[3], int kF,
                                double t[6])
{
    int F = p->f[kF], c, d;
    for (c = 0; c < 3; c++) {
        int E = m->fe[3 * F + c], s, kX;
        double t0 = 0.0, t1 = 0.0, il, u0, u1, AX[3];   /* summed in registers: t could alias res or m */
        if (m->ef[2 * E] < 0 || m->ef[2 * E + 1] < 0) { t[2 * c] = t[2 * c + 1] = 0.0; continue; }   /* Neumann */
        il = 1.0 / m->len[E];                       /* dt2_ti_normal_traces's, for both sides */
        for (s = 0; s < 2; s++) {
            int X = m->ef[2 * E + s], cX = m->ec[2 * E + s];
            const double *AXp;
            if (X == F) kX = kF;
            else for (kX = 0; kX < p->nring1 && p->f[kX] != X; kX++) ;
            if (kX < p->nring1) AXp = A[kX];
            else {                                  /* not a ring-1 face: never, as said; as before */
                for (d = 0; d < 3; d++) AX[d] = m->fsgn[3 * X + d] * res[p->fle[3 * kX + d]];
                AXp = AX;
            }
            dt2_tensor_trace(m, X, cX, il, AXp, &u0, &u1);
            if (X == F) { t0 += u0; t1 += u1; }
            else { t0 += u1; t1 += u0; }            /* X runs E the other way */
        }
        t[2 * c] = t0; t[2 * c + 1] = t1;
    }
}

/* The profiles prof (12: side s = 0, 1 at 6 s) on the edges of e's two faces from its patch p and
 * residual res (full). */
static void dt2_tensor_edge_prof(const dt2_mesh *m, int e, const dt2_patch *p, const double *res, double *prof)
{
    double A[DT2_PATCH_MAXF][3];
    int s;
    dt2_tensor_face_res(m, p, res, p->nring1, A);
    for (s = 0; s < 2; s++) {
        int F = m->ef[2 * e + s], kF;
        double *t = prof + 6 * s;
        if (F < 0) { memset(t, 0, 6 * sizeof(double)); continue; }
        for (kF = 0; kF < p->nring1 && p->f[kF] != F; kF++) ;
        dt2_tensor_profiles(m, p, res, (const double (*)[3])A, kF, t);
    }
}

/* Face f's (d1 alpha)_f into *curl and (prof not NULL: full) the profiles on f's edges from its
 * patch p and residual res into prof (6). */
static void dt2_tensor_face_rest(const dt2_mesh *m, const double *alpha, int f, const dt2_patch *p, const double *res,
                                 int st, double *curl, double *prof)
{
    double A[3];
    dt2_ti_local(m, alpha, f, A);
    *curl = A[0] + A[1] + A[2];
    if (st >= 0 && prof) {
        double AR[DT2_PATCH_MAXF][3];
        dt2_tensor_face_res(m, p, res, p->nring1, AR);
        dt2_tensor_profiles(m, p, res, (const double (*)[3])AR, 0, prof);
    }
}

/* Where a group's fits, profiles and curls go: T's arrays (kept), or the thread's group buffers. */
typedef struct {
    dt2_fit *fit;
    double *prof, *curl;   /* prof NULL for the mean variant; curl faces only */
} dt2_tensor_out;

/* A block of the first pass: DT2_TENSOR_BLOCK groups (fit.h); each of its four steps (unfold, fit,
 * the rest, the sink) runs on the block's groups before the next step does.  The builders, the
 * kernel and the profiles exceed the instruction cache together: the kernel right after each
 * group's unfolding took ~1.2x its time with the steps blocked (docs/performance.md, tenth pass).
 * The fit step fills the kernel's lanes across the block's groups (eleventh pass). */
#define DT2_TENSOR_BP (DT2_TENSOR_BLOCK * DT2_FIT_LANES)   /* patches per block */
_Static_assert(DT2_TENSOR_BP <= 64, "a block's patches are one 64-bit mask (dt2_fit_lanes_fit)");

/* A thread's work space for one block (~720 kB, one per thread and pass): the patches, residuals
 * and lane fits, and the outputs when T's arrays are not kept. */
typedef struct {
    dt2_patch p[DT2_TENSOR_BP];
    double res[DT2_TENSOR_BP * DT2_PATCH_MAXE];
    dt2_fit lane[DT2_TENSOR_BP];                  /* the lanes' fits */
    dt2_fit fit[DT2_TENSOR_BP];                   /* outputs (T not kept) */
    double prof[12 * DT2_TENSOR_BP], curl[DT2_TENSOR_BP];
    int ok[DT2_TENSOR_BLOCK];
} dt2_tensor_ws;

/* Edge (is_face 0) or face (1) patches id0 .. id0+cnt-1 (cnt <= DT2_FIT_LANES) after their lane
 * fits (mask done, fits lane, patches p, residuals res): the fits into O (entry l: fit[l], prof +
 * 12 l or 6 l, curl[l]) -- the other patches through the rule one by one -- and the rest of the
 * first pass.  Adds to *ngrown, *nill; failures go to pe (item: the edge, or ne + the face).
 * Returns the patches that did not fail. */
static int dt2_tensor_rest(const dt2_mesh *m, const double *alpha, int is_face, int id0, int cnt,
                           const dt2_tensor_opts *o, dt2_tensor_out O, dt2_patch *p, double *res,
                           const dt2_fit *lane, int done, dt2_par_err *pe, int *ngrown, int *nill)
{
    int l, ok = 0;
    for (l = 0; l < cnt; l++) {
        int id = id0 + l, st = DT2_OK;
        dt2_fit *out = O.fit + l;
        const dt2_patch *q = p + l;
        double *r = res + (size_t)l * DT2_PATCH_MAXE;
        dt2_par_begin();
        if (done >> l & 1) *out = lane[l];
        else   /* the rule from ring 1 (its patch and residual replace the lane's) */
            st = is_face ? dt2_fit_face(m, id, alpha, o, p + l, out, r) : dt2_fit_edge(m, id, alpha, o, p + l, out, r);
        if (is_face) dt2_tensor_face_rest(m, alpha, id, q, r, st, O.curl + l, O.prof ? O.prof + 6 * l : NULL);
        else if (st >= 0 && O.prof) dt2_tensor_edge_prof(m, id, q, r, O.prof + 12 * l);
        dt2_par_end(pe, is_face ? (long)m->ne + id : id, st);
        if (st < 0) continue;
        ok |= 1 << l;
        *ngrown += out->grown; *nill += st > 0;
    }
    return ok;
}

static int dt2_tensor_alloc(const dt2_mesh *m, const double *alpha, int full, int keep, dt2_tensor **out)
{
    dt2_tensor *T = calloc(1, sizeof *T);
    if (!T) return DT2_ERROR(DT2_ERR_NOMEM, "tensor_new: out of memory");
    T->ne = m->ne; T->nf = m->nf;
    T->variant = full ? DT2_VARIANT_FULL : DT2_VARIANT_MEAN;
    *out = T;
    if (!keep) return DT2_OK;
    /* every fit is written by the first pass (or the tensor freed): no zeroing, and the pages are first
     * touched by the parallel loop's threads, not by a serial memset */
    T->efit = dt2_malloc((size_t)m->ne, sizeof(dt2_fit));
    T->ffit = dt2_malloc((size_t)m->nf, sizeof(dt2_fit));
    T->curl = dt2_malloc((size_t)m->nf, sizeof(double));
    T->alpha = dt2_malloc((size_t)m->ne, sizeof(double));
    if (full) {
        T->eprof = dt2_malloc((size_t)12 * m->ne, sizeof(double));
        T->fprof = dt2_malloc((size_t)6 * m->nf, sizeof(double));
    }
    if (!T->efit || !T->ffit || !T->curl || !T->alpha || (full && (!T->eprof || !T->fprof)))
        return DT2_ERROR(DT2_ERR_NOMEM, "tensor_new: out of memory");
    {   /* in the threads: the first touch of its fresh pages shared, not one thread's */
        int e;
        DT2_OMP("omp parallel for schedule(static)")
        for (e = 0; e < m->ne; e++) T->alpha[e] = alpha[e];
    }
    return DT2_OK;
}

/* The outputs of group id0, group j of its block: T's arrays if kept, else the work space's. */
static dt2_tensor_out dt2_tensor_slot(const dt2_tensor *T, int is_face, int id0, int keep, dt2_tensor_ws *w, int j)
{
    dt2_tensor_out O;
    int full = T->variant == DT2_VARIANT_FULL, k = j * DT2_FIT_LANES;
    if (!keep) {
        O.fit = w->fit + k; O.prof = full ? w->prof + 12 * k : NULL; O.curl = w->curl + k;
    } else if (is_face) {
        O.fit = T->ffit + id0; O.prof = full ? T->fprof + 6 * (size_t)id0 : NULL; O.curl = T->curl + id0;
    } else {
        O.fit = T->efit + id0; O.prof = full ? T->eprof + 12 * (size_t)id0 : NULL; O.curl = NULL;
    }
    return O;
}

/* Block b of the edges (is_face 0) or faces (1): its groups unfolded, fitted, finished, then handed
 * to the sink (sk not NULL), each step over all of them. */
static void dt2_tensor_block(const dt2_mesh *m, const double *alpha, int is_face, int b, const dt2_tensor_opts *o,
                             const dt2_tensor *T, int keep, const dt2_tensor_sink *sk, dt2_tensor_ws *w,
                             dt2_par_err *pe, int *ngrown, int *nill)
{
    int total = is_face ? m->nf : m->ne, id0 = b * DT2_TENSOR_BP, ng, j;
    uint64_t left, common, done;
    ng = (total - id0 < DT2_TENSOR_BP ? total - id0 + DT2_FIT_LANES - 1 : DT2_TENSOR_BP) / DT2_FIT_LANES;
#define DT2_CNT(j) (total - id0 - (j) * DT2_FIT_LANES < DT2_FIT_LANES ? total - id0 - (j) * DT2_FIT_LANES : DT2_FIT_LANES)
    dt2_fit_lanes_unfold_block(m, id0, total - id0 < DT2_TENSOR_BP ? total - id0 : DT2_TENSOR_BP, is_face, o, w->p,
                               &left, &common);
    done = dt2_fit_lanes_fit(w->p, left, common, alpha, o, w->lane, w->res, NULL);
    for (j = 0; j < ng; j++) {
        int i = id0 + j * DT2_FIT_LANES;
        w->ok[j] = dt2_tensor_rest(m, alpha, is_face, i, DT2_CNT(j), o, dt2_tensor_slot(T, is_face, i, keep, w, j),
                                   w->p + j * DT2_FIT_LANES, w->res + (size_t)j * DT2_FIT_LANES * DT2_PATCH_MAXE,
                                   w->lane + j * DT2_FIT_LANES, (int)(done >> (j * DT2_FIT_LANES) & ((1 << DT2_FIT_LANES) - 1)), pe,
                                   ngrown, nill);
    }
    for (j = 0; sk && j < ng; j++) {
        int i = id0 + j * DT2_FIT_LANES;
        dt2_tensor_out O = dt2_tensor_slot(T, is_face, i, keep, w, j);
        sk->fn(sk->ctx, is_face, i, DT2_CNT(j), w->ok[j], O.fit, O.prof, O.curl);
    }
#undef DT2_CNT
}

int dt2_tensor_pass_check(const dt2_tensor_opts *o, const char *who)
{
    int status = dt2_tensor_opts_check(o);
    if (status >= 0 && o->variant == DT2_VARIANT_ORACLE)
        return DT2_ERROR(DT2_ERR_ARG, "%s: the oracle variant is built by dt2_tensor_oracle", who);
    return status;
}

int dt2_tensor_run(const dt2_mesh *m, const double *alpha, const dt2_tensor_opts *o, int keep,
                   const dt2_tensor_sink *sk, dt2_tensor **out)
{
    dt2_tensor_opts def = DT2_TENSOR_OPTS_INIT;
    dt2_tensor *T = NULL;
    dt2_par_err pe;
    double t0 = dt2_now();
    int status, ngrown = 0, nill = 0;
    /* check inputs */
    if (!out) return DT2_ERROR(DT2_ERR_ARG, "tensor_new: NULL output");
    *out = NULL;
    if (!m || !alpha) return DT2_ERROR(DT2_ERR_ARG, "tensor_new: NULL argument");
    if (!o) o = &def;
    if ((status = dt2_tensor_pass_check(o, "tensor_new")) < 0) return status;
    status = dt2_tensor_alloc(m, alpha, o->variant == DT2_VARIANT_FULL, keep, &T);
    if (status < 0) goto done;
    dt2_par_init(&pe);
    DT2_OMP("omp parallel reduction(+:ngrown, nill)")
    {
        const double *a = keep ? T->alpha : alpha;
        dt2_tensor_ws *w = dt2_malloc(1, sizeof *w);   /* the thread's: first touched by it */
        int k;
        for (k = 0; k < 2; k++) {
            int total = k ? m->nf : m->ne, nb = (total + DT2_TENSOR_BP - 1) / DT2_TENSOR_BP, q;
            DT2_OMP("omp for schedule(dynamic, 8)")
            for (q = 0; q < nb; q++) {
                if (w) dt2_tensor_block(m, a, k, q, o, T, keep, sk, w, &pe, &ngrown, &nill);
                else {
                    dt2_par_begin();
                    dt2_par_end(&pe, (k ? (long)m->ne : 0) + (long)q * DT2_TENSOR_BP,
                                DT2_ERROR(DT2_ERR_NOMEM, "tensor_new: out of memory"));
                }
            }
        }
        free(w);
    }
    T->ngrown = ngrown; T->nill = nill;
    T->seconds = dt2_now() - t0;
    status = dt2_par_raise(&pe);
    if (status == DT2_OK && nill > 0) status = DT2_WARN_ILL_PATCH;
done:
    if (status < 0) dt2_tensor_free(&T);
    *out = T;
    return status;
}

int dt2_tensor_new(const dt2_mesh *m, const double *alpha, const dt2_tensor_opts *o, dt2_tensor **out)
{
    return dt2_tensor_run(m, alpha, o, 1, NULL, out);
}
