/* pairing.c: M^sigma_ab = int sigma(Phi_a, Phi_b) in closed form (App. D, errata corrected) for Id, mu, B, C, K, Kbar. */
#include <math.h>
#include <stdlib.h>
#include "whitney.h"

/* cot of the angle at vertex v in face f */
static double dt2_cotv(const dt2_mesh *m, int f, int v) { return m->cot[3 * f + dt2_nav_corner(m, f, v)]; }

double dt2_pair_id_diag(const dt2_mesh *m, int e)
{
    double s = 0.0;
    int k;
    for (k = 0; k < 2; k++) {
        int f = m->ef[2 * e + k], c = m->ec[2 * e + k];
        if (f < 0) continue;
        s += 0.25 * m->cot[3 * f + c] + (m->cot[3 * f + (c + 1) % 3] + m->cot[3 * f + (c + 2) % 3]) / 12.0;
    }
    return s;
}

double dt2_pair_id_off(const dt2_mesh *m, int f, int c)
{
    const double *ct = m->cot + 3 * f;   /* j = c+2 shared, i = c+1, k = c */
    return (ct[(c + 2) % 3] - ct[(c + 1) % 3] - ct[c]) / 12.0;
}

void dt2_pair_bc_diag(const dt2_mesh *m, int e, double *mb, double *mc)
{
    double b = 0.0, cc = 0.0;
    int k;
    for (k = 0; k < 2; k++) {
        int f = m->ef[2 * e + k], c = m->ec[2 * e + k];
        double ci, cj, s;
        if (f < 0) continue;
        /* k side: p = c+1 is v0 (i), q = c+2 is v1 (j); l side: p is v1 (j), q is v0 (i) */
        ci = m->cot[3 * f + (k == 0 ? (c + 1) % 3 : (c + 2) % 3)];
        cj = m->cot[3 * f + (k == 0 ? (c + 2) % 3 : (c + 1) % 3)];
        s = ci + cj;
        b += (k == 0 ? cj - ci : ci - cj) / (4.0 * s);   /* reflection y -> -y flips B */
        cc += (3.0 + ci * cj - ci * ci - cj * cj) / (12.0 * s);
    }
    *mb = b; *mc = cc;
}

void dt2_pair_bc_off(const dt2_mesh *m, int f, int c, double c2, double s2, double *mb, double *mc)
{
    double ck = m->cot[3 * f + c], ci = m->cot[3 * f + (c + 1) % 3], s = ck + ci;
    double X = (1.0 + ck * ci + s * s) / (12.0 * s), Y = (ci - ck) / (12.0 * s);
    *mb = s2 * X + c2 * Y;
    *mc = c2 * X - s2 * Y;
}

void dt2_face_eta2(const dt2_mesh *m, int f, int c, double *c2, double *s2)
{
    /* direction angles in the face frame: edge 2 (0->1): 0; edge 0 (1->2): pi - theta_1;
     * edge 1 (2->0): pi + theta_0.  eta is the direction of local edge c+2. */
    int g = (c + 2) % 3;
    double t, w;
    if (g == 2) { *c2 = 1.0; *s2 = 0.0; return; }
    t = m->cot[3 * f + (g == 0 ? 1 : 0)];
    w = 1.0 / (t * t + 1.0);
    *c2 = (t * t - 1.0) * w;
    *s2 = (g == 0 ? -2.0 : 2.0) * t * w;
}

void dt2_pair_dirac_face(const dt2_mesh *m, int f, const double t[6], double K[9])
{
    int c, d, dd;
    for (d = 0; d < 9; d++) K[d] = 0.0;
    for (c = 0; c < 3; c++) {
        double N[6], l = m->len[m->fe[3 * f + c]];
        if (t[2 * c] == 0.0 && t[2 * c + 1] == 0.0) continue;
        dt2_ti_normal_traces(m, f, c, N);
        for (d = 0; d < 3; d++)
            for (dd = d; dd < 3; dd++) {
                double v = 0.5 * dt2_ti_cubic(l, t[2 * c], t[2 * c + 1], N[2 * d], N[2 * d + 1],
                                              N[2 * dd], N[2 * dd + 1]);
                K[3 * d + dd] += v;
                if (dd != d) K[3 * dd + d] += v;
            }
    }
}

