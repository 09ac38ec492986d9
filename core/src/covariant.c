/* covariant.c: the second pass, M^Id omega = (M^K(alpha) - 1/2 M^(d1 alpha)) beta (Eq. 21), assembled from a
 * dt2_tensor on the pattern of M^Id; Lie bracket (Sec. 6.2). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "whitney.h"
#include "cov.h"

int dt2_variant_from_name(const char *name)
{
    if (!name) return -1;
    if (!strcmp(name, "full")) return DT2_VARIANT_FULL;
    if (!strcmp(name, "mean")) return DT2_VARIANT_MEAN;
    if (!strcmp(name, "oracle")) return DT2_VARIANT_ORACLE;
    return -1;
}

const char *dt2_variant_name(int variant)
{
    switch (variant) {
    case DT2_VARIANT_FULL: return "full";
    case DT2_VARIANT_MEAN: return "mean";
    case DT2_VARIANT_ORACLE: return "oracle";
    default: return "unknown";
    }
}

void dt2_cov_prep_free(dt2_cov_prep **pp)
{
    int k, s;
    if (!pp || !*pp) return;
    for (k = 0; k < 2; k++) {
        for (s = 0; (*pp)->seg[k] && s < (*pp)->nseg[k]; s++) {
            dt2_prep_seg *g = (*pp)->seg[k] + s;
            free(g->off); free(g->idx); free(g->g[0]); free(g->g[1]);
        }
        free((*pp)->seg[k]);
    }
    for (k = 0; k < 2 * DT2_PREP_BIND_MAX; k++) free((*pp)->y[k]);   /* bound right-hand sides */
    free(*pp); *pp = NULL;
}

void dt2_cov_unprepare(dt2_cov *c)
{
    if (c) dt2_cov_prep_free(&c->prep);
}

void dt2_cov_free(dt2_cov **c)
{
    if (!c || !*c) return;
    dt2_csr_free(&(*c)->M);
    dt2_chol_free(&(*c)->L);
    dt2_cov_prep_free(&(*c)->prep);
    free((*c)->fpos); free((*c)->dpos);
    free(*c); *c = NULL;
}

static int dt2_csr_find(const dt2_csr *A, int i, int j)
{
    int k;
    for (k = A->p[i]; k < A->p[i + 1]; k++) if (A->j[k] == j) return k;
    return -1;
}

int dt2_cov_new(const dt2_mesh *m, dt2_cov **out)
{
    return dt2_cov_new_solver(m, DT2_SOLVER_DIRECT, 0, out);
}

/* M^Id omega = y by the solver chosen at dt2_cov_new_solver (timed as t_solve). */
int dt2_cov_solve(dt2_cov *c, const double *y, double *omega)
{
    double t0 = dt2_now();
    int st = c->L ? dt2_chol_solve(c->L, 1, y, omega)
                  : dt2_pcg(c->M, y, DT2_PCG_RTOL, DT2_PCG_MAXIT, omega, NULL);
    c->tm.t_solve += dt2_now() - t0;
    return st;
}

int dt2_cov_solve_block(dt2_cov *c, int k, const double *const *y, double *const *omega)
{
    double t0 = dt2_now();
    int st = DT2_OK;
    if (!c || k < 0 || (k > 0 && (!y || !omega))) return DT2_ERROR(DT2_ERR_ARG, "cov_solve_block: bad arguments");
    for (int j = 0; j < k && st >= 0 && c->L; j++) st = dt2_chol_solve(c->L, 1, y[j], omega[j]);
    for (int j = 0; j < k && st >= 0 && !c->L; j += DT2_PCG_BLOCK_MAX)
        st = dt2_pcg_block(c->M, k - j < DT2_PCG_BLOCK_MAX ? k - j : DT2_PCG_BLOCK_MAX, y + j, DT2_PCG_RTOL,
                           DT2_PCG_MAXIT, omega + j, NULL);
    c->tm.t_solve += dt2_now() - t0;
    return st;
}

