/* laplace.c: generalized Laplacian weights H^sigma (App. C, errata corrected), Delta^sigma = d0^t H^sigma d0, discrete trace (Sec. 5.3). */
#include <math.h>
#include <stdlib.h>
#include "whitney.h"
#include "field.h"

int dt2_hsigma_id(const dt2_mesh *m, double *H)
{
    if (!m || !H) return DT2_ERROR(DT2_ERR_ARG, "hsigma_id: NULL argument");
    dt2_hodge1_diag(m, H);                     /* Eq. 23 is the cotan weight of dec.c */
    return DT2_OK;
}

int dt2_hsigma_mu(const dt2_mesh *m, const double *mu, double *H)
{
    int e;
    if (!m || !mu || !H) return DT2_ERROR(DT2_ERR_ARG, "hsigma_mu: NULL argument");
    for (e = 0; e < m->ne; e++) {              /* Eq. 24: mu_jil / 2a_jil - mu_ijk / 2a_ijk */
        int fk = m->ef[2 * e], fl = m->ef[2 * e + 1];
        H[e] = (fl >= 0 ? mu[fl] / (2.0 * m->area[fl]) : 0.0) - (fk >= 0 ? mu[fk] / (2.0 * m->area[fk]) : 0.0);
    }
    return DT2_OK;
}

int dt2_hsigma_const(const dt2_mesh *m, const double *ecoef, double *H)
{
    int e, s;
    if (!m || !ecoef || !H) return DT2_ERROR(DT2_ERR_ARG, "hsigma_const: NULL argument");
    for (e = 0; e < m->ne; e++) {
        double hi = 0.0, hb = 0.0, hc = 0.0;
        for (s = 0; s < 2; s++) {
            int f = m->ef[2 * e + s], c = m->ec[2 * e + s];
            double ci, cj;
            if (f < 0) continue;
            ci = m->cot[3 * f + (s == 0 ? (c + 1) % 3 : (c + 2) % 3)];   /* angle at v0 */
            cj = m->cot[3 * f + (s == 0 ? (c + 2) % 3 : (c + 1) % 3)];   /* angle at v1 */
            hi += 0.5 * m->cot[3 * f + c];
            /* errata: App. C prints H^B and H^C with the opposite sign, and
             * theta_jik for theta_jil in their second terms */
            hb += (s == 0 ? cj - ci : ci - cj) / (2.0 * (ci + cj));
            hc += (1.0 + ci * cj) / (2.0 * (ci + cj));
        }
        H[e] = ecoef[3 * e] * hi + ecoef[3 * e + 1] * hb + ecoef[3 * e + 2] * hc;
    }
    return DT2_OK;
}

int dt2_hsigma_K(const dt2_mesh *m, const double *omega, double *H)
{
    double *T;
    int e, s;
    if (!m || !omega || !H) return DT2_ERROR(DT2_ERR_ARG, "hsigma_K: NULL argument");
    T = malloc((size_t)(m->ne > 0 ? m->ne : 1) * sizeof(double));
    if (!T) return DT2_ERROR(DT2_ERR_NOMEM, "hsigma_K: out of memory");
    dt2_dirac_T(m, omega, T, NULL);
    for (e = 0; e < m->ne; e++) {
        double l2 = m->len[e] * m->len[e], h = 0.0;
        for (s = 0; s < 2; s++) {
            int f = m->ef[2 * e + s], c = m->ec[2 * e + s];
            const double *ct;
            if (f < 0) continue;
            ct = m->cot + 3 * f;
            h += -ct[(c + 1) % 3] * ct[(c + 2) % 3] * T[e] / (2.0 * l2)
               + ct[c] * (T[m->fe[3 * f + (c + 1) % 3]] + T[m->fe[3 * f + (c + 2) % 3]]) / (4.0 * m->area[f]);
        }
        H[e] = h;
    }
    free(T);
    return DT2_OK;
}

int dt2_hsigma_Kbar(const dt2_mesh *m, const double *omega, double *H)
{
    int e, st;
    if (!m || !omega || !H) return DT2_ERROR(DT2_ERR_ARG, "hsigma_Kbar: NULL argument");
    st = dt2_dirac_T(m, omega, H, NULL);
    /* erratum: App. C prints +T/l^2; App. B with M^Kbar = -T/l^2 forces -T/l^2 */
    for (e = 0; e < m->ne; e++) H[e] = -H[e] / (m->len[e] * m->len[e]);
    return st;
}

int dt2_aniso_weights(const dt2_mesh *m, const dt2_sym_field *s, double *H)
{
    int e, k, status;
    if ((status = dt2_field_check(m, s, "aniso_weights")) < 0) return status;
    if (!H) return DT2_ERROR(DT2_ERR_ARG, "aniso_weights: NULL output");
    for (e = 0; e < m->ne; e++) {
        H[e] = 0.0;
        for (k = 0; k < 2; k++) {
            int f = m->ef[2 * e + k], c, ci, cj;
            double g[9], S[9];
            if (f < 0) continue;
            c = m->ec[2 * e + k];                   /* corner opposite e; e joins c+1, c+2 */
            ci = (c + 1) % 3; cj = (c + 2) % 3;
            dt2_face_gradients(m, f, g, NULL);
            dt2_field_S3(m, s, f, e, S);
            H[e] -= m->area[f] * dt2_qf3(S, g + 3 * ci, g + 3 * cj);
        }
        if (!isfinite(H[e])) return DT2_ERROR(DT2_ERR_NUMERIC, "aniso_weights: edge %d: non-finite weight", e);
    }
    return DT2_OK;
}