double dt2_pair_K_appd_diag(const dt2_mesh *m, int e, const double *T, const double *d1w)
{
    int i = m->ev[2 * e], j = m->ev[2 * e + 1], F0 = m->ef[2 * e], F1 = m->ef[2 * e + 1];
    int k, l, Ejk, Eki, Eil, Elj, Fm, Fn, Fu, Fv;
    double l2, a0, a1, c_kij, c_ijk, c_jki, c_jil, c_lji, c_ilj, r;
    if (F0 < 0 || F1 < 0) return NAN;
    k = m->fv[3 * F0 + m->ec[2 * e]]; l = m->fv[3 * F1 + m->ec[2 * e + 1]];
    Ejk = dt2_nav_face_edge(m, F0, j, k); Eki = dt2_nav_face_edge(m, F0, k, i);
    Eil = dt2_nav_face_edge(m, F1, i, l); Elj = dt2_nav_face_edge(m, F1, l, j);
    Fm = dt2_nav_other_face(m, Ejk, F0); Fn = dt2_nav_other_face(m, Eki, F0);
    Fu = dt2_nav_other_face(m, Eil, F1); Fv = dt2_nav_other_face(m, Elj, F1);
    if (Fm < 0 || Fn < 0 || Fu < 0 || Fv < 0) return NAN;
    l2 = m->len[e] * m->len[e]; a0 = m->area[F0]; a1 = m->area[F1];
    c_kij = dt2_cotv(m, F0, i); c_ijk = dt2_cotv(m, F0, j); c_jki = dt2_cotv(m, F0, k);
    c_jil = dt2_cotv(m, F1, i); c_lji = dt2_cotv(m, F1, j); c_ilj = dt2_cotv(m, F1, l);
    r = T[e] / (6.0 * l2) * (c_kij * c_kij + c_ijk * c_ijk - c_kij * c_ijk
                             + c_jil * c_jil + c_lji * c_lji - c_jil * c_lji);
    r += (T[Ejk] * (c_ijk + c_jki) + T[Eki] * (c_jki + c_kij)) / (12.0 * a0);
    /* erratum: printed T_il (cot jil + cot lji) + T_ij (cot ilj + cot lji) */
    r += (T[Eil] * (c_jil + c_ilj) + T[Elj] * (c_ilj + c_lji)) / (12.0 * a1);
    r += d1w[F0] / (48.0 * a0) * (2.0 * c_jki * (c_kij - c_ijk) + c_lji * c_lji - c_jil * c_jil);
    r += (d1w[Fm] * (dt2_cotv(m, Fm, j) + dt2_cotv(m, Fm, k)) * (c_ijk + c_jki)
          - d1w[Fn] * (dt2_cotv(m, Fn, i) + dt2_cotv(m, Fn, k)) * (c_kij + c_jki)) / (48.0 * a0);
    r += d1w[F1] / (48.0 * a1) * (2.0 * c_ilj * (c_lji - c_jil) + c_kij * c_kij - c_ijk * c_ijk);
    /* erratum: printed cot uil (the angle at i again) for the angle at l of face liu */
    r += (d1w[Fu] * (dt2_cotv(m, Fu, i) + dt2_cotv(m, Fu, l)) * (c_ilj + c_jil)
          - d1w[Fv] * (dt2_cotv(m, Fv, j) + dt2_cotv(m, Fv, l)) * (c_ilj + c_lji)) / (48.0 * a1);
    return r;
}