int dt2_cov_new_solver(const dt2_mesh *m, int solver, int nsolves, dt2_cov **out)
{
    dt2_cov *c = NULL;
    int status = DT2_OK, f, k, e;
    double t0;
    if (!out) return DT2_ERROR(DT2_ERR_ARG, "cov_new: NULL output");
    *out = NULL;
    if (!m || m->ne < 1) return DT2_ERROR(DT2_ERR_ARG, "cov_new: empty or NULL mesh");
    if (solver == DT2_SOLVER_AUTO) solver = dt2_solver_choose(m->ne, nsolves);
    if (solver != DT2_SOLVER_DIRECT && solver != DT2_SOLVER_PCG)
        return DT2_ERROR(DT2_ERR_ARG, "cov_new: unknown solver %d", solver);
    c = calloc(1, sizeof *c);
    if (!c) return DT2_ERROR(DT2_ERR_NOMEM, "cov_new: out of memory");
    c->m = m;
    c->M = dt2_mass1(m);
    c->fpos = malloc((size_t)9 * (m->nf > 0 ? m->nf : 1) * sizeof(int));
    c->dpos = malloc((size_t)m->ne * sizeof(int));
    if (!c->M || !c->fpos || !c->dpos) { status = DT2_ERROR(DT2_ERR_NOMEM, "cov_new: out of memory"); goto done; }
    for (f = 0; f < m->nf; f++)
        for (k = 0; k < 9; k++) {
            int q = dt2_csr_find(c->M, m->fe[3 * f + k / 3], m->fe[3 * f + k % 3]);
            if (q < 0) { status = DT2_ERROR(DT2_ERR_NUMERIC, "cov_new: M^Id lacks entry of face %d", f); goto done; }
            c->fpos[9 * f + k] = q;
        }
    for (e = 0; e < m->ne; e++) {
        c->dpos[e] = dt2_csr_find(c->M, e, e);
        if (c->dpos[e] < 0) { status = DT2_ERROR(DT2_ERR_NUMERIC, "cov_new: M^Id lacks diagonal %d", e); goto done; }
    }
    if (solver == DT2_SOLVER_DIRECT) {
        t0 = dt2_now();
        status = dt2_chol_factor(c->M, &c->L);
        c->tm.t_factor += dt2_now() - t0;
    }
done:
    if (status < 0) dt2_cov_free(&c);
    *out = c;
    return status;
}

int dt2_cov_factorize(dt2_cov *c)
{
    double t0;
    int status;
    if (!c) return DT2_ERROR(DT2_ERR_ARG, "cov_factorize: NULL context");
    if (c->L) return DT2_OK;
    t0 = dt2_now();
    status = dt2_chol_factor(c->M, &c->L);
    c->tm.t_factor += dt2_now() - t0;
    return status;
}

const dt2_csr *dt2_cov_mass(const dt2_cov *c) { return c ? c->M : NULL; }
const dt2_timings *dt2_cov_timings(const dt2_cov *c) { return c ? &c->tm : NULL; }

/* sum_c 1/2 int t_c (W_d . n)^2 over the edges of face F (diagonal of the Dirac block). */
static double dt2_cov_dirac_diag(const dt2_mesh *m, int F, int d, const double t[6])
{
    double s = 0.0, N[6];
    int c;
    for (c = 0; c < 3; c++) {
        if (t[2 * c] == 0.0 && t[2 * c + 1] == 0.0) continue;
        dt2_ti_normal_traces(m, F, c, N);
        s += 0.5 * dt2_ti_cubic(m->len[m->fe[3 * F + c]], t[2 * c], t[2 * c + 1],
                                N[2 * d], N[2 * d + 1], N[2 * d], N[2 * d + 1]);
    }
    return s;
}

/* dst[0..n-1] = src[0..n-1] in blocks over the threads: their first touch of dst's fresh pages (and
 * the kernel's zeroing of them) is shared, not one thread's. */
static void dt2_cov_copy_int(int *dst, const int *src, size_t n)
{
    const size_t B = (size_t)1 << 16;
    long k, nb = (long)((n + B - 1) / B);
    DT2_OMP("omp parallel for schedule(static)")
    for (k = 0; k < nb; k++) {
        size_t o = (size_t)k * B;
        memcpy(dst + o, src + o, (n - o < B ? n - o : B) * sizeof(int));
    }
}

