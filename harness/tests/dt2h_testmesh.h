/* dt2h_testmesh.h: small deterministic test meshes: a jittered grid of [-1,1]^2 and an icosphere. */
#ifndef DT2H_TESTMESH_H
#define DT2H_TESTMESH_H

#include <math.h>
#include <stdlib.h>
#include "dt2.h"

/* n x n cells of [-1,1]^2, interior vertices jittered deterministically (by
 * jitter times the cell size), each cell split along alternating diagonals. */
static dt2_mesh *testmesh_grid(int n, double jitter)
{
    int nv = (n + 1) * (n + 1), nf = 2 * n * n;
    double *pos = malloc(sizeof(double) * 3 * (size_t)nv);
    int *fv = malloc(sizeof(int) * 3 * (size_t)nf);
    dt2_mesh *m = NULL;
    if (!pos || !fv) goto done;
    double h = 2.0 / n;
    for (int j = 0; j <= n; j++)
        for (int i = 0; i <= n; i++) {
            int v = j * (n + 1) + i;
            double dx = 0.0, dy = 0.0;
            if (i > 0 && i < n && j > 0 && j < n) {
                dx = jitter * h * sin(12.9898 * i + 78.233 * j);
                dy = jitter * h * cos(39.3468 * i + 11.135 * j);
            }
            pos[3 * v] = -1.0 + h * i + dx;
            pos[3 * v + 1] = -1.0 + h * j + dy;
            pos[3 * v + 2] = 0.0;
        }
    int f = 0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
            if ((i + j) % 2 == 0) {
                fv[3 * f] = a, fv[3 * f + 1] = b, fv[3 * f + 2] = d, f++;
                fv[3 * f] = a, fv[3 * f + 1] = d, fv[3 * f + 2] = c, f++;
            } else {
                fv[3 * f] = a, fv[3 * f + 1] = b, fv[3 * f + 2] = c, f++;
                fv[3 * f] = b, fv[3 * f + 1] = d, fv[3 * f + 2] = c, f++;
            }
        }
    if (dt2_mesh_build("grid", nv, pos, nf, fv, &m) < 0) m = NULL;
done:
    free(pos);
    free(fv);
    return m;
}

/* Icosahedron subdivided `levels` times (midpoints pushed onto the unit sphere). */
static dt2_mesh *testmesh_icosphere(int levels)
{
    const double t = (1.0 + sqrt(5.0)) / 2.0;
    static const int F0[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11},
                                  {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                  {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9},
                                  {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    const double V0[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                              {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                              {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    int nv = 12, nf = 20, maxv = 12, maxf = 20;
    for (int l = 0; l < levels; l++) maxv = maxv + 3 * maxf / 2, maxf *= 4;
    double *pos = malloc(sizeof(double) * 3 * (size_t)maxv);
    int *fv = malloc(sizeof(int) * 3 * (size_t)maxf), *fw = malloc(sizeof(int) * 3 * (size_t)maxf);
    int *key = malloc(sizeof(int) * 2 * (size_t)maxv * 8), *val = malloc(sizeof(int) * (size_t)maxv * 8);
    dt2_mesh *m = NULL;
    if (!pos || !fv || !fw || !key || !val) goto done;
    for (int v = 0; v < 12; v++) {
        double r = sqrt(V0[v][0] * V0[v][0] + V0[v][1] * V0[v][1] + V0[v][2] * V0[v][2]);
        for (int k = 0; k < 3; k++) pos[3 * v + k] = V0[v][k] / r;
    }
    for (int f = 0; f < 20; f++)
        for (int k = 0; k < 3; k++) fv[3 * f + k] = F0[f][k];
    for (int l = 0; l < levels; l++) {
        int nkey = 0, nf2 = 0;
        for (int f = 0; f < nf; f++) {
            int mid[3];
            for (int c = 0; c < 3; c++) {
                int a = fv[3 * f + c], b = fv[3 * f + (c + 1) % 3], lo = a < b ? a : b,
                    hi = a < b ? b : a, found = -1;
                for (int k = 0; k < nkey; k++) /* linear search: tiny meshes only */
                    if (key[2 * k] == lo && key[2 * k + 1] == hi) { found = val[k]; break; }
                if (found < 0) {
                    double x[3], r = 0.0;
                    for (int k = 0; k < 3; k++) x[k] = pos[3 * a + k] + pos[3 * b + k], r += x[k] * x[k];
                    r = sqrt(r);
                    for (int k = 0; k < 3; k++) pos[3 * nv + k] = x[k] / r;
                    key[2 * nkey] = lo, key[2 * nkey + 1] = hi, val[nkey++] = nv;
                    found = nv++;
                }
                mid[c] = found;
            }
            int a = fv[3 * f], b = fv[3 * f + 1], c = fv[3 * f + 2];
            int T[4][3] = {{a, mid[0], mid[2]}, {b, mid[1], mid[0]}, {c, mid[2], mid[1]},
                           {mid[0], mid[1], mid[2]}};
            for (int q = 0; q < 4; q++)
                for (int k = 0; k < 3; k++) fw[3 * nf2 + 3 * q + k] = T[q][k];
            nf2 += 4;
        }
        nf = nf2;
        int *tmp = fv;
        fv = fw;
        fw = tmp;
    }
    if (dt2_mesh_build("icosphere", nv, pos, nf, fv, &m) < 0) m = NULL;
done:
    free(pos);
    free(fv);
    free(fw);
    free(key);
    free(val);
    return m;
}

#endif