double dt2_pair_K_appd_off(const dt2_mesh *m, int f, int c, const double *T, const double *d1w)
{
    int Eij = m->fe[3 * f + c], Ejk = m->fe[3 * f + (c + 1) % 3], Eki = m->fe[3 * f + (c + 2) % 3];
    int i = m->fv[3 * f + (c + 1) % 3], j = m->fv[3 * f + (c + 2) % 3], k = m->fv[3 * f + c];
    int Fl = dt2_nav_other_face(m, Eij, f), Fm = dt2_nav_other_face(m, Ejk, f);
    double c_ijk = m->cot[3 * f + (c + 2) % 3], c_kij = m->cot[3 * f + (c + 1) % 3], c_jki = m->cot[3 * f + c];
    double r;
    if (Fl < 0 || Fm < 0 || dt2_nav_other_face(m, Eki, f) < 0) return NAN;
    r = T[Eij] * (2.0 * c_ijk - c_kij) + T[Ejk] * (2.0 * c_ijk - c_jki) - T[Eki] * (c_jki + c_kij)
      + 0.5 * c_ijk * (c_kij - c_jki) * d1w[f]
      - 0.5 * c_ijk * (dt2_cotv(m, Fl, i) + dt2_cotv(m, Fl, j)) * d1w[Fl]
      + 0.5 * c_ijk * (dt2_cotv(m, Fm, j) + dt2_cotv(m, Fm, k)) * d1w[Fm];
    return r / (24.0 * m->area[f]);
}

/* CSR from per-face local 3x3 blocks (off-diagonal parts) plus a diagonal. */
static dt2_csr *dt2_pair_assemble(const dt2_mesh *m, const double *blk, const double *diag)
{
    dt2_triplet *Tr = dt2_triplet_new(m->ne, m->ne, 6 * m->nf + m->ne);
    int f, c, d, e, st = DT2_OK;
    if (!Tr) return NULL;
    for (e = 0; e < m->ne; e++) DT2_TADD(st, Tr, e, e, diag ? diag[e] : 0.0);
    for (f = 0; f < m->nf; f++)
        for (c = 0; c < 3; c++)
            for (d = 0; d < 3; d++)
                if (c != d)
                    DT2_TADD(st, Tr, m->fe[3 * f + c], m->fe[3 * f + d],
                             blk[9 * f + 3 * c + d] * m->fsgn[3 * f + c] * m->fsgn[3 * f + d]);
    return dt2_triplet_finish(&Tr, st);
}

dt2_csr *dt2_pairing_mu(const dt2_mesh *m, const double *mu)
{
    double *blk;
    dt2_csr *M = NULL;
    int f, c;
    if (!m || !mu) { DT2_ERROR(DT2_ERR_ARG, "pairing_mu: NULL argument"); return NULL; }
    blk = calloc((size_t)9 * (m->nf > 0 ? m->nf : 1), sizeof(double));
    if (!blk) { DT2_ERROR(DT2_ERR_NOMEM, "pairing_mu: out of memory"); return NULL; }
    for (f = 0; f < m->nf; f++) {
        double v = mu[f] / (6.0 * m->area[f]);
        for (c = 0; c < 3; c++) {                  /* (c, c+1) = (ij, jk): +mu/6a */
            blk[9 * f + 3 * c + (c + 1) % 3] = v;
            blk[9 * f + 3 * ((c + 1) % 3) + c] = -v;
        }
    }
    M = dt2_pair_assemble(m, blk, NULL);
    free(blk);
    return M;
}