/* R on the pattern of M^Id, its values zero (zero 1) or left for the caller to write every one. */
static int dt2_cov_pattern_x(const dt2_cov *c, int zero, dt2_csr **out)
{
    int ne = c->m->ne, nnz = c->M->p[ne];
    dt2_csr *R = calloc(1, sizeof *R);
    *out = R;
    if (!R) return DT2_ERROR(DT2_ERR_NOMEM, "cov_operator: out of memory");
    R->nrow = R->ncol = ne;
    R->p = dt2_malloc((size_t)ne + 1, sizeof(int));
    R->j = dt2_malloc((size_t)nnz, sizeof(int));
    R->x = zero ? dt2_calloc((size_t)nnz, sizeof(double)) : dt2_malloc((size_t)nnz, sizeof(double));
    if (!R->p || !R->j || !R->x) return DT2_ERROR(DT2_ERR_NOMEM, "cov_operator: out of memory");
    dt2_cov_copy_int(R->p, c->M->p, (size_t)ne + 1);
    dt2_cov_copy_int(R->j, c->M->j, (size_t)nnz);
    return DT2_OK;
}

/* An empty R on the pattern of M^Id. */
int dt2_cov_pattern(const dt2_cov *c, dt2_csr **out)
{
    return dt2_cov_pattern_x(c, 1, out);
}

/* Oracle: scatter the per-face blocks (local fields) into R. */
static void dt2_cov_oracle(const dt2_cov *c, const dt2_tensor *T, dt2_csr *R)
{
    const dt2_mesh *m = c->m;
    int f, k;
    for (f = 0; f < m->nf; f++)
        for (k = 0; k < 9; k++)
            R->x[c->fpos[9 * f + k]] += T->blk[9 * f + k] * m->fsgn[3 * f + k / 3] * m->fsgn[3 * f + k % 3];
}

/* Diagonal entry of edge e from its patch's fit: the mean tensor against M^Id, M^B, M^C, plus (prof
 * not NULL: full) the Dirac residuals of its profiles prof (12) on its two faces. */
static double dt2_cov_diag(const dt2_mesh *m, int e, const dt2_fit *fit, const double *prof)
{
    const double *v = fit->v;
    double mb, mc, x;
    int s;
    dt2_pair_bc_diag(m, e, &mb, &mc);
    x = v[2] * dt2_pair_id_diag(m, e) + v[3] * mb + v[4] * mc;
    if (prof)
        for (s = 0; s < 2; s++) {
            int F = m->ef[2 * e + s];
            if (F >= 0) x += dt2_cov_dirac_diag(m, F, m->ec[2 * e + s], prof + 6 * s);
        }
    return x;
}

/* Off-diagonal entries of face f from its patch's fit, profiles prof (6; NULL: mean) and curl =
 * (d1 alpha)_f: the mean tensor and residuals, and M^mu of d1 alpha, mu = (d1 alpha)_f / 6a the
 * M^mu(W_c, W_c+1) entry. */
static void dt2_cov_face(const dt2_cov *c, int f, const dt2_fit *fit, const double *prof, double curl, dt2_csr *R)
{
    const dt2_mesh *m = c->m;
    const double *v = fit->v;
    double K[9], mu = curl / (6.0 * m->area[f]);
    int k;
    if (prof) dt2_pair_dirac_face(m, f, prof, K);
    else memset(K, 0, sizeof K);
    for (k = 0; k < 3; k++) {
        int k1 = (k + 1) % 3;
        double c2, s2, mb, mc, x, sg = m->fsgn[3 * f + k] * m->fsgn[3 * f + k1];
        dt2_face_eta2(m, f, k, &c2, &s2);
        dt2_pair_bc_off(m, f, k, c2, s2, &mb, &mc);
        x = v[2] * dt2_pair_id_off(m, f, k) + v[3] * mb + v[4] * mc + K[3 * k + k1];
        R->x[c->fpos[9 * f + 3 * k + k1]] = sg * (x - 0.5 * mu);
        R->x[c->fpos[9 * f + 3 * k1 + k]] = sg * (x + 0.5 * mu);
    }
}