int dt2_aniso_weights_cofhess_pl(const dt2_mesh *m, const double *w, double *H)
{
    int e;
    if (!m || !w || !H) return DT2_ERROR(DT2_ERR_ARG, "aniso_weights_kbar_pl: NULL argument");
    for (e = 0; e < m->ne; e++) {
        /* jump of grad w . n across e, n pointing from the k side to the l side */
        int fk = m->ef[2 * e], fl = m->ef[2 * e + 1], k;
        const double *p0 = m->pos + 3 * m->ev[2 * e], *p1 = m->pos + 3 * m->ev[2 * e + 1];
        double gw[2][3] = {{0, 0, 0}, {0, 0, 0}}, nn[2][3] = {{0, 0, 0}, {0, 0, 0}}, t[3], jump = 0.0;
        H[e] = 0.0;
        if (fk < 0 || fl < 0) continue;                 /* boundary edge: T = 0 (Neumann, Sec. 5) */
        for (k = 0; k < 3; k++) t[k] = (p1[k] - p0[k]) / m->len[e];
        for (k = 0; k < 2; k++) {
            int f = k ? fl : fk, c, a;
            double g[9], n[3];
            dt2_face_gradients(m, f, g, n);
            for (c = 0; c < 3; c++)
                for (a = 0; a < 3; a++) gw[k][a] += w[m->fv[3 * f + c]] * g[3 * c + a];
            /* in-plane normal of e in face f, pointing out of the k face / into the l face */
            nn[k][0] = t[1] * n[2] - t[2] * n[1];
            nn[k][1] = t[2] * n[0] - t[0] * n[2];
            nn[k][2] = t[0] * n[1] - t[1] * n[0];
        }
        /* k side: k lies to the left of v0->v1, so t x n points away from k. */
        for (k = 0; k < 3; k++) jump += gw[1][k] * nn[1][k] - gw[0][k] * nn[0][k];
        H[e] = jump / m->len[e];
    }
    return DT2_OK;
}


dt2_csr *dt2_delta_sigma(const dt2_mesh *m, const double *H, int antisym)
{
    dt2_triplet *Tr;
    int e, v, st = DT2_OK;
    if (!m || !H) { DT2_ERROR(DT2_ERR_ARG, "delta_sigma: NULL argument"); return NULL; }
    Tr = dt2_triplet_new(m->nv, m->nv, 4 * m->ne + m->nv);
    if (!Tr) return NULL;
    for (v = 0; v < m->nv; v++) DT2_TADD(st, Tr, v, v, 0.0);     /* keep the diagonal */
    for (e = 0; e < m->ne; e++) {                                 /* d0^t diag(H) d0, edge by edge */
        int a = m->ev[2 * e], b = m->ev[2 * e + 1];
        if (antisym) { DT2_TADD(st, Tr, a, b, -H[e]); DT2_TADD(st, Tr, b, a, H[e]); continue; }
        DT2_TADD(st, Tr, a, a, H[e]); DT2_TADD(st, Tr, b, b, H[e]);
        DT2_TADD(st, Tr, a, b, -H[e]); DT2_TADD(st, Tr, b, a, -H[e]);
    }
    return dt2_triplet_finish(&Tr, st);
}

dt2_csr *dt2_cotan_laplacian(const dt2_mesh *m)
{
    dt2_csr *L = NULL;
    double *h;
    if (!m) { DT2_ERROR(DT2_ERR_ARG, "cotan_laplacian: NULL mesh"); return NULL; }
    h = dt2_malloc((size_t)m->ne, sizeof(double));
    if (!h) { DT2_ERROR(DT2_ERR_NOMEM, "cotan_laplacian: out of memory"); return NULL; }
    dt2_hodge1_diag(m, h);
    L = dt2_delta_sigma(m, h, 0);               /* the one assembler of d0^t diag(H) d0 */
    free(h);
    return L;
}

int dt2_trace_K(const dt2_mesh *m, const double *omega, double *tr)
{
    double *T, *D;
    int e, v, status = DT2_OK;
    if (!m || !omega || !tr) return DT2_ERROR(DT2_ERR_ARG, "trace_K: NULL argument");
    T = malloc((size_t)(m->ne > 0 ? m->ne : 1) * sizeof(double));
    D = malloc((size_t)(m->ne > 0 ? m->ne : 1) * sizeof(double));
    if (!T || !D) { status = DT2_ERROR(DT2_ERR_NOMEM, "trace_K: out of memory"); goto done; }
    dt2_dirac_T(m, omega, T, D);
    for (v = 0; v < m->nv; v++) tr[v] = 0.0;
    for (e = 0; e < m->ne; e++) {              /* int t phi_v0 = l (2 t0 + t1)/6, etc. */
        double l = m->len[e], t0 = T[e] / l - 0.5 * D[e], t1 = T[e] / l + 0.5 * D[e];
        tr[m->ev[2 * e]] += l * (2.0 * t0 + t1) / 6.0;
        tr[m->ev[2 * e + 1]] += l * (t0 + 2.0 * t1) / 6.0;
    }
done:
    free(T); free(D);
    return status;
}

int dt2_trace_mean(const dt2_mesh *m, const dt2_tensor *T, double *tr)
{
    int f, c, v;
    if (!m || !T || !tr || !T->ffit || T->nf != m->nf)
        return DT2_ERROR(DT2_ERR_ARG, "trace_mean: NULL or mismatched argument");
    for (v = 0; v < m->nv; v++) tr[v] = 0.0;
    for (f = 0; f < m->nf; f++)              /* int_f phi_i = a_f / 3; tr(v3 I + v4 B + v5 C) = 2 v3 */
        for (c = 0; c < 3; c++) tr[m->fv[3 * f + c]] += m->area[f] / 3.0 * 2.0 * T->ffit[f].v[2];
    return DT2_OK;
}
