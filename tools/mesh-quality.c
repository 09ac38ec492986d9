/* mesh-quality: the quality and regularity statistics of a triangle mesh (any format
 * dt2_mesh_read reads), one TSV row per file, for the mesh-family tables (results/families.tsv).
 *
 * Columns (--header prints them; meshgen/README.md "Quality statistics" explains the choice):
 *   nv nf h_mean                   counts and mean edge length
 *   angle_min angle_max            corner angles, degrees
 *   obtuse_frac                    share of triangles with an angle > 90 deg (+1e-10 rad)
 *   angle_dev                      RMS of (corner angle - 60 deg), degrees: 0 on an equilateral mesh
 *   nondelaunay_frac               share of interior edges with cot a + cot b < 0 (negative cotan weight)
 *   valence_dev                    mean |valence - 6| over interior vertices (closed mesh: all vertices)
 *   valence6_frac                  share of interior vertices with valence 6
 *   par_dev                        mean over interior edges of the parallelogram defect
 *                                  |(a+b)/2 - (c+d)/2|_tangential / |ab| of the two triangles abc, abd
 *                                  (0 where they form a parallelogram: the Bank-Xu condition under
 *                                  which linear elements superconverge)
 *   par_frac                       share of interior edges with a parallelogram defect <= 0.05
 *   valence_hist                   interior valence histogram "v:count,..." (ascending v)
 *   radius_dev                     max | |p| - 1 | over the boundary vertices (planar) or over all
 *                                  vertices (closed): 0 up to rounding when the boundary lies on the
 *                                  unit circle (disk) or the mesh on the unit sphere
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "dt2.h"

#define MQ_MAXVAL 32          /* valences >= this are counted in the last bin */
#define MQ_PAR_TOL 0.05       /* par_frac threshold */
#define MQ_DEG 57.295779513082320876798  /* 180 / pi */

typedef struct {
    double angle_dev, nondelaunay, valence_dev, valence6, par_dev, par_frac, radius_dev;
    long hist[MQ_MAXVAL + 1];
} mq_stats;

static const char *COLS = "nv\tnf\th_mean\tangle_min\tangle_max\tobtuse_frac\tangle_dev\tnondelaunay_frac\t"
                          "valence_dev\tvalence6_frac\tpar_dev\tpar_frac\tvalence_hist\tradius_dev";

static int usage(FILE *fp, int rc)
{
    fprintf(fp, "usage: mesh-quality [--header] [--no-row] FILE...\n"
                "  one tab-separated row per mesh: %s\n"
                "  (--header: a header line first; --no-row with --header: only the header)\n"
                "  exit: 0 ok, 1 a mesh is invalid, 2 bad usage\n", COLS);
    return rc;
}

/* Parallelogram defect of interior edge e: midpoint of ab vs midpoint of cd, the
 * component along the mean face normal removed (curved surfaces), over |ab|. */
static double mq_par_defect(const dt2_mesh *m, int e)
{
    const double *P = m->pos;
    int a = m->ev[2 * e], b = m->ev[2 * e + 1], k, f0 = m->ef[2 * e], f1 = m->ef[2 * e + 1];
    int c = m->fv[3 * f0 + m->ec[2 * e]], d = m->fv[3 * f1 + m->ec[2 * e + 1]];
    double g[9], n0[3], n1[3], n[3], w[3], nn = 0, wn = 0, ww = 0;
    dt2_face_gradients(m, f0, g, n0);
    dt2_face_gradients(m, f1, g, n1);
    for (k = 0; k < 3; k++) {
        n[k] = n0[k] + n1[k];
        nn += n[k] * n[k];
        w[k] = 0.5 * (P[3 * a + k] + P[3 * b + k] - P[3 * c + k] - P[3 * d + k]);
    }
    for (k = 0; k < 3; k++) wn += w[k] * n[k];
    for (k = 0; k < 3; k++) {
        double t = w[k] - (nn > 0 ? wn / nn : 0.0) * n[k];
        ww += t * t;
    }
    return sqrt(ww) / m->len[e];
}