#ifdef DT2_X86_AVX512
#include <immintrin.h>
typedef double dt2_cv8 __attribute__((vector_size(64)));

DT2_INLINE DT2_TGT_AVX512 dt2_cv8 dt2_cov_g8(const double *base, int stride, int off)   /* base[stride l + off] */
{
    __m256i i = _mm256_add_epi32(_mm256_mullo_epi32(_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), _mm256_set1_epi32(stride)),
                                 _mm256_set1_epi32(off));
    return (dt2_cv8)_mm512_i32gather_pd(i, base, 8);
}
DT2_INLINE DT2_TGT_AVX512 dt2_cv8 dt2_cov_sel8(__mmask8 k, dt2_cv8 a, dt2_cv8 b) { return (dt2_cv8)_mm512_mask_blend_pd(k, (__m512d)a, (__m512d)b); }

/* dt2_cov_face of faces f0 .. f0 + 7 (their fits ffit[0..7], profiles fprof + 6 l or NULL, curls
 * curl[0..7]), the same operations lane by lane (every branch of it is the same for all lanes but
 * the Dirac sum's skip of a zero profile, a blend here); only K's entries (0,1), (1,2), (2,0) enter
 * R, so only they are summed. */
DT2_TGT_AVX512 static void dt2_cov_face8(const dt2_cov *c, int f0, const dt2_fit *ffit, const double *fprof,
                                         const double *curl, dt2_csr *R)
{
    static const int nx[3] = {1, 2, 0}, pv[3] = {2, 0, 1};
    const dt2_mesh *m = c->m;
    const double *fit = (const double *)(const void *)ffit;
    dt2_cv8 ct[3], L[3], K[3] = {{0.0}}, zero = {0.0}, v2, v3, v4, mu, out[6];
    int k, l, j;
    for (k = 0; k < 3; k++) {
        __m256i fe = _mm256_i32gather_epi32(m->fe + 3 * (size_t)f0 + k, _mm256_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21), 4);
        ct[k] = dt2_cov_g8(m->cot + 3 * (size_t)f0, 3, k);
        L[k] = (dt2_cv8)_mm512_i32gather_pd(fe, m->len, 8);
    }
    v2 = dt2_cov_g8(fit, (int)(sizeof(dt2_fit) / sizeof(double)), 2);
    v3 = dt2_cov_g8(fit, (int)(sizeof(dt2_fit) / sizeof(double)), 3);
    v4 = dt2_cov_g8(fit, (int)(sizeof(dt2_fit) / sizeof(double)), 4);
    mu = (dt2_cv8)_mm512_loadu_pd(curl) / (6.0 * (dt2_cv8)_mm512_loadu_pd(m->area + f0));
    if (fprof)                                      /* dt2_pair_dirac_face */
        for (j = 0; j < 3; j++) {
            int p = nx[j], q = pv[j];
            dt2_cv8 t0 = dt2_cov_g8(fprof, 6, 2 * j), t1 = dt2_cov_g8(fprof, 6, 2 * j + 1);
            dt2_cv8 l1 = L[j], il = 1.0 / l1, cp = ct[p], cq = ct[q], sN = (cp + cq) * il, N[6];
            __mmask8 on = ~(_mm512_cmp_pd_mask((__m512d)t0, (__m512d)zero, _CMP_EQ_OQ)
                            & _mm512_cmp_pd_mask((__m512d)t1, (__m512d)zero, _CMP_EQ_OQ));
            int d;
            N[2 * j] = -cp * il; N[2 * j + 1] = cq * il;
            N[2 * p] = zero;     N[2 * p + 1] = sN;
            N[2 * q] = -sN;      N[2 * q + 1] = zero;
            for (d = 0; d < 3; d++) {               /* (d, dd) = (0, 1), (1, 2), (0, 2): K[1], K[5], K[6] */
                int a = d == 2 ? 0 : d, b = d == 2 ? 2 : d + 1;
                dt2_cv8 x0 = N[2 * a], x1 = N[2 * a + 1], y0 = N[2 * b], y1 = N[2 * b + 1];
                dt2_cv8 v = 0.5 * (l1 * (t0 * (x0 * y0 * 3.0 + x0 * y1 + x1 * y0 + x1 * y1)
                                         + t1 * (x0 * y0 + x0 * y1 + x1 * y0 + x1 * y1 * 3.0)) / 12.0);
                K[d] = dt2_cov_sel8(on, K[d], K[d] + v);
            }
        }
    for (k = 0; k < 3; k++) {
        int k1 = nx[k], g = pv[k];
        dt2_cv8 c2, s2, ck = ct[k], ci = ct[k1], sb = ck + ci, X, Y, mb, mc, x, id;
        if (g == 2) { c2 = zero + 1.0; s2 = zero; }  /* dt2_face_eta2 */
        else {
            dt2_cv8 t = ct[g == 0 ? 1 : 0], w = 1.0 / (t * t + 1.0);
            c2 = (t * t - 1.0) * w;
            s2 = (g == 0 ? -2.0 : 2.0) * t * w;
        }
        X = (1.0 + ck * ci + sb * sb) / (12.0 * sb); Y = (ci - ck) / (12.0 * sb);   /* dt2_pair_bc_off */
        mb = s2 * X + c2 * Y;
        mc = c2 * X - s2 * Y;
        id = (ct[pv[k]] - ct[nx[k]] - ct[k]) / 12.0;  /* dt2_pair_id_off */
        x = v2 * id + v3 * mb + v4 * mc + K[k];    /* K[k]: the pair (k, k1) */
        out[2 * k] = x - 0.5 * mu;
        out[2 * k + 1] = x + 0.5 * mu;
    }
    for (l = 0; l < 8; l++) {
        int f = f0 + l;
        for (k = 0; k < 3; k++) {
            int k1 = nx[k];
            double sg = m->fsgn[3 * f + k] * m->fsgn[3 * f + k1];
            R->x[c->fpos[9 * f + 3 * k + k1]] = sg * out[2 * k][l];
            R->x[c->fpos[9 * f + 3 * k1 + k]] = sg * out[2 * k + 1][l];
        }
    }
}