dt2_csr *dt2_pairing_const(const dt2_mesh *m, const double *ecoef, const double *fcoef)
{
    double *blk = NULL, *dg = NULL;
    dt2_csr *M = NULL;
    int f, c, e;
    if (!m || !ecoef || !fcoef) { DT2_ERROR(DT2_ERR_ARG, "pairing_const: NULL argument"); return NULL; }
    blk = calloc((size_t)9 * (m->nf > 0 ? m->nf : 1), sizeof(double));
    dg = malloc((size_t)(m->ne > 0 ? m->ne : 1) * sizeof(double));
    if (!blk || !dg) { DT2_ERROR(DT2_ERR_NOMEM, "pairing_const: out of memory"); goto done; }
    for (e = 0; e < m->ne; e++) {
        double mb, mc;
        dt2_pair_bc_diag(m, e, &mb, &mc);
        dg[e] = ecoef[3 * e] * dt2_pair_id_diag(m, e) + ecoef[3 * e + 1] * mb + ecoef[3 * e + 2] * mc;
    }
    for (f = 0; f < m->nf; f++)
        for (c = 0; c < 3; c++) {
            double c2, s2, mb, mc, v;
            dt2_face_eta2(m, f, c, &c2, &s2);
            dt2_pair_bc_off(m, f, c, c2, s2, &mb, &mc);
            v = fcoef[3 * f] * dt2_pair_id_off(m, f, c) + fcoef[3 * f + 1] * mb + fcoef[3 * f + 2] * mc;
            blk[9 * f + 3 * c + (c + 1) % 3] = blk[9 * f + 3 * ((c + 1) % 3) + c] = v;
        }
    M = dt2_pair_assemble(m, blk, dg);
done:
    free(blk); free(dg);
    return M;
}

/* Profiles of global (T, D) at face f's corners (c+1, c+2) for each local edge. */
static void dt2_face_profiles(const dt2_mesh *m, int f, const double *T, const double *D, double t[6])
{
    int c;
    for (c = 0; c < 3; c++) {
        int E = m->fe[3 * f + c];
        double a = T[E] / m->len[E] - 0.5 * D[E], b = T[E] / m->len[E] + 0.5 * D[E];  /* at v0, v1 */
        if (m->fsgn[3 * f + c] > 0) { t[2 * c] = a; t[2 * c + 1] = b; }
        else { t[2 * c] = b; t[2 * c + 1] = a; }
    }
}

dt2_csr *dt2_pairing_K(const dt2_mesh *m, const double *omega)
{
    double *blk = NULL, *dg = NULL, *T = NULL, *D = NULL;
    dt2_csr *M = NULL;
    int f, c;
    if (!m || !omega) { DT2_ERROR(DT2_ERR_ARG, "pairing_K: NULL argument"); return NULL; }
    blk = calloc((size_t)9 * (m->nf > 0 ? m->nf : 1), sizeof(double));
    dg = calloc((size_t)(m->ne > 0 ? m->ne : 1), sizeof(double));
    T = malloc((size_t)(m->ne > 0 ? m->ne : 1) * sizeof(double));
    D = malloc((size_t)(m->ne > 0 ? m->ne : 1) * sizeof(double));
    if (!blk || !dg || !T || !D) { DT2_ERROR(DT2_ERR_NOMEM, "pairing_K: out of memory"); goto done; }
    dt2_dirac_T(m, omega, T, D);
    for (f = 0; f < m->nf; f++) {
        double t[6];
        dt2_face_profiles(m, f, T, D, t);
        dt2_pair_dirac_face(m, f, t, blk + 9 * f);
        for (c = 0; c < 3; c++) dg[m->fe[3 * f + c]] += blk[9 * f + 4 * c];
    }
    M = dt2_pair_assemble(m, blk, dg);
done:
    free(blk); free(dg); free(T); free(D);
    return M;
}

dt2_csr *dt2_pairing_Kbar(const dt2_mesh *m, const double *omega)
{
    double *T;
    dt2_csr *M = NULL;
    int e;
    if (!m || !omega) { DT2_ERROR(DT2_ERR_ARG, "pairing_Kbar: NULL argument"); return NULL; }
    T = malloc((size_t)(m->ne > 0 ? m->ne : 1) * sizeof(double));
    if (!T) { DT2_ERROR(DT2_ERR_NOMEM, "pairing_Kbar: out of memory"); return NULL; }
    dt2_dirac_T(m, omega, T, NULL);
    for (e = 0; e < m->ne; e++) T[e] = -T[e] / (m->len[e] * m->len[e]);
    M = dt2_csr_diag(m->ne, T);
    free(T);
    return M;
}