static int mq_compute(const dt2_mesh *m, mq_stats *q)
{
    int *val = calloc((size_t)m->nv, sizeof(int)), e, v, k;
    long nint_e = 0, nint_v = 0, nneg = 0, npar = 0;
    double dev = 0, vdev = 0, pdev = 0;
    if (!val) return DT2_ERROR(DT2_ERR_NOMEM, "mesh-quality: out of memory");
    memset(q, 0, sizeof *q);
    for (k = 0; k < 3 * m->nf; k++) {
        double d = m->angle[k] * MQ_DEG - 60.0;
        dev += d * d;
    }
    q->angle_dev = sqrt(dev / (3.0 * m->nf));
    for (e = 0; e < m->ne; e++) {
        double p;
        val[m->ev[2 * e]]++; val[m->ev[2 * e + 1]]++;
        if (m->ebnd[e] || m->ef[2 * e + 1] < 0) continue;
        nint_e++;
        if (m->cot[3 * m->ef[2 * e] + m->ec[2 * e]] + m->cot[3 * m->ef[2 * e + 1] + m->ec[2 * e + 1]] < 0) nneg++;
        p = mq_par_defect(m, e);
        pdev += p;
        npar += p <= MQ_PAR_TOL;
    }
    for (v = 0; v < m->nv; v++) {
        const double *p = m->pos + 3 * v;
        if (m->vbnd[v] || m->nbloops == 0) {
            double r = fabs(sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - 1.0);
            if (r > q->radius_dev) q->radius_dev = r;
        }
        if (m->vbnd[v]) continue;
        nint_v++;
        vdev += abs(val[v] - 6);
        q->valence6 += val[v] == 6;
        q->hist[val[v] < MQ_MAXVAL ? val[v] : MQ_MAXVAL]++;
    }
    q->nondelaunay = nint_e ? (double)nneg / nint_e : 0.0;
    q->par_dev = nint_e ? pdev / nint_e : 0.0;
    q->par_frac = nint_e ? (double)npar / nint_e : 0.0;
    q->valence_dev = nint_v ? vdev / nint_v : 0.0;
    q->valence6 = nint_v ? q->valence6 / nint_v : 0.0;
    free(val);
    return DT2_OK;
}

static void mq_print(const dt2_mesh *m, const mq_stats *q)
{
    dt2_mesh_stats s;
    int k, first = 1;
    dt2_mesh_get_stats(m, &s);
    printf("%d\t%d\t%.6g\t%.4f\t%.4f\t%.4f\t%.4f\t%.4f\t%.4f\t%.4f\t%.4f\t%.4f\t", s.nv, s.nf, s.hmean,
           s.amin_deg, s.amax_deg, s.obtuse, q->angle_dev, q->nondelaunay, q->valence_dev, q->valence6,
           q->par_dev, q->par_frac);
    for (k = 0; k <= MQ_MAXVAL; k++)
        if (q->hist[k]) { printf("%s%d%s:%ld", first ? "" : ",", k, k == MQ_MAXVAL ? "+" : "", q->hist[k]); first = 0; }
    printf("%s\t%.3g\n", first ? "-" : "", q->radius_dev);
}

int main(int argc, char **argv)
{
    int k, header = 0, row = 1, nfile = 0, rc = 0;
    for (k = 1; k < argc; k++) {
        if (!strcmp(argv[k], "--header")) header = 1;
        else if (!strcmp(argv[k], "--no-row")) row = 0;
        else if (!strcmp(argv[k], "-h") || !strcmp(argv[k], "--help")) return usage(stdout, 0);
        else if (argv[k][0] == '-' && argv[k][1] != '\0') {
            fprintf(stderr, "mesh-quality: unknown option '%s'\n", argv[k]);
            return usage(stderr, 2);
        } else nfile++;
    }
    if (!row && nfile) { fprintf(stderr, "mesh-quality: --no-row takes no files\n"); return 2; }
    if (!nfile && row) return usage(stderr, 2);
    if (header) printf("%s\n", COLS);
    for (k = 1; k < argc; k++) {
        dt2_mesh *m = NULL;
        mq_stats q = {0};
        if (argv[k][0] == '-' && argv[k][1] != '\0') continue;
        int st = dt2_mesh_read(argv[k], &m);
        if (st > 0) dt2_error_print(stderr, "mesh-quality");   /* a warning: the mesh is still used */
        if (st < 0 || mq_compute(m, &q) < 0) {
            dt2_error_print(stderr, "mesh-quality");      /* one line */
            dt2_mesh_free(&m);
            rc = 1;
            break;
        }
        mq_print(m, &q);
        dt2_mesh_free(&m);
    }
    return rc;
}