#else
static void dt2_cov_face8(const dt2_cov *c, int f0, const dt2_fit *ffit, const double *fprof, const double *curl,
                          dt2_csr *R)
{
    (void)c; (void)f0; (void)ffit; (void)fprof; (void)curl; (void)R;
}
#endif

/* The entries of faces f0 .. f0+cnt-1 (cnt <= 8) of the mask ok: all eight at once where they can be. */
static void dt2_cov_faces(const dt2_cov *c, int f0, int cnt, int ok, const dt2_fit *ffit, const double *fprof,
                          const double *curl, dt2_csr *R)
{
    int h;
    if (cnt == 8 && (ok & 0xff) == 0xff && dt2_cpu_avx512()) { dt2_cov_face8(c, f0, ffit, fprof, curl, R); return; }
    for (h = 0; h < cnt; h++)
        if (ok >> h & 1) dt2_cov_face(c, f0 + h, ffit + h, fprof ? fprof + 6 * h : NULL, curl[h], R);
}

/* The one-pass operator's sink: each group's entries of R as the first pass makes them. */
typedef struct { const dt2_cov *c; dt2_csr *R; } dt2_cov_sink_ctx;
static void dt2_cov_sink(void *ctx, int is_face, int id0, int cnt, int ok, const dt2_fit *fit, const double *prof,
                         const double *curl)
{
    const dt2_cov_sink_ctx *k = ctx;
    int l;
    if (is_face) { dt2_cov_faces(k->c, id0, cnt, ok, fit, prof, curl, k->R); return; }
    for (l = 0; l < cnt; l++)
        if (ok >> l & 1) k->R->x[k->c->dpos[id0 + l]] = dt2_cov_diag(k->c->m, id0 + l, fit + l, prof ? prof + 12 * l : NULL);
}

int dt2_cov_operator_alpha(dt2_cov *c, const double *alpha, const dt2_tensor_opts *o, dt2_csr **Rout)
{
    dt2_tensor_opts def = DT2_TENSOR_OPTS_INIT;
    dt2_tensor *T = NULL;
    dt2_csr *R = NULL;
    dt2_cov_sink_ctx ctx;
    dt2_tensor_sink sk;
    int status;
    /* check inputs */
    if (!Rout) return DT2_ERROR(DT2_ERR_ARG, "cov_operator_alpha: NULL output");
    *Rout = NULL;
    if (!c || !alpha) return DT2_ERROR(DT2_ERR_ARG, "cov_operator_alpha: NULL argument");
    if (!o) o = &def;
    if ((status = dt2_tensor_pass_check(o, "cov_operator_alpha")) < 0) return status;   /* before R's pattern */
    /* each entry written once by its patch's group (the diagonal by the edges, the six off-diagonal
     * pairs of a face by the face): no zeroing; a failed pass frees R */
    if ((status = dt2_cov_pattern_x(c, 0, &R)) < 0) goto done;
    ctx.c = c; ctx.R = R;
    sk.fn = dt2_cov_sink; sk.ctx = &ctx;
    status = dt2_tensor_run(c->m, alpha, o, 0, &sk, &T);
    if (T) {
        c->tm.t_patches += T->seconds;
        c->tm.ngrown = T->ngrown;
    }
    dt2_tensor_free(&T);
done:
    if (status < 0) dt2_csr_free(&R);
    *Rout = R;
    return status;
}

static int dt2_cov_check_tensor(const dt2_cov *c, const dt2_tensor *T)
{
    if (T->ne != c->m->ne || T->nf != c->m->nf)
        return DT2_ERROR(DT2_ERR_ARG, "cov_operator: tensor of a %d-edge, %d-face mesh on a %d-edge, %d-face mesh",
                         T->ne, T->nf, c->m->ne, c->m->nf);
    if (T->variant == DT2_VARIANT_ORACLE ? !T->blk : (!T->efit || !T->ffit || !T->curl))
        return DT2_ERROR(DT2_ERR_ARG, "cov_operator: incomplete tensor");
    return DT2_OK;
}

int dt2_cov_operator(dt2_cov *c, const dt2_tensor *T, dt2_csr **Rout)
{
    const dt2_mesh *m;
    dt2_csr *R = NULL;
    double t0;
    int status, e;
    /* check inputs */
    if (!Rout) return DT2_ERROR(DT2_ERR_ARG, "cov_operator: NULL output");
    *Rout = NULL;
    if (!c || !T) return DT2_ERROR(DT2_ERR_ARG, "cov_operator: NULL argument");
    if ((status = dt2_cov_check_tensor(c, T)) < 0) return status;
    m = c->m;
    t0 = dt2_now();
    /* the oracle adds into R; the others write each entry once (M^Id's pattern: the diagonal, and per
     * face its six off-diagonal pairs), so no serial zeroing of R */
    if ((status = dt2_cov_pattern_x(c, T->variant == DT2_VARIANT_ORACLE, &R)) < 0) goto done;
    if (T->variant == DT2_VARIANT_ORACLE) dt2_cov_oracle(c, T, R);
    else {
        DT2_OMP("omp parallel for schedule(static)")
        for (e = 0; e < m->ne; e++) R->x[c->dpos[e]] = dt2_cov_diag(m, e, T->efit + e, T->eprof ? T->eprof + 12 * (size_t)e : NULL);
        int ng = (m->nf + 7) / 8, g;
        DT2_OMP("omp parallel for schedule(static)")
        for (g = 0; g < ng; g++) {
            int f0 = 8 * g, cnt = m->nf - f0 < 8 ? m->nf - f0 : 8;
            dt2_cov_faces(c, f0, cnt, 0xff, T->ffit + f0, T->fprof ? T->fprof + 6 * (size_t)f0 : NULL, T->curl + f0, R);
        }
    }
    c->tm.t_assembly += dt2_now() - t0;
    c->tm.ngrown = T->ngrown;
    status = T->nill > 0 ? DT2_WARN_ILL_PATCH : DT2_OK;
done:
    if (status < 0) dt2_csr_free(&R);
    *Rout = R;
    return status;
}

int dt2_cov_solve_R(dt2_cov *c, dt2_csr **R, const double *beta, double *omega)
{
    double *y = dt2_malloc((size_t)c->m->ne, sizeof(double));
    int st;
    if (!y) st = DT2_ERROR(DT2_ERR_NOMEM, "cov_apply: out of memory");
    else {
        dt2_csr_spmv(*R, beta, y);
        dt2_csr_free(R);                  /* dead: not held through the solve (PCG's peak) */
        st = dt2_cov_solve(c, y, omega);
    }
    free(y); dt2_csr_free(R);
    return st;
}

int dt2_cov_apply(dt2_cov *c, const dt2_tensor *T, const double *beta, double *omega)
{
    dt2_csr *R = NULL;
    int status, st;
    if (!c || !T || !beta || !omega) return DT2_ERROR(DT2_ERR_ARG, "cov_apply: NULL argument");
    status = dt2_cov_operator(c, T, &R);
    if (status < 0) return status;
    st = dt2_cov_solve_R(c, &R, beta, omega);
    return st < 0 ? st : status;
}

int dt2_cov_derivative(dt2_cov *c, const double *alpha, const double *beta,
                       const dt2_tensor_opts *o, const dt2_oracle *orc, double *omega)
{
    dt2_tensor_opts def = DT2_TENSOR_OPTS_INIT;
    dt2_tensor *T = NULL;
    dt2_csr *R = NULL;
    int status, st;
    if (!c || !alpha || !beta || !omega) return DT2_ERROR(DT2_ERR_ARG, "cov_derivative: NULL argument");
    if (!o) o = &def;
    if (o->variant != DT2_VARIANT_ORACLE) {        /* both passes at once: no tensor */
        status = st = dt2_cov_operator_alpha(c, alpha, o, &R);
    } else {
        status = dt2_tensor_oracle(c->m, orc, &T);
        if (status < 0) return status;
        c->tm.t_assembly += T->seconds;             /* quadrature: part of the assembly */
        st = dt2_cov_operator(c, T, &R);            /* dt2_cov_apply, the tensor freed before the solve */
        dt2_tensor_free(&T);
    }
    if (st >= 0) {
        int ss = dt2_cov_solve_R(c, &R, beta, omega);
        st = ss < 0 ? ss : st;
    }
    return st < 0 ? st : (status > 0 ? status : st);
}

int dt2_lie_bracket(dt2_cov *c, const dt2_tensor *Ta, const dt2_tensor *Tb, double *gamma)
{
    dt2_csr *Ra = NULL, *Rb = NULL;
    double *y = NULL, *z = NULL;
    int status = DT2_OK, st, e;
    if (!c || !Ta || !Tb || !gamma) return DT2_ERROR(DT2_ERR_ARG, "lie_bracket: NULL argument");
    if (!Ta->alpha || !Tb->alpha)
        return DT2_ERROR(DT2_ERR_ARG, "lie_bracket: variant must be full or mean");
    st = dt2_cov_operator(c, Ta, &Ra);
    if (st < 0) return st;
    status = st;
    st = dt2_cov_operator(c, Tb, &Rb);
    if (st < 0) { status = st; goto done; }
    if (st > 0) status = st;
    y = dt2_malloc((size_t)c->m->ne, sizeof(double));
    z = dt2_malloc((size_t)c->m->ne, sizeof(double));
    if (!y || !z) { status = DT2_ERROR(DT2_ERR_NOMEM, "lie_bracket: out of memory"); goto done; }
    dt2_csr_spmv(Ra, Tb->alpha, y);               /* R(alpha) beta - R(beta) alpha */
    dt2_csr_spmv(Rb, Ta->alpha, z);
    for (e = 0; e < c->m->ne; e++) y[e] -= z[e];
    st = dt2_cov_solve(c, y, gamma);
    if (st < 0) status = st;
done:
    free(y); free(z); dt2_csr_free(&Ra); dt2_csr_free(&Rb);
    return status;
}
